"""``prepare_launch(variant, reuse=setup)``: the stages a variant does not change are taken from
another set-up, and the launch is bit for bit that of a fresh preparation of the variant."""

import dataclasses

import numpy as np
import pytest
import xarray as xr

from rpvuq.config import parse_case
from rpvuq.constants import SOURCES
from rpvuq.errors import ConfigError
from rpvuq.models import load_model
from rpvuq.study import launch
from rpvuq.study.launch import prepare_launch

from .toys import toy_model

pytestmark = pytest.mark.filterwarnings("ignore:free_basis reaches:UserWarning")

#: The stages of a six-source launch with launcher feedback that a preparation may reuse.
ALL_STAGES = {
    "vehicle_body",
    "launcher_body",
    "vehicle_modal",
    "launcher_modal",
    "transient_modes",
    "free_body",
    "free_modes",
}


@pytest.fixture(scope="module", autouse=True)
def toy_models():
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(launch, "load_model", toy_model)
        yield


@pytest.fixture(scope="module")
def base():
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


@pytest.fixture(scope="module")
def setup(base):
    """The base case's set-up (shared: a preparation with ``reuse`` only reads it)."""
    return prepare_launch(base)


def _same_launch(reused, fresh):
    xr.testing.assert_identical(reused.run(), fresh.run())


def test_exit_velocity_variant_reuses_every_eigen_solution_and_is_bit_identical(base, setup):
    assert setup.reused == () and set(setup.stages) == ALL_STAGES
    variant = base.with_values({"motion.exit_velocity": 37.0})
    reused = prepare_launch(variant, reuse=setup)
    assert set(reused.reused) == ALL_STAGES
    assert reused.problem.vehicle is setup.problem.vehicle
    assert reused.transient_basis is setup.transient_basis
    assert reused.free_basis is setup.free_basis
    assert not np.array_equal(reused.problem.v, setup.problem.v)  # the motion is the variant's
    _same_launch(reused, prepare_launch(variant))


def test_contact_stiffness_variant_rebuilds_only_the_vehicle_modal_model(base, setup):
    variant = base.with_values({"contact.stiffness": 3e7})
    reused = prepare_launch(variant, reuse=setup)
    assert set(reused.reused) == ALL_STAGES - {"vehicle_modal"}
    assert reused.problem.vehicle is not setup.problem.vehicle
    assert reused.problem.launcher is setup.problem.launcher
    _same_launch(reused, prepare_launch(variant))


def test_damping_ratio_and_inertia_load_rebuild_what_depends_on_them(base, setup):
    damped = prepare_launch(base.with_values({"models.vehicle_damping_ratio": 0.03}), reuse=setup)
    assert set(damped.reused) == {"launcher_body", "launcher_modal"}
    assert damped.vehicle_body.damping_ratio == 0.03
    assert damped.transient_basis is not setup.transient_basis
    # with the inertia load of a constant acceleration the vehicle's static state depends on
    # the exit velocity: its modal model is rebuilt, the rest reused
    loaded = base.with_values({"motion.inertia_load": True})
    first = prepare_launch(loaded, reuse=setup)
    assert "vehicle_modal" not in first.reused
    variant = loaded.with_values({"motion.exit_velocity": 37.0})
    reused = prepare_launch(variant, reuse=first)
    assert set(reused.reused) == ALL_STAGES - {"vehicle_modal"}
    _same_launch(reused, prepare_launch(variant))


def test_model_parameters_of_the_case_reach_the_model(monkeypatch, base):
    """``[models.vehicle_parameters]`` is ``load_model(name, parameters=...)`` of the bundled
    RPV+shuttle (its mass, against the model loaded directly); bad names and values are refused
    naming the case key."""
    monkeypatch.setattr(launch, "load_model", load_model)
    case = base.with_values({"models.vehicle_parameters.rocket_mass": 2.0})
    assert case.to_dict()["models"]["vehicle_parameters"] == {"rocket_mass": 2.0}
    vehicle, _ = launch.launch_bodies(case)
    direct = load_model("rpv_shuttle", parameters={"rocket_mass": 2.0})
    assert vehicle.total_mass() == direct.total_mass()
    assert vehicle.total_mass() > load_model("rpv_shuttle").total_mass() + 1.0
    unknown = base.with_values({"models.vehicle_parameters.no_such_part": 2.0})
    with pytest.raises(ConfigError, match=r"models\.vehicle_parameters\['no_such_part'\]"):
        launch.launch_bodies(unknown)
    with pytest.raises(ConfigError, match=r"models\.launcher_parameters\.torsion = 0"):
        base.with_values({"models.launcher_parameters.torsion": 0.0})


def test_a_model_parameter_variant_rebuilds_its_bodys_stages(monkeypatch, base, setup):
    """A vehicle parameter (on the toy: a stand-in parameter ``damping`` that scales the modal
    damping ratio) rebuilds the vehicle's stages and reuses the launcher's and the free RPV's
    body; the launch is a fresh preparation's, and differs from the base's."""

    def toy_with_parameters(name, *, parameters=None):
        body = toy_model(name)
        if parameters is None:
            return body
        return dataclasses.replace(body, damping_ratio=body.damping_ratio * parameters["damping"])

    monkeypatch.setattr(launch, "load_model", toy_with_parameters)
    variant = base.with_values({"models.vehicle_parameters.damping": 1.5})
    reused = prepare_launch(variant, reuse=setup)
    assert set(reused.reused) == {"launcher_body", "launcher_modal", "free_body"}
    ds = reused.run()
    xr.testing.assert_identical(ds, prepare_launch(variant).run())
    base_peak = setup.run()["combined_peak_acceleration"].values
    assert np.all(ds["combined_peak_acceleration"].values != base_peak)
