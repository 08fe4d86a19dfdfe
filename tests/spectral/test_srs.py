"""Shock response spectra (rpvuq.spectral.srs) against a second method, an ODE solution and
their invariants.

- The former implementation (``scipy.signal.lfilter`` per frequency on the record padded with
  zeros for two periods of the lowest frequency, the same coefficients): equal to round-off.
  The bound: each step rounds a few terms of size |y| (relative eps), and the recursion carries
  an error on for about 1/(1 − E) = 1/(ζ ω_n Δt) steps, so the difference is at most
  ~8 eps / (ζ ω_min Δt) of the largest value.
- The recursion is exact at the samples for a base acceleration linear between them: a
  half-sine pulse, sampled and joined linearly, integrated by ``solve_ivp`` (DOP853,
  rtol 1e-11, one sample interval at a time so that no step straddles a kink), the absolute
  acceleration −(2ζω ż + ω² z) at the samples of the record and of its residual vibration;
  agreement to 1e-8 of the peak (the ODE solver's tolerance, with margin).
- Linearity: SRS(c x) = |c| SRS(x) (bit for bit for c = ±2^k, where scaling is exact).
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.signal import lfilter

from rpvuq.errors import ConfigError
from rpvuq.spectral import shock_response_spectrum, srs_coefficients

EPS = np.finfo(float).eps


def _lfilter_srs(x, dt, f, q):
    """The former implementation: one lfilter per frequency over the zero-padded record."""
    zeta = 0.5 / q
    n_pad = int(np.ceil(2.0 / (f.min() * dt)))
    padded = np.concatenate([x, np.zeros((*x.shape[:-1], n_pad))], axis=-1)
    out = np.empty((*x.shape[:-1], f.size))
    for i, fn in enumerate(f):
        wn = 2.0 * np.pi * fn
        e = np.exp(-zeta * wn * dt)
        k = wn * np.sqrt(1.0 - zeta**2) * dt
        c, s = e * np.cos(k), e * np.sin(k)
        sp = s / k
        b = [1.0 - sp, 2.0 * (sp - c), e * e - sp]
        a = [1.0, -2.0 * c, e * e]
        out[..., i] = np.abs(lfilter(b, a, padded, axis=-1)).max(axis=-1)
    return out


def _roundoff(dt, f, q):
    """The round-off bound of the module docstring, relative to the largest value."""
    return 8.0 * EPS / ((0.5 / q) * 2.0 * np.pi * f.min() * dt)


@pytest.mark.parametrize("q", [10.0, 3.0, 50.0])
def test_equals_the_lfilter_recursion(q):
    dt = 2.5e-4
    f = 5.0 * 2.0 ** (np.arange(80) / 12.0)  # 5-485 Hz, twelfth octaves
    rng = np.random.default_rng(1)
    x = rng.standard_normal((3, 2, 1500))
    x[0, 0, 700:] = 0.0  # a shock then silence: the peak of some frequencies in the residual
    ref = _lfilter_srs(x, dt, f, q)
    got = shock_response_spectrum(x, dt, f, q)
    assert got.shape == (3, 2, f.size)
    assert np.abs(got - ref).max() <= _roundoff(dt, f, q) * ref.max()


def _ode_srs(samples, dt, fn, q, n_pad):
    """The maximax absolute acceleration from solve_ivp on the linear interpolant."""
    zeta, wn = 0.5 / q, 2.0 * np.pi * fn
    a = np.concatenate([[0.0], samples, np.zeros(n_pad)])  # at rest before the first sample
    state, peak = np.zeros(2), 0.0
    for k in range(1, a.size):
        slope = (a[k] - a[k - 1]) / dt

        def rhs(t, s, k=k, slope=slope):
            base = a[k - 1] + slope * t
            return [s[1], -base - 2.0 * zeta * wn * s[1] - wn**2 * s[0]]

        sol = solve_ivp(rhs, (0.0, dt), state, method="DOP853", rtol=1e-11, atol=1e-16)
        state = sol.y[:, -1]
        peak = max(peak, abs(2.0 * zeta * wn * state[1] + wn**2 * state[0]))
    return peak


def test_exact_for_a_piecewise_linear_half_sine():
    dt, q = 1e-3, 10.0
    t = np.arange(40) * dt
    pulse = np.where(t < 0.011, 50.0 * np.sin(np.pi * t / 0.011), 0.0)  # 11 ms half-sine
    f = np.array([20.0, 45.0, 120.0])
    n_pad = int(np.ceil(2.0 / (f.min() * dt)))
    got = shock_response_spectrum(pulse, dt, f, q)
    ref = np.array([_ode_srs(pulse[1:], dt, fn, q, n_pad) for fn in f])
    # pulse[0] = 0: the ODE starts at rest at the first sample, as the filter does
    np.testing.assert_allclose(got, ref, rtol=1e-8)
    # the low frequencies see a short pulse: their peak is in the residual vibration
    assert got[0] < 50.0 < got[2]


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    c=st.floats(-1e3, 1e3).filter(lambda v: abs(v) > 1e-3),
    k=st.integers(-20, 20),
)
def test_linear_in_the_history(seed, c, k):
    dt, q = 1e-3, 10.0
    f = np.array([10.0, 33.0, 80.0, 125.0])
    x = np.random.default_rng(seed).standard_normal((2, 200))
    srs = shock_response_spectrum(x, dt, f, q)
    scaled = shock_response_spectrum(c * x, dt, f, q)
    assert np.abs(scaled - abs(c) * srs).max() <= _roundoff(dt, f, q) * abs(c) * srs.max()
    power = (-1.0) ** k * 2.0**k
    assert np.array_equal(shock_response_spectrum(power * x, dt, f, q), abs(power) * srs)


def test_lanes_are_independent_and_a_bad_lane_is_nan():
    f = np.array([10.0, 100.0])
    x = np.random.default_rng(2).standard_normal((3, 500))
    one = shock_response_spectrum(x[1], 1e-3, f)
    x[2, 7] = np.nan
    both = shock_response_spectrum(x, 1e-3, f)
    assert np.array_equal(both[1], one) and np.all(np.isnan(both[2]))


def test_critically_damped_is_the_limit():
    """Q = 0.5 (ζ = 1, ω_d = 0): S/K -> E; the SRS is continuous there."""
    f = np.array([10.0, 50.0])
    b, a = srs_coefficients(1e-3, f, 0.5)
    near = srs_coefficients(1e-3, f, 0.5 * (1 + 1e-10))
    np.testing.assert_allclose(b, near[0], atol=1e-8)
    np.testing.assert_allclose(a, near[1], atol=1e-8)
    # a unit step: the critically damped absolute acceleration is 1 + (ω t − 1) e^(−ω t),
    # largest at ω t = 2: 1 + e^-2 (the one-sample ramp shifts it by O((ω Δt)^2))
    x = np.ones(4000)
    x[0] = 0.0
    srs = shock_response_spectrum(x, 1e-4, f, 0.5)
    np.testing.assert_allclose(srs, 1.0 + np.exp(-2.0), rtol=1e-3)


def test_errors_name_the_arguments():
    x = np.zeros(10)
    with pytest.raises(ConfigError, match=r"acceleration: expected an array"):
        shock_response_spectrum(np.zeros((2, 0)), 1e-3, [10.0])
    with pytest.raises(ConfigError, match=r"dt = -1.0: expected a number > 0"):
        shock_response_spectrum(x, -1.0, [10.0])
    with pytest.raises(ConfigError, match=r"frequency_hz: expected frequencies in \(0, 1/\(8 dt"):
        shock_response_spectrum(x, 1e-3, [0.0, 10.0])
    with pytest.raises(ConfigError, match=r"q = 2000.0 is out of range"):
        shock_response_spectrum(x, 1e-3, [10.0], 2000.0)
