"""The project folder as the stages of :mod:`zoopraxis.project` share it.

A :class:`ProjectFolder` is a project opened once: the validated ``project.json``, the paths
of the folder (DESIGN.md contract), its pictures and masks read at most once each and
checked (a mask has its picture's size and is not empty), the typed documents of ``out/``
(``motion.json``, ``refined.json``, ``extract.json``) validated on every read, and the
fingerprints of what each stage reads (:mod:`zoopraxis.project.fingerprints`). ``zoopraxis
animate`` passes one folder through extract, order, refine and render, so no file is read
twice; each command on its own opens one.

Conventions: pictures RGB float32 in [0, 1] indexed ``[row, col]``; masks ``bool`` of their
picture's size.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numpy as np

from zoopraxis.errors import InputFileError
from zoopraxis.io._masks import MIN_MASK_PIXELS
from zoopraxis.io import (MOTION_FILE, REFINED_DIR, REFINED_FILE, MotionFile, Project, RefinedFile, SnapshotEntry,
                          atomic_write_bytes, atomic_write_json, check_mask, load_project, read_json, read_mask,
                          read_motion, read_picture, read_refined, save_project, write_motion)

#: ``{snapshot id: key}`` of the masks in ``masks/`` (:mod:`zoopraxis.project.fingerprints`).
EXTRACT_CACHE = Path("out") / "extract.json"
#: The RGBA cut-outs of the masks.
CUTOUTS = Path("out") / "snapshots"


class ProjectFolder:
    """A project folder opened once.

    Parameters
    ----------
    root : path-like
        The folder holding ``project.json``.

    Attributes
    ----------
    project : Project
        The validated ``project.json``; :meth:`save` replaces it.

    Raises
    ------
    InputFileError
        No project there, or a ``project.json`` that is not valid.

    Examples
    --------
    >>> import tempfile
    >>> from zoopraxis.io import create_project
    >>> from zoopraxis.io import encode_png
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = (Path(d) / "a.png").write_bytes(encode_png(np.zeros((4, 6, 3), np.uint8)))
    ...     folder = ProjectFolder(create_project(Path(d) / "p", [Path(d) / "a.png"]).root)
    ...     folder.picture("a.png").shape
    (4, 6, 3)
    """

    def __init__(self, root: str | os.PathLike):
        self.project: Project = load_project(root)
        self._pictures: dict[str, np.ndarray] = {}
        self._digests: dict[str, str] = {}
        self._mask_bytes: dict[str, bytes] = {}
        self._masks: dict[str, np.ndarray] = {}

    @classmethod
    def of(cls, where: "str | os.PathLike | ProjectFolder") -> "ProjectFolder":
        """``where`` itself when it is an open folder, else the folder at that path opened.

        Parameters
        ----------
        where : path-like or ProjectFolder
        """
        return where if isinstance(where, ProjectFolder) else cls(where)

    def __repr__(self) -> str:
        return f"ProjectFolder({str(self.root)!r})"

    # paths -----------------------------------------------------------------------------
    @property
    def root(self) -> Path:
        return self.project.root

    @property
    def file(self) -> Path:
        """``project.json``."""
        return self.project.file

    @property
    def motion_file(self) -> Path:
        return self.root / MOTION_FILE

    @property
    def refined_dir(self) -> Path:
        return self.root / REFINED_DIR

    @property
    def refined_file(self) -> Path:
        return self.root / REFINED_FILE

    @property
    def cutouts_dir(self) -> Path:
        return self.root / CUTOUTS

    def image_file(self, image: str) -> Path:
        """A picture's file in ``images/``.

        Parameters
        ----------
        image : str
            Its name, as ``project.json`` has it.
        """
        return self._inside(self.root / "images" / image)

    def mask_file(self, sid: str) -> Path:
        """A snapshot's mask file in ``masks/`` (it may not exist yet).

        Parameters
        ----------
        sid : str
            The snapshot's id.
        """
        return self._inside(self.root / "masks" / f"{sid}.png")

    def _inside(self, path: Path) -> Path:
        """``path``, refused when it is a link that leads outside the project folder (a project
        holds its own files: copying or archiving it must not lose them or reach elsewhere)."""
        if os.path.lexists(path):
            real, root = Path(os.path.realpath(path)), Path(os.path.realpath(self.root))
            if root not in real.parents:
                raise InputFileError(f"{path}: a link that leads outside the project folder (to {real}); "
                                     "copy the file into the project instead")
        return path

    # project.json ----------------------------------------------------------------------
    def save(self, project: Project) -> None:
        """Validate and write ``project.json`` atomically, and take ``project`` as this folder's.

        Parameters
        ----------
        project : Project
            This folder's project, changed (``project.root`` is this folder).
        """
        if Path(project.root) != self.root:
            raise ValueError(f"{project.root} is another project than {self.root}")
        save_project(project)
        self.project = project

    def snapshot(self, sid: str) -> SnapshotEntry:
        """The snapshot ``sid`` of ``project.json`` (:meth:`Project.snapshot`).

        Parameters
        ----------
        sid : str
        """
        return self.project.snapshot(sid)

    def usable(self) -> list[str]:
        """The ids of the snapshots that take part (not excluded), in the project's order."""
        return [s.id for s in self.project.snapshots if not s.excluded]

    # pictures --------------------------------------------------------------------------
    def picture(self, image: str) -> np.ndarray:
        """A picture of ``images/``, RGB float32 in [0, 1] ``[row, col]``, read once.

        Parameters
        ----------
        image : str
            Its name, as ``project.json`` has it.

        Raises
        ------
        InputFileError
            The picture is missing or unreadable.
        """
        if image not in self._pictures:
            self._pictures[image] = read_picture(self.image_file(image)).rgb
        return self._pictures[image]

    def picture_digest(self, image: str) -> str:
        """SHA-256 of a picture's bytes (hex), or ``"missing"``: its identity in fingerprints,
        so that copying a project keeps what it made and a changed picture does not.

        Parameters
        ----------
        image : str
        """
        if image not in self._digests:
            path = self.image_file(image)
            self._digests[image] = hashlib.sha256(path.read_bytes()).hexdigest() if path.is_file() else "missing"
        return self._digests[image]

    # masks -----------------------------------------------------------------------------
    def has_mask(self, sid: str) -> bool:
        """Whether snapshot ``sid`` has a mask file (or one was written through this folder).

        Parameters
        ----------
        sid : str
        """
        return sid in self._mask_bytes or self.mask_file(sid).is_file()

    def mask_bytes(self, sid: str) -> bytes | None:
        """The bytes of a snapshot's mask file, read once; None when it has none.

        Parameters
        ----------
        sid : str
        """
        if sid not in self._mask_bytes:
            try:
                self._mask_bytes[sid] = self.mask_file(sid).read_bytes()
            except FileNotFoundError:
                return None
        return self._mask_bytes[sid]

    def mask(self, sid: str, *, missing: type[Exception] = InputFileError) -> np.ndarray:
        """A snapshot's mask, ``bool`` ``[row, col]``, read once and checked against its picture.

        Parameters
        ----------
        sid : str
            The snapshot.
        missing : exception class, keyword-only
            Raised when the snapshot has no mask yet.

        Raises
        ------
        InputFileError
            No mask (or ``missing``), or a mask that cannot be read.
        MaskError
            A mask that is empty or not of its picture's size.
        """
        if sid not in self._masks:
            entry = self.snapshot(sid)
            data = self.mask_bytes(sid)
            if data is None:
                raise missing(f"{self.file}: snapshot {sid!r} has no mask ({entry.mask} is missing); "
                              "extract it or mark it excluded")
            path = self.mask_file(sid)
            mask = read_mask(path, data=data)
            self._masks[sid] = check_mask(mask, self.picture(entry.image).shape, name=f"{path} (snapshot {sid!r})",
                                          picture=entry.image, least=MIN_MASK_PIXELS, full=False)
        return self._masks[sid]

    def write_files(self, files: dict[Path, bytes], *, masks: dict[str, np.ndarray] | None = None) -> None:
        """Write encoded files atomically (every file is encoded before the first is written),
        and take ``masks`` as the snapshots' masks from now on.

        Parameters
        ----------
        files : dict
            ``{path: bytes}``, already encoded.
        masks : dict, optional, keyword-only
            ``{id: (H, W) bool}`` of the masks among ``files`` (at :meth:`mask_file`).
        """
        for path, data in files.items():
            atomic_write_bytes(path, data)
        for sid, mask in (masks or {}).items():
            self._masks[sid] = np.asarray(mask, bool)
            self._mask_bytes[sid] = files[self.mask_file(sid)]

    # documents of out/ -----------------------------------------------------------------
    def read_motion(self) -> MotionFile | None:
        """``out/motion.json``, validated; None when there is none (:func:`zoopraxis.io.read_motion`)."""
        return read_motion(self.motion_file) if self.motion_file.is_file() else None

    def write_motion(self, motion: MotionFile) -> Path:
        """Write ``out/motion.json`` atomically (validated; :func:`zoopraxis.io.write_motion`).

        Parameters
        ----------
        motion : MotionFile
        """
        return write_motion(self.motion_file, motion)

    def read_refined(self) -> RefinedFile | None:
        """``out/refined/refined.json``, validated; None when there is none."""
        return read_refined(self.refined_file) if self.refined_file.is_file() else None

    def read_extract_cache(self) -> dict[str, str]:
        """``out/extract.json``'s keys; empty when it is missing or not a JSON object of
        strings (it is a cache: nothing is then known to be up to date)."""
        try:
            doc = read_json(self.root / EXTRACT_CACHE)
        except InputFileError:
            return {}
        if not isinstance(doc, dict):
            return {}
        return {k: v for k, v in doc.items() if isinstance(k, str) and isinstance(v, str)}

    def write_extract_cache(self, keys: dict[str, str]) -> Path:
        """Write ``out/extract.json`` atomically (sorted, so the same project gives the same bytes).

        Parameters
        ----------
        keys : dict
            ``{snapshot id: key}`` (:mod:`zoopraxis.project.fingerprints`).
        """
        return atomic_write_json(self.root / EXTRACT_CACHE, {k: keys[k] for k in sorted(keys)})
