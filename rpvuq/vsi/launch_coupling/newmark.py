r"""The Newmark check of the coupled launch: the assembled time-varying coupled matrices.

``solve_monolithic(..., method="newmark")`` integrates these matrices by average acceleration
(:func:`rpvuq.dynamics.direct.integrate_direct`): a time discretisation independent of the
exact FOH stepping, for bilateral scenarios with spring contacts.

Monolithic matrices (bilateral; shown without the three refinements of the spring contact
(:mod:`rpvuq.vsi.launch_coupling.vehicle`), which the Newmark
solve adds: K and C become ``K − K H_W K`` and ``C − K H_W C`` on the launcher side (the
latter in the launcher rows' ``Ψᵀ C Φ_W`` too), and the
relative damping and its reaction add ``Λ Φ_Wᵀ (K ṙ + C r̈)`` to the vehicle rows and
``Ψᵀ (W q̇_v − B (K ṙ + C r̈))`` to the launcher rows, r̈ bringing a launcher mass term; all wheel
quantities per carrying wheel, K = diag k_c, C = diag c_c)
    ⎡I 0⎤⎡q̈_v⎤   ⎡D_v         −Φ_Wᵀ C Ψ     ⎤⎡q̇_v⎤   ⎡Ω²           −Φ_Wᵀ(K Ψ + v C Ψ_x)  ⎤⎡q_v⎤
    ⎣0 I⎦⎣q̈_L⎦ + ⎣−Ψᵀ C Φ_W   D_L + Ψᵀ C Ψ ⎦⎣q̇_L⎦ + ⎣−Ψᵀ K Φ_W   Ω_L² + Ψᵀ(K Ψ + v C Ψ_x)⎦⎣q_L⎦
        = ⎡ Φ_Wᵀ (K R + v C R')          ⎤
          ⎣−Ψᵀ (n ∘ f_s + K R + v C R')  ⎦,
with ``Ψ = Ψ(t)``, ``Ψ_x = Ψ_x(t)`` the (n_wheels, m_L) launcher shape rows at the moving wheels:
time-varying and, through the moving-contact velocity term ``v C Ψ_x``, asymmetric. There is no
inertia coupling: the wheel masses belong to the vehicle model, the contact is a spring.
"""

import numpy as np

from rpvuq.dynamics.direct import integrate_direct
from rpvuq.errors import RpvuqError
from rpvuq.vsi.launch_coupling.foh import _damping_reaction_maps
from rpvuq.vsi.launch_coupling.problem import LaunchProblem

__all__: list[str] = []


def _newmark(problem: LaunchProblem, q_v0, q_l0):
    """Newmark (average acceleration) on the matrices of the module docstring, from the static
    modal state ``q_v0``, ``q_l0`` at rest; returns the wheel loads f (n_w, nt), the vehicle's
    modal accelerations (m_v, nt) and the launcher's ``q, q̇, q̈`` (m_L, nt)."""
    veh, lau = problem.vehicle, problem.launcher
    phi = veh.wheel_shapes
    k, c, n = veh.stiffness, veh.dashpot, veh.normal
    m_v, m_l = veh.n_modes, lau.n_modes
    size = m_v + m_l
    dt = problem.dt
    grid = problem.time
    d_l = np.diag(2.0 * lau.zeta * lau.omega)
    h = veh.wheel_residual
    k_eff = np.diag(k) - k[:, None] * h * k[None, :]  # contact with the residual flexibility
    c_eff = np.diag(c) - k[:, None] * h * c[None, :]
    lam_phi = veh.relative_damping[:, None] * phi.T  # relative modal damping: Λ Φ_Wᵀ ė
    w_d, b_d = _damping_reaction_maps(veh)  # its reaction through the contacts
    bk, bc = b_d * k[None, :], b_d * c[None, :]

    def index(t):
        j = round(t / dt)
        if abs(grid[j] - t) > 1e-9 * dt + 1e-12:
            raise RpvuqError("internal: Newmark evaluated off the grid")
        return j

    def matrices(t):
        j = index(t)
        p, px, pxx = problem.psi[:, j], problem.psi_x[:, j], problem.psi_xx[:, j]
        v, a = problem.v[j], problem.a[j]
        R, R_x, R_xx = problem.R[:, j], problem.R_x[:, j], problem.R_xx[:, j]
        kp = k[:, None] * p + (c * v)[:, None] * px
        mm = np.eye(size)
        cm = np.zeros((size, size))
        km = np.zeros((size, size))
        mm[:m_v, m_v:] = -lam_phi @ (c[:, None] * p)
        cm[:m_v, :m_v] = veh.damping
        cm[:m_v, m_v:] = -phi.T @ (c[:, None] * p) - lam_phi @ (
            k[:, None] * p + (2.0 * c * v)[:, None] * px
        )
        cm[m_v:, :m_v] = -p.T @ (c_eff @ phi) - p.T @ w_d
        mm[m_v:, m_v:] += p.T @ bc @ p
        cm[m_v:, m_v:] = d_l + p.T @ c_eff @ p + p.T @ (bk @ p + 2.0 * v * (bc @ px))
        km[:m_v, :m_v] = np.diag(veh.omega**2)
        km[:m_v, m_v:] = -phi.T @ kp - lam_phi @ (
            (k * v)[:, None] * px + c[:, None] * (v * v * pxx + a * px)
        )
        km[m_v:, :m_v] = -p.T @ (k[:, None] * phi)
        km[m_v:, m_v:] = (
            np.diag(lau.omega**2)
            + p.T @ (k_eff @ p + v * (c_eff @ px))
            + p.T @ (v * (bk @ px) + bc @ (v * v * pxx + a * px))
        )
        base = k * R + c * v * R_x
        base_dot = k * v * R_x + c * (a * R_x + v * v * R_xx)
        base_eff = k_eff @ R + v * (c_eff @ R_x) + b_d @ base_dot
        force = np.concatenate(
            [phi.T @ base + lam_phi @ base_dot, -p.T @ (n * problem.static_trial[:, j] + base_eff)]
        )
        return mm, cm, km, force

    cache = {}

    def get(t):
        if t not in cache:
            cache.clear()
            cache[t] = matrices(t)
        return cache[t]

    hist = integrate_direct(
        lambda t: get(t)[0],
        lambda t: get(t)[1],
        lambda t: get(t)[2],
        lambda t: get(t)[3],
        dt,
        problem.nt - 1,
        u0=np.concatenate([q_v0, q_l0]),
        v0=np.zeros(size),
    )
    u, ud, udd = (np.asarray(z, float) for z in (hist.u, hist.v, hist.a))
    q_v, qd_v, qdd_v = u[:m_v], ud[:m_v], udd[:m_v]
    launcher = (u[m_v:], ud[m_v:], udd[m_v:])
    fb = problem.feedback(*launcher)
    r, rd, rdd = problem.rail_with_feedback(fb)
    e = k[:, None] * r + c[:, None] * rd
    e_dot = k[:, None] * rd + c[:, None] * rdd
    u = phi @ q_v + h @ (e - c[:, None] * (phi @ qd_v))
    reaction = w_d @ qd_v - b_d @ e_dot
    f = problem.static_trial + n[:, None] * (
        k[:, None] * (r - u) + c[:, None] * (rd - phi @ qd_v) - reaction
    )
    return f, qdd_v, launcher
