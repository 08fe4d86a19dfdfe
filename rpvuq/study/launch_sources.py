"""The four sources beside the VSI run, on the launch clock: initial transient, release, engine
and rocket exhaust.

Each function takes what :class:`rpvuq.study.launch_setup.LaunchSetup` prepared once (bodies,
mode sets, the thrust profile, the clock) and returns the source's z acceleration at the sensor
points on the clock, shape ``(n_location, n_time)`` [m/s²], band-limited to the analysis band:

- ``initial_transient`` (:func:`rpvuq.excitation.transient.initial_transient`, free
  formulation): the RPV+shuttle from firing until the RPV leaves it, zero after: to brake
  contact, or to the separation ``t_s`` when a thrust-driven run decelerates before the brake
  (:func:`separation_time`, computed first: the quasi-static arm force along the run, a few
  ms of arithmetic; after ``t_s`` the RPV is off the arms and this model no longer describes
  it). The release carries on from the quasi-static state at contact or at ``t_s``: the
  transient's vibration about that state at the hand-over is not carried into the release
  (as at brake contact), and nothing of the RPV+shuttle is counted after it;
- ``release`` (:func:`rpvuq.excitation.release.simulate_release`, free formulation): zero before
  brake contact, then the braking shuttle, the RPV leaving the arms at t* and its free flight;
  or, when a thrust-driven run decelerates before the brake (rockets burnt out, low exit
  velocity), zero before the RPV separates from the arms, then its free flight
  (:func:`rpvuq.excitation.release_early.early_release`);
- ``engine`` (:func:`rpvuq.excitation.engine.engine_response`): a stationary random response
  over the whole clock; its history is one seeded realisation of its cross-PSD (all sensors
  jointly, :meth:`rpvuq.spectral.response.RandomResponse.realise`);
- ``rocket_exhaust`` (:func:`rpvuq.excitation.exhaust.exhaust_response`): the same, only while the
  rockets burn (the thrust curve's end), zero after; its expected peak is that of the response
  started from rest at firing. An early separation does not end it (:data:`EXHAUST_AFTER_RELEASE`,
  :func:`exhaust_random_response`).

The band: the transients' Butterworth band limit at ``band_hz`` (their mode sets reach at least
2 ``band_hz``: the arms' force vanishing as a step at t* excites every free-RPV mode with an
acceleration independent of its frequency, so the raw peak grows with the modes kept while the
band-limited one converges; ``tests/study/test_launch_sources.py``); the random sources' spectra
end at ``band_hz``.
"""

import numpy as np

from rpvuq.errors import ConfigError
from rpvuq.excitation.engine import engine_response, load_base_acceleration_psd
from rpvuq.excitation.exhaust import RocketExhaust, exhaust_response
from rpvuq.excitation.release import (
    BrakeContact,
    KelvinVoigtBrake,
    ReleaseBodies,
    ReleaseOptions,
    ReleaseRecord,
    simulate_release,
)
from rpvuq.excitation.release_early import (
    RunArm,
    early_release,
    quasi_static_arm,
)
from rpvuq.excitation.release_early import separation_time as _first_separation
from rpvuq.excitation.transient import initial_transient
from rpvuq.fe.dofs import DOFS_PER_NODE, UZ

__all__ = [
    "EXHAUST_AFTER_RELEASE",
    "engine_random_response",
    "exhaust_random_response",
    "initial_transient_history",
    "random_history",
    "release_history",
    "separation_time",
]

EXHAUST_AFTER_RELEASE = "exposed_until_burn_out"
"""What the rocket exhaust does after an early separation (the Dataset's
``rocket_exhaust_after_release``): it keeps loading the RPV until the rockets burn out
(:func:`exhaust_random_response`)."""


def _on_clock(time, values, start_index, n_time):
    """``values`` (n_loc, k) placed on a clock of ``n_time`` samples from ``start_index``."""
    out = np.zeros((values.shape[0], n_time))
    stop = min(n_time, start_index + values.shape[1])
    if stop > start_index:
        out[:, start_index:stop] = values[:, : stop - start_index]
    return out


def _rpv_dofs(setup):
    """The RPV's dofs in the RPV+shuttle: the free RPV's (when loaded) or the ``rpv`` part's,
    which must be the first nodes (the free RPV's numbering, :mod:`rpvuq.models.body`)."""
    if getattr(setup, "free_body", None) is not None:
        return DOFS_PER_NODE * int(setup.free_body.structure.n_nodes)
    body = setup.vehicle_body
    part = np.asarray(body.parts.get("rpv", ()), dtype=int)
    if part.size == 0 or not np.array_equal(np.sort(part), np.arange(part.size)):
        raise ConfigError(
            f"models.rpv_shuttle: {body.name!r} needs an 'rpv' part of its first nodes (the free "
            "RPV's numbering) for the arms' force on the RPV along a thrust-driven run"
        )
    return DOFS_PER_NODE * int(part.size)


def separation_time(setup):
    """When the RPV leaves the arms before brake contact [s] (launch time), or ``None``.

    Only a thrust-driven run (``motion.profile = "thrust"``) can separate early: when its
    quasi-static arm force at brake contact is ``<= 0`` (the rockets burnt out and the run
    decelerates), the first zero of the arm force after first motion
    (:func:`rpvuq.excitation.release_early.separation_time`, the same float that
    :func:`release_history` finds). It needs only the RPV+shuttle and its held modes, so the
    initial transient, computed before the release, ends there whether the release is on or
    not. ``None`` for a constant-acceleration run or a release on the brake.
    """
    profile = setup.thrust_profile
    if setup.motion is not profile:
        return None
    arm = RunArm(setup.vehicle_body, setup.transient_basis, _rpv_dofs(setup))
    clock = setup.clock
    try:
        return _first_separation(
            arm, profile, t_from=clock.first_motion, t_contact=clock.brake_contact, dt=clock.dt
        )
    except ConfigError as exc:
        raise _in_case_words(setup, exc) from exc


def _in_case_words(setup, exc):
    motion = setup.case.motion
    return ConfigError(
        f"motion.profile = 'thrust' with motion.exit_velocity = "
        f"{float(motion.exit_velocity):g} m/s: the RPV leaves the arms before the brake "
        f"and {exc} (motion.profile = 'constant_acceleration' takes any exit velocity)"
    )


def initial_transient_history(setup, spec):
    """The initial transient on the clock, and its kernel result.

    The RPV+shuttle from firing to ``min(brake contact, separation)``: the separation
    (:func:`separation_time`) is found first; after it the RPV is off the arms, and the release
    source carries it on from the quasi-static state there (module docstring).

    Parameters
    ----------
    setup : LaunchSetup
    spec : rpvuq.config.launch_sources.InitialTransientSpec

    Returns
    -------
    history : ndarray, shape (n_location, n_time)
        [m/s²], ``spec.scale`` times the band-limited response on the samples ``k dt <= t_end``
        (``response.t_end``: brake contact, or the separation), zero after.
    response : TransientResponse
    """
    clock = setup.clock
    t_s = separation_time(setup)
    t_end = clock.brake_contact if t_s is None else min(clock.brake_contact, t_s)
    out_dofs = [setup.vehicle_body.point_dof(name, UZ) for name in setup.locations]
    response = initial_transient(
        setup.vehicle_body,
        setup.transient_basis,
        setup.thrust_profile,
        free_basis=setup.free_x_basis,
        dt=clock.dt,
        t_end=t_end,
        output_dofs=out_dofs,
        output_names=setup.locations,
        band_hz=clock.band_hz,
        break_duration=spec.break_duration,
    )
    history = _on_clock(clock.time, response.acceleration, 0, clock.n_time)
    return spec.scale * history, response


def release_history(setup, spec):
    """The release on the clock, and its kernel result.

    The brake meets the shuttle at the clock's brake contact with the exit velocity and the
    motion's acceleration there; the residual thrust follows the thrust curve (scaled for the
    exit velocity). If the RPV is still pressed on the arms there (the quasi-static arm force
    at contact is positive), it leaves them on the braking shuttle
    (:func:`rpvuq.excitation.release.simulate_release`, ``kind = "at_brake"``; zero before
    contact). Else, on a thrust-driven run whose rockets burnt out before the brake, it
    separated earlier, when the run's deceleration took the arm force to zero
    (:func:`rpvuq.excitation.release_early.early_release`, ``kind = "before_brake"``; zero
    before the separation). Samples are the clock's own.

    Returns
    -------
    history : ndarray, shape (n_location, n_time)
        [m/s²].
    response : ReleaseResponse
    """
    clock = setup.clock
    profile = setup.thrust_profile
    bodies = ReleaseBodies(
        setup.vehicle_body,
        setup.transient_basis,
        setup.free_body,
        setup.free_basis,
        setup.free_x_basis,
    )
    brake = KelvinVoigtBrake(spec.brake_stiffness, spec.brake_damping)
    options = ReleaseOptions(
        release_duration=spec.release_duration, lift_fraction=spec.lift_fraction
    )
    record = ReleaseRecord(
        dt=clock.dt,
        duration=clock.time[-1] - clock.brake_contact,
        time_origin=0.0,
        output_points=setup.locations,
        band_hz=clock.band_hz,
    )
    a_c, v_c = float(setup.contact_acceleration), float(setup.contact_velocity)
    f_c = float(profile.thrust_force(clock.brake_contact))
    response = None
    if setup.motion is profile and quasi_static_arm(bodies, a_c, f_c, options=options) <= 0.0:
        try:
            response = early_release(
                bodies,
                profile,
                t_from=clock.first_motion,
                t_contact=clock.brake_contact,
                contact_velocity=v_c,
                brake=brake,
                mass=float(profile.mass),
                options=options,
                record=record,
            )
        except ConfigError as exc:
            raise _in_case_words(setup, exc) from exc
    if response is None:
        contact = BrakeContact(
            contact_velocity=v_c,
            contact_acceleration=a_c,
            thrust=profile.thrust_force,
            t_contact=clock.brake_contact,
            mass=float(profile.mass),
        )
        response = simulate_release(bodies, contact, brake=brake, options=options, record=record)
    first = int(np.rint(response.time[0] / clock.dt))
    history = _on_clock(clock.time, response.acceleration, first, clock.n_time)
    return spec.scale * history, response


def engine_random_response(setup, spec, analysis):
    """The engine's stationary random response (band ``spec.low_hz``–``band_hz``), peak over
    the whole clock (:class:`~rpvuq.spectral.response.RandomResponse`, amplitude × scale)."""
    f, s_a = load_base_acceleration_psd(spec.file)
    return engine_response(
        setup.vehicle_body,
        frequency_hz=f,
        base_acceleration_psd=s_a * spec.scale**2,
        basis=setup.transient_basis,
        band_hz=(spec.low_hz, setup.clock.band_hz),
        duration=setup.clock.duration,
        method=analysis.peak_method,
        locations=setup.locations,
    )


def exhaust_random_response(setup, spec, analysis):
    """The rocket exhaust's random response over 0–``band_hz`` while the rockets burn, from rest
    at firing; the thrust is the scaled thrust curve's peak.

    It acts to burn-out (``clock.burn_end``) whatever the release does, also after an early
    separation (:data:`EXHAUST_AFTER_RELEASE`; the Dataset's ``rocket_exhaust_end`` and
    ``rocket_exhaust_after_release``). The exposure is the exhaust's pressure field at the
    RPV's surface, set by where the surface is relative to the rockets, not by whether the arms
    still push it: the separation happens in the thrust's tail-off, where the thrust has fallen
    to the run's resistance, and until burn-out the RPV barely moves away from the shuttle that
    carries the rockets. On the bundled case at 36 m/s (thrust-driven) the separation is at
    0.79502 s and burn-out at 0.8 s: in those 4.98 ms the RPV leads the shuttle by 3.5 µm in x
    (``∫ (V(t_s) − V) dt``, the shuttle decelerating at up to 0.57 m/s²) and falls 0.12 mm in z
    (``½ g Δt²``, no lift), while the exhaust's source sits 1 m aft of the surface and no patch
    is nearer than 0.5 m (:mod:`rpvuq.excitation.exhaust`): the intensity ``∝ 1/r²`` changes by
    at most ``2 Δr / r`` = 5e-4, so the RPV stays in the same field and is kept exposed. Two
    approximations remain, both small or conservative: the level is the stationary one of the
    peak thrust (21.99 kN), while the real thrust there is 240 N falling to 0, and over those
    last ms the response is that of the RPV+shuttle's modes (``transient_basis``) rather than
    the free RPV's, 0.6 % of the 0.8 s the source acts.
    """
    profile = setup.thrust_profile
    exhaust = RocketExhaust(
        thrust=float(profile.thrust.peak * profile.thrust_scale),
        exhaust_velocity=spec.exhaust_velocity,
        efficiency=spec.efficiency,
        band_hz=(0.0, setup.clock.band_hz),
        directivity=spec.directivity,
    )
    return exhaust_response(
        setup.vehicle_body,
        exhaust,
        correlation=spec.correlation,
        correlation_length=spec.correlation_length,
        duration=setup.clock.burn_duration,
        method=analysis.peak_method,
        start_from_rest=True,
        basis=setup.transient_basis,
        locations=setup.locations,
    )


def random_history(response, clock, seed, *, until=None):
    """One realisation of a random response on the clock (random phases, seeded;
    :func:`rpvuq.spectral.realisation.realise_psd` of its cross-PSD as it is, all sensors
    jointly, :meth:`~rpvuq.spectral.response.RandomResponse.realise`).

    Parameters
    ----------
    response : RandomResponse
    clock : LaunchClock
    seed : int
        Seed of the :class:`numpy.random.Generator`.
    until : float, optional
        Last time the source acts [s] (zero after; default: the whole clock).

    Returns
    -------
    ndarray, shape (n_location, n_time)
    """
    n = clock.n_time + clock.n_time % 2
    rng = np.random.default_rng(seed)
    sample = response.realise(n, clock.dt, rng)[0, :, : clock.n_time]
    if until is not None:
        sample = np.where(clock.time[None, :] <= until + 1e-12, sample, 0.0)
    return sample
