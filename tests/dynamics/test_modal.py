"""Tests of rpvuq.dynamics.modal: exact integration of uncoupled modal equations.

References are closed-form single-degree-of-freedom solutions (free vibration, step, ramp,
harmonic load, rigid-body polynomial), scipy's continuous-time ``lsim`` (linear interpolation of
the input, computed with a matrix exponential), and a first-order-hold discretisation by
``scipy.signal.cont2discrete`` run through ``lfilter``/``dlsim``. Tolerances are stated per test,
relative to the largest magnitude of the reference history.
"""

import numpy as np
import pytest
import scipy.linalg
import scipy.signal
from hypothesis import given, settings
from hypothesis import strategies as st

from rpvuq.dynamics.modal import (
    BACKENDS,
    ModalHistory,
    integrate_modal,
    step_coefficients,
)
from rpvuq.errors import ConfigError

ENGINES = ["numba", "numpy"]


def rel_err(actual, expected):
    return np.max(np.abs(actual - expected)) / np.max(np.abs(expected))


def homogeneous(omega, zeta, t, x0, v0):
    """Free damped response e^{-ζωt}(A cos ω_d t + B sin ω_d t) and its derivative."""
    wd = omega * np.sqrt(1.0 - zeta**2)
    a = x0
    b = (v0 + zeta * omega * x0) / wd
    e = np.exp(-zeta * omega * t)
    c, s = np.cos(wd * t), np.sin(wd * t)
    x = e * (a * c + b * s)
    v = e * ((-zeta * omega) * (a * c + b * s) + wd * (-a * s + b * c))
    return x, v


def response(omega, zeta, t, particular, q0=0.0, qd0=0.0):
    """Particular solution plus the homogeneous part that meets q0, qd0."""
    xp, vp = particular(t)
    xp0, vp0 = particular(np.zeros(1))
    xh, vh = homogeneous(omega, zeta, t, q0 - xp0[0], qd0 - vp0[0])
    return xp + xh, vp + vh


def taylor_response(omega, zeta, t, load_derivatives, q0=0.0, qd0=0.0, terms=40):
    """Taylor series of the solution about t = 0 for a polynomial load (for ω t < 1).

    The derivatives at 0 follow q⁽ⁿ⁺²⁾ = f⁽ⁿ⁾ - 2ζω q⁽ⁿ⁺¹⁾ - ω² q⁽ⁿ⁾; no cancellation arises
    when ω t is small, where the closed forms lose digits.
    """
    d = np.zeros(terms + 2)
    d[0], d[1] = q0, qd0
    for n in range(terms):
        fn = load_derivatives[n] if n < len(load_derivatives) else 0.0
        d[n + 2] = fn - 2 * zeta * omega * d[n + 1] - omega**2 * d[n]
    x = np.zeros_like(t)
    v = np.zeros_like(t)
    fact = 1.0
    for n in range(terms + 1):
        if n:
            fact *= n
        x += d[n] * t**n / fact
        v += d[n + 1] * t**n / fact
    return x, v


STEPS = [1e-7, 0.01, 0.9, 1.1, 10.0, 37.0]  # ω Δt: tiny, both sides of the series switch, > 2π


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("w", STEPS)
@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.7, 0.999])
def test_free_vibration_matches_closed_form(engine, w, zeta):
    """Free damped vibration from q0, qd0; exact for any step: tolerance 1e-12 relative.

    Velocity and acceleration errors are relative to max(|v|, ω max|q|) and max(|a|, ω² max|q|),
    the natural scales when a heavily damped response has all but died out after one step.
    """
    omega = 7.0
    dt = w / omega
    nt = 60
    t = dt * np.arange(nt)
    q0, qd0 = 0.3, -2.0
    x, v = homogeneous(omega, zeta, t, q0, qd0)
    force = np.zeros((1, nt))
    h = integrate_modal([omega], zeta, force, dt, [q0], [qd0], backend=engine)
    scale_x = np.max(np.abs(x))
    assert np.max(np.abs(h.q[0] - x)) <= 1e-12 * scale_x
    assert np.max(np.abs(h.qd[0] - v)) <= 1e-12 * max(np.max(np.abs(v)), omega * scale_x)
    a = -2 * zeta * omega * v - omega**2 * x
    assert np.max(np.abs(h.qdd[0] - a)) <= 1e-12 * max(np.max(np.abs(a)), omega**2 * scale_x)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("w", STEPS)
@pytest.mark.parametrize("zeta", [0.0, 0.04, 0.999])
def test_step_and_ramp_loads_exact(engine, w, zeta):
    """Step load F0 and ramp r t from rest, also with Δt > period: tolerance 1e-12 relative.

    Reference: the closed forms, or their Taylor series where ω t < 1 (tiny steps). Velocity
    errors are relative to max(|v|, ω max|q|).
    """
    omega, f0, r = 3.0, 2.5, 4.0
    dt = w / omega
    nt = 50
    t = dt * np.arange(nt)

    def step(t):
        return np.full_like(t, f0 / omega**2), np.zeros_like(t)

    def ramp(t):
        return r / omega**2 * (t - 2 * zeta / omega), np.full_like(t, r / omega**2)

    force = np.stack([np.full(nt, f0), r * t])[None]  # (1 sample, 2 modes, nt)
    h = integrate_modal([omega, omega], zeta, force, dt, backend=engine)
    for mode, (particular, derivatives) in enumerate([(step, [f0]), (ramp, [0.0, r])]):
        if omega * t[-1] < 1.0:
            x, v = taylor_response(omega, zeta, t, derivatives)
        else:
            x, v = response(omega, zeta, t, particular)
        assert rel_err(h.q[0, mode], x) < 1e-12
        assert rel_err(h.qd[0, mode], v) < 1e-12


@pytest.mark.parametrize("engine", ENGINES)
def test_harmonic_load_converges_second_order(engine):
    """Sampled harmonic load: the error → 0 as Δt² (ratio 4 ± 0.4 per halving of Δt).

    The error is that of interpolating the load linearly, about (Ω Δt)²/8 ≈ 5e-5 of the
    response at the finest step (Ω Δt = 0.02): required below 1e-4 there.
    """
    omega, zeta, big_omega, amp = 2 * np.pi * 3.0, 0.05, 2 * np.pi * 1.3, 10.0
    duration = 2.0

    def particular(t):
        den = (omega**2 - big_omega**2) ** 2 + (2 * zeta * omega * big_omega) ** 2
        cs = amp * (omega**2 - big_omega**2) / den
        cc = -amp * 2 * zeta * omega * big_omega / den
        x = cs * np.sin(big_omega * t) + cc * np.cos(big_omega * t)
        v = big_omega * (cs * np.cos(big_omega * t) - cc * np.sin(big_omega * t))
        return x, v

    errors = []
    for n in (200, 400, 800):
        t = np.linspace(0.0, duration, n + 1)
        dt = t[1] - t[0]
        h = integrate_modal([omega], zeta, amp * np.sin(big_omega * t)[None], dt, backend=engine)
        x, _ = response(omega, zeta, t, particular)
        errors.append(rel_err(h.q[0], x))
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert np.all(np.abs(ratios - 4.0) < 0.4), ratios
    assert errors[-1] < 1e-4


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("dt", [1e-3, 0.37, 25.0])
def test_rigid_body_mode_is_exact_polynomial(engine, dt):
    """ω = 0, f = a + b t: q = q0 + qd0 t + a t²/2 + b t³/6 exactly (tolerance 1e-13 relative)."""
    nt = 40
    t = dt * np.arange(nt)
    a, b, q0, qd0 = 1.5, -0.7, 0.2, 3.0
    h = integrate_modal([0.0], 0.04, (a + b * t)[None], dt, [q0], [qd0], backend=engine)
    x = q0 + qd0 * t + a * t**2 / 2 + b * t**3 / 6
    v = qd0 + a * t + b * t**2 / 2
    assert rel_err(h.q[0], x) < 1e-13
    assert rel_err(h.qd[0], v) < 1e-13
    assert rel_err(h.qdd[0], a + b * t) < 1e-13


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("w", [0.3, 2.0, 9.0])
def test_piecewise_linear_load_equals_superposed_ramps(engine, w):
    """Random piecewise-linear load = F0 step + ramps of the slope changes (analytic).

    The reference superposes the closed-form step response and the delayed closed-form ramp
    responses. Tolerance 1e-11 relative (the superposition of growing ramps itself loses a few
    digits); Δt up to 1.4 periods.
    """
    rng = np.random.default_rng(3)
    omega, zeta = 5.0, 0.03
    dt = w / omega
    nt = 30
    t = dt * np.arange(nt)
    f = rng.standard_normal(nt)
    slopes = np.diff(f) / dt
    kinks = np.diff(slopes, prepend=0.0)  # slope change at t_0 … t_{nt-2}

    def ramp_response(tau):
        x = np.zeros_like(tau)
        on = tau > 0
        xp, _ = response(
            omega,
            zeta,
            tau[on],
            lambda s: (1 / omega**2 * (s - 2 * zeta / omega), np.full_like(s, 1 / omega**2)),
        )
        x[on] = xp
        return x

    x, _ = response(omega, zeta, t, lambda s: (np.full_like(s, f[0] / omega**2), 0 * s))
    for k, kink in enumerate(kinks):
        x = x + kink * ramp_response(t - t[k])
    h = integrate_modal([omega], zeta, f[None], dt, backend=engine)
    assert rel_err(h.q[0], x) < 1e-11


def test_agrees_with_scipy_lsim():
    """scipy.signal.lsim (linear input interpolation, matrix exponential): 1e-10 relative."""
    rng = np.random.default_rng(7)
    omega = np.array([0.0, 0.5, 12.0, 80.0])
    zeta = np.array([0.0, 0.02, 0.3, 0.9])
    nt, dt = 300, 0.01
    t = dt * np.arange(nt)
    force = rng.standard_normal((4, nt))
    q0, qd0 = rng.standard_normal(4), rng.standard_normal(4)
    h = integrate_modal(omega, zeta, force, dt, q0, qd0)
    for i in range(4):
        a = np.array([[0.0, 1.0], [-(omega[i] ** 2), -2 * zeta[i] * omega[i]]])
        sys = (a, np.array([[0.0], [1.0]]), np.eye(2), np.zeros((2, 1)))
        _, y, _ = scipy.signal.lsim(sys, force[i], t, X0=[q0[i], qd0[i]])
        assert rel_err(h.q[i], y[:, 0]) < 1e-10
        assert rel_err(h.qd[i], y[:, 1]) < 1e-10


def test_agrees_with_first_order_hold_lfilter():
    """cont2discrete('foh') + ss2tf + lfilter, and dlsim, from rest with f_0 = 0: 1e-9 relative.

    The transfer-function form is less well conditioned than the state form, hence 1e-9.
    """
    rng = np.random.default_rng(11)
    omega = np.array([5.0, 40.0, 300.0])
    zeta = np.array([0.0, 0.05, 0.5])
    nt, dt = 400, 0.004
    force = rng.standard_normal((2, 3, nt))
    force[..., 0] = 0.0
    h = integrate_modal(omega, zeta, force, dt)
    for i in range(3):
        a = np.array([[0.0, 1.0], [-(omega[i] ** 2), -2 * zeta[i] * omega[i]]])
        sys = (a, np.array([[0.0], [1.0]]), np.eye(2), np.zeros((2, 1)))
        ad, bd, cd, dd, _ = scipy.signal.cont2discrete(sys, dt, method="foh")
        num, den = scipy.signal.ss2tf(ad, bd, cd[:1], dd[:1])
        q_ref = scipy.signal.lfilter(num[0], den, force[:, i], axis=-1)
        assert rel_err(h.q[:, i], q_ref) < 1e-9
        for s in range(2):
            _, y, _ = scipy.signal.dlsim((ad, bd, cd, dd, dt), force[s, i])
            assert rel_err(h.qd[s, i], y[:, 1]) < 1e-9


def test_step_coefficients_match_augmented_matrix_exponential():
    """Coefficients vs scipy.linalg.expm of the 4 × 4 hold system: 1e-12 (entries ≥ 1e-3 of max)."""
    for w in [0.05, 0.8, 1.0, 1.3, 6.0]:
        for zeta in [0.0, 0.1, 0.8]:
            dt, omega = 0.02, w / 0.02
            c = step_coefficients([omega], zeta, dt)
            f = np.zeros((4, 4))
            f[0, 1], f[1, 0], f[1, 1], f[1, 2], f[2, 3] = 1, -(omega**2), -2 * zeta * omega, 1, 1
            e = scipy.linalg.expm(f * dt)  # states q, q̇, f, ḟ
            got = [c.a11, c.a12, c.a21, c.a22, c.b_hold, c.b_ramp * dt, c.c_hold, c.c_ramp * dt]
            got = np.array(got)[:, 0]
            ref = np.array([e[0, 0], e[0, 1], e[1, 0], e[1, 1], e[0, 2], e[0, 3], e[1, 2], e[1, 3]])
            # transition, then q and q̇ from a constant load and from a load slope
            assert np.allclose(got, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())


def test_tiny_frequency_has_no_cancellation():
    """ω Δt = 1e-9 (nearly rigid) under a step: equals the Taylor series to 1e-12, no blow-up."""
    dt, nt, omega, zeta = 0.01, 1000, 1e-7, 0.5
    t = dt * np.arange(nt)
    h = integrate_modal([omega], zeta, np.ones((1, nt)), dt, [1.0], [0.0])
    x, v = taylor_response(omega, zeta, t, [1.0], q0=1.0)
    assert rel_err(h.q[0], x) < 1e-12
    assert rel_err(h.qd[0], v) < 1e-12


@pytest.mark.parametrize("nt", [1, 2, 63, 64, 65, 200, 1001])
def test_backends_agree(nt):
    """numba lane kernel and numpy blocked kernel: same samples to 1e-13 relative."""
    rng = np.random.default_rng(nt)
    omega = np.r_[0.0, rng.uniform(0.0, 2000.0, 6)]
    zeta = rng.uniform(0.0, 0.99, 7)
    force = rng.standard_normal((3, 2, 7, nt))
    q0, qd0 = rng.standard_normal((3, 2, 7)), rng.standard_normal((2, 7))
    a = integrate_modal(omega, zeta, force, 1e-3, q0, qd0, backend="numba")
    b = integrate_modal(omega, zeta, force, 1e-3, q0, qd0, backend="numpy")
    for name in ("q", "qd", "qdd"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == force.shape
        assert np.max(np.abs(x - y)) <= 1e-13 * np.max(np.abs(y))


@pytest.mark.parametrize("engine", ENGINES)
def test_output_subsets_equal_full_result(engine):
    """Requesting only some histories gives identical values and None for the rest."""
    rng = np.random.default_rng(5)
    force = rng.standard_normal((2, 3, 150))
    omega, zeta = np.array([0.0, 30.0, 400.0]), 0.05
    full = integrate_modal(omega, zeta, force, 1e-3, backend=engine)
    only_q = integrate_modal(omega, zeta, force, 1e-3, outputs="q", backend=engine)
    only_a = integrate_modal(omega, zeta, force, 1e-3, outputs=("qdd",), backend=engine)
    assert only_q.qd is None and only_q.qdd is None
    assert only_a.q is None and only_a.qd is None
    np.testing.assert_array_equal(only_q.q, full.q)
    np.testing.assert_array_equal(only_a.qdd, full.qdd)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"omega": [-1.0, 2.0]}, "omega"),
        ({"omega": [[1.0, 2.0]]}, "omega"),
        ({"zeta": 1.0}, "zeta"),
        ({"zeta": [0.1, 0.2, 0.3]}, "zeta"),
        ({"force": np.zeros((3, 10))}, "force"),
        ({"force": np.zeros(10)}, "force"),
        ({"force": np.zeros((2, 10), dtype=complex)}, "force"),
        ({"dt": 0.0}, "dt"),
        ({"dt": "fast"}, "dt"),
        ({"q0": np.zeros(3)}, "q0"),
        ({"qd0": [np.nan, 0.0]}, "qd0"),
        ({"outputs": ("q", "u")}, "outputs"),
        ({"outputs": ()}, "outputs"),
        ({"backend": "fortran"}, "backend"),
    ],
)
def test_bad_arguments_raise_config_error(kwargs, match):
    args = {"omega": [1.0, 2.0], "zeta": 0.05, "force": np.zeros((2, 10)), "dt": 0.01}
    args.update(kwargs)
    with pytest.raises(ConfigError, match=match):
        integrate_modal(**args)
    assert "numpy" in BACKENDS


modes = st.integers(1, 4)


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    m=modes,
    nt=st.integers(2, 140),
    alpha=st.floats(-3.0, 3.0),
    beta=st.floats(-3.0, 3.0),
)
def test_property_linearity(seed, m, nt, alpha, beta):
    """Response to α f₁ + β f₂ (and α, β times the initial states) = α r₁ + β r₂ (1e-12)."""
    rng = np.random.default_rng(seed)
    omega = rng.uniform(0.0, 500.0, m)
    zeta = rng.uniform(0.0, 0.9, m)
    f1, f2 = rng.standard_normal((2, m, nt))
    s1, s2 = rng.standard_normal((2, 2, m))
    r1 = integrate_modal(omega, zeta, f1, 2e-3, s1[0], s1[1])
    r2 = integrate_modal(omega, zeta, f2, 2e-3, s2[0], s2[1])
    r = integrate_modal(
        omega, zeta, alpha * f1 + beta * f2, 2e-3, alpha * s1[0] + beta * s2[0],
        alpha * s1[1] + beta * s2[1],
    )  # fmt: skip
    for name in ("q", "qd", "qdd"):
        combo = alpha * getattr(r1, name) + beta * getattr(r2, name)
        scale = np.max(np.abs(getattr(r1, name))) + np.max(np.abs(getattr(r2, name)))
        assert np.max(np.abs(getattr(r, name) - combo)) <= 1e-12 * 3 * scale


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), m=modes, nt=st.integers(2, 120), shift=st.integers(1, 90))
def test_property_time_invariance(seed, m, nt, shift):
    """A load delayed by `shift` samples (zeros before, from rest) gives the delayed response."""
    rng = np.random.default_rng(seed)
    omega = rng.uniform(0.0, 300.0, m)
    zeta = rng.uniform(0.0, 0.9, m)
    f = rng.standard_normal((m, nt))
    f[:, 0] = 0.0  # the load must start from zero for the zero prefix to be a delay
    delayed = np.concatenate([np.zeros((m, shift)), f], axis=1)
    for engine in ENGINES:
        r = integrate_modal(omega, zeta, f, 1e-3, backend=engine)
        rd = integrate_modal(omega, zeta, delayed, 1e-3, backend=engine)
        assert np.all(rd.q[:, :shift] == 0.0)
        scale = np.max(np.abs(r.q)) + 1e-300
        assert np.max(np.abs(rd.q[:, shift:] - r.q)) <= 1e-12 * scale


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n_batch=st.integers(2, 5), nt=st.integers(1, 150))
def test_property_batch_independence(seed, n_batch, nt):
    """A sample's response does not depend on the other samples of its batch (1e-14)."""
    rng = np.random.default_rng(seed)
    omega = np.array([0.0, 50.0, 700.0])
    force = rng.standard_normal((n_batch, 3, nt))
    q0 = rng.standard_normal((n_batch, 3))
    for engine in ENGINES:
        batch = integrate_modal(omega, 0.04, force, 1e-3, q0, backend=engine)
        pick = int(rng.integers(n_batch))
        alone = integrate_modal(omega, 0.04, force[pick], 1e-3, q0[pick], backend=engine)
        assert isinstance(alone, ModalHistory)
        for name in ("q", "qd", "qdd"):
            x, y = getattr(batch, name)[pick], getattr(alone, name)
            assert np.max(np.abs(x - y)) <= 1e-14 * (np.max(np.abs(y)) + 1e-300)


def test_backends_agree_on_a_large_batch():
    """Above about a million lane-steps the numba kernels run their lanes in parallel (below,
    on the calling thread): both sizes agree with the numpy kernel to 1e-13 relative, and the
    odd lane count leaves a last group short of lanes (of 4 in the scalar kernel, of 8 in the
    vector kernel of q alone, whose result equals the full one's)."""
    rng = np.random.default_rng(7)
    omega = np.r_[0.0, rng.uniform(0.0, 3000.0, 12)]
    zeta = rng.uniform(0.0, 0.9, 13)
    force = rng.standard_normal((11, 13, 8_000))  # 143 lanes x 8,000 steps = 1.1e6 lane-steps
    q0, qd0 = rng.standard_normal((11, 13)), rng.standard_normal((11, 13))
    for batch in (force, force[:1]):
        a = integrate_modal(omega, zeta, batch, 2e-4, q0[: len(batch)], qd0[: len(batch)])
        b = integrate_modal(
            omega, zeta, batch, 2e-4, q0[: len(batch)], qd0[: len(batch)], backend="numpy"
        )
        for name in ("q", "qd", "qdd"):
            x, y = getattr(a, name), getattr(b, name)
            assert np.max(np.abs(x - y)) <= 1e-13 * np.max(np.abs(y))
        alone = integrate_modal(
            omega, zeta, batch, 2e-4, q0[: len(batch)], qd0[: len(batch)], outputs="q"
        )
        np.testing.assert_array_equal(alone.q, a.q)


# --------------------------------------------------------------------------------------------
# q alone: whole groups of 8 lanes run in SIMD registers (rpvuq.dynamics.modal_lanes), 8 steps
# per chunk, the remaining steps and lanes on scalars


@pytest.mark.parametrize("nt", [1, 2, 8, 9, 10, 17, 64, 65, 203])
@pytest.mark.parametrize("n_batch", [1, 3, 4])
def test_q_alone_equals_the_full_result_bit_for_bit(nt, n_batch):
    """The vector kernel (q alone) rounds as the scalar kernel (all outputs): the two fused
    multiply-adds of a step are spelled out in both, so the samples are identical; 6 modes
    give 6, 18 and 24 lanes (no whole group of 8; two and a rest of 2; three), and nt covers
    no chunk, whole chunks of 8 steps and remainders of 1, 2 and 7 steps."""
    rng = np.random.default_rng(nt + 100 * n_batch)
    omega = np.r_[0.0, rng.uniform(0.0, 4000.0, 5)]
    zeta = rng.uniform(0.0, 0.99, 6)
    force = rng.standard_normal((n_batch, 6, nt))
    q0, qd0 = rng.standard_normal((2, n_batch, 6))
    alone = integrate_modal(omega, zeta, force, 1e-3, q0, qd0, outputs="q", backend="numba")
    full = integrate_modal(omega, zeta, force, 1e-3, q0, qd0, backend="numba")
    assert alone.qd is None and alone.qdd is None
    np.testing.assert_array_equal(alone.q, full.q)


@pytest.mark.parametrize("nt", [2, 9, 64, 65, 1001])
def test_q_alone_agrees_with_the_numpy_backend(nt):
    """24 lanes (3 groups of 8) of random modes (rigid, both sides of the series switch,
    ω Δt up to 4), q alone: the numba vector kernel and the numpy blocked kernel agree to
    1e-13 relative (round-off of two different evaluation orders over up to 1,000 steps)."""
    rng = np.random.default_rng(nt)
    omega = np.r_[0.0, rng.uniform(0.0, 4000.0, 7)]
    zeta = rng.uniform(0.0, 0.99, 8)
    force = rng.standard_normal((3, 8, nt))
    q0, qd0 = rng.standard_normal((2, 3, 8))
    a = integrate_modal(omega, zeta, force, 1e-3, q0, qd0, outputs="q", backend="numba").q
    b = integrate_modal(omega, zeta, force, 1e-3, q0, qd0, outputs="q", backend="numpy").q
    assert np.max(np.abs(a - b)) <= 1e-13 * np.max(np.abs(b))


@pytest.mark.parametrize("w", [1e-7, 0.9, 1.1, 37.0])
def test_q_alone_free_vibration_and_ramp_match_closed_forms(w):
    """16 lanes (two vector groups), q alone, 61 samples (7 chunks of 8 steps and 4 more):
    free vibration from (q0, qd0) in 8 lanes and a ramp load from rest in the other 8, with 8
    damping ratios; against the closed forms (their Taylor series where ω t < 1), 1e-12
    relative as the scalar tests above."""
    omega, nt, r = 3.0, 61, 4.0
    dt = w / omega
    t = dt * np.arange(nt)
    zeta = np.linspace(0.0, 0.95, 8)
    q0, qd0 = 0.3, -2.0
    force = np.zeros((2, 8, nt))
    force[1] = r * t
    init_q = np.array([np.full(8, q0), np.zeros(8)])
    init_v = np.array([np.full(8, qd0), np.zeros(8)])
    h = integrate_modal(np.full(8, omega), zeta, force, dt, init_q, init_v, outputs="q")
    for i, z in enumerate(zeta):
        free, _ = homogeneous(omega, z, t, q0, qd0)
        if omega * t[-1] < 1.0:
            ramp, _ = taylor_response(omega, z, t, [0.0, r])
        else:
            ramp, _ = response(
                omega,
                z,
                t,
                lambda s, z=z: (r / omega**2 * (s - 2 * z / omega), 0 * s + r / omega**2),
            )
        assert np.max(np.abs(h.q[0, i] - free)) <= 1e-12 * np.max(np.abs(free))
        assert rel_err(h.q[1, i], ramp) < 1e-12
