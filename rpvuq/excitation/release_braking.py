"""The braking phase of the ``release`` source: the RPV+shuttle on the brake until t*.

Two formulations (module docstring of :mod:`rpvuq.excitation.release`): :func:`braking_free`,
the thrust point free along x on the brake's spring and dashpot (exact for the linear model,
the default), and :func:`braking_held`, the held frame under the d'Alembert load of the brake's
rigid-body deceleration (an approximation, for comparison). Both give the state at the release
time t* (:func:`~rpvuq.excitation.release_time.release_time`) and the output accelerations
before it.
"""

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from scipy.linalg import expm, lu_factor, lu_solve

from rpvuq.dynamics.modal import integrate_modal
from rpvuq.excitation.release_brake import KelvinVoigtBrake
from rpvuq.excitation.release_time import contact_grid, release_time
from rpvuq.excitation.thrust_curve import G
from rpvuq.excitation.transient import _advance
from rpvuq.fe.modal import ModalBasis

__all__ = ["BrakingPhase", "ShuttleSetup", "braking_free", "braking_held"]


_EIG_COND_LIMIT = 1e8
"""Largest condition number of the eigenvectors of the braking state matrix for which the free
formulation steps in its eigen-coordinates (else by :func:`scipy.linalg.expm`)."""


@dataclass(frozen=True, eq=False)
class ShuttleSetup:
    """What the braking phases need of the RPV+shuttle (built once by the release).

    Attributes
    ----------
    system : AssembledSystem
        The assembled RPV+shuttle (full-space ``mass`` [kg], ``stiffness`` [N/m]).
    zeta : float
        Modal damping ratio of the RPV+shuttle [-].
    p_dof : int
        The thrust point's global ``ux`` dof.
    e_r : ndarray, shape (n_dof,)
        Distribution of a unit thrust over the rocket point(s).
    r_x, r_x_rpv : ndarray, shape (n_dof,)
        Unit x translation of every node, and of the RPV's nodes only.
    r_z : ndarray, shape (n_dof,) or None
        Unit z translation of every node (``None``: no gravity).
    m_rpv : float
        The RPV's mass ``r_x,rpvᵀ M r_x,rpv`` [kg].
    dofs : ndarray of int, shape (n_out,)
        The output dofs.
    """

    system: object
    zeta: float
    p_dof: int
    e_r: np.ndarray
    r_x: np.ndarray
    r_x_rpv: np.ndarray
    r_z: np.ndarray | None
    m_rpv: float
    dofs: np.ndarray


class BrakingPhase(NamedTuple):
    """The braking phase up to the release.

    Attributes
    ----------
    t_star : float
        Release time after contact [s].
    j : int
        Index of the first sample at or after t*.
    w, wd : ndarray, shape (n_dof,)
        RPV+shuttle displacement [m] and velocity [m/s] at t* (displacements from the thrust
        point's position in the free formulation).
    acceleration : ndarray, shape (n_out, j)
        Output accelerations at the samples before t* [m/s²].
    arm_force : ndarray, shape (nt,)
        Arm force ``N`` on the samples [N].
    mass_fraction : float
        ``Γ_rpvᵀΓ_x / m_rpv`` of the phase's modes [-].
    arm_force_at_release : float
        ``N(t*)`` [N] from the exact state at t* (0 up to the root finder's tolerance under the
        criterion; the value at a given ``t_star``).
    """

    t_star: float
    j: int
    w: np.ndarray
    wd: np.ndarray
    acceleration: np.ndarray
    arm_force: np.ndarray
    mass_fraction: float
    arm_force_at_release: float = float("nan")


def braking_held(
    setup: ShuttleSetup, basis: ModalBasis, load, tau, br, f_contact, q0, qd0, t_star, duration
) -> BrakingPhase:
    """Braking in the held frame (d'Alembert load of the brake's deceleration).

    ``basis``: the held RPV+shuttle modes; ``load(t, a)``: their modal load (m, len(t)) at times
    ``t`` after contact under the rigid-body acceleration ``a``; ``tau``: uniform samples from
    ``tau[0]`` in [0, dt) after contact; ``br``: the brake's :class:`BrakeHistory` on ``tau``;
    ``f_contact``: the modal load just after contact (t = 0+); ``(q0, qd0)``: the modal state
    at contact; ``t_star``: a given release time or ``None`` (:func:`release_time`)."""
    omega, zeta, phi, dofs = basis.omega, setup.zeta, basis.shapes, setup.dofs
    mass = setup.system.mass
    gamma_rpv = phi.T @ (mass @ setup.r_x_rpv)
    gamma_x = phi.T @ (mass @ setup.r_x)
    dt = tau[1] - tau[0] if tau.size > 1 else 1.0
    fb = load(tau, br.acceleration)
    start = _advance(omega, zeta, q0, qd0, f_contact, fb[:, 0], tau[0])
    hist = integrate_modal(omega, zeta, fb, dt, *start, backend="numpy")
    damp = 2.0 * zeta * omega
    grid, lead = contact_grid(tau)
    q = np.concatenate([q0[:, None], hist.q], axis=1) if lead else hist.q
    qd = np.concatenate([qd0[:, None], hist.qd], axis=1) if lead else hist.qd
    f = np.concatenate([f_contact[:, None], fb], axis=1) if lead else fb

    def arm(qq, qqd):
        return -(gamma_rpv @ (omega**2 * qq + damp * qqd))

    n_arm = -(gamma_rpv @ (omega[:, None] ** 2 * q + damp[:, None] * qd))

    def state_at(i, h):  # exact state inside interval i-1 -> i under the integrator's linear load
        fa, fz = f[:, i - 1], f[:, i]
        frac = h / (grid[i] - grid[i - 1])
        return _advance(omega, zeta, q[:, i - 1], qd[:, i - 1], fa, fa + (fz - fa) * frac, h)

    ts = release_time(n_arm, t_star, grid, duration, lambda i, h: arm(*state_at(i, h)))
    k = int(np.searchsorted(grid, ts, side="left"))  # first grid point at or after t*
    if grid[min(k, grid.size - 1)] == ts:
        qs, qds = q[:, k].copy(), qd[:, k].copy()
    else:
        qs, qds = state_at(k, ts - grid[k - 1])
    j = int(np.searchsorted(tau, ts, side="left"))  # first sample at or after t*
    mass_fraction = float(gamma_rpv @ gamma_x) / setup.m_rpv
    return BrakingPhase(
        ts,
        j,
        phi @ qs,
        phi @ qds,
        phi[dofs] @ hist.qdd[:, :j],
        n_arm[lead:],
        mass_fraction,
        float(arm(qs, qds)),
    )


def braking_free(
    setup: ShuttleSetup,
    bb: ModalBasis,
    brake: KelvinVoigtBrake,
    thrust_of,
    w0,
    wd0,
    tau,
    t_star,
    duration,
) -> BrakingPhase:
    """Braking with the thrust point free along x on the brake (exact for the linear model).

    ``bb``: modes of the body free along x (rigid x mode included); ``thrust_of(t)``: the thrust
    [N] at times ``t`` after contact; ``(w0, wd0)``: the state at contact, shape (n_dof,), from
    the ground; ``tau``, ``t_star``: as for :func:`braking_held`. The thrust is taken linear
    between the samples (and the contact instant); the state ``x = (q, q̇)`` of
    ``ẋ = A x + b₀ + b₁ s`` is advanced exactly: ``x(s) = p₀ + p₁ s + exp(A s) (x(0) − p₀)``
    with ``p₁ = −A⁻¹ b₁``, ``p₀ = A⁻¹ (p₁ − b₀)`` (``A`` is regular: the brake spring holds the
    rigid mode), ``exp(A s)`` from the eigen-decomposition of ``A`` (or
    :func:`scipy.linalg.expm` where that is ill-conditioned)."""
    zeta, sys_rs, p_dof, e_r, dofs = setup.zeta, setup.system, setup.p_dof, setup.e_r, setup.dofs
    r_x, r_x_rpv, r_z, m_rpv = setup.r_x, setup.r_x_rpv, setup.r_z, setup.m_rpv
    phi, om = bb.shapes, bb.omega
    m = om.size
    mass = sys_rs.mass
    q0 = phi.T @ (mass @ w0)
    qd0 = phi.T @ (mass @ wd0)
    php = phi[p_dof]
    zeta_m = np.where(bb.is_rigid, 0.0, zeta)
    damp = np.diag(2.0 * zeta_m * om) + brake.damping * np.outer(php, php)
    stiff = np.diag(om**2) + brake.stiffness * np.outer(php, php)
    v_r = phi.T @ e_r  # modal load of a unit thrust
    f_g = -(phi.T @ (mass @ r_z)) * G if r_z is not None else np.zeros(m)
    a_mat = np.zeros((2 * m, 2 * m))
    a_mat[:m, m:] = np.eye(m)
    a_mat[m:, :m] = -stiff
    a_mat[m:, m:] = -damp
    lam, vec = np.linalg.eig(a_mat)
    use_eig = np.linalg.cond(vec, 1) < _EIG_COND_LIMIT
    grid, lead = contact_grid(tau)
    f_grid = thrust_of(grid)
    slope = np.diff(f_grid) / np.diff(grid) if grid.size > 1 else np.zeros(0)
    load_dir = np.concatenate([np.zeros(m), v_r])
    load_g = np.concatenate([np.zeros(m), f_g])
    x = np.empty((2 * m, grid.size))
    x[:, 0] = np.concatenate([q0, qd0])
    if use_eig:  # modal coordinates of A: z = V⁻¹ x, every component a scalar first-order ODE
        lu = lu_factor(vec)
        beta_dir, beta_g = lu_solve(lu, load_dir + 0j), lu_solve(lu, load_g + 0j)

        def z_step(z, i, h):
            b0 = beta_dir * f_grid[i - 1] + beta_g
            p1 = -beta_dir * slope[i - 1] / lam
            p0 = (p1 - b0) / lam
            return p0 + p1 * h + np.exp(lam * h) * (z - p0)

        z = np.empty((2 * m, grid.size), dtype=complex)
        z[:, 0] = lu_solve(lu, x[:, 0] + 0j)
        for k in range(1, grid.size):
            z[:, k] = z_step(z[:, k - 1], k, grid[k] - grid[k - 1])
        x = np.real(vec @ z)

        def state_at(i, h):
            return np.real(vec @ z_step(z[:, i - 1], i, h))

    else:  # the same with the matrix exponential
        a_lu = lu_factor(a_mat)

        def state_at(i, h):
            b0 = load_dir * f_grid[i - 1] + load_g
            p1 = -lu_solve(a_lu, load_dir * slope[i - 1])
            p0 = lu_solve(a_lu, p1 - b0)
            return p0 + p1 * h + expm(a_mat * h) @ (x[:, i - 1] - p0)

        for k in range(1, grid.size):
            x[:, k] = state_at(k, grid[k] - grid[k - 1])
    gam_rpv = phi.T @ (mass @ r_x_rpv)
    gam_x = phi.T @ (mass @ r_x)
    coef = np.concatenate([om**2, 2.0 * zeta_m * om])  # arm force: structure only (no brake)

    def arm(xx):
        return -(np.concatenate([gam_rpv, gam_rpv]) * coef) @ xx

    n_arm = arm(x)
    ts = release_time(n_arm, t_star, grid, duration, lambda i, h: arm(state_at(i, h)))
    k = int(np.searchsorted(grid, ts, side="left"))
    xs = x[:, k] if grid[min(k, grid.size - 1)] == ts else state_at(k, ts - grid[k - 1])
    j = int(np.searchsorted(tau, ts, side="left"))
    xb = x[:, lead : lead + j]
    qdd = -stiff @ xb[:m] - damp @ xb[m:] + v_r[:, None] * f_grid[None, lead : lead + j]
    qdd = qdd + f_g[:, None]
    w = phi @ xs[:m]
    wd = phi @ xs[m:]
    w = w - w[p_dof] * r_x  # displacements from the thrust point's position at t*
    mass_fraction = float(gam_rpv @ gam_x) / m_rpv
    return BrakingPhase(ts, j, w, wd, phi[dofs] @ qdd, n_arm[lead:], mass_fraction, float(arm(xs)))
