import numpy as np
import pytest
from PIL import Image

from zoopraxis.cli.main import main
from zoopraxis.errors import ConfigError
from zoopraxis.extract import assign_strokes, extract
from zoopraxis.io import read_mask, read_picture


def _scene(seed=0):
    """A red disc on a noisy green-grey background; returns rgb float32 and the true mask."""
    rng = np.random.default_rng(seed)
    h, w = 160, 220
    rgb = np.clip(rng.normal([0.35, 0.5, 0.35], 0.06, (h, w, 3)), 0, 1).astype(np.float32)
    rr, cc = np.mgrid[:h, :w]
    disc = (cc - 110) ** 2 + (rr - 80) ** 2 <= 40**2
    rgb[disc] = np.clip(rng.normal([0.8, 0.2, 0.15], 0.05, (disc.sum(), 3)), 0, 1)
    return rgb, disc


def _iou(a, b):
    return (a & b).sum() / (a | b).sum()


def test_box_alone_finds_the_disc():
    rgb, disc = _scene()
    r = extract(rgb, (62, 32, 158, 128))
    assert _iou(r.mask, disc) > 0.95
    assert r.alpha.dtype == np.float32 and 0 <= r.alpha.min() and r.alpha.max() <= 1
    assert _iou(r.alpha > 0.5, r.mask) > 0.97
    assert not r.mask[:, :55].any()  # nothing outside the box


def test_strokes_are_hard_labels():
    rgb, disc = _scene(1)
    r = extract(rgb, (62, 32, 158, 128), bg=[[(110, 80)]], brush=6)
    assert not r.mask[80, 110]  # the background dot is honoured even inside the disc
    grass = extract(rgb, (62, 32, 158, 128), fg=[[(66, 36), (70, 36)]], brush=3)
    assert grass.mask[36, 68]


def test_bad_boxes_and_strokes():
    rgb, _ = _scene()
    with pytest.raises(ConfigError, match="outside"):
        extract(rgb, (300, 10, 400, 50))
    with pytest.raises(ConfigError, match="zero area"):
        extract(rgb, (50, 50, 50, 90))
    with pytest.raises(ConfigError, match="leaves the box"):
        extract(rgb, (62, 32, 158, 128), fg=[[(10, 10)]])
    with pytest.raises(ConfigError, match="lies in no box"):
        assign_strokes([(0, 0, 10, 10)], fg=[[(50, 50)]])
    both = assign_strokes([(0, 0, 100, 100), (40, 40, 60, 60)], fg=[[(50, 50)]], bg=[[(5, 5)]])
    assert both == [([], [[(5.0, 5.0)]]), ([[(50.0, 50.0)]], [])]  # the smaller box wins


def test_real_davis_frames(data_dir):
    """Box-only cuts of real frames (the eval protocol's box) are deterministic and not below
    plain cv2.grabCut with the same box (measured: bear 00000 0.655 / 0.655, rhino 00040
    0.739 / 0.726, elephant 00040 0.791 / 0.780)."""
    from zoopraxis.eval.extract import padded_box, plain_grabcut

    for seq, frame in (("bear", "00000"), ("rhino", "00040"), ("elephant", "00040")):
        gt = read_mask(data_dir / "davis" / seq / "masks" / f"{frame}.png")
        rgb = read_picture(data_dir / "davis" / seq / "frames" / f"{frame}.jpg").rgb
        box = padded_box(gt)
        first = extract(rgb, box).mask
        assert _iou(first, gt) >= _iou(plain_grabcut(rgb, box), gt) - 0.01, seq
        assert (extract(rgb, box).mask == first).all()  # deterministic


def test_full_resolution_cut_on_real_frames(data_dir):
    """The box-only cut again over the whole box at full resolution (``full_iterations``)
    keeps what the 240-pixel coarse copy has no pixels for: on DAVIS bear 00000 (a tuned
    sequence) and rhino 00030 (held out), the eval protocol's box, it gains over the band
    refinement alone (measured: bear 0.655 -> 0.813, rhino 0.611 -> 0.727)."""
    from zoopraxis.eval.extract import padded_box
    from zoopraxis.extract._extract import ExtractConfig

    for seq, frame in (("bear", "00000"), ("rhino", "00030")):
        gt = read_mask(data_dir / "davis" / seq / "masks" / f"{frame}.png")
        rgb = read_picture(data_dir / "davis" / seq / "frames" / f"{frame}.jpg").rgb
        box = padded_box(gt)
        full = _iou(extract(rgb, box).mask, gt)
        band = _iou(extract(rgb, box, config=ExtractConfig(full_iterations=0)).mask, gt)
        assert full > band + 0.05 and full > 0.7, (seq, full, band)


def test_background_clicks_never_empty_the_cut(data_dir):
    """Three background clicks on DAVIS rhino 00010 (the protocol's first three) made the
    strokes' coarse re-cut collapse to nothing (the contrast term's pull to a short outline
    wins on a grey animal on grey ground) and the extraction was refused as empty; a collapse
    is now passed over and the clicks edit the box-only result (measured IoU 0.749 from the
    box, 0.810 after the three clicks)."""
    from zoopraxis.eval.extract import padded_box

    gt = read_mask(data_dir / "davis" / "rhino" / "masks" / "00010.png")
    rgb = read_picture(data_dir / "davis" / "rhino" / "frames" / "00010.jpg").rgb
    box = padded_box(gt)
    bg = [[(139.0, 179.0)], [(341.0, 168.0)], [(275.0, 180.0)]]
    cut = extract(rgb, box, bg=bg).mask
    assert _iou(cut, gt) > 0.75
    assert not any(cut[int(y), int(x)] for ((x, y),) in bg)


def test_cli_extract(tmp_path, capsys):
    rgb, disc = _scene()
    Image.fromarray((rgb * 255).astype(np.uint8)).save(tmp_path / "pic.png")
    out = tmp_path / "out"
    assert main(["extract", str(tmp_path / "pic.png"), "--box", "62,32,158,128", "--out", str(out)]) == 0
    mask = read_mask(out / "masks" / "pic-00.png")
    assert mask.shape == disc.shape and _iou(mask, disc) > 0.95
    cut = np.asarray(Image.open(out / "snapshots" / "pic-00.png"))
    assert cut.shape[2] == 4 and cut[..., 3].max() == 255 and cut[0, 0, 3] < 128
    bad = tmp_path / "bad"
    assert main(["extract", str(tmp_path / "pic.png"), "--box", "300,10,400,50", "--out", str(bad)]) == 2
    assert "outside" in capsys.readouterr().err and not bad.exists()
    assert main(["extract", str(tmp_path / "pic.png"), "--box", "62,32,158,128", "--fg", "5,5",
                 "--out", str(bad)]) == 2
    assert "lies in no box" in capsys.readouterr().err and not bad.exists()


def test_project_extraction_refines_only_what_changed(tmp_path, capsys):
    from zoopraxis.io import SnapshotEntry, create_project, load_project, save_project

    rgb, disc = _scene()
    pic = tmp_path / "pic.png"
    Image.fromarray((rgb * 255).astype(np.uint8)).save(pic)
    p = create_project(tmp_path / "proj", [pic])
    save_project(p.with_snapshots([SnapshotEntry("a", "pic.png", (62, 32, 158, 128)),
                                   SnapshotEntry("b", "pic.png", (70, 40, 150, 120))]))
    sheet = tmp_path / "sheet.png"
    assert main(["extract", str(p.root), "--sheet", str(sheet)]) == 0
    assert _iou(read_mask(p.root / "masks" / "a.png"), disc) > 0.95
    assert np.asarray(Image.open(sheet)).shape[2] == 3
    capsys.readouterr()
    assert main(["extract", str(p.root)]) == 0
    assert "up to date: a b" in capsys.readouterr().out
    proj = load_project(p.root)
    save_project(proj.with_snapshots([proj.snapshot("a"),
                                      SnapshotEntry("b", "pic.png", (70, 40, 150, 120), fg=(((110.0, 80.0),),))]))
    assert main(["extract", str(p.root)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("b:") and "up to date: a" in out
    before = (p.root / "masks" / "a.png").read_bytes()
    proj = load_project(p.root)
    save_project(proj.with_snapshots([SnapshotEntry("a", "pic.png", (62, 32, 158, 128), bg=(((5.0, 5.0),),)),
                                      proj.snapshot("b")]))
    assert main(["extract", str(p.root)]) == 2  # a stroke outside its box
    assert "snapshot a" in capsys.readouterr().err
    assert (p.root / "masks" / "a.png").read_bytes() == before


def test_simulated_clicks_improve_real_frames(data_dir):
    """Three corrective clicks of the eval protocol on real DAVIS frames: each frame ends
    better than its box-only cut (measured camel 0.708 -> 0.806, elephant 0.795 -> 0.846)."""
    from zoopraxis.eval.extract import ours, run_clicks

    for seq, frame, gain in (("camel", "00040", 0.06), ("elephant", "00040", 0.03)):
        gt = read_mask(data_dir / "davis" / seq / "masks" / f"{frame}.png")
        rgb = read_picture(data_dir / "davis" / seq / "frames" / f"{frame}.jpg").rgb
        iou = run_clicks(ours, rgb, gt, max_strokes=3)["iou"]
        assert iou[3] > iou[0] + gain, (seq, iou)


def test_every_substantial_piece_stays():
    """A post in front of the animal cuts off its legs: the pieces with at least
    ``min_piece`` of the largest piece's area stay, specks go, a foreground stroke keeps its
    piece whatever its size."""
    from zoopraxis.extract._cuts import keep_animal

    fg = np.zeros((60, 80), bool)
    fg[5:35, 5:75] = True      # the body: 2100 px
    fg[40:58, 10:25] = True    # legs below a rope: 270 px, 13% of the body
    fg[50:52, 60:62] = True    # a speck: 4 px
    none = np.zeros_like(fg)
    kept = keep_animal(fg, none, none, least=0.1)
    assert kept[40:58, 10:25].all() and not kept[50:52, 60:62].any()
    assert not keep_animal(fg, none, none, least=1.0)[40:58, 10:25].any()
    stroke = none.copy()
    stroke[51, 61] = True
    assert keep_animal(fg, stroke, none, least=0.1)[50:52, 60:62].all()


def test_holes_of_the_strokes_result_in_the_box_only_background_stay_open():
    """A hole is filled only where the box-only result had it as foreground: a foreground
    click on a hoof closes the legs and the ground into a loop, and the ground stays out."""
    from zoopraxis.extract._cuts import keep_animal

    fg = np.zeros((60, 80), bool)
    fg[5:55, 5:75] = True
    fg[20:40, 15:30] = False   # a hole the box-only result had as foreground (a dark patch)
    fg[20:50, 45:65] = False   # the ground between the legs, closed by a click at the bottom
    box_only = np.zeros_like(fg)
    box_only[5:55, 5:40] = True
    box_only[5:20, 40:75] = True
    none = np.zeros_like(fg)
    out = keep_animal(fg, none, none, least=0.1, fill_within=box_only)
    assert out[20:40, 15:30].all() and not out[20:50, 45:65].any()
    assert keep_animal(fg, none, none, least=0.1)[20:50, 45:65].all()  # without it, both filled


def test_a_click_does_not_undo_the_clicks_before(data_dir):
    """DAVIS camel 00045, the protocol's first eight clicks: the eighth, a foreground click
    on a hoof, closed the legs and the ground between them into a loop whose hole was
    filled; IoU after 7 / 8 clicks measured 0.886 / 0.629 (extraction version 2), 0.886 /
    0.856 now (0.893 / 0.869 with ``click_local``)."""
    from zoopraxis.eval.extract import padded_box

    gt = read_mask(data_dir / "davis" / "camel" / "masks" / "00045.png")
    rgb = read_picture(data_dir / "davis" / "camel" / "frames" / "00045.jpg").rgb
    clicks = [((172.0, 90.0), False), ((282.0, 71.0), False), ((189.0, 78.0), False), ((166.0, 128.0), False),
              ((305.0, 181.0), True), ((151.0, 242.0), True), ((309.0, 70.0), True), ((230.0, 236.0), True)]
    ious = []
    for n in (7, 8):
        fg = [[p] for p, want in clicks[:n] if want]
        bg = [[p] for p, want in clicks[:n] if not want]
        ious.append(_iou(extract(rgb, padded_box(gt), fg=fg, bg=bg).mask, gt))
    assert ious[0] > 0.88 and ious[1] > max(0.85, ious[0] - 0.04), ious


def test_grabcut_start_is_among_the_starts(monkeypatch):
    """GrabCut's own start (OpenCV's weight per full-resolution pixel, scaled to the coarse
    grid) is one of the cuts the chooser sees, and only when asked for; the best
    ``refine_top`` of them are then compared again at full resolution."""
    import zoopraxis.extract._cuts as cuts
    import zoopraxis.extract._extract as ex

    seen = []
    real = cuts.cut_scores

    def spy(img, inside, runs, min_fill=0.1):
        seen.append(len(runs))
        return real(img, inside, runs, min_fill)

    monkeypatch.setattr(cuts, "cut_scores", spy)
    rgb, disc = _scene()
    config = ex.ExtractConfig()
    assert _iou(extract(rgb, (62, 32, 158, 128), config=config).mask, disc) > 0.95
    extract(rgb, (62, 32, 158, 128), config=ex.ExtractConfig(grabcut_start=False, refine_top=1, grabcut_full=0))
    # the coarse starts; the refine_top best at full resolution and cv2.grabCut's own cut; then
    # without GrabCut's starts a single cut at full resolution, nothing to choose
    assert seen == [len(config.starts) + 1, config.refine_top + 1, len(config.starts)]


def test_the_box_edge_is_background():
    """The box's outer ``box_ring`` pixels are background in the box-only cut, and the rule
    is one that could fail: a disc cut by the box's edge (a box drawn too tight) loses
    that ring and nothing more."""
    from zoopraxis.extract._cuts import box_ring
    from zoopraxis.extract._extract import ExtractConfig

    outside = np.ones((10, 12), bool)
    outside[2:8, 3:10] = False
    ring = box_ring(outside, 2)
    assert ring.sum() == 6 * 7 - 2 * 3 and not ring[4:6, 5:8].any() and not (ring & outside).any()
    assert not box_ring(outside, 0).any()
    rgb, disc = _scene()
    box = (62, 50, 158, 128)  # drawn too tight: its top edge cuts through the disc
    cut = extract(rgb, box).mask
    inner = np.zeros_like(disc)
    w = ExtractConfig().box_ring
    inner[50 + w : 129 - w, 62 + w : 159 - w] = True  # the box without its edge
    assert not (cut & ~inner).any() and _iou(cut, disc & inner) > 0.95
    assert (extract(rgb, box, config=ExtractConfig(box_ring=0)).mask & ~inner).any()  # without it, the edge is taken


def test_the_picture_edge_is_no_box_edge():
    """Where the box reaches the picture's edge, nothing is held there: an animal the frame
    cuts (DAVIS bear 00030-00050, the example herd's brown-left at x = 0) keeps its pixels
    at the edge, while the sides drawn inside the picture keep their ring."""
    from zoopraxis.extract._cuts import box_ring

    outside = np.ones((10, 12), bool)
    outside[0:8, 0:10] = False  # the box reaches the grid's top and left borders
    ring = box_ring(outside, 2)
    assert not ring[:, 0:8][0:6].any()  # no ring along the top or the left
    assert ring[0:8, 8:10].all() and ring[6:8, 0:10].all()  # the bottom and right ones stay
    assert ring.sum() == 8 * 10 - 6 * 8
    rng = np.random.default_rng(0)
    rgb = np.clip(rng.normal([0.35, 0.5, 0.35], 0.06, (160, 220, 3)), 0, 1).astype(np.float32)
    rr, cc = np.mgrid[:160, :220]
    truth = (cc - 20) ** 2 + (rr - 80) ** 2 <= 40**2  # the frame's left edge cuts it
    rgb[truth] = np.clip(rng.normal([0.8, 0.2, 0.15], 0.05, (truth.sum(), 3)), 0, 1)
    cut = extract(rgb, (0, 28, 72, 132)).mask
    assert cut[:, 0].sum() >= 0.9 * truth[:, 0].sum() > 0  # the column at the picture's edge kept
    assert _iou(cut, truth) > 0.95


def test_a_box_drawn_tight_is_cut_again_without_its_edge():
    """A small disc in a box 2 pixels around it (as tight as ``extract --auto`` proposes):
    its edge holds so much of the disc's colour that the background model takes it and every
    cut collapses; they are then cut again with only the outside of the box held (the same
    mask as with ``box_ring=0``, the disc's rim in the box's edge kept). A larger disc in as
    tight a box does not collapse and only loses its rim in the edge (measured radius 20:
    IoU 0.955, 1.0 with ``box_ring=0``)."""
    from zoopraxis.extract._cuts import box_ring
    from zoopraxis.extract._extract import ExtractConfig

    rng = np.random.default_rng(0)
    rgb = np.clip(rng.normal([0.35, 0.5, 0.35], 0.06, (160, 220, 3)), 0, 1).astype(np.float32)
    rr, cc = np.mgrid[:160, :220]
    disc = (cc - 110) ** 2 + (rr - 80) ** 2 <= 12**2
    rgb[disc] = np.clip(rng.normal([0.8, 0.2, 0.15], 0.05, (disc.sum(), 3)), 0, 1)
    box = (96, 66, 124, 94)
    mask = extract(rgb, box).mask
    outside = np.ones(disc.shape, bool)
    outside[66:95, 96:125] = False
    assert _iou(mask, disc) > 0.95
    assert (mask & box_ring(outside, ExtractConfig().box_ring)).any()  # the rim in the edge is kept
    assert (mask == extract(rgb, box, config=ExtractConfig(box_ring=0)).mask).all()


def test_the_box_edge_stops_the_ground_on_a_real_frame(data_dir):
    """DAVIS elephant 00035 (a tuning frame of :data:`zoopraxis.extract.TUNED_ON`), the eval
    protocol's box: without the box's edge held as background every cut takes the pale sand
    behind the legs out to the box's bottom edge (measured box-only IoU 0.614 with
    ``box_ring=0``, 0.799 with 2, 0.802 with the default 4; plain cv2.grabCut 0.614)."""
    from zoopraxis.eval.extract import padded_box
    from zoopraxis.extract._extract import ExtractConfig

    gt = read_mask(data_dir / "davis" / "elephant" / "masks" / "00035.png")
    rgb = read_picture(data_dir / "davis" / "elephant" / "frames" / "00035.jpg").rgb
    box = padded_box(gt)
    held = _iou(extract(rgb, box).mask, gt)
    loose = _iou(extract(rgb, box, config=ExtractConfig(box_ring=0)).mask, gt)
    assert held > loose + 0.1 and held > 0.75, (held, loose)
