"""Pose consistency (Xu et al. section 4.1): affine maps that bring every snapshot onto the
reference's pose, fitted by least squares on stable outline points.

The user circles stable parts of the outline (a bird's head and tail, an elephant's head
and back) on the reference snapshot; those points, carried to every snapshot by chained
correspondences, decide each affine map. Without a region, the stable points are chosen
from the data: after a first fit on every point, the fraction of points whose positions
agree best with the reference across the whole sequence.

Conventions: points are ``(x, y)`` float64 pixels; an affine map is a ``(2, 3)`` matrix
``A`` acting as ``A @ [x, y, 1]``; polygons are ``(k, 2)`` ``(x, y)`` vertex arrays.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.path import Path as PolygonPath

from zoopraxis.errors import ConfigError

POSE_MODELS = ("affine", "similarity", "scale", "shift", "none")
#: What :func:`pose_affines` takes: the models, or ``"auto"``.
POSE_CHOICES = ("auto",) + POSE_MODELS


def apply_affine(a: np.ndarray, xy: np.ndarray) -> np.ndarray:
    """``a`` (2, 3) applied to ``(..., 2)`` points ``(x, y)``.

    Conventions: points are ``(x, y)`` float64 pixels; ``a`` acts on ``[x, y, 1]``.

    Parameters
    ----------
    a : (2, 3) array_like
        The affine map ``[[a, b, tx], [c, d, ty]]``.
    xy : (..., 2) array_like
        Points ``(x, y)``; any leading shape.

    Returns
    -------
    (..., 2) float64
        ``a @ [x, y, 1]`` for every point, in the shape of ``xy``.

    Examples
    --------
    >>> a = np.array([[2.0, 0.0, 1.0], [0.0, 2.0, -1.0]])
    >>> apply_affine(a, [[0.0, 0.0], [1.0, 2.0]])
    array([[ 1., -1.],
           [ 3.,  3.]])
    """
    xy = np.asarray(xy, dtype=np.float64)
    return xy @ a[:, :2].T + a[:, 2]


def invert_affine(a: np.ndarray) -> np.ndarray:
    """The inverse of an invertible ``(2, 3)`` affine map.

    Conventions: an affine map is ``(2, 3)`` acting on ``[x, y, 1]`` (``(x, y)`` pixels).

    Parameters
    ----------
    a : (2, 3) array_like
        The map; its linear part ``a[:, :2]`` must be invertible.

    Returns
    -------
    (2, 3) float64
        The map ``b`` with ``apply_affine(b, apply_affine(a, xy)) == xy``.

    Raises
    ------
    numpy.linalg.LinAlgError
        The linear part is singular.

    Examples
    --------
    >>> invert_affine(np.array([[2.0, 0.0, 1.0], [0.0, 2.0, -1.0]]))
    array([[ 0.5,  0. , -0.5],
           [ 0. ,  0.5,  0.5]])
    """
    lin = np.linalg.inv(a[:, :2])
    return np.hstack([lin, -(lin @ a[:, 2])[:, None]])


def fit_affine(src: np.ndarray, dst: np.ndarray, *, model: str = "affine", weights: np.ndarray | None = None,
               name: str = "pose") -> np.ndarray:
    """The least-squares map of ``src`` onto ``dst`` (both ``(k, 2)`` ``(x, y)``).

    ``model`` is ``"affine"`` (6 parameters, the paper's), ``"similarity"`` (rotation,
    uniform scale and shift, without reflection: Umeyama 1991), ``"scale"`` (uniform scale
    and shift, no turn), ``"shift"`` (the centroids brought together) or ``"none"``
    (identity).

    Conventions: points are ``(x, y)`` float64 pixels; the result is ``(2, 3)`` acting on
    ``[x, y, 1]``.

    Parameters
    ----------
    src, dst : (k, 2) array_like
        Corresponding points ``(x, y)``, row ``i`` of ``src`` onto row ``i`` of ``dst``.
    model : {"affine", "similarity", "scale", "shift", "none"}, keyword-only
        The family of maps fitted.
    weights : (k,) array_like, keyword-only
        Non-negative weight of each pair, not all zero (normalised to sum 1); None: equal.
    name : str, keyword-only
        How errors name the fit.

    Returns
    -------
    (2, 3) float64
        The map ``a`` minimising ``sum w_i |apply_affine(a, src_i) - dst_i|**2`` within the model.

    Raises
    ------
    ConfigError
        An unknown model, fewer than 3 points (but for ``"none"``), points on one line (for
        ``"affine"``), or coinciding points (for ``"scale"`` and ``"similarity"``).

    Examples
    --------
    >>> src = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    >>> fit_affine(src, src * 2, model="scale")
    array([[2., 0., 0.],
           [0., 2., 0.]])
    """
    src = np.asarray(src, dtype=np.float64)
    dst = np.asarray(dst, dtype=np.float64)
    if model not in POSE_MODELS:
        raise ConfigError(f"{name}: pose model must be one of {', '.join(POSE_MODELS)}, got {model!r}")
    if model == "none":
        return np.hstack([np.eye(2), np.zeros((2, 1))])
    if len(src) < 3:
        raise ConfigError(f"{name}: needs at least 3 stable points, got {len(src)}")
    w = np.ones(len(src)) if weights is None else np.asarray(weights, dtype=np.float64)
    w = w / w.sum()
    ms, md = w @ src, w @ dst
    cs, cd = src - ms, dst - md
    if model == "shift":
        lin = np.eye(2)
    elif model == "scale":
        var = float(w @ (cs**2).sum(1))
        if var <= 1e-12:
            raise ConfigError(f"{name}: the stable points coincide")
        lin = np.eye(2) * max(float(w @ (cs * cd).sum(1)) / var, 1e-6)
    elif model == "similarity":
        cov = (cd * w[:, None]).T @ cs
        u, sv, vt = np.linalg.svd(cov)
        d = np.diag([1.0, np.sign(np.linalg.det(u @ vt)) or 1.0])
        var = float(w @ (cs**2).sum(1))
        if var <= 1e-12:
            raise ConfigError(f"{name}: the stable points coincide")
        lin = (u @ d @ vt) * (np.trace(np.diag(sv) @ d) / var)
    else:
        gram = (cs * w[:, None]).T @ cs
        if np.linalg.svd(gram, compute_uv=False)[-1] <= 1e-9 * max(1.0, np.trace(gram)):
            raise ConfigError(f"{name}: the stable points lie on one line; circle a region that "
                              "spans the animal in two directions")
        lin = np.linalg.solve(gram, (cs * w[:, None]).T @ cd).T
    return np.hstack([lin, (md - lin @ ms)[:, None]])


def points_in_polygons(xy: np.ndarray, polygons: Sequence[np.ndarray]) -> np.ndarray:
    """``bool`` per point: inside any of the polygons."""
    xy = np.asarray(xy, dtype=np.float64)
    inside = np.zeros(len(xy), bool)
    for poly in polygons:
        inside |= PolygonPath(np.asarray(poly, dtype=np.float64)).contains_points(xy)
    return inside


def auto_stable(tracks: np.ndarray, reference: int, *, fraction: float = 0.4, model: str = "affine") -> np.ndarray:
    """Indices of the most stable tracked points.

    ``tracks`` is ``(snapshots, points, 2)``: each point's position on each snapshot. Every
    snapshot is fitted to the reference on all points, then the points are ranked by their
    mean distance from the reference position after the fit, and the best ``fraction`` kept.

    Parameters
    ----------
    tracks : (S, P, 2) float64
        Position ``(x, y)`` in pixels of each of ``P`` points on each of ``S`` snapshots.
    reference : int
        Index of the reference snapshot in ``tracks``.
    fraction : float, keyword-only
        Share of the points kept (at least 3 are).
    model : {"affine", "similarity", "scale", "shift", "none"}, keyword-only
        The model of the fits (as :func:`fit_affine`).

    Returns
    -------
    (m,) int
        Indices along the points' axis of ``tracks``, ascending; ``m = max(3, round(fraction * P))``.

    Raises
    ------
    ConfigError
        A fit fails (as :func:`fit_affine`).
    """
    ref = tracks[reference]
    residual = np.zeros(tracks.shape[1])
    for k, pts in enumerate(tracks):
        if k != reference:
            residual += np.linalg.norm(apply_affine(fit_affine(pts, ref, model=model), pts) - ref, axis=1)
    keep = max(3, int(round(fraction * tracks.shape[1])))
    return np.sort(np.argsort(residual, kind="stable")[:keep])


#: ``"auto"`` pose: a fit that stretches one direction more than this against the other, or
#: turns the snapshot by more than :data:`MAX_TURN_DEG` degrees, is taken for a fit to
#: mismatched points, and the next simpler model is tried.
MAX_ANISOTROPY = 1.25
MAX_TURN_DEG = 15.0
#: ... or changes its size more than this either way.
MAX_SIZE = 3.0


def anisotropy(a: np.ndarray) -> float:
    """Ratio of the largest to the smallest singular value of an affine map's linear part.

    Parameters
    ----------
    a : (2, 3) array_like
        An affine map acting on ``[x, y, 1]``.

    Returns
    -------
    float
        At least 1 (1 for a similarity); a singular map gives a very large value, not inf.

    Examples
    --------
    >>> anisotropy(np.array([[2.0, 0.0, 5.0], [0.0, 1.0, 0.0]]))
    2.0
    """
    sv = np.linalg.svd(a[:, :2], compute_uv=False)
    return float(sv[0] / max(sv[1], 1e-12))


def turn_deg(a: np.ndarray) -> float:
    """The rotation of an affine map's linear part, degrees (its polar decomposition's).

    Parameters
    ----------
    a : (2, 3) array_like
        An affine map acting on ``[x, y, 1]`` (``(x, y)`` pixels, y down).

    Returns
    -------
    float
        In [-180, 180]; positive turns +x toward +y (clockwise on the screen, y being down).

    Examples
    --------
    >>> turn_deg(np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0]]))
    90.0
    """
    u, _, vt = np.linalg.svd(a[:, :2])
    r = u @ vt
    return float(np.degrees(np.arctan2(r[1, 0], r[0, 0])))


def pose_affines(tracks: np.ndarray, reference: int, stable: np.ndarray, *, model: str = "affine",
                 names: Sequence[str] | None = None) -> tuple[np.ndarray, tuple[str, ...]]:
    """``(snapshots, 2, 3)`` affine maps taking each snapshot's picture coordinates onto the
    reference's, fitted on the ``stable`` tracked points (the reference's own is identity),
    and the model each one used.

    ``model="auto"`` tries an affine map, then a similarity, then a uniform scale, and keeps
    the first that stretches one direction at most :data:`MAX_ANISOTROPY` times the other,
    turns the snapshot by at most :data:`MAX_TURN_DEG` degrees and changes its size at most
    :data:`MAX_SIZE` times; failing all, the centroids are brought together (``"shift"``). On a flock of birds in
    different wing phases (a real illustration), the affine fits stretched some birds 2 to
    7 times more in one direction than the other and the similarities turned the last ones
    by 30 degrees, though every bird in the picture flies level: correspondences between
    very different poses are poor, and a rich model fits their errors.

    Conventions: points are ``(x, y)`` float64 pixels; each map is ``(2, 3)`` acting on
    ``[x, y, 1]``.

    Parameters
    ----------
    tracks : (S, P, 2) float64
        Position ``(x, y)`` of each tracked point on each snapshot.
    reference : int
        Index of the reference snapshot.
    stable : (m,) int or (P,) bool
        The stable points (as from :func:`auto_stable`), indexing ``tracks[k]``; at least 3.
    model : {"auto", "affine", "similarity", "scale", "shift", "none"}, keyword-only
        The model of the fits; ``"auto"`` as above.
    names : sequence of str, keyword-only
        The snapshots' ids, for error messages; None: their indices.

    Returns
    -------
    affines : (S, 2, 3) float64
        Each snapshot's map onto the reference.
    models : tuple of str
        The model each map used (``"identity"`` for the reference).

    Raises
    ------
    ConfigError
        A fit fails (as :func:`fit_affine`); with ``"auto"``, a model that cannot be fitted
        raises rather than falling back to the next.
    """
    out = np.empty((len(tracks), 2, 3))
    used = []
    for k, pts in enumerate(tracks):
        label = f"pose of {names[k]}" if names else f"pose of snapshot {k}"
        if k == reference:
            out[k], how = np.hstack([np.eye(2), np.zeros((2, 1))]), "identity"
        elif model == "auto":
            for how in ("affine", "similarity", "scale", "shift"):
                out[k] = fit_affine(pts[stable], tracks[reference][stable], model=how, name=label)
                size = np.sqrt(abs(np.linalg.det(out[k][:, :2])))
                if (anisotropy(out[k]) <= MAX_ANISOTROPY and abs(turn_deg(out[k])) <= MAX_TURN_DEG
                        and 1 / MAX_SIZE <= size <= MAX_SIZE):
                    break
        else:
            out[k], how = fit_affine(pts[stable], tracks[reference][stable], model=model, name=label), model
        used.append(how)
    return out, tuple(used)
