"""Exact integration of uncoupled modal equations under a piecewise-linear load.

Each mode obeys

    q̈ + 2 ζ ω q̇ + ω² q = f(t),

with ``f`` the modal force per unit modal mass [N/kg for mass-normalised shapes]. Over one step
``t_k → t_k + Δt`` the load is taken as the straight line through the samples ``f_k`` and
``f_{k+1}``. The state ``x = (q, q̇)`` then advances by the exact discrete-time state transition

    x_{k+1} = A x_k + B_hold f_k + B_ramp (f_{k+1} - f_k),

where ``A = exp(F Δt)`` with ``F = [[0, 1], [-ω², -2ζω]]`` and ``B_hold``, ``B_ramp`` are the
exact one-step responses from rest to a unit load held constant and to a unit ramp. The scheme
has no period error and no stability limit: the samples equal the analytic solution for any
``Δt`` (also ``Δt`` longer than the period) up to round-off. The acceleration follows from the
equation of motion at the samples, ``q̈_k = f_k - 2ζω q̇_k - ω² q_k``, which is exact because the
load is continuous.

Coefficients. With the nondimensional step ``w = ω Δt`` and the scaled state
``y = (q, Δt q̇, Δt² f_k, Δt² (f_{k+1} - f_k))`` the step is ``y(1) = exp(N) y(0)`` with a
4 × 4 matrix ``N`` that depends only on ``w`` and ``ζ``. For ``w < 1`` (including the rigid-body
case ``ω = 0``, where ``N`` is nilpotent) ``exp(N)`` is summed as its Taylor series, which has no
cancellation there; for ``w ≥ 1`` the closed form of the damped oscillator is used, written with
``sin(w_d)/w_d`` so that it stays exact as ``ζ → 1``, and the load columns follow from the
identities ``P₁ = F̃⁻¹ (Ã - I) e₂`` and ``P₂ = F̃⁻¹ (P₁ - e₂)`` (``F̃ = F Δt``, ``Ã = exp(F̃)`` in
the scaled state), whose cancellation is bounded for ``w ≥ 1``. Both branches agree to about
1e-15 relative at the switch.

Kernels. The recursion runs along the contiguous time axis of each (sample, mode) lane. With
numba installed, a compiled kernel runs four lanes at a time, their states in registers (four
independent dependency chains per step), groups of lanes in parallel from about a million
lane-steps (on the calling thread below, where a parallel launch would cost more than the work);
the coefficients are computed in compiled code too. Each lane is read and written once, in order
(one pass over memory). For the displacement alone, whose scalar kernel is bound by its
arithmetic rather than by memory, groups of 8 lanes run in SIMD registers instead
(:mod:`rpvuq.dynamics.modal_lanes`), with the same roundings: the samples are identical. Without
numba, a pure-numpy blocked form is used: the response inside
blocks of ``L`` steps is a lower-triangular Toeplitz product (one matrix multiplication per block
row, done by BLAS) plus the free response from the block's initial state, and only the block
boundary states are propagated sequentially (``x_{(b+1)L} = A^L x̃_b + …``). Both give the same
samples to round-off; ``backend`` picks one explicitly (the tests compare them).
"""

import math
from dataclasses import dataclass

import numpy as np

from rpvuq.errors import ConfigError

__all__ = [
    "BACKENDS",
    "OUTPUTS",
    "ModalHistory",
    "StepCoefficients",
    "integrate_modal",
    "numba_available",
    "step_coefficients",
]

#: The response histories ``integrate_modal`` can return.
OUTPUTS = ("q", "qd", "qdd")
#: Accepted values of ``integrate_modal(..., backend=)``.
BACKENDS = ("auto", "numba", "numpy")

_SERIES_LIMIT = 1.0  # nondimensional step w = ω Δt below which exp(N) is summed as a series
_SERIES_TERMS = 40  # ‖N‖ ≤ 4 for w < 1, so 4⁴⁰/40! ≈ 1e-24: far below round-off
_SERIES_POWERS = 64  # powers A^0 … A^63 by doubling (the first _SERIES_TERMS are used)
#: 1 / (j + k)! for k = 0, 1, 2 (rows) and j < _SERIES_TERMS (columns)
_INVERSE_FACTORIALS = np.array(
    [[1.0 / math.factorial(j + k) for j in range(_SERIES_TERMS)] for k in range(3)]
)
_BLOCK = 64  # steps per block in the numpy kernel
_PARALLEL_FROM = 1 << 20  # lane-steps from which the numba kernel runs lanes in parallel
_PARALLEL_CHUNK = 16  # groups of four lanes per chunk of the parallel kernel's schedule
_CHUNK_ELEMENTS = 2_000_000  # lane-chunk size of the numpy kernel (about 16 MB per buffer)


@dataclass(frozen=True)
class ModalHistory:
    """Modal response histories.

    Attributes
    ----------
    q : ndarray, shape (..., m, nt), or None
        Modal displacement [m √kg for mass-normalised shapes; in general, the unit of the modal
        force times s²]. ``None`` if it was not requested.
    qd : ndarray, shape (..., m, nt), or None
        Modal velocity [unit of q per s]. ``None`` if it was not requested.
    qdd : ndarray, shape (..., m, nt), or None
        Modal acceleration [unit of q per s²], from the equation of motion at the samples.
        ``None`` if it was not requested.
    """

    q: np.ndarray | None
    qd: np.ndarray | None
    qdd: np.ndarray | None


@dataclass(frozen=True)
class StepCoefficients:
    """Exact one-step recursion of the modal equations, per mode.

    With the load split into its value at the step's start and its change over the step,

        q_{k+1} = a11 q_k + a12 q̇_k + b_hold f_k + b_ramp (f_{k+1} - f_k),
        q̇_{k+1} = a21 q_k + a22 q̇_k + c_hold f_k + c_ramp (f_{k+1} - f_k).

    This split keeps the response to a slowly varying load free of the cancellation that the
    equivalent form ``b0 f_k + b1 f_{k+1}`` (``b0 = b_hold - b_ramp``, ``b1 = b_ramp``) has
    when ω Δt is large. Every attribute has shape (m,).

    Attributes
    ----------
    a11, a12, a21, a22 : ndarray
        State transition ``exp(F Δt)`` [1, s, 1/s, 1].
    b_hold, b_ramp : ndarray
        Displacement after one step from rest under a unit load held constant, and under a load
        rising linearly from 0 to 1 [s²].
    c_hold, c_ramp : ndarray
        The same for the velocity [s].
    """

    a11: np.ndarray
    a12: np.ndarray
    a21: np.ndarray
    a22: np.ndarray
    b_hold: np.ndarray
    b_ramp: np.ndarray
    c_hold: np.ndarray
    c_ramp: np.ndarray

    @property
    def b0(self) -> np.ndarray:
        """Weight of ``f_k`` on ``q_{k+1}`` [s²], shape (m,)."""
        return self.b_hold - self.b_ramp

    @property
    def b1(self) -> np.ndarray:
        """Weight of ``f_{k+1}`` on ``q_{k+1}`` [s²], shape (m,)."""
        return self.b_ramp

    @property
    def c0(self) -> np.ndarray:
        """Weight of ``f_k`` on ``q̇_{k+1}`` [s], shape (m,)."""
        return self.c_hold - self.c_ramp

    @property
    def c1(self) -> np.ndarray:
        """Weight of ``f_{k+1}`` on ``q̇_{k+1}`` [s], shape (m,)."""
        return self.c_ramp

    def as_array(self) -> np.ndarray:
        """Rows ``(a11, a12, b_hold, b_ramp, a21, a22, c_hold, c_ramp)``, shape (8, m)."""
        return np.stack(
            [
                self.a11,
                self.a12,
                self.b_hold,
                self.b_ramp,
                self.a21,
                self.a22,
                self.c_hold,
                self.c_ramp,
            ]
        )

    def transition(self) -> np.ndarray:
        """State transition matrices ``A``, shape (m, 2, 2)."""
        return np.stack(
            [np.stack([self.a11, self.a12], -1), np.stack([self.a21, self.a22], -1)], -2
        )


def numba_available() -> bool:
    """Whether numba can be imported (and the compiled kernel is used by ``backend="auto"``)."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def _check_modes(omega, zeta) -> tuple[np.ndarray, np.ndarray]:
    omega = np.asarray(omega, dtype=float)
    if omega.ndim != 1:
        raise ConfigError(f"omega must be a 1-D array (m,) in rad/s, got shape {omega.shape}")
    # min/max: one pass each, NaN fails both comparisons (cheaper than isfinite + any on the
    # few modes of a small problem, where the checks are most of the call)
    if omega.size and not (omega.min() >= 0.0 and omega.max() < math.inf):
        bad = omega[~(np.isfinite(omega) & (omega >= 0.0))][0]
        raise ConfigError(f"omega must be finite and >= 0 rad/s, got {bad!r}")
    zeta_arr = np.asarray(zeta, dtype=float)
    if zeta_arr.ndim > 1 or (zeta_arr.ndim == 1 and zeta_arr.shape != omega.shape):
        raise ConfigError(
            f"zeta must be a scalar or shaped like omega {omega.shape}, got shape {zeta_arr.shape}"
        )
    zeta_arr = (
        np.full(omega.shape, float(zeta_arr)) if zeta_arr.ndim == 0 else zeta_arr.astype(float)
    )
    if zeta_arr.size and not (zeta_arr.min() >= 0.0 and zeta_arr.max() < 1.0):
        ok = np.isfinite(zeta_arr) & (zeta_arr >= 0.0) & (zeta_arr < 1.0)
        raise ConfigError(f"zeta must lie in [0, 1), got {zeta_arr[~ok][0]!r}")
    return omega, zeta_arr


def _check_dt(dt) -> float:
    try:
        dt = float(dt)
    except (TypeError, ValueError):
        raise ConfigError(f"dt must be a positive number of seconds, got {dt!r}") from None
    if not (math.isfinite(dt) and dt > 0.0):
        raise ConfigError(f"dt must be a positive finite number of seconds, got {dt!r}")
    return dt


def _series_exponential(w: np.ndarray, zeta: np.ndarray) -> np.ndarray:
    """Top two rows of exp(N) for the scaled 4 × 4 step matrix, by its Taylor series.

    N is block upper-triangular, [[A, E], [0, J]] with the oscillator A = [[0, 1], [-w², -2ζw]],
    E = e₂e₁ᵀ (the held load drives the velocity) and the nilpotent J = e₁e₂ᵀ (the ramp feeds
    the held load), so the top two rows of exp(N) are [φ₀(A), φ₁(A) e₂, φ₂(A) e₂] with
    φ_k(A) = Σ_j A^j / (j + k)!. The powers A^j, j < ``_SERIES_TERMS``, are formed by doubling
    (A^(n..2n-1) = A^(0..n-1) A^n, one batched product per doubling) and the three sums are one
    contraction with the table of 1 / (j + k)!: a fixed dozen array operations whatever the
    number of terms, instead of one 4 × 4 product per term.
    """
    m = w.size
    a = np.zeros((m, 2, 2))
    a[:, 0, 1] = 1.0
    a[:, 1, 0] = -(w**2)
    a[:, 1, 1] = -2.0 * zeta * w
    powers = np.empty((m, _SERIES_POWERS, 2, 2))
    powers[:, 0] = np.eye(2)
    powers[:, 1] = a
    n, top = 2, a @ a  # top = A^n
    while n < _SERIES_POWERS:
        powers[:, n : 2 * n] = powers[:, :n] @ top[:, None]
        n *= 2
        if n < _SERIES_POWERS:
            top = top @ top
    phi = np.einsum("kj,mjab->kmab", _INVERSE_FACTORIALS, powers[:, :_SERIES_TERMS])
    out = np.empty((m, 2, 4))
    out[:, :, :2] = phi[0]
    out[:, :, 2] = phi[1][:, :, 1]
    out[:, :, 3] = phi[2][:, :, 1]
    return out


def _closed_form_exponential(w: np.ndarray, zeta: np.ndarray) -> np.ndarray:
    """Top two rows of exp(N) from the closed-form damped-oscillator solution (w ≥ 1)."""
    wd = w * np.sqrt(1.0 - zeta**2)
    decay = np.exp(-zeta * w)
    cos = np.cos(wd)
    sinc = np.sinc(wd / np.pi)  # sin(wd)/wd, exact as wd → 0
    a00 = decay * (cos + zeta * w * sinc)
    a01 = decay * sinc
    a10 = -(w**2) * decay * sinc
    a11 = decay * (cos - zeta * w * sinc)
    # P1 = F̃⁻¹ (Ã - I) e₂ and P2 = F̃⁻¹ (P1 - e₂), F̃⁻¹ = [[-2ζw, -1], [w², 0]] / w²
    p1_0 = (-2.0 * zeta * w * a01 - (a11 - 1.0)) / w**2
    p1_1 = a01
    p2_0 = (-2.0 * zeta * w * p1_0 - (p1_1 - 1.0)) / w**2
    p2_1 = p1_0
    rows = [np.stack([a00, a01, p1_0, p2_0], -1), np.stack([a10, a11, p1_1, p2_1], -1)]
    return np.stack(rows, -2)


def step_coefficients(omega, zeta, dt) -> StepCoefficients:
    """Exact one-step recursion coefficients of ``q̈ + 2ζω q̇ + ω² q = f`` for linear ``f``.

    Parameters
    ----------
    omega : array_like, shape (m,)
        Natural circular frequencies [rad/s], ``>= 0`` (0 for rigid-body modes).
    zeta : float or array_like, shape (m,)
        Damping ratios in [0, 1).
    dt : float
        Time step [s], ``> 0``.

    Returns
    -------
    StepCoefficients
        The recursion, each coefficient shaped (m,).
    """
    omega, zeta = _check_modes(omega, zeta)
    return _step_coefficients(omega, zeta, _check_dt(dt))


def _step_coefficients(omega, zeta, dt) -> StepCoefficients:
    """:func:`step_coefficients` on checked arguments (numpy)."""
    w = omega * dt
    e = np.empty((w.size, 2, 4))
    small = w < _SERIES_LIMIT
    if np.any(small):
        e[small] = _series_exponential(w[small], zeta[small])
    if np.any(~small):
        e[~small] = _closed_form_exponential(w[~small], zeta[~small])
    return StepCoefficients(
        a11=e[:, 0, 0].copy(),
        a12=dt * e[:, 0, 1],
        a21=e[:, 1, 0] / dt,
        a22=e[:, 1, 1].copy(),
        b_hold=dt * dt * e[:, 0, 2],
        b_ramp=dt * dt * e[:, 0, 3],
        c_hold=dt * e[:, 1, 2],
        c_ramp=dt * e[:, 1, 3],
    )


def _check_initial(value, name: str, shape: tuple[int, ...]) -> np.ndarray:
    if value is None:
        return np.zeros(shape)
    arr = np.asarray(value, dtype=float)
    if arr.shape == shape:  # the common case: a writable C-contiguous copy, no broadcast view
        arr = np.array(arr, dtype=float, order="C")
        if arr.size and not np.isfinite(arr).all():
            raise ConfigError(f"{name} must be finite, got a non-finite entry")
        return arr
    try:
        arr = np.broadcast_to(arr, shape)
    except ValueError:
        raise ConfigError(
            f"{name} must broadcast to force.shape[:-1] = {shape}, got shape {arr.shape}"
        ) from None
    if arr.size and not np.isfinite(arr).all():
        raise ConfigError(f"{name} must be finite, got a non-finite entry")
    return np.array(arr, dtype=float, order="C")  # writable copy: one numba signature


def integrate_modal(
    omega,
    zeta,
    force,
    dt,
    q0=None,
    qd0=None,
    *,
    outputs=OUTPUTS,
    backend: str = "auto",
) -> ModalHistory:
    """Integrate uncoupled modal equations exactly for a piecewise-linear load.

    Solves ``q̈ + 2ζω q̇ + ω² q = f(t)`` for every mode and every sample of a batch, with ``f``
    linear between its samples. The samples of the result equal the analytic solution for any
    ``dt`` (no period error, no stability limit) up to round-off.

    Parameters
    ----------
    omega : array_like, shape (m,)
        Natural circular frequencies [rad/s], ``>= 0``; ``0`` marks a rigid-body mode, which is
        integrated as the exact double integral of the load.
    zeta : float or array_like, shape (m,)
        Modal damping ratios in [0, 1).
    force : array_like, shape (..., m, nt)
        Modal force per unit modal mass at the times ``k dt``, ``k = 0 … nt-1`` [N/kg for
        mass-normalised shapes]. Leading axes are a batch (samples first). Converted to
        C-contiguous float64 (a copy only if it is not already). Not scanned for NaN: a NaN in
        the load propagates into the response of its lane.
    dt : float
        Time step [s], ``> 0``.
    q0, qd0 : array_like, broadcastable to (..., m), optional
        Initial modal displacement and velocity (default zero).
    outputs : sequence of {"q", "qd", "qdd"}, optional
        Which histories to return; the others are ``None`` and cost no memory. ``qdd`` is always
        computed from the equation of motion, whether or not ``qd`` is returned.
    backend : {"auto", "numba", "numpy"}, optional
        ``"numba"``: compiled lane-parallel kernel (needs numba). ``"numpy"``: blocked pure-numpy
        kernel. ``"auto"`` (default): numba when it is installed.

    Returns
    -------
    ModalHistory
        ``q``, ``qd``, ``qdd`` shaped like ``force`` (``None`` where not requested).

    Raises
    ------
    ConfigError
        For a bad argument (named in the message with the accepted range).
    """
    omega, zeta = _check_modes(omega, zeta)
    dt = _check_dt(dt)
    force = np.asarray(force)
    if force.dtype.kind not in "biuf":
        raise ConfigError(f"force must be a real array, got dtype {force.dtype}")
    if force.ndim < 2 or force.shape[-2] != omega.size or force.shape[-1] < 1:
        raise ConfigError(
            f"force must be shaped (..., m, nt) with m = {omega.size} modes and nt >= 1, "
            f"got shape {force.shape}"
        )
    force = np.ascontiguousarray(force, dtype=float)
    q0 = _check_initial(q0, "q0", force.shape[:-1])
    qd0 = _check_initial(qd0, "qd0", force.shape[:-1])
    if isinstance(outputs, str):
        outputs = (outputs,)
    wanted = tuple(outputs)
    if not wanted or any(name not in OUTPUTS for name in wanted):
        raise ConfigError(f"outputs must be a non-empty subset of {OUTPUTS}, got {outputs!r}")
    if backend not in BACKENDS:
        raise ConfigError(f"backend must be one of {BACKENDS}, got {backend!r}")
    if backend == "numba" and not numba_available():
        raise ConfigError("backend='numba' needs numba installed; use 'numpy' or 'auto'")
    use_numba = backend == "numba" or (backend == "auto" and numba_available())

    # the numba backend computes the coefficients in its compiled code (the same formulas,
    # per mode: microseconds instead of a dozen numpy calls per branch)
    coef = (
        _numba_coefficients(omega, zeta, dt) if use_numba else _step_coefficients(omega, zeta, dt)
    )
    shape = force.shape
    m, nt = shape[-2], shape[-1]
    n_batch = math.prod(shape[:-2])
    out = {name: (np.empty(shape) if name in wanted else None) for name in OUTPUTS}

    def lanes(arr):
        return None if arr is None else arr.reshape(n_batch, m, nt)

    run = _run_numba if use_numba else _run_numpy
    run(
        force.reshape(n_batch, m, nt),
        coef,
        2.0 * zeta * omega,
        omega**2,
        q0.reshape(n_batch, m),
        qd0.reshape(n_batch, m),
        lanes(out["q"]),
        lanes(out["qd"]),
        lanes(out["qdd"]),
    )
    return ModalHistory(q=out["q"], qd=out["qd"], qdd=out["qdd"])


# --------------------------------------------------------------------------------------------
# numba kernel: one pass along each contiguous (sample, mode) lane, lanes in parallel


_NUMBA_KERNELS = {}


def _numba_kernel(parallel: bool):
    """The compiled kernel, lanes in parallel (``parallel``) or on the calling thread; built
    once per variant (numba imported here, lazily; the variant is part of the closure, hence of
    numba's cache key)."""
    if parallel not in _NUMBA_KERNELS:
        from numba import njit, prange

        # (numba's cache of this kernel watches this file only: after editing fma in
        # modal_lanes, clear rpvuq/dynamics/__pycache__/modal.*.nb[ic])
        from rpvuq.dynamics.modal_lanes import fma

        tasks = prange if parallel else range

        @njit(parallel=parallel, cache=True, fastmath={"contract"})
        def kernel(force, coef, damp, stiff, q0, qd0, q, qd, qdd, want_q, want_qd, want_qdd):
            # The step's two fused multiply-adds are spelled out (fma: one rounding each), as
            # in the vector kernel of q alone (rpvuq.dynamics.modal_lanes), so that both give
            # the same samples whatever the compiler would fuse; fastmath "contract" (no
            # reassociation, no finite-math assumptions) fuses the rest (q̈).
            # Four lanes per task, each lane's state, load sample and coefficients in local
            # scalars (registers): four independent dependency chains per step, interleaved
            # by the compiler, with no load or store on a chain. Every lane still reads and
            # writes its own contiguous rows once, in time order. A last group short of four
            # lanes repeats its last lane (the same values written to the same row).
            n_lanes, nt = force.shape
            m = coef.shape[1]
            top_q, top_qd, top_qdd = q.shape[0] - 1, qd.shape[0] - 1, qdd.shape[0] - 1
            for g in tasks((n_lanes + 3) // 4):
                i0 = 4 * g
                i1 = min(i0 + 1, n_lanes - 1)
                i2 = min(i0 + 2, n_lanes - 1)
                i3 = min(i0 + 3, n_lanes - 1)
                j0, j1, j2, j3 = i0 % m, i1 % m, i2 % m, i3 % m
                # per lane: a11, a12, b_hold, b_ramp, a21, a22, c_hold, c_ramp, 2ζω, ω²
                a11_0, a12_0, bh_0, br_0 = coef[0, j0], coef[1, j0], coef[2, j0], coef[3, j0]
                a21_0, a22_0, ch_0, cr_0 = coef[4, j0], coef[5, j0], coef[6, j0], coef[7, j0]
                a11_1, a12_1, bh_1, br_1 = coef[0, j1], coef[1, j1], coef[2, j1], coef[3, j1]
                a21_1, a22_1, ch_1, cr_1 = coef[4, j1], coef[5, j1], coef[6, j1], coef[7, j1]
                a11_2, a12_2, bh_2, br_2 = coef[0, j2], coef[1, j2], coef[2, j2], coef[3, j2]
                a21_2, a22_2, ch_2, cr_2 = coef[4, j2], coef[5, j2], coef[6, j2], coef[7, j2]
                a11_3, a12_3, bh_3, br_3 = coef[0, j3], coef[1, j3], coef[2, j3], coef[3, j3]
                a21_3, a22_3, ch_3, cr_3 = coef[4, j3], coef[5, j3], coef[6, j3], coef[7, j3]
                c_0, c_1, c_2, c_3 = damp[j0], damp[j1], damp[j2], damp[j3]
                k_0, k_1, k_2, k_3 = stiff[j0], stiff[j1], stiff[j2], stiff[j3]
                f_0, f_1, f_2, f_3 = force[i0], force[i1], force[i2], force[i3]
                # output rows (row 0 of the (1, 1) placeholder of an output not wanted)
                oq_0, oq_1 = q[min(i0, top_q)], q[min(i1, top_q)]
                oq_2, oq_3 = q[min(i2, top_q)], q[min(i3, top_q)]
                ov_0, ov_1 = qd[min(i0, top_qd)], qd[min(i1, top_qd)]
                ov_2, ov_3 = qd[min(i2, top_qd)], qd[min(i3, top_qd)]
                oa_0, oa_1 = qdd[min(i0, top_qdd)], qdd[min(i1, top_qdd)]
                oa_2, oa_3 = qdd[min(i2, top_qdd)], qdd[min(i3, top_qdd)]
                x_0, x_1, x_2, x_3 = q0[i0], q0[i1], q0[i2], q0[i3]
                v_0, v_1, v_2, v_3 = qd0[i0], qd0[i1], qd0[i2], qd0[i3]
                p_0, p_1, p_2, p_3 = f_0[0], f_1[0], f_2[0], f_3[0]
                for k in range(nt):
                    if want_q:
                        oq_0[k], oq_1[k], oq_2[k], oq_3[k] = x_0, x_1, x_2, x_3
                    if want_qd:
                        ov_0[k], ov_1[k], ov_2[k], ov_3[k] = v_0, v_1, v_2, v_3
                    if want_qdd:
                        oa_0[k] = p_0 - c_0 * v_0 - k_0 * x_0
                        oa_1[k] = p_1 - c_1 * v_1 - k_1 * x_1
                        oa_2[k] = p_2 - c_2 * v_2 - k_2 * x_2
                        oa_3[k] = p_3 - c_3 * v_3 - k_3 * x_3
                    if k + 1 < nt:
                        n_0, n_1, n_2, n_3 = f_0[k + 1], f_1[k + 1], f_2[k + 1], f_3[k + 1]
                        d_0, d_1, d_2, d_3 = n_0 - p_0, n_1 - p_1, n_2 - p_2, n_3 - p_3
                        x_0, v_0 = (
                            fma(bh_0, p_0, br_0 * d_0) + fma(a12_0, v_0, a11_0 * x_0),
                            fma(ch_0, p_0, cr_0 * d_0) + fma(a22_0, v_0, a21_0 * x_0),
                        )
                        x_1, v_1 = (
                            fma(bh_1, p_1, br_1 * d_1) + fma(a12_1, v_1, a11_1 * x_1),
                            fma(ch_1, p_1, cr_1 * d_1) + fma(a22_1, v_1, a21_1 * x_1),
                        )
                        x_2, v_2 = (
                            fma(bh_2, p_2, br_2 * d_2) + fma(a12_2, v_2, a11_2 * x_2),
                            fma(ch_2, p_2, cr_2 * d_2) + fma(a22_2, v_2, a21_2 * x_2),
                        )
                        x_3, v_3 = (
                            fma(bh_3, p_3, br_3 * d_3) + fma(a12_3, v_3, a11_3 * x_3),
                            fma(ch_3, p_3, cr_3 * d_3) + fma(a22_3, v_3, a21_3 * x_3),
                        )
                        p_0, p_1, p_2, p_3 = n_0, n_1, n_2, n_3

        _NUMBA_KERNELS[parallel] = kernel
    return _NUMBA_KERNELS[parallel]


_NUMBA_COEFFICIENTS = None


def _numba_coefficients(omega, zeta, dt) -> np.ndarray:
    """Rows ``(a11, a12, b_hold, b_ramp, a21, a22, c_hold, c_ramp)``, shape (8, m), of
    :func:`step_coefficients`, compiled: the Taylor series of exp(N) term by term for w < 1
    (the top two rows only, in scalars: no array per term),
    the closed form otherwise (the formulas of the module docstring; equal to the numpy
    coefficients to round-off)."""
    global _NUMBA_COEFFICIENTS
    if _NUMBA_COEFFICIENTS is None:
        from numba import njit

        @njit(cache=True)
        def coefficients(omega, zeta, dt):
            m = omega.size
            out = np.empty((8, m))
            for i in range(m):
                w = omega[i] * dt
                z = zeta[i]
                if w < _SERIES_LIMIT:
                    # rows 0 and 1 of exp(N) = Σ_k N^k / k!, each row r advancing by r ← r N / k
                    # in scalars (N's nonzeros: N01 = 1, N10 = -w², N11 = -2ζw, N12 = N23 = 1)
                    n10, n11 = -(w * w), -2.0 * z * w
                    r0, r1, r2, r3 = 1.0, 0.0, 0.0, 0.0  # row 0 of the current term
                    s0, s1, s2, s3 = 0.0, 1.0, 0.0, 0.0  # row 1
                    e00, e01, e02, e03 = 1.0, 0.0, 0.0, 0.0
                    e10, e11, e12, e13 = 0.0, 1.0, 0.0, 0.0
                    for k in range(1, _SERIES_TERMS):
                        r0, r1, r2, r3 = r1 * n10 / k, (r0 + r1 * n11) / k, r1 / k, r2 / k
                        s0, s1, s2, s3 = s1 * n10 / k, (s0 + s1 * n11) / k, s1 / k, s2 / k
                        e00, e01, e02, e03 = e00 + r0, e01 + r1, e02 + r2, e03 + r3
                        e10, e11, e12, e13 = e10 + s0, e11 + s1, e12 + s2, e13 + s3
                else:
                    wd = w * np.sqrt(1.0 - z * z)
                    decay = np.exp(-z * w)
                    cos = np.cos(wd)
                    sinc = np.sin(wd) / wd if wd != 0.0 else 1.0
                    e00 = decay * (cos + z * w * sinc)
                    e01 = decay * sinc
                    e10 = -(w * w) * decay * sinc
                    e11 = decay * (cos - z * w * sinc)
                    e02 = (-2.0 * z * w * e01 - (e11 - 1.0)) / (w * w)
                    e03 = (-2.0 * z * w * e02 - (e01 - 1.0)) / (w * w)
                    e12, e13 = e01, e02
                out[0, i] = e00
                out[1, i] = dt * e01
                out[2, i] = dt * dt * e02
                out[3, i] = dt * dt * e03
                out[4, i] = e10 / dt
                out[5, i] = e11
                out[6, i] = dt * e12
                out[7, i] = dt * e13
            return out

        _NUMBA_COEFFICIENTS = coefficients
    return _NUMBA_COEFFICIENTS(omega, zeta, float(dt))


def _run_numba(force, coef, damp, stiff, q0, qd0, q, qd, qdd):
    """The displacement alone: whole groups of lanes by the SIMD lane kernel
    (:mod:`rpvuq.dynamics.modal_lanes`, about 2.7x fewer cycles per lane-step in cache), the
    rest by the scalar kernel; with more outputs, the scalar kernel alone (which writes them
    near the memory's pace already; transposed stores of three outputs were slower)."""
    n_batch, m, nt = force.shape
    n_lanes = n_batch * m

    def lanes(arr):  # (n_lanes, nt) view of a (batch, m, nt) array
        return None if arr is None else arr.reshape(n_lanes, nt)

    f, q, qd, qdd = lanes(force), lanes(q), lanes(qd), lanes(qdd)
    q0, qd0 = q0.reshape(-1), qd0.reshape(-1)
    split = 0
    if q is not None and qd is None and qdd is None:
        from rpvuq.dynamics.modal_lanes import GROUP, lane_kernel

        split = n_lanes - n_lanes % GROUP
    if split:
        head = (f[:split], coef, q0[:split], qd0[:split], q[:split])
        _launch(lambda par: lane_kernel(par)(*head), split * nt)
    if split < n_lanes:
        # the scalar kernel takes lane i of what it is given as mode i % m: lane split + i is
        # mode (split + i) % m, so the mode columns are rolled by split % m for the lanes left
        r = split % m

        def rolled(a):
            return np.roll(a, -r, axis=-1) if r else a

        def tail(a):
            return None if a is None else a[split:]

        _launch(
            lambda par: _run_kernel(
                _numba_kernel(par),
                f[split:],
                rolled(coef),
                rolled(damp),
                rolled(stiff),
                q0[split:],
                qd0[split:],
                tail(q),
                tail(qd),
                tail(qdd),
            ),
            (n_lanes - split) * nt,
        )


def _launch(call, lane_steps):
    """``call(parallel)``: lanes in parallel from ``_PARALLEL_FROM`` lane-steps (a parallel
    launch costs tens of microseconds, milliseconds on a loaded machine), handed out in chunks
    (dynamically) rather than one equal share per thread, so that a thread that the OS holds
    back (a machine shared with other work) does not hold up the whole call."""
    if lane_steps >= _PARALLEL_FROM:
        from numba import parallel_chunksize

        with parallel_chunksize(_PARALLEL_CHUNK):
            call(True)
    else:
        call(False)


def _run_kernel(kernel, force, coef, damp, stiff, q0, qd0, q, qd, qdd):
    """The scalar kernel on (lanes, nt) arrays (an output not wanted: None)."""
    dummy = np.empty((1, 1))

    def given(arr):
        return dummy if arr is None else arr

    kernel(
        force,
        coef,
        damp,
        stiff,
        q0,
        qd0,
        given(q),
        given(qd),
        given(qdd),
        q is not None,
        qd is not None,
        qdd is not None,
    )


# --------------------------------------------------------------------------------------------
# numpy kernel: blocked Toeplitz products inside blocks, sequential block-boundary states


def _block_kernels(coef: StepCoefficients, length: int):
    """Matrices of the blocked form.

    Returns ``kernels`` (2, m, L+2, L): for output q (index 0) and q̇ (index 1), rows ``i < L``
    weigh the load sample ``i`` of the block on sample ``j`` (column), rows ``L, L+1`` weigh the
    block's modified initial state (q, q̇); ``ends`` (m, L, 2): weight of the block's load
    samples on the state at the next block's start; ``power`` (m, 2, 2) = A^L; ``b_end`` (m, 2)
    = (b1, c1).
    """
    a = coef.transition()
    m = a.shape[0]
    b_start = np.stack([coef.b0, coef.c0], -1)
    b_end = np.stack([coef.b1, coef.c1], -1)
    powers = np.empty((m, length + 1, 2, 2))
    powers[:, 0] = np.eye(2)
    for j in range(1, length + 1):
        powers[:, j] = a @ powers[:, j - 1]
    # impulse response of sample k on x_n: h_{n-k}, h_0 = B1, h_j = A^{j-1} B0 + A^j B1
    impulse = np.empty((m, length + 1, 2))
    impulse[:, 0] = b_end
    impulse[:, 1:] = np.einsum("mjab,mb->mja", powers[:, :-1], b_start) + np.einsum(
        "mjab,mb->mja", powers[:, 1:], b_end
    )
    lag = np.arange(length)[None, :] - np.arange(length)[:, None]  # [i, j] = j - i
    kernels = np.zeros((2, m, length + 2, length))
    for c in range(2):
        kernels[c, :, :length, :] = np.where(lag >= 0, impulse[:, np.clip(lag, 0, None), c], 0.0)
        kernels[c, :, length:, :] = powers[:, :length, c, :].transpose(0, 2, 1)
    ends = np.ascontiguousarray(impulse[:, length:0:-1, :])
    return kernels, ends, powers[:, length], b_end


def _run_numpy(force, coef, damp, stiff, q0, qd0, q, qd, qdd):
    n_batch, m, nt = force.shape
    length = _BLOCK
    n_blocks = nt // length
    n_full = n_blocks * length
    state_q = q0.copy()
    state_v = qd0.copy()
    if n_blocks:
        kernels, ends_kernel, power, b_end = _block_kernels(coef, length)
        blocks = force[..., :n_full].reshape(n_batch, m, n_blocks, length)
        ends = np.matmul(blocks, ends_kernel[None])  # (batch, m, blocks, 2)
        start_states = np.empty((n_batch, m, n_blocks, 2))
        b1, c1 = b_end[:, 0], b_end[:, 1]
        for b in range(n_blocks):
            f_start = blocks[:, :, b, 0]
            xq = state_q - b1 * f_start
            xv = state_v - c1 * f_start
            start_states[:, :, b, 0] = xq
            start_states[:, :, b, 1] = xv
            state_q = power[:, 0, 0] * xq + power[:, 0, 1] * xv + ends[:, :, b, 0]
            state_v = power[:, 1, 0] * xq + power[:, 1, 1] * xv + ends[:, :, b, 1]
            if n_full < nt or b + 1 < n_blocks:
                f_next = force[:, :, (b + 1) * length]
                state_q = state_q + b1 * f_next
                state_v = state_v + c1 * f_next
        modes_per_chunk = max(1, min(m, _CHUNK_ELEMENTS // max(nt, 1)))
        work = np.empty((modes_per_chunk, n_blocks, length + 2))
        tmp_q = np.empty((modes_per_chunk, n_blocks, length))
        tmp_v = np.empty((modes_per_chunk, n_blocks, length))
        for s in range(n_batch):
            for m0 in range(0, m, modes_per_chunk):
                m1 = min(m, m0 + modes_per_chunk)
                w = work[: m1 - m0]
                w[..., :length] = blocks[s, m0:m1]
                w[..., length:] = start_states[s, m0:m1]
                out_q = tmp_q[: m1 - m0] if q is None else _blocked(q, s, m0, m1, n_blocks)
                out_v = tmp_v[: m1 - m0] if qd is None else _blocked(qd, s, m0, m1, n_blocks)
                np.matmul(w, kernels[0, m0:m1], out=out_q)
                if qd is not None or qdd is not None:
                    np.matmul(w, kernels[1, m0:m1], out=out_v)
                if qdd is not None:
                    acc = _blocked(qdd, s, m0, m1, n_blocks)
                    np.multiply(damp[m0:m1, None, None], out_v, out=acc)
                    np.subtract(blocks[s, m0:m1], acc, out=acc)
                    acc -= stiff[m0:m1, None, None] * out_q
    # remaining steps (fewer than one block) on whole (batch, m) arrays
    a11, a12, b_hold, b_ramp = coef.a11, coef.a12, coef.b_hold, coef.b_ramp
    a21, a22, c_hold, c_ramp = coef.a21, coef.a22, coef.c_hold, coef.c_ramp
    for k in range(n_full, nt):
        fk = force[:, :, k]
        if q is not None:
            q[:, :, k] = state_q
        if qd is not None:
            qd[:, :, k] = state_v
        if qdd is not None:
            qdd[:, :, k] = fk - damp * state_v - stiff * state_q
        if k + 1 < nt:
            df = force[:, :, k + 1] - fk
            state_q, state_v = (
                a11 * state_q + a12 * state_v + b_hold * fk + b_ramp * df,
                a21 * state_q + a22 * state_v + c_hold * fk + c_ramp * df,
            )


def _blocked(arr, s, m0, m1, n_blocks):
    """View of lanes (s, m0:m1) of a (batch, m, nt) array as (m1-m0, n_blocks, L)."""
    return arr[s, m0:m1, : n_blocks * _BLOCK].reshape(m1 - m0, n_blocks, _BLOCK)
