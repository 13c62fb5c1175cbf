"""``zoopraxis demo``: the still-picture pipeline end to end on a sample inside the package.

The sample is Muybridge's gallop: 13 photographs of one stride (public domain), each a horse
on white. The demo makes every horse's mask from its photograph (the background is known
to be white), composes a herd still from them, the horses at three depths over a painted
landscape, and runs the pipeline on that still as a user would: a project, the horses'
masks imported (graph-cut extraction on the still loses the thinnest legs at this size,
and they would be left standing in the background), ordering into the motion cycle,
consistency refinement, and a render of the herd galloping across over the landscape with
the horses removed and the holes inpainted. The horses' feet are anchored (the ground
speed follows the stride, so hooves do not slide), and every horse goes once round a
track that wraps out of sight and is a whole number of its strides long, so the clip
loops. It writes ``animation.gif``, ``animation.mp4``,
``motion.json`` and ``graph.png`` (the contract), ``herd.png`` (the still) and the project.

Conventions: pictures RGB float32 in [0, 1] indexed ``[row, col]``; points and boxes
``(x, y)`` pixels.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass, replace
from importlib.resources import as_file, files
from pathlib import Path

import cv2
import numpy as np
from scipy import ndimage

from zoopraxis.extract import edge_matte
from zoopraxis.io import (Animation, Motion, SnapshotEntry, atomic_write_bytes, largest_piece, mask_box, read_picture,
                          to_uint8, write_motion)

WIDTH, HEIGHT = 960, 540
HORIZON = 250
#: (feet row, scale, horses) of the three depths, farthest first.
ROWS = ((332, 0.34, 5), (412, 0.45, 4), (522, 0.60, 4))
SEED = 7


def photo_mask(rgb: np.ndarray, *, white: float = 0.85, fill_above: float = 0.5) -> np.ndarray:
    """The animal of a photograph on a white background: darker than ``white``, specks
    removed, the largest component kept, and the holes in its upper part filled (the white
    patches where the rider was painted out of these plates), not those lower down (the
    background seen between crossed legs). ``bool`` ``[row, col]``.

    Against the cut-outs' own alpha channels: IoU 0.957 on average, 0.856 at worst (a
    patch that opens onto the background cannot be told from it)."""
    grey = np.asarray(rgb, np.float32).mean(axis=2) if rgb.ndim == 3 else np.asarray(rgb, np.float32)
    dark = cv2.GaussianBlur(grey, (0, 0), 0.8) < white
    dark = cv2.morphologyEx(dark.astype(np.uint8), cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
    keep = largest_piece(dark, fill_holes=False, connectivity=4)
    if not keep.any():
        return keep
    holes, count = ndimage.label(ndimage.binary_fill_holes(keep) & ~keep)
    rows = np.flatnonzero(keep.any(axis=1))
    line = rows[0] + fill_above * (rows[-1] - rows[0])
    centres = ndimage.center_of_mass(holes, holes, range(1, count + 1)) if count else []
    upper = [k + 1 for k, (cy, _) in enumerate(centres) if cy < line]
    return keep | np.isin(holes, upper)


def _clean_photo(rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A gallop photograph and its mask, with the white patches inside the horse (where the
    rider was painted out of these plates) filled from the coat around them (Telea: the
    coat is dark and plain, and exemplar-based filling took 0.6 s a photograph)."""
    from zoopraxis.render import inpaint

    mask = photo_mask(rgb)
    grey = rgb.mean(axis=2)
    patches = cv2.dilate((mask & (grey > 0.8)).astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool) & mask
    if patches.any():
        rgb = inpaint(np.asarray(rgb, np.float32), patches, method="telea")
    return rgb, mask


def _noise(shape: tuple[int, int], scale: float, rng: np.random.Generator) -> np.ndarray:
    """Smooth value noise in [-1, 1]: a random grid of cell ``scale`` pixels, resized."""
    h, w = shape
    grid = rng.uniform(-1, 1, (max(2, int(h / scale) + 2), max(2, int(w / scale) + 2))).astype(np.float32)
    big = cv2.resize(grid, (int(grid.shape[1] * scale), int(grid.shape[0] * scale)), interpolation=cv2.INTER_CUBIC)
    return big[:h, :w]


def _ridge(width: int, base: float, amplitude: float, rng: np.random.Generator) -> np.ndarray:
    x = np.arange(width, dtype=np.float64)
    y = np.zeros(width)
    for octave in range(5):
        period = 600 / 2**octave
        y += amplitude / 2**octave * np.sin(2 * np.pi * x / period + rng.uniform(0, 2 * np.pi))
    return base - y


def landscape(width: int = WIDTH, height: int = HEIGHT, horizon: int = HORIZON, seed: int = SEED) -> np.ndarray:
    """A painted landscape: sky with soft clouds, two ranges of hills in haze, a meadow with
    perspective texture.

    Parameters
    ----------
    width, height : int
        Its size in pixels.
    horizon : int
        The row where the meadow begins.
    seed : int
        Seed of the clouds, hills and grass.

    Returns
    -------
    (height, width, 3) float32 array
        RGB in [0, 1], ``[row, col]``.
    """
    rng = np.random.default_rng(seed)
    yy = np.arange(height, dtype=np.float32)[:, None] * np.ones((1, width), np.float32)
    img = np.zeros((height, width, 3), np.float32)
    t = np.clip(yy / horizon, 0, 1)[..., None]
    img[:] = (1 - t) * np.array([0.42, 0.62, 0.88]) + t * np.array([0.80, 0.87, 0.93])
    clouds = np.clip(_noise((height, width), 90, rng) + 0.5 * _noise((height, width), 30, rng) - 0.35, 0, 1)
    img += (clouds * (yy < horizon) * (1 - t[..., 0]) * 0.5)[..., None] * (1 - img)
    for base, amp, colour in ((horizon - 45, 30, (0.56, 0.64, 0.70)), (horizon - 12, 16, (0.36, 0.50, 0.33))):
        top = _ridge(width, base, amp, rng)[None, :]
        hill = yy >= top
        shade = 1 + 0.06 * _noise((height, width), 40, rng)
        img[hill] = (np.array(colour, np.float32) * shade[..., None])[hill]
    ground = yy >= horizon
    depth = np.clip((yy - horizon) / (height - horizon), 0, 1)  # 0 far, 1 near
    grass = (1 - depth)[..., None] * np.array([0.50, 0.58, 0.30]) + depth[..., None] * np.array([0.36, 0.47, 0.20])
    fine = _noise((height, width), 3, rng)
    coarse = _noise((height, width), 25, rng)
    texture = 1 + (0.05 + 0.12 * depth) * fine + 0.08 * coarse
    img[ground] = (grass * texture[..., None])[ground]
    return np.clip(img, 0, 1).astype(np.float32)


@dataclass(frozen=True)
class Herd:
    """The composed still: the picture, and per horse its id, box, mask and feet row."""

    picture: np.ndarray
    ids: tuple[str, ...]
    boxes: tuple[tuple[float, float, float, float], ...]
    masks: tuple[np.ndarray, ...]
    feet: tuple[float, ...]
    scales: tuple[float, ...]


def compose_herd(photos: dict[str, np.ndarray], background: np.ndarray, *, seed: int = SEED) -> Herd:
    """Place every photographed horse on ``background`` at one of the :data:`ROWS`, in a
    shuffled order (so neighbours are in unrelated phases), farther ones first. Each horse is
    lifted off its white page by an edge matte (:func:`zoopraxis.extract.edge_matte`), so the
    page leaves no light outline on the field.

    Parameters
    ----------
    photos : dict
        ``{name: (h, w, 3) float32}`` photographs of one horse each on white.
    background : (H, W, 3) float32 array
        The scene (:func:`landscape`), at least 960 x 540 for the :data:`ROWS`.
    seed : int, keyword-only
        Seed of the shuffle and the horses' places.

    Returns
    -------
    Herd
        Boxes ``(x0, y0, x1, y1)`` pixels of the still, both corners inside.
    """
    rng = np.random.default_rng(seed)
    names = list(photos)
    rng.shuffle(names)
    out = background.copy()
    h, w = out.shape[:2]
    ids, boxes, masks, feet, scales = [], [], [], [], []
    k = 0
    for row, scale, count in ROWS:
        slots = (np.arange(count) + 0.5) * w / count + rng.uniform(-0.12, 0.12, count) * w / count
        for cx in slots:
            name = names[k]
            k += 1
            rgb, mask = _clean_photo(photos[name])
            # the white page out of the horse's edge pixels; these plates blur an edge over
            # about 5 px and photo_mask sits in its light end, so the band reaches 6 px in
            # (ring minus interior of the 13 mattes: 0.030 with inside=4, -0.016 with 6)
            matte = edge_matte(rgb, mask, inside=6)
            x0, y0, x1, y1 = mask_box(matte.alpha > 0)
            sub = matte.rgba()[y0 : y1 + 1, x0 : x1 + 1]
            sub[..., :3] *= sub[..., 3:]  # premultiplied, so the resize mixes no colour of the page
            small = cv2.resize(sub, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
            alpha = small[..., 3]
            crop = small[..., :3]
            ch, cw = alpha.shape
            left = int(np.clip(round(cx - cw / 2), 4, w - cw - 4))  # whole horses: none cut by the frame
            top = int(round(row - ch))
            l0, t0 = max(left, 0), max(top, 0)
            l1, t1 = min(left + cw, w), min(top + ch, h)
            a = alpha[t0 - top : t1 - top, l0 - left : l1 - left, None]
            region = out[t0:t1, l0:l1]
            region[:] = crop[t0 - top : t1 - top, l0 - left : l1 - left] + (1 - a) * region
            full = np.zeros((h, w), bool)
            full[t0:t1, l0:l1] = a[..., 0] > 0.2  # thin legs: every pixel the horse touches
            ids.append(f"horse-{name}")
            boxes.append((float(l0), float(t0), float(l1 - 1), float(t1 - 1)))
            masks.append(full)
            feet.append(float(row))
            scales.append(scale)
    return Herd(out, tuple(ids), tuple(boxes), tuple(masks), tuple(feet), tuple(scales))


def sample_photos() -> dict[str, np.ndarray]:
    """The 13 gallop photographs shipped in the package, RGB float32, by file stem."""
    with as_file(files("zoopraxis") / "data" / "horse_gallop" / "frames") as folder:
        return {p.stem: read_picture(p).rgb for p in sorted(Path(folder).glob("*.png"))}


def run_demo(out: str | os.PathLike, *, seconds: float = 6.0, fps: float = 25.0,
             formats=("gif", "mp4"), width: int = WIDTH, height: int = HEIGHT, blur: int = 5) -> dict:
    """Compose the herd still, run the pipeline on it and write the contract's files into
    ``out``.

    The clip loops seamlessly: every horse makes a whole number of strides and laps of its
    wrapping track in ``seconds`` (:func:`_gallops` picks each horse's rate).

    Parameters
    ----------
    out : path-like
        The folder written (made when missing; its ``project/`` is made anew).
    seconds, fps : float, keyword-only
        The clip's length and frame rate.
    formats : sequence of str, keyword-only
        The clips (:data:`zoopraxis.project.render.FORMATS`).
    width, height : int, keyword-only
        The still's size in pixels (the herd is composed at 960 x 540 and resized).
    blur : int, keyword-only
        Motion-blur samples a frame.

    Returns
    -------
    dict
        ``files`` (the paths written), ``cycle`` (the :class:`~zoopraxis.cycle.MotionCycle`),
        ``herd`` (the composed :class:`Herd`), ``project`` (the project folder's path).
    """
    from zoopraxis.io import create_project, encode_png
    from zoopraxis.project.folder import ProjectFolder
    from zoopraxis.project.import_masks import import_masks
    from zoopraxis.project.order import order_folder, project_document
    from zoopraxis.project.refine import refine_project
    from zoopraxis.project.render import render_project
    from zoopraxis.viz import render_graph_png

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    photos = sample_photos()
    scene = landscape(width, height, horizon=int(HORIZON * height / HEIGHT))
    herd = compose_herd(photos, scene) if (width, height) == (WIDTH, HEIGHT) else _scaled_herd(photos, scene)
    still = out / "herd.png"
    atomic_write_bytes(still, encode_png(to_uint8(herd.picture)))
    root = out / "project"
    if root.exists():
        shutil.rmtree(root)
    folder = ProjectFolder(create_project(root, [still]).root)
    pad = 6
    snaps = [SnapshotEntry(sid, still.name, (max(0.0, x0 - pad), max(0.0, y0 - pad), min(width - 1.0, x1 + pad),
                                              min(height - 1.0, y1 + pad)))
             for sid, (x0, y0, x1, y1) in zip(herd.ids, herd.boxes)]
    folder.save(replace(folder.project.with_snapshots(snaps), cycle="full"))
    drop = out / ".demo-masks"
    drop.mkdir(exist_ok=True)
    for sid, mask in zip(herd.ids, herd.masks):
        atomic_write_bytes(drop / f"{sid}.png", encode_png(mask))
    import_masks(folder, drop)
    shutil.rmtree(drop)
    cycle, masks = order_folder(folder)
    folder.write_motion(project_document(folder, cycle))
    graph = render_graph_png(cycle, masks)
    refine_project(folder)
    motions = _gallops(folder, herd, width, height, seconds)
    folder.save(replace(folder.project, animation=Animation(fps=fps, seconds=seconds, blur=blur, individuals=motions)))
    gif = (width * 2 // 3, height * 2 // 3) if width >= 720 else None  # a GIF one can share; the MP4 full size
    written = render_project(folder, formats, out=out, sizes={"gif": gif} if gif else None)
    write_motion(out / "motion.json", cycle.to_json())
    atomic_write_bytes(out / "graph.png", graph)
    return {"files": [*written, out / "motion.json", out / "graph.png", still], "cycle": cycle, "herd": herd,
            "project": root}


#: Strides a second the demo's horses aim at (a gallop is about 2 to 2.5).
GALLOP_RATE = 2.5


def _gallops(folder, herd: Herd, width: int, height: int, seconds: float) -> dict:
    """Each horse's motion: anchored feet (the ground speed follows its stride, so a horse's
    speed is in proportion to its size), on a straight track that wraps out of sight. A clip
    holds ``c`` whole strides and the track is ``c / k`` strides long for ``k`` laps, so the
    clip loops; of the ``(c, k)`` that keep the wrap out of sight, the one whose rate
    ``c / seconds`` is nearest :data:`GALLOP_RATE`. Each stride is that of the horse as the
    render plays it (:func:`zoopraxis.project.render.scene_individuals`) on a short probe
    track in the direction of its gallop."""
    from zoopraxis.project.render import refined_library, scene_individuals

    rows = {sid: row * height / HEIGHT for sid, row in zip(herd.ids, herd.feet)}
    probe = Animation(individuals={sid: Motion(trajectory=((0.0, y), (1.0, y)), anchor=True) for sid, y in rows.items()})
    refined, library = refined_library(folder, dissolve=probe.dissolve)
    horses = {ind.id: ind for ind in scene_individuals(folder, refined, library, probe, herd.ids)}
    widest = max(x1 - x0 for x0, _, x1, _ in herd.boxes)
    shortest = width + 2 * widest + 20  # the wrap happens out of sight
    out = {}
    for sid, (x0, _, x1, _) in zip(herd.ids, herd.boxes):
        horse = horses[sid]
        stride = max(horse.anchor.stride * horse.anchor.scale(horse.placement), 1.0)
        options = [(c, k) for k in (1, 2, 3) for c in [max(1, int(np.ceil(k * shortest / stride)))]]
        cycles, laps = min(options, key=lambda ck: abs(ck[0] / seconds - GALLOP_RATE))
        margin = (cycles * stride / laps - width) / 2
        out[sid] = Motion(trajectory=((-margin, rows[sid]), (width + margin, rows[sid])), end="wrap", anchor=True,
                          offset=(x0 + x1) / 2 + margin, rate=cycles / seconds)
    return out


def _scaled_herd(photos, scene) -> Herd:
    """:func:`compose_herd` at the default size, resized to the scene's (tests use small demos)."""
    big = compose_herd(photos, cv2.resize(scene, (WIDTH, HEIGHT), interpolation=cv2.INTER_LINEAR))
    h, w = scene.shape[:2]
    sx, sy = w / WIDTH, h / HEIGHT
    masks = tuple(cv2.resize(m.astype(np.float32), (w, h), interpolation=cv2.INTER_AREA) > 0.2 for m in big.masks)
    boxes = tuple((x0 * sx, y0 * sy, x1 * sx, y1 * sy) for x0, y0, x1, y1 in big.boxes)
    picture = cv2.resize(big.picture, (w, h), interpolation=cv2.INTER_AREA)
    return Herd(picture, big.ids, boxes, masks, big.feet, tuple(s * sx for s in big.scales))
