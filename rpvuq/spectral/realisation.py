"""Time-domain realisations of stationary Gaussian processes with a given (cross-)PSD.

Spectral representation (Shinozuka, M., Deodatis, G., 1991, "Simulation of stochastic processes by
spectral representation", Appl. Mech. Rev. 44(4), 191–204; Deodatis, G., 1996, "Simulation of
ergodic multivariate stochastic processes", J. Eng. Mech. 122(8), 778–787): on the frequency grid
``f_k = k Δf``, ``Δf = 1/(n_time Δt)``, ``k = 1 .. n_time/2 − 1``, the target one-sided
cross-PSD — linear between the given frequencies, zero outside them — is **averaged over each
bin** ``[f_k − Δf/2, f_k + Δf/2]`` (exact integral of the linear interpolant), so that every bin
keeps the variance of its band even where the target has resonance peaks narrower than ``Δf``
(a short record of a lightly damped response), and the bin value ``G_k`` is factored as
``G_k Δf = L_k L_kᴴ`` and

    x(t) = √2 Re Σ_k L_k z_k e^{i 2π f_k t},

with ``z_k`` a vector of independent unit random numbers: ``e^{iΦ}`` with uniform phases Φ
(``method="phase"``, the classical representation: every realisation has exactly the target
spectrum on the grid, the process is Gaussian as the number of terms grows) or standard complex
Gaussian numbers (``method="gaussian"``: exactly Gaussian, the periodogram scatters as χ²₂).
Then ``E[x_i(t) x_j(t + τ)] = Σ_k Re(G_ij,k e^{−i2πf_kτ}) Δf`` (the ordering of
:mod:`rpvuq.spectral.propagation`): the variance of ``x_i`` is ``Σ G_ii,k Δf``, the integral
of the target from ``Δf/2`` to ``(n_time/2 − 1/2) Δf``, and the zero-lag covariance
``Σ Re G_ij,k Δf``. The realisations are periodic with period ``n_time Δt`` and are
evaluated by one inverse real FFT per sample and channel.

The factor ``L_k`` is the (lower-triangular) Cholesky factor where ``G`` is positive definite —
so that channel 0 is built from one random vector component only and, with random phases, has
exactly its target spectrum in every realisation — and ``V √Λ`` from the eigen-decomposition
``G = V Λ Vᴴ`` (eigenvalues below ``16 n eps λ_max``, round-off, set to 0) where it is only
semi-definite (fully coherent channels, zero rows).

The bin averages are integrals of the interpolant bin by bin (not differences of its cumulative
integral), so that a bin where the target is tiny beside its peak, or exactly zero, keeps its
own value to round-off and stays positive semi-definite: no floor is needed.
"""

import numpy as np

from rpvuq.errors import ConfigError
from rpvuq.spectral.propagation import check_cross_psd

__all__ = ["REALISATION_METHODS", "psd_factor", "realise_psd", "representable_fraction"]

LOST_TOLERANCE = 1e-3
"""Largest fraction of a target's variance :func:`realise_psd` drops without ``truncate=True``."""

REALISATION_METHODS = ("phase", "gaussian")


def psd_factor(psd):
    """Square roots ``L`` with ``L Lᴴ = G`` of Hermitian PSD matrices, one per frequency
    (Cholesky where definite, eigen-decomposition otherwise, each eigenvector's largest entry
    real and positive).

    Parameters
    ----------
    psd : ndarray, shape (n, n, n_f)
        Hermitian positive semi-definite matrices (checked: ConfigError otherwise; only
        round-off asymmetry is removed).

    Returns
    -------
    ndarray of complex, shape (n, n, n_f)
    """
    check_cross_psd(np.asarray(psd), name="psd")
    g = np.moveaxis(np.asarray(psd, dtype=complex), -1, 0)
    g = 0.5 * (g + np.conj(np.swapaxes(g, 1, 2)))
    lam, vec = np.linalg.eigh(g)
    scale = np.max(np.abs(lam), axis=1, keepdims=True, initial=0.0)
    if np.any(lam < -1e-8 * scale - 1e-300):
        raise ConfigError("psd must be positive semi-definite at every frequency")
    # eigenvalues at the decomposition's round-off (~ n eps λ_max) are zeros: kept, their
    # √eps-sized columns would add cross terms of ~1e-8 λ_max to a rank-deficient realisation
    noise = 16.0 * g.shape[1] * np.finfo(float).eps * scale
    # an eigenvector's phase is arbitrary: each is turned so that its largest entry is real
    # and positive (as a Cholesky column's diagonal is), so that the factor, and a realisation
    # with given random numbers, change continuously with the target (a level on a rank-one
    # target scales its realisation instead of drawing another)
    lead = np.take_along_axis(vec, np.argmax(np.abs(vec), axis=1)[:, None, :], axis=1)
    size = np.abs(lead)
    vec = vec * np.where(size > 0, np.conj(lead) / np.where(size > 0, size, 1.0), 1.0)
    root = vec * np.sqrt(np.where(lam > noise, lam, 0.0))[:, None, :]
    definite = lam[:, 0] > 1e-10 * scale[:, 0]
    if np.any(definite):
        root[definite] = np.linalg.cholesky(g[definite])
    return np.moveaxis(root, 0, -1)


def _cumulative(f, g, x):
    """∫ from f[0] to x of the piecewise-linear interpolant of g (zero outside [f[0], f[-1]]),
    exactly; g (n, n_f) real or complex, x (k,) -> (n, k)."""
    x = np.clip(x, f[0], f[-1])
    seg = 0.5 * (g[:, 1:] + g[:, :-1]) * np.diff(f)
    c = np.concatenate([np.zeros((g.shape[0], 1), dtype=g.dtype), np.cumsum(seg, axis=1)], axis=1)
    i = np.clip(np.searchsorted(f, x, side="right") - 1, 0, f.size - 2)
    h = x - f[i]
    slope = (g[:, i + 1] - g[:, i]) / (f[i + 1] - f[i])
    return c[:, i] + g[:, i] * h + 0.5 * slope * h**2


def _interpolate(f, g, x):
    """The piecewise-linear interpolant of g (n, n_f) at x (m,) inside [f[0], f[-1]], as the
    convex combination ``(1 − t) g_i + t g_{i+1}`` (positive semi-definite where g is)."""
    i = np.clip(np.searchsorted(f, x, side="right") - 1, 0, f.size - 2)
    t = np.clip((x - f[i]) / (f[i + 1] - f[i]), 0.0, 1.0)
    return (1.0 - t) * g[:, i] + t * g[:, i + 1]


def _bin_average(f, g, edges):
    """Mean of the piecewise-linear target (zero outside [f[0], f[-1]]) over each bin
    [edges[k], edges[k+1]], exactly, bin by bin.

    Each bin's integral is the sum of the trapezoids of the interpolant's pieces inside it (the
    bin cut at the target's frequencies), so that it carries the round-off of its own magnitude
    only, and each piece, a convex combination of two target values, is positive semi-definite
    where the target is. (A difference of the cumulative integral, as in :func:`_cumulative`,
    carries the round-off of all the variance below the bin: zero, negative or non-definite
    values in bins where the target is tiny beside its peak.)
    """
    inner = f[(f > edges[0]) & (f < edges[-1])]
    x = np.union1d(edges, inner)
    mid = 0.5 * (x[1:] + x[:-1])
    inside = (mid >= f[0]) & (mid <= f[-1])  # f[0], f[-1] are breakpoints where they matter
    values = _interpolate(f, g, x)
    piece = np.where(inside, 0.5 * (values[:, 1:] + values[:, :-1]) * np.diff(x), 0.0)
    start = np.searchsorted(x, edges[:-1])
    return np.add.reduceat(piece, start, axis=1) / np.diff(edges)


def _target(frequency_hz, psd):
    """Checked (f, S (n_ch, n_ch, n_f), single) from realise_psd's accepted forms."""
    f = np.asarray(frequency_hz, dtype=float)
    if (
        f.ndim != 1
        or f.size < 2
        or np.any(np.diff(f) <= 0)
        or f[0] < 0
        or not np.all(np.isfinite(f))
    ):
        raise ConfigError("frequency_hz must be a strictly increasing 1-D array >= 0 (>= 2 points)")
    s = np.asarray(psd)
    single = s.ndim == 1
    if single:
        s = s[None, None, :]
    elif s.ndim == 2:
        d = np.zeros((s.shape[0], s.shape[0], s.shape[1]), dtype=complex)
        d[np.arange(s.shape[0]), np.arange(s.shape[0])] = s
        s = d
    if s.ndim != 3 or s.shape[0] != s.shape[1] or s.shape[2] != f.size:
        raise ConfigError(
            f"psd has shape {np.shape(psd)}; accepted (n_f,), (n_ch, n_f), (n_ch, n_ch, n_f) "
            f"with n_f = {f.size}"
        )
    if not np.all(np.isfinite(s)):
        raise ConfigError("psd must be finite")
    check_cross_psd(s, name="psd")
    return f, s, single


def _band_edges(n_time, time_step):
    df = 1.0 / (n_time * time_step)
    return df, df * (np.arange(n_time // 2) + 0.5)


def representable_fraction(frequency_hz, psd, n_time, time_step):
    """Fraction of each channel's target variance that :func:`realise_psd` can represent.

    The realisation holds the target's integral over ``[Δf/2, (n_time/2 − ½) Δf]``,
    ``Δf = 1/(n_time Δt)``; below ``Δf/2`` (longer than the record) and above the last bin
    (beyond Nyquist) the target is lost.

    Parameters
    ----------
    frequency_hz, psd
        As in :func:`realise_psd`.
    n_time : int
    time_step : float
        [s].

    Returns
    -------
    ndarray, shape (n_ch,)
        ``∫_band G_ii / ∫ G_ii`` [-] (1 for a zero channel).
    """
    f, s, _ = _target(frequency_hz, psd)
    _, edges = _band_edges(n_time, time_step)
    diag = np.real(np.einsum("iif->if", s))
    total = _cumulative(f, diag, np.array([f[-1]]))[:, 0]
    c = _cumulative(f, diag, edges[[0, -1]])
    kept = c[:, 1] - c[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(total > 0, kept / total, 1.0)


def realise_psd(
    frequency_hz,
    psd,
    n_time,
    time_step,
    rng,
    *,
    n_samples=1,
    method="phase",
    truncate=False,
):
    """Realisations of a stationary zero-mean process with a one-sided (cross-)PSD.

    Parameters
    ----------
    frequency_hz : array_like, shape (n_f,)
        Increasing frequencies [Hz] of the target, >= 0.
    psd : array_like
        One-sided target [unit²/Hz]: shape (n_f,) (one channel), (n_ch, n_f) (uncorrelated
        channels) or (n_ch, n_ch, n_f) (Hermitian positive semi-definite cross-PSD matrices,
        ordering ``S[i, j] ∝ E[X_i conj X_j]``; checked, ConfigError otherwise).
    n_time : int
        Samples per realisation, even, >= 4.
    time_step : float
        ``Δt`` [s], > 0.
    rng : numpy.random.Generator
        Source of the random phases / amplitudes.
    n_samples : int
        Number of realisations, >= 1.
    method : {"phase", "gaussian"}
        Random phases or complex Gaussian amplitudes (module docstring).
    truncate : bool
        The realisation represents the target over ``[Δf/2, (n_time/2 − ½) Δf]`` only. By
        default more than :data:`LOST_TOLERANCE` (0.1 %) of a channel's variance outside
        that band is a ConfigError naming the ``time_step`` / ``n_time`` needed; with
        ``truncate=True`` the target is cut to the band (the fraction kept is
        :func:`representable_fraction`).

    Returns
    -------
    ndarray, shape (n_samples, n_time) for a single channel, else (n_samples, n_ch, n_time)
        The time histories [unit] at ``t = 0, Δt, ..., (n_time − 1) Δt``.
    """
    if not isinstance(rng, np.random.Generator):
        raise ConfigError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
    if method not in REALISATION_METHODS:
        raise ConfigError(f"method = {method!r} is not accepted; accepted: {REALISATION_METHODS}")
    if not (
        isinstance(n_time, int | np.integer)
        and not isinstance(n_time, bool)
        and n_time >= 4
        and n_time % 2 == 0
    ):
        raise ConfigError(f"n_time must be an even integer >= 4, got {n_time!r}")
    if not (isinstance(n_samples, int | np.integer) and not isinstance(n_samples, bool)):
        raise ConfigError(f"n_samples must be an integer >= 1, got {n_samples!r}")
    if n_samples < 1:
        raise ConfigError(f"n_samples must be an integer >= 1, got {n_samples!r}")
    try:
        dt = float(time_step)
    except (TypeError, ValueError):
        raise ConfigError(f"time_step must be a number > 0 s, got {time_step!r}") from None
    if not (np.isfinite(dt) and dt > 0):
        raise ConfigError(f"time_step must be finite and > 0 s, got {time_step!r}")
    if not isinstance(truncate, bool | np.bool_):
        raise ConfigError(f"truncate must be True or False, got {truncate!r}")
    f, s, single = _target(frequency_hz, psd)
    if not truncate:
        kept = representable_fraction(f, s, n_time, dt)
        if np.any(kept < 1.0 - LOST_TOLERANCE):
            df, edges = _band_edges(n_time, dt)
            diag = np.real(np.einsum("iif->if", s))
            live = np.flatnonzero(np.any(diag > 0, axis=0))
            f_lo, f_hi = f[max(live[0] - 1, 0)], f[min(live[-1] + 1, f.size - 1)]
            raise ConfigError(
                f"realise_psd keeps only {100 * kept.min():.2f} % of the target variance: "
                f"the representable band [Δf/2, (n_time/2 − ½)Δf] = [{edges[0]:.4g}, "
                f"{edges[-1]:.4g}] Hz (time_step = {dt:g} s, n_time = {n_time}) misses part of "
                f"the target, which is non-zero on [{f_lo:.4g}, {f_hi:.4g}] Hz; need "
                f"time_step <= {(1 - 1 / n_time) / (2 * f_hi):.4g} s and n_time * time_step "
                f">= {1 / (2 * f_lo) if f_lo > 0 else float('inf'):.4g} s (or a target that "
                "falls to zero at its ends), or pass truncate=True"
            )
    n_ch = s.shape[0]
    df, edges = _band_edges(n_time, dt)
    fk = df * np.arange(1, n_time // 2)
    g = _bin_average(f, s.reshape(n_ch * n_ch, f.size), edges).reshape(n_ch, n_ch, fk.size)
    root = psd_factor(g * df)  # (n_ch, n_ch, K)
    shape = (n_samples, n_ch, fk.size)
    if method == "phase":
        z = np.exp(2j * np.pi * rng.random(shape))
    else:
        z = (rng.standard_normal(shape) + 1j * rng.standard_normal(shape)) / np.sqrt(2.0)
    coeff = np.einsum("ijk,sjk->sik", root, z)  # (n_samples, n_ch, K)
    spectrum = np.zeros((n_samples, n_ch, n_time // 2 + 1), dtype=complex)
    # irfft: x[n] = (1/N) [X_0 + 2 Re Σ X_k e^{i2πkn/N} + ...]; want √2 Re Σ c_k e^{...}
    spectrum[:, :, 1 : n_time // 2] = coeff * (n_time / np.sqrt(2.0))
    x = np.fft.irfft(spectrum, n=n_time, axis=-1)
    return x[:, 0, :] if single else x
