"""glTF 2.0: a :class:`~zoopraxis.body.Mesh` as a binary ``.glb`` or a ``.gltf`` JSON file.

Layout: one buffer; for each part three bufferViews (positions and normals with target
ARRAY_BUFFER, indices with target ELEMENT_ARRAY_BUFFER), each starting on a 4-byte boundary;
positions and normals little-endian float32 VEC3 (positions with their exact min/max),
indices unsigned short when the part has fewer than 65,536 vertices, else unsigned int. One
mesh (one TRIANGLES primitive) per part and one node per part named after it, nested as the
parts are (each child under its parent) and translated to its joint, so a later rotation of a
node turns the part about its joint; the scene's single root node carries the model's name.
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

#: glTF enums.
FLOAT, UNSIGNED_SHORT, UNSIGNED_INT = 5126, 5123, 5125
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
TRIANGLES = 4

GENERATOR = "zoopraxis"

#: Base colour (linear RGBA) of the default material.
COLOUR = (0.62, 0.52, 0.38, 1.0)


def _pad4(n: int) -> int:
    return -n % 4


def build_gltf(mesh: Mesh, *, colour: tuple[float, float, float, float] = COLOUR):
    """The :class:`pygltflib.GLTF2` document of ``mesh`` with its binary blob set."""
    try:
        import pygltflib as g
    except ImportError as exc:  # pragma: no cover - a declared dependency
        raise ImportError("glTF export needs pygltflib: pip install pygltflib") from exc

    blob = bytearray()
    views: list = []
    accessors: list = []

    def add_view(data: bytes, target: int) -> int:
        blob.extend(b"\0" * _pad4(len(blob)))
        views.append(g.BufferView(buffer=0, byteOffset=len(blob), byteLength=len(data), target=target))
        blob.extend(data)
        return len(views) - 1

    def add_vec3(a: np.ndarray, with_bounds: bool) -> int:
        a32 = np.ascontiguousarray(a, dtype="<f4")
        view = add_view(a32.tobytes(), ARRAY_BUFFER)
        acc = g.Accessor(bufferView=view, byteOffset=0, componentType=FLOAT, count=len(a32), type=g.VEC3)
        if with_bounds:  # the bounds of the float32 values written, not of the float64 ones
            acc.min = [float(v) for v in a32.min(axis=0)]
            acc.max = [float(v) for v in a32.max(axis=0)]
        accessors.append(acc)
        return len(accessors) - 1

    def add_indices(f: np.ndarray, n_vertices: int) -> int:
        dtype, ctype = ("<u2", UNSIGNED_SHORT) if n_vertices < 65536 else ("<u4", UNSIGNED_INT)
        flat = np.ascontiguousarray(f.ravel(), dtype=dtype)
        view = add_view(flat.tobytes(), ELEMENT_ARRAY_BUFFER)
        accessors.append(g.Accessor(bufferView=view, byteOffset=0, componentType=ctype, count=len(flat),
                                    type=g.SCALAR))
        return len(accessors) - 1

    material = g.Material(
        name="skin",
        pbrMetallicRoughness=g.PbrMetallicRoughness(baseColorFactor=list(colour), metallicFactor=0.0,
                                                    roughnessFactor=0.8),
        doubleSided=False,
    )
    meshes, nodes = [], []
    for i, part in enumerate(mesh.parts):
        v, n, f = mesh.part_arrays(i)
        local = v - mesh.origins[i]
        pos = add_vec3(local, True)
        nor = add_vec3(n, False)
        idx = add_indices(f, len(v))
        meshes.append(g.Mesh(name=part, primitives=[g.Primitive(attributes=g.Attributes(POSITION=pos, NORMAL=nor),
                                                                 indices=idx, material=0, mode=TRIANGLES)]))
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
    blob.extend(b"\0" * _pad4(len(blob)))
    doc = g.GLTF2(
        asset=g.Asset(version="2.0", generator=GENERATOR),
        scene=0,
        scenes=[g.Scene(name=mesh.name, nodes=[len(nodes) - 1])],
        nodes=nodes,
        meshes=meshes,
        materials=[material],
        accessors=accessors,
        bufferViews=views,
        buffers=[g.Buffer(byteLength=len(blob))],
    )
    doc.set_binary_blob(bytes(blob))
    return doc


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
