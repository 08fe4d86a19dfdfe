"""Tests of rpvuq.fe.shape (Hermite shape functions on a beam line).

References: partition of unity, exact reproduction of cubics, the virtual-work identity
spread(p)·u = p·interpolate(u), the simply supported beam under an off-node point load
(w(x) = P b x (L² - b² - x²) / (6 E I L) for x <= a) and a cantilever's tip slope
w'(L) = P L² / (2 E I), which fixes the sign ry = -dw/dx. Tolerances per test.
"""

import numpy as np
import pytest
import scipy.sparse.linalg as spla
from hypothesis import example, given, settings
from hypothesis import strategies as st

from rpvuq.errors import ConfigError
from rpvuq.fe.assembly import assemble
from rpvuq.fe.dofs import RX, RY, RZ, UX, UY, UZ
from rpvuq.fe.shape import BeamLine, hermite, interpolate, spread
from rpvuq.fe.structure import Structure

E, INERTIA = 2.0e11, 3.0e-6


def _line(coords, sign, n_dof_pad=0):
    n = len(coords)
    # interleave: node k has w at 3k + n_dof_pad and rotation at 3k + 1 + n_dof_pad
    return BeamLine(coords, 3 * np.arange(n) + n_dof_pad, 3 * np.arange(n) + 1 + n_dof_pad, sign)


@settings(max_examples=50, deadline=None)
@given(xi=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=20), h=st.floats(0.01, 10.0))
def test_partition_of_unity(xi, h):
    """N1 + N3 = 1, and the derivatives of that sum vanish, for any point and length (1e-12)."""
    n, d, dd = hermite(np.array(xi), h)
    assert np.allclose(n[:, 0] + n[:, 2], 1.0, atol=1e-12)
    assert np.allclose(d[:, 0] + d[:, 2], 0.0, atol=1e-12 / h)
    assert np.allclose(dd[:, 0] + dd[:, 2], 0.0, atol=1e-12 / h**2)


@settings(max_examples=50, deadline=None)
@given(
    gaps=st.lists(st.floats(0.05, 3.0), min_size=1, max_size=12),
    coef=st.lists(st.floats(-2.0, 2.0), min_size=4, max_size=4),
    frac=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=30),
    sign=st.sampled_from([1, -1]),
    x0=st.floats(-5.0, 5.0),
)
def test_cubics_are_reproduced_exactly(gaps, coef, frac, sign, x0):
    """Nodal values and (signed) slopes of a cubic w(x) interpolate back to w, w', w'' at
    random points exactly (1e-9 of the polynomial's scale), for either rotation sign."""
    coords = x0 + np.concatenate([[0.0], np.cumsum(gaps)])
    line = _line(coords, sign)
    c = np.array(coef)
    w = np.polynomial.Polynomial(c)
    values = np.zeros(3 * len(coords))
    values[line.displacement_dofs] = w(coords)
    values[line.rotation_dofs] = sign * w.deriv()(coords)
    x = coords[0] + np.array(frac) * (coords[-1] - coords[0])
    shape = line.evaluate(x)
    assert shape.on_line.all()
    scale = 1.0 + np.abs(c).sum() * (1.0 + np.abs(coords).max()) ** 3
    for which, ref in (("N", w), ("N_x", w.deriv()), ("N_xx", w.deriv(2))):
        assert np.allclose(interpolate(values, shape, which), ref(x), atol=1e-9 * scale)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), p=st.integers(1, 25))
@example(seed=2568368, p=25)  # cancellation to near 0 in N_x: needs the absolute floor
def test_spread_is_transpose_of_interpolate(seed, p):
    """Virtual work: spread(loads) · u == loads · interpolate(u) for each derivative, batched,
    and the sparse matrix form agrees with both (1e-12 relative)."""
    rng = np.random.default_rng(seed)
    coords = np.cumsum(rng.uniform(0.1, 1.0, 8))
    line = _line(coords, -1, n_dof_pad=2)
    n_dof = 3 * 8 + 2
    x = rng.uniform(coords[0] - 0.5, coords[-1] + 0.5, p)  # some points off the line
    shape = line.evaluate(x)
    u = rng.normal(size=(3, n_dof))
    loads = rng.normal(size=(3, p))
    for which in ("N", "N_x", "N_xx"):
        f = spread(loads, shape, n_dof, which)
        lhs = np.einsum("bi,bi->b", f, u)
        rhs = np.einsum("bp,bp->b", loads, interpolate(u, shape, which))
        assert np.allclose(lhs, rhs, rtol=1e-12, atol=1e-12 * np.abs(lhs).max())
        mat = shape.matrix(n_dof, which)
        # round-off floor: a sum of products of size |mat|·|u| (a value near 0 by cancellation
        # has no relative accuracy; the pinned example gave 1.7e-13 relative there)
        floor = 1e-13 * float(np.abs(mat).max()) * max(np.abs(u[0]).max(), np.abs(loads[0]).max())
        assert np.allclose(mat @ u[0], interpolate(u[0], shape, which), rtol=1e-13, atol=floor)
        assert np.allclose(mat.T @ loads[0], f[0], rtol=1e-13, atol=floor)


@settings(max_examples=40, deadline=None)
@given(
    gaps=st.lists(st.floats(0.05, 5.0), min_size=1, max_size=8),
    points=st.lists(st.floats(-3.0, 30.0), min_size=1, max_size=30),
    sign=st.sampled_from([1, -1]),
)
def test_deflection_rows_are_the_deflection_part_of_evaluate(gaps, points, sign):
    """``deflection_rows`` (the moving load's fast path) gives ``evaluate``'s dofs and ``N``:
    the same dofs, the same coefficients to a few ulp of the largest |N| entry (1 for the
    displacement functions, h for the rotation ones), zero off the line."""
    coords = np.concatenate([[0.0], np.cumsum(gaps)])
    line = _line(coords, sign)
    x = np.concatenate([points, coords])  # the nodes themselves included
    dofs, n = line.deflection_rows(x)
    shape = line.evaluate(x)
    on = shape.on_line
    assert np.array_equal(dofs[on], shape.dofs[on])
    scale = max(1.0, max(gaps))
    np.testing.assert_allclose(n, shape.N, rtol=0.0, atol=8 * np.finfo(float).eps * scale)
    assert not n[~on].any()


def test_points_off_the_line_read_and_load_nothing():
    """Outside [x_0, x_n] the coefficients are zero (exact); end points are on the line."""
    line = _line(np.array([0.0, 1.0, 2.5]), -1)
    shape = line.evaluate([-0.1, 0.0, 2.5, 2.6, 1.0])
    assert np.array_equal(shape.on_line, [False, True, True, False, True])
    assert not shape.N[[0, 3]].any() and not shape.N_xx[[0, 3]].any()
    assert np.array_equal(spread([1.0, 0, 0, 5.0, 0], shape, 9), np.zeros(9))
    assert shape.N[1, 0] == 1.0 and shape.N[2, 2] == 1.0 and shape.N[4, 0] == 1.0


def _beam(n_el=10, length=6.0, supports="ss"):
    x = np.linspace(0, length, n_el + 1)
    s = Structure(np.column_stack([x, 0 * x, 0 * x])).with_frame_elements(
        np.column_stack([np.arange(n_el), np.arange(1, n_el + 1)]),
        E=E, G=8e10, A=1e-3, Iy=INERTIA, Iz=INERTIA, J=1e-6, rho=7850.0,
    )  # fmt: skip
    s = s.with_fixed_nodes(np.arange(n_el + 1), [UX, UY, RX, RZ])
    if supports == "ss":
        s = s.with_fixed_nodes([0, n_el], [UZ])
    else:
        s = s.with_fixed_nodes([0], [UZ, RY])
    line = BeamLine(x, 6 * np.arange(n_el + 1) + UZ, 6 * np.arange(n_el + 1) + RY, -1)
    return assemble(s), line


def _static(system, f):
    k_r, _, _ = system.reduced()
    return system.expand(spla.spsolve(k_r.tocsc(), system.transform.T @ f))


def test_point_load_on_simply_supported_beam():
    """A downward point load P at x = a between nodes, spread with N: nodal deflections equal
    the analytic w(x) = -P b x (L² - b² - x²) / (6 E I L) to 1e-10 relative (Hermite elements
    are nodally exact); the deflection read under the load agrees to 1e-3 relative with 10
    elements; at a node it is exact (1e-10)."""
    length, p = 6.0, 1.0e4
    system, line = _beam(length=length)

    def analytic(x, a):
        b = length - a
        x = np.asarray(x)
        left = p * b * x * (length**2 - b**2 - x**2) / (6 * E * INERTIA * length)
        xr = length - x
        right = p * a * xr * (length**2 - a**2 - xr**2) / (6 * E * INERTIA * length)
        return -np.where(x <= a, left, right)

    for a, tol in ((2.13, 1e-3), (3.0, 1e-10)):
        shape = line.evaluate([a])
        u = _static(system, spread([-p], shape, system.n_dof))
        w_nodes = u[line.displacement_dofs]
        assert np.allclose(
            w_nodes, analytic(line.coordinates, a), rtol=1e-10, atol=1e-10 * np.abs(w_nodes).max()
        )
        assert np.isclose(interpolate(u, shape)[0], analytic(a, a), rtol=tol)


def test_rotation_sign_matches_the_frame_element():
    """Cantilever with a downward tip load P: the FE solution read through the line gives
    w(L) = -P L³/(3EI) and dw/dx(L) = -P L²/(2EI) (1e-10), while the global dof
    ry(L) = -dw/dx = +P L²/(2EI): the sign ry = -dw/dx is folded into the coefficients."""
    length, p = 6.0, 1.0e3
    system, line = _beam(length=length, supports="cantilever")
    f = np.zeros(system.n_dof)
    f[line.displacement_dofs[-1]] = -p
    u = _static(system, f)
    shape = line.evaluate([length])
    assert np.isclose(interpolate(u, shape)[0], -p * length**3 / (3 * E * INERTIA), rtol=1e-10)
    slope = -p * length**2 / (2 * E * INERTIA)
    assert np.isclose(interpolate(u, shape, "N_x")[0], slope, rtol=1e-10)
    assert np.isclose(u[line.rotation_dofs[-1]], -slope, rtol=1e-10)
    # curvature at the root: w'' = M / EI with M(0) = -P L (hogging)
    root = line.evaluate([0.0])
    assert np.isclose(interpolate(u, root, "N_xx")[0], -p * length / (E * INERTIA), rtol=1e-10)


@pytest.mark.parametrize(
    "coordinates",
    [
        [0.0, np.nan, 2.0],
        [0.0, np.inf, 2.0],
        [np.nan, 1.0],
        [0.0, -np.inf],
        [0.0, 2.0, 1.0, 3.0],
        [1.0],
        [[0.0, 1.0]],
    ],
)
def test_a_line_refuses_coordinates_that_are_not_finite_and_increasing(coordinates):
    c = np.array(coordinates)
    dofs = np.arange(c.size).reshape(c.shape)
    with pytest.raises(ConfigError, match="finite, strictly increasing"):
        BeamLine(c, 2 * dofs, 2 * dofs + 1)


@pytest.mark.parametrize("dofs", [np.array([0, -1]), np.array([True, False]), np.array([0.0, 2.0])])
def test_a_line_refuses_dofs_that_are_not_nonnegative_integers(dofs):
    with pytest.raises(ConfigError, match="displacement_dofs must be"):
        BeamLine(np.array([0.0, 1.0]), dofs, np.array([1, 3]))


def test_bad_arguments():
    with pytest.raises(ConfigError, match="increasing"):
        BeamLine(np.array([0.0, 0.0]), np.array([0, 2]), np.array([1, 3]))
    with pytest.raises(ConfigError, match="rotation_sign"):
        BeamLine(np.array([0.0, 1.0]), np.array([0, 2]), np.array([1, 3]), 2)
    with pytest.raises(ConfigError, match="rotation_dofs"):
        BeamLine(np.array([0.0, 1.0]), np.array([0, 2]), np.array([1]))
    line = _line(np.array([0.0, 1.0]), 1)
    shape = line.evaluate([0.5])
    with pytest.raises(ConfigError, match="which"):
        interpolate(np.zeros(6), shape, "N_xxx")
    with pytest.raises(ConfigError, match="n_dof"):
        spread([1.0], shape, 3)
    with pytest.raises(ConfigError, match="loads"):
        spread([1.0, 2.0], shape, 6)
    with pytest.raises(ConfigError, match="xi"):
        hermite([1.5], 1.0)
    with pytest.raises(ConfigError, match="x must"):
        line.evaluate([np.nan])
