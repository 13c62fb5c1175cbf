"""glTF 2.0: a :class:`~zoopraxis.body.Mesh` as a binary ``.glb`` or a ``.gltf`` JSON file.

Layout: one buffer; for each part three bufferViews (positions and normals with target
ARRAY_BUFFER, indices with target ELEMENT_ARRAY_BUFFER), each starting on a 4-byte boundary;
positions and normals little-endian float32 VEC3 (positions with their exact min/max),
indices unsigned short when the part has fewer than 65,536 vertices, else unsigned int. One
mesh (one TRIANGLES primitive) per part and one node per part named after it, nested as the
parts are (each child under its parent) and translated to its joint, so a later rotation of a
node turns the part about its joint; the scene's single root node carries the model's name.
Each part has a material of its own, in the preview's colour (:mod:`zoopraxis.export._colours`).
Units metres, Y up (glTF's own). ``.gltf`` embeds the buffer as a base64 data URI, so the file
stands alone.

References
----------
The Khronos Group, glTF 2.0 specification (accessors, buffer views, GLB container).
"""

from __future__ import annotations

import base64

import numpy as np

from zoopraxis.body._mesh import Mesh
from zoopraxis.export._colours import linear, part_colour

#: glTF enums.
FLOAT, UNSIGNED_BYTE, UNSIGNED_SHORT, UNSIGNED_INT = 5126, 5121, 5123, 5125
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
TRIANGLES = 4

GENERATOR = "zoopraxis"



def _pad4(n: int) -> int:
    return -n % 4


class BufferBuilder:
    """One glTF buffer being filled: buffer views on 4-byte boundaries and their accessors.

    Parameters
    ----------
    g : module
        :mod:`pygltflib`.
    """

    def __init__(self, g) -> None:
        self.g = g
        self.blob = bytearray()
        self.views: list = []
        self.accessors: list = []

    def view(self, data: bytes, target: int | None = None) -> int:
        """Append ``data`` as a buffer view (``target`` None for animation and skin data)."""
        self.blob.extend(b"\0" * _pad4(len(self.blob)))
        self.views.append(self.g.BufferView(buffer=0, byteOffset=len(self.blob), byteLength=len(data), target=target))
        self.blob.extend(data)
        return len(self.views) - 1

    def floats(self, a: np.ndarray, kind: str, *, bounds: bool = False, target: int | None = None) -> int:
        """Append little-endian float32 values of accessor type ``kind`` (``"SCALAR"``,
        ``"VEC3"``, ``"VEC4"``, ``"MAT4"``); ``bounds``: with the exact min/max of the values
        written."""
        a32 = np.ascontiguousarray(a, dtype="<f4")
        width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}[kind]
        flat = a32.reshape(-1, width)
        acc = self.g.Accessor(bufferView=self.view(a32.tobytes(), target), byteOffset=0, componentType=FLOAT,
                              count=len(flat), type=kind)
        if bounds:  # the bounds of the float32 values written, not of the float64 ones
            acc.min = [float(v) for v in flat.min(axis=0)]
            acc.max = [float(v) for v in flat.max(axis=0)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def integers(self, a: np.ndarray, kind: str, n_values: int, *, target: int | None = None) -> int:
        """Append unsigned integers (bytes, shorts or ints, the narrowest that holds
        ``n_values`` distinct values; indices never use bytes) of accessor type ``kind``."""
        width = {"SCALAR": 1, "VEC4": 4}[kind]
        if kind == "VEC4" and n_values <= 256:
            dtype, ctype = "<u1", UNSIGNED_BYTE
        elif n_values < 65536:
            dtype, ctype = "<u2", UNSIGNED_SHORT
        else:
            dtype, ctype = "<u4", UNSIGNED_INT
        flat = np.ascontiguousarray(np.asarray(a).ravel(), dtype=dtype)
        self.accessors.append(self.g.Accessor(bufferView=self.view(flat.tobytes(), target), byteOffset=0,
                                              componentType=ctype, count=len(flat) // width, type=kind))
        return len(self.accessors) - 1

    def finish(self) -> bytes:
        """The buffer, padded to 4 bytes."""
        self.blob.extend(b"\0" * _pad4(len(self.blob)))
        return bytes(self.blob)

    def document(self, *, name: str, roots: list, nodes: list, meshes: list, materials: list, skins=None,
                 animation: tuple | None = None):
        """The :class:`pygltflib.GLTF2` of one scene (``name``, its ``roots``) over this buffer,
        its binary blob set; ``animation``: ``(samplers, channels)`` of one animation named
        ``name``, or None."""
        g = self.g
        blob = self.finish()
        doc = g.GLTF2(
            asset=g.Asset(version="2.0", generator=GENERATOR),
            scene=0,
            scenes=[g.Scene(name=name, nodes=list(roots))],
            nodes=nodes,
            meshes=meshes,
            skins=skins or None,
            animations=None if animation is None else [g.Animation(name=name, samplers=animation[0],
                                                                   channels=animation[1])],
            materials=materials,
            accessors=self.accessors,
            bufferViews=self.views,
            buffers=[g.Buffer(byteLength=len(blob))],
        )
        doc.set_binary_blob(blob)
        return doc


def part_material(g, name: str, i: int):
    """The glTF material of part ``i``: the preview's colour (linear), not metallic."""
    return g.Material(name=name, pbrMetallicRoughness=g.PbrMetallicRoughness(
        baseColorFactor=[*linear(part_colour(i)), 1.0], metallicFactor=0.0, roughnessFactor=0.8), doubleSided=False)


def build_gltf(mesh: Mesh):
    """The :class:`pygltflib.GLTF2` document of ``mesh`` with its binary blob set."""
    try:
        import pygltflib as g
    except ImportError as exc:  # pragma: no cover - a declared dependency
        raise ImportError("glTF export needs pygltflib: pip install pygltflib") from exc

    buf = BufferBuilder(g)
    meshes, nodes = [], []
    for i, part in enumerate(mesh.parts):
        v, n, f = mesh.part_arrays(i)
        local = v - mesh.origins[i]
        pos = buf.floats(local, "VEC3", bounds=True, target=ARRAY_BUFFER)
        nor = buf.floats(n, "VEC3", target=ARRAY_BUFFER)
        idx = buf.integers(f, "SCALAR", len(v), target=ELEMENT_ARRAY_BUFFER)
        meshes.append(g.Mesh(name=part, primitives=[g.Primitive(attributes=g.Attributes(POSITION=pos, NORMAL=nor),
                                                                 indices=idx, material=i, mode=TRIANGLES)]))
    for i, part in enumerate(mesh.parts):
        parent = mesh.parents[i]
        base = np.zeros(3) if parent is None else mesh.origins[parent]
        children = [j for j, p in enumerate(mesh.parents) if p == i]
        node = g.Node(name=part, mesh=i, translation=[float(t) for t in mesh.origins[i] - base])
        if children:
            node.children = children
        nodes.append(node)
    roots = [i for i, p in enumerate(mesh.parents) if p is None]
    nodes.append(g.Node(name=mesh.name, children=roots,
                        extras={"metres_per_pixel": float(mesh.scale), "parts": list(mesh.parts)}))
    return buf.document(name=mesh.name, roots=[len(nodes) - 1], nodes=nodes, meshes=meshes,
                        materials=[part_material(g, part, i) for i, part in enumerate(mesh.parts)])


def encode_glb(mesh: Mesh) -> bytes:
    """``mesh`` as a binary glTF (GLB) file.

    Parameters
    ----------
    mesh : Mesh
        Metres, right-handed, Y up (:func:`zoopraxis.body.body_mesh`).

    Returns
    -------
    bytes
        The ``.glb`` file: one node per part at its joint, little-endian buffers.
    """
    return b"".join(build_gltf(mesh).save_to_bytes())


def encode_gltf(mesh: Mesh) -> bytes:
    """``mesh`` as a glTF JSON file (UTF-8) with its buffer embedded as a base64 data URI.

    Parameters
    ----------
    mesh : Mesh
        The model, as for :func:`encode_glb`.

    Returns
    -------
    bytes
        The ``.gltf`` file, keys sorted.
    """
    doc = build_gltf(mesh)
    blob = doc.binary_blob()
    doc.buffers[0].uri = "data:application/octet-stream;base64," + base64.b64encode(blob).decode("ascii")
    doc.destroy_binary_blob()
    return (doc.to_json(indent=1, sort_keys=True) + "\n").encode("utf-8")
