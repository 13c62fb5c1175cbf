import json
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


def test_atomic_json_is_deterministic(tmp_path):
    p = tmp_path / "sub" / "o.json"
    atomic_write_json(p, {"b": 1, "a": [1.5]})
    assert p.read_text() == '{\n  "a": [\n    1.5\n  ],\n  "b": 1\n}\n'
    with pytest.raises(ValueError):  # NaN is refused before anything is written
        atomic_write_json(p, {"x": float("nan")})
    assert os.listdir(p.parent) == ["o.json"]


def test_a_failure_while_writing_keeps_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    """The disk fails after the new bytes went out but before they are safe (fsync raises):
    the bytes were in a temporary file beside the target, never in the target itself; the
    old file is intact and the temporary file is gone."""
    import zoopraxis.io._atomic as atomic

    p = tmp_path / "o.json"
    atomic_write_json(p, {"old": True})
    old = p.read_bytes()
    seen = {}
    real_fsync = os.fsync

    def failing_fsync(fd):
        seen["files"] = sorted(os.listdir(tmp_path))
        seen["target"] = p.read_bytes()
        seen["temp"] = [(tmp_path / n).read_bytes() for n in seen["files"] if n != "o.json"]
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic.os, "fsync", failing_fsync)
    with pytest.raises(OSError, match="No space left"):
        atomic_write_json(p, {"new": [1, 2, 3]})
    monkeypatch.setattr(atomic.os, "fsync", real_fsync)
    assert len(seen["files"]) == 2 and seen["target"] == old  # written beside it, not into it
    assert seen["temp"] == [atomic.encode_json({"new": [1, 2, 3]})]
    assert p.read_bytes() == old and os.listdir(tmp_path) == ["o.json"]
    # the same with a writer that fills a temporary path itself (ffmpeg)
    from zoopraxis.io._atomic import atomic_output

    with pytest.raises(RuntimeError, match="encoder died"):
        with atomic_output(p, suffix=".json") as tmp:
            assert tmp.parent == p.parent and tmp != p
            tmp.write_bytes(b"half a fi")
            raise RuntimeError("encoder died")
    assert p.read_bytes() == old and os.listdir(tmp_path) == ["o.json"]
    atomic_write_json(p, {"new": 1})  # and a write that succeeds replaces it whole
    assert json.loads(p.read_text()) == {"new": 1} and os.listdir(tmp_path) == ["o.json"]
