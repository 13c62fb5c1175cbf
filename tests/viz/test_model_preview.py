"""The picture of a 3D model (viz.model_preview) against the silhouette it was made from."""

from __future__ import annotations

import io

import cv2
import numpy as np
import pytest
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
    mesh = body_mesh(articulate(m, n_points=30, head="right"), name="camel")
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
    mesh = body_mesh(skeleton(mask, n_points=12), name="bar")
    top = _render(mesh, _rotation(0.0, 90.0), np.array([0.0, 0.0, 1.0]), 200, 100)
    assert (top[..., 3] > 0.5).mean() > 0.1
    # lit straight on, the nearest surface faces the light: bright in the middle of the bar
    mid = top[45:55, 90:110, :3].max(axis=-1)
    assert mid.mean() > 0.5


def _drawn(panel):
    """Width over height of what is drawn in colour in a panel (the titles are black)."""
    ink = panel.max(-1) - panel.min(-1) > 30
    rows, cols = np.flatnonzero(ink.sum(1) > 1), np.flatnonzero(ink.sum(0) > 1)
    return (cols[-1] - cols[0]) / (rows[-1] - rows[0]), ink


def test_preview_png_and_cli(tmp_path, data_dir, capsys):
    m = read_mask(data_dir / "davis" / "camel" / "masks" / "00020.png")
    mesh = body_mesh(skeleton(m, n_points=20), name="camel")
    png = model_preview(mesh, size=(640, 300))
    im = Image.open(io.BytesIO(png))
    assert im.size == (640, 300)
    rgb = np.asarray(im.convert("RGB")).astype(int)
    front, turned = rgb[:, :320], rgb[:, 320:]
    # as photographed, the model is drawn with its own width over height (measured 2.22
    # against the mesh's 2.26); turned 55 degrees it looks far narrower (0.91)
    ext = mesh.bounds[1] - mesh.bounds[0]
    aspect, ink = _drawn(front)
    assert aspect == pytest.approx(ext[0] / ext[1], rel=0.05)
    assert _drawn(turned)[0] < 0.6 * aspect
    assert ink.mean() > 0.1  # a body, not an outline
    d = data_dir / "davis" / "camel"
    out, prev = tmp_path / "camel.obj", tmp_path / "camel.png"
    assert main(["model3d", str(d / "frames" / "00020.jpg"), "--mask", str(d / "masks" / "00020.png"),
                 "--out", str(out), "--preview", str(prev)]) == 0
    # the model's size is the silhouette's at 0.01 m a pixel (measured 2.33 x 1.93 m against
    # 2.42 x 1.92: the ellipse sections round off the ends)
    v = np.array([[float(x) for x in line.split()[1:4]] for line in out.read_text().splitlines()
                  if line.startswith("v ")])
    size = v.max(axis=0) - v.min(axis=0)
    ys, xs = np.nonzero(clean_mask(m))
    assert size[0] == pytest.approx(0.01 * (xs.max() - xs.min()), rel=0.06)
    assert size[1] == pytest.approx(0.01 * (ys.max() - ys.min()), rel=0.04)
    assert 0.2 < size[2] < size[1]  # some depth, less than its height
    with Image.open(prev) as im:
        assert im.size == (960, 420)
        rgb = np.asarray(im.convert("RGB")).astype(int)
    aspect, ink = _drawn(rgb[:, :480])
    assert aspect == pytest.approx(size[0] / size[1], rel=0.05)  # the model that was written
    colours = {tuple(c) for c in (rgb[:, :480][ink] // 32)}
    assert len(colours) >= 8  # a colour per part, shaded
