"""Models shared by the export tests (imported as fixtures; not a conftest.py, whose module name
the other test folders import): a small synthetic body, the MPEG-7 sea snake (one part)
and a DAVIS camel frame (parts from its mask); each built once per session."""

from __future__ import annotations

import numpy as np
import pytest

from zoopraxis.body import Skeleton, articulate, skeleton
from zoopraxis.body._mesh import body_mesh


@pytest.fixture(scope="session")
def arc_mesh():
    t = np.linspace(0.2, np.pi - 0.2, 10)
    xy = np.c_[100 + 40 * np.cos(t), 100 + 40 * np.sin(t)]
    sk = Skeleton(points=xy, radii=6 * (0.3 + np.sin(np.linspace(0, np.pi, 10))), spacing=1.0, axis=xy,
                  converged=True)
    return body_mesh(sk, n_ring_points=8, name="arc")


@pytest.fixture(scope="session")
def snake_mesh(data_dir):
    from zoopraxis.io import read_mask

    m = read_mask(data_dir / "mpeg7" / "shapes" / "sea_snake-1.gif")
    return body_mesh(skeleton(m, n_points=30), name="sea_snake")


@pytest.fixture(scope="session")
def camel_mesh(data_dir):
    from zoopraxis.io import read_mask

    m = read_mask(data_dir / "davis" / "camel" / "masks" / "00020.png")
    return body_mesh(articulate(m, n_points=30), name="camel")


@pytest.fixture(params=["arc", "snake", "camel"])
def any_mesh(request):
    return request.getfixturevalue(f"{request.param}_mesh")
