"""Run a ``beam_moving_load`` case: vehicles crossing a beam, as a labelled xarray Dataset.

The case (:class:`rpvuq.config.BeamMovingLoadCase`) is turned into the kernels' objects:

- the beam as a :class:`BeamDiscretisation` chosen by ``solver.method``: ``"modal"``
  (``solver.modes`` modes of :func:`rpvuq.fe.planar_beam.planar_beam`, the dense planar matrices of
  the frame model of :func:`rpvuq.models.beams.beam_model`; modal damping ``beam.damping_ratio``)
  or ``"newmark"`` (the full FE frame model, Rayleigh damping giving ``beam.damping_ratio`` at the
  first two modes);
- the vehicles (``force`` → :class:`MovingForce`, ``mass`` → :class:`MovingMass`,
  ``sprung_mass`` → :class:`SprungMass`), all moving by s(t) = speed t + acceleration t²/2 from
  their ``position``;
- the profile, if any, by :class:`UnevennessProfile` (clamped cubic spline, so r' and r'' exist;
  flat beyond the sampled range — vehicles before the beam run on rigid ground at the first
  sampled height);
- ``solver.coupling``: ``"monolithic"`` (:func:`solve_monolithic`, Newmark average acceleration on
  the coupled time-varying system; with force vehicles only, whose matrices are the beam's own,
  :func:`rpvuq.vsi.moving_force.moving_force_response`: exact modal integration or Newmark on the
  constant FE matrices) or ``"iterative"`` (:func:`solve_iterative`, which raises
  :class:`rpvuq.errors.ConvergenceError` instead of returning a non-converged result).

The time grid is t_k = k · time_step, k = 0 … ``case.n_steps``: from t = 0 until the last vehicle
has left the beam, plus ``solver.free_vibration`` (the last step may end slightly past it).
Initial state: static equilibrium at t = 0 (:func:`rpvuq.vsi.contact.initial_state`); with
``solver.gravity = false`` the vehicle weights are absent, so mass and sprung-mass vehicles carry
only dynamic loads while force vehicles still carry their prescribed force.

Output variables (each with ``units`` and ``long_name``): ``midspan_deflection(time)`` [m, z up],
``contact_force(vehicle, time)`` [N, compressive positive], ``vehicle_acceleration(vehicle,
time)`` [m/s²; the sprung-mass acceleration for a sprung mass, the contact-point acceleration
D²z2/Dt² for a force or a mass], ``vehicle_position(vehicle, time)`` [m]; for the iterative coupling
``residual(iteration)`` and ``relaxation(iteration)``. Attributes: ``case_name``, ``case_kind``,
``method``, ``coupling``, ``converged`` and ``gravity`` (1 or 0), ``iterations`` (0 for the
monolithic coupling), ``time_step``, ``duration`` [s] and ``n_steps`` (the case's, computed once),
``modes`` (modal only).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from rpvuq.config import BeamMovingLoadCase
from rpvuq.errors import ConfigError, RpvuqError
from rpvuq.fe.modal import modal_analysis_of
from rpvuq.fe.planar_beam import planar_beam
from rpvuq.models.beams import beam_model
from rpvuq.study.registry import register_study
from rpvuq.vsi.contact import contact_response
from rpvuq.vsi.discretisation import finite_element_discretisation, modal_discretisation
from rpvuq.vsi.iterative import solve_iterative
from rpvuq.vsi.monolithic import solve_monolithic
from rpvuq.vsi.motion import MotionProfile
from rpvuq.vsi.moving_force import moving_force_response
from rpvuq.vsi.profile import UnevennessProfile
from rpvuq.vsi.vehicles import MovingForce, MovingMass, SprungMass, VehicleSet

if TYPE_CHECKING:  # xarray and io are imported where a Dataset is built, not to check a case
    import xarray as xr

__all__ = ["beam_modes", "problem_of_case", "run_beam_moving_load", "vehicles_of_case"]


def vehicles_of_case(case: BeamMovingLoadCase) -> tuple:
    """The case's vehicles as :class:`MovingForce`, :class:`MovingMass`, :class:`SprungMass`."""
    out = []
    for spec in case.vehicles:
        if spec.kind == "force":
            out.append(MovingForce(force=spec.force, position=spec.position))
        elif spec.kind == "mass":
            out.append(MovingMass(mass=spec.mass, position=spec.position))
        elif spec.kind == "sprung_mass":
            out.append(
                SprungMass(
                    sprung_mass=spec.sprung_mass,
                    unsprung_mass=spec.unsprung_mass,
                    stiffness=spec.stiffness,
                    damping=spec.damping,
                    position=spec.position,
                )
            )
        else:
            raise ConfigError(
                f"vehicles kind = {spec.kind!r} is not accepted: expected 'force', 'mass' or "
                "'sprung_mass'"
            )
    return tuple(out)


def problem_of_case(case: BeamMovingLoadCase):
    """The kernels' objects of a ``beam_moving_load`` case (see the module docstring).

    Returns
    -------
    disc : BeamDiscretisation
        Modal (``solver.modes`` modes) or FE, after ``solver.method``.
    vehicles : VehicleSet
    motion : MotionProfile
    profile : UnevennessProfile or None
    """
    beam, solver = case.beam, case.solver
    args = (beam.length, beam.flexural_rigidity, beam.mass_per_length, beam.supports, beam.elements)
    if solver.method == "modal":
        # the planar beam has the matrices of the frame model's free uz, ry dofs (and so its
        # modes, to round-off) without the 3D structure and its sparse assembly
        disc = modal_discretisation(planar_beam(*args), solver.modes, beam.damping_ratio)
    else:
        disc = finite_element_discretisation(beam_model(*args), beam.damping_ratio)
    vehicles = VehicleSet.of(vehicles_of_case(case))
    motion = MotionProfile(x0=0.0, v0=case.motion.speed, a=case.motion.acceleration)
    profile = None
    if case.profile is not None:
        profile = UnevennessProfile(case.profile.x, case.profile.height)
    return disc, vehicles, motion, profile


def run_beam_moving_load(case: BeamMovingLoadCase) -> xr.Dataset:
    """Solve a ``beam_moving_load`` case and return its labelled results.

    Parameters
    ----------
    case : rpvuq.config.BeamMovingLoadCase

    Returns
    -------
    xarray.Dataset
        See the module docstring for variables and attributes.

    Raises
    ------
    ConfigError
        ``case`` is not a beam_moving_load case.
    ConvergenceError
        Iterative coupling that did not converge (its ``history`` holds residuals and factors).
    """
    if not isinstance(case, BeamMovingLoadCase):
        raise ConfigError(
            f"case = {type(case).__name__}: expected a BeamMovingLoadCase (kind 'beam_moving_load')"
        )
    solver = case.solver
    disc, vehicles, motion, profile = problem_of_case(case)
    common = {
        "time_step": solver.time_step,
        "n_steps": case.n_steps,
        "gravity": solver.gravity,
    }
    if solver.coupling == "monolithic" and all(v.kind == "force" for v in case.vehicles):
        # prescribed forces only: the beam under the moving load is the whole problem
        beam = moving_force_response(
            disc,
            vehicles.force,
            vehicles.position,
            motion.v0,
            motion.a,
            time_step=solver.time_step,
            n_steps=case.n_steps,
        )
        no_sprung = (np.zeros((0, beam.time.size)),) * 3
        resp = contact_response(
            disc,
            vehicles,
            motion,
            profile,
            beam.time,
            beam.coords,
            beam.velocities,
            beam.accelerations,
            no_sprung,
            gravity=solver.gravity,
        )
    elif solver.coupling == "monolithic":
        resp = solve_monolithic(disc, vehicles, motion, profile, **common)
    else:
        resp = solve_iterative(
            disc,
            vehicles,
            motion,
            profile,
            tolerance=solver.tolerance,
            max_iterations=solver.max_iterations,
            relaxation=solver.relaxation,
            **common,
        )
    for name in ("midspan_deflection", "contact_force", "vehicle_acceleration"):
        if not np.all(np.isfinite(getattr(resp, name))):
            raise RpvuqError(
                f"the {case.name} case produced non-finite {name} values: check the magnitudes "
                "of beam, vehicles, motion and profile (heights) in the case file"
            )
    return _dataset(case, vehicles, resp)


def _dataset(case, vehicles, resp) -> xr.Dataset:
    solver = case.solver
    n_v = vehicles.n_vehicles
    coords = {
        "time": ("time", resp.time, {"units": "s", "long_name": "time"}),
        "vehicle": ("vehicle", np.arange(n_v), {"units": "1", "long_name": "vehicle index"}),
        "vehicle_kind": (
            "vehicle",
            np.array(vehicles.kinds, dtype=str),
            {"units": "1", "long_name": "vehicle kind (force, mass or sprung_mass)"},
        ),
    }
    data = {
        "midspan_deflection": (
            "time",
            resp.midspan_deflection,
            {"units": "m", "long_name": "mid-span deflection of the beam (z up)"},
        ),
        "contact_force": (
            ("vehicle", "time"),
            resp.contact_force,
            {
                "units": "N",
                "long_name": "contact force on the running surface (compressive positive)",
            },
        ),
        "vehicle_acceleration": (
            ("vehicle", "time"),
            resp.vehicle_acceleration,
            {
                "units": "m/s^2",
                "long_name": "vertical vehicle acceleration (sprung mass for a sprung_mass, "
                "contact point otherwise; z up)",
            },
        ),
        "vehicle_position": (
            ("vehicle", "time"),
            resp.position,
            {"units": "m", "long_name": "contact-point position along the beam"},
        ),
    }
    history = resp.history
    if history is not None:
        coords["iteration"] = (
            "iteration",
            np.arange(1, history.iterations + 1),
            {"units": "1", "long_name": "coupling iteration"},
        )
        data["residual"] = (
            "iteration",
            history.residual,
            {"units": "1", "long_name": "relative change of the contact-force histories"},
        )
        data["relaxation"] = (
            "iteration",
            history.relaxation,
            {
                "units": "1",
                "long_name": "Aitken relaxation factor applied after the iteration (NaN: none)",
            },
        )
    attrs = {
        "case_name": case.name,
        "case_kind": case.kind,
        "method": solver.method,
        "coupling": solver.coupling,
        "converged": int(history.converged) if history is not None else 1,
        "iterations": history.iterations if history is not None else 0,
        "gravity": int(solver.gravity),
        "time_step": float(solver.time_step),
        "duration": float(case.duration),
        "n_steps": int(case.n_steps),
    }
    if solver.method == "modal":
        attrs["modes"] = int(solver.modes)
    import xarray as xr

    return xr.Dataset(data, coords=coords, attrs=attrs)


def beam_modes(case: BeamMovingLoadCase, n_modes: int | None = None) -> xr.Dataset:
    """The natural frequencies and mode shapes of a beam case's beam, beside the analytic
    Euler–Bernoulli frequencies of its supports.

    Parameters
    ----------
    case : rpvuq.config.BeamMovingLoadCase
    n_modes : int, optional
        Number of modes, in [1, free dofs of the beam model]; default ``solver.modes``.

    Returns
    -------
    xarray.Dataset
        :func:`rpvuq.io.modes_dataset` of the beam with ``analytic_frequency_hz(mode)`` [Hz] and
        ``relative_error(mode)``.
    """
    if not isinstance(case, BeamMovingLoadCase):
        raise ConfigError(
            f"case = {type(case).__name__}: expected a BeamMovingLoadCase (kind 'beam_moving_load')"
        )
    n_free = case.beam.n_free_dofs
    n = case.solver.modes if n_modes is None else n_modes
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= n_free:
        raise ConfigError(
            f"n_modes = {n!r}: expected an integer in [1, {n_free}] (free dofs of the case's "
            "structure)"
        )
    beam = case.beam
    model = beam_model(
        beam.length, beam.flexural_rigidity, beam.mass_per_length, beam.supports, beam.elements
    )
    basis = modal_analysis_of(model.system, n_modes=n)
    exact = np.asarray(model.analytic_frequencies_hz(n), dtype=float)
    from rpvuq.io import modes_dataset

    ds = modes_dataset(basis, node_coordinates=model.structure.nodes)
    ds["analytic_frequency_hz"] = (
        "mode",
        exact,
        {"long_name": "analytic Euler-Bernoulli natural frequency", "units": "Hz"},
    )
    ds["relative_error"] = (
        "mode",
        (ds["frequency_hz"].values - exact) / exact,
        {"long_name": "relative error of the natural frequency", "units": "1"},
    )
    return ds


register_study(BeamMovingLoadCase.KIND, run=run_beam_moving_load, modes=beam_modes)
