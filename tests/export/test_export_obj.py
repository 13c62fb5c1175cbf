"""Wavefront OBJ parsed back: counts, 1-based v//vn faces, a group per part."""

from __future__ import annotations

import numpy as np

from zoopraxis.export import encode_obj

from export_models import any_mesh, arc_mesh, camel_mesh, snake_mesh  # noqa: F401 (fixtures)


def test_obj_parses_back(any_mesh):
    mesh = any_mesh
    lines = encode_obj(mesh).decode("utf-8").splitlines()
    v = np.array([line.split()[1:] for line in lines if line.startswith("v ")], dtype=float)
    vn = np.array([line.split()[1:] for line in lines if line.startswith("vn ")], dtype=float)
    assert v.shape == mesh.vertices.shape and vn.shape == mesh.normals.shape
    assert np.allclose(v, mesh.vertices, atol=1e-6) and np.allclose(vn, mesh.normals, atol=1e-6)
    assert [line for line in lines if line.startswith("o ")] == [f"o {mesh.name}"]
    groups, faces, current = [], [], None
    for line in lines:
        if line.startswith("g "):
            current = line[2:]
            groups.append(current)
        elif line.startswith("f "):
            corners = [c.split("//") for c in line.split()[1:]]
            assert len(corners) == 3 and all(a == b for a, b in corners)
            faces.append((current, [int(a) for a, _ in corners]))
    assert groups == list(mesh.parts)
    idx = np.array([f for _, f in faces])
    assert idx.min() == 1 and idx.max() == len(mesh.vertices)  # 1-based
    assert np.array_equal(idx - 1, mesh.faces)
    assert [g for g, _ in faces] == [mesh.parts[p] for p in mesh.face_part]
    assert not any(" -0 " in line or line.endswith(" -0") for line in lines)
