"""Spanning tree grown from the motion path, and the motion sequence of every individual.

Xu et al. section 5 (Fig. 7a, Fig. 12): the tree starts as the motion path; the remaining
node nearest to the tree is attached to its nearest tree node, again and again (Prim's rule
from the path). An individual off the path first walks through the tree to the path, then
traverses it back and forth (half cycle) or around (full cycle).

Conventions: node indices into the distance matrix.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def spanning_tree(distances: np.ndarray, path, *, nodes=None) -> dict[int, int]:
    """Attach every node of ``nodes`` (default all) to the tree grown from ``path``.

    Parameters
    ----------
    distances : (n, n) array
        Snapshot distances (Eq. 1).
    path : sequence of int
        The motion path: the tree starts as it.
    nodes : sequence of int, keyword-only
        Nodes to attach; default all.

    Returns
    -------
    dict
        ``parent[v]`` for every node not on the path: the tree node it was attached to.
        Path nodes have no entry (their tree edges are the path itself).
    """
    d = np.asarray(distances, dtype=np.float64)
    n = d.shape[0]
    nodes = np.arange(n) if nodes is None else np.asarray(nodes)
    in_tree = np.zeros(n, dtype=bool)
    in_tree[list(path)] = True
    todo = np.zeros(n, dtype=bool)
    todo[nodes] = True
    todo &= ~in_tree
    tree_idx = np.flatnonzero(in_tree)
    best = d[:, tree_idx].min(axis=1)
    best_from = tree_idx[d[:, tree_idx].argmin(axis=1)]
    parent: dict[int, int] = {}
    while todo.any():
        cand = np.flatnonzero(todo)
        v = int(cand[np.argmin(best[cand])])
        parent[v] = int(best_from[v])
        todo[v] = False
        closer = d[:, v] < best
        best = np.where(closer, d[:, v], best)
        best_from = np.where(closer, v, best_from)
    return parent


@dataclass(frozen=True)
class MotionSequence:
    """The poses one individual goes through, as node indices.

    Play ``lead_in`` once, then ``loop`` over and over. ``lead_in`` starts at the individual's
    own node and walks the spanning tree to the motion path (empty when the individual is on
    the path); ``loop`` starts where it joins the path: for a half cycle it goes to one end,
    back to the other and returns (ping-pong, the ends not doubled); for a full cycle it goes
    once around.

    Attributes
    ----------
    lead_in : tuple of int
        Played once, from the individual's node to the path (exclusive).
    loop : tuple of int
        Played over and over, from where the individual joins the path.
    """

    lead_in: tuple[int, ...]
    loop: tuple[int, ...]


def motion_sequence(start: int, path, parent: dict[int, int], *, closed: bool) -> MotionSequence:
    """The motion sequence of the individual at node ``start`` (paper Fig. 12).

    Parameters
    ----------
    start : int
        The individual's node.
    path : sequence of int
        The motion path.
    parent : dict of int to int
        The spanning tree (:func:`spanning_tree`); every node off the path has a parent.
    closed : bool, keyword-only
        The path is a loop (full cycle) instead of a ping-pong (half cycle).

    Returns
    -------
    MotionSequence
    """
    path = [int(v) for v in path]
    lead: list[int] = []
    v = int(start)
    while v not in path:
        lead.append(v)
        v = parent[v]
    k = path.index(v)
    if closed:
        loop = path[k:] + path[:k]
    else:
        # forward to the end, back to the start, forward again to just before k
        bounce = path + path[-2:0:-1] if len(path) > 2 else path[:]
        loop = bounce[k:] + bounce[:k]
    return MotionSequence(lead_in=tuple(lead), loop=tuple(loop))
