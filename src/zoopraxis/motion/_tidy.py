"""A side-view articulation made ready to walk: the parts that the silhouette's skeleton gets
wrong for a walking model dropped or slimmed (used by ``synth quadruped``).

* A hump taken for a tail: :func:`zoopraxis.body.articulate` names the branch at the body's
  hind end ``"tail"``; on a Bactrian camel (DAVIS ``camel``) the longest such branch runs up
  into the rear hump. A "tail" whose tip rises above every point of the body's axis and that is
  thick halfway along (its half-width there over :data:`HUMP_THICKNESS` of the body's largest)
  is a hump: it is dropped (the body's own rings, as wide as the hindquarters, keep most of
  its height) and ``info["dropped"]`` says so.
* Limbs as thick as the body at their tops: a limb's skeleton points near its joint are
  centred in the hindquarters or the shoulder, so their half-widths (the distance to the
  outline) are the body's, and the leg's rings there stand out of the body as a blob (the
  camel's hind leg). Every limb's half-widths are capped at :data:`LIMB_RADIUS` of the body's
  largest.

Conventions: ``(x, y)`` pixels of the source picture, y down (a side view: smaller y is
higher).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from zoopraxis.body._articulate import Articulation, Joint, Part

#: A limb's half-width at most, over the body's largest half-width.
LIMB_RADIUS = 0.45
#: A "tail" thicker than this (over the body's largest half-width) halfway along is a hump.
HUMP_THICKNESS = 0.3


def tidy_quadruped(art: Articulation, *, limb_radius: float = LIMB_RADIUS,
                   hump_thickness: float = HUMP_THICKNESS) -> tuple[Articulation, dict]:
    """Drop a hump taken for a tail and cap the limbs' half-widths (module notes).

    Parameters
    ----------
    art : Articulation
        A side view (:func:`zoopraxis.body.articulate`), ``(x, y)`` pixels, y down.
    limb_radius : float, keyword-only
        A limb's half-width at most, over the body's largest.
    hump_thickness : float, keyword-only
        Half-width halfway along over the body's largest above which a rising "tail" is a hump.

    Returns
    -------
    Articulation
        The parts kept (parents and joints renumbered), limbs' radii capped.
    dict
        JSON-ready: ``dropped`` (``{"part", "why"}`` each), ``limb_radius_cap_px`` and
        ``capped_limbs`` (the limbs whose half-widths were lowered).
    """
    body = art.parts[0].skeleton
    r_max = float(body.radii.max())
    top = float(body.points[:, 1].min())
    drop, dropped = set(), []
    for i, p in enumerate(art.parts):
        if p.name != "tail" or len(p.skeleton.points) < 3:
            continue
        pts, rad = p.skeleton.points, p.skeleton.radii
        mid = float(rad[len(rad) // 2])
        if pts[-1, 1] < top and mid > hump_thickness * r_max:
            drop.add(i)
            dropped.append({"part": p.name, "why": f"its tip rises {top - float(pts[-1, 1]):.1f} px above the body's "
                            f"axis and it is {mid:.1f} px thick halfway (body: {r_max:.1f} px): a hump, not a tail"})
    # parts hung on a dropped part go too
    for i, p in enumerate(art.parts):
        if p.parent is not None and p.parent in drop:
            drop.add(i)
    keep = [i for i in range(len(art.parts)) if i not in drop]
    new = {old: k for k, old in enumerate(keep)}
    cap = limb_radius * r_max
    parts, capped = [], []
    for i in keep:
        p = art.parts[i]
        sk = p.skeleton
        if p.name.startswith("limb") and sk.radii.max() > cap:
            sk = replace(sk, radii=np.minimum(sk.radii, cap).astype(sk.radii.dtype))
            capped.append(p.name)
        parts.append(Part(name=p.name, skeleton=sk, parent=None if p.parent is None else new[p.parent]))
    joints = tuple(Joint(parent=new[j.parent], child=new[j.child], xy=j.xy, angle=j.angle)
                   for j in art.joints if j.parent in new and j.child in new)
    return (Articulation(axis=art.axis, parts=tuple(parts), joints=joints),
            {"dropped": dropped, "limb_radius_cap_px": round(cap, 3), "capped_limbs": capped})
