"""glTF 2.0 / GLB: read back with pygltflib and checked field by field, checked by a structural
validator of our own, and by the Khronos glTF-Validator where node has it."""

from __future__ import annotations

import base64
import json
import struct
from pathlib import Path

import numpy as np
import pygltflib
import pytest

from zoopraxis.export import encode_glb, encode_gltf, write_model

from conftest import khronos_reports
from export_models import any_mesh, arc_mesh, camel_mesh, snake_mesh  # noqa: F401 (fixtures)

HERE = Path(__file__).resolve().parent
SIZES = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}
DTYPES = {5123: "<u2", 5125: "<u4", 5126: "<f4"}
WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}


def _glb_chunks(data: bytes) -> tuple[dict, bytes]:
    """The JSON and BIN chunks of a GLB, checking its container (spec section 'GLB File Format')."""
    magic, version, length = struct.unpack("<4sII", data[:12])
    assert magic == b"glTF" and version == 2 and length == len(data)
    n_json, kind = struct.unpack("<I4s", data[12:20])
    assert kind == b"JSON" and n_json % 4 == 0
    text = data[20:20 + n_json]
    assert text == text.rstrip(b" ") + b" " * (len(text) - len(text.rstrip(b" ")))  # padded with spaces
    doc = json.loads(text.decode("utf-8"))
    at = 20 + n_json
    n_bin, kind = struct.unpack("<I4s", data[at:at + 8])
    assert kind == b"BIN\0" and n_bin % 4 == 0 and at + 8 + n_bin == len(data)
    assert (at + 8) % 4 == 0
    return doc, data[at + 8:]


def validate_structure(doc: dict, blob: bytes) -> None:
    """Our own check of the rules the Khronos validator applies to what we write."""
    assert doc["asset"]["version"] == "2.0"
    assert len(doc["buffers"]) == 1 and doc["buffers"][0]["byteLength"] <= len(blob)
    assert len(blob) - doc["buffers"][0]["byteLength"] < 4
    for v in doc["bufferViews"]:
        assert v["buffer"] == 0 and v.get("byteOffset", 0) + v["byteLength"] <= doc["buffers"][0]["byteLength"]
        assert v.get("byteOffset", 0) % 4 == 0 and v["target"] in (34962, 34963)
    used_as = {}
    for m in doc["meshes"]:
        for p in m["primitives"]:
            assert p.get("mode", 4) == 4 and {"POSITION", "NORMAL"} <= set(p["attributes"])
            n = doc["accessors"][p["attributes"]["POSITION"]]["count"]
            for key, a in p["attributes"].items():
                assert doc["accessors"][a]["count"] == n and doc["accessors"][a]["type"] == "VEC3"
                used_as[a] = 34962
            used_as[p["indices"]] = 34963
            idx = doc["accessors"][p["indices"]]
            assert idx["type"] == "SCALAR" and idx["componentType"] in (5123, 5125) and idx["count"] % 3 == 0
            ind = _read(doc, blob, p["indices"])
            assert ind.min() >= 0 and ind.max() < n
            pos = _read(doc, blob, p["attributes"]["POSITION"])
            a = doc["accessors"][p["attributes"]["POSITION"]]
            assert a["min"] == pos.min(axis=0).tolist() and a["max"] == pos.max(axis=0).tolist()
            nor = _read(doc, blob, p["attributes"]["NORMAL"])
            assert np.allclose(np.linalg.norm(nor, axis=1), 1.0, atol=1e-6)  # the spec: unit normals
    for i, a in enumerate(doc["accessors"]):
        v = doc["bufferViews"][a["bufferView"]]
        size = SIZES[a["componentType"]] * WIDTH[a["type"]]
        assert a.get("byteOffset", 0) % SIZES[a["componentType"]] == 0
        assert a.get("byteOffset", 0) + a["count"] * size <= v["byteLength"]
        assert v["target"] == used_as[i]
    # nodes: a forest reached once each from the scene
    seen = []

    def walk(n):
        assert n not in seen
        seen.append(n)
        node = doc["nodes"][n]
        if "mesh" in node:
            assert 0 <= node["mesh"] < len(doc["meshes"])
        for c in node.get("children", []):
            walk(c)

    for n in doc["scenes"][doc["scene"]]["nodes"]:
        walk(n)
    assert sorted(seen) == list(range(len(doc["nodes"])))


def _read(doc, blob, i):
    a = doc["accessors"][i]
    v = doc["bufferViews"][a["bufferView"]]
    w = WIDTH[a["type"]]
    arr = np.frombuffer(blob, DTYPES[a["componentType"]], a["count"] * w, v.get("byteOffset", 0) + a.get("byteOffset", 0))
    return arr.reshape(-1, w) if w > 1 else arr


def _world_positions(g: pygltflib.GLTF2, blob: bytes) -> dict[str, np.ndarray]:
    doc = json.loads(g.to_json())
    out = {}

    def walk(n, offset):
        node = doc["nodes"][n]
        t = offset + np.array(node.get("translation", [0, 0, 0]))
        if "mesh" in node:
            p = doc["meshes"][node["mesh"]]["primitives"][0]
            out[node["name"]] = _read(doc, blob, p["attributes"]["POSITION"]).astype(np.float64) + t
        for c in node.get("children", []):
            walk(c, t)

    for n in doc["scenes"][0]["nodes"]:
        walk(n, np.zeros(3))
    return out


def test_glb_reads_back_with_pygltflib(any_mesh):
    mesh = any_mesh
    data = encode_glb(mesh)
    doc, blob = _glb_chunks(data)
    validate_structure(doc, blob)
    g = pygltflib.GLTF2.load_from_bytes(data)
    assert g.asset.version == "2.0" and g.asset.generator == "zoopraxis"
    assert len(g.meshes) == len(mesh.parts) and [m.name for m in g.meshes] == list(mesh.parts)
    names = [n.name for n in g.nodes]
    assert set(mesh.parts) <= set(names) and g.scenes[g.scene].nodes == [names.index(mesh.name)]
    gb = g.binary_blob()
    for i, part in enumerate(mesh.parts):
        v, n, f = mesh.part_arrays(i)
        prim = g.meshes[i].primitives[0]
        pos_acc = g.accessors[prim.attributes.POSITION]
        assert pos_acc.componentType == pygltflib.FLOAT and pos_acc.type == "VEC3" and pos_acc.count == len(v)
        assert g.bufferViews[pos_acc.bufferView].byteLength == 12 * len(v)
        assert g.bufferViews[pos_acc.bufferView].target == pygltflib.ARRAY_BUFFER
        idx_acc = g.accessors[prim.indices]
        assert idx_acc.componentType == pygltflib.UNSIGNED_SHORT and idx_acc.count == 3 * len(f)
        assert g.bufferViews[idx_acc.bufferView].byteLength == 2 * 3 * len(f)
        assert g.bufferViews[idx_acc.bufferView].target == pygltflib.ELEMENT_ARRAY_BUFFER
        d = json.loads(g.to_json())
        pos = _read(d, gb, prim.attributes.POSITION)
        assert np.array_equal(pos, (v - mesh.origins[i]).astype("<f4"))
        assert pos_acc.min == pos.min(axis=0).tolist() and pos_acc.max == pos.max(axis=0).tolist()
        assert np.array_equal(_read(d, gb, prim.attributes.NORMAL), n.astype("<f4"))
        assert np.array_equal(_read(d, gb, prim.indices).reshape(-1, 3), f)
    world = _world_positions(g, gb)  # the node tree puts every part back where it was
    for i, part in enumerate(mesh.parts):
        assert np.allclose(world[part], mesh.part_arrays(i)[0], atol=1e-5)


def test_gltf_embeds_the_same_buffer(arc_mesh, tmp_path):
    text = encode_gltf(arc_mesh)
    doc = json.loads(text)
    uri = doc["buffers"][0]["uri"]
    assert uri.startswith("data:application/octet-stream;base64,")
    blob = base64.b64decode(uri.split(",", 1)[1])
    assert len(blob) == doc["buffers"][0]["byteLength"]
    validate_structure(doc, blob)
    _, glb_blob = _glb_chunks(encode_glb(arc_mesh))
    assert blob == glb_blob
    path = write_model(tmp_path / "arc.gltf", arc_mesh)
    g = pygltflib.GLTF2().load(str(path))
    assert g.accessors[0].max == doc["accessors"][0]["max"]
    assert encode_gltf(arc_mesh) == text  # same mesh, same bytes


def test_height_is_y(camel_mesh, data_dir):
    from zoopraxis.io import read_mask

    g = pygltflib.GLTF2.load_from_bytes(encode_glb(camel_mesh))
    world = np.vstack(list(_world_positions(g, g.binary_blob()).values()))
    ext = np.ptp(world, axis=0)
    # a camel standing in the picture: its height (the mask's rows) is Y, thin in Z (the depth
    # of its ellipses), metres at 0.01 m/px
    rows, cols = np.nonzero(read_mask(data_dir / "davis" / "camel" / "masks" / "00020.png"))
    assert ext[1] == pytest.approx(0.01 * np.ptp(rows), rel=0.05)
    assert ext[0] == pytest.approx(0.01 * np.ptp(cols), rel=0.05)
    assert ext[1] > 3 * ext[2]
    assert world[:, 1].max() == pytest.approx(-0.01 * rows.min(), abs=0.03)  # up is +Y


def test_large_part_uses_uint32_indices():
    from zoopraxis.body import Skeleton
    from zoopraxis.body._mesh import body_mesh

    k = 700
    xy = np.c_[np.arange(k, dtype=float), np.zeros(k)]
    mesh = body_mesh(Skeleton(points=xy, radii=np.full(k, 5.0), spacing=1.0, axis=xy, converged=True), n_ring_points=100)
    assert len(mesh.vertices) >= 65536
    data = encode_glb(mesh)
    doc, blob = _glb_chunks(data)
    validate_structure(doc, blob)
    assert doc["accessors"][doc["meshes"][0]["primitives"][0]["indices"]]["componentType"] == pygltflib.UNSIGNED_INT


def test_khronos_validator_finds_no_issue(snake_mesh, camel_mesh, arc_mesh, tmp_path):
    files = []
    for name, mesh in (("snake", snake_mesh), ("camel", camel_mesh), ("arc", arc_mesh)):
        for suffix in (".glb", ".gltf"):
            files.append(str(write_model(tmp_path / f"{name}{suffix}", mesh)))
    reports = khronos_reports(files)
    assert len(reports) == len(files)
    for r in reports:  # no error, no warning, no info, no hint
        assert (r["errors"], r["warnings"], r["infos"], r["hints"]) == (0, 0, 0, 0), r
