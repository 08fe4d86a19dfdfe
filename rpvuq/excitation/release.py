"""The ``release`` source: the visco-elastic brake, the RPV leaving the shuttle arms, free flight.

Entry points: :func:`simulate_release` takes the parameter groups of
:mod:`rpvuq.excitation.release_options` (:class:`ReleaseBodies`, :class:`BrakeContact`,
:class:`ReleaseOptions`, :class:`ReleaseRecord`) and the :class:`KelvinVoigtBrake`;
:func:`release` takes the same parameters as flat keywords. The pieces live in their own
modules: the brake (:mod:`~rpvuq.excitation.release_brake`), the braking phase
(:mod:`~rpvuq.excitation.release_braking`), the release time
(:mod:`~rpvuq.excitation.release_time`), the projection
(:mod:`~rpvuq.excitation.release_projection`), the free flight
(:mod:`~rpvuq.excitation.release_flight`) and the band checks
(:mod:`~rpvuq.excitation.release_band`). An RPV that is no longer pressed on the arms at brake
contact (a thrust-driven run that decelerates after burn-out) separates before it:
:func:`rpvuq.excitation.release_early.early_release`.

Example (``p`` a :class:`~rpvuq.excitation.thrust.ThrustProfile` from ``for_exit``)::

    bodies = ReleaseBodies(rpv_shuttle, rpv_shuttle.modes(), free_rpv, free_rpv.modes())
    out = simulate_release(bodies, BrakeContact.from_motion(p), record=ReleaseRecord(dt=1e-4))

Brake
-----
The Kelvin–Voigt brake at the launcher's end, its closed forms and defaults: see
:mod:`rpvuq.excitation.release_brake`.

RPV on the braking shuttle: the free formulation (default)
-----------------------------------------------------------
The brake acts on the thrust point ``p``, which moves with the structure: the braking phase is
solved for the vehicle free along x on its rails (the modes ``Φ_x`` of
:func:`~rpvuq.excitation.transient.free_along_x`, rigid x mode included, modal damping ``ζ`` on
the elastic modes only, so that the structure's damping does not resist rigid motion) with the
brake's spring and dashpot added as the rank-one terms ``k_b φ_p φ_pᵀ`` and ``c_b φ_p φ_pᵀ``:

    q̈ + (2ζΩ + c_b φ_p φ_pᵀ) q̇ + (Ω² + k_b φ_p φ_pᵀ) q = Φ_xᵀ (e_r F(t) − M r_z g),

coordinates measured from the ground, thrust point at the brake's face at contact, the thrust
linear between samples, advanced exactly (eigen-decomposition of the coupled state matrix, the
particular solution of the linear load; :func:`scipy.linalg.expm` where the eigenvectors are
ill-conditioned). The initial state is the quasi-static deformation of the held vehicle (below)
moving at the contact velocity; at t* the state is taken relative to the thrust point's position
and the RPV's centre-of-mass velocity and projected as below. The brake is taken as bilateral
up to t* (it pushes throughout in practice: t* comes within milliseconds). ``free_x_basis``
defaults to the modes of ``free_along_x`` to the cut-off of ``basis``
(:func:`~rpvuq.excitation.transient.free_along_x_modes`).

The held frame (``formulation="held"``): an approximation
----------------------------------------------------------
As in the held frame of :mod:`rpvuq.excitation.transient`, the RPV+shuttle restrained at its
thrust point under the d'Alembert load of the brake's rigid-body deceleration ``a(t)``, the
thrust at the rocket point, and (optionally) gravity:

    q̈ + 2ζω q̇ + ω² q = φ_r F(t) − Γ_x a(t) − Γ_z g,     Γ = Φᵀ M r.

It spreads the dashpot's step force at contact, ``c_b V`` (160 kN on the bundled case), over
every mass at once instead of letting it enter at the thrust point and travel through the
shuttle into the arms: on the bundled models t* comes at 3.26 ms instead of 1.64 ms and the
200 Hz peaks differ by −7 % … +15 % (equipment bay 22.4 vs 24.0, FRP bulkhead 33.0 vs
28.6 m/s²; lift_fraction 0).
Use it for comparison only.

Both formulations start at contact from the quasi-static state under the acceleration ``a_c``
and the thrust just before contact and under gravity (``q = f(0⁻)/ω²``, ``q̇ = 0`` in ``basis``),
unless an initial modal state is given (e.g. the end state of the ``initial_transient`` run;
that double-counts the transient's remainder if both sources are summed).

Release time t*
---------------
The arms only push the RPV forward. The x force of the shuttle on the RPV is recovered from the
elastic state (mode-displacement form), ``N(t) = −Γ_rpvᵀ (Ω² q + 2ζΩ q̇)`` with ``Γ_rpv = Φᵀ M
r_x,rpv`` (``r_x,rpv``: unit x translation of the ``rpv`` nodes only). It equals
``−r_x,rpvᵀ (K w + C ẇ)`` (the spring and damper forces across the RPV–shuttle interface) and, for a
complete mode set, the RPV's momentum rate; it is continuous at contact. The **default criterion**
is: the RPV leaves at the first time after contact at which ``N`` falls to zero (the arms would
have to pull), found exactly within the step by Brent's method on the exact modal state. Under the
steady acceleration before contact ``N = Γ_rpvᵀΓ_x a_c ≈ m_rpv a_c``; the ratio
``Γ_rpvᵀΓ_x / m_rpv`` is reported (``mass_fraction``) as the mode set's completeness for this
load (use enough modes that it is near 1). An explicit ``t_star`` (seconds after contact)
overrides the criterion.

Projection onto the free RPV
----------------------------
At t* the RPV part of the state (the first nodes of the RPV+shuttle are the free RPV's nodes) is
``u = w_rpv``, ``u̇ = ẇ_rpv`` (less the part of the sag that lift holds, below), displacements from
the thrust point's position, velocities relative to the Galilean frame of the RPV's centre of mass
(x) at t*, so that the RPV's x momentum in that frame is zero: the thrust point's velocity, which
carries the brake's dashpot step, is the least converged quantity of the model, and the figures
below would depend on the mode cut-off through it. The frame changes only the rigid-body modes
(``r_x`` lies in their span), not the free vibration. With the free RPV's mass-normalised modes
``Φ_f`` (rigid-body modes kept) and mass ``M_f``:

    q_f = Φ_fᵀ M_f u,    q̇_f = Φ_fᵀ M_f u̇.

This is the M_f-orthogonal projection, so ``u = Φ_f q_f + e`` with ``Φ_fᵀ M_f e = 0``. Reported:
the residuals ``‖e‖_M / ‖u‖_M`` (displacement and velocity), and the energy balance

- ``rpv_shuttle``: energy of the whole RPV+shuttle state in its frame, ``½|q̇|² + ½|Ωq|²``;
- ``rpv_before``: the RPV's own kinetic and strain energy, ``½u̇ᵀM_f u̇ + ½uᵀK_f u``;
- ``free_modes`` (= ``kinetic_after + strain_after``): ``½|q̇_f|² + ½|Ω_f q_f|²``;
- ``truncation = rpv_before − free_modes = ½ėᵀM_f ė + ½eᵀK_f e ≥ 0`` (exact: K_f-orthogonality
  of the modes), zero for a complete mode set;
- ``left_with_shuttle = rpv_shuttle − rpv_before``: the energy that stays with the shuttle and the
  released arm constraint (shuttle motion, strain energy of the arms and the interface).

The energies are of the released state, in the RPV's frame. Momentum across the switch:
``R_fᵀ M_f u̇`` before and ``R_fᵀ M_f Φ_f q̇_f`` after (x, y, z; x is 0 by the frame); they agree
whenever the rigid-body modes are kept (``R_f`` lies in the span of Φ_f).

Gravity at release
------------------
With ``gravity`` the start state holds the static sag ``w_g = Φ (−Γ_z g / ω²)`` of the
RPV+shuttle on its supports, and the braking carries it (the load ``−M r_z g``). After t* the free
RPV carries its weight ``−M_f r_z g`` and, from lift, the part ``L = lift_fraction`` of the static
support the arms gave it, ``L f_s`` (``f_s`` balances the weight in force and moment). In the
free RPV's modes the elastic modes then vibrate about ``L`` times the sag, and the rigid-body
modes fall with ``−(1 − L) g`` in z. So ``L w_g`` is taken off the state at t* (only
``(1 − L)`` of the sag is released) and ``−(1 − L) g`` is added to the z accelerations from t*
on, before the band limit. ``L = 0`` (default, conservative): no lift, free fall, the whole sag
released; ``L = 1``: lift carries the weight, no sag released, no step (as ``gravity=False``, up
to the x–z coupling of the sag during the braking).

Analysis band and the release spike
-----------------------------------
At t* the arms' forces on the RPV (z and moments; the x force is zero by the criterion) vanish at
once: a step load, whose acceleration response reaches up to the free RPV's highest retained mode,
so the raw peak grows with the free-RPV cut-off — an artefact of the instantaneous release plus the
truncation. On the bundled models (free formulation, 40 m/s, lift_fraction 0) the raw engine-mount
peak is 26 / 48 / 57 / 119 m/s² and the gimbal's 68 / 93 / 131 / 135 m/s² for free-RPV cut-offs of
500 / 700 / 1000 / 2000 Hz. The reported ``acceleration`` is therefore band-limited to ``band_hz``
(default 200 Hz, the analysis band of both transient sources: zero-phase Butterworth,
:func:`~rpvuq.excitation.transient.band_limit`); the raw history is ``acceleration_raw``.
Band-limited, the same peaks are 25.5 and 21.4 m/s² at every cut-off: every sensor's peak is
converged within about 1 % from 500 Hz (2.5 × the band) on. Checked: the free-RPV cut-off must reach
2 × ``band_hz`` (:class:`ConfigError`) and should not exceed the RPV+shuttle's (``UserWarning``: the
projected state holds nothing above that cut-off that is not an artefact of the RPV+shuttle's
truncation); ``band_hz=None`` skips both. The history before contact is taken as zero (the steady
state; the record is extended in front with zeros before filtering), so the jump at contact (the
dashpot's step force) is filtered as a step. The zero-phase filter is non-causal: it spreads the
steps at contact and at t* over a few ms either side. ``release_duration`` ramps the arms' force at
t*, ``f_arm = −((K w)_rpv − K_f u)`` (arm springs and interface elements, stiffness part), linearly
to zero instead, which stands for the RPV sliding off the arms over a finite time and bounds the raw
spike (1 ms: raw engine mount 27 / 30 / 31 / 55 m/s² over the same cut-offs; it also changes the
impulse the arms give the RPV, so the band-limited peaks move too, by up to 18 %: metal bulkhead
32.6 vs 27.7 m/s²); the modal load is piecewise linear, so the integration stays exact. With
``lift_fraction`` the ramped force is that of the released state (the part of the static support
that lift takes over stays on).

Free flight
-----------
After t* the free RPV's modes vibrate from ``(q_f, q̇_f)`` with no load (exact modal integration,
modal damping ``ζ`` of the free RPV): the "shake hand" spike. Rigid-body modes carry the drift of
the projected state; their accelerations are zero, and the rigid fall under gravity is the
``−(1 − lift_fraction) g`` step (above). Reported z accelerations are therefore, throughout, the
dynamic part relative to the static state under gravity: what an accelerometer reads less its
static 1 g reading (before t* on the shuttle, after t* in flight: ``−(1 − lift_fraction) g`` plus
the elastic vibration). Other output directions have no step.
"""

import dataclasses
from types import MappingProxyType

import numpy as np

from rpvuq.errors import ConfigError
from rpvuq.excitation.release_band import check_release_band
from rpvuq.excitation.release_brake import (
    BrakeHistory,
    KelvinVoigtBrake,
    brake_after_release,
    brake_response,
)
from rpvuq.excitation.release_braking import ShuttleSetup, braking_free, braking_held
from rpvuq.excitation.release_flight import free_flight
from rpvuq.excitation.release_options import (
    BrakeContact,
    ReleaseBodies,
    ReleaseOptions,
    ReleaseRecord,
)
from rpvuq.excitation.release_projection import ReleaseProjection, project_state
from rpvuq.excitation.thrust_curve import G
from rpvuq.excitation.transient import (
    _damping,
    band_limit,
    free_along_x_modes,
    rigid_x_vector,
    rocket_vector,
    sensor_outputs,
    thrust_point_dof,
)
from rpvuq.fe.assembly import assemble
from rpvuq.fe.dofs import DOFS_PER_NODE, UZ

__all__ = [
    "BrakeContact",
    "BrakeHistory",
    "KelvinVoigtBrake",
    "ReleaseBodies",
    "ReleaseOptions",
    "ReleaseProjection",
    "ReleaseRecord",
    "ReleaseResponse",
    "brake_response",
    "project_state",
    "release",
    "simulate_release",
]


@dataclasses.dataclass(frozen=True, eq=False)
class ReleaseResponse:
    """Braking, release and free flight of the RPV.

    Attributes
    ----------
    time : ndarray, shape (nt,)
        Time [s]: ``t_contact + k dt`` (or the samples of ``time_origin + k dt`` at or after
        contact).
    acceleration : ndarray, shape (n_out, nt)
        z acceleration at the outputs [m/s²]: on the braking shuttle before t*, free RPV after,
        relative to the static state under gravity (accelerometer less its static 1 g; after t*
        it includes the rigid fall ``−(1 − lift_fraction) g``; module docstring), band-limited
        to ``band_hz``.
    output_names : tuple of str
        The outputs (sensor points).
    t_contact, t_star : float
        Brake contact and release times [s] (launch time, i.e. on ``time``'s axis).
    arm_force : ndarray, shape (nt,)
        x force of the arms on the RPV, ``N(t)`` [N], until t* (NaN after).
    brake : BrakeHistory
        Rigid-body shuttle motion on the brake (closed form: with the RPV until t*, alone after),
        time since contact, under the ``thrust`` given (constant, or the curve).
    projection : ReleaseProjection
        The state at t* on the free RPV's modes, with residuals, energies (including
        ``rpv_shuttle`` and ``left_with_shuttle``) and momenta.
    mass_fraction : float
        ``Γ_rpvᵀΓ_x / m_rpv`` of the RPV+shuttle modes (1 for a complete set).
    state_at_release : tuple of ndarray
        ``(u, u̇)`` of the free RPV's dofs at t*, as released (less ``lift_fraction`` of the
        sag): displacements from the thrust point's position, velocities relative to the RPV's
        centre-of-mass x velocity.
    q_free, qd_free : ndarray, shape (m_f, nt_after)
        Free-RPV modal state at the samples after t*.
    acceleration_raw : ndarray, shape (n_out, nt)
        The acceleration before the band limit [m/s²].
    band_hz : float or None
        The analysis band [Hz] (``None``: ``acceleration`` is the raw history).
    formulation : str
        ``"free"`` or ``"held"`` (the braking phase).
    kind : str
        ``"at_brake"``: the RPV leaves the arms on the braking shuttle (this module);
        ``"before_brake"``: it separated from the decelerating shuttle before brake contact
        (:func:`rpvuq.excitation.release_early.early_release`).
    arm_force_at_release : float
        ``N(t*)`` [N]: 0 up to the root finder's tolerance under the criterion, the value at a
        given ``t_star`` otherwise.
    contact_arm_force : float
        ``N`` at brake contact [N] with the RPV on the arms (quasi-static unless an initial
        state is given); ``<= 0`` is what makes a release ``"before_brake"``.
    separation_velocity : float
        x velocity of the RPV's centre of mass at t* [m/s], the frame of the projection (from
        the ground in the free formulation and the early release, relative to the thrust point
        in the held one).
    """

    time: np.ndarray
    acceleration: np.ndarray
    output_names: tuple
    t_contact: float
    t_star: float
    arm_force: np.ndarray
    brake: BrakeHistory
    projection: ReleaseProjection
    mass_fraction: float
    state_at_release: tuple
    q_free: np.ndarray
    qd_free: np.ndarray
    acceleration_raw: np.ndarray
    band_hz: float | None
    formulation: str
    kind: str = "at_brake"
    arm_force_at_release: float = float("nan")
    contact_arm_force: float = float("nan")
    separation_velocity: float = float("nan")

    def to_dataset(self, source: str = "release"):
        """The response as an ``xarray.Dataset`` (dims ``source``, ``location``, ``time``).

        Variables: ``acceleration(source, location, time)`` [m/s²] (band-limited),
        ``acceleration_raw(source, location, time)`` [m/s²], ``arm_force(time)`` [N],
        ``brake_acceleration(time)`` [m/s²]; attrs ``t_contact``, ``t_star`` [s], ``band_hz``
        [Hz] (-1: no band), ``formulation``, ``release_kind``, ``arm_force_at_release``,
        ``contact_arm_force`` [N], ``separation_velocity`` [m/s], the projection residuals and
        ``energy_<name>`` [J].
        Every variable carries ``units`` and ``long_name``.
        """
        import xarray as xr

        p = self.projection
        attrs = {
            "t_contact": self.t_contact,
            "t_star": self.t_star,
            "mass_fraction": self.mass_fraction,
            "displacement_residual": p.displacement_residual,
            "velocity_residual": p.velocity_residual,
            "band_hz": -1.0 if self.band_hz is None else float(self.band_hz),
            "formulation": self.formulation,
            "release_kind": self.kind,
            "arm_force_at_release": float(self.arm_force_at_release),
            "contact_arm_force": float(self.contact_arm_force),
            "separation_velocity": float(self.separation_velocity),
        }
        attrs.update({f"energy_{k}": float(v) for k, v in p.energy.items()})
        ds = xr.Dataset(
            {
                "acceleration": (
                    ("source", "location", "time"),
                    self.acceleration[None],
                    {
                        "units": "m/s^2",
                        "long_name": "acceleration at the output points (z), band-limited",
                    },
                ),
                "acceleration_raw": (
                    ("source", "location", "time"),
                    self.acceleration_raw[None],
                    {"units": "m/s^2", "long_name": "acceleration at the output points (z), raw"},
                ),
                "arm_force": (
                    "time",
                    self.arm_force,
                    {"units": "N", "long_name": "x force of the arms on the RPV (until t*)"},
                ),
                "brake_acceleration": (
                    "time",
                    self.brake.acceleration,
                    {"units": "m/s^2", "long_name": "shuttle acceleration on the brake"},
                ),
            },
            coords={"source": [source], "location": list(self.output_names), "time": self.time},
            attrs=attrs,
        )
        ds["time"].attrs.update(units="s", long_name="time")
        return ds


def _setup(bodies: ReleaseBodies, options: ReleaseOptions, record: ReleaseRecord):
    """The RPV+shuttle's vectors for the braking phases, and the output names and dofs."""
    rs, fr = bodies.rpv_shuttle, bodies.free_rpv
    if record.output_points is None:
        _, names = sensor_outputs(fr)
    else:
        names = record.output_points
    direction = record.output_direction
    dofs_rs = np.array([rs.point_dof(p, direction) for p in names], dtype=int)
    dofs_f = np.array([fr.point_dof(p, direction) for p in names], dtype=int)
    if not np.array_equal(dofs_rs, dofs_f):
        raise ConfigError(f"output_points {names} are not the same nodes in both models")
    sys_rs = assemble(rs.structure)
    r_x = rigid_x_vector(rs.structure.n_dof)
    r_x_rpv = r_x.copy()
    r_x_rpv[bodies.n_rpv_dofs :] = 0.0
    r_z = np.zeros(rs.structure.n_dof)
    r_z[UZ::DOFS_PER_NODE] = 1.0
    setup = ShuttleSetup(
        system=sys_rs,
        zeta=_damping(rs, options.damping_ratio),
        p_dof=thrust_point_dof(rs),
        e_r=rocket_vector(rs, options.rocket_point),
        r_x=r_x,
        r_x_rpv=r_x_rpv,
        r_z=r_z if options.gravity else None,
        m_rpv=float(r_x_rpv @ (sys_rs.mass @ r_x_rpv)),
        dofs=dofs_rs,
    )
    return setup, names, r_z


def _sample_times(record: ReleaseRecord, t_contact):
    """Sample times after contact [s], shape (nt,): ``k dt``, or on the launch grid."""
    dt, delta = record.dt, 0.0
    if record.time_origin is not None:  # samples on the grid time_origin + k dt of the launch
        delta = float(np.mod(record.time_origin - t_contact, dt))
        if dt - delta < 1e-9 * dt:
            delta = 0.0
    nt = int(np.floor((record.duration - delta) / dt + 1e-9)) + 1
    return delta + dt * np.arange(nt)


def _project(bodies, setup, sys_f, w, wd, sag):
    """The released state (less ``sag``, the part lift holds) on the free RPV's modes."""
    mass = setup.system.mass
    if sag is not None:
        w = w - sag
    # the Galilean frame of the RPV's centre of mass (x velocity) at t*
    v_frame = float(setup.r_x_rpv @ (mass @ wd)) / setup.m_rpv
    wd = wd - v_frame * setup.r_x
    e_total = 0.5 * float(wd @ (mass @ wd)) + 0.5 * float(w @ (setup.system.stiffness @ w))
    n_fd = bodies.n_rpv_dofs
    u, ud = w[:n_fd], wd[:n_fd]
    proj = project_state(bodies.free_basis, sys_f.mass, sys_f.stiffness, u, ud)
    energy = dict(proj.energy)
    energy["rpv_shuttle"] = e_total
    energy["left_with_shuttle"] = e_total - energy["rpv_before"]
    proj = dataclasses.replace(proj, energy=MappingProxyType(energy))
    # the arms' force on the RPV at t* [N], (K_rs w) on the RPV dofs less the RPV's own part
    f_arm = -(np.asarray(setup.system.stiffness @ w)[:n_fd] - np.asarray(sys_f.stiffness @ u))
    return u, ud, proj, f_arm, v_frame


def simulate_release(
    bodies: ReleaseBodies,
    contact: BrakeContact,
    *,
    brake: KelvinVoigtBrake | None = None,
    options: ReleaseOptions | None = None,
    record: ReleaseRecord | None = None,
) -> ReleaseResponse:
    """Braking of the shuttle, release of the RPV at t* and its free response.

    Parameters
    ----------
    bodies : ReleaseBodies
        The RPV+shuttle and the free RPV with their modes.
    contact : BrakeContact
        The shuttle at brake contact and the residual thrust (:meth:`BrakeContact.from_motion`).
    brake : KelvinVoigtBrake, optional
        The brake (default ``KelvinVoigtBrake()``).
    options : ReleaseOptions, optional
        Formulation, release time and ramp, gravity and lift, damping, rocket point (defaults:
        ``ReleaseOptions()``).
    record : ReleaseRecord, optional
        Time grid, outputs and analysis band (default ``ReleaseRecord()``).

    Returns
    -------
    ReleaseResponse
    """
    brake = KelvinVoigtBrake() if brake is None else brake
    options = ReleaseOptions() if options is None else options
    record = ReleaseRecord() if record is None else record
    for name, value, kind in (
        ("bodies", bodies, ReleaseBodies),
        ("contact", contact, BrakeContact),
        ("brake", brake, KelvinVoigtBrake),
        ("options", options, ReleaseOptions),
        ("record", record, ReleaseRecord),
    ):
        if not isinstance(value, kind):
            raise ConfigError(f"{name} must be a {kind.__name__}, got {type(value).__name__}")
    rs, basis, free_basis = bodies.rpv_shuttle, bodies.basis, bodies.free_basis
    thrust_of, v_c, a_c = contact.thrust_of, contact.contact_velocity, contact.contact_acceleration
    f_c = float(thrust_of(np.array([0.0]))[0])
    zeta_f = _damping(bodies.free_rpv, options.free_damping_ratio, "free_damping_ratio")
    sys_f = assemble(bodies.free_rpv.structure)
    check_release_band(rs, basis, free_basis, record.band_hz, sys_f.n_free)
    setup, names, r_z = _setup(bodies, options, record)
    mass, phi, omega = setup.system.mass, basis.shapes, basis.omega
    gamma_x = phi.T @ (mass @ setup.r_x)
    gamma_z = phi.T @ (mass @ r_z) if options.gravity else np.zeros(omega.size)
    m_total = float(setup.r_x @ (mass @ setup.r_x)) if contact.mass is None else contact.mass
    phi_r = phi.T @ setup.e_r

    tau = _sample_times(record, contact.t_contact)
    nt = tau.size
    force = thrust_of if callable(contact.thrust) else f_c
    br = brake_response(brake, m_total, v_c, tau, force=force)

    def load(t, a):
        return (
            phi_r[:, None] * thrust_of(t)[None, :]
            - gamma_x[:, None] * a[None, :]
            - gamma_z[:, None] * G
        )

    if contact.initial_state is None:
        f0 = phi_r * f_c - gamma_x * a_c - gamma_z * G
        q0, qd0 = f0 / omega**2, np.zeros(omega.size)
    else:
        q0, qd0 = (np.asarray(s, dtype=float).reshape(omega.size) for s in contact.initial_state)
    # the arm force at contact (mode-displacement form, continuous at contact)
    gamma_rpv = phi.T @ (mass @ setup.r_x_rpv)
    zeta_rs = setup.zeta
    n_contact = -float(gamma_rpv @ (omega**2 * q0 + 2.0 * zeta_rs * omega * qd0))

    if options.formulation == "held":
        a_contact = (f_c - brake.damping * v_c) / m_total  # just after contact (stroke 0)
        f_contact = load(np.array([0.0]), np.array([a_contact]))[:, 0]
        phase = braking_held(
            setup, basis, load, tau, br, f_contact, q0, qd0, options.t_star, record.duration
        )
    else:
        free_x_basis = bodies.free_x_basis
        if free_x_basis is None:
            free_x_basis = free_along_x_modes(rs, basis)
        w0 = phi @ q0
        w0 = w0 - w0[setup.p_dof] * setup.r_x
        wd0 = v_c * setup.r_x + phi @ qd0
        phase = braking_free(
            setup, free_x_basis, brake, thrust_of, w0, wd0, tau, options.t_star, record.duration
        )
    ts, j = phase.t_star, phase.j

    # the part lift_fraction of the static sag on the supports (the quasi-static gravity part of
    # the start state, thrust point at 0) that lift holds: not released
    lift = options.lift_fraction
    sag = lift * (phi @ (-gamma_z * G / omega**2)) if options.gravity and lift > 0.0 else None
    u, ud, proj, f_arm, v_frame = _project(bodies, setup, sys_f, phase.w, phase.wd, sag)

    # free flight: the arms' force removed at once (default) or ramped off over release_duration
    om_f, ramp = free_basis.omega, options.release_duration
    acc = np.empty((len(names), nt))
    acc[:, :j] = phase.acceleration
    q_free = np.zeros((om_f.size, nt - j))
    qd_free = np.zeros((om_f.size, nt - j))
    g0 = free_basis.shapes.T @ f_arm if ramp > 0 else np.zeros(om_f.size)
    if j < nt:
        q_free, qd_free, qdd_free = free_flight(
            om_f, zeta_f, proj.q, proj.qd, ts, tau[j:], g0, ramp
        )
        acc[:, j:] = free_basis.shapes[setup.dofs] @ qdd_free
        if options.gravity and record.output_direction == UZ:  # the rigid fall from t* on
            acc[:, j:] -= (1.0 - lift) * G

    # shuttle alone after t*: the brake state carries on with the shuttle's mass
    m_shuttle = m_total - float(free_basis.total_mass[0])
    br = brake_after_release(brake, br, m_total, m_shuttle, v_c, ts, force)
    return ReleaseResponse(
        time=contact.t_contact + tau,
        acceleration=band_limit(acc, record.dt, record.band_hz, before=0.0),
        output_names=names,
        t_contact=contact.t_contact,
        t_star=contact.t_contact + ts,
        arm_force=np.where(tau < ts, phase.arm_force, np.nan),
        brake=br,
        projection=proj,
        mass_fraction=phase.mass_fraction,
        state_at_release=(u, ud),
        q_free=q_free,
        qd_free=qd_free,
        acceleration_raw=acc,
        band_hz=record.band_hz,
        formulation=options.formulation,
        kind="at_brake",
        arm_force_at_release=phase.arm_force_at_release,
        contact_arm_force=n_contact,
        separation_velocity=v_frame,
    )


_GROUPS = (BrakeContact, ReleaseOptions, ReleaseRecord)


def release(
    rpv_shuttle,
    basis,
    free_rpv,
    free_basis,
    *,
    brake: KelvinVoigtBrake | None = None,
    free_x_basis=None,
    **keywords,
) -> ReleaseResponse:
    """:func:`simulate_release` with its parameters as flat keywords.

    ``rpv_shuttle, basis, free_rpv, free_basis, free_x_basis`` make the
    :class:`ReleaseBodies`; the other keywords are the fields of :class:`BrakeContact`
    (``contact_velocity``, ``contact_acceleration``, ``thrust``, ``t_contact``, ``mass``,
    ``initial_state``), :class:`ReleaseOptions` (``formulation``, ``t_star``,
    ``release_duration``, ``gravity``, ``lift_fraction``, ``damping_ratio``,
    ``free_damping_ratio``, ``rocket_point``) and :class:`ReleaseRecord` (``dt``, ``duration``,
    ``time_origin``, ``output_points``, ``output_direction``, ``band_hz``), with their defaults
    and ranges; ``brake`` as for :func:`simulate_release`.

    Returns
    -------
    ReleaseResponse
    """
    known = {f.name: kind for kind in _GROUPS for f in dataclasses.fields(kind) if f.init}
    unknown = sorted(set(keywords) - set(known))
    if unknown:
        raise ConfigError(f"release: unknown keyword(s) {unknown}; accepted {sorted(known)}")
    bodies = ReleaseBodies(rpv_shuttle, basis, free_rpv, free_basis, free_x_basis)
    groups = {
        kind: kind(**{k: v for k, v in keywords.items() if known[k] is kind}) for kind in _GROUPS
    }
    return simulate_release(
        bodies,
        groups[BrakeContact],
        brake=brake,
        options=groups[ReleaseOptions],
        record=groups[ReleaseRecord],
    )
