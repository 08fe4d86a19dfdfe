"""The ``initial_transient`` source: thrust build-up against the shear pin, and the sudden start.

Model
-----
The RPV+shuttle (a :class:`~rpvuq.models.body.BodyModel`) runs on its rails (wheel contact in
z and y only). Before the pin breaks it is held along x at its **thrust point** ``p`` (the one x
dof in ``body.restraint_dofs``) by the shear pin; the rockets push along +x at the **rocket
point(s)** ``r`` of the shuttle (:func:`rocket_vector`: on the bundled ``rpv_shuttle`` the two
cross-arm motor mounts). The rolling friction and the drag ``R(t)`` of the motion profile, like
the static friction that the pin-break criterion adds to the pin strength, are taken to act at
the thrust point (``−R e_p``).

With ``u`` the absolute displacements and ``M, C, K`` the mass, (modal) damping and stiffness of
the vehicle on its rails:

    M ü + C u̇ + K u = F(t) e_r − R(t) e_p + λ(t) e_p,

``λ`` the force of whatever holds the thrust point.

Hold phase (``t < t_b``). The pin holds ``u_p = 0`` and ``λ`` is the pin force (with static
friction, ≈ ``−F``). With the mass-normalised modes ``Φ`` of the structure held at ``p`` on its
rails (``u = Φ q``): ``q̈ + 2ζω q̇ + ω² q = φ_r F(t)``, ``φ_r = Φᵀ e_r``. Thrust at the thrust
point itself goes straight into the pin and gives no response.

Free phase (``t ≥ t_b``), the default (``formulation="free"``). The pin breaks: ``λ = 0`` from
``t_b`` on, at once — the pin force ``≈ −F_pin`` (−16.7 kN on the bundled case) is released
suddenly, the step load that excites the start-up transient. The state at ``t_b`` (exact, from
the hold phase) is projected mass-weighted onto the modes ``Φ_x`` of the vehicle on its rails
with the thrust point **free** along x (:func:`free_along_x`, rigid-body x mode included, modal
damping ``ζ`` on the elastic modes) and integrated on under the thrust and the resistance:

    q̈ + 2ζω q̇ + ω² q = Φ_xᵀ (F(t) e_r − R(t) e_p).

For complete mode sets this is the exact linear response; a direct Newmark integration of the
bundled RPV+shuttle with the pin released (200 Hz band, z at the sensors) agrees within 0.1 % on
peaks. The rigid x mode carries the travel; the z accelerations of the sensors are absolute
(rails along x).

The held frame (``formulation="held"``): an approximation, not the study's model. It keeps the
thrust point held in a frame that moves with the rigid-body motion ``s̈ = a(t) = (F − R)/m`` of
the motion profile, ``u = r_x s + w``, ``w_p = 0``, so the relative response is that of the held
structure under the thrust and the d'Alembert load ``−M r_x a``:
``q̈ + 2ζω q̇ + ω² q = φ_r F(t) − Γ_x a(t)``, ``Γ_x = Φᵀ M r_x``. Keeping ``w_p = 0`` needs a
fictitious holding force ``λ = Γ_xᵀ q̈`` (reported as ``restraint_force``): right after the break it
is about the pin force it replaces (the pin is never released suddenly: the inertia load is put on
every mass at once instead of the thrust point running ahead of the vehicle), and it then
oscillates with the elastic response (max 16.7 kN on the bundled case, for a 16.9 kN pin force).
On the bundled case the held frame's 200 Hz peaks are off by −37 % … +24 % (RMS difference
34–171 %) against the free formulation: use it only for a smooth ``a(t)`` without a released
force (its error is the holding force ``λ``; it is exact only when ``a`` is the thrust point's
own acceleration).

Analysis band
-------------
The reported ``acceleration`` is band-limited: a zero-phase Butterworth low-pass (order 4, applied
forward and backward by :func:`scipy.signal.sosfiltfilt`, so amplitude ``|H|²``, −6 dB at
``band_hz``; default :data:`DEFAULT_BAND_HZ` = 200 Hz, ``None`` for none) along the time axis; the
unfiltered history is ``acceleration_raw``. The response is taken as zero before ignition (the
record is extended in front with zeros before filtering). The mode sets must reach at least
twice the band (checked) so that the band-limited response is converged in the cut-off. The
filter is non-causal: a jump (the pin break) shows a few ms early in the band-limited history.

Numerics
--------
The modal load is sampled on the grid ``t_k = k dt`` and taken linear between samples, which
:func:`rpvuq.dynamics.modal.integrate_modal` integrates exactly; the switch at ``t_b`` is resolved
exactly by splitting the step that contains it (state carried to ``t_b`` under the hold load, then
on under the free load). A thrust curve whose knots lie on the grid (the bundled one, sampled
every 1 ms, with ``dt`` dividing 1 ms) is then integrated without error except for the
resistance ``R(t)``, which the linear interpolation follows to O(dt²).
"""

from dataclasses import dataclass

import numpy as np

from rpvuq.dynamics.modal import integrate_modal, step_coefficients
from rpvuq.errors import ConfigError
from rpvuq.fe.assembly import assemble
from rpvuq.fe.dofs import DOFS_PER_NODE, UX, UZ
from rpvuq.fe.modal import ModalBasis, modal_analysis
from rpvuq.models.body import SENSORS, BodyModel

__all__ = [
    "BAND_ORDER",
    "DEFAULT_BAND_HZ",
    "DEFAULT_ROCKET_MOUNTS",
    "FORMULATIONS",
    "ROCKET_POINTS",
    "TransientResponse",
    "band_limit",
    "free_along_x",
    "free_along_x_modes",
    "initial_transient",
    "initial_transient_free",
    "rigid_x_vector",
    "rocket_vector",
    "sensor_outputs",
    "thrust_point_dof",
]

ROCKET_POINTS = ("rocket", "rockets", "rocket_mount", "thrust")
"""Point names searched, in order, for the node the rockets push at."""
DEFAULT_ROCKET_MOUNTS = ("cross_rear_arm", "cross_front_arm")
"""The shuttle's two rocket motor mounts (cross-arm points of the bundled ``rpv_shuttle``), the
default rocket points when the body has none of :data:`ROCKET_POINTS` and no ``rockets`` part."""
DEFAULT_BAND_HZ = 200.0
"""Analysis band of the transient sources [Hz]: cut-off of the zero-phase low-pass applied to the
reported accelerations."""
BAND_ORDER = 4
"""Order of the Butterworth low-pass (applied forward and backward: twice that in amplitude)."""
FORMULATIONS = ("free", "held")
"""``initial_transient`` / ``release`` formulations: ``"free"`` (exact, default) and ``"held"``
(thrust point held in a moving frame, d'Alembert load: an approximation)."""


@dataclass(frozen=True, eq=False)
class TransientResponse:
    """Response of the RPV+shuttle to the thrust build-up and the pin break.

    Attributes
    ----------
    time : ndarray, shape (nt,)
        Time since ignition [s], ``k dt``.
    acceleration : ndarray, shape (n_out, nt)
        Acceleration at the output dofs [m/s²] (z at the sensors by default), band-limited to
        ``band_hz`` (module docstring); absolute (``"free"``) or relative to the moving frame
        (``"held"``; the same for z).
    displacement : ndarray, shape (n_out, nt)
        Displacement at the output dofs [m] (unfiltered; absolute, or relative to the frame).
    output_dofs : ndarray of int, shape (n_out,)
        Global dofs of the outputs.
    output_names : tuple of str
        Their names (the sensor names by default).
    break_time : float
        Pin-break time t_b [s].
    thrust : ndarray, shape (nt,)
        Thrust F(t) [N].
    frame_acceleration : ndarray, shape (nt,)
        a(t) of the moving frame [m/s²] (``"held"``; 0 before the break, and 0 throughout for
        ``"free"``, which has no moving frame).
    restraint_force : ndarray, shape (nt,)
        λ(t): the force of the pin (with static friction) on the vehicle along x before the
        break; after it 0 (``"free"``) or the held frame's fictitious holding force [N].
    q, qd, qdd : ndarray, shape (m, nt)
        Modal displacement, velocity, acceleration (``"free"``: of ``basis`` before the break and
        of the free-along-x modes after it; rows beyond a basis's size are zero).
    acceleration_raw : ndarray, shape (n_out, nt)
        The acceleration before the band limit [m/s²].
    band_hz : float or None
        The analysis band [Hz] (``None``: ``acceleration`` is the raw history).
    formulation : str
        ``"free"`` or ``"held"``.
    t_end : float
        The end of the response [s], as asked (``t_end`` of :func:`initial_transient`; the last
        sample ``time[-1]`` is at or up to ``dt`` before it): brake contact, or the RPV's
        separation from the arms when that comes first (:mod:`rpvuq.excitation.release_early`).
    """

    time: np.ndarray
    acceleration: np.ndarray
    displacement: np.ndarray
    output_dofs: np.ndarray
    output_names: tuple
    break_time: float
    thrust: np.ndarray
    frame_acceleration: np.ndarray
    restraint_force: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    acceleration_raw: np.ndarray
    band_hz: float | None
    formulation: str
    t_end: float = float("nan")

    def to_dataset(self, source: str = "initial_transient"):
        """The response as an ``xarray.Dataset`` (dims ``source``, ``location``, ``time``).

        Variables: ``acceleration(source, location, time)`` [m/s²] (band-limited),
        ``acceleration_raw(source, location, time)`` [m/s²], ``thrust(time)`` [N],
        ``frame_acceleration(time)`` [m/s²], ``restraint_force(time)`` [N]; attrs
        ``break_time`` [s], ``band_hz`` [Hz] (-1: no band), ``formulation``, ``t_end`` [s]. Every
        variable carries ``units`` and ``long_name``.
        """
        import xarray as xr

        coords = {"source": [source], "location": list(self.output_names), "time": self.time}
        ds = xr.Dataset(
            {
                "acceleration": (
                    ("source", "location", "time"),
                    self.acceleration[None],
                    {
                        "units": "m/s^2",
                        "long_name": "acceleration at the output dofs (z), band-limited",
                    },
                ),
                "acceleration_raw": (
                    ("source", "location", "time"),
                    self.acceleration_raw[None],
                    {"units": "m/s^2", "long_name": "acceleration at the output dofs (z), raw"},
                ),
                "thrust": ("time", self.thrust, {"units": "N", "long_name": "rocket thrust"}),
                "frame_acceleration": (
                    "time",
                    self.frame_acceleration,
                    {"units": "m/s^2", "long_name": "acceleration of the thrust point's frame"},
                ),
                "restraint_force": (
                    "time",
                    self.restraint_force,
                    {"units": "N", "long_name": "force of the thrust-point restraint along x"},
                ),
            },
            coords=coords,
            attrs={
                "break_time": self.break_time,
                "band_hz": -1.0 if self.band_hz is None else float(self.band_hz),
                "formulation": self.formulation,
                "t_end": float(self.t_end),
            },
        )
        ds["time"].attrs.update(units="s", long_name="time since ignition")
        return ds


# --- shared helpers (also used by rpvuq.excitation.release) ---------------------------------
def thrust_point_dof(body: BodyModel) -> int:
    """The global ``ux`` dof the body is held at along x (its thrust point).

    Raises :class:`ConfigError` unless ``body.restraint_dofs`` holds exactly one ``ux`` dof.
    """
    xs = [int(d) for d in body.restraint_dofs if int(d) % DOFS_PER_NODE == UX]
    if len(xs) != 1:
        raise ConfigError(
            f"{body.name}: restraint_dofs must hold exactly one ux dof (the thrust point held "
            f"along x), got {body.restraint_dofs.tolist()}"
        )
    return xs[0]


def rigid_x_vector(n_dof: int) -> np.ndarray:
    """Unit rigid-body translation along x, shape (n_dof,): 1 at every ``ux`` dof."""
    r = np.zeros(n_dof)
    r[UX::DOFS_PER_NODE] = 1.0
    return r


def rocket_vector(body: BodyModel, rocket_point=None) -> np.ndarray:
    """Distribution of a unit thrust over the body's ``ux`` dofs, shape (n_dof,), summing to 1.

    Parameters
    ----------
    body : BodyModel
        The RPV+shuttle.
    rocket_point : str or sequence of str, optional
        The point(s) the rockets push at; several share the thrust equally. Default: the first
        of :data:`ROCKET_POINTS` the body has, else the nodes of its ``rockets`` part (equal
        shares), else the two motor mounts :data:`DEFAULT_ROCKET_MOUNTS` (``cross_rear_arm``,
        ``cross_front_arm``: the bundled ``rpv_shuttle`` names no rocket point, these are its
        cross-arm mounts) if the body has both, else the thrust point itself (no vibration input
        while the pin holds).
    """
    if rocket_point is None:
        found = [name for name in ROCKET_POINTS if name in body.points]
        if found:
            dofs = [body.point_dof(found[0], UX)]
        elif "rockets" in body.parts:
            dofs = [DOFS_PER_NODE * int(n) + UX for n in np.asarray(body.parts["rockets"])]
        elif all(name in body.points for name in DEFAULT_ROCKET_MOUNTS):
            dofs = [body.point_dof(name, UX) for name in DEFAULT_ROCKET_MOUNTS]
        else:
            dofs = [thrust_point_dof(body)]
    elif isinstance(rocket_point, str):
        dofs = [body.point_dof(rocket_point, UX)]
    else:
        dofs = [body.point_dof(str(p), UX) for p in rocket_point]
        if not dofs:
            raise ConfigError("rocket_point must name at least one point")
    e = np.zeros(body.structure.n_dof)
    np.add.at(e, np.asarray(dofs, dtype=np.int64), 1.0 / len(dofs))
    return e


def sensor_outputs(body: BodyModel, output_dofs=None, output_names=None):
    """Output dofs and names: z at the :data:`SENSORS` the body has, or the given dofs.

    Returns
    -------
    dofs : ndarray of int, shape (n_out,)
    names : tuple of str
    """
    if output_dofs is None:
        names = tuple(s for s in SENSORS if s in body.points)
        if not names:
            raise ConfigError(
                f"{body.name}: has none of the sensor points {SENSORS}; pass output_dofs"
            )
        return np.array([body.point_dof(s, UZ) for s in names], dtype=np.int64), names
    dofs = np.atleast_1d(np.asarray(output_dofs, dtype=np.int64))
    n_dof = body.structure.n_dof
    if dofs.ndim != 1 or dofs.size == 0 or dofs.min() < 0 or dofs.max() >= n_dof:
        raise ConfigError(f"output_dofs must be global dofs in 0..{n_dof - 1}, got {output_dofs!r}")
    if output_names is None:
        names = tuple(f"dof_{d}" for d in dofs)
    else:
        names = tuple(str(n) for n in output_names)
        if len(names) != dofs.size:
            raise ConfigError(f"output_names must name the {dofs.size} output_dofs")
    return dofs, names


def _check_basis(basis, body: BodyModel, what: str):
    if not isinstance(basis, ModalBasis):
        raise ConfigError(f"{what} must be a ModalBasis, got {type(basis).__name__}")
    if basis.shapes.shape[0] != body.structure.n_dof:
        raise ConfigError(
            f"{what} has {basis.shapes.shape[0]} dofs, the body {body.name!r} "
            f"{body.structure.n_dof}: the basis must come from that body"
        )


def _check_held(basis, dof, what):
    row = basis.shapes[dof]
    if np.any(np.abs(row) > 1e-9 * max(np.abs(basis.shapes).max(), 1e-300)):
        raise ConfigError(
            f"{what}: the modes move the thrust point (dof {dof}) along x; compute them with "
            "the thrust point held (body.modes(), or body.on_rails() / body.restrained())"
        )


def _damping(body: BodyModel, damping_ratio, name="damping_ratio"):
    zeta = body.damping_ratio if damping_ratio is None else damping_ratio
    try:
        zeta = float(zeta)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} = {damping_ratio!r}: accepted a number in [0, 1)") from None
    if not (np.isfinite(zeta) and 0.0 <= zeta < 1.0):
        raise ConfigError(f"{name} = {damping_ratio!r}: accepted [0, 1)")
    return zeta


def _check_band(band_hz, dt):
    """The analysis band [Hz] (``None``: none), below the Nyquist frequency of ``dt``."""
    if band_hz is None:
        return None
    nyquist = 0.5 / dt
    try:
        band = float(band_hz)
    except (TypeError, ValueError):
        band = np.nan
    if not (np.isfinite(band) and 0.0 < band < nyquist):
        raise ConfigError(
            f"band_hz = {band_hz!r}: accepted None or 0 < band_hz < 1/(2 dt) = {nyquist:g} Hz"
        )
    return band


def band_limit(acceleration, dt, band_hz=DEFAULT_BAND_HZ, *, order=BAND_ORDER, before=None):
    """Zero-phase Butterworth low-pass along the last (time) axis.

    Parameters
    ----------
    acceleration : array_like, shape (..., nt)
        Uniformly sampled history (any unit).
    dt : float
        Sample interval [s].
    band_hz : float or None
        Cut-off [Hz], ``0 < band_hz < 1/(2 dt)``; ``None`` returns a copy.
    order : int
        Butterworth order of the single pass (:func:`scipy.signal.butter`, second-order
        sections); :func:`scipy.signal.sosfiltfilt` runs it forward and backward, so the phase is
        zero and the amplitude response ``|H|²`` (−6 dB at ``band_hz``). Edges: odd extension of
        up to ``3 (2 n_sections + 1)`` samples.
    before : float, optional
        The value of the history before its first sample, if known (the transient sources pass
        0: rest before ignition, the steady state before brake contact). The record is then
        extended in front by ``5 / (band_hz dt)`` samples of it, so that a jump at the first
        sample is filtered as the step it is (not continued backwards by the odd extension).

    Returns
    -------
    ndarray, shape (..., nt)
    """
    from scipy.signal import butter, sosfiltfilt

    x = np.array(acceleration, dtype=float)
    dt = _check_dt(dt)
    band = _check_band(band_hz, dt)
    if band is None or x.shape[-1] < 2:
        return x
    sos = butter(int(order), band, fs=1.0 / dt, output="sos")
    n_lead = 0
    if before is not None:
        n_lead = int(np.ceil(5.0 / (band * dt)))
        lead = np.full((*x.shape[:-1], n_lead), float(before))
        x = np.concatenate([lead, x], axis=-1)
    padlen = min(3 * (2 * len(sos) + 1), x.shape[-1] - 1)
    return sosfiltfilt(sos, x, axis=-1, padlen=padlen)[..., n_lead:]


def _cutoff_hz(basis: ModalBasis) -> float:
    return float(basis.frequency_hz.max()) if basis.n_modes else 0.0


def _check_cutoff(basis: ModalBasis, band, what: str, n_free=None):
    """A truncated mode set must reach twice the band (``n_free``: the size of a complete one,
    or a function giving it, called only when needed; complete sets pass)."""
    if band is None:
        return
    cut = _cutoff_hz(basis)
    if cut >= 2.0 * band:
        return
    if callable(n_free):
        n_free = n_free()
    if n_free is not None and basis.n_modes >= n_free:
        return
    if cut < 2.0 * band:
        raise ConfigError(
            f"{what}: its highest mode is {cut:g} Hz: accepted a mode cut-off >= 2 x band_hz "
            f"= {2 * band:g} Hz (or a lower band_hz, or band_hz=None for the raw response)"
        )


def free_along_x_modes(body: BodyModel, basis: ModalBasis | None = None, *, max_frequency_hz=None):
    """Modes of :func:`free_along_x` (rigid x mode included) to the cut-off of ``basis``.

    Parameters
    ----------
    body : BodyModel
        The RPV+shuttle.
    basis : ModalBasis, optional
        Its held modes: the free-along-x modes are taken to the same cut-off frequency (all of
        them if ``basis`` is complete).
    max_frequency_hz : float, optional
        Cut-off [Hz] instead of ``basis``'s.

    Returns
    -------
    ModalBasis
    """
    system = assemble(free_along_x(body))
    n_free = system.n_free
    kw = {}
    if max_frequency_hz is not None:
        kw["max_frequency_hz"] = float(max_frequency_hz)
    elif basis is None or basis.n_modes >= n_free - 1:  # complete held set: complete free set
        kw["n_modes"] = n_free
    else:
        kw["max_frequency_hz"] = _cutoff_hz(basis) * (1.0 + 1e-9)
    return modal_analysis(
        system.stiffness, system.mass, transform=system.transform, nodes=system.nodes, **kw
    )


def _check_dt(dt):
    try:
        dt = float(dt)
    except (TypeError, ValueError):
        raise ConfigError(f"dt = {dt!r}: accepted a positive number of seconds") from None
    if not (np.isfinite(dt) and dt > 0):
        raise ConfigError(f"dt = {dt!r}: accepted a positive number of seconds")
    return dt


def _advance(omega, zeta, q, qd, f0, f1, h):
    """Exact modal state after a step ``h`` [s] with the load linear from ``f0`` to ``f1``."""
    if h <= 0.0:
        return q.copy(), qd.copy()
    c = step_coefficients(omega, zeta, h)
    df = f1 - f0
    qn = c.a11 * q + c.a12 * qd + c.b_hold * f0 + c.b_ramp * df
    qdn = c.a21 * q + c.a22 * qd + c.c_hold * f0 + c.c_ramp * df
    return qn, qdn


def _integrate_switch(omega, zeta, time, t_switch, load_before, load_after, q0, qd0):
    """Modal histories on ``time`` (uniform) with the load switching at ``t_switch``.

    ``load_before(t)`` / ``load_after(t)`` give the modal load (m, len(t)) on either side;
    samples at ``t >= t_switch`` use ``load_after``; ``t_switch >= time[0]`` (``inf``: never).
    Returns q, qd, qdd (m, nt) and the state at the switch (``None`` if it lies past the end).
    """
    m, nt = omega.size, time.size
    dt = time[1] - time[0] if nt > 1 else 1.0
    q = np.zeros((m, nt))
    qd = np.zeros((m, nt))
    qdd = np.zeros((m, nt))
    n1 = int(np.searchsorted(time, t_switch, side="left"))  # samples before the switch
    state = (np.asarray(q0, float), np.asarray(qd0, float))
    if n1 > 0:
        f1 = load_before(time[:n1])
        h1 = integrate_modal(omega, zeta, f1, dt, state[0], state[1], backend="numpy")
        q[:, :n1], qd[:, :n1], qdd[:, :n1] = h1.q, h1.qd, h1.qdd
        if n1 < nt:  # carry the state to the switch under the load before it
            fs = load_before(np.array([t_switch]))[:, 0]
            h = t_switch - time[n1 - 1]
            state = _advance(omega, zeta, h1.q[:, -1], h1.qd[:, -1], f1[:, -1], fs, h)
    at_switch = state if n1 < nt else None
    if n1 < nt:
        t_first = time[n1]
        fa = load_after(time[n1:])
        f_sw = load_after(np.array([t_switch]))[:, 0]
        start = _advance(omega, zeta, state[0], state[1], f_sw, fa[:, 0], t_first - t_switch)
        h2 = integrate_modal(omega, zeta, fa, dt, start[0], start[1], backend="numpy")
        q[:, n1:], qd[:, n1:], qdd[:, n1:] = h2.q, h2.qd, h2.qdd
    return q, qd, qdd, at_switch


def free_along_x(body: BodyModel):
    """The body on its rails with its thrust point *free* along x (the pin released).

    Returns
    -------
    Structure
        ``body.structure`` with the wheel contact dofs and every restraint but the thrust point's
        ``ux`` fixed; its modes include the rigid-body translation along x.
    """
    p_dof = thrust_point_dof(body)
    held = [int(d) for d in body.restraint_dofs if int(d) != p_dof]
    return body.structure.with_fixed_dofs(held + [w.dof for w in body.wheels])


def _check_profile(profile, total_mass):
    for attr in ("thrust_force", "acceleration", "break_time", "mass"):
        if not hasattr(profile, attr):
            raise ConfigError(f"profile must be a ThrustProfile (it has no {attr!r})")
    pm = float(profile.mass)
    if not abs(pm - total_mass) <= 1e-6 * total_mass:
        raise ConfigError(
            f"profile.mass = {pm:.9g} kg and body.total_mass() = {total_mass:.9g} kg must agree "
            "within 1e-6 relative: build the profile with mass=body.total_mass()"
        )


def _resistance(profile, t, t_b):
    if not hasattr(profile, "resistance"):
        return np.zeros(np.shape(t))
    return np.asarray(profile.resistance(np.maximum(t, t_b)), dtype=float)


def initial_transient(
    body: BodyModel,
    basis: ModalBasis,
    profile,
    *,
    formulation: str = "free",
    free_basis: ModalBasis | None = None,
    dt: float = 2e-4,
    t_end: float | None = None,
    rocket_point=None,
    output_dofs=None,
    output_names=None,
    damping_ratio: float | None = None,
    band_hz: float | None = DEFAULT_BAND_HZ,
    break_duration: float = 0.0,
) -> TransientResponse:
    """Response of the RPV+shuttle to the thrust build-up, the pin break and the start.

    Parameters
    ----------
    body : BodyModel
        The RPV+shuttle, held along x at its thrust point (``restraint_dofs``) while the pin
        holds.
    basis : ModalBasis
        Its modes on the rails with the thrust point held (``body.modes()``), mass-normalised.
    profile : ThrustProfile
        The thrust-driven motion (:class:`rpvuq.excitation.thrust.ThrustProfile`): its
        ``thrust_force(t)``, ``resistance(t)``, ``break_time`` (and, for ``"held"``,
        ``acceleration(t)``) are used. ``profile.mass`` must equal ``body.total_mass()`` within
        1e-6 relative (build it with ``mass=body.total_mass()``).
    formulation : {"free", "held"}
        ``"free"`` (default): the pin is released at ``t_b`` and the thrust point moves with the
        structure (exact; module docstring). ``"held"``: the thrust point held in a frame moving
        at the profile's rigid-body acceleration, d'Alembert load (an approximation whose
        error is the fictitious holding force ``restraint_force``; off by tens of per cent at the
        pin break, module docstring).
    free_basis : ModalBasis, optional
        Modes of :func:`free_along_x` with the rigid x mode (``"free"``); default
        :func:`free_along_x_modes` ``(body, basis)``, to the cut-off of ``basis``.
    dt : float
        Sample interval [s] (default 0.2 ms), ``<= t_end``.
    t_end : float, optional
        Last time [s] (default: the profile's exit time if it has a run length, else its t_end):
        the samples are ``k dt <= t_end``. The launch study passes brake contact, or the RPV's
        separation from the arms if it comes first (after it the RPV is off the shuttle and
        this model no longer holds it; :mod:`rpvuq.excitation.release_early`).
    rocket_point : str or sequence of str, optional
        Point(s) the thrust acts at, sharing it equally (default: see :func:`rocket_vector`; the
        thrust point itself gives no vibration input while the pin holds).
    output_dofs : array_like of int, optional
        Global dofs to report (default: z at the body's sensor points).
    output_names : sequence of str, optional
        Names of ``output_dofs``.
    damping_ratio : float, optional
        Modal damping ratio (default ``body.damping_ratio``, 0.04 in the study).
    band_hz : float or None
        Analysis band [Hz] of the reported ``acceleration`` (default 200 Hz; ``None``: raw).
        Truncated mode sets must reach ``2 band_hz`` (:class:`ConfigError` otherwise).
    break_duration : float
        ``"free"`` only: how long the pin takes to break [s], in [0, 0.05]. The pin's force at
        the break (the held restraint ``R_b``) falls linearly to zero over it, acting at the
        thrust point of the free structure, so the load has no step (default 0: released at
        once, the step of the module docstring). The rigid-body motion stays the profile's
        (the impulse the pin still gives, about ``R_b break_duration / 2``, is left out of it).

    Returns
    -------
    TransientResponse
    """
    if not isinstance(body, BodyModel):
        raise ConfigError(f"body must be a BodyModel, got {type(body).__name__}")
    if formulation not in FORMULATIONS:
        raise ConfigError(f"formulation = {formulation!r}: accepted 'free' or 'held'")
    try:
        tau = float(break_duration)
    except (TypeError, ValueError):
        tau = np.nan
    if not 0.0 <= tau <= 0.05:
        raise ConfigError(f"break_duration = {break_duration!r}: accepted a number in [0, 0.05] s")
    if tau > 0.0 and formulation != "free":
        raise ConfigError("break_duration > 0 needs formulation = 'free'")
    _check_basis(basis, body, "basis")
    dt = _check_dt(dt)
    zeta = _damping(body, damping_ratio)
    band = _check_band(band_hz, dt)
    mass = assemble(body.structure).mass
    r_x = rigid_x_vector(body.structure.n_dof)
    m_rx = mass @ r_x
    total_mass = float(r_x @ m_rx)
    _check_profile(profile, total_mass)
    if t_end is None:
        t_end = profile.exit_time if getattr(profile, "run_length", None) else profile.t_end
    try:
        t_end = float(t_end)
    except (TypeError, ValueError):
        t_end = np.nan
    if not (np.isfinite(t_end) and t_end > 0):
        raise ConfigError(f"t_end = {t_end!r}: accepted > 0 s")
    if dt > t_end:
        raise ConfigError(f"dt = {dt:g} s: accepted 0 < dt <= t_end = {t_end:g} s")
    p_dof = thrust_point_dof(body)
    _check_held(basis, p_dof, "basis")

    def n_free_x():
        return assemble(free_along_x(body)).n_free

    _check_cutoff(basis, band, "basis", n_free=lambda: n_free_x() - 1)
    e_r = rocket_vector(body, rocket_point)
    out_dofs, names = sensor_outputs(body, output_dofs, output_names)
    t_b = float(profile.break_time)
    nt = int(np.floor(t_end / dt + 1e-9)) + 1
    time = dt * np.arange(nt)
    thrust = np.asarray(profile.thrust_force(time), dtype=float)
    phi, om = basis.shapes, basis.omega
    phi_r = phi.T @ e_r  # zero if the rockets act at the held thrust point
    gamma = phi.T @ m_rx

    def load_hold(t):
        return phi_r[:, None] * np.asarray(profile.thrust_force(t))[None, :]

    if formulation == "held":
        q, qd, qdd, raw, disp, a_frame, restraint = _held(
            profile, om, zeta, time, t_b, phi, phi_r, gamma, total_mass, thrust, load_hold, out_dofs
        )
    else:
        if free_basis is None:
            free_basis = free_along_x_modes(body, basis)
        _check_basis(free_basis, body, "free_basis")
        _check_cutoff(free_basis, band, "free_basis", n_free=n_free_x)
        pin = (tau, gamma, phi_r, profile)
        q, qd, qdd, raw, disp = _free(
            profile,
            om,
            zeta,
            time,
            t_b,
            phi,
            free_basis,
            mass,
            e_r,
            p_dof,
            load_hold,
            out_dofs,
            pin,
        )
        a_frame = np.zeros(nt)
        n_h = om.size
        restraint = np.where(time < t_b, gamma @ qdd[:n_h] - thrust, 0.0)
    return TransientResponse(
        time=time,
        acceleration=band_limit(raw, dt, band, before=0.0),
        displacement=disp,
        output_dofs=out_dofs,
        output_names=names,
        break_time=t_b,
        thrust=thrust,
        frame_acceleration=a_frame,
        restraint_force=restraint,
        q=q,
        qd=qd,
        qdd=qdd,
        acceleration_raw=raw,
        band_hz=band,
        formulation=formulation,
        t_end=t_end,
    )


def _held(profile, om, zeta, time, t_b, phi, phi_r, gamma, total_mass, thrust, load_hold, outs):
    """The held-frame (d'Alembert) approximation (module docstring)."""

    def load_after(t):
        a = np.asarray(profile.acceleration(np.maximum(t, t_b)))
        return phi_r[:, None] * np.asarray(profile.thrust_force(t))[None, :] - gamma[:, None] * a

    zeros = np.zeros(om.size)
    q, qd, qdd, _ = _integrate_switch(om, zeta, time, t_b, load_hold, load_after, zeros, zeros)
    a_frame = np.where(time >= t_b, np.asarray(profile.acceleration(np.maximum(time, t_b))), 0.0)
    resistance = np.where(time >= t_b, _resistance(profile, time, t_b), 0.0)
    restraint = gamma @ qdd + total_mass * a_frame - thrust + resistance
    rows = phi[outs]
    return q, qd, qdd, rows @ qdd, rows @ q, a_frame, restraint


def _free(profile, om, zeta, time, t_b, phi, free_basis, mass, e_r, p_dof, load_hold, outs, pin):
    """The pin released at t_b (at once, or over ``pin[0]`` seconds): exact state projected
    onto the free-along-x modes."""
    phx, omx = free_basis.shapes, free_basis.omega
    zeta_x = np.where(free_basis.is_rigid, 0.0, zeta)
    phx_r, phx_p = phx.T @ e_r, phx[p_dof]
    nt = time.size
    dt = time[1] - time[0] if nt > 1 else 1.0
    tau, gamma, phi_r, _ = pin
    released = [0.0]  # the pin force still to be released at t_b (set below when tau > 0)

    def load_free(t):
        f = np.asarray(profile.thrust_force(t), dtype=float)
        r = np.broadcast_to(_resistance(profile, t, t_b), f.shape)
        pin_force = 0.0
        if tau > 0.0:
            pin_force = released[0] * np.clip(1.0 - (np.asarray(t) - t_b) / tau, 0.0, 1.0)
        return phx_r[:, None] * f[None, :] + phx_p[:, None] * (pin_force - r)[None, :]

    n1 = int(np.searchsorted(time, t_b, side="left"))
    m_max = max(om.size, omx.size)
    q = np.zeros((m_max, nt))
    qd = np.zeros((m_max, nt))
    qdd = np.zeros((m_max, nt))
    acc = np.zeros((outs.size, nt))
    disp = np.zeros((outs.size, nt))
    state = (np.zeros(om.size), np.zeros(om.size))
    if n1 > 0:
        fh = load_hold(time[:n1])
        h1 = integrate_modal(om, zeta, fh, dt, backend="numpy")
        q[: om.size, :n1], qd[: om.size, :n1], qdd[: om.size, :n1] = h1.q, h1.qd, h1.qdd
        acc[:, :n1], disp[:, :n1] = phi[outs] @ h1.qdd, phi[outs] @ h1.q
        if n1 < nt:
            fs = load_hold(np.array([t_b]))[:, 0]
            state = _advance(om, zeta, h1.q[:, -1], h1.qd[:, -1], fh[:, -1], fs, t_b - time[n1 - 1])
    if n1 < nt:
        if tau > 0.0:  # the held restraint at t_b: R_b = Γᵀq̈ − F, less the resistance it becomes
            f_b0 = float(profile.thrust_force(np.array([t_b]))[0])
            qdd_b = phi_r * f_b0 - 2.0 * zeta * om * state[1] - om**2 * state[0]
            r_b = float(np.broadcast_to(_resistance(profile, np.array([t_b]), t_b), (1,))[0])
            released[0] = float(gamma @ qdd_b) - f_b0 + r_b
        u, ud = phi @ state[0], phi @ state[1]
        qx, qdx = phx.T @ (mass @ u), phx.T @ (mass @ ud)
        ff = load_free(time[n1:])
        f_b = load_free(np.array([t_b]))[:, 0]
        start = _advance(omx, zeta_x, qx, qdx, f_b, ff[:, 0], time[n1] - t_b)
        h2 = integrate_modal(omx, zeta_x, ff, dt, *start, backend="numpy")
        q[: omx.size, n1:], qd[: omx.size, n1:], qdd[: omx.size, n1:] = h2.q, h2.qd, h2.qdd
        acc[:, n1:], disp[:, n1:] = phx[outs] @ h2.qdd, phx[outs] @ h2.q
    return q, qd, qdd, acc, disp


def initial_transient_free(
    body: BodyModel, basis: ModalBasis, free_basis: ModalBasis | None, profile, **kwargs
) -> TransientResponse:
    """:func:`initial_transient` with ``formulation="free"`` and the given ``free_basis``.

    Kept for the callers of the former reference function; ``kwargs`` as for
    :func:`initial_transient`.
    """
    kwargs.pop("formulation", None)
    return initial_transient(
        body, basis, profile, formulation="free", free_basis=free_basis, **kwargs
    )
