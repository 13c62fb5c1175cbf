"""Writing animations (:mod:`zoopraxis.io._animation_read` reads them back): GIF, MP4 (H.264), animated WebP, APNG, PNG sequence, sheet.

Conventions: a frame is a ``uint8`` array indexed ``[row, col]``, ``(H, W, 3)`` RGB or
``(H, W, 4)`` RGBA with straight (not premultiplied) alpha; a clip is a sequence of frames of
one shape, or a ``(T, H, W, C)`` array. Time is given as frames per second.

Policies, per format:

- **GIF** (Pillow): one global palette for the whole clip, so colours do not flicker from frame
  to frame. It is taken from a sample of the pixels of (up to 64 evenly spaced) frames: the
  exact colours when there are few enough, otherwise median cut (libimagequant when Pillow has
  it) refined by k-means. No dithering by default (dithering crawls from frame to frame);
  ``dither=True`` gives Floyd-Steinberg. Alpha is binary: a pixel is transparent when its
  alpha is below 128, and opaque edge pixels with partial alpha are composited over
  ``background`` (a matte); the transparent index is written only when some pixel needs it.
  GIF stores delays in centiseconds, so frame ``k`` lasts ``round(100 (k+1) / fps) -
  round(100 k / fps)`` cs: every delay is within 1 cs of ``100 / fps`` and the total is within
  half a centisecond of ``T / fps``. Browsers show delays under 2 cs as 10 cs, so GIF refuses
  ``fps > 50``.
- **MP4**: H.264 (libx264, ``crf``) in yuv420p through imageio's ffmpeg plugin (the ffmpeg that
  imageio-ffmpeg bundles). yuv420p needs even sizes: an odd width or height is padded by one
  column or row repeating the last one (never the plugin's silent resize to multiples of 16),
  so a 97x61 clip decodes as 98x62 with the picture at the top left. Alpha is composited over
  ``background``. Colour is converted and tagged as BT.709, limited range. MP4 has no loop flag.
- **WebP** (Pillow, libwebp): lossless by default (``quality=None``), lossy with
  ``quality=0..100``; alpha kept (libwebp may change the colour under fully transparent pixels).
  Delays are whole milliseconds, rounded the same way as GIF's centiseconds.
- **APNG** (Pillow): lossless, alpha kept; delays are exact fractions ``1 / fps`` of a second
  (when ``fps`` is a ratio with a denominator up to 65535). ``.apng`` and ``.png`` both write an
  APNG; viewers without APNG support show its first frame.
- **PNG sequence** (``format="png"``, or a path without a suffix, or an existing folder): a
  folder of ``frame-00000.png``, ``frame-00001.png``... plus ``sequence.json`` with the frame
  rate and size.
- **Sprite sheet** (``format="sheet"``, a ``.png`` path): the frames in a grid, left to right
  then top to bottom, plus ``<stem>.json`` beside it with the frame size, the grid, the frame
  rate, and a ``frames`` list in the JSON-array layout that TexturePacker, Aseprite and Phaser
  use (``frame: {x, y, w, h}`` and ``duration`` in milliseconds).

GIF, APNG and WebP encoders merge a frame identical to the one before it into a longer delay,
so such a clip decodes with fewer frames (the same total duration). A one-frame APNG or WebP
is a still picture to Pillow; it carries its frame rate in a PNG text chunk or XMP
(:data:`FPS_KEY`), so it reads back as a one-frame clip.

Writes are atomic: a file is encoded in memory (or, for MP4, into a temporary file beside the
target) and renamed into place; a PNG sequence is written into a temporary folder that is then
renamed. A failure leaves nothing new at the target path.
"""

from __future__ import annotations

import logging
import math
import os
import re
from collections.abc import Iterable
from fractions import Fraction
from io import BytesIO
from numbers import Real
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image, features

from zoopraxis.errors import ConfigError
from zoopraxis.progress import Progress
from zoopraxis.io._atomic import (
    atomic_folder,
    atomic_output,
    atomic_write_bytes,
    encode_json,
)
from zoopraxis.io._pictures import encode_png

logger = logging.getLogger(__name__)

#: PNG text chunk (and XMP attribute, for WebP) holding the frame rate of a one-frame clip:
#: Pillow writes one frame as a still PNG or WebP, without frame durations.
FPS_KEY = "zoopraxis:fps"
_FPS_XMP = ('<x:xmpmeta xmlns:x="adobe:ns:meta/"><rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#">'
            '<rdf:Description xmlns:zoopraxis="urn:zoopraxis:1" zoopraxis:fps="{fps!r}"/></rdf:RDF></x:xmpmeta>')

#: The formats ``write_animation`` writes (``"png"`` is a PNG sequence in a folder).
ANIMATION_FORMATS = ("gif", "mp4", "webp", "apng", "png", "sheet")

#: File suffix -> format, for ``format=None``. A path without a suffix is a PNG sequence.
ANIMATION_SUFFIXES = {".gif": "gif", ".mp4": "mp4", ".webp": "webp", ".apng": "apng", ".png": "apng"}

#: The highest frame rate a GIF can show (delays of 2 centiseconds).
GIF_MAX_FPS = 50.0

#: The sidecar a PNG sequence folder holds.
SEQUENCE_SIDECAR = "sequence.json"

_FRAME_NAME = re.compile(r"frame-\d{5,}\.png")
_VIDEO_SUFFIXES = (".mp4", ".m4v", ".mov", ".mkv", ".webm", ".avi")
_PALETTE_SAMPLE = 500_000  # pixels the GIF palette is built from
_PALETTE_FRAMES = 64  # frames that sample is drawn from


# --------------------------------------------------------------------------- validation


def _check_frames(frames: Any, path: Path) -> list[np.ndarray]:
    if isinstance(frames, np.ndarray):
        if frames.ndim != 4:
            raise ConfigError(
                f"{path}: expected frames as a (T, H, W, C) array or a list of (H, W, C) "
                f"arrays, got one array of shape {frames.shape}"
            )
        frames = list(frames)
    elif isinstance(frames, Iterable):
        frames = list(frames)
    else:
        raise ConfigError(f"{path}: expected a sequence of frames, got {type(frames).__name__}")
    if not frames:
        raise ConfigError(f"{path}: no frames to write; give at least one frame")
    first = None
    for i, frame in enumerate(frames):
        if not isinstance(frame, np.ndarray):
            raise ConfigError(f"{path}: frame {i} is a {type(frame).__name__}, expected a NumPy array")
        if frame.dtype != np.uint8:
            raise ConfigError(
                f"{path}: frame {i} has dtype {frame.dtype}, expected uint8 "
                "(convert with np.round(frame * 255).astype(np.uint8))"
            )
        if frame.ndim != 3 or frame.shape[2] not in (3, 4) or 0 in frame.shape:
            raise ConfigError(
                f"{path}: frame {i} has shape {frame.shape}, expected (H, W, 3) RGB or (H, W, 4) RGBA"
            )
        if first is None:
            first = frame.shape
        elif frame.shape != first:
            raise ConfigError(
                f"{path}: frame {i} has shape {frame.shape} but frame 0 has {first}; "
                "every frame must have one size and channel count"
            )
    return frames


def _check_fps(fps: Any, path: Path, fmt: str) -> float:
    if isinstance(fps, bool) or not isinstance(fps, Real) or not math.isfinite(fps) or fps <= 0:
        raise ConfigError(f"{path}: fps must be a positive number, got {fps!r}")
    if fmt == "gif" and fps > GIF_MAX_FPS:
        raise ConfigError(
            f"{path}: a GIF shows at most {GIF_MAX_FPS:g} frames per second, got fps={fps!r}; "
            "lower --fps or write mp4/webp/apng"
        )
    return float(fps)


def _check_colour(value: Any, path: Path) -> tuple[int, int, int]:
    try:
        rgb = tuple(int(v) for v in value)
    except (TypeError, ValueError):
        rgb = ()
    if len(rgb) != 3 or not all(0 <= v <= 255 for v in rgb):
        raise ConfigError(f"{path}: background must be an (r, g, b) of integers 0-255, got {value!r}")
    return rgb  # type: ignore[return-value]


def animation_format(path: Path, format: str | None = None) -> str:
    """The format an animation written to ``path`` takes: ``format`` checked, or the one its
    suffix names (a folder or no suffix: a PNG sequence).

    Raises :class:`ConfigError` for an unknown suffix or format, a PNG sequence aimed at a
    file, or a folder holding files that are not frames, so that a command can refuse the
    output before any work.
    """
    if format is None:
        if path.is_dir() or not path.suffix:
            fmt = "png"
        else:
            fmt = ANIMATION_SUFFIXES.get(path.suffix.lower(), "")
            if not fmt:
                known = ", ".join(ANIMATION_SUFFIXES)
                raise ConfigError(
                    f"{path}: unknown animation suffix {path.suffix!r}; use one of {known}, "
                    "a folder for a PNG sequence, or give format="
                )
    else:
        fmt = str(format).lower()
        if fmt not in ANIMATION_FORMATS:
            raise ConfigError(
                f"{path}: unknown animation format {format!r}; expected one of "
                f"{', '.join(ANIMATION_FORMATS)}"
            )
    if fmt == "png":
        if path.exists() and not path.is_dir():
            raise ConfigError(f"{path}: a PNG sequence goes into a folder, but this is a file")
        if path.is_dir():
            others = sorted(
                p.name for p in path.iterdir()
                if not (_FRAME_NAME.fullmatch(p.name) or p.name == SEQUENCE_SIDECAR)
            )
            if others:
                raise ConfigError(
                    f"{path}: the folder holds files that are not a PNG sequence ({others[0]}...); "
                    "choose an empty or new folder"
                )
    elif path.is_dir():
        raise ConfigError(f"{path}: is a folder; a {fmt} animation needs a file name")
    if fmt == "sheet" and path.suffix.lower() != ".png":
        raise ConfigError(f"{path}: a sprite sheet is a .png file, got suffix {path.suffix!r}")
    return fmt


# --------------------------------------------------------------------------- timing


def _delays(n: int, fps: float, ticks_per_second: int) -> list[int]:
    """Whole-tick delays whose running sum stays within half a tick of the true times."""
    ends = [math.floor(k * ticks_per_second / fps + 0.5) for k in range(n + 1)]
    return [b - a for a, b in zip(ends, ends[1:])]


# --------------------------------------------------------------------------- GIF


def _flatten(frame: np.ndarray, background: tuple[int, int, int]) -> np.ndarray:
    """RGB with alpha composited over ``background`` (a new array; RGB frames as they are)."""
    if frame.shape[2] == 3:
        return frame
    alpha = frame[..., 3:].astype(np.float32) / 255.0
    out = frame[..., :3] * alpha + np.asarray(background, np.float32) * (1.0 - alpha)
    return np.round(out).astype(np.uint8)


def _codes(rgb: np.ndarray) -> np.ndarray:
    rgb = rgb.reshape(-1, 3).astype(np.uint32)
    return (rgb[:, 0] << 16) | (rgb[:, 1] << 8) | rgb[:, 2]


def _gif_palette(flat: list[np.ndarray], opaque: list[np.ndarray] | None, colours: int) -> np.ndarray:
    """(K, 3) uint8 distinct colours, K <= ``colours``, for every frame of the clip."""
    n = len(flat)
    picks = np.unique(np.linspace(0, n - 1, min(n, _PALETTE_FRAMES)).round().astype(int))
    pixels = sum(flat[i].shape[0] * flat[i].shape[1] for i in picks)
    step = max(1, math.ceil(pixels / _PALETTE_SAMPLE))
    parts = []
    for i in picks:
        px = flat[i].reshape(-1, 3)
        if opaque is not None:
            px = px[opaque[i].ravel()]
        parts.append(px[::step])
    sample = np.concatenate(parts) if parts else np.zeros((0, 3), np.uint8)
    if len(sample) == 0:  # nothing opaque anywhere: one colour is enough
        return np.zeros((1, 3), np.uint8)
    codes = np.unique(_codes(sample))
    if len(codes) <= colours:
        return np.stack([(codes >> 16) & 255, (codes >> 8) & 255, codes & 255], 1).astype(np.uint8)
    method = Image.Quantize.LIBIMAGEQUANT if features.check("libimagequant") else Image.Quantize.MEDIANCUT
    sample_im = Image.fromarray(np.ascontiguousarray(sample.reshape(-1, 1, 3)))
    q = sample_im.quantize(colors=colours, method=method, kmeans=3, dither=Image.Dither.NONE)
    used = np.unique(np.asarray(q))
    palette = np.asarray(q.getpalette(), np.uint8).reshape(-1, 3)[used]
    _, first = np.unique(_codes(palette), return_index=True)
    return palette[np.sort(first)]


def _spare_colour(palette: np.ndarray, wish: tuple[int, int, int]) -> tuple[int, int, int]:
    """``wish``, or the nearest colour to it that the palette does not hold."""
    taken = set(_codes(palette).tolist())
    for d in range(256):
        for c in ((wish[0], wish[1], wish[2] ^ d), (wish[0], wish[1] ^ d, wish[2]), (wish[0] ^ d, wish[1], wish[2])):
            if (c[0] << 16 | c[1] << 8 | c[2]) not in taken:
                return c
    raise AssertionError("a palette of at most 255 colours leaves a colour free")  # unreachable


def encode_gif(
    frames: list[np.ndarray],
    *,
    fps: float,
    loop: bool = True,
    background: tuple[int, int, int] = (255, 255, 255),
    dither: bool = False,
    progress: Progress | None = None,
) -> bytes:
    """Encode checked frames as an animated GIF with one global palette (see module notes)."""
    n = len(frames)
    has_alpha = frames[0].shape[2] == 4 and any(bool((f[..., 3] < 128).any()) for f in frames)
    flat = [_flatten(f, background) for f in frames]
    opaque = [f[..., 3] >= 128 for f in frames] if has_alpha else None
    palette = _gif_palette(flat, opaque, 255 if has_alpha else 256)
    k = len(palette)
    if has_alpha:
        palette = np.vstack([palette, np.asarray(_spare_colour(palette, background), np.uint8)])
    palette_bytes = palette.tobytes()
    palette_im = Image.new("P", (1, 1))
    palette_im.putpalette(palette[:k].tobytes())
    mode = Image.Dither.FLOYDSTEINBERG if dither else Image.Dither.NONE
    h, w = frames[0].shape[:2]
    images = []
    for i, rgb in enumerate(flat):
        index = np.asarray(Image.fromarray(rgb).quantize(palette=palette_im, dither=mode))
        if has_alpha:
            index = np.where(opaque[i], index, k).astype(np.uint8)
        im = Image.frombytes("P", (w, h), np.ascontiguousarray(index).tobytes())
        im.putpalette(palette_bytes)
        images.append(im)
        if progress is not None:
            progress(i + 1, n, f"frame {i + 1}")
    options: dict[str, Any] = {
        "save_all": True,
        "append_images": images[1:],
        "duration": [10 * d for d in _delays(n, fps, 100)],
        "palette": palette_bytes,
        "optimize": False,
        # with transparency each frame must clear the last one (restore to background)
        "disposal": 2 if has_alpha else 1,
    }
    if loop:
        options["loop"] = 0
    if has_alpha:
        options["transparency"] = k
    buf = BytesIO()
    images[0].save(buf, format="GIF", **options)
    return buf.getvalue()


# --------------------------------------------------------------------------- WebP, APNG


def _pil_frames(frames: list[np.ndarray]) -> list[Image.Image]:
    return [Image.fromarray(np.ascontiguousarray(f)) for f in frames]


def encode_webp(
    frames: list[np.ndarray], *, fps: float, loop: bool = True, quality: int | None = None
) -> bytes:
    """Encode checked frames as an animated WebP: lossless when ``quality`` is None."""
    images = _pil_frames(frames)
    buf = BytesIO()
    images[0].save(
        buf,
        format="WEBP",
        save_all=True,
        append_images=images[1:],
        duration=_delays(len(images), fps, 1000),
        loop=0 if loop else 1,
        lossless=quality is None,
        quality=100 if quality is None else int(quality),
        method=4,
        background=(0, 0, 0, 0),
        **({"xmp": _FPS_XMP.format(fps=float(fps)).encode()} if len(images) == 1 else {}),
    )
    return buf.getvalue()


def encode_apng(frames: list[np.ndarray], *, fps: float, loop: bool = True) -> bytes:
    """Encode checked frames as an APNG, alpha kept, each frame shown ``1 / fps`` seconds."""
    images = _pil_frames(frames)
    # Pillow writes Fraction(duration / 1000).limit_denominator(65535) for each delay
    delay_ms = float(Fraction(1 / fps).limit_denominator(65535) * 1000)
    buf = BytesIO()
    if len(images) == 1:  # Pillow writes one frame as a still PNG: keep the rate in a text chunk
        from PIL.PngImagePlugin import PngInfo

        info = PngInfo()
        info.add_text(FPS_KEY, repr(float(fps)))
        images[0].save(buf, format="PNG", pnginfo=info)
        return buf.getvalue()
    images[0].save(
        buf,
        format="PNG",
        save_all=True,
        append_images=images[1:],
        duration=[delay_ms] * len(images),
        loop=0 if loop else 1,
        disposal=0,  # APNG_DISPOSE_OP_NONE
        blend=0,  # APNG_BLEND_OP_SOURCE: each frame replaces its region, alpha included
        default_image=False,
    )
    return buf.getvalue()


# --------------------------------------------------------------------------- sheet


def _sheet_columns(n: int, h: int, w: int) -> int:
    """Columns that make the sheet about square."""
    return max(1, min(n, math.ceil(math.sqrt(n * h / w))))


def encode_sheet(
    frames: list[np.ndarray],
    *,
    fps: float,
    loop: bool = True,
    columns: int | None = None,
    image_name: str = "sheet.png",
) -> tuple[bytes, dict[str, Any]]:
    """Lay checked frames out in a grid; return the PNG bytes and the JSON sidecar's content.

    Frame ``i`` sits at column ``i % columns``, row ``i // columns``; empty cells are
    transparent (RGBA) or black (RGB).
    """
    n = len(frames)
    h, w, c = frames[0].shape
    cols = columns or _sheet_columns(n, h, w)
    rows = math.ceil(n / cols)
    sheet = np.zeros((rows * h, cols * w, c), np.uint8)
    delays = _delays(n, fps, 1000)
    entries = []
    for i, frame in enumerate(frames):
        r, q = divmod(i, cols)
        sheet[r * h : (r + 1) * h, q * w : (q + 1) * w] = frame
        entries.append({
            "filename": f"frame-{i:05d}",
            "frame": {"x": q * w, "y": r * h, "w": w, "h": h},
            "duration": delays[i],
        })
    meta = {
        "image": image_name,
        "frame_size": [w, h],
        "columns": cols,
        "rows": rows,
        "frame_count": n,
        "fps": fps,
        "loop": bool(loop),
        "frames": entries,
        "meta": {
            "app": "zoopraxis",
            "image": image_name,
            "size": {"w": cols * w, "h": rows * h},
            "format": "RGBA8888" if c == 4 else "RGB888",
            "scale": "1",
        },
    }
    return encode_png(sheet), meta


# --------------------------------------------------------------------------- MP4


def _even(frame: np.ndarray) -> np.ndarray:
    h, w = frame.shape[:2]
    if h % 2 == 0 and w % 2 == 0:
        return frame
    return np.pad(frame, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge")


def _write_mp4(
    frames: list[np.ndarray],
    path: Path,
    *,
    fps: float,
    background: tuple[int, int, int],
    crf: int,
    progress: Progress | None,
) -> None:
    try:
        import imageio.v2 as imageio
        import imageio_ffmpeg
    except ImportError as exc:  # pragma: no cover - both are dependencies
        raise ImportError("writing MP4 needs imageio and imageio-ffmpeg: pip install imageio imageio-ffmpeg") from exc
    imageio_ffmpeg.get_ffmpeg_exe()  # the plugin's ffmpeg: fail here, before any file exists
    n = len(frames)
    output_params = [
        "-crf", str(int(crf)),
        "-preset", "medium",
        # convert with the BT.709 matrix (not swscale's BT.601 default) and tag it so
        "-vf", "scale=out_color_matrix=bt709:out_range=tv,"
        "setparams=colorspace=bt709:color_primaries=bt709:color_trc=bt709:range=tv",
        "-movflags", "+faststart",
    ]
    with atomic_output(path, suffix=".mp4") as tmp:
        writer = imageio.get_writer(
            tmp,
            format="FFMPEG",
            mode="I",
            fps=fps,
            codec="libx264",
            pixelformat="yuv420p",
            quality=None,  # the rate is set by -crf
            macro_block_size=2,  # frames come padded to even sizes: never resized
            output_params=output_params,
            ffmpeg_log_level="error",
        )
        try:
            for i, frame in enumerate(frames):
                writer.append_data(_even(_flatten(frame, background)))
                if progress is not None:
                    progress(i + 1, n, f"frame {i + 1}")
        finally:
            writer.close()


# --------------------------------------------------------------------------- writing


def write_animation(
    frames: Iterable[np.ndarray] | np.ndarray,
    path: str | os.PathLike,
    *,
    fps: float,
    format: str | None = None,
    loop: bool = True,
    background: tuple[int, int, int] = (255, 255, 255),
    quality: int | None = None,
    crf: int = 18,
    dither: bool = False,
    columns: int | None = None,
    progress: Progress | None = None,
) -> Path:
    """Write a clip as GIF, MP4, animated WebP, APNG, a PNG sequence or a sprite sheet.

    Parameters
    ----------
    frames : sequence of (H, W, 3 or 4) uint8 arrays, or a (T, H, W, C) uint8 array
        RGB or straight-alpha RGBA, all of one shape, indexed ``[row, col]``. An iterator is
        read to the end (to check every frame) before anything is written.
    path : path-like
        The file to write (the format comes from its suffix, see :data:`ANIMATION_SUFFIXES`),
        or a folder for a PNG sequence.
    fps : float
        Frames per second, > 0 (at most 50 for GIF).
    format : {"gif", "mp4", "webp", "apng", "png", "sheet"}, optional
        Overrides the suffix; ``"png"`` is a PNG sequence in the folder ``path``, ``"sheet"``
        one sprite-sheet PNG with a ``.json`` sidecar of the same stem.
    loop : bool
        Play forever (GIF, WebP, APNG; kept in the sheet's and sequence's JSON) or once.
    background : (r, g, b)
        What alpha is composited over where the format cannot keep it: MP4 everywhere, GIF
        at partly transparent pixels that stay opaque.
    quality : int 0-100, optional
        WebP only: None is lossless, a number is lossy at that quality.
    crf : int 0-51
        MP4 only: x264's constant rate factor (lower is better; 18 looks lossless).
    dither : bool
        GIF only: Floyd-Steinberg dithering against the global palette.
    columns : int, optional
        Sheet only: frames per row (default: about square).
    progress : callable, optional
        ``progress(done, total, message)`` after each frame is encoded (:mod:`zoopraxis.progress`).

    Returns
    -------
    Path
        The path written.

    Raises
    ------
    ConfigError
        No frames, frames of different shapes or a dtype other than uint8, an unknown format
        or suffix, fps <= 0, a bad option: raised before anything is written.

    Notes
    -----
    Conventions, and how each format stores colour, alpha, size and time: see the module
    docstring of :mod:`zoopraxis.io._animation`. MP4 pads odd sizes to even.
    """
    path = Path(path)
    fmt = animation_format(path, format)
    fps = _check_fps(fps, path, fmt)
    background = _check_colour(background, path)
    if quality is not None and (isinstance(quality, bool) or not isinstance(quality, Real) or not 0 <= quality <= 100):
        raise ConfigError(f"{path}: quality must be None (lossless) or a number 0-100, got {quality!r}")
    if isinstance(crf, bool) or not isinstance(crf, Real) or not 0 <= crf <= 51:
        raise ConfigError(f"{path}: crf must be a number 0-51, got {crf!r}")
    if columns is not None and (isinstance(columns, bool) or not isinstance(columns, int) or columns < 1):
        raise ConfigError(f"{path}: columns must be a positive integer, got {columns!r}")
    frames = _check_frames(frames, path)
    n = len(frames)
    h, w = frames[0].shape[:2]
    logger.debug("writing %d frames of %dx%d at %g fps as %s to %s", n, w, h, fps, fmt, path)

    if fmt == "gif":
        atomic_write_bytes(path, encode_gif(frames, fps=fps, loop=loop, background=background,
                                            dither=dither, progress=progress))
    elif fmt == "webp":
        atomic_write_bytes(path, encode_webp(frames, fps=fps, loop=loop, quality=quality))
    elif fmt == "apng":
        atomic_write_bytes(path, encode_apng(frames, fps=fps, loop=loop))
    elif fmt == "mp4":
        _write_mp4(frames, path, fps=fps, background=background, crf=crf, progress=progress)
    elif fmt == "sheet":
        png, meta = encode_sheet(frames, fps=fps, loop=loop, columns=columns, image_name=path.name)
        sidecar = encode_json(meta)
        atomic_write_bytes(path, png)
        atomic_write_bytes(path.with_suffix(".json"), sidecar)
    else:  # png sequence
        with atomic_folder(path) as tmp:
            for i, frame in enumerate(frames):
                (tmp / f"frame-{i:05d}.png").write_bytes(encode_png(frame))
                if progress is not None:
                    progress(i + 1, n, f"frame {i + 1}")
            (tmp / SEQUENCE_SIDECAR).write_bytes(encode_json({
                "fps": fps, "frame_count": n, "frame_size": [w, h], "loop": bool(loop),
                "pattern": "frame-%05d.png",
            }))
    if progress is not None and fmt in ("webp", "apng", "sheet"):
        progress(n, n)
    return path
