"""One launch: the RPV+shuttle along the flexible launcher, per-source responses as a Dataset.

:func:`run_launch` turns a :class:`rpvuq.config.LaunchCase` into the kernels' objects and solves
it with :mod:`rpvuq.vsi.launch_coupling`:

- bodies: :func:`rpvuq.models.load_model` of ``models.vehicle`` / ``models.launcher`` (bundled names
  or model files, with the declared parameters of ``[models.vehicle_parameters]``,
  ``launcher_parameters``, ``free_rpv_parameters`` if given; ``launcher = "rigid"`` runs without
  launcher flexibility);
- vehicle modes on the contacts of ``contact.scenario`` (the model's modal damping, 4 % in the
  bundled models, or ``models.vehicle_damping_ratio``; the free RPV's too): contact springs
  (``contact.method = "springs"``, the default) or rigid contacts by the large-mass method
  (``"large_mass"``, ``contact.mass_ratio``; its large-mass modes undamped); launcher modes (4 %
  or ``models.launcher_damping_ratio``), each with ``solver.*_modes`` or the cut-off
  ``solver.*_max_frequency``;
- motion: the rear wheels start at x = 0 and the front wheels reach the launcher's end (x = 16 m)
  after ``run_length`` (default and largest accepted: 16 m less the wheel span, so that no wheel
  runs past the launcher's end onto ground that is not there) at ``motion.exit_velocity``; uniformly
  accelerated from rest, or thrust-driven (:class:`rpvuq.excitation.thrust.ThrustProfile`, t = 0
  at ignition, held until the shear pin breaks);
- rails: the bundled measured set (or a file), one realisation of a PSD (seeded), smooth rails,
  or a synthetic sine (``sine``); the random rails' between-rail coherence uses the rail (y, z)
  positions of the case's launcher (:func:`launch_rail_positions`);
- ``solver.coupling``: ``"iterative"`` (windowed or whole-history, IQN-ILS / Aitken; a
  :class:`~rpvuq.errors.ConvergenceError` instead of an unconverged result) or ``"monolithic"``.

Sources: ``track_unevenness`` is the response on rigid uneven rails; ``launcher_feedback`` the
coupled response minus it (it then holds the launcher's quasi-static deflection under the moving
vehicle as well as its vibration). The static state under gravity is not part of either
(accelerations are dynamic; wheel loads are reported whole with ``static_wheel_load`` beside them).

Longitudinal inertia: during the run ``a ≈ 55.6 m/s²`` (40 m/s over 14.4 m) acts on the vehicle,
reacted at the thrust point below the centre of gravity, which moves load from the front to the
rear running wheels. With ``motion.inertia_load = true`` the d'Alembert load ``−M r_x a`` moves
the static state: for ``constant_acceleration`` (a constant from t = 0) it joins gravity in the
static state; for ``thrust`` the static state follows a(t) quasi-statically
(``launch_problem(..., inertia=True)``: static loads plus the transfer per unit acceleration times
a(t)). Either way the wheel loads, the launcher's moving loads and the contact states carry it;
the accelerations it causes are not part of the VSI sources (its dynamic response to the thrust
and pin break is the initial transient's). By default (false) ``wheel_load`` and the contact
states exclude that load transfer.

Up-stops (``contact.upstop_clearance``, ``upstop_preload``, ``upstop_stiffness``; springs only):
in every scenario that carries up-stop wheels they are compression-only contacts that touch
after a lift of the clearance (default 0.5 mm) or are pressed on with a preload
(:class:`rpvuq.vsi.scenarios.UpstopLaw`); the large-mass contact keeps them rigid and bilateral.
With ``sources.track_unevenness = false`` the rails are smooth; with
``sources.launcher_feedback = false`` the launcher is rigid.

All six sources (``[sources.<name>]`` tables, :mod:`rpvuq.config.launch_sources`; the four
beside the VSI run are off unless switched on): :func:`run_launch` is
:func:`rpvuq.study.launch.prepare_launch` (bodies, modal models, motion, thrust profile,
clock, the transient and random sources' mode sets, histories and spectra, built once) followed
by :meth:`~rpvuq.study.launch_setup.LaunchSetup.run` (the VSI run, the random realisations,
each source times its level, the Dataset). The clock runs from rocket firing to
``sources.release.after`` past brake contact (:mod:`rpvuq.study.launch_clock`); the sources
beside the VSI run are in :mod:`rpvuq.study.launch_sources`; the analysis band 0-``band_hz``
(``[analysis]``, default 500 Hz) band-limits the transients, ends the random sources' spectra
and is stated in the Dataset.

Dataset (:mod:`rpvuq.study.launch_dataset` has the full schema; every variable with ``units``
and ``long_name``): ``acceleration(source, location, time)`` [m/s², z up] at the sensor points
(``location`` in :data:`rpvuq.constants.SENSORS` order) on the clock,
``combined_acceleration(location, time)`` (their sum), ``peak_acceleration(source, location)``
(the expected peak for ``engine`` and ``rocket_exhaust``, the absolute peak otherwise;
``peak_kind``), ``rms_acceleration(source, location)``, ``combined_rms_acceleration`` and
``combined_peak_acceleration(location)``; from the VSI run, on the clock (static before first
motion, NaN after brake contact), with ``wheel`` always the 12 wheels: ``wheel_load(wheel,
time)`` [N, compressive positive; the coupled loads, or the rigid-rail ones without feedback; 0
at wheels not in contact], ``wheel_load_rigid``, ``static_wheel_load(wheel)``,
``wheel_load_amplification`` (NaN for a wheel whose static load is at or below 1e-6 of the
largest), ``contact_active(wheel, time)`` (1/0), ``carrying(wheel)``, ``wheel_position``,
``rail_acceleration`` (D²R/Dt² = a R' + v² R'') and ``feedback_acceleration`` (D²Y/Dt² = Y_tt +
2v Y_xt + v² Y_xx + a Y_x) [m/s²], ``coupling_residual(iteration)``, ``relaxation(iteration)``,
``x``, ``v``, ``a``; what equipment is qualified against (:mod:`rpvuq.study.launch_srs`):
``srs(source, location, frequency)`` and ``combined_srs`` (maximax, Q = ``analysis.srs_q``),
``maximax_psd(source, location, psd_frequency)`` and ``combined_maximax_psd`` (sliding windows of
``analysis.psd_window``), with margins against the case's qualification spectra. Attributes:
the events ``firing``, ``first_motion``, ``brake_contact``,
``release``, ``burn_end``, ``vsi_start`` [s]; how the RPV left the arms (``release_kind``:
``"at_brake"``, or ``"before_brake"`` when a thrust-driven run decelerates before the brake,
``release_arm_force``, ``release_contact_arm_force`` [N]) and where the sources on the shuttle
end (``initial_transient_end``, ``rocket_exhaust_end`` [s], ``rocket_exhaust_after_release``);
the band ``band_low_hz``/``band_hz`` and
``mode_cutoff_hz``, case name and kind, scenario, coupling, converged (1/0), iterations,
time_step, the VSI run's duration [s] and n_steps, modes per body, exit velocity, and the
contact: ``contact_method`` with ``contact_stiffness`` (springs) or ``contact_mass_ratio``
(large_mass).

:func:`rpvuq.study.launch_scenarios.run_scenario_study` runs one case over several contact
scenarios and adds the envelope
(the maximum over scenarios of the peak |acceleration|, as the source study did); the
``sweep`` case kind does the same from a file (:mod:`rpvuq.study.sweep`).
"""

import dataclasses
import functools
import logging
import math
import time
from typing import TYPE_CHECKING

import numpy as np

from rpvuq.config import LaunchCase
from rpvuq.constants import LAUNCHER_LENGTH, RAILS, SENSORS
from rpvuq.errors import ConfigError
from rpvuq.excitation import psd_models, rail_profiles, unevenness
from rpvuq.excitation.thrust import ThrustProfile
from rpvuq.models.library import load_model
from rpvuq.study.keys import case_keys
from rpvuq.study.launch_clock import launch_clock
from rpvuq.study.launch_srs import check_psd_window
from rpvuq.study.registry import register_study
from rpvuq.study.stage_memo import FREE_BODY_KEYS, VEHICLE_BODY_KEYS, VSI_SOURCES, StageMemo
from rpvuq.vsi import launch_coupling as lc
from rpvuq.vsi.scenarios import upstop_law

if TYPE_CHECKING:  # the run layer (xarray, the sources' kernels) is imported where a launch
    # is run or its modes reported, not when a case is checked (``rpvuq check``: under 1 s)
    import xarray as xr

    from rpvuq.study.launch_setup import LaunchSetup

#: Progress of long set-ups (the command line shows it on a terminal).
_log = logging.getLogger(__name__)

__all__ = [
    "launch_bodies",
    "launch_modes",
    "launch_motion",
    "launch_problem_of_case",
    "launch_rail_positions",
    "launch_rails",
    "prepare_launch",
    "run_launch",
    "shortest_wavelength",
    "solve_launch_problem",
]

#: Height of the top rails above the launcher's datum [m] (the bundled ``launcher.toml``); with
#: ``launcher = "rigid"`` the vehicle's wheel points are shifted up by it onto the rails.
_TOP_RAIL_HEIGHT = 1.20


def require_launch_case(case):
    """Refuse anything but a :class:`~rpvuq.config.LaunchCase`."""
    if not isinstance(case, LaunchCase):
        raise ConfigError(f"case = {type(case).__name__}: expected a LaunchCase (kind 'launch')")


#: The case keys of the launcher body (None when rigid or without feedback).
_LAUNCHER_BODY_KEYS = (
    "models.launcher",
    "models.launcher_parameters",
    "models.launcher_damping_ratio",
    "sources.launcher_feedback.enabled",
)


def launch_bodies(case, *, memo=None):
    """The vehicle and launcher :class:`~rpvuq.models.body.BodyModel` (launcher None if rigid;
    ``memo``: a :class:`~rpvuq.study.launch_setup.StageMemo` to take them from)."""
    require_launch_case(case)
    memo = memo or StageMemo(case)
    vehicle = memo(
        "vehicle_body",
        VEHICLE_BODY_KEYS,
        lambda: _damped(_load(case, "vehicle"), case.models.vehicle_damping_ratio),
    )
    return vehicle, memo("launcher_body", _LAUNCHER_BODY_KEYS, lambda: _launcher_body(case))


def _launcher_body(case):
    if case.models.launcher == "rigid" or not case.sources.launcher_feedback.enabled:
        return None
    return _damped(_load(case, "launcher"), case.models.launcher_damping_ratio)


def _load(case, model):
    """The case's ``model`` (``"vehicle"``, ``"launcher"``, ``"free_rpv"``) with its
    ``models.<model>_parameters``."""
    name, parameters = getattr(case.models, model), case.models.parameters(model)
    if parameters is None:
        return load_model(name)
    with case_keys({"parameters": f"models.{model}_parameters"}):
        return load_model(name, parameters=parameters)


def _damped(body, damping_ratio):
    """``body`` with the modal damping ratio ``damping_ratio`` [-] of every mode (the body
    itself for None: the model's own)."""
    if damping_ratio is None:
        return body
    return dataclasses.replace(body, damping_ratio=float(damping_ratio))


def launch_motion(case, vehicle_body):
    """(motion, duration [s]) of the case for a vehicle body (see the module docstring)."""
    motion, duration, _, _ = launch_motion_and_run(case, vehicle_body)
    return motion, duration


def launch_motion_and_run(case, vehicle_body):
    """(motion, duration [s], run length [m], start position [m]) of the case's VSI run."""
    xs = np.array([w.x for w in vehicle_body.wheels], float)
    if xs.size == 0:
        raise ConfigError(f"models.vehicle: {vehicle_body.name} has no wheels")
    start = -float(xs.min())
    span = float(xs.max() - xs.min())
    run = case.motion.run_length
    if run is None:
        run = LAUNCHER_LENGTH - span
    if not run > 0:
        raise ConfigError(
            f"motion.run_length: the wheel span {span:g} m leaves no run on the "
            f"{LAUNCHER_LENGTH:g} m launcher"
        )
    longest = LAUNCHER_LENGTH - span
    if run > longest + 1e-9:
        # past the launcher's end a wheel would ride on ground that is not there (Ψ = 0)
        raise ConfigError(
            f"motion.run_length = {run:g} m is not accepted: expected a number in (0, "
            f"{longest:g}] [m] (the {LAUNCHER_LENGTH:g} m launcher less the wheel span "
            f"{span:g} m: the front wheels reach the launcher's end, none leaves it)"
        )
    v_exit = case.motion.exit_velocity
    if case.motion.profile == "constant_acceleration":
        motion = lc.constant_acceleration_motion(v_exit, run, start)
        return motion, 2.0 * run / v_exit, run, start
    pin = case.sources.initial_transient
    motion = ThrustProfile.for_exit(
        v_exit,
        run,
        x0=start,
        mass=vehicle_body.total_mass(),
        pin_strength=pin.pin_strength,
        static_friction=pin.static_friction,
    )
    return motion, float(motion.time_at(start + run)), run, start


class _SineRails:
    """Synthetic rails: amplitude sin(2π x / λ + φ_i), φ_i = rail index (mirror: port index)."""

    def __init__(self, amplitude, wavelength, mirror):
        self.amplitude, self.k, self.mirror = amplitude, 2.0 * np.pi / wavelength, mirror

    def evaluate(self, rail, x):
        index = RAILS.index(rail)
        if self.mirror:
            index %= 3
        arg = self.k * np.asarray(x, float) + float(index)
        a, k = self.amplitude, self.k
        return a * np.sin(arg), a * k * np.cos(arg), -a * k * k * np.sin(arg)


def launch_rails(case):
    """The rail unevenness object of the case (None for smooth rails)."""
    require_launch_case(case)
    spec = case.rails
    if spec.kind == "smooth" or not case.sources.track_unevenness.enabled:
        return None
    return _scaled(_rails_of(case), case.sources.track_unevenness.scale)


class _ScaledRails:
    """Rails whose unevenness (and its derivatives) is ``scale`` times another set's."""

    def __init__(self, rails, scale):
        self.rails, self.scale = rails, float(scale)

    def evaluate(self, rail, x):
        return tuple(self.scale * np.asarray(v) for v in self.rails.evaluate(rail, x))


def scaled_rails(rails, scale):
    """``rails`` with its unevenness times ``scale`` (the object itself for 1)."""
    return rails if scale == 1.0 or rails is None else _ScaledRails(rails, scale)


_scaled = scaled_rails


def _rails_of(case):
    spec = case.rails
    if spec.kind == "sine":
        return _SineRails(spec.amplitude, spec.wavelength, spec.mirror)
    if spec.kind == "measured":
        with case_keys({"path": "rails.file"}):
            rails = rail_profiles.load_rail_set(spec.file)
        _check_coverage(rails, spec.file)
        return rails

    scale = 1.0 if spec.scale is None else spec.scale
    if spec.psd == "fra":
        psd = psd_models.fra_psd(int(spec.psd_class), scale=scale)
    elif spec.psd == "german":
        psd = psd_models.german_psd(str(spec.psd_class), scale=scale)
    else:
        psd = psd_models.iso8608_psd(str(spec.psd_class), scale=scale)
    rng = np.random.default_rng(spec.seed)
    alpha = (
        unevenness.DEFAULT_COHERENCE_ALPHA if spec.coherence_alpha is None else spec.coherence_alpha
    )
    coherence = unevenness.ExponentialCoherence(alpha=alpha, positions=launch_rail_positions(case))
    return unevenness.generate_rail_set(psd, coherence, length=LAUNCHER_LENGTH, rng=rng)


def _check_coverage(rails, path):
    """Measured rails must cover the launcher (x in [0, 16] m): beyond its samples a profile is
    flat, so a file covering 1 m would make every track peak 0 without a word."""
    lo, hi = rails.x_range
    if lo > 1e-9 or hi < LAUNCHER_LENGTH - 1e-9:
        raise ConfigError(
            f"rails.file = '{path}': covers x in [{lo:g}, {hi:g}] m; expected the whole "
            f"launcher, [0, {LAUNCHER_LENGTH:g}] m"
        )
    missing = [r for r in RAILS if r not in rails.rails]
    if missing:
        raise ConfigError(f"rails.file = '{path}': has no profile for the rails {missing}")


def _case_clock(case, motion, profile, vsi_duration):
    """The launch clock of the case (:func:`rpvuq.study.launch_clock.launch_clock`), its
    length checked against ``analysis.psd_window``."""
    clock = launch_clock(
        case.solver.time_step,
        case.analysis.band_hz,
        profile,
        vsi_duration,
        thrust_driven=isinstance(motion, ThrustProfile),
        after=case.sources.release.after,
    )
    check_psd_window(case.analysis, clock)
    return clock


def check_launch(case) -> None:
    """Every check of a launch case that needs the models and data files but no launch solve
    (what ``rpvuq check`` runs): the model files load, the run fits the launcher with the
    vehicle's wheel span, the rail files read and cover the launcher, the time step meets the
    accuracy rule of the retained modes and the shortest rail wave (the modes are computed for
    it), and the clock is long enough for ``analysis.psd_window``."""
    vehicle, launcher = launch_bodies(case)
    motion, vsi_duration, run_length, start = launch_motion_and_run(case, vehicle)
    if any(s in case.sources.names for s in VSI_SOURCES):
        # the modes and the accuracy rule; the rails read and checked, not fitted
        launch_problem_of_case(case, bodies=(vehicle, launcher), sample_rails=False)
    else:
        launch_rails(case)
    profile = _thrust_profile(case, motion, vehicle, run_length, start)
    _case_clock(case, motion, profile, vsi_duration)


def launch_rail_positions(case):
    """The rails' (y, z) positions [m, launcher frame] for the random rails' coherence.

    With a launcher model (``models.launcher`` a bundled name or a file, also when
    ``sources.launcher_feedback = false``): the first node of each rail's node chain. With
    ``launcher = "rigid"`` there is no launcher geometry: the (y, z) of the vehicle's wheel points
    on each rail (their mean over the front and rear wheels), z shifted up by the bundled
    launcher's top-rail height 1.20 m (the shift leaves the distances, all the coherence reads,
    unchanged). For the bundled models both give top (±0.45, 1.20), bottom (±0.45, 1.05) and side
    (±0.55, 1.125) m.
    """
    require_launch_case(case)
    if case.models.launcher != "rigid":
        body = _load(case, "launcher")
        nodes = body.structure.nodes
        positions = {
            r.name: (float(nodes[r.nodes[0], 1]), float(nodes[r.nodes[0], 2])) for r in body.rails
        }
        source = f"models.launcher ({body.name})"
    else:
        body = _load(case, "vehicle")
        nodes = body.structure.nodes
        points = {}
        for w in body.wheels:
            points.setdefault(w.rail, []).append(nodes[w.node, 1:3])
        positions = {}
        for rail, yz in points.items():
            y, z = np.mean(yz, axis=0)
            positions[rail] = (float(y), float(z) + _TOP_RAIL_HEIGHT)
        source = f"models.vehicle ({body.name}) wheels"
    missing = [r for r in RAILS if r not in positions]
    if missing:
        raise ConfigError(f"rails.kind = 'random': {source} has no rails {missing}")
    return {r: positions[r] for r in RAILS}


#: The case keys of the kernels' arguments, for their error messages (:mod:`rpvuq.study.keys`).
_VEHICLE_KEYS = {
    "scenario": "contact.scenario",
    "n_modes": "solver.vehicle_modes",
    "max_frequency_hz": "solver.vehicle_max_frequency",
    "stiffness": "contact.stiffness",
    "dashpot": "contact.damping",
    "mass_ratio": "contact.mass_ratio",
}
_LAUNCHER_KEYS = {
    "n_modes": "solver.launcher_modes",
    "max_frequency_hz": "solver.launcher_max_frequency",
}
_SOLVER_KEYS = {
    "time_step": "solver.time_step",
    "dt": "solver.time_step",
    "problem.dt": "solver.time_step",
    "tolerance": "solver.tolerance",
    "max_iterations": "solver.max_iterations",
    "relaxation": "solver.relaxation",
    "accelerator": "solver.accelerator",
    "window": "solver.window",
    "method": "solver.monolithic_method",
}


#: The case keys of the VSI modal models (besides their bodies' and the scenario override).
_VEHICLE_MODAL_KEYS = (
    *VEHICLE_BODY_KEYS,
    "contact",
    "solver.vehicle_modes",
    "solver.vehicle_max_frequency",
)
_LAUNCHER_MODAL_KEYS = (
    *_LAUNCHER_BODY_KEYS,
    "solver.launcher_modes",
    "solver.launcher_max_frequency",
)


def launch_problem_of_case(case, scenario=None, *, bodies=None, memo=None, sample_rails=True):
    """The :class:`~rpvuq.vsi.launch_coupling.LaunchProblem` of a case (``scenario`` overrides
    ``contact.scenario``; ``bodies``: the (vehicle, launcher) of :func:`launch_bodies` if built
    already; ``memo``: a :class:`~rpvuq.study.launch_setup.StageMemo` to take the modal models
    from), and its duration [s]. ``sample_rails=False`` (what ``rpvuq check`` needs): the rails
    are read and checked but the problem is sampled on smooth rails (measured rails are then
    not fitted: no input check depends on their values)."""
    require_launch_case(case)
    memo = memo or StageMemo(case)
    vehicle_body, launcher_body = launch_bodies(case, memo=memo) if bodies is None else bodies
    solver = case.solver
    motion, duration = launch_motion(case, vehicle_body)
    # the launch acceleration's d'Alembert load: in the static state for a constant
    # acceleration, quasi-static along a(t) for the thrust-driven run (launch_problem's inertia)
    load = case.motion.inertia_load
    inertia = float(motion.a) if load and case.motion.profile == "constant_acceleration" else 0.0
    veh = memo(
        "vehicle_modal",
        _VEHICLE_MODAL_KEYS,
        lambda: _vehicle_modal(case, vehicle_body, scenario, inertia),
        _hashable(scenario),
        inertia,
    )
    lau = None
    if launcher_body is not None:
        lau = memo(
            "launcher_modal", _LAUNCHER_MODAL_KEYS, lambda: _launcher_modal(case, launcher_body)
        )
    # the last sample at or before the front wheels reach the launcher's end (none leaves it)
    n_steps = max(1, math.floor(duration / solver.time_step + 1e-9))
    with case_keys(_SOLVER_KEYS):
        rails = launch_rails(case)
        problem = lc.launch_problem(
            veh,
            lau,
            motion,
            rails if sample_rails else None,
            time_step=solver.time_step,
            n_steps=n_steps,
            inertia=load,
        )
    _check_accuracy(case, problem)
    return problem, duration


def _hashable(scenario):
    return scenario if scenario is None or isinstance(scenario, str) else tuple(scenario)


def _vehicle_modal(case, vehicle_body, scenario, inertia):
    """The vehicle's modal model on the contacts of the case (or ``scenario``)."""
    solver = case.solver
    with case_keys(_VEHICLE_KEYS):
        return lc.vehicle_modal(
            vehicle_body,
            case.contact.scenario if scenario is None else scenario,
            n_modes=solver.vehicle_modes,
            max_frequency_hz=solver.vehicle_max_frequency,
            acceleration=inertia,
            **_contact_arguments(case),
        )


def _launcher_modal(case, launcher_body):
    with case_keys(_LAUNCHER_KEYS):
        return lc.launcher_modal(
            launcher_body,
            n_modes=case.solver.launcher_modes,
            max_frequency_hz=case.solver.launcher_max_frequency,
        )


def rebuild_problem(setup, rails):
    """The set-up's VSI problem with other rails (the modal models and motion reused)."""
    p = setup.problem
    with case_keys(_SOLVER_KEYS):
        return lc.launch_problem(
            p.vehicle,
            p.launcher,
            setup.motion,
            rails,
            time_step=p.dt,
            n_steps=p.nt - 1,
            inertia=p.inertia,
        )


def _check_accuracy(case, problem):
    """Refuse a ``solver.time_step`` above the accuracy rule of the case's modes and rails."""
    veh, step = problem.vehicle, case.solver.time_step
    wavelength = shortest_wavelength(case)
    v_top = float(np.max(problem.v))
    accurate = lc.accurate_time_step(veh, problem.launcher, v_top, wavelength)
    if step > accurate * (1.0 + 1e-9):
        rails = (
            "smooth rails" if wavelength is None else f"rail wavelengths down to {wavelength:g} m"
        )
        raise ConfigError(
            f"solver.time_step = {step:g} s is not accepted: expected <= "
            f"{accurate:.3g} s (accuracy rule: {lc.STEPS_PER_PERIOD:g} steps per period of the "
            f"highest retained mode the input reaches and {lc.SAMPLES_PER_WAVELENGTH:g} samples "
            f"per shortest wavelength; {rails} at {v_top:g} m/s, modes up to "
            f"{float(np.max(veh.frequency_hz)):.0f} Hz)"
        )


#: Shortest rail wavelength [m] per rails kind: the measured rails' smoothing cut-off (the
#: default of :func:`rpvuq.excitation.rail_profiles.load_rail_set`) and the random rails' band
#: edge (the default ``omega_max`` of :func:`rpvuq.excitation.unevenness.generate_rail_set`).
_SHORTEST_WAVELENGTH = {"measured": 0.12, "random": 0.25}


def shortest_wavelength(case):
    """The shortest rail wavelength of the case's rails [m] (None for smooth rails)."""
    spec = case.rails
    if spec.kind == "smooth" or not case.sources.track_unevenness.enabled:
        return None
    if spec.kind == "sine":
        return float(spec.wavelength)
    return _SHORTEST_WAVELENGTH[spec.kind]


def _contact_arguments(case):
    """The contact keywords of :func:`~rpvuq.vsi.launch_coupling.vehicle_modal` for a case."""
    c = case.contact
    if c.method == "large_mass":
        return {"method": "large_mass", "mass_ratio": c.mass_ratio}
    upstop = upstop_law(*c.upstop())
    return {"method": "springs", "stiffness": c.stiffness, "dashpot": c.damping, "upstop": upstop}


def solve_launch_problem(case, problem):
    """Solve a case's launch problem with the case's coupling (a
    :class:`~rpvuq.vsi.launch_coupling.LaunchResponse`)."""
    s = case.solver
    with case_keys(_SOLVER_KEYS):
        if s.coupling == "monolithic":
            return lc.solve_monolithic(problem, method=s.monolithic_method)
        return lc.solve_iterative(
            problem,
            tolerance=s.tolerance,
            max_iterations=s.max_iterations,
            relaxation=s.relaxation,
            accelerator=s.accelerator,
            window=None if s.window == 0 else s.window,
        )


def run_launch(case, *, scenario=None) -> "xr.Dataset":
    """Solve a ``launch`` case and return its labelled results (see the module docstring).

    Parameters
    ----------
    case : rpvuq.config.LaunchCase
    scenario : str or sequence of str, optional
        Overrides ``contact.scenario``.

    Raises
    ------
    ConfigError
        Not a launch case, or an inconsistent model/case.
    ConvergenceError
        Iterative coupling that did not converge (its ``history`` holds the residuals).
    """
    return prepare_launch(case, scenario).run()


def _thrust_profile(case, motion, vehicle_body, run_length, start):
    """The thrust-driven profile of the case (the VSI motion itself for ``thrust``). With a
    constant acceleration it only times the clock (ignition to pin break, the burn) and the
    transients: an exit velocity below the least the thrust curve reaches (the scale that just
    breaks the pin already exits faster) takes that least scale."""
    if isinstance(motion, ThrustProfile):
        return motion
    pin = case.sources.initial_transient
    return ThrustProfile.for_exit(
        case.motion.exit_velocity,
        run_length,
        x0=start,
        mass=vehicle_body.total_mass(),
        pin_strength=pin.pin_strength,
        static_friction=pin.static_friction,
        least=True,
    )


def _vsi_run(setup, rails, level):
    """(problem, response) of the set-up's VSI run, for other rails or a level on them."""
    case = setup.case
    if rails is None and level == 1.0:  # the case's rails: solved once, reused by every run
        if "vsi" not in setup.kernel_results:
            setup.kernel_results["vsi"] = solve_launch_problem(case, setup.problem)
        return setup.problem, setup.kernel_results["vsi"]
    if not case.sources.track_unevenness.enabled:
        raise ConfigError("rails: the case's track_unevenness source is off")
    base = launch_rails(case) if rails is None else rails
    problem = rebuild_problem(setup, scaled_rails(base, level))
    return problem, solve_launch_problem(case, problem)


def prepare_launch(case, scenario=None, *, reuse=None) -> "LaunchSetup":
    """Build a :class:`~rpvuq.study.launch_setup.LaunchSetup` for a launch case: bodies, the VSI
    problem, motion, thrust profile and clock, and the other sources
    (:func:`~rpvuq.study.launch_setup.prepare_sources`); ``scenario`` overrides the case's.
    ``setup.run()`` then gives the Dataset; ``setup.timings`` the seconds per stage.

    ``reuse``: a set-up of another case (e.g. a variant of this one): each stage whose inputs
    are equal in both is taken from it (:class:`~rpvuq.study.launch_setup.StageMemo`: the
    bodies by ``models.*``; the vehicle's modal model by its body, ``contact.*``, the scenario,
    ``solver.vehicle_*`` and the inertia load; the launcher's by its body and
    ``solver.launcher_*``; the transient and free RPV mode sets by their bodies and the mode
    cut-off), the rest built again: an exit velocity, pin strength, release or exhaust
    parameter rebuilds the motion, thrust profile, clock, problem and source histories and
    reuses every eigen-solution. The set-up equals ``prepare_launch(case, scenario)`` bit for
    bit; ``setup.reused`` names the stages taken."""
    tick = time.perf_counter()
    timings = {}

    def stage(name):
        nonlocal tick
        now = time.perf_counter()
        timings[name] = now - tick
        tick = now
        _log.info("%s: set-up stage %s done (%.1f s)", case.name, name, timings[name])

    from rpvuq.study.launch_setup import LaunchSetup, prepare_sources

    require_launch_case(case)
    memo = StageMemo(case, reuse)
    names = case.sources.names
    vehicle_body, launcher_body = launch_bodies(case, memo=memo)
    stage("bodies")
    motion, vsi_duration, run_length, start = launch_motion_and_run(case, vehicle_body)
    problem = None
    if any(s in names for s in VSI_SOURCES):
        problem, _ = launch_problem_of_case(
            case, scenario, bodies=(vehicle_body, launcher_body), memo=memo
        )
    stage("vsi_problem")
    profile = _thrust_profile(case, motion, vehicle_body, run_length, start)
    stage("thrust_profile")
    thrust_driven = isinstance(motion, ThrustProfile)
    clock = _case_clock(case, motion, profile, vsi_duration)
    t_contact = clock.brake_contact
    if thrust_driven:
        v_c, a_c = float(motion.velocity(t_contact)), float(motion.acceleration(t_contact))
    else:
        v_c, a_c = float(case.motion.exit_velocity), float(motion.a)
    setup = LaunchSetup(
        case=case,
        scenario=scenario,
        vehicle_body=vehicle_body,
        launcher_body=launcher_body,
        problem=problem,
        motion=motion,
        thrust_profile=profile,
        clock=clock,
        locations=tuple(s for s in SENSORS if s in vehicle_body.points),
        vsi_duration=float(vsi_duration),
        contact_velocity=v_c,
        contact_acceleration=a_c,
        timings=timings,
    )
    setup.vsi = functools.partial(_vsi_run, setup)
    free_body = None
    if "release" in names:
        free_body = memo(
            "free_body",
            FREE_BODY_KEYS,
            lambda: _damped(_load(case, "free_rpv"), case.models.vehicle_damping_ratio),
        )
    setup = prepare_sources(setup, free_body, stage, memo)
    setup.stages = memo.stages
    setup.reused = tuple(memo.reused)
    return setup


#: Most modes per body ``launch_modes`` reports (as the case's ``solver.*_modes``).
_MAX_MODES = 500


def launch_modes(case, n_modes: int | None = None) -> "xr.Dataset":
    """Natural frequencies of the case's bodies: the vehicle on its contacts (scenario of the
    case: on the contact springs, or, with ``contact.method = "large_mass"``, the modes of the
    large-mass basis other than those the large masses add, i.e. the vehicle held at the
    scenario's wheels), the vehicle on rigid rails (all wheels held: the configuration of the
    study's 3.58, 6.00, 6.85, 7.05, 9.26 Hz) and the launcher.

    Parameters
    ----------
    case : rpvuq.config.LaunchCase
    n_modes : int, optional
        Modes per body (default 10), in [1, 500].

    Returns
    -------
    xarray.Dataset
        ``frequency_hz(body, mode)`` [Hz] (NaN past a body's last mode) and
        ``target_frequency_hz(body, mode)`` where the model states targets.
    """
    import xarray as xr

    from rpvuq.study.launch_dataset import variable

    require_launch_case(case)
    n = 10 if n_modes is None else n_modes
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= _MAX_MODES:
        raise ConfigError(f"n_modes = {n_modes!r}: expected an integer in [1, {_MAX_MODES}]")
    vehicle = _load(case, "vehicle")
    with case_keys(_VEHICLE_KEYS):
        veh = lc.vehicle_modal(
            vehicle, case.contact.scenario, n_modes=n, **_contact_arguments(case)
        )
    on_contact = veh.frequency_hz if veh.large_mode is None else veh.frequency_hz[~veh.large_mode]
    rows = {
        "vehicle_on_contact": (on_contact, np.zeros(0)),
        "vehicle_on_rigid_rails": (
            vehicle.modes(n_modes=n).frequency_hz,
            vehicle.target_frequency_hz,
        ),
    }
    if case.models.launcher != "rigid":
        launcher = _load(case, "launcher")
        rows["launcher"] = (launcher.modes(n_modes=n).frequency_hz, launcher.target_frequency_hz)
    freq = np.full((len(rows), n), np.nan)
    target = np.full((len(rows), n), np.nan)
    for i, (f, t) in enumerate(rows.values()):
        freq[i, : min(n, len(f))] = f[:n]
        target[i, : min(n, len(t))] = t[:n]
    return xr.Dataset(
        {
            "frequency_hz": variable(("body", "mode"), freq, "Hz", "natural frequency"),
            "target_frequency_hz": variable(
                ("body", "mode"), target, "Hz", "target frequency of the model (NaN: none)"
            ),
        },
        coords={
            "body": ("body", np.array(list(rows)), {"long_name": "body and its support"}),
            "mode": ("mode", np.arange(1, n + 1), {"units": "1", "long_name": "mode number"}),
        },
        attrs={"case_name": case.name, "case_kind": case.kind},
    )


register_study(LaunchCase.KIND, run=run_launch, modes=launch_modes, check=check_launch)
