"""The studio's web application: the page and its JSON API over one project folder.

Every route is a shell over :mod:`zoopraxis.project` (as the command line is): an edit is
validated against the project schema (:mod:`zoopraxis.studio.edits`), the project layer
computes what follows from it (a snapshot's extraction), and only then are the files written,
each atomically; ``project.json`` goes into the edit history
(:mod:`zoopraxis.studio.history`) for undo and redo. A refused request writes nothing. The
routes here parse and refuse; what they do to the folder is :class:`zoopraxis.studio.state.Studio`'s.

Routes (JSON unless said):

- ``GET /``, ``GET /static/<file>``: the page and its modules (``static/vendor/``: three.js);
- ``GET /api/project``: ``project.json`` as parsed, each snapshot with its files (mask,
  overlay, cut-out URLs; ``fresh``: its mask was made from its box and strokes as they are),
  the pictures and their sizes, the outputs there are, ``motion.json``, the PNG frames, the
  history;
- ``GET /api/models``: the project's GLB models (``out/**/*.glb``), each ``name``, ``url``,
  ``bytes``, for the 3D viewer; ``POST /api/models`` (``{"kind": "model3d" | "synth",
  "snapshot", "head", "seconds"}``): 202 and a job making ``out/<kind>/<id>.glb`` from a
  snapshot's mask (:mod:`zoopraxis.studio.models3d`);
- ``GET /api/files/<images|masks|out>/...``: a file of the project (path-checked);
  ``GET /api/overlays/<id>.png``: a mask as a translucent overlay;
- ``POST /api/snapshots`` (``{"image", "box", ...}``), ``PUT /api/snapshots/<id>`` (any of
  ``box``, ``fg``, ``bg``, ``brush``, ``excluded``, ``one_animal``), ``DELETE
  /api/snapshots/<id>``: a changed box or stroke is extracted at once; the answer has
  ``extraction`` (``id``, ``seconds``, ``pixels``) and the new state;
- ``PUT /api/snapshots/<id>/motion``: its trajectory, speed and the rest of
  ``animation.individuals.<id>``; ``PUT /api/settings``: ``cycle``, ``seed``, ``animation``;
- ``PUT /api/refine`` (any of ``stable_region``, ``appearance_regions``, ``auxiliary``:
  :func:`zoopraxis.studio.marks.edit_marks`); ``GET /api/outline/<id>``: the outline points
  the refinement tracks on a snapshot;
- ``PUT /api/upload/masks/<id>`` (a PNG body): a mask made elsewhere, imported (400 not a
  snapshot id, 404 no such snapshot, 413 over the upload limit, 415 not a PNG, 422 a PNG
  that is not a mask of the snapshot's picture: :mod:`zoopraxis.studio.uploads`);
- ``POST /api/extract`` (every changed snapshot), ``POST /api/propose`` (box proposals);
- ``POST /api/order``: ``order``, ``outliers``, ``extremes``, ``energy``, the graph's URL;
  ``POST /api/order/energy`` and ``PUT /api/order`` (``{"order", "cycle"}``): a path
  override's energy, and the override saved (:mod:`zoopraxis.studio.ordering`);
- ``POST /api/render`` (``{"formats": [gif, mp4, webp, apng, png], "fps", "seconds", ...}``):
  202 and a job; ``GET /api/jobs/<id>`` its state, ``GET /api/jobs/<id>/events`` its
  progress as Server-Sent Events (``stage``: extract, order, refine, render; ``done`` of
  ``total`` of it; ``message``);
- ``POST /api/undo``, ``POST /api/redo``.

Status codes: 400 a bad path or request, 403 a foreign Host or Origin or a path leaving the
project, 404 nothing there (a snapshot id not in the project, for every route that names one), 409 busy (a render is running), 413 a body over its limit, 415
not JSON, 422 a body the schema or the project layer refuses (``{"detail": "<one line>"}``
naming the key and the reason).

Boxes, strokes, regions and auxiliary contours must lie inside their picture (the page clamps
and clips what it draws); a trajectory may leave it by up to one picture size (an animal
walks out of the frame).

Conventions: boxes, strokes and trajectories are ``(x, y)`` pixels of the snapshot's source
picture (origin at the centre of the top-left pixel, y down).
"""

from __future__ import annotations

import asyncio
import json
import time
from pathlib import Path

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse, Response, StreamingResponse
from starlette.concurrency import run_in_threadpool

from zoopraxis.errors import ZoopraxisError
from zoopraxis.io import is_snapshot_id
from zoopraxis.project.lock import ProjectBusy
from zoopraxis.studio.checks import render_request
from zoopraxis.studio.edits import add_snapshot, edit_motion, edit_settings, edit_snapshot, remove_snapshot
from zoopraxis.studio.models3d import model_request
from zoopraxis.studio.security import Guard, Refused, own_hosts, project_path
from zoopraxis.studio.state import Studio, overlay_png

STATIC = Path(__file__).resolve().parent / "static"
_TYPES = {".png": "image/png", ".jpg": "image/jpeg", ".jpeg": "image/jpeg", ".webp": "image/webp",
          ".gif": "image/gif", ".mp4": "video/mp4", ".apng": "image/apng", ".json": "application/json",
          ".tif": "image/tiff", ".tiff": "image/tiff", ".glb": "model/gltf-binary", ".wrl": "model/vrml",
          ".js": "text/javascript", ".css": "text/css", ".html": "text/html; charset=utf-8"}


def static_file(name: str) -> Path | None:
    """The file of the page named ``name`` (``main.js``, ``vendor/three/three.module.js``), or
    None: a top-level file, or one under ``vendor/``, with no hidden, empty or ``..`` part and
    no symlink out of the page's folder (:func:`~zoopraxis.studio.security.project_path`).

    Parameters
    ----------
    name : str
        A POSIX path relative to the page's folder.
    """
    if "/" not in name:
        path = STATIC / name
        return path if name and not name.startswith(".") and "\\" not in name and path.is_file() else None
    if any(part.startswith(".") for part in name.split("/")):
        return None
    try:
        return project_path(STATIC, name, folders=("vendor",))
    except Refused:
        return None


def create_app(root, *, host: str = "127.0.0.1", port: int = 8765):
    """The studio's ASGI application over the project folder ``root``.

    Parameters
    ----------
    root : path-like
        A project folder.
    host, port : keyword-only
        The address it is served at: requests whose Host or Origin is not it are refused.

    Returns
    -------
    ASGI application
        FastAPI wrapped in :class:`~zoopraxis.studio.security.Guard`.

    Raises
    ------
    InputFileError
        No project there, or a broken ``project.json``.
    """
    studio = Studio(root)
    api = FastAPI(title="zoopraxis studio", docs_url=None, redoc_url=None, openapi_url=None)
    api.state.studio = studio

    def refusal(exc: Exception) -> JSONResponse:
        if isinstance(exc, Refused):
            return JSONResponse({"detail": exc.detail}, status_code=exc.status)
        return JSONResponse({"detail": " ".join(str(exc).split())}, status_code=422)

    async def run(fn, *args, lock: bool = True):
        """``fn(*args)`` in a worker thread (under the studio's lock when it changes the
        folder), errors as one-line answers."""

        def call():
            if not lock:
                return fn(*args)
            if not studio.lock.acquire(timeout=0.5):
                job = studio.jobs.running()
                raise Refused(409, f"busy: {job.id if job else 'another request'} is running; try again when it is done")
            try:
                with studio.writing():
                    return fn(*args)
            except ProjectBusy as exc:  # a command is writing the project
                raise Refused(409, " ".join(str(exc).split())) from None
            finally:
                studio.lock.release()

        try:
            result = await run_in_threadpool(call)
        except (Refused, ZoopraxisError) as exc:
            return refusal(exc)
        return result if isinstance(result, Response) else JSONResponse(result)

    async def body_of(request: Request):
        kind = request.headers.get("content-type", "").split(";")[0].strip().lower()
        if kind != "application/json":
            raise Refused(415, f"expected a JSON body (Content-Type: application/json), got {kind or 'none'!r}")
        raw = await request.body()
        try:
            return json.loads(raw or b"{}")
        except ValueError as exc:
            raise Refused(422, f"body: not valid JSON ({exc})") from None

    def check_sid(sid: str) -> str:
        if not is_snapshot_id(sid):
            raise Refused(400, f"{sid!r} is not a snapshot id")
        return sid

    def known_sid(sid: str) -> str:
        """``sid`` checked as an id and as one of the project's snapshots (404 otherwise)."""
        if check_sid(sid) not in {s.id for s in studio.folder().project.snapshots}:
            raise Refused(404, f"no snapshot {sid!r} in the project")
        return sid

    async def with_body(request: Request, fn, *, sid: str | None = None, lock: bool = True):
        """``fn(body)`` on the request's JSON body in a worker thread (:func:`run`), the
        snapshot id ``sid`` checked first; a refusal of either as its one-line answer."""
        try:
            if sid is not None:
                known_sid(sid)
            body = await body_of(request)
        except (Refused, ZoopraxisError) as exc:
            return refusal(exc)
        return await run(lambda: fn(body), lock=lock)

    def file_response(path: Path) -> Response:
        return Response(path.read_bytes(), media_type=_TYPES.get(path.suffix.lower(), "application/octet-stream"))

    # the page ------------------------------------------------------------------------------
    @api.get("/")
    async def page():
        return file_response(STATIC / "index.html")

    @api.get("/static/{name:path}")
    async def static(name: str):
        path = static_file(name)
        if path is None:
            return refusal(Refused(404, f"{name!r}: no such file of the page"))
        return file_response(path)

    # reading -------------------------------------------------------------------------------
    @api.get("/api/project")
    async def project():
        return await run(studio.state, lock=False)

    @api.get("/api/files/{relative:path}")
    async def files(relative: str):
        def read():
            return file_response(project_path(studio.root, relative))
        return await run(read, lock=False)

    @api.get("/api/models")
    async def models():
        return await run(studio.models, lock=False)

    @api.post("/api/models")
    async def model_make(request: Request):
        try:
            body = await body_of(request)
            asked = model_request(studio.folder(), body)  # refused now, not in the job
        except (Refused, ZoopraxisError) as exc:
            return refusal(exc)
        if studio.jobs.running() is not None:
            return refusal(Refused(409, f"busy: {studio.jobs.running().id} is running"))
        j = studio.jobs.start(asked.kind, lambda progress: studio.make_model(asked, progress))
        return JSONResponse({"job": j.id, "events": f"/api/jobs/{j.id}/events", "status": f"/api/jobs/{j.id}"},
                            status_code=202)

    @api.get("/api/overlays/{name}")
    async def overlay(name: str):
        def read():
            sid = check_sid(name.removesuffix(".png"))
            folder = studio.folder()
            folder.snapshot(sid)
            if not folder.has_mask(sid):
                raise Refused(404, f"snapshot {sid!r} has no mask yet")
            project_path(studio.root, f"masks/{sid}.png")  # no symlink out of the folder
            return Response(overlay_png(folder.mask(sid)), media_type="image/png")
        return await run(read, lock=False)

    @api.get("/api/jobs/{jid}")
    async def job(jid: str):
        j = studio.jobs.get(jid)
        return JSONResponse(j.to_json()) if j else refusal(Refused(404, f"no job {jid!r}"))

    @api.get("/api/jobs/{jid}/events")
    async def job_events(jid: str):
        j = studio.jobs.get(jid)
        if j is None:
            return refusal(Refused(404, f"no job {jid!r}"))

        async def stream():
            version, sent = -1, None
            while True:
                if version == sent:  # nothing new: a comment keeps the stream open
                    yield ": waiting\n\n"
                else:
                    yield f"data: {json.dumps(j.to_json())}\n\n"
                    sent = version
                if j.finished and version == sent:
                    return
                version = await run_in_threadpool(j.wait, version, 1.0)
                await asyncio.sleep(0.05)

        return StreamingResponse(stream(), media_type="text/event-stream")

    # changes -------------------------------------------------------------------------------
    @api.post("/api/snapshots")
    async def snapshot_add(request: Request):
        def go(body):
            project, sid = add_snapshot(studio.folder().project, body)
            return {"id": sid, **studio.apply(project, sid, body)}
        return await with_body(request, go)

    @api.put("/api/snapshots/{sid}")
    async def snapshot_edit(sid: str, request: Request):
        return await with_body(request, lambda body: studio.apply(edit_snapshot(studio.folder().project, sid, body),
                                                                  sid, body), sid=sid)

    @api.delete("/api/snapshots/{sid}")
    async def snapshot_remove(sid: str):
        return await run(lambda: studio.apply(remove_snapshot(studio.folder().project, known_sid(sid)), None, ()))

    @api.put("/api/snapshots/{sid}/motion")
    async def motion_edit(sid: str, request: Request):
        return await with_body(request, lambda body: studio.motion(edit_motion(studio.folder().project, sid, body), sid),
                               sid=sid)

    @api.put("/api/settings")
    async def settings_edit(request: Request):
        return await with_body(request, lambda body: studio.apply(edit_settings(studio.folder().project, body), None, ()))

    @api.put("/api/refine")
    async def marks_edit(request: Request):
        return await with_body(request, studio.marks)

    @api.get("/api/outline/{sid}")
    async def outline(sid: str):
        try:
            check_sid(sid)
        except Refused as exc:
            return refusal(exc)
        return await run(studio.outline, sid, lock=False)

    @api.put("/api/upload/masks/{sid}")
    async def mask_upload(sid: str, request: Request):
        try:
            check_sid(sid)
            if request.headers.get("content-type", "").split(";")[0].strip().lower() != "image/png":
                raise Refused(415, "expected a PNG body (Content-Type: image/png)")
        except Refused as exc:
            return refusal(exc)
        data = await request.body()
        return await run(studio.import_mask, sid, data)

    @api.post("/api/extract")
    async def extract_all():
        def go():
            from zoopraxis.project.extract import extract_project

            t0 = time.perf_counter()
            result = extract_project(studio.folder())
            return {"done": sorted(result.done), "skipped": list(result.skipped),
                    "seconds": round(time.perf_counter() - t0, 3), **studio.state()}
        return await run(go)

    @api.post("/api/propose")
    async def propose():
        def go():
            from zoopraxis.extract import ProposalConfig
            from zoopraxis.project.extract import extract_project

            t0 = time.perf_counter()
            studio.history.sync()
            result = extract_project(studio.folder(), propose=ProposalConfig())
            studio.history.sync()  # the proposals kept are one step
            p = result.proposals
            return {"added": [s.id for s in p.added], "rejected": list(result.rejected), "found": p.found,
                    "known": p.known, "seconds": round(time.perf_counter() - t0, 3), **studio.state()}
        return await run(go)

    @api.post("/api/order")
    async def order():
        return await run(studio.order)

    @api.post("/api/order/energy")
    async def order_energy(request: Request):
        from zoopraxis.studio.ordering import order_energy as energy

        return await with_body(request, lambda body: energy(studio.folder(), body), lock=False)

    @api.put("/api/order")
    async def order_save(request: Request):
        from zoopraxis.studio.ordering import save_order

        return await with_body(request, lambda body: {**save_order(studio.folder(), body), **studio.state()})

    @api.post("/api/render")
    async def render(request: Request):
        try:
            body = await body_of(request)
            render_request(body)  # refused now, not in the job
        except (Refused, ZoopraxisError) as exc:
            return refusal(exc)
        if studio.jobs.running() is not None:
            return refusal(Refused(409, f"busy: {studio.jobs.running().id} is running"))
        j = studio.jobs.start("render", lambda progress: studio.render(body, progress))
        return JSONResponse({"job": j.id, "events": f"/api/jobs/{j.id}/events", "status": f"/api/jobs/{j.id}"},
                            status_code=202)

    @api.post("/api/undo")
    async def undo():
        return await run(lambda: (studio.history.undo(), studio.state())[1])

    @api.post("/api/redo")
    async def redo():
        return await run(lambda: (studio.history.redo(), studio.state())[1])

    hosts = own_hosts(host, port)
    return Guard(api, hosts, upload_paths=("/api/upload/",))

