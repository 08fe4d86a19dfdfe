r"""Contact by the large-mass method (``vehicle_modal(..., method="large_mass")``).

The source study's way of driving the vehicle by 12 different support accelerations (Géradin &
Rixen; :mod:`rpvuq.dynamics.support` does the same for a fixed structure): every carrying wheel's
contact dof is released and carries a large mass ``m_L = mass_ratio × m_vehicle`` (default 1e6),
and the force ``m_L r̈_w`` is applied there. Against that inertia the vehicle's reaction is
negligible, so the wheel dof follows the rail's acceleration ``r̈`` (all four launcher terms
of :mod:`rpvuq.vsi.launch_coupling.problem`): a rigid, bilateral contact with no contact
stiffness. The basis is the lowest modes
``Φ`` of ``(K, M + M_L)`` of the restrained vehicle (``Φᵀ (M + M_L) Φ = I``): the ``n_modes``
asked for plus one per carrying wheel, which the large masses add — rigid-body modes where the
wheels carry the vehicle rigidly (bounce, pitch, roll on the running wheels) and very slow modes
``ω_L ≈ ω/√mass_ratio`` where they deform it (the shuttle's twist over four wheels). A mode whose
kinetic energy is mostly (> 1/2) in the large masses gets no modal damping (``large_mode``); the
others, to O(1/mass_ratio) the modes of the vehicle held at its wheels, get 4 %: their
coordinates measure the motion relative to the rails' quasi-static shape, so this damping does
not drag a vehicle that follows its rails. With ``e = m_L r̈`` and the wheel load the force the
large mass passes to the vehicle (compressive positive, as with springs):

    q̈_v + D_v q̇_v + Ω² q_v = Φ_Wᵀ e,        f = f_s + n ∘ m_L (r̈ − Φ_W q̈_v),

the launcher loaded by ``−n ∘ f`` as before. ``f_s`` are the static reactions with the wheel
dofs held (full FE model, exact for hyperstatic wheel sets). Loads and sensor accelerations come
from modal accelerations, to which a truncated mode far above the excitation adds only
O((Ω/ω_j)²): no residual-flexibility correction is made (``sensor_residual``, ``wheel_residual``
and ``relative_damping`` are zero), and the wheel inertia is the wheel's, not lost with truncated
contact modes as in the spring formulation. Initial state: at rest, quasi-static on the rails at
t = 0, ``q_v = P r(0)``, ``q̇_v = P ṙ(0)`` with ``P = Φᵀ (M + M_L) G`` (``G`` the FE static
shapes of unit wheel displacements); its wheel forces are ``n ∘ S r`` with
``S = M_L Φ_W Ω² P``, the vehicle's stiffness at its wheels in the modal model (checked against
the FE condensed stiffness ``[K G]_W`` to 1 %, which fails when ``ω_L²`` falls below the modal
analysis' rigid-body bound, 1e-15 max K_ii/M_ii: for the bundled RPV+shuttle at 1e8, hence
:data:`MASS_RATIO_RANGE` [1e3, 1e7]); the launcher in static equilibrium under them,
``(Ω_L² + Ψᵀ S Ψ) q_L = −Ψᵀ (n ∘ f_s + S R)``. The wheel loads at t = 0 carry the inertia of the
rail acceleration that starts then (``a(0) R'``).

The wheel loads depend on ``r̈`` and so, through ``Ψ q̈_L``, on the wheel loads at the same
instant (an added-mass path: the vehicle's inertia at its wheels against the launcher's modal
masses there). The monolithic exact solve takes it per step: both FOH steps are affine in the
new loads, ``q̈_v = Z e + z_0`` and ``r̈ = c − T f``, so
``(I + E T) f = f_s − n ∘ m_L Φ_W z_0 + E c`` with ``E = diag(n m_L)(I − Φ_W Z diag(m_L))``.
The iteration feeds the launcher pass's ``r̈`` to the vehicle, so its map carries that
instantaneous gain as well (measured, 20 ms windows to 1e-5: IQN-ILS 10 and 15 passes per window
on the toy bodies' running and all-wheel sets, against 9 and 11 with springs; constant
relaxation 30 and 42; Aitken stalls on the toy all-wheel set; the reference launch, to 1e-4: 7,
as with springs). Errors: O(1/mass_ratio) — measured on the toy bodies, sensor accelerations
0.32/mass_ratio and wheel loads about 100/mass_ratio, the latter a drift of the twist pattern of
the wheel loads that grows with time (the momentum the vehicle exchanges with the large masses,
as in :mod:`rpvuq.dynamics.support`). Not available: the unilateral scenario (a wheel leaving
its rail would need its large mass removed: another basis per contact state) and
``method="newmark"``.
"""

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from rpvuq.constants import DEFAULT_MASS_RATIO, MASS_RATIO_RANGE
from rpvuq.errors import ConfigError
from rpvuq.fe.assembly import assemble
from rpvuq.fe.dofs import UZ
from rpvuq.fe.modal import modal_analysis
from rpvuq.vsi.launch_coupling.modal import _STATIC_SHIFT, GRAVITY, VehicleModal, _body_load
from rpvuq.vsi.scenarios import scenario

__all__ = ["DEFAULT_MASS_RATIO", "MASS_RATIO_RANGE", "large_mass_vehicle"]


def large_mass_vehicle(
    body, contact, dashpot, n_modes, max_frequency_hz, sensors, mass_ratio, acceleration=0.0
) -> VehicleModal:
    """The vehicle with its carrying wheels' contact dofs released and a large mass ``m_L`` on
    each (module docstring). The arguments are those of
    :func:`~rpvuq.vsi.launch_coupling.vehicle.vehicle_modal`, which calls this for
    ``method="large_mass"``.

    Raises
    ------
    ConfigError
        ``mass_ratio`` outside :data:`MASS_RATIO_RANGE` (or too large for ``body``: the modal
        stiffness at the wheels off the FE one by more than 1 %), the unilateral scenario, a
        nonzero ``dashpot``, a wheel the body lacks or a wheel dof that is not independent.
    """
    sc = scenario(contact)
    ratio = _check_mass_ratio(mass_ratio)
    if sc.unilateral:
        raise ConfigError(
            "contact method = 'large_mass' is not accepted for the unilateral scenario: the "
            "large masses impose the rail motion (bilateral); use method = 'springs'"
        )
    if not (np.isfinite(float(dashpot)) and float(dashpot) == 0.0):
        raise ConfigError(
            f"contact damping = {dashpot!r} is not accepted with method = 'large_mass': "
            "expected 0 (a rigid contact has no dashpot)"
        )
    missing = [w for w in sc.wheels if w not in {x.name for x in body.wheels}]
    if missing:
        raise ConfigError(f"{body.name}: has no wheels {missing} (scenario {sc.name!r})")
    if n_modes is None and max_frequency_hz is None:
        n_modes, max_frequency_hz = 60, 500.0
    chosen = [body.wheel(w) for w in sc.wheels]
    dofs = np.array([w.dof for w in chosen])
    normal = np.array([w.normal for w in chosen])
    n_w = dofs.size
    total = body.total_mass()
    m_l = np.full(n_w, ratio * total)
    system = assemble(body.restrained())
    column = {int(d): i for i, d in enumerate(system.free_dofs)}
    if any(int(d) not in column for d in dofs):
        raise ConfigError(
            f"{body.name}: a carrying wheel's contact dof is constrained or a dependent dof of "
            "a rigid link; method = 'large_mass' needs independent wheel dofs"
        )
    basis, mass = _large_mass_basis(system, dofs, m_l, n_modes, max_frequency_hz)
    shapes = np.array(basis.shapes)
    omega = np.array(basis.omega)
    phi_w = shapes[dofs]
    sensor_dofs = np.array([body.point_dof(s, UZ) for s in sensors], dtype=int)
    # kinetic-energy share of the large masses (Φᵀ(M + M_L)Φ = I): those modes are undamped
    large_share = (m_l[:, None] * phi_w**2).sum(0)
    large_mode = large_share > 0.5
    zeta = np.where(large_mode, 0.0, body.damping_ratio)
    g, condensed, reaction, inertia = _held_wheel_statics(system, dofs, column, acceleration)
    initial_map = shapes.T @ (mass @ g)
    static_stiffness = (m_l[:, None] * phi_w) @ ((omega**2)[:, None] * initial_map)
    _check_modal_stiffness(body, ratio, static_stiffness, condensed, total)
    z = np.zeros(n_w)
    return VehicleModal(
        scenario=sc,
        wheels=tuple(sc.wheels),
        omega=omega,
        frequency_hz=np.array(basis.frequency_hz),
        zeta=zeta,
        damping=np.diag(2.0 * zeta * omega),
        diagonal=True,
        wheel_shapes=phi_w,
        sensor_shapes=shapes[sensor_dofs],
        sensor_residual=np.zeros((sensor_dofs.size, n_w)),
        wheel_residual=np.zeros((n_w, n_w)),
        relative_damping=np.zeros(omega.size),
        sensors=tuple(sensors),
        normal=normal,
        stiffness=z.copy(),
        dashpot=z.copy(),
        static_trial=normal * reaction,
        static_active=np.ones(n_w, bool),
        wheel_x=np.array([w.x for w in chosen]),
        rails=tuple(w.rail for w in chosen),
        mass=total,
        method="large_mass",
        mass_ratio=ratio,
        large_mass=m_l,
        large_mode=large_mode,
        initial_map=initial_map,
        static_stiffness=0.5 * (static_stiffness + static_stiffness.T),
        inertia_trial=normal * inertia,
        static_acceleration=float(acceleration),
    )


def _check_mass_ratio(mass_ratio) -> float:
    """``mass_ratio`` (None: :data:`DEFAULT_MASS_RATIO`) as a float in :data:`MASS_RATIO_RANGE`."""
    ratio = DEFAULT_MASS_RATIO if mass_ratio is None else mass_ratio
    lo, hi = MASS_RATIO_RANGE
    if (
        isinstance(ratio, bool)
        or not isinstance(ratio, int | float | np.integer | np.floating)
        or not (np.isfinite(ratio) and lo <= ratio <= hi)
    ):
        raise ConfigError(
            f"contact mass_ratio = {mass_ratio!r} is not accepted: expected a number in "
            f"[{lo:g}, {hi:g}] (m_L per wheel over the vehicle mass)"
        )
    return float(ratio)


def _large_mass_basis(system, dofs, m_l, n_modes, max_frequency_hz):
    """The lowest modes of ``(K, M + M_L)`` of the restrained vehicle (``n_modes`` plus one per
    carrying wheel) and the mass matrix ``M + M_L`` (sparse, full dof numbering)."""
    added = sp.csr_matrix((m_l, (dofs, dofs)), shape=system.mass.shape)
    mass = (system.mass + added).tocsr()
    if n_modes is not None:
        n_modes = min(int(n_modes) + dofs.size, system.transform.shape[1])
    basis = modal_analysis(
        system.stiffness,
        mass,
        n_modes=n_modes,
        max_frequency_hz=max_frequency_hz,
        transform=system.transform,
        nodes=system.nodes,
        rigid_tolerance_hz=0.0,
    )
    return basis, mass


def _held_wheel_statics(system, dofs, column, acceleration):
    """Full FE statics on the reduced dofs with the wheel dofs held (gravity and the longitudinal
    inertia of ``acceleration``) or moved (unit displacements).

    Returns
    -------
    g : ndarray, shape (n_dof, n_w)
        Static shapes of unit wheel displacements.
    condensed : ndarray, shape (n_w, n_w)
        The vehicle's stiffness at its wheels, ``[K G]_W`` [N/m].
    reaction : ndarray, shape (n_w,)
        The rails' static forces on the vehicle at the wheel dofs [N] (along the dof; times
        ``Wheel.normal`` the compressive-positive static loads).
    inertia : ndarray, shape (n_w,)
        The same per unit longitudinal acceleration, gravity off [N/(m/s²)].
    """
    n_w = dofs.size
    t = system.transform
    k_r, m_r, _ = system.reduced()
    wc = np.array([column[int(d)] for d in dofs])
    rest = np.setdiff1d(np.arange(k_r.shape[0]), wc)
    k_s = sp.csc_matrix(k_r + _STATIC_SHIFT * m_r)
    k_rr = k_s[rest][:, rest].tocsc()
    k_rw = np.asarray(k_s[rest][:, wc].todense())
    lu = spla.splu(k_rr)
    g_r = np.zeros((k_r.shape[0], n_w))
    g_r[wc, np.arange(n_w)] = 1.0
    g_r[rest] = -lu.solve(k_rw)
    g = np.asarray(t @ g_r)  # (n_dof, n_w): static shapes of unit wheel displacements
    condensed = np.asarray(k_s[wc] @ g_r)  # (n_w, n_w) the vehicle's stiffness at its wheels
    loads = np.asarray(
        t.T @ np.stack([_body_load(system, acceleration), _body_load(system, 1.0, 0.0)], 1)
    )
    u_r = np.zeros((k_r.shape[0], 2))
    u_r[rest] = lu.solve(loads[rest])
    # the rails' static forces on the vehicle at the wheel dofs; compressive positive along n
    reaction = np.asarray(k_s[wc] @ u_r) - loads[wc]
    return g, condensed, reaction[:, 0], reaction[:, 1]


def _check_modal_stiffness(body, ratio, static_stiffness, condensed, total):
    """Refuse a mass ratio whose modal stiffness at the wheels ``S`` is off the FE condensed
    stiffness by more than 1 % (the slow large-mass modes below the rigid-body bound)."""
    scale = float(np.linalg.norm(condensed))
    error = float(np.linalg.norm(static_stiffness - condensed))
    if error > 1e-2 * scale + 1e-6 * GRAVITY * total:
        raise ConfigError(
            f"contact mass_ratio = {ratio:g} is too large for {body.name}: the slow large-mass "
            "modes fall below the rigid-body bound of the modal analysis (the modal stiffness "
            f"at the wheels is off the FE one by {error / max(scale, 1e-300):.1e}); expected a "
            "smaller mass_ratio"
        )
