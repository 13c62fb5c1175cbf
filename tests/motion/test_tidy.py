"""A side-view articulation made ready to walk (the hump the camel's skeleton takes for a tail,
limbs as thick as the body at their tops), one silhouette as a quadruped's source (a black
animal on white, an opaque RGBA), and the preview's camera per view."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from zoopraxis.body import articulate
from zoopraxis.io import read_mask
from zoopraxis.motion import rig, still_motion, tidy_quadruped
from zoopraxis.project.quadruped import animal_side, body_mask, quadruped_from_folder
from zoopraxis.viz import motion_frames
from zoopraxis.viz._motion_preview import guess_view

from tests.conftest import need_folder


@pytest.fixture(scope="module")
def camel_art(data_dir):
    d = need_folder(data_dir / "davis" / "camel", "DAVIS camel")
    return articulate(read_mask(d / "masks" / "00039.png"), n_points=30, head="right")


def test_the_camels_hump_is_not_a_tail(camel_art):
    names = [p.name for p in camel_art.parts]
    assert "tail" in names
    tail = camel_art.part("tail").skeleton.points
    assert tail[-1, 1] < camel_art.parts[0].skeleton.points[:, 1].min()  # it rises above the back
    art, info = tidy_quadruped(camel_art)
    assert [d["part"] for d in info["dropped"]] == ["tail"] and "hump" in info["dropped"][0]["why"]
    assert [p.name for p in art.parts] == [n for n in names if n != "tail"]
    assert len(art.joints) == len(art.parts) - 1
    for p in art.parts:  # parents renumbered onto the same parts
        if p.parent is not None:
            old = camel_art.parts[names.index(p.name)]
            assert art.parts[p.parent].name == camel_art.parts[old.parent].name
    cap = info["limb_radius_cap_px"]
    assert cap == pytest.approx(0.45 * camel_art.parts[0].skeleton.radii.max(), abs=1e-3)
    for p in art.parts:
        if p.name.startswith("limb"):
            assert p.skeleton.radii.max() <= cap + 1e-3  # float32 radii, the cap rounded
    assert info["capped_limbs"]


def test_a_horse_keeps_its_tail(data_dir):
    d = need_folder(data_dir / "muybridge" / "horse_gallop", "Muybridge horse gallop")
    art = articulate(read_mask(d / "masks" / "00006.png"), n_points=30, head="right")
    tidy, info = tidy_quadruped(art)
    assert info["dropped"] == [] and [p.name for p in tidy.parts] == [p.name for p in art.parts]


def test_an_opaque_rgba_drawing_is_read_by_its_grey(tmp_path):
    rgba = np.full((40, 60, 4), 255, np.uint8)
    rgba[10:30, 20:45, :3] = 0  # a black animal on white, alpha opaque but for one pixel
    rgba[0, 0, 3] = 0
    p = tmp_path / "drawing.png"
    Image.fromarray(rgba).save(p)
    m = read_mask(p)
    assert m.mean() == pytest.approx(1 - 20 * 25 / (40 * 60), abs=1e-3)  # white = True, as documented
    animal, inverted = animal_side(m)
    assert inverted and animal.sum() == 20 * 25 and animal[10:30, 20:45].all()
    cut = rgba.copy()
    cut[..., 3] = 0
    cut[10:30, 20:45, 3] = 255  # a real cut-out: the alpha is the silhouette
    Image.fromarray(cut).save(p)
    assert read_mask(p).sum() == 20 * 25 and not animal_side(read_mask(p))[1]


def test_the_skimage_horse_walks(data_dir):
    p = data_dir / "silhouettes" / "skimage_horse.png"
    if not p.is_file():
        pytest.skip("no silhouettes/skimage_horse.png")
    path, mask = body_mask(p)
    assert path == p and 0.2 < mask.mean() < 0.5  # the black horse, not the white ground
    m = quadruped_from_folder(p, seconds=1.0, head="right")
    assert m.info["n_legs_in_model"] == 4 and m.info["copied_legs"] == []
    assert "default_gait" in m.info["learned_from"]
    # --length is measured along the body axis; the model's nose-to-tail span is said beside it
    from zoopraxis.motion import rig

    x = np.ptp(rig(m).mesh.vertices[:, 0])
    assert m.info["body_length_m"] == 1.4
    assert 0.5 * 1.4 < m.info["body_span_m"] < 1.4
    assert m.info["body_span_m"] <= x <= m.info["body_span_m"] + 0.2, (m.info["body_span_m"], x)


def test_the_preview_camera_follows_the_view():
    flat = still_motion(["body"], [None], [np.c_[np.arange(10.0) * 10, np.zeros(10)]], [np.full(10, 3.0)],
                        n_frames=2, view="top")
    tall = still_motion(["body", "limb1"], [None, 0],
                        [np.c_[np.arange(10.0) * 10, np.zeros(10)], np.c_[np.full(6, 50.0), np.arange(6.0) * 12]],
                        [np.full(10, 8.0), np.full(6, 3.0)], n_frames=2, view="side")
    assert guess_view(rig(flat)) == "top" and guess_view(rig(tall)) == "side"
    side = motion_frames(rig(tall), view="side")[0]
    old = motion_frames(rig(tall), view="side", turn_deg=-30.0, tilt_deg=35.0, zoom=0.6)[0]
    assert side.shape == old.shape == (270, 480, 3)

    def drawn(img):  # not ground nor sky: the body's pixels
        g = img.astype(int)
        return int((np.abs(g[..., 2] - g[..., 0]) > 40).sum())

    assert drawn(side) > 1.3 * drawn(old)  # the animal larger in the frame
