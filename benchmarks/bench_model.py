"""3D model creation from a 1.5-megapixel picture and its background (issue 6).

Target: at most 0.5 s for segmentation, skeleton (or articulation), mesh and GLB together; the
paper (animal models and motion synthesis in 3D, section 4) took 26 s on a 2.8 GHz Pentium 4.
Each stage is timed on its own (median of repeats after a warm-up), one thread.

Data, both upscaled (bilinear) to 1.5 megapixels:
- zebrafish: ``undulation/stytra_zebrafish/freeswim`` frame 00100 and its real empty
  ``background.png`` (210x80, upscaled about 9x); one axis (``skeleton``).
- camel: DAVIS ``camel`` frame 00020 (480x270, about 3.4x) with a background made by
  inpainting the animal (its DAVIS mask, dilated) out of the frame: DAVIS cameras move, so a
  median of the frames is no empty scene. Parts from ``articulate``. The segmentation's IoU
  against the DAVIS mask is reported, so the time is that of a real result.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import logging  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402

from timing import median_seconds  # noqa: E402

NAME = "model"
MEGAPIXELS = 1.5
REPEATS = 5
TARGET_S = 0.5
PAPER_S = 26.0
DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data"


def _upscale(a: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    return cv2.resize(a, (shape[1], shape[0]), interpolation=cv2.INTER_LINEAR)


def _target_shape(h: int, w: int) -> tuple[int, int]:
    f = np.sqrt(MEGAPIXELS * 1e6 / (h * w))
    return int(round(h * f)), int(round(w * f))


def _cases():
    fish = DATA / "undulation" / "stytra_zebrafish" / "freeswim"
    img = np.array(Image.open(fish / "frames" / "00100.png").convert("RGB"))
    bg = np.array(Image.open(fish / "background.png").convert("RGB"))
    shape = _target_shape(*img.shape[:2])
    yield "zebrafish, real background", _upscale(img, shape), _upscale(bg, shape), None, False
    camel = DATA / "davis" / "camel"
    img = np.array(Image.open(camel / "frames" / "00020.jpg").convert("RGB"))
    mask = np.array(Image.open(camel / "masks" / "00020.png").convert("L")) > 127
    hole = cv2.dilate(mask.astype(np.uint8), np.ones((9, 9), np.uint8))
    bg = cv2.inpaint(img, hole, 5, cv2.INPAINT_TELEA)
    shape = _target_shape(*img.shape[:2])
    truth = _upscale(mask.astype(np.uint8), shape) > 0
    yield "camel, inpainted background", _upscale(img, shape), _upscale(bg, shape), truth, True


def run() -> dict:
    if not DATA.is_dir():
        return {"skipped": f"real data not found at {DATA}"}
    cv2.setNumThreads(1)
    logging.getLogger("zoopraxis").setLevel(logging.ERROR)
    from zoopraxis.body import articulate, skeleton, subtract_background
    from zoopraxis.body._mesh import body_mesh
    from zoopraxis.export import encode_glb

    rows = {}
    for name, img, bg, truth, parts in _cases():
        seg = subtract_background(img, bg)
        find = articulate if parts else skeleton
        body = find(seg.mask, n_points=30)
        mesh = body_mesh(body)
        t = {
            "segmentation": median_seconds(lambda: subtract_background(img, bg), REPEATS),
            "skeleton": median_seconds(lambda: find(seg.mask, n_points=30), REPEATS),
            "mesh": median_seconds(lambda: body_mesh(body), REPEATS),
            "glb": median_seconds(lambda: encode_glb(mesh), REPEATS),
        }
        iou = None if truth is None else float((seg.mask & truth).sum() / (seg.mask | truth).sum())
        rows[name] = {"width": int(img.shape[1]), "height": int(img.shape[0]), "s": t,
                      "total_s": float(sum(t.values())), "parts": len(mesh.parts),
                      "vertices": int(len(mesh.vertices)), "area_px": seg.area, "iou": iou}
    worst = max(r["total_s"] for r in rows.values())
    return {"megapixels": MEGAPIXELS, "target_s": TARGET_S, "paper_s": PAPER_S, "rows": rows,
            "worst_total_s": worst, "within_target": bool(worst <= TARGET_S), "speedup_over_paper": PAPER_S / worst}


def table(r: dict) -> str:
    """The result as a plain text table."""
    if "skipped" in r:
        return f"3D model creation: skipped ({r['skipped']})"
    lines = [f"3D model creation from a {r['megapixels']} MP picture and its background, one thread (ms)", "",
             f"{'case':<30}{'size':>11}{'segment':>9}{'skeleton':>9}{'mesh':>7}{'glb':>7}{'total':>8}"
             f"{'parts':>6}{'IoU':>6}"]
    for name, x in r["rows"].items():
        t = x["s"]
        iou = "" if x["iou"] is None else f"{x['iou']:.2f}"
        lines.append(f"{name:<30}{x['width']:>6}x{x['height']:<4}{1000 * t['segmentation']:>9.0f}"
                     f"{1000 * t['skeleton']:>9.0f}{1000 * t['mesh']:>7.1f}{1000 * t['glb']:>7.1f}"
                     f"{1000 * x['total_s']:>8.0f}{x['parts']:>6}{iou:>6}")
    verdict = "within" if r["within_target"] else "OVER"
    lines += ["", f"slowest total {1000 * r['worst_total_s']:.0f} ms: {verdict} the {1000 * r['target_s']:.0f} ms target; "
              f"{r['speedup_over_paper']:.0f}x faster than the paper's {r['paper_s']:.0f} s"]
    return "\n".join(lines)
