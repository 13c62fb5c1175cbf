"""Fuzzing the picture and mask readers: any bytes, and real PNG/JPEG/GIF/WebP/TIFF files with
bytes flipped or cut, are either read or refused with one InputFileError naming the file."""

from __future__ import annotations

import io

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image

from zoopraxis.errors import InputFileError
from zoopraxis.io import read_mask
from zoopraxis.io._images import load_image
from zoopraxis.io._pictures import PICTURE_FORMATS, decode_picture


def _encoded(fmt: str) -> bytes:
    rng = np.random.default_rng(0)
    a = (rng.random((24, 32, 3)) * 255).astype(np.uint8)
    a[6:18, 8:24] = 255
    buf = io.BytesIO()
    Image.fromarray(a).save(buf, format=fmt)
    return buf.getvalue()


SEEDS = {fmt: _encoded(fmt) for fmt in ("PNG", "JPEG", "GIF", "WEBP", "TIFF")}


def _read_both(data: bytes) -> None:
    for reader in (lambda: read_mask("fuzz.png", data=data),
                   lambda: decode_picture(load_image("fuzz.png", 10**6, PICTURE_FORMATS, data=data))):
        try:
            reader()
        except InputFileError as exc:
            text = str(exc)
            assert text.startswith("fuzz.png: ") and "\n" not in text


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.binary(max_size=256))
def test_any_bytes(data):
    _read_both(data)


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(sorted(SEEDS)), st.lists(st.tuples(st.integers(0, 10**6), st.integers(0, 255)), max_size=6),
       st.integers(0, 10**6))
def test_damaged_files(fmt, flips, cut):
    data = bytearray(SEEDS[fmt])
    for at, value in flips:
        data[at % len(data)] = value
    _read_both(bytes(data[: max(1, cut % (len(data) + 1))]))
