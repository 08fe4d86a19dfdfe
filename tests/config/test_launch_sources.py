"""The [sources.<name>] and [analysis] tables of a launch case (rpvuq.config.launch_sources).

Booleans keep working, tables carry each source's parameters and its enabled switch, defaults
are the kernels' own, and every refusal names the key path and the accepted range.
"""

import pytest

from rpvuq.config import case_to_dict, parse_case
from rpvuq.config.launch_sources import PSD_WINDOW_DEFAULT
from rpvuq.constants import SOURCES
from rpvuq.errors import ConfigError
from rpvuq.excitation.exhaust import RocketExhaust
from rpvuq.excitation.release import KelvinVoigtBrake
from rpvuq.excitation.shear_pin import DEFAULT_PIN_STRENGTH, DEFAULT_STATIC_FRICTION


def _case(sources=None, analysis=None):
    data = {"case": {"kind": "launch", "name": "t"}, "solver": {"time_step": 2.5e-4}}
    if sources is not None:
        data["sources"] = sources
    if analysis is not None:
        data["analysis"] = analysis
    return parse_case(data)


def test_defaults_are_todays_launch_and_the_kernels_parameters():
    case = _case()
    assert case.sources.names == ("track_unevenness", "launcher_feedback")
    s = case.sources
    assert s.initial_transient.pin_strength == DEFAULT_PIN_STRENGTH
    assert s.initial_transient.static_friction == DEFAULT_STATIC_FRICTION
    brake = KelvinVoigtBrake()
    assert (s.release.brake_stiffness, s.release.brake_damping) == (brake.stiffness, brake.damping)
    exhaust = RocketExhaust(thrust=1.0, exhaust_velocity=1.0)
    assert s.rocket_exhaust.efficiency == exhaust.efficiency == 0.006
    assert s.rocket_exhaust.directivity == exhaust.directivity
    assert case.analysis.band_hz == 500.0 and case.analysis.mode_cutoff_hz == 1000.0


def test_booleans_and_tables_switch_sources():
    case = _case({"track_unevenness": False, "engine": True, "release": {"lift_fraction": 0.5}})
    assert case.sources.names == ("launcher_feedback", "release", "engine")
    assert case.sources.release.lift_fraction == 0.5
    off = _case({"engine": {"enabled": False, "scale": 3.0}})
    assert "engine" not in off.sources.names and off.sources.engine.scale == 3.0
    every = _case(dict.fromkeys(SOURCES, True))
    assert every.sources.names == SOURCES


def test_round_trip_through_the_mapping():
    case = _case({"engine": {"scale": 2.0, "seed": 7}, "rocket_exhaust": {"efficiency": 0.01}})
    again = parse_case(case_to_dict(case))
    assert again.sources == case.sources and again.analysis == case.analysis


@pytest.mark.parametrize(
    ("sources", "analysis", "message"),
    [
        (
            {"release": {"lift_fraction": 1.5}},
            None,
            r"sources\.release\.lift_fraction = 1\.5 is "
            r"out of range: expected a number in \[0, 1\]",
        ),
        ({"engine": {"scale": -1.0}}, None, r"sources\.engine\.scale = -1\.0 .*\[0, 100\]"),
        (
            {"initial_transient": {"break_duration": 0.1}},
            None,
            r"sources\.initial_transient\.break_duration = 0\.1 .*\[0, 0\.05\] \[s\]",
        ),
        (
            {"rocket_exhaust": {"efficiency": 0.0}},
            None,
            r"sources\.rocket_exhaust\.efficiency = 0\.0 .*\(0, 0\.1\]",
        ),
        (
            {"rocket_exhaust": {"correlation": "exponential"}},
            None,
            r"sources\.rocket_exhaust\.correlation_length: missing",
        ),
        (
            {"rocket_exhaust": {"correlation_length": 2.0}},
            None,
            r"correlation_length = 2: not used by correlation = 'diffuse'",
        ),
        ({"engine": {"sead": 1}}, None, r"sources\.engine\.sead: unknown key"),
        ({"wind": True}, None, r"sources\.wind: unknown key.*track_unevenness"),
        ({"engine": 1}, None, r"sources\.engine = 1: expected true, false or a table"),
        ({"track_unevenness": False, "launcher_feedback": False}, None, "every source is off"),
        (
            None,
            {"band_hz": 0.0},
            r"analysis\.band_hz = 0\.0 is out of range: expected a "
            r"number in \(0, 2000\] \[Hz\]",
        ),
        (
            None,
            {"band_hz": 500.0, "max_frequency_hz": 800.0},
            r"analysis\.max_frequency_hz = 800\.0 is out of range: expected a number in "
            r"\[1000, 10000\]",
        ),
        (None, {"peak_method": "gumbel"}, r"analysis\.peak_method = 'gumbel' is not accepted"),
        (
            None,
            {"band_hz": 500.0, "psd_window": 0.01},
            r"analysis\.psd_window = 0\.01 is out of range: expected a duration in "
            r"\[0\.02, 10\] \[s\] \(at least 10 bins",
        ),
        (None, {"psd_window": 0.0}, r"analysis\.psd_window = 0\.0 is out of range"),
        (None, {"psd_window": 11.0}, r"analysis\.psd_window = 11\.0 .*\(0, 10\] \[s\]"),
        (None, {"psd_overlap": 0.95}, r"analysis\.psd_overlap = 0\.95 .*\[0, 0\.9\]"),
    ],
)
def test_refusals_name_the_key_and_the_range(sources, analysis, message):
    with pytest.raises(ConfigError, match=message):
        _case(sources, analysis)


def test_maximax_psd_keys():
    """Defaults: the window left to the study (0.2 s or the clock), overlapping by half, no
    qualification PSD."""
    a = _case().analysis
    assert (a.psd_window, a.psd_overlap, a.qualification_psd) == (None, 0.5, None)
    assert PSD_WINDOW_DEFAULT == 0.2
    assert _case(analysis={"band_hz": 100.0, "psd_window": 0.1}).analysis.psd_window == 0.1


def test_qualification_psd_path(tmp_path):
    """A qualification PSD file is read relative to the case file; it survives the round
    trip."""
    (tmp_path / "q.csv").write_text("frequency_hz,psd\n1,1\n500,1\n")
    data = {"case": {"kind": "launch", "name": "t"}, "solver": {"time_step": 2.5e-4}}
    data["analysis"] = {"qualification_psd": "q.csv", "psd_overlap": 0.0}
    case = parse_case(data, base_dir=tmp_path)
    assert case.analysis.qualification_psd == tmp_path / "q.csv"
    again = parse_case(case_to_dict(case), base_dir=tmp_path)
    assert again.analysis == case.analysis


def test_exhaust_scale_and_damping_ratios_read_and_round_trip():
    case = _case({"rocket_exhaust": {"scale": 2.5}})
    assert case.sources.rocket_exhaust.scale == 2.5 and _case().sources.rocket_exhaust.scale == 1
    with pytest.raises(ConfigError, match=r"sources\.rocket_exhaust\.scale = 101"):
        _case({"rocket_exhaust": {"scale": 101}})
    data = case_to_dict(case)
    assert "vehicle_damping_ratio" not in data["models"]  # None: the model's own
    data["models"]["vehicle_damping_ratio"] = 0.1
    again = parse_case(data)
    assert again.models.vehicle_damping_ratio == 0.1 and again.models.launcher_damping_ratio is None
    assert parse_case(case_to_dict(again)) == again
