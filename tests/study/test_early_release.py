"""The release of a thrust-driven launch whose rockets burn out before the brake (issue 12).

The scaled thrust curve reaches a low exit velocity only by a longer run: the rockets burn out,
friction and drag decelerate the shuttle, the arms' force on the RPV falls to zero before brake
contact and the RPV separates then (rpvuq.excitation.release_early). On the toy bodies
(tests/study/toys.py) this happens below about 36 m/s (at 36 m/s contact is 6 ms before burn-out);
on the bundled models below about 38 m/s. The initial transient (the RPV+shuttle) ends at the
separation, the release carries on from there, the rocket exhaust keeps acting to burn-out.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from rpvuq.cli import main
from rpvuq.config import parse_case
from rpvuq.excitation.release import ReleaseBodies, ReleaseOptions, ReleaseRecord
from rpvuq.excitation.release_early import QuasiStaticArm, RunArm
from rpvuq.excitation.thrust_curve import G
from rpvuq.excitation.transient import initial_transient
from rpvuq.fe.assembly import assemble
from rpvuq.fe.dofs import UZ
from rpvuq.io import read_dataset
from rpvuq.study import launch
from rpvuq.study.launch import prepare_launch
from rpvuq.study.launch_sources import EXHAUST_AFTER_RELEASE

from .test_launch_sources import _data, _toml
from .toys import toy_model

pytestmark = pytest.mark.filterwarnings("ignore:free_basis reaches:UserWarning")


@pytest.fixture(autouse=True)
def toy_models(monkeypatch):
    monkeypatch.setattr(launch, "load_model", toy_model)


def _case_data(velocity=None):
    """The release alone (the others off, smooth rails), thrust-driven at ``velocity``."""
    off = ("track_unevenness", "launcher_feedback", "initial_transient", "engine")
    data = _data({name: False for name in (*off, "rocket_exhaust")})
    data["rails"] = {"kind": "smooth"}
    if velocity is not None:
        data["motion"] = {"profile": "thrust", "exit_velocity": velocity}
    return data


_BESIDE_VSI = ("initial_transient", "release", "engine", "rocket_exhaust")


def _beside_vsi(velocity, sources=_BESIDE_VSI):
    """The sources beside the VSI run (``sources`` of them on, the VSI pair off: the early
    release does not touch them), thrust-driven at ``velocity``."""
    data = _data({"track_unevenness": False, "launcher_feedback": False})
    for name in _BESIDE_VSI:
        if name not in sources:
            data["sources"][name] = False
    data["rails"] = {"kind": "smooth"}
    data["motion"] = {"profile": "thrust", "exit_velocity": velocity}
    return data


@pytest.fixture(scope="module")
def launches():
    """Prepared launches and their Datasets at 30 m/s (before the brake) and 40 m/s (at it)."""
    saved = launch.load_model
    launch.load_model = toy_model
    try:
        out = {}
        for velocity in (30.0, 40.0):
            setup = prepare_launch(parse_case(_beside_vsi(velocity)))
            out[velocity] = setup, setup.run()
        return out
    finally:
        launch.load_model = saved


def _transient_alone(setup, t_end):
    """The initial transient kernel run to ``t_end`` on the clock (the study's own call,
    independently placed), scaled by the case."""
    clock = setup.clock
    dofs = [setup.vehicle_body.point_dof(name, UZ) for name in setup.locations]
    spec = setup.case.sources.initial_transient
    res = initial_transient(
        setup.vehicle_body,
        setup.transient_basis,
        setup.thrust_profile,
        free_basis=setup.free_x_basis,
        dt=clock.dt,
        t_end=t_end,
        output_dofs=dofs,
        output_names=setup.locations,
        band_hz=clock.band_hz,
        break_duration=spec.break_duration,
    )
    history = np.zeros((len(dofs), clock.n_time))
    history[:, : res.time.size] = res.acceleration
    return spec.scale * history, res


def test_the_initial_transient_ends_where_the_rpv_leaves_the_arms(launches):
    """Before the brake: the RPV+shuttle's transient is zero after the separation (the release
    time, the same float), nonzero up to it, and is the kernel's run to that time; its raw,
    causal history there is that of the run to brake contact (to round-off), so ending it
    early removes only what comes after the separation."""
    setup, ds = launches[30.0]
    a = ds.attrs
    assert a["release_kind"] == "before_brake"
    assert a["first_motion"] < a["release"] < a["burn_end"] < a["brake_contact"]
    assert a["initial_transient_end"] == a["release"]
    t = ds["time"].values
    tr = ds["acceleration"].sel(source="initial_transient").values
    rel = ds["acceleration"].sel(source="release").values
    assert np.all(tr[:, t > a["release"]] == 0.0)
    assert np.abs(tr[:, t <= a["release"]][:, -10:]).max() > 0.0
    # the hand-over: the transient's last sample is the last at or before t_s, the release's
    # first the first at or after it (no sample carries both unless t_s falls on one)
    last, first = np.flatnonzero(np.any(tr != 0, 0))[-1], np.flatnonzero(np.any(rel != 0, 0))[0]
    assert t[last] <= a["release"] <= t[first] and first - last == 1
    mine, res = _transient_alone(setup, a["release"])
    np.testing.assert_array_equal(tr, mine)
    _, full = _transient_alone(setup, setup.clock.brake_contact)
    n = res.time.size
    scale = float(np.abs(full.acceleration_raw).max())
    np.testing.assert_allclose(
        res.acceleration_raw, full.acceleration_raw[:, :n], rtol=0, atol=1e-12 * scale
    )
    assert full.time.size > n + 50  # the contact lies tens of ms later: there was a tail to cut


def test_the_initial_transient_of_a_release_on_the_brake_is_unchanged(launches):
    """At the brake the transient still runs to brake contact, bit for bit the kernel's run."""
    setup, ds = launches[40.0]
    a = ds.attrs
    assert a["release_kind"] == "at_brake"
    assert a["initial_transient_end"] == a["brake_contact"] < a["release"]
    mine, _ = _transient_alone(setup, setup.clock.brake_contact)
    np.testing.assert_array_equal(ds["acceleration"].sel(source="initial_transient").values, mine)


def test_the_separation_does_not_depend_on_the_release_being_on(launches):
    """The transient finds the separation from the RPV+shuttle alone (its rpv part), the release
    from the free RPV's numbering: the same arm force bit for bit, so the transient is the same
    with the release off, and its end is the release time."""
    setup, ds = launches[30.0]
    only = prepare_launch(parse_case(_beside_vsi(30.0, ("initial_transient",)))).run()
    np.testing.assert_array_equal(
        only["acceleration"].sel(source="initial_transient").values,
        ds["acceleration"].sel(source="initial_transient").values,
    )
    assert only.attrs["initial_transient_end"] == ds.attrs["release"]
    assert only.attrs["release_kind"] == "none"
    bodies = ReleaseBodies(
        setup.vehicle_body,
        setup.transient_basis,
        setup.free_body,
        setup.free_basis,
        setup.free_x_basis,
    )
    quasi = QuasiStaticArm(bodies, ReleaseOptions(), ReleaseRecord(output_points=setup.locations))
    run = RunArm(setup.vehicle_body, setup.transient_basis, bodies.n_rpv_dofs)
    a, f = np.array([0.3, -0.5]), np.array([2e3, 0.0])
    np.testing.assert_array_equal(run.arm_force(a, f), quasi.arm_force(a, f))


def test_the_exhaust_acts_to_burn_out_after_an_early_separation(launches):
    """The RPV stays in the exhaust field after it leaves the arms (5 ms before burn-out on the
    toy at 30 m/s): the exhaust history runs on to burn-out, zero after, and the Dataset says
    so; the combined history is the sum of the four sources."""
    _, ds = launches[30.0]
    a = ds.attrs
    assert a["rocket_exhaust_after_release"] == EXHAUST_AFTER_RELEASE
    assert a["rocket_exhaust_end"] == a["burn_end"]
    t = ds["time"].values
    ex = ds["acceleration"].sel(source="rocket_exhaust").values
    between = (t > a["release"]) & (t <= a["burn_end"])
    assert between.sum() >= 4
    assert np.all(np.abs(ex[:, between]).max(-1) > 0.0)
    assert np.all(ex[:, t > a["burn_end"] + 1e-12] == 0.0)
    parts = ds["acceleration"].values
    assert tuple(ds["source"].values) == _BESIDE_VSI
    np.testing.assert_array_equal(ds["combined_acceleration"].values, parts.sum(0))
    assert np.abs(parts).max(-1).min() > 0.0  # every source contributes at every location


def test_low_exit_velocity_thrust_driven_launch_runs_from_the_command_line(tmp_path):
    """`rpvuq run CASE --set motion.profile="thrust" --set motion.exit_velocity=30` exits 0 with
    the sources beside the VSI run on, the release before brake contact (after the thrust's
    tail-off began, before burn-out) and the transient ending there."""
    path = tmp_path / "toy.toml"
    data = _beside_vsi(40.0)
    del data["motion"]
    path.write_text(_toml(data))
    out = tmp_path / "toy.nc"
    argv = ["run", str(path), "--set", 'motion.profile="thrust"', "--set"]
    assert main([*argv, "motion.exit_velocity=30", "-o", str(out), "--quiet"]) == 0
    ds = read_dataset(out)
    a = ds.attrs
    assert a["release_kind"] == "before_brake"
    assert a["first_motion"] < a["release"] < a["burn_end"] < a["brake_contact"]
    assert a["release_contact_arm_force"] < 0.0
    assert a["initial_transient_end"] == a["release"]
    t = ds["time"].values
    assert np.all(
        ds["acceleration"].sel(source="initial_transient").values[:, t > a["release"]] == 0
    )


@pytest.mark.parametrize("velocity, kind", [(40.0, "at_brake"), (30.0, "before_brake")])
def test_the_release_kind_follows_the_arm_force_at_contact(velocity, kind):
    """Above the exit velocity at which the rockets outlast the run the release is on the brake
    (after contact), below it before, where the run's acceleration crosses zero in the thrust's
    tail-off (N ≈ m_rpv a), with no arm force left; the release history is zero before it."""
    setup = prepare_launch(parse_case(_case_data(velocity)))
    ds = setup.run()
    a = ds.attrs
    assert a["release_kind"] == kind
    assert (a["release"] > a["brake_contact"]) == (kind == "at_brake")
    assert (a["release_contact_arm_force"] > 0.0) == (kind == "at_brake")
    if kind == "at_brake":
        return
    p = setup.thrust_profile
    end = p.thrust.end_time
    # N = Γ_rpvᵀΓ_x a + Γ_rpvᵀΓ_z g (the thrust acts at the held thrust point): exactly m_rpv a
    # for a complete mode set; the toy's 15 held modes leave Γ_rpvᵀΓ_z g = -29 N of x force
    # under gravity (mass fraction 0.9992), which moves the zero 0.6 ms before that of a
    mass = assemble(setup.vehicle_body.structure).mass
    n_rpv = 6 * setup.free_body.structure.n_nodes
    r_x, r_z = np.zeros(mass.shape[0]), np.zeros(mass.shape[0])
    r_x[0::6], r_z[2::6] = 1.0, 1.0
    r_rpv = np.where(np.arange(r_x.size) < n_rpv, r_x, 0.0)
    phi = setup.transient_basis.shapes
    g_rpv, g_x, g_z = (phi.T @ (mass @ r) for r in (r_rpv, r_x, r_z))
    t_zero = brentq(
        lambda t: g_rpv @ g_x * float(p.acceleration(t)) + g_rpv @ g_z * G,
        end - 0.02,
        end,
        xtol=1e-14,
    )
    assert a["release"] == pytest.approx(t_zero, abs=1e-12)
    # the root of N: no arm force left at the separation (Brent's 1e-14 s times N' ~ 1e6 N/s)
    assert abs(a["release_arm_force"]) < 1e-6 * abs(a["release_contact_arm_force"])
    rel = ds["acceleration"].sel(source="release").values
    t = ds["time"].values
    assert np.all(rel[:, t < a["release"]] == 0.0)
    assert np.abs(rel[:, t >= a["release"]]).max() > 0.0
    assert np.all(np.isfinite(ds["combined_acceleration"].values))
    np.testing.assert_array_equal(ds["combined_acceleration"].values, rel)


def test_an_early_release_out_of_reach_is_refused_in_case_words(monkeypatch):
    """A kernel refusal of the early release (here: re-contact) comes back naming the case keys
    motion.profile and motion.exit_velocity and what they accept."""
    from rpvuq.errors import ConfigError
    from rpvuq.study import launch_sources

    def refuse(*args, **kwargs):
        raise ConfigError("the shuttle would catch the RPV again (re-contact is not modelled)")

    monkeypatch.setattr(launch_sources, "early_release", refuse)
    with pytest.raises(ConfigError) as info:
        prepare_launch(parse_case(_case_data(30.0)))
    message = str(info.value)
    assert "motion.profile = 'thrust'" in message and "motion.exit_velocity = 30 m/s" in message
    assert "re-contact" in message and "'constant_acceleration' takes any exit velocity" in message
