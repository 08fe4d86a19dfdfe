r"""The two passes of the staggered coupling over a window of samples: the vehicle on a
prescribed rail motion (:func:`step_vehicle`) and the launcher under prescribed wheel loads.

The vehicle pass is the exact per-mode FOH recursion for a diagonal vehicle with bilateral
springs (contact weights ``e = k_c r + c_c ṙ`` known from the rail motion, the wheel loads
``f = f_s + n ∘ [k_c (r − u_W) + c_c (ṙ − Φ_W q̇) − (W q̇ − B ė)]`` afterwards,
:mod:`rpvuq.vsi.launch_coupling.vehicle`), the per-step engine of
:mod:`rpvuq.vsi.launch_coupling.stepping` on the prescribed rail when the damping is not diagonal
or the contacts are unilateral, and ``e = m_L r̈`` with the loads of
:mod:`rpvuq.vsi.launch_coupling.large_mass` for the large-mass contact.
"""

import numpy as np

from rpvuq.errors import ConfigError
from rpvuq.vsi.launch_coupling.active_set import compiled_available
from rpvuq.vsi.launch_coupling.foh import _damping_reaction_maps
from rpvuq.vsi.launch_coupling.problem import LaunchProblem
from rpvuq.vsi.launch_coupling.shape_rows import modal_wheel_force
from rpvuq.vsi.launch_coupling.stepping import StepState, _step_solve

__all__ = ["step_vehicle"]


def step_vehicle(
    problem: LaunchProblem, state: StepState, j0: int, j1: int, rail, *, backend: str = "auto"
):
    """The vehicle alone on a prescribed rail motion over samples j0..j1, from ``state`` at j0.

    Parameters
    ----------
    problem : LaunchProblem
    state : StepState
        The state at sample ``j0`` (its launcher part is carried over unchanged).
    j0, j1 : int
        First and last sample of the window.
    rail : tuple of ndarray, shape (n_w, w)
        ``r, ṙ, r̈`` [m, m/s, m/s²] at the wheels over the window (w = j1 - j0 + 1), e.g. from
        :meth:`~rpvuq.vsi.launch_coupling.problem.LaunchProblem.rail_window`; springs use
        ``r, ṙ``, the large-mass contact ``r̈``.
    backend : {"auto", "numba", "numpy"}
        For the per-step solve (compression-only contacts, non-diagonal damping): ``"numba"``
        the whole window in one compiled call (:mod:`rpvuq.vsi.launch_coupling.active_set`),
        ``"numpy"`` one step at a time, ``"auto"`` (default) numba when it is installed. The
        two agree to round-off; the other paths ignore it.

    Returns
    -------
    f, e : ndarray, shape (n_w, w)
        Wheel loads (compressive positive) and contact modal-force weights [N].
    act : ndarray of bool, shape (n_w, w)
        Contact state.
    q, qd : ndarray, shape (m_v, w)
        Vehicle modal coordinates and velocities.
    end : StepState
        The state at ``j1``.
    """
    if backend not in ("auto", "numba", "numpy"):
        raise ConfigError(
            f"backend = {backend!r} is not accepted: expected 'auto', 'numba' or 'numpy'"
        )
    if backend == "numba" and not compiled_available():
        raise ConfigError("backend = 'numba' needs numba installed: use 'numpy' or 'auto'")
    veh = problem.vehicle
    m = veh.n_modes
    if veh.large:
        return _large_mass_window(problem, state, j0, j1, rail)
    if veh.unilateral or not veh.diagonal:
        out = _step_solve(problem, state, j0, j1, rail=rail, backend=backend)
        q, qd = out["y_v"][:m], out["y_v"][m:]
        return out["f"], out["e"], out["act"], q, qd, out["state"]
    r, rd = rail[0], rail[1]
    k, c, n = veh.stiffness[:, None], veh.dashpot[:, None], veh.normal[:, None]
    e = k * r + c * rd
    stepper = problem.stepper("vehicle")
    hold, ramp = problem.vehicle_maps()
    increments = hold @ e[:, :-1] + ramp @ e[:, 1:]
    q, qd = stepper.recursion(increments, state.y_v[:m], state.y_v[m:])
    phi = veh.wheel_shapes
    u = phi @ q + veh.wheel_residual @ (e - c * (phi @ qd))
    cache = problem.__dict__.setdefault("_maps", {})
    if "damping_reaction" not in cache:  # the vehicle's, the same for every window
        cache["damping_reaction"] = _damping_reaction_maps(veh)
    w_d, b_d = cache["damping_reaction"]
    e_ext = np.concatenate([state.e_prev[:, None], e], axis=1)  # BDF2 rate, as in the stepping
    e_dot = np.zeros_like(e)
    e_dot[:, 1:] = (3.0 * e_ext[:, 2:] - 4.0 * e_ext[:, 1:-1] + e_ext[:, :-2]) / (2.0 * problem.dt)
    reaction = w_d @ qd - b_d @ e_dot
    fs = problem.static_trial[:, j0 : j1 + 1]
    f = fs + n * (k * (r - u) + c * (rd - phi @ qd) - reaction)
    f[:, 0] = state.f
    return f, e, np.ones(f.shape, bool), q, qd, _vehicle_end(state, q, qd, f, e, e_ext[:, -2])


def _large_mass_window(problem: LaunchProblem, state: StepState, j0: int, j1: int, rail):
    """The large-mass vehicle on a prescribed rail (r, ṙ, r̈ over the window): modal force
    ``Φ_Wᵀ e`` with ``e = m_L r̈`` (FOH), wheel loads ``f = f_s + n ∘ m_L (r̈ − Φ_W q̈)``."""
    veh = problem.vehicle
    m = veh.n_modes
    e = veh.large_mass[:, None] * rail[2]
    hold, ramp = problem.vehicle_maps()
    increments = hold @ e[:, :-1] + ramp @ e[:, 1:]
    q, qd = problem.stepper("vehicle").recursion(increments, state.y_v[:m], state.y_v[m:])
    qdd = veh.wheel_shapes.T @ e - veh.damping @ qd - (veh.omega**2)[:, None] * q
    f = problem.static_trial[:, j0 : j1 + 1] + (veh.normal * veh.large_mass)[:, None] * (
        rail[2] - veh.wheel_shapes @ qdd
    )
    f[:, 0] = state.f
    e_prev = e[:, -2] if e.shape[1] > 1 else state.e_prev
    return f, e, np.ones(f.shape, bool), q, qd, _vehicle_end(state, q, qd, f, e, e_prev)


def _vehicle_end(state: StepState, q, qd, f, e, e_prev) -> StepState:
    """The state at the end of a vehicle window (the launcher's part unchanged): q, q̇, f, e
    (n, w) histories over the window, ``e_prev`` the weights one sample before its end."""
    return StepState(
        np.concatenate([q[:, -1], qd[:, -1]]),
        state.q_l,
        state.qd_l,
        f[:, -1].copy(),
        e[:, -1].copy(),
        state.alpha.copy(),
        np.array(e_prev, copy=True),
    )


def _launcher_window(problem: LaunchProblem, state: StepState, j0: int, j1: int, load):
    """Launcher under the wheel loads (n_w, w) over samples j0..j1 from ``state`` at j0."""
    force = modal_wheel_force(problem.psi, j0, problem.vehicle.normal[:, None] * load)
    return problem.stepper("launcher")(force, state.q_l, state.qd_l)
