"""The Kelvin–Voigt brake at the launcher's end: a spring and a dashpot arrest the shuttle.

Brake
-----
At the launcher's end the shuttle (with the RPV, mass ``m``) meets a **Kelvin–Voigt brake**: a
spring ``k_b`` and a dashpot ``c_b`` in parallel, acting on the thrust point, compression only.
With ``x`` the brake stroke (0 at contact, forward positive) and the residual thrust ``F(t)``
the rigid shuttle obeys

    m ẍ + c_b ẋ + k_b x = F(t),      x(0) = x0, ẋ(0) = V,

while the brake pushes (``k_b x + c_b ẋ > 0``), solved in closed form for a constant ``F``
(:func:`brake_response`: under-, critically and over-damped; ``y = x − F/k_b`` is a free damped
oscillation with ``ω_b² = k_b/m``, ``ζ_b = c_b/(2 m ω_b)``) and by ``solve_ivp`` for a
time-varying one (the thrust curve: pass ``thrust=motion.thrust_force`` to :func:`release`, so
that the thrust tails off as the curve does; a constant keeps the contact value for ever, and
the shuttle, once the brake lets go, re-accelerates under it). The dashpot makes the deceleration
jump at contact to ``(F − c_b V)/m``. When the contact force falls to zero (the shuttle
rebounds) the brake lets go and the shuttle moves on under ``F`` alone. Defaults (assumed; the
study gives no brake data): ``k_b = 2.0e5 N/m``, ``c_b = 4.0e3 N s/m``: for 420 kg at 40 m/s,
``ω_b = 21.8 rad/s`` (3.5 Hz), ``ζ_b = 0.22``, a contact deceleration of 381 m/s² (39 g) and a

The RPV's vibration on the braking shuttle and its release are in :mod:`rpvuq.excitation.release`.
"""

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from rpvuq.checks import real
from rpvuq.errors import ConfigError

__all__ = ["BrakeHistory", "KelvinVoigtBrake", "brake_after_release", "brake_response"]


@dataclass(frozen=True)
class KelvinVoigtBrake:
    """A spring and a dashpot in parallel, compression only.

    Attributes
    ----------
    stiffness : float
        k_b [N/m], > 0.
    damping : float
        c_b [N s/m], >= 0.
    """

    stiffness: float = 2.0e5
    damping: float = 4.0e3

    def __post_init__(self):
        object.__setattr__(self, "stiffness", real("stiffness", self.stiffness, lo=0, lo_open=True))
        object.__setattr__(self, "damping", real("damping", self.damping, lo=0))


@dataclass(frozen=True, eq=False)
class BrakeHistory:
    """Motion of the shuttle against the brake.

    Attributes
    ----------
    time : ndarray, shape (nt,)
        Time since contact [s].
    stroke, velocity, acceleration : ndarray, shape (nt,)
        x [m], ẋ [m/s], ẍ [m/s²] (forward positive; braking: ẍ < 0).
    contact_force : ndarray, shape (nt,)
        Force of the brake on the shuttle, ``k_b x + c_b ẋ`` while in contact, else 0 [N]
        (pushing backwards).
    separation_time : float
        When the brake lets go [s] (``inf`` if not within ``time``).
    """

    time: np.ndarray
    stroke: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    contact_force: np.ndarray
    separation_time: float


def _kv_free(m, k, c, y0, v0, t):
    """Solution of m ÿ + c ẏ + k y = 0 from (y0, v0): y, ẏ, ÿ at times t."""
    w = np.sqrt(k / m)
    z = c / (2.0 * np.sqrt(k * m))
    if abs(z - 1.0) < 1e-9:  # critically damped
        e = np.exp(-w * t)
        b = v0 + w * y0
        y = (y0 + b * t) * e
        yd = (b - w * (y0 + b * t)) * e
    elif z < 1.0:
        wd = w * np.sqrt(1.0 - z * z)
        e = np.exp(-z * w * t)
        b = (v0 + z * w * y0) / wd
        cs, sn = np.cos(wd * t), np.sin(wd * t)
        y = e * (y0 * cs + b * sn)
        yd = e * ((b * wd - z * w * y0) * cs - (y0 * wd + z * w * b) * sn)
    else:
        s = w * np.sqrt(z * z - 1.0)
        r1, r2 = -z * w + s, -z * w - s
        a1 = (v0 - r2 * y0) / (r1 - r2)
        a2 = y0 - a1
        y = a1 * np.exp(r1 * t) + a2 * np.exp(r2 * t)
        yd = a1 * r1 * np.exp(r1 * t) + a2 * r2 * np.exp(r2 * t)
    ydd = -(c * yd + k * y) / m
    return y, yd, ydd


def brake_response(brake: KelvinVoigtBrake, mass, velocity, time, *, force=0.0, stroke=0.0):
    """Motion of a mass arrested by a Kelvin–Voigt brake (module docstring).

    Parameters
    ----------
    brake : KelvinVoigtBrake
    mass : float
        Arrested mass [kg], > 0.
    velocity : float
        Velocity at t = 0 [m/s] (the contact velocity), >= 0.
    time : array_like, shape (nt,)
        Times since contact [s], >= 0, increasing.
    force : float or callable
        Forward force on the mass (residual thrust) [N]: a constant (closed form), or a function
        ``force(t)`` of the time since contact [s] returning N for an array of times (e.g. the
        thrust curve, ``lambda t: motion.thrust_force(t_contact + t)``; integrated by
        :func:`scipy.integrate.solve_ivp`, DOP853, rtol 1e-11, with the separation as an event).
    stroke : float
        Brake stroke at t = 0 [m] (0 at first contact).

    Returns
    -------
    BrakeHistory
    """
    if not isinstance(brake, KelvinVoigtBrake):
        raise ConfigError(f"brake must be a KelvinVoigtBrake, got {type(brake).__name__}")
    m = real("mass", mass, lo=0, lo_open=True)
    v0 = real("velocity", velocity, lo=0)
    x0 = real("stroke", stroke, lo=0)
    t = np.asarray(time, dtype=float).ravel()
    if t.size == 0 or not np.all(np.isfinite(t)) or t[0] < 0 or np.any(np.diff(t) < 0):
        raise ConfigError("time must be finite, >= 0 and increasing [s]")
    if callable(force):
        return _brake_numeric(brake, m, v0, x0, t, force)
    f = real("force", force)
    k, c = brake.stiffness, brake.damping
    y, yd, ydd = _kv_free(m, k, c, x0 - f / k, v0, t)
    x, v, a = y + f / k, yd, ydd
    push = k * x + c * v
    # first time the contact force reaches zero (after t = 0): the brake lets go
    t_sep = np.inf
    after = np.flatnonzero((push <= 0.0) & (t > 0.0))
    if after.size:
        i = int(after[0])
        lo = t[i - 1] if i > 0 else 0.0

        def push_at(tt):
            yy, vv, _ = _kv_free(m, k, c, x0 - f / k, v0, np.array([tt]))
            return float(k * (yy[0] + f / k) + c * vv[0])

        t_sep = brentq(push_at, lo, t[i], xtol=1e-15) if push_at(lo) > 0 else lo
        ys, vs, _ = _kv_free(m, k, c, x0 - f / k, v0, np.array([t_sep]))
        xs, vs = ys[0] + f / k, vs[0]
        late = t >= t_sep
        dtl = t[late] - t_sep
        x = np.where(late, 0.0, x)
        v = np.where(late, 0.0, v)
        a = np.where(late, f / m, a)
        x[late] = xs + vs * dtl + 0.5 * f / m * dtl**2
        v[late] = vs + f / m * dtl
        push = np.where(late, 0.0, push)
    return BrakeHistory(
        time=t, stroke=x, velocity=v, acceleration=a, contact_force=push, separation_time=t_sep
    )


def _force_of(force):
    """``force(t)`` as a float function of one time."""

    def f(tt):
        value = float(np.asarray(force(np.array([tt]))).ravel()[0])
        if not np.isfinite(value):
            raise ConfigError(f"force({tt:g}) = {value!r}: accepted finite values [N]")
        return value

    return f


def _brake_numeric(brake, m, v0, x0, t, force):
    """The brake under a time-varying force (solve_ivp, the separation an event)."""
    from scipy.integrate import solve_ivp

    k, c = brake.stiffness, brake.damping
    f = _force_of(force)
    tol = dict(method="DOP853", rtol=1e-11, atol=1e-12, dense_output=True)

    def rhs(tt, y):
        return [y[1], (f(tt) - k * y[0] - c * y[1]) / m]

    def off(tt, y):
        return k * y[0] + c * y[1]

    off.terminal, off.direction = True, -1
    t_max = float(t[-1])
    x = np.empty(t.size)
    v = np.empty(t.size)
    t_sep = np.inf
    if k * x0 + c * v0 <= 0.0:  # not pushing at t = 0: free from the start
        t_sep = 0.0
        y_sep = np.array([x0, v0])
    elif t_max > 0.0:
        sol = solve_ivp(rhs, (0.0, t_max), [x0, v0], events=off, **tol)
        if sol.t_events[0].size:
            t_sep = float(sol.t_events[0][0])
            y_sep = sol.y_events[0][0]
        inside = t < t_sep
        y = sol.sol(t[inside])
        x[inside], v[inside] = y[0], y[1]
    else:
        x[:], v[:] = x0, v0
    late = t >= t_sep
    if np.any(late):
        t_last = max(t_max, t_sep)
        if t_last > t_sep:
            sol2 = solve_ivp(lambda tt, y: [y[1], f(tt) / m], (t_sep, t_last), list(y_sep), **tol)
            y2 = sol2.sol(t[late])
            x[late], v[late] = y2[0], y2[1]
        else:
            x[late], v[late] = y_sep[0], y_sep[1]
    fv = np.broadcast_to(np.asarray(force(t), dtype=float), t.shape)
    push = np.where(late, 0.0, k * x + c * v)
    a = (fv - push) / m
    return BrakeHistory(
        time=t, stroke=x, velocity=v, acceleration=a, contact_force=push, separation_time=t_sep
    )


def brake_after_release(
    brake: KelvinVoigtBrake, history: BrakeHistory, mass, shuttle_mass, velocity, t_release, force
) -> BrakeHistory:
    """The brake history with the shuttle alone from the release on.

    Until ``t_release`` the brake arrests ``mass`` (RPV + shuttle, as ``history``); from then on
    its stroke and velocity carry on with the shuttle's mass ``shuttle_mass`` [kg]. Nothing
    changes if no sample lies at or after ``t_release``, the shuttle has no mass of its own, or
    the brake let go before the release.

    Parameters
    ----------
    brake : KelvinVoigtBrake
    history : BrakeHistory
        The brake with ``mass`` on ``history.time`` (time since contact [s]).
    mass, shuttle_mass : float
        Arrested mass before and after the release [kg].
    velocity : float
        Contact velocity [m/s].
    t_release : float
        Release time after contact [s].
    force : float or callable
        Forward force [N] as for :func:`brake_response` (a function of the time since contact).

    Returns
    -------
    BrakeHistory
        On ``history.time``, the separation time counted from contact.
    """
    tau, ts = history.time, t_release
    j = int(np.searchsorted(tau, ts, side="left"))  # first sample at or after the release
    if not (j < tau.size and shuttle_mass > 0 and history.separation_time > ts):
        return history
    one = brake_response(brake, mass, velocity, np.array([0.0, ts]), force=force)
    x_s, v_s = float(one.stroke[-1]), max(float(one.velocity[-1]), 0.0)
    f_late = (lambda tt: force(ts + np.asarray(tt))) if callable(force) else force
    late = brake_response(brake, shuttle_mass, v_s, tau[j:] - ts, force=f_late, stroke=x_s)
    return BrakeHistory(
        time=tau,
        stroke=np.concatenate([history.stroke[:j], late.stroke]),
        velocity=np.concatenate([history.velocity[:j], late.velocity]),
        acceleration=np.concatenate([history.acceleration[:j], late.acceleration]),
        contact_force=np.concatenate([history.contact_force[:j], late.contact_force]),
        separation_time=late.separation_time + ts,
    )
