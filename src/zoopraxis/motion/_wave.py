"""Body waves: the skeleton angles A(s) of a body without legs and their Fourier coefficients
(Panagiotakis and Tziritas, section 2.3.1).

With K skeleton points a constant distance r apart, the K - 1 segment directions A(s) and r
give the skeleton back (up to where it starts). A(s) is not periodic along the body, so its
FFT leaks: the paper appends samples that interpolate from the last term back to the first
(the periodic extension Â(s)) and keeps the first 8 coefficients of Â's FFT; the first
(u = 0, the mean direction) is the body's rotation and is dropped from the shape, which
leaves C(u), u = 1..7: seven complex numbers instead of K - 1 angles, independent of the
body's translation, rotation and size.

Conventions: skeleton points are ``(x, y)`` float64 pixels (origin at the centre of the
top-left pixel, y down), head first; A(s) is ``atan2(dy, dx)`` of each segment from point s
to point s + 1 (so the head's direction, from s1 to s0, is A(0) + pi), unwrapped along the
body. Coefficients are ``numpy.fft.rfft(Â) / L`` (L = the extended length), so they do not
depend on L.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from zoopraxis.errors import ConfigError

#: Fourier coefficients kept, the rotation (u = 0) included (paper: "the first 8").
N_COEFFICIENTS = 8
#: Samples appended by the periodic extension, as a fraction of the K - 1 angles (chosen on the
#: crawling worm of ../shared/data/undulation, among 0.25, 0.5 and 1: the lowest reconstruction error).
EXTENSION = 0.25


def segment_angles(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A(s): the direction of every segment of one or many skeletons, and their mean length r.

    Parameters
    ----------
    points : (K, 2) or (T, K, 2) array_like
        Skeleton points, ``(x, y)`` pixels, head first (K >= 3).

    Returns
    -------
    angles : (K - 1,) or (T, K - 1) float64
        ``atan2(dy, dx)`` of each segment, head first, unwrapped along the body (radians).
    r : float or (T,) float64
        The mean segment length of each skeleton, pixels.

    Raises
    ------
    ConfigError
        Fewer than 3 points, or two consecutive points that coincide.
    """
    p = np.asarray(points, dtype=np.float64)
    if p.ndim not in (2, 3) or p.shape[-1] != 2 or p.shape[-2] < 3:
        raise ConfigError(f"skeleton: expected (K, 2) or (T, K, 2) points with K >= 3, got shape {p.shape}")
    d = np.diff(p, axis=-2)
    length = np.hypot(d[..., 0], d[..., 1])
    if (length <= 0).any():
        raise ConfigError("skeleton: two consecutive skeleton points coincide; the segment has no direction")
    angles = np.unwrap(np.arctan2(d[..., 1], d[..., 0]), axis=-1)
    return angles, length.mean(axis=-1)


def skeleton_from_angles(angles: np.ndarray, r: float | np.ndarray, start=(0.0, 0.0)) -> np.ndarray:
    """Skeleton points from segment directions A(s) and the spacing r (the inverse of
    :func:`segment_angles`).

    Parameters
    ----------
    angles : (K - 1,) or (T, K - 1) array_like
        Segment directions, radians, head first.
    r : float or (T,) array_like
        Distance between consecutive points, pixels.
    start : (x, y) or (T, 2) array_like, optional
        The head point(s), pixels.

    Returns
    -------
    (K, 2) or (T, K, 2) float64
        ``(x, y)`` pixels, head first.
    """
    a = np.asarray(angles, dtype=np.float64)
    rr = np.asarray(r, dtype=np.float64)[..., None, None]
    steps = rr * np.stack([np.cos(a), np.sin(a)], axis=-1)
    p0 = np.broadcast_to(np.asarray(start, np.float64), a.shape[:-1] + (2,))[..., None, :]
    return np.concatenate([p0, p0 + np.cumsum(steps, axis=-2)], axis=-2)


def periodic_extension(angles: np.ndarray, extension: float = EXTENSION) -> np.ndarray:
    """Â(s): A(s) followed by samples interpolated from its last term back to its first.

    Parameters
    ----------
    angles : (..., n) array_like
        A(s) along the last axis.
    extension : float, optional
        Samples appended, as a fraction of n (rounded, at least 1; 0: none).

    Returns
    -------
    (..., n + e) float64
        The extended signal; its periodic repetition has no jump from the last term to the
        first (the appended samples lie on the line between them, ends excluded).
    """
    a = np.asarray(angles, dtype=np.float64)
    n = a.shape[-1]
    e = 0 if extension <= 0 else max(1, int(round(extension * n)))
    if e == 0:
        return a.copy()
    w = np.arange(1, e + 1) / (e + 1)
    ramp = a[..., -1:] * (1.0 - w) + a[..., :1] * w
    return np.concatenate([a, ramp], axis=-1)


def extended_length(n: int, extension: float = EXTENSION) -> int:
    """L, the length of :func:`periodic_extension` of ``n`` samples.

    Parameters
    ----------
    n : int
        Samples of A(s) (K - 1).
    extension : float, optional
        As for :func:`periodic_extension`.

    Returns
    -------
    int
        ``n`` plus the appended samples.
    """
    return n + (0 if extension <= 0 else max(1, int(round(extension * n))))


def energy_share(angles: np.ndarray, *, n_coefficients: int = N_COEFFICIENTS, extension: float = EXTENSION,
                 rotation: bool = True) -> np.ndarray:
    """The share of A(s)'s energy in its first ``n_coefficients`` Fourier coefficients.

    The energy is Parseval's: the sum of ``|F(u)|^2`` over the whole two-sided spectrum of
    Â(s) (or of A(s) with ``extension=0``), and coefficient u > 0 counts with its mirror
    image L - u.

    Parameters
    ----------
    angles : (n,) or (T, n) array_like
        A(s) of one or many skeletons (:func:`segment_angles`).
    n_coefficients : int, keyword-only
        Coefficients kept, u = 0 .. n_coefficients - 1.
    extension : float, keyword-only
        The periodic extension (:func:`periodic_extension`; 0: the plain A(s), as the paper's
        Figure 7, left).
    rotation : bool, keyword-only
        Count the mean direction (u = 0) as the paper does; False: the share of the energy of
        A(s) less its mean (the shape's own), coefficients 1 .. n_coefficients - 1.

    Returns
    -------
    float or (T,) float64
        In [0, 1].
    """
    x = periodic_extension(angles, extension)
    if not rotation:
        x = x - x.mean(axis=-1, keepdims=True)
    f = np.abs(np.fft.fft(x, axis=-1)) ** 2
    total = f.sum(axis=-1)
    big = x.shape[-1]
    u = np.arange(big)
    kept = (u < n_coefficients) | (u > big - n_coefficients)
    if not rotation:
        kept &= u != 0
    share = f[..., kept].sum(axis=-1) / np.where(total > 0, total, 1.0)
    return np.where(total > 0, share, 1.0)


def wave_coefficients(angles: np.ndarray, *, n_coefficients: int = N_COEFFICIENTS,
                      extension: float = EXTENSION) -> np.ndarray:
    """The first ``n_coefficients`` Fourier coefficients of Â(s).

    Parameters
    ----------
    angles : (n,) or (T, n) array_like
        A(s) (:func:`segment_angles`).
    n_coefficients : int, keyword-only
        Coefficients kept (the paper: 8, u = 0 included).
    extension : float, keyword-only
        As for :func:`periodic_extension`.

    Returns
    -------
    (n_coefficients,) or (T, n_coefficients) complex128
        ``rfft(Â)[u] / L``; ``[..., 0]`` is the mean direction (real), ``[..., 1:]`` is C(u).
    """
    x = periodic_extension(angles, extension)
    big = x.shape[-1]
    if n_coefficients < 1 or n_coefficients > big // 2 + 1:
        raise ConfigError(f"n_coefficients: expected 1 .. {big // 2 + 1} for {x.shape[-1]} extended samples, "
                          f"got {n_coefficients}")
    return np.fft.rfft(x, axis=-1)[..., :n_coefficients] / big


def angles_from_coefficients(coefficients: np.ndarray, n: int, *, extension: float = EXTENSION,
                             rotation: float | np.ndarray | None = None) -> np.ndarray:
    """A(s) back from the kept coefficients (the inverse of :func:`wave_coefficients`,
    low-pass: the dropped coefficients are 0).

    Parameters
    ----------
    coefficients : (c,) or (T, c) complex array_like
        ``[..., 0]`` the mean direction, ``[..., 1:]`` C(u).
    n : int
        K - 1, the samples of A(s) to return.
    extension : float, keyword-only
        The extension the coefficients were taken with.
    rotation : float or (T,) array_like, keyword-only
        The mean direction to put in place of ``coefficients[..., 0]`` (radians); None: theirs.

    Returns
    -------
    (n,) or (T, n) float64
        A(s), radians, head first.
    """
    c = np.array(coefficients, dtype=np.complex128)
    if rotation is not None:
        c[..., 0] = np.asarray(rotation, np.float64)
    big = extended_length(int(n), extension)
    spec = np.zeros(c.shape[:-1] + (big // 2 + 1,), np.complex128)
    spec[..., : c.shape[-1]] = c * big
    return np.fft.irfft(spec, n=big, axis=-1)[..., : int(n)]


@dataclass(frozen=True)
class WaveFit:
    """How well the kept coefficients describe a sequence of skeletons.

    Attributes
    ----------
    coefficients : (T, c) complex128
        Per frame, :func:`wave_coefficients`.
    r : (T,) float64
        Per frame, the spacing of the skeleton points, pixels.
    share_extended, share_plain : (T,) float64
        The energy share of the kept coefficients with and without the periodic extension
        (:func:`energy_share`, the rotation counted as the paper does).
    shape_share_extended, shape_share_plain : (T,) float64
        The same for A(s) less its mean (the rotation not counted).
    error : (T,) float64
        The largest distance between a skeleton point and its reconstruction from the kept
        coefficients and r (same head point), over the body length (K - 1) r.
    mean_error : (T,) float64
        The mean of that distance over the points, over the body length.
    """

    coefficients: np.ndarray
    r: np.ndarray
    share_extended: np.ndarray
    share_plain: np.ndarray
    shape_share_extended: np.ndarray
    shape_share_plain: np.ndarray
    error: np.ndarray
    mean_error: np.ndarray

    def summary(self) -> dict:
        """Medians (and the worst error) over the frames, JSON-ready."""
        def med(a):
            return round(float(np.median(a)), 4)

        return {"frames": int(len(self.r)), "energy_share_extended": med(self.share_extended),
                "energy_share_plain": med(self.share_plain),
                "shape_energy_share_extended": med(self.shape_share_extended),
                "shape_energy_share_plain": med(self.shape_share_plain),
                "max_error_over_length_median": med(self.error),
                "max_error_over_length_worst": round(float(np.max(self.error)), 4),
                "mean_error_over_length_median": med(self.mean_error)}


def fit_wave(points: np.ndarray, *, n_coefficients: int = N_COEFFICIENTS, extension: float = EXTENSION) -> WaveFit:
    """The body-wave coefficients of a sequence of skeletons, and how well they fit.

    Parameters
    ----------
    points : (T, K, 2) array_like
        Skeleton points per frame, ``(x, y)`` pixels, head first, equally spaced (or nearly:
        the spacing used is each frame's mean).
    n_coefficients : int, keyword-only
        Coefficients kept, the rotation included.
    extension : float, keyword-only
        As for :func:`periodic_extension`.

    Returns
    -------
    WaveFit
        The coefficients, energy shares and reconstruction errors per frame.
    """
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 3:
        raise ConfigError(f"skeletons: expected (T, K, 2) points, got shape {p.shape}")
    a, r = segment_angles(p)
    c = wave_coefficients(a, n_coefficients=n_coefficients, extension=extension)
    back = skeleton_from_angles(angles_from_coefficients(c, a.shape[-1], extension=extension), r, p[:, 0])
    dist = np.linalg.norm(back - p, axis=-1)
    length = r * a.shape[-1]
    kw = {"n_coefficients": n_coefficients}
    return WaveFit(coefficients=c, r=r,
                   share_extended=energy_share(a, extension=extension, **kw),
                   share_plain=energy_share(a, extension=0, **kw),
                   shape_share_extended=energy_share(a, extension=extension, rotation=False, **kw),
                   shape_share_plain=energy_share(a, extension=0, rotation=False, **kw),
                   error=dist.max(axis=1) / length, mean_error=dist.mean(axis=1) / length)
