"""The thrust-driven motion of the shuttle along the rails, held until the shear pin breaks.

From ``t_b`` (:class:`~rpvuq.excitation.shear_pin.ShearPin`) on, the vehicle (mass ``m``:
shuttle + RPV) runs along the rails under

    m ẍ = s F(t) − μ_r m g − ½ ρ C_d A ẋ²,      x(t_b) = x0, ẋ(t_b) = 0,

with ``s`` a thrust scale (1 for the curve as given), rolling friction coefficient ``μ_r`` and
drag area ``C_d A``; before ``t_b`` it is held at ``x0`` (module docstring of
:mod:`rpvuq.excitation.thrust` for the numerics: RK4 on a grid holding ``t_b`` and every knot of
the curve, quintic Hermite interpolation between grid points). The thrust scale that reaches a
given exit velocity is found by :func:`~rpvuq.excitation.thrust_scale.thrust_scale_for_exit`
(:meth:`ThrustProfile.for_exit` builds the profile with it).
"""

import math
from dataclasses import dataclass, field

import numpy as np

from rpvuq.checks import real
from rpvuq.errors import ConfigError
from rpvuq.excitation.shear_pin import DEFAULT_MASS, DEFAULT_PIN_STRENGTH, ShearPin
from rpvuq.excitation.thrust_curve import G, ThrustCurve, load_thrust_curve
from rpvuq.excitation.thrust_scale import thrust_scale_for_exit

__all__ = ["DEFAULT_DRAG_AREA", "DEFAULT_RUN_LENGTH", "ThrustProfile"]

DEFAULT_DRAG_AREA = 0.25
"""Drag area C_d A of shuttle + RPV [m²]."""
DEFAULT_RUN_LENGTH = 14.0
"""Run of the shuttle's thrust point from rest to the brake [m]."""


def _default_curve():
    return load_thrust_curve()


@dataclass(frozen=True, eq=False)
class ThrustProfile:
    """Thrust-driven motion along the rails, held until the shear pin breaks.

    Same interface as :class:`rpvuq.vsi.motion.MotionProfile` (``x0``, ``displacement``,
    ``position``, ``velocity``, ``acceleration``, ``time_at``); see the module docstring for the
    equation of motion and the numerics. Time ``t`` is counted from ignition [s].

    Parameters
    ----------
    thrust : ThrustCurve
        Rocket thrust (default: the bundled curve).
    mass : float
        Shuttle + RPV mass [kg], > 0.
    pin_strength : float
        Shear-pin strength [N], >= 0.
    static_friction, rolling_friction : float
        Friction coefficients μ_s (break-away, for the pin) and μ_r (rolling) [-], >= 0.
    drag_area : float
        Drag area C_d A [m²], >= 0.
    air_density : float
        ρ [kg/m³], >= 0.
    x0 : float
        Position of the thrust point before launch [m].
    thrust_scale : float
        Factor s on the thrust, > 0.
    t_end : float, optional
        Last time the motion is computed for [s] (default: 1 s after the end of the thrust
        curve). Queries past it raise :class:`ConfigError`.
    max_step : float
        Largest integration step [s] (default 2e-4).
    run_length : float, optional
        The run from ``x0`` to the brake [m], if known (set by :meth:`for_exit`); gives
        :attr:`exit_time` and :attr:`exit_velocity`.

    Attributes
    ----------
    break_time : float
        Pin-break time t_b [s].
    grid_time, grid_position, grid_velocity, grid_acceleration : ndarray, shape (n,)
        The integration grid from ``t_b`` to ``t_end`` [s, m, m/s, m/s²]; the acceleration at
        ``t_b`` is the value just after the break.

    Examples
    --------
    >>> p = ThrustProfile.for_exit(40.0, 14.0)
    >>> round(float(p.velocity(p.time_at(14.0))), 9), round(p.break_time, 3)
    (40.0, 0.05)
    """

    thrust: ThrustCurve = field(default_factory=_default_curve)
    mass: float = DEFAULT_MASS
    pin_strength: float = DEFAULT_PIN_STRENGTH
    static_friction: float = 0.02
    rolling_friction: float = 0.01
    drag_area: float = DEFAULT_DRAG_AREA
    air_density: float = 1.225
    x0: float = 0.0
    thrust_scale: float = 1.0
    t_end: float | None = None
    max_step: float = 2e-4
    run_length: float | None = None
    break_time: float = field(init=False)
    # (t, x, v, a) on the grid to t_end, integrated when first asked for (a search for the
    # thrust scale asks each probe for its speed at the run's end only: integrated that far)
    _solution: tuple | None = field(default=None, init=False, repr=False)

    def __post_init__(self):
        if not isinstance(self.thrust, ThrustCurve):
            raise ConfigError(f"thrust must be a ThrustCurve, got {type(self.thrust).__name__}")
        set_ = object.__setattr__
        set_(self, "mass", real("mass", self.mass, lo=0.0, lo_open=True))
        for name in ("pin_strength", "static_friction", "rolling_friction", "drag_area"):
            set_(self, name, real(name, getattr(self, name), lo=0.0))
        set_(self, "air_density", real("air_density", self.air_density, lo=0.0))
        set_(self, "x0", real("x0", self.x0))
        set_(
            self,
            "thrust_scale",
            real("thrust_scale", self.thrust_scale, lo=0.0, lo_open=True),
        )
        set_(self, "max_step", real("max_step", self.max_step, lo=0.0, lo_open=True))
        t_end = self.thrust.end_time + 1.0 if self.t_end is None else self.t_end
        set_(self, "t_end", real("t_end", t_end, lo=0.0, lo_open=True))
        if self.run_length is not None:
            set_(self, "run_length", real("run_length", self.run_length, lo=0.0, lo_open=True))
        t_b = self.pin.break_time(self.thrust, self.mass, self.thrust_scale)
        if not t_b < self.t_end:
            raise ConfigError(
                f"the shear pin never breaks before t_end = {self.t_end:g} s: thrust_scale * "
                f"peak thrust = {self.thrust_scale * self.thrust.peak:g} N must exceed "
                f"pin_strength + static_friction * mass * g = "
                f"{self.pin_strength + self.static_friction * self.mass * G:g} N"
            )
        set_(self, "break_time", float(t_b))

    # --- construction -----------------------------------------------------------------------
    @classmethod
    def for_exit(
        cls,
        exit_velocity: float = 40.0,
        run_length: float = DEFAULT_RUN_LENGTH,
        *,
        thrust: ThrustCurve | None = None,
        scale_bracket=(0.2, 5.0),
        least: bool = False,
        **kwargs,
    ) -> "ThrustProfile":
        """The profile whose thrust scale makes it reach ``exit_velocity`` after ``run_length``.

        Parameters
        ----------
        exit_velocity : float
            Velocity wanted at ``x0 + run_length`` [m/s], > 0.
        run_length : float
            Run from ``x0`` [m], > 0.
        thrust : ThrustCurve, optional
            The (unscaled) thrust curve (default: bundled).
        scale_bracket : (float, float)
            Bracket of the thrust scale searched [-].
        least : bool
            Below the least exit velocity any scale reaches: refuse (False, default) or give
            that least scale's profile (True; see
            :func:`~rpvuq.excitation.thrust_scale.thrust_scale_for_exit`).
        **kwargs
            Any other :class:`ThrustProfile` parameter except ``thrust_scale``.

        Returns
        -------
        ThrustProfile
            With ``thrust_scale`` solved by
            :func:`~rpvuq.excitation.thrust_scale.thrust_scale_for_exit`
            (``|v_exit / exit_velocity - 1| < 1e-10``) and ``run_length`` set.

        Raises
        ------
        ConfigError
            If no scale in the bracket reaches the exit velocity.
        """
        if "thrust_scale" in kwargs:
            raise ConfigError("thrust_scale is solved by for_exit; do not pass it")
        base = dict(kwargs)
        if thrust is not None:
            base["thrust"] = thrust
        scale = thrust_scale_for_exit(
            exit_velocity, run_length, scale_bracket=scale_bracket, least=least, motion=cls, **base
        )
        return cls(**base, thrust_scale=scale, run_length=float(run_length))

    @property
    def pin(self) -> ShearPin:
        """The shear pin (strength and static friction) that holds the vehicle until t_b."""
        return ShearPin(self.pin_strength, self.static_friction)

    @property
    def grid_time(self) -> np.ndarray:
        """Times of the integration grid from ``t_b`` to ``t_end`` [s]."""
        return self._grid_solution()[0]

    @property
    def grid_position(self) -> np.ndarray:
        """Position of the thrust point on the grid [m]."""
        return self._grid_solution()[1]

    @property
    def grid_velocity(self) -> np.ndarray:
        """Velocity on the grid [m/s]."""
        return self._grid_solution()[2]

    @property
    def grid_acceleration(self) -> np.ndarray:
        """Acceleration on the grid [m/s²] (at ``t_b``: the value just after the break)."""
        return self._grid_solution()[3]

    def _grid_solution(self):
        if self._solution is None:
            solution = self._integrate(math.inf)
            for arr in solution:
                arr.setflags(write=False)
            object.__setattr__(self, "_solution", solution)
        return self._solution

    # --- integration ------------------------------------------------------------------------
    def _grid(self):
        t_b, t_e = self.break_time, self.t_end
        knots = self.thrust.time[(self.thrust.time > t_b) & (self.thrust.time < t_e)]
        edges = np.concatenate([[t_b], knots, [t_e]])
        a, b = edges[:-1], edges[1:]
        n = np.maximum(1, np.ceil((b - a) / self.max_step - 1e-9)).astype(np.int64)
        # step j of piece p at a_p + (b_p - a_p) * j / n_p, j = 1 … n_p (the last at b_p)
        piece = np.repeat(np.arange(n.size), n)
        j = np.arange(1, piece.size + 1) - np.repeat(np.cumsum(n) - n, n)
        return np.concatenate([edges[:1], a[piece] + (b - a)[piece] * j / n[piece]])

    def _integrate(self, stop_x):
        """RK4 on the grid; stops after the first step reaching ``x0 + stop_x``.

        Every step lies inside one linear piece of the thrust curve (the grid holds every knot),
        so the thrust over a step is the straight line between its end values, taken from
        inside the step (a curve ending at a non-zero thrust drops to zero after its last knot).
        """
        tg = self._grid()
        t_last = self.thrust.end_time
        fg = self.thrust_scale * self.thrust(tg)
        f_start = np.where(tg >= t_last, 0.0, fg).tolist()
        f_end = np.where(tg > t_last, 0.0, fg).tolist()
        m = self.mass
        resist = self.rolling_friction * G
        kd = 0.5 * self.air_density * self.drag_area / m
        n = tg.size
        x = np.empty(n)
        v = np.empty(n)
        a = np.empty(n)
        tl = tg.tolist()

        def accel(f, vel):
            return f / m - resist - kd * vel * vel

        xk, vk = self.x0, 0.0
        x[0], v[0] = xk, vk
        a[0] = max(accel(f_start[0], 0.0), 0.0)
        stopped = a[0] <= 0.0
        last = n
        for k in range(n - 1):
            if stopped:  # friction and drag brought the vehicle to rest: it stays there
                x[k + 1], v[k + 1], a[k + 1] = xk, 0.0, 0.0
                continue
            h = tl[k + 1] - tl[k]
            f0, f1 = f_start[k], f_end[k + 1]
            fm = 0.5 * (f0 + f1)
            k1 = accel(f0, vk)
            v2 = vk + 0.5 * h * k1
            k2 = accel(fm, v2)
            v3 = vk + 0.5 * h * k2
            k3 = accel(fm, v3)
            v4 = vk + h * k3
            k4 = accel(f1, v4)
            xn = xk + h / 6.0 * (vk + 2.0 * v2 + 2.0 * v3 + v4)
            vn = vk + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            if vn <= 0.0:
                stopped, vn, an = True, 0.0, 0.0
            else:
                an = accel(f1, vn)
            x[k + 1], v[k + 1], a[k + 1] = xn, vn, an
            xk, vk = xn, vn
            if xn - self.x0 >= stop_x:
                last = k + 2
                break
        return tg[:last].copy(), x[:last], v[:last], a[:last]

    def speed_after(self, run_length) -> float:
        """Velocity [m/s] when the thrust point reaches ``x0 + run_length`` [m] (integrated only
        up to there unless the whole grid is known; :class:`ConfigError` if it is not reached
        before ``t_end``). The integration stopped at the run's end is the start of the whole
        one (the same steps), so either gives the same value."""
        known = self._solution
        t, x, v, a = self._integrate(run_length) if known is None else known
        target = self.x0 + run_length
        if x[-1] < target:
            raise ConfigError(
                f"the vehicle does not reach run_length = {run_length:g} m before t_end"
            )
        i = max(int(np.searchsorted(x, target, side="left")) - 1, 0)
        tt = _solve_in_interval(t, x, v, a, np.array([i]), np.array([target]))
        return float(_hermite(t, x, v, a, np.array([i]), tt, 1)[0])

    # --- the MotionProfile interface --------------------------------------------------------
    def _check_times(self, t):
        t = np.asarray(t, dtype=float)
        if not np.all(np.isfinite(t)):
            raise ConfigError("t must be finite [s]")
        if t.size and np.max(t) > self.t_end * (1 + 1e-12):
            raise ConfigError(
                f"t = {float(np.max(t)):g} s is not accepted: the thrust-driven motion is "
                f"computed up to t_end = {self.t_end:g} s (raise t_end)"
            )
        return t

    def _evaluate(self, t, order):
        t = self._check_times(t)
        tg = self.grid_time
        moving = t >= self.break_time
        out = np.zeros(t.shape) if order else np.full(t.shape, self.x0)
        if np.any(moving):
            tm = np.minimum(t[moving], tg[-1])
            i = np.clip(np.searchsorted(tg, tm, side="right") - 1, 0, tg.size - 2)
            out[moving] = _hermite(
                tg, self.grid_position, self.grid_velocity, self.grid_acceleration, i, tm, order
            )
        return out if out.ndim else float(out)

    def displacement(self, t):
        """Distance travelled since ignition, x(t) − x0 [m]; same shape as ``t`` [s]."""
        return np.asarray(self.position(t)) - self.x0

    def position(self, t):
        """Position x(t) [m] of the thrust point; same shape as ``t`` [s]."""
        return self._evaluate(t, 0)

    def velocity(self, t):
        """Velocity ẋ(t) [m/s]; same shape as ``t`` [s]."""
        return self._evaluate(t, 1)

    def acceleration(self, t):
        """Acceleration ẍ(t) [m/s²] (0 while held; the value just after the break at t_b).

        Evaluated from the equation of motion at the interpolated velocity,
        ``(s F(t) − μ_r m g − ½ ρ C_d A v(t)²)/m``, which is free of the round-off that the
        second derivative of the position interpolant has for short steps; it differs from
        ``d velocity/dt`` by the interpolation error only (below 1e-8 relative).
        """
        t = self._check_times(t)
        v = np.asarray(self._evaluate(t, 1))
        moving = (t >= self.break_time) & (v > 0.0)
        held_at_break = t == self.break_time
        a = (
            self.thrust_force(t) / self.mass
            - self.rolling_friction * G
            - 0.5 * self.air_density * self.drag_area * v * v / self.mass
        )
        out = np.where(moving | held_at_break, a, 0.0)
        return out if out.ndim else float(out)

    def time_at(self, x):
        """First time t ≥ 0 [s] at which the thrust point reaches position ``x`` [m].

        ``x0`` is reached at t = 0. Raises :class:`ConfigError` for positions behind ``x0`` or
        beyond the position at ``t_end``.
        """
        x = np.asarray(x, dtype=float)
        if not np.all(np.isfinite(x)):
            raise ConfigError(f"x = {x!r} is not accepted: positions must be finite")
        xg = self.grid_position
        if x.size and (np.min(x) < self.x0 or np.max(x) > xg[-1]):
            raise ConfigError(
                f"x = {x!r} is not accepted: the thrust-driven motion reaches positions "
                f"{self.x0:g} .. {xg[-1]:g} m (up to t_end = {self.t_end:g} s)"
            )
        flat = x.ravel()
        out = np.zeros(flat.shape)
        ahead = flat > self.x0
        if np.any(ahead):
            xa = flat[ahead]
            i = np.clip(np.searchsorted(xg, xa, side="left") - 1, 0, xg.size - 2)
            out[ahead] = _solve_in_interval(
                self.grid_time, xg, self.grid_velocity, self.grid_acceleration, i, xa
            )
        out = out.reshape(x.shape)
        return out if out.ndim else float(out)

    # --- derived ----------------------------------------------------------------------------
    @property
    def exit_time(self) -> float:
        """Time [s] the thrust point reaches ``x0 + run_length`` (needs ``run_length``)."""
        if self.run_length is None:
            raise ConfigError("exit_time needs run_length (build the profile with for_exit)")
        return float(self.time_at(self.x0 + self.run_length))

    @property
    def exit_velocity(self) -> float:
        """Velocity [m/s] at ``x0 + run_length`` (needs ``run_length``)."""
        return float(self.velocity(self.exit_time))

    def thrust_force(self, t):
        """Scaled thrust ``s F(t)`` [N]; same shape as ``t`` [s]."""
        return self.thrust_scale * self.thrust(t)

    def resistance(self, t):
        """Rolling friction plus drag, μ_r m g + ½ ρ C_d A v² [N], while moving (0 while held)."""
        t = np.asarray(t, dtype=float)
        v = np.asarray(self.velocity(t))
        moving = (t >= self.break_time) & (v > 0)
        r = self.rolling_friction * self.mass * G + 0.5 * self.air_density * self.drag_area * v**2
        return np.where(moving, r, 0.0)


def _hermite(tg, xg, vg, ag, i, t, order):
    """Quintic Hermite interpolant of (x, v, a) on interval i of the grid, or its derivative."""
    h = tg[i + 1] - tg[i]
    s = (t - tg[i]) / h
    x0, x1 = xg[i], xg[i + 1]
    v0, v1 = vg[i] * h, vg[i + 1] * h
    a0, a1 = ag[i] * h * h, ag[i + 1] * h * h
    # p(s) = x0 + v0 s + a0/2 s² + c3 s³ + c4 s⁴ + c5 s⁵ matching x1, v1, a1 at s = 1
    d0 = x1 - x0 - v0 - 0.5 * a0
    d1 = v1 - v0 - a0
    d2 = a1 - a0
    c3 = 10.0 * d0 - 4.0 * d1 + 0.5 * d2
    c4 = -15.0 * d0 + 7.0 * d1 - d2
    c5 = 6.0 * d0 - 3.0 * d1 + 0.5 * d2
    if order == 0:
        return x0 + s * (v0 + s * (0.5 * a0 + s * (c3 + s * (c4 + s * c5))))
    if order == 1:
        return (v0 + s * (a0 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)))) / h
    return (a0 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5))) / (h * h)


def _solve_in_interval(tg, xg, vg, ag, i, target):
    """Times in grid intervals ``i`` where the Hermite position equals ``target`` (bisection)."""
    lo = tg[i].astype(float)
    hi = tg[i + 1].astype(float)
    # the interval found by searchsorted may be the one before if target equals a node
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        below = _hermite(tg, xg, vg, ag, i, mid, 0) < target
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    return 0.5 * (lo + hi)
