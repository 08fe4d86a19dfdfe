"""Checking helpers of the model-definition reader: typed values with key paths in the messages
(the shared rules of :mod:`rpvuq.checks`), parameter expressions (``"4.0e-6 * frame_bending"``)
and repeated entries (``i = [first, last]``); the physical range of every kind of value (so no
value a file can hold overflows in the build) and the size caps a definition may expand to
(checked before the nodes are made), each with the arithmetic behind it.
"""

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from rpvuq.checks import Integer, Real, Text, bad_type
from rpvuq.errors import ConfigError
from rpvuq.errors import show_value as _show
from rpvuq.fe.dofs import DOF_NAMES

__all__ = ["Expression"]

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_SERIES_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_{}]*")
_MAX_ELEMENTS_PER_SEGMENT = 1000
_MAX_SERIES = 10_000


# --------------------------------------------------------------------------------------------
# physical ranges (checked at entry, so that no value a file can hold overflows in the build)

#: Elastic moduli E, G and the ply moduli [Pa]: from soft foam and honeycomb cores (the bundled
#: honeycomb has E1 = 1 MPa, G12 = 0.1 MPa) to above diamond's 1.2 TPa.
MODULUS = Real(1e3, 1e13, unit="Pa")
#: Densities [kg/m³]: 0 (a massless member) or from the lightest aerogels to 1e6, above
#: osmium's 22,590 (an effective density may carry smeared non-structural mass).
DENSITY = Real(0.1, 1e6, unit="kg/m³", or_zero=True)
#: Section area [m²] (a 0.01 mm wire to a 10 m × 10 m solid).
AREA = Real(1e-10, 100.0, unit="m²")
#: Second moments of area and the torsion constant [m⁴] (same span, I ~ A²/12).
INERTIA = Real(1e-21, 1e3, unit="m⁴")
#: Non-structural mass along a member [kg/m].
LINE_MASS = Real(0.0, 1e6, unit="kg/m")
#: Shell and ply thickness [m] (1 µm to 1 m).
THICKNESS = Real(1e-6, 1.0, unit="m")
#: Point mass [kg] and its inertia [kg m²]: 0, or from 1 mg to 100,000 t.
POINT_MASS = Real(1e-6, 1e8, unit="kg", or_zero=True)
POINT_INERTIA = Real(1e-12, 1e12, unit="kg m²", or_zero=True)
#: Spring stiffness [N/m or N m/rad] (a penalty spring of 1e15 is stiffer than any joint) and
#: damping [N s/m].
STIFFNESS = Real(0.0, 1e15, unit="N/m or N m/rad")
DAMPING = Real(0.0, 1e12, unit="N s/m")
#: Point coordinates [m]: within 10 km of the origin (the launcher is 16 m long).
COORDINATE = Real(-1e4, 1e4, unit="m")
#: Components of a direction (orientation, normal) [-]: the vector is normalised, its length
#: squared must neither overflow nor vanish.
DIRECTION = Real(-1e6, 1e6, unit="-")
#: Shortest frame element [m] (a member segment over its element count).
MIN_ELEMENT_LENGTH = 1e-6

# --------------------------------------------------------------------------------------------
# size caps (checked before the arrays of a model are allocated)

#: Most nodes a model may expand to (points, series, member and panel nodes). 6 dofs each:
#: 60,000 dofs, ten times the bundled shell RPV+shuttle (1,055 nodes, 6,330 dofs). Measured on
#: a square shell plate (one BLAS thread, 20 modes, shared 2-core machine): 6,336 dofs 2.0 s and
#: 105 MB peak, 30,246 dofs 10 s and 244 MB, 59,994 dofs 23 s and 391 MB (time ~ dofs^1.1):
#: the sparse shift-invert solution stays under half a minute and half a gigabyte. The dense
#: solver (8 n² bytes per matrix: 29 GB at 60,000 dofs) is only used up to 6,000 free dofs
#: (rpvuq.fe.modal), so the cap bounds the sparse path.
MAX_NODES = 10_000
#: Most frame plus shell elements a model may hold (a shell mesh has about one element per
#: node; a frame chain one per node).
MAX_ELEMENTS = 20_000
#: Most entries a definition may expand to over all its repeated (``i = [...]``) entries of
#: masses, springs, rigid links, fixed dofs, rails, wheels and surface patches.
MAX_ENTRIES = 100_000


def size_error(where: str, what: str, total: int, cap: int, why: str) -> ConfigError:
    """The error for a definition that expands past a size cap."""
    return ConfigError(
        f"{where}: the model would have {total:,} {what}; accepted: at most {cap:,} {what} "
        f"in a model ({why})"
    )


# --------------------------------------------------------------------------------------------
# checking helpers (the shared rules of rpvuq.checks, with key paths as names)


def _err(path: str, value: Any, expected: str) -> ConfigError:
    return bad_type(path, value, expected)


def _keys(data: Any, path: str, required: tuple[str, ...], optional: tuple[str, ...]) -> dict:
    if not isinstance(data, Mapping):
        raise _err(path, data, "a table")
    accepted = set(required) | set(optional)
    unknown = sorted(set(data) - accepted)
    if unknown:
        raise ConfigError(
            f"{path}.{unknown[0]}: unknown key; accepted keys of {path}: "
            + ", ".join(sorted(accepted))
        )
    for key in required:
        if key not in data:
            raise ConfigError(f"{path}.{key}: missing required key")
    return dict(data)


def _real(value: Any, path: str, *, lo=None, lo_open=False, hi=None, unit="") -> float:
    return Real(lo, hi, lo_open=lo_open, unit=unit).check(value, path)


def _integer(value: Any, path: str, lo: int, hi: int) -> int:
    return Integer(lo, hi).check(value, path)


def _text(value: Any, path: str, pattern=_NAME, what="a name (letters, digits, _)") -> str:
    return Text(pattern, what).check(value, path)


def _vector(value: Any, path: str, rule: Real | None = None) -> np.ndarray:
    """Three numbers, each checked by ``rule`` (a coordinate [m] unless said)."""
    rule = COORDINATE if rule is None else rule
    if not isinstance(value, list) or len(value) != 3:
        raise _err(path, value, f"an array of 3 numbers ({rule.describe()})")
    return np.array([rule.check(v, f"{path}[{k}]") for k, v in enumerate(value)])


def _dofs(value: Any, path: str) -> list[int]:
    what = f"a non-empty array of distinct dof names out of {', '.join(DOF_NAMES)}"
    if not isinstance(value, list) or not value:
        raise _err(path, value, what)
    out = []
    for k, name in enumerate(value):
        if not isinstance(name, str) or name not in DOF_NAMES:
            raise ConfigError(f"{path}[{k}] = {_show(name)} is not accepted: expected {what}")
        out.append(DOF_NAMES.index(name))
    if len(set(out)) != len(out):
        raise ConfigError(f"{path} = {_show(value)}: expected {what}")
    return out


@dataclass(frozen=True)
class Expression:
    """A value: ``coefficient * product of the named parameters``.

    Attributes
    ----------
    coefficient : float
        The numeric factor.
    names : tuple of str
        Parameter names multiplied in.
    text : str
        The source text (for messages).
    path : str
        The key path it was read from (for messages).
    rule : Real or None
        The physical range its value must stay in (checked at entry, at the parameters'
        calibration bounds and for overridden parameter values: :meth:`checked`).
    """

    coefficient: float
    names: tuple[str, ...] = ()
    text: str = ""
    path: str = ""
    rule: Real | None = None

    def value(self, parameters: Mapping[str, float]) -> float:
        """The value with ``parameters`` (a mapping that holds every name)."""
        out = self.coefficient
        for n in self.names:
            out *= parameters[n]
        return out

    def checked(self, parameters: Mapping[str, float], where: str = "") -> float:
        """:meth:`value`, or a ConfigError naming the key path when it leaves :attr:`rule`
        (``where`` says with which parameters, e.g. "with the parameters at their lower
        bounds")."""
        out = self.value(parameters)
        if self.rule is not None and not self.names:
            return self.rule.check(out, self.path)
        if self.rule is not None:
            try:
                self.rule.check(out, "value")
            except ConfigError:
                raise ConfigError(
                    f"{self.path} = {_show(self.text)} evaluates to {out!r}{where} and is out "
                    f"of range: expected {self.rule.describe()}"
                ) from None
        return out


def _expression(value: Any, path: str, known: Mapping, rule: Real):
    """A number or a ``"factor * factor"`` string of numbers and parameter names, checked by
    ``rule`` at the nominal parameter values and at their lower and upper bounds (a product of
    positive parameters is monotone in each, so the range over the bounds lies between)."""
    if not isinstance(value, str):
        return Expression(rule.check(value, path), (), repr(value), path, rule)
    coef, names = 1.0, []
    for factor in value.split("*"):
        factor = factor.strip()
        if _NAME.fullmatch(factor):
            if factor not in known:
                raise ConfigError(
                    f"{path} = {_show(value)}: parameter {factor!r} is not defined; defined "
                    f"in [parameters]: {', '.join(sorted(known)) or 'none'}"
                )
            names.append(factor)
            continue
        try:
            number = float(factor)
        except ValueError:
            number = math.nan
        if not math.isfinite(number):
            raise ConfigError(
                f"{path} = {_show(value)} is not accepted: expected a number or factors "
                "joined by '*', each a number or a parameter name"
            )
        coef *= number
    expr = Expression(coef, tuple(names), value, path, rule)
    expr.checked({n: known[n].value for n in names})
    if names:
        expr.checked(
            {n: known[n].lower for n in names}, " with the parameters at their lower bounds"
        )
        expr.checked(
            {n: known[n].upper for n in names}, " with the parameters at their upper bounds"
        )
    return expr


def _series(entry: Mapping, path: str, key: str = "i") -> list[tuple[int | None, str]]:
    """The indices of a repeated entry: [(i, path)], or [(None, path)] without ``key``.

    Messages name ``{path}.{key}``."""
    if key not in entry:
        return [(None, path)]
    spec = entry[key]
    what = "an array [first, last] or [first, last, step] of integers, step > 0, first <= last"
    if (
        not isinstance(spec, list)
        or len(spec) not in (2, 3)
        or any(isinstance(v, bool) or not isinstance(v, int) for v in spec)
    ):
        raise _err(f"{path}.{key}", spec, what)
    first, last, step = spec[0], spec[1], spec[2] if len(spec) == 3 else 1
    if step <= 0 or first > last or (last - first) // step + 1 > _MAX_SERIES:
        raise ConfigError(f"{path}.{key} = {_show(spec)} is out of range: expected {what}")
    return [(i, f"{path}({key}={i})") for i in range(first, last + 1, step)]


def _subst(value: Any, i: int | None):
    if i is None:
        return value
    if isinstance(value, str):
        return value.replace("{i}", str(i))
    if isinstance(value, list):
        return [_subst(v, i) for v in value]
    return value
