import numpy as np
import pytest
from PIL import Image

from zoopraxis.errors import InputFileError
from zoopraxis.io import encode_png, read_mask, read_picture


def _gradient(h=20, w=30):
    rr, cc = np.mgrid[:h, :w]
    return np.stack([cc * 8, rr * 12, np.full((h, w), 200)], axis=2).astype(np.uint8)


@pytest.mark.parametrize("ext", ["png", "tiff", "webp"])
def test_lossless_rgb_round_trip(tmp_path, ext):
    rgb = _gradient()
    kwargs = {"lossless": True} if ext == "webp" else {}
    Image.fromarray(rgb).save(tmp_path / f"p.{ext}", **kwargs)
    pic = read_picture(tmp_path / f"p.{ext}")
    assert pic.rgb.dtype == np.float32 and pic.rgb.shape == (20, 30, 3) and pic.alpha is None
    assert np.allclose(pic.rgb, rgb / 255.0, atol=1e-6)


def test_jpeg_is_close(tmp_path):
    rgb = _gradient()
    Image.fromarray(rgb).save(tmp_path / "p.jpg", quality=98)
    assert np.abs(read_picture(tmp_path / "p.jpg").rgb - rgb / 255.0).mean() < 0.02


def test_modes_normalised(tmp_path):
    grey = np.arange(600, dtype=np.uint8).reshape(20, 30)
    Image.fromarray(grey).save(tmp_path / "l.png")
    pic = read_picture(tmp_path / "l.png")
    assert np.allclose(pic.rgb[..., 0], grey / 255.0) and np.allclose(pic.rgb[..., 2], grey / 255.0)
    deep = (np.arange(600, dtype=np.uint16).reshape(20, 30) * 100)
    Image.fromarray(deep).save(tmp_path / "i16.png")
    pic = read_picture(tmp_path / "i16.png")
    assert np.allclose(pic.rgb[..., 1], deep / 65535.0, atol=1e-6)
    rgba = np.dstack([_gradient(), np.full((20, 30), 128, np.uint8)])
    Image.fromarray(rgba).save(tmp_path / "a.png")
    pic = read_picture(tmp_path / "a.png")
    assert pic.alpha is not None and np.allclose(pic.alpha, 128 / 255.0)
    pal = Image.fromarray(_gradient()).convert("P", palette=Image.Palette.ADAPTIVE, colors=16)
    pal.save(tmp_path / "p.png")
    assert read_picture(tmp_path / "p.png").rgb.shape == (20, 30, 3)
    cmyk = Image.new("CMYK", (30, 20), (0, 255, 255, 0))  # pure red in CMYK
    cmyk.save(tmp_path / "c.jpg")
    red = read_picture(tmp_path / "c.jpg").rgb.mean(axis=(0, 1))
    assert red[0] > 0.9 and red[1] < 0.1 and red[2] < 0.1


def test_exif_orientation_applied(tmp_path):
    rgb = _gradient(20, 30)
    im = Image.fromarray(rgb)
    exif = im.getexif()
    exif[0x0112] = 6  # rotate 90 degrees clockwise to display
    im.save(tmp_path / "o.jpg", exif=exif.tobytes(), quality=98)
    pic = read_picture(tmp_path / "o.jpg")
    assert pic.shape == (30, 20)
    shown = np.rot90(rgb, k=-1) / 255.0
    assert np.abs(pic.rgb - shown).mean() < 0.02


def test_refusals_name_the_file(tmp_path):
    Image.new("RGB", (100, 100)).save(tmp_path / "big.png")
    with pytest.raises(InputFileError, match="big.png.*over the limit"):
        read_picture(tmp_path / "big.png", max_pixels=5000)
    (tmp_path / "junk.jpg").write_bytes(b"not a picture")
    with pytest.raises(InputFileError, match="junk.jpg: not a readable"):
        read_picture(tmp_path / "junk.jpg")
    Image.new("RGB", (4, 4)).save(tmp_path / "x.bmp")
    with pytest.raises(InputFileError, match="BMP pictures are not supported"):
        read_picture(tmp_path / "x.bmp")
    with pytest.raises(InputFileError, match="no such file"):
        read_picture(tmp_path / "missing.png")


def test_real_photo(data_dir):
    pic = read_picture(data_dir / "groups" / "darknet_horses.jpg")
    assert pic.shape == (512, 773) and 0.05 < pic.rgb.mean() < 0.95


def test_encode_png_masks_one_bit_and_pictures_as_they_are(tmp_path):
    import io

    mask = np.zeros((20, 30), bool)
    mask[3:9, 4:17] = True
    (tmp_path / "m.png").write_bytes(encode_png(mask[:, ::-1]))  # not contiguous: the same
    with Image.open(tmp_path / "m.png") as im:
        assert im.mode == "1"
    assert (read_mask(tmp_path / "m.png") == mask[:, ::-1]).all()
    rgba = np.dstack([_gradient(), np.full((20, 30), 128, np.uint8)])
    for pic in (rgba, rgba[..., :3], rgba[..., 0]):
        with Image.open(io.BytesIO(encode_png(pic))) as im:
            assert (np.asarray(im) == pic).all()


def test_doctests():
    import doctest

    import zoopraxis.io._pictures

    assert doctest.testmod(zoopraxis.io._pictures).failed == 0
