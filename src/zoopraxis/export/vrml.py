"""VRML 2.0 (VRML97): a scene graph written as text, and a :class:`~zoopraxis.body.Mesh` in it.

:func:`format_scene` writes any tree of :class:`Node` values and a list of :class:`Route`
lines, so animation (TimeSensor, OrientationInterpolator, PositionInterpolator and the ROUTEs
between them) can be added to a model's nodes later. :func:`mesh_nodes` builds the model:
one ``Transform`` per part, named ``DEF <part>`` and nested as the parts are, translated to the
part's joint, holding a ``Shape`` with an ``Appearance``/``Material`` and an ``IndexedFaceSet``
(``coord``, per-vertex ``normal``, ``coordIndex`` with every face ended by -1, ``solid TRUE``,
``ccw TRUE``). Units metres, Y up (as VRML's own).

References
----------
ISO/IEC 14772-1:1997, The Virtual Reality Modeling Language (nodes, fields, ROUTE).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from zoopraxis.body._mesh import Mesh
from zoopraxis.export._colours import part_colour

HEADER = "#VRML V2.0 utf8"



@dataclass(frozen=True)
class Node:
    """One VRML node: ``[DEF name] type { field value ... }``.

    Field values: a :class:`Node` (SFNode), a list of nodes (MFNode), ``bool`` (SFBool),
    ``int``/``float`` (SFInt32/SFFloat), ``str`` (SFString, quoted), a tuple of numbers
    (SFVec3f, SFColor, SFRotation ...), a 2-D array (MFVec3f, MFVec2f, MFRotation: one row an
    entry), a 1-D integer array (MFInt32), a 1-D float array (MFFloat), a list of str (MFString).
    """

    type: str
    fields: tuple[tuple[str, object], ...] = ()
    name: str | None = None

    @classmethod
    def of(cls, type_: str, name: str | None = None, **fields) -> "Node":
        """``Node.of("Material", diffuseColor=(1, 0, 0))``: fields in keyword order."""
        return cls(type_, tuple(fields.items()), name)


@dataclass(frozen=True)
class Route:
    """``ROUTE from_node.from_field TO to_node.to_field`` (nodes by their DEF names)."""

    from_node: str
    from_field: str
    to_node: str
    to_field: str


@dataclass(frozen=True)
class Scene:
    """Top-level nodes and routes of a VRML file."""

    nodes: tuple[Node, ...]
    routes: tuple[Route, ...] = field(default=())


_NAME_OK = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def vrml_name(text: str) -> str:
    """``text`` as a VRML identifier: letters, digits and ``_``, not starting with a digit."""
    s = re.sub(r"[^A-Za-z0-9_]", "_", text) or "_"
    return s if _NAME_OK.fullmatch(s) else "_" + s


def _num(v) -> str:
    if isinstance(v, (bool, np.bool_)):
        return "TRUE" if v else "FALSE"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    f = float(v)
    if not np.isfinite(f):
        raise ValueError(f"VRML fields hold finite numbers, got {f}")
    text = f"{f:.7g}"
    return "0" if text == "-0" else text


def _string(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _value(v, indent: str, lines: list[str], head: str) -> None:
    """Append the lines of ``head value`` at ``indent``."""
    inner = indent + "  "
    if isinstance(v, Node):
        _node(v, indent, lines, head)
    elif isinstance(v, (list, tuple)) and v and all(isinstance(x, Node) for x in v):
        lines.append(f"{indent}{head}[")
        for x in v:
            _node(x, inner, lines, "")
        lines.append(f"{indent}]")
    elif isinstance(v, (list, tuple)) and v and all(isinstance(x, str) for x in v):
        lines.append(f"{indent}{head}[ {', '.join(_string(x) for x in v)} ]")
    elif isinstance(v, str):
        lines.append(f"{indent}{head}{_string(v)}")
    elif isinstance(v, (bool, int, float, np.number, np.bool_)):
        lines.append(f"{indent}{head}{_num(v)}")
    elif isinstance(v, tuple):
        lines.append(f"{indent}{head}{' '.join(_num(x) for x in v)}")
    elif isinstance(v, list) and not v:
        lines.append(f"{indent}{head}[ ]")
    elif isinstance(v, np.ndarray) and v.ndim == 2 and v.dtype.kind == "f":
        if not np.isfinite(v).all():
            raise ValueError("VRML fields hold finite numbers, got NaN or infinity")
        fmt = inner + " ".join(["%.7g"] * v.shape[1]) + ","
        lines.append(f"{indent}{head}[")
        lines.extend(fmt % tuple(row) for row in (v + 0.0).tolist())  # + 0.0: no "-0"
        lines.append(f"{indent}]")
    elif isinstance(v, np.ndarray) and v.ndim == 2:
        lines.append(f"{indent}{head}[")
        lines.extend(f"{inner}{' '.join(_num(x) for x in row)}," for row in v)
        lines.append(f"{indent}]")
    elif isinstance(v, np.ndarray) and v.ndim == 1:
        lines.append(f"{indent}{head}[")
        per = 12
        for s in range(0, len(v), per):
            lines.append(f"{inner}{', '.join(_num(x) for x in v[s:s + per])},")
        lines.append(f"{indent}]")
    else:
        raise TypeError(f"no VRML field type for a {type(v).__name__}")


def _node(n: Node, indent: str, lines: list[str], head: str) -> None:
    name = f"DEF {vrml_name(n.name)} " if n.name else ""
    lines.append(f"{indent}{head}{name}{n.type} {{")
    for key, value in n.fields:
        _value(value, indent + "  ", lines, f"{key} ")
    lines.append(f"{indent}}}")


def format_scene(scene: Scene | Sequence[Node], *, comment: str | None = None) -> str:
    """The text of a VRML 2.0 file: the header, an optional comment, the nodes, the ROUTEs."""
    if not isinstance(scene, Scene):
        scene = Scene(tuple(scene))
    lines = [HEADER]
    if comment:
        lines.extend(f"# {c}" for c in comment.splitlines())
    for n in scene.nodes:
        _node(n, "", lines, "")
    for r in scene.routes:
        lines.append(f"ROUTE {vrml_name(r.from_node)}.{r.from_field} TO {vrml_name(r.to_node)}.{r.to_field}")
    return "\n".join(lines) + "\n"


def _coord_index(f: np.ndarray) -> np.ndarray:
    return np.c_[f, np.full(len(f), -1)].ravel().astype(np.int64)


def appearance(i: int) -> Node:
    """The ``Appearance`` of part ``i``: the preview's colour (sRGB, as VRML viewers light it)."""
    return Node.of("Appearance", material=Node.of("Material", diffuseColor=part_colour(i),
                                                  specularColor=(0.1, 0.1, 0.1), shininess=0.2))


def mesh_nodes(mesh: Mesh) -> list[Node]:
    """The top-level nodes of ``mesh``: a ``Transform DEF <name>`` holding the part tree.

    Each part is a ``Transform DEF <part>`` at its joint (relative to its parent's), whose
    children are its ``Shape`` and the Transforms of its child parts; coordinates are local to
    the part's joint, so a later ``OrientationInterpolator`` routed to ``<part>.set_rotation``
    turns the part about its joint.
    """
    def part(i: int) -> Node:
        v, n, f = mesh.part_arrays(i)
        shape = Node.of(
            "Shape",
            appearance=appearance(i),
            geometry=Node.of(
                "IndexedFaceSet",
                solid=True,
                ccw=True,
                convex=True,
                normalPerVertex=True,
                coord=Node.of("Coordinate", point=v - mesh.origins[i]),
                normal=Node.of("Normal", vector=n),
                coordIndex=_coord_index(f),
            ),
        )
        parent = mesh.parents[i]
        base = np.zeros(3) if parent is None else mesh.origins[parent]
        kids = [part(j) for j, p in enumerate(mesh.parents) if p == i]
        return Node.of("Transform", name=mesh.parts[i], translation=tuple(mesh.origins[i] - base),
                       children=[shape, *kids])

    roots = [part(i) for i, p in enumerate(mesh.parents) if p is None]
    top = mesh.name if vrml_name(mesh.name) not in {vrml_name(p) for p in mesh.parts} else mesh.name + "_model"
    return [Node.of("Transform", name=top, children=roots)]


def encode_vrml(mesh: Mesh, *, extra: Sequence[Node] = (), routes: Sequence[Route] = ()) -> bytes:
    """``mesh`` as a VRML 2.0 file (UTF-8), with ``extra`` nodes and ``routes`` after it.

    Parameters
    ----------
    mesh : Mesh
        Metres, right-handed, Y up (:func:`zoopraxis.body.body_mesh`).
    extra : sequence of Node, keyword-only
        Nodes written after the model's (interpolators, a time sensor).
    routes : sequence of Route, keyword-only
        ROUTE statements written last.

    Returns
    -------
    bytes
        The ``.wrl`` file.
    """
    scene = Scene(tuple(mesh_nodes(mesh)) + tuple(extra), tuple(routes))
    comment = f"{mesh.name}: {len(mesh.parts)} part(s), metres, Y up; written by zoopraxis"
    return format_scene(scene, comment=comment).encode("utf-8")
