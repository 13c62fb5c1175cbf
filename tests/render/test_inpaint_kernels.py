"""The numba kernels of the exemplar inpainting against plain references: the indexed heap
against :mod:`heapq` with stale-entry stamps (the former loop's), the global search against a
brute-force masked SSD, and the guided search's use of the coarser level's fill."""

from __future__ import annotations

import heapq

import cv2
import numpy as np

from zoopraxis.render import _inpaint_kernels as k
from zoopraxis.render import exemplar_offsets


def test_the_indexed_heap_pops_in_the_order_of_a_stamped_heapq():
    """Random pushes, re-pushes (new priority, new tick) and pops: the same pixels come out
    in the same order as from heapq with (key, tick, pixel) entries, stale ones skipped."""
    rng = np.random.default_rng(0)
    n = 200
    key, tick, item = np.zeros(n), np.zeros(n, np.int64), np.zeros(n, np.int64)
    pos, st = np.full(n, -1, np.int64), np.zeros(4, np.int64)
    ref, stamp, t = [], {}, 0
    ours, theirs = [], []
    for _ in range(3000):
        if rng.random() < 0.6:
            i = int(rng.integers(n))
            p = float(rng.integers(0, 20))  # many equal keys: the tick decides
            k._heap_set(key, tick, item, pos, st, i, p)
            t += 1
            stamp[i] = t
            heapq.heappush(ref, (p, t, i))
        else:
            ours.append(k.heap_pop(key, tick, item, pos, st))
            got = -1
            while ref:
                p, tt, i = heapq.heappop(ref)
                if stamp.get(i) == tt:
                    del stamp[i]
                    got = i
                    break
            theirs.append(got)
    assert len(ours) > 1000 and ours == theirs
    assert st[k.HEAP_SIZE] == len(stamp)


def _level(seed=1, shape=(40, 50), p=5):
    rng = np.random.default_rng(seed)
    H, W = shape
    img = rng.random((H, W, 3)).astype(np.float32)
    known = np.ones((H, W), bool)
    known[15:25, 20:32] = False
    h = p // 2
    dr, dc = np.mgrid[-h: h + 1, -h: h + 1]
    off = (dr * W + dc).ravel().astype(np.int64)
    src = cv2.erode(known.astype(np.uint8), np.ones((p, p), np.uint8), borderType=cv2.BORDER_CONSTANT,
                    borderValue=0).astype(bool)
    return img, known, off, src, h


def test_the_global_search_finds_the_least_masked_ssd():
    """For front pixels of a hole, :func:`global_best` (early stops, coherent bound) returns
    the first centre of least SSD over the patch's known pixels, computed by brute force."""
    img, known, off, src, h = _level()
    H, W = known.shape
    flat, kn = img.reshape(-1, 3), known.ravel()
    here = np.zeros(H * W, bool)
    flat_off = np.zeros(H * W, np.int64)
    sources = np.flatnonzero(src)
    for r, c in ((15, 20), (15, 26), (20, 20), (24, 31), (18, 19)):
        f = r * W + c
        m = kn[f + off]
        ssd = (((flat[sources[:, None] + off[m]] - flat[f + off[m]]) ** 2).sum((1, 2)))
        q = k.global_best(f, flat, kn, here, flat_off, sources, src.ravel(), off, 0.0)
        assert q == sources[np.argmin(ssd)]
    # a coherent source within the tie of the best is taken instead of the best
    f = 15 * W + 20
    m = kn[f + off]
    ssd = (((flat[sources[:, None] + off[m]] - flat[f + off[m]]) ** 2).sum((1, 2)))
    second = sources[np.argsort(ssd)[1]]
    near = f + off[m][0]
    here[near], flat_off[near] = True, second - f
    gap = float(np.sort(ssd)[1] - ssd.min())
    tie = 1.01 * gap / (3 * m.sum())
    assert k.global_best(f, flat, kn, here, flat_off, sources, src.ravel(), off, tie) == second
    assert k.global_best(f, flat, kn, here, flat_off, sources, src.ravel(), off, 0.99 * gap / (3 * m.sum())) \
        == sources[np.argmin(ssd)]


def test_the_demo_meadow_is_filled_from_the_meadow():
    """The demo's background (its 13 horses cut out, grown by 4 px as the render does): no
    hole pixel 4 px or more below the horizon copies a pixel above it. Before the guided
    search compared candidates with the coarser level's fill, a coherent source carried the
    hills' edge 30 px down into the meadow: 195 pixels at (x, y) ~ (425, 280)."""
    from zoopraxis.project.demo import HORIZON, compose_herd, landscape, sample_photos

    herd = compose_herd(sample_photos(), landscape())
    hole = cv2.dilate(np.logical_or.reduce(herd.masks).astype(np.uint8), np.ones((9, 9), np.uint8)).astype(bool)
    d_row, d_col = exemplar_offsets(herd.picture, hole, source=~hole)
    rr, cc = np.nonzero(hole)
    below = rr >= HORIZON + 4
    assert below.sum() > 10_000
    assert (rr + d_row[rr, cc])[below].min() >= HORIZON
