"""One small exception hierarchy.

Every error a user can cause is a :class:`ZoopraxisError` and a :class:`ValueError`, with a
message that names the input, what was expected, what came, and how to fix it. The command
line turns it into one line on stderr and exit code 2.
"""

from __future__ import annotations


class ZoopraxisError(ValueError):
    """Base of every error caused by bad input or settings."""


class InputFileError(ZoopraxisError):
    """A file cannot be read, or is not what it should be (an image, a mask, a JSON file)."""


class MaskError(ZoopraxisError):
    """A mask cannot give a silhouette: empty, touching the border, several animals."""


class SnapshotSetError(ZoopraxisError):
    """A set of snapshots cannot be ordered: too few, all identical, no masks at all."""


class ConfigError(ZoopraxisError):
    """A setting or parameter is out of range, of the wrong type, or unknown."""
