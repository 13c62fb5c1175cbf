"""Wavefront OBJ: a :class:`~zoopraxis.body.Mesh` as ``v``, ``vn`` and ``f v//vn`` lines.

One ``o <model>`` and a ``g <part>`` before each part's faces; indices 1-based and shared by
positions and normals (``f a//a b//b c//c``); coordinates in metres, Y up, as placed in the
model (no per-part transforms: OBJ has none).
"""

from __future__ import annotations

import re

import numpy as np

from zoopraxis.body._mesh import Mesh


def _name(text: str) -> str:
    return re.sub(r"\s+", "_", text.strip()) or "_"


def _rows(prefix: str, a: np.ndarray) -> str:
    a = np.asarray(a, dtype=np.float64) + 0.0  # -0.0 + 0.0 is 0.0: no "-0" in the file
    return "".join(f"{prefix} {x:.7g} {y:.7g} {z:.7g}\n" for x, y, z in a)


def encode_obj(mesh: Mesh) -> bytes:
    """``mesh`` as an OBJ file (UTF-8 text).

    Parameters
    ----------
    mesh : Mesh
        The model (metres, Y up, as OBJ has no unit of its own).

    Returns
    -------
    bytes
        The ``.obj`` file: vertices, normals and one group per part.
    """
    out = [f"# {mesh.name}: {len(mesh.parts)} part(s), metres, Y up; written by zoopraxis\n",
           f"o {_name(mesh.name)}\n", _rows("v", mesh.vertices), _rows("vn", mesh.normals)]
    face_part = mesh.face_part
    for i, part in enumerate(mesh.parts):
        out.append(f"g {_name(part)}\n")
        f = mesh.faces[face_part == i] + 1
        out.append("".join(f"f {a}//{a} {b}//{b} {c}//{c}\n" for a, b, c in f))
    return "".join(out).encode("utf-8")
