"""The picture of a 3D model (viz.model_preview) against the silhouette it was made from."""

from __future__ import annotations

import io

import cv2
import numpy as np
from PIL import Image

from zoopraxis.body import articulate, clean_mask, skeleton
from zoopraxis.body._mesh import body_mesh
from zoopraxis.cli.main import main
from zoopraxis.io import read_mask
from zoopraxis.viz import model_preview
from zoopraxis.viz._model_plot import _render, _rotation


def _silhouette_in_view(mesh, mask, rotation, width, height):
    """``mask`` drawn where _render puts the picture plane seen through ``rotation``
    (identity or a half turn about Y): the render fits the model's x, y bounds to 92% of
    the view; a picture point (x, y) is the mesh point (x s, -y s) (origin at the picture's)."""
    v = mesh.vertices @ rotation.T
    lo, hi = v[:, :2].min(axis=0), v[:, :2].max(axis=0)
    f = 0.92 * min(width / (hi[0] - lo[0]), height / (hi[1] - lo[1]))
    cx, cy = 0.5 * (lo + hi)
    sx = rotation[0, 0]  # +1 from the front, -1 from behind (x mirrored)
    # render column centre u + 0.5 = (sx x s - cx) f + W/2; row v + 0.5 = (cy + y s) f + H/2
    a = np.array([[sx * mesh.scale * f, 0, -cx * f + width / 2 - 0.5],
                  [0, mesh.scale * f, cy * f + height / 2 - 0.5]])
    return cv2.warpAffine(mask.astype(np.uint8), a, (width, height), flags=cv2.INTER_NEAREST) > 0


def _iou(a, b):
    return (a & b).sum() / (a | b).sum()


def test_render_from_the_front_is_the_silhouette_and_from_behind_its_mirror(data_dir):
    m = read_mask(data_dir / "davis" / "camel" / "masks" / "00020.png")
    mesh = body_mesh(articulate(m, points=30, head="right"), name="camel")
    light = np.array([0.0, 0.0, 1.0])
    for rot in (np.eye(3), _rotation(180.0, 0.0)):
        seen = _render(mesh, rot, light, 480, 300)[..., 3] > 0.5
        truth = _silhouette_in_view(mesh, clean_mask(m), rot, 480, 300)
        # ellipse sections of radius d(p) cover the silhouette but round off its corners:
        # measured IoU 0.81 both ways (0.43 against the mirrored silhouette)
        assert _iou(seen, truth) > 0.78, _iou(seen, truth)
        assert _iou(seen, truth[:, ::-1]) < 0.6


def test_depth_buffer_shows_the_nearer_part():
    # a bar model seen from above: its top (larger y in the mesh: Y up) is nearer the eye
    mask = np.zeros((60, 200), bool)
    mask[20:40, 10:190] = True
    mesh = body_mesh(skeleton(mask, points=12), name="bar")
    top = _render(mesh, _rotation(0.0, 90.0), np.array([0.0, 0.0, 1.0]), 200, 100)
    assert (top[..., 3] > 0.5).mean() > 0.1
    # lit straight on, the nearest surface faces the light: bright in the middle of the bar
    mid = top[45:55, 90:110, :3].max(axis=-1)
    assert mid.mean() > 0.5


def test_preview_png_and_cli(tmp_path, data_dir, capsys):
    m = read_mask(data_dir / "davis" / "camel" / "masks" / "00020.png")
    png = model_preview(body_mesh(skeleton(m, points=20), name="camel"), size=(640, 300))
    im = Image.open(io.BytesIO(png))
    assert im.size == (640, 300)
    assert np.asarray(im.convert("L")).std() > 10  # not a blank page
    d = data_dir / "davis" / "camel"
    out, prev = tmp_path / "camel.obj", tmp_path / "camel.png"
    assert main(["model3d", str(d / "frames" / "00020.jpg"), "--mask", str(d / "masks" / "00020.png"),
                 "--out", str(out), "--preview", str(prev)]) == 0
    with Image.open(prev) as im:
        assert im.size == (960, 420) and out.exists()
