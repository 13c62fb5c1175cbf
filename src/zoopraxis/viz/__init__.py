"""Pictures of results: the snapshot graph."""

from zoopraxis.viz._graph_plot import mds_layout, render_graph_png

__all__ = ["mds_layout", "render_graph_png"]
