"""Compiled loops of the motion-path search: simulated annealing and exhaustive search.

Both work on a distance matrix already divided by its maximum (see ``_energy``). A path is an
array of node indices; an open path (half cycle) runs from node ``a`` to node ``b``; a closed
path (full cycle) starts at ``a``, holds ``b`` somewhere, and closes from its last node back
to ``a``. These kernels are private: use :func:`zoopraxis.cycle.anneal_path` and
:func:`zoopraxis.cycle.exact_path`.
"""

from __future__ import annotations

import numba
import numpy as np

_INSERT, _REMOVE, _REPLACE, _SWAP, _REVERSE, _RELOCATE = 0, 1, 2, 3, 4, 5
# cumulative probabilities of the six moves
_MOVE_CDF = np.array([0.2, 0.4, 0.6, 0.7, 0.9, 1.0])


@numba.njit(cache=True)
def _energy_from_stats(s1, s2, ne, pair_sum, length, lam1, lam2):
    cs = s1 / ne
    cu = max(s2 / ne - cs * cs, 0.0)
    cd = 2.0 * pair_sum / (length * (length - 1))
    return cs + lam1 * cu + lam2 * (1.0 - cd)


@numba.njit(cache=True)
def _adjacent_stats(dn, path, length, closed):
    s1 = 0.0
    s2 = 0.0
    for i in range(length - 1):
        d = dn[path[i], path[i + 1]]
        s1 += d
        s2 += d * d
    ne = length - 1
    if closed:
        d = dn[path[length - 1], path[0]]
        s1 += d
        s2 += d * d
        ne += 1
    return s1, s2, ne


@numba.njit(cache=True)
def path_energy_kernel(dn, path, closed, lam1, lam2):
    """Energy of Eq. 5 for one path (reference for the incremental forms below)."""
    length = path.shape[0]
    s1, s2, ne = _adjacent_stats(dn, path, length, closed)
    pair = 0.0
    for i in range(length):
        for j in range(i + 1, length):
            pair += dn[path[i], path[j]]
    return _energy_from_stats(s1, s2, ne, pair, length, lam1, lam2)


@numba.njit(cache=True)
def _free_range(length, closed):
    """Positions [lo, hi] that moves may touch (a fixed at 0; b fixed at the end if open)."""
    if closed:
        return 1, length - 1
    return 1, length - 2


@numba.njit(cache=True)
def _refresh(dn, path, length, s_in):
    """Recompute s_in[x] = sum of D(x, v) over path nodes v; return the path's pair sum."""
    n = dn.shape[0]
    for x in range(n):
        s_in[x] = 0.0
    for i in range(length):
        v = path[i]
        for x in range(n):
            s_in[x] += dn[x, v]
    pair = 0.0
    for i in range(length):
        pair += s_in[path[i]]
    return 0.5 * pair


@numba.njit(cache=True)
def anneal_kernel(dn, nodes, a, b, closed, init, lmin, t0, k_iter, factor, limit,
                  lam1, lam2, seed):
    """One simulated-annealing run (Xu et al., Appendix A). Returns best path, its energy,
    the number of proposals made, and how many temperature levels had passed when the best
    was last improved, out of how many levels in all."""
    np.random.seed(seed)
    n = dn.shape[0]
    nn = nodes.shape[0]
    cap = nn + 2
    path = np.empty(cap, np.int64)
    cand = np.empty(cap, np.int64)
    onpath = np.zeros(n, np.bool_)
    s_in = np.zeros(n)
    length = init.shape[0]
    for i in range(length):
        path[i] = init[i]
        onpath[init[i]] = True
    # every node that may be on the path: nodes plus a, b
    pool = np.empty(nn + 2, np.int64)
    npool = 0
    pool[npool] = a
    npool += 1
    if b != a:
        pool[npool] = b
        npool += 1
    for i in range(nn):
        if nodes[i] != a and nodes[i] != b:
            pool[npool] = nodes[i]
            npool += 1

    pair = _refresh(dn, path, length, s_in)
    s1, s2, ne = _adjacent_stats(dn, path, length, closed)
    energy = _energy_from_stats(s1, s2, ne, pair, length, lam1, lam2)
    best = energy
    best_path = path[:length].copy()
    t = t0
    proposals = 0
    level = 0
    best_level = 0
    while t > limit:
        for _ in range(k_iter):
            proposals += 1
            lo, hi = _free_range(length, closed)
            nfree = hi - lo + 1
            noff = npool - length
            r = np.random.random()
            move = 0
            while r > _MOVE_CDF[move]:
                move += 1
            new_pair = pair
            clen = length
            add = -1
            rem = -1
            if move == _INSERT or (move == _REPLACE and nfree <= 0):
                if noff <= 0:
                    continue
                v = pool[np.random.randint(npool)]
                while onpath[v]:
                    v = pool[np.random.randint(npool)]
                # insert before position q, q in [1, hi + 1]
                q = 1 + np.random.randint(max(nfree, 0) + 1)
                for i in range(q):
                    cand[i] = path[i]
                cand[q] = v
                for i in range(q, length):
                    cand[i + 1] = path[i]
                clen = length + 1
                new_pair = pair + s_in[v]
                add = v
            elif move == _REMOVE:
                if length <= lmin or nfree <= 0:
                    continue
                q = lo + np.random.randint(nfree)
                u = path[q]
                if u == b:
                    continue
                for i in range(q):
                    cand[i] = path[i]
                for i in range(q + 1, length):
                    cand[i - 1] = path[i]
                clen = length - 1
                new_pair = pair - s_in[u]
                rem = u
            elif move == _REPLACE:
                if noff <= 0:
                    continue
                q = lo + np.random.randint(nfree)
                u = path[q]
                if u == b:
                    continue
                v = pool[np.random.randint(npool)]
                while onpath[v]:
                    v = pool[np.random.randint(npool)]
                for i in range(length):
                    cand[i] = path[i]
                cand[q] = v
                new_pair = pair - s_in[u] + s_in[v] - dn[u, v]
                add = v
                rem = u
            else:
                if nfree < 2:
                    continue
                i0 = lo + np.random.randint(nfree)
                j0 = lo + np.random.randint(nfree - 1)
                if j0 >= i0:
                    j0 += 1
                if i0 > j0:
                    i0, j0 = j0, i0
                for i in range(length):
                    cand[i] = path[i]
                if move == _SWAP:
                    cand[i0] = path[j0]
                    cand[j0] = path[i0]
                elif move == _REVERSE:
                    for i in range(i0, j0 + 1):
                        cand[i] = path[i0 + j0 - i]
                else:  # relocate the node at i0 to j0 (or j0 to i0)
                    if np.random.random() < 0.5:
                        v = path[i0]
                        for i in range(i0, j0):
                            cand[i] = path[i + 1]
                        cand[j0] = v
                    else:
                        v = path[j0]
                        for i in range(j0, i0, -1):
                            cand[i] = path[i - 1]
                        cand[i0] = v
            c1, c2, cne = _adjacent_stats(dn, cand, clen, closed)
            new_energy = _energy_from_stats(c1, c2, cne, new_pair, clen, lam1, lam2)
            delta = new_energy - energy
            if delta <= 0.0 or np.exp(-delta / t) > np.random.random():
                for i in range(clen):
                    path[i] = cand[i]
                length = clen
                pair = new_pair
                energy = new_energy
                if add >= 0:
                    onpath[add] = True
                    for x in range(n):
                        s_in[x] += dn[x, add]
                if rem >= 0:
                    onpath[rem] = False
                    for x in range(n):
                        s_in[x] -= dn[x, rem]
                if energy < best - 1e-12:
                    best = energy
                    best_path = path[:length].copy()
                    best_level = level
        # remove round-off drift of the incremental sums once per temperature level
        pair = _refresh(dn, path, length, s_in)
        s1, s2, ne = _adjacent_stats(dn, path, length, closed)
        energy = _energy_from_stats(s1, s2, ne, pair, length, lam1, lam2)
        t *= factor
        level += 1
    return best_path, best, proposals, best_level, level


@numba.njit(cache=True)
def exact_kernel(dn, nodes, a, b, closed, lmin, lam1, lam2):
    """Exhaustive search of every path (every subset, every order) for the minimum energy.

    ``nodes`` holds the optional nodes (neither a nor b). Returns the best path and energy.
    """
    m = nodes.shape[0]
    cap = m + 3
    path = np.empty(cap, np.int64)
    used = np.zeros(dn.shape[0], np.bool_)
    s1 = np.zeros(cap + 1)
    s2 = np.zeros(cap + 1)
    pair = np.zeros(cap + 1)
    hasb = np.zeros(cap + 1, np.bool_)
    ptr = np.zeros(cap + 1, np.int64)
    best = np.inf
    best_path = np.empty(0, np.int64)
    # optional nodes to extend with; a closed path may also take b anywhere
    ext = np.empty(m + 1, np.int64)
    for i in range(m):
        ext[i] = nodes[i]
    next_count = m
    if closed:
        ext[m] = b
        next_count = m + 1
    path[0] = a
    used[a] = True
    length = 1
    ptr[1] = 0
    evaluate = True
    while True:
        if evaluate:
            last = path[length - 1]
            if closed:
                if hasb[length] and length >= max(3, lmin):
                    d = dn[last, a]
                    e = _energy_from_stats(s1[length] + d, s2[length] + d * d, length,
                                           pair[length], length, lam1, lam2)
                    if e < best - 1e-12:
                        best = e
                        best_path = path[:length].copy()
            elif length + 1 >= lmin:
                d = dn[last, b]
                acc = 0.0
                for i in range(length):
                    acc += dn[path[i], b]
                e = _energy_from_stats(s1[length] + d, s2[length] + d * d, length,
                                       pair[length] + acc, length + 1, lam1, lam2)
                if e < best - 1e-12:
                    best = e
                    best_path = np.empty(length + 1, np.int64)
                    best_path[:length] = path[:length]
                    best_path[length] = b
            evaluate = False
        if ptr[length] < next_count:
            v = ext[ptr[length]]
            ptr[length] += 1
            if used[v]:
                continue
            u = path[length - 1]
            d = dn[u, v]
            acc = 0.0
            for i in range(length):
                acc += dn[path[i], v]
            path[length] = v
            used[v] = True
            s1[length + 1] = s1[length] + d
            s2[length + 1] = s2[length] + d * d
            pair[length + 1] = pair[length] + acc
            hasb[length + 1] = hasb[length] or v == b
            length += 1
            ptr[length] = 0
            evaluate = True
        else:
            if length == 1:
                break
            length -= 1
            used[path[length]] = False
    return best_path, best


@numba.njit(cache=True)
def _full_energy(dn, cand, clen, closed, lam1, lam2):
    s1, s2, ne = _adjacent_stats(dn, cand, clen, closed)
    pair = 0.0
    for i in range(clen):
        for j in range(i + 1, clen):
            pair += dn[cand[i], cand[j]]
    return _energy_from_stats(s1, s2, ne, pair, clen, lam1, lam2)


@numba.njit(cache=True)
def polish_kernel(dn, path_in, pool, b, closed, lmin, lam1, lam2):
    """Steepest descent over every move of the annealer (insert, remove, replace, swap,
    reverse, relocate) until none lowers the energy: a local optimum for all moves.

    Each candidate's energy is its adjacent-pair statistics (O(L)) and the path's pair sum
    updated for the move: unchanged by the moves that only reorder, ``- S(u)`` for removing
    ``u``, ``+ S(v)`` for inserting ``v``, where ``S(x)`` is the sum of ``D(x, w)`` over the
    path's nodes ``w`` (an O(L^2) recomputation per candidate made this O(L^4) a step). The
    energy of each step's path is then recomputed in full, so round-off does not build up."""
    n = dn.shape[0]
    cap = pool.shape[0] + 2
    path = np.empty(cap, np.int64)
    cand = np.empty(cap, np.int64)
    best_c = np.empty(cap, np.int64)
    onpath = np.zeros(n, np.bool_)
    s_in = np.zeros(n)
    length = path_in.shape[0]
    for i in range(length):
        path[i] = path_in[i]
        onpath[path_in[i]] = True
    energy = _full_energy(dn, path, length, closed, lam1, lam2)
    while True:
        best = energy
        best_len = -1
        lo, hi = _free_range(length, closed)
        pair = _refresh(dn, path, length, s_in)
        # remove
        if length > lmin:
            for q in range(lo, hi + 1):
                u = path[q]
                if u == b:
                    continue
                c = 0
                for i in range(length):
                    if i != q:
                        cand[c] = path[i]
                        c += 1
                c1, c2, cne = _adjacent_stats(dn, cand, c, closed)
                e = _energy_from_stats(c1, c2, cne, pair - (s_in[u] - dn[u, u]), c, lam1, lam2)
                if e < best - 1e-12:
                    best = e
                    best_len = c
                    best_c[:c] = cand[:c]
        for vi in range(pool.shape[0]):
            v = pool[vi]
            if onpath[v]:
                continue
            # insert v before position q
            grown = pair + s_in[v]
            for q in range(1, hi + 2):
                for i in range(q):
                    cand[i] = path[i]
                cand[q] = v
                for i in range(q, length):
                    cand[i + 1] = path[i]
                c1, c2, cne = _adjacent_stats(dn, cand, length + 1, closed)
                e = _energy_from_stats(c1, c2, cne, grown, length + 1, lam1, lam2)
                if e < best - 1e-12:
                    best = e
                    best_len = length + 1
                    best_c[: length + 1] = cand[: length + 1]
            # replace the node at q by v
            for q in range(lo, hi + 1):
                u = path[q]
                if u == b:
                    continue
                for i in range(length):
                    cand[i] = path[i]
                cand[q] = v
                c1, c2, cne = _adjacent_stats(dn, cand, length, closed)
                e = _energy_from_stats(c1, c2, cne, pair - (s_in[u] - dn[u, u]) + (s_in[v] - dn[v, u]),
                                       length, lam1, lam2)
                if e < best - 1e-12:
                    best = e
                    best_len = length
                    best_c[:length] = cand[:length]
        for i0 in range(lo, hi + 1):
            for j0 in range(i0 + 1, hi + 1):
                for kind in range(4):
                    for i in range(length):
                        cand[i] = path[i]
                    if kind == 0:  # swap
                        cand[i0] = path[j0]
                        cand[j0] = path[i0]
                    elif kind == 1:  # reverse
                        for i in range(i0, j0 + 1):
                            cand[i] = path[i0 + j0 - i]
                    elif kind == 2:  # move i0 to j0
                        for i in range(i0, j0):
                            cand[i] = path[i + 1]
                        cand[j0] = path[i0]
                    else:  # move j0 to i0
                        for i in range(j0, i0, -1):
                            cand[i] = path[i - 1]
                        cand[i0] = path[j0]
                    c1, c2, cne = _adjacent_stats(dn, cand, length, closed)
                    e = _energy_from_stats(c1, c2, cne, pair, length, lam1, lam2)  # same nodes: same pair sum
                    if e < best - 1e-12:
                        best = e
                        best_len = length
                        best_c[:length] = cand[:length]
        if best_len < 0:
            break
        for i in range(length):
            onpath[path[i]] = False
        length = best_len
        for i in range(length):
            path[i] = best_c[i]
            onpath[path[i]] = True
        energy = _full_energy(dn, path, length, closed, lam1, lam2)
    return path[:length].copy(), energy
