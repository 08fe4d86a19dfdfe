"""Sensitivity inputs that change the structure, the contact or the rail field.

The launches run on the toy bodies (rpvuq.vsi.toy_bodies, swapped in through
``rpvuq.study.launch.load_model``) on rigid rails. References: a sample is the launch of the
base case with the sample's values set (``run_case`` of the validated variant, what
``rpvuq run`` computes), to the round-off of a level (``value / scale * scale``); the rail
field's track response is linear in its coordinates (the vehicle on rigid rails with bilateral
contact springs is a linear system driven by R), so doubling xi doubles it and xi = 0 gives 0.
"""

import numpy as np
import pytest

from rpvuq.config import load_case
from rpvuq.errors import ConfigError
from rpvuq.study import run_case
from rpvuq.uq.launch_sampler import LaunchSampler, field_rails, rail_field_expansion
from tests.toy_launch import TOY_LAUNCH, use_toy_models

BASE = TOY_LAUNCH
RANDOM_RAILS = """
[rails]
kind = "random"
psd = "fra"
psd_class = 6
scale = 0.02
"""


@pytest.fixture(autouse=True)
def toy_models(monkeypatch):
    use_toy_models(monkeypatch)


def _case(tmp_path, inputs, method='name = "pce"\nsamples = 8\nbootstrap = 0', base=BASE):
    (tmp_path / "base.toml").write_text(base)
    text = (
        '[case]\nkind = "sensitivity"\nname = "study"\n[base]\ncase = "base.toml"\n'
        f"[method]\n{method}\n" + "".join(f"[[inputs]]\n{entry}\n" for entry in inputs)
    )
    path = tmp_path / "study.toml"
    path.write_text(text)
    return load_case(path)


def _peak(ds):
    return np.abs(ds["combined_acceleration"]).max("time").values


STIFFNESS = 'key = "contact.stiffness"\ngroup = "global"\ndist = "unif"\nbounds = [1e7, 4e7]'
LEVEL = (
    'key = "sources.track_unevenness.scale"\ngroup = "track_unevenness"\ndist = "unif"\n'
    "bounds = [0.5, 2.0]"
)
SCENARIO = 'key = "contact.scenario"\ngroup = "global"\nvalues = ["running_only", "all_wheels"]'


def test_a_structural_input_rebuilds_and_equals_the_variants_run(tmp_path):
    """Contact stiffness (structure: a set-up per sample) beside a level (reused): every sample
    equals run_case of the base with both values set, to the level's round-off."""
    case = _case(tmp_path, [STIFFNESS, LEVEL])
    sampler = LaunchSampler(case)
    assert sampler.kinds == ("structure", "level") and sampler.level_of is None
    ds = run_case(case)
    assert ds.attrs["set_ups"] == 8 and ds.attrs["evaluations"] == 8
    x = ds["sample_input"].values
    assert len(np.unique(x[:, 0])) == 8
    for k in (0, 5):
        values = {"contact.stiffness": x[k, 0], "sources.track_unevenness.scale": x[k, 1]}
        expected = _peak(run_case(case.base.with_values(values)))
        np.testing.assert_allclose(ds["sample_peak"].values[k], expected, rtol=1e-12, atol=0)
    # the stiffness moves the peak (the input is not inert): two samples differ beyond the level
    assert np.ptp(ds["sample_peak"].values[:, 0] / x[:, 1]) > 1e-3 * ds["sample_peak"].max()


def test_a_categorical_contact_scenario_prepares_one_set_up_per_value(tmp_path):
    """Sobol with the contact scenario (two categories) and a level: 8 (2 + 2) = 32 launches on
    2 set-ups (the design is ordered by structural values), each sample its variant's run."""
    case = _case(tmp_path, [SCENARIO, LEVEL], 'name = "sobol"\nsamples = 8\nbootstrap = 20')
    ds = run_case(case)
    assert ds.attrs["evaluations"] == 32 and ds.attrs["set_ups"] == 2
    x = ds["sample_input"].values
    scenarios = np.where(x[:, 0] < 1.0, "running_only", "all_wheels")
    assert set(scenarios) == {"running_only", "all_wheels"}
    for k in (0, 9, 20):
        values = {"contact.scenario": str(scenarios[k]), "sources.track_unevenness.scale": x[k, 1]}
        expected = _peak(run_case(case.base.with_values(values)))
        np.testing.assert_allclose(ds["sample_peak"].values[k], expected, rtol=1e-12, atol=0)


def test_the_rail_field_is_a_group_of_standard_normal_inputs(tmp_path):
    """rails.kl with 3 terms: inputs rails.kl[0..2] in track_unevenness, standard normal; the
    track response is linear in xi (2 xi doubles it, 0 gives 0); the study runs end to end."""
    field = 'key = "rails.kl"\nterms = 3\nshortest_wavelength = 2.0'
    base = BASE.replace('[rails]\nkind = "sine"\namplitude = 1e-3\nwavelength = 1.5\n', "")
    base = base.replace("time_step = 2e-3", "time_step = 1e-3") + RANDOM_RAILS
    case = _case(tmp_path, [field, LEVEL], base=base)
    assert [i.key for i in case.inputs][:3] == ["rails.kl[0]", "rails.kl[1]", "rails.kl[2]"]
    assert {i.group for i in case.inputs} == {"track_unevenness"}
    assert all(i.dist == "norm" and i.bounds == (0.0, 1.0) for i in case.inputs[:3])
    assert case.to_dict()["inputs"][0] == {
        "key": "rails.kl",
        "group": "track_unevenness",
        "terms": 3,
        "shortest_wavelength": 2.0,
    }
    sampler = LaunchSampler(case)
    assert sampler.kinds == ("rail_field",) * 3 + ("level",)
    xi = np.array([0.8, -1.1, 0.4])

    def track(row):
        return sampler.run(row)["acceleration"].sel(source="track_unevenness").values

    one, two = track([*xi, 1.0]), track([*(2 * xi), 1.0])
    scale = np.abs(one).max()
    assert scale > 0
    np.testing.assert_allclose(two, 2 * one, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(track([0.0, 0.0, 0.0, 1.0]), 0.0, atol=1e-12 * scale)
    assert sampler.builds == 1  # one set-up for every rail field
    rails = field_rails(rail_field_expansion(case), xi)
    expansion = rail_field_expansion(case)
    x = np.linspace(0.0, 16.0, 7)
    r = np.stack([rails.profiles[name].evaluate(x)[0] for name in expansion.rails])
    np.testing.assert_allclose(r, expansion.profile(xi, x), rtol=0, atol=1e-9 * np.abs(r).max())
    ds = run_case(case)
    assert ds.attrs["evaluations"] == 8 and np.all(np.isfinite(ds["ST"].values))


def test_a_variant_the_launch_refuses_is_recorded_not_raised(tmp_path):
    """An exit velocity the case file accepts but the launch's time-step accuracy rule refuses
    (1.5 m sine rails at 2 ms: v <= 1.5 / (6 * 2e-3) = 125 m/s): that sample's peaks are NaN
    and its error names the key; the other sample is its variant's run."""
    speed = 'key = "motion.exit_velocity"\ngroup = "global"\ndist = "unif"\nbounds = [40, 200]'
    sampler = LaunchSampler(_case(tmp_path, [speed]))
    peaks = sampler(np.array([[50.0], [180.0]])).values
    assert np.all(np.isfinite(peaks[0])) and np.all(np.isnan(peaks[1]))
    assert len(sampler.errors) == 1 and "solver.time_step" in sampler.errors[0]
    expected = _peak(run_case(sampler.base.with_values({"motion.exit_velocity": 50.0})))
    np.testing.assert_allclose(peaks[0], expected, rtol=1e-12, atol=0)


def test_inputs_are_checked_against_the_base_case(tmp_path):
    normal = 'key = "motion.exit_velocity"\ngroup = "global"\ndist = "norm"\nbounds = [38, 1]'
    with pytest.raises(ConfigError, match=r"motion\.exit_velocity = -1e\+300.*truncnorm"):
        _case(tmp_path, [normal])
    off = 'key = "sources.release.lift_fraction"\ngroup = "release"\ndist = "unif"\nbounds = [0, 1]'
    with pytest.raises(ConfigError, match=r"inputs\[0\] \(sources\.release\.lift_fraction\).*off"):
        _case(tmp_path, [off])
    field = 'key = "rails.kl"\nterms = 3'
    with pytest.raises(ConfigError, match=r"inputs\[0\].*rails\.kind = 'random'"):
        _case(tmp_path, [field])
    base = BASE.replace('[rails]\nkind = "sine"\namplitude = 1e-3\nwavelength = 1.5\n', "")
    other = 'key = "rails.scale"\ngroup = "track_unevenness"\ndist = "unif"\nbounds = [0.5, 1]'
    with pytest.raises(ConfigError, match=r"would change the field"):
        _case(tmp_path, [field, other], base=base + RANDOM_RAILS)
    with pytest.raises(ConfigError, match=r"inputs\[0\]\.terms"):
        _case(tmp_path, ['key = "rails.kl"\nterms = 0'], base=base + RANDOM_RAILS)
    wide = STIFFNESS.replace("4e7", "1e11")  # beyond contact.stiffness's [1e4, 1e10]
    with pytest.raises(ConfigError, match=r"contact\.stiffness = 100000000000\.0 is out of range"):
        _case(tmp_path, [wide])


def test_an_exit_velocity_sample_reuses_the_modal_models_and_is_its_variants_run(tmp_path):
    """Two exit velocities: the second set-up takes the bodies and the vehicle's modal model
    from the first (3 stages: vehicle, rigid launcher, modal model on the contacts); each
    sample is bit for bit its variant's run."""
    speed = 'key = "motion.exit_velocity"\ngroup = "global"\ndist = "unif"\nbounds = [36, 40]'
    sampler = LaunchSampler(_case(tmp_path, [speed]))
    x = np.array([[36.5], [39.0]])
    peaks = sampler(x).values
    assert sampler.builds == 2 and sampler.reused == 3
    for row, got in zip(x, peaks, strict=True):
        variant = sampler.base.with_values({"motion.exit_velocity": float(row[0])})
        np.testing.assert_array_equal(got, _peak(run_case(variant)))
    assert peaks[0, 0] != peaks[1, 0]


def test_a_model_parameter_is_a_structural_input(tmp_path):
    """``models.vehicle_parameters.<name>``: read as an input (each end of its range a valid
    variant of the base case), of kind structure, its values reaching the variant's models."""
    arm = (
        'key = "models.vehicle_parameters.arm_vertical"\ngroup = "global"\ndist = "unif"\n'
        "bounds = [0.5, 2.0]"
    )
    case = _case(tmp_path, [arm])
    sampler = LaunchSampler(case)
    assert sampler.kinds == ("structure",)
    value = sampler.values([0.5])["models.vehicle_parameters.arm_vertical"]
    variant = case.base.with_values(sampler.structure([0.5]))
    assert variant.models.parameters("vehicle") == {"arm_vertical": value}
    assert 0.5 <= value <= 2.0
    with pytest.raises(ConfigError, match=r"models\.vehicle_parameters\.arm_vertical = 0"):
        _case(tmp_path, [arm.replace("[0.5, 2.0]", "[0.0, 2.0]")])
