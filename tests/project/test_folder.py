import numpy as np
import pytest
from PIL import Image

from zoopraxis.errors import InputFileError, MaskError, SnapshotSetError
from zoopraxis.io import SnapshotEntry, create_project, encode_png
from zoopraxis.project.folder import ProjectFolder


@pytest.fixture
def folder(tmp_path) -> ProjectFolder:
    pic = tmp_path / "a.png"
    Image.fromarray(np.full((20, 30, 3), 200, np.uint8)).save(pic)
    f = ProjectFolder(create_project(tmp_path / "p", [pic]).root)
    f.save(f.project.with_snapshots([SnapshotEntry("s", "a.png", (1, 2, 10, 12)),
                                     SnapshotEntry("t", "a.png", (1, 2, 10, 12), excluded=True)]))
    return f


def test_paths_and_the_saved_project(folder):
    root = folder.root
    assert folder.file == root / "project.json" and folder.motion_file == root / "out" / "motion.json"
    assert folder.refined_file == root / "out" / "refined" / "refined.json"
    assert folder.mask_file("s") == root / "masks" / "s.png" and folder.cutouts_dir == root / "out" / "snapshots"
    assert folder.usable() == ["s"] and ProjectFolder(root).project == folder.project  # saved
    assert ProjectFolder.of(folder) is folder
    assert folder.read_motion() is None and folder.read_refined() is None
    with pytest.raises(InputFileError, match="not a zoopraxis project"):
        ProjectFolder(root / "masks")


def test_pictures_and_masks_are_read_once_and_checked(folder):
    pic = folder.picture("a.png")
    assert pic.shape == (20, 30, 3) and folder.picture("a.png") is pic
    with pytest.raises(InputFileError, match="snapshot 's' has no mask"):
        folder.mask("s")
    with pytest.raises(SnapshotSetError, match="extract it or mark it excluded"):
        folder.mask("s", missing=SnapshotSetError)
    m = np.zeros((20, 30), bool)
    m[3:9, 4:12] = True
    folder.mask_file("s").write_bytes(encode_png(m))
    assert np.array_equal(folder.mask("s"), m)
    folder.mask_file("s").write_bytes(encode_png(~m))  # read once: the folder keeps what it read
    assert np.array_equal(folder.mask("s"), m)
    assert np.array_equal(ProjectFolder(folder.root).mask("s"), ~m)
    folder.mask_file("s").write_bytes(encode_png(np.ones((5, 5), bool)))
    with pytest.raises(MaskError, match=r"masks/s.png \(snapshot 's'\): the mask is 5x5 but a.png is 30x20"):
        ProjectFolder(folder.root).mask("s")


def test_written_masks_are_the_folder_s_from_then_on(folder):
    m = np.zeros((20, 30), bool)
    m[5:7, 5:9] = True
    folder.write_files({folder.mask_file("s"): encode_png(m)}, masks={"s": m})
    assert folder.mask_bytes("s") == folder.mask_file("s").read_bytes()
    assert np.array_equal(folder.mask("s"), m) and folder.has_mask("s") and not folder.has_mask("t")


def test_a_picture_s_digest_is_its_bytes(folder):
    import hashlib

    data = (folder.root / "images" / "a.png").read_bytes()
    assert folder.picture_digest("a.png") == hashlib.sha256(data).hexdigest()
    assert folder.picture_digest("gone.png") == "missing"
