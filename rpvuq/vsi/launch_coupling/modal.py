r"""The two modal models that meet at the wheel–rail contacts: the vehicle and the launcher.

:class:`VehicleModal` is the RPV+shuttle on its wheel contacts in modal coordinates (built by
:func:`rpvuq.vsi.launch_coupling.vehicle.vehicle_modal`, with contact springs, or by the
large-mass method of :mod:`rpvuq.vsi.launch_coupling.large_mass`); :class:`LauncherModal` is the
launcher, built here by :func:`launcher_modal`.

Launcher model. Modes ``Φ_L`` of the launcher (``BodyModel.restrained()``), 4 % modal damping,
under the moving wheel loads: modal force ``−Σ_w Ψ_w(t)ᵀ n_w f_w(t)`` (self-weight excluded:
deflections are measured from the launcher's equilibrium under its own weight). The rails are
read through ``Rail.line`` (a wheel off its rail has ``Ψ = 0``, rigid ground with the profile).
"""

from dataclasses import dataclass

import numpy as np

from rpvuq.constants import GRAVITY
from rpvuq.errors import ConfigError
from rpvuq.fe.dofs import DOFS_PER_NODE, UX, UZ
from rpvuq.models.body import BodyModel
from rpvuq.vsi.scenarios import ContactScenario

__all__ = ["GRAVITY", "LauncherModal", "VehicleModal", "launcher_modal"]

_STATIC_SHIFT = 1e-6  # rad²/s²: (K + ε M) for statics of a vehicle with free rigid-body modes
_MAX_ACTIVE_SET = 30


@dataclass(frozen=True, eq=False)
class VehicleModal:
    """The RPV+shuttle on its wheel contacts, in modal coordinates.

    The spring contact and its refinements are derived in :mod:`rpvuq.vsi.launch_coupling.vehicle`,
    the rigid contact in :mod:`rpvuq.vsi.launch_coupling.large_mass`.

    Attributes
    ----------
    scenario : ContactScenario
    wheels : tuple of str
        Contact wheels of the basis (the carrying wheels), order of every wheel axis below.
    omega : ndarray, shape (m,)
        [rad/s] (0 for free rigid-body modes).
    frequency_hz : ndarray, shape (m,)
    zeta : ndarray, shape (m,)
        Modal damping ratios.
    damping : ndarray, shape (m, m)
        Modal damping matrix ``diag(2ζω) + Φ_Wᵀ C Φ_W`` [1/s].
    diagonal : bool
        Whether ``damping`` is diagonal (no contact dashpots).
    wheel_shapes : ndarray, shape (n_w, m)
        ``Φ_W``: mode shapes at the contact dofs [1/√kg].
    sensor_shapes : ndarray, shape (n_s, m)
        z rows of the mode shapes at the sensor points.
    sensor_residual : ndarray, shape (n_s, n_w)
        Residual (truncated-mode) static flexibility from a unit contact modal-force weight
        ``e_w`` to the sensor z displacements, ``[K⁻¹]_{s,w} − Φ_s Ω⁻² Φ_Wᵀ`` [m/N]: the
        mode-acceleration correction of the sensor accelerations is ``sensor_residual @ ë``.
    wheel_residual : ndarray, shape (n_w, n_w)
        The same at the contact dofs, ``H_W`` [m/N]: the wheel displacement is
        ``u_W = Φ_W q + H_W (e − c_c Φ_W q̇)`` (static correction of the truncated modes at the
        contacts).
    relative_damping : ndarray, shape (m,)
        ``Λ = 2ζ/ω`` (0 for ω = 0): the modal damping acts on the motion relative to the
        quasi-static response to the contact forcing, ``q̇ − Ω⁻² Φ_Wᵀ ė``, so the modal force
        is ``Φ_Wᵀ e + Λ Φ_Wᵀ ė`` (:mod:`rpvuq.vsi.launch_coupling.vehicle`).
    sensors : tuple of str
    normal : ndarray, shape (n_w,)
        ``Wheel.normal``.
    stiffness, dashpot : ndarray, shape (n_w,)
        ``k_c`` [N/m], ``c_c`` [N s/m].
    static_trial : ndarray, shape (n_w,)
        ``f_s* = −n k_c u_s,w`` [N]: the static compression force (negative: clear of its rail).
    static_active : ndarray of bool, shape (n_w,)
        Static contact state (all True for bilateral contacts).
    wheel_x : ndarray, shape (n_w,)
        ``Wheel.x`` [m].
    rails : tuple of str
        ``Wheel.rail``: the launcher rail each wheel runs on.
    mass : float
        Total vehicle mass [kg].
    method : str
        ``"springs"`` (contact springs/dashpots) or ``"large_mass"`` (rigid contact by the
        large-mass method; then ``stiffness``, ``dashpot``, the residual flexibilities and
        ``relative_damping`` are zero, ``static_trial`` is the rails' static reaction with the
        wheel dofs held, and the fields below are set).
    mass_ratio : float or None
        ``m_L`` over ``mass`` (large_mass only).
    large_mass : ndarray, shape (n_w,) or None
        ``m_L`` at each contact dof [kg] (large_mass only).
    large_mode : ndarray of bool, shape (m,) or None
        Modes whose kinetic energy is mostly (> 1/2) in the large masses: the rigid-body and
        slow quasi-static modes the large masses add, undamped (large_mass only).
    initial_map : ndarray, shape (m, n_w) or None
        ``P = Φᵀ (M + M_L) G``: modal coordinates of the quasi-static state with the wheels
        displaced by ``r`` (``G`` the static influence shapes of unit wheel displacements), so
        ``q = P r`` (large_mass only).
    static_stiffness : ndarray, shape (n_w, n_w) or None
        ``S = M_L Φ_W Ω² P``: the wheel forces ``n ∘ (S r)`` of that quasi-static state in the
        modal model (the condensed stiffness of the vehicle at its wheels; large_mass only).
    compression_only : ndarray of bool, shape (n_w,)
        Wheels whose contact can only push (lift-off and re-contact): every wheel of the
        ``unilateral`` scenario and the up-stop wheels under an up-stop law; the others are
        bilateral springs (all False with ``large_mass``).
    offset : ndarray, shape (n_w,)
        The contact force at zero closure [N] of a compression-only wheel, ``P − k c`` (preload
        ``P``, clearance ``c``; :class:`rpvuq.vsi.scenarios.UpstopLaw`): its law is
        ``f = max(0, offset + k δ)``; 0 for the others. It is in ``static_trial``.
    inertia_trial : ndarray, shape (n_w,)
        The static wheel loads per unit longitudinal acceleration [N/(m/s²)] with the static
        contact state: the load transfer of the d'Alembert load ``−M r_x a`` reacted at the
        thrust point (rear wheels gain, front wheels lose).
    static_acceleration : float
        The constant acceleration [m/s²] whose d'Alembert load is in ``static_trial``
        (``vehicle_modal(acceleration=...)``).
    """

    scenario: ContactScenario
    wheels: tuple
    omega: np.ndarray
    frequency_hz: np.ndarray
    zeta: np.ndarray
    damping: np.ndarray
    diagonal: bool
    wheel_shapes: np.ndarray
    sensor_shapes: np.ndarray
    sensor_residual: np.ndarray
    wheel_residual: np.ndarray
    relative_damping: np.ndarray
    sensors: tuple
    normal: np.ndarray
    stiffness: np.ndarray
    dashpot: np.ndarray
    static_trial: np.ndarray
    static_active: np.ndarray
    wheel_x: np.ndarray
    rails: tuple
    mass: float
    method: str = "springs"
    mass_ratio: float | None = None
    large_mass: np.ndarray | None = None
    large_mode: np.ndarray | None = None
    initial_map: np.ndarray | None = None
    static_stiffness: np.ndarray | None = None
    compression_only: np.ndarray | None = None
    offset: np.ndarray | None = None
    inertia_trial: np.ndarray | None = None
    static_acceleration: float = 0.0

    def __post_init__(self):
        n_w = self.normal.size
        if self.compression_only is None:
            object.__setattr__(
                self, "compression_only", np.full(n_w, bool(self.scenario.unilateral))
            )
        for name in ("offset", "inertia_trial"):
            if getattr(self, name) is None:
                object.__setattr__(self, name, np.zeros(n_w))

    @property
    def n_modes(self) -> int:
        return self.omega.size

    @property
    def large(self) -> bool:
        """Rigid contact by the large-mass method (``method == "large_mass"``)."""
        return self.method == "large_mass"

    @property
    def static_load(self) -> np.ndarray:
        """Static wheel loads (compressive positive) [N], shape (n_w,)."""
        return np.where(self.static_active, self.static_trial, 0.0)

    @property
    def unilateral(self) -> bool:
        """Whether any contact is compression-only (the contact state is then solved for)."""
        return bool(np.any(self.compression_only))


def _body_load(system, acceleration, gravity=GRAVITY):
    """The static body load of gravity and the d'Alembert load of a longitudinal acceleration
    ``a``, ``−M (g r_z + a r_x)`` (full dof vector; the thrust point's held ux reacts it)."""
    rigid = np.zeros(system.n_dof)
    rigid[UZ::DOFS_PER_NODE] = gravity
    rigid[UX::DOFS_PER_NODE] = float(acceleration)
    return -(system.mass @ rigid)


@dataclass(frozen=True, eq=False)
class LauncherModal:
    """The launcher in modal coordinates.

    Attributes
    ----------
    body : BodyModel
    omega, frequency_hz, zeta : ndarray, shape (m,)
    shapes : ndarray, shape (n_dof, m)
        Mass-normalised mode shapes (full dof numbering).
    """

    body: BodyModel
    omega: np.ndarray
    frequency_hz: np.ndarray
    zeta: np.ndarray
    shapes: np.ndarray

    @property
    def n_modes(self) -> int:
        return self.omega.size


def launcher_modal(body: BodyModel, *, n_modes=None, max_frequency_hz=None) -> LauncherModal:
    """Modes of the launcher (``body.restrained()``) with its modal damping ratio.

    Default: every mode below 200 Hz, at most 40.
    """
    if not body.rails:
        raise ConfigError(f"{body.name}: has no rails; expected a launcher model")
    if n_modes is None and max_frequency_hz is None:
        n_modes, max_frequency_hz = 40, 200.0
    basis = body.modes(n_modes=n_modes, max_frequency_hz=max_frequency_hz)
    return LauncherModal(
        body=body,
        omega=np.array(basis.omega),
        frequency_hz=np.array(basis.frequency_hz),
        zeta=np.full(basis.n_modes, body.damping_ratio),
        shapes=np.array(basis.shapes),
    )
