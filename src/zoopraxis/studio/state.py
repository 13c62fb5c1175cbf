"""The state the studio's routes share (:class:`Studio`): the project folder, its edit
history, the lock and the jobs, and what each route does to the folder (save, extract,
order, render, models, mask uploads); the overlay of a mask for the page
(:func:`overlay_png`). :mod:`zoopraxis.studio.app` maps the HTTP routes onto it.

Conventions: points ``(x, y)`` float64 pixels; masks and pictures indexed ``[row, col]``.
"""

from __future__ import annotations

import tempfile
import threading
import time
from pathlib import Path

import numpy as np

from zoopraxis.errors import ZoopraxisError
from zoopraxis.io import encode_png
from zoopraxis.project.folder import ProjectFolder
from zoopraxis.studio.checks import check_inside, check_points_inside, render_request
from zoopraxis.studio.history import History
from zoopraxis.studio.jobs import Jobs
from zoopraxis.studio.marks import edit_marks, outline_points
from zoopraxis.studio.models3d import list_models, make_model
from zoopraxis.studio.security import Refused
from zoopraxis.studio.uploads import about_upload, check_png

_EXTRACTING = frozenset({"box", "fg", "bg", "brush"})
#: How far outside its picture a trajectory may lead, as a share of the picture's size.
TRAJECTORY_MARGIN = 1.0


def _version(path: Path) -> str:
    try:
        return str(path.stat().st_mtime_ns)
    except FileNotFoundError:
        return "0"


class Studio:
    """The state the routes share: the project folder, its history, the lock, the jobs.

    Parameters
    ----------
    root : path-like
        The project folder (it must hold a ``project.json``).
    """

    def __init__(self, root):
        self.root = Path(root).resolve()
        ProjectFolder(self.root)  # refuse a broken project before serving
        self.lock = threading.Lock()
        self.jobs = Jobs(self.lock)
        with self.writing():  # what killed runs left goes; the history may take a step
            self.history = History(self.root)

    def writing(self):
        """Hold the project's lock file while writing (:mod:`zoopraxis.project.lock`), not
        while idle: a command may run while the studio is open, and waits or is refused only
        while the studio writes (and the studio answers 409 while a command writes)."""
        from zoopraxis.project.lock import writing

        return writing(self.root, "zoopraxis studio")

    def folder(self) -> ProjectFolder:
        """The project opened now (it may have been changed outside the studio)."""
        return ProjectFolder(self.root)

    # the state the page shows ------------------------------------------------------------
    def url(self, relative: str) -> str:
        return f"/api/files/{relative}?v={_version(self.root / relative)}"

    def state(self) -> dict:
        """``project.json`` as parsed, each snapshot's files, the outputs there are, the
        motion path and the history."""
        from zoopraxis.project.extract import extraction_settings
        from zoopraxis.project.fingerprints import up_to_date

        folder = self.folder()
        project = folder.project
        cache, settings = folder.read_extract_cache(), extraction_settings()
        snaps = []
        for s in project.snapshots:
            has = folder.has_mask(s.id)
            snaps.append({"id": s.id, "image": s.image, "box": None if s.box is None else list(s.box),
                          "fg": [[list(p) for p in line] for line in s.fg],
                          "bg": [[list(p) for p in line] for line in s.bg], "brush": s.brush,
                          "excluded": s.excluded, "one_animal": s.one_animal, "has_mask": has,
                          "fresh": bool(has and up_to_date(cache.get(s.id), folder, s, settings)),
                          "mask": self.url(s.mask) if has else None,
                          "overlay": f"/api/overlays/{s.id}.png?v={_version(folder.mask_file(s.id))}" if has else None,
                          "cutout": self.url(f"out/snapshots/{s.id}.png")
                          if (folder.cutouts_dir / f"{s.id}.png").is_file() else None})
        images = []
        for name in project.images:
            from PIL import Image

            try:
                with Image.open(folder.image_file(name)) as im:
                    width, height = im.size
            except OSError:
                width = height = None
            images.append({"name": name, "url": self.url(f"images/{name}"), "width": width, "height": height})
        out = self.root / "out"
        files = {name: self.url(f"out/{name}") for name in
                 ("motion.json", "graph.png", "animation.gif", "animation.mp4", "animation.webp", "animation.apng")
                 if (out / name).is_file()}
        try:
            motion = folder.read_motion()
        except ZoopraxisError:
            motion = None
        return {"name": self.root.name, "project": project.to_json(), "images": images, "snapshots": snaps,
                "files": files, "frames": self.frames(), "motion": None if motion is None else motion.to_json(),
                "history": self.history.to_json()}

    def frames(self) -> list[str]:
        """URLs of the rendered PNG frames (``out/frames/``), in order."""
        folder = self.root / "out" / "frames"
        return [self.url(f"out/frames/{p.name}") for p in sorted(folder.glob("frame-*.png"))] if folder.is_dir() else []

    # changes -----------------------------------------------------------------------------
    def save(self, folder: ProjectFolder, project) -> None:
        """Save ``project.json`` (atomic, validated) and record it in the history."""
        self.history.sync()
        folder.save(project)
        self.history.record()

    def extract(self, folder: ProjectFolder, project, sid: str) -> dict:
        """Extract snapshot ``sid`` of the unsaved ``project`` (its masks written first), then
        save the project; nothing is written when the extraction fails."""
        from zoopraxis.project.extract import extract_project

        t0 = time.perf_counter()
        folder.project = project  # extract from the edit; saved only once it succeeded
        result = extract_project(folder, only={sid}, force=True)
        seconds = time.perf_counter() - t0
        self.save(folder, project)
        r = result.done.get(sid)
        return {"id": sid, "seconds": round(seconds, 3), "pixels": None if r is None else int(r.mask.sum())}

    def apply(self, project, sid: str | None, changed) -> dict:
        folder = self.folder()
        entry = None if sid is None else project.snapshot(sid)
        if entry is not None and entry.box is not None and "box" in changed:
            check_inside(entry.box, folder.picture(entry.image).shape, name=f"body.box (snapshot {sid!r})")
        for kind in ("fg", "bg"):
            if entry is not None and kind in changed:
                for k, line in enumerate(getattr(entry, kind)):
                    check_points_inside(line, folder.picture(entry.image).shape, name=f"body.{kind}[{k}]")
        if entry is not None and entry.box is not None and not entry.excluded and _EXTRACTING & set(changed):
            extraction = self.extract(folder, project, sid)
        else:
            extraction = None
            self.save(folder, project)
        return {"extraction": extraction, **self.state()}

    def motion(self, project, sid: str) -> dict:
        """Save ``project`` with the edited motion of ``sid`` once its trajectory stays within
        :data:`TRAJECTORY_MARGIN` picture sizes of its picture."""
        folder = self.folder()
        m = project.animation.individuals.get(sid)
        if m is not None and m.trajectory is not None:
            check_points_inside(m.trajectory, folder.picture(project.snapshot(sid).image).shape,
                                name="body.trajectory", margin=TRAJECTORY_MARGIN)
        return self.apply(project, None, ())

    def marks(self, body) -> dict:
        """Save the refinement's marks (:func:`zoopraxis.studio.marks.edit_marks`)."""
        folder = self.folder()
        project = edit_marks(folder.project, body, lambda image: folder.picture(image).shape)
        return self.apply(project, None, ())

    def outline(self, sid: str) -> dict:
        """The outline points the refinement tracks on snapshot ``sid`` (from its mask)."""
        folder = self.folder()
        folder.snapshot(sid)
        xy = outline_points(folder.mask(sid), name=f"snapshot {sid!r}")
        return {"id": sid, "points": np.round(xy, 2).tolist()}

    def order(self) -> dict:
        """Order the project (:func:`zoopraxis.project.order.order_folder`), write
        ``out/motion.json`` and ``out/graph.png``."""
        from zoopraxis.io import atomic_write_bytes
        from zoopraxis.project.graph import record_graph
        from zoopraxis.project.order import order_folder, project_document
        from zoopraxis.viz import render_graph_png

        folder = self.folder()
        t0 = time.perf_counter()
        if len(folder.usable()) == 2:  # the only motion there is (project_motion): no graph
            from zoopraxis.project.order import project_motion

            motion = project_motion(folder)
            folder.write_motion(motion)
            (self.root / "out" / "graph.png").unlink(missing_ok=True)  # an earlier ordering's
            return {"cycle": motion.cycle, "order": list(motion.order), "outliers": [], "extremes": list(motion.extremes),
                    "converged": True, "energy": None, "graph": None, "trivial": True,
                    "seconds": round(time.perf_counter() - t0, 3)}
        result, masks = order_folder(folder)
        png = render_graph_png(result, masks)
        record_graph(folder, result)  # the distances, for a path override
        folder.write_motion(project_document(folder, result))
        atomic_write_bytes(self.root / "out" / "graph.png", png)
        e = result.energy
        return {"cycle": result.cycle, "order": list(result.order), "outliers": list(result.outliers),
                "extremes": list(result.extremes), "converged": bool(result.converged),
                "energy": {"total": e.total, "local": e.local, "uniformity": e.uniformity,
                           "distinction": e.distinction},
                "graph": self.url("out/graph.png"), "seconds": round(time.perf_counter() - t0, 3)}

    def render(self, body, progress) -> dict:
        """Every stage that is out of date, then the render in the asked formats; ``progress``
        (a job's) is told each stage's name and counts."""
        from zoopraxis.project.animate import STAGES, animate_project

        def staged(done, total, message=""):  # "order: 13 snapshot(s)" -> stage "order"
            stage, _, what = message.partition(": ")
            if stage in STAGES:
                progress(done, total, what, stage=stage)
            else:
                progress(done, total, message)

        formats, config = render_request(body)
        t0 = time.perf_counter()
        with self.writing():
            result = animate_project(self.folder(), formats, config=config, progress=staged)
        return {"ran": list(result.ran), "fresh": list(result.fresh),
                "files": [self.url(str(Path(p).resolve().relative_to(self.root)))
                          for p in result.files if Path(p).is_file()],
                "frames": self.frames(), "seconds": round(time.perf_counter() - t0, 3)}

    def models(self) -> dict:
        """The 3D models of the project (:func:`~zoopraxis.studio.models3d.list_models`), each
        with its URL."""
        return {"models": [{**m, "url": self.url(m["name"])} for m in list_models(self.root)]}

    def make_model(self, request, progress) -> dict:
        """A model of a snapshot (:func:`~zoopraxis.studio.models3d.make_model`), as a job."""
        t0 = time.perf_counter()
        with self.writing():
            path = make_model(self.folder(), request, lambda d, t, m="": progress(d, t, m, stage=request.kind))
        name = path.relative_to(self.root).as_posix()
        return {"name": name, "url": self.url(name), "seconds": round(time.perf_counter() - t0, 3)}

    def import_mask(self, sid: str, data: bytes) -> dict:
        """A mask PNG uploaded for snapshot ``sid`` (:func:`zoopraxis.project.import_masks.import_masks`)."""
        from zoopraxis.project.import_masks import import_masks

        folder = self.folder()
        what = f"the mask uploaded for snapshot {sid!r}"
        if sid not in {s.id for s in folder.project.snapshots}:
            raise Refused(404, f"{what}: no snapshot {sid!r} in the project")
        check_png(data, what)
        entry = folder.snapshot(sid)
        with tempfile.TemporaryDirectory(prefix="zoopraxis-upload-") as tmp:
            upload = Path(tmp) / f"{sid}.png"
            upload.write_bytes(data)
            self.history.sync()
            try:
                import_masks(folder, tmp, image=entry.image)
            except ZoopraxisError as exc:  # said about the upload, not the temporary file
                raise about_upload(exc, upload, what) from None
        self.history.sync()  # a snapshot given a box by the import is a step
        return self.state()


def overlay_png(mask: np.ndarray, *, rgb=(255, 40, 160), alpha: int = 110) -> bytes:
    """A mask as a translucent overlay: RGBA, ``rgb`` at ``alpha`` on the animal, clear
    elsewhere, with its outline opaque.

    Parameters
    ----------
    mask : (H, W) bool
        ``[row, col]``.
    rgb : (int, int, int), keyword-only
    alpha : int, keyword-only

    Returns
    -------
    bytes
        A PNG.
    """
    import cv2

    m = np.asarray(mask, bool)
    out = np.zeros((*m.shape, 4), np.uint8)
    out[m] = (*rgb, alpha)
    edge = m & ~cv2.erode(m.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    out[edge] = (*rgb, 255)
    return encode_png(out)
