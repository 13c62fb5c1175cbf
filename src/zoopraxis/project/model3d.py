"""``zoopraxis model3d``: a 3D model of an animal from one picture (Panagiotakis and Tziritas,
section 2.2): the silhouette (the picture against its empty scene, or a mask), skeleton
points along the body axis (or the parts: head, body, tail and legs joined at joints),
ellipse sections around them, and the model as GLB, glTF, VRML 2.0 or OBJ.

Conventions: pictures ``[row, col]``; skeleton points ``(x, y)`` pixels; the model in
metres, right-handed, Y up, standing on y = 0, centred on the origin, facing +X.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from zoopraxis.errors import ConfigError


@dataclass(frozen=True)
class Model3D:
    """What :func:`model_from_picture` made.

    Attributes
    ----------
    mesh : Mesh
        The model (:func:`zoopraxis.body.body_mesh`).
    body : Skeleton or Articulation
        The skeleton points (or parts) it was built on.
    files : tuple of Path
        The model, and the preview when asked for.
    """

    mesh: object
    body: object
    files: tuple[Path, ...]


def model_from_picture(
    image: str | os.PathLike,
    out: str | os.PathLike,
    *,
    background: str | os.PathLike | None = None,
    mask: str | os.PathLike | None = None,
    n_points: int = 30,
    eccentricity: float = 0.7,
    n_ring_points: int = 16,
    parts: bool = True,
    head="left",
    axis: str = "auto",
    scale: float = 0.01,
    view: str = "side",
    preview: str | os.PathLike | None = None,
) -> Model3D:
    """Build an animal's model from its picture and write it (and a preview PNG).

    Everything is computed and encoded before anything is written; each file is written
    atomically.

    Parameters
    ----------
    image : path-like
        The animal's picture (JPEG, PNG, WebP, TIFF).
    out : path-like
        The model: ``.glb``, ``.gltf`` (buffer embedded), ``.wrl`` (VRML 2.0) or ``.obj``.
    background, mask : path-like, keyword-only
        Exactly one: the empty scene of the same size (the animal is what differs from it,
        :func:`zoopraxis.body.subtract_background`), or a mask picture of the animal.
    n_points : int, keyword-only
        K, skeleton points along the whole body axis (at least 2).
    eccentricity : float, keyword-only
        Depth semi-axis of each ellipse section over its half-width (1: round).
    n_ring_points : int, keyword-only
        M, vertices on each ellipse section (at least 3).
    parts : bool, keyword-only
        Head, body, tail and legs joined at joints (:func:`zoopraxis.body.articulate`), or
        one axis (:func:`zoopraxis.body.skeleton`, a snake).
    head : str or (x, y), keyword-only
        Which end is the head: ``left``, ``right``, ``top``, ``bottom``, or the end nearer a point.
    axis : str, keyword-only
        The body axis rule (:func:`zoopraxis.body.skeleton`).
    scale : float, keyword-only
        Metres per pixel.
    view : {"side", "top"}, keyword-only
        How the picture saw the animal: from the side, or from above (a snake on the
        ground); the model stands on y = 0, centred on the origin, facing +X
        (:func:`zoopraxis.body.standing`).
    preview : path-like, optional, keyword-only
        Also a PNG of the model seen from two viewpoints.

    Returns
    -------
    Model3D

    Raises
    ------
    ConfigError
        Neither or both of ``background`` and ``mask``, an unknown model suffix, settings out
        of range.
    InputFileError
        A picture or mask that cannot be read.
    MaskError
        A silhouette that gives no body (empty, the wrong size).
    """
    from zoopraxis.body import articulate, body_mesh, skeleton, standing, subtract_background
    from zoopraxis.export import encode_model, model_suffix
    from zoopraxis.io import atomic_write_bytes, check_mask, read_mask, read_picture

    suffix = model_suffix(out)
    if view not in ("side", "top"):
        raise ConfigError(f"--view: expected side or top, got {view!r}")
    if (background is None) == (mask is None):
        raise ConfigError("model3d: give either --background BG or --mask MASK (one of them)")
    picture = read_picture(image)
    if background is not None:
        silhouette = subtract_background(picture.rgb, read_picture(background).rgb, name=str(image)).mask
    else:
        silhouette = check_mask(read_mask(mask), picture.shape, name=f"--mask: {mask}", picture=str(image))
    find = articulate if parts else skeleton
    body = find(silhouette, n_points=n_points, head=head, axis=axis, name=str(mask or image))
    flat = body_mesh(body, eccentricity=eccentricity, n_ring_points=n_ring_points, scale=scale, name=Path(image).stem)
    mesh = standing(flat, view=view)
    files = {Path(out): encode_model(mesh, suffix)}
    if preview is not None:
        from zoopraxis.viz import model_preview

        files[Path(preview)] = model_preview(flat)  # as photographed: in the picture's frame
    for path, data in files.items():
        atomic_write_bytes(path, data)
    return Model3D(mesh, body, tuple(files))
