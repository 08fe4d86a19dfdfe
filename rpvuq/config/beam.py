"""The ``beam_moving_load`` case: vehicles crossing a beam on its supports.

A beam on its supports with one or more vehicles crossing it at a common motion
x_i(t) = position_i + speed t + acceleration t²/2. See :class:`BeamMovingLoadCase` for the table of
keys, defaults and accepted ranges.
"""

import csv
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from rpvuq.config.cases import Case, CaseInfo, case_file, read_top_level, register_case_kind
from rpvuq.config.rules import (
    MAX_ITERATIONS,
    MAX_TIME_STEPS,
    MAX_WORKING_BYTES,
    REQUIRED,
    Bool,
    Choice,
    Integer,
    Real,
    Text,
    bad_type,
    out_of_range,
    read_table,
    required_table,
)
from rpvuq.errors import ConfigError
from rpvuq.errors import show_value as _show
from rpvuq.files import read_text

__all__ = [
    "SUPPORTS",
    "VEHICLE_KINDS",
    "BeamMovingLoadCase",
    "BeamSpec",
    "MotionSpec",
    "ProfileSpec",
    "SolverSpec",
    "VehicleSpec",
    "free_dofs",
]

#: Beam support conditions accepted by ``beam.supports``.
SUPPORTS = ("simply_supported", "clamped", "cantilever")
#: Vehicle kinds accepted by ``vehicles[i].kind``.
VEHICLE_KINDS = ("force", "mass", "sprung_mass")
_ROW_ARRAYS = 8  # shape-row arrays (n_v, nt, n) alive at once in the solvers (measured: 7-8)
_HISTORY_ARRAYS = 6  # (n, nt) histories: displacement, velocity, acceleration and copies
# The Hermite beam stiffness' condition number grows as elements⁴, so past about 1,000 elements
# round-off eats the first mode: its error measured 6e-8 at 500, 6e-7 at 1,000, 2e-5 at 2,000
# elements, and at 4,000 the mode came out at 0 Hz. Larger meshes are refused, not answered.
_MAX_ELEMENTS = 1_000
_DEFAULT_MODES = 10
_STEPS_PER_CROSSING = 10  # fewer steps on the beam cannot resolve the load's passage
_MAX_HEIGHT = 1.0  # m, largest |height| of a profile


def free_dofs(supports: str, elements: int) -> int:
    """Number of free dofs of the planar beam model (uz and ry at each of elements + 1 nodes).

    ``simply_supported`` fixes uz at both ends, ``cantilever`` uz and ry at x = 0,
    ``clamped`` uz and ry at both ends.
    """
    if supports not in SUPPORTS:
        raise ConfigError(
            f"supports = {supports!r}: expected one of {', '.join(map(repr, SUPPORTS))}"
        )
    if isinstance(elements, bool) or not isinstance(elements, int) or elements < 1:
        raise ConfigError(f"elements = {elements!r}: expected an integer >= 1")
    from rpvuq.models.beams import planar_free_dofs  # lazy: keeps `rpvuq check` light

    return planar_free_dofs(supports, elements)


@dataclass(frozen=True)
class BeamSpec:
    """The ``[beam]`` table: a uniform Euler–Bernoulli beam along x from 0 to ``length``.

    Attributes
    ----------
    length : float
        Span [m], > 0. Required.
    flexural_rigidity : float
        EI [N m²], > 0. Required.
    mass_per_length : float
        m [kg/m], > 0. Required.
    damping_ratio : float
        Modal viscous damping ratio of every mode, in [0, 1). Default 0.
    supports : str
        ``"simply_supported"`` (default), ``"clamped"`` (both ends) or ``"cantilever"``
        (clamped at x = 0, free at x = length).
    elements : int
        Number of beam elements, an even integer in [2, 1000] so that a node sits at mid-span
        (beyond 1,000 the first mode is lost in round-off: the stiffness' condition grows as the
        fourth power of the element count).
        Default 20.
    """

    length: float
    flexural_rigidity: float
    mass_per_length: float
    damping_ratio: float
    supports: str
    elements: int

    @property
    def n_free_dofs(self) -> int:
        """Free dofs of the planar beam model (see :func:`free_dofs`)."""
        return free_dofs(self.supports, self.elements)


_BEAM_RULES = {
    "length": (Real(0.0, 1e4, lo_open=True, unit="m"), REQUIRED),
    "flexural_rigidity": (Real(0.0, 1e15, lo_open=True, unit="N m^2"), REQUIRED),
    "mass_per_length": (Real(0.0, 1e6, lo_open=True, unit="kg/m"), REQUIRED),
    "damping_ratio": (Real(0.0, 1.0, hi_open=True), 0.0),
    "supports": (Choice(SUPPORTS), "simply_supported"),
    "elements": (
        Integer(2, _MAX_ELEMENTS, even=True, why="a node at mid-span; more lose the first mode"),
        20,
    ),
}


@dataclass(frozen=True)
class VehicleSpec:
    """One ``[[vehicles]]`` entry; the fields another kind uses are None.

    Attributes
    ----------
    kind : str
        ``"force"`` (a constant moving force), ``"mass"`` (a rigid mass in permanent contact) or
        ``"sprung_mass"`` (sprung mass on a spring and dashpot over an unsprung contact mass).
    position : float
        Initial x of the vehicle [m], any finite number < beam.length; negative values start the
        vehicle before the beam (it enters later). Default 0. A vehicle is on the beam while
        0 <= x <= beam.length.
    force : float or None
        ``force`` only: the force [N], downward positive, any finite number. Required.
    mass : float or None
        ``mass`` only: [kg], > 0. Required.
    sprung_mass, unsprung_mass : float or None
        ``sprung_mass`` only: [kg], sprung_mass > 0, unsprung_mass >= 0. Required.
    stiffness : float or None
        ``sprung_mass`` only: suspension spring [N/m], > 0. Required.
    damping : float or None
        ``sprung_mass`` only: suspension dashpot [N s/m], >= 0. Required.
    """

    kind: str
    position: float
    force: float | None = None
    mass: float | None = None
    sprung_mass: float | None = None
    unsprung_mass: float | None = None
    stiffness: float | None = None
    damping: float | None = None

    @property
    def total_mass(self) -> float:
        """Mass the vehicle carries [kg]: 0 for a force, mass, or sprung + unsprung mass."""
        if self.kind == "mass":
            return self.mass
        if self.kind == "sprung_mass":
            return self.sprung_mass + self.unsprung_mass
        return 0.0


_POSITIVE_KG = Real(0.0, 1e7, lo_open=True, unit="kg")
_VEHICLE_RULES = {
    "force": {"force": (Real(-1e8, 1e8, unit="N, downward positive"), REQUIRED)},
    "mass": {"mass": (_POSITIVE_KG, REQUIRED)},
    "sprung_mass": {
        "sprung_mass": (_POSITIVE_KG, REQUIRED),
        "unsprung_mass": (Real(0.0, 1e7, unit="kg"), REQUIRED),
        "stiffness": (Real(0.0, 1e12, lo_open=True, unit="N/m"), REQUIRED),
        "damping": (Real(0.0, 1e10, unit="N s/m"), REQUIRED),
    },
}


def _read_vehicle(data: Any, path: str, length: float) -> VehicleSpec:
    if not isinstance(data, Mapping):
        raise bad_type(path, data, "a table")
    kind_rule = Choice(VEHICLE_KINDS)
    if "kind" not in data:
        raise ConfigError(f"{path}.kind: missing required key: expected {kind_rule.describe()}")
    kind = kind_rule.check(data["kind"], f"{path}.kind")
    rules = {
        "kind": (kind_rule, REQUIRED),
        "position": (Real(-1e4, unit="m"), 0.0),
        **_VEHICLE_RULES[kind],
    }
    values = read_table(data, path, rules, where=f"(kind = {kind!r})")
    if values["position"] >= length:
        raise out_of_range(
            f"{path}.position",
            data.get("position", 0.0),
            f"a number < beam.length = {length:g} [m] (the vehicle must meet the beam)",
        )
    return VehicleSpec(**values)


@dataclass(frozen=True)
class MotionSpec:
    """The ``[motion]`` table: every vehicle moves by x_i(t) = position_i + speed t + acc t²/2.

    Attributes
    ----------
    speed : float
        Speed at t = 0 [m/s], >= 0. Required.
    acceleration : float
        Constant acceleration [m/s²], any finite number; default 0. The motion must carry every
        vehicle past the end of the beam: acceleration > -speed² / (2 (length - min position)),
        which for speed = 0 means acceleration > 0.
    """

    speed: float
    acceleration: float

    def time_to_travel(self, distance: float) -> float:
        """Time [s] to travel ``distance`` [m] (>= 0) from t = 0; ``math.inf`` if never."""
        if distance < 0:
            raise ConfigError(f"distance = {distance!r}: expected a number >= 0 [m]")
        v, a = self.speed, self.acceleration
        if distance == 0:
            return 0.0
        if a == 0:
            return distance / v if v > 0 else math.inf
        discriminant = v * v + 2.0 * a * distance
        if discriminant < 0:
            return math.inf
        # the smaller positive root of a t²/2 + v t - distance = 0, in a cancellation-free form
        return 2.0 * distance / (v + math.sqrt(discriminant))


_MOTION_RULES = {
    "speed": (Real(0.0, 1e3, unit="m/s"), REQUIRED),
    "acceleration": (Real(-1e3, 1e3, unit="m/s^2"), 0.0),
}


@dataclass(frozen=True, eq=False)
class ProfileSpec:
    """The ``[profile]`` table: running-surface unevenness read by every vehicle's contact.

    The CSV file (``file``, relative to the case file) has a header line ``x,height`` and one row
    per point; lines starting with ``#`` and blank lines are skipped. x is strictly increasing and
    covers [0, beam.length]; heights are upward positive. All values finite.

    Attributes
    ----------
    path : Path
        The resolved CSV file.
    x : ndarray, shape (n,)
        Abscissae [m], strictly increasing, read-only.
    height : ndarray, shape (n,)
        Unevenness [m], upward positive, read-only.
    """

    path: Path
    x: np.ndarray
    height: np.ndarray

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ProfileSpec):
            return NotImplemented
        return (
            self.path == other.path
            and np.array_equal(self.x, other.x)
            and np.array_equal(self.height, other.height)
        )

    def __hash__(self) -> int:
        return hash((self.path, self.x.tobytes(), self.height.tobytes()))


_FILE_NAME = Text(re.compile(r".+", re.DOTALL), "a non-empty file name relative to the case file")


#: Largest profile CSV accepted [bytes] and longest line [characters].
_MAX_PROFILE_BYTES, _MAX_LINE = 16 * 2**20, 200


def _read_profile(data: Any, base_dir: Path, length: float, info: CaseInfo) -> ProfileSpec:
    values = read_table(data, "profile", {"file": (_FILE_NAME, REQUIRED)})
    path = case_file(values["file"], base_dir, "profile.file", info)
    label = f"profile.file = {_show(values['file'])} ({path})"
    try:
        text = read_text(path, what="profile CSV", max_bytes=_MAX_PROFILE_BYTES)
    except ConfigError as exc:
        raise ConfigError(f"{label}: {str(exc).removeprefix(f'{path}: ')}") from None
    too_long = next((n for n, line in enumerate(text.splitlines(), 1) if len(line) > _MAX_LINE), 0)
    if too_long:
        raise ConfigError(
            f"{label}: line {too_long} is longer than {_MAX_LINE} characters "
            "(expected 'x,height' rows)"
        )
    rows = [
        (number, line)
        for number, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not rows:
        raise ConfigError(f"{label}: empty file, expected a header line 'x,height' and rows")
    header_line, header = rows[0]
    fields = [field.strip() for field in next(csv.reader([header]))]
    if fields != ["x", "height"]:
        raise ConfigError(
            f"{label}: line {header_line}: header {header.strip()!r}, expected 'x,height'"
        )
    x, height = [], []
    for number, line in rows[1:]:
        cells = next(csv.reader([line]))
        if len(cells) != 2:
            raise ConfigError(
                f"{label}: line {number}: {len(cells)} columns, expected 2 (x,height)"
            )
        try:
            point = [float(cell) for cell in cells]
        except ValueError:
            raise ConfigError(
                f"{label}: line {number}: {line.strip()!r} is not two numbers"
            ) from None
        if not all(math.isfinite(value) for value in point):
            raise ConfigError(f"{label}: line {number}: {line.strip()!r}: values must be finite")
        if abs(point[1]) > _MAX_HEIGHT:
            raise ConfigError(
                f"{label}: line {number}: height = {point[1]:g} m is out of range: expected "
                f"|height| <= {_MAX_HEIGHT:g} m"
            )
        if x and point[0] <= x[-1]:
            raise ConfigError(
                f"{label}: line {number}: x = {point[0]:g} after x = {x[-1]:g}: "
                "x must be strictly increasing"
            )
        x.append(point[0])
        height.append(point[1])
    if len(x) < 2:
        raise ConfigError(f"{label}: {len(x)} data row(s), expected at least 2")
    if x[0] > 0.0 or x[-1] < length:
        raise ConfigError(
            f"{label}: x covers [{x[0]:g}, {x[-1]:g}] m, expected it to cover the beam "
            f"[0, {length:g}] m"
        )
    x_array, height_array = np.array(x), np.array(height)
    x_array.setflags(write=False)
    height_array.setflags(write=False)
    return ProfileSpec(path=path, x=x_array, height=height_array)


@dataclass(frozen=True)
class SolverSpec:
    """The ``[solver]`` table.

    Attributes
    ----------
    method : str
        ``"modal"`` (default; beam in truncated modal coordinates) or ``"newmark"`` (direct
        integration of the full beam model).
    coupling : str
        ``"monolithic"`` (default; one coupled time-varying system) or ``"iterative"``
        (vehicles on rigid rails, then the beam under their contact forces, repeated).
    modes : int
        Number of beam modes kept, an integer in [1, free dofs of the beam model]
        (see :func:`free_dofs`); default min(10, free dofs). Accepted only with method = "modal";
        with newmark it holds the default and is unused.
    time_step : float
        [s], > 0 and <= the run's duration, at most MAX_TIME_STEPS steps. Required.
    gravity : bool
        Whether the weight (g = 9.80665 m/s²) of the vehicle masses acts. Default true.
    free_vibration : float
        Seconds of free vibration after the last vehicle leaves the beam, >= 0. Default 0.
    tolerance : float
        Iterative coupling: convergence when the change of the contact-force histories between
        two iterations, relative to their dynamic part (contact force minus the vehicle weights
        and prescribed forces; at least 1e-4 of the whole force), falls below it, in (0, 1).
        Default 1e-6.
    max_iterations : int
        Iterative coupling: an integer in [1, 10000]. Default 50.
    relaxation : float
        Iterative coupling: initial relaxation factor in (0, 1], Aitken-updated. Default 1.0.

    ``tolerance``, ``max_iterations`` and ``relaxation`` are accepted only with
    coupling = "iterative"; with monolithic coupling they hold their defaults and are unused.
    """

    method: str
    coupling: str
    modes: int
    time_step: float
    gravity: bool
    free_vibration: float
    tolerance: float
    max_iterations: int
    relaxation: float


_ITERATIVE_KEYS = ("tolerance", "max_iterations", "relaxation")


def _read_solver(data: Any, beam: BeamSpec) -> SolverSpec:
    n_free = beam.n_free_dofs
    rules = {
        "method": (Choice(("modal", "newmark")), "modal"),
        "coupling": (Choice(("monolithic", "iterative")), "monolithic"),
        "modes": (
            Integer(1, n_free, why=f"free dofs of the {beam.supports} beam model"),
            min(_DEFAULT_MODES, n_free),
        ),
        "time_step": (Real(0.0, lo_open=True, unit="s"), REQUIRED),
        "gravity": (Bool(), True),
        "free_vibration": (Real(0.0, 1e3, unit="s"), 0.0),
        "tolerance": (Real(0.0, 1.0, lo_open=True, hi_open=True), 1e-6),
        "max_iterations": (Integer(1, MAX_ITERATIONS), 50),
        "relaxation": (Real(0.0, 1.0, lo_open=True), 1.0),
    }
    values = read_table(data, "solver", rules)
    if values["method"] != "modal" and "modes" in data:
        raise ConfigError(
            f"solver.modes = {_show(data['modes'])}: used only by method = 'modal', "
            f"not by method = {values['method']!r}; remove it"
        )
    if values["coupling"] != "iterative":
        for key in _ITERATIVE_KEYS:
            if key in data:
                raise ConfigError(
                    f"solver.{key} = {_show(data[key])}: used only by coupling = 'iterative', "
                    f"not by coupling = {values['coupling']!r}; remove it"
                )
    return SolverSpec(**values)


def _check_motion(motion: MotionSpec, vehicles: tuple[VehicleSpec, ...], length: float) -> None:
    distance = length - min(vehicle.position for vehicle in vehicles)
    limit = -(motion.speed**2) / (2.0 * distance)
    if not motion.acceleration > limit:
        if motion.speed == 0:
            expected = "a number > 0 [m/s^2] (motion.speed = 0)"
        else:
            expected = (
                f"a number > {limit:.6g} [m/s^2] = -speed^2 / (2 * {distance:g} m) so that the "
                "last vehicle passes the end of the beam instead of stopping on it"
            )
        raise out_of_range("motion.acceleration", motion.acceleration, expected)


@register_case_kind
@dataclass(frozen=True)
class BeamMovingLoadCase(Case):
    """A ``beam_moving_load`` case: vehicles crossing a beam on its supports.

    Keys, defaults and accepted ranges (details on each table's class)::

        [case]        kind = "beam_moving_load", name (1-128 letters, digits, _ - .),
                      allow_external_files = false
        [beam]        length in (0, 1e4] [m], flexural_rigidity in (0, 1e15] [N m²],
                      mass_per_length in (0, 1e6] [kg/m] (required); damping_ratio in [0, 1) = 0;
                      supports = "simply_supported" | "clamped" | "cantilever"; elements = 20
                      (even, 2..1000)
        [[vehicles]]  at least one; kind = "force" | "mass" | "sprung_mass" (required);
                      position in [-1e4, length) [m] = 0; force: force in [-1e8, 1e8] [N, down];
                      mass: mass in (0, 1e7] [kg]; sprung_mass: sprung_mass in (0, 1e7],
                      unsprung_mass in [0, 1e7] [kg], stiffness in (0, 1e12] [N/m], damping in
                      [0, 1e10] [N s/m]
        [motion]      speed in [0, 1e3] [m/s] (required), acceleration in [-1e3, 1e3] [m/s²] = 0;
                      the motion must carry every vehicle past x = length
        [profile]     optional; file = CSV "x,height" [m] covering [0, length], |height| <= 1 m
        [solver]      method = "modal" | "newmark"; coupling = "monolithic" | "iterative";
                      modes = min(10, free dofs) (modal only); time_step > 0 [s] (required), at
                      most 1/10 of the time the last vehicle takes to cross; gravity = true;
                      free_vibration in [0, 1e3] [s] = 0; iterative only: tolerance in (0, 1) =
                      1e-6, max_iterations = 50, relaxation in (0, 1] = 1

    The upper bounds are physical (the largest bridges and vehicles are well inside them); they
    keep a mistyped exponent from reaching the solvers as an overflow.

    Attributes
    ----------
    case : CaseInfo
    beam : BeamSpec
    vehicles : tuple of VehicleSpec
    motion : MotionSpec
    solver : SolverSpec
    profile : ProfileSpec or None
    source_path : Path or None
        The case file (absolute) when loaded from one.
    base_dir : Path
        Directory relative file names resolved against (the case file's directory).
    """

    KIND: ClassVar[str] = "beam_moving_load"
    STUDY: ClassVar[str] = "rpvuq.study.beam"
    _TABLES: ClassVar[tuple[str, ...]] = ("case", "beam", "vehicles", "motion", "profile", "solver")

    case: CaseInfo
    beam: BeamSpec
    vehicles: tuple[VehicleSpec, ...]
    motion: MotionSpec
    solver: SolverSpec
    profile: ProfileSpec | None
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
    ) -> "BeamMovingLoadCase":
        """Validate a parsed ``beam_moving_load`` mapping (see :func:`parse_case`)."""
        info = read_top_level(cls, data, allow_external_files)
        beam = BeamSpec(**read_table(required_table(data, "beam"), "beam", _BEAM_RULES))

        entries = required_table(data, "vehicles")
        if not isinstance(entries, list | tuple):
            raise bad_type("vehicles", entries, "an array of tables [[vehicles]]")
        if not entries:
            raise ConfigError("vehicles = []: expected at least one [[vehicles]] entry")
        vehicles = tuple(
            _read_vehicle(entry, f"vehicles[{index}]", beam.length)
            for index, entry in enumerate(entries)
        )

        motion = MotionSpec(**read_table(required_table(data, "motion"), "motion", _MOTION_RULES))
        _check_motion(motion, vehicles, beam.length)

        profile = None
        if "profile" in data:
            profile = _read_profile(data["profile"], base_dir, beam.length, info)

        solver = _read_solver(required_table(data, "solver"), beam)
        case = cls(
            case=info,
            beam=beam,
            vehicles=vehicles,
            motion=motion,
            solver=solver,
            profile=profile,
            source_path=source_path,
            base_dir=base_dir,
        )
        duration = case.duration
        last = min(vehicle.position for vehicle in vehicles)
        crossing = case.exit_time - motion.time_to_travel(max(0.0, -last))  # on the beam
        if solver.time_step > crossing / _STEPS_PER_CROSSING * (1.0 + 1e-9):
            raise out_of_range(
                "solver.time_step",
                solver.time_step,
                f"a number <= {crossing / _STEPS_PER_CROSSING:.6g} [s] (at least "
                f"{_STEPS_PER_CROSSING} steps while the last vehicle crosses the beam in "
                f"{crossing:.6g} s)",
            )
        if solver.time_step > duration:
            raise out_of_range(
                "solver.time_step",
                solver.time_step,
                f"a number in (0, {duration:.6g}] [s] (the run's duration)",
            )
        if duration / solver.time_step > MAX_TIME_STEPS:
            raise out_of_range(
                "solver.time_step",
                solver.time_step,
                f"a number >= {duration / MAX_TIME_STEPS:.3g} [s] (the run of {duration:.6g} s "
                f"would take more than {MAX_TIME_STEPS} steps)",
            )
        # The solvers hold shape rows for every (vehicle, time step, generalised coordinate);
        # refuse a run whose working arrays would not fit rather than fail deep inside it.
        n_coords = solver.modes if solver.method == "modal" else beam.n_free_dofs
        n_sprung = sum(v.kind == "sprung_mass" for v in vehicles)
        working = (
            8
            * (case.n_steps + 1)
            * (_ROW_ARRAYS * len(vehicles) * n_coords + _HISTORY_ARRAYS * (n_coords + n_sprung))
        )
        if working > MAX_WORKING_BYTES:
            raise out_of_range(
                "solver.time_step",
                solver.time_step,
                f"a number >= {solver.time_step * working / MAX_WORKING_BYTES:.3g} [s]: with "
                f"{len(vehicles)} vehicle(s) and {n_coords} generalised coordinates "
                f"({'solver.modes' if solver.method == 'modal' else 'beam.elements'}) the run's "
                f"working arrays would take {working / 2**30:.1f} GiB, more than "
                f"{MAX_WORKING_BYTES / 2**30:.0f} GiB",
            )
        return case

    @property
    def exit_time(self) -> float:
        """Time [s] at which the last vehicle passes x = beam.length."""
        last = min(vehicle.position for vehicle in self.vehicles)
        return self.motion.time_to_travel(self.beam.length - last)

    @property
    def duration(self) -> float:
        """Simulated time [s]: ``exit_time`` plus ``solver.free_vibration``."""
        return self.exit_time + self.solver.free_vibration

    @property
    def n_steps(self) -> int:
        """Number of time steps covering ``duration`` (the last step may end past it)."""
        return math.ceil(self.duration / self.solver.time_step - 1e-9)

    def to_dict(self) -> dict[str, Any]:
        """The TOML-style mapping of this case (see :func:`case_to_dict`)."""
        beam = self.beam
        solver = {
            "method": self.solver.method,
            "coupling": self.solver.coupling,
            "time_step": self.solver.time_step,
            "gravity": self.solver.gravity,
            "free_vibration": self.solver.free_vibration,
        }
        if self.solver.method == "modal":
            solver["modes"] = self.solver.modes
        if self.solver.coupling == "iterative":
            solver.update({key: getattr(self.solver, key) for key in _ITERATIVE_KEYS})
        data = {
            "case": self.case.to_dict(),
            "beam": {key: getattr(beam, key) for key in _BEAM_RULES},
            "vehicles": [
                {
                    "kind": vehicle.kind,
                    "position": vehicle.position,
                    **{key: getattr(vehicle, key) for key in _VEHICLE_RULES[vehicle.kind]},
                }
                for vehicle in self.vehicles
            ],
            "motion": {"speed": self.motion.speed, "acceleration": self.motion.acceleration},
            "solver": solver,
        }
        if self.profile is not None:
            data["profile"] = {"file": str(self.profile.path)}
        return data

    def summary(self) -> str:
        """One line describing the case."""
        kinds = [vehicle.kind for vehicle in self.vehicles]
        counts = ", ".join(f"{kinds.count(kind)} {kind}" for kind in VEHICLE_KINDS if kind in kinds)
        beam, motion, solver = self.beam, self.motion, self.solver
        profile = f", profile {self.profile.path.name}" if self.profile is not None else ""
        return (
            f"{self.name}: {self.kind}, {beam.supports} beam L = {beam.length:g} m "
            f"({beam.elements} elements), vehicles: {counts}, v0 = {motion.speed:g} m/s, "
            f"a = {motion.acceleration:g} m/s^2{profile}, {solver.method}/{solver.coupling}, "
            f"dt = {solver.time_step:g} s, {self.duration:.4g} s ({self.n_steps} steps)"
        )
