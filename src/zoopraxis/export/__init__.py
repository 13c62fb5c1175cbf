"""3D models to files: glTF 2.0 (``.glb``, ``.gltf``), VRML 2.0 (``.wrl``), Wavefront OBJ.

One module per format, each with a pure ``encode_*(mesh) -> bytes``; :data:`ENCODERS` maps a
file suffix to its encoder and :func:`write_model` writes atomically by suffix. Every format is
in metres with Y up (see :mod:`zoopraxis.body._mesh`).
"""

from __future__ import annotations

import os
from pathlib import Path

from zoopraxis.body._mesh import Mesh
from zoopraxis.errors import ConfigError
from zoopraxis.export.gltf import encode_glb, encode_gltf
from zoopraxis.export.obj import encode_obj
from zoopraxis.export.vrml import encode_vrml

#: File suffix -> encoder.
ENCODERS = {".glb": encode_glb, ".gltf": encode_gltf, ".wrl": encode_vrml, ".obj": encode_obj}

#: The suffixes :func:`write_model` knows.
MODEL_SUFFIXES = tuple(ENCODERS)


def model_suffix(path: str | os.PathLike) -> str:
    """The lower-case suffix of ``path`` if it names a known model format.

    Parameters
    ----------
    path : str or path-like
        A file name such as ``horse.glb`` (the suffix in any case).

    Returns
    -------
    str
        One of :data:`MODEL_SUFFIXES`.

    Raises
    ------
    ConfigError
        An unknown suffix.
    """
    suffix = Path(path).suffix.lower()
    if suffix not in ENCODERS:
        raise ConfigError(f"{path}: unknown model format {suffix or '(no suffix)'!r}; "
                          f"expected a file ending in {', '.join(MODEL_SUFFIXES)}")
    return suffix


def encode_model(mesh: Mesh, suffix: str) -> bytes:
    """``mesh`` in the format of ``suffix`` (``".glb"``, ``".gltf"``, ``".wrl"``, ``".obj"``).

    Parameters
    ----------
    mesh : Mesh
        Metres, right-handed, Y up (:func:`zoopraxis.body.body_mesh`).
    suffix : str
        One of :data:`MODEL_SUFFIXES` (any case).

    Returns
    -------
    bytes
        The file's content.

    Raises
    ------
    ConfigError
        An unknown suffix.
    """
    return ENCODERS[model_suffix("model" + suffix)](mesh)


def write_model(path: str | os.PathLike, mesh: Mesh) -> Path:
    """Write ``mesh`` to ``path`` in the format its suffix names, atomically.

    Parameters
    ----------
    path : str or path-like
        The file; its suffix picks the format.
    mesh : Mesh
        The model, as for :func:`encode_model`.

    Returns
    -------
    Path
        ``path``, holding the model.

    Raises
    ------
    ConfigError
        An unknown suffix.
    """
    from zoopraxis.io import atomic_write_bytes

    return atomic_write_bytes(path, ENCODERS[model_suffix(path)](mesh))


__all__ = ["ENCODERS", "MODEL_SUFFIXES", "encode_glb", "encode_gltf", "encode_model", "encode_obj",
           "encode_vrml", "model_suffix", "write_model"]
