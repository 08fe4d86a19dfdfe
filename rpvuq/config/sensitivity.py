"""The ``sensitivity`` case: which uncertain input, and which source, drives the launch peaks.

A sensitivity case names a base ``launch`` case file, the uncertain inputs (each a dotted key of
the base case with a distribution, or a list of values for a categorical key such as
``contact.scenario``, and the group it belongs to: the source of excitation it acts through or
``global``), the method (``pce``: sparse polynomial chaos, few evaluations; ``sobol``:
pick-freeze, any inputs) and the sample size. Keys::

    [case]       kind = "sensitivity", name
    [base]       case = "launch.toml" (a launch case file, relative to this file)
    [method]     name = "pce" | "sobol" (default "pce"); samples (pce: >= 8 evaluations;
                 sobol: base samples, a power of 2 in [2, 2^20]); seed >= 0 = 0;
                 bootstrap in [0, 10000] = 200; confidence in (0, 1) = 0.95
    [[inputs]]   key = dotted key of the base case (required); group = a source name or
                 "global" (required); either dist = "unif" | "logunif" | "norm" | "lognorm" |
                 "triang" | "truncnorm" with bounds = [...] (the rpvuq.uq.space conventions), or
                 values = [...] (categorical, sobol only; equally likely). E.g. a source's
                 level sources.<name>.scale (any of the five with one, rocket_exhaust too),
                 the modal damping models.vehicle_damping_ratio / launcher_damping_ratio,
                 motion.exit_velocity, contact.stiffness
    [[inputs]]   key = "rails.kl": the rail field as Karhunen-Loeve coordinates, terms in
                 [1, 200] (required) standard normal inputs named rails.kl[0], rails.kl[1], ...
                 (the joint expansion of the six rails of the base case's random rails: its PSD
                 and between-rail coherence), group = "track_unevenness" (default),
                 shortest_wavelength in [0.05, 16] [m] = 0.25 (the expansion's band: wavelengths
                 from 32 m down to it; 0.25 m is the random rails' band edge). The base case
                 needs rails.kind = "random"; no other rails.* input beside it.

Every input is checked against the base case when the case is read: the key must exist in the
base case and the whole support of its distribution must lie in the key's accepted range (the
variant at each end of the support, or at each categorical value, must be a valid launch case;
an unbounded end is tried as +-1e300, so a normal input on a bounded key is refused: use
truncnorm); an input of a source the base case has off is refused (it would change nothing).
Some variants are accepted as case files yet refused when the launch is built (the time-step
accuracy rule at a higher exit velocity, say): those samples fail, are recorded and counted.
"""

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

from rpvuq.config.cases import (
    Case,
    CaseInfo,
    read_base_case,
    read_top_level,
    register_case_kind,
)
from rpvuq.config.rules import (
    REQUIRED,
    Choice,
    Deferred,
    Integer,
    Real,
    Text,
    bad_type,
    read_table,
    required_table,
)
from rpvuq.constants import SOURCES
from rpvuq.errors import ConfigError
from rpvuq.errors import show_value as _show

__all__ = [
    "KL_KEY",
    "SENSITIVITY_GROUPS",
    "SENSITIVITY_METHODS",
    "RailField",
    "SensitivityCase",
    "UncertainInput",
]

#: Methods of a sensitivity case.
SENSITIVITY_METHODS = ("pce", "sobol")
#: Groups an input may belong to: a source of excitation or ``global``.
SENSITIVITY_GROUPS = (*SOURCES, "global")
_DISTS = ("unif", "logunif", "norm", "lognorm", "triang", "truncnorm")
_KEY = Text(re.compile(r"[A-Za-z_][A-Za-z0-9_.\[\]]*"), "a dotted case key")


@dataclass(frozen=True)
class UncertainInput:
    """One ``[[inputs]]`` entry.

    Attributes
    ----------
    key : str
        Dotted key of the base launch case.
    group : str
        A source name or ``"global"``.
    dist : str or None
        Distribution (continuous inputs).
    bounds : tuple of float or None
        Its parameters (see :mod:`rpvuq.uq.space`).
    values : tuple or None
        The categories of a categorical input (equally likely).
    """

    key: str
    group: str
    dist: str | None = None
    bounds: tuple[float, ...] | None = None
    values: tuple | None = None
    kl_index: int | None = None

    @property
    def kl(self) -> bool:
        """Whether this is a Karhunen-Loeve coordinate of the rail field (``rails.kl[k]``)."""
        return self.kl_index is not None

    @property
    def categorical(self) -> bool:
        return self.values is not None

    def value(self, x: float):
        """The case value of a sampled ``x`` (a category index in [0, k) for a categorical)."""
        if not self.categorical:
            return float(x)
        return self.values[min(math.floor(x), len(self.values) - 1)]

    def ends(self) -> tuple:
        """The ends of the input's support (each categorical value): every one must be a valid
        value of the key (an unbounded end stands as +-1e300, a lognormal's lower end as
        1e-300)."""
        if self.categorical:
            return self.values
        if self.dist in ("unif", "logunif", "triang", "truncnorm"):
            return (self.bounds[0], self.bounds[1])
        if self.dist == "lognorm":
            return (_TINY, _HUGE)
        return (-_HUGE, _HUGE)


#: Stand-ins for the infinite ends of a support (a finite number a key's range check reads).
_HUGE, _TINY = 1e300, 1e-300


@dataclass(frozen=True)
class RailField:
    """The ``key = "rails.kl"`` input: the rail field's Karhunen-Loeve coordinates.

    Attributes
    ----------
    terms : int
        Number of coordinates (standard normal inputs ``rails.kl[k]``).
    group : str
    shortest_wavelength : float
        [m]: the expansion's band is 2 pi / 32 m .. 2 pi / shortest_wavelength rad/m.
    """

    terms: int
    group: str = "track_unevenness"
    shortest_wavelength: float = 0.25

    def inputs(self) -> tuple[UncertainInput, ...]:
        """The standard normal inputs, one per term."""
        return tuple(
            UncertainInput(f"{KL_KEY}[{k}]", self.group, "norm", (0.0, 1.0), kl_index=k)
            for k in range(self.terms)
        )

    def to_dict(self) -> dict[str, Any]:
        return {
            "key": KL_KEY,
            "group": self.group,
            "terms": self.terms,
            "shortest_wavelength": self.shortest_wavelength,
        }


#: The key of the rail field's Karhunen-Loeve input.
KL_KEY = "rails.kl"
_KL_RULES = {
    "key": (Choice((KL_KEY,)), REQUIRED),
    "group": (Choice(SENSITIVITY_GROUPS), "track_unevenness"),
    "terms": (Integer(1, 200), REQUIRED),
    "shortest_wavelength": (Real(0.05, 16.0, unit="m"), 0.25),
}


def _read_input(entry: Any, path: str) -> UncertainInput | RailField:
    if not isinstance(entry, Mapping):
        raise bad_type(path, entry, "a table [[inputs]]")
    if entry.get("key") == KL_KEY:
        return RailField(
            **{k: v for k, v in read_table(entry, path, _KL_RULES).items() if k != "key"}
        )
    rules = {
        "key": (_KEY, REQUIRED),
        "group": (Choice(SENSITIVITY_GROUPS), REQUIRED),
        "dist": (Choice(_DISTS), None),
        "bounds": (Deferred(), None),
        "values": (Deferred(), None),
    }
    values = read_table(entry, path, rules)
    if (values["values"] is None) == (values["bounds"] is None):
        raise ConfigError(f"{path}: give either bounds (with dist) or values, not both or neither")
    if values["values"] is not None:
        cats = values["values"]
        if not isinstance(cats, list) or len(cats) < 2 or values["dist"] is not None:
            raise bad_type(f"{path}.values", cats, "a list of at least 2 values (and no dist)")
        return UncertainInput(
            values["key"],
            values["group"],
            values=tuple(tuple(c) if isinstance(c, list) else c for c in cats),
        )
    bounds = values["bounds"]
    if not isinstance(bounds, list) or not 2 <= len(bounds) <= 4:
        raise bad_type(f"{path}.bounds", bounds, "a list of 2 to 4 numbers")
    numbers = tuple(Real().check(b, f"{path}.bounds[{i}]") for i, b in enumerate(bounds))
    return UncertainInput(values["key"], values["group"], values["dist"] or "unif", numbers)


@register_case_kind
@dataclass(frozen=True)
class SensitivityCase(Case):
    """A ``sensitivity`` case (module docstring)."""

    KIND: ClassVar[str] = "sensitivity"
    #: The module whose import registers this kind's study (it lives in the UQ layer, above
    #: the study layer; :func:`rpvuq.study.run_case` imports it on first use).
    STUDY: ClassVar[str] = "rpvuq.uq.sensitivity"
    _TABLES: ClassVar[tuple[str, ...]] = ("case", "base", "method", "inputs")

    case: CaseInfo
    base: Any  # the validated base LaunchCase
    base_file: Path
    method: str
    samples: int
    seed: int
    bootstrap: int
    confidence: float
    inputs: tuple[UncertainInput, ...]
    source_path: Path | None
    base_dir: Path
    rail_field: RailField | None = None

    @classmethod
    def from_dict(
        cls,
        data: Mapping,
        *,
        base_dir: Path,
        source_path: Path | None = None,
        allow_external_files: bool = False,
    ) -> "SensitivityCase":
        """Validate a parsed ``sensitivity`` mapping (see :func:`rpvuq.config.parse_case`)."""
        info = read_top_level(cls, data, allow_external_files)
        base_dir = Path(base_dir)
        base, base_file = read_base_case(data, base_dir, info)
        method = read_table(data.get("method", {}), "method", _METHOD_RULES)
        entries = required_table(data, "inputs")
        if not isinstance(entries, list) or not entries:
            raise bad_type("inputs", entries, "at least one [[inputs]] table")
        read = [_read_input(e, f"inputs[{i}]") for i, e in enumerate(entries)]
        rail_fields = [item for item in read if isinstance(item, RailField)]
        if len(rail_fields) > 1:
            raise ConfigError(
                f"inputs: key = {KL_KEY!r} is given {len(rail_fields)} times; expected once"
            )
        inputs: list[UncertainInput] = []
        for item in read:
            inputs.extend(item.inputs() if isinstance(item, RailField) else (item,))
        inputs = tuple(inputs)
        keys = [i.key for i in inputs]
        if len(set(keys)) != len(keys):
            raise ConfigError(f"inputs: a key is given twice in {keys}")
        _check_method(method, inputs)
        for index, item in enumerate(read):
            if isinstance(item, RailField):
                _check_rail_field(base, index, keys)
            else:
                _check_input(base, index, item)
        return cls(
            case=info,
            base=base,
            base_file=base_file,
            inputs=inputs,
            source_path=source_path,
            base_dir=base_dir,
            rail_field=rail_fields[0] if rail_fields else None,
            **{"method": method["name"], **{k: method[k] for k in _METHOD_KEYS}},
        )

    @property
    def groups(self) -> tuple[str, ...]:
        """The groups the inputs belong to, in :data:`SENSITIVITY_GROUPS` order."""
        present = {i.group for i in self.inputs}
        return tuple(g for g in SENSITIVITY_GROUPS if g in present)

    def to_dict(self) -> dict[str, Any]:
        """The TOML-style mapping of this case."""
        inputs = []
        for item in self.inputs:
            if item.kl:
                if item.kl_index == 0:
                    inputs.append(self.rail_field.to_dict())
                continue
            entry: dict[str, Any] = {"key": item.key, "group": item.group}
            if item.categorical:
                entry["values"] = [list(v) if isinstance(v, tuple) else v for v in item.values]
            else:
                entry.update(dist=item.dist, bounds=list(item.bounds))
            inputs.append(entry)
        return {
            "case": self.case.to_dict(),
            "base": {"case": str(self.base_file)},
            "method": {"name": self.method, **{k: getattr(self, k) for k in _METHOD_KEYS}},
            "inputs": inputs,
        }

    def summary(self) -> str:
        """One line describing the case."""
        groups = ", ".join(self.groups)
        return (
            f"{self.name}: sensitivity of {self.base.name} ({self.base_file.name}), "
            f"{len(self.inputs)} inputs in groups {groups}, {self.method} with {self.samples} "
            f"samples ({self.evaluations} launches), seed {self.seed}"
        )

    @property
    def evaluations(self) -> int:
        """Number of launches the study runs."""
        if self.method == "pce":
            return self.samples
        return self.samples * (len(self.groups) + 2)


_METHOD_KEYS = ("samples", "seed", "bootstrap", "confidence")
_METHOD_RULES = {
    "name": (Choice(SENSITIVITY_METHODS), "pce"),
    "samples": (Integer(2, 2**20), 64),
    "seed": (Integer(0, 2**63 - 1), 0),
    "bootstrap": (Integer(0, 10_000), 200),
    "confidence": (Real(0.0, 1.0, lo_open=True, hi_open=True), 0.95),
}


def _check_method(method: Mapping, inputs: tuple[UncertainInput, ...]) -> None:
    n = method["samples"]
    if method["name"] == "pce":
        if n < 8:
            raise ConfigError(f"method.samples = {n} is out of range: expected >= 8 for pce")
        cats = [i.key for i in inputs if i.categorical]
        if cats:
            raise ConfigError(
                f"inputs {cats}: categorical inputs need method.name = 'sobol' (a polynomial "
                "chaos of a category is not meaningful)"
            )
    elif n & (n - 1):
        raise ConfigError(f"method.samples = {n} is not accepted: expected a power of 2 for sobol")


def _check_input(base, index: int, item: UncertainInput) -> None:
    """The key exists in the base case, its whole support is accepted, its source is on."""
    where = f"inputs[{index}] ({item.key}"
    source = re.fullmatch(r"sources\.([a-z_]+)\..+", item.key)
    if source and source.group(1) in SOURCES:
        if not getattr(base.sources, source.group(1)).enabled:
            raise ConfigError(
                f"{where}): the base case has sources.{source.group(1)} off, so the input "
                "would change nothing; switch the source on in the base case or drop the input"
            )
    for value in item.ends():
        try:
            base.with_values({item.key: list(value) if isinstance(value, tuple) else value})
        except ConfigError as exc:
            hint = ""
            if isinstance(value, float) and abs(value) in (_HUGE, _TINY):
                hint = (
                    f" (dist = {item.dist!r} has an unbounded support: use 'truncnorm' or "
                    "'unif' within the key's accepted range)"
                )
            raise ConfigError(
                f"{where} = {_show(value)}): the base case refuses it{hint}: {exc}"
            ) from None


def _check_rail_field(base, index: int, keys) -> None:
    """The base case has random rails (their PSD and coherence make the expansion) and no other
    input changes the rails."""
    where = f"inputs[{index}] (key = {KL_KEY!r})"
    if not base.sources.track_unevenness.enabled or base.rails.kind != "random":
        raise ConfigError(
            f"{where}: needs the base case's rails.kind = 'random' with track_unevenness on "
            f"(its PSD and coherence define the field); the base case has rails.kind = "
            f"{base.rails.kind!r}"
        )
    others = [k for k in keys if k.startswith("rails.") and not k.startswith(KL_KEY + "[")]
    if others:
        raise ConfigError(
            f"{where}: the rail field's coordinates replace the rails; {others} would change "
            "the field itself: drop them"
        )
