"""The inverse problem of the thrust-driven motion: the thrust scale for an exit velocity.

:func:`thrust_scale_for_exit` finds the factor ``s`` on the thrust curve at which the vehicle
reaches a given exit velocity after a given run length, with the pin strength and the friction
held (so the pin-break time ``t_b`` moves slightly with ``s``).

The root is found by :func:`bracketed_root` (the Anderson–Björck variant of regula falsi),
not by ``scipy.optimize.brentq``: ``rpvuq check`` solves this for every launch case's clock,
and importing scipy.optimize (which loads scipy.special, scipy.fft and scipy.spatial) was 0.3 s
of the check's 1.4 s, for one scalar root (alternating runs, 2026-12-20). Both keep the root
bracketed and converge superlinearly; on this problem they agree to 1e-13 of the scale.
"""

import math
from dataclasses import replace

import numpy as np

from rpvuq.checks import real
from rpvuq.errors import ConfigError

__all__ = ["bracketed_root", "thrust_scale_for_exit"]

_RTOL = 4 * np.finfo(float).eps  # relative tolerance of bracketed_root (as brentq's default)


def thrust_scale_for_exit(
    exit_velocity: float,
    run_length: float,
    *,
    motion,
    scale_bracket=(0.2, 5.0),
    least: bool = False,
    **parameters,
) -> float:
    """The thrust scale ``s`` [-] at which the motion reaches ``exit_velocity`` after
    ``run_length``.

    Parameters
    ----------
    exit_velocity : float
        Velocity wanted at ``x0 + run_length`` [m/s], > 0.
    run_length : float
        Run from ``x0`` [m], > 0.
    scale_bracket : (float, float)
        Bracket of the thrust scale searched [-], ``0 < low < high``.
    motion : type
        The motion class, e.g. :class:`~rpvuq.excitation.thrust_motion.ThrustProfile` (a frozen
        dataclass with ``thrust_scale`` and ``run_length`` fields and ``speed_after(run)``;
        :meth:`ThrustProfile.for_exit` passes itself).
    least : bool
        What to do with an exit velocity below the least any scale reaches (the scale that just
        breaks the pin already exits faster): False (default) refuse it; True give that least
        scale (a profile that exits faster than asked: for a constant-acceleration launch,
        whose clock takes only the pin break and the burn from the thrust-driven profile; the
        bracket's low end if that already exits too fast).
    **parameters
        Its other parameters (``thrust``, ``mass``, ``pin_strength``, ...), not
        ``thrust_scale`` or ``run_length``.

    Returns
    -------
    float
        ``s`` with ``|v_exit / exit_velocity - 1| < 1e-10`` (:func:`bracketed_root`, ``xtol``
        1e-14).

    Raises
    ------
    ConfigError
        If no scale in the bracket reaches the exit velocity.
    """
    exit_velocity = real("exit_velocity", exit_velocity, lo=0.0, lo_open=True)
    run_length = real("run_length", run_length, lo=0.0, lo_open=True)
    if not isinstance(least, bool):
        raise ConfigError(f"least = {least!r} is not accepted: expected True or False")
    for name in ("thrust_scale", "run_length"):
        if name in parameters:
            raise ConfigError(f"{name} is set by thrust_scale_for_exit; do not pass it")
    try:
        lo, hi = (float(s) for s in scale_bracket)
    except (TypeError, ValueError):
        lo = hi = math.nan
    if not (0 < lo < hi and math.isfinite(hi)):
        raise ConfigError(
            f"scale_bracket = {scale_bracket!r}: accepted two numbers (low, high), 0 < low < high"
        )
    probe = motion(**parameters, thrust_scale=hi, run_length=run_length)

    def speed_at_end(scale):
        p = replace(probe, thrust_scale=scale)
        return p.speed_after(run_length) - exit_velocity

    errors = {}  # speed error per scale evaluated

    def safe(scale):
        if scale not in errors:
            try:
                errors[scale] = speed_at_end(scale)
            except ConfigError:  # pin holds or the run is not reached: too little thrust
                errors[scale] = -exit_velocity
        return errors[scale]

    f_lo, f_hi = safe(lo), safe(hi)
    if least and f_lo > 0:  # the bracket's least scale already exits faster than asked
        return lo
    if not (f_lo < 0 < f_hi):
        raise ConfigError(
            f"no thrust scale in scale_bracket = ({lo:g}, {hi:g}) reaches exit_velocity = "
            f"{exit_velocity:g} m/s after run_length = {run_length:g} m (speed error at the "
            f"ends: {f_lo:+.3g}, {f_hi:+.3g} m/s); widen the bracket or change the inputs"
        )
    scale = bracketed_root(safe, lo, hi, f_lo, f_hi, xtol=1e-14)
    if abs(safe(scale)) > 1e-10 * exit_velocity:
        # the sign change is a jump: the exit speed leaps from "not reached" (the pin holds, or
        # the vehicle stops short) to a finite speed at this scale; none in between is reached
        leap_scale, leap_error = min((s, e) for s, e in errors.items() if e > 0)
        if least:
            return leap_scale
        leap = leap_error + exit_velocity
        raise ConfigError(
            f"exit_velocity = {exit_velocity:g} m/s is not reached by any thrust scale after "
            f"run_length = {run_length:g} m: at thrust_scale = {scale:.6g}, where the shear pin "
            f"just breaks (or the run is just reached), the exit speed is already {leap:.4g} "
            "m/s; ask for at least that, or change the pin strength or the run length"
        )
    return scale


def bracketed_root(f, a, b, fa=None, fb=None, *, xtol=1e-14, rtol=_RTOL, maxiter=200) -> float:
    """A root of the continuous ``f`` in the bracket ``[a, b]`` where ``f`` changes sign.

    Regula falsi with the Anderson–Björck weighting: each step evaluates ``f`` at the secant
    point ``c`` of the bracket's ends; the end on the side of ``c`` is replaced, and when the
    same end is kept twice its value is scaled by ``1 - f(c)/f(b)`` (by 1/2 where that is not
    positive), so that the bracket closes from both sides (superlinear convergence, order about
    1.7) instead of creeping from one. Once the iterate has converged to the tolerance, a step of
    the tolerance into the bracket closes it from the other side; a bracket that has not halved
    in three steps is bisected, so that it at least halves every three steps (at worst a third
    of the pace of bisection: a sign change at a jump of ``f`` is found too). The root stays
    bracketed throughout, as with Brent's method.

    Parameters
    ----------
    f : callable
        ``f(x) -> float``.
    a, b : float
        The bracket, ``a < b`` (any units).
    fa, fb : float, optional
        ``f(a)`` and ``f(b)`` if known (not evaluated again), of opposite signs (or one zero).
    xtol, rtol : float
        Stop when the bracket is narrower than ``xtol + rtol |x|``.
    maxiter : int
        Most evaluations of ``f``.

    Returns
    -------
    float
        A point within the tolerance of a sign change of ``f`` (a zero of ``f`` if it hits one).

    Raises
    ------
    ConfigError
        If ``f(a)`` and ``f(b)`` have the same sign, or the tolerance is not reached in
        ``maxiter`` evaluations.
    """
    a, b = float(a), float(b)
    if not a < b:
        raise ConfigError(f"bracket [{a:g}, {b:g}] is not accepted: expected a < b")
    fa = float(f(a) if fa is None else fa)
    fb = float(f(b) if fb is None else fb)
    if fa == 0.0 or fb == 0.0:
        return a if fa == 0.0 else b
    if (fa > 0) == (fb > 0):
        raise ConfigError(
            f"f({a:g}) = {fa:g} and f({b:g}) = {fb:g} have the same sign: no bracketed root"
        )
    # b: the last point evaluated; a: the other end of the bracket
    widths = []  # the bracket's width at the start of each step
    for _ in range(maxiter):
        tol = xtol + rtol * abs(b)
        width = abs(b - a)
        if width <= tol:
            return b
        c = b - fb * (b - a) / (fb - fa)
        if len(widths) >= 3 and width > 0.5 * widths[-3]:
            # the bracket did not halve in the last three steps (a jump, or a bracket closing
            # from one side only): bisect, so that it never shrinks slower than bisection
            c = 0.5 * (a + b)
        elif not min(a, b) < c < max(a, b) or abs(c - b) < tol:
            # b has converged (or round-off put c outside): a step of tol into the bracket,
            # which closes it to tol if the sign changes there (Dekker's and Brent's rule)
            c = b + math.copysign(min(tol, 0.5 * width), a - b)
        widths.append(width)
        fc = float(f(c))
        if fc == 0.0:
            return c
        if (fc > 0) == (fb > 0):  # the sign change stays between a and c: a kept again
            m = 1.0 - fc / fb
            fa *= m if m > 0.0 else 0.5
        else:  # the sign change is between b and c
            a, fa = b, fb
        b, fb = c, fc
    raise ConfigError(f"no root to {xtol:g} in {maxiter} evaluations in [{a:g}, {b:g}]")
