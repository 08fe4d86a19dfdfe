"""Tests of the launch case kind (rpvuq.config.launch): defaults, round trip, the refusals
with their key paths, keys without effect, the large-mass contact method, size caps and the
physical ranges of the values that once passed ``check`` and crashed or hung a run.

Every rejection is checked on its message text (the key, the value, the accepted range).
"""

import pytest

from rpvuq.config import case_to_dict, parse_case
from rpvuq.errors import ConfigError


def parse(data: dict):
    return parse_case(data, ".")


def rejects(data: dict, *fragments: str) -> str:
    """Assert that parsing fails with a ConfigError whose message holds every fragment."""
    with pytest.raises(ConfigError) as info:
        parse(data)
    message = str(info.value)
    for fragment in fragments:
        assert fragment in message, f"{fragment!r} not in {message!r}"
    return message


def _launch(**tables):
    data = {"case": {"kind": "launch", "name": "unit"}, "solver": {"time_step": 2.5e-4}}
    for key, value in tables.items():
        data[key] = value
    return data


def test_launch_case_defaults():
    from rpvuq.config import LaunchCase

    case = parse(_launch())
    assert isinstance(case, LaunchCase) and case.kind == "launch"
    assert (case.models.vehicle, case.models.launcher) == ("rpv_shuttle", "launcher")
    assert (case.motion.profile, case.motion.exit_velocity, case.motion.run_length) == (
        "constant_acceleration",
        40.0,
        None,
    )
    assert (case.contact.scenario, case.contact.stiffness, case.contact.damping) == (
        "running_only",
        5e7,
        0.0,
    )
    assert case.rails.kind == "measured" and case.rails.file is None
    assert case.sources.names == ("track_unevenness", "launcher_feedback")
    s = case.solver
    assert (s.coupling, s.tolerance, s.max_iterations, s.accelerator, s.window) == (
        "iterative",
        1e-3,
        50,
        "iqn_ils",
        0.02,
    )
    assert "launch" in case.summary()


def test_launch_case_round_trips():
    data = _launch(
        contact={"scenario": ["port_top_front", "starboard_top_rear"], "stiffness": 1e7},
        rails={"kind": "random", "psd": "german", "psd_class": "high", "seed": 3},
        motion={"profile": "thrust", "exit_velocity": 36.0, "run_length": 14.0},
        solver={"time_step": 5e-4, "coupling": "monolithic", "monolithic_method": "newmark"},
    )
    case = parse(data)
    assert case.contact.scenario == ("port_top_front", "starboard_top_rear")
    assert parse(case_to_dict(case)) == case


def test_launch_case_rejects_bad_values_with_their_key_path():
    rejects(_launch(solver={}), "solver.time_step", "missing")
    rejects(_launch(solver={"time_step": 0.0}), "solver.time_step")
    rejects(_launch(contact={"stiffness": 1.0}), "contact.stiffness", "1e+10")
    rejects(_launch(contact={"scenario": "sideways"}), "contact.scenario", "unilateral")
    rejects(_launch(contact={"scenario": ["port_top_front", "nose"]}), "contact.scenario[1]")
    rejects(_launch(contact={"scenario": ["port_top_front"] * 2}), "named twice")
    rejects(_launch(motion={"exit_velocity": -1.0}), "motion.exit_velocity")
    rejects(_launch(motion={"run_length": 20.0}), "motion.run_length", "16")
    rejects(_launch(models={"vehicle": "no_such_model"}), "models.vehicle", "file not found")
    rejects(_launch(rails={"kind": "random", "psd": "fra", "psd_class": 9}), "rails.psd_class")
    rejects(_launch(rails={"kind": "smooth", "seed": 1}), "rails.seed", "unknown")
    rejects(_launch(extra={}), "extra", "unknown top-level")


def test_launch_case_rejects_keys_without_effect():
    monolithic = {"time_step": 1e-3, "coupling": "monolithic"}
    for key, value in (("tolerance", 1e-4), ("window", 0.01), ("accelerator", "aitken")):
        rejects(_launch(solver={**monolithic, key: value}), f"solver.{key}", "remove it")
    rejects(_launch(solver={"time_step": 1e-3, "monolithic_method": "exact"}), "monolithic_method")
    rejects(
        _launch(sources={"track_unevenness": False}, rails={"kind": "sine"}), "rails.kind", "smooth"
    )
    rejects(_launch(models={"launcher": "rigid"}), "launcher_feedback")
    rejects(
        _launch(sources={"track_unevenness": False, "launcher_feedback": False}), "every source"
    )
    # without [rails] and without unevenness the rails are smooth
    assert parse(_launch(sources={"track_unevenness": False})).rails.kind == "smooth"


def test_launch_contact_method_large_mass():
    from rpvuq.config import (
        LAUNCH_CONTACT_METHODS,
        LAUNCH_DEFAULT_MASS_RATIO,
        LAUNCH_MASS_RATIO_RANGE,
    )
    from rpvuq.vsi import launch_coupling as lc

    springs = parse(_launch()).contact
    assert (springs.method, springs.mass_ratio) == ("springs", None)
    case = parse(_launch(contact={"method": "large_mass"}))
    c = case.contact
    assert (c.method, c.mass_ratio, c.stiffness, c.damping) == ("large_mass", 1e6, None, None)
    assert "large mass (ratio 1e+06)" in case.summary()
    case = parse(
        _launch(contact={"method": "large_mass", "mass_ratio": 1e7, "scenario": "all_wheels"})
    )
    assert case.contact.mass_ratio == 1e7 and parse(case_to_dict(case)) == case
    assert case_to_dict(case)["contact"] == {
        "scenario": "all_wheels",
        "method": "large_mass",
        "mass_ratio": 1e7,
    }
    # the reader accepts what the kernel accepts
    assert LAUNCH_CONTACT_METHODS == lc.CONTACT_METHODS
    assert LAUNCH_MASS_RATIO_RANGE == lc.MASS_RATIO_RANGE
    assert LAUNCH_DEFAULT_MASS_RATIO == lc.DEFAULT_MASS_RATIO


def test_launch_contact_method_rejects_bad_values_and_keys_without_effect():
    rejects(_launch(contact={"method": "rigid"}), "contact.method", "'springs', 'large_mass'")
    large = {"method": "large_mass"}
    rejects(_launch(contact={**large, "mass_ratio": 10.0}), "contact.mass_ratio", "[1000, 1e+07]")
    rejects(_launch(contact={**large, "mass_ratio": 1e8}), "contact.mass_ratio", "[1000, 1e+07]")
    rejects(_launch(contact={**large, "mass_ratio": "big"}), "contact.mass_ratio", "a number")
    rejects(
        _launch(contact={"mass_ratio": 1e6}), "contact.mass_ratio", "method = 'springs'", "remove"
    )
    for key, value in (("stiffness", 1e9), ("damping", 0.0)):
        rejects(
            _launch(contact={**large, key: value}),
            f"contact.{key}",
            "method = 'large_mass'",
            "remove it",
        )
    rejects(
        _launch(contact={**large, "scenario": "unilateral"}),
        "contact.method",
        "unilateral",
        "'springs'",
    )


def test_launch_case_refuses_an_oversized_run():
    rejects(_launch(solver={"time_step": 1e-9}), "solver.time_step", "steps")
    rejects(
        _launch(solver={"time_step": 2e-6, "vehicle_modes": 500, "launcher_modes": 500}),
        "solver.time_step",
        "GiB",
    )


@pytest.mark.parametrize(
    ("path", "value", "expected"),
    [
        ("motion.exit_velocity", 1e-3, "in [1, 200] [m/s]"),
        ("contact.damping", 1e308, "in [0, 1e+08] [N s/m]"),
        ("solver.vehicle_max_frequency", 1e308, "in (0, 5000] [Hz]"),
        ("solver.launcher_max_frequency", 1e308, "in (0, 5000] [Hz]"),
    ],
)
def test_launch_values_have_physical_ranges(path, value, expected):
    """Values that passed check and then crashed or hung a run (issue 17) are refused where they
    enter, naming the key and the accepted range."""
    data = _launch()
    table, key = path.split(".")
    data.setdefault(table, {})[key] = value
    rejects(data, path, expected)
