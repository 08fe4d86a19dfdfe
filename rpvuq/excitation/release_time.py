"""The release time t*: the first zero of the arms' x force on the RPV after brake contact.

The arms only push the RPV forward; it leaves them when their x force ``N(t)`` falls to zero.
The braking phases (:mod:`rpvuq.excitation.release_braking`) give ``N`` on their time grid and
the exact state inside a step; :func:`release_time` finds the first sign change on the grid and
refines it by Brent's method (module docstring of :mod:`rpvuq.excitation.release`, "Release
time t*").
"""

import numpy as np
from scipy.optimize import brentq

from rpvuq.checks import real
from rpvuq.errors import ConfigError

__all__ = ["contact_grid", "release_time"]


def release_time(n_arm, t_star, grid, duration, n_at) -> float:
    """The release time t* [s after contact]: as given, or the first zero of the arm force.

    Parameters
    ----------
    n_arm : ndarray, shape (n_grid,)
        Arm force ``N`` [N] on ``grid``.
    t_star : float or None
        A given release time [s after contact], 0 .. ``grid[-1]``; ``None``: the criterion.
    grid : ndarray, shape (n_grid,)
        Times after contact [s], increasing, from the contact instant 0.
    duration : float
        The computed time after contact [s] (for the messages).
    n_at : callable
        ``n_at(i, h)``: the arm force [N] at ``grid[i-1] + h`` inside interval ``i``.

    Returns
    -------
    float
        t* [s after contact].
    """
    if t_star is not None:
        ts = real("t_star", t_star, lo=0)
        if ts > grid[-1]:
            raise ConfigError(f"t_star = {ts:g} s: accepted 0 .. duration = {duration:g} s")
        return ts
    # A force at contact within round-off of zero is no preload: 1e-9 of the largest arm force
    # of the history (the modal sums leave ~1e-9 N where the exact value is 0, and any real
    # preload is many orders above that).
    floor = 1e-9 * float(np.max(np.abs(n_arm))) if n_arm.size else 0.0
    below = np.flatnonzero(n_arm <= np.where(np.arange(n_arm.size) == 0, floor, 0.0))
    if below.size == 0:
        raise ConfigError(
            f"the arm force stays positive for duration = {duration:g} s after contact: "
            "give t_star, or a longer duration"
        )
    i = int(below[0])
    if i == 0:
        raise ConfigError(
            f"the arm force at brake contact is {n_arm[0]:.6g} N <= 0 (the RPV is not pressed "
            "on the arms): give contact_acceleration and thrust (the ThrustProfile's "
            "acceleration and thrust_force at its exit_time), or t_star; an RPV that left the "
            "arms before the brake: rpvuq.excitation.release_early.early_release"
        )
    length = grid[i] - grid[i - 1]
    return float(grid[i - 1] + brentq(lambda h: n_at(i, h), 0.0, length, xtol=1e-14))


def _extended(tau):
    """The sample times with the contact instant 0 in front (if it is not a sample)."""
    return (np.concatenate([[0.0], tau]), 1) if tau[0] > 0.0 else (tau, 0)


def contact_grid(tau):
    """The sample times ``tau`` (shape (nt,)) with the contact instant 0 in front, if it is not a
    sample: ``(grid, lead)`` with ``lead`` 1 if 0 was put in front, else 0."""
    return (np.concatenate([[0.0], tau]), 1) if tau[0] > 0.0 else (tau, 0)
