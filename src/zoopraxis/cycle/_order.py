"""Ordering snapshots into a motion cycle: the whole of Xu et al. section 3.2 in one call.

Conventions: snapshots are named by string ids; the distance matrix rows follow ``ids``.
"""

from __future__ import annotations

import dataclasses
import secrets
from dataclasses import dataclass, field

import numpy as np

from zoopraxis.cycle._auto import CycleDecision, decide_cycle
from zoopraxis.cycle._energy import LAMBDA1, LAMBDA2, Energy, path_energy
from zoopraxis.cycle._fill import fill_gaps
from zoopraxis.cycle._graph import check_distances, extremal_pair, find_outliers
from zoopraxis.cycle._search import DEFAULT_SCHEDULE, AnnealSchedule, anneal_path
from zoopraxis.cycle._tree import motion_sequence, spanning_tree
from zoopraxis.errors import ConfigError, SnapshotSetError

CYCLES = ("auto", "half", "full")


@dataclass(frozen=True)
class OrderConfig:
    """Settings of the ordering stage.

    Attributes
    ----------
    cycle : {"auto", "half", "full"}
        ``"auto"`` decides from the data (see :func:`decide_cycle`).
    lambda1, lambda2 : float
        Weights of uniformity and distinction in Eq. 5 (paper: 2.5 and 0.5).
    outlier_c : float
        Outlier threshold ``mu + c * sigma`` (paper: 2.0).
    schedule : AnnealSchedule
        Annealing schedule; ``PAPER_SCHEDULE`` is Appendix A's.
    fill : bool
        Put back snapshots the Eq. 5 path misses (see :func:`fill_gaps`); off for the
        paper's path alone.
    """

    cycle: str = "auto"
    lambda1: float = LAMBDA1
    lambda2: float = LAMBDA2
    outlier_c: float = 2.0
    schedule: AnnealSchedule = field(default_factory=lambda: DEFAULT_SCHEDULE)
    fill: bool = True

    def __post_init__(self) -> None:
        if self.cycle not in CYCLES:
            raise ConfigError(f"cycle: expected one of {', '.join(CYCLES)}, got {self.cycle!r}")
        if self.lambda1 < 0 or self.lambda2 < 0 or self.outlier_c <= 0:
            raise ConfigError(
                f"order config: expected lambda1, lambda2 >= 0 and outlier_c > 0, got "
                f"{self.lambda1}, {self.lambda2}, {self.outlier_c}"
            )


@dataclass(frozen=True)
class MotionCycle:
    """The inferred motion cycle of a set of snapshots.

    Attributes
    ----------
    ids : tuple of str
        Every snapshot, in the order of the distance matrix.
    distances : (n, n) float64
        Snapshot distances (Eq. 1).
    cycle : {"half", "full"}
        The cycle type used.
    decision : CycleDecision or None
        How ``"auto"`` decided (None when the user chose).
    order : tuple of str
        Snapshots on the motion path, in motion order (a full cycle closes from the last
        back to the first).
    outliers : tuple of str
        Snapshots set aside as outliers (section 3.2).
    extremes : tuple of str
        The two most distant inliers.
    energy : Energy
        Eq. 5 terms of the final path.
    converged : bool
        The annealing restarts agreed on the optimum of Eq. 5.
    filled : tuple of str
        Snapshots put back into the annealed path by gap filling.
    settings : dict
        The resolved settings that produced the result (written to ``motion.json``).
    seed : int
        The seed of the annealing (the one drawn when none was given).
    parent : dict
        Spanning tree: ``parent[id]`` for every snapshot off the motion path.
    """

    ids: tuple[str, ...]
    distances: np.ndarray
    cycle: str
    decision: CycleDecision | None
    order: tuple[str, ...]
    outliers: tuple[str, ...]
    extremes: tuple[str, str]
    energy: Energy
    converged: bool
    seed: int
    parent: dict[str, str]
    filled: tuple[str, ...] = ()
    settings: dict = field(default_factory=dict)

    @property
    def closed(self) -> bool:
        """The cycle is full (the path is a loop)."""
        return self.cycle == "full"

    def sequence(self, snapshot: str) -> tuple[tuple[str, ...], tuple[str, ...]]:
        """``(lead_in, loop)`` of one individual: see :class:`MotionSequence`.

        Parameters
        ----------
        snapshot : str
            The id of the individual's own snapshot, one of :attr:`ids` (on the path, an
            outlier, or off the path on the spanning tree).

        Returns
        -------
        lead_in, loop : tuple of str
            Snapshot ids: ``lead_in`` played once from the individual's snapshot to the path
            (empty when it is on the path), then ``loop`` over and over.

        Raises
        ------
        ConfigError
            ``snapshot`` is not one of :attr:`ids`.
        """
        index = {s: i for i, s in enumerate(self.ids)}
        if snapshot not in index:
            raise ConfigError(f"snapshot: {snapshot!r} is not one of the ordered snapshots")
        parent = {index[c]: index[p] for c, p in self.parent.items()}
        seq = motion_sequence(index[snapshot], [index[s] for s in self.order], parent,
                              closed=self.closed)
        return tuple(self.ids[i] for i in seq.lead_in), tuple(self.ids[i] for i in seq.loop)

    def to_json(self) -> dict:
        """The ``motion.json`` document (DESIGN.md contract, plus tree and sequences)."""
        out = {
            "cycle": self.cycle,
            "order": list(self.order),
            "outliers": list(self.outliers),
            "extremes": list(self.extremes),
            "energy": {k: round(v, 6) for k, v in self.energy.to_dict().items()},
            "converged": bool(self.converged),
            "filled": list(self.filled),
            "settings": dict(sorted(self.settings.items())),
            "seed": int(self.seed),
            "snapshots": list(self.ids),
            "tree": dict(sorted(self.parent.items())),
            "sequences": {
                s: dict(zip(("lead_in", "loop"), map(list, self.sequence(s)))) for s in self.ids
            },
        }
        if self.decision is not None:
            out["cycle_decision"] = {
                "confidence": round(self.decision.confidence, 4),
                "statistic": round(self.decision.statistic, 6),
                "method": "closed tour / open path ratio",
            }
        return out


def order_snapshots(
    distances: np.ndarray,
    ids=None,
    *,
    config: OrderConfig = OrderConfig(),
    seed: int | None = None,
) -> MotionCycle:
    """Find the motion path through a snapshot graph (Xu et al. section 3.2).

    Steps: outliers (nearest distance above ``mu + c sigma``) are set aside; the two most
    distant inliers are the extremes; half or full is decided (``cycle="auto"``) or taken
    from the config; Eq. 5 is minimised by annealing over open paths between the extremes
    (half) or loops through both (full); snapshots the path misses are put back
    (``config.fill``); a spanning tree joins every other snapshot, the outliers last.

    Parameters
    ----------
    distances : (n, n) array
        Snapshot distances (Eq. 1), n >= 3.
    ids : sequence of str, optional
        Names of the snapshots (default ``"0"``, ``"1"``, ...).
    config : OrderConfig, keyword-only
        The stage's settings.
    seed : int or None, keyword-only
        Seeds the annealing; None draws one, which is recorded in the result.

    Returns
    -------
    MotionCycle
        The path, outliers, extremes, tree and energy, named by ``ids``.

    Raises
    ------
    SnapshotSetError
        Fewer than 3 snapshots, or all identical.
    ConfigError
        ``distances`` not a square symmetric matrix with a zero diagonal, or ``ids`` not
        one distinct name per row.
    """
    d = check_distances(distances)
    n = d.shape[0]
    ids = tuple(str(i) for i in range(n)) if ids is None else tuple(str(s) for s in ids)
    if len(ids) != n or len(set(ids)) != n:
        raise ConfigError(f"ids: expected {n} distinct names, got {len(ids)} ({len(set(ids))} distinct)")
    if d.max() <= 0:
        raise SnapshotSetError("all snapshots are identical (every distance is 0); "
                               "a motion needs different poses")
    if seed is None:
        seed = secrets.randbelow(2**31)
    outlier = find_outliers(d, c=config.outlier_c)
    if np.count_nonzero(~outlier) < 3:
        raise SnapshotSetError(
            f"only {np.count_nonzero(~outlier)} snapshots remain after removing outliers; "
            "expected at least 3"
        )
    nodes = np.flatnonzero(~outlier)
    a, b = extremal_pair(d, inliers=~outlier)
    decision = None
    cycle = config.cycle
    if cycle == "auto":
        decision = decide_cycle(d, a, b, nodes=nodes)
        cycle = decision.cycle
    scale = float(d[np.ix_(nodes, nodes)].max())
    result = anneal_path(
        d, a, b, closed=cycle == "full", nodes=nodes, schedule=config.schedule, seed=seed,
        lambda1=config.lambda1, lambda2=config.lambda2, scale=scale,
    )
    path = list(result.path)
    energy = result.energy
    if config.fill:
        path = fill_gaps(d, path, nodes, closed=cycle == "full")
        energy = path_energy(d, path, closed=cycle == "full", lambda1=config.lambda1,
                             lambda2=config.lambda2, scale=scale)
    filled = tuple(ids[i] for i in path if i not in result.path)
    parent = spanning_tree(d, path, nodes=nodes)
    parent.update(spanning_tree(d, path + list(parent)))
    return MotionCycle(
        ids=ids,
        distances=d,
        cycle=cycle,
        decision=decision,
        order=tuple(ids[i] for i in path),
        outliers=tuple(ids[i] for i in np.flatnonzero(outlier)),
        extremes=(ids[a], ids[b]),
        energy=energy,
        converged=result.converged,
        seed=int(seed),
        parent={ids[c]: ids[p] for c, p in parent.items()},
        filled=filled,
        settings={
            "cycle": config.cycle, "lambda1": config.lambda1, "lambda2": config.lambda2,
            "outlier_c": config.outlier_c, "fill": config.fill,
            "schedule": dataclasses.asdict(config.schedule),
        },
    )
