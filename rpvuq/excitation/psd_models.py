"""One-sided power spectral densities of rail (track, road) unevenness.

Convention (every model here)
-----------------------------
``S(Ω)`` is the **one-sided** PSD of the vertical (or contact-direction) profile R(x) in
**m²/(rad/m)** against the spatial angular frequency **Ω in rad/m** (wavelength λ = 2π/Ω), so
that the profile variance in a band is

    σ²(Ω₁, Ω₂) = ∫_{Ω₁}^{Ω₂} S(Ω) dΩ        [m²]

and the whole variance is the integral over Ω ≥ 0. A PSD given per cycles/m, G(n) with
n = Ω/(2π), converts as S(Ω) = G(Ω/2π)/(2π) (the same power in dΩ = 2π dn).

Models and where their constants come from
------------------------------------------
:class:`FRAPSD` — US Federal Railroad Administration track classes 1–6, vertical profile,

    S(Ω) = k A_v Ω_c² / (Ω² (Ω² + Ω_c²)).

The analytic descriptions are those of Hamid, Rasmussen, Baluja and Yang, *Analytical
descriptions of track geometry variations* (FRA report, 1983), fitted to US track in US units.
That report could not be consulted offline; the constants used here are the metric table of the
American track spectra as reproduced in the railway-dynamics literature (W. Zhai, *Vehicle–Track
Coupled Dynamics*) and cross-checked against independent public implementations that cite it: A_v in
cm²·rad/m (class 1 … 6: 1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339), Ω_c = 0.8245 rad/m (the
tabulated value; 2π / 7.62 m = 0.82457 rad/m, the 25 ft wavelength), k = 0.25, PSD in cm²/(rad/m).
Here A_v is stored in **m²·rad/m** (× 1e-4, 1 cm² = 1e-4 m²) so that the PSD comes out in
m²/(rad/m). Published code disagrees on some of these: Ω_c written 0.8242; a class-6 A_v of 3.365e-6
m² (0.03365 cm²); k dropped; German A_v values reused for six "quality classes". k is kept as a
parameter (the implementations that carry it call it a constant and use 0.25; none derives it).

:class:`GermanPSD` — the German (DB, ORE/ERRI B176) spectra for high-speed track,

    S(Ω) = A_v Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²)),

with Ω_c = 0.8246 rad/m, Ω_r = 0.0206 rad/m and A_v = 4.032e-7 m·rad (low interference, good
track) or 1.080e-6 m·rad (high interference). Source: ORE/ERRI B176 as reproduced in the
railway-dynamics literature (Zhai; Guo, Xia, De Roeck & Liu, Comput. Struct. 112–113, 2012);
public code agrees on these four numbers but some of it swaps low and high, writes the low level
as 1.08e-7, or puts Ω_s = 0.438 rad/m (the cross-level break) into the vertical formula; none of
that is done here. Sidedness: the sources integrate the formula over Ω ≥ 0 for the profile
variance, so it is used as a **one-sided** PSD in m²/(rad/m) (low level: 5.5 mm RMS over all
Ω ≥ 0). A reader who holds it to be two-sided (S₂(Ω), −∞ < Ω < ∞) passes ``scale=2`` — the
one-sided equivalent of a two-sided S₂ is 2 S₂.

:class:`PowerLawPSD` and :func:`iso8608_psd` — ISO 8608 (road surface profiles), one-sided
G_d(n) = G_d(n₀)(n/n₀)^(−w) in m³ = m²/(cycles/m), n₀ = 0.1 cycles/m, w = 2; classes A–H have
geometric-mean G_d(n₀) = 16·4^i × 1e-6 m³ (A: 16e-6, B: 64e-6, C: 256e-6, D: 1024e-6,
E: 4096e-6, F: 16384e-6, G: 65536e-6, H: 262144e-6), each class spanning a factor 4 (class A
from 0 to 32e-6) — the values of ISO 8608 Table 1; the standard's text was not available here to
re-check them, a public ISO-8608 generator that cites it uses the same form and n₀.
Converted to rad/m: Ω₀ = 2π n₀ = 0.6283 rad/m and Φ(Ω₀) = G_d(n₀)/(2π); equivalently at
Ω = 1 rad/m, Φ(1) = G_d(n₀)/(2π) (2π·0.1)^w ≈ 1.005e-6 m³ for class A (the ISO's own
angular-frequency table rounds this to 1e-6). The railway use here is "ISO 8608-style": the same
power law applied to a rail.

:class:`TablePSD` — user table (Ω [rad/m], S [m²/(rad/m)]) interpolated linearly in log–log
(a power law between neighbouring points), zero outside the table.

Every model has :meth:`variance` (band integral, analytic where the formula allows) and the
``scale`` factor (multiplies the PSD; the profile scales by √scale).
"""

from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace

import numpy as np

from rpvuq.checks import out_of_range, real
from rpvuq.errors import ConfigError

__all__ = [
    "FRAPSD",
    "FRA_AV_CM2",
    "FRA_OMEGA_C",
    "GERMAN_AV",
    "GERMAN_OMEGA_C",
    "GERMAN_OMEGA_R",
    "ISO8608_CLASSES",
    "ISO8608_N0",
    "GermanPSD",
    "PSDModel",
    "PowerLawPSD",
    "TablePSD",
    "fra_psd",
    "german_psd",
    "iso8608_psd",
    "spectral_moment",
]

FRA_AV_CM2 = {1: 1.2107, 2: 1.0181, 3: 0.6816, 4: 0.5376, 5: 0.2095, 6: 0.0339}
"""FRA vertical-profile roughness A_v [cm²·rad/m] by track class (1 worst … 6 best)."""
FRA_OMEGA_C = 0.8245
"""FRA vertical-profile break frequency Ω_c [rad/m], as tabulated (2π / 25 ft = 2π / 7.62 m =
0.82457 rad/m)."""
FRA_K = 0.25
"""The coefficient k of the metric FRA formula."""
GERMAN_AV = {"low": 4.032e-7, "high": 1.080e-6}
"""German spectra, vertical profile A_v [m·rad] (low / high interference)."""
GERMAN_OMEGA_C = 0.8246
"""German spectra Ω_c [rad/m]."""
GERMAN_OMEGA_R = 0.0206
"""German spectra Ω_r [rad/m]."""
ISO8608_N0 = 0.1
"""ISO 8608 reference spatial frequency n₀ [cycles/m]."""
ISO8608_CLASSES = {c: 16e-6 * 4.0**i for i, c in enumerate("ABCDEFGH")}
"""ISO 8608 geometric-mean G_d(n₀) [m³ = m²/(cycles/m)] of classes A–H (w = 2)."""


def _band(omega_min, omega_max):
    lo = real("omega_min", omega_min, lo=0.0)
    hi = float(omega_max)
    if not (np.isfinite(hi) or hi == np.inf) or hi <= lo:
        raise out_of_range("omega_max", omega_max, f"a number > omega_min = {lo:g} [rad/m]")
    return lo, hi


@dataclass(frozen=True)
class PSDModel:
    """Base of the one-sided unevenness PSDs (m²/(rad/m) against Ω in rad/m).

    Subclasses implement :meth:`_shape` (the PSD before ``scale``) and, where possible,
    :meth:`_antiderivative` (an antiderivative of :meth:`_shape`).
    """

    def __call__(self, omega):
        """PSD at ``omega``.

        Parameters
        ----------
        omega : array_like, any shape
            Spatial angular frequency Ω [rad/m], ≥ 0.

        Returns
        -------
        ndarray, shaped like ``omega``
            S(Ω) [m²/(rad/m)]; ``inf`` where a model is singular at Ω = 0.
        """
        omega = np.asarray(omega, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.scale * self._shape(omega)

    # -- to implement -------------------------------------------------------------------------
    def _shape(self, omega):  # pragma: no cover - abstract
        raise NotImplementedError

    def _antiderivative(self, omega):
        return None

    # -- derived --------------------------------------------------------------------------------
    def variance(self, omega_min, omega_max):
        """Profile variance in the band, ∫ S(Ω) dΩ from ``omega_min`` to ``omega_max`` [m²].

        Analytic for the built-in formulae (quadrature otherwise). Arrays broadcast.
        """
        lo = np.asarray(omega_min, dtype=float)
        hi = np.asarray(omega_max, dtype=float)
        f_hi = self._antiderivative(hi)
        if f_hi is not None:
            with np.errstate(invalid="ignore"):
                out = self.scale * (f_hi - self._antiderivative(lo))
            return np.where(hi > lo, out, 0.0)
        return self.variance_quad(lo, hi)

    def variance_quad(self, omega_min, omega_max):
        """Band variance by adaptive quadrature in log Ω (reference for :meth:`variance`)."""
        lo_b, hi_b = np.broadcast_arrays(
            np.asarray(omega_min, dtype=float), np.asarray(omega_max, dtype=float)
        )
        out = np.zeros(lo_b.shape)
        for idx in np.ndindex(lo_b.shape):
            lo, hi = float(lo_b[idx]), float(hi_b[idx])
            if hi <= lo:
                continue
            if lo <= 0.0:
                raise ConfigError("variance_quad needs omega_min > 0 (log-spaced quadrature)")
            from scipy import integrate

            val, _ = integrate.quad(
                lambda u: float(self(np.exp(u))) * np.exp(u),
                np.log(lo),
                np.log(hi),
                limit=400,
                epsabs=0.0,
                epsrel=1e-9,
            )
            out[idx] = val
        return out

    def rms(self, omega_min, omega_max):
        """Profile RMS in the band [m]."""
        return np.sqrt(self.variance(omega_min, omega_max))

    @property
    def params(self) -> dict:
        """The model's scalar parameters by name (what :func:`fit_psd` may adjust)."""
        return {
            f.name: getattr(self, f.name)
            for f in fields(self)
            if isinstance(getattr(self, f.name), float)
        }

    def with_params(self, **values):
        """A copy with parameters replaced (validated again)."""
        return replace(self, **values)

    def scaled(self, factor):
        """A copy with the PSD multiplied by ``factor`` (the profile by √factor)."""
        return replace(self, scale=self.scale * real("factor", factor, lo=0.0, lo_open=True))


@dataclass(frozen=True)
class FRAPSD(PSDModel):
    """FRA vertical-profile PSD S = scale · k A_v Ω_c² / (Ω²(Ω² + Ω_c²)) [m²/(rad/m)].

    Parameters
    ----------
    A_v : float
        Roughness [m²·rad/m] (the tabulated cm²·rad/m × 1e-4; :func:`fra_psd` looks it up).
    omega_c : float
        Break frequency Ω_c [rad/m], default 0.8245.
    k : float
        Coefficient of the metric form, default 0.25.
    scale : float
        Extra factor on the PSD (default 1).
    """

    A_v: float = FRA_AV_CM2[6] * 1e-4
    omega_c: float = FRA_OMEGA_C
    k: float = FRA_K
    scale: float = 1.0

    def __post_init__(self):
        for name in ("A_v", "omega_c", "k", "scale"):
            object.__setattr__(self, name, real(name, getattr(self, name), lo=0.0, lo_open=True))

    def _shape(self, omega):
        wc2 = self.omega_c**2
        return self.k * self.A_v * wc2 / (omega**2 * (omega**2 + wc2))

    def _antiderivative(self, omega):
        # Ωc²/(Ω²(Ω²+Ωc²)) = 1/Ω² − 1/(Ω²+Ωc²)
        with np.errstate(divide="ignore"):
            return (
                self.k * self.A_v * (-1.0 / omega - np.arctan(omega / self.omega_c) / self.omega_c)
            )


@dataclass(frozen=True)
class GermanPSD(PSDModel):
    """German (ORE/ERRI B176) PSD S = scale · A_v Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²)) [m²/(rad/m)].

    Parameters
    ----------
    A_v : float
        Roughness [m·rad = m²·rad/m] (4.032e-7 low, 1.080e-6 high interference).
    omega_c, omega_r : float
        Break frequencies [rad/m] (0.8246, 0.0206).
    scale : float
        Extra factor on the PSD (``2`` reads the formula as two-sided; default 1, one-sided).
    """

    A_v: float = GERMAN_AV["low"]
    omega_c: float = GERMAN_OMEGA_C
    omega_r: float = GERMAN_OMEGA_R
    scale: float = 1.0

    def __post_init__(self):
        for name in ("A_v", "omega_c", "omega_r", "scale"):
            object.__setattr__(self, name, real(name, getattr(self, name), lo=0.0, lo_open=True))
        if self.omega_r >= self.omega_c:
            raise ConfigError(
                f"omega_r = {self.omega_r} is not accepted; accepted: < omega_c = {self.omega_c}"
            )

    def _shape(self, omega):
        wc2 = self.omega_c**2
        return self.A_v * wc2 / ((omega**2 + self.omega_r**2) * (omega**2 + wc2))

    def _antiderivative(self, omega):
        wc, wr = self.omega_c, self.omega_r
        c = self.A_v * wc**2 / (wc**2 - wr**2)
        return c * (np.arctan(omega / wr) / wr - np.arctan(omega / wc) / wc)


@dataclass(frozen=True)
class PowerLawPSD(PSDModel):
    """Power law S = scale · phi0 (Ω/omega0)^(−w) [m²/(rad/m)].

    Parameters
    ----------
    phi0 : float
        PSD at ``omega0`` [m²/(rad/m) = m³/rad].
    omega0 : float
        Reference frequency [rad/m] (default 1).
    w : float
        Waviness (slope in log–log), default 2.
    scale : float
        Extra factor.
    """

    phi0: float = 1e-6
    omega0: float = 1.0
    w: float = 2.0
    scale: float = 1.0

    def __post_init__(self):
        for name in ("phi0", "omega0", "scale"):
            object.__setattr__(self, name, real(name, getattr(self, name), lo=0.0, lo_open=True))
        w = float(self.w)
        if not np.isfinite(w):
            raise ConfigError(f"w = {self.w!r} is not accepted; accepted: a finite number")
        object.__setattr__(self, "w", w)

    def _shape(self, omega):
        return self.phi0 * (omega / self.omega0) ** (-self.w)

    def _antiderivative(self, omega):
        with np.errstate(divide="ignore"):
            if abs(self.w - 1.0) < 1e-12:
                return self.phi0 * self.omega0 * np.log(omega)
            p = 1.0 - self.w
            return self.phi0 * self.omega0**self.w * omega**p / p


@dataclass(frozen=True, eq=False)
class TablePSD(PSDModel):
    """A user table (Ω, S), log–log linear between points, zero outside.

    Parameters
    ----------
    omega : array_like, shape (n,)
        Strictly increasing Ω [rad/m] > 0, n ≥ 2.
    psd : array_like, shape (n,)
        S(Ω) [m²/(rad/m)] > 0.
    scale : float
        Extra factor.
    """

    omega: np.ndarray = field(default_factory=lambda: np.array([0.1, 10.0]))
    psd: np.ndarray = field(default_factory=lambda: np.array([1e-6, 1e-10]))
    scale: float = 1.0

    def __post_init__(self):
        om = np.array(self.omega, dtype=float).ravel()
        ps = np.array(self.psd, dtype=float).ravel()
        if om.size < 2 or ps.shape != om.shape:
            raise ConfigError(
                f"TablePSD: omega {om.shape} and psd {ps.shape} must be 1-D of equal length >= 2"
            )
        if not (np.all(np.isfinite(om)) and np.all(om > 0) and np.all(np.diff(om) > 0)):
            raise ConfigError("TablePSD.omega is not accepted: finite, > 0, strictly increasing")
        if not (np.all(np.isfinite(ps)) and np.all(ps > 0)):
            raise ConfigError("TablePSD.psd is not accepted: finite and > 0 (log interpolation)")
        om.setflags(write=False)
        ps.setflags(write=False)
        object.__setattr__(self, "omega", om)
        object.__setattr__(self, "psd", ps)
        object.__setattr__(self, "scale", real("scale", self.scale, lo=0.0, lo_open=True))

    def _shape(self, omega):
        lo, hi = self.omega[0], self.omega[-1]
        inside = (omega >= lo) & (omega <= hi)
        lw = np.interp(np.log(np.clip(omega, lo, hi)), np.log(self.omega), np.log(self.psd))
        return np.where(inside, np.exp(lw), 0.0)

    def _antiderivative(self, omega):
        # exact integral of the piecewise power law from omega[0] to omega
        om, ps = self.omega, self.psd
        slope = np.diff(np.log(ps)) / np.diff(np.log(om))  # S ∝ Ω^slope on each segment
        p = slope + 1.0
        seg = np.where(
            np.abs(p) < 1e-12,
            ps[:-1] * om[:-1] * np.log(om[1:] / om[:-1]),
            ps[:-1] * om[:-1] / np.where(np.abs(p) < 1e-12, 1.0, p) * ((om[1:] / om[:-1]) ** p - 1),
        )
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        x = np.clip(np.asarray(omega, dtype=float), om[0], om[-1])
        i = np.clip(np.searchsorted(om, x, side="right") - 1, 0, om.size - 2)
        pi = p[i]
        part = np.where(
            np.abs(pi) < 1e-12,
            ps[i] * om[i] * np.log(x / om[i]),
            ps[i] * om[i] / np.where(np.abs(pi) < 1e-12, 1.0, pi) * ((x / om[i]) ** pi - 1),
        )
        return cum[i] + part

    @property
    def params(self) -> dict:
        return {"scale": self.scale}


def fra_psd(track_class: int, *, k: float = FRA_K, scale: float = 1.0) -> FRAPSD:
    """FRA vertical-profile PSD of ``track_class`` (1 worst … 6 best), in m²/(rad/m)."""
    if track_class not in FRA_AV_CM2:
        raise ConfigError(
            f"track_class = {track_class!r} is not accepted; accepted: {tuple(FRA_AV_CM2)}"
        )
    return FRAPSD(A_v=FRA_AV_CM2[track_class] * 1e-4, omega_c=FRA_OMEGA_C, k=k, scale=scale)


def german_psd(level: str, *, scale: float = 1.0) -> GermanPSD:
    """German high-speed PSD, ``level`` ``"low"`` or ``"high"`` interference, m²/(rad/m)."""
    if level not in GERMAN_AV:
        raise ConfigError(f"level = {level!r} is not accepted; accepted: {tuple(GERMAN_AV)}")
    return GermanPSD(A_v=GERMAN_AV[level], scale=scale)


def iso8608_psd(road_class: str, *, w: float = 2.0, scale: float = 1.0) -> PowerLawPSD:
    """ISO 8608-style power law of class ``"A"`` … ``"H"`` converted to m²/(rad/m).

    G_d(n) = G_d(n₀)(n/n₀)^(−w) [m²/(cycles/m)], n₀ = 0.1 cycles/m, becomes
    S(Ω) = G_d(n₀)/(2π) · (Ω/Ω₀)^(−w) with Ω₀ = 2π n₀ [rad/m].
    """
    if road_class not in ISO8608_CLASSES:
        raise ConfigError(
            f"road_class = {road_class!r} is not accepted; accepted: {tuple(ISO8608_CLASSES)}"
        )
    return PowerLawPSD(
        phi0=ISO8608_CLASSES[road_class] / (2.0 * np.pi),
        omega0=2.0 * np.pi * ISO8608_N0,
        w=w,
        scale=scale,
    )


def spectral_moment(psd, order, omega_min, omega_max):
    """∫ Ω^order S(Ω) dΩ over the band, by quadrature in log Ω.

    ``order`` 0 is the variance of R [m²], 2 of R' [-], 4 of R'' [1/m²].
    """
    lo, hi = _band(omega_min, omega_max)
    if lo <= 0.0:
        raise ConfigError("spectral_moment needs omega_min > 0")
    from scipy import integrate

    val, _ = integrate.quad(
        lambda u: float(psd(np.exp(u))) * np.exp(u * (order + 1)),
        np.log(lo),
        np.log(hi),
        limit=400,
        epsabs=0.0,
        epsrel=1e-10,
    )
    return val


def psd_of(psd, rails) -> Mapping:
    """A rail -> PSDModel mapping from one model or a mapping (internal helper)."""
    if isinstance(psd, Mapping):
        missing = [r for r in rails if r not in psd]
        if missing:
            raise ConfigError(f"psd has no model for rails {missing}; given: {tuple(psd)}")
        return {r: psd[r] for r in rails}
    return dict.fromkeys(rails, psd)
