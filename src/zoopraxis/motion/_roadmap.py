"""A roadmap of body states and walks through it (Panagiotakis and Tziritas, section 2.3.1,
Eq. 1-6).

A state is the shape part of a body wave: C(u), u = 1..7, the kept Fourier coefficients of
the skeleton angles less the rotation (:mod:`zoopraxis.motion._wave`). The measured states
and their mirror images (Eq. 1: the same magnitudes, the phases negated) set, per
coefficient, the range of magnitudes; random states take a magnitude in that range and a
random phase (Eq. 2-5). Close states are joined (a probabilistic roadmap: each state to its
nearest neighbours), and a walk picks, among the current state's neighbours, the one of the
largest W(s) = E(s) / 2^n (Eq. 6; E(s) its edges, n how often it was visited), so unvisited,
well-connected states come first. In-between states interpolate the coefficients linearly.

Conventions: states are ``(c,)`` complex128 (C(1) .. C(c)); the distance between two states
is the RMS difference of their angle signals over the extended body, radians
(``sqrt(2 * sum |dC(u)|^2)``, Parseval).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from zoopraxis.errors import ConfigError
from zoopraxis.motion._wave import EXTENSION, angles_from_coefficients, skeleton_from_angles

#: Neighbours each state is joined to.
NEIGHBOURS = 8


def state_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """RMS difference of the angle signals of states ``a`` and ``b`` (broadcast), radians.

    Parameters
    ----------
    a, b : (..., c) complex array_like
        States C(1..c).

    Returns
    -------
    (...,) float64
    """
    d = np.asarray(a) - np.asarray(b)
    return np.sqrt(2.0 * np.sum(np.abs(d) ** 2, axis=-1))


def _as_real(states: np.ndarray) -> np.ndarray:
    s = np.asarray(states)
    return np.sqrt(2.0) * np.concatenate([s.real, s.imag], axis=-1)


def state_angles(states: np.ndarray, n: int, *, extension: float = EXTENSION) -> np.ndarray:
    """A(s) of states, with no rotation (the angles' mean over the extended body is 0).

    Parameters
    ----------
    states : (c,) or (T, c) complex array_like
        C(1..c).
    n : int
        K - 1, the angles to return.
    extension : float, keyword-only
        The periodic extension the states were measured with.

    Returns
    -------
    (n,) or (T, n) float64
        Radians, head first.
    """
    s = np.asarray(states, np.complex128)
    full = np.concatenate([np.zeros(s.shape[:-1] + (1,), np.complex128), s], axis=-1)
    return angles_from_coefficients(full, n, extension=extension)


def self_crossing(points: np.ndarray) -> bool | np.ndarray:
    """Whether a polyline crosses itself (two segments that are not neighbours intersect
    properly).

    Parameters
    ----------
    points : (K, 2) or (B, K, 2) array_like
        ``(x, y)`` points of one polyline or of a batch.

    Returns
    -------
    bool or (B,) bool
    """
    p = np.asarray(points, np.float64)
    one = p.ndim == 2
    p = p[None] if one else p
    a, b = p[:, :-1], p[:, 1:]
    n = a.shape[1]
    if n < 3:
        out = np.zeros(len(p), bool)
        return bool(out[0]) if one else out
    i, j = np.triu_indices(n, k=2)
    p1, p2, q1, q2 = a[:, i], b[:, i], a[:, j], b[:, j]

    def orient(u, v, w):
        return np.sign((v[..., 0] - u[..., 0]) * (w[..., 1] - u[..., 1]) - (v[..., 1] - u[..., 1]) * (w[..., 0] - u[..., 0]))

    hit = (orient(p1, p2, q1) * orient(p1, p2, q2) < 0) & (orient(q1, q2, p1) * orient(q1, q2, p2) < 0)
    out = hit.any(axis=1)
    return bool(out[0]) if one else out


@dataclass(frozen=True, eq=False)
class Roadmap:
    """States of a body and the edges between close ones.

    Attributes
    ----------
    states : (S, c) complex128
        Measured states (and their mirror images) first, then the random ones.
    measured : int
        How many of ``states`` were measured (with their mirrors).
    neighbours : tuple of (n_i,) int64
        Each state's neighbours (the edges, both ways).
    edges : (S,) int64
        E(s), each state's number of edges.
    rejected : int
        Random states drawn and thrown away (their body crossed itself or bent more than the
        measured ones).
    """

    states: np.ndarray
    measured: int
    neighbours: tuple[np.ndarray, ...]
    edges: np.ndarray
    rejected: int = 0

    def walk(self, n_states: int, *, start: int | None = None, seed: int = 0) -> np.ndarray:
        """A path of ``n_states`` states along the edges, each the neighbour of the largest
        W(s) = E(s) / 2^n(s) (Eq. 6), ties broken at random.

        Parameters
        ----------
        n_states : int
            The path's length (at least 1).
        start : int, keyword-only
            The first state; None: a measured state chosen at random.
        seed : int, keyword-only
            For the start and the ties.

        Returns
        -------
        (n_states,) int64
            Indices into :attr:`states`; consecutive ones are joined by an edge.
        """
        rng = np.random.default_rng(seed)
        visits = np.zeros(len(self.states), np.int64)
        cur = int(rng.integers(self.measured)) if start is None else int(start)
        path = [cur]
        visits[cur] += 1
        for _ in range(int(n_states) - 1):
            nb = self.neighbours[cur]
            w = self.edges[nb] / 2.0 ** visits[nb]
            best = nb[w >= w.max() * (1 - 1e-12)]
            cur = int(best[rng.integers(len(best))])
            path.append(cur)
            visits[cur] += 1
        return np.array(path, np.int64)


def state_ranges(measured: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """C_min(u) and C_max(u) (Eq. 2-3) over the measured states and their mirrors (Eq. 1).

    Parameters
    ----------
    measured : (T, c) complex array_like
        Measured states C(1..c).

    Returns
    -------
    lo, hi : (c,) float64
        The smallest and largest magnitude of each coefficient (a mirror has the same
        magnitude, so Eq. 1 does not change them).
    """
    mag = np.abs(np.asarray(measured))
    return mag.min(axis=0), mag.max(axis=0)


def build_roadmap(measured: np.ndarray, n_random: int = 1000, *, n_angles: int, neighbours: int = NEIGHBOURS,
                  extension: float = EXTENSION, max_bend: float | None = None, seed: int = 0,
                  max_tries: int = 20) -> Roadmap:
    """The roadmap of Eq. 1-5: the measured states, their mirrors, and ``n_random`` random
    states, each joined to its ``neighbours`` nearest (a k-d tree, :class:`scipy.spatial.cKDTree`).

    A random state whose body would cross itself or bend between two segments more than
    ``max_bend`` is drawn again (up to ``max_tries`` times the states asked for).

    Parameters
    ----------
    measured : (T, c) complex array_like
        Measured states C(1..c) (T >= 1).
    n_random : int, optional
        Random states to add.
    n_angles : int, keyword-only
        K - 1, the body's angles (to test the random bodies).
    neighbours : int, keyword-only
        k of the nearest-neighbour edges (made symmetric).
    extension : float, keyword-only
        The periodic extension the states were measured with.
    max_bend : float, keyword-only
        Largest turn between consecutive segments allowed in a random body (radians); None:
        1.25 times the largest measured.
    seed : int, keyword-only
        For the random states.
    max_tries : int, keyword-only
        Draws allowed per state asked for.

    Returns
    -------
    Roadmap

    Raises
    ------
    ConfigError
        No measured state, or too few random states survive the tests.
    """
    from scipy.spatial import cKDTree

    meas = np.asarray(measured, np.complex128)
    if meas.ndim != 2 or len(meas) < 1:
        raise ConfigError(f"states: expected (T, c) measured states, got shape {meas.shape}")
    nodes = np.concatenate([meas, np.conj(meas)])  # Eq. 1: the mirror images
    lo, hi = state_ranges(meas)
    if max_bend is None:
        bends = np.abs(np.diff(state_angles(meas, n_angles, extension=extension), axis=-1))
        max_bend = 1.25 * float(bends.max()) if bends.size else np.pi / 4
    rng = np.random.default_rng(seed)
    kept: list[np.ndarray] = []
    rejected = 0
    budget = max_tries * max(int(n_random), 1)
    while len(kept) < n_random and rejected < budget:
        want = 2 * (n_random - len(kept))
        mag = lo + rng.random((want, len(lo))) * (hi - lo)                 # Eq. 4
        cand = mag * np.exp(2j * np.pi * rng.random((want, len(lo))))       # Eq. 5
        ang = state_angles(cand, n_angles, extension=extension)
        ok = np.abs(np.diff(ang, axis=-1)).max(axis=-1) <= max_bend
        ok[ok] = ~self_crossing(skeleton_from_angles(ang[ok], 1.0))
        room = n_random - len(kept)
        good = np.flatnonzero(ok)[:room]
        kept.extend(cand[good])
        # the draws up to the last one kept, less those kept, were thrown away
        rejected += (int(good[-1]) + 1 if len(good) == room else want) - len(good)
    if len(kept) < n_random:
        raise ConfigError(f"roadmap: only {len(kept)} of {n_random} random states have a body that neither crosses "
                          f"itself nor bends more than {max_bend:.2f} rad")
    states = np.concatenate([nodes, np.array(kept, np.complex128).reshape(-1, meas.shape[1])])
    k = min(int(neighbours), len(states) - 1)
    if k < 1:
        raise ConfigError("roadmap: needs at least two states")
    _, idx = cKDTree(_as_real(states)).query(_as_real(states), k=k + 1)
    pairs = {(min(i, j), max(i, j)) for i, row in enumerate(idx) for j in row[1:] if j != i}
    nb: list[list[int]] = [[] for _ in range(len(states))]
    for i, j in pairs:
        nb[i].append(j)
        nb[j].append(i)
    neighbours_t = tuple(np.array(sorted(v), np.int64) for v in nb)
    return Roadmap(states=states, measured=len(nodes), neighbours=neighbours_t,
                   edges=np.array([len(v) for v in neighbours_t], np.int64), rejected=rejected)


def interpolate_path(states: np.ndarray, path: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """The states of a walk, with in-between states interpolated linearly so that no skeleton
    angle changes by more than ``step`` radians from one frame to the next.

    Parameters
    ----------
    states : (S, c) complex array_like
        The roadmap's states.
    path : (P,) int array_like
        A walk (:meth:`Roadmap.walk`).
    step : float
        The largest change of any angle per frame, radians (> 0). The change of A(s) between
        two states is at most ``2 * sum |dC(u)|`` (each coefficient contributes a sinusoid of
        twice its magnitude), so each leg of the walk gets that bound over ``step`` frames.

    Returns
    -------
    frames : (F, c) complex128
        One state per frame, the walk's states among them.
    reached : (P,) int64
        The frame at which each state of the walk is reached.
    """
    s = np.asarray(states, np.complex128)[np.asarray(path, np.int64)]
    if not step > 0:
        raise ConfigError(f"step: expected radians per frame > 0, got {step!r}")
    out = [s[:1]]
    reached = [0]
    for a, b in zip(s[:-1], s[1:]):
        m = max(1, int(np.ceil(2.0 * np.abs(b - a).sum() / step)))
        w = (np.arange(1, m + 1) / m)[:, None]
        out.append(a[None] * (1 - w) + b[None] * w)
        reached.append(reached[-1] + m)
    return np.concatenate(out), np.array(reached, np.int64)
