r"""The coupled launch solves: the staggered iteration (:func:`solve_iterative`) and the
monolithic solves (:func:`solve_monolithic`: exact per step, or Newmark as a check).

Both start from the rigid-rail pass (the vehicle alone on the rigid uneven rails) and report a
:class:`~rpvuq.vsi.launch_coupling.problem.LaunchResponse`. The monolithic exact solve is the
per-step engine of :mod:`rpvuq.vsi.launch_coupling.stepping`; the iteration alternates the
passes of :mod:`rpvuq.vsi.launch_coupling.windows`, and converged it satisfies the same
discrete equations.

The iterative scheme (source study, figure 5)
-------------------------------------------------------------
0. Vehicle on rigid but uneven rails (``Y = 0``): wheel loads ``P_0`` and the response to the
   track unevenness.
1. The wheel loads ``P_k`` move along the launcher rails: launcher modal response (exact).
2. Launcher feedback at the wheels: ``Y, Y_t, Y_x, Y_xt, Y_xx, Y_tt`` from ``q_L, q̇_L, q̈_L`` and
   ``N, N_x, N_xx`` at ``x_w(t)``; rail motion ``r = R + Y``, ``ṙ``, ``r̈`` as in
   :mod:`rpvuq.vsi.launch_coupling.problem`.
3. The vehicle on that moving surface: new wheel loads ``P̃_k``.
4. Converged when ``‖P̃_k − P_k‖ / ‖P̃_k − P_s‖ < tolerance`` (2-norm over wheels and time;
   ``P_s`` the static loads, so the change is measured against the dynamic part; floored at 1e-4
   of ``‖P̃_k‖``); otherwise a new estimate ``P_{k+1}`` and back to 1. Updates: ``"aitken"``
   (vector Aitken, Irons–Tuck / Küttler–Wall), ``"iqn_ils"`` (the default; interface quasi-Newton
   with inverse Jacobian from a least-squares model, Degroote et al. 2009: the secant
   information of all previous iterations, ``P_{k+1} = P̃_k + W c`` with ``c`` minimising
   ``‖V c + ρ_k‖``) or ``"constant"`` (fixed under-relaxation). Not converging within
   ``max_iterations`` (or a non-finite residual) raises :class:`~rpvuq.errors.ConvergenceError`
   carrying the :class:`~rpvuq.vsi.response.IterationHistory`.

Time windows (``window``): the same iteration over successive windows of the history (waveform
relaxation), each to the tolerance and starting from the converged state at its start. Whole
histories amplify every coupled resonance of the heavy vehicle on the launcher at once (the
iteration map's gain at a launcher resonance is about the vehicle-to-modal-mass ratio times the
resonant amplification 1/2ζ); a short window leaves no time for resonant build-up, so the
iteration contracts fast: see the README for the measured limits.

Sources: ``track_unevenness`` is the response of step 0 (rigid rails); ``launcher_feedback`` is
the converged coupled response minus it. Accelerations are those of the dynamic part (the static
state has none); wheel loads are reported whole, with the static loads separately.
"""

import numpy as np
import scipy.linalg as la

from rpvuq.constants import ACCELERATORS
from rpvuq.errors import ConfigError, ConvergenceError, RpvuqError
from rpvuq.vsi.iterative import aitken_factor
from rpvuq.vsi.launch_coupling.foh import _accelerations, _vehicle_force
from rpvuq.vsi.launch_coupling.initial import _static_modal_state, initial_state
from rpvuq.vsi.launch_coupling.newmark import _newmark
from rpvuq.vsi.launch_coupling.problem import LaunchProblem, LaunchResponse
from rpvuq.vsi.launch_coupling.stepping import StepState, step_monolithic
from rpvuq.vsi.launch_coupling.timestep import _check_blow_up, check_time_step
from rpvuq.vsi.launch_coupling.windows import _launcher_window, step_vehicle
from rpvuq.vsi.response import IterationHistory

__all__ = ["ACCELERATORS", "solve_iterative", "solve_monolithic"]


# --------------------------------------------------------------------------------------------
# iterative coupling


def solve_iterative(
    problem: LaunchProblem,
    *,
    tolerance: float = 1e-3,
    max_iterations: int = 50,
    relaxation: float = 1.0,
    accelerator: str = "iqn_ils",
    window: float | None = 0.02,
) -> LaunchResponse:
    """Staggered coupling of vehicle and launcher (module docstring).

    Parameters
    ----------
    problem : LaunchProblem
    tolerance : float
        Relative change of the wheel-load histories (against their dynamic part), in (0, 1).
    max_iterations : int
        Launcher passes at most (per window), >= 1.
    relaxation : float
        Initial (``aitken``, ``iqn_ils``) or fixed (``constant``) relaxation factor in (0, 1].
    accelerator : {"aitken", "iqn_ils", "constant"}
        Default ``"iqn_ils"`` (the config's default).
    window : float or None
        ``None``: iterate whole histories (the source study's scheme). A duration [s] (default
        0.02 s, the config's default: whole histories diverge at physical contact stiffnesses
        on the bundled models): iterate
        time windows of that length one after the other (waveform relaxation), each to the
        tolerance, the next starting from the converged end state; the windows' residuals are
        combined per iteration as their maximum.

    Returns
    -------
    LaunchResponse
        With ``history`` (residual and relaxation per iteration; for windows, the maximum
        residual over the windows still iterating at that iteration and NaN factors) and
        ``extra`` holding ``window_iterations`` (one count per window).

    Raises
    ------
    ConvergenceError
        Not converged within ``max_iterations`` or diverged; ``error.history`` is the
        :class:`IterationHistory`.
    """
    tol, omega = _check_iteration_args(tolerance, max_iterations, relaxation, accelerator, window)
    check_time_step(problem)
    rigid = _rigid_pass(problem)
    if problem.launcher is None:
        f0, qdd0, act0 = rigid
        history = IterationHistory(np.zeros(0), np.zeros(0), True, tol)
        return _response(problem, f0, qdd0, act0, rigid, None, history, "iterative")
    nt = problem.nt
    width = nt - 1 if window is None else max(1, round(float(window) / problem.dt))
    state = initial_state(problem, rigid=False)
    f_rigid = rigid[0]
    whole = _Whole(problem, f_rigid)
    all_res, all_fac, counts = [], [], []
    whole.f[:, 0] = state.f
    j0 = 0
    while j0 < nt - 1:
        j1 = min(j0 + width, nt - 1)
        guess = f_rigid[:, j0 : j1 + 1] + (state.f - f_rigid[:, j0])[:, None]
        guess[:, 0] = state.f
        result, res, fac, ok = _iterate_window(
            problem, state, j0, j1, guess, tol, max_iterations, omega, accelerator
        )
        all_res.append(res)
        all_fac.append(fac)
        counts.append(len(res))
        if not ok:
            history = _combined_history(all_res, all_fac, window, tol, False)
            where = (
                "" if window is None else f" in the window starting at t = {problem.time[j0]:.4g} s"
            )
            raise ConvergenceError(
                f"launch coupling did not converge{where}: relative wheel-load change "
                f"{res[-1]:.3e} after {len(res)} iteration(s), tolerance {tol:.3e} "
                f"(max_iterations = {max_iterations}, accelerator = {accelerator!r}, "
                f"window = {window}); try accelerator = 'iqn_ils', a shorter window or "
                "solve_monolithic",
                history=history,
            )
        state = whole.put(j0, j1, result)
        j0 = j1
    history = _combined_history(all_res, all_fac, window, tol, True)
    qdd = _accelerations(problem.vehicle, whole.q, whole.qd, _vehicle_force(problem, whole.e))
    return _response(
        problem,
        whole.f,
        qdd,
        whole.act,
        rigid,
        whole.launcher,
        history,
        "iterative",
        {"window_iterations": np.array(counts), "window_steps": width},
    )


class _Whole:
    """The converged windows' histories, pieced together over the whole grid."""

    def __init__(self, problem: LaunchProblem, f_rigid):
        nt = problem.nt
        self.f = np.empty_like(f_rigid)
        self.q, self.qd = (np.empty((problem.vehicle.n_modes, nt)) for _ in range(2))
        self.e = np.empty_like(f_rigid)
        self.act = np.ones(self.f.shape, bool)
        m_l = problem.launcher.n_modes
        self.launcher = tuple(np.empty((m_l, nt)) for _ in range(3))

    def put(self, j0: int, j1: int, result) -> StepState:
        """Store a converged window's result; returns the state at its end."""
        new, (q_w, qd_w, e_w), act_w, lau_w, end = result
        sl = slice(j0, j1 + 1)
        self.f[:, sl], self.act[:, sl] = new, act_w
        self.q[:, sl], self.qd[:, sl], self.e[:, sl] = q_w, qd_w, e_w
        for full, part in zip(self.launcher, lau_w, strict=True):
            full[:, sl] = part
        return StepState(
            end.y_v,
            lau_w[0][:, -1].copy(),
            lau_w[1][:, -1].copy(),
            end.f,
            end.e,
            end.alpha,
            end.e_prev,
        )


def _check_iteration_args(tolerance, max_iterations, relaxation, accelerator, window):
    tol = float(tolerance)
    if not 0.0 < tol < 1.0:
        raise ConfigError(f"tolerance = {tolerance!r} is not accepted: expected a number in (0, 1)")
    if (
        isinstance(max_iterations, bool)
        or not isinstance(max_iterations, int | np.integer)
        or max_iterations < 1
    ):
        raise ConfigError(
            f"max_iterations = {max_iterations!r} is not accepted: expected an integer >= 1"
        )
    omega = float(relaxation)
    if not 0.0 < omega <= 1.0:
        raise ConfigError(f"relaxation = {relaxation!r} is not accepted: expected (0, 1]")
    if accelerator not in ACCELERATORS:
        raise ConfigError(
            f"accelerator = {accelerator!r} is not accepted: expected one of {ACCELERATORS}"
        )
    if window is not None and not (np.isfinite(float(window)) and float(window) > 0):
        raise ConfigError(f"window = {window!r} is not accepted: expected None or > 0 s")
    return tol, omega


class _IqnIls:
    """Interface quasi-Newton with a least-squares inverse-Jacobian model (IQN-ILS)."""

    def __init__(self, omega, max_columns=40):
        self.omega = omega
        self.max_columns = max_columns
        self.prev_res = None
        self.prev_out = None
        self.v = []
        self.w = []

    def update(self, load, new):
        res = (new - load).ravel()
        out = new.ravel()
        if self.prev_res is not None:
            self.v.insert(0, res - self.prev_res)
            self.w.insert(0, out - self.prev_out)
            del self.v[self.max_columns :], self.w[self.max_columns :]
        self.prev_res, self.prev_out = res, out
        if not self.v:
            return load + self.omega * (new - load), self.omega
        vm = np.stack(self.v, 1)
        wm = np.stack(self.w, 1)
        qm, rm = np.linalg.qr(vm)
        diag = np.abs(np.diag(rm))
        keep = diag > 1e-10 * diag.max()
        if not np.all(keep):  # drop (nearly) dependent secant columns
            idx = np.flatnonzero(keep)
            self.v = [self.v[i] for i in idx]
            self.w = [self.w[i] for i in idx]
            vm, wm = vm[:, idx], wm[:, idx]
            qm, rm = np.linalg.qr(vm)
        coef = la.solve_triangular(rm, -(qm.T @ res))
        return (out + wm @ coef).reshape(load.shape), np.nan


def _iterate_window(problem, state, j0, j1, guess, tol, max_iterations, omega, accelerator):
    """Iterate one window [j0, j1] to convergence; returns (results, residuals, factors, ok)."""
    static = problem.static_load(slice(j0, j1 + 1))
    load = guess
    residuals, factors = [], []
    previous = None
    iqn = _IqnIls(omega) if accelerator == "iqn_ils" else None
    result = None
    for _ in range(int(max_iterations)):
        launcher = _launcher_window(problem, state, j0, j1, load)
        r, rd, rdd, _ = problem.rail_window(j0, j1, launcher)
        new, e, act, q_v, qd_v, end = step_vehicle(problem, state, j0, j1, (r, rd, rdd))
        result = (new, (q_v, qd_v, e), act, launcher, end)
        change = new - load
        scale = max(float(np.linalg.norm(new - static)), 1e-4 * float(np.linalg.norm(new)))
        size = float(np.linalg.norm(change))
        residual = size / scale if scale > 0.0 else size
        residuals.append(residual)
        if not np.isfinite(residual):
            factors.append(np.nan)
            return result, residuals, factors, False
        if residual < tol:
            factors.append(np.nan)
            return result, residuals, factors, True
        if iqn is not None:
            load, factor = iqn.update(load, new)
            load[:, 0] = state.f  # the window's first sample is known
            factors.append(factor)
            continue
        if accelerator == "aitken" and previous is not None:
            omega = aitken_factor(omega, previous, change)
        factors.append(omega)
        load = load + omega * change
        previous = change
    return result, residuals, factors, False


def _combined_history(all_res, all_fac, window, tol, converged):
    if window is None:
        return IterationHistory(np.asarray(all_res[0]), np.asarray(all_fac[0]), converged, tol)
    n = max(len(r) for r in all_res)
    res = np.full(n, 0.0)
    for r in all_res:
        res[: len(r)] = np.maximum(res[: len(r)], r)
    return IterationHistory(res, np.full(n, np.nan), converged, tol)


# --------------------------------------------------------------------------------------------
# monolithic coupling


def solve_monolithic(problem: LaunchProblem, *, method: str = "exact") -> LaunchResponse:
    """Vehicle and launcher coupled at every time step (module docstring).

    Parameters
    ----------
    problem : LaunchProblem
    method : {"exact", "newmark"}
        ``"exact"``: both modal models with the exact FOH recursion, contact forces solved
        implicitly at each step (any scenario, unilateral included; spring or large-mass
        contact). ``"newmark"``: average acceleration on the assembled time-varying coupled
        matrices (bilateral scenarios, spring contact).

    Returns
    -------
    LaunchResponse
    """
    if method not in ("exact", "newmark"):
        raise ConfigError(f"method = {method!r} is not accepted: expected 'exact' or 'newmark'")
    rigid = _rigid_pass(problem)
    if problem.launcher is None:
        f0, qdd0, act0 = rigid
        return _response(problem, f0, qdd0, act0, rigid, None, None, f"monolithic-{method}")
    if method == "newmark" and problem.vehicle.large:
        raise ConfigError(
            "method = 'newmark' is not accepted for the large-mass contact: use 'exact' (the "
            "Newmark matrices are assembled for the spring contact)"
        )
    if method == "exact":
        f, act, qdd_v, launcher = _monolithic_exact(problem)
    else:
        q_v0, q_l0 = _static_modal_state(problem, rigid=False)
        if problem.vehicle.unilateral:
            raise ConfigError(
                "method = 'newmark' is not accepted with compression-only contacts (the "
                "unilateral scenario, or up-stops under an up-stop law): use 'exact'"
            )
        f, qdd_v, launcher = _newmark(problem, q_v0, q_l0)
        act = np.ones(f.shape, bool)
    return _response(problem, f, qdd_v, act, rigid, launcher, None, f"monolithic-{method}")


def _monolithic_exact(problem: LaunchProblem):
    """The monolithic exact stepping over the whole grid: wheel loads f and contact state
    (n_w, nt), the vehicle's modal accelerations (m_v, nt), the launcher's ``q, q̇, q̈``."""
    check_time_step(problem)
    state = initial_state(problem, rigid=False)
    out = step_monolithic(problem, state, 0, problem.nt - 1)
    veh = problem.vehicle
    m = veh.n_modes
    q_v, qd_v = out["y_v"][:m], out["y_v"][m:]
    qdd_v = _accelerations(veh, q_v, qd_v, _vehicle_force(problem, out["e"]))
    lau = problem.launcher
    q, qd = out["q_l"], out["qd_l"]
    u_l = -np.einsum("wtm,wt->mt", problem.psi, veh.normal[:, None] * out["f"])
    qdd = u_l - (2.0 * lau.zeta * lau.omega)[:, None] * qd - (lau.omega**2)[:, None] * q
    return out["f"], out["act"], qdd_v, (q, qd, qdd)


# --------------------------------------------------------------------------------------------
# the rigid-rail pass and the response


def _rigid_pass(problem: LaunchProblem):
    state = initial_state(problem, rigid=True)
    j1 = problem.nt - 1
    r, rd, rdd, _ = problem.rail_window(0, j1)
    f, e, act, q, qd, _ = step_vehicle(problem, state, 0, j1, (r, rd, rdd))
    return f, _accelerations(problem.vehicle, q, qd, _vehicle_force(problem, e)), act


def _static_correction(problem, rail_acc, act):
    """Mode-acceleration correction of the sensor accelerations: ``sensor_residual @ ë`` with
    ``ë = α (k_c r̈ + c_c d r̈/dt)`` from the total rail acceleration at the wheels (inactive
    wheels contribute no correction)."""
    veh = problem.vehicle
    e_dd = veh.stiffness[:, None] * rail_acc
    if np.any(veh.dashpot):
        e_dd = e_dd + veh.dashpot[:, None] * np.gradient(rail_acc, problem.dt, axis=1)
    return veh.sensor_residual @ (act * e_dd)


def _response(problem, f, qdd, act, rigid, launcher, history, method, extra=None):
    veh = problem.vehicle
    f0, qdd0, act0 = rigid
    if launcher is None:
        fb_acc = np.zeros_like(f)
    else:
        v, a = problem.v, problem.a
        fb = problem.feedback(*launcher)
        fb_acc = fb["Y_tt"] + 2.0 * v * fb["Y_xt"] + v * v * fb["Y_xx"] + a * fb["Y_x"]
    rail_acc = problem.rigid_rail()[2]
    out = LaunchResponse(
        problem=problem,
        wheel_load=f,
        wheel_load_rigid=f0,
        static_load=veh.static_load,
        acceleration_rigid=veh.sensor_shapes @ qdd0 + _static_correction(problem, rail_acc, act0),
        acceleration=veh.sensor_shapes @ qdd + _static_correction(problem, rail_acc + fb_acc, act),
        launcher=launcher,
        rail_acceleration=rail_acc,
        feedback_acceleration=fb_acc,
        contact_active=act,
        history=history,
        method=method,
        extra=extra or {},
    )
    for name in ("wheel_load", "acceleration"):
        if not np.all(np.isfinite(getattr(out, name))):
            raise RpvuqError(f"the launch solve produced non-finite {name} values")
    _check_blow_up(problem, f, f0)
    return out
