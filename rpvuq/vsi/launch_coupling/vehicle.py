r"""The vehicle model on its wheel contacts: :func:`vehicle_modal`, contact springs (the default).

The rigid contact by the large-mass method is in :mod:`rpvuq.vsi.launch_coupling.large_mass`;
the rail motion ``r, ṙ, r̈`` at the wheels in :mod:`rpvuq.vsi.launch_coupling.problem`.

Contact (spring formulation, the default)
-----------------------------------------
Every carrying wheel's contact dof ``u_w`` (global dof ``Wheel.dof``) is tied to the rail surface by
a contact spring ``k_c`` and dashpot ``c_c``. ``Wheel.normal = n_w = ±1`` is the sense in which
the rail pushes the wheel in compression, so the compression is ``δ_w = n_w (r_w − u_w)`` and the
contact force (compressive positive) is

    f_w = k_c δ_w + c_c n_w (ṙ_w − u̇_w),

acting on the vehicle as ``+n_w f_w`` along the wheel's direction and on the rail as
``−n_w f_w`` (body.py). ``u`` is measured from the unloaded geometry in which every wheel touches
its rail. Because ``n_w² = 1``, the force on the vehicle is ``k_c (r_w − u_w) + c_c (ṙ_w − u̇_w)``:
a spring and dashpot from the wheel dof to a moving ground.

Vehicle model. The springs to ground are put into the structure
(``BodyModel.on_rails(wheels, stiffness=k_c)``), whose lowest modes ``Φ`` (``ΦᵀMΦ = I``,
frequencies ``Ω``) with 4 % modal damping are the vehicle basis; the contact dashpots add
``c_c Φ_Wᵀ Φ_W`` (``Φ_W`` the rows of ``Φ`` at the contact dofs) to the modal damping matrix, which
is then no longer diagonal. Gravity: the static state ``u_s`` under the vehicle's weight on the
rigid, even rails is solved once on the full finite-element model (exact, no modal truncation),
giving the static wheel loads ``f_s = −n_w k_c u_s,w``; the modal coordinates ``q_v`` describe the
dynamic part ``u − u_s``. The rails drive the vehicle through the contact springs with the
modal-force weights ``e = k_c r + c_c ṙ`` (one per wheel).

Three refinements keep the truncated modal model faithful with stiff contacts (each measured in
the tests; without them the wheel loads of a 6-mode model were ten times too large, and a single
sprung mass over a bump carried a spurious ~15 % "skyhook" force):

- static correction (mode-acceleration method): the wheel dofs move by
  ``u_W = Φ_W q_v + H_W (e − c_c Φ_W q̇_v)`` — the truncated modes' static response to the
  contact force the modal model applies beyond the basis' springs, ``Φ_Wᵀ (e − c_c Φ_W q̇_v)``
  (the dashpot's reaction to the retained modes' wheel velocity included; its reaction to the
  residual velocity ``H_W ė`` is left out here and in the modal force alike, so that the loads
  balance the modal momentum: adding it to the dashpot alone puts the balance 18 % out) —
  and the sensors get ``H_s ë`` on their accelerations, with the residual flexibilities
  ``H = [K⁻¹] − Φ Ω⁻² Φ_Wᵀ`` of the truncated modes from the full FE model;
- modal damping relative to the rails: the 4 % modal damping acts on the motion relative to the
  quasi-static response to the rail motion (the relative-motion formulation of support
  excitation), ``2ζω (q̇ − Ω⁻² Φ_Wᵀ ė)``, so the modal force is ``Φ_Wᵀ e + Λ Φ_Wᵀ ė`` with
  ``Λ = diag(2ζ/ω)``; damping of the absolute velocity would drag a vehicle that simply follows a
  moving rail;
- the reaction of that damping reaches the rails through the contacts (its static contact
  reactions ``Gᵀ F_d``, ``Gᵀ M Φ = K_c Φ_W Ω⁻²``): ``f −= n ∘ (W q̇_v − B ė)`` with
  ``W = K_c Φ_W Λ`` and ``B = W Ω⁻² Φ_Wᵀ``, so that the wheel loads balance the vehicle's
  momentum. With bilateral contacts

    q̈_v + D_v q̇_v + Ω² q_v = Φ_Wᵀ e + Λ Φ_Wᵀ ė,        e = k_c r + c_c ṙ,
    f = f_s + n ∘ [k_c (r − Φ_W q_v − H_W (e − c_c Φ_W q̇_v)) + c_c (ṙ − Φ_W q̇_v) − (W q̇_v − B ė)].

(Measured on the toy bodies with ``c_c = 2e3``: the wheel loads balance the modal momentum rate
to 4.7e-4 on rigid rails and 9.4e-4 with the launcher, as without dashpots; with ``H_W e`` in
the static correction they were 1.8 % and 7.6 % out.)

Unilateral contacts (scenario ``unilateral``): the basis carries springs at all wheels; a wheel
is active when its trial force ``f_s* + n ∘ [...]`` is positive (``f_s* = −n k_c u_s`` evaluated
for the static active set, negative for a wheel that hangs clear), and the modal force gets, per
wheel, the difference between the true contact force and what the basis' spring and dashpot to
ground already apply, ``g_w = n_w f_w + k_c u_w + c_c u̇_w``, less its static value:

    e_w = α_w (n_w f*_w + k_c r_w + c_c ṙ_w) + (1 − α_w)(k_c u_d,w + c_c u̇_d,w) − α_s,w n_w f*_w,

with ``α_w ∈ {0, 1}`` the current and ``α_s,w`` the static contact state (bilateral: α ≡ 1 and
``e = k_c r + c_c ṙ``). The contact state is found per time step by an active-set iteration
(trial forces with the current set, switch, repeat until the set repeats; a penalty method whose
penalty is the physical contact stiffness).

Compression-only wheels in general (``VehicleModal.compression_only``): every wheel of
``unilateral`` and, under an up-stop law (:class:`rpvuq.vsi.scenarios.UpstopLaw`), the
scenario's up-stop wheels; the others stay bilateral (``α ≡ 1``). A compression-only wheel's law
is ``f = max(0, o + k δ)`` with the offset ``o = P − k_u c`` (preload, clearance; 0 for the
zero-clearance unilateral wheels) and the up-stop's own stiffness ``k_u`` in its basis spring.
The offset is a constant force ``n o`` on the wheel dof while it is in contact: the static FE
solve carries it at the statically active wheels and ``f_s* = −n k u_s + o``; with ``f_s*`` in
place of ``−n k u_s`` every formula above holds unchanged (the dynamic part is linear about the
static state, and a wheel switches where its trial force crosses zero).

Quasi-static load transfer of a time-varying launch acceleration: ``inertia_trial`` holds the
static wheel loads per unit acceleration, ``f_a = −n k u_a`` with ``K u_a = −M r_x`` (full FE
model, the static contact state, the thrust point's held ux reacting it). A launch problem built
with ``inertia=True`` (:func:`rpvuq.vsi.launch_coupling.launch_problem`) puts
``f_s*(t) = f_s* + f_a (a(t) − a_s)`` in place of ``f_s*`` at every sample (``a_s`` the
acceleration already in the static state): the static state follows the acceleration, so the
wheel loads, the launcher's moving loads and the contact states carry the transfer, and the
accelerations exclude it (the inertia of the quasi-static motion, ``−M u_a ä``, is the initial
transient's part, not the rails').
"""

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from rpvuq.constants import CONTACT_METHODS
from rpvuq.errors import ConfigError, ConvergenceError
from rpvuq.fe.assembly import assemble
from rpvuq.fe.dofs import UZ
from rpvuq.fe.structure import GROUND
from rpvuq.models.body import SENSORS, BodyModel
from rpvuq.vsi.launch_coupling.large_mass import large_mass_vehicle
from rpvuq.vsi.launch_coupling.modal import (
    _MAX_ACTIVE_SET,
    _STATIC_SHIFT,
    VehicleModal,
    _body_load,
)
from rpvuq.vsi.scenarios import UpstopLaw, is_upstop, scenario

__all__ = ["CONTACT_METHODS", "vehicle_modal"]


def vehicle_modal(
    body: BodyModel,
    contact="running_only",
    *,
    stiffness: float | None = None,
    dashpot: float = 0.0,
    n_modes: int | None = None,
    max_frequency_hz: float | None = None,
    sensors=SENSORS,
    method: str = "springs",
    mass_ratio: float | None = None,
    acceleration: float = 0.0,
    upstop: UpstopLaw | None = None,
) -> VehicleModal:
    """Modal model of the vehicle on its contacts (module docstring).

    Parameters
    ----------
    body : BodyModel
        The RPV+shuttle (with wheels, sensor points and the thrust-point restraint).
    contact : str, sequence of str or ContactScenario
        The contact scenario (:func:`rpvuq.vsi.scenarios.scenario`).
    stiffness : float, optional
        springs: contact spring per wheel ``k_c`` [N/m], > 0 (default 5e7). Not accepted with
        ``method="large_mass"`` (rigid contact).
    dashpot : float
        springs: contact dashpot per wheel ``c_c`` [N s/m], >= 0; must be 0 with
        ``method="large_mass"``.
    n_modes, max_frequency_hz : optional
        Modes kept (:meth:`BodyModel.modes`); default all below 500 Hz, at most 60. With
        ``method="large_mass"`` ``n_modes`` counts the modes besides the one per carrying wheel
        that the large masses add.
    sensors : sequence of str
        Points whose z acceleration is the response.
    method : {"springs", "large_mass"}
        Contact springs ``k_c`` (and dashpots), or rigid bilateral contact by the large-mass
        method (:mod:`rpvuq.vsi.launch_coupling.large_mass`; not for the unilateral scenario).
    mass_ratio : float, optional
        large_mass only: ``m_L`` per contact dof over the vehicle's total mass, in
        :data:`MASS_RATIO_RANGE` (default :data:`DEFAULT_MASS_RATIO`).
    acceleration : float
        A constant longitudinal acceleration ``a`` [m/s²] of the launch (default 0): its
        d'Alembert load ``−a M r_x``, reacted at the thrust point's held ux below the centre of
        gravity, joins gravity in the static state (static wheel loads and contact state), so
        that the load transfer from the front to the rear wheels is in every wheel load. Only
        for a constant ``a`` (the constant-acceleration profile from t = 0): a time-varying
        part is the quasi-static transfer of ``launch_problem(..., inertia=True)``.
    upstop : UpstopLaw, optional
        springs only: the law of the scenario's up-stop wheels (clearance, preload, stiffness;
        :func:`rpvuq.vsi.scenarios.upstop_law`): they become compression-only contacts whatever
        the scenario. None (default): they follow the scenario.

    Returns
    -------
    VehicleModal

    Raises
    ------
    ConfigError
        A value out of range, or an argument the chosen ``method`` does not use.
    """
    if method not in CONTACT_METHODS:
        raise ConfigError(
            f"contact method = {method!r} is not accepted: expected one of {CONTACT_METHODS}"
        )
    if method == "large_mass":
        if stiffness is not None:
            raise ConfigError(
                f"contact stiffness = {stiffness!r} is not accepted with method = 'large_mass' "
                "(a rigid contact): leave it out"
            )
        if upstop is not None:
            raise ConfigError(
                f"upstop = {upstop!r} is not accepted with method = 'large_mass' (a rigid "
                "bilateral contact): leave it out or use method = 'springs'"
            )
        return large_mass_vehicle(
            body, contact, dashpot, n_modes, max_frequency_hz, sensors, mass_ratio, acceleration
        )
    if mass_ratio is not None:
        raise ConfigError(
            f"contact mass_ratio = {mass_ratio!r} is not accepted with method = 'springs': "
            "it is a parameter of method = 'large_mass'"
        )
    if upstop is not None and not isinstance(upstop, UpstopLaw):
        raise ConfigError(
            f"upstop = {upstop!r} is not accepted: expected None or an UpstopLaw (upstop_law)"
        )
    return _spring_vehicle(
        body, contact, stiffness, dashpot, n_modes, max_frequency_hz, sensors, acceleration, upstop
    )


def _spring_vehicle(
    body, contact, stiffness, dashpot, n_modes, max_frequency_hz, sensors, acceleration, upstop
) -> VehicleModal:
    """The vehicle on contact springs ``k_c`` and dashpots ``c_c`` (module docstring); the
    arguments are those of :func:`vehicle_modal`."""
    sc = scenario(contact)
    k = 5.0e7 if stiffness is None else float(stiffness)
    c = float(dashpot)
    if not (np.isfinite(k) and k > 0):
        raise ConfigError(f"contact stiffness = {stiffness!r} is not accepted: expected > 0 N/m")
    if not (np.isfinite(c) and c >= 0):
        raise ConfigError(f"contact damping = {dashpot!r} is not accepted: expected >= 0 N s/m")
    missing = [w for w in sc.wheels if w not in {x.name for x in body.wheels}]
    if missing:
        raise ConfigError(f"{body.name}: has no wheels {missing} (scenario {sc.name!r})")
    if n_modes is None and max_frequency_hz is None:
        n_modes, max_frequency_hz = 60, 500.0
    up = np.array([upstop is not None and is_upstop(w) for w in sc.wheels], bool)
    k_u = k if upstop is None or upstop.stiffness is None else float(upstop.stiffness)
    k_w = np.where(up, k_u, k)
    compression_only = up | sc.unilateral
    offset = np.where(up, 0.0 if upstop is None else upstop.offset(k_u), 0.0)
    structure = _on_springs(body, sc.wheels, k_w)
    basis = body.modes(structure, n_modes=n_modes, max_frequency_hz=max_frequency_hz)
    chosen = [body.wheel(w) for w in sc.wheels]
    dofs = np.array([w.dof for w in chosen])
    phi_w = np.array(basis.shapes[dofs])
    sensor_dofs = np.array([body.point_dof(s, UZ) for s in sensors], dtype=int)
    omega = np.array(basis.omega)
    zeta = np.full(omega.size, body.damping_ratio)
    damping = np.diag(2.0 * zeta * omega) + c * phi_w.T @ phi_w
    a_x = float(acceleration)
    if not np.isfinite(a_x):
        raise ConfigError(f"acceleration = {acceleration!r} is not accepted: expected a number")
    trial, active, inertia = _static_state(body, sc.wheels, k_w, compression_only, offset, a_x)
    sensor_shapes = np.array(basis.shapes[sensor_dofs])
    residual, wheel_residual = _residual_flexibility(
        structure, dofs, sensor_dofs, sensor_shapes, phi_w, omega
    )
    return VehicleModal(
        scenario=sc,
        wheels=tuple(sc.wheels),
        omega=omega,
        frequency_hz=np.array(basis.frequency_hz),
        zeta=zeta,
        damping=damping,
        diagonal=c == 0.0,
        wheel_shapes=phi_w,
        sensor_shapes=sensor_shapes,
        sensor_residual=residual,
        wheel_residual=wheel_residual,
        relative_damping=np.where(omega > 0, 2.0 * zeta / np.where(omega > 0, omega, 1.0), 0.0),
        sensors=tuple(sensors),
        normal=np.array([w.normal for w in chosen]),
        stiffness=k_w,
        dashpot=np.full(dofs.size, c),
        static_trial=trial,
        static_active=active,
        wheel_x=np.array([w.x for w in chosen]),
        rails=tuple(w.rail for w in chosen),
        mass=body.total_mass(),
        compression_only=compression_only,
        offset=offset,
        inertia_trial=inertia,
        static_acceleration=a_x,
    )


def _on_springs(body, wheels, stiffness):
    """The vehicle on a contact spring per wheel (``stiffness`` (n_w,) [N/m]) to rigid rails."""
    if stiffness.size == 0 or np.all(stiffness == stiffness[0]):
        return body.on_rails(wheels, stiffness=float(stiffness[0]) if stiffness.size else None)
    chosen = [body.wheel(w) for w in wheels]
    nodes = np.array([w.node for w in chosen])
    dirs = np.array([w.direction for w in chosen])
    return body.restrained().with_springs(nodes, np.full(nodes.size, GROUND), dirs, stiffness)


def _static_state(body, wheels, stiffness, compression_only, offset, acceleration=0.0):
    """Static contact forces under gravity (and the longitudinal inertia of ``acceleration``)
    on rigid, even rails (full FE model), with the contact state of the compression-only
    wheels; and the static wheel loads per unit acceleration with that state.

    Returns
    -------
    trial : ndarray, shape (n_w,)
        ``f_s* = −n k u_s + o`` [N] (negative: a compression-only wheel clear of its rail).
    active : ndarray of bool, shape (n_w,)
    inertia : ndarray, shape (n_w,)
        ``−n k u_a`` at the active wheels [N/(m/s²)], 0 at the others.
    """
    active = np.ones(len(wheels), bool)
    chosen = [body.wheel(w) for w in wheels]
    dofs = np.array([w.dof for w in chosen])
    normal = np.array([w.normal for w in chosen])
    for _ in range(_MAX_ACTIVE_SET):
        on = np.flatnonzero(active)
        system = assemble(_on_springs(body, [wheels[i] for i in on], stiffness[on]))
        k_r, m_r, _ = system.reduced()
        force = _body_load(system, acceleration)
        force[dofs[on]] += normal[on] * offset[on]  # the offsets act while in contact
        unit = _body_load(system, 1.0, gravity=0.0)
        t = system.transform
        lu = spla.splu(sp.csc_matrix(k_r + _STATIC_SHIFT * m_r))
        u = t @ lu.solve(t.T @ np.stack([force, unit], 1))
        trial = -normal * stiffness * u[dofs, 0] + offset
        new = np.where(compression_only, trial > 0.0, True)
        if np.array_equal(new, active):
            return trial, active, np.where(active, -normal * stiffness * u[dofs, 1], 0.0)
        active = new
    raise ConvergenceError("static contact state of the compression-only wheels did not settle")


def _residual_flexibility(structure, wheel_dofs, sensor_dofs, sensor_shapes, phi_w, omega):
    system = assemble(structure)
    k_r, m_r, _ = system.reduced()
    t = system.transform
    lu = spla.splu(sp.csc_matrix(k_r + _STATIC_SHIFT * m_r))
    unit = np.zeros((system.n_dof, wheel_dofs.size))
    unit[wheel_dofs, np.arange(wheel_dofs.size)] = 1.0
    static = t @ lu.solve(np.asarray(t.T @ unit))
    inv = np.where(omega > 0, 1.0 / np.where(omega > 0, omega, 1.0) ** 2, 0.0)
    h_s = np.asarray(static[sensor_dofs]) - sensor_shapes @ (inv[:, None] * phi_w.T)
    h_w = np.asarray(static[wheel_dofs]) - phi_w @ (inv[:, None] * phi_w.T)
    return h_s, 0.5 * (h_w + h_w.T)
