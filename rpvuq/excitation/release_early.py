"""The early release: the RPV leaves the arms of the decelerating shuttle before brake contact.

The arms only push the RPV forward (:mod:`rpvuq.excitation.release`, "Release time t*"). On the
run along the launcher the RPV+shuttle is taken quasi-statically deformed under the run's
rigid-body acceleration ``a(t)``, the thrust ``F(t)`` at the rocket point and gravity (as the
release's start state at contact): in the held modes ``(Φ, Ω)``

    q(t) = f(t) / Ω²,   f = φ_r F(t) − Γ_x a(t) − Γ_z g,

and the arms' x force on the RPV is ``N(t) = −Γ_rpvᵀ Ω² q = Γ_rpvᵀ(Γ_x a − φ_r F + Γ_z g)``,
``≈ m_rpv a(t)`` (the RPV's own inertia; ``mass_fraction`` says how complete the mode set is for
it). After the rockets burn out, rolling friction and drag decelerate the run (``a < 0``,
:class:`~rpvuq.excitation.thrust_motion.ThrustProfile`), and with the thrust-driven profile
scaled for a low exit velocity this happens before the shuttle reaches the brake: ``N`` crosses
zero when ``a`` does, i.e. when the tailing-off thrust falls below the resistance. The RPV then
separates — the **early release** (``kind = "before_brake"``):

- the separation time ``t_s`` is the first zero of ``N`` after ``t_from`` (first motion), found
  on the sample grid and refined by Brent's method on the continuous ``N(t)``
  (:func:`separation_time` finds the same float without the free RPV, from
  :class:`RunArm`: the launch study ends the RPV+shuttle's initial transient there);
- the state at ``t_s`` is the quasi-static one, moving rigidly with the run's velocity
  ``V(t_s)`` (the initial transient's vibration about it is not carried over: the hand-over is
  that of the release on the brake at contact); it is projected onto the free RPV's modes
  exactly as at a release on the brake (frame of the RPV's centre of mass, less the part
  ``lift_fraction`` of the sag; module docstring of :mod:`rpvuq.excitation.release`,
  "Projection", "Gravity at release");
- the free RPV then vibrates from the projected state (arms' force removed at once or ramped off
  over ``release_duration``; "Free flight"), band-limited to ``band_hz`` with the history before
  ``t_s`` taken as zero (the steady state on the arms), exactly as the release on the brake does
  from its t*;
- the brake later stops the shuttle alone (mass less the free RPV's), which no longer shakes the
  RPV: its :class:`~rpvuq.excitation.release_brake.BrakeHistory` is reported, time since contact
  (negative before it: the run's motion), and nothing of it enters the RPV's response.

No impulse passes at the separation (``N(t_s) = 0``), so the RPV leaves with its own momentum,
``m_rpv V(t_s)`` along x, and the x force of the arms at ``t_s`` is zero; what they held in z and
in moments (the sag under gravity) is what the release excites, as at the brake. As ``t_s`` tends
to brake contact the early release tends to the release on the brake with ``t_star = 0`` (the
same state projected at the same instant).

Limits (:class:`ConfigError`): the RPV must be pressed on the arms at ``t_from`` (``N > 0``: the
thrust beats the resistance), and ``N`` must stay ``<= 0`` from ``t_s`` to contact (a shuttle
that re-accelerates, e.g. under a thrust curve with a second pulse, would catch the RPV again:
re-contact is not modelled). The RPV's fall after ``t_s``, ``½ (1 − lift_fraction) g (t_c −
t_s)²`` before brake contact, is taken as free of the arms below it (not re-contact in z).
"""

import numpy as np
from scipy.optimize import brentq

from rpvuq.errors import ConfigError
from rpvuq.excitation.release_brake import BrakeHistory, KelvinVoigtBrake, brake_response
from rpvuq.excitation.release_flight import free_flight
from rpvuq.excitation.release_options import ReleaseBodies, ReleaseOptions, ReleaseRecord
from rpvuq.excitation.thrust_curve import G
from rpvuq.excitation.transient import (
    _check_basis,
    _damping,
    band_limit,
    rigid_x_vector,
    rocket_vector,
)
from rpvuq.fe.assembly import assemble
from rpvuq.fe.dofs import DOFS_PER_NODE, UZ

__all__ = ["QuasiStaticArm", "RunArm", "early_release", "quasi_static_arm", "separation_time"]


class QuasiStaticArm:
    """The quasi-static RPV+shuttle on the run: its modal load and the arms' x force.

    Parameters
    ----------
    bodies : ReleaseBodies
    options : ReleaseOptions
        Gravity, damping, rocket point.
    record : ReleaseRecord
        Output points and direction.

    Attributes
    ----------
    setup : ShuttleSetup
        The RPV+shuttle's vectors (:func:`rpvuq.excitation.release._setup`).
    names : tuple of str
        Output names.
    gamma_rpv, gamma_x, gamma_z, phi_r : ndarray, shape (m,)
        ``Φᵀ M r_x,rpv``, ``Φᵀ M r_x``, ``Φᵀ M r_z`` (zeros without gravity) and ``Φᵀ e_r`` of the
        held modes.
    mass_fraction : float
        ``Γ_rpvᵀΓ_x / m_rpv`` [-].
    """

    def __init__(self, bodies: ReleaseBodies, options: ReleaseOptions, record: ReleaseRecord):
        from rpvuq.excitation.release import _setup

        self.setup, self.names, self.r_z = _setup(bodies, options, record)
        self.omega = bodies.basis.omega
        self.phi = bodies.basis.shapes
        s = self.setup
        vectors = _arm_vectors(self.phi, s.system.mass, s.r_x, s.r_x_rpv, self.r_z, s.e_r)
        self.gamma_rpv, self.gamma_x, self.gamma_z, self.phi_r = vectors
        if not options.gravity:
            self.gamma_z = np.zeros(self.phi.shape[1])
        self.mass_fraction = float(self.gamma_rpv @ self.gamma_x) / s.m_rpv

    def load(self, acceleration, thrust):
        """Modal load ``f = φ_r F − Γ_x a − Γ_z g`` [N], shape (m, n) for arrays of n times."""
        a = np.atleast_1d(np.asarray(acceleration, dtype=float))
        f = np.atleast_1d(np.asarray(thrust, dtype=float))
        return self.phi_r[:, None] * f - self.gamma_x[:, None] * a - (self.gamma_z * G)[:, None]

    def arm_force(self, acceleration, thrust):
        """``N = −Γ_rpvᵀ f`` [N] under the acceleration [m/s²] and thrust [N], shape (n,)."""
        return -(self.gamma_rpv @ self.load(acceleration, thrust))


def _arm_vectors(phi, mass, r_x, r_x_rpv, r_z, e_r):
    """``Γ_rpv, Γ_x, Γ_z, φ_r`` of the held modes ``phi`` (m columns), each shape (m,)."""
    return (
        phi.T @ (mass @ r_x_rpv),
        phi.T @ (mass @ r_x),
        phi.T @ (mass @ r_z),
        phi.T @ e_r,
    )


class RunArm:
    """The arms' x force along the run from the RPV+shuttle alone (no free RPV needed).

    The same quasi-static force as :class:`QuasiStaticArm` (bit for bit: the same vectors from
    the same assembled mass matrix), for callers that need the separation time before the free
    RPV and its modes exist (the initial transient ends there).

    Parameters
    ----------
    rpv_shuttle : BodyModel
        The RPV+shuttle, held along x at its thrust point.
    basis : ModalBasis
        Its held modes on the rails (no rigid-body modes), mass-normalised.
    n_rpv_dofs : int
        Number of the RPV's dofs: the first dofs of ``rpv_shuttle`` (the free RPV's numbering),
        in [1, n_dof).
    gravity : bool
        Gravity on (the sag's x share, ``Γ_rpvᵀΓ_z g``, as in :class:`ReleaseOptions`).
    rocket_point : str or sequence of str, optional
        Where the thrust acts (:func:`~rpvuq.excitation.transient.rocket_vector`).
    """

    def __init__(self, rpv_shuttle, basis, n_rpv_dofs, *, gravity=True, rocket_point=None):
        _check_basis(basis, rpv_shuttle, "basis")
        n_dof = rpv_shuttle.structure.n_dof
        if not (isinstance(n_rpv_dofs, (int, np.integer)) and 0 < n_rpv_dofs < n_dof):
            raise ConfigError(f"n_rpv_dofs = {n_rpv_dofs!r}: accepted an integer in [1, {n_dof})")
        mass = assemble(rpv_shuttle.structure).mass
        r_x = rigid_x_vector(n_dof)
        r_x_rpv = r_x.copy()
        r_x_rpv[int(n_rpv_dofs) :] = 0.0
        r_z = np.zeros(n_dof)
        r_z[UZ::DOFS_PER_NODE] = 1.0
        e_r = rocket_vector(rpv_shuttle, rocket_point)
        vectors = _arm_vectors(basis.shapes, mass, r_x, r_x_rpv, r_z, e_r)
        self.gamma_rpv, self.gamma_x, self.gamma_z, self.phi_r = vectors
        if not gravity:
            self.gamma_z = np.zeros(basis.n_modes)

    load = QuasiStaticArm.load
    arm_force = QuasiStaticArm.arm_force


def separation_time(arm, motion, *, t_from, t_contact, dt):
    """When the RPV leaves the arms before brake contact [s], or ``None`` (on the brake).

    ``None`` if the arms still push the RPV at ``t_contact`` (``N > 0``: the release is on the
    brake, :func:`~rpvuq.excitation.release.simulate_release`); else the first zero of ``N(t)``
    after ``t_from``, found as :func:`early_release` finds it (the same float).

    Parameters
    ----------
    arm : RunArm or QuasiStaticArm
        The arms' force ``arm_force(a, F)`` [N].
    motion : object
        ``acceleration(t)`` [m/s²] and ``thrust_force(t)`` [N] of launch times [s].
    t_from, t_contact : float
        First motion and brake contact [s], ``t_from < t_contact``.
    dt : float
        Search grid [s] (the launch's sample interval), > 0.

    Raises
    ------
    ConfigError
        As :func:`early_release`: never pressed at ``t_from``, or pressed again before contact.
    """
    if not (np.isfinite(t_from) and np.isfinite(t_contact) and t_contact > t_from):
        raise ConfigError(
            f"t_from = {t_from!r}, t_contact = {t_contact!r}: accepted finite, t_contact > t_from"
        )
    if not (np.isfinite(dt) and dt > 0.0):
        raise ConfigError(f"dt = {dt!r}: accepted > 0 s")
    t_c = np.array([float(t_contact)])
    if float(arm.arm_force(motion.acceleration(t_c), motion.thrust_force(t_c))[0]) > 0.0:
        return None
    return _separation(arm, motion, float(t_from), float(t_contact), dt)[0]


def quasi_static_arm(bodies, acceleration, thrust, *, options=None, record=None) -> float:
    """The arms' x force on the RPV [N] of the quasi-static RPV+shuttle under ``acceleration``
    [m/s²] and ``thrust`` [N] (floats; module docstring): the release's start state at
    contact, whose sign says whether the RPV is still pressed on the arms there."""
    arm = QuasiStaticArm(
        bodies,
        ReleaseOptions() if options is None else options,
        ReleaseRecord() if record is None else record,
    )
    return float(arm.arm_force(acceleration, thrust)[0])


def _separation(arm, motion, t_from, t_contact, dt):
    """First zero of ``N(t)`` in ``(t_from, t_contact]`` [s] (launch time), or ``None``."""

    def n_of(t):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return arm.arm_force(motion.acceleration(t), motion.thrust_force(t))

    n_grid = max(int(np.ceil((t_contact - t_from) / dt - 1e-9)), 1)
    grid = np.linspace(t_from, t_contact, n_grid + 1)
    n = n_of(grid)
    if not n[0] > 0.0:
        raise ConfigError(
            f"the arm force at t_from = {t_from:g} s is {n[0]:.6g} N <= 0: the RPV is never "
            "pressed on the arms (accepted: a run whose acceleration is positive at first motion)"
        )
    below = np.flatnonzero(n <= 0.0)
    if below.size == 0:
        return None, n_of
    i = int(below[0])
    ts = float(brentq(lambda t: float(n_of(t)[0]), grid[i - 1], grid[i], xtol=1e-14))
    later = grid > ts
    if np.any(n[later] > 0.0):
        t_back = float(grid[later][np.argmax(n[later] > 0.0)])
        raise ConfigError(
            f"the arm force falls to zero at {ts:.6g} s and is positive again at {t_back:.6g} s, "
            f"before brake contact at {t_contact:.6g} s: the shuttle would catch the RPV again "
            "(re-contact is not modelled; accepted: a run that decelerates from the separation "
            "to brake contact)"
        )
    return ts, n_of


def early_release(
    bodies: ReleaseBodies,
    motion,
    *,
    t_from: float,
    t_contact: float,
    contact_velocity: float,
    brake: KelvinVoigtBrake | None = None,
    mass: float | None = None,
    options: ReleaseOptions | None = None,
    record: ReleaseRecord | None = None,
):
    """The RPV separating from the decelerating shuttle before brake contact (module docstring).

    Parameters
    ----------
    bodies : ReleaseBodies
        The RPV+shuttle and the free RPV with their modes.
    motion : object
        The run: ``acceleration(t)`` [m/s²], ``velocity(t)`` [m/s] and ``thrust_force(t)`` [N]
        of arrays of launch times [s] (e.g. a
        :class:`~rpvuq.excitation.thrust_motion.ThrustProfile`).
    t_from : float
        Launch time from which the separation is searched [s] (first motion; the RPV must be
        pressed on the arms there).
    t_contact : float
        Brake contact [s], > ``t_from``.
    contact_velocity : float
        Shuttle velocity at brake contact [m/s], > 0.
    brake : KelvinVoigtBrake, optional
        The brake (default ``KelvinVoigtBrake()``): it stops the shuttle alone.
    mass : float, optional
        RPV + shuttle mass [kg] (default the RPV+shuttle model's).
    options : ReleaseOptions, optional
        As for :func:`~rpvuq.excitation.release.simulate_release` (``formulation`` and
        ``t_star`` play no part: there is no braking phase).
    record : ReleaseRecord, optional
        ``dt``, ``duration`` (after brake contact), ``time_origin``, outputs, ``band_hz``.

    Returns
    -------
    ReleaseResponse or None
        With ``kind = "before_brake"``, ``t_star`` the separation time; ``None`` if ``N`` stays
        positive up to ``t_contact`` (the release is then on the brake).
    """
    from rpvuq.excitation.release import ReleaseResponse, _project, _sample_times
    from rpvuq.excitation.release_band import check_release_band

    brake = KelvinVoigtBrake() if brake is None else brake
    options = ReleaseOptions() if options is None else options
    record = ReleaseRecord() if record is None else record
    if not isinstance(bodies, ReleaseBodies):
        raise ConfigError(f"bodies must be a ReleaseBodies, got {type(bodies).__name__}")
    if not (np.isfinite(t_from) and np.isfinite(t_contact) and t_contact > t_from):
        raise ConfigError(
            f"t_from = {t_from!r}, t_contact = {t_contact!r}: accepted finite, t_contact > t_from"
        )
    arm = QuasiStaticArm(bodies, options, record)
    ts, n_of = _separation(arm, motion, float(t_from), float(t_contact), record.dt)
    if ts is None:
        return None
    sys_f = assemble(bodies.free_rpv.structure)
    check_release_band(
        bodies.rpv_shuttle, bodies.basis, bodies.free_basis, record.band_hz, sys_f.n_free
    )
    setup, omega, phi = arm.setup, arm.omega, arm.phi
    a_s = float(np.atleast_1d(motion.acceleration(np.array([ts])))[0])
    f_s = float(np.atleast_1d(motion.thrust_force(np.array([ts])))[0])
    v_s = float(np.atleast_1d(motion.velocity(np.array([ts])))[0])
    q_s = arm.load(a_s, f_s)[:, 0] / omega**2
    w = phi @ q_s  # the held modes: displacements from the thrust point's position
    wd = v_s * setup.r_x
    lift = options.lift_fraction
    sag = None
    if options.gravity and lift > 0.0:
        sag = lift * (phi @ (-arm.gamma_z * G / omega**2))
    u, ud, proj, f_arm, v_frame = _project(bodies, setup, sys_f, w, wd, sag)

    # samples: from the first at or after t_s to t_contact + duration (on the launch grid)
    span = float(t_contact) + record.duration - ts
    grid_record = ReleaseRecord(
        dt=record.dt, duration=span, time_origin=record.time_origin, band_hz=None
    )
    tau = _sample_times(grid_record, ts)
    time = ts + tau
    free_basis = bodies.free_basis
    zeta_f = _damping(bodies.free_rpv, options.free_damping_ratio, "free_damping_ratio")
    ramp = options.release_duration
    g0 = free_basis.shapes.T @ f_arm if ramp > 0 else np.zeros(free_basis.omega.size)
    q_free, qd_free, qdd_free = free_flight(
        free_basis.omega, zeta_f, proj.q, proj.qd, ts, time, g0, ramp
    )
    acc = free_basis.shapes[setup.dofs] @ qdd_free
    if options.gravity and record.output_direction == UZ:  # the rigid fall from t_s on
        acc = acc - (1.0 - lift) * G

    m_total = float(setup.r_x @ (setup.system.mass @ setup.r_x)) if mass is None else mass
    m_shuttle = m_total - float(free_basis.total_mass[0])
    brake_hist = _shuttle_alone(
        brake, m_shuttle, motion, time, float(t_contact), float(contact_velocity)
    )
    n_contact = float(n_of(float(t_contact))[0])
    return ReleaseResponse(
        time=time,
        acceleration=band_limit(acc, record.dt, record.band_hz, before=0.0),
        output_names=arm.names,
        t_contact=float(t_contact),
        t_star=ts,
        arm_force=np.full(time.size, np.nan),
        brake=brake_hist,
        projection=proj,
        mass_fraction=arm.mass_fraction,
        state_at_release=(u, ud),
        q_free=q_free,
        qd_free=qd_free,
        acceleration_raw=acc,
        band_hz=record.band_hz,
        formulation=options.formulation,
        kind="before_brake",
        arm_force_at_release=float(n_of(ts)[0]),
        contact_arm_force=n_contact,
        separation_velocity=v_frame,
    )


def _shuttle_alone(brake, m_shuttle, motion, time, t_contact, v_contact) -> BrakeHistory:
    """The shuttle alone: the run's motion before contact, the brake on its own mass after;
    time since contact (negative before it)."""
    since = time - t_contact
    n = since.size
    stroke, velocity = np.zeros(n), np.zeros(n)
    acceleration, push = np.zeros(n), np.zeros(n)
    before = since < 0.0
    if np.any(before):
        velocity[before] = motion.velocity(time[before])
        acceleration[before] = motion.acceleration(time[before])
    t_sep = np.inf
    if np.any(~before) and m_shuttle > 0.0:
        late = since[~before]

        def thrust_after(tt):
            return motion.thrust_force(t_contact + np.asarray(tt, dtype=float))

        br = brake_response(brake, m_shuttle, v_contact, late, force=thrust_after)
        stroke[~before], velocity[~before] = br.stroke, br.velocity
        acceleration[~before], push[~before] = br.acceleration, br.contact_force
        t_sep = br.separation_time
    return BrakeHistory(
        time=since,
        stroke=stroke,
        velocity=velocity,
        acceleration=acceleration,
        contact_force=push,
        separation_time=t_sep,
    )
