"""Maximax PSD: the largest, over sliding windows of a history, of each window's PSD.

The environment of a short, non-stationary event (a launch of a few tenths of a second) is given
to equipment engineers as a *maximax* spectrum: the history is cut into windows of duration
``T_w`` that overlap by a fraction ``overlap``, the one-sided PSD of each window is estimated,
and at each frequency the largest of the windows' values is kept. The windows are spread evenly
from the record's first sample to its last (the first starts at sample 0, the last ends at the
last sample), as many as needed for a hop of at most ``(1 − overlap) T_w``, so that every sample
lies in at least one window and neighbours overlap by at least ``overlap``.

Each window's PSD is Welch's estimate (Welch, P.D., 1967, "The use of fast Fourier transform for
the estimation of power spectra", IEEE Trans. Audio Electroacoust. 15(2), 70–73): the window is
cut into ``n_averages`` segments of ``n_seg`` samples (by default one segment, the whole window:
a modified periodogram), spread evenly over the window in the same way, each multiplied by the
taper ``w`` (periodic Hann by default, ``"boxcar"`` for none; no detrending: a window's mean is
part of its content and sits in the 0 Hz bin), and

    G_k = (2 Δt / Σ w_n²) |Σ_n w_n x_n e^{−i2πkn/n_seg}|²,   f_k = k / (n_seg Δt),

averaged over the segments (the factor 2 of the one-sided density is not applied at 0 Hz nor,
for even ``n_seg``, at Nyquist). By Parseval, ``Σ_k G_k Δf = Σ w_n² x_n² / Σ w_n²``, the
taper-weighted mean square of the segment (its mean square for the boxcar).

Statistics: for a stationary Gaussian process of PSD ``G``, a window's estimate at an interior
bin scatters as ``G χ²_ν / ν`` with ``ν ≈ 2 n_averages`` (exact for white noise and
non-overlapping boxcar segments), and the maximax over ``n_windows`` independent windows has the
distribution function ``F_ν(ν x / G)^n_windows``: it lies above ``G`` except with probability
``F_ν(ν)^n_windows`` (0.16 for one periodogram, ν = 2, over 4 windows). That upward bias
is the point of a maximax spectrum (it covers every part of the event) and the reason it is
quoted with its window and number of averages.
"""

from dataclasses import dataclass

import numpy as np

from rpvuq.errors import ConfigError

__all__ = ["MAXIMAX_TAPERS", "MaximaxPSD", "maximax_psd", "sliding_windows"]

#: Tapers of the window PSDs (:func:`scipy.signal.get_window` names, periodic).
MAXIMAX_TAPERS = ("hann", "boxcar")


@dataclass(frozen=True)
class MaximaxPSD:
    """The maximax PSD of histories and the PSDs of their windows.

    Attributes
    ----------
    frequency_hz : ndarray, shape (n_f,)
        ``k / (n_seg Δt)``, k = 0 .. n_seg // 2 [Hz].
    psd : ndarray, shape (..., n_f)
        Maximax one-sided PSD [unit²/Hz, (m/s²)²/Hz for accelerations in m/s²].
    window_psd : ndarray, shape (..., n_windows, n_f)
        Each window's one-sided PSD [unit²/Hz].
    window_start : ndarray, shape (n_windows,)
        Start of each window [s, from the record's first sample].
    window_duration, segment_duration : float
        ``n_window Δt`` and ``n_seg Δt`` [s] (the requested durations rounded to samples).
    n_averages : int
        Segments averaged per window.
    taper : str
    """

    frequency_hz: np.ndarray
    psd: np.ndarray
    window_psd: np.ndarray
    window_start: np.ndarray
    window_duration: float
    segment_duration: float
    n_averages: int
    taper: str

    @property
    def n_windows(self) -> int:
        """Number of windows."""
        return int(self.window_start.size)

    @property
    def resolution_hz(self) -> float:
        """Bin spacing ``1 / segment_duration`` [Hz]."""
        return 1.0 / self.segment_duration

    @property
    def worst_window(self) -> np.ndarray:
        """Index of the window that gives the maximax at each frequency, shape (..., n_f)."""
        return np.argmax(self.window_psd, axis=-2)


def sliding_windows(n_time, n_window, overlap):
    """First samples of windows of ``n_window`` samples spread evenly over ``n_time`` samples:
    the first at 0, the last ending at the last sample, hop at most ``(1 − overlap) n_window``.

    Parameters
    ----------
    n_time, n_window : int
        Samples of the record and of a window, ``1 <= n_window <= n_time``.
    overlap : float
        Least overlap of neighbouring windows, a fraction in [0, 1).

    Returns
    -------
    ndarray of int, shape (n_windows,)
    """
    if not 1 <= n_window <= n_time:
        raise ConfigError(f"n_window = {n_window}: expected an integer in [1, {n_time}]")
    if not 0.0 <= overlap < 1.0:
        raise ConfigError(f"overlap = {overlap!r}: expected a fraction in [0, 1)")
    span = n_time - n_window
    hop = (1.0 - overlap) * n_window
    count = int(np.ceil(span / hop - 1e-9)) + 1 if span > 0 else 1
    return np.rint(np.linspace(0.0, span, count)).astype(int)


def _samples(duration, dt, name, lo, hi):
    """``duration`` [s] rounded to samples, checked to lie in [lo, hi] samples."""
    try:
        value = float(duration)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} = {duration!r}: expected a duration [s]") from None
    n = int(np.rint(value / dt)) if np.isfinite(value) else -1
    if not lo <= n <= hi:
        raise ConfigError(
            f"{name} = {duration!r} s is out of range: expected a duration in "
            f"[{lo * dt:g}, {hi * dt:g}] s ({lo} to {hi} samples of time_step {dt:g} s)"
        )
    return n


def _fraction(value, name):
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        raise ConfigError(f"{name} = {value!r}: expected a fraction in [0, 1)")
    if not 0.0 <= float(value) < 1.0:
        raise ConfigError(f"{name} = {value!r} is out of range: expected a fraction in [0, 1)")
    return float(value)


def maximax_psd(
    history,
    time_step,
    window_duration,
    *,
    overlap=0.5,
    segment_duration=None,
    segment_overlap=0.5,
    taper="hann",
):
    """Maximax one-sided PSD of histories over sliding windows (module docstring).

    Parameters
    ----------
    history : array_like, shape (..., n_time)
        Histories sampled every ``time_step`` [unit, m/s² for accelerations], finite.
    time_step : float
        ``Δt`` [s], > 0.
    window_duration : float
        ``T_w`` [s], rounded to ``n_window`` samples, from 2 samples to the record
        (``n_time Δt``).
    overlap : float
        Least overlap of neighbouring windows, a fraction in [0, 1); default 0.5.
    segment_duration : float, optional
        Welch segments within a window [s], from 2 samples to the window; default (None) the
        window (one modified periodogram per window). Sets the resolution ``1/segment_duration``.
    segment_overlap : float
        Least overlap of a window's segments, in [0, 1); default 0.5.
    taper : {"hann", "boxcar"}
        Taper of each segment.

    Returns
    -------
    MaximaxPSD
        ``psd`` shape (..., n_f), ``window_psd`` (..., n_windows, n_f) [unit²/Hz].

    Notes
    -----
    The segments are gathered at once: memory ~ 16 bytes × (...) × n_windows × n_averages ×
    n_seg (a launch: 42 histories × 8 windows × 800 samples, 4 MB).
    """
    x = np.asarray(history, dtype=float)
    if x.ndim < 1 or x.shape[-1] < 2:
        raise ConfigError(f"history has shape {x.shape}: expected (..., n_time), n_time >= 2")
    if not np.all(np.isfinite(x)):
        raise ConfigError("history must be finite")
    try:
        dt = float(time_step)
    except (TypeError, ValueError):
        raise ConfigError(f"time_step = {time_step!r}: expected a number > 0 [s]") from None
    if not (np.isfinite(dt) and dt > 0):
        raise ConfigError(f"time_step = {time_step!r} is out of range: expected a number > 0 [s]")
    if taper not in MAXIMAX_TAPERS:
        raise ConfigError(f"taper = {taper!r} is not accepted; accepted: {MAXIMAX_TAPERS}")
    n_time = x.shape[-1]
    n_window = _samples(window_duration, dt, "window_duration", 2, n_time)
    overlap = _fraction(overlap, "overlap")
    segment_overlap = _fraction(segment_overlap, "segment_overlap")
    n_seg = (
        n_window
        if segment_duration is None
        else _samples(segment_duration, dt, "segment_duration", 2, n_window)
    )
    starts = sliding_windows(n_time, n_window, overlap)
    seg_starts = sliding_windows(n_window, n_seg, segment_overlap)
    index = (starts[:, None, None] + seg_starts[None, :, None]) + np.arange(n_seg)
    from scipy.signal import get_window  # scipy.signal costs ~0.5 s to import: only here

    w = get_window(taper, n_seg, fftbins=True)
    spectrum = np.fft.rfft(x[..., index] * w, axis=-1)  # (..., n_windows, n_avg, n_f)
    density = np.abs(spectrum) ** 2 * (2.0 * dt / np.sum(w**2))
    density[..., 0] *= 0.5
    if n_seg % 2 == 0:
        density[..., -1] *= 0.5
    window_psd = density.mean(axis=-2)
    return MaximaxPSD(
        frequency_hz=np.fft.rfftfreq(n_seg, dt),
        psd=window_psd.max(axis=-2),
        window_psd=window_psd,
        window_start=starts * dt,
        window_duration=n_window * dt,
        segment_duration=n_seg * dt,
        n_averages=int(seg_starts.size),
        taper=taper,
    )
