"""Vehicle–structure interaction: moving loads, moving masses and moving oscillators on a beam.

Kernels are pure numpy; :mod:`rpvuq.study.beam` turns a ``beam_moving_load`` case into them and
labels the results (xarray). The derivation of the coupled equations is in
:mod:`rpvuq.vsi.monolithic`; the staggered scheme of the source study is in
:mod:`rpvuq.vsi.iterative`.
"""

from rpvuq.vsi.contact import check_problem, contact_response, initial_state, running_surface
from rpvuq.vsi.discretisation import (
    BeamDiscretisation,
    ContactRows,
    beam_under_moving_loads,
    finite_element_discretisation,
    modal_discretisation,
)
from rpvuq.vsi.iterative import aitken_factor, solve_iterative
from rpvuq.vsi.monolithic import CoupledSystem, solve_monolithic
from rpvuq.vsi.motion import MotionProfile
from rpvuq.vsi.moving_force import MovingForceResponse, moving_force_response
from rpvuq.vsi.profile import UnevennessProfile, profile_derivatives
from rpvuq.vsi.response import IterationHistory, MovingLoadResponse
from rpvuq.vsi.vehicles import (
    GRAVITY,
    MovingForce,
    MovingMass,
    SprungMass,
    VehicleSet,
    sprung_mass_response,
)

__all__ = [  # noqa: RUF022 - grouped by topic, sorted within each group
    # motion and running surface
    "MotionProfile",
    "UnevennessProfile",
    "profile_derivatives",
    "running_surface",
    # vehicles
    "GRAVITY",
    "MovingForce",
    "MovingMass",
    "SprungMass",
    "VehicleSet",
    "sprung_mass_response",
    # beam discretisations
    "BeamDiscretisation",
    "ContactRows",
    "finite_element_discretisation",
    "modal_discretisation",
    # a constant force crossing a beam, exactly on its modes
    "MovingForceResponse",
    "moving_force_response",
    # coupled solvers and their results
    "CoupledSystem",
    "IterationHistory",
    "MovingLoadResponse",
    "aitken_factor",
    "beam_under_moving_loads",
    "check_problem",
    "contact_response",
    "initial_state",
    "solve_iterative",
    "solve_monolithic",
]
