"""zoopraxis: bring animals in pictures to life.

The still-picture pipeline of Xu et al. (SIGGRAPH Asia 2008) and the image-sequence-to-3D
pipeline of Panagiotakis and Tziritas, on NumPy arrays.

The few functions a user looks for first are here, each the same object as in its package
(imported only when first used, so ``import zoopraxis`` stays light):

- on arrays: :func:`order_masks` (the motion cycle of a set of masks), :func:`read_mask`,
  :func:`read_masks_folder`, :func:`read_picture`, :func:`write_animation`;
- on a project folder, one per command: :func:`extract_project`, :func:`import_masks`,
  :func:`order_folder`, :func:`refine_project`, :func:`render_project` (with a
  :class:`RenderConfig`), :func:`animate_project`, :func:`run_demo`; and the folder itself,
  opened once and shared by them: :class:`ProjectFolder`;
- from one picture: :func:`model_from_picture` (a 3D model, ``zoopraxis model3d``); from a
  sequence: :func:`synthesise` (motion learned and synthesised, ``zoopraxis synth``).

Everything else lives in the package of its paper stage (``extract``, ``shape``, ``cycle``,
``refine``, ``warp``, ``render``, ``body``, ``motion``, ``export``; ``project`` for the commands).

Conventions: points are ``(N, 2)`` float64 ``(x, y)`` pixels with the origin at the centre of
the top-left pixel and y pointing down; images are indexed ``[row, col]``.

>>> import zoopraxis
>>> zoopraxis.order_masks is __import__("zoopraxis.project.order", fromlist=["x"]).order_masks
True
"""

import importlib

__version__ = "0.1.0"

#: The top-level names and the module each comes from.
_EXPORTS = {
    "order_masks": "zoopraxis.project.order",
    "order_folder": "zoopraxis.project.order",
    "read_mask": "zoopraxis.io",
    "read_masks_folder": "zoopraxis.io",
    "read_picture": "zoopraxis.io",
    "write_animation": "zoopraxis.io",
    "extract_project": "zoopraxis.project.extract",
    "import_masks": "zoopraxis.project.import_masks",
    "refine_project": "zoopraxis.project.refine",
    "render_project": "zoopraxis.project.render",
    "animate_project": "zoopraxis.project.animate",
    "model_from_picture": "zoopraxis.project.model3d",
    "synthesise": "zoopraxis.project.synth",
    "run_demo": "zoopraxis.project.demo",
    "ProjectFolder": "zoopraxis.project.folder",
    "RenderConfig": "zoopraxis.project.render",
}

__all__ = ["__version__", *_EXPORTS]


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'zoopraxis' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
