"""Prescribed forces crossing a beam: the moving-load problem without vehicle inertia.

Constant forces ``P_i`` (compressive, i.e. downward on the beam, positive) ride on the beam at
``x_i(t) = position_i + speed t + acceleration t² / 2``. Without vehicle mass the coupled matrices
of :mod:`rpvuq.vsi.monolithic` reduce to the beam's own, constant in time, and the whole problem is
the beam under the moving load ``f(t) = -Σ_i N(x_i(t))ᵀ P_i``:

- modal discretisation: ``f`` is the modal force of the moving load at the grid times, and each
  mode is integrated by the exact two-state recursion for a load linear between samples
  (:func:`rpvuq.dynamics.modal.integrate_modal`), with no Python work per step;
- FE discretisation: Newmark (or HHT) on the constant FE matrices
  (:func:`rpvuq.dynamics.direct.integrate_direct`).

Both through :func:`rpvuq.vsi.discretisation.beam_under_moving_loads`, which also keeps the impulse
of a force leaving a free end. Initial state: the static deflection under the forces at t = 0,
at rest (:func:`rpvuq.vsi.contact.initial_state` for force vehicles).

:func:`moving_force_response` is the kernel of the force-only ``beam_moving_load`` case
(:func:`rpvuq.study.beam.run_beam_moving_load` calls it and labels its result) and can be called
directly on arrays, without the case layer: with :func:`rpvuq.fe.planar_beam.planar_beam` and
:func:`rpvuq.vsi.discretisation.modal_discretisation` a Frýba problem is a few hundred
microseconds.
"""

import math
from dataclasses import dataclass

import numpy as np

from rpvuq.errors import ConfigError
from rpvuq.vsi.discretisation import BeamDiscretisation, beam_under_moving_loads

__all__ = ["MovingForceResponse", "moving_force_response"]


@dataclass(frozen=True, eq=False)
class MovingForceResponse:
    """The beam under moving forces on the grid t_k = k dt, k = 0 … n_steps.

    Attributes
    ----------
    time : ndarray, shape (nt,)
        [s].
    position : ndarray, shape (n_v, nt)
        Force positions x_i(t_k) [m] (off the beam: no load).
    coords, velocities, accelerations : ndarray, shape (n, nt)
        Beam generalised coordinates d and their rates (see
        :class:`rpvuq.vsi.discretisation.BeamDiscretisation`).
    midspan_deflection : ndarray, shape (nt,)
        [m], z up (negative under a downward force).
    """

    time: np.ndarray
    position: np.ndarray
    coords: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    midspan_deflection: np.ndarray


def _finite_vector(name, value):
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = arr.reshape(1)
    if arr.ndim != 1 or not np.isfinite(arr).all():
        raise ConfigError(
            f"{name} = {value!r} is not accepted: expected finite numbers, shape (n_v,)"
        )
    return arr


def moving_force_response(
    disc,
    force,
    position,
    speed,
    acceleration=0.0,
    *,
    time_step,
    n_steps,
    method="newmark",
) -> MovingForceResponse:
    """Response of a beam to constant forces moving at a common speed (see the module docstring).

    Parameters
    ----------
    disc : BeamDiscretisation
        The beam, modal (exact integration) or FE (``method``).
    force : array_like, shape (n_v,)
        Forces [N], compressive (downward on the beam) positive.
    position : array_like, shape (n_v,)
        Positions at t = 0 [m].
    speed : float
        Common speed at t = 0 [m/s].
    acceleration : float
        Common acceleration [m/s²].
    time_step : float
        [s], > 0.
    n_steps : int
        ≥ 1.
    method : {"newmark", "hht"}
        Direct integrator of an FE discretisation (ignored for a modal one).

    Returns
    -------
    MovingForceResponse
    """
    if not isinstance(disc, BeamDiscretisation):
        raise ConfigError(
            f"disc = {type(disc).__name__}: expected a BeamDiscretisation "
            "(modal_discretisation or finite_element_discretisation)"
        )
    force = _finite_vector("force", force)
    position = _finite_vector("position", position)
    if force.shape != position.shape:
        raise ConfigError(
            f"force has shape {force.shape} and position {position.shape}: expected one entry "
            "per force in each"
        )
    v, a = float(speed), float(acceleration)
    if not (math.isfinite(v) and math.isfinite(a)):
        raise ConfigError(f"speed = {speed!r}, acceleration = {acceleration!r}: expected finite")
    dt = float(time_step)
    if not (math.isfinite(dt) and dt > 0.0):
        raise ConfigError(f"time_step = {time_step!r} is not accepted: expected a number > 0 [s]")
    if isinstance(n_steps, bool) or not isinstance(n_steps, int | np.integer) or n_steps < 1:
        raise ConfigError(f"n_steps = {n_steps!r} is not accepted: expected an integer >= 1")
    time = dt * np.arange(int(n_steps) + 1)
    # x_i(t) = position_i + s(t), s as rpvuq.vsi.motion.MotionProfile.displacement
    travel = v * time if a == 0.0 else v * time + 0.5 * a * time * time
    x = position[:, None] + travel[None, :]
    # (n_v, 1): beam_under_moving_loads broadcasts it along time
    d, dd, ddd = beam_under_moving_loads(disc, x, force[:, None], dt, "static", method=method)
    return MovingForceResponse(
        time=time,
        position=x,
        coords=d,
        velocities=dd,
        accelerations=ddd,
        midspan_deflection=disc.midspan @ d,
    )
