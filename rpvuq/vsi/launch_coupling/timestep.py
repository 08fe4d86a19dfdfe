r"""Time-step checks: stability of the coupled step, the accuracy rule, the blow-up guard.

Exactness of the FOH steps (:mod:`rpvuq.vsi.launch_coupling.foh`) stops at the interface: the wheel
loads are taken linear over the step, which makes the coupled step only *conditionally stable*
(a frozen launcher kicked on the toy bodies grows by 1.18 / 1.38 / 1.04 per step at
Δt = 10 / 8 / 5 ms and decays below 4.4 ms; the bundled bodies are unstable at 5 ms, stable from
2.06 ms; the instability stays with Λ = 0 and H_W = 0), and once stable the wheel loads converge
at order 2 in Δt (measured on the toy bodies at 0.25–1 ms), the sensor accelerations (``ė`` at
the samples by central differences) at order 1–2. Hence two checks before a coupled solve:
:func:`check_time_step` refuses (``ConfigError`` naming the step ``problem.dt``, with the largest
stable step) a step whose one-step map of the frozen bilateral coupled system (shape rows and
speed held at the start, middle and end of the run, all contacts closed) has a spectral radius
above :data:`STABLE_RADIUS`; :func:`accurate_time_step` is the accuracy rule that
:func:`rpvuq.study.launch.run_launch` applies (10 steps per period of the highest retained mode the
input reaches, 6 samples per shortest rail wavelength). A result whose dynamic wheel load
exceeds :data:`BLOW_UP_WEIGHTS` times the vehicle's weight (or the rigid-rail dynamic load, if
larger) raises :class:`RpvuqError`.
"""

import numpy as np
import scipy.linalg as la

from rpvuq.errors import ConfigError, RpvuqError
from rpvuq.vsi.launch_coupling.modal import GRAVITY, VehicleModal
from rpvuq.vsi.launch_coupling.problem import LaunchProblem
from rpvuq.vsi.launch_coupling.stepping import (
    _large_mass_interface,
    _launcher_step,
    _spring_interface,
)

__all__ = [
    "BLOW_UP_WEIGHTS",
    "SAMPLES_PER_WAVELENGTH",
    "STABLE_RADIUS",
    "STEPS_PER_PERIOD",
    "accurate_time_step",
    "check_time_step",
    "spectral_radius",
    "stable_time_step",
    "step_map",
]

#: Largest accepted spectral radius of the frozen one-step map: 1 plus a margin for the
#: round-off of the ω = 0 modes (exactly 1; their eigenvalues come out within ~1e-8 of it).
STABLE_RADIUS = 1.0 + 1e-6
#: Accuracy rule: at least this many steps per period of the highest retained mode that the
#: input reaches (see :func:`accurate_time_step`) ...
STEPS_PER_PERIOD = 10.0
#: ... and this many samples per shortest rail wavelength passed at the top speed.
SAMPLES_PER_WAVELENGTH = 6.0
#: Blow-up guard: a dynamic wheel load above this many times the vehicle's weight (or the
#: dynamic wheel load on rigid rails, where that is larger: a stiff hyperstatic wheel set on
#: uneven rails) is an error.
BLOW_UP_WEIGHTS = 100.0


def step_map(problem: LaunchProblem, j: int, dt: float | None = None) -> np.ndarray:
    """The one-step map of the frozen bilateral coupled system at sample ``j``.

    The vehicle is held at rest at its position at sample ``j`` (shape rows frozen there,
    ``v = a = 0``: the moving-contact terms, which belong to the moving system, are left out)
    and every contact is closed (bilateral); the map is the linear part of one step of the
    monolithic exact stepping (:func:`~rpvuq.vsi.launch_coupling.stepping.step_monolithic`
    with α ≡ 1), the same discrete equations the converged iteration satisfies.

    Parameters
    ----------
    problem : LaunchProblem
        With a launcher.
    j : int
        Sample whose shape rows are frozen.
    dt : float, optional
        Time step [s] (default ``problem.dt``).

    Returns
    -------
    ndarray, shape (n, n)
        State order: springs ``(y_v, q_L, q̇_L, f, e, e_prev)``, n = 2 m_v + 2 m_L + 3 n_w;
        large_mass ``(y_v, q_L, q̇_L, f, e)``, n = 2 m_v + 2 m_L + 2 n_w (the fields of
        :class:`~rpvuq.vsi.launch_coupling.stepping.StepState`).
    """
    veh, lau = problem.vehicle, problem.launcher
    dt = problem.dt if dt is None else float(dt)
    n = veh.normal
    m_v, n_w, m_l = veh.n_modes, veh.wheel_shapes.shape[0], lau.n_modes
    launcher_step = _launcher_step(lau, dt)
    cl = launcher_step[0]
    p = problem.psi[:, j]
    large = veh.large
    size = 2 * m_v + 2 * m_l + (2 if large else 3) * n_w
    x = np.eye(size)
    o = np.cumsum([0, 2 * m_v, m_l, m_l, n_w, n_w])
    y, q, qd, f, e = (x[o[i] : o[i + 1]] for i in range(5))
    u_lk = -(p.T @ (n[:, None] * f))
    aq = cl.a11[:, None] * q + cl.a12[:, None] * qd + (cl.b_hold - cl.b_ramp)[:, None] * u_lk
    aqd = cl.a21[:, None] * q + cl.a22[:, None] * qd + (cl.c_hold - cl.c_ramp)[:, None] * u_lk
    if large:
        y_new, f_new, e_new = _large_mass_map(problem, j, dt, launcher_step, y, e, aq, aqd)
    else:
        y_new, f_new, e_new = _spring_map(problem, j, dt, cl, y, e, x[o[5] :], aq, aqd)
    u_l = -(p.T @ (n[:, None] * f_new))
    rows = [y_new, aq + cl.b_ramp[:, None] * u_l, aqd + cl.c_ramp[:, None] * u_l, f_new, e_new]
    if not large:
        rows.append(e)
    return np.vstack(rows)


def _spring_map(problem: LaunchProblem, j, dt, cl, y, e, e_prev, aq, aqd):
    """New vehicle state, contact forces and weights of the frozen spring-contact step, each a
    matrix over the state (columns)."""
    veh = problem.vehicle
    phi, n = veh.wheel_shapes, veh.normal
    m_v, n_w = veh.n_modes, phi.shape[0]
    p, px, v = problem.psi[:, j], problem.psi_x[:, j], 0.0  # frozen: at rest at sample j
    iface = _spring_interface(veh, dt)
    av = iface.a_v @ y + iface.hold_v @ e
    k, cc = veh.stiffness, veh.dashpot
    s_v = iface.rho_v @ av
    sd_v = s_v + iface.w_d @ av[m_v:] + iface.b_d @ (4.0 * e - e_prev) / (2.0 * dt)
    kp = k[:, None] * p + (cc * v)[:, None] * px
    cp = cc[:, None] * p
    s_l = kp @ aq + cp @ aqd
    t_l = -((kp * cl.b_ramp + cp * cl.c_ramp) @ p.T) * n[None, :]
    eye = np.eye(n_w)
    mat = np.block([[eye - n[:, None] * t_l, n[:, None] * iface.td_v], [-t_l, eye]])
    sol = np.linalg.solve(mat, np.vstack([n[:, None] * (s_l - sd_v), s_l]))
    f_new, e_new = sol[:n_w], sol[n_w:]
    return av + iface.gr_phi @ e_new, f_new, e_new


def _large_mass_map(problem: LaunchProblem, j, dt, launcher_step, y, e, aq, aqd):
    """The same for the large-mass contact (the added-mass solve of
    :func:`~rpvuq.vsi.launch_coupling.stepping._large_mass_contact` on matrices)."""
    veh = problem.vehicle
    phi, n = veh.wheel_shapes, veh.normal
    m_v, n_w = veh.n_modes, phi.shape[0]
    cl, d_l, w2_l, beta = launcher_step
    p, px, v = problem.psi[:, j], problem.psi_x[:, j], 0.0  # frozen: at rest at sample j
    a_v, hold_v, gr_phi, d_v, w2_v, z_map = _large_mass_interface(veh, dt)
    av = a_v @ y + hold_v @ e
    quad = 0.0 * px  # v² Ψ_xx + a Ψ_x at rest
    z0 = -d_v[:, None] * av[m_v:] - w2_v[:, None] * av[:m_v]
    c = p @ (-d_l[:, None] * aqd - w2_l[:, None] * aq) + 2.0 * v * (px @ aqd) + quad @ aq
    t_l = p * beta[None, :] + 2.0 * v * px * cl.c_ramp[None, :] + quad * cl.b_ramp[None, :]
    t = (t_l @ p.T) * n[None, :]
    m_big = veh.large_mass
    big = (n * m_big)[:, None] * (np.eye(n_w) - phi @ (z_map * m_big[None, :]))
    rhs = -(n * m_big)[:, None] * (phi @ z0) + big @ c
    f_new = np.linalg.solve(np.eye(n_w) + big @ t, rhs)
    e_new = m_big[:, None] * (c - t @ f_new)
    return av + gr_phi @ e_new, f_new, e_new


def _check_samples(problem: LaunchProblem):
    """Samples of the stability check: start, middle and end of the run."""
    nt = problem.nt
    return sorted({min(1, nt - 1), nt // 2, nt - 1})


def spectral_radius(problem: LaunchProblem, dt: float | None = None, samples=None) -> float:
    """Largest spectral radius of the frozen one-step map (:func:`step_map`) over ``samples``
    (default: start, middle and end of the run); ``dt`` defaults to the problem's step. A radius
    above 1 is a coupled step that amplifies its own state: the FOH interface of the exact
    stepping is only conditionally stable. NaN for a rigid launcher (no coupled step)."""
    if problem.launcher is None:
        return float("nan")
    samples = _check_samples(problem) if samples is None else samples
    return max(float(np.max(np.abs(la.eigvals(step_map(problem, j, dt))))) for j in samples)


def stable_time_step(problem: LaunchProblem, samples=None, upper: float | None = None) -> float:
    """The largest step (to 2 %, by bisection below ``upper``, default the problem's step)
    whose frozen one-step map has a spectral radius within :data:`STABLE_RADIUS`."""
    samples = _check_samples(problem) if samples is None else samples
    hi = problem.dt if upper is None else float(upper)
    if spectral_radius(problem, hi, samples) <= STABLE_RADIUS:
        return hi
    lo = hi
    while spectral_radius(problem, lo, samples) > STABLE_RADIUS:
        hi, lo = lo, lo / 2.0
        if lo < 1e-9:
            return 0.0
    while hi / lo > 1.02:
        mid = np.sqrt(lo * hi)
        if spectral_radius(problem, mid, samples) <= STABLE_RADIUS:
            lo = mid
        else:
            hi = mid
    return float(lo)


def accurate_time_step(vehicle: VehicleModal, launcher, velocity, wavelength=None) -> float:
    """The accuracy rule of the time step [s]: ``min(0.1 / f_acc, λ_min / (6 v))``.

    ``λ_min`` [m] is the shortest rail wavelength (None: smooth rails) and ``v`` [m/s] the top
    speed, so ``f_in = v / λ_min`` is the highest frequency of the rail input (smooth rails: the
    highest retained launcher frequency, the launcher's feedback being the only input; none
    with a rigid launcher too). ``f_acc = min(f_max, f_in)``, ``f_max`` the highest retained
    vehicle or launcher frequency: modes above the input band respond quasi-statically, their
    exact per-mode FOH has no period error and the static correction carries the truncated
    ones; the stability check (:func:`check_time_step`) covers every mode. Measured on the
    bundled reference launch (peak errors against dt = 0.125 ms, running wheels, measured
    rails): 0.2–0.3 % at 0.25 ms, 1.4–1.8 % at 0.5 ms, 4–6 % at 1 ms, 16–28 % at 2 ms; the rule
    gives 0.30 ms there (f_in = 333 Hz from the 0.12 m cut-off of the measured rails at 40 m/s,
    retained modes up to 488 Hz).
    """
    freqs = [np.asarray(vehicle.frequency_hz, float)]
    if launcher is not None:
        freqs.append(np.asarray(launcher.frequency_hz, float))
    f_max = max((float(np.max(f)) for f in freqs if f.size), default=0.0)
    if wavelength is not None and float(velocity) > 0:
        f_in = float(velocity) / float(wavelength)
    elif launcher is not None and launcher.n_modes:
        f_in = float(np.max(launcher.frequency_hz))
    else:
        return float("inf")
    f_acc = min(f_max, f_in)
    limits = [1.0 / (STEPS_PER_PERIOD * f_acc)] if f_acc > 0 else []
    if wavelength is not None and float(velocity) > 0:
        limits.append(1.0 / (SAMPLES_PER_WAVELENGTH * f_in))
    return min(limits) if limits else float("inf")


#: Stable radii of recent checks: (id(vehicle), id(launcher), dt, samples) -> (vehicle, launcher,
#: the shape rows at the samples, radius). The frozen one-step maps depend on the two modal
#: models, the step and the launcher's shape rows at the checked samples, not on the rails, so
#: a problem that differs only in its rails (or in anything else the maps do not read) reuses
#: the radius; the models are held so that their ids stay theirs.
_RADII: dict = {}
_RADII_KEPT = 8


def _radius_key(problem: LaunchProblem, samples):
    rows = tuple(
        np.array(arr[:, j])
        for j in samples
        for arr in (problem.psi, problem.psi_x, problem.psi_xx)
        if arr is not None
    )
    key = (id(problem.vehicle), id(problem.launcher), float(problem.dt), tuple(samples))
    return key, rows


def check_time_step(problem: LaunchProblem) -> float:
    """Refuse a time step whose coupled step is unstable (:func:`spectral_radius` above
    :data:`STABLE_RADIUS` at the start, middle or end of the run); returns the radius.

    Raises
    ------
    ConfigError
        Naming the step ``problem.dt`` (the ``time_step`` of
        :func:`~rpvuq.vsi.launch_coupling.problem.launch_problem`), with the largest stable
        step and the accuracy rule's.
    """
    if problem.launcher is None:
        return float("nan")
    cache = problem.__dict__.setdefault("_maps", {})  # the problem is immutable: check once
    if "stable_radius" in cache:
        return cache["stable_radius"]
    samples = _check_samples(problem)
    key, rows = _radius_key(problem, samples)
    known = _RADII.get(key)
    if known is not None and all(
        np.array_equal(a, b) for a, b in zip(known[2], rows, strict=True)
    ):  # the same frozen maps (a new rail field or motion level on the same models)
        cache["stable_radius"] = known[3]
        return known[3]
    radii = [spectral_radius(problem, samples=[j]) for j in samples]
    rho = max(radii)
    if rho <= STABLE_RADIUS:
        cache["stable_radius"] = rho
        _RADII[key] = (problem.vehicle, problem.launcher, rows, rho)
        while len(_RADII) > _RADII_KEPT:
            _RADII.pop(next(iter(_RADII)))
        return rho
    stable = stable_time_step(problem, samples=[samples[int(np.argmax(radii))]])
    accurate = accurate_time_step(problem.vehicle, problem.launcher, float(np.max(problem.v)))
    raise ConfigError(
        f"problem.dt = {problem.dt:g} s (the time_step of launch_problem) is not accepted: the "
        "coupled step is unstable "
        f"(spectral radius {rho:.4f} > 1 of the one-step map of the frozen coupled system); "
        f"expected <= {stable:.3g} s (stable); for accuracy <= {accurate:.3g} s on smooth rails "
        "and less on uneven ones (accurate_time_step)"
    )


def _check_blow_up(problem: LaunchProblem, f, f_rigid):
    """Raise if the dynamic wheel load of ``f`` (n_w, nt) exceeds :data:`BLOW_UP_WEIGHTS` times
    the vehicle's weight or the dynamic wheel load ``f_rigid`` on rigid rails."""
    veh = problem.vehicle
    static = problem.static_load()
    rigid_dynamic = float(np.max(np.abs(f_rigid - static), initial=0.0))
    limit = BLOW_UP_WEIGHTS * max(veh.mass * GRAVITY, rigid_dynamic)
    dynamic = float(np.max(np.abs(f - static), initial=0.0))
    if dynamic > limit:
        raise RpvuqError(
            f"the launch solve blew up: a dynamic wheel load of {dynamic:.3g} N, more than "
            f"{BLOW_UP_WEIGHTS:g} times the vehicle's weight or the rigid-rail dynamic load "
            f"({limit:.3g} N); expected a smaller time step (problem.dt = {problem.dt:g} s, "
            "the time_step of launch_problem)"
        )
