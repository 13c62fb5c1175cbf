"""Motion-cycle inference: snapshot graph, outliers, Eq. 2-5 energy, annealing, exact search,
baselines, spanning tree and motion sequences (Xu et al. 2008, section 3.2, Appendix A, and
section 5).

Conventions: nodes are indices into a snapshot distance matrix; snapshot names are strings.
"""

from zoopraxis.cycle._auto import CycleDecision, decide_cycle
from zoopraxis.cycle._baselines import random_order, shortest_path_order, spectral_order, tour_order
from zoopraxis.cycle._energy import Energy, path_energy
from zoopraxis.cycle._fill import FILL_FACTOR, fill_gaps
from zoopraxis.cycle._graph import extremal_pair, find_outliers
from zoopraxis.cycle._order import MotionCycle, OrderConfig, order_snapshots
from zoopraxis.cycle._search import (
    DEFAULT_SCHEDULE,
    EXACT_MAX_NODES,
    PAPER_SCHEDULE,
    AnnealSchedule,
    PathResult,
    anneal_path,
    exact_path,
)
from zoopraxis.cycle._tree import MotionSequence, motion_sequence, spanning_tree

__all__ = [
    "DEFAULT_SCHEDULE",
    "EXACT_MAX_NODES",
    "FILL_FACTOR",
    "PAPER_SCHEDULE",
    "AnnealSchedule",
    "CycleDecision",
    "Energy",
    "MotionCycle",
    "MotionSequence",
    "OrderConfig",
    "PathResult",
    "anneal_path",
    "decide_cycle",
    "exact_path",
    "extremal_pair",
    "fill_gaps",
    "find_outliers",
    "motion_sequence",
    "order_snapshots",
    "path_energy",
    "random_order",
    "shortest_path_order",
    "spanning_tree",
    "spectral_order",
    "tour_order",
]
