"""Vertical unevenness profile r(x) of the running surface, with r' and r''.

A wheel that follows the rigid running surface at x(t) moves vertically by r(x(t)); its velocity and
acceleration are the total derivatives

    D r / Dt = ẋ r',        D² r / Dt² = ẋ² r'' + ẍ r'

(equation (3) of the source study), so the profile must have a continuous first and a bounded second
derivative. Sampled heights are therefore interpolated by a cubic spline (C², piecewise cubic) with
*clamped* ends (r' = 0 at the first and last sample). Outside the sampled range the surface is flat
at the end heights: r' and r'' are zero there and r' stays continuous across the ends (r'' may jump,
which only makes the profile acceleration step, never an impulse). rpvuq is z up: a positive height
is a bump that lifts the wheel.
"""

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from rpvuq.errors import ConfigError

if TYPE_CHECKING:
    from scipy.interpolate import CubicSpline

__all__ = ["UnevennessProfile", "profile_derivatives"]


@dataclass(frozen=True)
class UnevennessProfile:
    """Sampled running-surface height r(x), interpolated by a clamped cubic spline.

    Parameters
    ----------
    x : array_like, shape (n,)
        Strictly increasing positions along the beam [m], n ≥ 2.
    height : array_like, shape (n,)
        Surface height at ``x`` [m], z up.
    """

    x: np.ndarray
    height: np.ndarray
    _spline: "CubicSpline" = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        x = np.asarray(self.x, dtype=float)
        h = np.asarray(self.height, dtype=float)
        if x.ndim != 1 or x.size < 2:
            raise ConfigError(f"profile.x has shape {x.shape}: accepted is a 1-D array of >= 2")
        if h.shape != x.shape:
            raise ConfigError(
                f"profile.height has shape {h.shape}: accepted is the shape of profile.x {x.shape}"
            )
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(h))):
            raise ConfigError("profile.x and profile.height must be finite numbers")
        if np.any(np.diff(x) <= 0.0):
            raise ConfigError("profile.x is not accepted: it must be strictly increasing")
        x.setflags(write=False)
        h.setflags(write=False)
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "height", h)
        from scipy.interpolate import CubicSpline  # ~0.3 s to import: where a profile is built

        object.__setattr__(self, "_spline", CubicSpline(x, h, bc_type="clamped"))

    def evaluate(self, x):
        """Height and its derivatives at positions ``x``.

        Parameters
        ----------
        x : array_like, any shape
            Positions [m].

        Returns
        -------
        r, r_x, r_xx : ndarray, shaped like ``x``
            Height [m], slope [1] and curvature [1/m].
        """
        x = np.asarray(x, dtype=float)
        inside = (x >= self.x[0]) & (x <= self.x[-1])
        xc = np.clip(x, self.x[0], self.x[-1])
        r = self._spline(xc)
        r_x = np.where(inside, self._spline(xc, 1), 0.0)
        r_xx = np.where(inside, self._spline(xc, 2), 0.0)
        return r, r_x, r_xx


def profile_derivatives(profile, x):
    """r, r', r'' of an optional profile at ``x`` (zeros for ``profile=None``, a flat surface).

    Parameters
    ----------
    profile : UnevennessProfile or None
    x : array_like, any shape
        Positions [m].

    Returns
    -------
    r, r_x, r_xx : ndarray, shaped like ``x``
        [m], [1], [1/m].
    """
    x = np.asarray(x, dtype=float)
    if profile is None:
        zero = np.zeros_like(x)
        return zero, zero.copy(), zero.copy()
    return profile.evaluate(x)
