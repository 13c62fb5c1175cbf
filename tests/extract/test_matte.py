"""Edge mattes of cut-outs: no trace of the old background along the edge."""

from importlib.resources import as_file, files
from pathlib import Path

import cv2
import numpy as np
import pytest
from PIL import Image
from scipy import ndimage

from zoopraxis.errors import ConfigError, MaskError
from zoopraxis.extract import edge_matte, trimap
from zoopraxis.io import create_project, encode_png, read_mask, read_picture
from zoopraxis.project.files import cutout_rgba
from zoopraxis.project.import_masks import import_masks
from zoopraxis.project.folder import ProjectFolder
from zoopraxis.project.refine import snapshot_crop

GREEN = np.array([0.30, 0.55, 0.20])


def ring_minus_interior(rgba: np.ndarray) -> float:
    """The issue's figure on an RGBA cut-out (float in [0, 1] or uint8): median of the mean
    of R, G, B over the outer 2 px of ``alpha > 0.5`` (minus its 2-px erosion, scipy's cross)
    minus the same over its 4-px erosion."""
    a = np.asarray(rgba, np.float64)
    if np.asarray(rgba).dtype == np.uint8:
        a = a / 255.0
    fg = np.pad(a[..., 3] > 0.5, 6)
    grey = np.pad(a[..., :3].mean(axis=2), 6)
    ring = fg & ~ndimage.binary_erosion(fg, iterations=2)
    inner = ndimage.binary_erosion(fg, iterations=4)
    return float(np.median(grey[ring]) - np.median(grey[inner]))


def _photographed(seed=0):
    """A dark animal (body, neck, head, four legs 5 px wide and one 3 px tail) photographed on
    white: drawn 4x larger, reduced (so edge pixels mix coat and page) and blurred by a lens.
    Returns the photograph, the true alpha and the coat colour."""
    rng = np.random.default_rng(seed)
    s = 4
    big = np.zeros((120 * s, 180 * s), np.uint8)
    cv2.ellipse(big, (90 * s, 55 * s), (45 * s, 18 * s), 0, 0, 360, 1, -1)
    cv2.ellipse(big, (135 * s, 35 * s), (9 * s, 22 * s), 30, 0, 360, 1, -1)
    for x in (60, 72, 105, 117):
        cv2.line(big, (x * s, 60 * s), ((x + 4) * s, 105 * s), 1, 5 * s)
    cv2.line(big, (45 * s, 50 * s), (25 * s, 70 * s), 1, 3 * s)
    alpha = cv2.resize(big.astype(np.float32), (180, 120), interpolation=cv2.INTER_AREA)
    alpha = cv2.GaussianBlur(alpha, (0, 0), 0.7)
    coat = np.clip(rng.normal([0.28, 0.24, 0.22], 0.02, (120, 180, 3)), 0, 1)
    photo = alpha[..., None] * coat + (1 - alpha[..., None]) * 1.0
    return photo.astype(np.float32), alpha, coat


def test_synthetic_dark_animal_on_white_has_no_light_ring():
    photo, alpha, coat = _photographed()
    mask = photo.mean(axis=2) < 0.85  # a threshold mask, as a user's tool would make
    hard = np.dstack([photo, mask.astype(np.float32)])
    assert ring_minus_interior(hard) > 0.1  # the fringe this is about
    matte = edge_matte(photo, mask)
    assert ring_minus_interior(matte.rgba()) < 0.03
    # laid over green, the band looks like the true animal laid over green
    truth = alpha[..., None] * coat + (1 - alpha[..., None]) * GREEN
    ours = matte.alpha[..., None] * matte.foreground + (1 - matte.alpha[..., None]) * GREEN
    naive = mask[..., None] * photo + (1 - mask[..., None]) * GREEN
    band = matte.band
    assert np.abs(ours - truth)[band].mean() < 0.03
    assert np.abs(naive - truth)[band].mean() > 2 * np.abs(ours - truth)[band].mean()
    assert np.abs(matte.alpha - alpha)[band].mean() < 0.1


def test_mask_is_not_changed_and_alpha_is_soft_only_in_the_band():
    photo, _, _ = _photographed()
    mask = photo.mean(axis=2) < 0.85
    before = mask.copy()
    matte = edge_matte(photo, mask)
    assert np.array_equal(mask, before)
    fg, bg = trimap(mask)
    assert np.array_equal(matte.band, ~(fg | bg))
    assert (matte.alpha[fg] == 1).all() and (matte.alpha[bg] == 0).all()
    soft = (matte.alpha > 0) & (matte.alpha < 1)
    assert soft.any() and not (soft & ~matte.band).any()
    # the band is narrow: within 4 px of the mask's edge on either side
    edge = mask ^ ndimage.binary_erosion(mask)
    dist = ndimage.distance_transform_edt(~edge)
    assert dist[matte.band].max() <= 5
    # the 3 px tail is thinner than the band: its middle line stays opaque
    assert matte.alpha[57:63, 33:37].max() == 1
    # colours: the picture's own where alpha is 1
    assert np.allclose(matte.foreground[fg], photo[fg])


def test_shipped_gallop_photographs_have_no_light_ring():
    before, after = [], []
    with as_file(files("zoopraxis") / "data" / "horse_gallop") as folder:
        folder = Path(folder)
        for path in sorted((folder / "frames").glob("*.png")):
            photo = read_picture(path).rgb
            mask = read_mask(folder / "masks" / path.name)
            before.append(ring_minus_interior(np.dstack([photo, mask.astype(np.float32)])))
            cut = cutout_rgba(photo, mask)
            assert cut.dtype == np.uint8 and cut.shape[2] == 4
            rows = np.flatnonzero(mask.any(axis=1))
            assert cut.shape[0] <= rows[-1] - rows[0] + 1 + 2 * 3  # cropped to the matte
            after.append(ring_minus_interior(cut))
    assert len(after) == 13
    assert np.mean(before) > 0.1  # the white page in the edge of a thresholded mask
    assert np.mean(after) < 0.03 and max(after) < 0.07


def test_imported_masks_stay_binary_and_cut_outs_and_refine_crops_carry_the_matte(tmp_path):
    photo, _, _ = _photographed()
    still = tmp_path / "still.png"
    still.write_bytes(encode_png((photo * 255).round().astype(np.uint8)))
    root = tmp_path / "project"
    create_project(root, [still])
    mask = photo.mean(axis=2) < 0.85
    drop = tmp_path / "drop"
    drop.mkdir()
    (drop / "a.png").write_bytes(encode_png(mask))
    import_masks(root, drop)
    with Image.open(root / "masks" / "a.png") as im:
        assert im.mode == "1"
    assert np.array_equal(read_mask(root / "masks" / "a.png"), mask)
    with Image.open(root / "out" / "snapshots" / "a.png") as im:
        cut = np.asarray(im)
    assert cut.shape[2] == 4 and ((cut[..., 3] > 0) & (cut[..., 3] < 255)).any()
    assert ring_minus_interior(cut) < 0.03
    crop = snapshot_crop(ProjectFolder(root), "a")
    assert ring_minus_interior(crop.rgba) < 0.03
    # the same matte as the cut-out, with another margin
    a, b = crop.rgba[..., 3], cut[..., 3]
    assert np.array_equal(np.sort(a[a > 0]), np.sort(b[b > 0]))


def test_bad_input_is_refused():
    rgb = np.zeros((10, 10, 3), np.float32)
    with pytest.raises(MaskError):
        edge_matte(rgb, np.zeros((10, 10), bool))
    with pytest.raises(ConfigError):
        edge_matte(rgb, np.ones((9, 10), bool))
    with pytest.raises(ConfigError):
        edge_matte(rgb, np.ones((10, 10), bool), inside=-1)
