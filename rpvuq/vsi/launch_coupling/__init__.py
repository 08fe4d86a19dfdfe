r"""Launch vehicle–structure interaction: the RPV+shuttle (12 wheels) on the launcher (6 rails).

Two modal models meet at the wheel–rail contacts: the vehicle (RPV+shuttle) and the launcher.
This package derives their coupling, builds both modal models from
:class:`~rpvuq.models.body.BodyModel` objects, and solves the coupled launch three ways: the
staggered whole-history iteration of the source study (:func:`solve_iterative`), the same two
modal models coupled implicitly at every time step (:func:`solve_monolithic`, ``method="exact"``),
and, as a time-integration-independent check, Newmark on the assembled time-varying coupled
system (``method="newmark"``). The contacts are springs and dashpots (the default) or rigid, by
the large-mass method of the source study (``vehicle_modal(..., method="large_mass")``).

Each module documents what it implements:

- :mod:`~rpvuq.vsi.launch_coupling.problem`: the kinematics of the moving wheels on the
  deflecting rails, the problem on a time grid and the result of a solve;
- :mod:`~rpvuq.vsi.launch_coupling.modal`: the two modal models and the launcher's;
- :mod:`~rpvuq.vsi.launch_coupling.vehicle`: the vehicle on contact springs and dashpots (its
  three refinements of the truncated modal model, compression-only contacts: the unilateral
  scenario and up-stops with a clearance or a preload; the quasi-static load transfer of the
  launch acceleration);
- :mod:`~rpvuq.vsi.launch_coupling.large_mass`: the rigid contact by the large-mass method;
- :mod:`~rpvuq.vsi.launch_coupling.foh`: the exact first-order-hold modal stepping;
- :mod:`~rpvuq.vsi.launch_coupling.initial`: the static state at t = 0;
- :mod:`~rpvuq.vsi.launch_coupling.stepping`: the per-step engine of the monolithic exact solve;
- :mod:`~rpvuq.vsi.launch_coupling.windows`: the vehicle and launcher passes of the iteration;
- :mod:`~rpvuq.vsi.launch_coupling.timestep`: the stability check of the coupled step, the
  accuracy rule and the blow-up guard;
- :mod:`~rpvuq.vsi.launch_coupling.newmark`: the assembled coupled matrices of the Newmark check;
- :mod:`~rpvuq.vsi.launch_coupling.coupling`: the iterative scheme and the monolithic solves.

Every public name is importable from the package (``from rpvuq.vsi import launch_coupling as lc``).
Module constants that a solver reads (``MASS_RATIO_RANGE``, ``BLOW_UP_WEIGHTS``) are read from
their own module (:mod:`~rpvuq.vsi.launch_coupling.large_mass`,
:mod:`~rpvuq.vsi.launch_coupling.timestep`).
"""

from rpvuq.vsi.launch_coupling.coupling import ACCELERATORS, solve_iterative, solve_monolithic
from rpvuq.vsi.launch_coupling.foh import ModalStepper, foh_matrices
from rpvuq.vsi.launch_coupling.initial import initial_state
from rpvuq.vsi.launch_coupling.large_mass import DEFAULT_MASS_RATIO, MASS_RATIO_RANGE
from rpvuq.vsi.launch_coupling.modal import GRAVITY, LauncherModal, VehicleModal, launcher_modal
from rpvuq.vsi.launch_coupling.problem import (
    LaunchProblem,
    LaunchResponse,
    constant_acceleration_motion,
    launch_problem,
)
from rpvuq.vsi.launch_coupling.stepping import StepState, step_monolithic
from rpvuq.vsi.launch_coupling.timestep import (
    BLOW_UP_WEIGHTS,
    SAMPLES_PER_WAVELENGTH,
    STABLE_RADIUS,
    STEPS_PER_PERIOD,
    accurate_time_step,
    check_time_step,
    spectral_radius,
    stable_time_step,
    step_map,
)
from rpvuq.vsi.launch_coupling.vehicle import CONTACT_METHODS, vehicle_modal
from rpvuq.vsi.launch_coupling.windows import step_vehicle
from rpvuq.vsi.scenarios import UpstopLaw, upstop_law

__all__ = [  # noqa: RUF022 - grouped by concept, not sorted
    # the modal models
    "GRAVITY",
    "CONTACT_METHODS",
    "DEFAULT_MASS_RATIO",
    "MASS_RATIO_RANGE",
    "VehicleModal",
    "LauncherModal",
    "UpstopLaw",
    "upstop_law",
    "vehicle_modal",
    "launcher_modal",
    # the problem on a time grid and the result of a solve
    "LaunchProblem",
    "LaunchResponse",
    "constant_acceleration_motion",
    "launch_problem",
    # the coupled solves
    "ACCELERATORS",
    "solve_iterative",
    "solve_monolithic",
    # time-step checks
    "BLOW_UP_WEIGHTS",
    "SAMPLES_PER_WAVELENGTH",
    "STABLE_RADIUS",
    "STEPS_PER_PERIOD",
    "accurate_time_step",
    "check_time_step",
    "spectral_radius",
    "stable_time_step",
    "step_map",
    # the stepping engine (for studies of the discretisation: restarts, kicks, checks)
    "ModalStepper",
    "StepState",
    "foh_matrices",
    "initial_state",
    "step_monolithic",
    "step_vehicle",
]
