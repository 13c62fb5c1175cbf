"""`eval order --frames`: a sequence that cycle.json calls unusable scored on the frames asked
for (DAVIS rhino behind its tree trunk, issue 12), reported apart from the shared mean."""

from conftest import one_line_error

from zoopraxis.cli.main import main
from zoopraxis.eval.order import evaluate_order


def test_rhino_behind_the_trunk_is_scored(data_dir):
    rhino = data_dir / "davis" / "rhino"
    assert "skipped" in evaluate_order([rhino], draws=1)["sequences"][0]
    rep = evaluate_order([rhino], draws=4, ranges=[(36, 79)])
    s = rep["sequences"][0]
    assert s["reported_only"] and "trunk" in s["unusable"] and s["frames_in_range"] == 44
    # every draw ordered (no mask refused), far better than chance (measured 0.961 on these 4
    # draws, random 0.55)
    assert len(s["draws"]) == 4
    assert s["summary"]["ours"]["score"] > 0.85 > s["summary"]["random"]["score"] + 0.2


def test_bad_frames_option(data_dir, capsys):
    assert main(["eval", "order", str(data_dir / "davis" / "rhino"), "--frames", "40-3"]) == 2
    one_line_error(capsys, "--frames", "40-3")


def test_ordering_behind_a_post_and_a_rope(data_dir):
    """--occlude cuts every gallop mask into 4-7 pieces; the order stays right."""
    from zoopraxis.eval.order import occluded
    from zoopraxis.io import list_mask_files, read_mask
    from zoopraxis.shape import mask_contour

    gallop = data_dir / "muybridge" / "horse_gallop"
    masks = occluded({k: read_mask(p) for k, p in list_mask_files(gallop).items()})
    assert all(mask_contour(m).pieces >= 4 for m in masks.values())
    s = evaluate_order([gallop], draws=3, occlude=True)["sequences"][0]["summary"]
    assert s["ours"]["score"] == 1.0 and s["ours"]["covers"] == 1.0  # measured 1.0 (40 draws too)


def test_report_with_nothing_in_the_mean_is_written(data_dir, tmp_path, capsys):
    import json

    out = tmp_path / "rhino.json"
    assert main(["eval", "order", str(data_dir / "davis" / "rhino"), "--frames", "60-79", "--draws", "1",
                 "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["mean"]["ours"] is None and doc["sequences"][0]["reported_only"]
    assert "mean" in capsys.readouterr().out
