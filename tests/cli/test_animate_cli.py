"""zoopraxis animate PROJECT: only the stages that are out of date run again."""

from dataclasses import replace

from zoopraxis.cli.main import main
from zoopraxis.io import Animation, load_project, save_project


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
    assert (gallop / "out" / "animation.apng").is_file()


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
    save_project(replace(project.with_snapshots([replace(s, excluded=s.id not in keep) for s in project.snapshots]),
                         animation=Animation(fps=5, seconds=0.4, blur=1)))
    assert main(["animate", str(gallop), "--format", "apng"]) == 0
    motion = json.loads((gallop / "out" / "motion.json").read_text())
    assert motion["trivial"] is True and set(motion["order"]) == keep and motion["cycle"] == "half"
    a, b = motion["order"]
    assert motion["sequences"][a]["loop"] == [a, b] and motion["sequences"][b]["loop"] == [b, a]
    assert (gallop / "out" / "animation.apng").is_file()
