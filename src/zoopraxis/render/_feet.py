"""The feet of one pose (Xu et al. section 5, Fig. 7b): the lowest extremities of its
outline (:func:`find_feet`), a marked foot snapped to the silhouette's tip
(:func:`foot_tip`), and the matching of feet between neighbouring poses
(:func:`match_feet`). :class:`zoopraxis.render.AnchorTrack` plants them.

Conventions: points are ``(x, y)`` float64 pixels on the canvas of the refined snapshots,
y down; masks and pictures are indexed ``[row, col]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import find_peaks

from zoopraxis.errors import ConfigError


@dataclass(frozen=True)
class Feet:
    """The feet of one pose.

    Attributes
    ----------
    xy : (m, 2) float64
        Foot tips ``(x, y)``: the bottom of the silhouette near each foot's outline point.
    index : (m,) intp
        The nearest corresponding outline point of each foot (-1 without points).
    """

    xy: np.ndarray
    index: np.ndarray

    def __len__(self) -> int:
        return len(self.index)


def alpha_of(mask: np.ndarray, name: str) -> np.ndarray:
    mask = np.asarray(mask)
    if mask.ndim == 3 and mask.shape[2] == 4:
        return mask[..., 3] > 127
    if mask.ndim == 2:
        return mask > 0 if mask.dtype != bool else mask
    raise ConfigError(f"{name}: expected a (H, W) mask or an (H, W, 4) RGBA picture, got shape {mask.shape}")


def outline_points(points: np.ndarray, name: str, least: int = 3) -> np.ndarray:
    xy = np.asarray(points, dtype=np.float64)
    if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) < least:
        raise ConfigError(f"{name}: expected (k, 2) outline points (x, y) with k >= {least}, got shape {xy.shape}")
    if not np.isfinite(xy).all():
        raise ConfigError(f"{name}: the outline points hold NaN or infinity")
    return xy


def foot_tip(alpha: np.ndarray, xy: np.ndarray, *, snap: float = 5.0) -> np.ndarray:
    """The tip of the silhouette near each point: the lowest opaque row within ``snap``
    pixels of it, at the mean column of the opaque pixels in that row and the one above.

    Parameters
    ----------
    alpha : (H, W) bool
        The silhouette, indexed ``[row, col]``.
    xy : (m, 2) float
        Points ``(x, y)`` near the bottom of a foot.
    snap : float, keyword-only
        Half-size of the square searched around each point, pixels.

    Returns
    -------
    (m, 2) float64
        Tips ``(x, y)``; a point with no opaque pixel around it is returned as it is.
    """
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    h, w = alpha.shape
    out = xy.copy()
    r = int(np.ceil(snap))
    for i, (x, y) in enumerate(xy):
        c0, c1 = max(int(round(x)) - r, 0), min(int(round(x)) + r + 1, w)
        r0, r1 = max(int(round(y)) - r, 0), min(int(round(y)) + r + 1, h)
        if c1 <= c0 or r1 <= r0:
            continue
        win = alpha[r0:r1, c0:c1]
        rows = np.flatnonzero(win.any(1))
        if not len(rows):
            continue
        low = rows[-1]
        cols = np.flatnonzero(win[max(low - 1, 0) : low + 1].any(0))
        out[i] = (c0 + cols.mean(), r0 + low)
    return out


def find_feet(points: np.ndarray | None, mask: np.ndarray, *, n_feet: int = 4, reach: float = 0.35,
              prominence: float = 0.06, separation: float = 0.08, snap: float = 5.0, dense: int = 512,
              name: str = "pose") -> Feet:
    """The feet of one pose: the lowest extremities of its outline.

    A foot is a local maximum of y (a lowest point, y down) along the silhouette's closed
    outline, traced densely from the mask (``dense`` points): it must stand out below the
    outline on both sides by ``prominence`` times the silhouette's height (belly and chest
    bumps do not) and lie within ``reach`` times that height of the silhouette's bottom; the
    ``n_feet`` lowest are kept, no two closer than ``separation`` times the height (the
    toe and heel of one hoof are one foot; the lower is kept). Each tip is then moved onto the bottom of the silhouette
    around it (:func:`foot_tip`). The dense outline is used rather than ``points`` because
    the corresponding points of a refined sequence are carried from the reference and are
    often sparse on the legs.

    Parameters
    ----------
    points : (k, 2) float or None
        Corresponding outline points ``(x, y)`` of the pose (``PoseLibrary.points[id]``);
        each foot is given the index of the nearest one. None: indices are -1.
    mask : (H, W) bool or (H, W, 4) uint8
        The silhouette, or an RGBA picture whose alpha (> 127) is the silhouette, indexed
        ``[row, col]``, in the points' coordinates.
    n_feet : int, keyword-only
        At most this many feet (4 for quadrupeds, 2 for birds).
    reach : float, keyword-only
        Feet lie within this fraction of the silhouette's height above its lowest row.
    prominence : float, keyword-only
        How far a foot must stand out below the outline on either side, as a fraction of
        the silhouette's height (the peak prominence of :func:`scipy.signal.find_peaks`).
    separation : float, keyword-only
        Least distance between two feet, as a fraction of the silhouette's height.
    snap : float, keyword-only
        Search radius of the tip around the outline's extremity, pixels.
    dense : int, keyword-only
        Points of the traced outline (at least 32).
    name : str, keyword-only
        How errors name the pose.

    Returns
    -------
    Feet
        Sorted left to right (increasing x); possibly empty.

    Raises
    ------
    ConfigError
        Points not ``(k, 2)``, an empty silhouette, or options out of range.

    Examples
    --------
    >>> import numpy as np
    >>> mask = np.zeros((100, 120), bool)
    >>> mask[20:50, 10:110] = True          # a body
    >>> mask[50:90, 15:22] = mask[50:80, 95:102] = True   # two legs
    >>> feet = find_feet(None, mask)
    >>> feet.xy.tolist()
    [[18.0, 89.0], [98.0, 79.0]]
    """
    from zoopraxis.shape import mask_contour

    xy = None if points is None else outline_points(points, name, 1)
    alpha = alpha_of(mask, name)
    if not (isinstance(n_feet, (int, np.integer)) and n_feet >= 1):
        raise ConfigError(f"{name}: n_feet must be an integer >= 1, got {n_feet!r}")
    if not (0 < reach <= 1 and 0 <= prominence < 1 and 0 <= separation < 1 and snap >= 0 and dense >= 32):
        raise ConfigError(f"{name}: expected reach in (0, 1], prominence and separation in [0, 1), snap >= 0 and "
                          f"dense >= 32, got {reach}, {prominence}, {separation}, {snap}, {dense}")
    rows = np.flatnonzero(alpha.any(1))
    if not len(rows):
        raise ConfigError(f"{name}: the silhouette is empty; feet need an animal")
    height = float(rows[-1] - rows[0] + 1)
    outline = mask_contour(alpha, n_points=int(dense), border="keep", one_animal=True, name=name).xy
    k = len(outline)
    y = outline[:, 1]
    peaks, _ = find_peaks(np.concatenate([y, y, y]), prominence=max(prominence * height, 1e-9))
    peaks = peaks[(peaks >= k) & (peaks < 2 * k)] - k
    peaks = peaks[y[peaks] >= rows[-1] - reach * height]
    tips = foot_tip(alpha, outline[peaks[np.argsort(-y[peaks], kind="stable")]], snap=snap)
    kept: list[np.ndarray] = []
    for tip in tips[np.argsort(-tips[:, 1], kind="stable")]:  # lowest first
        if len(kept) < n_feet and all(np.linalg.norm(tip - t) > max(separation * height, 1.0) for t in kept):
            kept.append(tip)
    tips = np.array(kept).reshape(-1, 2)
    tips = tips[np.argsort(tips[:, 0], kind="stable")]
    if xy is None:
        index = np.full(len(tips), -1, np.intp)
    else:
        index = np.argmin(np.linalg.norm(tips[:, None, :] - xy[None, :, :], axis=2), axis=1).astype(np.intp) \
            if len(tips) else np.zeros(0, np.intp)
    return Feet(tips, index)


def match_feet(pred: np.ndarray, found: np.ndarray, radius: float) -> list[tuple[int, int]]:
    """Greedy one-to-one matches ``(i, j)`` of predicted to found positions within ``radius``."""
    if not len(pred) or not len(found):
        return []
    d = np.linalg.norm(pred[:, None, :] - found[None, :, :], axis=2)
    out, used_i, used_j = [], set(), set()
    for flat in np.argsort(d, axis=None, kind="stable"):
        i, j = divmod(int(flat), d.shape[1])
        if d[i, j] > radius:
            break
        if i not in used_i and j not in used_j:
            out.append((i, j))
            used_i.add(i)
            used_j.add(j)
    return out
