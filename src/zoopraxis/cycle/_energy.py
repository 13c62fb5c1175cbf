"""The motion-path energy of Xu et al. Eq. 2-5.

Distances are first divided by the largest distance of the graph (the paper's normalisation
factor alpha "is set to be max(D)"; only its reciprocal makes ``1 - C_d`` meaningful, so
``alpha = 1 / max D``). Then, over the ``L`` nodes of a path and its ``E`` edges (``L - 1``
for an open path, ``L`` for a closed one, whose last node links back to its first):

- local similarity ``C_s = mean`` of the adjacent distances (Eq. 2),
- sampling uniformity ``C_u = var`` of the adjacent distances (Eq. 3, population variance),
- global distinction ``C_d = mean`` of the distances over all ``L (L - 1)`` ordered pairs of
  distinct nodes (Eq. 4),
- ``C = C_s + lambda1 C_u + lambda2 (1 - C_d)`` (Eq. 5), lambda1 = 2.5, lambda2 = 0.5.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from zoopraxis.errors import ConfigError

LAMBDA1 = 2.5
LAMBDA2 = 0.5


@dataclass(frozen=True)
class Energy:
    """The terms of Eq. 5 for one path (distances normalised by the graph's maximum).

    Attributes
    ----------
    total : float
        C, Eq. 5: ``local + lambda1 * uniformity + lambda2 * (1 - distinction)``.
    local : float
        C_s, Eq. 2: mean distance between adjacent nodes.
    uniformity : float
        C_u, Eq. 3: variance of the distances between adjacent nodes.
    distinction : float
        C_d, Eq. 4: mean distance over all ordered pairs of distinct nodes.
    """

    total: float
    local: float
    uniformity: float
    distinction: float

    def to_dict(self) -> dict[str, float]:
        """The four terms by name (``motion.json``'s ``energy``)."""
        return {"total": self.total, "local": self.local, "uniformity": self.uniformity,
                "distinction": self.distinction}


def normalised(distances: np.ndarray) -> np.ndarray:
    """Distances divided by their maximum (the paper's alpha), as float64."""
    d = np.asarray(distances, dtype=np.float64)
    top = d.max()
    if not top > 0:
        raise ConfigError("distances: all zero; the snapshots are identical")
    return d / top


def path_energy(
    distances: np.ndarray,
    path: np.ndarray | list[int],
    *,
    closed: bool,
    lambda1: float = LAMBDA1,
    lambda2: float = LAMBDA2,
    scale: float | None = None,
) -> Energy:
    """Energy of Eq. 5 for ``path`` (node indices into ``distances``).

    Parameters
    ----------
    distances : (n, n) array
        Snapshot distances (Eq. 1).
    path : sequence of int
        Node indices, at least 2 (3 for a closed path), no repeats.
    closed : bool, keyword-only
        A full cycle: the last node links back to the first.
    lambda1, lambda2 : float, keyword-only
        Weights of uniformity and distinction (paper: 2.5 and 0.5).
    scale : float, keyword-only
        Divide distances by this instead of ``distances.max()`` (the max over the inliers of
        the whole graph when ``distances`` is a sub-matrix).

    Returns
    -------
    Energy
        The terms of Eq. 5.

    Raises
    ------
    ConfigError
        A path with repeats or too few nodes.

    References
    ----------
    Xu et al. 2008, Eq. 2-5.
    """
    d = np.asarray(distances, dtype=np.float64)
    p = np.asarray(path, dtype=np.intp)
    if len(p) < (3 if closed else 2) or len(np.unique(p)) != len(p):
        raise ConfigError(f"path: expected distinct nodes, at least {3 if closed else 2}, got {list(p)}")
    d = d / (d.max() if scale is None else scale)
    nxt = np.roll(p, -1) if closed else p[1:]
    adj = d[p[: len(nxt)], nxt]
    cs = float(adj.mean())
    cu = float(adj.var())
    sub = d[np.ix_(p, p)]
    cd = float(sub.sum() / (len(p) * (len(p) - 1)))
    return Energy(total=cs + lambda1 * cu + lambda2 * (1.0 - cd), local=cs, uniformity=cu, distinction=cd)
