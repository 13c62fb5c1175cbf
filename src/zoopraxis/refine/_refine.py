"""Consistency refinement (Xu et al. section 4): pose, morphology and appearance of the
ordered snapshots made consistent, so that morphing between neighbours is smooth.

1. Outline points of the reference snapshot are carried along the motion path by chained
   correspondences (:func:`zoopraxis.shape.chain_outlines`).
2. Pose (4.1): an affine map per snapshot onto the reference's pose, fitted on the stable
   points (a region circled on the reference, or chosen from the data).
3. Morphology (4.2): each point's trajectory over the sequence regressed onto one cubic
   B-spline (:func:`zoopraxis.refine.regress`), and each snapshot warped by a thin-plate
   spline that sends its points onto the smoothed ones; pose and morphology are one warp, so
   every snapshot is resampled once.
4. Appearance (4.3): regions marked on the reference warped into every other snapshot and
   blended in (:func:`zoopraxis.refine.transfer`).

All refined snapshots share one canvas in the reference's picture coordinates (shifted by
``origin``), as morphing needs pictures of one size.

Conventions: points, polygons and origins are ``(x, y)`` float64 pixels; pictures RGBA
``uint8`` indexed ``[row, col]``; an affine map is ``(2, 3)`` acting on ``[x, y, 1]``.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.io import mask_box
from zoopraxis.refine._appearance import region_mask, transfer
from zoopraxis.refine._morphology import Regression, regress
from zoopraxis.refine._pose import (
    POSE_CHOICES,
    apply_affine,
    auto_stable,
    invert_affine,
    points_in_polygons,
    pose_affines,
)
from zoopraxis.shape import (
    ShapeContextConfig,
    build_shape,
    carry,
    chain_outlines,
    describe,
    mask_contour,
    outline_at,
    outline_map,
    snapshot_distance,
)
from zoopraxis.warp import ThinPlateSpline, frame_anchors, warp_image

#: A pose fit that scales a snapshot by more than this (or less than its inverse) is refused.
MAX_SCALE = 4.0


@dataclass(frozen=True)
class SnapshotCrop:
    """A snapshot cut out of its picture.

    Attributes
    ----------
    id : str
    rgba : (h, w, 4) uint8
        The cut-out; alpha is the silhouette.
    origin : (float, float)
        ``(x, y)`` of ``rgba[0, 0]`` in the source picture.
    """

    id: str
    rgba: np.ndarray
    origin: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class RefineConfig:
    """Settings of :func:`refine_sequence`.

    Attributes
    ----------
    n_points : int
        Outline points carried along the sequence.
    pose : {"auto", "affine", "similarity", "scale", "none"}
        The pose model. The paper's is affine, fitted on a stable region the user circles.
        ``"auto"`` takes per snapshot the richest of affine, similarity and uniform scale
        that neither stretches it more than 1.25 times in one direction than the other nor
        turns it more than 15 degrees (:func:`zoopraxis.refine.pose_affines`):
        correspondences between very different poses (a bird's wings up and down) are
        poor, and a rich model fitted to them shears or turns the snapshot.
    stable_fraction : float
        Without a stable region, the share of outline points taken as stable.
    morphology : bool
        Regress the trajectories (4.2); off, only the pose is normalised.
    control_points : int or None
        ``m`` of the B-spline; None is the paper's ``min(15, n / 2)`` (at least 4).
    feather : float
        Seam softness of the appearance transfer (Gaussian sigma, pixels).
    smoothing : float
        Thin-plate-spline smoothing of the warps (the chained points are noisy).
    margin : int
        Transparent pixels around the animals on the canvas.
    step : int
        Grid step of the dense warps.
    rotation_invariant : bool
        Shape contexts relative to the outline's tangent for the chained correspondences.
        Snapshots of different individuals are turned differently: on one real cut-out
        under 5 known affine maps (up to 11 degrees), the pose step brought the silhouettes
        back onto the reference with IoU 0.94-0.99 with it, 0.83-0.92 without.
    full_resolution : bool
        Draw the canvas at the scale of the largest snapshot, not the reference's, so no
        individual is enlarged from a smaller one when it is put back in its picture (in a
        herd at several depths the reference may be a far, small animal).
    """

    n_points: int = 100
    pose: str = "auto"
    stable_fraction: float = 0.4
    morphology: bool = True
    control_points: int | None = None
    feather: float = 4.0
    smoothing: float = 10.0
    margin: int = 8
    step: int = 8
    rotation_invariant: bool = True
    full_resolution: bool = True

    def __post_init__(self) -> None:
        if self.pose not in POSE_CHOICES:
            raise ConfigError(f"refine: pose must be one of {', '.join(POSE_CHOICES)}, got {self.pose!r}")
        if not 0 < self.stable_fraction <= 1:
            raise ConfigError(f"refine: stable_fraction must lie in (0, 1], got {self.stable_fraction}")
        if self.n_points < 8 or self.margin < 0 or self.step < 1 or self.feather < 0 or self.smoothing < 0:
            raise ConfigError("refine: expected n_points >= 8, margin >= 0, step >= 1, feather >= 0, smoothing >= 0")


@dataclass(frozen=True)
class Refined:
    """Refined snapshots on one canvas, in path order.

    Attributes
    ----------
    ids : tuple of str
    reference : int
        Index of the reference snapshot in ``ids``.
    origin : (float, float)
        Canvas pixel ``[0, 0]`` in the reference's picture coordinates ``(x, y)`` times
        ``scale``.
    scale : float
        Canvas pixels per pixel of the reference's picture (at least 1, see
        ``RefineConfig.full_resolution``).
    pictures : list of (H, W, 4) uint8
        The refined snapshots.
    affines : (n, 2, 3) float64
        Pose maps: each snapshot's picture coordinates onto the reference's.
    placements : (n, 2, 3) float64
        Each cut-out's pixel coordinates onto the canvas (its pose map, scaled and shifted), e.g. for
        ``cv2.warpAffine`` to show the pose-normalised snapshot before the morphology step.
    stable : (s,) intp
        The reference's outline points the pose was fitted on.
    stable_from : {"region", "auto"}
    pose : tuple of str
        The model each snapshot's pose map used (``"identity"`` for the reference).
    tracks : (n, k, 2) float64
        Every carried outline point on every snapshot after the pose step, canvas ``(x, y)``.
    regression : Regression
        The morphology step, over the path's snapshots (the first ``path``).
    points : (n, k, 2) float64
        Where the carried points are on the refined pictures: the regression's for the
        path, the posed ones for the branches.
    path : int
        How many of ``ids`` are the motion path (in order); the rest are branches.
    branches : dict
        ``{id: parent id}`` of the snapshots off the path.
    appearance : tuple of str
        Ids of the snapshots that received the reference's regions.
    seconds : dict
        Time per stage.
    """

    ids: tuple[str, ...]
    reference: int
    origin: tuple[float, float]
    scale: float
    pictures: list[np.ndarray]
    affines: np.ndarray
    placements: np.ndarray
    stable: np.ndarray
    stable_from: str
    pose: tuple[str, ...]
    tracks: np.ndarray
    regression: Regression
    points: np.ndarray
    path: int
    branches: dict = field(default_factory=dict)
    appearance: tuple[str, ...] = ()
    seconds: dict = field(default_factory=dict)

    def rest(self, k: int) -> np.ndarray:
        """Canvas to snapshot ``k``'s own picture: where that individual stands, at its own
        scale and orientation (the inverse of its pose map, after the canvas shift).

        Conventions: the map is ``(2, 3)`` acting on ``[x, y, 1]``, ``(x, y)`` float64 pixels.

        Parameters
        ----------
        k : int
            Index of the snapshot in :attr:`ids`.

        Returns
        -------
        (2, 3) float64
            Takes canvas ``(x, y)`` to ``(x, y)`` in snapshot ``k``'s source picture.

        Raises
        ------
        numpy.linalg.LinAlgError
            Its pose map is singular.
        """
        inv = invert_affine(self.affines[k])
        out = inv.copy()
        out[:, :2] = inv[:, :2] / self.scale
        out[:, 2] = inv[:, :2] @ (np.asarray(self.origin) / self.scale) + inv[:, 2]
        return out


def _canvas(snapshots: Sequence[SnapshotCrop], affines: np.ndarray, margin: int) -> tuple[np.ndarray, tuple[int, int]]:
    """Origin ``(x, y)`` and ``(rows, cols)`` of a canvas that holds every snapshot's opaque
    part after its pose map."""
    corners = []
    for s, a in zip(snapshots, affines):
        x0, y0, x1, y1 = mask_box(s.rgba[..., 3] > 0)
        box = np.array([[x0, y0], [x1, y0], [x0, y1], [x1, y1]], float)
        corners.append(apply_affine(a, box + np.asarray(s.origin)))
    pts = np.vstack(corners)
    lo = np.floor(pts.min(0)) - margin
    hi = np.ceil(pts.max(0)) + margin
    return lo, (int(hi[1] - lo[1]) + 1, int(hi[0] - lo[0]) + 1)


def _check_scale(affines: np.ndarray, ids: Sequence[str]) -> None:
    for a, sid in zip(affines, ids):
        sv = np.linalg.svd(a[:, :2], compute_uv=False)
        if not (sv[-1] > 1 / MAX_SCALE and sv[0] < MAX_SCALE):
            raise ConfigError(f"refine: the pose fit of snapshot {sid!r} scales it by {sv[0]:.2f} x {sv[-1]:.2f}; "
                              "its stable points do not match the reference's (mark a stable region of its "
                              "head and tail or back, or use pose 'similarity' or 'none')")


def refine_sequence(
    snapshots: Sequence[SnapshotCrop],
    *,
    reference: int = 0,
    stable: Sequence[np.ndarray] | None = None,
    appearance: Sequence[np.ndarray] | None = None,
    steps: Sequence[float] | None = None,
    branches: dict[int, int] | None = None,
    config: RefineConfig = RefineConfig(),
) -> Refined:
    """Make the ordered snapshots consistent in pose, morphology and appearance.

    Parameters
    ----------
    snapshots : sequence of SnapshotCrop
        In motion-path order; at least 2.
    reference : int
        The snapshot the others are made consistent with (the paper: the first).
    stable : sequence of (k, 2) polygons, optional
        The stable region, in the reference's picture coordinates; default: chosen from the data.
    appearance : sequence of (k, 2) polygons, optional
        Regions of the reference to transfer, in its picture coordinates; default: none.
    steps : sequence of float, optional
        Shape distances of neighbours on the path, which space the B-spline parameters;
        default: Eq. 1 distances of the outlines.
    branches : dict of int to int, optional
        Snapshots off the motion path (paper Fig. 12: they walk the spanning tree to it):
        ``{index: parent index}`` for the last entries of ``snapshots``, each parent earlier
        in the list. Their points are carried from their parent, their pose fitted the same
        way; the morphology step, a regression along the path, leaves them as posed.
    config : RefineConfig

    Raises
    ------
    ConfigError
        Fewer than 2 snapshots, a reference out of range, a stable region holding fewer
        than 3 outline points, or a pose fit that distorts a snapshot beyond ``MAX_SCALE``.
    MaskError
        A snapshot without a silhouette, named by its id.
    """
    n = len(snapshots)
    branches = dict(branches or {})
    n_path = n - len(branches)
    if n_path < 2:
        raise ConfigError(f"refine: expected at least 2 snapshots on the path, got {n_path}")
    if not 0 <= reference < n_path:
        raise ConfigError(f"refine: reference {reference} is not one of the {n_path} snapshots of the path")
    if sorted(branches) != list(range(n_path, n)) or any(not 0 <= p < k for k, p in branches.items()):
        raise ConfigError("refine: branches must be the last snapshots, each with a parent earlier in the list")
    ids = tuple(s.id for s in snapshots)
    clock = {"start": time.perf_counter()}

    def lap(name):
        now = time.perf_counter()
        clock[name] = now - clock.pop("last", clock["start"])
        clock["last"] = now

    outlines, pieces, descriptors = [], [], []
    for s in snapshots:
        contour = mask_contour(s.rgba[..., 3] > 127, n_points=config.n_points, border="keep",
                               one_animal=True, name=s.id)  # ordering refused two animals
        outlines.append(contour.xy + np.asarray(s.origin, dtype=np.float64))
        pieces.append(contour.piece)
        descriptors.append(describe(build_shape(contour),
                                    config=ShapeContextConfig(rotation_invariant=config.rotation_invariant)))
    if steps is None:
        steps = [snapshot_distance(a, b) for a, b in zip(descriptors[: n_path - 1], descriptors[1:n_path])]
    positions = np.vstack([chain_outlines(descriptors[:n_path], reference=reference), np.zeros((n - n_path, len(outlines[0])))])
    for k in range(n_path, n):
        positions[k] = carry(positions[branches[k]], outline_map(descriptors[branches[k]], descriptors[k]))
    tracks = np.stack([outline_at(xy, u, pieces=p) for xy, u, p in zip(outlines, positions, pieces)])  # picture coordinates
    lap("correspondences")

    model = config.pose
    if stable:
        chosen = np.flatnonzero(points_in_polygons(tracks[reference], stable))
        if len(chosen) < 3:
            raise ConfigError(f"refine: the stable region on snapshot {ids[reference]!r} holds {len(chosen)} "
                              "outline points; circle at least 3 points of its outline")
        stable_from = "region"
    else:
        chosen = auto_stable(tracks[:n_path], reference, fraction=config.stable_fraction,
                             model="similarity" if model == "auto" else model) \
            if model != "none" else np.arange(tracks.shape[1])
        stable_from = "auto"
    affines, used = pose_affines(tracks, reference, chosen, model=model, names=ids)
    _check_scale(affines, ids)
    scale = 1.0
    if config.full_resolution:
        scale = float(np.clip(max(1 / np.sqrt(abs(np.linalg.det(a[:, :2]))) for a in affines), 1.0, MAX_SCALE))
    frames = affines * scale  # snapshot picture to the canvas frame (before the shift)
    origin, shape = _canvas(snapshots, frames, config.margin)
    posed = np.stack([apply_affine(a, t) for a, t in zip(frames, tracks)]) - origin
    lap("pose")

    regression = regress(posed[:n_path], np.asarray(steps, dtype=np.float64),
                         control_points=config.control_points if config.morphology else 0)
    points = np.concatenate([regression.smoothed, posed[n_path:]])
    lap("morphology")

    anchors = frame_anchors(shape)
    pictures, placements = [], np.empty((n, 2, 3))
    for k, s in enumerate(snapshots):
        crop_origin = np.asarray(s.origin, dtype=np.float64)
        back = invert_affine(frames[k])
        sources = np.vstack([tracks[k], apply_affine(back, anchors + origin)]) - crop_origin
        warp = ThinPlateSpline.fit(np.vstack([points[k], anchors]), sources, smoothing=config.smoothing)
        pictures.append(warp_image(s.rgba, warp, out_shape=shape, step=config.step, check=False)[0])
        placements[k] = frames[k].copy()
        placements[k][:, 2] = apply_affine(frames[k], crop_origin) - origin
    lap("warps")

    changed: tuple[str, ...] = ()
    if appearance:
        region = region_mask(shape, [np.asarray(p, dtype=np.float64) * scale - origin for p in appearance])
        region *= pictures[reference][..., 3] > 127
        if region.any():
            for k in range(n):
                if k != reference:
                    pictures[k], _ = transfer(pictures[reference], pictures[k], region, points[reference],
                                              points[k], feather=config.feather, step=config.step)
            changed = tuple(i for k, i in enumerate(ids) if k != reference)
    lap("appearance")
    clock.pop("last", None)
    clock["total"] = time.perf_counter() - clock.pop("start")
    return Refined(ids, reference, (float(origin[0]), float(origin[1])), scale, pictures, affines, placements,
                   chosen, stable_from, used, posed, regression, points, n_path,
                   {ids[k]: ids[p] for k, p in branches.items()}, changed, clock)
