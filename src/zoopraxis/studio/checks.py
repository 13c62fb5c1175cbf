"""Checks of the studio's request bodies beyond the project schema: a box, strokes, regions
and contours wholly inside their picture, a trajectory near it, and a render request's
formats and settings.

Conventions: boxes are ``(x0, y0, x1, y1)`` pixels of the picture, ``x`` the column (origin at
the centre of the top-left pixel, y down).
"""

from __future__ import annotations

import json

import numpy as np

from zoopraxis.errors import ConfigError

#: Formats the page may ask the render for (the render issue's clips and the PNG frames).
EXPORTS = ("gif", "mp4", "webp", "apng", "png")


def check_inside(box, shape, *, name: str = "box") -> None:
    """Refuse a box that is not wholly inside its picture (the page clamps what it draws).

    Parameters
    ----------
    box : (x0, y0, x1, y1)
        Pixels, ``x`` the column (origin at the centre of the top-left pixel).
    shape : (int, int)
        The picture's ``(rows, cols)``.
    name : str, keyword-only
        How the error names the box.

    Raises
    ------
    ConfigError
        A corner outside ``[-0.5, cols - 0.5] x [-0.5, rows - 0.5]``.
    """
    rows, cols = shape[:2]
    x0, y0, x1, y1 = box
    if not (-0.5 <= x0 and -0.5 <= y0 and x1 <= cols - 0.5 and y1 <= rows - 0.5):
        raise ConfigError(f"{name}: {[float(v) for v in box]} is not inside the picture "
                          f"(x in [-0.5, {cols - 0.5}], y in [-0.5, {rows - 0.5}])")


def check_points_inside(xy, shape, *, name: str, margin: float = 0.0) -> None:
    """Refuse points outside their picture, or farther outside it than ``margin`` times its
    size (a trajectory may lead an animal out of the frame, not a mile away).

    Parameters
    ----------
    xy : (n, 2) array-like
        ``(x, y)`` pixels (origin at the centre of the top-left pixel, y down).
    shape : (int, int)
        The picture's ``(rows, cols)``.
    name : str, keyword-only
        How the error names the points (``body.fg[0]``).
    margin : float, keyword-only
        How far outside they may lie, as a share of the picture's width and height.

    Raises
    ------
    ConfigError
        The first point outside, by its number.
    """
    rows, cols = shape[:2]
    lo = np.array([-0.5 - margin * cols, -0.5 - margin * rows])
    hi = np.array([cols - 0.5 + margin * cols, rows - 0.5 + margin * rows])
    pts = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    bad = np.flatnonzero(((pts < lo) | (pts > hi)).any(axis=1))
    if len(bad):
        where = "inside the picture" if margin == 0 else f"within {margin:g} picture sizes of the picture"
        raise ConfigError(f"{name}[{bad[0]}]: {pts[bad[0]].tolist()} is not {where} "
                          f"(x in [{lo[0]:g}, {hi[0]:g}], y in [{lo[1]:g}, {hi[1]:g}])")


def render_request(body) -> tuple[list[str], object]:
    """The formats and :class:`~zoopraxis.project.render.RenderConfig` of a render request
    ``{"formats": [...], "fps", "seconds", "rate", "blur", "size": [w, h], "loop"}``.

    Parameters
    ----------
    body : dict

    Raises
    ------
    ConfigError
        An unknown key or format, a bad value.
    """
    from zoopraxis.project.render import RenderConfig

    if not isinstance(body, dict):
        raise ConfigError("body: expected a JSON object")
    allowed = {"formats", "fps", "seconds", "rate", "blur", "size", "loop"}
    unknown = sorted(set(body) - allowed)
    if unknown:
        raise ConfigError(f"body.{unknown[0]}: unknown key (expected {', '.join(sorted(allowed))})")
    formats = body.get("formats", ["gif"])
    if not (isinstance(formats, list) and formats and all(f in EXPORTS for f in formats)):
        raise ConfigError(f"body.formats: expected a list of {', '.join(EXPORTS)}, got {json.dumps(formats)}")
    numbers = {}
    for key in ("fps", "seconds", "rate"):
        v = body.get(key)
        if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 <= v < 1e4):
            raise ConfigError(f"body.{key}: expected a number in [0, 10000), got {json.dumps(v)}")
        numbers[key] = v
    blur, size, loop = body.get("blur"), body.get("size"), body.get("loop")
    if blur is not None and (isinstance(blur, bool) or not isinstance(blur, int) or not 1 <= blur <= 64):
        raise ConfigError(f"body.blur: expected an integer in 1..64, got {json.dumps(blur)}")
    if size is not None:
        if not (isinstance(size, list) and len(size) == 2 and all(isinstance(v, int) and not isinstance(v, bool)
                                                                  and 8 <= v <= 8192 for v in size)):
            raise ConfigError(f"body.size: expected [width, height] in 8..8192, got {json.dumps(size)}")
        size = tuple(size)
    if loop is not None and not isinstance(loop, bool):
        raise ConfigError(f"body.loop: expected true or false, got {json.dumps(loop)}")
    return list(dict.fromkeys(formats)), RenderConfig(blur=blur, size=size, loop=loop, **numbers)
