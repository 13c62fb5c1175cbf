"""Pictures of results: the snapshot graph, consistency refinement, 3D models and their motion."""

from zoopraxis.viz._checkerboard import checkerboard
from zoopraxis.viz._graph_plot import mds_layout, render_graph_png
from zoopraxis.viz._model_plot import model_preview
from zoopraxis.viz._motion_preview import motion_frames
from zoopraxis.viz._terrain_plot import plan_png
from zoopraxis.viz._refine_plot import as_found, pose_only, refine_sheet, trajectory_png

__all__ = ["as_found", "checkerboard", "mds_layout", "model_preview", "motion_frames", "plan_png", "pose_only", "refine_sheet", "render_graph_png", "trajectory_png"]
