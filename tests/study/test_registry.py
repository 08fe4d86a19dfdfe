"""rpvuq.study: run_case / case_modes by kind, provenance, kernel errors in case-key words."""

import json

import numpy as np
import pytest

from rpvuq.config import case_to_dict, parse_case
from rpvuq.errors import ConfigError, ConvergenceError
from rpvuq.study import STUDIES, case_modes, launch, run_case, study_of
from rpvuq.study.keys import case_keys, translate
from rpvuq.vsi.toy_bodies import toy_launcher, toy_vehicle

BEAM = {
    "case": {"kind": "beam_moving_load", "name": "beam"},
    "beam": {"length": 10.0, "flexural_rigidity": 1e9, "mass_per_length": 1e3, "elements": 10},
    "vehicles": [{"kind": "force", "force": 1e4}],
    "motion": {"speed": 20.0},
    "solver": {"time_step": 2e-3, "modes": 4},
}
_TOYS = {"launcher": toy_launcher(), "rpv_shuttle": toy_vehicle()}


@pytest.fixture
def toy_models(monkeypatch):
    monkeypatch.setattr(launch, "load_model", lambda name: _TOYS[name])


def _launch(**solver):
    return parse_case(
        {
            "case": {"kind": "launch", "name": "toy"},
            "rails": {"kind": "sine", "amplitude": 1e-3, "wavelength": 1.5},
            "contact": {"stiffness": 2e7},
            "solver": {"time_step": 2e-3, "vehicle_modes": 10, "launcher_modes": 6, **solver},
        }
    )


def test_every_case_kind_has_a_study():
    """Registered by the study layer, or by the module its case class names (``STUDY``: the
    sensitivity study lives in rpvuq.uq, above the study layer)."""
    import importlib

    from rpvuq.config import CASE_KINDS

    for kind, cls in CASE_KINDS.items():
        if kind not in STUDIES:
            importlib.import_module(cls.STUDY)
    assert set(STUDIES) == set(CASE_KINDS)


def test_run_case_dispatches_and_records_the_case():
    """The Dataset of run_case is the kind's study plus provenance: the case as JSON parses back
    to an equal case."""
    case = parse_case(BEAM)
    ds = run_case(case)
    assert ds.attrs["case_kind"] == "beam_moving_load" and ds.attrs["case_name"] == "beam"
    assert parse_case(json.loads(ds.attrs["case_json"])) == case
    assert json.loads(ds.attrs["case_json"]) == json.loads(json.dumps(case_to_dict(case)))
    assert ds.attrs["n_steps"] == case.n_steps and ds.attrs["duration"] == case.duration


def test_case_modes_of_a_beam_are_euler_bernoulli():
    """Simply supported beam against f_n = n² π/(2 L²) sqrt(EI/m): consistent-mass cubic
    Hermite elements bound each frequency from above (Rayleigh–Ritz) with an error that grows as
    (n h)⁴, so err_n / err_1 = n⁴ (within 5 % for n <= 4 on 10 elements; measured 15.9, 79.2,
    246 against 16, 81, 256)."""
    ds = case_modes(parse_case(BEAM))
    err = ds["relative_error"].values
    assert ds.sizes["mode"] == 4 and np.all(err > 0)
    n = np.arange(1, 5)
    np.testing.assert_allclose(err / err[0], n**4, rtol=0.05)


def test_case_modes_refuses_more_modes_than_free_dofs():
    with pytest.raises(ConfigError, match=r"n_modes = 1000: expected an integer in \[1, 20\]"):
        case_modes(parse_case(BEAM), 1000)


def test_unknown_kind_is_refused():
    class Other:
        kind, name = "other", "x"

    with pytest.raises(ConfigError, match=r"case\.kind = 'other': no study"):
        run_case(Other())


@pytest.mark.parametrize(
    ("message", "expected"),
    [
        ("n_modes must be an integer in 1..9", "solver.vehicle_modes must be an integer in 1..9"),
        ("n_modes = 0 is out of range", "solver.vehicle_modes = 0 is out of range"),
        ("n_modes_total = 3", "n_modes_total = 3"),  # whole words only
        ("the n_modes given", "the n_modes given"),  # only the name the message starts with
    ],
)
def test_translate_replaces_the_leading_argument_name(message, expected):
    assert translate(message, {"n_modes": "solver.vehicle_modes"}) == expected


def test_case_keys_translates_config_errors_only():
    with (
        pytest.raises(ConfigError, match=r"^solver\.time_step = 1"),
        case_keys({"dt": "solver.time_step"}),
    ):
        raise ConfigError("dt = 1")
    with pytest.raises(ConvergenceError, match=r"^dt"), case_keys({"dt": "solver.time_step"}):
        raise ConvergenceError("dt stalled")


def test_a_kernel_refusal_names_the_case_key(toy_models):
    """More vehicle modes than the toy vehicle has: the modal analysis refuses ``n_modes``, the
    study says ``solver.vehicle_modes``."""
    with pytest.raises(ConfigError, match=r"^solver\.vehicle_modes"):
        launch.run_launch(_launch(vehicle_modes=500))
    with pytest.raises(ConfigError, match=r"^solver\.launcher_modes"):
        launch.run_launch(_launch(launcher_modes=500))


def test_a_numerical_fault_in_a_solve_is_an_rpvuq_error(monkeypatch):
    """A study that overflows or is handed non-finite arrays ends in one RpvuqError naming the
    case, not a traceback from numpy or scipy; other errors (bugs) pass unchanged."""
    from rpvuq.errors import RpvuqError
    from rpvuq.study import Study

    case = parse_case(BEAM)
    modes = study_of("beam_moving_load").modes

    def with_run(error):
        def run(_case):
            raise error

        monkeypatch.setitem(STUDIES, "beam_moving_load", Study(run=run, modes=modes))

    for error in (
        FloatingPointError("overflow encountered in multiply"),
        np.linalg.LinAlgError("Singular matrix"),
        ValueError("array must not contain infs or NaNs"),
    ):
        with_run(error)
        with pytest.raises(RpvuqError, match=r"^beam: the beam_moving_load solve: numerical fault"):
            run_case(case)
    with_run(ValueError("a plain bug"))
    with pytest.raises(ValueError, match="a plain bug"):
        run_case(case)


def test_the_largest_accepted_beam_keeps_its_first_mode():
    """At the largest accepted mesh (1,000 elements) the first mode is right: the relative
    error of a Hermite beam's modes is discretisation (h⁴, 1e-13 here) plus round-off that grows
    with the stiffness' condition, at most ε N⁴ = 2.2e-4 (measured 6e-7); at 4,000 elements,
    no longer accepted, the first mode came out at 0 Hz."""
    data = {**BEAM, "beam": {**BEAM["beam"], "elements": 1000}}
    data["solver"] = {"time_step": 2e-3, "modes": 3}
    err = case_modes(parse_case(data))["relative_error"].values
    assert np.all(np.abs(err) < np.finfo(float).eps * 1000**4)
