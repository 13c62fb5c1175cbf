"""Evaluations of the motion models on real data (issue 14): the body wave's energy share
and reconstruction on undulating bodies, and leg gaits measured from BADJA joints.

``zoopraxis eval wave SOURCE...``: for each sequence (a folder of masks, of frames with an
empty ``background.png``, or a midline CSV) the median over frames of the energy share of 8
Fourier coefficients of the skeleton angles with and without the periodic extension
(paper section 2.3.1: 99% against 94%), the same for the angles less their mean, and the
largest and mean distance between a skeleton point and its reconstruction from the
coefficients, over the body length.

``zoopraxis eval gait DIR...``: for each DAVIS clip with ``badja_joints.json`` the leg-state
table's period T, duty factor, phases, stride and the disagreement with the paper's
``L_3(t) = L_1(t - T/2)``, ``L_4(t) = L_2(t - T/2)`` (section 2.3.2), beside the clip's
``cycle.json`` period where it gives one.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Sequence

from zoopraxis.progress import Progress, notify


def evaluate_wave(sources: Sequence[str | os.PathLike], *, n_points: int = 30, fps: float | None = None,
                  progress: Progress | None = None) -> dict:
    """Body-wave figures of each sequence.

    Parameters
    ----------
    sources : sequence of path-like
        Folders or midline CSV files (:func:`zoopraxis.motion.load_sequence`).
    n_points : int, keyword-only
        K, skeleton points per frame (masks and frames).
    fps : float, keyword-only
        Frame rate where a folder does not give one.
    progress : callable, keyword-only
        ``progress(done, total, message)``.

    Returns
    -------
    dict
        ``{"sequences": {name: {...WaveFit.summary(), "skipped_frames": n, "fps": f}}}``.
    """
    from zoopraxis.motion import fit_wave, load_sequence

    out = {}
    for i, src in enumerate(sources):
        seq = load_sequence(src, n_points=n_points, fps=fps)
        s = fit_wave(seq.points).summary()
        s.update(skipped_frames=len(seq.skipped), fps=seq.fps, points=int(seq.points.shape[1]),
                 speed_body_lengths_per_s=round(seq.speed(), 4))
        out[Path(src).name] = s
        notify(progress, i + 1, len(sources), Path(src).name)
    return {"sequences": out}


def format_wave(report: dict) -> str:
    """The :func:`evaluate_wave` report as a table."""
    lines = ["Body waves: energy share of 8 Fourier coefficients of the skeleton angles (median over frames)",
             "and the skeleton rebuilt from them (error over body length)", "",
             f"{'sequence':<34}{'frames':>7}{'K':>4}{'extended':>10}{'plain':>8}{'shape ext':>11}{'shape':>8}"
             f"{'max err':>9}{'worst':>8}{'mean err':>10}"]
    for name, s in report["sequences"].items():
        lines.append(f"{name:<34}{s['frames']:>7}{s['points']:>4}{s['energy_share_extended']:>10.4f}"
                     f"{s['energy_share_plain']:>8.4f}{s['shape_energy_share_extended']:>11.4f}"
                     f"{s['shape_energy_share_plain']:>8.4f}{s['max_error_over_length_median']:>9.4f}"
                     f"{s['max_error_over_length_worst']:>8.4f}{s['mean_error_over_length_median']:>10.4f}")
    lines += ["", "extended/plain: with and without the periodic extension (paper: 99% and 94%); shape: the angles "
              "less their mean (the rotation not counted)"]
    return "\n".join(lines)


def evaluate_gait(folders: Sequence[str | os.PathLike], *, progress: Progress | None = None) -> dict:
    """Leg-gait figures of each DAVIS clip with BADJA joints.

    Parameters
    ----------
    folders : sequence of path-like
        Clip folders with ``frames/``, ``masks/`` and ``badja_joints.json``.
    progress : callable, keyword-only
        ``progress(done, total, message)``.

    Returns
    -------
    dict
        ``{"sequences": {name: {...Gait.to_json() less its table and info, "true_period_frames"}}}``.
    """
    from zoopraxis.motion import gait_from_badja

    out = {}
    for i, d in enumerate(folders):
        d = Path(d)
        g = gait_from_badja(d / "badja_joints.json", d / "frames", d / "masks")
        j = g.to_json()
        truth = None
        if (d / "cycle.json").is_file():
            truth = json.loads((d / "cycle.json").read_text()).get("period_frames")
        row = {k: j[k] for k in ("period_frames", "period_s", "phases", "duty", "duty_per_leg", "stride_over_body",
                                 "phase_rule_disagreement", "angle_limits_deg")}
        row["true_period_frames"] = truth
        row["period_reason"] = g.info.get("period_reason")
        row["table"] = ["".join("-" if v < 0 else str(v) for v in r) for r in g.table]
        out[d.name] = row
        notify(progress, i + 1, len(folders), d.name)
    return {"legs": ["FL", "HL", "FR", "HR"], "sequences": out}


def format_gait(report: dict) -> str:
    """The :func:`evaluate_gait` report as tables: the figures, then each leg-state table."""
    def num(v, f="{:.2f}"):
        return "-" if v is None else f.format(v)

    lines = ["Leg gaits from BADJA joints (legs L1..L4 = FL, HL, FR, HR; 0 static, 1 moving, - unseen)", "",
             f"{'clip':<10}{'T frames':>9}{'truth':>7}{'T s':>7}{'duty':>6}{'stride/L':>9}{'rule off':>9}  phases (of T)"]
    for name, r in report["sequences"].items():
        ph = " ".join(num(p) for p in r["phases"])
        lines.append(f"{name:<10}{num(r['period_frames'], '{:.1f}'):>9}{num(r['true_period_frames'], '{:.1f}'):>7}"
                     f"{num(r['period_s']):>7}{r['duty']:>6.2f}{num(r['stride_over_body']):>9}"
                     f"{num(r['phase_rule_disagreement'], '{:.3f}'):>9}  {ph}")
        if r["period_reason"]:
            lines.append(f"{'':<10}no T: {r['period_reason']}")
    for name, r in report["sequences"].items():
        lines += ["", f"{name}: L_i(t), one character a frame"]
        lines += [f"  L{i + 1} {leg}  {row}" for i, (leg, row) in enumerate(zip(report["legs"], r["table"]))]
    return "\n".join(lines)
