import numpy as np
from PIL import Image

from zoopraxis.io import SnapshotEntry, create_project
from zoopraxis.io._extract_cache import EXTRACT_CACHE, extract_key, read_extract_cache, write_extract_cache


def test_keys_follow_the_snapshot_settings(tmp_path):
    pic = tmp_path / "a.png"
    Image.fromarray(np.zeros((20, 30, 3), np.uint8)).save(pic)
    p = create_project(tmp_path / "p", [pic])
    s = SnapshotEntry("s", "a.png", (1, 2, 10, 12))
    assert extract_key(p, s) == extract_key(p, SnapshotEntry("s", "a.png", (1, 2, 10, 12)))
    assert extract_key(p, s) != extract_key(p, SnapshotEntry("s", "a.png", (1, 2, 10, 13)))
    assert extract_key(p, s) != extract_key(p, SnapshotEntry("s", "a.png", (1, 2, 10, 12), bg=(((3.0, 4.0),),)))
    assert read_extract_cache(p) == {}
    write_extract_cache(p, {"z": "1", "a": "2"})
    assert (p.root / EXTRACT_CACHE).read_text().index('"a"') < (p.root / EXTRACT_CACHE).read_text().index('"z"')
    assert read_extract_cache(p) == {"a": "2", "z": "1"}
    for junk in ("not json", "[1, 2]", '{"a": 3, "b": "x"}'):
        (p.root / EXTRACT_CACHE).write_text(junk)
        assert read_extract_cache(p) == ({"b": "x"} if "b" in junk else {})


def test_extracted_masks_follow_the_settings_imported_ones_stay(tmp_path):
    """An extracted mask is current only for the settings it was made with; an imported one
    (and a key recorded before settings were keyed) for its box and strokes whatever the
    settings."""
    from zoopraxis.io._extract_cache import import_key, up_to_date
    from zoopraxis.project.extract import extraction_settings
    from zoopraxis.extract import ExtractConfig

    pic = tmp_path / "a.png"
    Image.fromarray(np.zeros((20, 30, 3), np.uint8)).save(pic)
    p = create_project(tmp_path / "p", [pic])
    s = SnapshotEntry("s", "a.png", (1, 2, 10, 12))
    moved = SnapshotEntry("s", "a.png", (1, 2, 10, 13))
    now, other = extraction_settings(), extraction_settings(ExtractConfig(full_iterations=0))
    assert now != other and now["version"] >= 2
    made = extract_key(p, s, now)
    assert up_to_date(made, p, s, now) and not up_to_date(made, p, s, other)
    assert not up_to_date(made, p, moved, now) and not up_to_date(None, p, s, now)
    for kept in (import_key(p, s), extract_key(p, s)):  # imported, or recorded by an older version
        assert up_to_date(kept, p, s, now) and up_to_date(kept, p, s, other)
        assert not up_to_date(kept, p, moved, now)
    assert import_key(p, s).startswith("import:")
