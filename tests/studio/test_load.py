"""A bounded loopback load test of the studio (issue 17): the real server (uvicorn on
127.0.0.1, a free port, its own process) over a small project with rendered frames and
masks; bursts of 500 concurrent requests of what the page's preview asks for (``/api/project``,
the PNG frames, the mask overlays) from a local asynchronous client. Every answer is 200 and
right (the frames byte for byte, the overlays PNGs of the picture's size, the state with
every snapshot), each burst within a stated time, and the server's memory bounded: its
resident set grows by less than a stated amount over the bursts, and no more from the second
to the third (no leak).

The frames are written where a render writes them (``out/frames/frame-NNNN.png``): what is
measured is the serving, not the render.
"""

from __future__ import annotations

import asyncio
import io
import os
import subprocess
import sys
import time
from pathlib import Path

import httpx2 as httpx
import numpy as np
import pytest
from PIL import Image

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bad_inputs"))
from cases import PACKAGE_DATA, gallop_project, png_bytes, write  # noqa: E402

from zoopraxis.studio.server import free_port  # noqa: E402

CONCURRENT = 500
BURST_SECONDS = 60.0  # one burst of 500 on a shared 2-core machine (about 5 s alone)
GROWTH_MB = 200.0  # the server's resident set over its size before the first burst
LEAK_MB = 30.0  # from the end of the second burst to the end of the third
FRAMES = 24
SERVER = """
import sys, uvicorn
from zoopraxis.studio import create_app
root, port = sys.argv[1], int(sys.argv[2])
uvicorn.run(create_app(root, port=port), host="127.0.0.1", port=port, log_level="warning", lifespan="off")
"""


def rss_mb(pid: int) -> tuple[float, float]:
    """(resident set, its peak) of process ``pid`` in MB, from /proc."""
    fields = dict(line.split(":", 1) for line in Path(f"/proc/{pid}/status").read_text().splitlines() if ":" in line)
    return tuple(int(fields[k].split()[0]) / 1024 for k in ("VmRSS", "VmHWM"))


@pytest.fixture
def served(tmp_path):
    """The studio in its own process over a four-snapshot project with 24 rendered frames."""
    if not Path("/proc/self/status").is_file():
        pytest.skip("no /proc here to read the server's memory from")
    root = gallop_project(tmp_path)
    plates = [np.array(Image.open(p).convert("RGB")) for p in sorted((PACKAGE_DATA / "frames").glob("*.png"))]
    for k in range(FRAMES):
        write(root / "out" / "frames" / f"frame-{k:04d}.png", png_bytes(plates[k % len(plates)]))
    port = free_port()
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
    proc = subprocess.Popen([sys.executable, "-c", SERVER, str(root), str(port)], env=env)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                if httpx.get(url + "/api/project", timeout=5).status_code == 200:
                    break
            except httpx.TransportError:
                pass
            assert proc.poll() is None, "the server stopped"
            assert time.monotonic() < deadline, "the server did not start in 60 s"
            time.sleep(0.2)
        yield root, url, proc.pid
    finally:
        proc.terminate()
        proc.wait(timeout=20)


async def burst(url: str, paths: list[str]) -> list[tuple[str, int, bytes]]:
    limits = httpx.Limits(max_connections=CONCURRENT, max_keepalive_connections=CONCURRENT)
    async with httpx.AsyncClient(base_url=url, limits=limits, timeout=BURST_SECONDS) as client:
        async def one(path):
            r = await client.get(path)
            return path, r.status_code, r.content
        return await asyncio.gather(*(one(p) for p in paths))


def test_500_concurrent_preview_requests(served):
    root, url, pid = served
    state = httpx.get(url + "/api/project").json()
    frames = state["frames"]
    overlays = [s["overlay"] for s in state["snapshots"]]
    assert len(frames) == FRAMES and len(overlays) == 4 and all(overlays)
    # what the preview asks for: the state now and then, the frames as they play, the overlays
    paths = [(["/api/project"] + frames + overlays)[k % (1 + FRAMES + 4)] for k in range(CONCURRENT)]
    expected = {f: (root / f.split("?")[0].removeprefix("/api/files/")).read_bytes() for f in frames}
    rss0, _ = rss_mb(pid)
    figures = []
    for round_ in range(3):
        t0 = time.perf_counter()
        answers = asyncio.run(burst(url, paths))
        seconds = time.perf_counter() - t0
        rss, peak = rss_mb(pid)
        figures.append((seconds, rss, peak))
        bad = [(p, code) for p, code, _ in answers if code != 200]
        assert not bad, bad[:5]
        for path, _, body in answers:
            if path in expected:
                assert body == expected[path], path
            elif path.startswith("/api/overlays/"):
                with Image.open(io.BytesIO(body)) as im:
                    assert im.size == (400, 300) and im.mode == "RGBA", path
            else:
                assert body.startswith(b"{") and b'"snapshots"' in body
        assert seconds < BURST_SECONDS, f"burst {round_ + 1}: {seconds:.1f} s"
    print(f"\nload: {CONCURRENT} concurrent requests x 3 bursts; server RSS {rss0:.0f} MB before, "
          + "; ".join(f"burst {k + 1}: {s:.1f} s, RSS {r:.0f} MB (peak {p:.0f})" for k, (s, r, p) in enumerate(figures)))
    assert max(p for _, _, p in figures) - rss0 < GROWTH_MB, figures
    assert figures[2][1] - figures[1][1] < LEAK_MB, figures
