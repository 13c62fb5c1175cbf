"""glTF 2.0 of a world: a terrain mesh with height-shaded vertex colours and animated animals.

Layout: the terrain is one mesh (``POSITION``, ``NORMAL``, ``COLOR_0`` linear float VEC3, one
TRIANGLES primitive, unsigned int indices where it has 65,536 vertices or more) under a node
``terrain``, its material white and rough so the vertex colours show; each animal is added as
:func:`zoopraxis.export.gltf_skin.add_skinned` writes one (an armature node with its joints,
a skinned mesh per part), and one animation, ``world``, holds every animal's channels, so a
viewer plays them together. Units metres, Y up.

References
----------
The Khronos Group, glTF 2.0 specification (meshes, vertex colours, skins, animations).
"""

from __future__ import annotations

import numpy as np

from zoopraxis.export.gltf import ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER, TRIANGLES, BufferBuilder
from zoopraxis.export.gltf_skin import add_skinned


def _linear(srgb: np.ndarray) -> np.ndarray:
    s = np.asarray(srgb, np.float64)
    return np.where(s <= 0.04045, s / 12.92, ((s + 0.055) / 1.055) ** 2.4)


def build_world(terrain, rigs=(), *, infos=None, name: str = "world"):
    """The :class:`pygltflib.GLTF2` document of a terrain and animals, binary blob set.

    Parameters
    ----------
    terrain : TerrainMesh
        :func:`zoopraxis.terrain.terrain_mesh` (metres, +Y up, sRGB vertex colours).
    rigs : sequence of Rig
        The animals (joints' world places per frame).
    infos : sequence of dict, keyword-only
        JSON-ready facts per animal (its armature's ``extras``).
    name : str, keyword-only
        The scene's and the animation's name.

    Returns
    -------
    pygltflib.GLTF2
    """
    import pygltflib as g

    buf = BufferBuilder(g)
    doc = {"nodes": [], "meshes": [], "skins": [], "materials": [], "samplers": [], "channels": []}
    attrs = g.Attributes(POSITION=buf.floats(terrain.vertices, "VEC3", bounds=True, target=ARRAY_BUFFER),
                         NORMAL=buf.floats(terrain.normals, "VEC3", target=ARRAY_BUFFER),
                         COLOR_0=buf.floats(_linear(terrain.colours), "VEC3", target=ARRAY_BUFFER))
    idx = buf.integers(terrain.faces, "SCALAR", len(terrain.vertices), target=ELEMENT_ARRAY_BUFFER)
    doc["materials"].append(g.Material(name="terrain", pbrMetallicRoughness=g.PbrMetallicRoughness(
        baseColorFactor=[1.0, 1.0, 1.0, 1.0], metallicFactor=0.0, roughnessFactor=0.95), doubleSided=False))
    doc["meshes"].append(g.Mesh(name="terrain", primitives=[g.Primitive(attributes=attrs, indices=idx, material=0,
                                                                         mode=TRIANGLES)]))
    doc["nodes"].append(g.Node(name="terrain", mesh=0))
    roots = [0]
    infos = list(infos or [{}] * len(rigs))
    for rig, info in zip(rigs, infos):
        roots += add_skinned(g, buf, doc, rig, info=info)
    return buf.document(name=name, roots=roots, nodes=doc["nodes"], meshes=doc["meshes"], materials=doc["materials"],
                        skins=doc["skins"], animation=(doc["samplers"], doc["channels"]) if rigs else None)


def encode_world_glb(terrain, rigs=(), *, infos=None, name: str = "world") -> bytes:
    """A terrain and animals as one binary glTF (GLB) file.

    Parameters
    ----------
    terrain : TerrainMesh
    rigs : sequence of Rig
    infos : sequence of dict, keyword-only
    name : str, keyword-only

    Returns
    -------
    bytes
        The ``.glb`` file.
    """
    return b"".join(build_world(terrain, rigs, infos=infos, name=name).save_to_bytes())
