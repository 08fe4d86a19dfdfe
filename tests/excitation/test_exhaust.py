"""rocket_exhaust: acoustic power and OASPL against a hand calculation, the pressure-to-force
mapping, the correlation models, and the response against an independent dof-space route."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rpvuq.errors import ConfigError
from rpvuq.excitation.exhaust import (
    RocketExhaust,
    acoustic_power,
    exhaust_response,
    pressure_coherence,
    sound_pressure_level,
    surface_force_matrix,
    surface_pressure_squared,
)
from rpvuq.fe.dofs import UZ
from rpvuq.fe.structure import Structure
from rpvuq.models.body import SENSORS, BodyModel, Surface
from rpvuq.spectral import modal_frf, response_psd, spectral_moments


def toy_rpv():
    """A 4.4 m aluminium beam along x (11 nodes, x = -1 .. 3.4 m, z = 0.65 m) with 15 kg at each
    node, pinned at x = 0.32 and 2.08 m (restraint_dofs), the six sensors on it and an underside
    surface: 11 patches of 0.1 m² facing down (normal -z)."""
    x = np.linspace(-1.0, 3.4, 11)
    nodes = np.column_stack([x, np.zeros(11), np.full(11, 0.65)])
    s = (
        Structure(nodes)
        .with_frame_elements(
            np.column_stack([np.arange(10), np.arange(1, 11)]),
            E=70e9,
            G=26e9,
            A=2e-3,
            Iy=4e-6,
            Iz=4e-6,
            J=8e-6,
            rho=2700.0,
        )
        .with_point_masses(np.arange(11), 15.0, inertia=0.1)
    )
    restraint = [6 * 3 + d for d in (0, 1, 2, 3)] + [6 * 7 + d for d in (1, 2)]
    points = dict(zip(SENSORS, (10, 9, 8, 6, 5, 1), strict=True))
    surface = Surface(np.arange(11), np.full(11, 0.1), np.tile([0.0, 0.0, -1.0], (11, 1)))
    return BodyModel("toy_rpv", s, points=points, surface=surface, restraint_dofs=restraint)


def test_acoustic_power_and_oaspl_hand_calculation():
    """F = 20 kN, Vₑ = 2000 m/s, η = 0.006: W = 0.006 · ½ · 20e3 · 2000 = 120 000 W. At
    r = 2 m, Q = 1: I = W/(4π r²) = 2387.32 W/m²; ρc = 1.204 · 343.2 = 413.213 kg/(m² s);
    p² = ρcI = 986 473 Pa² (p_rms = 993.2 Pa); OASPL = 10 log₁₀(p²/(20 µPa)²) = 153.92 dB;
    white over 0–500 Hz: G_p = p²/500 = 1972.9 Pa²/Hz."""
    assert acoustic_power(20e3, 2000.0) == pytest.approx(120_000.0)
    ex = RocketExhaust(thrust=20e3, exhaust_velocity=2000.0)
    assert ex.jet_power == pytest.approx(2.0e7)
    p2 = ex.pressure_squared_at(2.0)
    assert p2 == pytest.approx(986_473.0, rel=1e-6)
    assert sound_pressure_level(p2) == pytest.approx(153.92, abs=0.005)
    model = toy_rpv()
    at = RocketExhaust(20e3, 2000.0, source_position=(2.52, 0.0, -1.35))  # 2 m below node 8
    levels = surface_pressure_squared(model, at)
    assert levels[np.argmin(np.abs(model.structure.nodes[:, 0] - 2.52))] == pytest.approx(p2)
    assert np.all(levels <= p2 * (1 + 1e-12))


def test_force_matrix_maps_pressure_along_minus_normal():
    model = toy_rpv()
    dofs, b = surface_force_matrix(model)
    assert dofs.size == 33 and b.shape == (33, 11)
    # patch 4: node 4, force +0.1 m² · p along +z (pressure pushes against the -z normal)
    np.testing.assert_allclose(b[3 * 4 : 3 * 4 + 3, 4], [0.0, 0.0, 0.1])
    assert np.count_nonzero(b) == 11


def test_response_matches_dof_space_route():
    """The modal-route response equals modal_frf at the patch dofs → S_F = B S_p Bᵀ →
    H S_F Hᴴ (generic functions), for the exponential model (L_c = 0.8 m), stationary peaks:
    RMS within 1e-9."""
    model = toy_rpv()
    ex = RocketExhaust(24e3, 2200.0)
    basis = model.modes(max_frequency_hz=1000.0)
    f = np.linspace(0.0, 500.0, 4001)
    r = exhaust_response(
        model,
        ex,
        correlation="exponential",
        correlation_length=0.8,
        basis=basis,
        frequency_hz=f,
        start_from_rest=False,
    )
    dofs, b = surface_force_matrix(model)
    xyz = model.structure.nodes[model.surface.nodes]
    d = np.linalg.norm(xyz[:, None] - xyz[None], axis=-1)
    g = np.sqrt(surface_pressure_squared(model, ex) / 500.0)
    s_p = g[:, None] * g[None, :] * np.exp(-d / 0.8)
    s_force = np.repeat((b @ s_p @ b.T)[:, :, None], f.size, axis=2)
    out = [model.point_dof(n, UZ) for n in SENSORS]
    h = modal_frf(basis, f, out, dofs, damping_ratio=0.04, kind="accelerance")
    ref = spectral_moments(f, np.einsum("iif->if", response_psd(h, s_force)).real).rms
    np.testing.assert_allclose(r.rms, ref, rtol=1e-9)
    assert r.source == "rocket_exhaust" and r.locations == SENSORS


def test_correlation_limits_and_start_from_rest():
    """Over a 0–2 Hz band the diffuse coherence sin(kd)/(kd) is > 0.999 on a 4.4 m body: the
    response equals the fully coherent one within 0.1 %. The start-from-rest correction lowers
    the expected peaks (T = 0.75 s, first mode a few Hz)."""
    model = toy_rpv()
    low = RocketExhaust(24e3, 2200.0, band_hz=(0.0, 2.0))
    basis = model.modes(max_frequency_hz=500.0)
    diffuse = exhaust_response(model, low, basis=basis, correlation="diffuse")
    full = exhaust_response(model, low, basis=basis, correlation="full")
    np.testing.assert_allclose(diffuse.rms, full.rms, rtol=1e-3)
    ex = RocketExhaust(24e3, 2200.0)
    a = exhaust_response(model, ex, basis=basis, start_from_rest=True)
    b = exhaust_response(model, ex, basis=basis, start_from_rest=False)
    np.testing.assert_allclose(a.rms, b.rms)
    assert np.all(a.peak.mean < b.peak.mean)
    ds = a.to_dataset()
    assert ds["expected_peak"].attrs["units"] == "m/s²" and ds.attrs["source"] == "rocket_exhaust"


def test_bad_inputs():
    with pytest.raises(ConfigError, match="efficiency"):
        RocketExhaust(1e3, 2000.0, efficiency=1.5)
    with pytest.raises(ConfigError, match="exhaust_velocity"):
        RocketExhaust(1e3, 0.0)
    with pytest.raises(ConfigError, match="band_hz"):
        RocketExhaust(1e3, 2000.0, band_hz=(500.0, 100.0))
    with pytest.raises(ConfigError, match="band_hz"):
        RocketExhaust(1e3, 2000.0, band_hz=(0.0, 1.0, 2.0))
    with pytest.raises(ConfigError, match="band_hz"):
        RocketExhaust(1e3, 2000.0, band_hz=5.0)
    with pytest.raises(ConfigError, match="thrust"):
        RocketExhaust("x", 2000.0)
    with pytest.raises(ConfigError, match="correlation"):
        exhaust_response(toy_rpv(), RocketExhaust(1e3, 2000.0), correlation="gaussian")
    with pytest.raises(ConfigError, match="correlation_length"):
        pressure_coherence(np.zeros((2, 3)), [1.0], "exponential")
    bare = BodyModel("bare", toy_rpv().structure, points=toy_rpv().points)
    with pytest.raises(ConfigError, match="surface"):
        exhaust_response(bare, RocketExhaust(1e3, 2000.0))


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(1.0, 500.0), st.floats(0.05, 5.0))
def test_coherence_models_are_positive_semidefinite(seed, f, length):
    """sin(kd)/(kd) and exp(−d/L) are positive definite functions in 3-D: every coherence matrix
    of random points is PSD (eigenvalues >= −1e-10) with a unit diagonal."""
    x = np.random.default_rng(seed).uniform(-2, 2, (12, 3))
    for model in ("diffuse", "exponential", "independent", "full"):
        rho = pressure_coherence(x, [f], model, length=length)[:, :, 0]
        np.testing.assert_allclose(np.diag(rho), 1.0)
        assert np.linalg.eigvalsh(rho).min() > -1e-10


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(2, 6), st.floats(1.0, 2000.0))
def test_diffuse_coherence_shared_per_distance_equals_the_pairwise_sinc(seed, n_side, f_top):
    """The diffuse coherence is evaluated once per distinct patch distance and spread to the
    pairs with it: it equals sin(kd)/(kd) evaluated for every pair (i, j) separately,
    ``np.sinc(k d_ij / π)`` with k = 2πf/c, to 4 ε (|ρ| <= 1: round-off of one element), on a
    regular grid of patches (many repeated distances) plus random points, at 64 frequencies
    from 0; the diagonal is exactly 1 and the matrix exactly symmetric."""
    rng = np.random.default_rng(seed)
    g = np.arange(n_side, dtype=float) * 0.3
    grid = np.stack(np.meshgrid(g, g, [0.65]), axis=-1).reshape(-1, 3)
    x = np.vstack([grid, rng.uniform(-2, 2, (5, 3))])
    f = np.linspace(0.0, f_top, 64)
    rho = pressure_coherence(x, f, "diffuse")
    d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=-1)
    k = 2.0 * np.pi * f / 343.2
    direct = np.sinc(k[None, None, :] * d[:, :, None] / np.pi)
    np.testing.assert_allclose(rho, direct, rtol=0, atol=4 * np.finfo(float).eps)
    np.testing.assert_array_equal(np.einsum("iif->if", rho), 1.0)
    np.testing.assert_array_equal(rho, np.swapaxes(rho, 0, 1))


def test_propagating_coherence_is_one_spherical_wave():
    """ "propagating": ρ_ij = e^{−ik(r_i − r_j)} — rank one, unit modulus, Hermitian, the phase of
    the path difference (hand value for two points at 1 m and 2 m from the source at 100 Hz:
    arg ρ₀₁ = k·1 m = 2π·100/343.2 = 1.83083 rad); over 0–2 Hz on the toy body the response
    equals the fully coherent one within 0.5 % (k Δr < 0.16 rad)."""
    src = np.zeros(3)
    x = np.array([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]])
    rho = pressure_coherence(x, [100.0], "propagating", source_position=src)[:, :, 0]
    np.testing.assert_allclose(np.abs(rho), 1.0)
    np.testing.assert_allclose(rho, rho.conj().T)
    assert np.linalg.matrix_rank(rho, tol=1e-10) == 1
    assert np.angle(rho[0, 1]) == pytest.approx(2 * np.pi * 100 / 343.2, abs=1e-5)
    with pytest.raises(ConfigError, match="source_position"):
        pressure_coherence(x, [100.0], "propagating")
    model = toy_rpv()
    low = RocketExhaust(24e3, 2200.0, band_hz=(0.0, 2.0))
    basis = model.modes(max_frequency_hz=500.0)
    kw = dict(basis=basis, start_from_rest=False)
    prop = exhaust_response(model, low, correlation="propagating", **kw)
    full = exhaust_response(model, low, correlation="full", **kw)
    np.testing.assert_allclose(prop.rms, full.rms, rtol=5e-3)
