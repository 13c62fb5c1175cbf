"""The fill-front loop of the exemplar inpainting (numba): priorities, the heap, the guided
search and the copy, for :class:`zoopraxis.render._inpaint._Level`.

Every array is flat over one pyramid level padded by ``patch // 2 + 2`` on each side (``Wp``
the padded width); a patch is ``centre + off``. The state vector ``st`` holds
``[heap size, tick, steps, fallbacks]``. The heap is an indexed binary min-heap on
``(-priority, tick)``: a pixel pushed again gets its new priority and a new tick in place,
which pops in the same order as a heap of stamped entries that skips stale ones.

Conventions: indices ``row * Wp + col`` of the padded level, images indexed ``[row, col]``
before flattening; offsets are flat (``d_row * Wp + d_col``).
"""

from __future__ import annotations

import numba
import numpy as np

#: Added to the data term so that flat regions are still ordered by confidence (onion peel).
DATA_FLOOR = 1e-3
#: Most distinct source offsets a guided search looks around.
MAX_OFFSETS = 12
HEAP_SIZE, TICK, STEPS, FALLBACKS = 0, 1, 2, 3


@numba.njit(cache=True, nogil=True, inline="always")
def _less(key, tick, a, b):
    return key[a] < key[b] or (key[a] == key[b] and tick[a] < tick[b])


@numba.njit(cache=True, nogil=True)
def _swap(key, tick, item, pos, a, b):
    """Exchange heap slots ``a`` and ``b``, keeping ``pos`` (an item's slot) in step."""
    key[a], key[b] = key[b], key[a]
    tick[a], tick[b] = tick[b], tick[a]
    item[a], item[b] = item[b], item[a]
    pos[item[a]] = a
    pos[item[b]] = b


@numba.njit(cache=True, nogil=True)
def _sift_up(key, tick, item, pos, j):
    while j > 0:
        parent = (j - 1) >> 1
        if _less(key, tick, j, parent):
            _swap(key, tick, item, pos, j, parent)
            j = parent
        else:
            break


@numba.njit(cache=True, nogil=True)
def _sift_down(key, tick, item, pos, j, n):
    while True:
        a = 2 * j + 1
        if a >= n:
            break
        b = a + 1
        m = b if b < n and _less(key, tick, b, a) else a
        if _less(key, tick, m, j):
            _swap(key, tick, item, pos, j, m)
            j = m
        else:
            break


@numba.njit(cache=True, nogil=True)
def heap_pop(key, tick, item, pos, st):
    """The pixel of least ``(key, tick)``, removed from the heap (-1 when it is empty)."""
    n = st[HEAP_SIZE]
    if n == 0:
        return -1
    top = item[0]
    pos[top] = -1
    n -= 1
    st[HEAP_SIZE] = n
    if n > 0:
        key[0], tick[0], item[0] = key[n], tick[n], item[n]
        pos[item[0]] = 0
        _sift_down(key, tick, item, pos, 0, n)
    return top


@numba.njit(cache=True, nogil=True)
def _heap_set(key, tick, item, pos, st, i, k):
    """Push pixel ``i`` with key ``k`` and the next tick, or give it them when it is queued."""
    st[TICK] += 1
    j = pos[i]
    if j < 0:
        j = st[HEAP_SIZE]
        st[HEAP_SIZE] = j + 1
        item[j] = i
        pos[i] = j
        key[j], tick[j] = k, st[TICK]
        _sift_up(key, tick, item, pos, j)
    else:  # the new key may be larger or smaller; the new tick is the largest
        key[j], tick[j] = k, st[TICK]
        _sift_up(key, tick, item, pos, j)
        _sift_down(key, tick, item, pos, pos[i], st[HEAP_SIZE])


@numba.njit(cache=True, nogil=True)
def gradients(grey, known, gx, gy, Wp, r0, r1, c0, c1):
    """Central differences of the luma in rows ``r0:r1``, cols ``c0:c1``; zero unless the
    pixel and its four neighbours are known."""
    for r in range(r0, r1):
        for c in range(c0, c1):
            i = r * Wp + c
            if known[i] and known[i - 1] and known[i + 1] and known[i - Wp] and known[i + Wp]:
                gx[i] = 0.5 * (grey[i + 1] - grey[i - 1])
                gy[i] = 0.5 * (grey[i + Wp] - grey[i - Wp])
            else:
                gx[i] = 0.0
                gy[i] = 0.0


@numba.njit(cache=True, nogil=True)
def push_front(conf, inside, unknown, known, gx, gy, cur_conf, off, key, tick, item, pos, st, Wp, r0, r1, c0, c1):
    """Queue (or requeue) every unknown pixel of rows ``r0:r1``, cols ``c0:c1`` with a known
    4-neighbour, row by row, at priority ``C * (D + DATA_FLOOR)``."""
    P = off.size
    for r in range(r0, r1):
        for c in range(c0, c1):
            f = r * Wp + c
            if not unknown[f] or not (known[f - Wp] or known[f + Wp] or known[f - 1] or known[f + 1]):
                continue
            total = 0.0
            count = 0
            for k in range(P):
                t = f + off[k]
                total += conf[t]
                count += inside[t]
            cf = total / count
            # Sobel of the unknown mask (outside the picture counts as unknown): the normal
            u_nw, u_n, u_ne = 1.0 - known[f - Wp - 1], 1.0 - known[f - Wp], 1.0 - known[f - Wp + 1]
            u_w, u_e = 1.0 - known[f - 1], 1.0 - known[f + 1]
            u_sw, u_s, u_se = 1.0 - known[f + Wp - 1], 1.0 - known[f + Wp], 1.0 - known[f + Wp + 1]
            nx = (u_ne + 2 * u_e + u_se) - (u_nw + 2 * u_w + u_sw)
            ny = (u_sw + 2 * u_s + u_se) - (u_nw + 2 * u_n + u_ne)
            norm = np.hypot(nx, ny)
            if norm == 0:
                norm = 1.0
            nx, ny = nx / norm, ny / norm
            data = 0.0
            for k in range(P):
                t = f + off[k]
                d = abs(gx[t] * ny - gy[t] * nx)  # isophote (-gy, gx) . normal (nx, ny)
                if d > data:
                    data = d
            cur_conf[f] = cf
            _heap_set(key, tick, item, pos, st, f, -(cf * (data + DATA_FLOOR)))


@numba.njit(cache=True, nogil=True)
def _ranked(values, n):
    """The distinct values of ``values[:n]``, commonest first (ties: smaller value first)."""
    v = np.sort(values[:n])
    uniq = np.empty(n, np.int64)
    counts = np.empty(n, np.int64)
    m = 0
    for j in range(n):
        if m > 0 and v[j] == uniq[m - 1]:
            counts[m - 1] += 1
        else:
            uniq[m] = v[j]
            counts[m] = 1
            m += 1
    for a in range(1, m):  # stable insertion sort by count, descending
        u, c = uniq[a], counts[a]
        b = a - 1
        while b >= 0 and counts[b] < c:
            uniq[b + 1], counts[b + 1] = uniq[b], counts[b]
            b -= 1
        uniq[b + 1], counts[b + 1] = u, c
    return uniq[:m]


@numba.njit(cache=True, nogil=True)
def coherent(f, off, known, here, flat_off):
    """Flat source offsets of the patch's pixels filled at this level, commonest first."""
    vals = np.empty(off.size, np.int64)
    n = 0
    for k in range(off.size):
        t = f + off[k]
        if known[t] and here[t]:
            vals[n] = flat_off[t]
            n += 1
    return _ranked(vals, n)


@numba.njit(cache=True, nogil=True)
def _guided(f, img, known, unknown, here, src_ok, flat_off, goff, prior, weight, off, window):
    """The best source centre among the windows around the coherent and the guided offsets
    (-1 when none is a source patch): least squared difference over the patch's known pixels,
    plus ``weight`` times that to ``prior`` over its unknown ones when a prior is given; on a
    tie the nearest window position, then the commonest offset."""
    P = off.size
    coh = coherent(f, off, known, here, flat_off)
    vals = np.empty(P, np.int64)
    n = 0
    for k in range(P):
        t = f + off[k]
        if unknown[t]:
            vals[n] = goff[t]
            n += 1
    gui = _ranked(vals, n)
    m = min(coh.size + gui.size, MAX_OFFSETS)
    offs = np.empty(m, np.int64)
    for j in range(m):
        offs[j] = coh[j] if j < coh.size else gui[j - coh.size]
    kn = np.empty(P, np.int64)
    un = np.empty(P, np.int64)
    nk = 0
    nu = 0
    for k in range(P):
        if known[f + off[k]]:
            kn[nk] = off[k]
            nk += 1
        elif prior.shape[0] > 0:
            un[nu] = off[k]
            nu += 1
    N = src_ok.size
    best, best_ssd = -1, np.inf
    for w in range(window.size):
        for j in range(m):
            cand = f + offs[j] + window[w]
            if cand < 0 or cand >= N or not src_ok[cand]:
                continue
            ssd = 0.0
            for k in range(nk):
                a, b = cand + kn[k], f + kn[k]
                for ch in range(3):
                    d = img[a, ch] - img[b, ch]
                    ssd += d * d
                if ssd >= best_ssd:
                    break
            if ssd < best_ssd:
                for k in range(nu):
                    a, b = cand + un[k], f + un[k]
                    for ch in range(3):
                        d = img[a, ch] - prior[b, ch]
                        ssd += weight * d * d
                    if ssd >= best_ssd:
                        break
            if ssd < best_ssd:
                best, best_ssd = cand, ssd
    return best


@numba.njit(cache=True, nogil=True)
def apply_fill(f, q, img, grey, conf, inside, unknown, known, here, gx, gy, cur_conf, flat_off, d_row, d_col, off,
               key, tick, item, pos, st, Wp, pad, H, W, h):
    """Copy the source patch at ``q`` into the unknown pixels of the patch at ``f``, then
    update the gradients and requeue the front around it."""
    fr, fc = f // Wp, f % Wp
    qr, qc = q // Wp, q % Wp
    for k in range(off.size):
        t = f + off[k]
        if unknown[t]:
            s = q + off[k]
            for ch in range(3):
                img[t, ch] = img[s, ch]
            grey[t] = grey[s]
            conf[t] = cur_conf[f]
            unknown[t] = False
            known[t] = True
            here[t] = True
            d_row[t] = qr - fr
            d_col[t] = qc - fc
            flat_off[t] = q - f
    gradients(grey, known, gx, gy, Wp, max(fr - h - 1, pad), min(fr + h + 2, pad + H), max(fc - h - 1, pad),
              min(fc + h + 2, pad + W))
    reach = 2 * h + 1
    push_front(conf, inside, unknown, known, gx, gy, cur_conf, off, key, tick, item, pos, st, Wp,
               max(fr - reach, pad), min(fr + reach + 1, pad + H), max(fc - reach, pad), min(fc + reach + 1, pad + W))


@numba.njit(cache=True, nogil=True)
def _ssd(img, f, cand, kn, nk, bound):
    """Squared difference of the patches at ``cand`` and ``f`` over the offsets ``kn[:nk]``;
    stops once it exceeds ``bound`` (the value returned is then only known to exceed it)."""
    ssd = 0.0
    for k in range(nk):
        a, b = cand + kn[k], f + kn[k]
        for ch in range(3):
            d = img[a, ch] - img[b, ch]
            ssd += d * d
        if ssd > bound:
            break
    return ssd


@numba.njit(cache=True, nogil=True)
def global_best(f, img, known, here, flat_off, sources, src_ok, off, tie):
    """The best source centre over every source patch (``sources``, flat centres in row
    order): least squared difference over the patch's known pixels, the first on a tie. A
    coherent source (one a filled neighbour used, commonest first) within ``tie`` per known
    value of the best is preferred: with flat known pixels many patches tie."""
    P = off.size
    kn = np.empty(P, np.int64)
    nk = 0
    for k in range(P):
        if known[f + off[k]]:
            kn[nk] = off[k]
            nk += 1
    # the values farthest from the patch's mean first: a poor candidate exceeds the bound sooner
    mean = np.zeros(3)
    for k in range(nk):
        for ch in range(3):
            mean[ch] += img[f + kn[k], ch] / nk
    spread = np.empty(nk)
    for k in range(nk):
        spread[k] = 0.0
        for ch in range(3):
            spread[k] -= (img[f + kn[k], ch] - mean[ch]) ** 2
    kn = kn[:nk][np.argsort(spread, kind="mergesort")]
    coh = coherent(f, off, known, here, flat_off)
    N = src_ok.size
    bound = np.inf
    for j in range(coh.size):  # a coherent source bounds the search from the start
        q = f + coh[j]
        if 0 <= q < N and src_ok[q]:
            bound = min(bound, _ssd(img, f, q, kn, nk, np.inf))
    best, best_ssd = -1, bound
    for j in range(sources.size):
        cand = sources[j]
        ssd = _ssd(img, f, cand, kn, nk, best_ssd)
        if ssd < best_ssd or (best < 0 and ssd <= best_ssd):
            best, best_ssd = cand, ssd
    limit = best_ssd + tie * 3 * nk
    for j in range(coh.size):
        q = f + coh[j]
        if 0 <= q < N and src_ok[q] and _ssd(img, f, q, kn, nk, limit) <= limit:
            return q
    return best


@numba.njit(cache=True, nogil=True)
def run(img, grey, conf, inside, unknown, known, here, src_ok, sources, gx, gy, cur_conf, flat_off, d_row, d_col, goff,
        prior, weight, tie, off, window, key, tick, item, pos, st, Wp, pad, H, W, h):
    """Fill patches in priority order until the heap is empty: each from the guided search
    when ``goff`` is given and it finds a source patch, else from the global search over
    ``sources`` (:func:`global_best`)."""
    guided = goff.size > 0
    while st[HEAP_SIZE] > 0:
        f = heap_pop(key, tick, item, pos, st)
        if not unknown[f]:
            continue
        st[STEPS] += 1
        q = -1
        if guided:
            q = _guided(f, img, known, unknown, here, src_ok, flat_off, goff, prior, weight, off, window)
            if q < 0:
                st[FALLBACKS] += 1
        if q < 0:
            q = global_best(f, img, known, here, flat_off, sources, src_ok, off, tie)
        apply_fill(f, q, img, grey, conf, inside, unknown, known, here, gx, gy, cur_conf, flat_off, d_row, d_col, off,
                   key, tick, item, pos, st, Wp, pad, H, W, h)
