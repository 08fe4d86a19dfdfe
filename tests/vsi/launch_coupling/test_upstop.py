"""Up-stop contact with a clearance or a preload (rpvuq.vsi.scenarios.UpstopLaw in
rpvuq.vsi.launch_coupling): a single mass on a running spring with a gap spring above it against
the analytic static answer and an independent integration of its piecewise-linear equation of
motion; on the toy bodies, static equilibrium, the linear limit of a preload that never opens,
zero clearance and zero preload as today's compression-only contact, and the iteration against
the monolithic solve.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from rpvuq.errors import ConfigError
from rpvuq.fe.dofs import UX, UY, UZ
from rpvuq.fe.structure import Structure
from rpvuq.models.body import BodyModel, Wheel
from rpvuq.vsi import launch_coupling as lc
from rpvuq.vsi.motion import MotionProfile
from rpvuq.vsi.scenarios import is_upstop, upstop_law

G = 9.80665
MASS, K_RUN, K_UP = 100.0, 5.0e7, 2.0e7


def _gap_body(damping_ratio=0.0):
    """One mass on a running wheel (port_top_front, pushed up by its rail) and an up-stop wheel
    (port_bottom_front, pushed down) at the same node: z is its only free dof."""
    s = Structure(np.array([[0.0, 0.0, 0.0]]))
    s = s.with_point_masses([0], [MASS])
    s = s.with_fixed_nodes([0], (UY, 3, 4, 5))
    wheels = (
        Wheel("port_top_front", "port_top", 0, UZ, 1.0, 0.0),
        Wheel("port_bottom_front", "port_bottom", 0, UZ, -1.0, 0.0),
    )
    return BodyModel(
        name="gap_mass",
        structure=s,
        points={"nose": 0},
        wheels=wheels,
        restraint_dofs=[UX],
        damping_ratio=damping_ratio,
    )


def _gap_vehicle(law):
    return lc.vehicle_modal(
        _gap_body(),
        ["port_top_front", "port_bottom_front"],
        stiffness=K_RUN,
        n_modes=1,
        sensors=("nose",),
        upstop=law,
    )


class _Rails:
    """Top rail at ``height(x)`` (with its slope and curvature), the bottom rail even."""

    def __init__(self, height, slope=None, curvature=None):
        self.h = height
        self.h_x = slope or (lambda x: 0.0 * x)
        self.h_xx = curvature or (lambda x: 0.0 * x)

    def evaluate(self, rail, x):
        x = np.asarray(x, float)
        if rail == "port_top":
            return self.h(x) + 0 * x, self.h_x(x) + 0 * x, self.h_xx(x) + 0 * x
        return 0 * x, 0 * x, 0 * x


def _static_answer(lift, clearance, preload):
    """Running and up-stop loads [N] of the mass on a top rail raised by ``lift`` [m] (the
    rail's push ``F = k lift`` on the mass held at z = 0): open up-stop, ``u = lift − m g/k``;
    closed, ``k (lift − u) − (P + k_u (u − c)) = m g``."""
    u_open = lift - MASS * G / K_RUN
    if preload + K_UP * (u_open - clearance) <= 0.0:
        return K_RUN * (lift - u_open), 0.0
    u = (K_RUN * lift + K_UP * clearance - preload - MASS * G) / (K_RUN + K_UP)
    return K_RUN * (lift - u), preload + K_UP * (u - clearance)


def test_upstop_law_is_checked_at_entry():
    with pytest.raises(ConfigError, match=r"clearance = -1e-05.*\[0, 0.01\]"):
        upstop_law(clearance=-1e-5)
    with pytest.raises(ConfigError, match=r"preload = 200000.0.*\[0, 100000\]"):
        upstop_law(preload=2e5)
    with pytest.raises(ConfigError, match=r"clearance .* with upstop preload"):
        upstop_law(clearance=1e-4, preload=100.0)
    with pytest.raises(ConfigError, match=r"stiffness = 0.*\(0, 1e12\]"):
        upstop_law(stiffness=0.0)
    with pytest.raises(ConfigError, match="large_mass"):
        lc.vehicle_modal(_gap_body(), "running_only", method="large_mass", upstop=upstop_law())
    assert is_upstop("starboard_bottom_rear") and not is_upstop("starboard_top_rear")


@pytest.mark.parametrize(
    ("clearance", "preload", "lifts"),
    [
        # F − m g below and above k c (k c = 5000 N at 0.1 mm): open, then caught
        (1e-4, 0.0, (0.0, 0.5e-4, 1.1e-4, 3e-4)),
        # the preload pulls the mass down until k_u u falls below −P (open at u < −P/k_u)
        (0.0, 2000.0, (-1e-4, -2e-5, 0.0, 2e-4)),
    ],
)
def test_single_mass_static_loads_are_the_analytic_ones(clearance, preload, lifts):
    """The static state of the mass on its running spring and up-stop, solved by the coupling's
    initial state and kept by a solve on the unchanging rails, equals the analytic answer of
    :func:`_static_answer` to round-off (1e-9 of ``k lift + m g``); the loads balance the weight."""
    law = upstop_law(clearance=clearance, preload=preload, stiffness=K_UP)
    veh = _gap_vehicle(law)
    for lift in lifts:
        rails = _Rails(lambda x, h=lift: h + 0 * x)
        prob = lc.launch_problem(
            veh, None, MotionProfile(0.0, 1.0, 0.0), rails, time_step=1e-4, n_steps=50
        )
        res = lc.solve_iterative(prob)
        run, up = _static_answer(lift, clearance, preload)
        scale = K_RUN * abs(lift) + MASS * G
        np.testing.assert_allclose(res.wheel_load[0], run, rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(res.wheel_load[1], up, rtol=0, atol=1e-9 * scale)
        assert np.all(res.contact_active[1] == (up > 0.0))
        balance = res.wheel_load[0] - res.wheel_load[1] - MASS * G
        assert np.max(np.abs(balance)) < 1e-9 * scale


def _ramp(height, x0, length):
    """A C² step of the top rail: 0 before x0, ``height`` after x0 + length (smoothstep 5)."""

    def s(x):
        return np.clip((np.asarray(x) - x0) / length, 0.0, 1.0)

    def h(x):
        t = s(x)
        return height * t**3 * (10 - 15 * t + 6 * t * t)

    def h_x(x):
        t = s(x)
        return height * 30 * t * t * (1 - t) ** 2 / length

    def h_xx(x):
        t = s(x)
        return height * 60 * t * (1 - t) * (1 - 2 * t) / length**2

    return _Rails(h, h_x, h_xx)


def _reference_history(rails, v, time, clearance, preload):
    """The mass's z by an independent integration of m ü = k (h(vt) − u) − f_u(u) − m g with the
    up-stop's switches located as events (DOP853, rtol 1e-12), from rest at the static state."""
    u0 = -MASS * G / K_RUN

    def f_up(u):
        return max(0.0, preload + K_UP * (u - clearance))

    def rhs(t, y):
        h = rails.h(np.array(v * t))
        return [y[1], (K_RUN * (float(h) - y[0]) - f_up(y[0]) - MASS * G) / MASS]

    def switch(t, y):
        return preload + K_UP * (y[0] - clearance)

    sol = solve_ivp(
        rhs,
        (0.0, time[-1]),
        [u0, 0.0],
        method="DOP853",
        rtol=1e-12,
        atol=1e-16,
        events=switch,
        dense_output=True,
        max_step=2e-4,
    )
    u = sol.sol(time)[0]
    return u, np.maximum(0.0, preload + K_UP * (u - clearance)), len(sol.t_events[0])


def test_single_mass_bounces_on_its_upstop_as_the_piecewise_linear_oscillator():
    """A fast ramp of the top rail, to ``c + m g / k`` so that the open and the closed equilibria
    coincide at the switch (z = c), throws the undamped mass into the bilinear oscillator: half
    a period open (ω1 = √(k/m)), half closed (ω2 = √((k + k_u)/m)), period π/ω1 + π/ω2. The
    contact onsets repeat with that period to the sampling (dt/T); the up-stop load agrees with
    an independent event-located integration of the piecewise-linear equation to 1e-3 of its
    peak at dt = 50 µs and the error falls at second order (measured 1.7e-3, 4.2e-4, 1.1e-4 at
    100, 50, 25 µs)."""
    clearance, v = 1e-4, 10.0
    rails = _ramp(clearance + MASS * G / K_RUN, 0.05, 0.02)
    veh = _gap_vehicle(upstop_law(clearance=clearance, stiffness=K_UP))
    period = np.pi / np.sqrt(K_RUN / MASS) + np.pi / np.sqrt((K_RUN + K_UP) / MASS)
    errors = []
    for dt in (1e-4, 5e-5):
        prob = lc.launch_problem(
            veh, None, MotionProfile(0.0, v, 0.0), rails, time_step=dt, n_steps=round(0.05 / dt)
        )
        res = lc.solve_monolithic(prob)
        _, ref_up, switches = _reference_history(rails, v, prob.time, clearance, 0.0)
        assert switches >= 10  # five contacts and lift-offs at least
        errors.append(np.max(np.abs(res.wheel_load[1] - ref_up)) / np.max(ref_up))
        act = res.contact_active[1]
        onsets = prob.time[1:][act[1:] & ~act[:-1]]
        assert onsets.size >= 5
        assert abs(np.diff(onsets).mean() / period - 1.0) < dt / period
    assert errors[1] < 1e-3
    assert errors[0] / errors[1] > 3.0


@pytest.fixture(scope="module")
def toy_upstop(bodies):
    """The toy vehicle on running_and_upstop with three up-stop laws (cached)."""
    laws = {
        "clearance": upstop_law(clearance=5e-5),
        "preload": upstop_law(preload=400.0, stiffness=5e6),
        "tight": upstop_law(preload=2.0e4),
        "zero": upstop_law(),
    }
    out = {
        name: lc.vehicle_modal(
            bodies[0], "running_and_upstop", stiffness=2e7, n_modes=16, upstop=law
        )
        for name, law in laws.items()
    }
    out["bilateral"] = lc.vehicle_modal(bodies[0], "running_and_upstop", stiffness=2e7, n_modes=16)
    return out


def test_static_loads_balance_the_weight(bodies, toy_upstop):
    """The vertical wheel loads balance the weight to round-off (1e-9 of it): up-stops with a
    clearance hang clear (no load), preloaded ones push down with about their preload."""
    weight = bodies[0].total_mass() * G
    top = np.array(["_top_" in w for w in toy_upstop["clearance"].wheels])
    for name in ("clearance", "preload", "tight", "bilateral"):
        veh = toy_upstop[name]
        vertical = np.where(top, 1.0, -1.0) @ veh.static_load
        assert abs(vertical - weight) < 1e-9 * weight, name
    assert np.all(toy_upstop["clearance"].static_load[~top] == 0.0)
    assert not toy_upstop["clearance"].static_active[~top].any()
    assert np.all(toy_upstop["preload"].static_load[~top] > 0.0)


def test_a_preload_that_never_opens_is_the_bilateral_response(
    toy_upstop, launcher_modes, problem, sine
):
    """An up-stop preloaded so that it never opens (2e4 N against dynamic loads of a few kN) is
    linear: the accelerations are the bilateral ones and the wheel loads the bilateral ones plus
    the static response to the preload, to round-off (1e-9 of the dynamic load)."""
    rails = sine(amplitude=2e-4, wavelength=2.0)
    tight = lc.solve_monolithic(problem(toy_upstop["tight"], launcher_modes, rails, dt=1e-3))
    bil = lc.solve_monolithic(problem(toy_upstop["bilateral"], launcher_modes, rails, dt=1e-3))
    assert tight.contact_active.all()
    dyn_t = tight.wheel_load - tight.static_load[:, None]
    dyn_b = bil.wheel_load - bil.static_load[:, None]
    scale = np.max(np.abs(dyn_b))
    assert np.max(np.abs(dyn_t - dyn_b)) < 1e-9 * scale
    acc = np.max(np.abs(bil.acceleration))
    assert np.max(np.abs(tight.acceleration - bil.acceleration)) < 1e-9 * acc


def test_zero_clearance_and_preload_is_todays_compression_only_contact(
    bodies, toy_upstop, launcher_modes, problem, sine
):
    """With no clearance and no preload the up-stop law is today's compression-only contact: on
    the unilateral scenario it changes nothing (wheel loads to 1e-12, the same contact states)."""
    rails = sine(amplitude=5e-4, wavelength=2.0)
    with_law = lc.vehicle_modal(
        bodies[0], "unilateral", stiffness=2e7, n_modes=16, upstop=upstop_law()
    )
    without = lc.vehicle_modal(bodies[0], "unilateral", stiffness=2e7, n_modes=16)
    a = lc.solve_monolithic(problem(with_law, launcher_modes, rails, dt=1e-3))
    b = lc.solve_monolithic(problem(without, launcher_modes, rails, dt=1e-3))
    scale = np.max(np.abs(b.wheel_load))
    assert np.max(np.abs(a.wheel_load - b.wheel_load)) <= 1e-12 * scale
    np.testing.assert_array_equal(a.contact_active, b.contact_active)


@pytest.mark.parametrize("name", ["clearance", "preload"])
def test_iterative_matches_monolithic_with_upstops_that_engage(
    name, toy_upstop, launcher_modes, problem, sine
):
    """Up-stops that open and close during the run: the windowed iteration reproduces the
    monolithic solve within 3e-3 of the dynamic wheel load (as for unilateral contacts; the
    contact switches make the windows' solutions differ slightly), with no up-stop in tension."""
    veh = toy_upstop[name]
    prob = problem(veh, launcher_modes, sine(amplitude=1e-3, wavelength=2.5), dt=1e-3)
    mono = lc.solve_monolithic(prob)
    it = lc.solve_iterative(prob, tolerance=1e-6, window=0.01)
    up = np.array([is_upstop(w) for w in veh.wheels])
    act = mono.contact_active[up]
    assert act.any() and not act.all()  # the up-stops engage and open
    assert np.all(mono.wheel_load[up] >= 0.0) and np.all(it.wheel_load[up] >= 0.0)
    dyn = np.max(np.abs(mono.wheel_load - mono.static_load[:, None]))
    assert np.max(np.abs(it.wheel_load - mono.wheel_load)) / dyn < 3e-3
    with pytest.raises(ConfigError, match="compression-only"):
        lc.solve_monolithic(prob, method="newmark")


@settings(
    max_examples=4, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    clearance=st.floats(0.0, 3e-4),
    preload=st.sampled_from([0.0, 300.0]),
    amplitude=st.floats(2e-4, 2e-3),
)
def test_upstops_push_only_and_only_when_closed(
    clearance, preload, amplitude, bodies, problem, sine
):
    """Whatever the clearance, preload and unevenness: an up-stop's load is never negative, an
    open one carries nothing, a closed one carries at least 0 (compression-only law)."""
    law = upstop_law(clearance=0.0 if preload else clearance, preload=preload)
    veh = lc.vehicle_modal(bodies[0], "running_and_upstop", stiffness=2e7, n_modes=8, upstop=law)
    res = lc.solve_iterative(problem(veh, None, sine(amplitude, 2.0), dt=2e-3))
    up = np.array([is_upstop(w) for w in veh.wheels])
    assert np.all(res.wheel_load[up] >= 0.0)
    assert np.all(res.wheel_load[up][~res.contact_active[up]] == 0.0)
    assert res.contact_active[~up].all()  # the running wheels stay bilateral
