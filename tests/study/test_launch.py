"""rpvuq.study.launch: a launch case -> Dataset, the scenario study and the modes table.

The bundled bodies take seconds to build, so these tests swap in the small toy bodies of
rpvuq.vsi.toy_bodies (monkeypatching rpvuq.study.launch.load_model); the run's results are compared
with the kernels called directly, and the Dataset against the io conventions.
"""

import numpy as np
import pytest

from rpvuq.config import parse_case
from rpvuq.errors import ConfigError, ConvergenceError
from rpvuq.io import read_dataset, write_dataset
from rpvuq.models.body import SENSORS
from rpvuq.study import check_case, launch, launch_scenarios
from rpvuq.vsi import launch_coupling as lc
from rpvuq.vsi.toy_bodies import toy_launcher, toy_vehicle

_BODIES = {}


def _toy(name):
    if name not in _BODIES:
        _BODIES[name] = toy_launcher() if name == "launcher" else toy_vehicle()
    return _BODIES[name]


@pytest.fixture(autouse=True)
def toy_models(monkeypatch):
    monkeypatch.setattr(launch, "load_model", _toy)


def _run(ds):
    """The VSI run's part of a launch Dataset: its carrying wheels, first motion to contact."""
    on = ds["time"].values >= ds.attrs["vsi_start"] - 1e-12
    on &= ds["time"].values <= ds.attrs["brake_contact"] + 1e-12
    return ds.isel(time=np.flatnonzero(on)).sel(wheel=ds["carrying"].values.astype(bool))


def _case(**tables):
    data = {
        "case": {"kind": "launch", "name": "toy"},
        "rails": {"kind": "sine", "amplitude": 1e-3, "wavelength": 1.5},
        "contact": {"stiffness": 2e7},
        "solver": {
            "time_step": 2e-3,
            "vehicle_modes": 10,
            "launcher_modes": 6,
        },
    }
    for key, value in tables.items():
        data[key] = value if key in ("rails", "contact") else {**data.get(key, {}), **value}
    if data["solver"].get("coupling", "iterative") == "iterative":
        data["solver"].setdefault("tolerance", 1e-5)
    return parse_case(data)


def test_run_launch_dataset_follows_the_conventions(tmp_path):
    ds = launch.run_launch(_case())
    assert list(ds["source"].values) == ["track_unevenness", "launcher_feedback"]
    assert list(ds["location"].values) == list(SENSORS)
    assert ds["acceleration"].dims == ("source", "location", "time")
    assert ds["wheel_load"].dims == ("wheel", "time") and ds.sizes["wheel"] == 12
    assert int(ds["carrying"].sum()) == 4 and int(ds["contact_active"].max("time").sum()) == 4
    for name in ("firing", "first_motion", "brake_contact", "release", "band_hz"):
        assert name in ds.attrs
    for name in ("coupling_residual", "x", "v", "a", "wheel_load_amplification"):
        assert name in ds
    for name, var in {**ds.data_vars, **ds.coords}.items():
        assert "long_name" in var.attrs, name
        if name not in ("location", "source", "wheel"):
            assert "units" in var.attrs, name
    # motion: from rest to the exit velocity when the front wheels reach x = 16 m
    v = _run(ds)["v"].values
    assert v[0] == 0.0 and abs(v[-1] - 40.0) < 1e-9
    assert abs(float(ds["wheel_position"].max()) - 16.0) < 1e-9
    assert ds.attrs["converged"] == 1 and ds.attrs["iterations"] >= 2
    # the clock: firing at 0, the uniform run from the pin break (about 50 ms) to contact
    assert 0.04 < ds.attrs["first_motion"] < 0.06
    assert abs(ds.attrs["brake_contact"] - ds.attrs["first_motion"] - 0.7) < 1e-9
    # amplification = load / static
    run = _run(ds)
    ratio = run["wheel_load"] / run["static_wheel_load"]
    np.testing.assert_allclose(run["wheel_load_amplification"], ratio, rtol=1e-12)
    path = write_dataset(ds, tmp_path / "toy.nc")
    back = read_dataset(path)
    np.testing.assert_allclose(back["acceleration"].values, ds["acceleration"].values)


def test_sources_are_the_rigid_rail_response_and_the_rest():
    """track_unevenness = vehicle alone on the rigid uneven rails (independently recomputed
    with the kernels), launcher_feedback = coupled minus it."""
    case = _case()
    ds = _run(launch.run_launch(case))
    problem, _ = launch.launch_problem_of_case(case)
    rigid_problem = lc.launch_problem(
        problem.vehicle,
        None,
        lc.constant_acceleration_motion(40.0, 14.0, 1.0),
        launch.launch_rails(case),
        time_step=2e-3,
        n_steps=problem.nt - 1,
    )
    rigid = lc.solve_monolithic(rigid_problem)
    np.testing.assert_allclose(
        ds["acceleration"].sel(source="track_unevenness").values,
        rigid.acceleration,
        atol=1e-9 * np.abs(rigid.acceleration).max(),
    )
    coupled = lc.solve_monolithic(problem)
    total = ds["acceleration"].sum("source").values
    assert np.max(np.abs(total - coupled.acceleration)) < 1e-3 * np.abs(coupled.acceleration).max()


def test_switching_sources_off():
    no_feedback = launch.run_launch(_case(sources={"launcher_feedback": False}))
    assert list(no_feedback["source"].values) == ["track_unevenness"]
    assert no_feedback.attrs["launcher_modes"] == 0
    smooth = launch.run_launch(_case(sources={"track_unevenness": False}, rails={"kind": "smooth"}))
    assert list(smooth["source"].values) == ["launcher_feedback"]
    # smooth rails: the feedback is the launcher's response to the moving weight alone
    assert float(np.abs(smooth["acceleration"]).max()) > 0.0


def test_monolithic_and_iterative_cases_agree():
    it = launch.run_launch(_case())
    mono = launch.run_launch(_case(solver={"coupling": "monolithic"}))
    dyn = np.abs(mono["wheel_load"] - mono["static_wheel_load"]).max()
    assert float(np.abs(it["wheel_load"] - mono["wheel_load"]).max() / dyn) < 1e-3
    assert "coupling_residual" not in mono


def test_non_convergence_reaches_the_caller():
    with pytest.raises(ConvergenceError) as info:
        launch.run_launch(_case(solver={"max_iterations": 1, "window": 0.0}))
    assert info.value.history.iterations == 1


def test_scenario_study_envelope_is_the_maximum():
    study = launch_scenarios.run_scenario_study(
        _case(),
        scenarios=(
            "running_only",
            "all_wheels",
            ["port_top_front", "starboard_top_rear", "port_top_rear", "starboard_top_front"],
        ),
    )
    assert study.sizes["scenario"] == 3
    np.testing.assert_array_equal(study["envelope"], study["peak_acceleration"].max("scenario"))
    # the scenario named for each envelope value is one that reaches it
    for source in study["source"].values:
        for loc in study["location"].values:
            which = str(study["envelope_scenario"].sel(source=source, location=loc).values)
            got = study["peak_acceleration"].sel(scenario=which, source=source, location=loc)
            assert float(got) == float(study["envelope"].sel(source=source, location=loc))
    # a user list naming the four running wheels is running_only
    np.testing.assert_allclose(
        study["peak_acceleration"].isel(scenario=2), study["peak_acceleration"].isel(scenario=0)
    )


def test_launch_modes_table():
    ds = launch.launch_modes(_case(), 5)
    assert list(ds["body"].values) == ["vehicle_on_contact", "vehicle_on_rigid_rails", "launcher"]
    assert ds["frequency_hz"].shape == (3, 5) and ds["frequency_hz"].attrs["units"] == "Hz"
    expected = toy_launcher().modes(n_modes=5).frequency_hz
    np.testing.assert_allclose(ds["frequency_hz"].sel(body="launcher"), expected, rtol=1e-10)
    with pytest.raises(ConfigError, match="n_modes"):
        launch.launch_modes(_case(), 0)


def test_thrust_driven_motion_runs():
    ds = launch.run_launch(_case(motion={"profile": "thrust"}, solver={"time_step": 2e-3}))
    v = _run(ds)["v"].values
    assert v[0] == 0.0 and abs(v[-1] - 40.0) < 0.1  # held before the pin breaks, then 40 m/s
    assert np.nanmax(ds["a"].values) > 0.0


def test_run_launch_rejects_other_cases():
    with pytest.raises(ConfigError, match="LaunchCase"):
        launch.run_launch(object())


def test_case_duration_is_the_run_to_the_launcher_end():
    case = _case()
    ds = launch.run_launch(case)
    _, duration = launch.launch_motion(case, launch.load_model(case.models.vehicle))
    assert abs(duration - 0.7) < 1e-12  # 14 m from rest to 40 m/s
    assert ds.attrs["duration"] == duration


def test_large_mass_case_is_the_kernel_and_records_the_method():
    """contact.method = "large_mass" reaches vehicle_modal (the run equals the kernels called
    directly to round-off), the Dataset records the method and ratio instead of a contact
    stiffness, and iterative and monolithic cases agree (1e-3 of the dynamic wheel load)."""
    case = _case(contact={"method": "large_mass", "mass_ratio": 1e5})
    ds = launch.run_launch(case)
    assert ds.attrs["contact_method"] == "large_mass" and ds.attrs["contact_mass_ratio"] == 1e5
    assert "contact_stiffness" not in ds.attrs and ds.attrs["converged"] == 1
    veh = lc.vehicle_modal(
        toy_vehicle(), "running_only", method="large_mass", mass_ratio=1e5, n_modes=10
    )
    assert ds.attrs["vehicle_modes"] == veh.n_modes == 14
    problem = lc.launch_problem(
        veh,
        lc.launcher_modal(toy_launcher(), n_modes=6),
        lc.constant_acceleration_motion(40.0, 14.0, 1.0),
        launch.launch_rails(case),
        time_step=2e-3,
        n_steps=ds.attrs["n_steps"],
    )
    direct = lc.solve_iterative(problem, tolerance=1e-5, accelerator="iqn_ils", window=0.02)
    dyn = float(np.abs(direct.wheel_load - direct.static_load[:, None]).max())
    assert float(np.abs(_run(ds)["wheel_load"].values - direct.wheel_load).max()) < 1e-9 * dyn
    mono = launch.run_launch(
        _case(
            contact={"method": "large_mass", "mass_ratio": 1e5}, solver={"coupling": "monolithic"}
        )
    )
    assert float(np.abs(mono["wheel_load"] - ds["wheel_load"]).max()) < 1e-3 * dyn
    springs = launch.run_launch(_case(solver={"coupling": "monolithic"}))
    assert springs.attrs["contact_method"] == "springs"
    assert springs.attrs["contact_stiffness"] == 2e7 and "contact_mass_ratio" not in springs.attrs


def test_large_mass_modes_table_is_the_vehicle_held_at_its_wheels():
    """With the large-mass contact the vehicle_on_contact row drops the modes the large masses
    add: what is left are the modes of the vehicle held rigidly at the scenario's wheels
    (BodyModel.on_rails without springs, an independent eigen-solve), to 1e-5 (measured 6e-8)."""
    from rpvuq.vsi.scenarios import scenario

    ds = launch.launch_modes(_case(contact={"method": "large_mass"}), 5)
    body = toy_vehicle()
    held = body.modes(body.on_rails(scenario("running_only").wheels), n_modes=5).frequency_hz
    np.testing.assert_allclose(
        ds["frequency_hz"].sel(body="vehicle_on_contact"), held, rtol=1e-5, atol=1e-9
    )


def test_time_step_accuracy_rule_is_checked_naming_the_key():
    """The accuracy rule min(0.1 / f_acc, λ_min / (6 v)) refuses a step, naming
    solver.time_step and the largest accepted step: measured rails (λ_min = 0.12 m, f_in =
    333 Hz at 40 m/s) allow 0.5 ms with the toy's 10 modes (71 Hz); 0.5 m waves (80 Hz) allow
    1/(10 * 71 Hz) = 1.4 ms, 3 m waves (13 Hz) 1/(10 * 13 Hz) = 7.5 ms."""
    with pytest.raises(ConfigError, match=r"solver\.time_step = 0\.001 s.*<= 0\.0005 s"):
        launch.run_launch(_case(rails={"kind": "measured"}, solver={"time_step": 1e-3}))
    # rpvuq check runs the same rule (what check passes, run does not refuse for input)
    with pytest.raises(ConfigError, match=r"solver\.time_step = 0\.001 s.*<= 0\.0005 s"):
        check_case(_case(rails={"kind": "measured"}, solver={"time_step": 1e-3}))
    check_case(_case(rails={"kind": "measured"}, solver={"time_step": 5e-4}))
    veh = lc.vehicle_modal(toy_vehicle(), "running_only", stiffness=2e7, n_modes=10)
    lau = lc.launcher_modal(toy_launcher(), n_modes=6)
    f_max = float(veh.frequency_hz.max())
    assert lc.accurate_time_step(veh, lau, 40.0, 0.12) == pytest.approx(0.12 / 240.0)
    assert lc.accurate_time_step(veh, lau, 40.0, 0.5) == pytest.approx(0.1 / f_max)
    assert lc.accurate_time_step(veh, lau, 40.0, 3.0) == pytest.approx(3.0 / 40.0 / 10.0)
    assert lc.accurate_time_step(veh, None, 40.0, None) == np.inf


def test_an_exit_velocity_below_the_thrust_curves_least_is_refused_only_when_thrust_driven():
    """With the toy vehicle's mass no thrust scale exits below a least speed (the scale that just
    breaks the pin already exits faster). A thrust-driven run there is refused, naming
    exit_velocity; a constant-acceleration run takes the thrust-driven profile only for its
    clock (ignition to pin break, the burn) and is checked and run at the speed asked."""
    slow = {"exit_velocity": 10.0}
    with pytest.raises(ConfigError, match="exit_velocity = 10 m/s is not reached by any thrust"):
        check_case(_case(motion={"profile": "thrust", **slow}))
    case = _case(motion=slow)
    check_case(case)
    ds = launch.run_launch(case)
    # the vehicle's velocity at the last sample of the run: the exit velocity asked
    assert float(_run(ds)["v"].max()) == pytest.approx(10.0, rel=1e-3)


def test_reference_time_step_passes_the_stability_and_accuracy_checks(monkeypatch):
    """The bundled reference launch (experiments/launch/reference.toml, 0.25 ms): the frozen
    one-step map's spectral radius is 1 to round-off (measured 1 + 3e-10) and the accuracy
    rule allows 0.30 ms; at 5 ms the coupled step is unstable (radius 1.014)."""
    from pathlib import Path

    from rpvuq.config import load_case
    from rpvuq.models import load_model

    monkeypatch.setattr(launch, "load_model", load_model)
    path = Path(__file__).parents[2] / "experiments" / "launch" / "reference.toml"
    case = load_case(path)
    problem, _ = launch.launch_problem_of_case(case)
    assert problem.dt == 2.5e-4
    assert lc.check_time_step(problem) <= lc.STABLE_RADIUS
    accurate = lc.accurate_time_step(problem.vehicle, problem.launcher, 40.0, 0.12)
    assert accurate == pytest.approx(0.3e-3, rel=1e-3)
    assert lc.spectral_radius(problem, 5e-3) > 1.005


def test_run_length_past_the_launcher_end_is_refused():
    """The toy vehicle's wheel span is 2 m: runs up to 14 m keep every wheel on the 16 m
    launcher; a longer one would put the front wheels on ground that is not there."""
    with pytest.raises(ConfigError, match=r"motion\.run_length = 16 m.*\(0, 14\] \[m\]"):
        launch.run_launch(_case(motion={"run_length": 16.0}))
    ds = launch.run_launch(_case(motion={"run_length": 14.0}))
    assert float(ds["wheel_position"].max()) <= 16.0 + 1e-9


def test_inertia_load_case_key_reaches_the_static_state():
    """motion.inertia_load = true passes a = v²/(2 run) to the vehicle's static state (the
    kernel called directly, to round-off)."""
    ds = launch.run_launch(_case(motion={"inertia_load": True}))
    assert ds.attrs["inertia_load"] == 1
    veh = lc.vehicle_modal(
        toy_vehicle(), "running_only", stiffness=2e7, n_modes=10, acceleration=40.0**2 / 28.0
    )
    np.testing.assert_allclose(_run(ds)["static_wheel_load"].values, veh.static_load, rtol=1e-12)


def test_thrust_run_moves_wheel_load_with_its_acceleration():
    """motion.inertia_load = true on the thrust-driven run: on smooth rails and a rigid launcher
    every wheel load is its static load plus the transfer per unit acceleration (the kernel's
    ``inertia_trial``) times the run's a(t), to 1e-9 of the largest transfer; the static loads
    are those at rest (the pin holds the shuttle at a = 0)."""
    case = _case(
        motion={"profile": "thrust", "inertia_load": True},
        sources={"launcher_feedback": False},
        rails={"kind": "smooth"},
    )
    ds = _run(launch.run_launch(case))
    veh = lc.vehicle_modal(toy_vehicle(), "running_only", stiffness=2e7, n_modes=10)
    np.testing.assert_allclose(ds["static_wheel_load"].values, veh.static_load, rtol=1e-12)
    a = ds["a"].values
    assert a.max() > 20.0
    transfer = veh.inertia_trial[:, None] * a[None, :]
    got = ds["wheel_load"].values - ds["static_wheel_load"].values[:, None]
    assert np.max(np.abs(got - transfer)) < 1e-9 * np.max(np.abs(transfer))


def test_upstop_keys_reach_the_vehicle_model():
    """[contact] upstop_preload and upstop_stiffness give the kernel's up-stop law (the static
    loads of the vehicle model called directly, to round-off); by default the up-stops of
    running_and_upstop hang clear (0.5 mm) and carry nothing at rest. A preloaded up-stop
    carries its preload less k_u times the vehicle's settling under its weight."""
    from rpvuq.vsi.scenarios import upstop_law

    contact = {"stiffness": 2e7, "upstop_preload": 300.0, "upstop_stiffness": 1e6}
    ds = _run(launch.run_launch(_case(contact=contact), scenario="running_and_upstop"))
    law = upstop_law(preload=300.0, stiffness=1e6)
    veh = lc.vehicle_modal(
        toy_vehicle(), "running_and_upstop", stiffness=2e7, n_modes=10, upstop=law
    )
    np.testing.assert_allclose(ds["static_wheel_load"].values, veh.static_load, rtol=1e-12)
    up = np.array(["_bottom_" in w for w in ds["wheel"].values])
    # the preload, less the up-stop spring's relief as the vehicle settles under its weight
    assert np.all(
        (ds["static_wheel_load"].values[up] > 150.0) & (ds["static_wheel_load"].values[up] < 300.0)
    )
    default = _run(launch.run_launch(_case(), scenario="running_and_upstop"))
    assert np.all(default["static_wheel_load"].values[up] == 0.0)


def test_dataset_scenario_is_the_scenario_run_and_upstop_amplification_is_nan():
    """The ``scenario`` attribute names the scenario actually run (run_launch's override), and
    the wheel-load amplification is NaN for the up-stops, which carry nothing at rest (they hang
    clear of their rails by the default clearance)."""
    case = _case(contact={"stiffness": 2e7, "scenario": ["port_top_front", "port_top_rear"]})
    ds = _run(launch.run_launch(case, scenario="running_and_upstop"))
    assert ds.attrs["scenario"] == "running_and_upstop"
    static = ds["static_wheel_load"].values
    assert np.sum(static == 0.0) == 4
    amp = ds["wheel_load_amplification"].values
    assert np.all(np.isnan(amp[static <= 0])) and np.all(np.isfinite(amp[static > 0]))


# the bundled launcher.toml's rails (y, z) [m]: top z = 1.20, bottom 1.05, side 0.10 m outboard
_BUNDLED_RAILS = {
    "port_top": (0.45, 1.20),
    "port_bottom": (0.45, 1.05),
    "port_side": (0.55, 1.125),
    "starboard_top": (-0.45, 1.20),
    "starboard_bottom": (-0.45, 1.05),
    "starboard_side": (-0.55, 1.125),
}


@pytest.mark.parametrize("launcher", ["launcher", "rigid"])
def test_random_rails_coherence_is_at_the_launcher_rails(monkeypatch, launcher):
    """rails.kind = 'random': the coherence launch_rails hands generate_rail_set sits at the
    bundled launcher's rail (y, z) (its rail nodes, and the numbers of launcher.toml), not at
    unevenness.DEFAULT_RAIL_POSITIONS; with launcher = 'rigid' at the vehicle's wheel points +
    1.20 m, the same rails. Distances top-bottom 0.15, top-side 0.125, port-starboard top 0.90 m."""
    from rpvuq.excitation import unevenness
    from rpvuq.models import load_model

    monkeypatch.setattr(launch, "load_model", load_model)
    seen = {}
    real = unevenness.generate_rail_set

    def spy(psd, coherence=None, **kwargs):
        seen["coherence"] = coherence
        return real(psd, coherence, **kwargs)

    monkeypatch.setattr(unevenness, "generate_rail_set", spy)
    sources = {"launcher_feedback": launcher != "rigid"}
    case = _case(
        rails={"kind": "random", "psd": "german", "psd_class": "low", "seed": 1},
        models={"launcher": launcher},
        sources=sources,
    )
    launch.launch_rails(case)
    positions = dict(seen["coherence"].positions)
    body = load_model("launcher")
    nodes = body.structure.nodes
    assert set(positions) == {r.name for r in body.rails}
    for r in body.rails:
        np.testing.assert_allclose(positions[r.name], nodes[r.nodes, 1:].mean(0), atol=1e-12)
        np.testing.assert_allclose(positions[r.name], _BUNDLED_RAILS[r.name], atol=1e-12)
    d = seen["coherence"].distance(["port_top", "port_bottom", "port_side", "starboard_top"])
    np.testing.assert_allclose(d[0, 1:], [0.15, 0.125, 0.90], atol=1e-12)
    assert positions != dict(unevenness.DEFAULT_RAIL_POSITIONS)


def test_random_rails_scale_and_coherence_reach_the_field(monkeypatch):
    """rails.scale multiplies the PSD, so the same seed gives the rails × √scale (the spectral
    representation is linear in the amplitudes: to 1e-12 of the RMS); rails.coherence_alpha is
    the α of the coherency handed to the generator; bad values name the key."""
    from rpvuq.excitation import unevenness
    from rpvuq.models import load_model

    monkeypatch.setattr(launch, "load_model", load_model)
    seen = {}
    real = unevenness.generate_rail_set

    def spy(psd, coherence=None, **kwargs):
        seen["alpha"] = coherence.alpha
        return real(psd, coherence, **kwargs)

    monkeypatch.setattr(unevenness, "generate_rail_set", spy)
    x = np.linspace(0.0, 16.0, 801)
    base = {"kind": "random", "psd": "fra", "psd_class": 6, "seed": 7}
    ref = launch.launch_rails(_case(rails=base))
    assert seen["alpha"] == 0.5
    scaled = launch.launch_rails(_case(rails={**base, "scale": 0.04, "coherence_alpha": 0.5}))
    for rail in ("port_top", "starboard_side"):
        r0, r1 = ref.evaluate(rail, x)[0], scaled.evaluate(rail, x)[0]
        np.testing.assert_allclose(r1, 0.2 * r0, rtol=0, atol=1e-12 * np.std(r0))
    launch.launch_rails(_case(rails={**base, "coherence_alpha": 1.5}))
    assert seen["alpha"] == 1.5
    for key, value in (("scale", 0.0), ("scale", 200.0), ("coherence_alpha", -1.0)):
        with pytest.raises(ConfigError, match=f"rails.{key}"):
            _case(rails={**base, key: value})
    with pytest.raises(ConfigError, match="rails"):
        _case(rails={"kind": "measured", "scale": 0.5})


def test_damping_ratio_keys_default_to_the_models_own_bit_for_bit():
    """The toy bodies carry 0.04, as the bundled ones: the keys set to 0.04 give the default
    run (no key: the models' own bodies) bit for bit."""
    default = launch.run_launch(_case())
    keyed = launch.run_launch(
        _case(models={"vehicle_damping_ratio": 0.04, "launcher_damping_ratio": 0.04})
    )
    for name in ("acceleration", "wheel_load", "rms_acceleration", "coupling_residual"):
        np.testing.assert_array_equal(keyed[name].values, default[name].values)


def test_damping_ratios_reach_the_modal_models():
    """Modal damping D = diag(2 zeta omega) (no contact dashpot), the relative damping
    2 zeta / omega, the launcher's zeta: the case's ratios, each body its own."""
    case = _case(models={"vehicle_damping_ratio": 0.1, "launcher_damping_ratio": 0.02})
    problem, _ = launch.launch_problem_of_case(case)
    veh, lau = problem.vehicle, problem.launcher
    np.testing.assert_array_equal(veh.damping, np.diag(2.0 * 0.1 * veh.omega))
    elastic = veh.omega > 0  # the relative damping 2 zeta / omega of the elastic modes
    assert 0 < elastic.sum() < veh.omega.size
    np.testing.assert_array_equal(veh.relative_damping[elastic], 2.0 * 0.1 / veh.omega[elastic])
    np.testing.assert_array_equal(veh.relative_damping[~elastic], 0.0)
    np.testing.assert_array_equal(lau.zeta, np.full(lau.omega.size, 0.02))
    vehicle, launcher = launch.launch_bodies(case)
    assert (vehicle.damping_ratio, launcher.damping_ratio) == (0.1, 0.02)
    assert _toy("vehicle").damping_ratio == 0.04  # the loaded model is left as it is


@pytest.mark.parametrize("key", ["vehicle_damping_ratio", "launcher_damping_ratio"])
@pytest.mark.parametrize("value", [-0.01, 0.51, "0.1", True])
def test_damping_ratio_refused_out_of_range_naming_the_key(key, value):
    with pytest.raises(ConfigError, match=rf"models\.{key}"):
        _case(models={key: value})


@pytest.mark.filterwarnings("ignore:free_basis reaches:UserWarning")
@pytest.mark.parametrize("zeta", [0.04, 0.08])
def test_free_rpv_vibration_decays_at_the_case_damping(monkeypatch, zeta):
    """After release the free RPV's elastic modes vibrate freely (uniform gravity loads no
    elastic mode): for q'' + 2 zeta w q' + w² q = 0 the invariant V = q'² + 2 zeta w q q' + w² q²
    obeys V' = -2 zeta w V exactly, so log V(t) / V(0) = -2 zeta w t; the release integrates
    each step exactly, so the error is round-off accumulating over the steps (tolerance
    10 n_steps eps = 1.3e-12 for the 596 steps; measured at most 2.3e-13)."""
    from .toys import toy_model

    monkeypatch.setattr(launch, "load_model", toy_model)
    case = _case(
        rails={"kind": "smooth"},
        solver={"time_step": 5e-4, "coupling": "monolithic"},
        sources={"launcher_feedback": False, "track_unevenness": False, "release": {"after": 0.3}},
        analysis={"band_hz": 100.0},
        models={"vehicle_damping_ratio": zeta},
    )
    setup = launch.prepare_launch(case)
    assert setup.free_body.damping_ratio == zeta
    response, basis = setup.kernel_results["release"], setup.free_basis
    t = np.arange(response.q_free.shape[1]) * setup.clock.dt
    elastic = np.flatnonzero(basis.omega > 0)
    assert elastic.size >= 3
    for k in elastic:
        w, q, qd = basis.omega[k], response.q_free[k], response.qd_free[k]
        v = qd**2 + 2 * zeta * w * q * qd + w**2 * q**2
        assert v[0] > 0
        deviation = np.abs(np.log(v / v[0]) + 2 * zeta * w * t).max()
        assert deviation < 10 * t.size * np.finfo(float).eps, (k, deviation)
