"""Background subtraction: synthetic scenes with a known answer, the zebrafish with its real
empty background, and the WormTracer worm against the authors' masks."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from zoopraxis.body import clean_mask, colour_distance, median_background, otsu_threshold, subtract_background
from zoopraxis.io import fill_holes
from zoopraxis.errors import ConfigError, MaskError

from tests.conftest import disk


def _scene(seed=0, centre=(40.0, 30.0), shape=(60, 80)):
    rng = np.random.default_rng(seed)
    bg = np.clip(np.array([0.55, 0.6, 0.7]) + rng.normal(0, 0.01, shape + (3,)), 0, 1)
    img = np.clip(bg + rng.normal(0, 0.01, bg.shape), 0, 1)
    m = disk(shape, centre, 12.0)
    img[m] = [0.35, 0.25, 0.2]
    return img, bg, m


def _iou(a, b):
    return (a & b).sum() / (a | b).sum()


def test_disc_on_a_noisy_background_is_found_exactly():
    img, bg, m = _scene()
    s = subtract_background(img, bg)
    assert _iou(s.mask, m) > 0.98
    assert s.threshold >= 4.0 and s.dropped_area >= 0
    assert s.mask.dtype == bool and s.mask.shape == m.shape


def test_uint8_grey_and_rgb_agree():
    img, bg, m = _scene()
    u8 = lambda a: np.round(a * 255).astype(np.uint8)  # noqa: E731
    a = subtract_background(u8(img), u8(bg)).mask
    b = subtract_background(img, bg).mask
    assert _iou(a, b) > 0.98
    grey = subtract_background(u8(img).mean(axis=2).astype(np.uint8), u8(bg).mean(axis=2).astype(np.uint8))
    assert _iou(grey.mask, m) > 0.95


def test_holes_filled_and_specks_dropped():
    img, bg, m = _scene()
    img[30, 40] = bg[30, 40]            # a hole inside the animal
    img[5:8, 5:8] = [0.0, 0.0, 0.0]     # a speck away from it
    s = subtract_background(img, bg)
    assert s.mask[30, 40] and not s.mask[5:8, 5:8].any()
    assert s.dropped_area >= 9  # the speck, and any noise pixel that clears the threshold


def test_the_empty_scene_is_an_error():
    _, bg, _ = _scene()
    rng = np.random.default_rng(1)
    with pytest.raises(MaskError, match="empty.png: .*(empty scene|an animal in the picture)"):
        subtract_background(np.clip(bg + rng.normal(0, 0.005, bg.shape), 0, 1), bg, name="empty.png")


def test_bad_inputs_name_the_picture():
    img, bg, _ = _scene()
    with pytest.raises(ConfigError, match="cat.png: the picture is 80x60 but its background is 70x60"):
        subtract_background(img, bg[:, :70], name="cat.png")
    with pytest.raises(ConfigError, match="expected float values in"):
        subtract_background(img * 255, bg)
    with pytest.raises(ConfigError, match="space"):
        colour_distance(img, bg, space="hsv")
    with pytest.raises(ConfigError, match="low_ratio"):
        subtract_background(img, bg, low_ratio=0)
    with pytest.raises(MaskError, match="m.png: the mask is empty"):
        clean_mask(np.zeros((5, 5), bool), name="m.png")


def test_median_background_of_a_moving_animal():
    frames, bg = [], None
    for i, x in enumerate((15.0, 30.0, 45.0, 60.0, 70.0)):
        img, bg, _ = _scene(seed=0, centre=(x, 30.0))
        frames.append(img)
    med = median_background(frames)
    assert med.shape == bg.shape and med.dtype == np.float32
    assert np.abs(med - bg).max() < 0.05
    with pytest.raises(ConfigError, match="at least 3 frames"):
        median_background(frames[:2])
    with pytest.raises(ConfigError, match=r"frames\[2\]"):
        median_background(frames[:2] + [frames[2][:50]])


def test_otsu_splits_two_groups_and_fill_holes():
    v = np.concatenate([np.zeros(100), np.full(20, 10.0)])
    assert 0.0 < otsu_threshold(v) <= 10.0
    ring = disk((30, 30), (15.0, 15.0), 10.0) & ~disk((30, 30), (15.0, 15.0), 4.0)
    assert fill_holes(ring).sum() == disk((30, 30), (15.0, 15.0), 10.0).sum()


def test_zebrafish_against_its_real_empty_background(data_dir):
    d = data_dir / "undulation" / "stytra_zebrafish" / "freeswim"
    bg = np.array(Image.open(d / "background.png"))
    for k in (10, 100, 200, 300):
        img = np.array(Image.open(d / "frames" / f"{k:05d}.png"))
        s = subtract_background(img, bg, name=f"{k:05d}.png")
        rows, cols = np.nonzero(s.mask)
        extent = np.hypot(np.ptp(cols), np.ptp(rows))
        # the larva is about 70 px long (SOURCE.md); measured 75-79 px with the faint tail
        assert 60 <= extent <= 90, (k, extent)
        assert 250 <= s.area <= 600
        # the fish is dark on a light background: what was found is darker than the scene
        assert img[s.mask].mean() < bg[s.mask].mean() - 20
    with pytest.raises(MaskError, match="background.png"):
        subtract_background(bg, bg, name="background.png")


def test_worm_against_the_authors_masks(data_dir):
    """Median background from the 150 frames; every 5th frame scored against the authors'
    mask (its largest component, holes filled: the specks are noise, SOURCE.md).
    Measured: mean IoU 0.91 over all 150 frames, 0.66 at worst (a coil)."""
    d = data_dir / "undulation" / "wormtracer_celegans"
    frames = [np.array(Image.open(p)) for p in sorted((d / "frames").glob("*.png"))]
    assert len(frames) == 150
    bg = median_background(frames)
    ious = []
    for k in range(0, 150, 5):
        truth = clean_mask(np.array(Image.open(d / "masks" / f"{k:05d}.png")))
        ious.append(_iou(subtract_background(frames[k], bg).mask, truth))
    ious = np.array(ious)
    assert ious.mean() >= 0.85, ious.mean()
    assert np.median(ious) >= 0.85
    assert ious.min() >= 0.6
