"""Filling the holes the animals leave: our exemplar-based inpainting beside OpenCV's.

Target (issue 5): at most 5 s on one core for a 1000x700 picture with a 10% hole (the PyPI
package ``exemplar-based-inpainting`` takes about 1.4 s for 200x200, by the issue). References
in the same run, on the same picture and hole: OpenCV's Telea (``cv2.inpaint``, fast
marching) and ``cv2.xphoto.inpaint`` with ``INPAINT_FSR_FAST``; ``INPAINT_FSR_BEST`` only on the
same picture at 200x140 (it would take many minutes on the large one).

Data: the herd photo (``groups/darknet_horses.jpg``, 773x512) resized to 1000x700. The holes
are the horses cut out by ``zoopraxis.extract.extract`` with the boxes and strokes of
``examples/herd/project.json`` (not timed), scaled up and dilated by 9 px: the two
horses that get animated (12% of the picture) and all five (a clean plate, 18%). Our
exemplar method copies only from pixels outside every horse (``source``), so that the
horses left standing are not copied into the grass.

Quality, where a ground truth exists: the grey horse's hole shape (3/4 size) moved onto
background (right of the herd across the horizon and the hills; in the grass below), filled
and compared with the real pixels: PSNR over the hole (it rewards a smooth guess: a blur
scores well, a sharp texture shifted by a few pixels scores badly) and the detail ratio,
mean gradient magnitude of the filled hole over that of the true background (1: as much
texture as the real thing; a smooth fill is far below 1). Speed is reported, never asserted.

Growth: the same picture with holes of 5, 10, 15, 20 and 30%: the pixels within a signed
distance of the five horses (negative inside a horse), the threshold the quantile that gives
that fraction, so the hole is the horses eroded (5, 10%) or dilated (15% and up); copying
from outside every horse and outside the hole. ``t = c area^k`` fitted by least squares on
the logs, ours and Telea.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import json  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402
from timing import fitted_exponent, median_wall_cpu  # noqa: E402

NAME = "inpaint"
SIZE = (1000, 700)  # (width, height)
ROOT = Path(__file__).resolve().parents[1]
PHOTO = ROOT / ".." / "shared" / "data" / "groups" / "darknet_horses.jpg"
PROJECT = ROOT / "examples" / "herd" / "project.json"
DILATE = 9
SMALL = (200, 140)
#: Top-left (x, y) of the quality holes at 1000x700: right of the herd across the horizon
#: and the hills, and in the grass below it.
QUALITY_AT = {"horizon and hills": (805, 190), "grass": (600, 510)}
REPEATS = 3
#: Hole fractions of the growth table.
GROWTH = (0.05, 0.10, 0.15, 0.20, 0.30)
METHODS = {"ours exemplar (patch 9)": "exemplar", "cv2.inpaint TELEA": "telea", "cv2.xphoto FSR_FAST": "fsr"}


def _seconds(fn, method):
    """Median wall and CPU seconds of REPEATS after a warm-up; FSR (seconds to minutes a
    call) is timed once."""
    if method.startswith("fsr"):
        return median_wall_cpu(fn, 1, warm_up=False)
    return median_wall_cpu(fn, REPEATS)


def herd_holes() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The 1000x700 herd picture and four masks: the animated horses, every horse (each
    dilated), the grey horse's own silhouette and every horse's (both undilated) at that size."""
    from zoopraxis.extract import extract
    from zoopraxis.io import read_picture

    rgb = read_picture(PHOTO).rgb
    project = json.loads(PROJECT.read_text())
    masks = {}
    for snap in project["snapshots"]:
        cut = extract(rgb, snap["box"], fg=snap["fg"], bg=snap["bg"], brush=snap["brush"], name=snap["id"])
        masks[snap["id"]] = (cut.mask, snap["excluded"])
    big = cv2.resize(rgb, SIZE, interpolation=cv2.INTER_CUBIC).clip(0, 1).astype(np.float32)
    disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * DILATE + 1, 2 * DILATE + 1))

    def scaled(m, dilate=True):
        m = cv2.resize(m.astype(np.uint8), SIZE, interpolation=cv2.INTER_NEAREST)
        return (cv2.dilate(m, disc) if dilate else m).astype(bool)

    animated = np.logical_or.reduce([scaled(m) for m, excluded in masks.values() if not excluded])
    every = np.logical_or.reduce([scaled(m) for m, _ in masks.values()])
    return big, animated, every, scaled(masks["grey-right"][0]), np.logical_or.reduce(
        [scaled(m, dilate=False) for m, _ in masks.values()])


def growth_holes(horses: np.ndarray, fractions=GROWTH) -> list[np.ndarray]:
    """Holes of the given fractions of the picture grown from (or shrunk into) ``horses``:
    the pixels whose signed distance to the horses (negative inside) is at most the
    fraction's quantile of it."""
    u8 = horses.astype(np.uint8)
    signed = cv2.distanceTransform(1 - u8, cv2.DIST_L2, 5) - cv2.distanceTransform(u8, cv2.DIST_L2, 5)
    return [signed <= np.quantile(signed, f) for f in fractions]


def _growth(rgb, horses, every, inpaint) -> dict:
    rows = []
    for hole in growth_holes(horses):
        source = ~(every | hole)
        times = {name: _seconds(lambda: _fill(inpaint, rgb, hole, method, source), method)
                 for name, method in METHODS.items() if method != "fsr"}
        rows.append({"hole_fraction": float(hole.mean()), "s": {n: t[0] for n, t in times.items()},
                     "cpu_s": {n: t[1] for n, t in times.items()}})
    area = [row["hole_fraction"] for row in rows]
    return {"rows": rows, "exponent": {clock: {name: fitted_exponent(area, [row[clock][name] for row in rows])
                                               for name in rows[0][clock]} for clock in ("s", "cpu_s")}}


def _detail(rgb, region):
    grey = rgb @ np.array([0.299, 0.587, 0.114], np.float32)
    gx, gy = cv2.Sobel(grey, cv2.CV_32F, 1, 0), cv2.Sobel(grey, cv2.CV_32F, 0, 1)
    return float(np.hypot(gx, gy)[region].mean())


def _fill(inpaint, rgb, hole, method, source):
    """``inpaint``; the exemplar method copies only from ``source`` (no horse at all)."""
    return inpaint(rgb, hole, method=method, **({"source": source} if method == "exemplar" else {}))


def _quality(rgb, hole, source, inpaint):
    truth_detail = _detail(rgb, hole)
    rows = {}
    for name, method in METHODS.items():
        out = _fill(inpaint, rgb, hole, method, source)
        mse = float(((out - rgb)[hole] ** 2).mean())
        rows[name] = {"psnr_db": 10 * np.log10(1 / mse), "detail": _detail(out, hole) / truth_detail}
    return rows


def run() -> dict:
    cv2.setNumThreads(1)
    if not PHOTO.is_file():
        return {"skipped": f"the herd photo is not at {PHOTO}"}
    from zoopraxis.io import mask_box
    from zoopraxis.render import inpaint

    rgb, animated, every, grey, horses = herd_holes()
    cases = {}
    for label, hole in (("animated horses", animated), ("all five horses", every)):
        times = {name: _seconds(lambda: _fill(inpaint, rgb, hole, method, ~every), method)
                 for name, method in METHODS.items()}
        cases[label] = {"hole_fraction": float(hole.mean()), "s": {n: t[0] for n, t in times.items()},
                        "cpu_s": {n: t[1] for n, t in times.items()}}
    # the same picture and hole at 200x140 (the PyPI figure is for 200x200)
    small = cv2.resize(rgb, SMALL, interpolation=cv2.INTER_AREA)
    small_hole = cv2.resize(animated.astype(np.uint8), SMALL, interpolation=cv2.INTER_NEAREST).astype(bool)
    small_source = ~cv2.resize(every.astype(np.uint8), SMALL, interpolation=cv2.INTER_NEAREST).astype(bool)
    small_times = {name: _seconds(lambda: _fill(inpaint, small, small_hole, m, small_source), m)
                   for name, m in dict(METHODS, **{"cv2.xphoto FSR_BEST": "fsr_best"}).items()}
    cases[f"animated horses at {SMALL[0]}x{SMALL[1]}"] = {
        "hole_fraction": float(small_hole.mean()), "s": {n: t[0] for n, t in small_times.items()},
        "cpu_s": {n: t[1] for n, t in small_times.items()}}
    # quality: the grey horse's silhouette (dilated, 3/4 size) on background it does not touch
    disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * DILATE + 1, 2 * DILATE + 1))
    x0, y0, x1, y1 = mask_box(grey)
    shape = cv2.dilate(grey.astype(np.uint8), disc)[y0 - DILATE : y1 + DILATE + 1, x0 - DILATE : x1 + DILATE + 1]
    shape = cv2.resize(shape, None, fx=0.75, fy=0.75, interpolation=cv2.INTER_NEAREST).astype(bool)
    quality = {}
    for label, (x, y) in QUALITY_AT.items():
        moved = np.zeros(every.shape, bool)
        moved[y: y + shape.shape[0], x: x + shape.shape[1]] = shape[: SIZE[1] - y, : SIZE[0] - x]
        if (moved & every).any():
            raise RuntimeError(f"the {label} hole overlaps a horse; move it")
        quality[label] = {"hole_fraction": float(moved.mean()), "rows": _quality(rgb, moved, ~every & ~moved, inpaint)}
    ours = "ours exemplar (patch 9)"
    ten = cases["animated horses"]["s"]
    return {"size": list(SIZE), "cases": cases, "quality": quality, "growth": _growth(rgb, horses, every, inpaint),
            "ratios_animated": {name: s / ten[ours] for name, s in ten.items()}}


def table(r: dict) -> str:
    """The result as a plain text table."""
    if "skipped" in r:
        return f"inpaint benchmark SKIPPED, nothing measured: {r['skipped']}"
    w, h = r["size"]
    lines = [f"Inpainting the herd photo at {w}x{h}, one thread (wall seconds; x: time over ours; "
             "CPU seconds of the process)", ""]
    for label, case in r["cases"].items():
        ours = case["s"]["ours exemplar (patch 9)"]
        lines.append(f"{label}, hole {100 * case['hole_fraction']:.1f}%")
        for name, s in case["s"].items():
            lines.append(f"  {name:<28}{s:>9.3f} s{s / ours:>9.2f}x{case['cpu_s'][name]:>9.3f} s CPU")
    lines += ["", "Quality on a hole of horse shape moved onto background (PSNR dB / detail ratio, 1 = as textured "
              "as the truth)"]
    for label, q in r["quality"].items():
        lines.append(f"{label}, hole {100 * q['hole_fraction']:.1f}%")
        for name, x in q["rows"].items():
            lines.append(f"  {name:<28}{x['psnr_db']:>8.2f} dB{x['detail']:>8.2f}")
    g = r["growth"]
    lines += ["", "Growth: holes grown from (or shrunk into) the five horses, seconds, t = c area^k",
              f"  {'hole':<34}" + "".join(f"{100 * row['hole_fraction']:>8.1f}%" for row in g["rows"]) + f"{'k':>8}"]
    for clock, what in (("s", "wall"), ("cpu_s", "CPU")):
        for name, k in g["exponent"][clock].items():
            lines.append(f"  {name + ', ' + what:<34}" + "".join(f"{row[clock][name]:>8.3f}s" for row in g["rows"])
                         + f"{k:>8.2f}")
    return "\n".join(lines)
