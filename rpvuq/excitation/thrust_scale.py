"""The inverse problem of the thrust-driven motion: the thrust scale for an exit velocity.

:func:`thrust_scale_for_exit` finds the factor ``s`` on the thrust curve (Brent's method) at
which the vehicle reaches a given exit velocity after a given run length, with the pin strength
and the friction held (so the pin-break time ``t_b`` moves slightly with ``s``).
"""

import math
from dataclasses import replace

import numpy as np
from scipy.optimize import brentq

from rpvuq.checks import real
from rpvuq.errors import ConfigError

__all__ = ["thrust_scale_for_exit"]


def thrust_scale_for_exit(
    exit_velocity: float,
    run_length: float,
    *,
    motion,
    scale_bracket=(0.2, 5.0),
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
    **parameters
        Its other parameters (``thrust``, ``mass``, ``pin_strength``, ...), not
        ``thrust_scale`` or ``run_length``.

    Returns
    -------
    float
        ``s`` with ``|v_exit / exit_velocity - 1| < 1e-10`` (Brent, ``xtol`` 1e-14).

    Raises
    ------
    ConfigError
        If no scale in the bracket reaches the exit velocity.
    """
    exit_velocity = real("exit_velocity", exit_velocity, lo=0.0, lo_open=True)
    run_length = real("run_length", run_length, lo=0.0, lo_open=True)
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

    def safe(scale):
        try:
            return speed_at_end(scale)
        except ConfigError:
            return -exit_velocity  # pin holds or the run is not reached: too little thrust

    f_lo, f_hi = safe(lo), safe(hi)
    if not (f_lo < 0 < f_hi):
        raise ConfigError(
            f"no thrust scale in scale_bracket = ({lo:g}, {hi:g}) reaches exit_velocity = "
            f"{exit_velocity:g} m/s after run_length = {run_length:g} m (speed error at the "
            f"ends: {f_lo:+.3g}, {f_hi:+.3g} m/s); widen the bracket or change the inputs"
        )
    return brentq(safe, lo, hi, xtol=1e-14, rtol=4 * np.finfo(float).eps, maxiter=200)
