"""The ``launch`` case: the RPV+shuttle launched along the flexible launcher.

See :class:`LaunchCase` for the keys, defaults and accepted ranges. The vocabularies (scenario
names, contact methods, accelerators, wheel and source names, the launcher length) are the
kernels' own, imported from them. What needs the models (the wheel span, hence the run length and
the duration; the time-step accuracy and stability rules) is checked by the study layer,
:mod:`rpvuq.study.launch`, which names the case keys too.
"""

import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

from rpvuq.config.cases import Case, CaseInfo, case_file, read_top_level, register_case_kind
from rpvuq.config.launch_sources import (
    LAUNCH_SOURCES,
    AnalysisSpec,
    LaunchSourcesSpec,
    read_analysis,
    read_sources,
)
from rpvuq.config.rules import (
    MAX_ITERATIONS,
    MAX_TIME_STEPS,
    MAX_WORKING_BYTES,
    REQUIRED,
    Bool,
    Choice,
    Deferred,
    Integer,
    Real,
    Text,
    bad_type,
    out_of_range,
    read_table,
    required_table,
)
from rpvuq.constants import (
    ACCELERATORS,
    BUNDLED_MODELS,
    CONTACT_METHODS,
    DEFAULT_MASS_RATIO,
    DEFAULT_UPSTOP_CLEARANCE,
    LAUNCHER_LENGTH,
    MASS_RATIO_RANGE,
    MAX_RAIL_UNEVENNESS,
    SCENARIOS,
    UPSTOP_CLEARANCE_RANGE,
    UPSTOP_PRELOAD_RANGE,
    WHEELS,
)
from rpvuq.errors import ConfigError
from rpvuq.errors import show_value as _show

__all__ = [
    "LAUNCHER_LENGTH",
    "LAUNCH_CONTACT_METHODS",
    "LAUNCH_DEFAULT_MASS_RATIO",
    "LAUNCH_MASS_RATIO_RANGE",
    "LAUNCH_MAX_TIME_STEP",
    "LAUNCH_SCENARIOS",
    "LAUNCH_SOURCES",
    "RAIL_PSDS",
    "RAIL_UNEVENNESS_KINDS",
    "AnalysisSpec",
    "LaunchCase",
    "LaunchContactSpec",
    "LaunchModelsSpec",
    "LaunchMotionSpec",
    "LaunchRailsSpec",
    "LaunchSolverSpec",
    "LaunchSourcesSpec",
]

#: Contact scenarios accepted by ``contact.scenario`` (a list of wheel names is accepted too).
LAUNCH_SCENARIOS = SCENARIOS
#: Contact formulations accepted by ``contact.method``.
LAUNCH_CONTACT_METHODS = CONTACT_METHODS
#: Accepted ``contact.mass_ratio`` and its default.
LAUNCH_MASS_RATIO_RANGE = MASS_RATIO_RANGE
LAUNCH_DEFAULT_MASS_RATIO = DEFAULT_MASS_RATIO
#: Rail unevenness kinds accepted by ``rails.kind``.
RAIL_UNEVENNESS_KINDS = ("measured", "random", "smooth", "sine")
#: PSD families accepted by ``rails.psd`` (random rails).
RAIL_PSDS = ("fra", "german", "iso8608")
#: Largest accepted ``solver.time_step`` [s]: the coupled step is unstable from about 2 ms on
#: the bundled bodies (the run also checks stability and an accuracy rule on the case's modes
#: and rails, :func:`rpvuq.vsi.launch_coupling.check_time_step` / ``accurate_time_step``).
LAUNCH_MAX_TIME_STEP = 2.0e-3
_LAUNCH_ROW_ARRAYS = 3  # launcher shape rows psi, psi_x, psi_xx per (wheel, sample, mode)
_LAUNCH_HISTORY_ARRAYS = 12  # (modes, nt) histories alive at once, per body (measured ~10)


@dataclass(frozen=True)
class LaunchModelsSpec:
    """The ``[models]`` table.

    Attributes
    ----------
    vehicle : str
        Bundled model name (``"rpv_shuttle"``, default) or a model TOML path (relative to the case
        file, stored absolute).
    launcher : str
        Bundled name (``"launcher"``, default), a path, or ``"rigid"`` (no launcher flexibility:
        no launcher feedback).
    free_rpv : str
        The RPV after release (bundled ``"free_rpv"``, default, or a model file): its nodes are
        the vehicle's first nodes (used by the ``release`` source only).
    vehicle_damping_ratio : float or None
        Modal damping ratio of every mode of the vehicle [-], in [0, 0.5]: the RPV+shuttle on
        its contacts, free along x and on its rails (VSI, transients, engine, exhaust) and the
        free RPV after release. None (default): the model's own (0.04 in every bundled model).
    launcher_damping_ratio : float or None
        The same for the launcher's modes (None: the model's own, 0.04 bundled).
    vehicle_parameters, launcher_parameters, free_rpv_parameters : tuple or None
        ``((name, value), ...)`` sorted by name: values [-] (> 0, at most 1e3) of the model's
        declared ``[parameters]`` (factors on its nominal stiffnesses and masses) instead of
        the file's, passed to :func:`rpvuq.models.load_model` (which checks the names); in a
        case file the table ``[models.vehicle_parameters]`` (``arm_vertical = 1.1``), in a
        sensitivity input the key ``models.vehicle_parameters.arm_vertical``. None: the file's.
    """

    vehicle: str
    launcher: str
    free_rpv: str = "free_rpv"
    vehicle_damping_ratio: float | None = None
    launcher_damping_ratio: float | None = None
    vehicle_parameters: tuple | None = None
    launcher_parameters: tuple | None = None
    free_rpv_parameters: tuple | None = None

    def parameters(self, model: str) -> dict[str, float] | None:
        """The parameter overrides of ``model`` (``"vehicle"``, ``"launcher"`` or
        ``"free_rpv"``) as a mapping, None without any."""
        values = getattr(self, f"{model}_parameters")
        return None if values is None else dict(values)


@dataclass(frozen=True)
class LaunchMotionSpec:
    """The ``[motion]`` table.

    Attributes
    ----------
    profile : str
        ``"constant_acceleration"`` (default: from rest, a = v_exit² / (2 run)) or ``"thrust"``
        (:class:`rpvuq.excitation.thrust.ThrustProfile.for_exit`: bundled thrust curve, held until
        the shear pin breaks; t = 0 at ignition).
    exit_velocity : float
        Velocity when the front wheels reach the launcher's end [m/s], in [1, 200]; default 40.
    run_length : float or None
        Distance the vehicle travels [m], in (0, 16]; default (None): 16 m less the vehicle's
        wheel span (the rear wheels start at x = 0, the front wheels end at x = 16 m), which is
        also the largest run the launch accepts (checked with the vehicle model, naming
        ``motion.run_length``: no wheel may leave the launcher).
    inertia_load : bool
        Include the d'Alembert load ``−M r_x a`` of the launch acceleration (reacted at the
        thrust point below the centre of gravity: load transfer from the front to the rear
        wheels) in every wheel load, the launcher's moving loads and the contact states;
        default false. constant_acceleration: in the static state (a is constant from t = 0);
        thrust: quasi-statically, following a(t) (the static state follows the acceleration;
        the accelerations exclude it, the initial transient source has the dynamic response).
    """

    profile: str
    exit_velocity: float
    run_length: float | None
    inertia_load: bool = False


@dataclass(frozen=True)
class LaunchContactSpec:
    """The ``[contact]`` table.

    Attributes
    ----------
    scenario : str or tuple of str
        A name of :data:`LAUNCH_SCENARIOS` (default ``"running_only"``) or a list of wheel names
        (bilateral contacts at those wheels).
    stiffness : float or None
        springs: contact spring per wheel [N/m], in [1e4, 1e10]; default 5e7 (steel wheel on a
        steel rail, Hertzian line/point contact linearised at the static load: 1e7–1e8 N/m).
        None with ``method = "large_mass"``.
    damping : float or None
        springs: contact dashpot per wheel [N s/m], >= 0; default 0 (the 4 % modal damping of
        the vehicle-on-contact modes stands for contact damping). None with ``large_mass``.
    method : str
        ``"springs"`` (default: contact springs and dashpots) or ``"large_mass"`` (rigid
        bilateral contact by the large-mass method of the source study; not with the
        ``unilateral`` scenario). See :mod:`rpvuq.vsi.launch_coupling`.
    mass_ratio : float or None
        large_mass: the large mass per carrying wheel over the vehicle's mass, in [1e3, 1e7];
        default 1e6 (errors about 1/mass_ratio). None with ``springs``.
    upstop_clearance : float or None
        springs: the up-stop wheels' clearance [m], in [0, 0.01]: an up-stop (a roller under
        the bottom rail's head) touches only once the shuttle has lifted that far, and then
        pushes only (:class:`rpvuq.vsi.scenarios.UpstopLaw`), in every scenario that carries
        up-stop wheels. None (not given): 0.5 mm without a preload, 0 with one
        (:meth:`upstop`): more than the largest narrowing of the top-to-bottom rail gap of the
        bundled rails (0.21 mm), so the up-stops do not squeeze the wheels there. None with
        ``large_mass`` (its up-stops are rigid, bilateral).
    upstop_preload : float or None
        springs: preload of a spring-loaded up-stop [N], in [0, 1e5], default 0; it is pressed
        against its rail with this force in the unloaded geometry (no clearance then: a
        clearance and a preload together are refused).
    upstop_stiffness : float or None
        springs: the up-stop's contact stiffness [N/m], in [1e4, 1e10]; None (not given):
        ``stiffness`` (a rigid roller on steel); a spring-loaded up-stop's spring rate.
    """

    scenario: str | tuple[str, ...]
    stiffness: float | None
    damping: float | None
    method: str = "springs"
    mass_ratio: float | None = None
    upstop_clearance: float | None = None
    upstop_preload: float | None = None
    upstop_stiffness: float | None = None

    def upstop(self) -> tuple[float, float, float] | None:
        """The up-stops' (clearance [m], preload [N], stiffness [N/m]) with the defaults
        filled in; None with ``large_mass``."""
        if self.method != "springs":
            return None
        preload = self.upstop_preload or 0.0
        clearance = self.upstop_clearance
        if clearance is None:
            clearance = 0.0 if preload > 0.0 else DEFAULT_UPSTOP_CLEARANCE
        stiffness = self.stiffness if self.upstop_stiffness is None else self.upstop_stiffness
        return clearance, preload, stiffness


@dataclass(frozen=True)
class LaunchRailsSpec:
    """The ``[rails]`` table: unevenness of the six rails.

    Attributes
    ----------
    kind : str
        ``"measured"`` (default: the bundled set in ``data/rails/``, or ``file``), ``"random"``
        (one realisation of a PSD), ``"smooth"`` (perfectly even rails) or ``"sine"`` (synthetic:
        ``amplitude`` sin(2π x / ``wavelength`` + φ_rail), φ the rail's index in RAILS times 1 rad,
        or the same on both sides with ``mirror``).
    file : Path or None
        measured only: a rail CSV (``data/rails/`` format), relative to the case file.
    psd : str or None
        random only: ``"fra"`` (class 1–6), ``"german"`` (``psd_class`` "low" | "high") or
        ``"iso8608"`` (``psd_class`` "A".."H"). Default "fra".
    psd_class : int or str or None
        random only: the PSD class (default 6 for fra, "low" for german, "A" for iso8608).
    seed : int or None
        random only: the generator seed, >= 0 (default 0).
    scale : float or None
        random only: factor on the class PSD, in (0, 100] (default 1; a machined launcher rail is
        far smoother than railway track: the bundled set is FRA class 6 × 0.012–0.035).
    coherence_alpha : float or None
        random only: α of the coherency exp(−α Ω d) between rails, in [0, 100] (default 0.5; the
        bundled set used 1.5).
    amplitude, wavelength : float or None
        sine only: [m] (default 1e-3, 1.3).
    mirror : bool
        sine only: starboard rails equal to the port rails (default false).
    """

    kind: str
    file: Path | None = None
    psd: str | None = None
    psd_class: int | str | None = None
    seed: int | None = None
    scale: float | None = None
    coherence_alpha: float | None = None
    amplitude: float | None = None
    wavelength: float | None = None
    mirror: bool = False


@dataclass(frozen=True)
class LaunchSolverSpec:
    """The ``[solver]`` table.

    Attributes
    ----------
    time_step : float
        [s], in (0, 0.002]. Required. The run also refuses (naming ``solver.time_step``) a step
        whose coupled step is unstable (spectral radius of the frozen one-step map above 1) or
        that breaks the accuracy rule ``min(0.1 / f_acc, λ_min / (6 v_exit))`` (see
        :func:`rpvuq.vsi.launch_coupling.accurate_time_step`).
    vehicle_modes, launcher_modes : int or None
        Modes kept per body, in [1, 500]; default: all below the cut-off (60 / 40 at most).
    vehicle_max_frequency, launcher_max_frequency : float or None
        Cut-off frequency per body [Hz], > 0; default 500 / 200 Hz when the mode count is not
        given either.
    coupling : str
        ``"iterative"`` (default) or ``"monolithic"``.
    tolerance : float
        iterative: relative change of the wheel-load histories (against their dynamic part) at
        convergence, in (0, 1); default 1e-3.
    max_iterations : int
        iterative: launcher passes at most per window, in [1, 10000]; default 50.
    relaxation : float
        iterative: initial (or, for "constant", fixed) relaxation factor in (0, 1]; default 1.
    accelerator : str
        iterative: ``"iqn_ils"`` (default), ``"aitken"`` or ``"constant"``.
    window : float
        iterative: length of the coupling windows [s], >= 0; 0 iterates whole histories (the
        source study's scheme: it converges on the bundled models, in 12-16 IQN-ILS iterations,
        but stalls for a heavy vehicle on a soft launcher: experiments/launch/README.md, limits
        of the iteration); default 0.02.
    monolithic_method : str
        monolithic: ``"exact"`` (default) or ``"newmark"``.
    """

    time_step: float
    vehicle_modes: int | None
    launcher_modes: int | None
    vehicle_max_frequency: float | None
    launcher_max_frequency: float | None
    coupling: str
    tolerance: float
    max_iterations: int
    relaxation: float
    accelerator: str
    window: float
    monolithic_method: str


_LAUNCH_MODEL_NAME = Text(re.compile(r".+"), "a bundled model name or a model file path")
_LAUNCH_MOTION_RULES = {
    "profile": (Choice(("constant_acceleration", "thrust")), "constant_acceleration"),
    "exit_velocity": (Real(1.0, 200.0, unit="m/s"), 40.0),
    "run_length": (Real(0.0, LAUNCHER_LENGTH, lo_open=True, unit="m"), None),
    "inertia_load": (Bool(), False),
}
_LAUNCH_CONTACT_RULES = {
    "method": (Choice(LAUNCH_CONTACT_METHODS), "springs"),
    "stiffness": (Real(1e4, 1e10, unit="N/m"), 5.0e7),
    "damping": (Real(0.0, 1e8, unit="N s/m"), 0.0),
    "mass_ratio": (Real(*LAUNCH_MASS_RATIO_RANGE), LAUNCH_DEFAULT_MASS_RATIO),
    "upstop_clearance": (Real(*UPSTOP_CLEARANCE_RANGE, unit="m"), None),
    "upstop_preload": (Real(*UPSTOP_PRELOAD_RANGE, unit="N"), 0.0),
    "upstop_stiffness": (Real(1e4, 1e10, unit="N/m"), None),
}
#: The [contact] keys each method uses (besides scenario and method).
_LAUNCH_CONTACT_KEYS = {
    "springs": ("stiffness", "damping", "upstop_clearance", "upstop_preload", "upstop_stiffness"),
    "large_mass": ("mass_ratio",),
}
_LAUNCH_ITERATIVE_KEYS = ("tolerance", "max_iterations", "relaxation", "accelerator", "window")
_BUNDLED_BODIES = BUNDLED_MODELS
#: Modal damping ratios a case accepts (physical structures: a few per cent; 0.5 is far past
#: any of them and well inside the modal models' [0, 1)).
_DAMPING_RATIO = Real(0.0, 0.5)
#: A model parameter's value (a factor on a nominal value; load_model accepts any > 0, a case
#: at most 1e3: the bundled calibrations' bounds reach 100).
_MODEL_PARAMETER = Real(0.0, 1e3, lo_open=True)
_PARAMETER_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,63}")


def _read_launch_models(data: Any, base_dir: Path, info: CaseInfo) -> LaunchModelsSpec:
    rules = {
        "vehicle": (_LAUNCH_MODEL_NAME, "rpv_shuttle"),
        "launcher": (_LAUNCH_MODEL_NAME, "launcher"),
        "free_rpv": (_LAUNCH_MODEL_NAME, "free_rpv"),
        "vehicle_damping_ratio": (_DAMPING_RATIO, None),
        "launcher_damping_ratio": (_DAMPING_RATIO, None),
        **{f"{key}_parameters": (Deferred(), None) for key in ("vehicle", "launcher", "free_rpv")},
    }
    values = read_table({} if data is None else data, "models", rules)
    for key in ("vehicle", "launcher", "free_rpv"):
        name = f"{key}_parameters"
        values[name] = _read_model_parameters(values[name], f"models.{name}")
    for key in ("vehicle", "launcher", "free_rpv"):
        value = values[key]
        if value in _BUNDLED_BODIES or (key == "launcher" and value == "rigid"):
            continue
        bundled = ", ".join(_BUNDLED_BODIES) + (", rigid" if key == "launcher" else "")
        hint = f"; accepted: a bundled model ({bundled}) or a model file"
        path = case_file(value, base_dir, f"models.{key}", info, hint=hint)
        values[key] = str(path)
    return LaunchModelsSpec(**values)


def _read_model_parameters(data: Any, path: str) -> tuple | None:
    """``((name, value), ...)`` sorted by name of a ``[models.*_parameters]`` table (None: no
    table)."""
    if data is None:
        return None
    if not isinstance(data, Mapping):
        raise bad_type(path, data, f"a table [{path}] of parameter names and values")
    out = []
    for name, value in data.items():
        if not isinstance(name, str) or not _PARAMETER_NAME.fullmatch(name):
            raise ConfigError(
                f"{path}: {name!r} is not a parameter name (letters, digits, _; as declared in "
                "the model file's [parameters])"
            )
        out.append((name, _MODEL_PARAMETER.check(value, f"{path}.{name}")))
    return tuple(sorted(out))


def _read_launch_contact(data: Any) -> LaunchContactSpec:
    data = {} if data is None else data
    if not isinstance(data, Mapping):
        raise bad_type("contact", data, "a table [contact]")
    rest = {key: value for key, value in data.items() if key != "scenario"}
    values = read_table(rest, "contact", {**_LAUNCH_CONTACT_RULES, "scenario": (Deferred(), None)})
    values.pop("scenario", None)
    spec = data.get("scenario", "running_only")
    if isinstance(spec, str):
        scenario = Choice(LAUNCH_SCENARIOS).check(spec, "contact.scenario")
    elif isinstance(spec, list | tuple):
        if not spec:
            raise ConfigError("contact.scenario = []: expected at least one wheel name")
        for index, wheel in enumerate(spec):
            Choice(WHEELS).check(wheel, f"contact.scenario[{index}]")
        if len(set(spec)) != len(spec):
            raise ConfigError(f"contact.scenario = {_show(spec)}: a wheel is named twice")
        scenario = tuple(spec)
    else:
        raise bad_type(
            "contact.scenario", spec, f"one of {', '.join(LAUNCH_SCENARIOS)} or a list of wheels"
        )
    method = values["method"]
    for key, keys in _LAUNCH_CONTACT_KEYS.items():
        if key == method:
            continue
        for name in keys:
            if name in data:
                raise ConfigError(
                    f"contact.{name} = {_show(data[name])}: not used by method = {method!r}; "
                    "remove it"
                )
            values[name] = None
    if method == "springs":
        _check_upstop(values)
    if method == "large_mass" and scenario == "unilateral":
        raise ConfigError(
            "contact.method = 'large_mass' is not accepted with contact.scenario = "
            "'unilateral': expected 'springs' (the large masses impose the rail motion, a "
            "bilateral contact)"
        )
    return LaunchContactSpec(scenario=scenario, **values)


def _check_upstop(values):
    """A clearance together with a preload is refused (the defaults are filled in by
    :meth:`LaunchContactSpec.upstop`, so that a case variant changing one key keeps them)."""
    clearance, preload = values["upstop_clearance"], values["upstop_preload"]
    if clearance is not None and clearance > 0.0 and preload > 0.0:
        raise ConfigError(
            f"contact.upstop_clearance = {clearance:g} with contact.upstop_preload = "
            f"{preload:g} is not accepted: a spring-loaded up-stop is pressed against its rail "
            "(clearance 0), a rigid one has a clearance and no preload; expected one of them 0"
        )


_RAIL_KIND_KEYS = {
    "measured": {"file": (_LAUNCH_MODEL_NAME, None)},
    "random": {
        "psd": (Choice(RAIL_PSDS), "fra"),
        "psd_class": (Deferred(), None),
        "seed": (Integer(0, 2**63 - 1), 0),
        "scale": (Real(0.0, 100.0, lo_open=True), 1.0),
        "coherence_alpha": (Real(0.0, 100.0), 0.5),
    },
    "smooth": {},
    "sine": {
        "amplitude": (Real(0.0, MAX_RAIL_UNEVENNESS, unit="m"), 1e-3),
        "wavelength": (Real(0.01, 100.0, unit="m"), 1.3),
        "mirror": (Bool(), False),
    },
}
_PSD_CLASSES = {
    "fra": (1, 2, 3, 4, 5, 6),
    "german": ("low", "high"),
    "iso8608": tuple("ABCDEFGH"),
}
_PSD_DEFAULT_CLASS = {"fra": 6, "german": "low", "iso8608": "A"}


def _read_launch_rails(data: Any, base_dir: Path, info: CaseInfo) -> LaunchRailsSpec:
    data = {"kind": "measured"} if data is None else data
    if not isinstance(data, Mapping):
        raise bad_type("rails", data, "a table [rails]")
    kind = Choice(RAIL_UNEVENNESS_KINDS).check(data.get("kind", "measured"), "rails.kind")
    rules = {"kind": (Choice(RAIL_UNEVENNESS_KINDS), "measured"), **_RAIL_KIND_KEYS[kind]}
    values = read_table(data, "rails", rules, where=f"for kind = {kind!r}")
    if kind == "measured" and values["file"] is not None:
        values["file"] = case_file(values["file"], base_dir, "rails.file", info)
    if kind == "random":
        psd = values["psd"]
        accepted = _PSD_CLASSES[psd]
        cls = data.get("psd_class", _PSD_DEFAULT_CLASS[psd])
        if isinstance(cls, bool) or cls not in accepted:
            raise ConfigError(
                f"rails.psd_class = {_show(cls)} is not accepted for psd = {psd!r}: expected one "
                f"of {', '.join(map(repr, accepted))}"
            )
        values["psd_class"] = cls
    return LaunchRailsSpec(**values)


def _read_launch_solver(data: Any) -> LaunchSolverSpec:
    rules = {
        "time_step": (Real(0.0, LAUNCH_MAX_TIME_STEP, lo_open=True, unit="s"), REQUIRED),
        "vehicle_modes": (Integer(1, 500), None),
        "launcher_modes": (Integer(1, 500), None),
        "vehicle_max_frequency": (Real(0.0, 5000.0, lo_open=True, unit="Hz"), None),
        "launcher_max_frequency": (Real(0.0, 5000.0, lo_open=True, unit="Hz"), None),
        "coupling": (Choice(("iterative", "monolithic")), "iterative"),
        "tolerance": (Real(0.0, 1.0, lo_open=True, hi_open=True), 1e-3),
        "max_iterations": (Integer(1, MAX_ITERATIONS), 50),
        "relaxation": (Real(0.0, 1.0, lo_open=True), 1.0),
        "accelerator": (Choice(ACCELERATORS), "iqn_ils"),
        "window": (Real(0.0, unit="s"), 0.02),
        "monolithic_method": (Choice(("exact", "newmark")), "exact"),
    }
    values = read_table(data, "solver", rules)
    coupling = values["coupling"]
    wrong = _LAUNCH_ITERATIVE_KEYS if coupling == "monolithic" else ("monolithic_method",)
    for key in wrong:
        if key in data:
            raise ConfigError(
                f"solver.{key} = {_show(data[key])}: not used by coupling = {coupling!r}; remove it"
            )
    return LaunchSolverSpec(**values)


@register_case_kind
@dataclass(frozen=True)
class LaunchCase(Case):
    """A ``launch`` case: the RPV+shuttle launched along the flexible launcher.

    Keys, defaults and accepted ranges (details on each table's class)::

        [case]     kind = "launch", name (letters, digits, _ - .)
        [models]   vehicle = "rpv_shuttle" | model file; launcher = "launcher" | model file |
                   "rigid"; vehicle_damping_ratio, launcher_damping_ratio in [0, 0.5] = the
                   model's own (0.04 bundled); [models.vehicle_parameters] (and
                   launcher_, free_rpv_): model parameters in (0, 1e3] = the file's
        [motion]   profile = "constant_acceleration" | "thrust"; exit_velocity in [1, 200] [m/s]
                   = 40; run_length in (0, 16 - wheel span] [m] = 16 - wheel span;
                   inertia_load = false
        [contact]  scenario = "running_only" | "running_and_upstop" | "all_wheels" |
                   "unilateral" | [wheel names]; method = "springs" | "large_mass";
                   springs: stiffness in [1e4, 1e10] [N/m] = 5e7, damping in [0, 1e8] [N s/m] = 0,
                   upstop_clearance in [0, 0.01] [m] = 5e-4 (0 with a preload),
                   upstop_preload in [0, 1e5] [N] = 0, upstop_stiffness in [1e4, 1e10] [N/m] =
                   stiffness; large_mass (not unilateral): mass_ratio in [1e3, 1e7] = 1e6
        [rails]    kind = "measured" (file = bundled) | "random" (psd = "fra" | "german" |
                   "iso8608", psd_class, seed = 0) | "smooth" | "sine" (amplitude = 1e-3 m,
                   wavelength = 1.3 m, mirror = false)
        [sources]  track_unevenness = true, launcher_feedback = true, initial_transient,
                   release, engine, rocket_exhaust = false; or [sources.<name>] tables with
                   enabled and the source's parameters (:mod:`rpvuq.config.launch_sources`)
        [analysis] band_hz = 500 [Hz] (0-500 Hz, every source), max_frequency_hz = 2 band_hz,
                   peak_method = "der_kiureghian", srs_q = 10, srs_low_hz = 5 [Hz],
                   qualification_srs = CSV file (optional); psd_window = 0.2 [s] (or the
                   clock, if shorter; >= 10 / band_hz), psd_overlap in [0, 0.9] = 0.5,
                   qualification_psd = CSV file (optional)
        [solver]   time_step in (0, 0.002] [s] (required); vehicle_modes, launcher_modes in
                   [1, 500] or vehicle_max_frequency, launcher_max_frequency in (0, 5000] [Hz]
                   (default 500 / 200 Hz, at most 60 / 40 modes); coupling = "iterative" |
                   "monolithic"; iterative: tolerance = 1e-3, max_iterations = 50,
                   relaxation = 1, accelerator = "iqn_ils" | "aitken" | "constant",
                   window = 0.02 [s] (0: whole histories); monolithic: monolithic_method =
                   "exact" | "newmark"

    Every table but ``[solver]`` is optional. ``[sources]``: a source that is off is not
    computed (``launcher_feedback = false`` runs the vehicle on rigid rails only).
    """

    KIND: ClassVar[str] = "launch"
    STUDY: ClassVar[str] = "rpvuq.study.launch"
    _TABLES: ClassVar[tuple[str, ...]] = (
        "case",
        "models",
        "motion",
        "contact",
        "rails",
        "sources",
        "solver",
        "analysis",
    )

    case: CaseInfo
    models: LaunchModelsSpec
    motion: LaunchMotionSpec
    contact: LaunchContactSpec
    rails: LaunchRailsSpec
    sources: LaunchSourcesSpec
    solver: LaunchSolverSpec
    analysis: AnalysisSpec
    source_path: Path | None
    base_dir: Path

    @classmethod
    def from_dict(
        cls,
        data: Mapping,
        *,
        base_dir: Path,
        source_path: Path | None = None,
        allow_external_files: bool = False,
    ) -> "LaunchCase":
        """Validate a parsed ``launch`` mapping (see :func:`parse_case`)."""
        info = read_top_level(cls, data, allow_external_files)
        base_dir = Path(base_dir)
        models = _read_launch_models(data.get("models"), base_dir, info)
        motion = LaunchMotionSpec(
            **read_table(data.get("motion", {}), "motion", _LAUNCH_MOTION_RULES)
        )
        contact = _read_launch_contact(data.get("contact"))
        sources = read_sources(data.get("sources"), base_dir, info)
        analysis = read_analysis(data.get("analysis"), base_dir, info)
        if sources.launcher_feedback.enabled and models.launcher == "rigid":
            raise ConfigError(
                "sources.launcher_feedback = true needs a flexible launcher, not "
                "models.launcher = 'rigid'; set launcher_feedback = false"
            )
        if "rails" in data or sources.track_unevenness.enabled:
            rails = _read_launch_rails(data.get("rails"), base_dir, info)
        else:
            rails = LaunchRailsSpec(kind="smooth")
        if not sources.track_unevenness.enabled and rails.kind != "smooth":
            raise ConfigError(
                f"rails.kind = {rails.kind!r}: has no effect with sources.track_unevenness = "
                "false (the rails are then smooth); remove [rails] or set kind = 'smooth'"
            )
        solver = _read_launch_solver(required_table(data, "solver"))
        case = cls(
            case=info,
            models=models,
            motion=motion,
            contact=contact,
            rails=rails,
            sources=sources,
            solver=solver,
            analysis=analysis,
            source_path=source_path,
            base_dir=base_dir,
        )
        # steps guard: about 0.7 s at 40 m/s; a slow exit over 16 m at most 2 * 16 / v
        duration = 2.0 * LAUNCHER_LENGTH / motion.exit_velocity + 0.1
        steps = duration / solver.time_step
        if steps > MAX_TIME_STEPS:
            raise out_of_range(
                "solver.time_step",
                solver.time_step,
                f"a number >= {duration / MAX_TIME_STEPS:.3g} [s] (at most {MAX_TIME_STEPS} steps)",
            )
        m_v = solver.vehicle_modes or 60
        m_l = solver.launcher_modes or 40
        working = 8 * steps * (_LAUNCH_ROW_ARRAYS * 12 * m_l + _LAUNCH_HISTORY_ARRAYS * (m_v + m_l))
        if working > MAX_WORKING_BYTES:
            raise out_of_range(
                "solver.time_step",
                solver.time_step,
                f"a number >= {solver.time_step * working / MAX_WORKING_BYTES:.3g} [s]: with "
                f"{m_v} vehicle and {m_l} launcher modes the run's working arrays would take "
                f"{working / 2**30:.1f} GiB, more than {MAX_WORKING_BYTES / 2**30:.0f} GiB",
            )
        return case

    def to_dict(self) -> dict[str, Any]:
        """The TOML-style mapping of this case (see :func:`case_to_dict`)."""
        solver = {
            key: getattr(self.solver, key)
            for key in (
                "time_step",
                "vehicle_modes",
                "launcher_modes",
                "vehicle_max_frequency",
                "launcher_max_frequency",
                "coupling",
            )
            if getattr(self.solver, key) is not None
        }
        if self.solver.coupling == "iterative":
            solver.update({key: getattr(self.solver, key) for key in _LAUNCH_ITERATIVE_KEYS})
        else:
            solver["monolithic_method"] = self.solver.monolithic_method
        motion = {"profile": self.motion.profile, "exit_velocity": self.motion.exit_velocity}
        if self.motion.run_length is not None:
            motion["run_length"] = self.motion.run_length
        if self.motion.inertia_load:
            motion["inertia_load"] = True
        rails = {"kind": self.rails.kind}
        for key in _RAIL_KIND_KEYS[self.rails.kind]:
            value = getattr(self.rails, key)
            if value is not None:
                rails[key] = str(value) if isinstance(value, Path) else value
        scenario = self.contact.scenario
        return {
            "case": self.case.to_dict(),
            "models": {
                key: dict(value) if key.endswith("_parameters") else value
                for key, value in vars(self.models).items()
                if value is not None
            },
            "motion": motion,
            "contact": {
                "scenario": scenario if isinstance(scenario, str) else list(scenario),
                "method": self.contact.method,
                **{
                    key: getattr(self.contact, key)
                    for key in _LAUNCH_CONTACT_KEYS[self.contact.method]
                    if getattr(self.contact, key) is not None
                },
            },
            "rails": rails,
            "sources": self.sources.to_dict(),
            "solver": solver,
            "analysis": {
                key: str(value) if isinstance(value, Path) else value
                for key, value in vars(self.analysis).items()
                if value is not None
            },
        }

    def summary(self) -> str:
        """One line describing the case."""
        sc = self.contact.scenario
        sc = sc if isinstance(sc, str) else f"{len(sc)} wheels"
        s = self.solver
        coupling = (
            f"iterative ({s.accelerator}, window {s.window:g} s, tol {s.tolerance:g})"
            if s.coupling == "iterative"
            else f"monolithic ({s.monolithic_method})"
        )
        c = self.contact
        contact = (
            f"k = {c.stiffness:g} N/m"
            if c.method == "springs"
            else f"large mass (ratio {c.mass_ratio:g})"
        )
        return (
            f"{self.name}: launch, {Path(self.models.vehicle).stem} on "
            f"{Path(self.models.launcher).stem}, {self.motion.profile} to "
            f"{self.motion.exit_velocity:g} m/s, contact {sc} {contact}, "
            f"rails {self.rails.kind}, sources {', '.join(self.sources.names)}, {coupling}, "
            f"dt = {s.time_step:g} s"
        )
