"""A snake's tongue: a cylinder along the head's direction whose length follows a
second-order Markov chain (Panagiotakis and Tziritas, section 2.3.1).

The chain is estimated from a measured sequence of lengths quantised to ``levels`` steps:
``P(H(t) = x | H(t-1) = y, H(t-2) = z)`` is the count of ``(z, y, x)`` over the count of
``(z, y)``, with a pair never seen falling back to the first-order ``P(x | y)`` and then to
the levels' frequencies. Sampling starts from the sequence's first two levels.

No recording of a snake's tongue is in the project's data, so :func:`default_chain` is
estimated from a flick pattern written down here (:func:`flick_pattern`: retracted for 0.5
to 1.5 s, then two to four flicks out and back of about 0.2 s each), not a measurement; fit
a chain to a measured sequence with :meth:`TongueChain.fit` where one exists.

Conventions: lengths are fractions of the tongue's full length, in [0, 1]; a level ``i`` of
``n`` stands for the length ``i / (n - 1)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from zoopraxis.errors import ConfigError

#: Quantisation steps of the length.
LEVELS = 5


@dataclass(frozen=True, eq=False)
class TongueChain:
    """A second-order Markov chain of quantised tongue lengths.

    Attributes
    ----------
    p2 : (n, n, n) float64
        ``p2[z, y, x] = P(H(t) = x | H(t-2) = z, H(t-1) = y)``; rows of unseen pairs hold
        the first-order fallback.
    p1 : (n, n) float64
        ``p1[y, x] = P(H(t) = x | H(t-1) = y)``.
    counts : (n, n, n) int64
        The triples counted.
    start : (2,) int64
        The first two levels of the sequence fitted.
    """

    p2: np.ndarray
    p1: np.ndarray
    counts: np.ndarray
    start: np.ndarray

    @property
    def levels(self) -> int:
        """n, the number of levels."""
        return int(self.p1.shape[0])

    @classmethod
    def fit(cls, lengths, *, levels: int = LEVELS) -> "TongueChain":
        """Estimate the chain from a measured length sequence.

        Parameters
        ----------
        lengths : (T,) array_like
            Tongue lengths per frame as fractions of the full length (clipped to [0, 1]),
            T >= 3.
        levels : int, keyword-only
            Quantisation steps (>= 2).

        Returns
        -------
        TongueChain
        """
        h = quantise(lengths, levels)
        if len(h) < 3:
            raise ConfigError(f"tongue lengths: need at least 3 frames, got {len(h)}")
        n = int(levels)
        c2 = np.zeros((n, n, n), np.int64)
        np.add.at(c2, (h[:-2], h[1:-1], h[2:]), 1)
        c1 = np.zeros((n, n), np.int64)
        np.add.at(c1, (h[:-1], h[1:]), 1)
        freq = np.bincount(h, minlength=n) / len(h)
        p1 = np.where(c1.sum(1, keepdims=True) > 0, c1 / np.maximum(c1.sum(1, keepdims=True), 1), freq[None, :])
        seen = c2.sum(2, keepdims=True)
        p2 = np.where(seen > 0, c2 / np.maximum(seen, 1), np.broadcast_to(p1[None, :, :], c2.shape))
        return cls(p2=p2, p1=p1, counts=c2, start=h[:2].copy())

    def sample(self, n_frames: int, *, seed: int = 0) -> np.ndarray:
        """A sequence of levels drawn from the chain.

        Parameters
        ----------
        n_frames : int
            T.
        seed : int, keyword-only
            For the draws.

        Returns
        -------
        (T,) int64
            Levels; the first two are :attr:`start`.
        """
        rng = np.random.default_rng(seed)
        out = np.empty(int(n_frames), np.int64)
        out[:2] = self.start[: min(2, int(n_frames))]
        cum = np.cumsum(self.p2, axis=2)
        for t in range(2, int(n_frames)):
            out[t] = min(int(np.searchsorted(cum[out[t - 2], out[t - 1]], rng.random(), side="right")),
                         self.levels - 1)
        return out

    def lengths(self, n_frames: int, *, seed: int = 0) -> np.ndarray:
        """:meth:`sample` as lengths in [0, 1].

        Parameters
        ----------
        n_frames : int
            T.
        seed : int, keyword-only
            For the draws.

        Returns
        -------
        (T,) float64
        """
        return self.sample(n_frames, seed=seed) / (self.levels - 1)


def quantise(lengths, levels: int = LEVELS) -> np.ndarray:
    """Lengths in [0, 1] to the nearest of ``levels`` steps.

    Parameters
    ----------
    lengths : (T,) array_like
        Fractions of the full length (clipped to [0, 1]).
    levels : int, optional
        Steps (>= 2).

    Returns
    -------
    (T,) int64
    """
    if int(levels) != levels or levels < 2:
        raise ConfigError(f"levels: expected a whole number >= 2, got {levels!r}")
    x = np.clip(np.asarray(lengths, np.float64), 0.0, 1.0)
    if not np.isfinite(x).all():
        raise ConfigError("tongue lengths: NaN or infinite values")
    return np.round(x * (int(levels) - 1)).astype(np.int64)


def flick_pattern(seconds: float = 60.0, fps: float = 30.0, *, seed: int = 0) -> np.ndarray:
    """A tongue-flick pattern written down (not measured): rest retracted 0.5-1.5 s, then 2-4
    flicks, each out over 0.1 s, held 0.03 s, back over 0.1 s.

    Parameters
    ----------
    seconds : float, optional
        Duration.
    fps : float, optional
        Frames per second.
    seed : int, keyword-only
        For the rests' and the bursts' lengths.

    Returns
    -------
    (T,) float64
        Lengths in [0, 1].
    """
    rng = np.random.default_rng(seed)
    n = int(round(seconds * fps))
    out: list[float] = []
    out_frames = max(2, int(round(0.1 * fps)))
    hold = max(1, int(round(0.03 * fps)))
    while len(out) < n:
        out += [0.0] * int(round(rng.uniform(0.5, 1.5) * fps))
        for _ in range(int(rng.integers(2, 5))):
            up = list(np.linspace(0.0, 1.0, out_frames + 1)[1:])
            out += up + [1.0] * hold + up[::-1][1:] + [0.0]
    return np.array(out[:n])


def default_chain(fps: float = 30.0) -> TongueChain:
    """The chain of :func:`flick_pattern` at ``fps`` (a minute of it).

    Parameters
    ----------
    fps : float, optional
        Frames per second the chain steps at.

    Returns
    -------
    TongueChain
    """
    return TongueChain.fit(flick_pattern(60.0, fps))
