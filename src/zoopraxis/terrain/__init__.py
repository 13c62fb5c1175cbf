"""Animals in a 3D world (Panagiotakis and Tziritas, sections 2.4-2.5): terrain worlds from
elevation models or point clouds, the safe set and its graph, safe paths through the user's
waypoints, and a prototype motion bent onto a path and laid on the local ground.

Conventions: world metres, right-handed, +Y up; ground points ``(X, Z)`` (for a map X east,
Z south); see :mod:`zoopraxis.terrain._world`.
"""

from zoopraxis.terrain._plan import Plan, SafeGraph, build_graph, plan, plan_path
from zoopraxis.terrain._safety import (
    PlannerConfig,
    edge_variability,
    elevation_variability,
    safe_set,
    segment_distances,
    thin_points,
)
from zoopraxis.terrain._transform import (
    PathMotion,
    SmoothPath,
    body_curvature,
    fit_ground_plane,
    follow_path,
    skin_frames,
    smooth_path,
    tilt_matrix,
    yaw_matrix,
)
from zoopraxis.terrain._world import DEFAULT_SCALE, Grid, World, load_dem, load_points, load_world, resample, world_from_grid

__all__ = [
    "Plan", "SafeGraph", "build_graph", "plan", "plan_path",
    "PlannerConfig", "edge_variability", "elevation_variability", "safe_set", "segment_distances", "thin_points",
    "PathMotion", "SmoothPath", "body_curvature", "fit_ground_plane", "follow_path", "skin_frames", "smooth_path",
    "tilt_matrix", "yaw_matrix",
    "DEFAULT_SCALE", "Grid", "World", "load_dem", "load_points", "load_world", "resample", "world_from_grid",
]
