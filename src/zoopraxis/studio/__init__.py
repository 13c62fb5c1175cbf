"""The studio: a local web editor over a project folder (``zoopraxis studio PROJECT``).

A small FastAPI application (:func:`create_app`) serves a static page (``static/``: plain
HTML, CSS and JavaScript modules, nothing fetched at run time) and a JSON API over the
project layer (:mod:`zoopraxis.project`): boxes and strokes extracted as they are drawn,
the ordering and its graph, trajectories, the render with its progress, undo and redo.
Every change is saved to the project folder at once, atomically. :func:`serve` runs it
with uvicorn on 127.0.0.1; :mod:`zoopraxis.studio.security` keeps other sites out.
"""

from zoopraxis.studio.app import create_app
from zoopraxis.studio.server import serve

__all__ = ["create_app", "serve"]
