"""The rig of a motion: bind mesh, joints per frame, and the animated files read back."""

from __future__ import annotations

import numpy as np
import pygltflib
import pytest
from scipy.spatial.transform import Rotation

from zoopraxis.body import is_consistently_oriented, is_watertight, signed_volume
from zoopraxis.export.gltf_skin import encode_skinned_glb
from zoopraxis.export.vrml_anim import encode_animated_vrml
from zoopraxis.motion import learn_wave, matrix_to_quat, quat_to_matrix, rig, still_motion, wave_motion
from zoopraxis.motion._rig import PLANE_NORMAL, _ring_mesh, _world, joint_frames

from conftest import khronos_reports, tovrmlx3d_check


@pytest.fixture(scope="module")
def snake(worm):
    return wave_motion(learn_wave(worm), seconds=1.5, fps=20, length_m=1.0, n_states=200, seed=4)


@pytest.fixture(scope="module")
def snake_rig(snake):
    return rig(snake, n_ring_points=10)


def test_quaternions_against_scipy():
    rng = np.random.default_rng(0)
    r = Rotation.random(50, random_state=1)
    m = r.as_matrix()
    q = matrix_to_quat(m)
    ref = r.as_quat()  # (x, y, z, w)
    ref = np.where(ref[:, 3:] < 0, -ref, ref)
    assert np.allclose(q, ref, atol=1e-12)
    assert np.allclose(quat_to_matrix(q), m, atol=1e-12)
    assert rng is not None


def test_skinned_frames_are_the_ellipse_sections_of_the_frame(snake, snake_rig):
    """Skinning the bind mesh with a frame's joints gives the tube of ellipse sections built
    directly around that frame's skeleton points (paper section 2.2), to 1e-9 m."""
    world = _world(snake, 0.7, 0.5)
    for t in (0, 7, snake.n_frames - 1):
        got = snake_rig.skinned(t)
        start = 0
        for i, (radii, frames) in enumerate(zip(snake.radii, snake.frames)):
            p = world(frames[t], radii)
            v, _, _ = _ring_mesh(p, joint_frames(p, PLANE_NORMAL["top"]), radii, 0.7, 10, snake.scale, 0.5, 0.5)
            assert np.allclose(got[start:start + len(v)], v, atol=1e-9)
            start += len(v)


def test_every_frame_is_closed_outward_and_on_the_ground(snake_rig):
    m = snake_rig.mesh
    assert is_watertight(m.faces) and is_consistently_oriented(m.faces)
    body = m.vertex_part == 0
    for t in range(0, snake_rig.n_frames, 5):
        v = snake_rig.skinned(t)
        assert signed_volume(v, m.faces) > 0
        # lying on y = 0 (with 10 vertices a ring has none right at its bottom: sin 252 deg = -0.95)
        assert -1e-9 <= v[body, 1].min() <= 0.06 * v[body, 1].max()
    first = snake_rig.positions[0, snake_rig.joint_part == 0]
    assert np.allclose(first[:, [0, 2]].mean(axis=0), 0.0, atol=1e-9)  # centred on the origin
    assert first[0, 0] > first[-1, 0]  # the head ahead, toward +x


def test_side_view_stands_on_the_ground():
    leg = np.c_[np.zeros(5), np.linspace(0, 40, 5)]  # a vertical limb, its foot at y = 40 px
    body = np.c_[np.linspace(-30, 30, 7), np.zeros(7)]
    mo = still_motion(["body", "limb1"], [None, 0], [body, leg], [np.full(7, 8.0), np.full(5, 3.0)],
                      view="side", scale=0.01, n_frames=2)
    r = rig(mo)
    v = r.skinned(0)
    assert v[:, 1].min() == pytest.approx(0.0, abs=1e-6) and v[:, 1].max() > 0.4  # the body 0.4 m up


def _node_matrix(tr, q):
    m = np.eye(4)
    m[:3, :3] = quat_to_matrix(q)
    m[:3, 3] = tr
    return m


def test_glb_reads_back_and_skins_as_the_rig(snake_rig, snake, tmp_path):
    path = tmp_path / "snake.glb"
    path.write_bytes(encode_skinned_glb(snake_rig, info=snake.info))
    g = pygltflib.GLTF2.load(str(path))
    blob = g.binary_blob()

    def read(i, width):
        a = g.accessors[i]
        v = g.bufferViews[a.bufferView]
        dt = {5126: "<f4", 5121: "u1", 5123: "<u2", 5125: "<u4"}[a.componentType]
        return np.frombuffer(blob, dt, a.count * width, v.byteOffset + (a.byteOffset or 0)).reshape(a.count, width)

    n_j = len(snake_rig.joint_names)
    skin = g.skins[0]
    assert len(skin.joints) == n_j and len(g.animations[0].channels) == 2 * n_j
    ibm = read(skin.inverseBindMatrices, 16).reshape(-1, 4, 4).transpose(0, 2, 1)
    anim = g.animations[0]
    times = read(anim.samplers[0].input, 1)[:, 0]
    assert len(times) == snake_rig.n_frames and times[1] == pytest.approx(1 / snake.fps)
    t = snake_rig.n_frames // 2
    node_mats = {}
    for ch in anim.channels:
        out = read(anim.samplers[ch.sampler].output, 3 if ch.target.path == "translation" else 4)
        node_mats.setdefault(ch.target.node, {})[ch.target.path] = out[t]
    for part, node in enumerate(n for n in g.scenes[0].nodes if g.nodes[n].mesh is not None):
        prim = g.meshes[g.nodes[node].mesh].primitives[0]
        pos = read(prim.attributes.POSITION, 3).astype(np.float64)
        joints = read(prim.attributes.JOINTS_0, 4)[:, 0]
        world = np.stack([_node_matrix(node_mats[skin.joints[j]]["translation"], node_mats[skin.joints[j]]["rotation"])
                          for j in range(n_j)]) @ ibm
        m = world[joints]
        skinned = np.einsum("vij,vj->vi", m[:, :3, :3], pos) + m[:, :3, 3]
        expect = snake_rig.skinned(t)[snake_rig.mesh.vertex_part == part]
        assert np.allclose(skinned, expect, atol=1e-5)  # float32 in the file


def test_khronos_and_tovrmlx3d_find_nothing(snake_rig, snake, tmp_path):
    glb = tmp_path / "snake.glb"
    glb.write_bytes(encode_skinned_glb(snake_rig, info=snake.info))
    (report,) = khronos_reports([glb])
    assert (report["errors"], report["warnings"], report["infos"], report["hints"]) == (0, 0, 0, 0), report
    wrl = tmp_path / "snake.wrl"
    wrl.write_bytes(encode_animated_vrml(snake_rig))
    text = wrl.read_text()
    assert text.count("CoordinateInterpolator") == len(snake.names) and text.count("ROUTE") == 2 * len(snake.names)
    x3d = tovrmlx3d_check(wrl)
    assert "CoordinateInterpolator" in x3d and "TimeSensor" in x3d
