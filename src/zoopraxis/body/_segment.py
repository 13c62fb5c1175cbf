"""Background subtraction: an animal picture against its background picture.

Conventions: images are indexed ``[row, col]``; colour images are ``(H, W, 3)`` RGB and grey
images ``(H, W)``, either ``uint8`` or float in [0, 1]; masks are ``bool`` ``(H, W)``,
``True`` on the animal.

References
----------
Construction of Animal Models and Motion Synthesis in 3D Virtual Environments using Image
Sequences, section 2.2: "we just subtract the animal image from its background image, then we
use a threshold in order to compute the animal border".
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from zoopraxis.errors import ConfigError, MaskError
from zoopraxis.io import check_mask, fill_holes, largest_piece

log = logging.getLogger(__name__)

#: Smallest threshold on the colour distance (CIE76 Delta E): below it two colours count as the
#: same, so a picture of the empty scene gives an empty mask rather than its noise.
DEFAULT_MIN_DISTANCE = 4.0

#: The thresholds are never below this many times the lower quartile of the distance image
#: (the noise of the background, when the animal covers less than three quarters of it).
NOISE_FACTOR = 4.0

#: Colour spaces of :func:`colour_distance`.
SPACES = ("lab", "rgb")


@dataclass(frozen=True, eq=False)
class Segmentation:
    """The silhouette found by :func:`subtract_background`.

    Attributes
    ----------
    mask : (H, W) bool
        The animal: one 8-connected component, holes filled.
    distance : (H, W) float32
        Colour distance of each pixel from the background (see :func:`colour_distance`).
    threshold : float
        The distance above which a pixel was surely foreground (Otsu's value or the floor);
        fainter pixels joined it by hysteresis.
    otsu : float
        Otsu's threshold of ``distance`` before the floor was applied.
    dropped_area : int
        Foreground pixels outside the kept component (noise, shadows, other objects).
    """

    mask: np.ndarray
    distance: np.ndarray
    threshold: float
    otsu: float
    dropped_area: int

    @property
    def area(self) -> int:
        """Pixels of the silhouette."""
        return int(self.mask.sum())


def _as_image(image: np.ndarray, name: str) -> np.ndarray:
    """An image as ``(H, W, 3)`` float32 RGB in [0, 1] (grey repeated; alpha dropped)."""
    a = np.asarray(image)
    if a.ndim == 3 and a.shape[2] == 4:
        a = a[..., :3]
    if not (a.ndim == 2 or (a.ndim == 3 and a.shape[2] in (1, 3))):
        raise ConfigError(f"{name}: expected an (H, W) grey or (H, W, 3) RGB image, got shape {a.shape}")
    if a.shape[0] < 1 or a.shape[1] < 1:
        raise ConfigError(f"{name}: the image is empty (shape {a.shape})")
    if a.dtype == np.uint8:
        a = a.astype(np.float32) / np.float32(255.0)
    elif a.dtype == bool or np.issubdtype(a.dtype, np.integer):
        raise ConfigError(f"{name}: expected uint8 or float in [0, 1], got dtype {a.dtype}")
    else:
        a = a.astype(np.float32, copy=False)
        if not np.isfinite(a).all() or a.min() < -1e-6 or a.max() > 1 + 1e-6:
            raise ConfigError(f"{name}: expected float values in [0, 1], got [{a.min():g}, {a.max():g}]; "
                              "divide 8-bit data by 255")
    if a.ndim == 2:
        a = a[..., None]
    if a.shape[2] == 1:
        a = np.repeat(a, 3, axis=2)
    return np.ascontiguousarray(np.clip(a, 0.0, 1.0))


def _check_same_size(a: np.ndarray, b: np.ndarray, name: str, other: str) -> None:
    if a.shape[:2] != b.shape[:2]:
        raise ConfigError(
            f"{name}: the picture is {a.shape[1]}x{a.shape[0]} but {other} is {b.shape[1]}x{b.shape[0]} "
            "(W x H); give pictures of the same scene at the same size"
        )


def colour_distance(
    image: np.ndarray, background: np.ndarray, *, space: str = "lab", name: str = "image"
) -> np.ndarray:
    """Per-pixel colour distance of ``image`` from ``background``.

    Parameters
    ----------
    image, background : (H, W) or (H, W, 3) uint8 or float in [0, 1]
        RGB (or grey) pictures of the same size.
    space : {"lab", "rgb"}, keyword-only
        ``"lab"``: Euclidean distance in CIE Lab (D65), the CIE76 Delta E (0 where the colours
        agree, 100 between black and white). ``"rgb"``: the largest absolute difference over
        the R, G, B channels, times 100 (the grey-level difference in percent; for grey
        pictures the same in dark and bright parts, where Lab shrinks bright differences).
    name : str, keyword-only
        How errors name the picture.

    Returns
    -------
    (H, W) float32
        Indexed ``[row, col]`` as the pictures.

    Raises
    ------
    ConfigError
        An unknown ``space``, pictures of different sizes or of an unknown layout.
    """
    if space not in SPACES:
        raise ConfigError(f"space: expected one of {', '.join(SPACES)}, got {space!r}")
    a = _as_image(image, name)
    b = _as_image(background, f"{name} background")
    _check_same_size(a, b, name, "its background")
    if space == "rgb":
        return np.abs(a - b).max(axis=2) * np.float32(100.0)
    d = cv2.cvtColor(a, cv2.COLOR_RGB2Lab) - cv2.cvtColor(b, cv2.COLOR_RGB2Lab)
    return np.sqrt(np.einsum("ijk,ijk->ij", d, d, dtype=np.float32))


def otsu_threshold(values: np.ndarray, *, bins: int = 256) -> float:
    """Otsu's threshold of an array of non-negative values (a histogram of ``bins`` bins).

    Parameters
    ----------
    values : array of float
        Non-negative values (a distance image, say); any shape.
    bins : int, keyword-only
        Histogram bins over ``[0, values.max()]``.

    Returns
    -------
    float
        The value t that maximises the between-class variance of ``values <= t`` and
        ``values > t``; 0 for a constant array.
    """
    v = np.asarray(values, dtype=np.float64).ravel()
    top = float(v.max()) if v.size else 0.0
    if top <= 0.0:
        return 0.0
    hist, edges = np.histogram(v, bins=bins, range=(0.0, top))
    centres = 0.5 * (edges[:-1] + edges[1:])
    w0 = np.cumsum(hist).astype(np.float64)
    w1 = w0[-1] - w0
    m = np.cumsum(hist * centres)
    mu0 = m / np.maximum(w0, 1)
    mu1 = (m[-1] - m) / np.maximum(w1, 1)
    between = w0 * w1 * (mu0 - mu1) ** 2
    return float(edges[int(np.argmax(between[:-1])) + 1])


def _disk(radius: int) -> np.ndarray:
    return cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * radius + 1, 2 * radius + 1))


def clean_mask(
    mask: np.ndarray,
    *,
    open_radius: int = 0,
    close_radius: int = 0,
    min_area: int = 1,
    name: str = "mask",
) -> np.ndarray:
    """One silhouette from a mask: morphological clean-up, the largest component, holes filled.

    Parameters
    ----------
    mask : (H, W) bool or 0/1
        ``True`` on the animal (a caller's mask or a thresholded distance).
    open_radius, close_radius : int, keyword-only
        Radii of the disc of an opening (removes specks and hairs) and then a closing (bridges
        small gaps); 0 skips.
    min_area : int, keyword-only
        The kept component must have at least this many pixels.
    name : str, keyword-only
        How errors name the mask.

    Returns
    -------
    (H, W) bool
        A new array; the input is not changed.

    Raises
    ------
    MaskError
        Not a 2-D 0/1 mask, nothing left after the clean-up, or the largest part too small.
    """
    return _clean(mask, open_radius, close_radius, min_area, name)[0]


def _clean(mask, open_radius, close_radius, min_area, name) -> tuple[np.ndarray, int]:
    m = np.asarray(mask)
    if m.ndim != 2:
        raise MaskError(f"{name}: expected a 2-D mask, got an array of shape {m.shape}")
    if m.dtype != bool:
        if not np.isin(m, (0, 1)).all():
            raise MaskError(f"{name}: expected a bool or 0/1 mask, got values outside {{0, 1}}")
    for key, value in (("open_radius", open_radius), ("close_radius", close_radius)):
        if int(value) != value or value < 0:
            raise ConfigError(f"{key}: expected a whole number >= 0, got {value!r}")
    u = check_mask(m.astype(np.uint8), name=name)
    if open_radius:
        u = cv2.morphologyEx(u, cv2.MORPH_OPEN, _disk(int(open_radius)))
    if close_radius:
        # pad so that a closing does not glue the silhouette to the picture border
        r = int(close_radius)
        u = cv2.morphologyEx(np.pad(u, r), cv2.MORPH_CLOSE, _disk(r))[r:-r, r:-r]
    piece = largest_piece(u, fill_holes=False)  # its size before its holes are filled
    area = int(np.count_nonzero(piece))
    if area == 0:
        raise MaskError(f"{name}: nothing is left of the mask after the clean-up "
                        f"(opening radius {open_radius}); lower open_radius")
    if area < min_area:
        raise MaskError(f"{name}: the largest part of the mask has {area} px, expected at "
                        f"least {min_area}; is there an animal in the picture?")
    dropped = int(np.count_nonzero(u)) - area
    return fill_holes(piece), dropped


def subtract_background(
    image: np.ndarray,
    background: np.ndarray,
    *,
    threshold: float | None = None,
    low_ratio: float = 0.5,
    min_distance: float = DEFAULT_MIN_DISTANCE,
    space: str = "lab",
    open_radius: int = 0,
    close_radius: int = 1,
    min_area: int = 20,
    name: str = "image",
) -> Segmentation:
    """The animal of ``image``: the pixels whose colour differs from ``background``.

    Colour distance (:func:`colour_distance`); a threshold (Otsu's on the distance image unless
    given, never below ``min_distance``) with hysteresis: pixels above ``low_ratio`` times the
    threshold count where they connect to pixels above it, which keeps faint thin parts (a
    larva's tail, a worm's edge) that touch the animal and not the faint noise elsewhere; then
    an opening and a closing, the largest 8-connected component, holes filled.

    Parameters
    ----------
    image, background : (H, W) or (H, W, 3) uint8 or float in [0, 1]
        The animal's picture and the empty scene (or :func:`median_background` of a sequence),
        of the same size.
    threshold : float or None, keyword-only
        Distance above which a pixel is surely the animal; None chooses it by Otsu's method.
    low_ratio : float in (0, 1], keyword-only
        The hysteresis' lower threshold as a fraction of ``threshold`` (1 turns it off); it
        too is never below ``min_distance``.
    min_distance : float, keyword-only
        Floor on both thresholds, so that the noise of an empty scene is not an animal; the
        floor is raised to :data:`NOISE_FACTOR` times the lower quartile of the distances
        (the background's noise, for an animal that covers less than 3/4 of the picture).
    space : {"lab", "rgb"}, keyword-only
        How colours are compared (see :func:`colour_distance`).
    open_radius, close_radius, min_area : keyword-only
        The clean-up of :func:`clean_mask`.
    name : str, keyword-only
        How errors name the picture (for instance its file name).

    Returns
    -------
    Segmentation
        The ``bool`` mask indexed ``[row, col]``, the distance image and the thresholds used.

    Raises
    ------
    ConfigError
        Pictures of different sizes or of an unknown layout, a setting out of range.
    MaskError
        Nothing differs from the background (an empty result), or only a few pixels.

    References
    ----------
    Paper section 2.2 (background subtraction and a threshold); N. Otsu, "A threshold selection
    method from gray-level histograms", IEEE SMC 1979; J. Canny 1986 (hysteresis).
    """
    if threshold is not None and not (np.isfinite(threshold) and threshold >= 0):
        raise ConfigError(f"threshold: expected a distance >= 0 or None, got {threshold!r}")
    if not (np.isfinite(min_distance) and min_distance >= 0):
        raise ConfigError(f"min_distance: expected a distance >= 0, got {min_distance!r}")
    if not (np.isfinite(low_ratio) and 0 < low_ratio <= 1):
        raise ConfigError(f"low_ratio: expected a fraction in (0, 1], got {low_ratio!r}")
    dist = colour_distance(image, background, space=space, name=name)
    otsu = otsu_threshold(dist)
    # the floor grows with the noise: most of a picture is background, so its lower quartile
    # of distances is the noise (about 1.1 sigma of a 3-channel Gaussian difference)
    floor = max(float(min_distance), NOISE_FACTOR * float(np.percentile(dist, 25)))
    high = float(threshold) if threshold is not None else max(otsu, floor)
    low = max(low_ratio * high, floor) if threshold is None else low_ratio * high
    strong = dist > high
    if not strong.any():
        raise MaskError(f"{name}: no pixel differs from the background by more than {high:.1f} "
                        f"({space}; the picture shows the empty scene?); lower min_distance or "
                        "give a mask")
    fg = _hysteresis(dist > min(low, high), strong)
    mask, dropped = _clean(fg, open_radius, close_radius, min_area, name)
    log.info("%s: threshold %.1f/%.1f (Otsu %.1f), %d px kept, %d dropped",
             name, high, low, otsu, mask.sum(), dropped)
    return Segmentation(mask=mask, distance=dist, threshold=high, otsu=otsu, dropped_area=dropped)


def _hysteresis(weak: np.ndarray, strong: np.ndarray) -> np.ndarray:
    """The 8-connected components of ``weak`` that hold a pixel of ``strong``."""
    count, labels = cv2.connectedComponents(weak.astype(np.uint8), connectivity=8)
    hit = np.zeros(count, bool)
    hit[labels[strong]] = True
    hit[0] = False
    return hit[labels]


def median_background(frames: Sequence[np.ndarray] | np.ndarray, *, name: str = "frames") -> np.ndarray:
    """The empty scene of a sequence: the per-pixel median of its frames.

    Works when the animal moves so that each pixel shows the background in more than half of
    the frames.

    Parameters
    ----------
    frames : sequence of (H, W) or (H, W, 3) images, or a (T, H, W[, 3]) array
        uint8 or float in [0, 1], all of one size; at least 3.
    name : str, keyword-only
        How errors name the sequence.

    Returns
    -------
    (H, W, 3) float32
        RGB in [0, 1].

    Raises
    ------
    ConfigError
        Fewer than 3 frames, or frames of different sizes.
    """
    items = [np.asarray(f) for f in frames]
    if len(items) < 3:
        raise ConfigError(f"{name}: a median background needs at least 3 frames, got {len(items)}")
    first = items[0]
    _as_image(first, f"{name}[0]")  # checks the layout and the range
    for i, frame in enumerate(items[1:], start=1):
        if frame.shape != first.shape or frame.dtype != first.dtype:
            raise ConfigError(
                f"{name}[{i}]: expected a frame like {name}[0] ({first.shape}, {first.dtype}), got "
                f"{frame.shape}, {frame.dtype}; give frames of one size and type"
            )
    # the median of the frames as they come (grey stays one channel), converted once
    med = np.median(np.stack(items), axis=0)
    if first.dtype == np.uint8:
        med = med / 255.0
    return _as_image(med.astype(np.float32), name)
