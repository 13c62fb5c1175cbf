"""Animation writers: every format written, decoded again, and checked frame by frame."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from zoopraxis.errors import ConfigError, InputFileError
from zoopraxis.io import ANIMATION_FORMATS, read_animation, write_animation

T, H, W = 24, 61, 97  # odd sizes on purpose
FPS = 24


def moving_disc(n=T, h=H, w=W, alpha=True):
    """A periodic clip: an anti-aliased disc with a colour gradient going round an ellipse
    (frame n would be frame 0) over a transparent sky and an opaque ground strip."""
    rr, cc = np.mgrid[:h, :w].astype(np.float64)
    frames = []
    for k in range(n):
        t = 2 * np.pi * k / n
        d = np.hypot(cc - (w / 2 + 0.29 * w * np.cos(t)), rr - (h / 2 + 0.25 * h * np.sin(t)))
        cover = np.clip(12.5 - d, 0, 1)
        disc = np.stack([255 * cc / (w - 1), 255 * rr / (h - 1), 255 - 200 * np.minimum(d, 12) / 12], -1)
        ground = np.stack([40 + 100 * cc / (w - 1), 120 + 0 * cc, 60 + 0 * cc], -1)
        rgb = np.where((cover > 0)[..., None], disc, ground)
        a = np.maximum(cover, rr >= h - 10)
        frame = np.dstack([rgb, 255 * a]) if alpha else rgb * a[..., None]
        frames.append(np.round(frame).astype(np.uint8))
    return frames


CLIP = moving_disc()
PATHS = {"gif": "clip.gif", "mp4": "clip.mp4", "webp": "clip.webp", "apng": "clip.apng",
         "png": "frames", "sheet": "sheet.png"}


def steps(frames):
    """Mean absolute change from each frame to the next, and from the last back to the first,
    as seen (RGBA over white: the colour under transparent pixels does not count)."""
    f = flat(frames) if frames[0].shape[2] == 4 else np.stack(frames).astype(np.float64)
    return np.abs(np.diff(f, axis=0)).mean(axis=(1, 2, 3)), np.abs(f[0] - f[-1]).mean()


def flat(frames, background=(255, 255, 255)):
    f = np.stack(frames).astype(np.float64)
    a = f[..., 3:] / 255
    return f[..., :3] * a + np.asarray(background) * (1 - a)


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """Every format written once from CLIP, decoded again: {format: (path, frames, fps)}."""
    out = tmp_path_factory.mktemp("anim")
    decoded = {}
    for fmt in ANIMATION_FORMATS:
        path = write_animation(CLIP, out / PATHS[fmt], fps=FPS, format="sheet" if fmt == "sheet" else None)
        decoded[fmt] = (path, *read_animation(path))
    return decoded


@pytest.mark.parametrize("fmt", ANIMATION_FORMATS)
def test_every_format_decodes_to_the_clip(written, fmt):
    _, frames, fps = written[fmt]
    assert len(frames) == T
    # MP4 (yuv420p) pads odd sizes by one repeated row/column, at the bottom/right
    size = (H + 1, W + 1) if fmt == "mp4" else (H, W)
    assert all(f.shape[:2] == size and f.dtype == np.uint8 for f in frames)
    assert frames[0].shape[2] == (3 if fmt == "mp4" else 4)
    assert fps == pytest.approx(FPS, abs=1e-9)  # 24 frames at 24 fps: 100 cs even in a GIF
    step, loop_step = steps(frames)
    assert step.min() > 1.0, "every frame differs from the one before"
    # the clip is periodic, so looping back is a step like the others
    assert loop_step <= 1.25 * np.median(step)


@pytest.mark.parametrize("fmt", ["apng", "png", "sheet", "webp"])
def test_lossless_formats_are_exact(written, fmt):
    frames = np.stack(written[fmt][1])
    src = np.stack(CLIP)
    np.testing.assert_array_equal(frames[..., 3], src[..., 3])
    seen = src[..., 3] > 0  # libwebp may change the colour under fully transparent pixels
    np.testing.assert_array_equal(frames[..., :3][seen], src[..., :3][seen])
    if fmt != "webp":
        np.testing.assert_array_equal(frames, src)


def test_gif_palette_alpha_and_timing(written):
    path, frames, _ = written["gif"]
    gif, src = np.stack(frames).astype(int), np.stack(CLIP).astype(int)
    # binary alpha: transparent exactly where the source is under half opaque
    assert set(np.unique(gif[..., 3])) == {0, 255}
    np.testing.assert_array_equal(gif[..., 3] == 255, src[..., 3] >= 128)
    # one global palette for ~10,000 colours: small error, and the static ground never flickers
    opaque = src[..., 3] == 255
    err = np.abs(gif[..., :3] - src[..., :3])[opaque]
    assert err.mean() < 4 and np.percentile(err, 99) <= 24
    ground = gif[:, -2:, :, :3]  # below the lowest the disc goes
    assert (src[:, -2:] == src[:1, -2:]).all()
    assert (ground == ground[:1]).all()
    with Image.open(path) as im:
        assert im.info["loop"] == 0
        assert im.n_frames == T
        assert "transparency" in im.info


def test_gif_delays_keep_the_total_time(tmp_path):
    # 30 fps is 3 1/3 centiseconds a frame: delays of 3 or 4 cs, the total right to the cs
    path = write_animation(CLIP, tmp_path / "a.gif", fps=30)
    with Image.open(path) as im:
        delays = []
        for i in range(im.n_frames):
            im.seek(i)
            delays.append(im.info["duration"])
    assert set(delays) <= {30, 40}
    assert all(abs(d - 1000 / 30) <= 10 for d in delays)
    assert sum(delays) == 10 * round(T * 100 / 30)  # 80 cs for 24 frames
    assert read_animation(path)[1] == pytest.approx(30, rel=0.01)


def test_mp4_colour_and_padding(written):
    frames = np.stack(written["mp4"][1]).astype(np.float64)
    picture = frames[:, :H, :W]
    mse = ((picture - flat(CLIP)) ** 2).mean()
    assert 10 * np.log10(255**2 / mse) > 32  # dB; about 36 at crf 18 (chroma of the sharp disc)
    # the padding repeats the last row and column
    assert np.abs(frames[:, H, :W] - frames[:, H - 1, :W]).mean() < 2
    assert np.abs(frames[:, :H, W] - frames[:, :H, W - 1]).mean() < 2


def test_mp4_even_size_is_not_padded_and_alpha_goes_over_background(tmp_path):
    clip = [f[:60, :96] for f in CLIP[:6]]
    path = write_animation(clip, tmp_path / "even.mp4", fps=10, background=(0, 0, 0))
    frames, fps = read_animation(path)
    assert len(frames) == 6 and frames[0].shape == (60, 96, 3) and fps == pytest.approx(10)
    sky = np.stack(frames)[:, :5, :5].astype(float)  # fully transparent: the black background
    assert sky.mean() < 4


@pytest.mark.parametrize("fmt", ["gif", "webp", "apng"])
def test_loop_flag(tmp_path, fmt):
    once = write_animation(CLIP[:4], tmp_path / f"once.{fmt}", fps=FPS, loop=False)
    ever = write_animation(CLIP[:4], tmp_path / f"ever.{fmt}", fps=FPS, loop=True)
    with Image.open(ever) as im:
        assert im.info["loop"] == 0  # forever
    with Image.open(once) as im:
        assert im.info.get("loop") == (None if fmt == "gif" else 1)  # no NETSCAPE block: once


def test_rgb_frames_and_a_stacked_array(tmp_path):
    rgb = np.stack(moving_disc(n=8, alpha=False))  # (T, H, W, 3)
    for name in ("a.apng", "a.gif", "a.webp", "seq"):
        frames, fps = read_animation(write_animation(rgb, tmp_path / name, fps=12))
        assert len(frames) == 8 and frames[0].shape == (H, W, 3)
        assert fps == pytest.approx(12, rel=0.01)  # GIF: 67 cs for 8 frames at 12 fps
    np.testing.assert_array_equal(np.stack(read_animation(tmp_path / "a.apng")[0]), rgb)
    with Image.open(tmp_path / "a.gif") as im:
        assert "transparency" not in im.info


@pytest.mark.parametrize("name", ["one.apng", "one.gif", "one.webp", "one-seq", "one.sheet.png"])
def test_one_frame_clips_read_back_with_their_rate(tmp_path, name):
    # Pillow writes a one-frame APNG as a still PNG; its rate goes in a text chunk
    frame = CLIP[:1]
    fmt = "sheet" if name.endswith(".sheet.png") else None
    path = write_animation(frame, tmp_path / name, fps=12.5, format=fmt)
    frames, fps = read_animation(path, format=fmt)
    assert len(frames) == 1 and fps == pytest.approx(12.5, rel=0.02)
    if name == "one.apng":
        np.testing.assert_array_equal(frames[0], frame[0])


def test_a_still_png_is_not_a_clip(tmp_path):
    Image.fromarray(CLIP[0]).save(tmp_path / "still.png")
    with pytest.raises(InputFileError, match="still.png: a still picture with no frame durations"):
        read_animation(tmp_path / "still.png")


def test_sheet_sidecar(written):
    path = written["sheet"][0]
    meta = json.loads(path.with_suffix(".json").read_text())
    cols, rows = meta["columns"], meta["rows"]
    assert meta["frame_size"] == [W, H] and meta["frame_count"] == T and meta["fps"] == FPS
    assert cols * rows >= T > cols * (rows - 1)
    with Image.open(path) as im:
        assert im.size == (cols * W, rows * H) and im.mode == "RGBA"
    f = meta["frames"][cols + 1]
    assert f["frame"] == {"x": W, "y": H, "w": W, "h": H}
    assert sum(e["duration"] for e in meta["frames"]) == 1000


def test_png_sequence_replaces_its_own_folder_only(tmp_path):
    folder = tmp_path / "seq"
    write_animation(CLIP, folder, fps=FPS)
    write_animation(CLIP[:5], folder, fps=FPS, format="png")
    assert sorted(p.name for p in folder.iterdir()) == [f"frame-{i:05d}.png" for i in range(5)] + ["sequence.json"]
    assert [p.name for p in tmp_path.iterdir()] == ["seq"]  # no temporary folders left
    (folder / "notes.txt").write_text("mine")
    with pytest.raises(ConfigError, match="not a PNG sequence"):
        write_animation(CLIP, folder, fps=FPS)
    assert (folder / "notes.txt").read_text() == "mine"


def test_input_frames_are_not_changed(tmp_path):
    before = [f.copy() for f in CLIP[:5]]
    write_animation(CLIP[:5], tmp_path / "a.gif", fps=FPS)
    write_animation(CLIP[:5], tmp_path / "a.mp4", fps=FPS)
    for a, b in zip(before, CLIP[:5]):
        np.testing.assert_array_equal(a, b)


BAD = [
    ("a.gif", [], {}, "no frames"),
    ("a.gif", [CLIP[0], CLIP[1][:-1]], {}, "frame 1 has shape"),
    ("a.gif", [CLIP[0], CLIP[1][..., :3]], {}, "frame 1 has shape"),
    ("a.webp", [CLIP[0], CLIP[1].astype(np.float32)], {}, "dtype float32"),
    ("a.apng", [CLIP[0][..., 0]], {}, "expected \\(H, W, 3\\)"),
    ("a.bmp", CLIP[:2], {}, "unknown animation suffix"),
    ("a.gif", CLIP[:2], {"format": "avi"}, "unknown animation format"),
    ("a.mp4", CLIP[:2], {"fps": 0}, "fps must be a positive number"),
    ("a.webp", CLIP[:2], {"fps": -3}, "fps must be a positive number"),
    ("frames", CLIP[:2], {"fps": float("nan")}, "fps must be a positive number"),
    ("a.gif", CLIP[:2], {"fps": 60}, "at most 50 frames per second"),
    ("a.mp4", CLIP[:2], {"background": (0, 0)}, "background"),
    ("a.webp", CLIP[:2], {"quality": 101}, "quality"),
    ("s.json", CLIP[:2], {"format": "sheet"}, "sprite sheet is a .png"),
]


@pytest.mark.parametrize(("name", "frames", "options", "message"), BAD)
def test_bad_input_raises_before_writing(tmp_path, name, frames, options, message):
    options = {"fps": FPS, **options}
    with pytest.raises(ConfigError, match=message) as info:
        write_animation(frames, tmp_path / name, **options)
    assert str(tmp_path / name) in str(info.value) and "\n" not in str(info.value)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", ["a.gif", "a.mp4", "frames"])
def test_failure_midway_leaves_nothing(tmp_path, name):
    def progress(done, total, message):
        if done == 3:
            raise RuntimeError("stopped by the user")

    with pytest.raises(RuntimeError, match="stopped"):
        write_animation(CLIP, tmp_path / name, fps=FPS, progress=progress)
    assert list(tmp_path.iterdir()) == []


def test_failure_keeps_the_old_file(tmp_path):
    path = write_animation(CLIP[:4], tmp_path / "a.mp4", fps=FPS)
    old = path.read_bytes()

    def progress(done, total, message):
        if done == 2:
            raise RuntimeError("stopped")

    with pytest.raises(RuntimeError):
        write_animation(CLIP, path, fps=FPS, progress=progress)
    assert path.read_bytes() == old and [p.name for p in tmp_path.iterdir()] == ["a.mp4"]
