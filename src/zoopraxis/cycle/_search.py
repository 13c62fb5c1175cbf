"""Finding the motion path: simulated annealing (Xu et al. Appendix A) and exact search.

Conventions: node indices into a distance matrix. An open path (half cycle) runs from
``a`` to ``b``; a closed path (full cycle) starts at ``a``, passes through ``b`` and closes
from its last node back to ``a``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from zoopraxis.cycle._energy import LAMBDA1, LAMBDA2, Energy, path_energy
from zoopraxis.errors import ConfigError

#: Largest graph (inlier nodes) the exact search accepts.
EXACT_MAX_NODES = 11


@dataclass(frozen=True)
class AnnealSchedule:
    """Cooling schedule: ``k`` proposals at each temperature, ``t *= factor`` until ``t <= limit``.

    ``k=None`` means ``max(200, 20 * n)`` for n nodes. ``restarts`` independent runs are made
    from different seeds; the search has converged when at least two reach the same best
    energy (one run, when ``restarts == 1``, is never called converged). ``polish`` ends
    each run with steepest descent over every move, so each restart stops at a local optimum
    of the whole move set, not just where the cooling left it.

    A schedule is a value that :class:`~zoopraxis.cycle.OrderConfig` holds (its
    ``schedule``), not a stage's settings of its own; its fields are written to
    ``motion.json`` under ``settings.schedule``.

    Parameters
    ----------
    t0 : float
        Starting temperature (the energy is of order 1: distances are normalised).
    k : int or None
        Proposals at each temperature (the paper's K); None: ``max(200, 20 * n)``.
    factor : float
        Cooling factor, in (0, 1).
    limit : float
        The last temperature, in (0, t0).
    restarts : int
        Independent runs, at least 1.
    polish : bool
        End each run with steepest descent over every move.

    Raises
    ------
    ConfigError
        A field out of range.
    """

    t0: float = 1.0
    k: int | None = None
    factor: float = 0.9
    limit: float = 1e-4
    restarts: int = 16
    polish: bool = True

    def __post_init__(self) -> None:
        if not (self.t0 > self.limit > 0 and 0 < self.factor < 1 and self.restarts >= 1):
            raise ConfigError(
                "schedule: expected t0 > limit > 0, 0 < factor < 1, restarts >= 1, got "
                f"t0={self.t0}, limit={self.limit}, factor={self.factor}, restarts={self.restarts}"
            )
        if self.k is not None and self.k < 1:
            raise ConfigError(f"schedule.k: expected at least 1 proposal per level, got {self.k}")

    def proposals_per_level(self, n: int) -> int:
        """Proposals at each temperature for a graph of ``n`` nodes.

        Parameters
        ----------
        n : int
            The number of nodes on the path being annealed.

        Returns
        -------
        int
            ``k`` when it is set, else ``max(200, 20 * n)``.

        Examples
        --------
        >>> AnnealSchedule().proposals_per_level(30), AnnealSchedule(k=50).proposals_per_level(30)
        (600, 50)
        """
        return self.k if self.k is not None else max(200, 20 * n)


#: The paper's schedule (Appendix A): T0 = 50,000, K = 500, factor 0.992, limit 0.01, and
#: nothing after it. With distances normalised by max D the energy is of order 1 and its
#: changes of order 0.01, so this schedule still ends warm (at T = 0.01 a worsening of 0.01
#: is accepted with probability 1/e); it is kept as the paper's, for comparison.
PAPER_SCHEDULE = AnnealSchedule(t0=50_000.0, k=500, factor=0.992, limit=0.01, restarts=2, polish=False)
#: The default: the same moves, cooled from a temperature on the scale of the energy, many
#: short restarts each ended by steepest descent (on 30 DAVIS elephant snapshots this finds
#: lower energies than 4 longer restarts, in about 0.12 s; T0 = 1 so that the first levels
#: still accept most moves).
DEFAULT_SCHEDULE = AnnealSchedule()


@dataclass(frozen=True)
class PathResult:
    """A motion path and how it was found.

    Attributes
    ----------
    path : tuple of int
        Node indices in motion order.
    closed : bool
        The path is a loop (full cycle).
    energy : Energy
        Eq. 5 terms of the path.
    converged : bool
        Exact search: always True. Annealing: at least two restarts reached this energy.
        Baselines (:func:`tour_order` and the others): True, a construction that ran to its
        end (not a minimum of Eq. 5).
    restarts_agreeing : int
        Annealing restarts that reached the best energy (exact search: 1).
    proposals : int
        Paths evaluated (annealing proposals or exhaustive candidates).
    """

    path: tuple[int, ...]
    closed: bool
    energy: Energy
    converged: bool
    restarts_agreeing: int
    proposals: int


def _prepare(distances, a, b, nodes, scale):
    d = np.asarray(distances, dtype=np.float64)
    n = d.shape[0]
    if nodes is None:
        nodes = np.arange(n)
    nodes = np.asarray(nodes, dtype=np.int64)
    if not (0 <= a < n and 0 <= b < n) or a == b:
        raise ConfigError(f"extremes: expected two distinct nodes in [0, {n}), got {a}, {b}")
    scale = float(d[np.ix_(np.union1d(nodes, [a, b]), np.union1d(nodes, [a, b]))].max()) if scale is None else scale
    if not scale > 0:
        raise ConfigError("distances: all zero between the path's candidate nodes")
    optional = np.array([v for v in nodes if v != a and v != b], dtype=np.int64)
    return np.ascontiguousarray(d / scale), optional, scale


def anneal_path(
    distances: np.ndarray,
    a: int,
    b: int,
    *,
    closed: bool,
    nodes: np.ndarray | None = None,
    schedule: AnnealSchedule = DEFAULT_SCHEDULE,
    seed: np.random.Generator | int | None = None,
    lambda1: float = LAMBDA1,
    lambda2: float = LAMBDA2,
    scale: float | None = None,
) -> PathResult:
    """Minimise Eq. 5 over paths by simulated annealing (Xu et al. Appendix A).

    Moves: insert an unused node, remove a node, replace a node with an unused one, swap two
    nodes, reverse a segment (2-opt), relocate a node. The extremes ``a`` and ``b`` never
    leave the path; an open path keeps them at its two ends. The length L is free (at least
    2 for an open path, 3 for a closed one).

    Parameters
    ----------
    distances : (n, n) array
        Snapshot distances.
    a, b : int
        The extremal nodes.
    closed : bool, keyword-only
        Search loops (full cycle) instead of open paths (half cycle).
    nodes : array of int, keyword-only
        Nodes the path may use (the inliers); default all.
    schedule : AnnealSchedule, keyword-only
        ``PAPER_SCHEDULE`` reproduces Appendix A.
    seed : Generator, int or None, keyword-only
        Seeds the restarts (``np.random.default_rng(seed)``); the same seed gives the same
        path.
    lambda1, lambda2 : float, keyword-only
        Weights of uniformity and distinction in Eq. 5 (paper: 2.5 and 0.5).
    scale : float, keyword-only
        Normalisation of the distances; default the largest distance among the nodes.

    Returns
    -------
    PathResult
        The best path of all restarts; ``converged`` says whether two of them agree.

    Raises
    ------
    ConfigError
        ``a`` and ``b`` not two distinct nodes, all distances zero, or too few nodes for a
        closed path (3).

    References
    ----------
    Xu et al. 2008, Appendix A.
    """
    from zoopraxis.cycle._kernels import anneal_kernel, polish_kernel  # numba comes with the first search

    dn, optional, scale = _prepare(distances, a, b, nodes, scale)
    pool = np.concatenate([[a, b], optional]).astype(np.int64)
    rng = np.random.default_rng(seed)
    k = schedule.proposals_per_level(len(optional) + 2)
    lmin = 3 if closed else 2
    if len(optional) + 2 < lmin:
        raise ConfigError(f"a closed path needs at least 3 nodes; only {len(optional) + 2} may be used")
    results = []
    proposals = 0
    for run_seed in rng.integers(0, 2**31 - 1, size=schedule.restarts):
        sub = np.random.default_rng(int(run_seed))
        # restarts begin from paths of every length, so that long and short optima are tried
        take = sub.permutation(optional)[: int(sub.integers(max(lmin - 2, 0), len(optional) + 1))]
        init = np.concatenate([[a], take, [b]]).astype(np.int64)
        best_path, best, props, _, _ = anneal_kernel(
            dn, optional, a, b, closed, init, lmin, schedule.t0, k, schedule.factor,
            schedule.limit, lambda1, lambda2, int(run_seed),
        )
        if schedule.polish:
            best_path, best = polish_kernel(dn, best_path, pool, b, closed, lmin, lambda1, lambda2)
        proposals += int(props)
        results.append((float(best), tuple(int(v) for v in best_path)))
    best_e = min(e for e, _ in results)
    agree = sum(1 for e, _ in results if e <= best_e + 1e-9 * max(1.0, abs(best_e)))
    path = min(results)[1]
    return PathResult(
        path=path,
        closed=closed,
        energy=path_energy(distances, path, closed=closed, lambda1=lambda1, lambda2=lambda2, scale=scale),
        converged=agree >= 2,
        restarts_agreeing=agree,
        proposals=proposals,
    )


def exact_path(
    distances: np.ndarray,
    a: int,
    b: int,
    *,
    closed: bool,
    nodes: np.ndarray | None = None,
    lambda1: float = LAMBDA1,
    lambda2: float = LAMBDA2,
    scale: float | None = None,
) -> PathResult:
    """The minimum of Eq. 5 over every path, by exhaustive search (at most 11 nodes).

    Same problem and arguments as :func:`anneal_path`; used to check the annealing.

    Parameters
    ----------
    distances, a, b, closed, lambda1, lambda2, scale
        As for :func:`anneal_path`.
    nodes : array of int, keyword-only
        Nodes the path may use (the inliers); default all; at most
        :data:`EXACT_MAX_NODES` with ``a`` and ``b``.

    Returns
    -------
    PathResult
        The minimum (``converged`` is True; ``proposals`` counts every candidate path).

    Raises
    ------
    ConfigError
        More than :data:`EXACT_MAX_NODES` nodes, or the errors of :func:`anneal_path`.
    """
    from zoopraxis.cycle._kernels import exact_kernel

    dn, optional, scale = _prepare(distances, a, b, nodes, scale)
    if len(optional) + 2 > EXACT_MAX_NODES:
        raise ConfigError(
            f"exact search: at most {EXACT_MAX_NODES} nodes, got {len(optional) + 2}; use anneal_path"
        )
    best_path, _ = exact_kernel(dn, optional, a, b, closed, 3 if closed else 2, lambda1, lambda2)
    path = tuple(int(v) for v in best_path)
    m = len(optional)
    count = int(sum(np.prod(np.arange(m + closed - j + 1, m + closed + 1)) for j in range(m + closed + 1)))
    return PathResult(
        path=path,
        closed=closed,
        energy=path_energy(distances, path, closed=closed, lambda1=lambda1, lambda2=lambda2, scale=scale),
        converged=True,
        restarts_agreeing=1,
        proposals=count,
    )
