"""Motion synthesis (issue 14): the roadmap of 1,000 states, 300 frames of a snake, a
quadruped's walk, and their animated 3D files, one thread.

Targets: 300 frames of snake motion in at most 0.2 s (the roadmap built once, beforehand)
and the roadmap of 1,000 states in at most 0.5 s. The paper (animal models and motion
synthesis in 3D, section 3) took 22 s for the synthesis of 300 frames together with path
planning over 10,000 nodes and the motion transformation, on a 2.8 GHz Pentium 4 (the
planning is issue 15's; its share of the 22 s is not given).

Data: the body wave is learned from the 150 masks of ``undulation/wormtracer_celegans``
(skeletons of 30 points, the coils left out); the walk is the DAVIS camel's gait from its
BADJA joints on its frame-39 mask's articulation (``synth quadruped``'s choice).
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import logging  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

from timing import median_seconds  # noqa: E402

NAME = "motion"
REPEATS = 5
FRAMES = 300
STATES = 1000
TARGET_SYNTH_S = 0.2
TARGET_ROADMAP_S = 0.5
PAPER_S = 22.0
DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data"


def run() -> dict:
    if not DATA.is_dir():
        return {"skipped": f"real data not found at {DATA}"}
    logging.getLogger("zoopraxis").setLevel(logging.ERROR)
    from zoopraxis.export.gltf_skin import encode_skinned_glb
    from zoopraxis.export.vrml_anim import encode_animated_vrml
    from zoopraxis.motion import build_roadmap, learn_wave, load_sequence, rig, synthesise_wave, wave_motion
    from zoopraxis.project.quadruped import quadruped_from_folder
    from zoopraxis.viz import motion_frames

    t0 = time.perf_counter()
    seq = load_sequence(DATA / "undulation" / "wormtracer_celegans", n_points=30)
    learn_s = time.perf_counter() - t0
    model = learn_wave(seq)
    fps = 30.0
    seconds = FRAMES / fps
    roadmap = build_roadmap(model.states, STATES, n_angles=model.n_angles)
    t = {
        "roadmap": median_seconds(lambda: build_roadmap(model.states, STATES, n_angles=model.n_angles), REPEATS),
        "snake": median_seconds(lambda: synthesise_wave(model, seconds=seconds, fps=fps, kind="snake",
                                                        roadmap=roadmap), REPEATS),
        "water_snake": median_seconds(lambda: synthesise_wave(model, seconds=seconds, fps=fps, kind="water-snake",
                                                              roadmap=roadmap), REPEATS),
    }
    snake = wave_motion(model, seconds=seconds, fps=fps)
    snake_rig = rig(snake)
    t["snake_rig"] = median_seconds(lambda: rig(snake), REPEATS)
    t["snake_glb"] = median_seconds(lambda: encode_skinned_glb(snake_rig), REPEATS)
    t["snake_vrml"] = median_seconds(lambda: encode_animated_vrml(snake_rig), 2)
    t["preview_frame"] = median_seconds(lambda: motion_frames(snake_rig, max_frames=10), 3) / 10
    camel = DATA / "davis" / "camel"
    t["quadruped_walk"] = median_seconds(lambda: quadruped_from_folder(camel, seconds=seconds, fps=fps, head="right"), 3)
    walk = quadruped_from_folder(camel, seconds=seconds, fps=fps, head="right")
    walk_rig = rig(walk)
    t["quadruped_rig_glb"] = median_seconds(lambda: encode_skinned_glb(rig(walk)), 3)
    _, info = synthesise_wave(model, seconds=seconds, fps=fps, kind="snake", roadmap=roadmap)
    return {"frames": FRAMES, "states": STATES, "learn_from_150_masks_s": learn_s, "s": t,
            "target_synth_s": TARGET_SYNTH_S, "target_roadmap_s": TARGET_ROADMAP_S, "paper_s": PAPER_S,
            "within_targets": bool(t["snake"] <= TARGET_SYNTH_S and t["roadmap"] <= TARGET_ROADMAP_S),
            "largest_angle_change_per_frame_rad": info["largest_angle_change_per_frame_rad"],
            "joints": {"snake": len(snake_rig.joint_names), "quadruped": len(walk_rig.joint_names)},
            "speedup_over_paper": PAPER_S / (t["snake"] + t["roadmap"])}


def table(r: dict) -> str:
    """The result as a plain text table."""
    if "skipped" in r:
        return f"motion synthesis: skipped ({r['skipped']})"
    t = r["s"]
    rows = [("roadmap of 1,000 states (Eq. 1-5, k-d tree edges)", t["roadmap"], r["target_roadmap_s"]),
            (f"land snake, {r['frames']} frames (walk, Eq. 6-8)", t["snake"], r["target_synth_s"]),
            (f"water snake, {r['frames']} frames", t["water_snake"], None),
            (f"snake rig ({r['joints']['snake']} joints)", t["snake_rig"], None),
            ("snake skinned GLB", t["snake_glb"], None),
            ("snake VRML coordinate interpolators", t["snake_vrml"], None),
            ("preview, one 480x270 frame", t["preview_frame"], None),
            (f"quadruped walk, {r['frames']} frames (camel, BADJA gait)", t["quadruped_walk"], None),
            (f"quadruped rig + GLB ({r['joints']['quadruped']} joints)", t["quadruped_rig_glb"], None)]
    lines = ["Motion synthesis, one thread (ms)", "", f"{'step':<52}{'ms':>9}{'target':>9}"]
    for name, s, target in rows:
        lines.append(f"{name:<52}{1000 * s:>9.1f}{'' if target is None else f'{1000 * target:.0f}':>9}")
    verdict = "within" if r["within_targets"] else "OVER"
    lines += ["", f"{verdict} the targets; roadmap + 300 frames {1000 * (t['roadmap'] + t['snake']):.0f} ms, "
              f"{r['speedup_over_paper']:.0f}x faster than the paper's {r['paper_s']:.0f} s (which also planned a path); "
              f"largest change of a skeleton angle per frame {r['largest_angle_change_per_frame_rad']:.3f} rad; "
              f"skeletons of the 150 worm masks {r['learn_from_150_masks_s']:.1f} s"]
    return "\n".join(lines)
