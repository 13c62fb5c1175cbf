"""The studio's uploads (issue 17: every refusal extended to uploads, by size, type and
name): ``PUT /api/upload/masks/<id>`` refuses a body over its limit (declared, undeclared,
chunked, lying about its length), a body that is not a PNG whatever its Content-Type, a PNG
that is no mask of the snapshot's picture (a bomb, truncated, another size, empty), and a
name that is no snapshot id or no snapshot of the project; each with its status and a
one-line detail, and nothing written (the folder hashed). Masks that are odd but valid go in."""

from __future__ import annotations

import asyncio
import io
import json
import sys
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient
from PIL import Image

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bad_inputs"))
from cases import bomb, tree_hash  # noqa: E402

from zoopraxis.io import atomic_write_json, create_project, encode_png, read_mask  # noqa: E402
from zoopraxis.studio import create_app  # noqa: E402
from zoopraxis.studio.security import UPLOAD_LIMIT, Guard  # noqa: E402
from zoopraxis.studio.uploads import what_it_is  # noqa: E402

GALLOP = Path(__file__).resolve().parents[2] / "src" / "zoopraxis" / "data" / "horse_gallop"
MASK = read_mask(GALLOP / "masks" / "00000.png")  # 400x300, plate 0's horse
URL = "http://127.0.0.1:8765"


def encoded(a: np.ndarray, fmt: str, **kw) -> bytes:
    buf = io.BytesIO()
    Image.fromarray(a).save(buf, format=fmt, **kw)
    return buf.getvalue()


@pytest.fixture
def project(tmp_path) -> Path:
    """One plate, one snapshot ``a`` with a box and no mask yet (nothing extracted)."""
    root = create_project(tmp_path / "one", [GALLOP / "frames" / "00000.png"]).root
    doc = json.loads((root / "project.json").read_text())
    doc["snapshots"] = [{"id": "a", "image": "00000.png", "box": [10.0, 10.0, 300.0, 250.0]}]
    atomic_write_json(root / "project.json", doc)
    return root


def client(root: Path) -> TestClient:
    return TestClient(create_app(root, port=8765), base_url=URL, raise_server_exceptions=False)


def refused(r, status: int, *words: str) -> str:
    assert r.status_code == status, (r.status_code, r.text)
    detail = r.json()["detail"]
    assert isinstance(detail, str) and detail and "\n" not in detail, detail
    for w in words:
        assert w in detail, (w, detail)
    assert "zoopraxis-upload-" not in detail, detail  # the temporary file is not the user's name for it
    return detail


L = (MASK.astype(np.uint8) * 255)
BODIES = {  # name -> (body, status, words)
    "jpeg": (encoded(L, "JPEG"), 415, ["not a PNG", "a JPEG", "snapshot 'a'"]),
    "gif": (encoded(L, "GIF"), 415, ["not a PNG", "a GIF"]),
    "webp": (encoded(L, "WEBP"), 415, ["not a PNG", "a WebP"]),
    "tiff": (encoded(L, "TIFF"), 415, ["not a PNG", "a TIFF"]),
    "text": (b"a mask, honestly\n", 415, ["not a PNG", "text"]),
    "empty": (b"", 415, ["not a PNG", "empty"]),
    "png-truncated": (encode_png(MASK)[:300], 422, ["snapshot 'a'", "not a readable image"]),
    "png-signature-only": (b"\x89PNG\r\n\x1a\n", 422, ["snapshot 'a'"]),
    "png-other-size": (encode_png(MASK[:100, :200]), 422, ["snapshot 'a'", "200x100", "400x300"]),
    "png-empty-mask": (encode_png(np.zeros_like(MASK)), 422, ["snapshot 'a'", "empty"]),
}


@pytest.mark.parametrize("name", sorted(BODIES))
def test_a_body_that_is_no_mask_of_the_picture_is_refused(project, name):
    data, status, words = BODIES[name]
    c = client(project)  # opening the studio starts its history
    before = tree_hash(project)
    refused(c.put("/api/upload/masks/a", content=data, headers={"content-type": "image/png"}),
            status, *words)
    assert tree_hash(project) == before


def test_a_png_bomb_is_refused_before_it_is_decoded(project, tmp_path):
    data = bomb(tmp_path / "bomb.png").read_bytes()  # 8000 x 8000, a few kB
    assert len(data) < 1 << 20
    c = client(project)
    before = tree_hash(project)
    refused(c.put("/api/upload/masks/a", content=data, headers={"content-type": "image/png"}),
            422, "snapshot 'a'", "64000000 pixels", "decompression bomb")
    assert tree_hash(project) == before


NAMES = {  # the id in the URL -> (status, words)
    "%2E%2E": (400, ["'..' is not a snapshot id"]), "a%00b": (400, ["not a snapshot id"]),
    "a%0Ab": (400, ["not a snapshot id"]), "%C3%A9cran": (400, ["not a snapshot id"]),
    ".hidden": (400, ["not a snapshot id"]), "a%2F..%2Fb": (404, []), "..%2F..%2Fetc%2Fpasswd": (404, []),
    "x" * 65: (400, ["not a snapshot id"]), "x" * 4000: (400, ["not a snapshot id"]),
    "nobody": (404, ["no snapshot 'nobody'"]), "a.png": (404, ["no snapshot 'a.png'"]),
}


@pytest.mark.parametrize("sid", sorted(NAMES), ids=lambda s: s[:20])
def test_a_name_that_is_no_snapshot_is_refused(project, sid):
    status, words = NAMES[sid]
    c = client(project)
    before = tree_hash(project)
    refused(c.put(f"/api/upload/masks/{sid}", content=encode_png(MASK),
                                headers={"content-type": "image/png"}), status, *words)
    assert tree_hash(project) == before


def test_a_wrong_content_type_is_refused_415(project):
    c = client(project)
    before = tree_hash(project)
    for kind in ("text/plain", "image/jpeg", "application/octet-stream", "multipart/form-data; boundary=x"):
        refused(c.put("/api/upload/masks/a", content=encode_png(MASK), headers={"content-type": kind}), 415, "PNG")
    assert tree_hash(project) == before


def test_oversized_uploads_are_refused_413(project):
    c = client(project)
    before = tree_hash(project)
    declared = b"\x89PNG\r\n\x1a\n" + bytes(UPLOAD_LIMIT)
    refused(c.put("/api/upload/masks/a", content=declared, headers={"content-type": "image/png"}), 413, "at most")
    chunked = (bytes(1 << 20) for _ in range(UPLOAD_LIMIT // (1 << 20) + 2))  # no Content-Length
    refused(c.put("/api/upload/masks/a", content=chunked, headers={"content-type": "image/png"}), 413)
    assert tree_hash(project) == before


def _through_guard(headers: dict, chunks: list[bytes], limit: int = 1000) -> tuple[int, dict, bool]:
    """A request straight through the Guard (no client to fix its headers): (status, JSON
    answer, whether the application was reached)."""
    reached = []

    async def app(scope, receive, send):
        reached.append(await receive())
        await send({"type": "http.response.start", "status": 200, "headers": []})
        await send({"type": "http.response.body", "body": b"{}"})

    guard = Guard(app, ["127.0.0.1:8765"], upload_paths=("/api/upload/",), upload_limit=limit)
    scope = {"type": "http", "method": "PUT", "path": "/api/upload/masks/a",
             "headers": [(k.encode(), v.encode("utf-8")) for k, v in {"host": "127.0.0.1:8765", **headers}.items()]}
    queue = [{"type": "http.request", "body": c, "more_body": i + 1 < len(chunks)} for i, c in enumerate(chunks)]
    sent = []

    async def receive():
        return queue.pop(0) if queue else {"type": "http.disconnect"}

    async def send(message):
        sent.append(message)

    asyncio.run(guard(scope, receive, send))
    body = b"".join(m.get("body", b"") for m in sent if m["type"] == "http.response.body")
    return sent[0]["status"], json.loads(body), bool(reached)


def test_the_guard_counts_the_body_not_what_it_declares():
    # a Content-Length under the limit with a body over it, in chunks: refused as it streams in
    status, answer, reached = _through_guard({"content-length": "10"}, [bytes(600), bytes(600)])
    assert (status, reached) == (413, False) and "over 1000 bytes" in answer["detail"]
    status, answer, reached = _through_guard({"content-length": "5000"}, [bytes(10)])
    assert (status, reached) == (413, False) and "5000 bytes" in answer["detail"]
    for length in ("\u00b2", "\u0663", "-1", "1e3", " 10", ""):  # a superscript or Arabic digit is a digit int() refuses
        status, answer, reached = _through_guard({"content-length": length}, [bytes(10)])
        assert (status, reached) == (400, False) and "Content-Length" in answer["detail"], (length, answer)
    status, answer, reached = _through_guard({"content-length": "1000"}, [bytes(500), bytes(500)])
    assert (status, reached) == (200, True)


@pytest.mark.parametrize("fmt", ["L", "1", "RGB", "RGBA", "P", "I;16"])
def test_odd_but_valid_masks_go_in(project, fmt):
    """Any PNG a paint program writes: 8-bit, 1-bit, RGB, RGBA (alpha), palette, 16-bit."""
    if fmt == "RGBA":
        img = Image.fromarray(np.dstack([np.zeros((*MASK.shape, 3), np.uint8), L]), "RGBA")
    elif fmt == "I;16":
        img = Image.fromarray(MASK.astype(np.uint16) * 65535)
    else:
        img = Image.fromarray(L).convert(fmt)
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    r = client(project).put("/api/upload/masks/a", content=buf.getvalue(), headers={"content-type": "image/png"})
    assert r.status_code == 200, r.text
    assert np.array_equal(read_mask(project / "masks" / "a.png"), MASK)


def test_what_an_upload_looks_like():
    assert [what_it_is(b) for b in (b"", b"GIF89a..", b"RIFF\0\0\0\0WEBPVP8", b"\xff\xd8\xff\xdb", b"\x00\xff\xfe\x80")] \
        == ["empty", "a GIF", "a WebP", "a JPEG", "starts b'\\x00\\xff\\xfe\\x80'"]
