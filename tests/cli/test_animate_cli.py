"""zoopraxis animate PROJECT: only the stages that are out of date run again."""

import json
from dataclasses import replace

import numpy as np
from conftest import where_the_motion_says
from PIL import Image

from zoopraxis.cli.main import main
from zoopraxis.io import (Animation, Region, atomic_write_bytes, encode_png, load_project, read_animation, read_mask,
                          read_motion, save_project)


def _ran(out: str) -> set[str]:
    line = next(x for x in out.splitlines() if x.startswith("ran:"))
    return set(line.split()[1:])


def test_animate_runs_what_changed(gallop, capsys):
    save_project(replace(load_project(gallop), animation=Animation(fps=5, seconds=0.4, blur=1)))
    assert main(["animate", str(gallop), "--format", "apng"]) == 0
    # the fixture's masks were written without extraction's record: extracted from the boxes
    assert _ran(capsys.readouterr().out) == {"extract", "order", "refine", "render"}
    assert main(["animate", str(gallop), "--format", "apng"]) == 0
    assert _ran(capsys.readouterr().out) == {"render"}
    # excluding a snapshot changes what ordering reads: order and refine run again
    project = load_project(gallop)
    first = project.snapshots[-1]
    save_project(project.with_snapshots([replace(s, excluded=s.id == first.id) for s in project.snapshots]))
    assert main(["animate", str(gallop), "--format", "apng"]) == 0
    assert _ran(capsys.readouterr().out) == {"order", "refine", "render"}
    frames, fps = read_animation(gallop / "out" / "animation.apng")
    assert len(frames) == 2 and fps == 5 and frames[0].shape[:2] == (300, 400)
    # the horse stands where it was photographed and gallops in place: the first frame shows
    # its first pose exactly there, the next one another pose
    (e, seen, inside), _ = where_the_motion_says(gallop, frames, fps)
    assert inside and np.abs(np.subtract(e, seen)).max() <= 2, (e, seen)
    assert np.abs(frames[1].astype(int) - frames[0].astype(int)).mean() > 1


def test_order_and_refine_record_their_inputs(gallop, capsys):
    save_project(replace(load_project(gallop), animation=Animation(fps=5, seconds=0.4, blur=1)))
    assert main(["extract", str(gallop)]) == 0
    assert main(["order", str(gallop)]) == 0
    assert main(["refine", str(gallop)]) == 0
    capsys.readouterr()
    assert main(["animate", str(gallop), "--format", "apng"]) == 0
    assert _ran(capsys.readouterr().out) == {"render"}


def test_two_snapshots_make_the_only_motion_there_is(gallop, capsys):
    import json

    project = load_project(gallop)
    keep = {project.snapshots[0].id, project.snapshots[2].id}
    # 2 frames a second, one motion cycle (2 steps): each frame falls on a snapshot
    save_project(replace(project.with_snapshots([replace(s, excluded=s.id not in keep) for s in project.snapshots]),
                         animation=Animation(fps=2, seconds=1.0, blur=1)))
    assert main(["animate", str(gallop), "--format", "apng"]) == 0
    motion = json.loads((gallop / "out" / "motion.json").read_text())
    assert motion["trivial"] is True and set(motion["order"]) == keep and motion["cycle"] == "half"
    a, b = motion["order"]
    assert motion["sequences"][a]["loop"] == [a, b] and motion["sequences"][b]["loop"] == [b, a]
    frames, fps = read_animation(gallop / "out" / "animation.apng")
    assert len(frames) == 2
    # the clip swings between the two: each frame is one of the snapshots, in its place
    checks = where_the_motion_says(gallop, frames, fps)
    for e, seen, inside in checks:  # (measured: within 3 px, at a hoof)
        assert inside and np.abs(np.subtract(e, seen)).max() <= 3, (e, seen)
    assert checks[0][0] != checks[1][0]  # two poses


def _animate(gallop, capsys) -> set[str]:
    assert main(["animate", str(gallop), "--format", "apng"]) == 0
    return _ran(capsys.readouterr().out)


def _motion(gallop) -> dict:
    return json.loads((gallop / "out" / "motion.json").read_text())


def test_rerunning_redoes_what_changed(gallop, capsys):
    """A mask, the cycle type, the seed, a region, a box and a picture changed in turn:
    each time the stages that read it run again, the others are left alone."""
    save_project(replace(load_project(gallop), animation=Animation(fps=5, seconds=0.2, blur=1)))
    assert _animate(gallop, capsys) == {"extract", "order", "refine", "render"}
    assert _animate(gallop, capsys) == {"render"}
    order = _motion(gallop)["order"]
    sid = order[1]
    # a mask edited by hand (a leg taken off): ordering and refinement read it; extraction
    # keeps the edit (its box and strokes did not change)
    path = gallop / "masks" / f"{sid}.png"
    mask = read_mask(path)
    ys, xs = np.nonzero(mask)
    mask[ys.max() - 12 :, :] = False
    atomic_write_bytes(path, encode_png(mask))
    edited = path.read_bytes()
    assert _animate(gallop, capsys) == {"order", "refine", "render"}
    assert path.read_bytes() == edited
    # the cycle type: ordering again (and so refinement)
    project = load_project(gallop)
    other = "half" if _motion(gallop)["cycle"] == "full" else "full"
    save_project(replace(project, cycle=other))
    assert _animate(gallop, capsys) == {"order", "refine", "render"}
    assert _motion(gallop)["cycle"] == other
    # the seed: ordering again; refinement only if the path or tree came out different
    before = _motion(gallop)
    save_project(replace(load_project(gallop), seed=7))
    ran = _animate(gallop, capsys)
    after = _motion(gallop)
    assert after["seed"] == 7 and "order" in ran and "extract" not in ran
    assert ("refine" in ran) == ((after["order"], after.get("tree")) != (before["order"], before.get("tree")))
    # a stable region: refinement alone
    ref = json.loads((gallop / "out" / "refined" / "refined.json").read_text())["reference"]
    x0, y0, x1, y1 = load_project(gallop).snapshot(ref).box
    upper = ((x0 - 2, y0 - 2), (x1 + 2, y0 - 2), (x1 + 2, (y0 + y1) / 2), (x0 - 2, (y0 + y1) / 2))
    save_project(replace(load_project(gallop), stable_region=Region(ref, (upper,))))
    assert _animate(gallop, capsys) == {"refine", "render"}
    assert json.loads((gallop / "out" / "refined" / "refined.json").read_text())["stable"]["from"] == "region"
    # a box that cuts off the horse's head: extracted again inside it, then the rest
    project = load_project(gallop)
    entry = project.snapshot(sid)
    x0, y0, x1, y1 = entry.box
    cut = x1 - 0.3 * (x1 - x0)
    save_project(project.with_snapshots([replace(s, box=(x0, y0, cut, y1)) if s.id == sid else s
                                         for s in project.snapshots]))
    assert _animate(gallop, capsys) == {"extract", "order", "refine", "render"}
    assert np.nonzero(read_mask(path))[1].max() <= cut
    assert _animate(gallop, capsys) == {"render"}


def test_refinement_reads_the_pictures(gallop, capsys):
    """The refined cut-outs take their colours from images/: a picture changed, they are
    made again (refine's fingerprint holds the pictures, not only the masks)."""
    from zoopraxis.project.fingerprints import refine_inputs
    from zoopraxis.project.folder import ProjectFolder

    save_project(replace(load_project(gallop), animation=Animation(fps=5, seconds=0.2, blur=1)))
    assert _animate(gallop, capsys) == {"extract", "order", "refine", "render"}
    project = load_project(gallop)
    motion = read_motion(gallop / "out" / "motion.json")
    key = refine_inputs(ProjectFolder(gallop), motion)
    ref = json.loads((gallop / "out" / "refined" / "refined.json").read_text())["reference"]
    picture = gallop / "images" / project.snapshot(ref).image
    other = next(p for p in (gallop / "images").iterdir() if p != picture)
    other.write_bytes(other.read_bytes())  # the same bytes: the same fingerprint
    assert refine_inputs(ProjectFolder(gallop), motion) == key
    rgb = np.asarray(Image.open(picture).convert("RGB")).copy()
    rgb[..., 0] = 255  # another light: all red
    Image.fromarray(rgb).save(picture)
    assert refine_inputs(ProjectFolder(gallop), motion) != key
    cut = np.asarray(Image.open(gallop / "out" / "refined" / f"{ref}.png"))
    assert "refine" in _animate(gallop, capsys)
    again = np.asarray(Image.open(gallop / "out" / "refined" / f"{ref}.png"))

    def red(rgba):  # mean red of the animal
        return rgba[..., 0][rgba[..., 3] > 200].astype(float).mean()

    assert red(cut) < 200 and red(again) > 250, (red(cut), red(again))


def test_animate_refuses_bad_input_before_any_stage(gallop, deep, capsys):
    from conftest import one_line_error

    record = gallop / "out" / "extract.json"
    # an unknown format: refused before extraction runs
    assert main(["animate", str(gallop), "--format", "gif,avi"]) == 2
    one_line_error(capsys, "--format", "'avi'")
    assert not record.exists() and not (gallop / "out" / "motion.json").exists()
    # a broken project.json names the key
    doc = json.loads((gallop / "project.json").read_text())
    (gallop / "project.json").write_text(json.dumps({**doc, "animation": {"fps": 0}}))
    assert main(["animate", str(gallop), "--format", "apng"]) == 2
    one_line_error(capsys, "project.json", "animation.fps", "> 0")
    assert not record.exists()
    (gallop / "project.json").write_text(json.dumps(doc))
    # every snapshot excluded: nothing to animate
    project = load_project(gallop)
    save_project(project.with_snapshots([replace(s, excluded=True) for s in project.snapshots]))
    assert main(["animate", str(gallop), "--format", "apng"]) == 2
    one_line_error(capsys)
    assert not (gallop / "out" / "animation.apng").exists()
    save_project(project)
    # a motion.json that is not one
    (gallop / "out").mkdir(exist_ok=True)
    (gallop / "out" / "motion.json").write_text("{not json")
    assert main(["animate", str(gallop), "--format", "apng"]) == 2
    one_line_error(capsys, "motion.json", "delete it")
    # not a project, at a long path
    assert main(["animate", str(deep / "nothing"), "--format", "apng"]) == 2
    one_line_error(capsys, str(deep / "nothing"), "not a zoopraxis project")


def test_animate_reads_each_picture_and_mask_once(gallop, monkeypatch):
    """One ProjectFolder goes through extract, order, refine and render: every mask file and
    every picture of images/ is decoded at most once a run (they were read up to three times)."""
    import zoopraxis.io._images as images
    import zoopraxis.io._pictures as pictures
    from zoopraxis.project.animate import animate_project

    save_project(replace(load_project(gallop), animation=Animation(fps=5, seconds=0.2, blur=1)))
    decoded: list[str] = []
    real = images.load_image

    def counting(path, *args, **kwargs):
        decoded.append(str(path))
        return real(path, *args, **kwargs)

    monkeypatch.setattr(images, "load_image", counting)
    monkeypatch.setattr(pictures, "load_image", counting)
    n = len(load_project(gallop).images)
    for stages in ({"extract", "order", "refine", "render"}, {"render"}):
        decoded.clear()
        done = animate_project(gallop, ("apng",))
        assert set(done.ran) == stages
        ours = [p for p in decoded if p.startswith((f"{gallop}/masks/", f"{gallop}/images/"))]
        assert len(ours) == len(set(ours)), sorted(ours)  # none twice
        pictures_read = sum(f"{gallop}/images/" in p for p in ours)
        masks_read = sum("/masks/" in p for p in ours)
        if "extract" in stages:  # every picture, once; the masks are extraction's own, never read back
            assert (pictures_read, masks_read) == (n, 0)
        else:  # the render alone: the reference's picture and the masks of its animals (one here)
            assert (pictures_read, masks_read) == (1, 1)
