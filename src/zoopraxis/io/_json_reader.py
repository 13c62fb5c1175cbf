"""Typed reading of decoded JSON documents (``project.json``, ``motion.json``, auxiliary
contours) with errors that name the file and the key path.

Conventions: points are ``[x, y]`` pixels, read as ``(x, y)`` float tuples.
"""

from __future__ import annotations

import json
from pathlib import Path

from zoopraxis.errors import InputFileError


class JsonReader:
    """Typed access to a JSON document with errors that name the key path."""

    def __init__(self, file: Path):
        self.file = file

    def fail(self, where: str, why: str) -> None:
        raise InputFileError(f"{self.file}: {where}: {why}")

    def obj(self, value, where: str, required: set[str], optional: set[str] = frozenset()) -> dict:
        if not isinstance(value, dict):
            self.fail(where, f"expected an object, got {type(value).__name__}")
        unknown = sorted(set(value) - required - set(optional))
        if unknown:
            self.fail(f"{where}.{unknown[0]}" if where else unknown[0],
                      f"unknown key (expected {', '.join(sorted(required | set(optional)))})")
        missing = sorted(required - set(value))
        if missing:
            self.fail(f"{where}.{missing[0]}" if where else missing[0], "missing")
        return value

    def typed(self, value, where: str, kind, name: str):
        ok = isinstance(value, kind) and not (kind in (int, (int, float)) and isinstance(value, bool))
        if not ok:
            self.fail(where, f"expected {name}, got {json.dumps(value)[:40]}")
        return value

    def number(self, value, where: str) -> float:
        return float(self.typed(value, where, (int, float), "a number"))

    def points(self, value, where: str) -> tuple[tuple[float, float], ...]:
        self.typed(value, where, list, "a list of [x, y] points")
        out = []
        for k, p in enumerate(value):
            if not (isinstance(p, list) and len(p) == 2):
                self.fail(f"{where}[{k}]", "expected an [x, y] point")
            out.append((self.number(p[0], f"{where}[{k}][0]"), self.number(p[1], f"{where}[{k}][1]")))
        if not out:
            self.fail(where, "expected at least one point")
        return tuple(out)
