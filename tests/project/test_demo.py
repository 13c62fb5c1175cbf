"""zoopraxis demo: the whole still pipeline on the package's own sample, nothing from ../shared."""

import json

import numpy as np
from PIL import Image

from zoopraxis.cli.main import main
from zoopraxis.eval.metrics import mask_iou
from zoopraxis.io import read_animation, read_mask, to_uint8
from zoopraxis.project.demo import photo_mask, sample_photos


def test_photo_masks_match_the_published_cut_outs(data_dir):
    # the demo makes its masks from the photographs (white background); the cut-outs'
    # own alpha channels, thresholded, are the reference
    photos = sample_photos()
    assert len(photos) == 13
    ious = [mask_iou(photo_mask(rgb), read_mask(data_dir / "muybridge" / "horse_gallop" / "masks" / f"{k}.png"))
            for k, rgb in photos.items()]
    assert min(ious) > 0.85 and np.mean(ious) > 0.95  # measured 0.856 and 0.957


def test_demo_writes_the_contract_files(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)  # nothing relative to the checkout
    from zoopraxis.project import demo as demo_module

    made = demo_module.run_demo(tmp_path / "out", seconds=1.0, fps=8.0, width=480, height=270, blur=1)
    out = tmp_path / "out"
    for name in ("animation.gif", "animation.mp4", "motion.json", "graph.png", "herd.png"):
        assert (out / name).is_file(), name
    herd = np.asarray(Image.open(out / "herd.png").convert("RGB")).astype(int)
    assert np.array_equal(herd, to_uint8(made["herd"].picture)[..., :3])  # the still, as composed
    graph = np.asarray(Image.open(out / "graph.png").convert("L"))
    assert min(graph.shape) > 300 and graph.std() > 10  # a drawing, not a blank page
    motion = json.loads((out / "motion.json").read_text())
    assert len(motion["snapshots"]) == 13 and len(motion["order"]) >= 10
    refined = json.loads((made["project"] / "out" / "refined" / "refined.json").read_text())
    assert len(refined["snapshots"]) == 13  # every horse, on the path or off it, is animated
    frames, fps = read_animation(out / "animation.gif")
    assert len(frames) == 8 and frames[0].shape[:2] == (270, 480) and abs(fps - 8) < 1e-6
    steps = [np.abs(a.astype(int) - b.astype(int)).mean() for a, b in zip(frames[:-1], frames[1:])]
    assert min(steps) > 0.5
    # the clip starts from the still: every horse where it was composed (measured 9.6 levels
    # over the horses, the inpainted field under the soft edges), then they gallop off (26-30)
    horses = np.any(made["herd"].masks, axis=0)
    off = [np.abs(f[..., :3].astype(int) - herd)[horses].mean() for f in frames]
    assert off[0] < 15 and off[0] < 0.5 * min(off[1:]), off
    video, _ = read_animation(out / "animation.mp4")
    assert len(video) == 8 and video[0].shape[:2] == (270, 480)
    # the MP4 shows the GIF's frames (measured 2.0-2.2 levels apart: both lossy)
    assert max(np.abs(v[..., :3].astype(int) - f[..., :3].astype(int)).mean() for v, f in zip(video, frames)) < 4
    # the command line runs the same (a short clip to keep the suite quick)
    assert main(["demo", "--out", str(tmp_path / "cli"), "--seconds", "0.4"]) == 0
    assert "wrote:     " in capsys.readouterr().out
