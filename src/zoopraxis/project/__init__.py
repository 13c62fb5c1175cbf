"""The project layer: a project folder in, files out.

Each module serves one command of ``zoopraxis`` over a project folder (``project.json``,
``images/``, ``masks/``, ``out/``), reading what the algorithm packages (``extract``,
``shape``, ``cycle``, ``refine``, ``warp``, ``render``) need and writing what they return:

- :mod:`~zoopraxis.project.extract`: ``zoopraxis extract PROJECT`` (GrabCut on every box,
  ``--auto`` box proposals);
- :mod:`~zoopraxis.project.import_masks`: ``zoopraxis import-masks``;
- :mod:`~zoopraxis.project.order`: ``zoopraxis order`` (a project or a folder of masks);
- :mod:`~zoopraxis.project.refine`: ``zoopraxis refine``;
- :mod:`~zoopraxis.project.render`: ``zoopraxis render``;
- :mod:`~zoopraxis.project.animate`: ``zoopraxis animate`` (every stage that is out of date,
  then the render);
- :mod:`~zoopraxis.project.model3d`: ``zoopraxis model3d`` (a 3D model from one picture,
  Panagiotakis and Tziritas section 2.2);
- :mod:`~zoopraxis.project.demo`: ``zoopraxis demo`` (the pipeline on the sample inside the
  package);
- beside them, :mod:`~zoopraxis.project.folder` (:class:`ProjectFolder`: the folder opened
  once, its paths, pictures and masks read once and checked, its documents read through
  validating readers), :mod:`~zoopraxis.project.fingerprints` (what each stage read, so
  ``animate`` reruns only what changed) and :mod:`~zoopraxis.project.files` (masks and
  cut-outs encoded, contact sheets).
"""

from zoopraxis.project.folder import ProjectFolder

__all__ = ["ProjectFolder"]
