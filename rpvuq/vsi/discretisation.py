"""The beam in generalised coordinates, as seen from the moving contact points.

A moving-load solver needs four things from the beam: its mass, damping and stiffness in some
generalised coordinates d_g (n,), the map from d_g to the full FE dofs (n_dof,), and, at any contact
point x, the rows N(x), N_x(x), N_xx(x) that give the running-surface deflection w(x) = N d_g (z up)
and its slope and curvature. :class:`BeamDiscretisation` holds them for the two discretisations of
``solver.method``:

- ``"modal"`` (:func:`modal_discretisation`): the lowest ``modes`` mass-normalised modes,
  full dofs u = Φ q, so M = I, K = diag(ω²), C = diag(2ζω) with one modal damping ratio ζ.
- ``"newmark"`` (:func:`finite_element_discretisation`): every independent FE dof, u = T u_free
  (T the constraint transformation), sparse Tᵀ M T, Tᵀ K T and a Rayleigh damping matrix
  C = α M + β K (plus the model's discrete dashpots) that gives the damping ratio ζ at the first
  two natural frequencies.

The shape-function values come from :meth:`rpvuq.fe.shape.BeamLine.evaluate` (cubic Hermite,
coefficients on the global dofs, zero off the beam); this module only multiplies them by the basis.
"""

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from rpvuq.dynamics.direct import integrate_direct
from rpvuq.dynamics.modal import integrate_modal
from rpvuq.errors import ConfigError
from rpvuq.fe.modal import (
    modal_analysis_of,
    modal_damping,
    rayleigh_coefficients,
    rayleigh_damping,
)
from rpvuq.fe.planar_beam import PlanarBeam, planar_beam_modes

__all__ = [
    "METHODS",
    "BeamDiscretisation",
    "ContactRows",
    "beam_under_moving_loads",
    "finite_element_discretisation",
    "free_end_crossing_weights",
    "modal_discretisation",
]

METHODS = ("modal", "newmark")


@dataclass(frozen=True)
class ContactRows:
    """Shape rows at p contact points in generalised coordinates.

    Attributes
    ----------
    N, N_x, N_xx : ndarray, shape (p, n)
        w(x_i) = N[i] @ d_g [m per unit d_g], slope N_x [1/m], curvature N_xx [1/m²].
    on_line : ndarray of bool, shape (p,)
        Whether each point lies on the beam (rows are zero otherwise).
    """

    N: np.ndarray
    N_x: np.ndarray
    N_xx: np.ndarray
    on_line: np.ndarray


@dataclass(frozen=True, eq=False)
class BeamDiscretisation:
    """A beam model in generalised coordinates d_g (n,); full dofs u = basis @ d_g.

    Attributes
    ----------
    method : str
        ``"modal"`` or ``"newmark"``.
    mass, damping, stiffness : ndarray (modal) or scipy.sparse.csr_matrix (newmark), (n, n)
        Generalised matrices (modal: I, diag(2ζω) [1/s], diag(ω²) [1/s²]; newmark: [kg], [N s/m],
        [N/m] and their rotational counterparts).
    basis : ndarray, shape (n_dof, n)
        Φ (mass-normalised modes, [1/sqrt(kg)]) or the dense constraint transformation T [1].
    line : rpvuq.fe.shape.BeamLine
        The running surface (beam axis) with its displacement and rotation dofs.
    midspan : ndarray, shape (n,)
        Row giving the mid-span vertical deflection [m], z up.
    omega, zeta : ndarray, shape (n,), or None
        Modal circular frequencies [rad/s] and damping ratios (modal only).
    """

    method: str
    mass: object
    damping: object
    stiffness: object
    basis: np.ndarray
    line: object
    midspan: np.ndarray
    omega: np.ndarray | None = None
    zeta: np.ndarray | None = None

    @property
    def n(self) -> int:
        """Number of generalised coordinates."""
        return self.basis.shape[1]

    @property
    def is_sparse(self) -> bool:
        return sp.issparse(self.stiffness)

    @cached_property
    def free_ends(self) -> np.ndarray:
        """Whether the beam's ends (x = first, last node) are free, i.e. the deflection row N
        is not zero there: shape (2,) of bool (computed once)."""
        # at the first and last node the Hermite deflection row is 1 on the node's w dof and 0
        # elsewhere, so N(end) is the basis row of that dof
        disp = self.line.displacement_dofs
        return self.basis.take([disp[0], disp[-1]], axis=0).any(axis=1)

    def rows(self, x) -> ContactRows:
        """Shape rows at contact points ``x`` (p,) [m]; see :class:`ContactRows`."""
        shape = self.line.evaluate(np.atleast_1d(np.asarray(x, float)))
        return self.rows_of(shape.dofs, shape.N, shape.N_x, shape.N_xx, shape.on_line)

    def rows_of(self, dofs, N, N_x, N_xx, on_line) -> ContactRows:
        """Shape rows from line coefficients already evaluated (:class:`rpvuq.fe.shape.LineShape`
        fields, each (p, 4), on_line (p,))."""
        return ContactRows(
            N=self._combine(dofs, N),
            N_x=self._combine(dofs, N_x),
            N_xx=self._combine(dofs, N_xx),
            on_line=np.asarray(on_line, bool),
        )

    def _combine(self, dofs, coefficients):
        """Σ_k coefficients[:, k] basis[dofs[:, k]]: (p, n) from (p, 4) dofs and coefficients,
        one (p, n) temporary at a time."""
        out = coefficients[:, :1] * self.basis.take(dofs[:, 0], axis=0)
        for k in range(1, dofs.shape[1]):
            out += coefficients[:, k : k + 1] * self.basis.take(dofs[:, k], axis=0)
        return out

    def surface(self, x, coords, velocities, accelerations, speed, acceleration):
        """Beam deflection at moving contact points and its total time derivatives.

        With Y(x, t) = N(x) d_g(t) and x = x_i(t):

            Y,   DY/Dt = Y_t + ẋ Y_x,   D²Y/Dt² = Y_tt + 2 ẋ Y_xt + ẋ² Y_xx + ẍ Y_x.

        Parameters
        ----------
        x : array_like, shape (n_v, nt)
            Contact-point positions [m].
        coords, velocities, accelerations : array_like, shape (n, nt)
            d_g, ḋ_g, d̈_g.
        speed, acceleration : array_like, shape (nt,)
            ẋ [m/s] and ẍ [m/s²] (common to all contact points).

        Returns
        -------
        Y, DY, D2Y : ndarray, shape (n_v, nt)
            [m], [m/s], [m/s²], z up; zero for points off the beam.
        """
        x = np.asarray(x, float)
        n_v, nt = x.shape
        rows = self.rows(x.ravel())
        # rows in generalised coordinates at every (vehicle, time) point: (n_v, nt, n)
        n_, nx, nxx = (r.reshape(n_v, nt, self.n) for r in (rows.N, rows.N_x, rows.N_xx))
        d, dd, ddd = (np.asarray(g, float) for g in (coords, velocities, accelerations))
        v = np.broadcast_to(np.asarray(speed, float), (nt,))
        a = np.broadcast_to(np.asarray(acceleration, float), (nt,))

        def at(row, gen):  # row (n_v, nt, n) applied to gen (n, nt) column by column
            return np.einsum("vtn,nt->vt", row, gen)

        y = at(n_, d)
        slope, slope_rate, curvature = at(nx, d), at(nx, dd), at(nxx, d)
        dy = at(n_, dd) + v * slope
        d2y = at(n_, ddd) + 2.0 * v * slope_rate + v * v * curvature + a * slope
        return y, dy, d2y

    def moving_load(self, x, force):
        """Generalised load of downward point forces at moving points, −Σ_i N(x_i(t))ᵀ P_i(t).

        Parameters
        ----------
        x : array_like, shape (n_v, nt)
            Positions [m].
        force : array_like, shape (n_v, nt)
            Forces [N], compressive (downward on the beam) positive.

        Returns
        -------
        ndarray, shape (n, nt)
            Generalised force (modal: per unit modal mass [N/sqrt(kg)]; newmark: [N], [N m]).
        """
        x = np.asarray(x, float)
        n_v, nt = x.shape
        dofs, n_rows = self.line.deflection_rows(x.ravel())
        force = np.asarray(force, float)
        # Σ_i N(x_i)ᵀ P_i with the force folded into the line coefficients first: (p, 4) work
        # before the (n, p) contraction with the gathered basis rows (p, 4, n), written
        # straight into the (n, p) layout of the result (C-contiguous along time)
        coefficients = n_rows.reshape(n_v, nt, 4) * force[..., None]
        if coefficients.shape != (n_v, nt, 4):
            raise ConfigError(f"force has shape {force.shape}: expected to broadcast to {x.shape}")
        coefficients = -coefficients.reshape(-1, 4)
        # (take along axis 0 is several times cheaper than fancy indexing with a 2-D index)
        gathered = self.basis.take(dofs.ravel(), axis=0).reshape(*dofs.shape, self.n)
        rows = np.einsum("pk,pkn->np", coefficients, gathered)
        if n_v == 1:
            return rows
        return rows.reshape(self.n, n_v, nt).sum(axis=1)

    def static(self, load):
        """Static generalised displacement K⁻¹ f for a load f (n,) or (n, k)."""
        load = np.asarray(load, float)
        if not load.any():
            return np.zeros_like(load)
        if self.is_sparse:
            return spla.spsolve(self.stiffness.tocsc(), load)
        if self.omega is not None:
            if self.omega.min() <= 0.0:
                raise ConfigError(
                    "the beam has rigid-body modes: a static initial state under the vehicles at "
                    "t = 0 does not exist; accepted are supported beams"
                )
            return load / self.omega**2 if load.ndim == 1 else load / self.omega[:, None] ** 2
        return np.linalg.solve(self.stiffness, load)


def _check_model(model):
    for name in ("system", "line", "midspan_dof"):
        if not hasattr(model, name):
            raise ConfigError(
                f"model = {type(model).__name__}: expected a BeamModel from "
                f"rpvuq.models.beams.beam_model (no attribute {name!r})"
            )


def _check_ratio(damping_ratio):
    zeta = float(damping_ratio)
    if not (0.0 <= zeta < 1.0):
        raise ConfigError(f"damping_ratio = {damping_ratio!r} is not accepted: expected [0, 1)")
    return zeta


def _diagonals(*values):
    """Dense diagonal matrices of equal-length vectors ``values`` (each (m,)): views of one
    zeroed (k, m, m) array with the diagonals set in one assignment (``np.diag`` k times
    costs several times more for a few modes)."""
    m = values[0].size
    out = np.zeros((len(values), m, m))
    out.reshape(len(values), m * m)[:, :: m + 1] = values
    return tuple(out)


def modal_discretisation(model, modes: int, damping_ratio: float) -> BeamDiscretisation:
    """The beam in its lowest ``modes`` mass-normalised modes with modal damping.

    Parameters
    ----------
    model : rpvuq.models.beams.BeamModel or rpvuq.fe.planar_beam.PlanarBeam
        The 3D frame model (modes by :func:`rpvuq.fe.modal.modal_analysis_of`) or the same beam
        as dense planar matrices (modes by :func:`rpvuq.fe.planar_beam.planar_beam_modes`, the
        fast route for beams of a few dozen elements); both give the same modes to round-off.
    modes : int
        Number of modes kept, ≥ 1 and ≤ the free dofs of the model.
    damping_ratio : float
        Modal damping ratio ζ of every mode, in [0, 1).
    """
    planar = isinstance(model, PlanarBeam)
    if not planar:
        _check_model(model)
    zeta = _check_ratio(damping_ratio)
    n_free = model.n_free if planar else model.system.n_free
    if (
        isinstance(modes, bool)
        or not isinstance(modes, int | np.integer)
        or not 1 <= modes <= n_free
    ):
        raise ConfigError(
            f"modes = {modes!r} is not accepted: expected an integer in [1, {n_free}]"
        )
    if planar:
        omega, shapes = planar_beam_modes(model, int(modes))
        rigid = omega == 0.0
        zetas = np.full(omega.size, zeta)
    else:
        basis = modal_analysis_of(model.system, n_modes=int(modes))
        rigid = basis.is_rigid
        omega = np.asarray(basis.omega, float)
        zetas = np.asarray(modal_damping(basis, zeta), float)
        shapes = np.asarray(basis.shapes, float)
    if model.supports != "free" and rigid.any():
        # A supported beam has no rigid-body mode: a mode classed as one is an elastic mode below
        # the rigid-body tolerance of the eigensolver, and integrating it as a free rigid body
        # would give wrong numbers silently.
        raise ConfigError(
            f"beam: the {model.supports} beam (length = {model.length:g} m, flexural_rigidity = "
            f"{model.flexural_rigidity:g} N m², mass_per_length = {model.mass_per_length:g} kg/m) "
            "has an elastic mode below the rigid-body tolerance of the modal analysis (1 mHz); "
            "accepted: beams whose first natural frequency is above 1 mHz"
        )
    mass, damping, stiffness = _diagonals(np.ones(omega.size), 2.0 * zetas * omega, omega**2)
    return BeamDiscretisation(
        method="modal",
        mass=mass,
        damping=damping,
        stiffness=stiffness,
        basis=shapes,
        line=model.line,
        midspan=shapes[model.midspan_dof].copy(),
        omega=omega,
        zeta=zetas,
    )


def finite_element_discretisation(model, damping_ratio: float) -> BeamDiscretisation:
    """The full FE beam on its independent dofs with Rayleigh damping.

    C = C_dashpots + α M + β K with (α, β) from
    :func:`rpvuq.fe.modal.rayleigh_coefficients` so that the first two natural frequencies have
    damping ratio ``damping_ratio`` (modes in between slightly less, higher modes more).

    Parameters
    ----------
    model : rpvuq.models.beams.BeamModel
    damping_ratio : float
        In [0, 1).
    """
    _check_model(model)
    zeta = _check_ratio(damping_ratio)
    system = model.system
    stiffness, mass, damping = system.reduced()
    if zeta > 0.0:
        if system.n_free < 2:
            raise ConfigError("Rayleigh damping needs a beam model with at least two free dofs")
        f = np.asarray(modal_analysis_of(system, n_modes=2).frequency_hz, float)
        alpha, beta = rayleigh_coefficients(f[0], f[1], zeta, zeta)
        damping = (damping + rayleigh_damping(mass, stiffness, alpha, beta)).tocsr()
    transform = np.asarray(system.transform.toarray(), float)
    return BeamDiscretisation(
        method="newmark",
        mass=mass.tocsr(),
        damping=damping.tocsr(),
        stiffness=stiffness.tocsr(),
        basis=transform,
        line=model.line,
        midspan=transform[model.midspan_dof].copy(),
    )


def free_end_crossing_weights(disc, x):
    """Sample weights that keep the impulse of a force crossing a free beam end.

    The integrators take the load as linear between grid times, so sample k carries the impulse
    f_k dt/2 of each step next to it (trapezoidal rule). A force that leaves the beam at a free
    end (where the deflection row N is not zero) inside the step [t_k, t_{k+1}] drops to zero
    there; the linear model spreads the drop over the whole step, which adds a spurious impulse
    of up to f dt / 2 and leaves the response after the exit only first-order accurate in dt.
    The weights make each on-beam sample next to a free-end crossing carry the impulse of its
    neighbouring steps exactly for a load that is constant there: a step wholly on the beam
    contributes 1/2, a step that crosses a free end contributes θ (the fraction of that step
    spent on the beam, from linear interpolation of x), and the weight is the sum over the
    sample's steps divided by half their number (one step at the first and the last sample). An
    interior exit gets 1/2 + θ, an exit from the first sample 2θ, a sample alone on the beam
    θ_in + θ_out; entries are the mirror image. This restores second order in the displacements
    and velocities after the crossing; accelerations right after it converge at first order,
    because the timing of the drop inside the step still excites the high modes (0.7 % of the
    peak tip acceleration at dt = 0.4 ms for a cantilever, 0.1 % at 0.1 ms). At a supported end
    N = 0 and the weights stay 1.

    Parameters
    ----------
    disc : BeamDiscretisation
    x : ndarray, shape (n_v, nt)
        Load positions [m] at the grid times.

    Returns
    -------
    ndarray, shape (n_v, nt)
        Weights [1] to multiply the forces by (1 except next to free-end crossings).
    """
    x = np.asarray(x, float)
    weights = np.ones_like(x)
    if x.shape[-1] < 2:
        return weights
    free = disc.free_ends  # (2,): left end, right end
    if not free.any():
        return weights
    ends = np.asarray(disc.line.coordinates, float)[[0, -1]]
    on = (x >= ends[0]) & (x <= ends[1])
    left, right = on[:, :-1], on[:, 1:]  # the two samples of every step, (n_v, nt - 1)
    # on-beam fraction of each step that crosses an end (exit: left on; entry: right on)
    a, b = x[:, :-1], x[:, 1:]
    beyond_right = np.where(left, b, a) > ends[1]  # which end the crossing step passes
    boundary = np.where(beyond_right, ends[1], ends[0])
    with np.errstate(divide="ignore", invalid="ignore"):
        theta = np.where(left, boundary - a, b - boundary) / (b - a)
    crossing = (left != right) & free[beyond_right.astype(int)]
    # contribution of each step to the weight of its left and right sample
    share = np.where(crossing, theta, 0.5)
    to_left = np.where(left, share, 0.0)
    to_right = np.where(right, share, 0.0)
    touched = np.zeros_like(on)
    touched[:, :-1] |= crossing
    touched[:, 1:] |= crossing
    total = np.zeros_like(x)
    total[:, :-1] += to_left
    total[:, 1:] += to_right
    n_steps = np.full(x.shape[-1], 2.0)
    n_steps[[0, -1]] = 1.0
    weights = np.where(touched & on, total / (n_steps / 2.0), 1.0)
    return weights


def beam_under_moving_loads(disc, x, force, time_step, d0, *, method="newmark"):
    """Beam response to prescribed moving point forces, starting at rest in the state d0.

    Forces crossing a free beam end are weighted by :func:`free_end_crossing_weights`, so that
    the response after the crossing stays second-order accurate in the time step; the weights
    shape the propagated state only, and the accelerations returned at the weighted samples are
    those of the true (unweighted) load, d̈_k + M⁻¹ (f_k − f_k^weighted).

    Parameters
    ----------
    disc : BeamDiscretisation
    x : ndarray, shape (n_v, nt)
        Load positions [m].
    force : ndarray, shape (n_v, nt)
        Forces [N], compressive (downward) positive.
    time_step : float
        [s].
    d0 : ndarray, shape (n,), or "static"
        Initial generalised coordinates (zero velocity); ``"static"``: the static deflection
        ``K⁻¹ f(0)`` under the forces at t = 0.
    method : {"newmark", "hht"}
        Direct integrator for a ``"newmark"`` (FE) discretisation, passed to
        :func:`rpvuq.dynamics.direct.integrate_direct`; a modal discretisation is integrated
        exactly (:func:`rpvuq.dynamics.modal.integrate_modal`) whatever ``method`` says.

    Returns
    -------
    d, d_dot, d_ddot : ndarray, shape (n, nt)
    """
    # no free end (a supported beam): every weight is 1, nothing to weigh or to add back
    weights = None
    if disc.free_ends.any():
        weights = free_end_crossing_weights(disc, x)
        force = np.broadcast_to(np.asarray(force, float), np.shape(x))
    load = disc.moving_load(x, force if weights is None else force * weights)
    if isinstance(d0, str) and d0 == "static":
        # the static state under the (true) forces at t = 0: the first load sample when its
        # weights are 1 (no free-end crossing next to it)
        first = (
            load[:, 0]
            if weights is None or (weights[:, 0] == 1.0).all()
            else disc.moving_load(x[:, :1], force[:, :1])[:, 0]
        )
        d0 = disc.static(first)
    nt = load.shape[-1]
    if disc.method == "modal":
        hist = integrate_modal(disc.omega, disc.zeta, load, time_step, q0=d0, qd0=np.zeros_like(d0))
        d, dd, ddd = hist.q, hist.qd, hist.qdd
    else:
        hist = integrate_direct(
            disc.mass,
            disc.damping,
            disc.stiffness,
            load,
            time_step,
            nt - 1,
            u0=d0,
            v0=np.zeros_like(d0),
            method=method,
        )
        d, dd, ddd = (np.asarray(h) for h in (hist.u, hist.v, hist.a))
    cols = () if weights is None else np.flatnonzero(np.any(weights != 1.0, axis=0))
    if len(cols):
        missing = disc.moving_load(x[:, cols], (force * (1.0 - weights))[:, cols])  # (n, k)
        if disc.method == "modal":
            ddd[:, cols] += missing
        else:
            ddd[:, cols] += np.atleast_2d(
                spla.spsolve(sp.csc_matrix(disc.mass), missing).reshape(disc.n, -1)
            )
    return d, dd, ddd
