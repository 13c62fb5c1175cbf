"""The corpus of bad inputs (issue 17, "Refused"): each case makes its files in a folder
at test time (the large ones, a decompression bomb, too) and gives the command line, the
words its one error line must hold (the input it names) and the folders that must not change.

A case is a function ``make(d: Path) -> Case`` registered with :func:`case` under the
command it exercises; ``d`` is an empty temporary folder.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from PIL import Image

PACKAGE_DATA = Path(__file__).resolve().parents[2] / "src" / "zoopraxis" / "data" / "horse_gallop"
HERD = Path(__file__).resolve().parents[2] / "examples" / "herd" / "project.json"
FRAMES = ["00000", "00002", "00004", "00006"]


@dataclass
class Case:
    argv: list[str]
    words: list[str]  # the error line holds each (the input it names, the problem)
    frozen: list[Path] = field(default_factory=list)  # folders byte-identical afterwards
    absent: list[Path] = field(default_factory=list)  # outputs that must not appear


CASES: dict[str, tuple[str, object]] = {}  # case id -> (command, make)


def case(command: str, name: str):
    def register(make):
        cid = f"{command}-{name}"
        assert cid not in CASES, cid
        CASES[cid] = (command, make)
        return make
    return register


def tree_hash(root: Path) -> dict[str, str]:
    """Every entry under ``root`` (names included, links as their targets) and its content's hash."""
    out = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for name in sorted(dirnames + filenames):
            p = Path(dirpath) / name
            rel = str(p.relative_to(root))
            if p.is_symlink():
                out[rel] = "link:" + os.readlink(p)
            elif p.is_file():
                out[rel] = hashlib.sha256(p.read_bytes()).hexdigest()
            else:
                out[rel] = "dir"
    return out


# --- files -----------------------------------------------------------------------------


def png_bytes(a: np.ndarray, fmt: str = "PNG", **kw) -> bytes:
    buf = io.BytesIO()
    Image.fromarray(a).save(buf, format=fmt, **kw)
    return buf.getvalue()


def picture(shape=(60, 80), seed=0) -> np.ndarray:
    """An RGB uint8 picture: a dark disc on a light ground, with noise."""
    rng = np.random.default_rng(seed)
    h, w = shape
    rr, cc = np.mgrid[:h, :w]
    a = np.full((h, w, 3), 200, np.uint8)
    a[(cc - w / 2) ** 2 + (rr - h / 2) ** 2 <= (min(h, w) / 3) ** 2] = 40
    return np.clip(a.astype(int) + rng.integers(-8, 8, a.shape), 0, 255).astype(np.uint8)


def write(path: Path, data: bytes) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)
    return path


def good(fmt: str) -> bytes:
    return png_bytes(picture(), fmt)


def truncated(fmt: str) -> bytes:
    data = good(fmt)
    return data[: len(data) // 2]


def corrupt(fmt: str) -> bytes:
    """The format's header, then noise where the picture data should be."""
    data = bytearray(good(fmt))
    rng = np.random.default_rng(1)
    start = {"JPEG": 20, "PNG": 33, "GIF": 13, "WEBP": 20, "TIFF": 8}[fmt]
    data[start:] = rng.integers(0, 256, len(data) - start, dtype=np.uint8).tobytes()
    return bytes(data)


def bomb(path: Path, side: int = 8000) -> Path:
    """A 1-bit PNG of side x side pixels (64 megapixels, over the 50 megapixel limit), a few kB."""
    Image.new("1", (side, side)).save(path, optimize=True)
    return path


def mask_png(m: np.ndarray) -> bytes:
    return png_bytes(m.astype(np.uint8) * 255)


def gallop_mask(name="00000") -> np.ndarray:
    return np.array(Image.open(PACKAGE_DATA / "masks" / f"{name}.png").convert("L")) > 127


def cutout(d: Path, name: str, alpha: np.ndarray | None = None, frame="00000") -> Path:
    """An RGBA cut-out of a gallop frame, alpha = its mask (or ``alpha``)."""
    rgb = np.array(Image.open(PACKAGE_DATA / "frames" / f"{frame}.png").convert("RGB"))
    a = gallop_mask(frame) if alpha is None else alpha
    return write(d / name, png_bytes(np.dstack([rgb, a.astype(np.uint8) * 255])))


def thin_line(shape=(300, 400)) -> np.ndarray:
    m = np.zeros(shape, bool)
    m[150, 50:350] = True
    return m


def _dot(shape=(300, 400)):
    m = np.zeros(shape, bool)
    m[150, 200] = True
    return m


def masks_folder(folder: Path, masks: list[np.ndarray]) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    for k, m in enumerate(masks):
        write(folder / f"{k:02d}.png", mask_png(m))
    return folder


def gallop_project(d: Path) -> Path:
    """A project of four gallop frames of the package's sample, each with its mask and box."""
    from zoopraxis.io import SnapshotEntry, create_project, mask_box, save_project

    p = create_project(d / "proj", [PACKAGE_DATA / "frames" / f"{f}.png" for f in FRAMES])
    snaps = []
    for f in FRAMES:
        m = gallop_mask(f)
        write(p.root / "masks" / f"h{f}.png", mask_png(m))
        snaps.append(SnapshotEntry(f"h{f}", f"{f}.png", tuple(float(v) for v in mask_box(m))))
    return save_project(p.with_snapshots(snaps)).parent


def herd_project(d: Path, edit=None) -> Path:
    """``examples/herd``'s project.json (edited by ``edit(doc)``) over a stand-in 773x512 picture."""
    root = d / "herd"
    write(root / "images" / "darknet_horses.jpg", png_bytes(picture((512, 773)), "JPEG"))
    (root / "masks").mkdir()
    (root / "out").mkdir()
    doc = json.loads(HERD.read_text())
    if edit is not None:
        doc = edit(doc) or doc
    write(root / "project.json", json.dumps(doc, allow_nan=True).encode())
    return root


def herd_text(d: Path, text: bytes) -> Path:
    root = herd_project(d)
    write(root / "project.json", text)
    return root


def snapshot(doc, k=0):
    return doc["snapshots"][k]


# --- pictures: extract (a picture), new ----------------------------------------------------

BAD_PICTURES = {  # name -> (suffix, bytes)
    "zero-byte-jpeg": (".jpg", lambda: b""),
    "truncated-jpeg": (".jpg", lambda: truncated("JPEG")),
    "corrupt-jpeg": (".jpg", lambda: corrupt("JPEG")),
    "zero-byte-png": (".png", lambda: b""),
    "truncated-png": (".png", lambda: truncated("PNG")),
    "corrupt-png": (".png", lambda: corrupt("PNG")),
    "text-named-png": (".png", lambda: b"not a picture, only words\n"),
    "zero-byte-gif": (".gif", lambda: b""),
    "gif": (".gif", lambda: good("GIF")),
    "truncated-gif": (".gif", lambda: truncated("GIF")),
    "corrupt-gif": (".gif", lambda: corrupt("GIF")),  # its noise claims gigapixels: a bomb
    "zero-byte-webp": (".webp", lambda: b""),
    "truncated-webp": (".webp", lambda: truncated("WEBP")),
    "corrupt-webp": (".webp", lambda: corrupt("WEBP")),
    "zero-byte-tiff": (".tif", lambda: b""),
    "truncated-tiff": (".tif", lambda: truncated("TIFF")),
    "corrupt-tiff": (".tif", lambda: corrupt("TIFF")),
}


def _extract_bad(name, suffix, make):
    @case("extract", name)
    def _(d):
        src = write(d / f"in{suffix}", make())
        return Case(["extract", str(src), "--box", "10,10,50,40", "--out", str(d / "o")], [str(src)], absent=[d / "o"])


def _new_bad(name, suffix, make):
    @case("new", name)
    def _(d):
        src = write(d / f"in{suffix}", make())
        return Case(["new", str(d / "proj"), str(src)], [str(src)], absent=[d / "proj"])


for _name, (_suffix, _make) in BAD_PICTURES.items():
    _extract_bad(_name, _suffix, _make)
for _name in ("zero-byte-jpeg", "truncated-png", "text-named-png", "gif", "corrupt-webp", "truncated-tiff"):
    _new_bad(_name, *BAD_PICTURES[_name])


@case("extract", "decompression-bomb")
def _(d):
    src = bomb(d / "bomb.png")
    return Case(["extract", str(src), "--box", "10,10,50,40", "--out", str(d / "o")], [str(src), "pixels", "limit", "decompression bomb"],
                absent=[d / "o"])


@case("new", "decompression-bomb")
def _(d):
    src = bomb(d / "bomb.png")
    return Case(["new", str(d / "proj"), str(src)], [str(src), "limit"], absent=[d / "proj"])


@case("extract", "1x1-picture")
def _(d):
    src = write(d / "one.png", png_bytes(np.full((1, 1, 3), 90, np.uint8)))
    return Case(["extract", str(src), "--box", "0,0,1,1", "--out", str(d / "o")], [str(src)], absent=[d / "o"])


@case("extract", "3x3-picture")
def _(d):
    src = write(d / "three.png", png_bytes(picture((3, 3))))
    return Case(["extract", str(src), "--box", "0,0,2,2", "--out", str(d / "o")], [str(src)], absent=[d / "o"])


@case("extract", "box-outside-picture")
def _(d):
    src = write(d / "pic.png", good("PNG"))  # 80x60
    return Case(["extract", str(src), "--box", "200,200,300,260", "--out", str(d / "o")], ["--box"], absent=[d / "o"])


@case("extract", "box-nan")
def _(d):
    src = write(d / "pic.png", good("PNG"))
    return Case(["extract", str(src), "--box", "nan,10,50,40", "--out", str(d / "o")], ["--box"], absent=[d / "o"])


@case("extract", "stroke-outside-picture")
def _(d):
    src = write(d / "pic.png", good("PNG"))
    return Case(["extract", str(src), "--box", "10,10,70,50", "--fg", "500,500", "--out", str(d / "o")], [str(src), "fg stroke"],
                absent=[d / "o"])


@case("extract", "brush-negative")
def _(d):
    src = write(d / "pic.png", good("PNG"))
    return Case(["extract", str(src), "--box", "10,10,70,50", "--brush", "-2", "--out", str(d / "o")], ["--brush"],
                absent=[d / "o"])


@case("extract", "out-under-a-file")
def _(d):
    src = write(d / "pic.png", good("PNG"))
    blocker = write(d / "file", b"x")
    return Case(["extract", str(src), "--box", "10,10,70,50", "--out", str(blocker / "o")], [str(blocker)])


@case("new", "project-is-a-file")
def _(d):
    src = write(d / "pic.png", good("PNG"))
    target = write(d / "proj", b"x")
    return Case(["new", str(target), str(src)], [str(target)], frozen=[d])


# --- project.json (extract of a project; order, refine, render, animate) -----------------


def _project_case(command, name, make_root, words, *extra):
    @case(command, name)
    def _(d):
        root = make_root(d)
        argv = [command, str(root), *extra]
        return Case(argv, [w.format(root=root) for w in words], frozen=[root])


PJ = "{root}/project.json"
PROJECT_JSON = {  # name -> (make root, words)
    "malformed": (lambda d: herd_text(d, b'{"schema_version": 1, "images": ['), [PJ, "not valid JSON"]),
    "zero-byte": (lambda d: herd_text(d, b""), [PJ, "not valid JSON"]),
    "not-utf8": (lambda d: herd_text(d, b'{"images": ["\xff\xfe"]}'), [PJ]),
    "a-list": (lambda d: herd_text(d, b"[1, 2]"), [PJ, "object"]),
    "wrong-type-images": (lambda d: herd_project(d, lambda doc: doc.update(images="darknet_horses.jpg")), [PJ, "images"]),
    "wrong-type-box": (lambda d: herd_project(d, lambda doc: snapshot(doc).update(box="1,2,3,4")), [PJ, "box"]),
    "wrong-type-seed": (lambda d: herd_project(d, lambda doc: doc.update(seed="zero")), [PJ, "seed"]),
    "unknown-key": (lambda d: herd_project(d, lambda doc: doc.update(colour="red")), [PJ, "colour", "unknown key"]),
    "unknown-snapshot-key": (lambda d: herd_project(d, lambda doc: snapshot(doc).update(label="x")), [PJ, "label"]),
    "future-schema": (lambda d: herd_project(d, lambda doc: doc.update(schema_version=99)), [PJ, "schema_version", "newer"]),
    "image-dotdot": (lambda d: herd_project(d, lambda doc: doc.update(images=["../darknet_horses.jpg"])), [PJ, "images[0]"]),
    "image-absolute": (lambda d: herd_project(d, lambda doc: doc.update(images=["/etc/passwd"])), [PJ, "images[0]"]),
    "duplicate-ids": (lambda d: herd_project(d, lambda doc: snapshot(doc, 1).update(id=snapshot(doc)["id"])),
                      [PJ, "snapshots[1].id", "twice"]),
    "nan-box": (lambda d: herd_project(d, lambda doc: snapshot(doc)["box"].__setitem__(0, float("nan"))), [PJ, "box"]),
    "infinite-box": (lambda d: herd_project(d, lambda doc: snapshot(doc)["box"].__setitem__(2, float("inf"))), [PJ, "box"]),
    "nan-brush": (lambda d: herd_project(d, lambda doc: snapshot(doc).update(brush=float("nan"))), [PJ, "brush"]),
    "infinite-stroke": (lambda d: herd_project(d, lambda doc: snapshot(doc).update(fg=[[[float("inf"), 3.0]]])), [PJ, "fg"]),
    "nan-trajectory": (lambda d: herd_project(
        d, lambda doc: doc["animation"]["individuals"]["grey-right"]["trajectory"][1].__setitem__(0, float("nan"))),
        [PJ, "trajectory"]),
    "infinite-max-border": (lambda d: herd_project(d, lambda doc: doc.update(max_border=float("inf"))), [PJ, "max_border"]),
    "box-outside-picture": (lambda d: herd_project(d, lambda doc: snapshot(doc).update(box=[900.0, 600.0, 1000.0, 700.0])),
                            [PJ, "box"]),
    "stroke-outside-picture": (lambda d: herd_project(d, lambda doc: snapshot(doc).update(bg=[[[2000.0, -50.0]]])),
                               [PJ, "bg"]),
    "trajectory-one-point": (lambda d: herd_project(
        d, lambda doc: doc["animation"]["individuals"]["grey-right"].update(trajectory=[[432.0, 352.0]])),
        [PJ, "trajectory"]),
    "seconds-zero": (lambda d: herd_project(d, lambda doc: doc["animation"].update(seconds=0)), [PJ, "seconds"]),
    "rate-negative": (lambda d: herd_project(d, lambda doc: doc["animation"].update(rate=-1)), [PJ, "rate"]),
}

PROJECT_COMMANDS = {  # which commands read each project.json case
    "extract": ["malformed", "zero-byte", "not-utf8", "a-list", "wrong-type-images", "wrong-type-box", "unknown-key",
                "future-schema", "image-dotdot", "image-absolute", "duplicate-ids", "nan-box", "infinite-box",
                "nan-brush", "infinite-stroke", "box-outside-picture", "stroke-outside-picture"],
    "order": ["malformed", "wrong-type-seed", "unknown-snapshot-key", "future-schema", "duplicate-ids"],
    "refine": ["malformed", "future-schema", "image-absolute", "nan-box"],
    "render": ["malformed", "future-schema", "nan-trajectory", "trajectory-one-point", "seconds-zero", "rate-negative",
               "infinite-max-border"],
    "animate": ["zero-byte", "unknown-key", "image-dotdot", "nan-trajectory", "trajectory-one-point", "seconds-zero"],
}
for _command, _names in PROJECT_COMMANDS.items():
    for _name in _names:
        _project_case(_command, f"project-{_name}", *PROJECT_JSON[_name])


def _symlinked_image(d: Path) -> Path:
    root = herd_project(d)
    outside = root.parent / "elsewhere.jpg"
    (root / "images" / "darknet_horses.jpg").rename(outside)
    os.symlink(outside, root / "images" / "darknet_horses.jpg")
    return root


for _command in ("extract", "animate"):
    _project_case(_command, "project-image-symlink-leaves", _symlinked_image, ["{root}/images/darknet_horses.jpg", "outside"])


def _symlinked_mask(d: Path) -> Path:
    root = gallop_project(d)
    outside = root.parent / "elsewhere.png"
    (root / "masks" / "h00000.png").rename(outside)
    os.symlink(outside, root / "masks" / "h00000.png")
    return root


_project_case("order", "project-mask-symlink-leaves", _symlinked_mask, ["{root}/masks/h00000.png", "outside"])


def _project_mask(mask):
    def make(d: Path) -> Path:
        root = gallop_project(d)
        write(root / "masks" / "h00002.png", mask_png(mask))
        return root
    return make


_project_case("order", "project-mask-other-size", _project_mask(gallop_mask()[:150]), ["{root}/masks/h00002.png", "size"])
_project_case("order", "project-mask-one-pixel", _project_mask(_dot()), ["{root}/masks/h00002.png", "1 pixel"])
_project_case("refine", "project-mask-empty", _project_mask(np.zeros((300, 400), bool)), ["{root}/masks/h00002.png", "empty"])
_project_case("refine", "project-mask-full", _project_mask(np.ones((300, 400), bool)), ["{root}/masks/h00002.png", "every pixel"])
_project_case("render", "project-mask-empty", _project_mask(np.zeros((300, 400), bool)), ["{root}/masks/h00002.png", "empty"])


@case("extract", "project-picture-missing")
def _(d):
    root = herd_project(d)
    (root / "images" / "darknet_horses.jpg").unlink()
    return Case(["extract", str(root)], [f"{root}/images/darknet_horses.jpg"], frozen=[root])


@case("extract", "project-picture-corrupt")
def _(d):
    root = herd_project(d)
    write(root / "images" / "darknet_horses.jpg", truncated("JPEG"))
    return Case(["extract", str(root)], [f"{root}/images/darknet_horses.jpg"], frozen=[root])


@case("render", "seconds-zero")
def _(d):
    root = gallop_project(d)
    return Case(["render", str(root), "--seconds", "0"], ["--seconds"], frozen=[root])


@case("render", "rate-negative")
def _(d):
    root = gallop_project(d)
    return Case(["render", str(root), "--rate", "-0.5"], ["--rate"], frozen=[root])


@case("render", "fps-zero")
def _(d):
    root = gallop_project(d)
    return Case(["render", str(root), "--fps", "0"], ["--fps"], frozen=[root])


@case("render", "blur-zero")
def _(d):
    root = gallop_project(d)
    return Case(["render", str(root), "--blur", "0"], ["--blur"], frozen=[root])


@case("render", "format-unknown")
def _(d):
    root = gallop_project(d)
    return Case(["render", str(root), "--format", "avi"], ["--format", "avi"], frozen=[root])


@case("animate", "format-empty")
def _(d):
    root = gallop_project(d)
    return Case(["animate", str(root), "--format", ","], ["--format"], frozen=[root])


# --- masks: import-masks, order -------------------------------------------------------------

def _import_case(name, masks, words):
    @case("import-masks", name)
    def _(d):
        root = gallop_project(d)
        src = d / "incoming"
        src.mkdir()
        for k, data in enumerate(masks()):
            write(src / f"m{k}.png", data)
        return Case(["import-masks", str(root), str(src), "--image", "00000.png"],
                    [w.format(src=src) for w in words], frozen=[root, src])


_import_case("mask-empty", lambda: [mask_png(np.zeros((300, 400), bool))], ["{src}/m0.png", "empty"])
_import_case("mask-full", lambda: [mask_png(np.ones((300, 400), bool))], ["{src}/m0.png"])
_import_case("mask-one-pixel", lambda: [mask_png(np.pad(np.ones((1, 1), bool), ((150, 149), (200, 199))))], ["{src}/m0.png"])
_import_case("mask-other-size", lambda: [mask_png(np.pad(np.ones((20, 30), bool), 20))], ["{src}/m0.png", "size"])
_import_case("mask-zero-byte", lambda: [b""], ["{src}/m0.png"])
_import_case("mask-text", lambda: [b"a mask? no\n"], ["{src}/m0.png"])
_import_case("mask-truncated", lambda: [mask_png(gallop_mask())[:200]], ["{src}/m0.png"])


@case("import-masks", "folder-without-masks")
def _(d):
    root = gallop_project(d)
    (d / "empty").mkdir()
    return Case(["import-masks", str(root), str(d / "empty")], [str(d / "empty"), "no masks"], frozen=[root])


def _order_case(name, masks, words, *extra):
    @case("order", name)
    def _(d):
        src = masks_folder(d / "m", masks())
        argv = ["order", str(src), "--json", str(d / "motion.json"), *[e.format(d=d) for e in extra]]
        return Case(argv, [w.format(src=src, d=d) for w in words], frozen=[src], absent=[d / "motion.json"])


_order_case("fewer-than-3", lambda: [gallop_mask(f) for f in FRAMES[:2]], ["{src}", "3"])
_order_case("all-identical", lambda: [gallop_mask()] * 4, ["{src}", "same shape"])
_order_case("one-mask-empty", lambda: [gallop_mask(f) for f in FRAMES[:3]] + [np.zeros((300, 400), bool)],
            ["{src}/03.png", "empty"])
_order_case("one-mask-one-pixel", lambda: [gallop_mask(f) for f in FRAMES[:3]]
            + [np.pad(np.ones((1, 1), bool), ((150, 149), (200, 199)))], ["{src}/03.png"])
_order_case("aux-malformed", lambda: [gallop_mask(f) for f in FRAMES], ["{d}/aux.json"], "--aux", "{d}/aux.json")
_order_case("points-too-few", lambda: [gallop_mask(f) for f in FRAMES], ["--points"], "--points", "2")
_order_case("max-border-above-one", lambda: [gallop_mask(f) for f in FRAMES], ["--max-border"], "--max-border", "1.5")


@case("order", "mask-zero-byte")
def _(d):
    src = masks_folder(d / "m", [gallop_mask(f) for f in FRAMES])
    write(src / "01.png", b"")
    return Case(["order", str(src), "--json", str(d / "motion.json")], [f"{src}/01.png"], frozen=[src],
                absent=[d / "motion.json"])


@case("order", "json-under-a-file")
def _(d):
    src = masks_folder(d / "m", [gallop_mask(f) for f in FRAMES])
    blocker = write(d / "file", b"x")
    return Case(["order", str(src), "--json", str(blocker / "motion.json")], [str(blocker)], frozen=[src])


# the aux file of aux-malformed
_aux_make = CASES["order-aux-malformed"][1]


def _aux(d):
    c = _aux_make(d)
    write(d / "aux.json", b"{not json")
    return c


CASES["order-aux-malformed"] = ("order", _aux)


# --- morph ----------------------------------------------------------------------------------

def _morph_case(name, make_pair, words, *extra):
    @case("morph", name)
    def _(d):
        a, b = make_pair(d)
        argv = ["morph", str(a), str(b), "--frames", "2", "--out", str(d / "o"), *extra]
        return Case(argv, [w.format(a=a, b=b, d=d) for w in words], frozen=[], absent=[d / "o"])


_morph_case("src-zero-byte", lambda d: (write(d / "a.png", b""), cutout(d, "b.png", frame="00002")), ["{a}"])
_morph_case("dst-text", lambda d: (cutout(d, "a.png"), write(d / "b.png", b"text\n")), ["{b}"])
_morph_case("no-alpha", lambda d: (write(d / "a.png", png_bytes(picture((300, 400)))), cutout(d, "b.png")),
            ["{a}", "alpha"])
_morph_case("other-sizes", lambda d: (cutout(d, "a.png"), write(d / "b.png", png_bytes(np.zeros((30, 40, 4), np.uint8)))),
            ["{b}", "size"])
_morph_case("src-empty-alpha", lambda d: (cutout(d, "a.png", np.zeros((300, 400), bool)), cutout(d, "b.png", frame="00002")),
            ["{a}"])
_morph_case("coincident-points", lambda d: (cutout(d, "a.png", _dot()), cutout(d, "b.png", frame="00002")), ["{a}"])
_morph_case("collinear-points", lambda d: (cutout(d, "a.png"), cutout(d, "b.png", thin_line())), ["{b}"])
_morph_case("points-too-few", lambda d: (cutout(d, "a.png"), cutout(d, "b.png", frame="00002")), ["--points"],
            "--points", "2")


@case("morph", "out-under-a-file")
def _(d):
    a, b = cutout(d, "a.png"), cutout(d, "b.png", frame="00002")
    blocker = write(d / "file", b"x")
    return Case(["morph", str(a), str(b), "--frames", "1", "--out", str(blocker / "o")], [str(blocker)])


# --- skeleton, model3d --------------------------------------------------------------------------

def _skeleton_case(name, mask, words, *extra):
    @case("skeleton", name)
    def _(d):
        src = write(d / "mask.png", mask() if isinstance(mask(), bytes) else mask_png(mask()))
        return Case(["skeleton", str(src), "--json", str(d / "s.json"), *extra], [w.format(src=src) for w in words],
                    absent=[d / "s.json"])


_skeleton_case("mask-too-thin", thin_line, ["{src}"])
_skeleton_case("mask-empty", lambda: np.zeros((300, 400), bool), ["{src}", "empty"])
_skeleton_case("mask-one-pixel", _dot, ["{src}"])
_skeleton_case("mask-full", lambda: np.ones((300, 400), bool), ["{src}"])
_skeleton_case("mask-zero-byte", lambda: b"", ["{src}"])
_skeleton_case("mask-1x1", lambda: np.ones((1, 1), bool), ["{src}"])
_skeleton_case("points-one", gallop_mask, ["--points"], "--points", "1")


@case("skeleton", "json-under-a-file")
def _(d):
    src = write(d / "mask.png", mask_png(gallop_mask()))
    blocker = write(d / "file", b"x")
    return Case(["skeleton", str(src), "--json", str(blocker / "s.json")], [str(blocker)])


def _model_case(name, mask, words, *extra, image=None):
    @case("model3d", name)
    def _(d):
        img = write(d / "pic.png", image() if image else (PACKAGE_DATA / "frames" / "00000.png").read_bytes())
        m = mask()
        src = write(d / "mask.png", m if isinstance(m, bytes) else mask_png(m))
        out = d / "model.glb"
        argv = ["model3d", str(img), "--mask", str(src), "--out", str(out), *extra]
        return Case(argv, [w.format(src=src, img=img, d=d) for w in words], absent=[out])


_model_case("mask-too-thin", thin_line, ["{src}"])
_model_case("mask-empty", lambda: np.zeros((300, 400), bool), ["{src}", "empty"])
_model_case("mask-other-size", lambda: gallop_mask()[:200, :300], ["{src}", "size"])
_model_case("image-corrupt", gallop_mask, ["{img}"], image=lambda: corrupt("PNG"))
_model_case("rings-two", gallop_mask, ["--rings"], "--rings", "2")
_model_case("scale-zero", gallop_mask, ["--scale"], "--scale", "0")


@case("model3d", "out-unknown-suffix")
def _(d):
    img = write(d / "pic.png", (PACKAGE_DATA / "frames" / "00000.png").read_bytes())
    src = write(d / "mask.png", mask_png(gallop_mask()))
    return Case(["model3d", str(img), "--mask", str(src), "--out", str(d / "model.xyz")], [str(d / "model.xyz")],
                absent=[d / "model.xyz"])


# --- synth ---------------------------------------------------------------------------------------

def _synth_case(name, words, *extra, source=None):
    @case("synth", name)
    def _(d):
        src = source(d) if source else masks_folder(d / "m", [gallop_mask(f) for f in FRAMES])
        out = d / "snake.glb"
        argv = ["synth", "snake", "--from", str(src), "--out", str(out), "--source-fps", "10", *extra]
        return Case(argv, [w.format(src=src, d=d) for w in words], absent=[out])


_synth_case("seconds-zero", ["--seconds"], "--seconds", "0")
_synth_case("seconds-negative", ["--seconds"], "--seconds", "-3")
_synth_case("fps-zero", ["--fps"], "--fps", "0")
_synth_case("from-missing", ["{d}/nowhere"], source=lambda d: d / "nowhere")
_synth_case("from-empty-masks", ["{src}"], source=lambda d: masks_folder(d / "m", [np.zeros((300, 400), bool)] * 4))
_synth_case("from-csv-malformed", ["{src}"], source=lambda d: write(d / "mid.csv", b"frame,point,x\n1,2\n"))
_synth_case("from-csv-five-points-a-frame", ["{src}", "too few"], source=lambda d: write(
    d / "mid.csv", b"frame,point,x,y\n" + b"".join(f"{f},{p},{'nan' if f == 1 else p},{f}\n".encode()
                                                   for f in range(4) for p in range(5))))


@case("synth", "kind-unknown")
def _(d):
    src = masks_folder(d / "m", [gallop_mask(f) for f in FRAMES])
    return Case(["synth", "dragon", "--from", str(src), "--out", str(d / "x.glb")], ["dragon"], absent=[d / "x.glb"])


# --- plan, demo, demo3d, eval -----------------------------------------------------------------------

def _dem(d: Path, holes=False) -> Path:
    rr, cc = np.mgrid[:40, :50]
    z = 20 * np.sin(rr / 7.0) + 10 * np.cos(cc / 9.0)
    if holes:
        z[10:14, 20:26] = np.nan
    path = d / "dem.npz"
    np.savez(path, elevation=z, dx=1e-4, dy=1e-4, xmin=0.0, ymin=0.004, ymax=0.0)  # ~11 m cells
    return path


def _plan_case(name, world, waypoints, words, *extra):
    @case("plan", name)
    def _(d):
        w = world(d)
        out = d / "plan.json"
        argv = ["plan", str(w), "--waypoints", waypoints, "--animal-length", "20", "--json", str(out), *extra]
        if str(w).endswith(".npz"):
            argv += ["--scale", "1"]
        return Case(argv, [x.format(world=w, d=d) for x in words], absent=[out])


_plan_case("dem-nan-holes", lambda d: _dem(d, holes=True), "30,30;400,300", ["{world}", "NaN"])
_plan_case("waypoints-off-terrain", _dem, "30,30;9000,300", ["--waypoints"])
_plan_case("waypoints-one", _dem, "30,30", ["--waypoints"])
_plan_case("waypoints-malformed", _dem, "30,x;40", ["--waypoints"])
_plan_case("waypoints-nan", _dem, "30,30;nan,300", ["--waypoints"])
_plan_case("npz-corrupt", lambda d: write(d / "dem.npz", b"PK\x03\x04 not a zip"), "30,30;400,300", ["{world}"])
_plan_case("npz-zero-byte", lambda d: write(d / "dem.npz", b""), "30,30;400,300", ["{world}"])
_plan_case("dem-lacks-keys", lambda d: (np.savez(d / "dem.npz", elevation=np.zeros((9, 9))), d / "dem.npz")[1],
           "1,1;5,5", ["{world}", "lacks"])
_plan_case("cloud-csv-nan", lambda d: write(d / "pts.csv", b"".join(
    f"{x},{'nan' if x == 3 else 1.0},{z}\n".encode() for x in range(10) for z in range(10))), "1,1;8,8", ["{world}"])
_plan_case("world-unknown", lambda d: "atlantis", "30,30;400,300", ["atlantis"])


@case("plan", "animal-length-negative")
def _(d):
    w = _dem(d)
    return Case(["plan", str(w), "--waypoints", "30,30;400,300", "--animal-length", "-1", "--json", str(d / "p.json")],
                ["--animal-length"], absent=[d / "p.json"])


@case("demo", "seconds-negative")
def _(d):
    return Case(["demo", "--seconds", "-1", "--out", str(d / "demo")], ["--seconds"], absent=[d / "demo"])


@case("demo", "out-is-a-file")
def _(d):
    blocker = write(d / "file", b"x")
    return Case(["demo", "--seconds", "1", "--out", str(blocker)], [str(blocker)], frozen=[d])


@case("demo3d", "seconds-zero")
def _(d):
    return Case(["demo3d", "--seconds", "0", "--out", str(d / "demo3d")], ["--seconds"], absent=[d / "demo3d"])


@case("demo3d", "out-is-a-file")
def _(d):
    blocker = write(d / "file", b"x")
    return Case(["demo3d", "--seconds", "1", "--out", str(blocker)], [str(blocker)], frozen=[d])


@case("eval", "order-no-cycle-json")
def _(d):
    src = masks_folder(d / "seq" / "masks", [gallop_mask(f) for f in FRAMES]).parent
    return Case(["eval", "order", str(src)], [f"{src}/cycle.json"], frozen=[src])


@case("eval", "wave-csv-malformed")
def _(d):
    src = write(d / "mid.csv", b"frame,point,x\n1,2\n")
    return Case(["eval", "wave", str(src)], [str(src)], frozen=[d])


# --- outputs that cannot be written ---------------------------------------------------------------

@case("skeleton", "json-is-a-folder")
def _(d):
    src = write(d / "mask.png", mask_png(gallop_mask()))
    (d / "adir").mkdir()
    return Case(["skeleton", str(src), "--json", str(d / "adir")], [str(d / "adir"), "folder"], frozen=[d])


@case("model3d", "out-in-a-folder-that-cannot-be-written")
def _(d):
    """/sys takes no new files, even from root (where a folder's mode would not stop a write)."""
    img = write(d / "pic.png", (PACKAGE_DATA / "frames" / "00000.png").read_bytes())
    src = write(d / "mask.png", mask_png(gallop_mask()))
    return Case(["model3d", str(img), "--mask", str(src), "--out", "/sys/zoopraxis-model.glb"],
                ["/sys/zoopraxis-model.glb"], frozen=[d])


@case("order", "plot-in-a-folder-that-cannot-be-written")
def _(d):
    src = masks_folder(d / "m", [gallop_mask(f) for f in FRAMES])
    return Case(["order", str(src), "--json", str(d / "motion.json"), "--plot", "/sys/zoopraxis-graph.png"],
                ["/sys/zoopraxis-graph.png"], frozen=[src], absent=[d / "motion.json"])


@case("render", "out-is-a-file")
def _(d):
    root = gallop_project(d)
    blocker = write(d / "file", b"x")
    return Case(["render", str(root), "--out", str(blocker)], [str(blocker)], frozen=[root])


@case("synth", "json-is-a-folder")
def _(d):
    src = masks_folder(d / "m", [gallop_mask(f) for f in FRAMES])
    (d / "adir").mkdir()
    return Case(["synth", "snake", "--from", str(src), "--out", str(d / "s.glb"), "--source-fps", "10", "--json",
                 str(d / "adir")],
                [str(d / "adir"), "--json", "folder"], absent=[d / "s.glb"])


@case("plan", "plot-under-a-file")
def _(d):
    w = _dem(d)
    blocker = write(d / "file", b"x")
    return Case(["plan", str(w), "--scale", "1", "--waypoints", "30,30;400,300", "--animal-length", "20", "--json",
                 str(d / "p.json"), "--plot", str(blocker / "p.png")], [str(blocker), "--plot"], absent=[d / "p.json"])


@case("refine", "json-under-a-file")
def _(d):
    root = gallop_project(d)
    blocker = write(d / "file", b"x")
    return Case(["refine", str(root), "--json", str(blocker / "r.json")], [str(blocker), "--json"], frozen=[root])


@case("extract", "sheet-is-a-folder")
def _(d):
    src = write(d / "pic.png", good("PNG"))
    (d / "adir").mkdir()
    return Case(["extract", str(src), "--box", "10,10,70,50", "--out", str(d / "o"), "--sheet", str(d / "adir")],
                [str(d / "adir"), "--sheet"], absent=[d / "o"])


# --- found by fuzzing the command line (tests/cli/test_fuzz_cli.py) ---------------------------------

_plan_case("crop-infinite", _dem, "30,30;400,300", ["--crop", "finite", "inf"], "--crop", "inf,0,10,10")


@case("eval", "order-frames-superscript-digit")
def _(d):
    src = masks_folder(d / "seq" / "masks", [gallop_mask(f) for f in FRAMES]).parent
    write(src / "cycle.json", b"{}")
    return Case(["eval", "order", str(src), "--frames", "\u00b2-3"], ["--frames", "\u00b2-3"], frozen=[src])


@case("order", "option-name-with-a-vertical-tab")
def _(d):
    src = masks_folder(d / "m", [gallop_mask(f) for f in FRAMES])
    return Case(["order", str(src), "--poi\x0bnts", "3"], ["--poi nts", "no such option"], frozen=[src])


@case("order", "option-name-with-an-escape-sequence")
def _(d):
    src = masks_folder(d / "m", [gallop_mask(f) for f in FRAMES])
    return Case(["order", str(src), "--points\x1b[2J", "3"], ["--points\\x1b[2J", "no such option"], frozen=[src])


@case("skeleton", "mask-name-with-an-escape-sequence")
def _(d):
    return Case(["skeleton", str(d / "m\x1b[31m.png"), "--json", str(d / "s.json")],
                [f"{d}/m\\x1b[31m.png", "no such file"], frozen=[d])


@case("studio", "host-not-an-address")
def _(d):
    root = gallop_project(d)
    return Case(["studio", str(root), "--no-browser", "--port", "0", "--host", "out.png"], ["--host", "'out.png'"],
                frozen=[root])


@case("studio", "host-not-an-address-with-create")
def _(d):
    src = write(d / "pic.png", good("PNG"))
    return Case(["studio", str(d / "new"), "--create", "--picture", str(src), "--no-browser", "--host", "out.png"],
                ["--host"], absent=[d / "new"])


@case("studio", "other-host-and-no-project")  # the warning of a non-loopback host came first: two lines
def _(d):
    return Case(["studio", str(d / "nowhere"), "--no-browser", "--port", "0", "--host", "0.0.0.0"],
                [str(d / "nowhere"), "not a zoopraxis project"], frozen=[d])


# --- batch, and the Dask options of render / animate / eval ----------------------------------

@case("batch", "workers-zero")
def _(d):
    root = gallop_project(d)
    return Case(["batch", str(root), "--workers", "0"], ["--workers", ">= 1"], frozen=[root])


@case("batch", "workers-and-scheduler")
def _(d):
    root = gallop_project(d)
    return Case(["batch", str(root), "--workers", "2", "--scheduler", "tcp://127.0.0.1:9"],
                ["--scheduler", "--workers", "give one of them"], frozen=[root])


@case("batch", "stage-unknown")
def _(d):
    root = gallop_project(d)
    return Case(["batch", str(root), "--stage", "paint"], ["--stage", "'paint'"], frozen=[root])


@case("batch", "format-unknown")
def _(d):
    root = gallop_project(d)
    return Case(["batch", str(root), "--format", "bmp"], ["--format", "'bmp'"], frozen=[root])


@case("batch", "project-given-twice")
def _(d):
    root = gallop_project(d)
    return Case(["batch", str(root), str(root.parent / ".." / root.parent.name / root.name)],
                [str(root), "given twice"], frozen=[root])


@case("render", "workers-far-too-many")
def _(d):
    root = gallop_project(d)
    return Case(["render", str(root), "--workers", "100000"], ["--workers", "100000"], frozen=[root])


@case("eval", "extract-workers-zero")
def _(d):
    src = d / "seq"
    write(src / "frames" / "00000.jpg", good("JPEG"))
    write(src / "masks" / "00000.png", mask_png(gallop_mask()[:60, :80]))
    return Case(["eval", "extract", str(src), "--workers", "0"], ["--workers"], frozen=[src])
