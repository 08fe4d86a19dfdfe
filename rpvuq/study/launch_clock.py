"""The launch clock: one time axis from rocket firing to shortly after release.

t = 0 is rocket firing. The thrust builds up against the shear pin until it breaks
(``first_motion``, about 50 ms on the bundled thrust curve), the shuttle runs along the launcher
until its front wheels reach the launcher's end (``brake_contact``), the brake stops the shuttle,
the RPV leaves the arms (``release``, a few ms after contact) and flies free until the clock ends,
``sources.release.after`` after contact (whichever sources are on, so that switching one off
leaves the clock, and the other sources' histories, as they were). A thrust-driven run at a low
exit velocity burns out before the brake and decelerates; the RPV then leaves the arms before
contact, when they stop pushing it (``release`` < ``brake_contact``, ``release_kind =
"before_brake"``; :mod:`rpvuq.excitation.release_early`), and the clock still runs to
``after`` past contact. The release time comes from the release source (the Dataset's
``release`` attribute), the other events from this clock; the initial transient ends at the
separation then (``initial_transient_end``, :func:`rpvuq.study.launch_sources.separation_time`)
and the rocket exhaust still acts to ``burn_end``. Samples are
``k dt`` with ``dt`` the case's ``solver.time_step``, so every source's history shares them.

With ``motion.profile = "thrust"`` the VSI run is already on this clock (t = 0 at ignition, held
until the pin breaks). With ``"constant_acceleration"`` the uniformly accelerated run starts at
the sample nearest the thrust profile's pin-break time (the thrust curve scaled for the exit
velocity, which also gives the initial transient, the residual thrust at the brake and the burn
time of the exhaust), within dt/2 of it.
"""

from dataclasses import dataclass

import numpy as np

__all__ = ["LaunchClock", "launch_clock"]


@dataclass(frozen=True)
class LaunchClock:
    """The samples and events of one launch.

    Attributes
    ----------
    time : ndarray, shape (n_time,)
        ``k dt`` [s] from firing.
    dt : float
        Sample interval [s].
    band_hz : float
        Analysis band 0–band_hz [Hz] of every source.
    first_motion, brake_contact : float
        Pin break (the shuttle starts) and brake contact [s].
    vsi_start : int
        Sample at which the VSI run's first sample sits.
    burn_end : float
        End of the thrust curve (the rockets stop burning) [s].
    """

    time: np.ndarray
    dt: float
    band_hz: float
    first_motion: float
    brake_contact: float
    vsi_start: int
    burn_end: float

    @property
    def n_time(self) -> int:
        """Number of samples."""
        return int(self.time.size)

    @property
    def duration(self) -> float:
        """Length of the clock [s]."""
        return float(self.time[-1])

    @property
    def burn_duration(self) -> float:
        """Time the rockets burn within the clock [s]."""
        return float(min(self.burn_end, self.duration))


def launch_clock(dt, band_hz, profile, vsi_duration, *, thrust_driven, after):
    """The clock of a launch.

    Parameters
    ----------
    dt : float
        Sample interval [s].
    band_hz : float
        Analysis band [Hz].
    profile : ThrustProfile
        The thrust-driven motion (pin break, thrust curve).
    vsi_duration : float
        The VSI run's duration [s]: from ignition to brake contact when ``thrust_driven``, from
        first motion to contact otherwise.
    thrust_driven : bool
        Whether the VSI run's time is already counted from ignition.
    after : float or None
        How long the clock runs on after brake contact [s] (None: it ends at contact).

    Returns
    -------
    LaunchClock
    """
    n_vsi = int(np.floor(vsi_duration / dt + 1e-9))
    start = 0 if thrust_driven else int(np.rint(profile.break_time / dt))
    first = float(profile.break_time) if thrust_driven else start * dt
    contact = (start + n_vsi) * dt
    n_after = 0 if after is None else int(np.floor(after / dt + 1e-9))
    n_time = start + n_vsi + n_after + 1
    return LaunchClock(
        time=dt * np.arange(n_time),
        dt=float(dt),
        band_hz=float(band_hz),
        first_motion=first,
        brake_contact=float(contact),
        vsi_start=start,
        burn_end=float(profile.thrust.end_time),
    )
