"""Case files: TOML in, validated and frozen case objects out.

This package is the one place where case input is checked. :func:`load_case` reads a TOML file,
:func:`parse_case` turns an already-parsed mapping into a case object. The ``[case]`` table's
``kind`` picks the case class from a small registry (:data:`CASE_KINDS`); a new kind plugs in with
:func:`register_case_kind`. Every problem is reported as a :class:`~rpvuq.errors.ConfigError`
whose message names the key path (``beam.mass_per_length``, ``vehicles[1].stiffness``; array
indices count from 0), the bad value and what is accepted.

Rules common to every kind
--------------------------
- Unknown keys are rejected at every level, with the list of accepted keys.
- Missing required keys are named, with what they accept.
- Numbers must be finite; integers are accepted where a real number is expected, booleans are
  never accepted as numbers, and real numbers are not accepted where an integer is expected.
- A key that would have no effect in the chosen configuration (for example ``solver.modes`` with
  ``method = "newmark"``, or a ``mass`` on a ``kind = "force"`` vehicle) is rejected too.

Modules: :mod:`~rpvuq.config.rules` (the table reader; the value rules are
:mod:`rpvuq.checks`), :mod:`~rpvuq.config.cases` (registry, reading a file),
:mod:`~rpvuq.config.beam` (``beam_moving_load``), :mod:`~rpvuq.config.launch` (``launch``),
:mod:`~rpvuq.config.sweep` (``sweep``).

Case objects are frozen dataclasses. Build them through :func:`load_case` or :func:`parse_case`
(their constructors do not validate); derive a validated variant with
``case.with_values({"motion.exit_velocity": 36.0})`` (:func:`with_values`), never with
``dataclasses.replace`` (which skips the checks).
"""

from rpvuq.config.beam import (
    SUPPORTS,
    VEHICLE_KINDS,
    BeamMovingLoadCase,
    BeamSpec,
    MotionSpec,
    ProfileSpec,
    SolverSpec,
    VehicleSpec,
    free_dofs,
)
from rpvuq.config.cases import (
    CASE_KINDS,
    Case,
    CaseInfo,
    case_to_dict,
    input_files,
    load_case,
    parse_case,
    register_case_kind,
    with_values,
)
from rpvuq.config.launch import (
    LAUNCH_CONTACT_METHODS,
    LAUNCH_DEFAULT_MASS_RATIO,
    LAUNCH_MASS_RATIO_RANGE,
    LAUNCH_MAX_TIME_STEP,
    LAUNCH_SCENARIOS,
    LAUNCH_SOURCES,
    LAUNCHER_LENGTH,
    RAIL_PSDS,
    RAIL_UNEVENNESS_KINDS,
    LaunchCase,
    LaunchContactSpec,
    LaunchModelsSpec,
    LaunchMotionSpec,
    LaunchRailsSpec,
    LaunchSolverSpec,
    LaunchSourcesSpec,
)
from rpvuq.config.maintenance import MaintenanceCase, WhatIf
from rpvuq.config.rules import MAX_TIME_STEPS, MAX_WORKING_BYTES
from rpvuq.config.sensitivity import SensitivityCase, UncertainInput
from rpvuq.config.sweep import MAX_SWEEP_RUNS, SweepCase

__all__ = [  # noqa: RUF022 (grouped)
    # reading cases
    "CASE_KINDS",
    "Case",
    "CaseInfo",
    "case_to_dict",
    "input_files",
    "load_case",
    "parse_case",
    "register_case_kind",
    "with_values",
    # limits
    "MAX_TIME_STEPS",
    "MAX_WORKING_BYTES",
    # beam_moving_load
    "SUPPORTS",
    "VEHICLE_KINDS",
    "BeamMovingLoadCase",
    "BeamSpec",
    "MotionSpec",
    "ProfileSpec",
    "SolverSpec",
    "VehicleSpec",
    "free_dofs",
    # launch
    "LAUNCHER_LENGTH",
    "LAUNCH_CONTACT_METHODS",
    "LAUNCH_DEFAULT_MASS_RATIO",
    "LAUNCH_MASS_RATIO_RANGE",
    "LAUNCH_MAX_TIME_STEP",
    "LAUNCH_SCENARIOS",
    "LAUNCH_SOURCES",
    "RAIL_PSDS",
    "RAIL_UNEVENNESS_KINDS",
    "LaunchCase",
    "LaunchContactSpec",
    "LaunchModelsSpec",
    "LaunchMotionSpec",
    "LaunchRailsSpec",
    "LaunchSolverSpec",
    "LaunchSourcesSpec",
    # sensitivity and maintenance
    "MaintenanceCase",
    "SensitivityCase",
    "WhatIf",
    "UncertainInput",
    # sweeps
    "MAX_SWEEP_RUNS",
    "SweepCase",
]
