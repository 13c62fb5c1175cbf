import numpy as np
import pytest

from zoopraxis.errors import ConfigError
from zoopraxis.warp import cross_dissolve, frame_anchors, morph


def _ellipse(shape, cx, cy, rx, ry, colour):
    rr, cc = np.mgrid[: shape[0], : shape[1]]
    m = ((cc - cx) / rx) ** 2 + ((rr - cy) / ry) ** 2 <= 1
    img = np.zeros(shape + (4,), np.uint8)
    img[m] = [*colour, 255]
    return img, m


def _iou(a, b):
    return (a & b).sum() / (a | b).sum()


def test_morph_moves_the_silhouette_along_the_way():
    shape = (200, 260)
    a, _ = _ellipse(shape, 90, 100, 40, 25, (200, 40, 40))
    b, _ = _ellipse(shape, 160, 110, 55, 32, (40, 40, 200))
    frames = morph(a, b, [0.25, 0.5, 0.75])
    for t, f in zip((0.25, 0.5, 0.75), frames):
        _, truth = _ellipse(shape, 90 + 70 * t, 100 + 10 * t, 40 + 15 * t, 25 + 7 * t, (0, 0, 0))
        got = f[..., 3] > 127
        assert _iou(got, truth) > 0.9, t
        assert _iou(got, truth) > _iou(cross_dissolve(a, b, t)[..., 3] > 127, truth) + 0.1
    mid = frames[1][..., :3][frames[1][..., 3] == 255].mean(axis=0)
    assert abs(mid[0] - 120) < 15 and abs(mid[2] - 120) < 15  # colours blend half way


def test_morph_refuses_bad_pairs():
    a, _ = _ellipse((100, 100), 50, 50, 20, 10, (1, 2, 3))
    b, _ = _ellipse((100, 120), 50, 50, 20, 10, (1, 2, 3))
    with pytest.raises(ConfigError, match="one size"):
        morph(a, b, [0.5], names=("a.png", "b.png"))
    with pytest.raises(ConfigError, match="RGBA"):
        morph(a[..., :3], a, [0.5])
    with pytest.raises(ConfigError, match=r"\(0, 1\)"):
        morph(a, a, [1.0])


def test_frame_anchors():
    anchors = frame_anchors((11, 21))
    assert len(anchors) == 8 and {tuple(p) for p in anchors} >= {(0.0, 0.0), (20.0, 10.0), (10.0, 0.0)}


def test_cli_morph(tmp_path, deep, capsys):
    from conftest import one_line_error
    from PIL import Image

    from zoopraxis.cli.main import main

    a, _ = _ellipse((120, 160), 60, 60, 30, 20, (200, 40, 40))
    b, _ = _ellipse((120, 160), 100, 65, 35, 22, (40, 40, 200))
    Image.fromarray(a).save(tmp_path / "a.png")
    Image.fromarray(b).save(tmp_path / "b.png")
    out = tmp_path / "m"
    assert main(["morph", str(tmp_path / "a.png"), str(tmp_path / "b.png"), "--frames", "10", "--out", str(out)]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert names[0] == "a-b-01.png" and names[-1] == "a-b-10.png" and len(names) == 10
    xs = [np.nonzero(np.asarray(Image.open(out / n))[..., 3] > 127)[1].mean() for n in names]
    assert all(x1 > x0 for x0, x1 in zip(xs, xs[1:]))  # the animal moves right, frame by frame
    capsys.readouterr()
    # errors: one line naming the file, however long its path and narrow the terminal
    flat = deep / "flat.png"
    Image.fromarray(a[..., :3]).save(flat)
    bad = deep / "bad"
    assert main(["morph", str(flat), str(tmp_path / "b.png"), "--out", str(bad)]) == 2
    one_line_error(capsys, str(flat), "no alpha")
    assert not bad.exists()
    small = deep / "small.png"
    Image.fromarray(np.zeros((50, 50, 4), np.uint8)).save(small)
    assert main(["morph", str(tmp_path / "a.png"), str(small), "--out", str(bad)]) == 2
    one_line_error(capsys, "one size")
    assert not bad.exists()


def test_gallop_in_betweens_beat_nearest_frame_and_dissolve():
    """Muybridge's gallop (shipped in the package): morph frames k and k + 2, compare the
    middle in-between's silhouette with frame k + 1 (measured 0.776 against 0.712 for the
    nearest frame and 0.675 for a cross-dissolve)."""
    from importlib.resources import files

    from zoopraxis.io import read_mask

    folder = files("zoopraxis") / "data" / "horse_gallop" / "masks"

    def rgba(m):
        out = np.zeros(m.shape + (4,), np.uint8)
        out[..., :3] = (120, 80, 40)
        out[..., 3] = m * 255
        return out

    ours, nearest, dissolve = [], [], []
    for k in range(0, 11, 2):
        a, b, c = (read_mask(folder / f"{k + d:05d}.png") for d in (0, 1, 2))
        mid = morph(rgba(a), rgba(c), [0.5])[0][..., 3] > 127
        ours.append(_iou(mid, b))
        nearest.append(max(_iou(a, b), _iou(c, b)))
        dissolve.append(_iou(cross_dissolve(rgba(a), rgba(c), 0.5)[..., 3] > 127, b))
    assert np.mean(ours) > np.mean(nearest) + 0.03 and np.mean(ours) > np.mean(dissolve) + 0.05


def test_sharper_dissolve_keeps_one_picture_dominant_away_from_the_middle():
    from zoopraxis.warp import Morph

    a = np.zeros((40, 60, 4), np.uint8)
    a[10:30, 5:20] = [255, 0, 0, 255]
    b = np.zeros((40, 60, 4), np.uint8)
    b[10:30, 40:55] = [0, 0, 255, 255]
    pairs = (np.array([[5.0, 10], [19, 10], [19, 29], [5, 29]]), np.array([[40.0, 10], [54, 10], [54, 29], [40, 29]]))
    linear, sharp = Morph(a, b, pairs=pairs, smoothing=0.0), Morph(a, b, pairs=pairs, smoothing=0.0, dissolve=0.4)
    # at t = 0.25 the linear dissolve shows a's colour at three quarters, the sharp one all of it
    lin, shp = linear.at(0.25), sharp.at(0.25)
    both = (lin[..., 3] == 255) & (lin[..., 2] > 0)  # where the two warped pictures overlap
    assert both.sum() > 20
    assert np.abs(lin[both][:, 0] - 0.75 * 255).max() < 3 and np.abs(lin[both][:, 2] - 0.25 * 255).max() < 3
    assert shp[both][:, 0].min() > 250 and shp[both][:, 2].max() < 5
    assert np.array_equal(linear.at(0.5), sharp.at(0.5))  # the middle is the same
    import pytest

    from zoopraxis.errors import ConfigError

    with pytest.raises(ConfigError, match="dissolve"):
        Morph(a, b, pairs=pairs, dissolve=0.0)
