"""``zoopraxis synth``: motion learned from an image sequence and synthesised for as long as
wanted (Panagiotakis and Tziritas, section 2.3), written as an animated 3D model.

Kinds: ``snake`` (a land snake: the body wave of the sequence, the head-to-tail rule),
``water-snake`` (the plain roadmap motion), ``lizard`` (the land snake's body wave, smaller,
with four sprawling legs walking the default lateral-sequence gait), ``quadruped`` (a leg
gait on a straight line).
Every file is encoded before any is written, and each is written atomically.

Conventions: the written models are in metres, right-handed, +Y up, the animal on y = 0,
facing +X at the start, centred on the origin (:mod:`zoopraxis.motion._rig`).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from zoopraxis.errors import ConfigError

#: The kinds ``synth`` makes.
KINDS = ("snake", "water-snake", "lizard", "quadruped")
#: The animated formats, by suffix.
MOTION_SUFFIXES = (".glb", ".wrl")
#: The preview clip's frame rate at most (a GIF's frames are 1/100 s ticks; 25 fps plays evenly).
PREVIEW_FPS = 25.0
#: A typical body length per kind, metres (``--length``'s default).
LENGTHS = {"snake": 1.2, "water-snake": 0.8, "lizard": 0.3, "quadruped": 1.4}


@dataclass(frozen=True)
class Synthesis:
    """What :func:`synthesise` made.

    Attributes
    ----------
    motion : BodyMotion
        The synthesised skeleton points.
    rig : Rig
        Its skinned 3D body.
    files : tuple of Path
        The files written.
    """

    motion: object
    rig: object
    files: tuple[Path, ...]


def _suffix(path: Path) -> str:
    s = path.suffix.lower()
    if s not in MOTION_SUFFIXES:
        raise ConfigError(f"{path}: unknown animated model format {s or '(no suffix)'!r}; "
                          f"expected a file ending in {', '.join(MOTION_SUFFIXES)}")
    return s


def learn_motion(kind: str, source: str | os.PathLike, *, seconds: float, fps: float = 30.0, seed: int = 0,
                 length_m: float | None = None, n_points: int = 30, head="left", source_fps: float | None = None,
                 limit: int | None = None, n_states: int = 1000, gait_from: str | os.PathLike | None = None):
    """Learn the motion of ``kind`` from ``source`` and synthesise ``seconds`` of it.

    Parameters
    ----------
    kind : {"snake", "water-snake", "lizard", "quadruped"}
        What to synthesise.
    source : path-like
        For the snakes and the lizard (its body wave): a folder of masks, of frames with ``background.png``, or a midline
        CSV (:func:`zoopraxis.motion.load_sequence`). For a quadruped: a folder with
        ``masks/`` of a side view (the body is built from its middle mask), and
        ``badja_joints.json`` (the gait is measured there) if it has one, or one side-view mask
        picture (the default gait).
    seconds : float, keyword-only
        Duration of the synthesised motion (> 0).
    fps : float, keyword-only
        Frames per second of the result.
    seed : int, keyword-only
        For every random choice.
    length_m : float, keyword-only
        Body length in metres; None: :data:`LENGTHS`.
    n_points : int, keyword-only
        K, skeleton points per frame (masks and frames).
    head : str or (x, y), keyword-only
        The first frame's head end.
    source_fps : float, keyword-only
        The sequence's frame rate, where its folder does not say it.
    limit : int, keyword-only
        Read at most this many frames of the sequence.
    n_states : int, keyword-only
        Random states in the roadmap (snakes, the lizard's body).
    gait_from : path-like, keyword-only
        A quadruped's gait measured on another clip (a folder with ``frames/``, ``masks/``
        and ``badja_joints.json``), for a body from a single picture.

    Returns
    -------
    BodyMotion
    """
    if kind not in KINDS:
        raise ConfigError(f"kind: expected one of {', '.join(KINDS)}, got {kind!r}")
    length_m = LENGTHS[kind] if length_m is None else float(length_m)
    if not (np.isfinite(length_m) and length_m > 0):
        raise ConfigError(f"--length: expected metres > 0, got {length_m!r}")
    if kind in ("snake", "water-snake"):
        from zoopraxis.motion import learn_wave, load_sequence, wave_motion

        seq = load_sequence(source, n_points=n_points, head=head, fps=source_fps, limit=limit)
        model = learn_wave(seq)
        return wave_motion(model, seconds=seconds, fps=fps, kind=kind, length_m=length_m, seed=seed,
                           n_states=n_states, name=kind.replace("-", "_"))
    if kind == "lizard":
        from zoopraxis.motion import learn_wave, lizard_motion, load_sequence

        seq = load_sequence(source, n_points=n_points, head=head, fps=source_fps, limit=limit)
        return lizard_motion(learn_wave(seq), seconds=seconds, fps=fps, length_m=length_m, seed=seed,
                             n_states=n_states)
    from zoopraxis.project.quadruped import quadruped_from_folder

    return quadruped_from_folder(source, seconds=seconds, fps=fps, seed=seed, length_m=length_m, n_points=n_points,
                                 head=head, source_fps=source_fps, gait_from=gait_from)


def motion_report(motion, rig) -> dict:
    """The ``--json`` document: how the motion was made and its skeleton points per frame.

    Parameters
    ----------
    motion : BodyMotion
        The synthesised motion.
    rig : Rig
        Its 3D body.

    Returns
    -------
    dict
        ``info`` (:attr:`BodyMotion.info`), ``fps``, ``frames``, ``parts`` and, per part,
        ``points_m``: the world position of each skeleton point in every frame (metres, Y up,
        4 decimals).
    """
    parts = {}
    for i, name in enumerate(motion.names):
        j = np.flatnonzero(rig.joint_part == i)
        parts[name] = np.round(rig.positions[:, j], 4).tolist()
    return {"kind": motion.info.get("kind"), "fps": motion.fps, "frames": motion.n_frames,
            "seconds": round(motion.seconds, 4), "parts": list(motion.names), "info": motion.info,
            "points_m": parts}


def synthesise(kind: str, source: str | os.PathLike, out, *, seconds: float, json_out=None, preview=None,
               fps: float = 30.0, seed: int = 0, length_m: float | None = None, n_points: int = 30, head="left",
               source_fps: float | None = None, limit: int | None = None, n_states: int = 1000,
               gait_from: str | os.PathLike | None = None) -> Synthesis:
    """Learn, synthesise and write: the animated models, the JSON and the preview clip.

    Parameters
    ----------
    kind, source, seconds, fps, seed, length_m, n_points, head, source_fps, limit, n_states, gait_from
        As for :func:`learn_motion`.
    out : path-like or sequence of path-like
        Animated models: ``.glb`` (a skin with a joint per skeleton point) or ``.wrl`` (VRML
        2.0 coordinate interpolators).
    json_out : path-like, optional, keyword-only
        The states and skeleton points (:func:`motion_report`).
    preview : path-like, optional, keyword-only
        A clip of the motion (GIF, MP4, WebP, APNG: any suffix of
        :func:`zoopraxis.io.write_animation`).

    Returns
    -------
    Synthesis
    """
    from zoopraxis.export.gltf_skin import encode_skinned_glb
    from zoopraxis.export.vrml_anim import encode_animated_vrml
    from zoopraxis.io import atomic_write_bytes, atomic_write_json
    from zoopraxis.motion import rig as make_rig

    for flag, value in (("--seconds", seconds), ("--fps", fps)):
        if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
            raise ConfigError(f"{flag}: expected a number > 0, got {value!r}")
    if int(n_states) != n_states or n_states < 1:
        raise ConfigError(f"--states: expected a whole number >= 1, got {n_states!r}")
    if int(n_points) != n_points or n_points < 3:
        raise ConfigError(f"--points: expected a whole number >= 3, got {n_points!r}")
    outs = [Path(out)] if isinstance(out, (str, os.PathLike)) else [Path(p) for p in out]
    if not outs:
        raise ConfigError("--out: give at least one animated model (.glb or .wrl)")
    suffixes = [_suffix(p) for p in outs]
    if preview is not None:
        from zoopraxis.io import animation_format

        animation_format(Path(preview))  # refused before any work
    motion = learn_motion(kind, source, seconds=seconds, fps=fps, seed=seed, length_m=length_m, n_points=n_points,
                          head=head, source_fps=source_fps, limit=limit, n_states=n_states, gait_from=gait_from)
    rig = make_rig(motion)
    files: dict[Path, bytes] = {}
    for p, s in zip(outs, suffixes):
        files[p] = encode_skinned_glb(rig, info=motion.info) if s == ".glb" else encode_animated_vrml(rig)
    frames, clip_fps = None, min(fps, PREVIEW_FPS)
    if preview is not None:
        from zoopraxis.viz import motion_frames

        frames = motion_frames(rig, fps=clip_fps, view=motion.view)
    for p, data in files.items():
        atomic_write_bytes(p, data)
    written = list(files)
    if json_out is not None:
        atomic_write_json(Path(json_out), motion_report(motion, rig))
        written.append(Path(json_out))
    if frames is not None:
        from zoopraxis.io import write_animation

        write_animation(frames, preview, fps=clip_fps)
        written.append(Path(preview))
    return Synthesis(motion, rig, tuple(written))
