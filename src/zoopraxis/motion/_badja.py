"""Hand-annotated joints of a clip (BADJA) and the camera's motion over it: what
:func:`zoopraxis.motion.gait_from_badja` measures a gait from.

Conventions: points are ``(x, y)`` float64 pixels of the clip's frames, origin at the centre of
the top-left pixel, y down (BADJA's ``[row, col]`` full-resolution joints are converted
through :func:`zoopraxis.body.rc_to_xy` and scaled to the frames' size); masks ``[row, col]``.

References
----------
B. Biggs et al., "Creatures great and SMAL", ACCV 2018 (BADJA joints).
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import numpy as np

from zoopraxis.body._skeleton_graph import rc_to_xy
from zoopraxis.errors import InputFileError

#: BADJA joint ids (SMAL order, benjiebob/BADJA code/joint_catalog.py) of each leg, top to
#: paw: ``upper_*_1`` (the elbow / stifle, where the leg leaves the body's outline: the
#: "hip" here), ``upper_*_2`` (the wrist / hock: the "knee"), ``upper_*_3`` (the paw). SMAL's
#: ``upper`` legs are the front legs and ``lower`` the hind legs.
BADJA_LEGS = {"FL": (12, 13, 14), "HL": (22, 23, 24), "FR": (8, 9, 10), "HR": (18, 19, 20)}
#: BADJA tail base and lower neck (the body's axis) and nose.
BADJA_TAIL, BADJA_NECK, BADJA_NOSE = 25, 15, 33
#: BADJA's joints are in DAVIS full-resolution pixels.
BADJA_SIZE = (1920, 1080)


# ------------------------------------------------------------------------- reading BADJA

def _frame_index(path: str) -> int:
    m = re.search(r"(\d+)\.\w+$", str(path))
    if not m:
        raise InputFileError(f"{path}: a BADJA image_path must end in a frame number, like 00002.jpg")
    return int(m.group(1))


def read_badja(path: str | os.PathLike, frame_size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """BADJA joint annotations of one clip, in ``(x, y)`` pixels of frames of ``frame_size``.

    Parameters
    ----------
    path : path-like
        A BADJA ``joint_annotations/<clip>.json``: a list of ``{image_path, joints, visibility}``,
        37 ``[row, col]`` joints in DAVIS full-resolution pixels (1920 x 1080).
    frame_size : (int, int)
        ``(width, height)`` of the frames the points are wanted in.

    Returns
    -------
    frames : (A,) int
        The annotated frame indices, ascending.
    xy : (A, 37, 2) float64
        ``(x, y)`` pixels (origin at the centre of the top-left pixel, y down); NaN where a joint
        is not visible.

    Raises
    ------
    InputFileError
        The file cannot be read or is not BADJA's layout.
    """
    try:
        data = json.loads(Path(path).read_text())
        entries = sorted(((_frame_index(e["image_path"]), np.asarray(e["joints"], np.float64),
                           np.asarray(e["visibility"], bool)) for e in data), key=lambda e: e[0])
    except InputFileError:
        raise
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise InputFileError(f"{path}: not a BADJA joints file ({exc.__class__.__name__}: {exc})") from None
    if not entries or any(j.shape != (37, 2) or v.shape != (37,) for _, j, v in entries):
        raise InputFileError(f"{path}: expected entries of 37 [row, col] joints and 37 visibilities")
    s = float(frame_size[0]) / BADJA_SIZE[0]
    out = []
    for _, j, v in entries:
        xy = (rc_to_xy(j) + 0.5) * s - 0.5  # pixel centres: full-resolution -> these frames
        xy[~v] = np.nan
        out.append(xy)
    return np.array([e[0] for e in entries]), np.stack(out)


# ------------------------------------------------------------------------- camera motion

def camera_motion(frames_dir: str | os.PathLike, masks_dir: str | os.PathLike, indices,
                  *, max_corners: int = 400, margin: int = 9) -> tuple[np.ndarray, dict]:
    """The camera's motion over a clip: for each frame, the similarity that maps its pixels onto
    the first frame's (the ground seen in frame t lies at ``W_t (x, y, 1)`` in frame 0).

    Corners of the background (outside the animal's mask, grown by ``margin``) are tracked from
    each frame to the next with pyramidal Lucas-Kanade and a similarity (rotation, scale,
    shift) is fitted to them with RANSAC (OpenCV); the maps are chained.

    Parameters
    ----------
    frames_dir, masks_dir : path-like
        ``NNNNN.jpg`` frames and ``NNNNN.png`` masks (True = animal).
    indices : sequence of int
        Consecutive frame indices, ascending.
    max_corners, margin : int, keyword-only
        Corners per frame; pixels the mask is grown by.

    Returns
    -------
    W : (len(indices), 2, 3) float64
        Frame t's ``(x, y)`` pixels to frame ``indices[0]``'s (module conventions).
    info : dict
        ``{"method", "median_inliers", "shift_px": total shift of the view}``.

    Raises
    ------
    InputFileError
        A frame or mask is missing or unreadable.
    """
    import cv2

    from zoopraxis.io import read_mask

    frames_dir, masks_dir = Path(frames_dir), Path(masks_dir)

    def gray(i):
        p = frames_dir / f"{i:05d}.jpg"
        im = cv2.imread(str(p), cv2.IMREAD_GRAYSCALE)
        if im is None:
            raise InputFileError(f"{p}: missing or not a readable frame")
        return im

    def background(i, shape):
        m = read_mask(masks_dir / f"{i:05d}.png")
        if m.shape != shape:
            raise InputFileError(f"{masks_dir / f'{i:05d}.png'}: mask size {m.shape[::-1]} is not the frame's {shape[::-1]}")
        grown = cv2.dilate(m.astype(np.uint8), np.ones((2 * margin + 1, 2 * margin + 1), np.uint8))
        return (grown == 0).astype(np.uint8) * 255

    idx = [int(i) for i in indices]
    w = np.zeros((len(idx), 2, 3))
    w[0, :, :2] = np.eye(2)
    acc = np.eye(3)
    inliers = []
    prev = gray(idx[0])
    for k in range(1, len(idx)):
        cur = gray(idx[k])
        pts = cv2.goodFeaturesToTrack(prev, max_corners, 0.01, 6, mask=background(idx[k - 1], prev.shape))
        step = np.eye(3)
        if pts is not None and len(pts) >= 8:
            nxt, st, _ = cv2.calcOpticalFlowPyrLK(prev, cur, pts, None, winSize=(21, 21), maxLevel=3)
            ok = st.ravel() == 1
            if ok.sum() >= 8:
                m, inl = cv2.estimateAffinePartial2D(pts[ok], nxt[ok], method=cv2.RANSAC, ransacReprojThreshold=1.5)
                if m is not None:
                    step[:2] = m
                    inliers.append(int(inl.sum()))
        acc = acc @ np.linalg.inv(step)  # frame k -> frame k-1 -> ... -> frame 0
        w[k] = acc[:2]
        prev = cur
    shift = w[-1] @ np.array([prev.shape[1] / 2, prev.shape[0] / 2, 1.0]) - np.array([prev.shape[1] / 2, prev.shape[0] / 2])
    return w, {"method": "LK corners outside the mask, RANSAC similarity (OpenCV)",
               "median_inliers": float(np.median(inliers)) if inliers else 0.0,
               "shift_px": [round(float(v), 2) for v in shift]}


def _apply(w: np.ndarray, xy: np.ndarray) -> np.ndarray:
    return xy @ w[:, :2].T + w[:, 2]
