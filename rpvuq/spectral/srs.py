"""Shock response spectra: the maximax absolute acceleration of single-degree-of-freedom
oscillators on a base acceleration history.

The shock response spectrum (SRS) of a base acceleration history ``a(t)`` at natural frequency
``f_n`` is the largest absolute acceleration of an oscillator (damping ratio ``ζ = 1/(2Q)``) on
that base: maximax, i.e. over the history and the free (residual) vibration after it. It is
computed with Smallwood's ramp-invariant recursive filter (exact at the samples for a base
acceleration linear between them; D. O. Smallwood, "An improved recursive formula for
calculating shock response spectra", Shock and Vibration Bulletin 51, 1981): with
``E = exp(−ζ ω_n Δt)``, ``K = ω_d Δt``, ``C = E cos K``, ``S = E sin K``, ``S' = S/K`` (its
limit ``E`` at ``K = 0``, the critically damped ``Q = 0.5``),

    y[k] = 2C y[k−1] − E² y[k−2] + (1 − S') a[k] + 2(S' − C) a[k−1] + (E² − S') a[k−2],

from rest (``a`` and ``y`` zero before the first sample). The residual vibration is taken by
running the filter on over zeros for two periods of the lowest frequency (for every frequency).

The filter runs in its transposed direct form II, the operations in the order of
``scipy.signal.lfilter`` (so that the result is that of ``lfilter`` per frequency with the
same coefficients, to round-off and on common hardware bit for bit), in one compiled pass per
history (numba, ``cache=True``) that steps every frequency at each sample: the frequencies are
independent recursions, so the inner loop over them vectorises, and the maximum is kept as it
goes (nothing of length ``n_time`` is stored). Cost: about 9 flop per (history, frequency,
sample), samples counted with the residual's zeros.
"""

import numpy as np

from rpvuq.errors import ConfigError

__all__ = ["shock_response_spectrum", "srs_coefficients"]

#: Accepted quality factors Q = 1/(2ζ).
Q_RANGE = (0.5, 1000.0)


def srs_coefficients(dt, frequency_hz, q=10.0):
    """The ramp-invariant filter's coefficients (module docstring) per frequency.

    Parameters
    ----------
    dt : float
        Sample interval [s], > 0.
    frequency_hz : ndarray, shape (n_f,)
        Natural frequencies [Hz], > 0.
    q : float
        Quality factor Q = 1/(2ζ).

    Returns
    -------
    b, a : ndarray, shape (3, n_f)
        Numerator ``(1 − S', 2(S' − C), E² − S')`` and denominator ``(1, −2C, E²)`` [1].
    """
    f = np.asarray(frequency_hz, dtype=float)
    zeta = 0.5 / q
    wn = 2.0 * np.pi * f
    wd = wn * np.sqrt(1.0 - zeta**2)
    e = np.exp(-zeta * wn * dt)
    k = wd * dt
    c, s = e * np.cos(k), e * np.sin(k)
    with np.errstate(divide="ignore", invalid="ignore"):
        sp = np.where(k > 0.0, s / np.where(k > 0.0, k, 1.0), e)
    b = np.stack([1.0 - sp, 2.0 * (sp - c), e * e - sp])
    a = np.stack([np.ones_like(f), -2.0 * c, e * e])
    return b, a


def shock_response_spectrum(acceleration, dt, frequency_hz, q=10.0):
    """Maximax absolute-acceleration SRS of base acceleration histories (module docstring).

    Parameters
    ----------
    acceleration : array_like, shape (..., n_time)
        Base acceleration [m/s²] sampled every ``dt``, n_time >= 1 (from rest before it).
    dt : float
        Sample interval [s], > 0.
    frequency_hz : array_like, shape (n_f,)
        Natural frequencies [Hz], in (0, 1/(8 dt)] (the recursion's accuracy range).
    q : float
        Quality factor Q = 1/(2ζ), in [0.5, 1000].

    Returns
    -------
    ndarray, shape (..., n_f)
        The largest |absolute acceleration| of each oscillator [m/s²] (NaN for a history with a
        non-finite sample).

    Raises
    ------
    ConfigError
        Naming ``acceleration``, ``dt``, ``frequency_hz`` or ``q`` and the accepted range.
    """
    x = np.asarray(acceleration, dtype=float)
    f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    dt = _check_dt(dt)
    if x.ndim == 0 or x.shape[-1] == 0:
        raise ConfigError(
            f"acceleration: expected an array of shape (..., n_time) with n_time >= 1, got "
            f"shape {x.shape}"
        )
    top = 0.125 / dt
    if (
        f.ndim != 1
        or f.size == 0
        or not np.all(np.isfinite(f))
        or np.any(f <= 0)
        or np.any(f > top * (1 + 1e-9))
    ):
        raise ConfigError(
            f"frequency_hz: expected frequencies in (0, 1/(8 dt)] = (0, {top:g}] [Hz]"
        )
    if not (np.isfinite(q) and Q_RANGE[0] <= q <= Q_RANGE[1]):
        raise ConfigError(
            f"q = {q!r} is out of range: expected a number in [{Q_RANGE[0]:g}, {Q_RANGE[1]:g}]"
        )
    b, a = srs_coefficients(dt, f, q)
    n_pad = int(np.ceil(2.0 / (f.min() * dt)))
    lanes = np.ascontiguousarray(x.reshape(-1, x.shape[-1]))
    out = np.empty((lanes.shape[0], f.size))
    _kernel()(lanes, n_pad, b[0], b[1], b[2], a[1], a[2], out)
    bad = ~np.all(np.isfinite(lanes), axis=-1)
    out[bad] = np.nan
    return out.reshape(*x.shape[:-1], f.size)


def _check_dt(dt):
    try:
        value = float(dt)
    except (TypeError, ValueError):
        value = float("nan")
    if not (np.isfinite(value) and value > 0):
        raise ConfigError(f"dt = {dt!r}: expected a number > 0 [s]")
    return value


_KERNEL = []


def _kernel():
    """The compiled pass (numba imported here, lazily, so that importing the package does not
    load it)."""
    if not _KERNEL:
        from numba import njit

        @njit(cache=True)
        def kernel(x, n_pad, b0, b1, b2, a1, a2, out):
            # transposed direct form II, the operations in lfilter's order:
            # y = z0 + b0 x; z0 = (z1 + x b1) − y a1; z1 = x b2 − y a2
            n_lanes, n_time = x.shape
            n_f = b0.size
            z0 = np.empty(n_f)
            z1 = np.empty(n_f)
            peak = np.empty(n_f)
            for h in range(n_lanes):
                z0[:] = 0.0
                z1[:] = 0.0
                peak[:] = 0.0
                for k in range(n_time + n_pad):
                    xk = x[h, k] if k < n_time else 0.0
                    for i in range(n_f):
                        y = z0[i] + b0[i] * xk
                        z0[i] = z1[i] + xk * b1[i] - y * a1[i]
                        z1[i] = xk * b2[i] - y * a2[i]
                        peak[i] = max(peak[i], abs(y))
                out[h, :] = peak

        _KERNEL.append(kernel)
    return _KERNEL[0]
