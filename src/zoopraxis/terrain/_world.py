"""The 3D world an animal moves in: terrain points, from a digital elevation model or any
point cloud.

Conventions: world metres, right-handed, +Y up (glTF's). Ground points are ``(X, Z)``. For a
map, +X is east and +Z is south (east x up = south in a right-handed frame), so a grid's row
index grows with Z and its column index with X: ``elevation[row, col]`` is the height at
``(X, Z) = origin + (col * dx, row * dz)``, and a plot with X to the right and Z down is
north-up.

Scale: the DEM cells are tens of metres (Jacksboro's 3 arc-seconds are about 74.5 m east-west
and 92.1 m north-south), the animals about a metre. A world is a *miniature* of the real
terrain: all three axes are multiplied by one factor ``scale`` (so every slope keeps its
real angle; :data:`DEFAULT_SCALE`, 1:250 for Jacksboro, gives cells of 0.30 m x 0.37 m, a
metre-long animal spans three cells). A crop (rows and columns of the file's grid) keeps
the world small, and ``spacing`` resamples the crop by a bicubic spline
(:class:`scipy.interpolate.RectBivariateSpline`, which passes through every sample) to the
chosen cell size in world metres, for finer worlds than the file.

Orientation of the Jacksboro file: its ``ymin`` (36.733 deg N) is above its ``ymax``
(36.446 deg N), and ``rows * dy`` equals ``ymin - ymax``: ``ymin`` is the latitude of row 0,
the northern edge, and the rows run south. This is how matplotlib's own hillshading example
shows it (``imshow`` puts row 0 at the top, ``LightSource`` azimuths are from north at the
top), and it is what the loader assumes: row 0 is north, Z = 0. The topobathy grid's
latitudes grow with the row (row 0 south); its rows are reversed so that row 0 is north too.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from zoopraxis.errors import ConfigError, InputFileError

#: Metres per degree of latitude, and of longitude at the equator (WGS 84, rounded).
M_PER_DEG_LAT = 110540.0
M_PER_DEG_LON = 111320.0
#: The miniature factor of each named DEM (world metres per real metre).
DEFAULT_SCALE = {"jacksboro": 1.0 / 250.0, "topobathy": 1.0 / 8000.0}
#: The named worlds.
NAMED = ("jacksboro", "topobathy")


@dataclass(frozen=True, eq=False)
class Grid:
    """A regular elevation grid in the world.

    Attributes
    ----------
    elevation : (rows, cols) float64
        Y of every cell, world metres; row 0 north (smallest Z), column 0 west (smallest X).
    spacing : (dx, dz) floats
        Cell size along X (columns) and Z (rows), world metres.
    origin : (X, Z) floats
        Ground point of cell ``[0, 0]``.
    """

    elevation: np.ndarray
    spacing: tuple[float, float]
    origin: tuple[float, float] = (0.0, 0.0)

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, cols)."""
        return tuple(self.elevation.shape)

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """``(X_min, X_max, Z_min, Z_max)`` of the cell centres."""
        r, c = self.shape
        x0, z0 = self.origin
        return (x0, x0 + (c - 1) * self.spacing[0], z0, z0 + (r - 1) * self.spacing[1])

    def points(self) -> np.ndarray:
        """``(rows * cols, 3)`` world points ``(X, Y, Z)``, row by row."""
        r, c = self.shape
        xs = self.origin[0] + np.arange(c) * self.spacing[0]
        zs = self.origin[1] + np.arange(r) * self.spacing[1]
        gx, gz = np.meshgrid(xs, zs)
        return np.column_stack([gx.ravel(), self.elevation.ravel(), gz.ravel()])

    def height_at(self, xz: np.ndarray) -> np.ndarray:
        """Bilinear height of the grid at ground points (clamped to the grid's edge).

        Parameters
        ----------
        xz : (..., 2) array_like
            Ground points ``(X, Z)``, world metres.

        Returns
        -------
        (...,) float64
            Y, world metres.
        """
        from scipy.ndimage import map_coordinates

        xz = np.asarray(xz, np.float64)
        col = (xz[..., 0] - self.origin[0]) / self.spacing[0]
        row = (xz[..., 1] - self.origin[1]) / self.spacing[1]
        rc = np.stack([row.ravel(), col.ravel()])
        return map_coordinates(self.elevation, rc, order=1, mode="nearest").reshape(xz.shape[:-1])


@dataclass(frozen=True, eq=False)
class World:
    """Terrain points the animal moves over.

    Attributes
    ----------
    points : (N, 3) float64
        ``(X, Y, Z)``, world metres, +Y up (module conventions).
    grid : Grid or None
        The regular grid the points came from (a DEM), None for a point cloud.
    name : str
        What the world was made from.
    info : dict
        JSON-ready facts: source, scale, crop, spacing.
    """

    points: np.ndarray
    grid: Grid | None = None
    name: str = "world"
    info: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        p = self.points
        if p.ndim != 2 or p.shape[1] != 3 or len(p) < 3:
            raise ConfigError(f"world: expected (N, 3) points with N >= 3, got shape {p.shape}")
        if not np.isfinite(p).all():
            raise ConfigError("world: points must be finite (no NaN or infinite coordinates)")

    @property
    def n_points(self) -> int:
        """N."""
        return int(len(self.points))

    def ground_spacing(self) -> float:
        """The typical distance between neighbouring ground points, metres (the grid's mean
        cell size, or for a cloud the median distance to the nearest other point)."""
        if self.grid is not None:
            return float(np.sqrt(self.grid.spacing[0] * self.grid.spacing[1]))
        from scipy.spatial import cKDTree

        xz = self.points[:, [0, 2]]
        d, _ = cKDTree(xz).query(xz, k=2)
        return float(np.median(d[:, 1]))

    def height_at(self, xz: np.ndarray) -> np.ndarray:
        """Terrain height at ground points: the grid's bilinear height, or for a cloud the
        height of the nearest point.

        Parameters
        ----------
        xz : (..., 2) array_like
            ``(X, Z)``, world metres.

        Returns
        -------
        (...,) float64
        """
        if self.grid is not None:
            return self.grid.height_at(xz)
        from scipy.spatial import cKDTree

        xz = np.asarray(xz, np.float64)
        _, i = cKDTree(self.points[:, [0, 2]]).query(xz.reshape(-1, 2))
        return self.points[i, 1].reshape(xz.shape[:-1])


def _crop(elev: np.ndarray, crop) -> tuple[np.ndarray, tuple[int, int]]:
    if crop is None:
        return elev, (0, 0)
    try:
        r0, r1, c0, c1 = (int(v) for v in crop)
    except (TypeError, ValueError):
        raise ConfigError(f"crop: expected (row0, row1, col0, col1), got {crop!r}") from None
    rows, cols = elev.shape
    if not (0 <= r0 < r1 <= rows and 0 <= c0 < c1 <= cols) or r1 - r0 < 4 or c1 - c0 < 4:
        raise ConfigError(f"crop: rows {r0}:{r1} and columns {c0}:{c1} must lie in the grid's {rows} x {cols} "
                          "cells, at least 4 of each")
    return elev[r0:r1, c0:c1], (r0, c0)


def resample(grid: Grid, spacing: float) -> Grid:
    """The grid resampled to square cells of ``spacing`` metres by a bicubic spline.

    Parameters
    ----------
    grid : Grid
        World metres (module conventions).
    spacing : float
        The new cell size, world metres (> 0).

    Returns
    -------
    Grid
        Same origin and extent (up to one cell short at the far edges); the spline
        (:class:`scipy.interpolate.RectBivariateSpline`, ``kx = ky = 3``, no smoothing)
        passes through every original sample.
    """
    from scipy.interpolate import RectBivariateSpline

    if not (np.isfinite(spacing) and spacing > 0):
        raise ConfigError(f"spacing: expected metres > 0, got {spacing!r}")
    r, c = grid.shape
    zs = np.arange(r) * grid.spacing[1]
    xs = np.arange(c) * grid.spacing[0]
    spline = RectBivariateSpline(zs, xs, grid.elevation, kx=3, ky=3, s=0)
    nz = int(np.floor(zs[-1] / spacing + 1e-9)) + 1
    nx = int(np.floor(xs[-1] / spacing + 1e-9)) + 1
    if nz * nx > 50_000_000:
        raise ConfigError(f"spacing: {spacing:g} m gives {nz} x {nx} cells; choose a larger spacing or a crop")
    elev = spline(np.arange(nz) * spacing, np.arange(nx) * spacing)
    return Grid(elevation=np.asarray(elev, np.float64), spacing=(float(spacing), float(spacing)), origin=grid.origin)


def world_from_grid(elevation, spacing, *, origin=(0.0, 0.0), name: str = "grid", info: dict | None = None) -> World:
    """A world of a regular elevation grid.

    Parameters
    ----------
    elevation : (rows, cols) array_like
        Heights, world metres; row 0 north (smallest Z).
    spacing : float or (dx, dz)
        Cell size along X (columns) and Z (rows), world metres.
    origin : (X, Z), keyword-only
        Ground point of cell ``[0, 0]``.
    name : str, keyword-only
    info : dict, keyword-only

    Returns
    -------
    World
        One point per cell (module conventions).
    """
    elev = np.asarray(elevation, np.float64)
    if elev.ndim != 2 or min(elev.shape) < 2:
        raise ConfigError(f"elevation: expected a (rows, cols) grid, got shape {elev.shape}")
    sp = np.broadcast_to(np.asarray(spacing, np.float64), (2,))
    if not (np.isfinite(sp).all() and (sp > 0).all()):
        raise ConfigError(f"spacing: expected metres > 0, got {spacing!r}")
    grid = Grid(elevation=elev, spacing=(float(sp[0]), float(sp[1])), origin=(float(origin[0]), float(origin[1])))
    return World(points=grid.points(), grid=grid, name=name, info=dict(info or {}))


def _jacksboro_file():
    from matplotlib import cbook

    return cbook.get_sample_data("jacksboro_fault_dem.npz", asfileobj=False)


def _read_npz(path) -> dict:
    try:
        with open(path, "rb") as fh:  # numpy leaves its own handle open when the archive is broken
            d = np.load(fh)
            if not hasattr(d, "files"):
                raise ValueError("an .npy array, not an .npz archive")
            with d:
                return {k: d[k] for k in d.files}
    except Exception as exc:  # noqa: BLE001  (an empty file, not a zip, a bad member: all unreadable)
        why = f"{exc.__class__.__name__}: {exc}" if str(exc) else exc.__class__.__name__
        raise InputFileError(f"{path}: cannot read the elevation model ({why})") from None


def load_dem(source: str | os.PathLike = "jacksboro", *, scale: float | None = None, crop=None,
             spacing: float | None = None) -> World:
    """A miniature world of a digital elevation model.

    Parameters
    ----------
    source : {"jacksboro", "topobathy"} or path-like
        ``"jacksboro"``: matplotlib's sample DEM of the Jacksboro fault (Tennessee), read with
        ``matplotlib.cbook.get_sample_data``; ``"topobathy"``: matplotlib's Salish Sea
        topography and bathymetry; or an ``.npz`` with ``elevation``, ``dx``, ``dy``,
        ``xmin``, ``ymin`` (degrees, Jacksboro's layout) or ``topo``, ``longitude``,
        ``latitude``.
    scale : float, keyword-only
        World metres per real metre, all three axes (slopes keep their angles). None:
        :data:`DEFAULT_SCALE` of the named DEM, 1:250 for a file.
    crop : (row0, row1, col0, col1), keyword-only
        Cells of the file's grid kept (row 0 north), before resampling.
    spacing : float, keyword-only
        Resample to square cells of this many world metres (bicubic spline); None: the
        file's cells (scaled).

    Returns
    -------
    World
        Cell ``[0, 0]`` of the crop at ``(X, Z) = (0, 0)``, X east, Z south, Y the scaled
        elevation above sea level (module conventions); ``info`` records the source, the
        real cell size, the scale, the crop and the spacing.
    """
    name = str(source)
    if name == "jacksboro":
        d = _read_npz(_jacksboro_file())
    elif name == "topobathy":
        from matplotlib import cbook

        d = _read_npz(cbook.get_sample_data("topobathy.npz", asfileobj=False))
    else:
        path = Path(source)
        if not path.is_file():
            raise InputFileError(f"{source}: no such file (expected jacksboro, topobathy, or a DEM/point file)")
        d = _read_npz(path)
    need = ("elevation", "dx", "dy", "ymin", "ymax") if "elevation" in d else ("topo", "longitude", "latitude")
    if ("elevation" in d or "topo" in d) and any(k not in d for k in need):
        raise InputFileError(f"{source}: the elevation grid lacks {', '.join(k for k in need if k not in d)} "
                             f"(expected keys {', '.join(need)})")
    if "elevation" in d:  # Jacksboro's layout: row 0 at latitude "ymin" (the northern edge)
        elev = np.asarray(d["elevation"], np.float64)
        lat = float(max(d["ymin"], d["ymax"])) - 0.5 * abs(float(d["ymin"]) - float(d["ymax"]))
        dx_m = float(d["dx"]) * M_PER_DEG_LON * np.cos(np.radians(lat))
        dz_m = float(d["dy"]) * M_PER_DEG_LAT
        if float(d["ymin"]) < float(d["ymax"]):  # a file that does run south to north
            elev = elev[::-1]
    elif "topo" in d:
        elev = np.asarray(d["topo"], np.float64)
        lat_v = np.asarray(d["latitude"], np.float64)
        lon_v = np.asarray(d["longitude"], np.float64)
        lat = float(lat_v.mean())
        dx_m = float(np.mean(np.diff(lon_v))) * M_PER_DEG_LON * np.cos(np.radians(lat))
        dz_m = abs(float(np.mean(np.diff(lat_v)))) * M_PER_DEG_LAT
        if lat_v[-1] > lat_v[0]:  # row 0 south: reverse so that row 0 is north
            elev = elev[::-1]
    else:
        raise InputFileError(f"{source}: expected an elevation grid (keys elevation, dx, dy, xmin, ymin or topo, "
                             f"longitude, latitude), got keys {sorted(d)}")
    k = DEFAULT_SCALE.get(name, 1.0 / 250.0) if scale is None else float(scale)
    if not (np.isfinite(k) and k > 0):
        raise ConfigError(f"scale: expected world metres per real metre > 0, got {scale!r}")
    elev, (r0, c0) = _crop(elev, crop)
    bad = int(np.size(elev) - np.count_nonzero(np.isfinite(elev)))
    if bad:
        raise InputFileError(f"{source}: the elevation grid has {bad} NaN or infinite cell(s) (holes); "
                             "fill them, or crop them away with --crop")
    grid = Grid(elevation=elev * k, spacing=(dx_m * k, dz_m * k))
    if spacing is not None:
        grid = resample(grid, float(spacing))
    info = {"source": name, "real_cell_m": [round(float(dx_m), 3), round(float(dz_m), 3)], "scale": k,
            "crop_rows_cols": None if crop is None else [int(v) for v in crop], "spacing_m": [float(v) for v in grid.spacing],
            "shape": list(grid.shape), "row0": "north", "axes": "X east, Y up, Z south (metres)"}
    return World(points=grid.points(), grid=grid, name=name, info=info)


def load_points(path: str | os.PathLike) -> World:
    """A world of a point cloud file.

    Parameters
    ----------
    path : path-like
        ``.npy`` of an (N, 3) array, or ``.csv`` / ``.xyz`` / ``.txt`` text with three numbers
        per line (commas or blanks; ``#`` comments and a header line are skipped).

    Returns
    -------
    World
        The points as ``(X, Y, Z)``, world metres, +Y up.
    """
    p = Path(path)
    if not p.is_file():
        raise InputFileError(f"{path}: no such file")
    try:
        if p.suffix.lower() == ".npy":
            a = np.load(p, allow_pickle=False)
        else:
            text = p.read_text(encoding="utf-8").replace(",", " ").splitlines()
            rows = []
            for line in text:
                line = line.split("#", 1)[0].strip()
                if not line:
                    continue
                try:
                    rows.append([float(v) for v in line.split()])
                except ValueError:
                    if rows:
                        raise
            a = np.array(rows, np.float64)
    except (OSError, ValueError) as exc:
        raise InputFileError(f"{path}: cannot read the points ({exc})") from None
    a = np.asarray(a, np.float64)
    if a.ndim != 2 or a.shape[1] != 3:
        raise InputFileError(f"{path}: expected N rows of X, Y, Z, got an array of shape {a.shape}")
    if not np.all(np.isfinite(a)):
        bad = int(np.count_nonzero(~np.isfinite(a).all(axis=1)))
        raise InputFileError(f"{path}: {bad} point(s) with a NaN or infinite coordinate")
    return World(points=a, name=p.name, info={"source": str(p), "n_points": int(len(a))})


def load_world(source: str | os.PathLike, **kw) -> World:
    """A world by name or file: ``"jacksboro"``, ``"topobathy"``, an ``.npz`` DEM
    (:func:`load_dem`, keyword options passed on) or a point cloud (:func:`load_points`).

    Parameters
    ----------
    source : str or path-like
    **kw
        ``scale``, ``crop``, ``spacing`` for a DEM.

    Returns
    -------
    World
    """
    if str(source) in NAMED or Path(source).suffix.lower() == ".npz":
        return load_dem(source, **kw)
    if any(v is not None for v in kw.values()):
        raise ConfigError(f"{source}: scale, crop and spacing apply to an elevation grid, not a point cloud")
    return load_points(source)
