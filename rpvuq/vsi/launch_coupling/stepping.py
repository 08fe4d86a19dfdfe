r"""The per-step engine: vehicle and launcher advanced together, the contact forces solved per step.

The *monolithic* exact solve advances both models together and solves, at every step, the
(2 n_wheels) linear system for the contact forces at ``t_{k+1}`` given the shape rows at
``x_w(t_{k+1})``: the discrete equations are exactly those the converged iteration satisfies, so the
two agree to the iteration tolerance, while ``method="newmark"`` (average acceleration on the
matrices of :mod:`rpvuq.vsi.launch_coupling.newmark`,
:func:`rpvuq.dynamics.direct.integrate_direct`) checks the time discretisation.

Both models take one exact FOH step (:mod:`rpvuq.vsi.launch_coupling.foh`) whose end state is
affine in the new contact forces ``f'`` and weights ``e'``: the vehicle's
``y' = A y + P e + G_ramp Φ_Wᵀ e'``, the launcher's ``q_L' = a_q + b_ramp ∘ u_L'`` with
``u_L' = −Ψ(t_{k+1})ᵀ (n ∘ f')``. With springs (:mod:`rpvuq.vsi.launch_coupling.vehicle`) the
contact law at ``t_{k+1}`` then reads, per wheel and with the current contact state ``α``,

    f' = α [f_s + n ∘ (s_L + T_L f' − s_D − T_D e')],
    e' = α (n ∘ f_s + s_L + T_L f') + (1 − α) (s_V + T_V e') − α_s n ∘ f_s,

``s_L + T_L f'`` the rails' ``k_c r + c_c ṙ`` at the new time (rigid part plus the launcher's
affine response), ``s_V + T_V e'`` the vehicle's ``k_c u_W + c_c Φ_W q̇`` and ``s_D + T_D e'`` the
same with the damping reaction ``W q̇ − B ė`` (``ė'`` by the BDF2 rate). A unilateral contact
state is found by an active-set iteration on this system (after a few sweeps only releases of
wheels in tension are allowed, so that a cycling set settles). With the large-mass contact the
step solves the added-mass system of :mod:`rpvuq.vsi.launch_coupling.large_mass` instead.
"""

from dataclasses import dataclass

import numpy as np

from rpvuq.dynamics.modal import step_coefficients
from rpvuq.errors import ConfigError
from rpvuq.vsi.launch_coupling.active_set import compiled_available, rail_window
from rpvuq.vsi.launch_coupling.foh import (
    _damping_reaction_maps,
    _vehicle_foh,
    _vehicle_input_maps,
)
from rpvuq.vsi.launch_coupling.modal import _MAX_ACTIVE_SET, VehicleModal
from rpvuq.vsi.launch_coupling.problem import LaunchProblem

__all__ = ["StepState", "step_monolithic"]

_ACTIVE_SET_SWEEPS = 8  # active-set sweeps per step before only releases are allowed


@dataclass
class StepState:
    """Everything the stepping needs at one sample.

    Attributes
    ----------
    y_v : ndarray, shape (2 m_v,)
        Vehicle modal state ``(q, q̇)`` [m √kg, m √kg/s].
    q_l, qd_l : ndarray, shape (m_L,)
        Launcher modal coordinates and velocities (shape (0,) without a launcher).
    f : ndarray, shape (n_w,)
        Contact forces [N], compressive positive.
    e : ndarray, shape (n_w,)
        The vehicle's contact modal-force weights [N].
    alpha : ndarray, shape (n_w,)
        Contact state (1 closed, 0 open).
    e_prev : ndarray, shape (n_w,) or None
        ``e`` one sample earlier (for the BDF2 rate ``ė``); None: ``e`` (a state at rest).
    """

    y_v: np.ndarray
    q_l: np.ndarray
    qd_l: np.ndarray
    f: np.ndarray
    e: np.ndarray
    alpha: np.ndarray
    e_prev: np.ndarray | None = None  # e one sample earlier (for the BDF2 rate ė)

    def __post_init__(self):
        if self.e_prev is None:
            self.e_prev = self.e.copy()


def step_monolithic(problem: LaunchProblem, state: StepState, j0: int, j1: int) -> dict:
    """Advance vehicle and launcher together from sample ``j0`` (``state``) to ``j1``: the
    monolithic exact stepping of :func:`~rpvuq.vsi.launch_coupling.coupling.solve_monolithic`,
    spring or large-mass contact (module docstring).

    Returns
    -------
    dict
        ``f``, ``e`` [N] and ``act`` (bool) (n_w, w), ``y_v`` (2 m_v, w), ``q_l``, ``qd_l``
        (m_L, w), and ``state`` (the :class:`StepState` at ``j1``); w = j1 - j0 + 1.

    Raises
    ------
    ConfigError
        ``problem`` has no launcher (a rigid launcher has no coupled step).
    """
    if problem.launcher is None:
        raise ConfigError("problem.launcher = None is not accepted: expected a LauncherModal")
    if problem.vehicle.large:
        return _step_solve_large_mass(problem, state, j0, j1)
    return _step_solve(problem, state, j0, j1)


# --------------------------------------------------------------------------------------------
# the affine parts of one step, shared with the stability check (timestep.step_map)


@dataclass(frozen=True)
class _SpringInterface:
    """The vehicle side of one spring-contact step (module docstring).

    ``a_v`` (2m, 2m), ``hold_v`` (2m, n_w) and ``gr_phi = G_ramp Φ_Wᵀ`` (2m, n_w): one step
    ``y' = a_v y + hold_v e + gr_phi e'``; ``rho_v`` (n_w, 2m): ``k_c u_W + c_c Φ_W q̇`` of a
    state (the static correction's ``H_W e`` apart); ``t_v`` (n_w, n_w): that of the new state
    per unit ``e'``, ``td_v`` the same with the damping reaction ``W q̇' − B ė'``; ``w_d``, ``b_d``
    the damping-reaction maps ``W``, ``B``.
    """

    a_v: np.ndarray
    hold_v: np.ndarray
    gr_phi: np.ndarray
    rho_v: np.ndarray
    t_v: np.ndarray
    td_v: np.ndarray
    w_d: np.ndarray
    b_d: np.ndarray


def _spring_interface(veh: VehicleModal, dt: float) -> _SpringInterface:
    phi = veh.wheel_shapes
    k, c = veh.stiffness, veh.dashpot
    m_v = veh.n_modes
    a_v, gh_v, gr_v = _vehicle_foh(veh, dt)
    c_eff = np.diag(c) - k[:, None] * veh.wheel_residual * c[None, :]
    rho_v = np.hstack([k[:, None] * phi, c_eff @ phi])  # (n_w, 2 m_v): k u_W + c_c Φ_W q̇
    hold_v, gr_phi = _vehicle_input_maps(veh, dt, gh_v, gr_v)
    t_v = rho_v @ gr_phi + k[:, None] * veh.wheel_residual  # (n_w, n_w)
    w_d, b_d = _damping_reaction_maps(veh)
    # f row: with the damping reaction −n (W q̇' − B ė'), ė' = (3 e' − 4 e_k + e_{k−1}) / 2dt
    td_v = t_v + w_d @ gr_phi[m_v:] - 1.5 * b_d / dt
    return _SpringInterface(a_v, hold_v, gr_phi, rho_v, t_v, td_v, w_d, b_d)


def _large_mass_interface(veh: VehicleModal, dt: float):
    """The vehicle side of one large-mass step: ``a_v``, ``hold_v``, ``gr_phi`` as for springs,
    the diagonal damping and stiffness ``d_v``, ``w2_v`` (m,) and ``Z`` (m, n_w) of
    ``q̈' = Z e' + z_0``."""
    m_v = veh.n_modes
    a_v, gh_v, gr_v = _vehicle_foh(veh, dt)
    hold_v, gr_phi = _vehicle_input_maps(veh, dt, gh_v, gr_v)
    d_v, w2_v = np.diag(veh.damping), veh.omega**2
    z_map = veh.wheel_shapes.T - d_v[:, None] * gr_phi[m_v:] - w2_v[:, None] * gr_phi[:m_v]
    return a_v, hold_v, gr_phi, d_v, w2_v, z_map


def _launcher_step(lau, dt: float):
    """The launcher's exact FOH coefficients, its damping ``2ζω`` and stiffness ``ω²`` (m_L,) and
    ``β = 1 − 2ζω c_ramp − ω² b_ramp``, the new modal acceleration per unit new modal force."""
    cl = step_coefficients(lau.omega, lau.zeta, dt)
    d_l, w2_l = 2.0 * lau.zeta * lau.omega, lau.omega**2
    beta = 1.0 - d_l * cl.c_ramp - w2_l * cl.b_ramp
    return cl, d_l, w2_l, beta


def _launcher_predictor(cl, q_l, qd_l, u_lk):
    """The launcher's new ``q, q̇`` without the new load's ramp (``u_lk`` the modal force at
    the start of the step, held)."""
    aq = cl.a11 * q_l + cl.a12 * qd_l + (cl.b_hold - cl.b_ramp) * u_lk
    aqd = cl.a21 * q_l + cl.a22 * qd_l + (cl.c_hold - cl.c_ramp) * u_lk
    return aq, aqd


# --------------------------------------------------------------------------------------------
# spring contact


class _History:
    """Histories over a window of w samples, sample 0 from the start state."""

    def __init__(self, state: StepState, width: int, m_l: int | None):
        n_w = state.f.size
        self.y_v = np.empty((state.y_v.size, width))
        self.f, self.e = np.empty((n_w, width)), np.empty((n_w, width))
        self.act = np.ones((n_w, width), bool)
        self.q_l = self.qd_l = None
        if m_l is not None:
            self.q_l, self.qd_l = np.empty((m_l, width)), np.empty((m_l, width))
        self.record(0, state.y_v, state.f, state.e, state.alpha > 0, state.q_l, state.qd_l)

    def record(self, i, y_v, f, e, act=None, q_l=None, qd_l=None):
        self.y_v[:, i], self.f[:, i], self.e[:, i] = y_v, f, e
        if act is not None:
            self.act[:, i] = act
        if self.q_l is not None:
            self.q_l[:, i], self.qd_l[:, i] = q_l, qd_l

    def result(self, end: StepState) -> dict:
        return {
            "f": self.f,
            "e": self.e,
            "act": self.act,
            "y_v": self.y_v,
            "q_l": self.q_l,
            "qd_l": self.qd_l,
            "state": end,
        }


def _step_solve(
    problem: LaunchProblem, state: StepState, j0: int, j1: int, rail=None, backend="auto"
):
    """Advance from sample j0 (``state``) to j1, the contact forces at each new time solved
    implicitly with the current contact state (module docstring). With ``rail`` (r, ṙ for
    samples j0..j1) the vehicle runs alone on that prescribed rail; without it, vehicle and
    launcher are advanced together (the monolithic exact solve). ``backend``: ``"numba"`` the
    prescribed-rail window in one compiled call (:mod:`.active_set`), ``"numpy"`` one step at a
    time in numpy, ``"auto"`` numba when it is installed (the coupled step is numpy).

    Returns
    -------
    dict as :func:`step_monolithic` (``q_l``, ``qd_l`` None with ``rail``).
    """
    veh = problem.vehicle
    dt = problem.dt
    k, c, n = veh.stiffness, veh.dashpot, veh.normal
    m_v = veh.n_modes
    cache = problem.__dict__.setdefault("_step_cache", {})
    if "iface" not in cache:  # the vehicle side of a step: the same for every window
        cache["iface"] = _spring_interface(veh, dt)
    iface = cache["iface"]
    inverses = cache.setdefault("contact_inverses", {})
    coupled = rail is None
    if not coupled and (backend == "numba" or (backend == "auto" and compiled_available())):
        return _rail_window_compiled(problem, iface, state, j0, j1, rail)
    if coupled:
        cl = step_coefficients(problem.launcher.omega, problem.launcher.zeta, dt)
        psi = problem.psi
    width = j1 - j0 + 1
    y_v, f_k, e_k, alpha = state.y_v.copy(), state.f.copy(), state.e.copy(), state.alpha.copy()
    e_km1 = state.e_prev.copy()
    hist = _History(state, width, problem.launcher.n_modes if coupled else None)
    q_l, qd_l = state.q_l, state.qd_l
    if coupled:
        q_l, qd_l = state.q_l.copy(), state.qd_l.copy()
    for i in range(1, width):
        j = j0 + i
        av = iface.a_v @ y_v + iface.hold_v @ e_k
        s_v = iface.rho_v @ av
        sd_v = s_v + iface.w_d @ av[m_v:] + iface.b_d @ (4.0 * e_k - e_km1) / (2.0 * dt)
        if coupled:
            aq, aqd = _launcher_predictor(cl, q_l, qd_l, -(psi[:, j - 1].T @ (n * f_k)))
            s_l, t_l = _launcher_contact_rows(problem, cl, j, aq, aqd)
        else:
            s_l = k * rail[0][:, i] + c * rail[1][:, i]
            t_l = None
        fs = problem.static_trial[:, j]
        f_new, e_new, alpha = _contact_step(veh, iface, alpha, s_l, t_l, s_v, sd_v, fs, inverses)
        y_v = av + iface.gr_phi @ e_new
        if coupled:
            u_l = -(psi[:, j].T @ (n * f_new))
            q_l = aq + cl.b_ramp * u_l
            qd_l = aqd + cl.c_ramp * u_l
        e_km1 = e_k
        f_k, e_k = f_new, e_new
        hist.record(i, y_v, f_k, e_k, alpha > 0, q_l, qd_l)
    return hist.result(StepState(y_v, q_l, qd_l, f_k, e_k, alpha, e_km1))


def _rail_window_compiled(problem: LaunchProblem, iface, state: StepState, j0, j1, rail):
    """:func:`_step_solve` on a prescribed rail by the compiled window of :mod:`.active_set`."""
    veh = problem.vehicle
    table = problem.__dict__["_step_cache"].setdefault("compiled_inverses", {})
    s_l = veh.stiffness[:, None] * rail[0] + veh.dashpot[:, None] * rail[1]
    start = (state.y_v, state.f, state.e, state.alpha, state.e_prev)
    fs = problem.static_trial[:, j0 : j1 + 1]
    n_w = veh.normal.size
    max_sweeps = _MAX_ACTIVE_SET + n_w
    y_v, f, e, act, alpha = rail_window(
        iface, veh, table, start, s_l, fs, problem.dt, max_sweeps, _ACTIVE_SET_SWEEPS
    )
    e_km1 = e[:, -2].copy() if f.shape[1] > 1 else state.e_prev.copy()
    end = StepState(
        y_v[:, -1].copy(), state.q_l, state.qd_l, f[:, -1].copy(), e[:, -1].copy(), alpha, e_km1
    )
    return {"f": f, "e": e, "act": act, "y_v": y_v, "q_l": None, "qd_l": None, "state": end}


def _launcher_contact_rows(problem: LaunchProblem, cl, j: int, aq, aqd):
    """``k_c r + c_c ṙ`` of the rails at sample ``j`` as ``s_L + T_L f'`` (n_w,), (n_w, n_w):
    the rigid rails and the launcher's predicted state ``aq``, ``aqd`` plus its ramp response
    to the new wheel loads."""
    veh = problem.vehicle
    k, c, n = veh.stiffness, veh.dashpot, veh.normal
    v = problem.v
    p, px = problem.psi[:, j], problem.psi_x[:, j]
    kp = k[:, None] * p + (c * v[j])[:, None] * px  # (n_w, m_l)
    cp = c[:, None] * p
    s_l = k * problem.R[:, j] + c * v[j] * problem.R_x[:, j] + kp @ aq + cp @ aqd
    t_l = -((kp * cl.b_ramp + cp * cl.c_ramp) @ p.T) * n[None, :]
    return s_l, t_l


def _contact_step(
    veh: VehicleModal, iface: _SpringInterface, alpha, s_l, t_l, s_v, sd_v, fs, inverses=None
):
    """The new contact forces ``f'``, weights ``e'`` and contact state of one step (module
    docstring; ``fs`` the static trial forces at the new time): one solve for bilateral
    contacts, an active-set iteration over the compression-only wheels otherwise. ``t_l`` None:
    a prescribed rail (``T_L = 0``): the system is block triangular, ``e'`` from
    ``(I − (1 − α) T_V)`` (its inverse kept in ``inverses`` per contact state) and ``f'`` from
    it."""
    n = veh.normal
    only = veh.compression_only
    alpha_s = veh.static_active.astype(float)
    n_w = fs.size
    t_v, td_v = iface.t_v, iface.td_v
    eye = np.eye(n_w)
    inverses = {} if inverses is None else inverses
    sweeps, settle = 0, False
    for _ in range(_MAX_ACTIVE_SET + n_w):
        da, db = alpha[:, None], (1.0 - alpha)[:, None]
        rhs_f = alpha * (fs + n * (s_l - sd_v))
        rhs_e = alpha * (n * fs + s_l) + (1.0 - alpha) * s_v - alpha_s * n * fs
        if t_l is None:
            key = alpha.tobytes()
            inverse = inverses.get(key)
            if inverse is None:
                inverse = inverses[key] = np.linalg.inv(eye - db * t_v)
            e_new = inverse @ rhs_e
            td_e = td_v @ e_new
            f_new = rhs_f - alpha * n * td_e
            rail_f = 0.0
        else:
            mat = np.empty((2 * n_w, 2 * n_w))
            mat[:n_w, :n_w] = eye - da * (n[:, None] * t_l)
            mat[:n_w, n_w:] = da * (n[:, None] * td_v)
            mat[n_w:, :n_w] = -da * t_l
            mat[n_w:, n_w:] = eye - db * t_v
            sol = np.linalg.solve(mat, np.concatenate([rhs_f, rhs_e]))
            f_new, e_new = sol[:n_w], sol[n_w:]
            td_e = td_v @ e_new
            rail_f = t_l @ f_new
        if not veh.unilateral:
            break
        trial = fs + n * (s_l + rail_f - sd_v - td_e)
        if settle:  # cycling: only release wheels in tension until none is left
            if not np.any(only & (f_new < 0.0)):
                break
            new_alpha = alpha * ~(only & (f_new < 0.0))
        else:
            new_alpha = np.where(only, trial > 0.0, True).astype(float)
            if np.array_equal(new_alpha, alpha):
                break
        sweeps += 1
        settle = settle or sweeps >= _ACTIVE_SET_SWEEPS
        alpha = new_alpha
    return f_new, e_new, alpha


# --------------------------------------------------------------------------------------------
# large-mass contact


def _large_mass_contact(veh: VehicleModal, z_map, z0, c, t, fs=None):
    """Contact forces of the large-mass vehicle at one sample, solved implicitly.

    The vehicle's modal accelerations are affine in its modal-force weights, ``q̈ = Z e + z0``
    (``Z (m, n_w)``), and the rail acceleration at the wheels affine in the wheel loads,
    ``r̈ = c − T f`` (the launcher's response; ``T = 0`` for rigid rails). With ``e = m_L r̈``
    and ``f = f_s + n ∘ m_L (r̈ − Φ_W q̈)``: ``(I + E T) f = f_s − n m_L Φ_W z0 + E c`` with
    ``E = diag(n m_L) (I − Φ_W Z diag(m_L))`` (``f_s``: ``fs``, default ``veh.static_trial``).
    Returns (f, e, r̈).
    """
    m_l, n, phi = veh.large_mass, veh.normal, veh.wheel_shapes
    fs = veh.static_trial if fs is None else fs
    big = (n * m_l)[:, None] * (np.eye(m_l.size) - phi @ (z_map * m_l[None, :]))
    rhs = fs - n * m_l * (phi @ z0) + big @ c
    f = np.linalg.solve(np.eye(m_l.size) + big @ t, rhs)
    rdd = c - t @ f
    return f, m_l * rdd, rdd


def _step_solve_large_mass(problem: LaunchProblem, state: StepState, j0: int, j1: int):
    """Monolithic exact stepping of the large-mass vehicle on the launcher (see
    :func:`_step_solve`): at each step both modal models are affine in the new wheel loads
    (exact FOH), and :func:`_large_mass_contact` solves for them."""
    veh, lau = problem.vehicle, problem.launcher
    dt = problem.dt
    m_v = veh.n_modes
    n = veh.normal
    a_v, hold_v, gr_phi, d_v, w2_v, z_map = _large_mass_interface(veh, dt)
    launcher_step = _launcher_step(lau, dt)
    cl = launcher_step[0]
    v, a = problem.v, problem.a
    rdd_rigid = a[None, :] * problem.R_x + (v * v)[None, :] * problem.R_xx
    width = j1 - j0 + 1
    y_v, q_l, qd_l = state.y_v.copy(), state.q_l.copy(), state.qd_l.copy()
    f_k, e_k = state.f.copy(), state.e.copy()
    hist = _History(state, width, lau.n_modes)
    hist.act[:, 0] = True  # bilateral: every contact closed
    for i in range(1, width):
        j = j0 + i
        av = a_v @ y_v + hold_v @ e_k
        z0 = -d_v * av[m_v:] - w2_v * av[:m_v]
        aq, aqd = _launcher_predictor(cl, q_l, qd_l, -(problem.psi[:, j - 1].T @ (n * f_k)))
        c, t = _large_mass_rail_rows(problem, launcher_step, j, aq, aqd, rdd_rigid[:, j])
        f_new, e_new, _ = _large_mass_contact(veh, z_map, z0, c, t, problem.static_trial[:, j])
        y_v = av + gr_phi @ e_new
        u_l = -(problem.psi[:, j].T @ (n * f_new))
        q_l, qd_l = aq + cl.b_ramp * u_l, aqd + cl.c_ramp * u_l
        f_k, e_k = f_new, e_new
        hist.record(i, y_v, f_k, e_k, None, q_l, qd_l)
    end = StepState(y_v, q_l, qd_l, f_k, e_k, state.alpha, hist.e[:, -2].copy())
    return hist.result(end)


def _large_mass_rail_rows(problem: LaunchProblem, launcher_step, j: int, aq, aqd, rdd_rigid):
    """The rail acceleration at the wheels at sample ``j`` as ``r̈ = c − T f'`` (n_w,),
    (n_w, n_w): rigid rails plus the launcher terms ``Y_tt + 2v Y_xt + v² Y_xx + a Y_x`` of its
    predicted state and of its response to the new wheel loads."""
    cl, d_l, w2_l, beta = launcher_step
    n = problem.vehicle.normal
    v, a = problem.v, problem.a
    p, px = problem.psi[:, j], problem.psi_x[:, j]
    quad = (v[j] * v[j]) * problem.psi_xx[:, j] + a[j] * px
    c = rdd_rigid + p @ (-d_l * aqd - w2_l * aq) + 2.0 * v[j] * (px @ aqd) + quad @ aq
    t_l = p * beta[None, :] + 2.0 * v[j] * px * cl.c_ramp[None, :] + quad * cl.b_ramp[None, :]
    t = (t_l @ p.T) * n[None, :]
    return c, t
