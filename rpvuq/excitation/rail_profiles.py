"""Rail profiles R(x) with smooth R'(x), R''(x); the six-rail :class:`RailSet`; wheel motion.

What R means
------------
R(x) is the deviation of a rail's running surface from its nominal line, along the rail's contact
direction (``rpvuq.models.body``): +z for ``*_top`` and ``*_bottom`` rails, +y
for ``*_side`` rails, in m, at launcher position x [m] (rails run from x = 0 to 16 m). A wheel that
follows a rigid rail is displaced by R(x(t)) along that axis, so it moves with

    dR/dt = v R',        D²R/Dt² = a R' + v² R''                       (study, eq. 3)

for the vehicle's speed v(t) and acceleration a(t) (:func:`wheel_support_motion`).

Profiles
--------
Every profile has ``evaluate(x) -> (R, R_x, R_xx)`` [m, -, 1/m] for ``x`` of any shape:

- :class:`TrigSeriesProfile` — a finite trigonometric series (what the spectral and the
  Karhunen–Loève generators produce); derivatives are exact (term by term).
- :class:`HermiteGridProfile` — R, R', R'' exact at uniform stations (from the FFT), quintic
  Hermite in between: what :func:`~rpvuq.excitation.unevenness.generate_rail_set` returns, as
  fast as a table look-up and within ~1e-4 of the series in R''.
- :class:`SplineProfile` — a measured, sampled profile, smoothed by a cubic smoothing spline, so
  that measurement noise does not explode in R''. Smoothing rule: ``"gcv"`` (the class's
  default; the penalty λ of ``scipy.interpolate.make_smoothing_spline`` chosen by generalised
  cross-validation), a cut-off wavelength λ_s [m], or ``"none"`` (interpolation, not-a-knot
  cubic spline). For a cut-off, λ = (λ_s / 2π)⁴ / Δx̄ with Δx̄ the mean station spacing:
  scipy's spline minimises Σ (z_i − R(x_i))² + λ ∫ R''² dx, whose transfer function on
  *uniform* samples at spacing Δx is H(Ω) ≈ 1 / (1 + λ Δx Ω⁴) = 1 / (1 + (Ω/Ω_s)⁴), 1/2 at
  Ω_s = 2π/λ_s (0.9412 at 2 λ_s, 0.9961 at 4 λ_s; measured on sines within 1e-3). The rule
  assumes uniform spacing: on randomly spaced stations of the same mean spacing a sine at λ_s
  comes out at 0.65 instead of 0.5 of its amplitude. Outside the sampled range the profile
  continues along its end tangent (R' continuous, R'' = 0).
- :class:`ShapedProfile` — ``envelope(x) · base(x) + Σ defects(x)`` with exact product-rule
  derivatives; :class:`SmoothStepEnvelope` (quintic C² ramp, e.g. worse towards the launcher's
  end), :class:`CosineDefect` (raised-cosine dip or bump, C¹: R'' steps at its ends),
  :class:`GaussianDefect` (C∞ bump/dip) and :class:`JointDefect` (C² smoothed step between rail
  segments, optionally with a dip).

File format (``data/rails/``)
-----------------------------
CSV, one header line naming the columns with units, then one row per station:
``x [m],port_top [m],port_bottom [m],...`` — ``x`` first and strictly increasing, then any subset
of the six rail names of :data:`rpvuq.models.body.RAILS`; units ``m``, ``mm`` or ``um``
(converted to m). Empty or ``nan`` cells are missing samples (dropped for that rail; each rail
needs >= 5 valid ones). Lines starting with ``#`` are comments; a UTF-8 byte order mark is
accepted.
"""

import csv
import functools
import io
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

from rpvuq.constants import MAX_RAIL_UNEVENNESS, RAILS
from rpvuq.errors import ConfigError, show_value
from rpvuq.files import read_text
from rpvuq.paths import data_path

__all__ = [
    "DEFAULT_RAIL_FILE",
    "CosineDefect",
    "GaussianDefect",
    "HermiteGridProfile",
    "JointDefect",
    "RailSet",
    "ShapedProfile",
    "SmoothStepEnvelope",
    "SplineProfile",
    "TrigSeriesProfile",
    "load_rail_set",
    "read_rail_csv",
    "support_motion_of_wheels",
    "wheel_support_motion",
    "write_rail_csv",
]

DEFAULT_RAIL_FILE = data_path("rails", "rail_profiles.csv")
"""The bundled synthetic six-rail set (see ``data/rails/README.md``)."""

_UNITS = {"m": 1.0, "mm": 1e-3, "um": 1e-6, "µm": 1e-6}
_CHUNK = 8192


def _as_positions(x):
    x = np.asarray(x, dtype=float)
    if not np.all(np.isfinite(x)):
        raise ConfigError("positions x must be finite numbers [m]")
    return x


# --- trigonometric series ------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class TrigSeriesProfile:
    """R(x) = Σ_m c_m cos(Ω_m x) + s_m sin(Ω_m x), derivatives term by term (exact).

    Parameters
    ----------
    omega : array_like, shape (m,)
        Wavenumbers Ω_m [rad/m] ≥ 0.
    cos_coef, sin_coef : array_like, shape (m,)
        Coefficients [m].
    """

    omega: np.ndarray
    cos_coef: np.ndarray
    sin_coef: np.ndarray

    def __post_init__(self):
        om = np.array(self.omega, dtype=float).ravel()
        c = np.array(self.cos_coef, dtype=float).ravel()
        s = np.array(self.sin_coef, dtype=float).ravel()
        if not (om.shape == c.shape == s.shape):
            raise ConfigError(
                f"TrigSeriesProfile: omega {om.shape}, cos_coef {c.shape}, sin_coef {s.shape} "
                "must have one shape"
            )
        for a in (om, c, s):
            a.setflags(write=False)
        object.__setattr__(self, "omega", om)
        object.__setattr__(self, "cos_coef", c)
        object.__setattr__(self, "sin_coef", s)
        # columns: R, R', R'' contributions of cos(Ωx) and sin(Ωx)
        w = om
        ccol = np.stack([c, w * s, -(w**2) * c], axis=1)
        scol = np.stack([s, -w * c, -(w**2) * s], axis=1)
        object.__setattr__(self, "_ccol", ccol)
        object.__setattr__(self, "_scol", scol)

    def evaluate(self, x):
        """R [m], R' [-], R'' [1/m] at ``x`` [m] (any shape)."""
        x = _as_positions(x)
        flat = x.ravel()
        out = np.empty((flat.size, 3))
        for i in range(0, flat.size, _CHUNK):
            ph = np.multiply.outer(flat[i : i + _CHUNK], self.omega)
            out[i : i + _CHUNK] = np.cos(ph) @ self._ccol + np.sin(ph) @ self._scol
        return tuple(out[:, j].reshape(x.shape) for j in range(3))


@dataclass(frozen=True, eq=False)
class HermiteGridProfile:
    """R, R', R'' known at uniform stations, quintic Hermite in between (C² overall).

    What the spectral generator hands out: the FFT gives R, R', R'' exactly at the stations, and
    the quintic Hermite interpolant through (R, R', R'') at both ends of each step h follows the
    series closely: for a sine of wavenumber κ with κh = 0.25 (a 0.25 m wavelength at 0.01 m,
    the default band's shortest) the errors are 5e-9, 7e-8 and 2e-6 relative to A, κA and κ²A
    in R, R' and R''; ten times less for a 0.5 m wavelength. Outside the stations the profile
    continues along its end tangent.

    Parameters
    ----------
    x0, spacing : float
        First station and step [m].
    r, r_x, r_xx : array_like, shape (n,)
        R [m], R' [-], R'' [1/m] at the stations, n ≥ 2.
    """

    x0: float
    spacing: float
    r: np.ndarray
    r_x: np.ndarray
    r_xx: np.ndarray

    def __post_init__(self):
        arrs = [np.array(a, dtype=float).ravel() for a in (self.r, self.r_x, self.r_xx)]
        if arrs[0].size < 2 or not (arrs[0].shape == arrs[1].shape == arrs[2].shape):
            raise ConfigError("HermiteGridProfile: r, r_x, r_xx must be 1-D, equal, >= 2 long")
        if not (np.isfinite(self.spacing) and self.spacing > 0):
            raise ConfigError(f"spacing = {self.spacing!r} m, accepted > 0")
        for name, a in zip(("r", "r_x", "r_xx"), arrs, strict=True):
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        h = float(self.spacing)
        p0, p1 = arrs[0][:-1], arrs[0][1:]
        d0, d1 = h * arrs[1][:-1], h * arrs[1][1:]
        s0, s1 = h * h * arrs[2][:-1], h * h * arrs[2][1:]
        dp = p1 - p0
        a3 = 10 * dp - 6 * d0 - 4 * d1 - 1.5 * s0 + 0.5 * s1
        a4 = -15 * dp + 8 * d0 + 7 * d1 + 1.5 * s0 - s1
        a5 = 6 * dp - 3 * d0 - 3 * d1 - 0.5 * s0 + 0.5 * s1
        coef = np.stack([p0, d0, 0.5 * s0, a3, a4, a5], axis=1)  # (n-1, 6)
        object.__setattr__(self, "_coef", coef)

    @property
    def x_end(self) -> float:
        """Last station [m]."""
        return self.x0 + self.spacing * (self.r.size - 1)

    def evaluate(self, x):
        """R [m], R' [-], R'' [1/m] at ``x`` [m] (any shape)."""
        x = _as_positions(x)
        h = self.spacing
        u = (np.clip(x, self.x0, self.x_end) - self.x0) / h
        i = np.clip(np.floor(u).astype(np.int64), 0, self.r.size - 2)
        t = u - i
        a = self._coef[i]  # (..., 6)
        a0, a1, a2, a3, a4, a5 = (a[..., k] for k in range(6))
        p = a0 + t * (a1 + t * (a2 + t * (a3 + t * (a4 + t * a5))))
        dp = a1 + t * (2 * a2 + t * (3 * a3 + t * (4 * a4 + t * 5 * a5)))
        ddp = 2 * a2 + t * (6 * a3 + t * (12 * a4 + t * 20 * a5))
        r, r1, r2 = p, dp / h, ddp / (h * h)
        below, above = x < self.x0, x > self.x_end
        r = np.where(below, self.r[0] + self.r_x[0] * (x - self.x0), r)
        r = np.where(above, self.r[-1] + self.r_x[-1] * (x - self.x_end), r)
        r1 = np.where(below, self.r_x[0], np.where(above, self.r_x[-1], r1))
        r2 = np.where(below | above, 0.0, r2)
        return r, r1, r2


# --- measured profiles ---------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class SplineProfile:
    """A sampled profile smoothed by a cubic smoothing spline (see the module docstring).

    Parameters
    ----------
    x : array_like, shape (n,)
        Strictly increasing stations [m], n ≥ 5.
    z : array_like, shape (n,)
        Measured R at ``x`` [m].
    smoothing : "gcv", "none" or float
        Smoothing rule: GCV, interpolation, or the cut-off wavelength λ_s [m] (> 0).
    """

    x: np.ndarray
    z: np.ndarray
    smoothing: object = "gcv"
    # (spline, R', R'', R and R' at the ends), fitted when first evaluated: reading and
    # checking a rail file (``rpvuq check``) does not need the fit nor scipy.interpolate
    _fit: tuple | None = field(default=None, init=False, repr=False)

    def __post_init__(self):
        x = np.array(self.x, dtype=float).ravel()
        z = np.array(self.z, dtype=float).ravel()
        if x.size < 5 or z.shape != x.shape:
            raise ConfigError(
                f"SplineProfile: x {x.shape} and z {z.shape} must be 1-D, equal, >= 5 samples"
            )
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(z))):
            raise ConfigError("SplineProfile: x and z must be finite")
        if np.any(np.diff(x) <= 0):
            raise ConfigError("SplineProfile.x is not accepted: it must be strictly increasing")
        sm = self.smoothing
        if isinstance(sm, str):
            if sm not in ("gcv", "none"):
                raise ConfigError(
                    f"smoothing = {sm!r} is not accepted; accepted: 'gcv', 'none' or a cut-off "
                    "wavelength > 0 [m]"
                )
        else:
            lam_s = float(sm)
            if not (np.isfinite(lam_s) and lam_s > 0):
                raise ConfigError(f"smoothing = {sm!r} [m] is not accepted; accepted: > 0")
        for a in (x, z):
            a.setflags(write=False)
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "z", z)

    def _fitted(self):
        """The spline of the smoothing rule, its derivatives and the end values."""
        if self._fit is None:
            from scipy.interpolate import CubicSpline, make_smoothing_spline

            x, z, sm = self.x, self.z, self.smoothing
            if isinstance(sm, str) and sm == "gcv":
                spl = make_smoothing_spline(x, z)
            elif isinstance(sm, str):  # "none"
                spl = CubicSpline(x, z, bc_type="not-a-knot")
            else:
                dx = (x[-1] - x[0]) / (x.size - 1)
                spl = make_smoothing_spline(x, z, lam=(float(sm) / (2 * np.pi)) ** 4 / dx)
            d1 = spl.derivative(1)
            ends = np.array([x[0], x[-1]])
            fit = (spl, d1, spl.derivative(2), spl(ends), d1(ends))
            object.__setattr__(self, "_fit", fit)
        return self._fit

    def evaluate(self, x):
        """R [m], R' [-], R'' [1/m] at ``x`` [m] (any shape); tangent continuation outside."""
        x = _as_positions(x)
        spline, d1, d2, end_r, end_s = self._fitted()
        x0, x1 = self.x[0], self.x[-1]
        xc = np.clip(x, x0, x1)
        r = spline(xc)
        r1 = d1(xc)
        r2 = d2(xc)
        below, above = x < x0, x > x1
        r = np.where(below, end_r[0] + end_s[0] * (x - x0), r)
        r = np.where(above, end_r[1] + end_s[1] * (x - x1), r)
        r2 = np.where(below | above, 0.0, r2)
        return np.asarray(r, dtype=float), np.asarray(r1, dtype=float), np.asarray(r2, float)


# --- envelopes and defects -----------------------------------------------------------------------
def _smoothstep(t):
    """Quintic smoothstep S(t) = 6t⁵ − 15t⁴ + 10t³ on [0, 1] (C²), with S', S''."""
    t = np.clip(t, 0.0, 1.0)
    s = t**3 * (10 - 15 * t + 6 * t * t)
    s1 = 30 * t * t * (1 - t) ** 2
    s2 = 60 * t * (1 - t) * (1 - 2 * t)
    return s, s1, s2


@dataclass(frozen=True)
class SmoothStepEnvelope:
    """Amplitude envelope e(x): ``value_start`` before ``x_start``, ``value_end`` after ``x_end``,
    a quintic (C²) ramp in between. E.g. ``SmoothStepEnvelope(10.0, 16.0, 1.0, 1.6)``: the rail
    gets 60 % rougher over the last 6 m of the launcher (the study found the end of the launcher
    the place that matters).
    """

    x_start: float
    x_end: float
    value_start: float = 1.0
    value_end: float = 1.5

    def __post_init__(self):
        if not (np.isfinite(self.x_start) and np.isfinite(self.x_end)) or (
            self.x_end <= self.x_start
        ):
            raise ConfigError(
                f"envelope x_end = {self.x_end!r} is not accepted; accepted: > x_start = "
                f"{self.x_start!r}"
            )
        if not (self.value_start >= 0 and self.value_end >= 0):
            raise ConfigError("envelope values must be >= 0")

    def evaluate(self, x):
        """e [-], e' [1/m], e'' [1/m²] at ``x`` [m]."""
        x = _as_positions(x)
        span = self.x_end - self.x_start
        s, s1, s2 = _smoothstep((x - self.x_start) / span)
        d = self.value_end - self.value_start
        return self.value_start + d * s, d * s1 / span, d * s2 / span**2


@dataclass(frozen=True)
class CosineDefect:
    """Raised-cosine defect centred at ``position`` [m] over ``length`` [m]:
    R = (amplitude/2)(1 − cos(2π(x − x₀)/length)) for x₀ ≤ x ≤ x₀ + length, x₀ = position −
    length/2; ``amplitude`` [m] > 0 a bump, < 0 a dip. C¹ (R'' steps by ±2π² amplitude/length²
    at the ends).
    """

    position: float
    length: float
    amplitude: float

    def __post_init__(self):
        if not (np.isfinite(self.length) and self.length > 0):
            raise ConfigError(f"defect length = {self.length!r} m, accepted > 0")

    def evaluate(self, x):
        x = _as_positions(x)
        k = 2 * np.pi / self.length
        u = x - (self.position - 0.5 * self.length)
        inside = (u >= 0) & (u <= self.length)
        a = 0.5 * self.amplitude
        r = np.where(inside, a * (1 - np.cos(k * u)), 0.0)
        r1 = np.where(inside, a * k * np.sin(k * u), 0.0)
        r2 = np.where(inside, a * k * k * np.cos(k * u), 0.0)
        return r, r1, r2


@dataclass(frozen=True)
class GaussianDefect:
    """Gaussian bump (``amplitude`` > 0) or dip: amplitude·exp(−(x − position)²/(2 width²))."""

    position: float
    width: float
    amplitude: float

    def __post_init__(self):
        if not (np.isfinite(self.width) and self.width > 0):
            raise ConfigError(f"defect width = {self.width!r} m, accepted > 0")

    def evaluate(self, x):
        x = _as_positions(x)
        u = (x - self.position) / self.width
        g = self.amplitude * np.exp(-0.5 * u * u)
        return g, -u * g / self.width, (u * u - 1) * g / self.width**2


@dataclass(frozen=True)
class JointDefect:
    """Joint between two rail segments at ``position`` [m]: a C² smoothed step of height
    ``step`` [m] (the following segment sits higher by ``step``) over ``length`` [m], centred at
    ``position``, plus an optional raised-cosine ``dip`` [m] (> 0 deepens) over the same length.
    """

    position: float
    step: float
    length: float = 0.1
    dip: float = 0.0

    def __post_init__(self):
        if not (np.isfinite(self.length) and self.length > 0):
            raise ConfigError(f"joint length = {self.length!r} m, accepted > 0")

    def evaluate(self, x):
        x = _as_positions(x)
        s, s1, s2 = _smoothstep((x - self.position) / self.length + 0.5)
        r = self.step * s
        r1 = self.step * s1 / self.length
        r2 = self.step * s2 / self.length**2
        if self.dip:
            d = CosineDefect(self.position, self.length, -self.dip).evaluate(x)
            r, r1, r2 = r + d[0], r1 + d[1], r2 + d[2]
        return r, r1, r2


@dataclass(frozen=True, eq=False)
class ShapedProfile:
    """``envelope(x) · base(x) + Σ defects(x)`` with exact product-rule derivatives.

    Parameters
    ----------
    base : profile
        Anything with ``evaluate(x) -> (R, R_x, R_xx)``.
    envelope : SmoothStepEnvelope or None
        Amplitude envelope (``None``: 1).
    defects : sequence
        Defects added to the enveloped field.
    """

    base: object
    envelope: object = None
    defects: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "defects", tuple(self.defects))

    def evaluate(self, x):
        x = _as_positions(x)
        b, b1, b2 = self.base.evaluate(x)
        if self.envelope is not None:
            e, e1, e2 = self.envelope.evaluate(x)
            b, b1, b2 = e * b, e1 * b + e * b1, e2 * b + 2 * e1 * b1 + e * b2
        for d in self.defects:
            r, r1, r2 = d.evaluate(x)
            b, b1, b2 = b + r, b1 + r1, b2 + r2
        return b, b1, b2


# --- the rail set --------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class RailSet:
    """One profile per rail (a subset of :data:`~rpvuq.models.body.RAILS`, usually all six).

    Attributes
    ----------
    profiles : Mapping[str, profile]
        Rail name -> profile with ``evaluate(x) -> (R, R_x, R_xx)``.
    x_range : tuple of float
        Stations the profiles were measured or generated over [m] (e.g. (0, 16); read from a
        file, where every rail has samples: the intersection of their sampled ranges); outside,
        grid and measured profiles continue along their end tangent (R'' = 0), exact
        trigonometric series continue as themselves (periodic with the FFT period).
    kind : str
        ``"generated"`` or ``"measured"``.
    description : str
        Where the set comes from.
    """

    profiles: Mapping[str, object]
    x_range: tuple = (0.0, 16.0)
    kind: str = "generated"
    description: str = ""

    def __post_init__(self):
        unknown = [r for r in self.profiles if r not in RAILS]
        if unknown:
            raise ConfigError(f"rails {unknown} are not accepted; accepted: {RAILS}")
        if not self.profiles:
            raise ConfigError("a RailSet needs at least one rail profile")
        ordered = {r: self.profiles[r] for r in RAILS if r in self.profiles}
        object.__setattr__(self, "profiles", MappingProxyType(ordered))
        object.__setattr__(self, "x_range", (float(self.x_range[0]), float(self.x_range[1])))

    @property
    def rails(self) -> tuple:
        """Rail names held, in :data:`RAILS` order."""
        return tuple(self.profiles)

    def profile(self, rail: str):
        """The profile of ``rail``."""
        if rail not in self.profiles:
            raise ConfigError(f"rail = {rail!r} is not accepted; accepted: {self.rails}")
        return self.profiles[rail]

    def evaluate(self, rail: str, x):
        """R [m], R' [-], R'' [1/m] of ``rail`` at positions ``x`` [m] of any shape."""
        return self.profile(rail).evaluate(x)

    def sample(self, x):
        """R, R', R'' of every rail at 1-D ``x``: array (n_rails, 3, n_x)."""
        x = _as_positions(x)
        return np.stack([np.stack(self.evaluate(r, x)) for r in self.rails])

    def to_csv(self, path, spacing=0.01):
        """Write R of every rail at stations over :attr:`x_range` (``spacing`` [m]) as CSV."""
        n = round((self.x_range[1] - self.x_range[0]) / spacing) + 1
        x = np.linspace(self.x_range[0], self.x_range[1], n)
        write_rail_csv(path, x, {r: self.evaluate(r, x)[0] for r in self.rails})


def _parse_header(path, i, cell):
    cell = cell.strip()
    if "[" in cell and cell.endswith("]"):
        name, unit = cell[:-1].split("[", 1)
        name, unit = name.strip(), unit.strip()
    else:
        name, unit = cell, ""
    if unit not in _UNITS:
        raise ConfigError(
            f"{path}: column {i + 1} {cell!r}: unit {unit!r} is not accepted; accepted: "
            f"{tuple(_UNITS)}, written as 'name [unit]' (e.g. 'x [m]', 'port_top [mm]')"
        )
    return name, _UNITS[unit]


def read_rail_csv(path):
    """Read a rail-profile CSV (module docstring).

    Errors (:class:`ConfigError`) name the file and, where it applies, the line and the column:
    a column without a unit, a file that is not comma-separated, a row with the wrong number of
    cells, a cell that is not a number, stations that are not strictly increasing. A UTF-8 byte
    order mark is accepted.

    Returns
    -------
    x : ndarray, shape (n,)
        Stations [m].
    z : dict[str, ndarray of shape (n,)]
        Profile of each rail [m], ``nan`` where missing.
    """
    path = Path(path)
    text = read_text(path, what="rail profile file").removeprefix("\ufeff")
    try:
        reader = csv.reader(io.StringIO(text, newline=""))
        rows = [
            (reader.line_num, r)
            for r in reader
            if r and "".join(r).strip() and not r[0].lstrip().startswith("#")
        ]
    except csv.Error as exc:  # e.g. a cell over the csv module's field limit
        raise ConfigError(f"{path}: not a rail CSV: {exc}") from None
    if not rows:
        raise ConfigError(f"{path}: empty; accepted: a header line 'x [m],<rail> [m],...' + rows")
    head_line, head = rows[0]
    if len(head) == 1 and (";" in head[0] or "\t" in head[0]):
        sep = "semicolons" if ";" in head[0] else "tabs"
        raise ConfigError(
            f"{path}: line {head_line} is separated by {sep}; accepted: comma-separated "
            "columns ('x [m],port_top [m],...', '.' as the decimal point)"
        )
    header = [_parse_header(path, i, c) for i, c in enumerate(head)]
    if header[0][0] != "x":
        raise ConfigError(f"{path}: the first column must be 'x [m]', got {head[0]!r}")
    names = [h[0] for h in header[1:]]
    bad = [n for n in names if n not in RAILS]
    if bad or len(set(names)) != len(names):
        raise ConfigError(
            f"{path}: rail columns {names} are not accepted; accepted: distinct names of {RAILS}"
        )
    if len(rows) < 6:
        raise ConfigError(
            f"{path}: {len(rows) - 1} rows of data; accepted: a header line and >= 5 rows"
        )
    data = np.empty((len(rows) - 1, len(header)))
    for k, (line, r) in enumerate(rows[1:]):
        if len(r) != len(header):
            raise ConfigError(
                f"{path}: line {line} has {len(r)} cells; accepted: {len(header)}, one per "
                f"header column ({', '.join(c.strip() for c in head)})"
            )
        for j, c in enumerate(r):
            c = c.strip()
            try:
                data[k, j] = float(c) if c else np.nan
            except ValueError:
                data[k, j] = np.inf  # reported below, as a cell that is not a finite number
            if np.isinf(data[k, j]):
                raise ConfigError(
                    f"{path}: line {line}, column {show_value(head[j].strip())}: "
                    f"{show_value(c)} is not a finite number; accepted: a decimal number, or "
                    "empty / nan for a missing sample"
                ) from None
    x = data[:, 0] * header[0][1]
    lines = [line for line, _ in rows[1:]]
    if not np.all(np.isfinite(x)):
        k = int(np.flatnonzero(~np.isfinite(x))[0])
        raise ConfigError(f"{path}: line {lines[k]}: x is missing; accepted: a finite number [m]")
    dx = np.diff(x)
    if np.any(dx <= 0):
        k = int(np.flatnonzero(dx <= 0)[0]) + 1
        raise ConfigError(
            f"{path}: line {lines[k]}: x = {x[k]:.9g} m after {x[k - 1]:.9g} m; accepted: x "
            "strictly increasing"
        )
    return x, {n: data[:, i + 1] * header[i + 1][1] for i, n in enumerate(names)}


def write_rail_csv(path, x, z: Mapping):
    """Write stations ``x`` [m] and profiles ``z`` (rail -> (n,) [m]) as a rail CSV."""
    path = Path(path)
    rails = [r for r in RAILS if r in z]
    cols = [np.asarray(x, dtype=float)] + [np.asarray(z[r], dtype=float) for r in rails]
    header = "x [m]," + ",".join(f"{r} [m]" for r in rails)
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=header, comments="", fmt="%.9f")


@functools.lru_cache(maxsize=8)
def _load_cached(path: str, mtime_ns: int, smoothing, rails):
    x, z = read_rail_csv(path)
    chosen = rails if rails is not None else tuple(z)
    profiles = {}
    lo, hi = x[0], x[-1]
    for r in chosen:
        if r not in z:
            raise ConfigError(f"rail {r!r} is not in {path}; it holds {tuple(z)}")
        ok = np.isfinite(z[r])
        if ok.sum() < 5:
            raise ConfigError(
                f"{path}: rail {r!r} has {int(ok.sum())} valid samples; accepted: >= 5 (empty or "
                "nan cells are missing samples)"
            )
        largest = float(np.max(np.abs(z[r][ok])))
        if largest > MAX_RAIL_UNEVENNESS:
            raise ConfigError(
                f"{path}: rail {r!r}: |R| up to {largest:.6g} m; accepted: |R| <= "
                f"{MAX_RAIL_UNEVENNESS:g} m (rail unevenness)"
            )
        profiles[r] = SplineProfile(x[ok], z[r][ok], smoothing=smoothing)
        # the set covers where every rail has samples (past its last one a rail is flat)
        lo, hi = max(lo, x[ok][0]), min(hi, x[ok][-1])
    return RailSet(profiles, x_range=(lo, hi), kind="measured", description=f"read from {path}")


def load_rail_set(path=None, *, smoothing=0.12, rails: Sequence[str] | None = None) -> RailSet:
    """Read a rail CSV into a :class:`RailSet` of smoothed :class:`SplineProfile` s.

    Parameters
    ----------
    path : path-like, optional
        The CSV (default: the bundled synthetic set, :data:`DEFAULT_RAIL_FILE`).
    smoothing : float, "gcv" or "none"
        Smoothing rule of :class:`SplineProfile`. Default: cut-off wavelength λ_s = 0.12 m
        (Ω_s = 52 rad/m, 333 Hz at 40 m/s; transfer 0.95 at the 0.25 m end of the bundled
        set's band), chosen for the bundled set (0.01 m stations, 1 µm noise) as the cut-off
        with the smallest RMS error of R'' against the clean field it was made from.
    rails : sequence of str, optional
        Rails to keep (default: every rail in the file).

    Notes
    -----
    The R'' of measured data is band-limited: the spline keeps wavenumbers below Ω_s (half at
    Ω_s) and loses what lies above, where noise swamps the curvature of sampled data. For the
    bundled set (``experiments/rails/make_rail_profiles.py``) the smoothed R'' has 0.83–0.90
    of the standard deviation of the clean generated field's R'' (correlation 0.89–0.97; the
    rest is the defects' curvature above Ω_s: joint, dip and bump edges), and the peak support
    acceleration |D²R/Dt²| at port_top over a 0 → 40 m/s run is 48.4 m/s² against 48.3 m/s²
    for the clean field (the other rails' peaks, set by R'' jumps at the C¹ ends of their joint
    dips and by a 0.05 m bump, come out 15–25 % low; ``experiments/rails/smoothing_study.py``).
    Noisier data need a longer cut-off (5 µm noise at 0.01 m: 0.15–0.2 m, correlation with the
    clean R'' then ≤ 0.88), and a defect-free field band-limited to 25 rad/m is better served by
    a cut-off just above its band (0.2 m); for a generated field use
    :func:`~rpvuq.excitation.unevenness.generate_rail_set` (exact derivatives).

    The result is cached per (file, modification time, smoothing, rails): RailSets are immutable.
    """
    path = DEFAULT_RAIL_FILE if path is None else Path(path)
    if isinstance(smoothing, str):
        key = smoothing
    else:
        try:
            key = float(smoothing)
        except (TypeError, ValueError):
            raise ConfigError(
                f"smoothing = {smoothing!r} is not accepted; accepted: 'gcv', 'none' or a "
                "cut-off wavelength > 0 [m]"
            ) from None
    path = Path(path).resolve()
    if not path.is_file():
        raise ConfigError(f"rail profile file {str(path)!r} does not exist")
    mtime = path.stat().st_mtime_ns
    return _load_cached(str(path), mtime, key, None if rails is None else tuple(rails))


# --- support motion at the wheels ----------------------------------------------------------------
def wheel_support_motion(rail_set: RailSet, wheel_rails: Sequence[str], x, v, a):
    """Displacement, velocity and acceleration of rigid-rail support at each wheel.

    Parameters
    ----------
    rail_set : RailSet
    wheel_rails : sequence of str, length n_wheels
        Rail each wheel runs on (e.g. ``[rail_of_wheel(w) for w in WHEELS]``).
    x : array_like, shape (n_wheels, nt)
        Wheel positions on the launcher [m] (front and rear wheels of a rail read the same
        profile at their own positions, hence their time lag).
    v, a : array_like, shape (nt,) (or broadcastable to ``x``)
        The vehicle's speed [m/s] and acceleration [m/s²] along x.

    Returns
    -------
    R, dR_dt, d2R_dt2 : ndarray, shape (n_wheels, nt)
        R(x) [m], v R'(x) [m/s] and a R'(x) + v² R''(x) [m/s²].
    """
    x = _as_positions(x)
    wheel_rails = list(wheel_rails)
    if x.ndim != 2 or x.shape[0] != len(wheel_rails):
        raise ConfigError(
            f"x has shape {x.shape}: accepted is (n_wheels, nt) with n_wheels = "
            f"len(wheel_rails) = {len(wheel_rails)}"
        )
    v = np.broadcast_to(np.asarray(v, dtype=float), x.shape)
    a = np.broadcast_to(np.asarray(a, dtype=float), x.shape)
    r = np.empty_like(x)
    r1 = np.empty_like(x)
    r2 = np.empty_like(x)
    for rail in dict.fromkeys(wheel_rails):
        rows = [i for i, w in enumerate(wheel_rails) if w == rail]
        vals = rail_set.evaluate(rail, x[rows])
        r[rows], r1[rows], r2[rows] = vals
    return r, v * r1, a * r1 + v * v * r2


def support_motion_of_wheels(rail_set: RailSet, wheels, s, v, a):
    """:func:`wheel_support_motion` for ``Wheel`` objects of a body model.

    Parameters
    ----------
    wheels : sequence of rpvuq.models.body.Wheel
        Each wheel sits at ``s(t) + wheel.x`` on the launcher.
    s, v, a : array_like, shape (nt,)
        Position of the vehicle's reference point on the launcher [m], its speed [m/s] and
        acceleration [m/s²].
    """
    s = np.asarray(s, dtype=float)
    x = s[None, :] + np.array([w.x for w in wheels], dtype=float)[:, None]
    return wheel_support_motion(rail_set, [w.rail for w in wheels], x, v, a)
