"""Motion learned from image sequences and synthesised for as long as wanted (Panagiotakis
and Tziritas, section 2.3): body waves of skeleton angles for bodies without legs (snakes,
lizards' bodies), leg gaits for animals with legs, and their 3D animation.

Conventions: see :mod:`zoopraxis.motion._body` (points ``(x, y, z)`` pixels in the source
picture's frame; 3D models in metres, +Y up).
"""

from zoopraxis.motion._body import VIEWS, BodyMotion, as_points3, still_motion
from zoopraxis.motion._gait import LEGS, Gait, default_gait, gait_from_badja, pattern_table, phase_rule_disagreement
from zoopraxis.motion._lizard import lizard_motion, lizard_radii, two_link
from zoopraxis.motion._rig import Rig, matrix_to_quat, quat_to_matrix, rig
from zoopraxis.motion._roadmap import Roadmap, build_roadmap, interpolate_path, state_angles, state_distance
from zoopraxis.motion._sequence import SkeletonSequence, load_sequence, read_midlines, skeletons_from_masks
from zoopraxis.motion._snake import (
    WAVE_KINDS,
    WaveModel,
    follow_head,
    head_weight,
    learn_wave,
    synthesise_wave,
    wave_motion,
)
from zoopraxis.motion._tidy import tidy_quadruped
from zoopraxis.motion._walk import quadruped_motion
from zoopraxis.motion._wave import (
    WaveFit,
    angles_from_coefficients,
    energy_share,
    fit_wave,
    periodic_extension,
    segment_angles,
    skeleton_from_angles,
    wave_coefficients,
)

__all__ = [
    "VIEWS", "BodyMotion", "as_points3", "still_motion",
    "LEGS", "Gait", "default_gait", "gait_from_badja", "pattern_table", "phase_rule_disagreement", "quadruped_motion",
    "tidy_quadruped",
    "lizard_motion", "lizard_radii", "two_link",
    "Rig", "matrix_to_quat", "quat_to_matrix", "rig",
    "Roadmap", "build_roadmap", "interpolate_path", "state_angles", "state_distance",
    "SkeletonSequence", "load_sequence", "read_midlines", "skeletons_from_masks",
    "WAVE_KINDS", "WaveModel", "follow_head", "head_weight", "learn_wave", "synthesise_wave", "wave_motion",
    "WaveFit", "angles_from_coefficients", "energy_share", "fit_wave", "periodic_extension", "segment_angles",
    "skeleton_from_angles", "wave_coefficients",
]
