r"""The launch on a time grid: the motion, the rail inputs and the launcher shape rows at the
wheels (:class:`LaunchProblem`, :func:`launch_problem`), and the result of a coupled solve
(:class:`LaunchResponse`).

Kinematics
----------
The vehicle's reference point is at ``s(t)`` on the launcher (any motion object with
``position``, ``velocity``, ``acceleration``: :class:`rpvuq.vsi.motion.MotionProfile` or the
thrust-driven profile); wheel ``w`` is at ``x_w(t) = s(t) + Wheel.x`` on its rail, with
``v = ṡ``, ``a = s̈``. The rail surface at the wheel moves (along the wheel's contact direction,
z for top/bottom rails, y for side rails) by

    r_w(t) = R_w(x_w) + Y_w(x_w, t),

``R_w`` the rail's unevenness (rigid) and ``Y_w = N(x_w) d = Ψ_w(t) q_L`` the launcher's deflection
there (``N`` the cubic Hermite row of the rail's element chain, ``Ψ_w = N Φ_L`` the launcher mode
shapes at the wheel, ``q_L`` the launcher's modal coordinates). Total time derivatives along the
moving wheel (chain rule, ``Ṅ = v N_x``):

    ṙ_w  = v R' + Y_t + v Y_x                                        = v R' + Ψ q̇_L + v Ψ_x q_L
    r̈_w  = a R' + v² R'' + Y_tt + 2 v Y_xt + v² Y_xx + a Y_x         (all four launcher terms)

(the design of record; the printed source repeats Y_tt in the last term.) ``r̈`` is the support
acceleration of the large-mass view (:mod:`rpvuq.vsi.launch_coupling.large_mass`); the spring
formulation (:mod:`rpvuq.vsi.launch_coupling.vehicle`) needs only ``r`` and ``ṙ``.

Static trial forces on the grid: ``static_trial[:, j] = f_s* + f_a (a_j − a_s)`` with
``inertia=True`` (the quasi-static load transfer of the launch acceleration,
:mod:`rpvuq.vsi.launch_coupling.vehicle`), ``f_s*`` at every sample otherwise; the solvers read
the static loads there.
"""

from dataclasses import dataclass, field

import numpy as np

from rpvuq.errors import ConfigError
from rpvuq.vsi.launch_coupling.foh import ModalStepper, _diag_foh, _vehicle_input_maps
from rpvuq.vsi.launch_coupling.modal import LauncherModal, VehicleModal
from rpvuq.vsi.launch_coupling.shape_rows import deflection_terms
from rpvuq.vsi.response import IterationHistory

__all__ = ["LaunchProblem", "LaunchResponse", "constant_acceleration_motion", "launch_problem"]


def constant_acceleration_motion(exit_velocity: float, run: float, start: float = 0.0):
    """Uniform acceleration from rest at ``start`` reaching ``exit_velocity`` after ``run``.

    ``a = v_exit² / (2 run)``, duration ``2 run / v_exit``.

    Parameters
    ----------
    exit_velocity : float
        [m/s], > 0.
    run : float
        Distance travelled by the reference point [m], > 0.
    start : float
        Position of the reference point on the launcher at t = 0 [m].

    Returns
    -------
    rpvuq.vsi.motion.MotionProfile
    """
    from rpvuq.vsi.motion import MotionProfile

    v, d = float(exit_velocity), float(run)
    if not (np.isfinite(v) and v > 0):
        raise ConfigError(f"exit_velocity = {exit_velocity!r} is not accepted: expected > 0 m/s")
    if not (np.isfinite(d) and d > 0):
        raise ConfigError(f"run = {run!r} is not accepted: expected > 0 m")
    return MotionProfile(x0=float(start), v0=0.0, a=v * v / (2.0 * d))


@dataclass(frozen=True, eq=False)
class LaunchProblem:
    """Both modal models, the motion and the rail inputs on the time grid ``k dt``.

    Attributes
    ----------
    vehicle : VehicleModal
    launcher : LauncherModal or None
        ``None``: rigid launcher (no feedback).
    dt : float
    time : ndarray, shape (nt,)
    s, v, a : ndarray, shape (nt,)
        Reference-point position [m], velocity [m/s], acceleration [m/s²].
    x : ndarray, shape (n_w, nt)
        Wheel positions on their rails [m].
    R, R_x, R_xx : ndarray, shape (n_w, nt)
        Rail unevenness at the wheels [m], slope [-], curvature [1/m].
    psi, psi_x, psi_xx : ndarray, shape (n_w, nt, m_L) or None
        Launcher mode shapes along the rails at the wheels and their x-derivatives.
    static_trial : ndarray, shape (n_w, nt)
        The static trial forces at each sample [N] (module docstring).
    inertia : bool
        Whether ``static_trial`` follows the launch acceleration.
    """

    vehicle: VehicleModal
    launcher: LauncherModal | None
    dt: float
    time: np.ndarray
    s: np.ndarray
    v: np.ndarray
    a: np.ndarray
    x: np.ndarray
    R: np.ndarray
    R_x: np.ndarray
    R_xx: np.ndarray
    psi: np.ndarray | None = None
    psi_x: np.ndarray | None = None
    psi_xx: np.ndarray | None = None
    static_trial: np.ndarray | None = None
    inertia: bool = False

    def __post_init__(self):
        if self.static_trial is None:
            trial = np.repeat(self.vehicle.static_trial[:, None], self.time.size, axis=1)
            object.__setattr__(self, "static_trial", trial)

    @property
    def nt(self) -> int:
        return self.time.size

    def static_load(self, samples: slice | None = None) -> np.ndarray:
        """The (quasi-)static wheel loads [N] over ``samples`` (default all), (n_w, w): the static
        trial forces at the statically active wheels, 0 at the others."""
        trial = self.static_trial if samples is None else self.static_trial[:, samples]
        return np.where(self.vehicle.static_active[:, None], trial, 0.0)

    def vehicle_maps(self):
        """(P, Q) of the vehicle's FOH input maps for the diagonal vehicle (cached)."""
        cache = self.__dict__.setdefault("_maps", {})
        if "vehicle" not in cache:
            _, gh, gr = _diag_foh(self.vehicle.omega, self.vehicle.zeta, self.dt)
            cache["vehicle"] = _vehicle_input_maps(self.vehicle, self.dt, gh, gr)
        return cache["vehicle"]

    def stepper(self, body: str):
        """The exact FOH modal integrator of ``"vehicle"`` or ``"launcher"`` (cached)."""
        cache = self.__dict__.setdefault("_steppers", {})
        if body not in cache:
            model = self.vehicle if body == "vehicle" else self.launcher
            cache[body] = ModalStepper(model.omega, model.zeta, self.dt)
        return cache[body]

    def rigid_rail(self):
        """Rail motion r, ṙ, r̈ of the rigid uneven rails, each (n_w, nt)."""
        v, a = self.v, self.a
        return self.R, v * self.R_x, a * self.R_x + v * v * self.R_xx

    def feedback(self, q, qd, qdd, samples: slice | None = None):
        """Launcher deflection terms at the wheels from its modal history (each (m_L, w)) over
        ``samples`` (a slice of the grid; default None: all, w = nt).

        Returns
        -------
        dict of ndarray, shape (n_w, w)
            ``Y, Y_t, Y_x, Y_xt, Y_xx, Y_tt`` [m, m/s, -, 1/s, 1/m, m/s²].
        """
        sl = slice(None) if samples is None else samples
        j0, j1, step = sl.indices(self.nt)
        if step != 1 or j1 - j0 != q.shape[1]:
            raise ConfigError(
                f"samples = {samples!r} is not accepted: expected a slice of {q.shape[1]} "
                "consecutive samples (the modal history's width)"
            )
        terms = deflection_terms(self.psi, self.psi_x, self.psi_xx, j0, q, qd, qdd)
        return dict(zip(("Y", "Y_t", "Y_x", "Y_xt", "Y_xx", "Y_tt"), terms, strict=True))

    def rail_with_feedback(self, fb):
        """r, ṙ, r̈ of the rails plus the launcher feedback ``fb`` (from :meth:`feedback`)."""
        v, a = self.v, self.a
        r0, rd0, rdd0 = self.rigid_rail()
        r = r0 + fb["Y"]
        rd = rd0 + fb["Y_t"] + v * fb["Y_x"]
        rdd = rdd0 + fb["Y_tt"] + 2.0 * v * fb["Y_xt"] + v * v * fb["Y_xx"] + a * fb["Y_x"]
        return r, rd, rdd

    def rail_window(self, j0: int, j1: int, launcher=None):
        """Rail motion over samples j0..j1: the rigid uneven rails plus, if ``launcher`` (its
        modal ``q, q̇, q̈``, each (m_L, w)) is given, the launcher feedback (module docstring).

        Returns
        -------
        r, ṙ, r̈ : ndarray, shape (n_w, w)
            [m, m/s, m/s²], w = j1 - j0 + 1.
        feedback : dict or None
            The terms of :meth:`feedback` over the window (None without ``launcher``).
        """
        sl = slice(j0, j1 + 1)
        v, a = self.v[sl], self.a[sl]
        R, R_x, R_xx = self.R[:, sl], self.R_x[:, sl], self.R_xx[:, sl]
        r, rd, rdd = R, v * R_x, a * R_x + v * v * R_xx
        if launcher is None:
            return r, rd, rdd, None
        fb = self.feedback(*launcher, samples=sl)
        r = r + fb["Y"]
        rd = rd + fb["Y_t"] + v * fb["Y_x"]
        rdd = rdd + fb["Y_tt"] + 2.0 * v * fb["Y_xt"] + v * v * fb["Y_xx"] + a * fb["Y_x"]
        return r, rd, rdd, fb


def _rail_values(rails, names, x):
    """R, R_x, R_xx at the wheel positions; ``rails`` None (smooth), a RailSet-like object with
    ``evaluate(rail, x)`` or a callable ``(rail, x) -> (R, R_x, R_xx)``."""
    shape = x.shape
    if rails is None:
        z = np.zeros(shape)
        return z, z.copy(), z.copy()
    out = [np.empty(shape) for _ in range(3)]
    evaluate = rails.evaluate if hasattr(rails, "evaluate") else rails
    for i, name in enumerate(names):
        values = evaluate(name, x[i])
        for j in range(3):
            out[j][i] = np.asarray(values[j], float)
    for arr, what in zip(out, ("R", "R_x", "R_xx"), strict=True):
        if not np.all(np.isfinite(arr)):
            raise ConfigError(f"rails: non-finite {what} at the wheel positions")
    return tuple(out)


def launch_problem(
    vehicle: VehicleModal,
    launcher: LauncherModal | None,
    motion,
    rails=None,
    *,
    time_step: float,
    n_steps: int,
    inertia: bool = False,
) -> LaunchProblem:
    """Sample motion, rail unevenness and launcher shape rows on the grid ``k time_step``.

    Parameters
    ----------
    vehicle : VehicleModal
    launcher : LauncherModal or None
        ``None`` for a rigid launcher.
    motion
        Any object with ``position(t)``, ``velocity(t)``, ``acceleration(t)`` (arrays of t [s]):
        the vehicle reference point on the launcher.
    rails
        Rail unevenness: ``None`` (smooth), an object with ``evaluate(rail, x) -> (R, R_x,
        R_xx)`` (e.g. ``RailSet``), or such a callable.
    time_step : float
        [s], > 0.
    n_steps : int
        >= 1.
    inertia : bool
        Whether the wheel loads carry the quasi-static load transfer of the motion's
        acceleration ``a(t)`` (beyond the ``vehicle``'s static acceleration; module docstring).
        Default False: the static loads of ``vehicle`` at every sample.
    """
    if not isinstance(inertia, bool | np.bool_):
        raise ConfigError(f"inertia = {inertia!r} is not accepted: expected True or False")
    dt = float(time_step)
    if not (np.isfinite(dt) and dt > 0):
        raise ConfigError(f"time_step = {time_step!r} is not accepted: expected > 0 s")
    if isinstance(n_steps, bool) or not isinstance(n_steps, int | np.integer) or n_steps < 1:
        raise ConfigError(f"n_steps = {n_steps!r} is not accepted: expected an integer >= 1")
    time = dt * np.arange(int(n_steps) + 1)
    s = np.asarray(motion.position(time), float)
    v = np.asarray(motion.velocity(time), float)
    a = np.asarray(motion.acceleration(time), float)
    x = s[None, :] + vehicle.wheel_x[:, None]
    R, R_x, R_xx = _rail_values(rails, vehicle.rails, x)
    psi = psi_x = psi_xx = None
    if launcher is not None:
        n_w, nt, m = x.shape[0], time.size, launcher.n_modes
        psi, psi_x, psi_xx = (np.empty((n_w, nt, m)) for _ in range(3))
        for i, rail_name in enumerate(vehicle.rails):
            line = launcher.body.rail(rail_name).line
            ends = line.coordinates[[0, -1]]
            xi = x[i].copy()  # a wheel at an end to round-off is on the rail
            for end in ends:
                xi[np.abs(xi - end) < 1e-9] = end
            shape = line.evaluate(xi)
            rows = launcher.shapes[shape.dofs]  # (nt, 4, m)
            psi[i] = np.einsum("tk,tkm->tm", shape.N, rows)
            psi_x[i] = np.einsum("tk,tkm->tm", shape.N_x, rows)
            psi_xx[i] = np.einsum("tk,tkm->tm", shape.N_xx, rows)
    trial = None
    if inertia:
        extra = a - vehicle.static_acceleration
        trial = vehicle.static_trial[:, None] + vehicle.inertia_trial[:, None] * extra[None, :]
    return LaunchProblem(
        vehicle,
        launcher,
        dt,
        time,
        s,
        v,
        a,
        x,
        R,
        R_x,
        R_xx,
        psi,
        psi_x,
        psi_xx,
        trial,
        bool(inertia),
    )


@dataclass(frozen=True, eq=False)
class LaunchResponse:
    """Result of a coupled launch solve (arrays on the time grid, time last).

    Attributes
    ----------
    problem : LaunchProblem
    wheel_load : ndarray, shape (n_w, nt)
        Coupled contact forces [N], compressive positive (static part included).
    wheel_load_rigid : ndarray, shape (n_w, nt)
        The same on rigid rails (iteration 0).
    static_load : ndarray, shape (n_w,)
        Static wheel loads [N].
    acceleration_rigid : ndarray, shape (n_s, nt)
        Sensor z accelerations on rigid uneven rails (source ``track_unevenness``) [m/s²].
    acceleration : ndarray, shape (n_s, nt)
        Sensor z accelerations of the coupled solution [m/s²].
    launcher : tuple of ndarray or None
        Launcher modal ``q, q̇, q̈`` (m_L, nt) of the coupled solution.
    rail_acceleration : ndarray, shape (n_w, nt)
        ``D²r/Dt²`` at the wheels: rigid-rail part (``a R' + v² R''``) [m/s²].
    feedback_acceleration : ndarray, shape (n_w, nt)
        ``D²Y/Dt² = Y_tt + 2v Y_xt + v² Y_xx + a Y_x`` at the wheels [m/s²] (zeros if rigid).
    contact_active : ndarray of bool, shape (n_w, nt)
        Contact state (all True for bilateral scenarios).
    history : IterationHistory or None
        Iterative coupling only.
    method : str
    """

    problem: LaunchProblem
    wheel_load: np.ndarray
    wheel_load_rigid: np.ndarray
    static_load: np.ndarray
    acceleration_rigid: np.ndarray
    acceleration: np.ndarray
    launcher: tuple | None
    rail_acceleration: np.ndarray
    feedback_acceleration: np.ndarray
    contact_active: np.ndarray
    history: IterationHistory | None = None
    method: str = ""
    extra: dict = field(default_factory=dict)

    @property
    def acceleration_feedback(self) -> np.ndarray:
        """Source ``launcher_feedback``: coupled minus rigid-rail accelerations, (n_s, nt)."""
        return self.acceleration - self.acceleration_rigid
