"""The thrust scale for an exit velocity (ThrustProfile.for_exit) and its root finder
(bracketed_root: known roots, scipy's brentq, a jump)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rpvuq.errors import ConfigError
from rpvuq.excitation.thrust import G, ThrustCurve, ThrustProfile, thrust_scale_for_exit
from rpvuq.excitation.thrust_scale import bracketed_root


@pytest.mark.parametrize("exit_velocity", [36.0, 40.0])
def test_for_exit_hits_exit_velocity(exit_velocity):
    p = ThrustProfile.for_exit(exit_velocity, 14.0, x0=0.5)
    t_exit = p.time_at(14.5)
    assert float(p.velocity(t_exit)) == pytest.approx(exit_velocity, rel=1e-6)
    assert p.exit_velocity == pytest.approx(exit_velocity, rel=1e-10)
    assert float(p.position(p.exit_time)) == pytest.approx(14.5, rel=1e-12)
    # an independent check of the whole integration: work-energy balance over the run
    tt = np.linspace(p.break_time, t_exit, 40001)
    v = p.velocity(tt)
    power = (p.thrust_force(tt) - p.resistance(tt)) * v
    work = np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(tt))
    assert 0.5 * p.mass * exit_velocity**2 == pytest.approx(work, rel=1e-6)


def test_thrust_scale_for_exit_against_the_constant_thrust_closed_form():
    """Constant thrust F from t = 0, no pin, no drag: v² = 2 (s F/m − μ_r g) L, so
    s = (v²/(2L) + μ_r g) m / F. RK4 is exact for a constant acceleration; Brent stops at
    xtol 1e-14 on s ~ 1, so s agrees to ~1e-13 relative (1e-11 allowed)."""
    m, f, mu, run, v = 300.0, 1.0e4, 0.01, 12.0, 30.0
    curve = ThrustCurve([0.0, 5.0], [f, f])
    kw = dict(thrust=curve, mass=m, pin_strength=0.0, static_friction=0.0, drag_area=0.0)
    kw["rolling_friction"] = mu
    s = thrust_scale_for_exit(v, run, motion=ThrustProfile, **kw)
    assert s == pytest.approx((v**2 / (2 * run) + mu * G) * m / f, rel=1e-11)
    p = ThrustProfile.for_exit(v, run, **kw)
    assert p.thrust_scale == s
    with pytest.raises(ConfigError, match="scale_bracket"):
        thrust_scale_for_exit(v, run, motion=ThrustProfile, scale_bracket=(2.0, 1.0), **kw)
    with pytest.raises(ConfigError, match="no thrust scale in scale_bracket"):
        thrust_scale_for_exit(v, run, motion=ThrustProfile, scale_bracket=(0.01, 0.02), **kw)
    with pytest.raises(ConfigError, match="exit_velocity"):
        thrust_scale_for_exit(-1.0, run, motion=ThrustProfile, **kw)


def test_an_exit_velocity_below_the_pin_break_leap_is_refused_naming_the_least_reached():
    """Below a least exit speed no scale works: the scale that just breaks the pin already
    gives it (the speed leaps from "not moving" to it). The refusal names that speed; a speed
    a little above it is met. (Before, the root search returned the leap's scale and a profile
    that exited faster than asked, without a word.)"""
    with pytest.raises(ConfigError, match="is not reached by any thrust scale") as info:
        ThrustProfile.for_exit(25.0, 14.4)
    least = float(str(info.value).split("the exit speed is already ")[1].split(" m/s")[0])
    assert 25.0 < least < 40.0
    profile = ThrustProfile.for_exit(least + 0.1, 14.4)
    assert profile.exit_velocity == pytest.approx(least + 0.1, rel=1e-10)
    # least=True (a constant-acceleration launch's clock): the least scale's profile instead
    assert ThrustProfile.for_exit(25.0, 14.4, least=True).exit_velocity == pytest.approx(
        least, rel=1e-3
    )
    with pytest.raises(ConfigError, match="least = 'yes' is not accepted"):
        ThrustProfile.for_exit(25.0, 14.4, least="yes")


# --- bracketed_root --------------------------------------------------------------------------


@settings(max_examples=60, deadline=None)
@given(
    root=st.floats(-50.0, 50.0),
    kind=st.sampled_from(["cubic", "tanh", "exp", "step"]),
    width=st.floats(1e-3, 100.0),
    where=st.floats(0.01, 0.99),
)
def test_bracketed_root_finds_the_sign_change(root, kind, width, where):
    """Against the known root of increasing functions (smooth, nearly flat far from the root,
    exponential, and a jump), with the bracket anywhere around it: the result lies within the
    tolerance (xtol + rtol |x|, plus the one rounding of the bracket's ends) of the root, in
    no more than three times the evaluations bisection needs (the guard's bound)."""
    f = {
        "cubic": lambda x: (x - root) ** 3 + (x - root),
        "tanh": lambda x: np.tanh(3.0 * (x - root)),
        "exp": lambda x: np.expm1(x - root),
        "step": lambda x: 1.0 if x >= root else -1.0,
    }[kind]
    a, b = root - where * width, root + (1.0 - where) * width
    calls = []

    def counted(x):
        calls.append(x)
        return float(f(x))

    xtol = 1e-12
    x = bracketed_root(counted, a, b, xtol=xtol)
    tol = xtol + 4 * np.finfo(float).eps * abs(x) + 4 * np.spacing(max(abs(a), abs(b)))
    assert abs(x - root) <= tol
    assert len(calls) <= 2 + 3 * (np.log2(width / xtol) + 4)  # halves at least every 3 steps


def test_bracketed_root_agrees_with_brentq_in_as_few_evaluations():
    """On a smooth root the count of evaluations is that of scipy's Brent (within 3)."""
    from scipy.optimize import brentq

    def f(x):
        return np.cos(x) - x  # root 0.7390851332151607

    counts = []
    x = bracketed_root(lambda v: counts.append(v) or f(v), 0.0, 2.0, xtol=1e-14)
    ref, info = brentq(f, 0.0, 2.0, xtol=1e-14, full_output=True)
    assert x == pytest.approx(ref, abs=2e-14)
    assert len(counts) <= info.function_calls + 3


def test_bracketed_root_refuses_a_bracket_without_a_sign_change():
    with pytest.raises(ConfigError, match="have the same sign"):
        bracketed_root(lambda x: x * x + 1.0, -1.0, 1.0)
    with pytest.raises(ConfigError, match="expected a < b"):
        bracketed_root(lambda x: x, 1.0, -1.0)
