"""Reading and writing files: images, masks, JSON, the project folder's documents (project.json,
motion.json, refined.json), animations, atomic writes; the checks of masks."""

from zoopraxis.io._animation import (
    ANIMATION_FORMATS,
    ANIMATION_SUFFIXES,
    GIF_MAX_FPS,
    write_animation,
)
from zoopraxis.io._animation_read import read_animation
from zoopraxis.io._atomic import atomic_write_bytes, atomic_write_json, atomic_write_text
from zoopraxis.io._auxiliary import read_auxiliary
from zoopraxis.io._json_reader import read_json
from zoopraxis.io._project import create_project, is_project, load_project, parse_project, save_project
from zoopraxis.io._project_schema import (
    SCHEMA_VERSION,
    Animation,
    Motion,
    Project,
    Region,
    SnapshotEntry,
    is_snapshot_id,
)
from zoopraxis.io._pictures import PICTURE_FORMATS, Picture, decode_picture, encode_png, read_picture, to_uint8
from zoopraxis.io._images import DEFAULT_MAX_PIXELS, list_mask_files, read_mask, read_masks_folder
from zoopraxis.io._masks import check_mask, fill_holes, largest_piece, mask_box
from zoopraxis.io._motion import MOTION_FILE, MotionFile, SnapshotSequence, read_motion, write_motion
from zoopraxis.io._refined import (REFINED_DIR, REFINED_FILE, RefinedFile, RefinedSnapshot, encode_refined, read_refined,
                                 write_refined)

__all__ = [
    "ANIMATION_FORMATS",
    "ANIMATION_SUFFIXES",
    "DEFAULT_MAX_PIXELS",
    "GIF_MAX_FPS",
    "MOTION_FILE",
    "PICTURE_FORMATS",
    "REFINED_DIR",
    "REFINED_FILE",
    "SCHEMA_VERSION",
    "Picture",
    "Animation",
    "Motion",
    "MotionFile",
    "Project",
    "RefinedFile",
    "RefinedSnapshot",
    "Region",
    "SnapshotEntry",
    "SnapshotSequence",
    "atomic_write_bytes",
    "atomic_write_json",
    "atomic_write_text",
    "check_mask",
    "create_project",
    "decode_picture",
    "encode_png",
    "encode_refined",
    "fill_holes",
    "is_project",
    "is_snapshot_id",
    "largest_piece",
    "list_mask_files",
    "load_project",
    "mask_box",
    "parse_project",
    "read_animation",
    "read_auxiliary",
    "read_json",
    "read_mask",
    "read_motion",
    "read_masks_folder",
    "read_picture",
    "read_refined",
    "to_uint8",
    "save_project",
    "write_animation",
    "write_motion",
    "write_refined",
]
