"""Argument checkers with one message style, for the case-file layer and the kernels alike.

A rule describes what it accepts (:meth:`describe`) and checks one value under a name
(:meth:`check`): a case-file key path such as ``beam.mass_per_length`` or a function argument such
as ``time_step``. Every message has one of three forms::

    NAME = VALUE: expected WHAT, got TYPE            (wrong type)
    NAME = VALUE is out of range: expected WHAT      (a number outside its range)
    NAME = VALUE is not accepted: expected WHAT      (a string outside its set)

>>> Real(0.0, lo_open=True, unit="m").check(2, "length")
2.0
>>> Real(0.0, lo_open=True, unit="m").check(-1.0, "length")
Traceback (most recent call last):
...
rpvuq.errors.ConfigError: length = -1.0 is out of range: expected a number > 0 [m]
"""

import math
import numbers
import re
from dataclasses import dataclass
from typing import Any

from rpvuq.errors import ConfigError, show_value, type_name

__all__ = [
    "Bool",
    "Choice",
    "Integer",
    "Real",
    "Text",
    "bad_type",
    "not_accepted",
    "out_of_range",
    "real",
]


def bad_type(name: str, value: Any, expected: str) -> ConfigError:
    """The error for a value of the wrong type."""
    return ConfigError(f"{name} = {show_value(value)}: expected {expected}, got {type_name(value)}")


def out_of_range(name: str, value: Any, expected: str) -> ConfigError:
    """The error for a number outside its accepted range."""
    return ConfigError(f"{name} = {show_value(value)} is out of range: expected {expected}")


def not_accepted(name: str, value: Any, expected: str) -> ConfigError:
    """The error for a value of the right type that is not one of the accepted ones."""
    return ConfigError(f"{name} = {show_value(value)} is not accepted: expected {expected}")


def _is_bool(value: Any) -> bool:
    """A Python or numpy boolean (never accepted as a number)."""
    return isinstance(value, bool) or type(value).__name__ == "bool_"


@dataclass(frozen=True)
class Real:
    """A finite real number, optionally bounded; ints (and numpy scalars) are accepted, bools
    are not. ``or_zero``: 0 is accepted besides the range (a density or a point mass that is
    either absent or physical, never subnormal)."""

    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    unit: str = ""
    or_zero: bool = False

    def describe(self) -> str:
        if self.lo is not None and self.hi is not None:
            text = (
                f"a number in {'(' if self.lo_open else '['}{self.lo:g}, "
                f"{self.hi:g}{')' if self.hi_open else ']'}"
            )
        elif self.lo is not None:
            text = f"a number {'>' if self.lo_open else '>='} {self.lo:g}"
        elif self.hi is not None:
            text = f"a number {'<' if self.hi_open else '<='} {self.hi:g}"
        else:
            text = "a finite number"
        if self.or_zero:
            text = f"0 or {text}"
        return f"{text} [{self.unit}]" if self.unit else text

    def check(self, value: Any, name: str) -> float:
        """``float(value)``, or a ConfigError naming ``name`` (a 0-d numpy array counts as its
        scalar)."""
        if getattr(value, "shape", None) == () and hasattr(value, "item"):
            value = value.item()
        if _is_bool(value) or not isinstance(value, numbers.Real):
            raise bad_type(name, value, self.describe())
        try:
            number = float(value)
        except OverflowError:  # an int too large for a float
            raise out_of_range(name, value, self.describe()) from None
        if not math.isfinite(number):
            raise out_of_range(name, value, self.describe())
        if self.or_zero and number == 0.0:
            return number
        too_low = self.lo is not None and (number <= self.lo if self.lo_open else number < self.lo)
        too_high = self.hi is not None and (number >= self.hi if self.hi_open else number > self.hi)
        if too_low or too_high:
            raise out_of_range(name, value, self.describe())
        return number


def real(
    name: str,
    value: Any,
    *,
    lo: float | None = None,
    hi: float | None = None,
    lo_open: bool = False,
    hi_open: bool = False,
    unit: str = "",
) -> float:
    """A kernel's check of one scalar argument: ``Real(lo, hi, ...).check(value, name)``, the
    argument's own name first as the kernel's signature reads.

    >>> real("damping", -1.0, lo=0.0, unit="N s/m")
    Traceback (most recent call last):
    ...
    rpvuq.errors.ConfigError: damping = -1.0 is out of range: expected a number >= 0 [N s/m]
    """
    return Real(lo, hi, lo_open=lo_open, hi_open=hi_open, unit=unit).check(value, name)


@dataclass(frozen=True)
class Integer:
    """An integer in [lo, hi] (hi None: no upper bound), optionally even; bools and reals are
    not accepted."""

    lo: int
    hi: int | None = None
    even: bool = False
    why: str = ""

    def describe(self) -> str:
        span = f">= {self.lo}" if self.hi is None else f"in [{self.lo}, {self.hi}]"
        text = f"{'an even' if self.even else 'an'} integer {span}"
        return f"{text} ({self.why})" if self.why else text

    def check(self, value: Any, name: str) -> int:
        """``int(value)``, or a ConfigError naming ``name``."""
        if _is_bool(value) or not isinstance(value, numbers.Integral):
            raise bad_type(name, value, self.describe())
        too_high = self.hi is not None and value > self.hi
        if value < self.lo or too_high or (self.even and value % 2):
            raise out_of_range(name, value, self.describe())
        return int(value)


@dataclass(frozen=True)
class Choice:
    """One string out of a fixed set."""

    options: tuple[str, ...]

    def describe(self) -> str:
        return "one of " + ", ".join(repr(option) for option in self.options)

    def check(self, value: Any, name: str) -> str:
        """``value``, or a ConfigError naming ``name``."""
        if not isinstance(value, str):
            raise bad_type(name, value, self.describe())
        if value not in self.options:
            raise not_accepted(name, value, self.describe())
        return value


@dataclass(frozen=True)
class Bool:
    """A boolean."""

    def describe(self) -> str:
        return "true or false"

    def check(self, value: Any, name: str) -> bool:
        """``value``, or a ConfigError naming ``name``."""
        if not isinstance(value, bool):
            raise bad_type(name, value, self.describe())
        return value


@dataclass(frozen=True)
class Text:
    """A string matching a pattern (``what`` says which in messages)."""

    pattern: re.Pattern
    what: str

    def describe(self) -> str:
        return self.what

    def check(self, value: Any, name: str) -> str:
        """``value``, or a ConfigError naming ``name``."""
        if not isinstance(value, str):
            raise bad_type(name, value, self.describe())
        if not self.pattern.fullmatch(value):
            raise not_accepted(name, value, self.what)
        return value
