"""Skeleton sequences to learn motion from: masks, frames with their empty scene, or midlines.

A :class:`SkeletonSequence` is what every learner of :mod:`zoopraxis.motion` reads: K
equally spaced skeleton points per usable frame, head first, with the frame numbers and the
frame rate. The head is tracked: each frame's head is the end nearer the previous frame's
(the first frame's is given), so a body does not flip between frames.

Conventions: points ``(x, y)`` float64 (pixels, or the midline file's own unit), origin at
the centre of the top-left pixel, y down; masks ``[row, col]`` bool.
"""

from __future__ import annotations

import csv
import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from zoopraxis.errors import ConfigError, InputFileError, MaskError

#: Picture suffixes read from a folder.
PICTURES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp")


@dataclass(frozen=True, eq=False)
class SkeletonSequence:
    """Skeleton points of one animal through a recorded sequence.

    Attributes
    ----------
    points : (T, K, 2) float64
        ``(x, y)`` per usable frame, head first, equally spaced along the body axis.
    radii : (T, K) float64
        d(p) of each point (pixels; from a midline file: zeros).
    frames : (T,) int64
        The frame number of each row (frames whose skeleton failed are left out).
    fps : float
        Frames per second of the recording (``frames`` count in it).
    unit : str
        ``"px"`` or the midline file's unit (``"mm"``).
    source : str
        What it was read from.
    skipped : dict
        Frame number -> why its skeleton was left out (a coil, an empty mask).
    """

    points: np.ndarray
    radii: np.ndarray
    frames: np.ndarray
    fps: float
    unit: str = "px"
    source: str = ""
    skipped: dict = field(default_factory=dict)

    @property
    def lengths(self) -> np.ndarray:
        """``(T,)`` body length of each frame (the polyline through the points)."""
        return np.linalg.norm(np.diff(self.points, axis=1), axis=2).sum(axis=1)

    def speed(self) -> float:
        """The mean speed of the centre of the points over the recording, in body lengths
        per second (a frame gap counts as its time)."""
        c = self.points.mean(axis=1)
        dt = np.diff(self.frames) / self.fps
        step = np.linalg.norm(np.diff(c, axis=0), axis=1)
        return float(step.sum() / max(dt.sum(), 1e-12) / np.median(self.lengths))


def _frame_number(path: Path, fallback: int) -> int:
    digits = "".join(ch for ch in path.stem if ch.isdecimal())  # "²" is a digit int() refuses
    return int(digits) if digits else fallback


def _pictures(folder: Path) -> list[Path]:
    return sorted(p for p in folder.iterdir() if p.suffix.lower() in PICTURES and p.is_file())


def skeletons_from_masks(masks, *, n_points: int = 30, head="left", frames=None, fps: float = 25.0,
                         close_radius: int = 1, source: str = "masks") -> SkeletonSequence:
    """Skeleton points of every mask of a sequence, the head tracked from frame to frame.

    Parameters
    ----------
    masks : sequence of (H, W) bool or None
        The animal in each frame, ``[row, col]``; each is cleaned (largest component, a
        closing of ``close_radius``, holes filled) before its skeleton is taken. None: a
        frame without the animal (left out).
    n_points : int, keyword-only
        K.
    head : str or (x, y), keyword-only
        The first frame's head (as :func:`zoopraxis.body.skeleton`'s); later frames take the
        end nearer the previous head.
    frames : sequence of int, keyword-only
        Frame numbers (default 0, 1, ...).
    fps : float, keyword-only
        Frames per second.
    close_radius : int, keyword-only
        The closing's disc radius (0: none).
    source : str, keyword-only
        What the masks are, for messages.

    Returns
    -------
    SkeletonSequence
        Frames whose mask is empty or whose skeleton has coinciding points are in
        ``skipped`` with the reason; frames whose body length differs from the median by
        more than a third (a coil or a loop shortens the axis) too.

    Raises
    ------
    MaskError
        Fewer than 3 usable frames.
    """
    from zoopraxis.body import clean_mask, skeleton

    frames = list(range(len(masks))) if frames is None else [int(f) for f in frames]
    pts, rad, kept, skipped = [], [], [], {}
    where = head
    for f, m in zip(frames, masks):
        if m is None:
            skipped[f] = "no animal in the frame"
            continue
        try:
            sil = clean_mask(np.asarray(m, bool), close_radius=close_radius, name=f"{source} frame {f}")
            sk = skeleton(sil, n_points=n_points, head=where, name=f"{source} frame {f}")
        except (MaskError, ConfigError) as exc:
            skipped[f] = str(exc)
            continue
        if (np.linalg.norm(np.diff(sk.points, axis=0), axis=1) <= 0).any():
            skipped[f] = "two skeleton points coincide"
            continue
        pts.append(sk.points)
        rad.append(sk.radii)
        kept.append(f)
        where = tuple(float(v) for v in sk.points[0])
    if pts:
        length = np.array([np.linalg.norm(np.diff(p, axis=0), axis=1).sum() for p in pts])
        ok = np.abs(length - np.median(length)) <= np.median(length) / 3
        for i in np.flatnonzero(~ok):
            skipped[kept[i]] = f"body length {length[i]:.0f} px, median {np.median(length):.0f}: a coil or a loop"
        pts = [p for p, k in zip(pts, ok) if k]
        rad = [r for r, k in zip(rad, ok) if k]
        kept = [f for f, k in zip(kept, ok) if k]
    if len(pts) < 3:
        raise MaskError(f"{source}: {len(pts)} usable skeletons, need at least 3")
    return SkeletonSequence(points=np.array(pts), radii=np.array(rad), frames=np.array(kept, np.int64),
                            fps=float(fps), unit="px", source=source, skipped=skipped)


def read_midlines(path: str | os.PathLike, *, fps: float | None = None) -> SkeletonSequence:
    """Midline points from a CSV file in long form: one row per frame and point.

    Columns: ``frame``, ``point`` (head first by number), ``x`` and ``y`` under any names
    starting ``x`` / ``y`` (``x_mm``, ``x_px``: the suffix is the unit), and optionally ``t_s``
    (seconds, which gives the frame rate). Frames with an empty or NaN point are left out.
    The points are used as they are (a midline tracker's points are already evenly spaced;
    their spacing's spread is what :func:`~zoopraxis.motion.fit_wave` sees).

    Parameters
    ----------
    path : path-like
        The CSV file.
    fps : float, keyword-only
        Frames per second; None: from ``t_s``.

    Returns
    -------
    SkeletonSequence
        ``radii`` zeros (a midline has no widths).

    Raises
    ------
    InputFileError
        The file cannot be read, lacks a column, or gives no frame rate.
    """
    path = Path(path)
    try:
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(fh))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise InputFileError(f"{path}: cannot read the midline file ({exc})") from None
    if not rows:
        raise InputFileError(f"{path}: the midline file has no rows")
    names = list(rows[0])
    xs = [n for n in names if n.lower().startswith("x")]
    ys = [n for n in names if n.lower().startswith("y")]
    if "frame" not in names or "point" not in names or not xs or not ys:
        raise InputFileError(f"{path}: expected the columns frame, point, x.., y.., got {', '.join(names)}")
    xc, yc = xs[0], ys[0]
    unit = xc.split("_", 1)[1] if "_" in xc else "px"
    table: dict[int, dict[int, tuple[float, float]]] = {}
    times: dict[int, float] = {}
    bad: set[int] = set()
    for row in rows:
        try:
            f, k = int(row["frame"]), int(row["point"])
            x, y = float(row[xc] or "nan"), float(row[yc] or "nan")
        except ValueError:
            raise InputFileError(f"{path}: a row is not numbers: {row}") from None
        if not (np.isfinite(x) and np.isfinite(y)):
            bad.add(f)
        table.setdefault(f, {})[k] = (x, y)
        if row.get("t_s"):
            times[f] = float(row["t_s"])
    points_ids = sorted({k for d in table.values() for k in d})
    good = [f for f in sorted(table) if f not in bad and len(table[f]) == len(points_ids)]
    if len(good) < 3:
        raise InputFileError(f"{path}: {len(good)} complete frames, need at least 3")
    if fps is None:
        ts = [(f, times[f]) for f in good if f in times]
        if len(ts) < 2:
            raise InputFileError(f"{path}: no t_s column to give the frame rate; pass fps")
        (f0, t0), (f1, t1) = ts[0], ts[-1]
        fps = (f1 - f0) / (t1 - t0)
    pts = np.array([[table[f][k] for k in points_ids] for f in good], np.float64)
    return SkeletonSequence(points=pts, radii=np.zeros(pts.shape[:2]), frames=np.array(good, np.int64),
                            fps=float(fps), unit=unit, source=str(path))


def _fps_of(folder: Path, fps: float | None) -> float:
    if fps is not None:
        return float(fps)
    meta = folder / "cycle.json"
    if meta.is_file():
        try:
            value = json.loads(meta.read_text()).get("frame_rate_fps")
        except (OSError, ValueError, AttributeError):
            value = None
        if isinstance(value, (int, float)) and value > 0:
            return float(value)
    raise ConfigError(f"{folder}: no frame rate; pass --fps (or give the folder a cycle.json with frame_rate_fps)")


def load_sequence(source: str | os.PathLike, *, n_points: int = 30, head="left", fps: float | None = None,
                  limit: int | None = None) -> SkeletonSequence:
    """The skeleton sequence of an animal from a folder or a midline file.

    ``source`` may be a midline CSV (:func:`read_midlines`); a folder with ``masks/`` (or
    mask pictures in it); or a folder with ``frames/`` and ``background.png`` (the empty
    scene: the animal is what differs from it, :func:`zoopraxis.body.subtract_background`).

    Parameters
    ----------
    source : path-like
        The CSV file or the folder.
    n_points : int, keyword-only
        K, skeleton points per frame (not used for a midline file, whose points are kept).
    head : str or (x, y), keyword-only
        The first frame's head end.
    fps : float, keyword-only
        Frames per second; None: the folder's ``cycle.json`` ``frame_rate_fps`` or the CSV's
        ``t_s``.
    limit : int, keyword-only
        Read at most this many frames (the first ones).

    Returns
    -------
    SkeletonSequence

    Raises
    ------
    InputFileError
        ``source`` does not exist or holds neither masks nor frames with a background.
    ConfigError, MaskError
        No frame rate; fewer than 3 usable skeletons.
    """
    from zoopraxis.io import read_mask, read_picture

    src = Path(source)
    if src.is_file() and src.suffix.lower() == ".csv":
        seq = read_midlines(src, fps=fps)
        if limit:
            seq = SkeletonSequence(points=seq.points[:limit], radii=seq.radii[:limit], frames=seq.frames[:limit],
                                   fps=seq.fps, unit=seq.unit, source=seq.source)
        return seq
    if not src.is_dir():
        raise InputFileError(f"{src}: expected a folder of masks, of frames with background.png, or a midline .csv")
    if (src / "masks").is_dir() or (not (src / "frames").is_dir() and _pictures(src)):
        folder = src / "masks" if (src / "masks").is_dir() else src
        files = _pictures(folder)[:limit]
        if not files:
            raise InputFileError(f"{folder}: no mask pictures")
        masks = [read_mask(p) for p in files]
        kind = "masks"
    elif (src / "frames").is_dir():
        from zoopraxis.body import subtract_background

        bg_files = [p for p in src.iterdir() if p.stem == "background" and p.suffix.lower() in PICTURES]
        if not bg_files:
            raise InputFileError(f"{src}: frames/ without a background picture (background.png, the empty scene)")
        files = _pictures(src / "frames")[:limit]
        if not files:
            raise InputFileError(f"{src / 'frames'}: no frames")
        bg = read_picture(bg_files[0]).rgb
        masks = []
        for i, p in enumerate(files):
            try:
                masks.append(subtract_background(read_picture(p).rgb, bg, name=str(p)).mask)
            except MaskError:  # no animal in the frame (it has not come in yet)
                masks.append(None)
        kind = "frames"
    else:
        raise InputFileError(f"{src}: holds neither masks/ nor frames/ with background.png")
    numbers = [_frame_number(p, i) for i, p in enumerate(files)]
    return skeletons_from_masks(masks, n_points=n_points, head=head, frames=numbers, fps=_fps_of(src, fps),
                                source=f"{src} ({len(files)} {kind})")
