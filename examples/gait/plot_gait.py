"""Leg gaits measured from DAVIS + BADJA (camel, bear) and a synthesised walk (paper 2.3.2).

Run from the repository root with ``../shared/data`` beside it::

    PYTHONPATH=src python examples/gait/plot_gait.py /tmp/gait_camel.png

Top: the measured leg-state tables L_i(t) of the camel and the bear (red static, green moving,
grey unseen; paper Figure 10), and the camel's paw speeds over the ground that give its table.
Middle: the table of the walk synthesised with the camel's gait.
Bottom: a strip of the walk's side-view skeleton frames (near legs solid, far legs dashed).
Prints the measured figures as JSON.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from zoopraxis.body import articulate  # noqa: E402
from zoopraxis.io import read_mask  # noqa: E402
from zoopraxis.motion import gait_from_badja, quadruped_motion  # noqa: E402

DAVIS = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "davis"


def measure(seq: str):
    """The gait of a DAVIS clip with BADJA joints."""
    d = DAVIS / seq
    return gait_from_badja(d / "badja_joints.json", d / "frames", d / "masks")


def draw_table(ax, table, frames, title):
    colours = np.array([[0.85, 0.1, 0.1], [0.1, 0.7, 0.2], [0.75, 0.75, 0.75]])
    img = colours[np.where(table < 0, 2, table)]
    ax.imshow(img, aspect="auto", interpolation="nearest",
              extent=(frames[0] - 0.5, frames[-1] + 0.5, len(table) - 0.5, -0.5))
    ax.set_yticks(range(4), [f"L{i + 1} {n}" for i, n in enumerate(("FL", "HL", "FR", "HR"))])
    ax.set_xlabel("frame")
    ax.set_title(title, fontsize=9)


def main(out: str) -> None:
    camel, bear = measure("camel"), measure("bear")
    art = articulate(read_mask(DAVIS / "camel" / "masks" / "00010.png"), n_points=30, head="right")
    walk = quadruped_motion(art, camel, seconds=6.0, fps=24.0, seed=0, name="camel")
    fig = plt.figure(figsize=(14, 13))
    gs = fig.add_gridspec(5, 6, height_ratios=[1, 1, 1, 1, 1.6])
    for row, (g, name) in enumerate(((camel, "camel"), (bear, "bear"))):
        ax = fig.add_subplot(gs[row, :])
        t = g.period_frames
        draw_table(ax, g.table, g.frames, f"DAVIS {name}, measured: T = "
                   f"{'%.1f frames' % t if t else 'none (less than one cycle)'}, duty {g.duty:.2f}, "
                   f"phase-rule disagreement {g.phase_rule_disagreement if g.phase_rule_disagreement is None else round(g.phase_rule_disagreement, 3)}")
    ax = fig.add_subplot(gs[2, :])
    speed = np.array(camel.info["paw_ground_speed_body_per_s"], dtype=float)
    for i, leg in enumerate(camel.legs):
        ax.plot(camel.frames, speed[i], label=leg)
    ax.axhline(camel.info["moving_speed_body_per_s"], color="k", ls=":", lw=1, label="threshold")
    ax.set_yscale("symlog", linthresh=0.1)
    ax.set_xlim(camel.frames[0] - 0.5, camel.frames[-1] + 0.5)
    ax.set_ylabel("body lengths / s")
    ax.legend(fontsize=7, ncol=5)
    ax.set_title("camel: each paw's speed over the ground (camera motion removed), interpolated between annotations",
                 fontsize=9)
    ax = fig.add_subplot(gs[3, :])
    tab = np.array(walk.info["table"])
    draw_table(ax, tab, np.arange(tab.shape[1]), f"synthesised walk with the camel's gait: T = {walk.info['period_frames']:.1f} "
               f"frames, duty {walk.info['duty']:.2f}, off the pattern {walk.info['pattern_disagreement']:.3f}, "
               f"phase rule {walk.info['phase_rule_disagreement']}")
    legs = walk.info["leg_parts"]
    far = {legs["FL"], legs["HL"]}
    period = walk.info["period_frames"]
    for k, f in enumerate(np.round(np.arange(6) * period / 6.0).astype(int)):
        ax = fig.add_subplot(gs[4, k])
        for name, pts in zip(walk.names, walk.frames):
            p = pts[f]
            ax.plot(p[:, 0], p[:, 1], "--" if name in far else "-", lw=1.5,
                    color="tab:blue" if name in far else ("tab:red" if name.startswith("limb") else "k"))
        ax.axhline(walk.info["ground_y"], color="0.6", lw=0.8)
        cx = walk.frames[0][f, :, 0].mean()
        ax.set_xlim(cx - 150, cx + 150)
        ax.set_ylim(walk.info["ground_y"] + 15, walk.info["ground_y"] - 230)
        ax.set_aspect("equal")
        ax.set_title(f"frame {f}: L = {''.join(str(v) for v in tab[:, f])}", fontsize=8)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.tight_layout()
    fig.savefig(out, dpi=80)
    report = {}
    for name, g in (("camel", camel), ("bear", bear)):
        j = g.to_json()
        report[name] = {k: j[k] for k in ("period_frames", "period_s", "phases", "duty", "duty_per_leg",
                                          "stride_over_body", "phase_rule_disagreement", "angle_limits_deg")}
        report[name]["best_fit_period"] = g.info["best_fit_period"]
        report[name]["camera_shift_px"] = g.info["camera"]["shift_px"]
    report["walk"] = {k: v for k, v in walk.info.items() if k != "table"}
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "/tmp/gait_camel.png")
