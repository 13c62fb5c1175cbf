"""The contents of ``project.json`` as typed values: snapshots, regions, the individuals'
motions, the animation's settings and the project (DESIGN.md contract). Reading and writing
them is :mod:`zoopraxis.io._project`.

Conventions: boxes and strokes are ``(x, y)`` pixels of the snapshot's source picture
(origin at the centre of the top-left pixel, y down); a box is ``[x0, y0, x1, y1]`` with
``x0 < x1`` and ``y0 < y1``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from pathlib import Path

from zoopraxis.errors import ConfigError

#: Version written by this release; older versions are upgraded on load.
SCHEMA_VERSION = 1
PROJECT_FILE = "project.json"
CYCLES = ("auto", "half", "full")
_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$")


def is_snapshot_id(text: str) -> bool:
    """Whether ``text`` can be a snapshot id (and so a mask's file stem): letters, digits,
    ``_``, ``.``, ``-``, at most 64, starting with a letter or digit.

    Parameters
    ----------
    text : str
        The candidate id.

    Returns
    -------
    bool
        True when ``text`` matches the pattern above.

    Examples
    --------
    >>> is_snapshot_id("horse-01"), is_snapshot_id("-x"), is_snapshot_id("a b")
    (True, False, False)
    """
    return bool(_ID.match(text))


@dataclass(frozen=True)
class SnapshotEntry:
    """One individual in a picture.

    Attributes
    ----------
    id : str
        Letters, digits, ``_``, ``.``, ``-``; at most 64; also the mask's file stem.
    image : str
        File name of its source picture in ``images/``.
    box : tuple of 4 float, or None
        ``(x0, y0, x1, y1)`` around the animal in the source picture.
    fg, bg : tuple of polylines
        Foreground / background strokes, each a tuple of ``(x, y)`` points (one point is a dot).
    brush : float
        Stroke radius in pixels.
    excluded : bool
        Occluded or unwanted: kept in the project, left out of the inference.
    one_animal : bool
        Its mask is one animal however its pieces lie (two large pieces far apart are
        otherwise refused as two animals in one mask).
    """

    id: str
    image: str
    box: tuple[float, float, float, float] | None = None
    fg: tuple[tuple[tuple[float, float], ...], ...] = ()
    bg: tuple[tuple[tuple[float, float], ...], ...] = ()
    brush: float = 4.0
    excluded: bool = False
    one_animal: bool = False

    @property
    def mask(self) -> str:
        """The mask file, relative to the project folder."""
        return f"masks/{self.id}.png"


@dataclass(frozen=True)
class Region:
    """Polygons marked on one snapshot (consistency refinement, paper sections 4.1 and 4.3).

    Attributes
    ----------
    snapshot : str
        The snapshot they are drawn on: the reference of the refinement.
    polygons : tuple of polygons
        Each a tuple of at least 3 ``(x, y)`` vertices in the snapshot's source picture;
        several disjoint polygons are allowed.
    """

    snapshot: str
    polygons: tuple[tuple[tuple[float, float], ...], ...]

    def to_json(self) -> dict:
        return {"snapshot": self.snapshot, "polygons": [[list(p) for p in poly] for poly in self.polygons]}


@dataclass(frozen=True)
class Motion:
    """How one individual moves (``animation.individuals.<id>``).

    Attributes
    ----------
    trajectory : tuple of (x, y), or None
        The path in its picture, as the user drew it (at least 2 points); None: in place.
    smooth : bool
        A spline through the points instead of the polyline.
    closed : bool
        The path is a loop.
    end : {"stop", "return", "wrap"}
        Past the end of an open path.
    speed : float
        Pixels per second along the path.
    offset : float
        Pixels along the path where the individual stands at the start.
    rate : float or None
        Motion cycles per second; None: the animation's.
    follow : bool
        Turn with the path's heading.
    anchor : bool
        Walkers: the feet on the ground stay planted and the distance travelled follows
        them (``speed`` is then unused; the stride and ``rate`` decide it).
    scale_end : float
        Size at the path's end against its start (an animal coming nearer grows).
    """

    trajectory: tuple[tuple[float, float], ...] | None = None
    smooth: bool = False
    closed: bool = False
    end: str = "stop"
    speed: float = 0.0
    offset: float = 0.0
    rate: float | None = None
    follow: bool = False
    anchor: bool = False
    scale_end: float = 1.0

    def to_json(self) -> dict:
        return {"trajectory": None if self.trajectory is None else [list(p) for p in self.trajectory],
                "smooth": self.smooth, "closed": self.closed, "end": self.end, "speed": self.speed,
                "offset": self.offset, "rate": self.rate, "follow": self.follow, "anchor": self.anchor,
                "scale_end": self.scale_end}


@dataclass(frozen=True)
class Animation:
    """Timing and render settings (``animation``); every key optional in ``project.json``.

    Attributes
    ----------
    fps, seconds : float
    rate : float
        Motion cycles per second of every individual without its own.
    blur : int
        Motion-blur samples per individual and frame (1: none).
    shutter : float
        Shutter interval as a fraction of the frame interval.
    coat : {"morph", "own"}
        ``"morph"``: every pose is a morph of the snapshots (the paper); ``"own"``: each
        animal's own picture warped into the poses' shapes, so each keeps its coat.
    dissolve : float
        Width of the cross-dissolve between neighbouring snapshots, in (0, 1]: 1 is the
        paper's linear one; the default 0.4 keeps each snapshot dominant for longer, so
        thin legs that do not overlap are not shown twice, half transparent.
    background : str or None
        A picture or a clip (GIF, MP4, WebP, APNG) in ``images/`` to animate over instead
        of the inpainted photograph (resized to the photograph's size; a clip plays on,
        over and over); None: inpaint.
    loop : bool
        Make the clip loop seamlessly: the render lengthens ``seconds`` to the first
        duration (up to 8 times as long) in which every individual plays whole cycles and
        comes round its trajectory a whole number of times.
    reverse : bool
        Play the motion cycle backwards: ordering finds the cycle, not which way it runs
        in time; set this when the animals move backwards. Individuals with anchored feet
        need not: their feet decide.
    individuals : dict of id to Motion
    """

    fps: float = 25.0
    seconds: float = 4.0
    rate: float = 1.0
    blur: int = 5
    shutter: float = 0.5
    coat: str = "morph"
    dissolve: float = 0.4
    background: str | None = None
    loop: bool = False
    reverse: bool = False
    individuals: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        return {"fps": self.fps, "seconds": self.seconds, "rate": self.rate, "blur": self.blur, "shutter": self.shutter,
                "coat": self.coat, "dissolve": self.dissolve, "background": self.background, "loop": self.loop, "reverse": self.reverse, "individuals": {k: v.to_json() for k, v in sorted(self.individuals.items())}}


ENDS = ("stop", "return", "wrap")


@dataclass(frozen=True)
class Project:
    """A project folder's ``project.json``.

    Attributes
    ----------
    root : Path
        The project folder.
    images : tuple of str
        Input pictures, file names in ``images/``.
    snapshots : tuple of SnapshotEntry
    cycle : {"auto", "half", "full"}
    seed : int
    auxiliary : dict
        ``{snapshot id: [{"label": str, "xy": [[x, y], ...]}, ...]}`` (paper Fig. 5).
    stable_region : Region or None
        Stable parts of the reference snapshot's outline (pose consistency); None: chosen
        from the data.
    appearance_regions : Region or None
        Parts of the reference whose appearance every other snapshot takes (appearance
        consistency); on the same snapshot as ``stable_region`` when both are given.
    animation : Animation
        Trajectories, timing and render settings.
    feet : dict
        Marked feet for foot anchoring: ``{snapshot id: ((x, y), ...)}`` in the snapshot's
        picture, the same number of feet for every snapshot, in the same order (e.g. front
        left, front right, hind left, hind right); empty: feet are found automatically.
    feet_pairs : tuple of (int, int)
        The diagonal pairs among the marked feet, by number (``((0, 3), (1, 2))`` for the
        order above); only they anchor. Empty: any two feet on the ground.
    max_border : float or None
        The largest share of a silhouette's outline that may lie on the picture's edge
        (:func:`zoopraxis.shape.mask_contour`); None: its default.
    """

    root: Path
    images: tuple[str, ...] = ()
    snapshots: tuple[SnapshotEntry, ...] = ()
    cycle: str = "auto"
    seed: int = 0
    auxiliary: dict = field(default_factory=dict)
    stable_region: Region | None = None
    appearance_regions: Region | None = None
    animation: Animation = field(default_factory=Animation)
    feet: dict = field(default_factory=dict)
    feet_pairs: tuple[tuple[int, int], ...] = ()
    max_border: float | None = None

    @property
    def file(self) -> Path:
        return self.root / PROJECT_FILE

    def snapshot(self, sid: str) -> SnapshotEntry:
        """The snapshot whose id is ``sid``.

        Parameters
        ----------
        sid : str
            A snapshot id.

        Returns
        -------
        SnapshotEntry
            The first entry of :attr:`snapshots` with that id.

        Raises
        ------
        ConfigError
            No snapshot has that id.
        """
        for s in self.snapshots:
            if s.id == sid:
                return s
        raise ConfigError(f"{self.file}: no snapshot {sid!r}")

    def with_snapshots(self, snapshots) -> "Project":
        """A copy of this project with other snapshots (this one is left as it is).

        Parameters
        ----------
        snapshots : iterable of SnapshotEntry
            The new snapshots, in order; they replace all of the old ones.

        Returns
        -------
        Project
            The same settings with ``snapshots`` as a tuple.
        """
        return replace(self, snapshots=tuple(snapshots))

    def to_json(self) -> dict:
        return {
            "schema_version": SCHEMA_VERSION,
            "images": list(self.images),
            "snapshots": [_snapshot_json(s) for s in self.snapshots],
            "cycle": self.cycle,
            "seed": self.seed,
            "auxiliary": self.auxiliary,
            "stable_region": None if self.stable_region is None else self.stable_region.to_json(),
            "appearance_regions": None if self.appearance_regions is None else self.appearance_regions.to_json(),
            "animation": self.animation.to_json(),
            "feet": {k: [list(p) for p in v] for k, v in sorted(self.feet.items())},
            "feet_pairs": [list(p) for p in self.feet_pairs],
            **({"max_border": self.max_border} if self.max_border is not None else {}),
        }


def _snapshot_json(s: SnapshotEntry) -> dict:
    return {
        "id": s.id,
        "image": s.image,
        "box": None if s.box is None else list(s.box),
        "fg": [[list(p) for p in line] for line in s.fg],
        "bg": [[list(p) for p in line] for line in s.bg],
        "brush": s.brush,
        "excluded": s.excluded,
        **({"one_animal": True} if s.one_animal else {}),
    }
