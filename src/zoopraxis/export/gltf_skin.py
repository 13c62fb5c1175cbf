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

from zoopraxis.export.gltf import ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER, TRIANGLES, BufferBuilder, part_material


def add_skinned(g, buf, doc: dict, rig, *, info: dict | None = None) -> list[int]:
    """Append a rig's armature, joints, part meshes, skin, materials and animation channels
    to the lists of a glTF document being built.

    Parameters
    ----------
    g : module
        :mod:`pygltflib`.
    buf : BufferBuilder
        The document's buffer.
    doc : dict
        Lists ``nodes``, ``meshes``, ``skins``, ``materials``, ``samplers``, ``channels``
        (appended to; indices are offset by what they already hold).
    rig : Rig
    info : dict, optional
        JSON-ready facts written as the armature node's ``extras``.

    Returns
    -------
    list of int
        The scene's root nodes of this rig (the armature and the part meshes).
    """
    mesh = rig.mesh
    n_joints = len(rig.joint_names)
    mesh0, mat0, skin0 = len(doc["meshes"]), len(doc["materials"]), len(doc["skins"])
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
        doc["meshes"].append(g.Mesh(name=part, primitives=[g.Primitive(attributes=attrs, indices=idx,
                                                                        material=mat0 + i, mode=TRIANGLES)]))
    nodes = doc["nodes"]
    arm = len(nodes)
    first = arm + 1  # the joints follow the armature
    nodes.append(g.Node(name=mesh.name, children=list(range(first, first + n_joints)),
                        extras=dict(info or {}, metres_per_pixel=float(mesh.scale), parts=list(mesh.parts))))
    for j, name in enumerate(rig.joint_names):
        nodes.append(g.Node(name=name, translation=[float(x) for x in rig.positions[0, j]],
                            rotation=[float(x) for x in rig.rotations[0, j]]))
    part_nodes = []
    for i, part in enumerate(mesh.parts):
        part_nodes.append(len(nodes))
        nodes.append(g.Node(name=part, mesh=mesh0 + i, skin=skin0))
    # glTF matrices are column-major: the transpose, row by row
    ibm = buf.floats(rig.inverse_bind.transpose(0, 2, 1), "MAT4")
    doc["skins"].append(g.Skin(name=mesh.name, inverseBindMatrices=ibm, joints=list(range(first, first + n_joints)),
                               skeleton=arm))
    times = buf.floats(np.arange(rig.n_frames) / rig.fps, "SCALAR", bounds=True)
    samplers, channels = doc["samplers"], doc["channels"]
    for j in range(n_joints):
        for path, values, kind in (("translation", rig.positions[:, j], "VEC3"),
                                   ("rotation", rig.rotations[:, j], "VEC4")):
            samplers.append(g.AnimationSampler(input=times, output=buf.floats(values, kind), interpolation="LINEAR"))
            channels.append(g.AnimationChannel(sampler=len(samplers) - 1,
                                               target=g.AnimationChannelTarget(node=first + j, path=path)))
    doc["materials"].extend(part_material(g, part, i) for i, part in enumerate(mesh.parts))
    return [arm, *part_nodes]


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

    buf = BufferBuilder(g)
    doc = {"nodes": [], "meshes": [], "skins": [], "materials": [], "samplers": [], "channels": []}
    roots = add_skinned(g, buf, doc, rig, info=info)
    return buf.document(name=rig.mesh.name, roots=roots, nodes=doc["nodes"], meshes=doc["meshes"], materials=doc["materials"],
                        skins=doc["skins"], animation=(doc["samplers"], doc["channels"]))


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
