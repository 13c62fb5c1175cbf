"""Shared fixtures: the real data in ../shared/data beside the checkout."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

# as the command line does (zoopraxis/cli/__init__.py): small solves on one BLAS thread
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data"

#: Scripts run by other programs, not modules to import (--doctest-modules would import them).
collect_ignore = ["export/blender_import.py", "fuzz/fuzz_atheris.py"]  # scripts: Blender's Python, make fuzz (atheris)

#: CI sets CI=true: there everything a test needs must be present (.ci/run, make test).
IN_CI = os.environ.get("CI", "").strip().lower() in ("1", "true", "yes")


def skip_or_fail(reason: str) -> None:
    """A test that cannot run here: skipped with ``reason`` on a user's machine, but a
    failure in CI (``CI=true``), where the real data and the validators must be present."""
    if IN_CI:
        pytest.fail(f"{reason}; CI=true requires it (see .ci/run and make test)", pytrace=False)
    pytest.skip(reason)


def need_folder(path: Path, what: str) -> Path:
    """``path`` if it is a folder, else :func:`skip_or_fail` naming ``what`` is missing."""
    if not Path(path).is_dir():
        skip_or_fail(f"{what} not found at {path}")
    return Path(path)


@pytest.fixture(scope="session")
def data_dir() -> Path:
    return need_folder(DATA, "real data (../shared/data beside the checkout)")


@pytest.fixture
def deep(tmp_path, monkeypatch) -> Path:
    """A temporary folder whose path is over 100 characters long, with the terminal 40
    columns wide: a command-line error must still be one line that names its input."""
    monkeypatch.setenv("COLUMNS", "40")
    d = tmp_path / ("a-folder-with-a-rather-long-name-" * 3) / "and-deeper-still"
    d.mkdir(parents=True)
    assert len(str(d)) > 100
    return d


def one_line_error(capsys, *words: str) -> str:
    """The command's stderr after an error: exactly one line ``zoopraxis: <input>: <problem>``
    holding every one of ``words``; nothing on stdout (no progress, no partial report)."""
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    line = lines[0]
    assert line.startswith("zoopraxis: ") and ": " in line[len("zoopraxis: "):], line
    for word in words:
        assert word in line, (word, line)
    assert captured.out == "", captured.out
    return line


def disk(shape=(60, 80), centre=(40.0, 30.0), radius=15.0) -> np.ndarray:
    """A filled disc mask; centre is (x, y)."""
    rr, cc = np.mgrid[: shape[0], : shape[1]]
    return (cc - centre[0]) ** 2 + (rr - centre[1]) ** 2 <= radius**2


# (x, y, radius, rgb) of dark birds-as-discs on a sky
DISCS = [(60, 70, 18, (0.15, 0.12, 0.1)), (170, 120, 25, (0.3, 0.2, 0.15)),
         (290, 60, 12, (0.1, 0.1, 0.1)), (250, 190, 15, (0.6, 0.3, 0.2))]


def sky(seed=0, discs=DISCS, shape=(240, 360), noise=0.02):
    """A blue sky brightening towards the horizon (rows) and to the right, with noise, and
    filled discs; returns rgb float32 and the disc masks."""
    rng = np.random.default_rng(seed)
    h, w = shape
    rr, cc = np.mgrid[:h, :w]
    t = (rr / (h - 1))[..., None]
    s = (cc / (w - 1))[..., None]
    rgb = (1 - t) * np.array([0.35, 0.55, 0.9]) + t * np.array([0.8, 0.85, 0.95]) + 0.05 * s
    rgb = rgb + rng.normal(0, noise, rgb.shape)
    masks = []
    for x, y, r, colour in discs:
        m = (cc - x) ** 2 + (rr - y) ** 2 <= r**2
        rgb[m] = colour
        masks.append(m)
    return np.clip(rgb, 0, 1).astype(np.float32), masks


GALLOP_FRAMES = ["00000", "00002", "00004", "00006", "00008", "00010"]


@pytest.fixture
def gallop(data_dir, tmp_path):
    """A project of six Muybridge gallop frames, one a picture, with their masks."""
    from zoopraxis.io import SnapshotEntry, atomic_write_bytes, create_project, encode_png, mask_box, read_mask, save_project

    d = data_dir / "muybridge" / "horse_gallop"
    p = create_project(tmp_path / "gallop", [d / "frames" / f"{f}.png" for f in GALLOP_FRAMES])
    snaps = []
    for f in GALLOP_FRAMES:
        mask = read_mask(d / "masks" / f"{f}.png")
        atomic_write_bytes(p.root / "masks" / f"h{f}.png", encode_png(mask))
        snaps.append(SnapshotEntry(f"h{f}", f"{f}.png", tuple(float(v) for v in mask_box(mask))))
    return save_project(p.with_snapshots(snaps)).parent


def cut_out(rgb, mask, sid, pad=6):
    """A :class:`zoopraxis.refine.SnapshotCrop` of a picture and its mask: the mask's box
    grown by ``pad``, RGBA with the mask as alpha, and where the crop sits."""
    from zoopraxis.io import mask_box
    from zoopraxis.refine import SnapshotCrop

    x0, y0, x1, y1 = mask_box(mask)
    x0, y0 = max(0, x0 - pad), max(0, y0 - pad)
    rgba = np.dstack([np.clip(np.round(rgb * 255), 0, 255).astype(np.uint8), mask.astype(np.uint8) * 255])
    return SnapshotCrop(sid, rgba[y0 : y1 + pad + 1, x0 : x1 + pad + 1].copy(), (float(x0), float(y0)))


def extents(mask: np.ndarray, least: int = 3):
    """``(x0, x1, y0, y1)`` of the columns and rows holding more than ``least`` pixels of
    ``mask``; None when it is empty."""
    cols, rows = np.flatnonzero(mask.sum(0) > least), np.flatnonzero(mask.sum(1) > least)
    return None if not len(cols) else (int(cols[0]), int(cols[-1]), int(rows[0]), int(rows[-1]))


def where_the_motion_says(root: Path, frames, fps: float, *, dark: int = 128) -> list[tuple]:
    """For each rendered frame of a project's single individual: ``(expected, seen, inside)``
    extents (:func:`extents`) of the snapshot the individual shows at that time, warped by
    its motion's transform (rest placement moved along the trajectory), and of the dark
    pixels of the frame (animals dark on a light background); ``inside``: the expected
    animal lies between the frame's left and right edges. Exact for frames that fall on a snapshot."""
    import cv2

    from zoopraxis.project.render import prepare_scene

    scene = prepare_scene(root)
    (ind,) = scene.individuals
    h, w = frames[0].shape[:2]
    out = []
    for k, frame in enumerate(frames):
        a, b, s = ind.pose_at(k / fps)
        alpha = scene.library.pictures[a if s < 0.5 else b][..., 3] > 127
        m = ind.transform_at(k / fps)
        expected = cv2.warpAffine(alpha.astype(np.uint8), m[:2], (w, h), flags=cv2.INTER_NEAREST) > 0
        e = extents(expected)
        inside = e is not None and e[0] > 0 and e[1] < w - 1
        out.append((e, extents(frame[..., :3].mean(-1) < dark), inside))
    return out


def _node_path() -> str | None:
    """Where npm put gltf-validator: ``NODE_PATH``, npm's global root, or tests/export."""
    roots = [os.environ.get("NODE_PATH", "")]
    npm = shutil.which("npm")
    if npm:
        try:
            roots.append(subprocess.run([npm, "root", "-g"], capture_output=True, text=True, timeout=30).stdout.strip())
        except (OSError, subprocess.SubprocessError):
            pass
    roots.append(str(Path(__file__).resolve().parent / "export" / "node_modules"))
    for r in roots:
        if r and (Path(r) / "gltf-validator").is_dir():
            return r
    return None


def khronos_reports(files) -> list[dict]:
    """The Khronos glTF-Validator's report of each file (``tests/export/gltf_validate.mjs``),
    one dict per file: ``errors``, ``warnings``, ``infos``, ``hints``, ``messages``. Skips (or
    fails with ``CI=true``) where node or the validator is missing; a file with an error is
    reported, not raised."""
    node = shutil.which("node")
    if node is None:
        skip_or_fail("node is not installed: the Khronos glTF-Validator runs on node (apt-get install nodejs npm)")
    where = _node_path()
    if where is None:
        skip_or_fail("gltf-validator is not installed: npm install -g gltf-validator@2.0.0-dev.3.10")
    script = Path(__file__).resolve().parent / "export" / "gltf_validate.mjs"
    run = subprocess.run([node, str(script), *map(str, files)], capture_output=True, text=True, timeout=300,
                         env={**os.environ, "NODE_PATH": where})
    assert run.returncode in (0, 1), run.stdout + run.stderr
    return [json.loads(line) for line in run.stdout.splitlines()]


def tovrmlx3d_check(path) -> str:
    """``tovrmlx3d``'s X3D translation of a VRML file, asserting it said nothing on stderr
    (it exits 0 even on a parse error); skips (or fails with ``CI=true``) where it is missing."""
    exe = shutil.which("tovrmlx3d")
    if exe is None:
        skip_or_fail("tovrmlx3d is not installed (Debian: apt-get install view3dscene)")
    run = subprocess.run([exe, str(path)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0 and run.stderr == "", run.stderr
    return run.stdout


# --- the real undulating bodies of ../shared/data/undulation (tests/motion) ---


@pytest.fixture(scope="session")
def worm(data_dir):
    """The crawling C. elegans: skeletons of 30 points from its 150 masks (13.2 fps)."""
    from zoopraxis.motion import load_sequence

    return load_sequence(data_dir / "undulation/wormtracer_celegans", n_points=30)


@pytest.fixture(scope="session")
def lamprey(data_dir):
    """The swimming sea lamprey's 20-point midline (50 fps, mm)."""
    from zoopraxis.motion import read_midlines

    return read_midlines(data_dir / "undulation/fishmechr/lamprey_midline_50fps.csv")


@pytest.fixture(scope="session")
def dask_client():
    """A ``LocalCluster`` of 2 processes (:func:`zoopraxis.cluster.dask_client`), shared by
    the tests that compare a run on Dask with the serial one."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        skip_or_fail("dask.distributed is not installed (pip install -e '.[dask]'; make setup does)")
    from zoopraxis.cluster import dask_client as open_client

    with open_client(workers=2) as client:
        yield client

