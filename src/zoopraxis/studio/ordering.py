"""The studio's path override: the energy of a candidate path, and saving it.

- ``POST /api/order/energy`` (``{"order": [ids], "cycle": "half" | "full"}``): the Eq. 2-5
  terms of that path with the ordering's distances and normalisation
  (:func:`zoopraxis.project.override.path_energy_of`), the optimiser's path and energy
  where the last ordering recorded them, the time taken; nothing written but the distance
  cache (``out/graph.json``) when it had to be made again;
- ``PUT /api/order`` (the same body): ``out/motion.json`` of that path, written atomically
  (:func:`zoopraxis.project.override.override_motion`), ``out/graph.png`` drawn with it,
  and the studio's state.

``motion.json`` is not in the edit history (which holds ``project.json``): an override is
undone by saving another path or by "reset" (the optimiser's path) or "Run ordering".
Refusals: 400 an id that is not a snapshot id, 422 any other bad body (an unknown key, a
cycle other than half or full, an id of no snapshot, an excluded one, one without a mask,
a repeat, too few), one line naming the key.

Conventions: snapshot ids are strings; ``order`` is in motion order (a full cycle closes
from the last back to the first).
"""

from __future__ import annotations

import time

from zoopraxis.io import is_snapshot_id
from zoopraxis.studio.security import Refused

_KEYS = {"order", "cycle"}


def order_request(body) -> tuple[list[str], str]:
    """``(order, cycle)`` of a path-override body, its shape checked (the project layer
    checks the ids against the project).

    Raises
    ------
    Refused
        422 a body that is not ``{"order": [...], "cycle": ...}``, 400 an id that is not a
        snapshot id.
    """
    if not isinstance(body, dict):
        raise Refused(422, f"body: expected an object {{order, cycle}}, got {type(body).__name__}")
    unknown = sorted(set(body) - _KEYS)
    if unknown:
        raise Refused(422, f"body.{unknown[0]}: unknown key (expected order and cycle)")
    missing = sorted(_KEYS - set(body))
    if missing:
        raise Refused(422, f"body.{missing[0]}: missing")
    order = body["order"]
    if not isinstance(order, list):
        raise Refused(422, f"body.order: expected a list of snapshot ids, got {type(order).__name__}")
    for k, sid in enumerate(order):
        if not isinstance(sid, str):
            raise Refused(422, f"body.order[{k}]: expected a snapshot id, got {sid!r}")
        if not is_snapshot_id(sid):
            raise Refused(400, f"body.order[{k}]: {sid!r} is not a snapshot id")
    return order, body["cycle"]


def order_energy(folder, body) -> dict:
    """The answer of ``POST /api/order/energy``."""
    from zoopraxis.project.override import path_energy_of

    order, cycle = order_request(body)
    t0 = time.perf_counter()
    energy, graph = path_energy_of(folder, order, cycle)
    return {"order": order, "cycle": cycle, "energy": energy.to_dict(), "optimised": graph.optimised,
            "seconds": round(time.perf_counter() - t0, 4)}


def save_order(folder, body) -> dict:
    """Write the override of ``PUT /api/order`` (``out/motion.json``, then ``out/graph.png``
    drawn with it); the answer's ``energy`` is its terms."""
    from zoopraxis.io import atomic_write_bytes
    from zoopraxis.project.override import override_graph_png, override_motion

    order, cycle = order_request(body)
    motion = override_motion(folder, order, cycle)
    png = override_graph_png(folder, motion)  # before anything is written
    folder.write_motion(motion)
    atomic_write_bytes(folder.root / "out" / "graph.png", png)
    return {"energy": motion.energy}
