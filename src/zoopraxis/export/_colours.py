"""Part colours shared by the exporters and the preview: matplotlib's ``tab10`` cycle.

Conventions: sRGB in [0, 1] (what VRML's ``diffuseColor`` and the preview use); glTF's
``baseColorFactor`` takes the linear values (:func:`linear`).
"""

from __future__ import annotations

import numpy as np

#: matplotlib's tab10, sRGB.
TAB10 = np.array([[0x1F, 0x77, 0xB4], [0xFF, 0x7F, 0x0E], [0x2C, 0xA0, 0x2C], [0xD6, 0x27, 0x28],
                  [0x94, 0x67, 0xBD], [0x8C, 0x56, 0x4B], [0xE3, 0x77, 0xC2], [0x7F, 0x7F, 0x7F],
                  [0xBC, 0xBD, 0x22], [0x17, 0xBE, 0xCF]], np.float64) / 255.0


def part_colour(i: int) -> tuple[float, float, float]:
    """The sRGB colour of part ``i`` (the preview's).

    Parameters
    ----------
    i : int
        The part's index.

    Returns
    -------
    (r, g, b) float in [0, 1]
    """
    return tuple(float(c) for c in TAB10[int(i) % len(TAB10)])


def linear(srgb) -> tuple[float, ...]:
    """sRGB values in [0, 1] to linear light (IEC 61966-2-1).

    Parameters
    ----------
    srgb : sequence of float
        Each in [0, 1].

    Returns
    -------
    tuple of float
    """
    c = np.asarray(srgb, np.float64)
    return tuple(float(v) for v in np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4))
