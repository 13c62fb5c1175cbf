"""A quadruped's walk learned from a side-view sequence folder (``synth quadruped``).

The body is built from one mask of the folder (or the one mask picture given) (the one of median area among the middle half
of the sequence: a frame where the animal is whole), the gait is measured from the folder's
BADJA joints where it has them (:func:`zoopraxis.motion.gait_from_badja`: DAVIS bear and
camel) and is :func:`zoopraxis.motion.default_gait` otherwise.

Conventions: masks ``[row, col]``; the model's points ``(x, y)`` pixels of the chosen mask,
scaled to metres so that the body axis is ``length_m`` long.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from zoopraxis.errors import InputFileError

#: The joint file read for the gait.
BADJA_FILE = "badja_joints.json"


#: A mask that covers more than this share of the picture's border is the ground, not the animal.
BORDER_SHARE = 0.5


def animal_side(mask: np.ndarray) -> tuple[np.ndarray, bool]:
    """The mask with the animal True: inverted where it covers most of the picture's border
    (a dark animal drawn on a light ground, as scikit-image's ``horse.png``).

    Parameters
    ----------
    mask : (H, W) bool
        ``[row, col]``, True as read (:func:`zoopraxis.io.read_mask`: white or opaque).

    Returns
    -------
    mask : (H, W) bool
        True = the animal.
    inverted : bool
        Whether it was inverted.
    """
    border = np.r_[mask[0], mask[-1], mask[:, 0], mask[:, -1]]
    inverted = bool(border.mean() > BORDER_SHARE)
    return (~mask if inverted else mask), inverted


def _masks_folder(source: Path) -> Path:
    folder = source / "masks" if (source / "masks").is_dir() else source
    if not folder.is_dir():
        raise InputFileError(f"{source}: expected a folder of side-view masks (or with masks/)")
    return folder


def body_mask(source: str | os.PathLike) -> tuple[Path, np.ndarray]:
    """The mask the body is built from: of median area among the middle half of the
    sequence's masks (the animal whole and neither entering nor leaving).

    Parameters
    ----------
    source : path-like
        The folder (with ``masks/``, or of masks), or one mask picture.

    Returns
    -------
    path : Path
        The mask chosen.
    mask : (H, W) bool
        ``[row, col]``, True = the animal (:func:`animal_side`).
    """
    from zoopraxis.io import read_mask
    from zoopraxis.motion._sequence import _pictures

    if Path(source).is_file():  # one silhouette
        return Path(source), animal_side(read_mask(source))[0]
    folder = _masks_folder(Path(source))
    files = _pictures(folder)
    if not files:
        raise InputFileError(f"{folder}: no mask pictures")
    n = len(files)
    middle = files[n // 4: max(n // 4 + 1, (3 * n) // 4)]
    masks = [animal_side(read_mask(p))[0] for p in middle]
    areas = np.array([m.sum() for m in masks])
    pick = int(np.argsort(areas)[len(areas) // 2])
    return middle[pick], masks[pick]


def quadruped_from_folder(source: str | os.PathLike, *, seconds: float, fps: float = 30.0, seed: int = 0,
                          length_m: float = 1.4, n_points: int = 30, head="left", source_fps: float | None = None,
                          gait_from: str | os.PathLike | None = None):
    """A quadruped's prototype walk (paper section 2.3.2) learned from a folder.

    Parameters
    ----------
    source : path-like
        A side-view folder with ``masks/`` (and ``frames/`` with ``badja_joints.json`` for a
        measured gait), or one side-view mask picture (the default gait).
    seconds, fps, seed : keyword-only
        As for :func:`zoopraxis.motion.quadruped_motion`.
    length_m : float, keyword-only
        The body axis's length in metres.
    n_points : int, keyword-only
        K, skeleton points along the body axis.
    head : str or (x, y), keyword-only
        The head's end in the chosen mask.
    source_fps : float, keyword-only
        The clip's frame rate for the gait (default DAVIS's 24).
    gait_from : path-like, keyword-only
        Another clip's folder (``frames/``, ``masks/``, ``badja_joints.json``) to measure the
        gait on, for a body from a single picture (``synth --gait``); None: ``source``'s own.

    Returns
    -------
    BodyMotion
        View ``"side"``; ``info`` says which mask and which gait, and what
        :func:`zoopraxis.motion.tidy_quadruped` dropped or slimmed (``articulation_tidied``).
    """
    from zoopraxis.body import articulate
    from zoopraxis.motion import default_gait, gait_from_badja, quadruped_motion, tidy_quadruped
    from zoopraxis.motion._gait import DAVIS_FPS

    src = Path(source)
    path, mask = body_mask(src)
    art, tidy = tidy_quadruped(articulate(mask, n_points=n_points, head=head, axis="auto", name=str(path)))
    clip = src if gait_from is None else Path(gait_from)
    joints = clip / BADJA_FILE
    if clip.is_dir() and joints.is_file() and (clip / "frames").is_dir():
        try:
            gait = gait_from_badja(joints, clip / "frames", _masks_folder(clip), fps=source_fps or DAVIS_FPS)
        except (json.JSONDecodeError, KeyError, ValueError) as exc:
            raise InputFileError(f"{joints}: cannot read the joints ({exc})") from None
        measured = str(joints)
    elif gait_from is not None:
        raise InputFileError(f"--gait: {clip}: expected a clip folder with frames/, masks/ and {BADJA_FILE}")
    else:
        gait, measured = default_gait(), "default_gait (no badja_joints.json beside frames/)"
    scale = float(length_m) / art.axis.length
    motion = quadruped_motion(art, gait, seconds=seconds, fps=fps, seed=seed, scale=scale, name="quadruped")
    motion.info.update(kind="quadruped", learned_from=f"{src} (body: {path.name}; gait: {measured})",
                       body_length_m=float(length_m), body_span_m=round(float(np.ptp(art.axis.points[:, 0]) * scale), 4),
                       articulation_tidied=tidy)
    return motion
