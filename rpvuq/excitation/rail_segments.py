r"""Rail segments: the unevenness of each rail portion scaled on its own (maintenance what-ifs).

A rail is cut into ``n`` segments of length ``L_s`` along x, from ``x0``; segment ``k`` of rail
``r`` carries a gain ``g_rk >= 0`` (1: as measured or generated, 0: ground perfectly flat,
0.3: ground to 30 % of its unevenness). The scaled profile is

    R̃_r(x) = w_r(x) R_r(x),        w_r(x) = Σ_k g_rk b_k(x),

with a partition of unity ``b_k`` of smooth steps (a C² quintic ramp of width ``ramp`` centred
on each segment boundary: ``b_k = s(x - a_k) - s(x - a_{k+1})``, ``s`` rising from 0 to 1), so
that ``w`` is constant inside a segment away from its ends and R̃ has the continuous R̃' and R̃''
the wheel kinematics ``a R̃' + v² R̃''`` need (product rule:
``R̃' = w R' + w' R``, ``R̃'' = w R'' + 2 w' R' + w'' R``). With all gains equal to g the
profile is exactly g R.

:class:`SegmentedRails` wraps any rails object with ``evaluate(rail, x) -> (R, R', R'')``
(:class:`~rpvuq.excitation.rail_profiles.RailSet`, random rail sets) and has the same method.

Replacing segments by a given profile
-------------------------------------
A segment can also take its unevenness from another profile P (a new or re-laid rail, given as
a rail file): with profile gains ``h_rk`` on the same partition of unity,

    R̃_r(x) = w_r(x) R_r(x) + u_r(x) P_r(x),        u_r(x) = Σ_k h_rk b_k(x),

so a segment with ``g_rk = 0, h_rk = 1`` runs on P, joined to its neighbours across the same
C² ramps as a gain step (inside the ramp the two profiles blend: R̃ = (1 − s) R + s P). The
result is linear in (g, h) jointly, which is what the maintenance study's segment basis uses.
"""

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from rpvuq.checks import Real
from rpvuq.constants import RAILS
from rpvuq.errors import ConfigError

__all__ = ["SegmentedRails", "segment_edges", "smooth_step"]


def smooth_step(u):
    """The C² quintic step: 0 for u <= 0, 1 for u >= 1, 10u³ − 15u⁴ + 6u⁵ between; returns
    (s, s', s'') with respect to u (arrays of the shape of ``u``)."""
    u = np.clip(np.asarray(u, float), 0.0, 1.0)
    s = u**3 * (10.0 - 15.0 * u + 6.0 * u * u)
    ds = 30.0 * u**2 * (1.0 - u) ** 2
    dds = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u)
    return s, ds, dds


def segment_edges(x0: float, length: float, n_segments: int) -> np.ndarray:
    """The n + 1 segment boundaries [m] from ``x0`` in steps of ``length``."""
    return float(x0) + float(length) * np.arange(int(n_segments) + 1)


@dataclass(frozen=True)
class SegmentedRails:
    """Rails whose segments carry gains (module docstring).

    Parameters
    ----------
    rails : object
        ``rails.evaluate(rail, x) -> (R, R', R'')`` [m, -, 1/m], the profiles to scale.
    gains : Mapping[str, array_like]
        Rail name -> gains of its segments, shape (n_segments,), each >= 0; rails not named keep
        gain 1.
    segment_length : float
        L_s [m], > 0.
    x0 : float
        Start of the first segment [m] (default 0). Beyond the segments the first and last gain
        hold.
    ramp : float
        Width of the transition across a boundary [m], in (0, L_s] (default L_s / 10).
    profile : object, optional
        ``profile.evaluate(rail, x) -> (P, P', P'')`` [m, -, 1/m]: the profile that replaced
        segments run on (module docstring); needed with ``profile_gains``.
    profile_gains : Mapping[str, array_like], optional
        Rail name -> weights h of the profile on its segments, shape (n_segments,), each >= 0
        (1 on a replaced segment, 0 elsewhere); rails not named get none of the profile.
    """

    rails: object
    gains: Mapping
    segment_length: float
    x0: float = 0.0
    ramp: float | None = None
    profile: object = None
    profile_gains: Mapping | None = None

    def __post_init__(self):
        if not callable(getattr(self.rails, "evaluate", None)):
            raise ConfigError("rails: expected an object with evaluate(rail, x)")
        length = Real(0.0, lo_open=True, unit="m").check(self.segment_length, "segment_length")
        ramp = length / 10.0 if self.ramp is None else self.ramp
        ramp = Real(0.0, length, lo_open=True, unit="m").check(ramp, "ramp")
        object.__setattr__(self, "ramp", ramp)
        table = _gain_table(self.gains, "gains")
        sizes = {g.size for g in table.values()}
        profile_table = {}
        if self.profile_gains is not None or self.profile is not None:
            if not callable(getattr(self.profile, "evaluate", None)):
                raise ConfigError("profile: expected an object with evaluate(rail, x)")
            if self.profile_gains is None:
                raise ConfigError("profile_gains: needed with a profile (1 on replaced segments)")
            profile_table = _gain_table(self.profile_gains, "profile_gains")
            sizes |= {g.size for g in profile_table.values()}
        if len(sizes) > 1:
            raise ConfigError(
                f"gains, profile_gains: every rail needs the same number of segments, got {sizes}"
            )
        object.__setattr__(self, "gains", table)
        object.__setattr__(self, "profile_gains", profile_table)

    @property
    def n_segments(self) -> int:
        table = self.gains or self.profile_gains
        return next(iter(table.values())).size if table else 0

    def weight(self, rail: str, x):
        """(w, w', w'') of a rail at x [m] (arrays of the shape of x): the weight of its own
        profile (1 on a rail without gains)."""
        if rail not in self.gains:
            x = np.asarray(x, float)
            return np.ones_like(x), np.zeros_like(x), np.zeros_like(x)
        return self._blend(self.gains[rail], x)

    def profile_weight(self, rail: str, x):
        """(u, u', u'') of a rail at x [m]: the weight of the replacement profile (0 on a rail
        without profile gains)."""
        if rail not in self.profile_gains:
            x = np.asarray(x, float)
            return np.zeros_like(x), np.zeros_like(x), np.zeros_like(x)
        return self._blend(self.profile_gains[rail], x)

    def _blend(self, g, x):
        """Σ_k g_k b_k(x) and its two derivatives for segment values g (n,)."""
        x = np.asarray(x, float)
        edges = segment_edges(self.x0, self.segment_length, g.size)[1:-1]  # interior
        w = np.full_like(x, g[0])
        dw = np.zeros_like(x)
        ddw = np.zeros_like(x)
        for k, edge in enumerate(edges):  # step of height g[k+1] - g[k] across each edge
            jump = g[k + 1] - g[k]
            if jump == 0.0:
                continue
            s, ds, dds = smooth_step((x - edge) / self.ramp + 0.5)
            w += jump * s
            dw += jump * ds / self.ramp
            ddw += jump * dds / self.ramp**2
        return w, dw, ddw

    def evaluate(self, rail: str, x):
        """(R̃, R̃', R̃'') of the scaled rail at x [m] (module docstring)."""
        out = _product(self.rails.evaluate(rail, x), self.weight(rail, x))
        if rail in self.profile_gains and np.any(self.profile_gains[rail] != 0.0):
            extra = _product(self.profile.evaluate(rail, x), self.profile_weight(rail, x))
            out = tuple(a + b for a, b in zip(out, extra, strict=True))
        return out


def _product(profile, weight):
    """(w R, (w R)', (w R)'') by the product rule."""
    r, dr, ddr = (np.asarray(v, float) for v in profile)
    w, dw, ddw = weight
    return w * r, w * dr + dw * r, w * ddr + 2.0 * dw * dr + ddw * r


def _gain_table(gains, name: str) -> dict:
    """{rail: gains (n,)} checked: known rails, 1-D finite gains >= 0."""
    table = {}
    for rail, values in dict(gains).items():
        if rail not in RAILS:
            raise ConfigError(f"{name}: rail {rail!r} is not accepted; accepted: {RAILS}")
        g = np.asarray(values, float)
        if g.ndim != 1 or g.size < 1 or not np.all(np.isfinite(g)) or np.any(g < 0):
            raise ConfigError(f"{name}[{rail!r}]: expected a 1-D array of finite gains >= 0")
        table[rail] = g
    return table
