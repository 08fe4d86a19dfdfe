r"""The initial state of a launch: static equilibrium at t = 0.

Initial state: static equilibrium at t = 0 of the coupled system (the vehicle on the launcher
deflected by the static wheel loads, on the rails' unevenness at the start position), solved in
the modal coordinates; the rigid-rail pass starts from its own static state on the rigid rails.
With the large-mass contact the vehicle starts at rest, quasi-static on the rails
(:mod:`rpvuq.vsi.launch_coupling.large_mass`).
"""

import numpy as np

from rpvuq.vsi.launch_coupling.modal import _MAX_ACTIVE_SET, VehicleModal
from rpvuq.vsi.launch_coupling.problem import LaunchProblem
from rpvuq.vsi.launch_coupling.stepping import StepState, _large_mass_contact

__all__ = ["initial_state"]


def initial_state(problem: LaunchProblem, rigid: bool = False) -> StepState:
    """The static state at sample 0 from which the solvers step (module docstring).

    Parameters
    ----------
    problem : LaunchProblem
    rigid : bool
        True: the vehicle alone on the rigid uneven rails (the launcher part zero, as in the
        rigid-rail pass); False: coupled with the launcher (if ``problem`` has one).

    Returns
    -------
    StepState
        At rest (``q̇ = 0``; large-mass: moving with the rails), with the contact forces, weights
        and contact state at t = 0.
    """
    if problem.vehicle.large:
        return _large_mass_initial(problem, rigid)
    q_v, q_l = _static_modal_state(problem, rigid)
    m_v = problem.vehicle.n_modes
    y_v = np.concatenate([q_v, np.zeros(m_v)])
    r, rd = problem.R[:, 0].copy(), problem.v[0] * problem.R_x[:, 0]
    if not rigid and problem.launcher is not None:
        p, px = problem.psi[:, 0], problem.psi_x[:, 0]
        r = r + p @ q_l
        rd = rd + problem.v[0] * (px @ q_l)
    f, e, alpha = _contact(problem.vehicle, y_v, r, rd, fs=problem.static_trial[:, 0])
    return StepState(y_v, q_l, np.zeros_like(q_l), f, e, alpha)


def _static_modal_state(problem: LaunchProblem, rigid: bool):
    """Static modal coordinates (q_v0, q_L0) at t = 0 (coupled unless ``rigid``): the vehicle on
    the rails' unevenness at the start position (and on the launcher deflected by the wheel
    loads), with the contact state of unilateral contacts found by an active-set iteration.

    Unknowns ``(q_v, q_L, e)``: ``Ω² q_v = Φ_Wᵀ e``, the contact weights
    ``e = α (n f* + k r) + (1 − α) k u − α_s n f*`` with ``u = Φ_W q_v + H_W e`` and
    ``r = R + Ψ q_L``, and ``Ω_L² q_L = −Ψᵀ n f`` with ``n f = α (n f* + k (r − u))``.
    """
    veh = problem.vehicle
    phi, h = veh.wheel_shapes, veh.wheel_residual
    k, n, fs = veh.stiffness, veh.normal, problem.static_trial[:, 0]
    alpha_s = veh.static_active.astype(float)
    R0 = problem.R[:, 0]
    coupled = not rigid and problem.launcher is not None
    m_v, n_w = veh.n_modes, phi.shape[0]
    m_l = problem.launcher.n_modes if coupled else 0
    psi0 = problem.psi[:, 0, :] if coupled else np.zeros((n_w, 0))
    omega_l2 = problem.launcher.omega**2 if coupled else np.zeros(0)
    alpha = alpha_s.copy() if veh.unilateral else np.ones(n_w)
    size = m_v + m_l + n_w
    iv, il, ie = slice(0, m_v), slice(m_v, m_v + m_l), slice(m_v + m_l, size)
    for _ in range(_MAX_ACTIVE_SET):
        ak, bk = alpha * k, (1.0 - alpha) * k
        big = np.zeros((size, size))
        rhs = np.zeros(size)
        big[iv, iv] = np.diag(veh.omega**2)
        big[iv, ie] = -phi.T
        big[ie, ie] = np.eye(n_w) - bk[:, None] * h
        big[ie, iv] = -bk[:, None] * phi
        big[ie, il] = -ak[:, None] * psi0
        rhs[ie] = alpha * (n * fs + k * R0) - alpha_s * n * fs
        if coupled:
            big[il, il] = np.diag(omega_l2) + psi0.T @ (ak[:, None] * psi0)
            big[il, iv] = -psi0.T @ (ak[:, None] * phi)
            big[il, ie] = -psi0.T @ (ak[:, None] * h)
            rhs[il] = -psi0.T @ (alpha * (n * fs + k * R0))
        sol = _solve_static(big, rhs)
        q_v, q_l, e = sol[iv], sol[il], sol[ie]
        if not veh.unilateral:
            break
        u = phi @ q_v + h @ e
        trial = fs + n * k * (R0 + psi0 @ q_l - u)
        new = np.where(veh.compression_only, trial > 0.0, True).astype(float)
        if np.array_equal(new, alpha):
            break
        alpha = new
    return q_v, q_l


def _solve_static(matrix, rhs):
    """Solve a modal static system whose free rigid-body modes (not touched by any contact) have
    zero rows and columns: those coordinates stay 0."""
    size = np.abs(matrix).sum(1)
    live = size > 1e-13 * size.max()
    out = np.zeros(rhs.size)
    out[live] = np.linalg.solve(matrix[np.ix_(live, live)], rhs[live])
    return out


def _contact(veh: VehicleModal, y_v, r, rd, alpha=None, fs=None):
    """Contact forces f, weights e and state α at one sample from the vehicle state and the rail
    motion (r, ṙ) at the wheels (``u_W = Φ_W q + H_W (e − c_c Φ_W q̇)``); ``fs`` the static
    trial forces at that sample (default ``veh.static_trial``)."""
    m = veh.n_modes
    phi, k, c, n = veh.wheel_shapes, veh.stiffness, veh.dashpot, veh.normal
    fs = veh.static_trial if fs is None else fs
    alpha_s = veh.static_active.astype(float)
    h = veh.wheel_residual
    ud = phi @ y_v[m:]
    uq = phi @ y_v[:m] - h @ (c * ud)  # u_W = Φ_W q + H_W (e − c_c Φ_W q̇)
    if alpha is None:
        alpha = veh.static_active.astype(float) if veh.unilateral else np.ones(fs.size)
    for _ in range(_MAX_ACTIVE_SET):
        rhs = alpha * (n * fs + k * r + c * rd) + (1.0 - alpha) * (k * uq + c * ud)
        rhs = rhs - alpha_s * n * fs
        e = np.linalg.solve(np.eye(fs.size) - (1.0 - alpha)[:, None] * (k[:, None] * h), rhs)
        u = uq + h @ e
        trial = fs + n * (k * (r - u) + c * (rd - ud))
        if not veh.unilateral:
            break
        new = np.where(veh.compression_only, trial > 0.0, True).astype(float)
        if np.array_equal(new, alpha):
            break
        alpha = new
    return alpha * trial, e, alpha


def _large_mass_initial(problem: LaunchProblem, rigid: bool) -> StepState:
    """Initial state of the large-mass vehicle: at rest, quasi-static on the rails at t = 0
    (``q_v = P r``), the launcher in static equilibrium under the wheel loads
    ``f = f_s + n ∘ S r`` (``(Ω_L² + Ψᵀ S Ψ) q_L = −Ψᵀ (n f_s + S R)``); the wheel loads at t = 0
    solved with the rail acceleration then (``a R'`` and the launcher's response)."""
    veh = problem.vehicle
    coupled = not rigid and problem.launcher is not None
    n, fs, s_mat = veh.normal, problem.static_trial[:, 0], veh.static_stiffness
    R0, v0, a0 = problem.R[:, 0], problem.v[0], problem.a[0]
    rdd_rigid = a0 * problem.R_x[:, 0] + v0 * v0 * problem.R_xx[:, 0]
    r0, rd0 = R0.copy(), v0 * problem.R_x[:, 0]
    t = np.zeros((n.size, n.size))
    c = rdd_rigid
    q_l = np.zeros(problem.launcher.n_modes if problem.launcher is not None else 0)
    if coupled:
        lau = problem.launcher
        p, px, pxx = problem.psi[:, 0], problem.psi_x[:, 0], problem.psi_xx[:, 0]
        q_l = -np.linalg.solve(np.diag(lau.omega**2) + p.T @ s_mat @ p, p.T @ (n * fs + s_mat @ R0))
        r0 = r0 + p @ q_l
        rd0 = rd0 + v0 * (px @ q_l)
        c = c + p @ (-(lau.omega**2) * q_l) + (v0 * v0 * pxx + a0 * px) @ q_l
        t = (p @ p.T) * n[None, :]
    q_v, qd_v = veh.initial_map @ r0, veh.initial_map @ rd0
    z0 = -veh.damping @ qd_v - veh.omega**2 * q_v
    f, e, _ = _large_mass_contact(veh, veh.wheel_shapes.T, z0, c, t, fs)
    y_v = np.concatenate([q_v, qd_v])
    return StepState(y_v, q_l, np.zeros_like(q_l), f, e, np.ones(n.size), e.copy())
