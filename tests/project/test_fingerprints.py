import hashlib
import json
import shutil

import numpy as np
from PIL import Image

from zoopraxis.extract import ExtractConfig
from zoopraxis.io import SnapshotEntry, create_project, save_project
from zoopraxis.project.extract import extraction_settings
from zoopraxis.project.fingerprints import extract_key, fingerprint, import_key, order_inputs, up_to_date
from zoopraxis.project.folder import EXTRACT_CACHE, ProjectFolder


def _folder(tmp_path, name="p") -> ProjectFolder:
    pic = tmp_path / "a.png"
    if not pic.exists():
        Image.fromarray(np.zeros((20, 30, 3), np.uint8)).save(pic)
    return ProjectFolder(create_project(tmp_path / name, [pic]).root)


def test_fingerprint_is_order_and_type_sensitive():
    assert fingerprint(b"ab", 1) == fingerprint(b"ab", 1)
    assert fingerprint(b"ab", 1) != fingerprint(b"a", b"b", 1)  # parts are delimited
    assert fingerprint([1, 2]) != fingerprint([2, 1]) and fingerprint("1") != fingerprint(1)
    assert fingerprint({"a": 1, "b": 2}) == fingerprint({"b": 2, "a": 1})
    assert len(fingerprint()) == 32


def test_keys_follow_the_snapshot_settings(tmp_path):
    f = _folder(tmp_path)
    s = SnapshotEntry("s", "a.png", (1, 2, 10, 12))
    assert extract_key(f, s) == extract_key(f, SnapshotEntry("s", "a.png", (1, 2, 10, 12)))
    assert extract_key(f, s) != extract_key(f, SnapshotEntry("s", "a.png", (1, 2, 10, 13)))
    assert extract_key(f, s) != extract_key(f, SnapshotEntry("s", "a.png", (1, 2, 10, 12), bg=(((3.0, 4.0),),)))
    assert extract_key(f, s) != extract_key(f, SnapshotEntry("s", "a.png", (1, 2, 10, 12), brush=5.0))
    assert f.read_extract_cache() == {}
    f.write_extract_cache({"z": "1", "a": "2"})
    text = (f.root / EXTRACT_CACHE).read_text()
    assert text.index('"a"') < text.index('"z"')
    assert f.read_extract_cache() == {"a": "2", "z": "1"}
    for junk in ("not json", "[1, 2]", '{"a": 3, "b": "x"}'):
        (f.root / EXTRACT_CACHE).write_text(junk)
        assert f.read_extract_cache() == ({"b": "x"} if "b" in junk else {})


def test_a_picture_is_known_by_its_bytes(tmp_path):
    """A copied project (new modification times) keeps its keys; a picture changed in place
    (same name and size) does not."""
    f = _folder(tmp_path)
    s = SnapshotEntry("s", "a.png", (1, 2, 10, 12))
    key = extract_key(f, s, extraction_settings())
    copy = tmp_path / "copy"
    shutil.copytree(f.root, copy)  # copytree keeps mtimes; touch the picture to be sure
    (copy / "images" / "a.png").touch()
    assert extract_key(ProjectFolder(copy), s, extraction_settings()) == key
    Image.fromarray(np.full((20, 30, 3), 9, np.uint8)).save(copy / "images" / "a.png")
    assert extract_key(ProjectFolder(copy), s, extraction_settings()) != key


def test_extracted_masks_follow_the_settings_imported_ones_stay(tmp_path):
    """An extracted mask is current only for the settings it was made with; an imported one
    (and a key recorded by an earlier release) for its box and strokes whatever the settings."""
    f = _folder(tmp_path)
    s = SnapshotEntry("s", "a.png", (1, 2, 10, 12))
    moved = SnapshotEntry("s", "a.png", (1, 2, 10, 13))
    now, other = extraction_settings(), extraction_settings(ExtractConfig(full_iterations=0))
    assert now != other and now["version"] >= 2
    made = extract_key(f, s, now)
    assert up_to_date(made, f, s, now) and not up_to_date(made, f, s, other)
    assert not up_to_date(made, f, moved, now) and not up_to_date(None, f, s, now)
    stat = (f.root / "images" / "a.png").stat()  # the earlier release's key, by name, size and mtime
    earlier = hashlib.sha256(json.dumps(["a.png", stat.st_size, stat.st_mtime_ns, s.box, s.fg, s.bg, s.brush],
                                        sort_keys=True).encode()).hexdigest()
    for kept in (import_key(f, s), earlier, "import:" + earlier):
        assert up_to_date(kept, f, s, now) and up_to_date(kept, f, s, other)
        assert not up_to_date(kept, f, moved, now)
    assert import_key(f, s).startswith("import:")


def test_order_inputs_follow_what_ordering_reads(tmp_path):
    """Masks, cycle, seed, the border share and the one-animal flags all change the order's key."""
    from dataclasses import replace

    from zoopraxis.io import encode_png

    f = _folder(tmp_path)
    snaps = [SnapshotEntry(f"s{k}", "a.png", (1, 2, 10, 12)) for k in range(3)]
    f.save(f.project.with_snapshots(snaps))
    for k in range(3):
        m = np.zeros((20, 30), bool)
        m[2:10, 1 + k : 12 + k] = True
        (f.root / "masks" / f"s{k}.png").write_bytes(encode_png(m))
    base = order_inputs(ProjectFolder(f.root))
    changes = [lambda p: replace(p, seed=p.seed + 1), lambda p: replace(p, cycle="half"),
               lambda p: replace(p, max_border=0.1),
               lambda p: p.with_snapshots([replace(snaps[0], one_animal=True), *snaps[1:]]),
               lambda p: p.with_snapshots([replace(snaps[0], excluded=True), *snaps[1:]])]
    for change in changes:
        g = ProjectFolder(f.root)
        g.save(change(f.project))
        assert order_inputs(g) != base
        save_project(f.project)
    assert order_inputs(ProjectFolder(f.root)) == base
    (f.root / "masks" / "s1.png").write_bytes(encode_png(np.pad(np.ones((3, 3), bool), ((0, 17), (0, 27)))))
    assert order_inputs(ProjectFolder(f.root)) != base
