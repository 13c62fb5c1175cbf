"""Reading and writing files: images, masks, JSON, the project folder's documents (project.json,
motion.json, refined.json), animations, atomic writes; the checks of masks.

The names are imported when first used (PEP 562), so that a command reading a mask does not
import the animation writers, and ``import zoopraxis.io`` stays light.
"""

import importlib

#: The package's names and the module each comes from.
_EXPORTS = {
    "ANIMATION_FORMATS": "zoopraxis.io._animation",
    "ANIMATION_SUFFIXES": "zoopraxis.io._animation",
    "GIF_MAX_FPS": "zoopraxis.io._animation",
    "animation_format": "zoopraxis.io._animation",
    "write_animation": "zoopraxis.io._animation",
    "read_animation": "zoopraxis.io._animation_read",
    "atomic_write_bytes": "zoopraxis.io._atomic",
    "atomic_write_json": "zoopraxis.io._atomic",
    "atomic_write_text": "zoopraxis.io._atomic",
    "read_auxiliary": "zoopraxis.io._auxiliary",
    "read_json": "zoopraxis.io._json_reader",
    "create_project": "zoopraxis.io._project",
    "is_project": "zoopraxis.io._project",
    "load_project": "zoopraxis.io._project",
    "parse_project": "zoopraxis.io._project",
    "save_project": "zoopraxis.io._project",
    "SCHEMA_VERSION": "zoopraxis.io._project_schema",
    "Animation": "zoopraxis.io._project_schema",
    "Motion": "zoopraxis.io._project_schema",
    "Project": "zoopraxis.io._project_schema",
    "Region": "zoopraxis.io._project_schema",
    "SnapshotEntry": "zoopraxis.io._project_schema",
    "is_snapshot_id": "zoopraxis.io._project_schema",
    "PICTURE_FORMATS": "zoopraxis.io._pictures",
    "Picture": "zoopraxis.io._pictures",
    "decode_picture": "zoopraxis.io._pictures",
    "encode_png": "zoopraxis.io._pictures",
    "read_picture": "zoopraxis.io._pictures",
    "to_uint8": "zoopraxis.io._pictures",
    "DEFAULT_MAX_PIXELS": "zoopraxis.io._images",
    "list_mask_files": "zoopraxis.io._images",
    "read_mask": "zoopraxis.io._images",
    "read_masks_folder": "zoopraxis.io._images",
    "check_mask": "zoopraxis.io._masks",
    "fill_holes": "zoopraxis.io._masks",
    "largest_piece": "zoopraxis.io._masks",
    "mask_box": "zoopraxis.io._masks",
    "MOTION_CYCLES": "zoopraxis.io._motion",
    "MOTION_FILE": "zoopraxis.io._motion",
    "MotionFile": "zoopraxis.io._motion",
    "SnapshotSequence": "zoopraxis.io._motion",
    "read_motion": "zoopraxis.io._motion",
    "write_motion": "zoopraxis.io._motion",
    "REFINED_DIR": "zoopraxis.io._refined",
    "REFINED_FILE": "zoopraxis.io._refined",
    "RefinedFile": "zoopraxis.io._refined",
    "RefinedSnapshot": "zoopraxis.io._refined",
    "encode_refined": "zoopraxis.io._refined",
    "read_refined": "zoopraxis.io._refined",
    "write_refined": "zoopraxis.io._refined",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'zoopraxis.io' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
