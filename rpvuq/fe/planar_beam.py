"""A uniform planar Euler–Bernoulli beam as dense matrices, and its lowest modes by LAPACK.

The beam runs along x from 0 to ``length`` in ``elements`` equal cubic Hermite elements and bends
in the x–z plane. Each node carries two dofs, ``w = uz`` [m] (up positive) and ``ry = -dw/dx``
[rad], numbered ``2 i`` and ``2 i + 1`` for node ``i``. Element matrices, length ``h``, on
``(w_i, ry_i, w_j, ry_j)`` (the textbook ones on ``(w, dw/dx)`` with the rotation signs flipped):

    K_e = EI/h³ [[12, -6h, -12, -6h], [-6h, 4h², 6h, 2h²], [-12, 6h, 12, 6h], [-6h, 2h², 6h, 4h²]]
    M_e = m h/420 [[156, -22h, 54, 13h], [-22h, 4h², -13h, -3h²], [54, -13h, 156, 22h],
                   [13h, -3h², 22h, 4h²]]

(consistent mass without rotary inertia). These are the x–z bending blocks of the 3D frame
element of :mod:`rpvuq.fe.frame` (``ry`` there is the same rotation), so this beam has, to
round-off, the matrices and modes of the frame model of :func:`rpvuq.models.beams.beam_model`
restricted to its free ``uz``, ``ry`` dofs; it skips the 3D structure, the sparse assembly and the
constraint transformation, which cost milliseconds for a beam of a few dozen elements.

The matrices are banded (half-bandwidth 3) but stored dense: for the beams this is meant for
(up to a few hundred dofs) LAPACK's dense generalised eigensolver on the reduced pencil is the
cheapest exact route to the lowest modes (:func:`planar_beam_modes`).
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import lapack

from rpvuq.errors import ConfigError
from rpvuq.fe.shape import BeamLine

__all__ = ["PLANAR_SUPPORTS", "PlanarBeam", "planar_beam", "planar_beam_modes"]

_SHIFT_HZ = 0.1  # shift of the inverted pencil [Hz] (rpvuq.fe.modal's default)
_ALL_PAIRS_UP_TO = 32  # free dofs up to which all eigenpairs are computed (dsygvd)
_RIGID_HZ = 1e-3  # modes below this frequency [Hz] are rigid-body modes (as rpvuq.fe.modal)

#: Restrained (node, local dof) pairs per support condition: local dof 0 is w, 1 is ry; node 0
#: is the end at x = 0, node -1 the end at x = length (``cantilever``: clamped at x = 0).
PLANAR_SUPPORTS = {
    "simply_supported": ((0, 0), (-1, 0)),
    "clamped": ((0, 0), (0, 1), (-1, 0), (-1, 1)),
    "cantilever": ((0, 0), (0, 1)),
    "free": (),
}


@dataclass(frozen=True, eq=False)
class PlanarBeam:
    """A uniform planar beam on its free dofs (see the module docstring).

    Attributes
    ----------
    length, flexural_rigidity, mass_per_length : float
        [m], ``EI`` [N m²], ``m`` [kg/m].
    supports : str
        One of :data:`PLANAR_SUPPORTS`.
    elements : int
        Number of equal elements (even: a node sits at mid-span).
    stiffness, mass : ndarray, shape (n_free, n_free)
        Reduced ``K`` [N/m, N, N m] and ``M`` [kg, kg m, kg m²] on the free dofs.
    free : ndarray of int, shape (n_free,)
        The free dofs among the ``2 (elements + 1)`` planar dofs.
    line : BeamLine
        The beam axis: ``w`` dofs ``2 i``, ``ry`` dofs ``2 i + 1``, ``rotation_sign = -1``.
    midspan_dof : int
        Planar ``w`` dof at ``x = length / 2``.
    """

    length: float
    flexural_rigidity: float
    mass_per_length: float
    supports: str
    elements: int
    stiffness: np.ndarray
    mass: np.ndarray
    free: np.ndarray
    line: BeamLine
    midspan_dof: int

    @property
    def n_dof(self) -> int:
        """Planar dofs, free and restrained: ``2 (elements + 1)``."""
        return 2 * (self.elements + 1)

    @property
    def n_free(self) -> int:
        return int(self.free.size)


def planar_beam(length, flexural_rigidity, mass_per_length, supports, elements) -> PlanarBeam:
    """Assemble the uniform planar beam (dense, consistent mass).

    Parameters
    ----------
    length : float
        Span [m], > 0.
    flexural_rigidity : float
        ``EI`` [N m²], > 0.
    mass_per_length : float
        ``m`` [kg/m], > 0.
    supports : {"simply_supported", "clamped", "cantilever", "free"}
        End conditions, as in :func:`rpvuq.models.beams.beam_model`.
    elements : int
        Number of equal elements, even, >= 2.

    Returns
    -------
    PlanarBeam
    """
    values = {"length": length, "flexural_rigidity": flexural_rigidity}
    values["mass_per_length"] = mass_per_length
    for name, value in values.items():
        if not (isinstance(value, int | float | np.number) and math.isfinite(value) and value > 0):
            raise ConfigError(f"{name} = {value!r} is not accepted: expected a finite number > 0")
    if supports not in PLANAR_SUPPORTS:
        raise ConfigError(
            f"supports = {supports!r} is not accepted: expected one of {tuple(PLANAR_SUPPORTS)}"
        )
    if (
        isinstance(elements, bool)
        or not isinstance(elements, int | np.integer)
        or elements < 2
        or elements % 2
    ):
        raise ConfigError(f"elements = {elements!r} is not accepted: expected an even integer >= 2")
    n_el = int(elements)
    h = float(length) / n_el
    ei, m = float(flexural_rigidity), float(mass_per_length)
    # K_e and M_e (module docstring) in one array, each scaled by its own factor
    blocks = (
        np.array(
            [
                [
                    [12.0, -6 * h, -12.0, -6 * h],
                    [-6 * h, 4 * h * h, 6 * h, 2 * h * h],
                    [-12.0, 6 * h, 12.0, 6 * h],
                    [-6 * h, 2 * h * h, 6 * h, 4 * h * h],
                ],
                [
                    [156.0, -22 * h, 54.0, 13 * h],
                    [-22 * h, 4 * h * h, -13 * h, -3 * h * h],
                    [54.0, -13 * h, 156.0, 22 * h],
                    [13 * h, -3 * h * h, 22 * h, 4 * h * h],
                ],
            ]
        )
        * np.array([ei / h**3, m * h / 420.0])[:, None, None]
    )
    n_dof = 2 * (n_el + 1)
    # element e adds its 4 × 4 blocks at rows/columns 2e … 2e + 3 of K and M: strided views
    # (2, elements, 4, 4) of the blocks, filled in two passes (even, then odd elements: blocks
    # that do not overlap), which sums the entries of a shared node in element order
    both = np.zeros((2, n_dof, n_dof))
    item = both.itemsize
    strides = (n_dof * n_dof * item, 4 * (n_dof + 1) * item, n_dof * item, item)
    for first in (0, 1):
        count = (n_el - first + 1) // 2
        offset = 2 * first * (n_dof + 1) * item
        view = np.ndarray((2, count, 4, 4), buffer=both, offset=offset, strides=strides)
        view += blocks[:, None]
    fixed = [2 * (node % (n_el + 1)) + dof for node, dof in PLANAR_SUPPORTS[supports]]
    is_free = np.ones(n_dof, bool)
    is_free[fixed] = False
    free = np.flatnonzero(is_free)
    reduced = both.take(free, axis=1).take(free, axis=2)
    nodes = np.arange(n_el + 1)
    # np.linspace(0, length, n_el + 1), bitwise: arange times the step, the last one exact
    coordinates = nodes * h
    coordinates[-1] = float(length)
    line = BeamLine(
        coordinates=coordinates,
        displacement_dofs=2 * nodes,
        rotation_dofs=2 * nodes + 1,
        rotation_sign=-1,
    )
    return PlanarBeam(
        length=float(length),
        flexural_rigidity=ei,
        mass_per_length=m,
        supports=supports,
        elements=n_el,
        stiffness=reduced[0],
        mass=reduced[1],
        free=free,
        line=line,
        midspan_dof=n_el,  # 2 (n_el / 2): the w dof of the middle node
    )


def planar_beam_modes(beam: PlanarBeam, n_modes: int) -> tuple[np.ndarray, np.ndarray]:
    """The lowest ``n_modes`` natural modes of the planar beam, mass-normalised.

    Solves ``K φ = ω² M φ`` on the free dofs with LAPACK ``dsygvx`` (dense, only the wanted
    eigenpairs; up to 32 free dofs ``dsygvd``, all of them, which is cheaper there) on the
    inverted pencil ``M φ = μ (K - σ M) φ`` (σ = -(2π · 0.1 Hz)²), so that the
    lowest frequencies come out to round-off relative to themselves. Modes below 1 mHz (the
    rigid-body modes of a free beam, which come out as round-off) get ``ω = 0``, the rule of
    :func:`rpvuq.fe.modal.modal_analysis`.

    Parameters
    ----------
    beam : PlanarBeam
    n_modes : int
        In [1, ``beam.n_free``].

    Returns
    -------
    omega : ndarray, shape (n_modes,)
        Circular natural frequencies [rad/s], increasing; exactly 0 for rigid-body modes.
    shapes : ndarray, shape (beam.n_dof, n_modes)
        Mass-normalised shapes on all planar dofs (zero on the restrained ones) [1/sqrt(kg) per
        unit dof], ``shapesᵀ M shapes = I``; each scaled so that its largest ``w`` entry is
        positive (a fixed sign, independent of the eigensolver).
    """
    if not isinstance(beam, PlanarBeam):
        raise ConfigError(f"beam = {type(beam).__name__}: expected a PlanarBeam (planar_beam)")
    n = beam.n_free
    if (
        isinstance(n_modes, bool)
        or not isinstance(n_modes, int | np.integer)
        or not (1 <= n_modes <= n)
    ):
        raise ConfigError(f"n_modes = {n_modes!r} is not accepted: expected an integer in [1, {n}]")
    # the inverted pencil M φ = μ (K - σM) φ, μ = 1 / (λ - σ): its largest μ are the lowest λ,
    # resolved to round-off relative to themselves (the direct pencil resolves them only to
    # round-off relative to the largest eigenvalue)
    k, m = int(n_modes), beam.mass
    sigma = -((2.0 * np.pi * _SHIFT_HZ) ** 2)
    shifted = beam.stiffness - sigma * m
    if n <= _ALL_PAIRS_UP_TO:
        # a small pencil: all eigenpairs by divide and conquer (dsygvd) cost less than the
        # bisection and inverse iteration of dsygvx for a few of them (6 against 9 µs, n = 8)
        routine = "dsygvd"
        mu, vec, info = lapack.dsygvd(m, shifted, uplo="L")
        mu, vec = mu[n - k :], vec[:, n - k :]
    else:
        routine = "dsygvx"
        mu, vec, _found, _ifail, info = lapack.dsygvx(
            m, shifted, range="I", il=n - k + 1, iu=n, uplo="L"
        )
    if info != 0:
        raise ConfigError(
            f"beam: the eigensolver failed (LAPACK {routine} info = {info}); the planar beam's "
            "stiffness must be positive semi-definite and its mass positive definite"
        )
    mu, vec = mu[k - 1 :: -1], vec[:, k - 1 :: -1]
    lam = sigma + 1.0 / mu
    vec = vec / np.sqrt(mu)
    omega = np.sqrt(np.where(lam >= (2.0 * np.pi * _RIGID_HZ) ** 2, lam, 0.0))
    shapes = np.zeros((beam.n_dof, k))
    shapes[beam.free] = vec
    w = shapes[0::2]
    # the sign of each mode's largest w entry (+ for a zero one), as a factor of ±1 (exact)
    largest = w.take(np.abs(w).argmax(axis=0) * k + np.arange(k))
    shapes *= np.where(largest < 0.0, -1.0, 1.0)
    return omega, shapes
