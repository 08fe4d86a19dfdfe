"""Tests of rpvuq.models.calibrate.

Reference: a small synthetic model (a steel cantilever with a tip mass; parameters scale its two
bending stiffnesses, its torsion constant and the tip mass) whose targets are its own frequencies
and mass at known parameter values. The calibration must recover those values from the nominal
start (to 1e-6 relative), also when two modes cross on the way (the MAC pairing keeps each target
on its physical mode). MAC: 1 for a shape with itself (any scaling), 0 for M-orthogonal shapes,
within [0, 1] (hypothesis property).
"""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from rpvuq.errors import ConfigError
from rpvuq.models import read_definition
from rpvuq.models.calibrate import (
    CalibrationTarget,
    calibrate,
    mac_matrix,
    model_residuals,
    store_parameters,
)

SYNTHETIC = """
[model]
name = "synthetic"

[parameters]
# comment kept by store_parameters
bend_y = { value = 1.0, lower = 0.1, upper = 10.0 }
bend_z = { value = 1.0, lower = 0.1, upper = 10.0 }
twist = { value = 1.0, lower = 0.1, upper = 10.0 }
tip = { value = 1.0, lower = 0.1, upper = 10.0 }
fixed = 1.0

[materials.steel]
E = 210.0e9
G = 81.0e9
rho = "7850.0 * fixed"

[sections.bar]
material = "steel"
A = 1.0e-3
Iy = "1.0e-7 * bend_y"
Iz = "1.6e-7 * bend_z"
J = "1.0e-8 * twist"

[points]
root = [0.0, 0.0, 0.0]
tip = [1.5, 0.0, 0.0]

[[members]]
name = "bar"
section = "bar"
points = ["root", "tip"]
elements = 8

[[masses]]
point = "tip"
mass = "2.0 * tip"
inertia = [0.02, 0.0, 0.0]

[[fixed]]
point = "root"
dofs = ["ux", "uy", "uz", "rx", "ry", "rz"]
"""


@pytest.fixture()
def synthetic(tmp_path) -> Path:
    path = tmp_path / "synthetic.toml"
    path.write_text(SYNTHETIC)
    return path


def own_targets(definition, truth, n=3):
    f, _, mass, _ = model_residuals(CalibrationTarget(definition, frequency_hz=[1.0] * n), truth)
    return f, mass


def test_recovers_known_parameters_from_own_frequencies_and_mass(synthetic):
    d = read_definition(synthetic)
    truth = {"bend_y": 1.4, "bend_z": 2.0, "twist": 0.5, "tip": 1.5}
    f, mass = own_targets(d, truth)
    result = calibrate([CalibrationTarget(d, frequency_hz=f, mass=mass)], list(truth))
    for k, v in truth.items():
        assert result.parameters[k] == pytest.approx(v, rel=1e-6)
        assert result.initial[k] == 1.0
    assert result.max_frequency_error() < 1e-9
    assert result.max_sorted_frequency_error() < 1e-9
    assert result.max_mass_error() < 1e-9
    assert result.meets(frequency_tolerance=1e-8, mass_tolerance=1e-8)
    assert [m.mode_number for m in result.matches] == [1, 2, 3]
    assert all(m.mac_initial > 0.99 for m in result.matches)
    assert result.jacobian_condition < 1e3
    assert result.cost_history == sorted(result.cost_history, reverse=True)
    assert "bend_y" in result.report() and "rel_error" in result.report()


def test_mac_pairing_follows_modes_through_a_crossing(synthetic):
    d = read_definition(synthetic)
    # at the start the vertical bending (Iy) mode is the lowest; at the truth the lateral one is
    truth = {"bend_y": 3.0, "bend_z": 0.8, "twist": 1.2}
    start = CalibrationTarget(d, frequency_hz=[1.0, 1.0, 1.0])
    f_sorted, _ = own_targets(d, truth)
    assert model_residuals(start)[0][0] < model_residuals(start)[0][1]
    # targets in the initial mode order: vertical, lateral, torsion
    targets = [f_sorted[1], f_sorted[0], f_sorted[2]]
    result = calibrate([CalibrationTarget(d, frequency_hz=targets)], list(truth))
    for k, v in truth.items():
        assert result.parameters[k] == pytest.approx(v, rel=1e-6)
    assert [m.mode_number for m in result.matches] == [2, 1, 3]
    assert all(m.mac_initial > 0.99 for m in result.matches)
    np.testing.assert_allclose(result.sorted_frequency_hz["synthetic"], f_sorted, rtol=1e-8)
    # every paired target is met, but in frequency order the first two targets are swapped:
    # the sorted check sees it and the acceptance test refuses the fit
    assert result.max_frequency_error() < 1e-9
    sorted_errors = result.sorted_frequency_errors()["synthetic"]
    expected = np.array(f_sorted) / np.array(targets) - 1
    np.testing.assert_allclose(sorted_errors, expected, rtol=1e-8, atol=1e-12)
    assert result.max_sorted_frequency_error() == pytest.approx(np.abs(expected).max(), rel=1e-8)
    assert result.max_sorted_frequency_error() > 0.05
    assert not result.meets(frequency_tolerance=0.01, mass_tolerance=0.001)
    assert result.meets(frequency_tolerance=1.0, mass_tolerance=0.001)


def test_joint_calibration_of_two_models_sharing_a_parameter(tmp_path, synthetic):
    child = tmp_path / "child.toml"
    child.write_text(
        '[model]\nname = "heavier"\npart = "extra"\nextends = "synthetic.toml"\n'
        "[parameters]\nballast = { value = 1.0, lower = 0.1, upper = 10.0 }\n"
        '[[masses]]\npoint = "tip"\nmass = "1.0 * ballast"\n'
    )
    base, heavy = read_definition(synthetic), read_definition(child)
    truth = {"bend_y": 0.7, "bend_z": 1.3, "ballast": 2.5}
    f1, _ = own_targets(base, {k: v for k, v in truth.items() if k != "ballast"}, n=2)
    f2, m2 = own_targets(heavy, truth, n=2)
    result = calibrate(
        [
            CalibrationTarget(base, frequency_hz=f1),
            CalibrationTarget(heavy, frequency_hz=f2, mass=m2),
        ],
        list(truth),
    )
    for k, v in truth.items():
        assert result.parameters[k] == pytest.approx(v, rel=1e-6)
    assert len(result.matches) == 4


def test_store_parameters_rewrites_values_and_keeps_comments(synthetic):
    written = store_parameters(synthetic, {"bend_y": 2.5, "fixed": 3.0, "not_here": 1.0})
    assert written == ["bend_y", "fixed"]
    text = synthetic.read_text()
    assert "# comment kept by store_parameters" in text
    assert "bend_y = { value = 2.5, lower = 0.1, upper = 10.0 }" in text
    d = read_definition(synthetic)
    assert d.parameters["bend_y"].value == 2.5 and d.parameters["fixed"].value == 3.0
    assert d.parameters["bend_y"].lower == 0.1


def test_calibrate_refuses_unknown_or_fixed_parameters(synthetic):
    d = read_definition(synthetic)
    target = CalibrationTarget(d, frequency_hz=[10.0])
    with pytest.raises(ConfigError, match="'stiffness' is not declared"):
        calibrate([target], ["stiffness"])
    with pytest.raises(ConfigError, match="'fixed' has no calibration range"):
        calibrate([target], ["fixed"])
    with pytest.raises(ConfigError, match="no frequency or mass target"):
        CalibrationTarget(d)


def test_jacobian_is_the_central_difference_of_the_residual(synthetic, monkeypatch):
    """The analytic Jacobian least_squares gets (frequency rows (f/f_t) dλ/(2λ), mass row
    w rᵀ(dM/dx)r/m_t, in log parameters) against central differences (h = 1e-4) of the residual
    it gets, on the synthetic model with three frequencies and the mass (mass_weight = 3), at
    log x = (0.1, −0.2, 0.15, 0.05) from the nominal start: the first two modes 9 % apart, no
    crossing near. Measured 5.0e-7 of max |J| (the one-sided 1e-6 log step of K and M in the
    Jacobian, bias h/2); asserted 1e-5."""
    import rpvuq.models.calibrate as cal

    d = read_definition(synthetic)
    truth = {"bend_y": 1.4, "bend_z": 2.0, "twist": 0.5, "tip": 1.5}
    f, mass = own_targets(d, truth)
    real = cal.so.least_squares
    seen = {}

    def spy(fun, x0, jac, **kwargs):
        x = np.asarray(x0) + np.array([0.1, -0.2, 0.15, 0.05])
        h = 1e-4
        seen["jac"] = jac(x)
        seen["fd"] = np.column_stack(
            [(fun(x + h * e) - fun(x - h * e)) / (2 * h) for e in np.eye(x.size)]
        )
        return real(fun, x0, jac=jac, **kwargs)

    monkeypatch.setattr(cal.so, "least_squares", spy)
    calibrate([CalibrationTarget(d, frequency_hz=f, mass=mass)], list(truth), mass_weight=3.0)
    jac, fd = seen["jac"], seen["fd"]
    assert jac.shape == (4, 4)
    np.testing.assert_allclose(jac, fd, rtol=0, atol=1e-5 * np.abs(jac).max())
    # the mass row: only the tip mass moves it, by w dm/m_t = 3 · 2·1.5/m_t at the start's tip
    np.testing.assert_allclose(jac[3, :3], 0.0, atol=1e-12)
    assert jac[3, 3] == pytest.approx(3.0 * 2.0 * np.exp(0.05) / mass, rel=1e-5)


def test_calibrate_refuses_bad_initial_values(synthetic):
    """initial: a key that is not calibrated (a typo), a value <= 0 or not finite, or one outside
    the bounds [0.1, 10] raises ConfigError naming the key (no silent drop or clipping); values
    inside are the reported start."""
    d = read_definition(synthetic)
    truth = {"bend_y": 1.4, "bend_z": 2.0}
    f, _ = own_targets(d, truth, n=2)
    target = CalibrationTarget(d, frequency_hz=f)
    names = list(truth)
    bad = [
        ({"bend_yy": 1.0}, "'bend_yy' is not one of the parameters"),
        ({"twist": 1.0}, "'twist' is not one of the parameters"),
        ({"bend_y": 0.0}, r"initial\['bend_y'\] = 0.0 is not accepted"),
        ({"bend_z": -2.0}, r"initial\['bend_z'\] = -2.0 is not accepted"),
        ({"bend_y": float("nan")}, r"initial\['bend_y'\] = nan"),
        ({"bend_y": "x"}, r"initial\['bend_y'\] = 'x'"),
        ({"bend_z": 20.0}, r"initial\['bend_z'\] = 20 is outside the bounds .*\[0.1, 10\]"),
        ({"bend_y": 0.05}, r"initial\['bend_y'\] = 0.05 is outside the bounds"),
    ]
    for initial, match in bad:
        with pytest.raises(ConfigError, match=match):
            calibrate([target], names, initial=initial)
    result = calibrate([target], names, initial={"bend_y": 1.2, "bend_z": 10.0})
    assert result.initial == pytest.approx({"bend_y": 1.2, "bend_z": 10.0}, rel=1e-14)


def test_mac_of_mass_orthonormal_modes_is_the_identity(synthetic):
    from rpvuq.fe.assembly import assemble

    model = read_definition(synthetic).build()
    basis = model.modes(n_modes=4)
    mass = assemble(model.structure).mass
    mac = mac_matrix(basis.shapes, basis.shapes * np.array([1.0, -2.0, 3.0, 0.5]), mass)
    np.testing.assert_allclose(mac, np.eye(4), atol=1e-10)


# normal numbers only: a subnormal entry times the scale is rounded to a few bits (5e-324 * 0.5
# is 0: a column that vanishes has MAC 0), so scaling is not exact there (hypothesis found it)
@settings(max_examples=30, deadline=None)
@given(
    a=arrays(float, (6, 3), elements=st.floats(-10, 10, allow_subnormal=False)),
    b=arrays(float, (6, 2), elements=st.floats(-10, 10, allow_subnormal=False)),
    scale=st.floats(0.1, 10.0),
)
@example(  # found by hypothesis: squares of 1e-160 underflow unless the columns are scaled
    a=np.full((6, 3), 1.57113847e-160), b=np.eye(6, 2), scale=2.0
)
@example(a=np.ones((6, 3)), b=np.full((6, 2), 1.57113847e-160), scale=1.0)
def test_mac_lies_in_0_1_and_ignores_scaling(a, b, scale):
    mac = mac_matrix(a, b)
    assert np.all(mac >= 0.0) and np.all(mac <= 1.0 + 1e-12)
    np.testing.assert_allclose(mac_matrix(a, scale * b), mac, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(mac_matrix(a, b).T, mac_matrix(b, a), rtol=1e-9, atol=1e-12)
