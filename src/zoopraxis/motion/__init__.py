"""Motion learned from image sequences and synthesised for as long as wanted (Panagiotakis
and Tziritas, section 2.3): body waves of skeleton angles for bodies without legs (snakes,
lizards' bodies), leg gaits for animals with legs, and their 3D animation.

Conventions: see :mod:`zoopraxis.motion._body` (points ``(x, y, z)`` pixels in the source
picture's frame; 3D models in metres, +Y up).
"""

from zoopraxis.motion._body import VIEWS, BodyMotion, as_points3, still_motion
from zoopraxis.motion._gait import LEGS, Gait, default_gait, gait_from_badja, pattern_table, phase_rule_disagreement
from zoopraxis.motion._walk import quadruped_motion

__all__ = ["VIEWS", "BodyMotion", "as_points3", "still_motion",
           "LEGS", "Gait", "default_gait", "gait_from_badja", "pattern_table", "phase_rule_disagreement",
           "quadruped_motion"]
