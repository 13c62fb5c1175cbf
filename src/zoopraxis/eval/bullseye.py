"""MPEG-7 CE-Shape-1 "bullseye" retrieval test of the shape-context distance.

Every shape of ``<root>/shapes/<class>-<k>.gif`` is a query; its score is how many of its own
class's shapes (itself included) are among its ``2 * class size`` nearest neighbours (40 for
the 20-shape classes of MPEG-7), and the bullseye score is the total over all queries divided
by the sum of the class sizes (``1400 * 20``). Ties are broken by shape index (sorted class
name, then the integer index ``k``).

Conventions: masks are ``bool`` arrays indexed ``[row, col]``, ``True`` on the shape; contours
are ``(x, y)`` float64 pixels.
"""

from __future__ import annotations

import os
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from zoopraxis.errors import ConfigError, InputFileError
from zoopraxis.io import read_mask
from zoopraxis.progress import Progress, notify
from zoopraxis.shape import (
    DEFAULT_TRIM,
    Descriptor,
    ShapeContextConfig,
    build_shape,
    correspondences,
    describe,
    distance_matrix,
    mask_contour,
)

__all__ = ["PUBLISHED_BELONGIE_2002", "bullseye_hits", "evaluate_bullseye", "format_bullseye"]

#: Bullseye score of Belongie, Malik and Puzicha (2002) on MPEG-7 CE-Shape-1 part B.
PUBLISHED_BELONGIE_2002 = 0.7651

#: Outline points per shape.
N_POINTS = 100

#: Pixels of background added around every mask (many MPEG-7 shapes fill their picture).
_PAD = 3

#: The Eq. 1 variants scored: (key, metric, trim): our default and the paper's plain form.
VARIANTS = (("eq1_default", "hellinger", DEFAULT_TRIM), ("eq1_paper", "euclidean", 0.0))

_LABELS = {
    "eq1_default": f"Eq. 1, Hellinger, trim {DEFAULT_TRIM} (default)",
    "eq1_default_rotation_invariant": f"Eq. 1, Hellinger, trim {DEFAULT_TRIM}, rotation invariant",
    "eq1_paper": "Eq. 1, Euclidean, plain mean (paper)",
    "eq1_paper_rotation_invariant": "Eq. 1, Euclidean, plain mean, rotation invariant",
    "one_to_one_chi2": "one-to-one, chi-squared",
}
_PUBLISHED_LABEL = "Belongie et al. 2002 (shape context + TPS + appearance)"


def _list_shapes(root: Path) -> list[tuple[str, int, Path]]:
    """``(class, index, path)`` of every shape, sorted by class name, then index."""
    folder = root / "shapes"
    if not folder.is_dir():
        raise InputFileError(
            f"{root}: expected the MPEG-7 folder holding shapes/<class>-<k>.gif, "
            f"but {folder} is not a folder"
        )
    items = []
    for path in folder.iterdir():
        if path.suffix.lower() != ".gif" or path.name.startswith("."):
            continue
        cls, sep, idx = path.stem.rpartition("-")
        try:
            k = int(idx)
        except ValueError:
            k = None
        if not sep or not cls or k is None:
            raise InputFileError(f"{path}: expected a file name <class>-<k>.gif with an integer k")
        items.append((cls, k, path))
    if not items:
        raise InputFileError(f"{folder}: expected MPEG-7 shapes <class>-<k>.gif, found none")
    items.sort(key=lambda t: (t[0], t[1]))
    return items


def bullseye_hits(dist: np.ndarray, labels: Sequence[int] | np.ndarray, queries=None) -> np.ndarray:
    """Own-class shapes among each query's ``2 * class size`` nearest neighbours.

    Parameters
    ----------
    dist : (q, n) array_like
        ``dist[i, j]``: distance from query ``i`` to shape ``j``, the query itself included.
    labels : (n,) int
        Class of each shape.
    queries : (q,) int, optional
        Index of each query among the shapes; by default ``arange(n)`` (``dist`` is square).

    Returns
    -------
    (q,) intp
        Hits per query, the query itself counted when it ranks among the neighbours. Ties
        are broken by shape index.

    References
    ----------
    S. Belongie, J. Malik, J. Puzicha, "Shape matching and object recognition using shape
    contexts", IEEE TPAMI 24(4), 2002, section 6.4.
    """
    dist = np.asarray(dist)
    labels = np.asarray(labels)
    queries = np.arange(dist.shape[0]) if queries is None else np.asarray(queries)
    sizes = np.bincount(labels)
    own = labels[queries]
    order = np.argsort(dist, axis=1, kind="stable")  # stable: ties go to the lower index
    hits = np.empty(len(queries), dtype=np.intp)
    for i, c in enumerate(own):
        hits[i] = np.count_nonzero(labels[order[i, : 2 * sizes[c]]] == c)
    return hits


def _score(hits: np.ndarray, own: np.ndarray, sizes: np.ndarray) -> float:
    return float(hits.sum() / sizes[own].sum())


def evaluate_bullseye(
    root: str | os.PathLike,
    *,
    classes: int | None = None,
    one_to_one_queries: int = 0,
    progress: Progress | None = None,
) -> dict:
    """Bullseye retrieval score of the Eq. 1 shape distance on MPEG-7 CE-Shape-1 part B.

    Each mask is padded, traced (the largest piece alone, ``pieces="largest"``, the standard protocol) and
    resampled to 100 outline points; the Eq. 1 distances are computed once with
    x-axis-relative and once with tangent-relative (rotation invariant) shape contexts.

    Parameters
    ----------
    root : path-like
        The MPEG-7 folder, holding ``shapes/<class>-<k>.gif``.
    classes : int, optional, keyword-only
        Use only the first N classes in sorted class-name order (None: all).
    one_to_one_queries : int, keyword-only
        If > 0, also rank every shape by the one-to-one matching cost
        (:func:`zoopraxis.shape.correspondences`, Hungarian on the chi-squared cost, x-axis
        angles) for this many queries spread evenly over the shapes (every ``n / K``-th),
        and score them the same way. About 1 s per query per 260 shapes.
    progress : callable, optional, keyword-only
        ``progress(done, total, message)`` (:mod:`zoopraxis.progress`) after the read, each
        variant and each query.

    Returns
    -------
    dict
        JSON-serialisable: ``shapes``, ``classes``, ``n_points``, ``scores`` (fractions in
        [0, 1]: ``eq1_default``, ``eq1_paper`` (see ``VARIANTS``), each also
        ``_rotation_invariant``, and, with
        ``one_to_one_queries``, ``one_to_one_chi2`` and ``one_to_one_queries``),
        ``published_belongie_2002``, ``seconds`` (timings), ``per_class`` (the
        first metric's score of each class) and ``data`` (masks that touch the picture
        border, masks with several components and the pixels dropped with them).

    Raises
    ------
    InputFileError
        ``root`` has no ``shapes/`` folder, it holds no shape, or a file cannot be read.
    ConfigError
        ``classes`` or ``one_to_one_queries`` out of range.

    References
    ----------
    S. Belongie, J. Malik, J. Puzicha, "Shape matching and object recognition using shape
    contexts", IEEE TPAMI 24(4), 2002, section 6.4 (76.51% bullseye score).
    L. J. Latecki, R. Lakämper, U. Eckhardt, "Shape descriptors for non-rigid shapes with a
    single closed contour", CVPR 2000 (the MPEG-7 CE-Shape-1 data set).
    X. Xu, L. Wan, X. Liu, T.-T. Wong, L. Wang, C.-S. Leung, "Animating animal motion from
    still", ACM TOG 27(5) (SIGGRAPH Asia 2008), Eq. 1.
    """
    root = Path(root)
    items = _list_shapes(root)
    names = sorted({c for c, _, _ in items})
    if classes is not None:
        if not 1 <= classes <= len(names):
            raise ConfigError(f"classes: expected 1 to {len(names)} classes, got {classes}")
        names = names[:classes]
        items = [t for t in items if t[0] in names]
    n = len(items)
    if not 0 <= one_to_one_queries <= n:
        raise ConfigError(f"one_to_one_queries: expected 0 to {n} queries, got {one_to_one_queries}")
    labels = np.array([names.index(c) for c, _, _ in items], dtype=np.intp)
    sizes = np.bincount(labels)
    seconds: dict[str, float] = {}
    total = 1 + 2 * len(VARIANTS) + one_to_one_queries  # steps: the read, each variant, each query

    def say(done: int, message: str) -> None:
        notify(progress, done, total, message)

    t0 = time.perf_counter()
    shapes = []
    border = several = dropped = 0
    for _, _, path in items:
        mask = read_mask(path)
        if mask[0].any() or mask[-1].any() or mask[:, 0].any() or mask[:, -1].any():
            border += 1
        contour = mask_contour(
            np.pad(mask, _PAD),
            n_points=N_POINTS,
            border="keep",
            pieces="largest",
            name=str(path),
        )
        several += contour.dropped_components > 0
        dropped += contour.dropped_area
        shapes.append(build_shape(contour))
    seconds["read"] = time.perf_counter() - t0
    say(1, f"read {n} shapes of {len(names)} classes in {seconds['read']:.1f} s")

    descs: dict[bool, list[Descriptor]] = {}
    t0 = time.perf_counter()
    for rot in (False, True):
        descs[rot] = [describe(s, config=ShapeContextConfig(rotation_invariant=rot)) for s in shapes]
    seconds["describe"] = time.perf_counter() - t0

    scores: dict[str, float | int] = {}
    per_class: dict[str, float] = {}
    runs = [(name + ("_rotation_invariant" if rot else ""), metric, trim, rot)
            for name, metric, trim in VARIANTS for rot in (False, True)]
    for step, (key, metric, trim, rot) in enumerate(runs, start=2):
        dlist = descs[rot]
        t0 = time.perf_counter()
        dist = distance_matrix(dlist, dtype=np.float32, metric=metric, trim=trim)
        seconds[key] = time.perf_counter() - t0
        hits = bullseye_hits(dist, labels)
        scores[key] = _score(hits, labels, sizes)
        say(step, f"{key}: {scores[key]:.2%} ({n}x{n} distances in {seconds[key]:.1f} s)")
        if key == runs[0][0]:
            per_class = {
                c: float(hits[labels == i].sum() / sizes[i] ** 2) for i, c in enumerate(names)
            }

    if one_to_one_queries > 0:
        k = one_to_one_queries
        queries = (np.arange(k) * n) // k
        base = descs[False]
        cost = np.empty((k, n), dtype=np.float64)
        t0 = time.perf_counter()
        for i, q in enumerate(queries):
            cost[i] = [correspondences(base[q], b).mean_cost for b in base]
            if (i + 1) % 10 == 0 or i + 1 == k:
                el = time.perf_counter() - t0
                say(1 + len(runs) + i + 1, f"one-to-one: {i + 1}/{k} queries, {el / (i + 1):.1f} s per query")
        seconds["one_to_one_chi2"] = time.perf_counter() - t0
        seconds["one_to_one_chi2_per_query"] = seconds["one_to_one_chi2"] / k
        hits = bullseye_hits(cost, labels, queries)
        scores["one_to_one_chi2"] = _score(hits, labels[queries], sizes)
        scores["one_to_one_queries"] = int(k)
        say(total, f"one_to_one_chi2: {scores['one_to_one_chi2']:.2%} on {k} queries")

    return {
        "shapes": n,
        "classes": len(names),
        "n_points": N_POINTS,
        "scores": scores,
        "published_belongie_2002": PUBLISHED_BELONGIE_2002,
        "seconds": {key: round(float(v), 3) for key, v in seconds.items()},
        "per_class": per_class,
        "data": {
            "touching_border": int(border),
            "several_components": int(several),
            "dropped_pixels": int(dropped),
        },
    }


def format_bullseye(report: dict) -> str:
    """A small aligned text table of the report of :func:`evaluate_bullseye`.

    Each of our scores stands beside the published figure of Belongie et al. (2002), with
    the difference in percentage points.

    Parameters
    ----------
    report : dict
        As returned by :func:`evaluate_bullseye`.

    Returns
    -------
    str
        Several lines, no trailing newline.

    References
    ----------
    S. Belongie, J. Malik, J. Puzicha, "Shape matching and object recognition using shape
    contexts", IEEE TPAMI 24(4), 2002, section 6.4.
    """
    published = float(report["published_belongie_2002"])
    scores = report["scores"]
    rows = []
    for key, label in _LABELS.items():
        if key not in scores:
            continue
        if key == "one_to_one_chi2":
            label = f"{label} ({scores['one_to_one_queries']} queries)"
        value = float(scores[key])
        rows.append((label, f"{value:.2%}", f"{100 * (value - published):+.2f} pp"))
    rows.append((_PUBLISHED_LABEL, f"{published:.2%}", ""))
    head = ("distance", "bullseye", "vs published")
    w0 = max(len(r[0]) for r in [head, *rows])
    w1 = max(len(r[1]) for r in [head, *rows])
    w2 = max(len(r[2]) for r in [head, *rows])
    lines = [
        f"MPEG-7 bullseye: {report['shapes']} shapes, {report['classes']} classes, "
        f"{report['n_points']} points per outline",
        f"{head[0]:<{w0}}  {head[1]:>{w1}}  {head[2]:>{w2}}",
    ]
    lines += [f"{a:<{w0}}  {b:>{w1}}  {c:>{w2}}".rstrip() for a, b, c in rows]
    return "\n".join(lines)
