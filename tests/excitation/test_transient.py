"""initial_transient against closed forms and an independent solve_ivp reference.

Toy bodies: chains of point masses along x joined by x springs, every dof but ux fixed, the last
node the thrust point (held along x by ``restraint_dofs``).

- SDOF: RPV mass m on a spring k to the thrust point (rockets there). Constant thrust F with the
  pin breaking at once: the frame accelerates at a = F/(m + M_s) and the relative response is the
  step response to −m a: u = −(m a/k)(1 − e^{−ζωt}(cos ω_d t + ζ/√(1−ζ²) sin ω_d t)),
  ü = −a e^{−ζωt}(cos ω_d t − (ζω/ω_d) sin ω_d t).
- 3-dof chain, rockets one spring away from the thrust point, thrust ramping up through the pin
  strength: reference = scipy solve_ivp (DOP853, rtol 1e-12) of M ẅ + C ẇ + K w = F e_r − M 1 a
  written in physical coordinates, with C = M Φ 2ζΩ Φᵀ M from numpy's eigh and the time axis cut
  at the break.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.linalg import eigh

from rpvuq.errors import ConfigError
from rpvuq.excitation.thrust import ThrustCurve, ThrustProfile
from rpvuq.excitation.transient import initial_transient
from rpvuq.fe.structure import Structure
from rpvuq.models.body import BodyModel


def chain(masses, springs, *, zeta, points):
    n = len(masses)
    s = Structure(np.column_stack([np.arange(n, dtype=float), np.zeros(n), np.zeros(n)]))
    s = s.with_point_masses(np.arange(n), masses)
    s = s.with_springs(np.arange(n - 1), np.arange(1, n), 0, springs)
    s = s.with_fixed_dofs([6 * i + d for i in range(n) for d in range(1, 6)])
    return BodyModel(
        name="chain",
        structure=s,
        points=points,
        restraint_dofs=[6 * (n - 1)],
        damping_ratio=zeta,
    )


@pytest.mark.parametrize("zeta", [0.0, 0.04])
def test_sdof_step_at_pin_break(zeta):
    m, ms, k, f = 50.0, 150.0, 2.0e6, 10e3
    body = chain([m, ms], [k], zeta=zeta, points={})
    basis = body.modes(n_modes=1)
    curve = ThrustCurve([0.0, 1.0], [f, f])
    prof = ThrustProfile(
        curve,
        mass=m + ms,
        pin_strength=0.0,
        static_friction=0.0,
        rolling_friction=0.0,
        drag_area=0.0,
        t_end=0.5,
    )
    res = initial_transient(
        body, basis, prof, formulation="held", dt=1e-4, t_end=0.3, output_dofs=[0], band_hz=None
    )
    t = res.time
    a = f / (m + ms)
    w = np.sqrt(k / m)
    wd = w * np.sqrt(1 - zeta**2)
    e = np.exp(-zeta * w * t)
    u = -(m * a / k) * (1 - e * (np.cos(wd * t) + zeta / np.sqrt(1 - zeta**2) * np.sin(wd * t)))
    acc = -a * e * (np.cos(wd * t) - zeta * w / wd * np.sin(wd * t))
    np.testing.assert_allclose(res.displacement[0], u, atol=1e-12 * m * a / k * 1e3)
    np.testing.assert_allclose(res.acceleration[0], acc, atol=1e-9 * a)
    # the frame error of the d'Alembert formulation is the elastic momentum rate m ü
    np.testing.assert_allclose(res.restraint_force, m * acc, atol=1e-9 * f)


def test_chain_ramp_through_pin_matches_solve_ivp():
    masses = [20.0, 30.0, 80.0, 40.0]  # nose, RPV, rocket mount, thrust point
    springs = [4.0e5, 8.0e5, 3.0e6]
    zeta = 0.04
    body = chain(masses, springs, zeta=zeta, points={"rocket": 2})
    basis = body.modes(n_modes=3)
    fp, tau, pin = 12e3, 0.02, 7.3e3  # pin breaks mid-ramp, between samples
    curve = ThrustCurve([0.0, tau, 1.0], [0.0, fp, fp])
    mtot = sum(masses)
    prof = ThrustProfile(
        curve,
        mass=mtot,
        pin_strength=pin,
        static_friction=0.0,
        rolling_friction=0.0,
        drag_area=0.0,
        t_end=0.5,
    )
    res = initial_transient(
        body,
        basis,
        prof,
        formulation="held",
        dt=2e-4,
        t_end=0.25,
        output_dofs=[0, 6, 12],
        band_hz=None,
    )
    tb = res.break_time
    assert tb == pytest.approx(pin / fp * tau, rel=1e-14)

    # independent physical-coordinate reference on the three free dofs
    mm = np.diag(masses[:3])
    kk = np.zeros((3, 3))
    for i, kv in enumerate(springs):
        a_, b_ = i, i + 1
        for r, c, sgn in ((a_, a_, 1), (b_, b_, 1), (a_, b_, -1), (b_, a_, -1)):
            if r < 3 and c < 3:
                kk[r, c] += sgn * kv
    lam, vec = eigh(kk, mm)
    cc = mm @ vec @ np.diag(2 * zeta * np.sqrt(lam)) @ vec.T @ mm
    minv = np.linalg.inv(mm)

    def thrust(t):
        return fp * min(t / tau, 1.0)

    def rhs(t, y, moving):
        w, v = y[:3], y[3:]
        f = np.array([0.0, 0.0, thrust(t)])
        if moving:
            f = f - np.array(masses[:3]) * thrust(t) / mtot
        return np.concatenate([v, minv @ (f - cc @ v - kk @ w)])

    t = res.time
    before = t < tb
    s1 = solve_ivp(
        rhs,
        (0, tb),
        np.zeros(6),
        args=(False,),
        method="DOP853",
        rtol=1e-12,
        atol=1e-15,
        dense_output=True,
    )
    s2 = solve_ivp(
        rhs,
        (tb, t[-1]),
        s1.y[:, -1],
        args=(True,),
        method="DOP853",
        rtol=1e-12,
        atol=1e-15,
        dense_output=True,
    )
    y = np.where(before, s1.sol(np.minimum(t, tb)), s2.sol(np.maximum(t, tb)))
    acc = np.array([rhs(ti, yi, ti >= tb)[3:] for ti, yi in zip(t, y.T, strict=True)]).T
    scale = np.abs(acc).max()
    np.testing.assert_allclose(res.displacement, y[:3], atol=1e-9 * np.abs(y[:3]).max())
    np.testing.assert_allclose(res.acceleration, acc, atol=1e-8 * scale)
    # before the break the restraint (pin) takes the thrust less the elastic inertia
    i = np.flatnonzero(before)[-1]
    assert res.restraint_force[i] == pytest.approx(
        np.array(masses[:3]) @ acc[:, i] - thrust(t[i]), rel=1e-8
    )


def test_modes_must_hold_the_thrust_point():
    body = chain([10.0, 10.0], [1e5], zeta=0.04, points={})
    free = body.structure.with_fixed_dofs([])  # not held: rigid x mode moves dof 6
    from rpvuq.fe.assembly import assemble
    from rpvuq.fe.modal import modal_analysis_of

    basis = modal_analysis_of(assemble(free), n_modes=2)
    prof = ThrustProfile(
        ThrustCurve([0.0, 1.0], [1e3, 1e3]),
        mass=20.0,
        pin_strength=0.0,
        static_friction=0.0,
        rolling_friction=0.0,
        drag_area=0.0,
    )
    with pytest.raises(ConfigError, match="thrust point"):
        initial_transient(body, basis, prof, output_dofs=[0])


def test_rocket_vector_shares_thrust_and_defaults_to_thrust_point():
    from rpvuq.excitation.transient import rocket_vector

    body = chain([10.0, 20.0, 30.0], [1e5, 1e5], zeta=0.04, points={"a": 0, "b": 1})
    e = rocket_vector(body, ("a", "b"))
    assert e[0] == e[6] == 0.5 and e.sum() == 1.0
    e0 = rocket_vector(body)
    assert e0[12] == 1.0 and e0.sum() == 1.0  # the held thrust point (node 2)
    with pytest.raises(ConfigError, match="point"):
        rocket_vector(body, "nowhere")


def test_free_formulation_matches_solve_ivp_of_the_free_chain():
    """After the break the chain is free along x: M ü + C_x u̇ + K u = F e_r, C_x the modal
    damping of the free modes (rigid mode undamped); before it, node 3 held with C of the held
    modes. Reference: solve_ivp in physical coordinates, cut at the break."""
    from rpvuq.excitation.transient import free_along_x, initial_transient_free

    masses = [20.0, 30.0, 80.0, 40.0]
    springs = [4.0e5, 8.0e5, 3.0e6]
    zeta = 0.04
    body = chain(masses, springs, zeta=zeta, points={"rocket": 2})
    basis = body.modes(n_modes=3)
    fbasis = body.modes(free_along_x(body), n_modes=4)
    assert fbasis.is_rigid.sum() == 1
    fp, tau, pin = 12e3, 0.02, 7.3e3
    curve = ThrustCurve([0.0, tau, 1.0], [0.0, fp, fp])
    prof = ThrustProfile(
        curve,
        mass=sum(masses),
        pin_strength=pin,
        static_friction=0.0,
        rolling_friction=0.0,
        drag_area=0.0,
        t_end=0.5,
    )
    res = initial_transient_free(
        body, basis, fbasis, prof, dt=2e-4, t_end=0.2, output_dofs=[0, 6, 12, 18], band_hz=None
    )
    tb = res.break_time

    def matrices(n):
        mm = np.diag(masses[:n])
        kk = np.zeros((4, 4))
        for i, kv in enumerate(springs):
            kk[np.ix_([i, i + 1], [i, i + 1])] += kv * np.array([[1, -1], [-1, 1]])
        kk = kk[:n, :n]
        lam, vec = eigh(kk, mm)
        lam = np.where(lam < 1e-9 * lam.max(), 0.0, lam)  # the rigid mode: exactly undamped
        cc = mm @ vec @ np.diag(2 * zeta * np.sqrt(lam)) @ vec.T @ mm
        return mm, kk, cc

    def thrust(t):
        return fp * min(t / tau, 1.0)

    def rhs_factory(n):
        mm, kk, cc = matrices(n)
        minv = np.linalg.inv(mm)

        def rhs(t, y):
            f = np.zeros(n)
            f[2] = thrust(t)
            return np.concatenate([y[n:], minv @ (f - cc @ y[n:] - kk @ y[:n])])

        return rhs

    r3, r4 = rhs_factory(3), rhs_factory(4)
    s1 = solve_ivp(
        r3, (0, tb), np.zeros(6), method="DOP853", rtol=1e-12, atol=1e-15, dense_output=True
    )
    y0 = np.concatenate([s1.y[:3, -1], [0.0], s1.y[3:, -1], [0.0]])
    # cut at the end of the ramp too, so that the reference never steps over a kink
    s2 = solve_ivp(r4, (tb, tau), y0, method="DOP853", rtol=1e-12, atol=1e-15, dense_output=True)
    s3 = solve_ivp(
        r4, (tau, 0.2), s2.y[:, -1], method="DOP853", rtol=1e-12, atol=1e-15, dense_output=True
    )
    t = res.time
    after = t >= tb
    ta = t[after]
    ya = np.where(ta < tau, s2.sol(np.minimum(ta, tau)), s3.sol(np.maximum(ta, tau)))
    acc = np.array([r4(ti, yi)[4:] for ti, yi in zip(t[after], ya.T, strict=True)]).T
    # the reference's own global error grows with the rigid travel (about 1e-8 of it here), so
    # the deformation (displacements relative to node 3) is compared, and the rigid part below
    rel, rel_ref = res.displacement[:3, after] - res.displacement[3, after], ya[:3] - ya[3]
    np.testing.assert_allclose(rel, rel_ref, rtol=0, atol=1e-9 * np.abs(rel_ref).max())
    np.testing.assert_allclose(
        res.acceleration[:, after], acc, rtol=0, atol=2e-9 * np.abs(acc).max()
    )
    # the rigid part: the centre of mass accelerates at F / m
    com = np.array(masses) @ res.acceleration[:, after] / sum(masses)
    np.testing.assert_allclose(
        com, np.array([thrust(x) for x in t[after]]) / sum(masses), rtol=1e-9
    )


def test_bundled_model_rockets_at_the_held_thrust_point_give_no_hold_response():
    """Thrust at the held point goes straight into the pin: no response, λ = −F before t_b."""
    from rpvuq.models import load_model

    rs = load_model("rpv_shuttle")
    basis = rs.modes(max_frequency_hz=450.0)  # highest mode >= 2 x the 200 Hz band
    prof = ThrustProfile.for_exit(40.0, 14.0, mass=rs.total_mass())
    res = initial_transient(rs, basis, prof, dt=5e-4, t_end=0.2, rocket_point="thrust_point")
    held = res.time < res.break_time
    assert np.all(res.acceleration_raw[:, held] == 0.0)
    np.testing.assert_allclose(res.restraint_force[held], -res.thrust[held], rtol=1e-12)
    assert res.output_names[0] == "nose" and np.abs(res.acceleration[:, ~held]).max() > 1.0


def test_transient_dataset_has_units_and_the_source():
    body = chain([50.0, 150.0], [2e6], zeta=0.04, points={})
    prof = ThrustProfile(
        ThrustCurve([0.0, 1.0], [1e4, 1e4]),
        mass=200.0,
        pin_strength=0.0,
        static_friction=0.0,
        rolling_friction=0.0,
        drag_area=0.0,
        t_end=0.5,
    )
    res = initial_transient(
        body, body.modes(n_modes=1), prof, t_end=0.05, output_dofs=[0], output_names=["rpv"]
    )
    ds = res.to_dataset()
    assert ds["acceleration"].dims == ("source", "location", "time")
    assert list(ds["source"].values) == ["initial_transient"]
    assert list(ds["location"].values) == ["rpv"]
    for name in ds.data_vars:
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
    assert ds["time"].attrs["units"] == "s"


# --- the free formulation against a direct integration, resistance, band, checks ----------------
def _chain4(zeta=0.04):
    masses = [20.0, 30.0, 80.0, 40.0]  # nose, RPV, rocket mount, thrust point
    springs = [4.0e5, 8.0e5, 3.0e6]
    return masses, springs, chain(masses, springs, zeta=zeta, points={"rocket": 2})


def _modal_damping(mm, kk, zeta):
    lam, vec = eigh(kk, mm)
    lam = np.where(lam < 1e-9 * lam.max(), 0.0, lam)  # rigid mode: undamped
    return mm @ vec @ np.diag(2 * zeta * np.sqrt(lam)) @ vec.T @ mm


def _newmark(mm, cc, kk, load, grid, u, v):
    """Average-acceleration Newmark on ``grid`` (any spacing) from (u, v); returns ü (n, nt)."""
    a = np.linalg.solve(mm, load(grid[0]) - cc @ v - kk @ u)
    out = [a]
    for k in range(1, grid.size):
        h = grid[k] - grid[k - 1]
        keff = kk + 2 / h * cc + 4 / h**2 * mm
        rhs = load(grid[k]) + mm @ (4 / h**2 * u + 4 / h * v + a) + cc @ (2 / h * u + v)
        un = np.linalg.solve(keff, rhs)
        vn = 2 / h * (un - u) - v
        a = 4 / h**2 * (un - u) - 4 / h * v - a
        u, v = un, vn
        out.append(a)
    return np.array(out).T, u, v


def test_free_formulation_agrees_with_direct_newmark_and_the_held_frame_does_not():
    """Direct Newmark (average acceleration, 20 µs steps, t_b and the ramp's end on the grid) of
    the assembled 4-dof chain: node 3 fixed until the pin breaks, then released (pin force gone
    at once), rolling friction and drag at node 3. The free formulation agrees within 1e-3 of the
    peak (measured 3e-5, Newmark's period error); the held frame (absolute ü = ẅ + a) is off by
    78 % of the peak (asserted > 20 %), with a fictitious holding force up to 0.71 of the pin
    force (asserted > 0.3)."""
    masses, springs, body = _chain4()
    zeta = 0.04
    fp, tau, pin = 12e3, 0.02, 7.3e3
    prof = ThrustProfile(
        ThrustCurve([0.0, tau, 1.0], [0.0, fp, fp]),
        mass=sum(masses),
        pin_strength=pin,
        static_friction=0.0,
        rolling_friction=0.05,
        drag_area=0.4,
        t_end=0.5,
    )
    basis = body.modes(n_modes=3)
    kw = dict(dt=2e-4, t_end=0.2, output_dofs=[0, 6, 12, 18], band_hz=None)
    free = initial_transient(body, basis, prof, **kw)
    held = initial_transient(body, basis, prof, formulation="held", **kw)
    assert free.formulation == "free" and held.formulation == "held"
    tb = free.break_time

    kk = np.zeros((4, 4))
    for i, kv in enumerate(springs):
        kk[np.ix_([i, i + 1], [i, i + 1])] += kv * np.array([[1, -1], [-1, 1]])
    mm = np.diag(masses)
    c3, c4 = _modal_damping(mm[:3, :3], kk[:3, :3], zeta), _modal_damping(mm, kk, zeta)

    def load(t, n):
        f = np.zeros(n)
        f[2] = float(prof.thrust_force(t))
        if n == 4:
            f[3] = -float(prof.resistance(max(t, tb)))
        return f

    h = 2e-5
    fine = h * np.arange(round(0.2 / h) + 1)
    g1 = np.unique(np.concatenate([fine[fine < tb], [tb]]))
    g2 = np.unique(np.concatenate([[tb, tau], fine[fine > tb]]))
    a1, u, v = _newmark(mm[:3, :3], c3, kk[:3, :3], lambda t: load(t, 3), g1, *np.zeros((2, 3)))
    a2, _, _ = _newmark(mm, c4, kk, lambda t: load(t, 4), g2, np.append(u, 0), np.append(v, 0))
    acc1 = np.vstack([a1, np.zeros(g1.size)])  # thrust point held: ü_3 = 0
    t_all = np.concatenate([g1[:-1], g2])
    acc = np.concatenate([acc1[:, :-1], a2], axis=1)
    idx = np.searchsorted(t_all, free.time - 1e-12)
    np.testing.assert_allclose(t_all[idx], free.time, atol=1e-12)
    ref = acc[:, idx]
    scale = np.abs(ref).max()
    np.testing.assert_allclose(free.acceleration, ref, rtol=0, atol=1e-3 * scale)
    absolute_held = held.acceleration + held.frame_acceleration
    assert np.abs(absolute_held - ref).max() > 0.2 * scale
    # the held frame needs a fictitious holding force of the order of the released pin force
    after = held.time >= tb
    assert np.abs(held.restraint_force[after]).max() > 0.3 * pin
    assert np.all(free.restraint_force[after] == 0.0)


@settings(max_examples=12, deadline=None)
@given(
    st.floats(0.0, 0.3),
    st.floats(0.0, 2.0),
    st.lists(st.floats(5.0, 100.0), min_size=4, max_size=4),
)
def test_centre_of_mass_runs_at_thrust_less_resistance(mu_r, drag_area, masses):
    """Momentum (free formulation, complete modes): the centre of mass accelerates at
    (F − R)/m after the break, R = μ_r m g + ½ ρ C_d A v² acting against the motion."""
    springs = [4.0e5, 8.0e5, 3.0e6]
    body = chain(masses, springs, zeta=0.04, points={"rocket": 2})
    m = sum(masses)
    prof = ThrustProfile(
        ThrustCurve([0.0, 0.02, 1.0], [0.0, 12e3, 12e3]),
        mass=m,
        pin_strength=5e3,
        static_friction=0.0,
        rolling_friction=mu_r,
        drag_area=drag_area,
        t_end=0.5,
    )
    res = initial_transient(
        body,
        body.modes(n_modes=3),
        prof,
        dt=2e-4,
        t_end=0.3,
        output_dofs=[0, 6, 12, 18],
        band_hz=None,
    )
    after = res.time >= res.break_time
    com = np.array(masses) @ res.acceleration[:, after] / m
    t = res.time[after]
    want = (prof.thrust_force(t) - prof.resistance(t)) / m
    np.testing.assert_allclose(com, want, rtol=0, atol=1e-8 * np.abs(want).max())
    assert np.all(prof.resistance(t) >= mu_r * m * 9.80665 * (1 - 1e-12))


def test_initial_transient_free_is_the_default_formulation():
    masses, _, body = _chain4()
    prof = ThrustProfile(
        ThrustCurve([0.0, 0.02, 1.0], [0.0, 12e3, 12e3]),
        mass=sum(masses),
        pin_strength=7e3,
        static_friction=0.0,
        t_end=0.5,
    )
    basis = body.modes(n_modes=3)
    from rpvuq.excitation.transient import free_along_x, free_along_x_modes, initial_transient_free

    fb = body.modes(free_along_x(body), n_modes=4)
    auto = free_along_x_modes(body, basis)
    np.testing.assert_allclose(auto.frequency_hz, fb.frequency_hz, rtol=1e-9, atol=1e-9)
    a = initial_transient(body, basis, prof, t_end=0.1, output_dofs=[0], band_hz=None)
    b = initial_transient_free(body, basis, fb, prof, t_end=0.1, output_dofs=[0], band_hz=None)
    np.testing.assert_allclose(a.acceleration, b.acceleration, rtol=0, atol=1e-9)


@pytest.mark.parametrize("f_hz", [20.0, 150.0, 200.0, 400.0, 1000.0])
def test_band_limit_is_the_zero_phase_butterworth(f_hz):
    """A sine through band_limit: amplitude |H|² of the digital Butterworth (bilinear, order 4),
    1 / (1 + (tan(π f/fs) / tan(π f_c/fs))⁸), and no phase shift (middle of a 2 s record)."""
    from rpvuq.excitation.transient import band_limit

    dt, fc = 1e-4, 200.0
    t = dt * np.arange(20001)
    x = np.sin(2 * np.pi * f_hz * t)
    y = band_limit(x[None], dt, fc)[0]
    ratio = np.tan(np.pi * f_hz * dt) / np.tan(np.pi * fc * dt)
    gain = 1.0 / (1.0 + ratio**8)
    mid = slice(5000, 15001)
    np.testing.assert_allclose(y[mid], gain * x[mid], rtol=0, atol=2e-3 * max(gain, 1e-3))
    np.testing.assert_array_equal(band_limit(x, dt, None), x)


def test_input_checks():
    masses, _, body = _chain4()
    basis = body.modes(n_modes=3)

    def prof(**kw):
        base = dict(mass=sum(masses), pin_strength=7e3, static_friction=0.0, t_end=0.5)
        base.update(kw)
        return ThrustProfile(ThrustCurve([0.0, 0.02, 1.0], [0.0, 12e3, 12e3]), **base)

    p = prof()
    run = dict(output_dofs=[0], t_end=0.1, band_hz=None)
    with pytest.raises(ConfigError, match="damping_ratio"):
        initial_transient(body, basis, p, damping_ratio="x", **run)
    with pytest.raises(ConfigError, match=r"profile.mass = 100.*body.total_mass\(\) = 170"):
        initial_transient(body, basis, prof(mass=100.0), **run)
    with pytest.raises(ConfigError, match=r"dt = 0\.5 s: accepted 0 < dt <= t_end"):
        initial_transient(body, basis, p, dt=0.5, **run)
    with pytest.raises(ConfigError, match="formulation"):
        initial_transient(body, basis, p, formulation="dalembert", **run)
    with pytest.raises(ConfigError, match="band_hz"):
        initial_transient(body, basis, p, output_dofs=[0], t_end=0.1, dt=1e-3, band_hz=600.0)
    two = body.modes(n_modes=2)  # truncated below 2 x band
    with pytest.raises(ConfigError, match="2 x band_hz"):
        initial_transient(body, two, p, output_dofs=[0], t_end=0.1, band_hz=50.0)
    with pytest.raises(ConfigError, match="profile must be a ThrustProfile"):
        initial_transient(body, basis, object(), **run)


def test_default_rocket_points_are_the_cross_arm_mounts():
    from rpvuq.excitation.transient import DEFAULT_ROCKET_MOUNTS, rocket_vector

    body = chain(
        [10.0, 20.0, 30.0],
        [1e5, 1e5],
        zeta=0.04,
        points={"cross_rear_arm": 0, "cross_front_arm": 1},
    )
    e = rocket_vector(body)
    assert DEFAULT_ROCKET_MOUNTS == ("cross_rear_arm", "cross_front_arm")
    assert e[0] == e[6] == 0.5 and e.sum() == 1.0


def test_band_limit_of_a_step_from_rest():
    """A unit step at the first sample with the history before it known to be 0: the zero-phase
    filter's impulse response h is symmetric with unit area, so the filtered step at the first
    sample is Σ_{k≤0} h_k = ½ + ½ h_0, and → 1 later; without ``before`` the odd extension
    continues the step backwards (≈ 1)."""
    from scipy.signal import butter, sosfiltfilt

    from rpvuq.excitation.transient import band_limit

    x = np.ones(2000)
    y = band_limit(x, 1e-4, 200.0, before=0.0)
    impulse = np.zeros(4001)
    impulse[2000] = 1.0
    h0 = sosfiltfilt(butter(4, 200.0, fs=1e4, output="sos"), impulse)[2000]  # central tap
    assert y[0] == pytest.approx(0.5 + 0.5 * h0, abs=1e-6)  # the taps at and before the jump
    assert y[-1] == pytest.approx(1.0, abs=1e-6)
    assert band_limit(x, 1e-4, 200.0)[0] == pytest.approx(1.0, abs=1e-9)


def test_an_early_end_cuts_the_record_and_leaves_the_raw_history_before_it():
    """t_end off the grid (the RPV's separation in the launch study): samples k dt <= t_end,
    t_end recorded, and the raw (causal) history on those samples is the longer run's, to the
    round-off of the modal recursion."""
    masses, _, body = _chain4()
    prof = ThrustProfile(
        ThrustCurve([0.0, 0.02, 1.0], [0.0, 12e3, 12e3]),
        mass=sum(masses),
        pin_strength=7e3,
        static_friction=0.0,
        t_end=0.5,
    )
    basis = body.modes(n_modes=3)
    dt, t_cut = 1e-4, 0.0637251
    long = initial_transient(body, basis, prof, dt=dt, t_end=0.1, output_dofs=[0], band_hz=None)
    short = initial_transient(body, basis, prof, dt=dt, t_end=t_cut, output_dofs=[0])
    assert short.t_end == t_cut and long.t_end == 0.1
    assert short.time[-1] <= t_cut < short.time[-1] + dt
    assert short.time.size == 638
    n = short.time.size
    scale = float(np.abs(long.acceleration_raw).max())
    np.testing.assert_allclose(
        short.acceleration_raw, long.acceleration_raw[:, :n], rtol=0, atol=1e-12 * scale
    )
    assert short.to_dataset().attrs["t_end"] == t_cut
