"""VRML 2.0 of a body in motion: the skinned vertices of every frame as coordinate
interpolators, driven by one looping clock.

VRML 97 has no skins, so each part is an ``IndexedFaceSet`` whose ``Coordinate DEF
<part>_coord`` is moved by a ``CoordinateInterpolator DEF <part>_move`` holding the part's
vertices in every frame (one key per frame, fractions ``t / (T - 1)``); a ``TimeSensor DEF
clock`` (``loop TRUE``, ``cycleInterval (T - 1) / fps``) drives them through ROUTEs. Normals
are left to the viewer (``creaseAngle`` smooths them). Units metres, Y up.

References
----------
ISO/IEC 14772-1:1997, sections 6.13 (CoordinateInterpolator), 6.50 (TimeSensor), 4.10 (ROUTE).
"""

from __future__ import annotations

import numpy as np

from zoopraxis.export.vrml import Node, Route, Scene, appearance, format_scene, vrml_name

#: Smooth shading across edges up to this angle (radians).
CREASE_ANGLE = 1.2


def animated_scene(rig, *, prefix: str = "") -> Scene:
    """The VRML scene of a :class:`~zoopraxis.motion.Rig`.

    Parameters
    ----------
    rig : Rig
        The skinned body and its joints per frame.
    prefix : str, keyword-only
        Put before every DEF name (the clock's too), so several animals share one file.

    Returns
    -------
    Scene
        The model, the clock, one interpolator per part, and the ROUTEs.
    """
    mesh = rig.mesh
    frames = rig.skinned_frames(np.arange(rig.n_frames))  # (T, V, 3)
    t = rig.n_frames
    keys = np.linspace(0.0, 1.0, t) if t > 1 else np.zeros(1)
    shapes, movers, routes = [], [], []
    for i, part in enumerate(mesh.parts):
        vi = np.flatnonzero(mesh.vertex_part == i)
        _, _, f = mesh.part_arrays(i)
        coord = f"{prefix}{vrml_name(part)}_coord"
        move = f"{prefix}{vrml_name(part)}_move"
        shapes.append(Node.of("Shape", appearance=appearance(i), geometry=Node.of(
            "IndexedFaceSet", solid=True, ccw=True, convex=True, creaseAngle=CREASE_ANGLE,
            coord=Node.of("Coordinate", name=coord, point=frames[0, vi]),
            coordIndex=np.c_[f, np.full(len(f), -1)].ravel().astype(np.int64))))
        movers.append(Node.of("CoordinateInterpolator", name=move, key=keys,
                              keyValue=frames[:, vi].reshape(-1, 3)))
        routes += [Route(f"{prefix}clock", "fraction_changed", move, "set_fraction"),
                   Route(move, "value_changed", coord, "set_point")]
    clock = Node.of("TimeSensor", name=f"{prefix}clock", cycleInterval=max(t - 1, 1) / rig.fps, loop=True)
    top = mesh.name if vrml_name(mesh.name) not in {vrml_name(p) for p in mesh.parts} else mesh.name + "_model"
    top = prefix + top if prefix and not top.startswith(prefix) else top
    return Scene((Node.of("Transform", name=top, children=shapes), clock, *movers), tuple(routes))


def encode_animated_vrml(rig) -> bytes:
    """A :class:`~zoopraxis.motion.Rig` as an animated VRML 2.0 file (UTF-8).

    Parameters
    ----------
    rig : Rig
        Metres, Y up.

    Returns
    -------
    bytes
        The ``.wrl`` file.
    """
    comment = (f"{rig.mesh.name}: {len(rig.mesh.parts)} part(s), {rig.n_frames} frames at {rig.fps:g} fps, "
               "metres, Y up; written by zoopraxis")
    return format_scene(animated_scene(rig), comment=comment).encode("utf-8")
