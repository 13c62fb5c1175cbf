"""A strip of evenly spaced frames of a clip, side by side, as one PNG (the README's pictures).

Usage, from the repository root::

    .venv/bin/python examples/motion/strip.py CLIP.gif OUT.png [--frames 4] [--width 320]
"""

from __future__ import annotations

import argparse

import imageio.v3 as iio
import numpy as np
from PIL import Image


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("clip")
    ap.add_argument("out")
    ap.add_argument("--frames", type=int, default=4)
    ap.add_argument("--width", type=int, default=320, help="width of each frame in the strip, pixels")
    a = ap.parse_args()
    clip = iio.imread(a.clip, index=None)[..., :3]
    picks = np.linspace(0, len(clip) - 1, a.frames).round().astype(int)
    h = round(clip.shape[1] * a.width / clip.shape[2])
    tiles = [Image.fromarray(clip[i]).resize((a.width, h), Image.LANCZOS) for i in picks]
    strip = Image.new("RGB", (a.width * len(tiles) + 4 * (len(tiles) - 1), h), "white")
    for k, tile in enumerate(tiles):
        strip.paste(tile, (k * (a.width + 4), 0))
    strip.save(a.out, optimize=True)


if __name__ == "__main__":
    main()
