"""The early release (rpvuq.excitation.release_early) against closed forms and conservation laws.

Toy (ux and uz only): the RPV is two masses, nose m0 and tail m1, joined by an x spring k01 and
a z spring kz01; the tail rests on the shuttle's arm node (node 2, mass m2, held along x at the
thrust point, z fixed) through an x spring k12 and a z spring kz. The run: a thrust F0 that
falls linearly to 0 between t1 and t2 (burn-out), a constant resistance R, mass m, so that
``a = (F − R)/m`` crosses zero at ``t_s = t2 − (t2 − t1) R/F0`` and is ``−R/m`` (constant
deceleration) after burn-out. x and z are uncoupled, so ``N = (m0 + m1) a`` exactly.

At t_s the x strain is zero (a = 0) and the released state is the z sag: relative to the tail
the nose hangs ``m0 g / kz01`` lower; the free RPV's relative z coordinate ``e = u0 − u1`` then
oscillates from ``e0 = −m0 g / kz01`` at rest, ``ω² = kz01 (1/m0 + 1/m1)``, energy
``½ kz01 e0²``, and the nose's z acceleration is ``m1/(m0 + m1) ë − g`` (free fall, no lift).
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rpvuq.errors import ConfigError
from rpvuq.excitation.release import (
    ReleaseBodies,
    ReleaseOptions,
    ReleaseRecord,
    release,
)
from rpvuq.excitation.release_early import early_release, quasi_static_arm
from rpvuq.excitation.thrust_curve import G
from rpvuq.fe.structure import Structure
from rpvuq.models.body import BodyModel

M0, M1, M2 = 30.0, 50.0, 120.0
K01, K12, KZ01, KZ = 6.0e5, 2.0e6, 4.0e5, 3.0e5
T1, T2, F0, R = 0.70, 0.80, 2.0e4, 600.0
M = M0 + M1 + M2
T_S = T2 - (T2 - T1) * R / F0  # closed form: F(t_s) = R


def _structure(n, masses):
    s = Structure(np.column_stack([np.arange(n, dtype=float), np.zeros(n), np.zeros(n)]))
    s = s.with_point_masses(np.arange(n), masses)
    s = s.with_springs([0], [1], 0, [K01]).with_springs([0], [1], 2, [KZ01])
    return s


def xz_toy(zeta=0.0):
    rs = _structure(3, [M0, M1, M2])
    rs = rs.with_springs([1], [2], 0, [K12]).with_springs([1], [2], 2, [KZ])
    free = [(0, 0), (0, 2), (1, 0), (1, 2), (2, 0)]
    rs = rs.with_fixed_dofs([6 * i + d for i in range(3) for d in range(6) if (i, d) not in free])
    body = BodyModel(
        name="xz_toy",
        structure=rs,
        points={"nose": 0, "tail": 1},
        restraint_dofs=[12],
        damping_ratio=zeta,
    )
    fr = _structure(2, [M0, M1])
    fr = fr.with_fixed_dofs([6 * i + d for i in range(2) for d in (1, 3, 4, 5)])
    free_body = BodyModel(
        name="xz_free", structure=fr, points={"nose": 0, "tail": 1}, damping_ratio=zeta
    )
    return ReleaseBodies(body, body.modes(n_modes=4), free_body, free_body.modes(n_modes=4))


class Run:
    """The toy run: thrust F0 until t1, linear to 0 at t2; resistance R; velocity v0 at t = 0."""

    def __init__(self, v0=30.0, t1=T1, t2=T2, f0=F0):
        self.kt = np.array([0.0, t1, t2])
        self.kf = np.array([f0, f0, 0.0])
        self.v0 = v0
        # a is piecewise linear with knots on this grid: the trapezoid rule integrates it exactly
        self.grid = np.unique(np.concatenate([np.linspace(0.0, 2.0, 20001), self.kt]))
        a = self.acceleration(self.grid)
        steps = 0.5 * (a[1:] + a[:-1]) * np.diff(self.grid)
        self.v_grid = v0 + np.concatenate([[0.0], np.cumsum(steps)])

    def thrust_force(self, t):
        return np.interp(np.asarray(t, dtype=float), self.kt, self.kf, right=0.0)

    def acceleration(self, t):
        return (self.thrust_force(t) - R) / M

    def velocity(self, t):
        t = np.asarray(t, dtype=float)
        i = np.clip(np.searchsorted(self.grid, t, side="right") - 1, 0, self.grid.size - 2)
        h = t - self.grid[i]
        a0 = self.acceleration(self.grid[i])
        a1 = self.acceleration(self.grid[i + 1])
        slope = (a1 - a0) / (self.grid[i + 1] - self.grid[i])
        return self.v_grid[i] + a0 * h + 0.5 * slope * h * h


RECORD = dict(dt=1e-4, duration=0.05, time_origin=0.0, output_points=("nose",), band_hz=None)


def _early(bodies, run, t_contact=0.85, options=None, **record):
    return early_release(
        bodies,
        run,
        t_from=0.05,
        t_contact=t_contact,
        contact_velocity=float(run.velocity(t_contact)),
        mass=M,
        options=ReleaseOptions() if options is None else options,
        record=ReleaseRecord(**{**RECORD, **record}),
    )


def test_separation_time_of_a_constant_deceleration_after_burn_out():
    """N = (m0 + m1) a crosses zero exactly when a does: t_s in closed form; the arm force at
    contact is (m0 + m1)(−R/m), no impulse at the separation, the RPV leaves at V(t_s)."""
    bodies, run = xz_toy(), Run()
    res = _early(bodies, run)
    assert res.kind == "before_brake"
    assert res.t_star == pytest.approx(T_S, abs=1e-12)
    m_rpv = M0 + M1
    assert res.contact_arm_force == pytest.approx(-m_rpv * R / M, rel=1e-12)
    assert quasi_static_arm(bodies, (F0 - R) / M, F0) == pytest.approx(
        m_rpv * (F0 - R) / M, rel=1e-12
    )
    # N(t_s) = 0 within the root's tolerance times the slope of N
    slope = m_rpv * F0 / ((T2 - T1) * M)
    assert abs(res.arm_force_at_release) <= 1e-12 * slope + 1e-12 * m_rpv * F0 / M
    assert res.separation_velocity == pytest.approx(float(run.velocity(T_S)), rel=1e-14)
    assert res.mass_fraction == pytest.approx(1.0, rel=1e-12)
    assert res.time[0] >= T_S > res.time[0] - 1e-4
    assert res.t_contact == 0.85 and res.time[-1] == pytest.approx(0.9, abs=1e-9)
    assert np.all(np.isnan(res.arm_force))
    ds = res.to_dataset()
    assert ds.attrs["release_kind"] == "before_brake" and ds.attrs["t_star"] == res.t_star
    assert ds.attrs["contact_arm_force"] == res.contact_arm_force
    # the shuttle alone: the run's deceleration before contact (−R/m after burn-out), then the
    # brake on its own mass
    before = res.brake.time < 0.0
    burnt = before & (res.time >= T2)
    np.testing.assert_allclose(res.brake.acceleration[burnt], -R / M, rtol=1e-12)
    assert res.brake.contact_force[~before][1] > 0.0


@pytest.mark.parametrize("lift", [0.0, 0.4])
def test_energy_and_momentum_of_the_separation(lift):
    """The released state is the z sag (closed form); its energy is carried over by the complete
    free basis and conserved in the undamped free flight; no x strain (a = 0) and no momentum
    in the RPV's frame; the nose's acceleration is the closed-form vibration less (1 − L) g."""
    bodies, run = xz_toy(zeta=0.0), Run()
    res = _early(bodies, run, options=ReleaseOptions(lift_fraction=lift))
    u, ud = res.state_at_release
    e0 = -(1.0 - lift) * M0 * G / KZ01
    assert u[2] - u[8] == pytest.approx(e0, rel=1e-9)
    assert abs(u[0] - u[6]) < 1e-9 * abs(e0)  # no x strain at a = 0 (t_s to 1e-12 s)
    np.testing.assert_allclose(ud, 0.0, atol=1e-12 * run.velocity(T_S))
    en = res.projection.energy
    assert en["strain_before"] == pytest.approx(0.5 * KZ01 * e0**2, rel=1e-9)
    assert en["truncation"] == pytest.approx(0.0, abs=1e-12 * en["rpv_before"])
    # the free flight conserves the modal energy (undamped, no load)
    om = bodies.free_basis.omega
    energy = 0.5 * (res.qd_free**2).sum(0) + 0.5 * ((om[:, None] * res.q_free) ** 2).sum(0)
    np.testing.assert_allclose(energy, en["free_modes"], rtol=1e-10)
    # momentum: zero in the RPV's frame before and after, and through the flight (round-off of
    # the frame's velocity V(t_s) taken off the ground velocities: scaled by m_rpv V)
    v_s = float(run.velocity(T_S))
    parts = (M0 + M1) * v_s
    np.testing.assert_allclose(res.projection.momentum_before, 0.0, atol=1e-14 * parts)
    np.testing.assert_allclose(res.projection.momentum_after, 0.0, atol=1e-14 * parts)
    rigid = bodies.free_basis.is_rigid
    np.testing.assert_allclose(res.qd_free[rigid], 0.0, atol=1e-14 * np.sqrt(M0 + M1) * v_s)
    # the nose: m1/(m0 + m1) ë − (1 − L) g with e = e0 cos ω (t − t_s)
    w = np.sqrt(KZ01 * (1 / M0 + 1 / M1))
    t = res.time - res.t_star
    edd = -(w**2) * e0 * np.cos(w * t)
    expected = M1 / (M0 + M1) * edd - (1.0 - lift) * G
    np.testing.assert_allclose(res.acceleration[0], expected, atol=1e-9 * w**2 * abs(e0))


def test_work_of_the_ramped_arm_force():
    """release_duration: the arms' force at t_s falls linearly to zero; the change of the free
    modes' energy over the ramp is the work of that force (trapezoid on the samples: second
    order in dt, checked with the error of the same rule on the halved step)."""
    bodies, run = xz_toy(zeta=0.0), Run()
    ramp = 5e-3

    def balance(dt):
        res = _early(bodies, run, options=ReleaseOptions(release_duration=ramp), dt=dt)
        om = bodies.free_basis.omega
        e = 0.5 * (res.qd_free**2).sum(0) + 0.5 * ((om[:, None] * res.q_free) ** 2).sum(0)
        u = res.state_at_release[0]
        # the arms' force at t_s: minus the arm springs' forces on the RPV (kz on the tail)
        f_arm = np.zeros(12)
        f_arm[8] = -KZ * u[8]
        g0 = bodies.free_basis.shapes.T @ f_arm
        t = res.time - res.t_star
        frac = np.clip(1.0 - t / ramp, 0.0, 1.0)
        power = frac * (g0 @ res.qd_free)
        done = t >= ramp
        k = int(np.argmax(done))
        work = np.trapezoid(power[: k + 1], t[: k + 1])
        # the energy at t_s from the projection, the record's first sample is within dt of it
        return e[k] - e[0], work, res

    d1, w1, res = balance(1e-4)
    d2, w2, _ = balance(5e-5)
    assert abs(w1) > 0.05 * res.projection.energy["free_modes"]  # the ramp does work
    err = abs(w1 - w2)  # the trapezoid error of the coarser step (second order)
    assert d1 == pytest.approx(w1, abs=4.0 * err + 1e-9 * abs(w1))
    assert d2 == pytest.approx(w2, abs=2.0 * err + 1e-9 * abs(w2))


def test_continuity_with_the_release_on_the_brake():
    """At t_s the early release is the release on the brake with contact at t_s and t* = 0 (the
    same state projected at the same instant), to round-off; and the release on the brake with a
    contact acceleration ε > 0 tends to it as ε → 0 (t* → 0)."""
    bodies, run = xz_toy(zeta=0.02), Run()
    res = _early(bodies, run, t_contact=0.82)
    kw = dict(
        brake=None,
        contact_velocity=float(run.velocity(res.t_star)),
        thrust=run.thrust_force,
        t_contact=res.t_star,
        mass=M,
        duration=0.82 + 0.05 - res.t_star,
        **{k: v for k, v in RECORD.items() if k != "duration"},
    )
    b = bodies
    at = release(
        b.rpv_shuttle,
        b.basis,
        b.free_rpv,
        b.free_basis,
        t_star=0.0,
        contact_acceleration=float(run.acceleration(res.t_star)),
        **kw,
    )
    assert at.kind == "at_brake" and at.t_star == res.t_star
    n = min(at.time.size, res.time.size)
    np.testing.assert_array_equal(at.time[:n], res.time[:n])
    scale = np.abs(res.acceleration).max()
    np.testing.assert_allclose(at.acceleration[:, :n], res.acceleration[:, :n], atol=1e-10 * scale)
    np.testing.assert_allclose(
        at.projection.q, res.projection.q, atol=1e-10 * np.abs(res.projection.q).max()
    )
    # the criterion on the brake: t* and the departure from the t* = 0 release vanish with ε
    gaps, delays = [], []
    for eps in (1e-1, 1e-2, 1e-3):
        crit = release(
            b.rpv_shuttle, b.basis, b.free_rpv, b.free_basis, contact_acceleration=eps, **kw
        )
        delays.append(crit.t_star - res.t_star)
        gaps.append(
            np.abs(crit.projection.q - res.projection.q).max() / np.abs(res.projection.q).max()
        )
    # both vanish linearly in ε (measured: t* = 6.2e-5 ε s/(m/s²), gap 2.0e-2 ε): the rate
    # fitted on the first two values predicts the third within 5 %
    for values in (delays, gaps):
        rate = np.log(values[0] / values[1]) / np.log(10.0)
        assert rate == pytest.approx(1.0, abs=0.05)
        assert values[2] == pytest.approx(values[1] * 10.0**-rate, rel=0.05)


def test_no_early_release_while_the_rpv_is_pressed_on_the_arms():
    """Thrust to brake contact: N stays positive, nothing to do here (None)."""
    bodies = xz_toy()
    assert _early(bodies, Run(t1=1.0, t2=1.1), t_contact=0.85) is None


def test_limits_of_the_early_release():
    bodies = xz_toy()
    with pytest.raises(ConfigError, match="never pressed on the arms"):
        _early(bodies, Run(f0=0.5 * R))

    class Second(Run):  # a second pulse after burn-out: the shuttle would catch the RPV again
        def thrust_force(self, t):
            t = np.asarray(t, dtype=float)
            return super().thrust_force(t) + np.where((t > 0.82) & (t < 0.84), F0, 0.0)

    with pytest.raises(ConfigError, match="re-contact is not modelled"):
        _early(bodies, Second())
    with pytest.raises(ConfigError, match="t_contact > t_from"):
        _early(bodies, Run(), t_contact=0.01)


@settings(max_examples=12, deadline=None)
@given(
    t1=st.floats(0.3, 0.7),
    tail=st.floats(0.01, 0.2),
    resist=st.floats(0.02, 0.9),
)
def test_separation_time_is_where_the_thrust_meets_the_resistance(t1, tail, resist):
    """Any linear tail-off from F0 to 0 over [t1, t1 + tail]: t_s = t2 − tail R/F0 (here R is
    the fraction ``resist`` of F0 through the run's fixed R: F0 = R / resist)."""
    f0 = R / resist
    res = _early(
        xz_toy(), Run(t1=t1, t2=t1 + tail, f0=f0), t_contact=t1 + tail + 0.02, duration=0.01
    )
    t_s = t1 + tail - tail * R / f0
    # Brent's xtol (1e-14 s) plus the round-off of the knot times' sum
    assert res.t_star == pytest.approx(t_s, abs=1e-13)
