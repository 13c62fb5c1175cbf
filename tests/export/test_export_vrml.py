"""VRML 2.0: our output parsed back (header, brackets, fields, coordIndex in range and -1
terminated, the part tree) and, where Debian's view3dscene is installed, read by tovrmlx3d."""

from __future__ import annotations

import re
import shutil
import subprocess

import numpy as np
import pytest

from zoopraxis.export import write_model
from zoopraxis.export.vrml import HEADER, Node, Route, Scene, encode_vrml, format_scene, vrml_name

from conftest import skip_or_fail
from export_models import any_mesh, arc_mesh, camel_mesh, snake_mesh  # noqa: F401 (fixtures)

TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"|[{}\[\]]|[^\s,{}\[\]]+')


def _tokens(text: str) -> list[str]:
    body = "\n".join(line for line in text.splitlines() if not line.lstrip().startswith("#"))
    return TOKEN.findall(body)


def _parse(tokens, i=0):
    """A node at tokens[i] as (type, DEF name, {field: value}); values are nodes, lists or
    tuples of tokens."""
    name = None
    if tokens[i] == "DEF":
        name, i = tokens[i + 1], i + 2
    kind = tokens[i]
    assert tokens[i + 1] == "{", (kind, tokens[i + 1])
    i += 2
    fields = {}
    while tokens[i] != "}":
        key = tokens[i]
        i += 1
        if tokens[i] == "[":
            i += 1
            items = []
            while tokens[i] != "]":
                if i + 1 < len(tokens) and (tokens[i + 1] == "{" or tokens[i] == "DEF"):
                    node, i = _parse(tokens, i)
                    items.append(node)
                else:
                    items.append(tokens[i])
                    i += 1
            fields[key] = items
            i += 1
        elif tokens[i + 1] == "{" or tokens[i] == "DEF":
            fields[key], i = _parse(tokens, i)
        else:
            vals = []
            # a single value: tokens up to the next field name (an identifier, not TRUE/FALSE)
            while tokens[i] != "}" and (tokens[i] in ("TRUE", "FALSE") or not re.fullmatch(r"[A-Za-z_]\w*", tokens[i])):
                vals.append(tokens[i])
                i += 1
            fields[key] = tuple(vals)
    return (kind, name, fields), i + 1


def _parse_file(text: str):
    assert text.startswith(HEADER + "\n")
    toks = _tokens(text)
    depth = 0
    for t in toks:
        depth += t in "{[" and len(t) == 1
        depth -= t in "}]" and len(t) == 1
        assert depth >= 0
    assert depth == 0
    nodes, routes, i = [], [], 0
    while i < len(toks):
        if toks[i] == "ROUTE":
            routes.append(toks[i + 1:i + 4])
            i += 4
            continue
        node, i = _parse(toks, i)
        nodes.append(node)
    return nodes, routes


def _shapes(node, out, path=()):
    kind, name, fields = node
    if kind == "Transform":
        for child in fields.get("children", []) if isinstance(fields.get("children"), list) else [fields["children"]]:
            _shapes(child, out, path + (name,))
    elif kind == "Shape":
        out.append((path, fields))


def test_vrml_parses_back(any_mesh):
    mesh = any_mesh
    text = encode_vrml(mesh).decode("utf-8")
    nodes, routes = _parse_file(text)
    assert routes == [] and len(nodes) == 1 and nodes[0][0] == "Transform"
    shapes = []
    _shapes(nodes[0], shapes)
    assert [p[-1] for p, _ in shapes] and sorted(p[-1] for p, _ in shapes) == sorted(mesh.parts)
    for path, shape in shapes:
        i = mesh.parts.index(path[-1])
        # nested as the parts are: the path from the root is the chain of parents
        chain, j = [], i
        while j is not None:
            chain.append(mesh.parts[j])
            j = mesh.parents[j]
        assert list(path[1:]) == chain[::-1]
        geo = shape["geometry"]
        assert geo[0] == "IndexedFaceSet"
        f = geo[2]
        assert f["solid"] == ("TRUE",) and f["ccw"] == ("TRUE",) and f["normalPerVertex"] == ("TRUE",)
        pts = np.array(f["coord"][2]["point"], dtype=float).reshape(-1, 3)
        nor = np.array(f["normal"][2]["vector"], dtype=float).reshape(-1, 3)
        idx = np.array(f["coordIndex"], dtype=int)
        v, n, faces = mesh.part_arrays(i)
        assert len(pts) == len(v) and len(nor) == len(v)
        assert (idx[3::4] == -1).all() and len(idx) == 4 * len(faces)  # every face ends with -1
        tri = idx.reshape(-1, 4)[:, :3]
        assert tri.min() >= 0 and tri.max() < len(pts)
        assert np.array_equal(tri, faces)
        assert np.allclose(pts, v - mesh.origins[i], atol=1e-6)
        assert np.allclose(np.linalg.norm(nor, axis=1), 1.0, atol=1e-5)
        assert shape["appearance"][2]["material"][0] == "Material"


def test_scene_graph_writer_leaves_room_for_animation():
    timer = Node.of("TimeSensor", name="clock", cycleInterval=2.0, loop=True)
    turn = Node.of("OrientationInterpolator", name="swing", key=np.array([0.0, 0.5, 1.0]),
                   keyValue=np.array([[0, 0, 1, 0.0], [0, 0, 1, 0.5], [0, 0, 1, 0.0]]))
    leg = Node.of("Transform", name="limb 1", rotation=(0, 0, 1, 0.0), children=[])
    assert format_scene([timer, turn, leg], comment="test").startswith(HEADER + "\n# test\n")
    scene_routes = [Route("clock", "fraction_changed", "swing", "set_fraction"),
                    Route("swing", "value_changed", "limb 1", "set_rotation")]
    text = format_scene(Scene((timer, turn, leg), tuple(scene_routes)))
    nodes, routes = _parse_file(text)
    assert [n[0] for n in nodes] == ["TimeSensor", "OrientationInterpolator", "Transform"]
    assert nodes[2][1] == "limb_1" == vrml_name("limb 1") and vrml_name("1x") == "_1x"
    assert routes == [["clock.fraction_changed", "TO", "swing.set_fraction"],
                      ["swing.value_changed", "TO", "limb_1.set_rotation"]]
    assert nodes[0][2]["loop"] == ("TRUE",) and len(nodes[1][2]["keyValue"]) == 12
    with pytest.raises(TypeError):
        format_scene([Node.of("Transform", translation={1, 2})])


def test_tovrmlx3d_reads_it_without_a_message(snake_mesh, camel_mesh, tmp_path):
    exe = shutil.which("tovrmlx3d")
    if exe is None:
        skip_or_fail("tovrmlx3d is not installed (Debian: apt-get install view3dscene)")
    for name, mesh in (("snake", snake_mesh), ("camel", camel_mesh)):
        path = write_model(tmp_path / f"{name}.wrl", mesh)
        run = subprocess.run([exe, str(path)], capture_output=True, text=True, timeout=120)
        # tovrmlx3d exits 0 even on a parse error: any message on stderr fails
        assert run.returncode == 0 and run.stderr == "", run.stderr
        assert "IndexedFaceSet" in run.stdout
    bad = tmp_path / "bad.wrl"
    bad.write_text(HEADER + "\nShape { geometry IndexedFaceSet { bogus 3 } }\n")
    assert subprocess.run([exe, str(bad)], capture_output=True, text=True, timeout=60).stderr != ""
