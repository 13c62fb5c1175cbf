"""The box-only state (:class:`zoopraxis.extract.BoxCut`) and its cache: the strokes' phase
on a kept state gives what the one-pass extraction gave, bit for bit; a hit equals a miss;
another picture, box or config is a miss; the cache drops the least recently used."""

from __future__ import annotations

import threading

import cv2
import numpy as np
import pytest

from zoopraxis.errors import ConfigError, MaskError
from zoopraxis.extract import BoxCut, BoxCutCache, ExtractConfig, extract
from zoopraxis.extract import _boxcut
from zoopraxis.extract._cuts import band_refine, box_only_cut, keep_animal, to_grid
from zoopraxis.extract._extract import GRABCUT_COMPONENTS, GRABCUT_ITERATIONS, GRABCUT_SMOOTHNESS, click_cuts, soft_alpha
from zoopraxis.extract._graphcut import colour_cut, colour_cuts
from zoopraxis.extract._strokes import claim_clicks, edge_cost, stroke_mask
from zoopraxis.io import to_uint8


def _animal(h, w, seed=0):
    """A brown body with four thin legs on a noisy green ground; rgb float32 and its mask."""
    rng = np.random.default_rng(seed)
    rgb = np.clip(rng.normal([0.35, 0.5, 0.3], 0.07, (h, w, 3)), 0, 1).astype(np.float32)
    rr, cc = np.mgrid[:h, :w]
    cy, cx = h * 0.45, w * 0.5
    body = ((cc - cx) / (w * 0.22)) ** 2 + ((rr - cy) / (h * 0.14)) ** 2 <= 1
    for dx in (-0.15, -0.08, 0.08, 0.15):
        body |= (np.abs(cc - (cx + dx * w)) <= 3) & (rr >= cy) & (rr <= cy + h * 0.3)
    rgb[body] = np.clip(rng.normal([0.55, 0.35, 0.2], 0.05, (body.sum(), 3)), 0, 1)
    return rgb, body


def _box(mask, pad=8):
    rows, cols = np.nonzero(mask)
    return (float(cols.min() - pad), float(rows.min() - pad), float(cols.max() + pad), float(rows.max() + pad))


def _one_pass_box_only(img, box, config):
    """The box-only half of the one-pass extraction as it was before the state was kept."""
    x0, y0, x1, y1 = (int(round(v)) for v in box)
    h, w = img.shape[:2]
    bw, bh = x1 - x0 + 1, y1 - y0 + 1
    cx0, cy0 = max(0, int(x0 - config.margin * bw)), max(0, int(y0 - config.margin * bh))
    cx1, cy1 = min(w, int(x1 + config.margin * bw) + 1), min(h, int(y1 + config.margin * bh) + 1)
    crop = cv2.cvtColor(img[cy0:cy1, cx0:cx1], cv2.COLOR_RGB2LAB)
    ch, cw = crop.shape[:2]
    scale = min(1.0, config.coarse_side / max(ch, cw))
    small = crop if scale == 1.0 else cv2.resize(crop, (max(1, round(cw * scale)), max(1, round(ch * scale))),
                                                  interpolation=cv2.INTER_AREA)
    sh, sw = small.shape[:2]
    inside = np.zeros((sh, sw), bool)
    inside[int(round((y0 - cy0) * scale)) : int(round((y1 - cy0) * scale)) + 1,
           int(round((x0 - cx0) * scale)) : int(round((x1 - cx0) * scale)) + 1] = True
    runs = colour_cuts(small, inside, config.starts, iterations=config.iterations, components=config.components)
    weights = [st[1] for st in config.starts] + [GRABCUT_SMOOTHNESS * scale]
    none = np.zeros((sh, sw), bool)
    runs.append(colour_cut(small, inside, none, none, smoothness=weights[-1], iterations=GRABCUT_ITERATIONS,
                           components=GRABCUT_COMPONENTS))
    outside = np.ones((ch, cw), bool)
    outside[y0 - cy0 : y1 - cy0 + 1, x0 - cx0 : x1 - cx0 + 1] = False
    pick, box_only = box_only_cut(crop, small, inside, outside, runs, config)
    return dict(window=(cx0, cy0, cx1, cy1), crop=crop, small=small, scale=scale, inside=inside, outside=outside,
                box_only=box_only, smoothness=weights[pick])


def _one_pass_strokes(img, s, fg, bg, config):
    """The strokes' half of the one-pass extraction, everything recomputed from ``s``."""
    brush = config.brush
    cx0, cy0, cx1, cy1 = s["window"]
    crop, small, scale, inside, outside, box_only = (s[k] for k in ("crop", "small", "scale", "inside", "outside",
                                                                    "box_only"))
    offset = np.array([cx0, cy0], np.float64)
    sh, sw = small.shape[:2]
    ch, cw = crop.shape[:2]
    coarse_fg = stroke_mask((sh, sw), fg, brush, offset, scale)
    coarse_bg = stroke_mask((sh, sw), bg, brush, offset, scale) & ~coarse_fg
    fixed_fg = stroke_mask((ch, cw), fg, brush, offset)
    fixed_bg = stroke_mask((ch, cw), bg, brush, offset)
    if fg or bg:
        base = to_grid(box_only, (sh, sw)) & inside
        cost = edge_cost(small, config.click_edges)

        def clicks(strokes):
            return [tuple((np.asarray(line[0], np.float64) - offset) * scale) for line in strokes if len(line) == 1]

        coarse_fg |= claim_clicks(cost, base, clicks(fg), True, brush * scale, config.click_shrink, img=small,
                                  tol=config.click_colour)
        coarse_bg = (coarse_bg | claim_clicks(cost, base, clicks(bg), False, brush * scale, config.click_shrink,
                                              img=small, tol=config.click_colour)) & ~coarse_fg
        recut = colour_cut(small, inside, coarse_fg, coarse_bg, iterations=config.stroke_iterations, init=base,
                           smoothness=s["smoothness"], components=config.components).mask
        fill = min(config.min_fill * inside.sum(), 0.5 * base.sum())
        base = recut if recut.sum() >= fill else (base | coarse_fg) & ~coarse_bg
        fixed_fg |= to_grid(coarse_fg, (ch, cw), nearest=True)
        fixed_bg |= to_grid(coarse_bg, (ch, cw), nearest=True)
        fixed_bg &= ~fixed_fg
        fixed_bg |= outside & ~fixed_fg
        fg_full = to_grid(base, (ch, cw))
        if scale != 1.0 and fg_full.any():
            fg_full = band_refine(crop, fg_full, fixed_fg, fixed_bg, config.band, config.refine_iterations)
        fg_full = (fg_full | fixed_fg) & ~fixed_bg
        dots = [(tuple(np.asarray(line[0], np.float64) - offset), want)
                for strokes, want in ((fg, True), (bg, False)) for line in strokes if len(line) == 1]
        if dots:
            fg_full = click_cuts(crop, fg_full, box_only, dots, fixed_fg, fixed_bg,
                                 smoothness=config.local_smoothness * s["smoothness"], components=config.components,
                                 reach=config.local_reach, least=config.local_min, iterations=config.local_iterations)
    else:
        fg_full = box_only
    fg_full = keep_animal(fg_full, fixed_fg, fixed_bg, least=config.min_piece,
                          fill_within=box_only if (fg or bg) else None)
    mask = np.zeros(img.shape[:2], bool)
    mask[cy0:cy1, cx0:cx1] = fg_full
    alpha = np.zeros(img.shape[:2], np.float32)
    alpha[cy0:cy1, cx0:cx1] = soft_alpha(img[cy0:cy1, cx0:cx1], fg_full, config.feather)
    return mask, alpha


@pytest.fixture(scope="module")
def large():
    """A 300x400 picture whose box's crop is larger than the coarse copy (the band refinement runs)."""
    rgb, truth = _animal(300, 400)
    box = _box(truth)
    img = to_uint8(rgb)
    return rgb, img, box, truth


@pytest.fixture
def fresh_cache(monkeypatch):
    """The process-wide cache replaced by an empty one, for counting."""
    cache = BoxCutCache()
    monkeypatch.setattr(_boxcut, "CACHE", cache)
    return cache


def test_strokes_on_a_kept_state_equal_the_one_pass_extraction(large):
    rgb, img, box, truth = large
    config = ExtractConfig()
    ref = _one_pass_box_only(img, box, config)
    state = BoxCut(img, box, config=config)
    assert state.scale < 1.0 and state.window == ref["window"]
    assert np.array_equal(state.box_only, ref["box_only"]) and state.smoothness == ref["smoothness"]
    x0, y0, x1, y1 = box
    body_dot = [((x0 + x1) / 2, (y0 + y1) / 2 - 5)]
    leg_dot = [(x0 + 0.35 * (x1 - x0), y1 - 20)]
    ground_dot = [(x0 + 6, y1 - 6)]
    drawn = [(x0 + 4, y0 + 4), (x0 + 40, y0 + 6), (x0 + 70, y0 + 12)]
    sequence = [([], []), ([], [ground_dot]), ([leg_dot], [ground_dot]), ([leg_dot, body_dot], [ground_dot]),
                ([leg_dot, body_dot], [ground_dot, drawn])]
    seen = set()
    for fg, bg in sequence:  # in sequence on one state, as the studio's strokes come
        got = state.cut(fg, bg)
        mask, alpha = _one_pass_strokes(img, ref, fg, bg, config)
        assert np.array_equal(got.mask, mask) and np.array_equal(got.alpha, alpha) and got.alpha.dtype == np.float32
        seen.add(got.mask.tobytes())
    assert len(seen) >= 3  # the strokes changed the result: the comparison compared something
    assert (state.cut().mask & truth).sum() / (state.cut().mask | truth).sum() > 0.8
    # the first strokes again, after the others: the state was not changed by them
    again = state.cut(*sequence[2])
    assert np.array_equal(again.mask, _one_pass_strokes(img, ref, *sequence[2], config)[0])


def test_a_hit_equals_a_miss_and_the_counts_say_which(fresh_cache):
    rgb, truth = _animal(120, 160, seed=1)
    box = _box(truth)
    x0, y0, x1, y1 = box
    strokes = [((), ()), ((), ([(x0 + 3, y0 + 3)],)), (([((x0 + x1) / 2, (y0 + y1) / 2)],), ([(x0 + 3, y0 + 3)],))]
    for fg, bg in strokes:
        hit = extract(rgb, box, fg=fg, bg=bg)
        alone = BoxCut(to_uint8(rgb), box).cut(fg, bg)  # a state of its own: no cache
        assert np.array_equal(hit.mask, alone.mask) and np.array_equal(hit.alpha, alone.alpha)
        assert hit.box == alone.box
    assert (fresh_cache.misses, fresh_cache.hits, len(fresh_cache)) == (1, 2, 1)
    # the same picture as uint8 is the same key
    extract(to_uint8(rgb), box)
    assert fresh_cache.hits == 3
    # results are the caller's own arrays: changing one changes nothing kept
    r = extract(rgb, box)
    r.mask[:] = False
    assert extract(rgb, box).mask.any()


def test_another_box_config_or_picture_is_a_miss(fresh_cache):
    rgb, truth = _animal(120, 160, seed=2)
    box = _box(truth)
    first = extract(rgb, box)
    extract(rgb, (box[0] - 2, box[1], box[2], box[3]))
    assert fresh_cache.misses == 2
    hard = extract(rgb, box, config=ExtractConfig(feather=0))
    assert fresh_cache.misses == 3 and np.array_equal(hard.alpha, hard.mask.astype(np.float32))
    assert not np.array_equal(hard.alpha, first.alpha)
    inside = rgb.copy()
    inside[int(box[1]) + 10, int(box[0]) + 10] = [1.0, 0.0, 1.0]  # one pixel of the crop changed
    extract(inside, box)
    assert fresh_cache.misses == 4
    assert fresh_cache.hits == 0
    # a box given as floats that round to the same integers is the same box
    extract(rgb, (box[0] + 0.2, box[1] - 0.2, box[2], box[3]))
    assert fresh_cache.hits == 1


def test_a_pixel_outside_the_crop_is_no_part_of_the_key(fresh_cache):
    rgb, truth = _animal(120, 160, seed=3)
    ground, _ = _animal(120, 300, seed=7)
    rgb = np.concatenate([rgb, ground[:, :10].repeat(30, axis=1)], axis=1)  # plain ground to the right
    box = _box(truth)
    cx0, cy0, cx1, cy1 = _boxcut.box_cut(rgb, box).window
    assert cx1 < 400
    wider = rgb.copy()
    wider[5, 400] = [1.0, 1.0, 1.0]
    assert np.array_equal(extract(rgb, box).mask, extract(wider, box).mask)
    assert (fresh_cache.misses, fresh_cache.hits) == (1, 2)
    wider[cy1 - 1, cx1 - 1] = [1.0, 1.0, 1.0]  # the crop's last pixel
    extract(wider, box)
    assert fresh_cache.misses == 2


def test_the_least_recently_used_state_goes_first():
    rgb, truth = _animal(120, 160, seed=4)
    img = to_uint8(rgb)
    box = _box(truth)
    boxes = [box, (box[0] + 3, box[1], box[2], box[3]), (box[0], box[1] + 3, box[2], box[3])]
    cache = BoxCutCache(size=2)
    a = cache.get(img, boxes[0])
    cache.get(img, boxes[1])
    assert cache.get(img, boxes[0]) is a  # a hit makes it the most recent
    cache.get(img, boxes[2])  # drops boxes[1]
    assert len(cache) == 2 and cache.get(img, boxes[0]) is a and (cache.hits, cache.misses) == (2, 3)
    cache.get(img, boxes[1])
    assert cache.misses == 4
    small = BoxCutCache(size=8, max_bytes=1)  # over the byte budget: only the newest stays
    small.get(img, boxes[0])
    small.get(img, boxes[1])
    assert len(small) == 1 and small.nbytes() == small.get(img, boxes[1]).nbytes() > a.rgb8.nbytes
    none = BoxCutCache(size=0)
    none.get(img, boxes[0])
    assert len(none) == 0
    with pytest.raises(ConfigError, match="box-cut cache"):
        BoxCutCache(size=-1)


def test_a_state_is_read_only_and_threads_agree(fresh_cache):
    rgb, truth = _animal(120, 160, seed=5)
    box = _box(truth)
    x0, y0, x1, y1 = box
    state = _boxcut.box_cut(rgb, box)
    with pytest.raises(ValueError):
        state.box_only[0, 0] = True
    jobs = [((), ([(x0 + 3 + 4 * k, y0 + 3)],)) for k in range(4)]
    serial = [BoxCut(to_uint8(rgb), box).cut(fg, bg).mask for fg, bg in jobs]
    got = [None] * len(jobs)

    def work(k):
        got[k] = extract(rgb, box, fg=jobs[k][0], bg=jobs[k][1]).mask

    threads = [threading.Thread(target=work, args=(k,)) for k in range(len(jobs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(np.array_equal(g, s) for g, s in zip(got, serial))
    assert fresh_cache.misses == 1


def test_bad_strokes_and_boxes_are_refused_on_a_hit_too(fresh_cache):
    rgb, truth = _animal(120, 160, seed=6)
    box = _box(truth)
    extract(rgb, box)
    with pytest.raises(ConfigError, match="snapshot s1: a bg stroke leaves the box"):
        extract(rgb, box, bg=[[(1.0, 1.0)]], name="snapshot s1")
    with pytest.raises(ConfigError, match="box"):
        extract(rgb, (500, 10, 600, 50))
    with pytest.raises(ConfigError, match=r"expected an \(H, W, 3\) RGB picture"):
        extract(rgb[..., 0], box)


def test_an_empty_box_only_cut_is_refused_every_time(fresh_cache):
    flat = np.full((100, 120, 3), 0.5, np.float32)  # nothing to tell apart: the cut finds nothing
    for _ in range(2):  # a miss, then a hit
        with pytest.raises(MaskError, match="flat: the extraction is empty"):
            extract(flat, (30, 30, 90, 70), name="flat")
    assert (fresh_cache.misses, fresh_cache.hits) == (1, 1) and fresh_cache.nbytes() > 0
    # a foreground stroke still makes something of the same state
    assert extract(flat, (30, 30, 90, 70), fg=[[(60.0, 50.0)]]).mask[50, 60]
    assert fresh_cache.hits == 2
