import logging

import numpy as np
import pytest
from conftest import DISCS, sky
from scipy import ndimage

from zoopraxis.errors import ConfigError
from zoopraxis.extract import BackgroundModel, ProposalConfig, propose_boxes
from zoopraxis.io import mask_box, read_mask, read_picture

def _expected(mask, pad=0.02):
    from zoopraxis.extract._proposals import MIN_PAD

    x0, y0, x1, y1 = mask_box(mask)
    px = max(MIN_PAD, round(pad * (x1 - x0 + 1)))
    py = max(MIN_PAD, round(pad * (y1 - y0 + 1)))
    return x0 - px, y0 - py, x1 + px, y1 + py


def test_discs_on_a_gradient_sky():
    rgb, masks = sky()
    props = propose_boxes(rgb)
    assert len(props) == len(DISCS)
    expected = sorted((_expected(m) for m in masks), key=lambda b: (b[0], b[1]))
    for p, e in zip(props, expected):  # both sorted left to right
        assert np.abs(np.subtract(p.box, e)).max() <= 3, (p.box, e)
        assert p.contrast > 5
    areas = sorted(p.area for p in props)
    assert areas == pytest.approx(sorted(int(m.sum()) for m in masks), rel=0.15)
    assert propose_boxes(rgb) == props  # deterministic


def test_uint8_input_and_a_disc_cut_by_the_border():
    rgb, masks = sky(1, discs=[(0, 120, 30, (0.2, 0.15, 0.1)), (200, 100, 20, (0.2, 0.15, 0.1))])
    props = propose_boxes((rgb * 255).astype(np.uint8))
    assert props[0].box[0] == 0 and props[1].box[0] == pytest.approx(_expected(masks[1])[0], abs=3)
    assert props[0].box[2] == pytest.approx(30 + 6, abs=3)


def test_fragments_merge_and_neighbours_do_not():
    # a wing tip 4 px off its body is one animal; two discs 40 px apart are two
    rgb, _ = sky(2, discs=[(100, 100, 20, (0.1, 0.1, 0.1)), (128, 100, 4, (0.1, 0.1, 0.1)),
                           (200, 100, 20, (0.1, 0.1, 0.1))])
    props = propose_boxes(rgb)
    assert len(props) == 2
    from zoopraxis.extract._proposals import MIN_PAD

    assert props[0].box[2] >= 130 and props[1].box[0] >= 180 - MIN_PAD - 1


def test_thin_parts_stay_inside_the_box():
    rgb, _ = sky(3, discs=[(150, 120, 20, (0.1, 0.1, 0.1))])
    rgb[119:121, 170:240] = 0.1  # a 2-pixel wing, shaved by the blur and the opening
    (p,) = propose_boxes(rgb)
    assert p.box[2] >= 239


def test_nothing_to_propose_and_a_busy_picture(caplog):
    plain, _ = sky(4, discs=[])
    assert propose_boxes(plain) == []
    busy = np.full((120, 160, 3), 0.1, np.float32)
    busy[:6], busy[-6:], busy[:, :6], busy[:, -6:] = 0.9, 0.9, 0.9, 0.9
    with caplog.at_level(logging.WARNING, logger="zoopraxis.extract._proposals"):
        assert propose_boxes(busy) == []
    assert "not a simple background" in caplog.text


def test_background_model_of_a_gradient():
    rgb, masks = sky(5)
    import cv2

    lab = cv2.cvtColor(rgb, cv2.COLOR_RGB2LAB).astype(np.float64)
    d = BackgroundModel.from_border(lab).distance(lab)
    animal = np.logical_or.reduce(masks)
    assert np.median(d[~animal]) < 3 and np.median(d[animal]) > 10


def test_bad_input():
    with pytest.raises(ConfigError, match="border"):
        ProposalConfig(border=0.7)
    with pytest.raises(ConfigError, match="clusters"):
        ProposalConfig(clusters=0)
    with pytest.raises(ConfigError, match="RGB"):
        propose_boxes(np.zeros((50, 50), np.float32))
    with pytest.raises(ConfigError, match="too small"):
        propose_boxes(np.zeros((4, 50, 3), np.float32))


def test_flock_of_birds(data_dir):
    rgb = read_picture(data_dir / "groups" / "flock_of_birds_illustration.jpg").rgb
    props = propose_boxes(rgb)
    assert len(props) == 9  # one per bird
    dark = rgb.mean(axis=2) < 0.5
    labels, n = ndimage.label(dark, structure=np.ones((3, 3)))
    sizes = np.bincount(labels.ravel())[1:]
    birds = [labels == k + 1 for k in range(n) if sizes[k] > 200]
    assert len(birds) == 9
    for bird in birds:  # every bird lies wholly inside exactly one box
        x0, y0, x1, y1 = mask_box(bird)
        holders = [p for p in props if p.box[0] <= x0 and p.box[1] <= y0 and x1 <= p.box[2] and y1 <= p.box[3]]
        assert len(holders) == 1


def test_mallard_on_grass(data_dir):
    # a textured background: measured box IoU with the ground truth 0.86 and 0.86
    seq = data_dir / "davis" / "mallard-fly"
    for frame in ("00000", "00010"):
        gt = mask_box(read_mask(seq / "masks" / f"{frame}.png"))
        props = propose_boxes(read_picture(seq / "frames" / f"{frame}.jpg").rgb)

        def iou(a, b):
            ix = max(0, min(a[2], b[2]) - max(a[0], b[0]) + 1)
            iy = max(0, min(a[3], b[3]) - max(a[1], b[1]) + 1)
            area = lambda q: (q[2] - q[0] + 1) * (q[3] - q[1] + 1)
            return ix * iy / (area(a) + area(b) - ix * iy)

        assert max(iou(p.box, gt) for p in props) > 0.7, frame
