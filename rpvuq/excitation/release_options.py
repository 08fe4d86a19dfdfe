"""The parameters of the ``release`` source, grouped: bodies, contact state, options, record.

Each group is a frozen dataclass checked at construction (a :class:`ConfigError` names the field
and the accepted range); :func:`rpvuq.excitation.release.simulate_release` takes them, together
with the :class:`~rpvuq.excitation.release_brake.KelvinVoigtBrake`:

- :class:`ReleaseBodies`: the RPV+shuttle and the free RPV with their mode sets;
- :class:`BrakeContact`: the shuttle's state at brake contact and the residual thrust
  (:meth:`BrakeContact.from_motion` reads it off a thrust-driven motion);
- :class:`ReleaseOptions`: how the braking and the release are modelled;
- :class:`ReleaseRecord`: the time grid, the outputs and the analysis band.

The field names are the keyword names of :func:`rpvuq.excitation.release.release`, which
builds these objects from flat keywords.
"""

from dataclasses import dataclass, field

import numpy as np

from rpvuq.checks import real
from rpvuq.errors import ConfigError
from rpvuq.excitation.release_brake import _force_of
from rpvuq.excitation.transient import (
    DEFAULT_BAND_HZ,
    FORMULATIONS,
    _check_band,
    _check_basis,
    _check_dt,
    _check_held,
    thrust_point_dof,
)
from rpvuq.fe.dofs import DOFS_PER_NODE, UZ
from rpvuq.fe.modal import ModalBasis
from rpvuq.models.body import BodyModel

__all__ = ["BrakeContact", "ReleaseBodies", "ReleaseOptions", "ReleaseRecord"]


def _free_nodes_match(rpv_shuttle: BodyModel, free_rpv: BodyModel) -> int:
    nf = free_rpv.structure.n_nodes
    if nf > rpv_shuttle.structure.n_nodes or not np.allclose(
        rpv_shuttle.structure.nodes[:nf], free_rpv.structure.nodes, rtol=0, atol=1e-9
    ):
        raise ConfigError(
            f"free_rpv's {nf} nodes must be the first nodes of {rpv_shuttle.name!r} at the same "
            "coordinates (the rpv part, same numbering)"
        )
    return nf


@dataclass(frozen=True, eq=False)
class ReleaseBodies:
    """The RPV+shuttle and the free RPV, with their modes.

    Attributes
    ----------
    rpv_shuttle : BodyModel
        The RPV+shuttle, held along x at its thrust point.
    basis : ModalBasis
        Its modes on the rails with the thrust point held (enough of them that the release's
        ``mass_fraction`` is near 1; no rigid-body modes).
    free_rpv : BodyModel
        The free RPV: its nodes are the first nodes of ``rpv_shuttle`` (same coordinates).
    free_basis : ModalBasis
        Its modes, rigid-body modes included.
    free_x_basis : ModalBasis, optional
        Modes of :func:`~rpvuq.excitation.transient.free_along_x` ``(rpv_shuttle)`` with its
        rigid x mode (the ``"free"`` formulation); default
        :func:`~rpvuq.excitation.transient.free_along_x_modes` ``(rpv_shuttle, basis)``.
    n_rpv_dofs : int
        Number of the free RPV's dofs, the first dofs of the RPV+shuttle (derived).
    """

    rpv_shuttle: BodyModel
    basis: ModalBasis
    free_rpv: BodyModel
    free_basis: ModalBasis
    free_x_basis: ModalBasis | None = None
    n_rpv_dofs: int = field(init=False)

    def __post_init__(self):
        for name in ("rpv_shuttle", "free_rpv"):
            body = getattr(self, name)
            if not isinstance(body, BodyModel):
                raise ConfigError(f"{name} must be a BodyModel, got {type(body).__name__}")
        _check_basis(self.basis, self.rpv_shuttle, "basis")
        _check_basis(self.free_basis, self.free_rpv, "free_basis")
        _check_held(self.basis, thrust_point_dof(self.rpv_shuttle), "basis")
        if np.any(self.basis.is_rigid):
            raise ConfigError("basis has rigid-body modes: use the RPV+shuttle on its rails, held")
        if self.free_x_basis is not None:
            if not isinstance(self.free_x_basis, ModalBasis):
                raise ConfigError(
                    "free_x_basis must be a ModalBasis: the modes of free_along_x(rpv_shuttle)"
                )
            _check_basis(self.free_x_basis, self.rpv_shuttle, "free_x_basis")
        nf = _free_nodes_match(self.rpv_shuttle, self.free_rpv)
        object.__setattr__(self, "n_rpv_dofs", DOFS_PER_NODE * nf)


@dataclass(frozen=True, eq=False)
class BrakeContact:
    """The shuttle at brake contact, and the residual thrust during the braking.

    Attributes
    ----------
    contact_velocity : float
        Velocity at brake contact [m/s], > 0 (the exit velocity).
    contact_acceleration : float
        Rigid-body acceleration just before contact [m/s²] (quasi-static deformation at
        contact). With ``thrust`` it must press the RPV on the arms at contact (arm force > 0),
        else the release raises :class:`ConfigError` unless ``t_star`` is given: the defaults
        (0, 0) do not. :meth:`from_motion` takes both from a thrust-driven motion.
    thrust : float or callable
        Residual thrust during braking [N] at the rocket point(s): a constant, or a function of
        the **launch time** [s] (e.g. ``motion.thrust_force`` of the
        :class:`~rpvuq.excitation.thrust.ThrustProfile`, so that the thrust tails off as the
        curve does instead of being held at its contact value).
    t_contact : float
        Launch time of brake contact [s], finite (offsets the release's ``time``).
    mass : float, optional
        Arrested mass [kg], > 0 (default ``rpv_shuttle.total_mass()``).
    initial_state : (q, qd), optional
        RPV+shuttle modal state (of ``basis``) at contact, instead of the quasi-static one.
    """

    contact_velocity: float = 40.0
    contact_acceleration: float = 0.0
    thrust: object = 0.0
    t_contact: float = 0.0
    mass: float | None = None
    initial_state: tuple | None = None

    def __post_init__(self):
        set_ = object.__setattr__
        set_(
            self,
            "contact_velocity",
            real("contact_velocity", self.contact_velocity, lo=0, lo_open=True),
        )
        set_(self, "contact_acceleration", real("contact_acceleration", self.contact_acceleration))
        set_(self, "t_contact", real("t_contact", self.t_contact))
        if callable(self.thrust):
            _force_of(self.thrust_of)(0.0)
        else:
            set_(self, "thrust", real("thrust", self.thrust))
        if self.mass is not None:
            set_(self, "mass", real("mass", self.mass, lo=0, lo_open=True))
        if self.initial_state is not None and len(self.initial_state) != 2:
            raise ConfigError("initial_state: accepted a pair (q, qd) of modal state vectors")

    @classmethod
    def from_motion(cls, motion, *, mass=None, initial_state=None) -> "BrakeContact":
        """The contact at the end of a thrust-driven motion's run.

        ``motion``: a :class:`~rpvuq.excitation.thrust.ThrustProfile` with a run length (e.g.
        from ``ThrustProfile.for_exit``): contact at its ``exit_time``, at its velocity and
        acceleration there, with its thrust curve as the residual thrust.
        """
        t = motion.exit_time
        return cls(
            contact_velocity=float(motion.velocity(t)),
            contact_acceleration=float(motion.acceleration(t)),
            thrust=motion.thrust_force,
            t_contact=t,
            mass=mass,
            initial_state=initial_state,
        )

    def thrust_of(self, tau):
        """The thrust [N] at times ``tau`` [s] after contact (array, same shape)."""
        tau = np.asarray(tau, dtype=float)
        if callable(self.thrust):
            return np.broadcast_to(np.asarray(self.thrust(self.t_contact + tau), float), tau.shape)
        return np.full(np.shape(tau), self.thrust)


def _ratio(name, value):
    """A modal damping ratio in [0, 1), or ``None`` (the model's)."""
    if value is None:
        return None
    try:
        zeta = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} = {value!r}: accepted a number in [0, 1)") from None
    if not (np.isfinite(zeta) and 0.0 <= zeta < 1.0):
        raise ConfigError(f"{name} = {value!r}: accepted [0, 1)")
    return value


@dataclass(frozen=True)
class ReleaseOptions:
    """How the braking and the release are modelled.

    Attributes
    ----------
    formulation : {"free", "held"}
        ``"free"`` (default): the thrust point free along x on the brake spring and dashpot
        (the exact linear model). ``"held"``: braking in the thrust point's frame with the
        d'Alembert load of the brake's rigid-body deceleration, an approximation that spreads
        the dashpot's step force ``c_b V`` over every mass at once (module docstring of
        :mod:`rpvuq.excitation.release`).
    t_star : float, optional
        Release delay after contact [s], >= 0 (and within the record's duration); default: the
        arm-force criterion.
    release_duration : float
        Time over which the arms' force on the RPV at t* falls linearly to zero [s], >= 0
        (default 0: at once).
    gravity : bool
        Gravity on: the RPV+shuttle sags statically on its supports and ``lift_fraction`` says
        how much of the RPV's sag is released at t*. ``False``: no weight at all.
    lift_fraction : float
        Part of the RPV's weight carried by aerodynamic lift after t*, in [0, 1] (with
        ``gravity``; 0: free fall, conservative; 1: no sag released, no step).
    damping_ratio, free_damping_ratio : float, optional
        Modal damping of the RPV+shuttle and of the free RPV, in [0, 1) (default: the models').
    rocket_point : str or sequence of str, optional
        Where the thrust acts (as in :func:`~rpvuq.excitation.transient.initial_transient`).
    """

    formulation: str = "free"
    t_star: float | None = None
    release_duration: float = 0.0
    gravity: bool = True
    lift_fraction: float = 0.0
    damping_ratio: float | None = None
    free_damping_ratio: float | None = None
    rocket_point: object = None

    def __post_init__(self):
        set_ = object.__setattr__
        if self.formulation not in FORMULATIONS:
            raise ConfigError(f"formulation = {self.formulation!r}: accepted 'free' or 'held'")
        if self.t_star is not None:
            set_(self, "t_star", real("t_star", self.t_star, lo=0))
        set_(
            self,
            "release_duration",
            real("release_duration", self.release_duration, lo=0),
        )
        lift = real("lift_fraction", self.lift_fraction)
        if not 0.0 <= lift <= 1.0:
            raise ConfigError(f"lift_fraction = {lift!r}: accepted 0 .. 1")
        set_(self, "lift_fraction", lift)
        _ratio("damping_ratio", self.damping_ratio)
        _ratio("free_damping_ratio", self.free_damping_ratio)


@dataclass(frozen=True)
class ReleaseRecord:
    """The time grid, the outputs and the analysis band of the release.

    Attributes
    ----------
    dt : float
        Sample interval [s], > 0.
    duration : float
        Time after contact to compute [s], > 0.
    time_origin : float, optional
        Put the samples on the launch grid ``time_origin + k dt`` (those at or after contact),
        so that the source adds sample by sample to others on that grid; default: samples at
        ``t_contact + k dt``. The contact instant is then resolved exactly between samples.
    output_points : sequence of str, optional
        Points whose acceleration is reported (default: the sensors both models have).
    output_direction : int
        Local dof reported at the output points (default ``UZ``, 2).
    band_hz : float or None
        Analysis band [Hz] of the reported ``acceleration``, ``0 < band_hz < 1/(2 dt)``
        (default 200 Hz: zero-phase Butterworth low-pass,
        :func:`~rpvuq.excitation.transient.band_limit`); ``None``: raw (and no cut-off checks).
        The free RPV's mode cut-off must reach ``2 band_hz`` and should not exceed the
        RPV+shuttle's.
    """

    dt: float = 2e-4
    duration: float = 0.4
    time_origin: float | None = None
    output_points: tuple | None = None
    output_direction: int = UZ
    band_hz: float | None = DEFAULT_BAND_HZ

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "dt", _check_dt(self.dt))
        set_(self, "band_hz", _check_band(self.band_hz, self.dt))
        set_(self, "duration", real("duration", self.duration, lo=0, lo_open=True))
        if self.time_origin is not None:
            set_(self, "time_origin", real("time_origin", self.time_origin))
        if self.output_points is not None:
            set_(self, "output_points", tuple(self.output_points))
