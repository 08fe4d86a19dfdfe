"""The sensitivity sampler on the six-source launch: source levels reuse one set-up.

Inputs that are source levels (``sources.<name>.scale``) are run as ``LaunchSetup.run(levels)``
on one prepared set-up instead of a rebuilt case; each sample must be the launch of its
validated variant (``run_case``). The transients scale exactly (bit for bit); the engine does
not quite: the variant re-estimates the engine force from its scaled base PSD by the
regularised inverse, whose GCV parameter a golden-section search resolves only to its
bracket's width (40 steps of 0.618: 4e-9 in log mu), while the level scales the realisation
itself; the two agree to 4e-7 of the peak on the toy, asserted at 1e-6.
"""

import numpy as np
import pytest

from rpvuq.config import parse_case
from rpvuq.config.sensitivity import SensitivityCase, UncertainInput
from rpvuq.constants import SOURCES
from rpvuq.study import launch, run_case
from rpvuq.uq import LaunchSampler

from .toys import toy_model

pytestmark = pytest.mark.filterwarnings("ignore:free_basis reaches:UserWarning")


@pytest.fixture(autouse=True)
def toy_models(monkeypatch):
    monkeypatch.setattr(launch, "load_model", toy_model)


def _base():
    every = {name: True for name in SOURCES}
    every["rocket_exhaust"] = {"correlation": "full"}
    return parse_case(
        {
            "case": {"kind": "launch", "name": "toy_all"},
            "rails": {"kind": "sine", "amplitude": 1e-3, "wavelength": 1.5},
            "contact": {"stiffness": 2e7},
            "solver": {"time_step": 1e-3, "vehicle_modes": 10, "launcher_modes": 6},
            "sources": every,
            "analysis": {"band_hz": 100.0},
        }
    )


def test_level_inputs_reuse_the_set_up_and_give_the_variants_launch():
    base = _base()
    inputs = (
        UncertainInput("sources.engine.scale", "engine", "unif", (0.5, 2.0)),
        UncertainInput("sources.initial_transient.scale", "initial_transient", "unif", (0.5, 2.0)),
    )
    case = SensitivityCase.__new__(SensitivityCase)  # the sampler reads base and inputs only
    object.__setattr__(case, "base", base)
    object.__setattr__(case, "inputs", inputs)
    sampler = LaunchSampler(case)
    assert sampler.setup is not None and sampler.level_of == ["engine", "initial_transient"]
    x = np.array([[1.7, 0.6], [0.8, 1.9]])
    got = sampler(x).values
    for row, peaks in zip(x, got, strict=True):
        variant = base.with_values(dict(zip([i.key for i in inputs], row, strict=True)))
        ds = run_case(variant)
        expected = np.abs(ds["combined_acceleration"]).max("time").values
        np.testing.assert_allclose(peaks, expected, rtol=0, atol=1e-6 * expected.max())


def _sampler(base, inputs):
    case = SensitivityCase.__new__(SensitivityCase)  # the sampler reads base and inputs only
    object.__setattr__(case, "base", base)
    object.__setattr__(case, "inputs", inputs)
    return LaunchSampler(case)


def _peaks(case):
    return np.abs(run_case(case)["combined_acceleration"]).max("time").values


def test_exhaust_scale_doubles_its_contribution_and_leaves_the_others():
    """Scale 2 is a factor 2 on the exhaust's history, RMS and expected peak (exact in binary
    arithmetic); every other source's history is bit for bit the same."""
    base = _base()
    one, two = run_case(base), run_case(base.with_values({"sources.rocket_exhaust.scale": 2.0}))
    exhaust = {"source": "rocket_exhaust"}
    for name in ("acceleration", "rms_acceleration", "peak_acceleration"):
        np.testing.assert_array_equal(two[name].sel(exhaust).values, 2 * one[name].sel(exhaust))
    assert float(np.abs(one["acceleration"].sel(exhaust)).max()) > 0
    others = [s for s in one["source"].values if s != "rocket_exhaust"]
    for name in ("acceleration", "rms_acceleration", "srs"):
        np.testing.assert_array_equal(
            two[name].sel(source=others).values, one[name].sel(source=others).values
        )


def test_exhaust_level_input_reuses_one_set_up():
    base = _base()
    inputs = (UncertainInput("sources.rocket_exhaust.scale", "rocket_exhaust", "unif", (0.5, 2)),)
    sampler = _sampler(base, inputs)
    assert sampler.kinds == ("level",) and sampler.level_of == ["rocket_exhaust"]
    x = np.array([[1.7], [0.6]])
    got = sampler(x).values
    assert sampler.builds == 1
    for row, peaks in zip(x, got, strict=True):  # base scale 1: the level is the value exactly
        expected = _peaks(base.with_values({inputs[0].key: row[0]}))
        np.testing.assert_array_equal(peaks, expected)


def test_damping_input_rebuilds_and_gives_the_variants_launch():
    """A damping ratio is structural: a set-up of its own, the sample the variant's launch bit
    for bit (the same preparation of the same variant)."""
    base = _base()
    inputs = (UncertainInput("models.vehicle_damping_ratio", "global", "unif", (0.02, 0.08)),)
    sampler = _sampler(base, inputs)
    assert sampler.kinds == ("structure",)
    got = sampler(np.array([[0.07]])).values[0]
    assert sampler.builds == 1
    np.testing.assert_array_equal(got, _peaks(base.with_values({inputs[0].key: 0.07})))
    assert not np.array_equal(got, _peaks(base))  # the damping reached the response
