"""VRML 2.0 of a world: the terrain as an ``ElevationGrid`` with height-shaded colours per
vertex, and animated animals (:func:`zoopraxis.export.vrml_anim.animated_scene`, each animal's
DEF names and clock prefixed with its name).

The ``ElevationGrid`` (``xDimension`` columns along X, ``zDimension`` rows along Z, heights
row by row, ``colorPerVertex TRUE``, counter-clockwise so that its normals point up) sits in
a ``Transform DEF terrain`` at the grid's origin. Units metres, Y up.

References
----------
ISO/IEC 14772-1:1997, sections 6.16 (ElevationGrid), 6.52 (Transform).
"""

from __future__ import annotations

import numpy as np

from zoopraxis.export.vrml import Node, Route, Scene, format_scene, vrml_name
from zoopraxis.export.vrml_anim import animated_scene


def world_scene(grid, colours: np.ndarray, rigs=(), *, names=None) -> Scene:
    """The VRML scene of a terrain grid and animals.

    Parameters
    ----------
    grid : Grid
        The world's grid (metres, row 0 at the smallest Z).
    colours : (rows * cols, 3) array_like
        sRGB per grid point, row by row (:attr:`TerrainMesh.colours` with ``step = 1``).
    rigs : sequence of Rig
    names : sequence of str, keyword-only
        A prefix per animal (default: each mesh's name).

    Returns
    -------
    Scene
    """
    rows, cols = grid.shape
    colours = np.asarray(colours, np.float64)
    eg = Node.of("ElevationGrid", xDimension=int(cols), zDimension=int(rows), xSpacing=float(grid.spacing[0]),
                 zSpacing=float(grid.spacing[1]), height=np.asarray(grid.elevation, np.float64).ravel(),
                 color=Node.of("Color", color=colours), colorPerVertex=True, creaseAngle=1.0, solid=False)
    look = Node.of("Appearance", material=Node.of("Material", diffuseColor=(1.0, 1.0, 1.0),
                                                  specularColor=(0.0, 0.0, 0.0), shininess=0.05))
    nodes = [Node.of("Transform", name="terrain", translation=(float(grid.origin[0]), 0.0, float(grid.origin[1])),
                     children=[Node.of("Shape", appearance=look, geometry=eg)])]
    routes: list[Route] = []
    names = list(names or [r.mesh.name for r in rigs])
    for rig, name in zip(rigs, names):
        s = animated_scene(rig, prefix=vrml_name(name) + "_")
        nodes.extend(s.nodes)
        routes.extend(s.routes)
    return Scene(tuple(nodes), tuple(routes))


def encode_world_vrml(grid, colours, rigs=(), *, names=None) -> bytes:
    """A terrain grid and animals as an animated VRML 2.0 file (UTF-8).

    Parameters
    ----------
    grid : Grid
    colours : (rows * cols, 3) array_like
        sRGB per grid point.
    rigs : sequence of Rig
    names : sequence of str, keyword-only

    Returns
    -------
    bytes
        The ``.wrl`` file.
    """
    comment = (f"terrain {grid.shape[0]} x {grid.shape[1]} points, {len(rigs)} animal(s); metres, Y up; "
               "written by zoopraxis")
    return format_scene(world_scene(grid, colours, rigs, names=names), comment=comment).encode("utf-8")
