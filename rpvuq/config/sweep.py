"""The ``sweep`` case: one base case run over a grid of values of some of its keys.

The study found that a launch at 36 m/s was not always gentler than one at 40 m/s, and handled
unknown wheel contact by running every contact scenario and keeping the worst. A sweep case says
that in a file: the base case, the values of each swept key, and the swept keys whose worst
case (the envelope) is wanted. Keys::

    [case]       kind = "sweep", name (, description, allow_external_files)
    [base]       case = "launch.toml" (a launch or beam_moving_load case file, relative to
                 this file)
    [values]     "dotted.key" = [value, ...] for each swept key (quoted TOML keys, e.g.
                 "motion.exit_velocity" = [36.0, 40.0]); at most 256 runs in all
    [envelope]   over = ["contact.scenario"] (optional: swept keys to take the maximum over)

Every value is checked against the base case when the case is read (the variant with that one
value set must be a valid case, and the error names the key and the value); the whole grid is
checked again, variant by variant, before the first run. :func:`rpvuq.study.run_case` returns
the runs stacked along one dimension per key (:func:`rpvuq.study.sweep.sweep`) and, for each
``envelope.over`` key, the maximum of every peak, RMS and spectrum variable over it with the
value that gave it.
"""

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

from rpvuq.config.cases import Case, CaseInfo, read_base_case, read_top_level, register_case_kind
from rpvuq.config.rules import Deferred, Text, bad_type, read_table, required_table
from rpvuq.errors import ConfigError
from rpvuq.errors import show_value as _show

__all__ = ["MAX_SWEEP_RUNS", "SweepCase", "sweep_dimension"]

#: The most runs a sweep case may ask for (the product of its value counts).
MAX_SWEEP_RUNS = 256
#: Case kinds a sweep can stand on.
SWEEP_BASE_KINDS = ("launch", "beam_moving_load")
_KEY = Text(
    re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\[\d+\])?(\.[A-Za-z_][A-Za-z0-9_]*(\[\d+\])?)+"),
    "a dotted case key such as 'motion.exit_velocity'",
)


def sweep_dimension(key: str) -> str:
    """The dimension a swept key becomes: its last dotted part, without an array index."""
    if not isinstance(key, str) or not key:
        raise bad_type("key", key, "a dotted case key such as 'motion.exit_velocity'")
    return key.rsplit(".", 1)[-1].split("[", 1)[0]


def _read_values(data: Mapping, base) -> dict[str, tuple]:
    table = required_table(data, "values")
    if not isinstance(table, Mapping) or not table:
        raise bad_type(
            "values", table, 'a table of swept keys, e.g. "motion.exit_velocity" = [36.0]'
        )
    values: dict[str, tuple] = {}
    for key, grid in table.items():
        path = f'values."{key}"'
        _KEY.check(key, path)
        if not isinstance(grid, list) or not grid:
            raise bad_type(path, grid, "a non-empty array of values")
        labels = [tuple(v) if isinstance(v, list) else v for v in grid]
        if len(set(map(repr, labels))) != len(labels):
            raise ConfigError(f"{path} = {_show(grid)}: a value is given twice")
        for index, value in enumerate(grid):
            try:
                base.with_values({key: value})
            except ConfigError as exc:
                raise ConfigError(
                    f"{path}[{index}] = {_show(value)}: the base case refuses it: {exc}"
                ) from None
        values[key] = tuple(labels)
    dims = [sweep_dimension(k) for k in values]
    if len(set(dims)) != len(dims):
        raise ConfigError(
            f"values: the keys {list(values)} give the dimensions {dims}; two coincide"
        )
    runs = math.prod(len(v) for v in values.values())
    if runs > MAX_SWEEP_RUNS:
        raise ConfigError(
            f"values: {runs} runs asked for; a sweep case runs at most {MAX_SWEEP_RUNS} "
            "(use a sensitivity case to sample a larger space)"
        )
    return values


def _read_envelope(data: Mapping, values: Mapping) -> tuple[str, ...]:
    table = read_table(data.get("envelope", {}), "envelope", {"over": (Deferred(), [])})
    over = table["over"]
    if not isinstance(over, list) or any(not isinstance(k, str) for k in over):
        raise bad_type("envelope.over", over, "an array of swept keys")
    for index, key in enumerate(over):
        if key not in values:
            raise ConfigError(
                f"envelope.over[{index}] = {key!r}: not a swept key; accepted: "
                + ", ".join(map(repr, values))
            )
    if len(set(over)) != len(over):
        raise ConfigError(f"envelope.over = {_show(over)}: a key is given twice")
    return tuple(over)


@register_case_kind
@dataclass(frozen=True)
class SweepCase(Case):
    """A ``sweep`` case (module docstring).

    Attributes
    ----------
    base : case object
        The validated base case (a launch or beam_moving_load case).
    values : dict
        ``{dotted key: tuple of values}`` in file order (array values as tuples).
    envelope : tuple of str
        The swept keys to take the maximum over.
    """

    KIND: ClassVar[str] = "sweep"
    STUDY: ClassVar[str] = "rpvuq.study.sweep"
    _TABLES: ClassVar[tuple[str, ...]] = ("case", "base", "values", "envelope")

    case: CaseInfo
    base: Any
    base_file: Path
    values: dict
    envelope: tuple[str, ...]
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
    ) -> "SweepCase":
        """Validate a parsed ``sweep`` mapping (see :func:`rpvuq.config.parse_case`)."""
        info = read_top_level(cls, data, allow_external_files)
        base_dir = Path(base_dir)
        base, base_file = read_base_case(data, base_dir, info, kind=SWEEP_BASE_KINDS)
        values = _read_values(data, base)
        return cls(
            case=info,
            base=base,
            base_file=base_file,
            values=values,
            envelope=_read_envelope(data, values),
            source_path=source_path,
            base_dir=base_dir,
        )

    @property
    def runs(self) -> int:
        """Number of runs the sweep makes."""
        return math.prod(len(v) for v in self.values.values())

    def grid(self) -> dict[str, list]:
        """The swept values as case values (arrays as lists), for :func:`rpvuq.study.sweep`."""
        return {
            key: [list(v) if isinstance(v, tuple) else v for v in grid]
            for key, grid in self.values.items()
        }

    def to_dict(self) -> dict[str, Any]:
        """The TOML-style mapping of this case."""
        out: dict[str, Any] = {
            "case": self.case.to_dict(),
            "base": {"case": str(self.base_file)},
            "values": self.grid(),
        }
        if self.envelope:
            out["envelope"] = {"over": list(self.envelope)}
        return out

    def summary(self) -> str:
        """One line describing the case."""
        swept = ", ".join(f"{k} ({len(v)})" for k, v in self.values.items())
        over = f"; envelope over {', '.join(self.envelope)}" if self.envelope else ""
        return (
            f"{self.name}: sweep of {self.base.name} ({self.base_file.name}) over {swept}: "
            f"{self.runs} {self.base.kind} runs{over}"
        )
