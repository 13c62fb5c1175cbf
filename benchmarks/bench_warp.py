"""Dense thin-plate-spline warps: exact at every pixel against the edge-aligned grid.

Target (issue 4): the naive dense map costs 200-350 ms at 500x500; the edge-aligned grid
about 8 ms with 0.05 px error on a smooth warp. Reference in the same process:
``scipy.interpolate.RBFInterpolator(kernel="thin_plate_spline")`` evaluated at every pixel.

Data: 100 control points uniform on a 500x500 picture, moved by a smooth field (8 px waves,
the kind of warp morphing makes). Speed is reported as ratios, never asserted.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")


import cv2  # noqa: E402
import numpy as np  # noqa: E402

from timing import median_seconds  # noqa: E402

NAME = "warp"
SIZE = 500
N_POINTS = 100
REPEATS = 5


def _time(fn, repeats=REPEATS):
    return median_seconds(fn, repeats)


def run() -> dict:
    cv2.setNumThreads(1)
    from scipy.interpolate import RBFInterpolator

    from zoopraxis.warp import ThinPlateSpline, dense_map, warp_image

    rng = np.random.default_rng(0)
    src = rng.uniform(0, SIZE - 1, (N_POINTS, 2))
    dst = src + 8 * np.c_[np.sin(2 * np.pi * src[:, 1] / SIZE), np.cos(2 * np.pi * src[:, 0] / (0.8 * SIZE))]
    tps = ThinPlateSpline.fit(src, dst)
    shape = (SIZE, SIZE)
    yy, xx = np.mgrid[:SIZE, :SIZE]
    pixels = np.c_[xx.ravel(), yy.ravel()].astype(np.float64)
    ref = RBFInterpolator(src, dst, kernel="thin_plate_spline", degree=1)
    exact = dense_map(tps, shape, step=1)
    rows = {"scipy RBFInterpolator, every pixel": {"s": _time(lambda: ref(pixels), 1), "max_error_px": 0.0,
                                                   "reported_px": None},
            "ours exact, every pixel": {"s": _time(lambda: dense_map(tps, shape, step=1), 1), "max_error_px": 0.0,
                                        "reported_px": 0.0}}
    for step in (4, 8):
        m = dense_map(tps, shape, step=step)
        err = float(np.hypot(m.map_x - exact.map_x, m.map_y - exact.map_y).max())
        rows[f"ours grid step {step}"] = {"s": _time(lambda: dense_map(tps, shape, step=step)),
                                          "max_error_px": err, "reported_px": m.max_deviation}
    rgba = np.zeros((SIZE, SIZE, 4), np.uint8)
    rgba[100:400, 100:400] = [200, 120, 60, 255]
    rows["ours RGBA warp (grid 8 + remap)"] = {"s": _time(lambda: warp_image(rgba, tps, step=8)),
                                               "max_error_px": rows["ours grid step 8"]["max_error_px"],
                                               "reported_px": rows["ours grid step 8"]["reported_px"]}
    base = rows["scipy RBFInterpolator, every pixel"]["s"]
    return {"size": SIZE, "control_points": N_POINTS, "rows": rows,
            "speedup_grid8_over_scipy": base / rows["ours grid step 8"]["s"]}


def table(r: dict) -> str:
    """The result as a plain text table."""
    lines = [f"Dense TPS map, {r['size']}x{r['size']}, {r['control_points']} control points, one thread", "",
             f"{'method':<36}{'ms':>9}{'max err px':>12}{'reported px':>13}"]
    for name, x in r["rows"].items():
        rep = "" if x["reported_px"] is None else f"{x['reported_px']:.4f}"
        lines.append(f"{name:<36}{1000 * x['s']:>9.1f}{x['max_error_px']:>12.4f}{rep:>13}")
    lines += ["", f"grid step 8 is {r['speedup_grid8_over_scipy']:.0f}x faster than scipy's dense evaluation"]
    return "\n".join(lines)
