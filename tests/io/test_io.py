import os

import numpy as np
import pytest
from PIL import Image

from zoopraxis.errors import InputFileError
from zoopraxis.io import atomic_write_json, read_mask, read_masks_folder


def test_mask_modes(tmp_path):
    m = np.zeros((20, 30), bool)
    m[5:15, 10:20] = True
    Image.fromarray(m).save(tmp_path / "a.png")  # mode 1
    Image.fromarray(m.astype(np.uint8) * 255).save(tmp_path / "b.png")  # L
    rgba = np.zeros((20, 30, 4), np.uint8)
    rgba[..., 3] = m * 255
    Image.fromarray(rgba).save(tmp_path / "c.png")  # alpha
    Image.fromarray(m.astype(np.uint8) * 255).convert("P").save(tmp_path / "d.gif")
    for name in "a.png", "b.png", "c.png", "d.gif":
        assert (read_mask(tmp_path / name) == m).all(), name
    assert list(read_masks_folder(tmp_path)) == ["a", "b", "c", "d"]


def test_pixel_limit(tmp_path):
    Image.new("L", (100, 100)).save(tmp_path / "big.png")
    with pytest.raises(InputFileError, match="over the limit"):
        read_mask(tmp_path / "big.png", max_pixels=5000)


def test_masks_subfolder_and_duplicates(tmp_path):
    (tmp_path / "masks").mkdir()
    Image.new("L", (4, 4)).save(tmp_path / "masks" / "x.png")
    Image.new("L", (4, 4)).save(tmp_path / "masks" / "x.gif")
    with pytest.raises(ValueError, match="share the id"):
        read_masks_folder(tmp_path)


def test_atomic_json_is_deterministic_and_leaves_no_temp(tmp_path):
    p = tmp_path / "sub" / "o.json"
    atomic_write_json(p, {"b": 1, "a": [1.5]})
    assert p.read_text() == '{\n  "a": [\n    1.5\n  ],\n  "b": 1\n}\n'
    with pytest.raises(ValueError):
        atomic_write_json(p, {"x": float("nan")})
    assert p.read_text().startswith("{")  # old content kept
    assert os.listdir(p.parent) == ["o.json"]
