"""The rocket thrust curve: total thrust against time since ignition, linearly interpolated.

A :class:`ThrustCurve` holds the total thrust of the shuttle's rockets, ``F(t)`` [N], sampled at
times ``t`` [s] counted from ignition, and reads it by **linear interpolation** (zero before the
first and after the last sample). Linear interpolation keeps the total impulse exact
(trapezoidal sum) and makes the thrust a piecewise-linear load, which the exact modal integrator
(:func:`rpvuq.dynamics.modal.integrate_modal`) integrates without error when the load samples
contain the curve's knots. The bundled curve, ``data/thrust/thrust.csv``, is synthetic (see
``data/thrust/README.md``; written by ``experiments/transients/make_thrust_curve.py``).
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rpvuq.checks import real
from rpvuq.constants import GRAVITY
from rpvuq.errors import ConfigError
from rpvuq.paths import data_path

__all__ = ["THRUST_CSV", "G", "ThrustCurve", "load_thrust_curve"]

G = GRAVITY  # standard gravity [m/s²], the name this module has used
THRUST_CSV = data_path("thrust", "thrust.csv")
"""The bundled (synthetic) thrust curve."""


def _number(name, value, *, minimum=None, strict=False, maximum=None):
    """:func:`rpvuq.checks.real` under the keywords :mod:`rpvuq.excitation.shear_pin` calls it
    with (one message style for every kernel argument)."""
    return real(name, value, lo=minimum, hi=maximum, lo_open=strict)


@dataclass(frozen=True, eq=False)
class ThrustCurve:
    """Total rocket thrust against time since ignition, linearly interpolated.

    Attributes
    ----------
    time : ndarray, shape (n,)
        Sample times [s] since ignition, strictly increasing, ``time[0] >= 0``.
    thrust : ndarray, shape (n,)
        Thrust [N], ``>= 0``. Zero before ``time[0]`` and after ``time[-1]``.

    Examples
    --------
    >>> c = ThrustCurve([0.0, 0.1, 0.5, 0.6], [0.0, 1000.0, 1000.0, 0.0])
    >>> float(c(0.05)), c.total_impulse
    (500.0, 500.0)
    """

    time: np.ndarray
    thrust: np.ndarray

    def __post_init__(self):
        try:
            t = np.array(self.time, dtype=float)
            f = np.array(self.thrust, dtype=float)
        except (TypeError, ValueError):
            raise ConfigError("thrust curve: time and thrust must be numeric 1-D arrays") from None
        if t.ndim != 1 or f.ndim != 1 or t.size < 2 or t.shape != f.shape:
            raise ConfigError(
                f"thrust curve: time and thrust must be 1-D of equal length >= 2, got "
                f"{np.shape(self.time)} and {np.shape(self.thrust)}"
            )
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(f))):
            raise ConfigError("thrust curve: time and thrust must be finite")
        if t[0] < 0 or np.any(np.diff(t) <= 0):
            raise ConfigError("thrust curve: time must be >= 0 and strictly increasing [s]")
        if np.any(f < 0):
            raise ConfigError("thrust curve: thrust must be >= 0 [N]")
        for name, arr in (("time", t), ("thrust", f)):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    def __call__(self, t):
        """Thrust [N] at times ``t`` [s] (any shape)."""
        return np.interp(np.asarray(t, dtype=float), self.time, self.thrust, left=0.0, right=0.0)

    @property
    def end_time(self) -> float:
        """Last sample time [s]."""
        return float(self.time[-1])

    @property
    def peak(self) -> float:
        """Largest thrust [N]."""
        return float(self.thrust.max())

    @property
    def total_impulse(self) -> float:
        """∫ F dt over the curve [N s] (exact for the linear interpolant)."""
        return float(np.sum(0.5 * (self.thrust[1:] + self.thrust[:-1]) * np.diff(self.time)))

    def impulse(self, t):
        """Impulse ∫₀ᵗ F dτ [N s] at times ``t`` [s] (any shape; exact for the interpolant)."""
        t = np.asarray(t, dtype=float)
        knots = np.concatenate(
            [[0.0], np.cumsum(0.5 * (self.thrust[1:] + self.thrust[:-1]) * np.diff(self.time))]
        )
        tc = np.clip(t, self.time[0], self.time[-1])
        i = np.clip(np.searchsorted(self.time, tc, side="right") - 1, 0, self.time.size - 2)
        h = tc - self.time[i]
        slope = (self.thrust[i + 1] - self.thrust[i]) / (self.time[i + 1] - self.time[i])
        return knots[i] + self.thrust[i] * h + 0.5 * slope * h * h

    def scaled(self, factor) -> "ThrustCurve":
        """The curve with the thrust multiplied by ``factor`` (> 0)."""
        factor = real("factor", factor, lo=0.0, lo_open=True)
        return ThrustCurve(self.time, self.thrust * factor)

    def crossing_time(self, level) -> float:
        """First time [s] at which the thrust exceeds ``level`` [N] (exact linear crossing).

        Returns ``inf`` if it never does. A curve already above ``level`` at its first sample
        crosses at ``time[0]``.
        """
        level = real("level", level, lo=0.0)
        above = self.thrust > level
        if not np.any(above):
            return math.inf
        j = int(np.argmax(above))
        if j == 0:
            return float(self.time[0])
        f0, f1 = self.thrust[j - 1], self.thrust[j]
        t0, t1 = self.time[j - 1], self.time[j]
        return float(t0 + (level - f0) / (f1 - f0) * (t1 - t0))


def load_thrust_curve(path=None) -> ThrustCurve:
    """Read a thrust curve from a CSV file (default: the bundled ``data/thrust/thrust.csv``).

    The file has lines ``time_s,thrust_N``; lines starting with ``#`` and one header line
    are skipped.

    Parameters
    ----------
    path : str or Path, optional
        The CSV file.

    Returns
    -------
    ThrustCurve
    """
    path = THRUST_CSV if path is None else Path(path)
    if not path.is_file():
        raise ConfigError(f"thrust curve file {str(path)!r} does not exist")
    rows = []
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        cells = [c.strip() for c in text.split(",")]
        if len(cells) != 2:
            raise ConfigError(f"thrust curve file {str(path)!r}, line {number}: expected 2 columns")
        if not rows and not _is_number(cells[0]):
            rows.append(None)  # the header line
            continue
        try:
            rows.append((float(cells[0]), float(cells[1])))
        except ValueError:
            raise ConfigError(
                f"thrust curve file {str(path)!r}, line {number}: non-numeric entry {text!r}"
            ) from None
    values = np.array([r for r in rows if r is not None], dtype=float).reshape(-1, 2)
    return ThrustCurve(values[:, 0], values[:, 1])


def _is_number(text) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
