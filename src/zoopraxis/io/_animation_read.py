"""Reading animations back: GIF, MP4 and other videos, animated WebP, APNG, PNG sequences and
sprite sheets, as :mod:`zoopraxis.io._animation` writes them (its docstring has each format's
policy).

Conventions: a frame is a ``uint8`` array indexed ``[row, col]``, ``(H, W, 3)`` RGB or
``(H, W, 4)`` RGBA with straight alpha; time is frames per second.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image, ImageSequence

from zoopraxis.errors import InputFileError
from zoopraxis.io._animation import _FRAME_NAME, _VIDEO_SUFFIXES, FPS_KEY, SEQUENCE_SIDECAR


def _still_fps(info: dict) -> float | None:
    """The frame rate a one-frame clip of ours carries (:data:`FPS_KEY`), or None."""
    text = info.get(FPS_KEY)
    if text is None and isinstance(info.get("xmp"), (bytes, str)):
        xmp = info["xmp"].decode("utf-8", "replace") if isinstance(info["xmp"], bytes) else info["xmp"]
        found = re.search(FPS_KEY + r'="([^"]+)"', xmp)
        text = found.group(1) if found else None
    try:
        fps = float(text) if text is not None else None
    except ValueError:
        return None
    return fps if fps is not None and np.isfinite(fps) and fps > 0 else None


def _read_json(path: Path) -> dict[str, Any]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise InputFileError(f"{path}: cannot read JSON ({exc})") from exc
    if not isinstance(data, dict):
        raise InputFileError(f"{path}: expected a JSON object")
    return data


def _as_array(im: Image.Image, alpha: bool) -> np.ndarray:
    return np.asarray(im.convert("RGBA" if alpha else "RGB")).copy()


def _read_pillow(path: Path) -> tuple[list[np.ndarray], float]:
    try:
        im = Image.open(path)
    except OSError as exc:
        raise InputFileError(f"{path}: cannot read as an animation ({exc})") from exc
    with im:
        is_gif = im.format == "GIF"
        alpha = im.mode in ("RGBA", "LA", "PA") or "transparency" in im.info
        frames, delays = [], []
        for frame in ImageSequence.Iterator(im):
            alpha = alpha or frame.mode in ("RGBA", "LA", "PA") or "transparency" in frame.info
            frames.append(frame.copy())
            delay = float(frame.info.get("duration", 0) or 0)
            if is_gif and delay < 20:  # browsers show 0 and 1 cs as 10 cs
                delay = 100.0
            delays.append(delay)
    total = sum(delays)
    if total <= 0 and len(frames) == 1 and (fps := _still_fps(frames[0].info)) is not None:
        return [_as_array(frames[0], alpha)], fps  # our one-frame APNG or WebP
    if total <= 0:
        what = "a still picture" if len(frames) == 1 else f"{len(frames)} frames"
        raise InputFileError(f"{path}: {what} with no frame durations, so no frame rate")
    return [_as_array(f, alpha) for f in frames], len(frames) * 1000.0 / total


def _read_video(path: Path) -> tuple[list[np.ndarray], float]:
    # ffmpeg straight from imageio-ffmpeg's binary: its read_frames leaves the pipes open when
    # ffmpeg has already exited (imageio/imageio-ffmpeg#61, a ResourceWarning per read)
    import subprocess

    import imageio_ffmpeg

    cmd = [imageio_ffmpeg.get_ffmpeg_exe(), "-hide_banner", "-nostdin", "-i", str(path),
           "-map", "0:v:0", "-sws_flags", "accurate_rnd+full_chroma_int", "-f", "rawvideo", "-pix_fmt", "rgb24", "-"]
    done = subprocess.run(cmd, capture_output=True, check=False)
    log = done.stderr.decode("utf-8", "replace")
    output = log.partition("Output #0")[2]
    size = re.search(r"Video: rawvideo.*?, (\d+)x(\d+)", output)
    rate = re.search(r"Video: .*?, ([\d.]+) (?:fps|tbr)", log)
    if done.returncode != 0 or size is None or rate is None:
        last = log.strip().splitlines()[-1] if log.strip() else "no output"
        raise InputFileError(f"{path}: cannot read as a video ({last})")
    w, h = int(size.group(1)), int(size.group(2))
    data = np.frombuffer(done.stdout, np.uint8)
    n = data.size // (h * w * 3)
    frames = list(data[: n * h * w * 3].reshape(n, h, w, 3).copy())
    return frames, float(rate.group(1))


def _read_sheet(path: Path) -> tuple[list[np.ndarray], float]:
    meta = _read_json(path.with_suffix(".json"))
    try:
        w, h = (int(v) for v in meta["frame_size"])
        cols, n, fps = int(meta["columns"]), int(meta["frame_count"]), float(meta["fps"])
    except (KeyError, TypeError, ValueError) as exc:
        raise InputFileError(f"{path.with_suffix('.json')}: not a sprite-sheet sidecar ({exc})") from exc
    with Image.open(path) as im:
        sheet = np.asarray(im.convert("RGBA" if im.mode in ("RGBA", "LA", "PA") else "RGB"))
    frames = []
    for i in range(n):
        r, q = divmod(i, cols)
        frames.append(sheet[r * h : (r + 1) * h, q * w : (q + 1) * w].copy())
    return frames, fps


def _is_sheet(path: Path) -> bool:
    sidecar = path.with_suffix(".json")
    if not sidecar.is_file():
        return False
    try:
        data = json.loads(sidecar.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(data, dict) and {"frame_size", "columns", "frame_count", "fps"} <= data.keys()


def read_animation(path: str | os.PathLike, *, format: str | None = None) -> tuple[list[np.ndarray], float]:
    """Decode a clip that :func:`write_animation` wrote (or any GIF, WebP, APNG or video).

    Parameters
    ----------
    path : path-like
        A ``.gif``, ``.webp``, ``.apng``/``.png``, a video (``.mp4``...), a PNG-sequence
        folder with its ``sequence.json``, or a sprite-sheet ``.png`` with its ``.json``
        sidecar (recognised by the sidecar, or by ``format="sheet"``).
    format : str, optional
        One of :data:`ANIMATION_FORMATS`, to override the guess from the path.

    Returns
    -------
    frames : list of (H, W, 3 or 4) uint8 arrays
        Whole frames (deltas composited): RGBA when some pixel is not fully opaque, else RGB
        (whether or not the file has an alpha channel).
    fps : float
        Frames per second: the frame count over the total duration (for a GIF, delays under
        2 cs count as 10 cs, as browsers show them).
    """
    path = Path(path)
    if not path.exists():
        raise InputFileError(f"{path}: no such file or folder")
    frames, fps = _decode(path, format.lower() if format else None)
    if frames[0].shape[2] == 4 and all(bool((f[..., 3] == 255).all()) for f in frames):
        frames = [np.ascontiguousarray(f[..., :3]) for f in frames]
    return frames, fps


def _decode(path: Path, fmt: str | None) -> tuple[list[np.ndarray], float]:
    if fmt == "png" or (fmt is None and path.is_dir()):
        sidecar = _read_json(path / SEQUENCE_SIDECAR)
        names = sorted(p for p in path.iterdir() if _FRAME_NAME.fullmatch(p.name))
        if not names:
            raise InputFileError(f"{path}: no frame-NNNNN.png files in the folder")
        frames = []
        for name in names:
            with Image.open(name) as im:
                frames.append(_as_array(im, im.mode in ("RGBA", "LA", "PA") or "transparency" in im.info))
        try:
            return frames, float(sidecar["fps"])
        except (KeyError, TypeError, ValueError) as exc:
            raise InputFileError(f"{path / SEQUENCE_SIDECAR}: no frame rate ({exc!r})") from exc
    if fmt == "sheet" or (fmt is None and path.suffix.lower() == ".png" and _is_sheet(path)):
        return _read_sheet(path)
    if fmt == "mp4" or (fmt is None and path.suffix.lower() in _VIDEO_SUFFIXES):
        return _read_video(path)
    return _read_pillow(path)
