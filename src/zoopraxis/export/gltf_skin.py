"""glTF 2.0 of a body in motion: a skinned mesh with one joint per skeleton point, and an
animation that drives every joint frame by frame.

Layout: the scene holds an armature node (the animal's name) whose children are the joints
(``<part>_<k>``, flat: each joint's translation and rotation are its world place, as the
motion gives them), and one mesh node per part (at the scene's root, without a transform, as
glTF asks of skinned meshes) sharing one skin. Every vertex is bound to its ring's joint
with weight 1 (``JOINTS_0`` unsigned byte or short, ``WEIGHTS_0`` float). One animation
(the animal's name) has a ``translation`` and a ``rotation`` channel per joint, LINEAR, one
key per frame; the joints' own transforms are the first frame's. Each part has a material in
the preview's colour. Units metres, Y up.

References
----------
The Khronos Group, glTF 2.0 specification (skins, animations, accessors).
"""

from __future__ import annotations

import numpy as np

from zoopraxis.export.gltf import ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER, GENERATOR, TRIANGLES, BufferBuilder, part_material


def build_skinned(rig, *, info: dict | None = None):
    """The :class:`pygltflib.GLTF2` document of a :class:`~zoopraxis.motion.Rig`, binary blob
    set.

    Parameters
    ----------
    rig : Rig
        The skinned body and its joints per frame (:func:`zoopraxis.motion.rig`).
    info : dict, optional
        JSON-ready facts written as the armature node's ``extras``.

    Returns
    -------
    pygltflib.GLTF2
    """
    import pygltflib as g

    mesh = rig.mesh
    buf = BufferBuilder(g)
    n_joints = len(rig.joint_names)
    meshes, part_nodes = [], []
    for i, part in enumerate(mesh.parts):
        vi = np.flatnonzero(mesh.vertex_part == i)
        v, n, f = mesh.part_arrays(i)
        joints = np.zeros((len(vi), 4), np.int64)
        joints[:, 0] = rig.vertex_joint[vi]
        weights = np.zeros((len(vi), 4))
        weights[:, 0] = 1.0
        attrs = g.Attributes(POSITION=buf.floats(v, "VEC3", bounds=True, target=ARRAY_BUFFER),
                             NORMAL=buf.floats(n, "VEC3", target=ARRAY_BUFFER),
                             JOINTS_0=buf.integers(joints, "VEC4", n_joints, target=ARRAY_BUFFER),
                             WEIGHTS_0=buf.floats(weights, "VEC4", target=ARRAY_BUFFER))
        idx = buf.integers(f, "SCALAR", len(v), target=ELEMENT_ARRAY_BUFFER)
        meshes.append(g.Mesh(name=part, primitives=[g.Primitive(attributes=attrs, indices=idx, material=i,
                                                                 mode=TRIANGLES)]))
    first = 1  # node 0 is the armature
    nodes = [g.Node(name=mesh.name, children=list(range(first, first + n_joints)),
                    extras=dict(info or {}, metres_per_pixel=float(mesh.scale), parts=list(mesh.parts)))]
    for j, name in enumerate(rig.joint_names):
        nodes.append(g.Node(name=name, translation=[float(x) for x in rig.positions[0, j]],
                            rotation=[float(x) for x in rig.rotations[0, j]]))
    for i, part in enumerate(mesh.parts):
        part_nodes.append(len(nodes))
        nodes.append(g.Node(name=part, mesh=i, skin=0))
    # glTF matrices are column-major: the transpose, row by row
    ibm = buf.floats(np.linalg.inv(rig.bind).transpose(0, 2, 1), "MAT4")
    skin = g.Skin(name=mesh.name, inverseBindMatrices=ibm, joints=list(range(first, first + n_joints)), skeleton=0)
    times = buf.floats(np.arange(rig.n_frames) / rig.fps, "SCALAR", bounds=True)
    samplers, channels = [], []
    for j in range(n_joints):
        for path, values, kind in (("translation", rig.positions[:, j], "VEC3"),
                                   ("rotation", rig.rotations[:, j], "VEC4")):
            samplers.append(g.AnimationSampler(input=times, output=buf.floats(values, kind), interpolation="LINEAR"))
            channels.append(g.AnimationChannel(sampler=len(samplers) - 1,
                                               target=g.AnimationChannelTarget(node=first + j, path=path)))
    blob = buf.finish()
    doc = g.GLTF2(
        asset=g.Asset(version="2.0", generator=GENERATOR),
        scene=0,
        scenes=[g.Scene(name=mesh.name, nodes=[0, *part_nodes])],
        nodes=nodes,
        meshes=meshes,
        skins=[skin],
        animations=[g.Animation(name=mesh.name, samplers=samplers, channels=channels)],
        materials=[part_material(g, part, i) for i, part in enumerate(mesh.parts)],
        accessors=buf.accessors,
        bufferViews=buf.views,
        buffers=[g.Buffer(byteLength=len(blob))],
    )
    doc.set_binary_blob(blob)
    return doc


def encode_skinned_glb(rig, *, info: dict | None = None) -> bytes:
    """A :class:`~zoopraxis.motion.Rig` as an animated binary glTF (GLB) file.

    Parameters
    ----------
    rig : Rig
        Metres, Y up.
    info : dict, optional
        JSON-ready facts for the armature node's ``extras``.

    Returns
    -------
    bytes
        The ``.glb`` file.
    """
    return b"".join(build_skinned(rig, info=info).save_to_bytes())
