"""``zoopraxis render PROJECT``: the animation of a project's picture, written as clips.

Reads ``out/refined/`` (refining first when it is missing), ``out/motion.json`` and the
picture the reference snapshot comes from. Every refined individual of that picture plays
its motion sequence from where it stands, along its trajectory (the project's
``animation.individuals``; none: in place), over the picture with those animals removed
and the holes filled by exemplar-based inpainting (:func:`zoopraxis.render.inpaint`, copying
only from outside every snapshot of the picture, so no fur is copied into the grass) or
over the project's ``animation.background``, with motion blur; the clip is written in each
asked format (:func:`zoopraxis.io.write_animation`).

Conventions: points ``(x, y)`` float64 pixels; pictures indexed ``[row, col]``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from pathlib import Path

import cv2
import numpy as np

from zoopraxis.errors import ConfigError, InputFileError
from zoopraxis.io import Animation, RefinedFile, read_animation, read_motion, read_picture, write_animation
from zoopraxis.progress import notify
from zoopraxis.project.folder import ProjectFolder
from zoopraxis.refine import apply_affine
from zoopraxis.render import AnchorTrack, Backdrop, Individual, PoseLibrary, Trajectory, inpaint, render_frame

FORMATS = ("gif", "mp4", "webp", "apng", "png", "sheet")
SUFFIX = {"gif": ".gif", "mp4": ".mp4", "webp": ".webp", "apng": ".apng", "png": "", "sheet": "-sheet.png"}


@dataclass(frozen=True)
class RenderConfig:
    """Overrides of the project's ``animation`` settings (None: the project's), and the
    clip's size. ``seconds`` and ``rate`` (cycles a second) together decide whether the clip
    loops seamlessly: it does when ``seconds * rate`` is a whole number (and every
    trajectory comes round).

    Attributes
    ----------
    fps, seconds, rate, blur, shutter, loop : optional
        As :class:`zoopraxis.io.Animation`'s.
    size : (int, int) or None
        The frames resized to ``(width, height)``; None: the picture's size.
    """

    fps: float | None = None
    seconds: float | None = None
    rate: float | None = None
    blur: int | None = None
    shutter: float | None = None
    size: tuple[int, int] | None = None
    loop: bool | None = None

    def __post_init__(self) -> None:
        bad = [(k, v) for k, v in (("fps", self.fps), ("seconds", self.seconds)) if v is not None and not v > 0]
        bad += [("rate", self.rate)] if self.rate is not None and not self.rate >= 0 else []
        bad += [("blur", self.blur)] if self.blur is not None and self.blur < 1 else []
        if bad:
            raise ConfigError(f"render: {bad[0][0]} must be positive, got {bad[0][1]}")

    def over(self, animation: Animation) -> Animation:
        """The project's settings with these overrides.

        Parameters
        ----------
        animation : Animation
            The project's ``animation``.
        """
        pick = lambda mine, theirs: theirs if mine is None else mine  # noqa: E731
        return replace(animation, fps=pick(self.fps, animation.fps), seconds=pick(self.seconds, animation.seconds),
                       rate=pick(self.rate, animation.rate), blur=pick(self.blur, animation.blur),
                       shutter=pick(self.shutter, animation.shutter), loop=pick(self.loop, animation.loop))


def refined_library(root: str | os.PathLike | ProjectFolder, *, dissolve: float = 1.0) -> tuple[RefinedFile, PoseLibrary]:
    """``refined.json`` and the :class:`PoseLibrary` of ``out/refined/`` (refined first when
    missing).

    Parameters
    ----------
    root : path-like or ProjectFolder
        The project.
    dissolve : float, keyword-only
        The library's cross-dissolve width (the project's ``animation.dissolve``).

    Returns
    -------
    RefinedFile, PoseLibrary

    Raises
    ------
    InputFileError
        A ``refined.json`` that is not one of this release, a refined picture missing or
        without alpha.
    """
    folder = ProjectFolder.of(root)
    refined = folder.read_refined()
    if refined is None:
        from zoopraxis.project.refine import refine_project

        refine_project(folder)
        refined = folder.read_refined()
    pictures = {}
    for sid, e in refined.snapshots.items():
        rgba = read_picture(folder.refined_dir / e.file)
        if rgba.alpha is None:
            raise InputFileError(f"{folder.refined_dir / e.file}: a refined snapshot without alpha")
        pictures[sid] = rgba.rgba8()
    return refined, PoseLibrary(pictures, {sid: e.points for sid, e in refined.snapshots.items()}, dissolve=dissolve)


def anchor_track(library: PoseLibrary, loop: tuple[str, ...], cache: dict, *, feet: dict | None = None,
                 pairs=None) -> AnchorTrack:
    """The anchor track of a loop, computed once per distinct loop.

    Parameters
    ----------
    library : PoseLibrary
    loop : tuple of str
        The snapshots in the order played.
    cache : dict
        ``{loop: AnchorTrack}``, filled as tracks are made.
    feet : dict, optional, keyword-only
        The project's marked feet, canvas ``(x, y)`` by snapshot (:func:`marked_feet`).
    pairs : sequence of (int, int), optional, keyword-only
        The project's ``feet_pairs``.
    """
    if loop not in cache:
        marked = None if not feet else {s: feet[s] for s in loop}
        cache[loop] = AnchorTrack.from_library(library, loop, feet=marked, pairs=pairs or None)
    return cache[loop]


def marked_feet(project, refined: RefinedFile) -> dict:
    """The project's marked feet on the refinement canvas: the pose map of each snapshot
    into the reference's picture, times the canvas scale, less its origin.

    Parameters
    ----------
    project : Project
    refined : RefinedFile

    Returns
    -------
    dict
        ``{id: (k, 2) float64}`` canvas ``(x, y)``; empty when no feet are marked.

    Raises
    ------
    ConfigError
        Feet marked on some refined snapshots but not on all.
    """
    if not project.feet:
        return {}
    missing = sorted(set(refined.snapshots) - set(project.feet))
    if missing:
        raise ConfigError(f"{project.file}: feet: marked on some snapshots but not on {', '.join(missing)}; "
                          "mark every snapshot's feet, or none")
    origin = np.asarray(refined.origin, np.float64)
    return {sid: refined.scale * apply_affine(e.pose, project.feet[sid]) - origin for sid, e in refined.snapshots.items()}


def anchored_loop(library: PoseLibrary, loop: tuple[str, ...], path: Trajectory, offset: float,
                  placement: np.ndarray, cache: dict, **marked) -> tuple[tuple[str, ...], AnchorTrack]:
    """The loop played in the direction in which the planted feet push the animal forward
    along its trajectory, and its anchor track.

    The ordering cannot tell which way a cycle runs in time; for a walker the feet can: in
    the wrong direction its support feet move forward with respect to the body, and it
    would moonwalk. The loop is reversed (from the same first pose) when the track's
    heading, mapped into the picture, points against the trajectory. (On Muybridge's
    gallop this plays the plates against the order of the cut-outs' repository, whose
    animation order is not checked against the plates.)

    Parameters
    ----------
    library : PoseLibrary
    loop : tuple of str
    path : Trajectory
        The individual's trajectory, ``(x, y)`` pixels of the picture.
    offset : float
        Where along it the individual starts, pixels.
    placement : (2, 3) float64
        The canvas into the individual's picture (its ``rest`` map).
    cache : dict
        As :func:`anchor_track`'s.
    **marked
        ``feet`` and ``pairs`` of :func:`anchor_track`.

    Returns
    -------
    tuple of str, AnchorTrack
    """
    track = anchor_track(library, loop, cache, **marked)
    forward = placement[:, :2] @ track.heading
    along = path.position(offset + 1.0) - path.position(offset)
    if float(forward @ along) < 0 and len(loop) > 2:
        loop = played(loop, True)
        track = anchor_track(library, loop, cache, **marked)
    return loop, track


def played(loop: tuple[str, ...], reverse: bool) -> tuple[str, ...]:
    """The loop in the direction it is played: the ordering cannot tell which way a cycle
    runs in time, so the project may say ``animation.reverse``: from the same first pose,
    the rest reversed.

    Parameters
    ----------
    loop : tuple of str
    reverse : bool

    >>> played(("a", "b", "c"), True)
    ('a', 'c', 'b')
    """
    return (loop[0],) + tuple(reversed(loop[1:])) if reverse and len(loop) > 2 else loop


def background_of(rgb: np.ndarray, animated: list[np.ndarray], others: list[np.ndarray] = (), *, grow: int = 4,
                  method: str = "exemplar") -> np.ndarray:
    """The picture with the ``animated`` animals removed (each mask grown by ``grow``
    pixels) and the holes filled (:func:`zoopraxis.render.inpaint`), copying from neither
    them nor the ``others`` (animals that stay): RGB float32 in [0, 1].

    Parameters
    ----------
    rgb : (H, W, 3) float array
        The picture, ``[row, col]``.
    animated : sequence of (H, W) bool
        The masks of the animals that move away.
    others : sequence of (H, W) bool
        The masks of the animals that stay.
    grow : int, keyword-only
        Pixels each hole is grown by (the mask's soft edge).
    method : str, keyword-only
        The inpainting (:func:`zoopraxis.render.inpaint`).
    """
    kernel = np.ones((2 * grow + 1, 2 * grow + 1), np.uint8)

    def union(masks):
        out = np.zeros(rgb.shape[:2], np.uint8)
        for m in masks:
            out |= m.astype(np.uint8)
        return cv2.dilate(out, kernel).astype(bool) if grow > 0 else out.astype(bool)

    hole = union(animated)
    source = ~(hole | union(others))
    if not source.any():
        source = ~hole
    return inpaint(np.asarray(rgb, np.float32), hole, method=method, source=source).astype(np.float32)


@dataclass(frozen=True)
class Scene:
    """What a project's render needs: the background, the individuals, their poses and the
    timing (``animation`` with the overrides applied)."""

    background: np.ndarray
    individuals: list
    library: PoseLibrary
    animation: Animation
    root: Path
    background_fps: float = 0.0
    #: The still background made ready for frames once (:class:`zoopraxis.render.Backdrop`),
    #: with the array it was made from.
    _ready: dict = field(default_factory=dict, init=False, compare=False, repr=False)

    def backdrop(self, t: float) -> np.ndarray:
        """The background at time ``t`` (seconds): the picture, or the clip's frame (played
        on, looped).

        Parameters
        ----------
        t : float
        """
        if self.background.ndim == 3:
            return self.background
        return self.background[int(np.floor(t * self.background_fps + 1e-9)) % len(self.background)]

    def frame(self, t: float) -> np.ndarray:
        """The RGB ``uint8`` frame at time ``t``.

        Parameters
        ----------
        t : float
            Seconds from the clip's start.
        """
        a = self.animation
        backdrop = self.backdrop(t)
        if self.background.ndim == 3:  # a still picture: converted for every frame once
            made = self._ready.get("still")
            if made is None or made[0] is not self.background:
                made = self._ready["still"] = (self.background, Backdrop.of(self.background))
            backdrop = made[1]
        return render_frame(backdrop, self.individuals, self.library, t, fps=a.fps,
                            blur_samples=a.blur, shutter=a.shutter)

    def loop_seconds(self, seconds: float, *, longest: float = 8.0, tol: float = 1e-3) -> float:
        """The first duration from ``seconds`` (in whole frames, up to ``longest`` times as
        long) in which every individual plays whole cycles (its lead-in aside) and comes
        round a wrapping or closed trajectory (or there and back on a returning one) a whole
        number of times; ``seconds`` when there is none.

        Parameters
        ----------
        seconds : float
            The length asked for.
        longest : float, keyword-only
            How many times as long the loop may be.
        tol : float, keyword-only
            Relative tolerance of "whole".
        """
        fps = self.animation.fps
        periods = []
        for ind in self.individuals:
            if ind.rate > 0:
                periods.append(1.0 / ind.rate)
            path = ind.trajectory
            if path is None or path.length <= 0 or (ind.speed == 0 and ind.anchor is None):
                continue
            if not path.closed and path.end == "stop":
                continue  # it stops: nothing to come round
            speed = ind.speed if ind.anchor is None else ind.rate * ind.anchor.stride * ind.anchor.scale(ind.placement)
            lap = path.length * (2 if not path.closed and path.end == "return" else 1)
            if speed > 0:
                periods.append(lap / speed)
        start = max(1, int(round(seconds * fps)))
        for n in range(start, int(np.ceil(longest * seconds * fps)) + 1):
            s = n / fps
            if all(abs(s / p - round(s / p)) < tol * max(1.0, s / p) for p in periods):
                return s
        return seconds


def scene_individuals(folder: ProjectFolder, refined: RefinedFile, library: PoseLibrary, anim: Animation,
                      ids, *, own_rates: bool = True) -> list[Individual]:
    """The individuals ``ids`` as the render plays them: each one's motion sequence from
    ``out/motion.json`` (the loop in the direction its anchored feet push it along its
    trajectory), its rate (its own in ``anim.individuals`` when ``own_rates``, else
    ``anim.rate``), its trajectory and anchor track, and where it stands (its ``rest`` map).

    Conventions: trajectories ``(x, y)`` pixels of the picture.

    Parameters
    ----------
    folder : ProjectFolder
    refined : RefinedFile
    library : PoseLibrary
        The refined snapshots (:func:`refined_library`).
    anim : Animation
        The timing and the individuals' motions.
    ids : sequence of str
        The individuals.
    own_rates : bool, keyword-only
        Each individual at its own ``rate`` where it has one.
    """
    project = folder.project
    motion = read_motion(folder.motion_file)
    tracks: dict = {}
    feet = marked_feet(project, refined)
    individuals = []
    for sid in ids:
        seq = motion.sequences[sid]
        loop = played(tuple(s for s in seq.loop if s in library.pictures), anim.reverse)
        lead = tuple(s for s in seq.lead_in if s in library.pictures)
        m = anim.individuals.get(sid)
        path = None if m is None or m.trajectory is None else Trajectory.from_points(
            m.trajectory, smooth=m.smooth, closed=m.closed, end=m.end, name=f"{project.file}: animation.individuals.{sid}")
        rate = m.rate if m is not None and m.rate is not None and own_rates else anim.rate
        placement = refined.snapshots[sid].rest
        track = None
        if m is not None and m.anchor and path is not None:  # the feet say which way the cycle runs
            loop, track = anchored_loop(library, loop, path, m.offset, placement, tracks, feet=feet,
                                        pairs=project.feet_pairs)
        individuals.append(Individual(sid, loop=loop, lead_in=lead, rate=rate, trajectory=path,
                                      speed=0.0 if m is None else m.speed, offset=0.0 if m is None else m.offset,
                                      follow=False if m is None else m.follow, anchor=track, placement=placement,
                                      scale_end=1.0 if m is None else m.scale_end, coat=anim.coat))
    return individuals


def prepare_scene(root: str | os.PathLike | ProjectFolder, config: RenderConfig = RenderConfig()) -> Scene:
    """Everything :func:`render_project` renders from: the refined snapshots (refining
    first when they are missing), every individual of the reference's picture with its
    motion sequence, trajectory and anchor track, and the inpainted background.

    Parameters
    ----------
    root : path-like or ProjectFolder
        The project.
    config : RenderConfig
        Overrides of the project's ``animation`` settings.

    Returns
    -------
    Scene
        ``scene.frame(t)`` is the RGB ``uint8`` frame at ``t`` seconds.

    Raises
    ------
    InputFileError
        A broken project or refined folder.
    """
    folder = ProjectFolder.of(root)
    project = folder.project
    anim = config.over(project.animation)
    refined, library = refined_library(folder, dissolve=anim.dissolve)
    ref = project.snapshot(refined.reference)
    picture = folder.picture(ref.image)
    here = [sid for sid in refined.snapshots if project.snapshot(sid).image == ref.image]
    individuals = scene_individuals(folder, refined, library, anim, here, own_rates=config.rate is None)
    masks = {s.id: folder.mask(s.id) for s in project.snapshots if s.image == ref.image and folder.has_mask(s.id)}
    background_fps = 0.0
    if anim.background is not None:  # the user's own backdrop: a picture or a clip
        background, background_fps = backdrop_of(folder.image_file(anim.background), picture.shape[:2])
    else:
        background = background_of(picture, [masks[s] for s in here], [m for s, m in masks.items() if s not in here])
    return Scene(background, individuals, library, anim, folder.root, background_fps)


def backdrop_of(path: Path, shape: tuple[int, int]) -> tuple[np.ndarray, float]:
    """A picture, or the frames of a clip (GIF, MP4, WebP, APNG) and its frame rate, as RGB
    float32 in [0, 1] resized to ``shape``.

    Parameters
    ----------
    path : Path
        The file (``animation.background``).
    shape : (int, int)
        ``(rows, cols)`` of the picture animated.

    Returns
    -------
    ndarray, float
        ``(rows, cols, 3)`` for a picture (frame rate 0) or ``(n, rows, cols, 3)`` for a clip,
        and its frame rate.

    Raises
    ------
    InputFileError
        The file is missing or neither a picture nor a clip.
    """
    if not path.is_file():
        raise InputFileError(f"{path}: no such file (animation.background)")
    size = (int(shape[1]), int(shape[0]))
    if path.suffix.lower() in (".gif", ".mp4", ".webp", ".apng"):
        frames, fps = read_animation(path)
        if len(frames) > 1:
            clip = np.stack([cv2.resize(f[..., :3], size, interpolation=cv2.INTER_AREA) for f in frames])
            return clip.astype(np.float32) / 255.0, float(fps)
    picture = read_picture(path).rgb
    return cv2.resize(picture, size, interpolation=cv2.INTER_AREA).astype(np.float32), 0.0


def output_names(formats) -> set[str]:
    """The names :func:`render_project` writes in its folder for ``formats``: ``animation.gif``,
    ``frames`` (the PNG frames), ``animation-sheet.png`` and its ``animation-sheet.json``...

    Parameters
    ----------
    formats : sequence of str
        Of :data:`FORMATS`.
    """
    names = {f"animation{SUFFIX[f]}" if f != "png" else "frames" for f in formats}
    return names | ({"animation-sheet.json"} if "sheet" in formats else set())


def render_project(root: str | os.PathLike | ProjectFolder, formats=("gif", "mp4"), *, config: RenderConfig = RenderConfig(),
                   out: str | os.PathLike | None = None, progress=None, sizes: dict | None = None,
                   client=None) -> list[Path]:
    """Render a project's picture (:func:`prepare_scene`) and write
    ``out/animation.<format>`` for each format.

    Parameters
    ----------
    root : path-like or ProjectFolder
        The project (refined first when ``out/refined/`` is missing).
    formats : sequence of str
        Any of :data:`FORMATS`: ``gif``, ``mp4``, ``webp``, ``apng``, ``png`` (a folder of
        frames, ``out/frames``), ``sheet`` (a contact sheet of the frames).
    config : RenderConfig, keyword-only
        Overrides of the project's ``animation`` settings, and the frames' size.
    out : path-like or None, keyword-only
        The folder written (None: the project's ``out/``).
    progress : callable or None, keyword-only
        ``progress(done, total, message)`` after each frame is rendered, and once more for
        each format written (``total`` of ``total``; :mod:`zoopraxis.progress`).
    sizes : dict, optional, keyword-only
        A format's own ``(width, height)`` (e.g. a smaller GIF beside a full-size MP4); the
        frames are rendered once.
    client : distributed.Client or None, keyword-only
        Render the frames on a Dask cluster, split into runs of neighbouring frames
        (:func:`render_frames`); the clips are the same bytes as without.

    Returns
    -------
    list of Path
        The files (or the frame folder) written, one per format.

    Raises
    ------
    ConfigError
        An unknown format, bad settings.
    InputFileError
        A broken project or refined folder.
    """
    unknown = sorted(set(formats) - set(FORMATS))
    if unknown:
        raise ConfigError(f"render: unknown format {unknown[0]!r} (expected {', '.join(FORMATS)})")
    scene = prepare_scene(root, config)
    anim = scene.animation
    seconds = scene.loop_seconds(anim.seconds) if anim.loop else anim.seconds
    n = max(1, int(round(seconds * anim.fps)))
    frames = render_frames(scene, n, size=config.size, client=client, progress=progress)
    folder = Path(out) if out is not None else scene.root / "out"
    written = []
    for fmt in formats:
        path = folder / f"animation{SUFFIX[fmt]}" if fmt != "png" else folder / "frames"
        clip = frames
        if sizes and fmt in sizes:
            clip = [cv2.resize(f, tuple(sizes[fmt]), interpolation=cv2.INTER_AREA) for f in frames]
        written.append(write_animation(clip, path, fps=anim.fps, format=fmt))
        notify(progress, n, n, f"wrote {path.name}")
    return written


def _frames_between(scene: Scene, span: tuple[int, int, tuple[int, int] | None]) -> list[np.ndarray]:
    """Frames ``start`` to ``stop - 1`` of ``scene`` (a task of :func:`render_frames`)."""
    start, stop, size = span
    frames = []
    for k in range(start, stop):
        frame = scene.frame(k / scene.animation.fps)
        frames.append(frame if size is None else cv2.resize(frame, size, interpolation=cv2.INTER_AREA))
    return frames


def render_frames(scene: Scene, n: int, *, size: tuple[int, int] | None = None, client=None, progress=None,
                  runs_per_worker: int = 3) -> list[np.ndarray]:
    """The first ``n`` frames of ``scene`` (frame ``k`` at ``k / fps`` seconds), RGB ``uint8``
    ``[row, col]``.

    On a Dask cluster the clip is cut into runs of neighbouring frames, ``runs_per_worker``
    per worker, each a task; the scene is sent to every worker once and each worker keeps
    its in-betweens' morphs, so a pair of neighbouring snapshots is prepared once per
    worker, not once per frame. Every frame depends only on its time, so the frames are
    identical to the serial ones.

    Parameters
    ----------
    scene : Scene
        :func:`prepare_scene`'s.
    n : int
        How many frames.
    size : (int, int) or None, keyword-only
        Each frame resized to ``(width, height)``.
    client : distributed.Client or None, keyword-only
        None: every frame here, in order.
    progress : callable or None, keyword-only
        ``progress(done, total, message)``: after each frame (serial) or each run.
    runs_per_worker : int, keyword-only
        Runs per worker (more balance the load, fewer prepare fewer morphs twice).

    Returns
    -------
    list of (H, W, 3) uint8
    """
    from zoopraxis.cluster import map_ordered

    if client is None:
        frames = []
        for k in range(n):
            frames.extend(_frames_between(scene, (k, k + 1, size)))
            notify(progress, k + 1, n, f"frame {k + 1}")
        return frames
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    runs = max(1, min(n, workers * runs_per_worker))
    edges = np.linspace(0, n, runs + 1).round().astype(int)
    spans = [(int(a), int(b), size) for a, b in zip(edges[:-1], edges[1:]) if b > a]
    rendered = 0

    def describe(span, part) -> str:  # called as each run comes back, before the relay below
        nonlocal rendered
        rendered += len(part)
        return f"frames {span[0] + 1}-{span[1]}"

    relay = None if progress is None else (lambda _done, _total, message: notify(progress, rendered, n, message))
    parts = map_ordered(_frames_between, spans, client=client, broadcast=[scene], progress=relay, describe=describe)
    return [frame for part in parts for frame in part]

