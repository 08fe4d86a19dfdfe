"""Cubic Hermite shape functions along a chain of beam elements.

A :class:`BeamLine` is the running surface of a rail or beam: node coordinates along the line
and, for each node, the global dof of the transverse displacement ``w`` and of the rotation.
:meth:`BeamLine.evaluate` locates many points at once (``np.searchsorted``) and returns, for
each, the four global dofs of the element it lies on and the coefficients of ``w``, ``dw/dx`` and
``d²w/dx²`` on them (a :class:`LineShape`). The rotation sign is folded into the coefficients, so
they multiply the global dofs directly: for a beam along +x bending in the x–z plane the rotation
dof is ``ry = -dw/dx`` (``rotation_sign = -1``).

With these, :func:`interpolate` reads deflection, slope or curvature at moving wheel positions
and :func:`spread` turns point loads into consistent nodal loads (its transpose, by virtual
work: ``spread(p) · u == p · interpolate(u)``).
"""

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from rpvuq.errors import ConfigError

__all__ = [
    "BeamLine",
    "LineShape",
    "hermite",
    "interpolate",
    "spread",
]

_WHICH = ("N", "N_x", "N_xx")


def hermite(xi, length):
    """Cubic Hermite shape functions and their x-derivatives on one element.

    Coefficients are on ``(w_i, dw/dx_i, w_j, dw/dx_j)``.

    Parameters
    ----------
    xi : array_like, shape (p,)
        Local coordinate ``(x - x_i) / length`` in [0, 1].
    length : float or array_like, shape (p,)
        Element length [m], > 0.

    Returns
    -------
    N : ndarray, shape (p, 4)
        Values [1, m, 1, m].
    N_x : ndarray, shape (p, 4)
        First derivatives ``d/dx`` [1/m, 1, 1/m, 1].
    N_xx : ndarray, shape (p, 4)
        Second derivatives ``d²/dx²`` [1/m², 1/m, 1/m², 1/m].
    """
    xi = np.atleast_1d(np.asarray(xi, dtype=float))
    if xi.ndim != 1 or not np.all(np.isfinite(xi)) or np.any(xi < 0) or np.any(xi > 1):
        raise ConfigError(f"xi must be a 1-D array of values in [0, 1], got {xi!r}")
    h = np.broadcast_to(np.asarray(length, dtype=float), xi.shape)
    if not np.all(np.isfinite(h)) or np.any(h <= 0):
        raise ConfigError(f"length must be finite and > 0, got {length!r}")
    return _hermite(xi, h)


def _hermite(xi, h):
    """:func:`hermite` on checked arrays: ``xi`` (p,) in [0, 1], ``h`` (p,) > 0."""
    x2, x3 = xi * xi, xi * xi * xi
    n = np.stack([1 - 3 * x2 + 2 * x3, h * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, h * (x3 - x2)], 1)
    d = np.stack(
        [(6 * x2 - 6 * xi) / h, 1 - 4 * xi + 3 * x2, (6 * xi - 6 * x2) / h, 3 * x2 - 2 * xi], 1
    )
    dd = np.stack(
        [(12 * xi - 6) / h**2, (6 * xi - 4) / h, (6 - 12 * xi) / h**2, (6 * xi - 2) / h], 1
    )
    return n, d, dd


@dataclass(frozen=True, eq=False)
class LineShape:
    """Shape-function coefficients of points on a :class:`BeamLine`.

    Attributes
    ----------
    x : ndarray, shape (p,)
        The points [m].
    dofs : ndarray of int, shape (p, 4)
        Global dofs ``(w_i, rot_i, w_j, rot_j)`` of the element each point lies on.
    N, N_x, N_xx : ndarray, shape (p, 4)
        Coefficients of ``w``, ``dw/dx``, ``d²w/dx²`` on ``dofs`` [1, 1/m, 1/m² per dof unit],
        rotation sign folded in; zero rows for points off the line.
    on_line : ndarray of bool, shape (p,)
        Whether each point lies within ``[coordinates[0], coordinates[-1]]``.
    """

    x: np.ndarray
    dofs: np.ndarray
    N: np.ndarray
    N_x: np.ndarray
    N_xx: np.ndarray
    on_line: np.ndarray

    def coefficients(self, which="N"):
        """The coefficient array ``which`` ("N", "N_x" or "N_xx"), shape (p, 4)."""
        if which not in _WHICH:
            raise ConfigError(f"which must be one of {_WHICH}, got {which!r}")
        return getattr(self, which)

    def matrix(self, n_dof, which="N"):
        """Sparse interpolation matrix.

        Parameters
        ----------
        n_dof : int
            Number of global dofs (> every index in ``dofs``).
        which : {"N", "N_x", "N_xx"}
            Which derivative.

        Returns
        -------
        scipy.sparse.csr_matrix, shape (p, n_dof)
            Row ``k`` maps global dofs to ``w``, ``dw/dx`` or ``d²w/dx²`` at ``x[k]``.
        """
        coef = self.coefficients(which)
        _check_n_dof(n_dof, self.dofs)
        p = len(self.x)
        rows = np.repeat(np.arange(p), 4)
        out = sp.csr_matrix((coef.ravel(), (rows, self.dofs.ravel())), shape=(p, n_dof))
        out.eliminate_zeros()
        return out


def _check_n_dof(n_dof, dofs):
    if not isinstance(n_dof, int | np.integer) or n_dof <= (dofs.max() if dofs.size else -1):
        raise ConfigError(
            f"n_dof must be an integer > {int(dofs.max()) if dofs.size else -1} "
            f"(the largest dof on the line), got {n_dof!r}"
        )


@dataclass(frozen=True, eq=False)
class BeamLine:
    """A chain of beam elements read by moving points.

    Attributes
    ----------
    coordinates : ndarray, shape (n_nodes,)
        Strictly increasing node positions along the line [m].
    displacement_dofs : ndarray of int, shape (n_nodes,)
        Global dof of the transverse displacement ``w`` at each node.
    rotation_dofs : ndarray of int, shape (n_nodes,)
        Global dof of the rotation at each node.
    rotation_sign : int
        ``+1`` if the rotation dof is ``dw/dx``, ``-1`` if it is ``-dw/dx``.
    """

    coordinates: np.ndarray
    displacement_dofs: np.ndarray
    rotation_dofs: np.ndarray
    rotation_sign: int = -1

    def __post_init__(self):
        # checks by the ends and one min of the differences (a NaN anywhere makes the min NaN,
        # which fails the test; finite ends of an increasing array bound every entry): the
        # line is built on every beam, so its checks are on the path of a 0.2 ms moving-force run
        c = np.array(self.coordinates, dtype=float)
        if (
            c.ndim != 1
            or c.size < 2
            or not (math.isfinite(c[0]) and math.isfinite(c[-1]))
            or not (c[1:] - c[:-1]).min() > 0
        ):
            raise ConfigError(
                "coordinates must be a finite, strictly increasing 1-D array of at "
                f"least 2 positions, got {self.coordinates!r}"
            )
        dofs = {}
        for name in ("displacement_dofs", "rotation_dofs"):
            value = np.asarray(getattr(self, name))
            if value.shape != c.shape or value.dtype.kind not in "iu":
                raise ConfigError(f"{name} must be integers of shape {c.shape}, got {value!r}")
            if value.min() < 0:
                raise ConfigError(f"{name} must be >= 0")
            dofs[name] = np.array(value, dtype=np.int64)
        if self.rotation_sign not in (1, -1):
            raise ConfigError(f"rotation_sign must be +1 or -1, got {self.rotation_sign!r}")
        for name, arr in (("coordinates", c), *dofs.items()):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "rotation_sign", int(self.rotation_sign))

    @property
    def length(self):
        """Length of the line [m]."""
        return float(self.coordinates[-1] - self.coordinates[0])

    def evaluate(self, x):
        """Shape-function coefficients at many points.

        Parameters
        ----------
        x : array_like, shape (p,)
            Positions along the line [m]; points outside it get zero coefficients.

        Returns
        -------
        LineShape
        """
        x = np.atleast_1d(np.asarray(x, dtype=float))
        if x.ndim != 1 or np.any(np.isnan(x)):
            raise ConfigError(f"x must be a 1-D array of positions (no NaN), got shape {x.shape}")
        c = self.coordinates
        on_line = (x >= c[0]) & (x <= c[-1])
        element = np.clip(np.searchsorted(c, x, side="right") - 1, 0, len(c) - 2)
        h = c[element + 1] - c[element]
        xi = np.where(on_line, (x - c[element]) / h, 0.0)
        xi = np.clip(xi, 0.0, 1.0)
        n, d, dd = _hermite(xi, h)  # xi in [0, 1] and h > 0 by construction
        sign = np.array([1.0, self.rotation_sign, 1.0, self.rotation_sign])
        mask = on_line[:, None] * sign
        dofs = np.stack(
            [
                self.displacement_dofs[element],
                self.rotation_dofs[element],
                self.displacement_dofs[element + 1],
                self.rotation_dofs[element + 1],
            ],
            axis=1,
        )
        return LineShape(x=x, dofs=dofs, N=n * mask, N_x=d * mask, N_xx=dd * mask, on_line=on_line)

    def deflection_rows(self, x):
        """The ``dofs`` and ``N`` of :meth:`evaluate` only (deflection, no derivatives).

        Parameters
        ----------
        x : array_like, shape (p,)
            Positions along the line [m]; points outside it get zero coefficients.

        Returns
        -------
        dofs : ndarray of int, shape (p, 4)
        N : ndarray, shape (p, 4)
            As in :class:`LineShape` [1, 1/m … per dof unit]: ``w(x) = Σ_k N[:, k] u[dofs[:, k]]``.
        """
        x = np.atleast_1d(np.asarray(x, dtype=float))
        if x.ndim != 1 or np.any(np.isnan(x)):
            raise ConfigError(f"x must be a 1-D array of positions (no NaN), got shape {x.shape}")
        c = self.coordinates
        on_line = (x >= c[0]) & (x <= c[-1])
        element = np.searchsorted(c, x, side="right") - 1
        np.minimum(element, c.size - 2, out=element)
        np.maximum(element, 0, out=element)
        left = c[element]
        h = c[element + 1] - left
        # on the line x lies in [c_e, c_e+1], so xi in [0, 1] without clipping (x - c_e <= h
        # after rounding too); off it xi is set to 0 and N masked below
        xi = np.where(on_line, (x - left) / h, 0.0)
        x2, x3 = xi * xi, xi * xi * xi
        n = np.empty((x.size, 4))
        n[:, 0] = 1 - 3 * x2 + 2 * x3
        n[:, 1] = self.rotation_sign * h * (xi - 2 * x2 + x3)
        n[:, 2] = 3 * x2 - 2 * x3
        n[:, 3] = self.rotation_sign * h * (x3 - x2)
        n *= on_line[:, None]
        dofs = np.empty((x.size, 4), dtype=np.int64)
        dofs[:, 0] = self.displacement_dofs[element]
        dofs[:, 1] = self.rotation_dofs[element]
        dofs[:, 2] = self.displacement_dofs[element + 1]
        dofs[:, 3] = self.rotation_dofs[element + 1]
        return dofs, n


def interpolate(values, shape, which="N"):
    """Deflection, slope or curvature at the points of a :class:`LineShape`.

    Parameters
    ----------
    values : array_like, shape (..., n_dof)
        Global dof values (e.g. displacements [m, rad]), dofs on the last axis.
    shape : LineShape
        Points to read at (from :meth:`BeamLine.evaluate`).
    which : {"N", "N_x", "N_xx"}
        ``w`` [m], ``dw/dx`` [-] or ``d²w/dx²`` [1/m].

    Returns
    -------
    ndarray, shape (..., p)
        The interpolated quantity at each point; 0 off the line.
    """
    coef = shape.coefficients(which)
    values = np.asarray(values, dtype=float)
    if values.ndim < 1:
        raise ConfigError("values must have the dofs on its last axis, got a scalar")
    _check_n_dof(values.shape[-1], shape.dofs)
    return np.einsum("...pk,pk->...p", values[..., shape.dofs], coef)


def spread(loads, shape, n_dof, which="N"):
    """Consistent nodal loads of point loads at the points of a :class:`LineShape`.

    Parameters
    ----------
    loads : array_like, shape (..., p)
        Point forces along ``w`` [N] (or, with ``which="N_x"``, point moments work-conjugate
        to ``dw/dx`` [N m]).
    shape : LineShape
        Load positions.
    n_dof : int
        Number of global dofs of the result.
    which : {"N", "N_x", "N_xx"}
        Which coefficients to spread with.

    Returns
    -------
    ndarray, shape (..., n_dof)
        Nodal loads ``Nᵀ p`` on the global dofs [N, N m]; loads off the line contribute nothing.
    """
    coef = shape.coefficients(which)
    _check_n_dof(n_dof, shape.dofs)
    loads = np.asarray(loads, dtype=float)
    p = len(shape.x)
    if loads.ndim < 1 or loads.shape[-1] != p:
        raise ConfigError(
            f"loads must have the {p} points on its last axis, got shape {loads.shape}"
        )
    batch = loads.shape[:-1]
    flat = loads.reshape(-1, p)
    nb = flat.shape[0]
    weights = flat[:, :, None] * coef[None, :, :]  # (nb, p, 4)
    index = np.arange(nb)[:, None, None] * n_dof + shape.dofs[None, :, :]
    out = np.bincount(index.ravel(), weights=weights.ravel(), minlength=nb * n_dof)
    return out.reshape((*batch, n_dof))
