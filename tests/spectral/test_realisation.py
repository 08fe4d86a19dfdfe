"""Realisations reproduce their target (cross-)PSD (ensemble Welch) and covariance."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.signal import csd, welch

from rpvuq.errors import ConfigError
from rpvuq.spectral import psd_factor, realise_psd, representable_fraction


def _target():
    """Two channels on 0–200 Hz: G11 a smooth bump at 40 Hz, G22 broadband, coherence 0.6 and a
    phase lag of 2π f · 5 ms between them (a delayed, filtered copy plus independent noise)."""
    f = np.linspace(0, 200, 801)
    g11 = 1.0 + 4.0 * np.exp(-(((f - 40) / 15) ** 2))
    g22 = 2.0 * np.ones_like(f)
    coh = 0.6
    g12 = np.sqrt(coh * g11 * g22) * np.exp(-2j * np.pi * f * 0.005)
    s = np.empty((2, 2, f.size), complex)
    s[0, 0], s[1, 1], s[0, 1], s[1, 0] = g11, g22, g12, np.conj(g12)
    return f, s


@pytest.mark.parametrize("method", ["phase", "gaussian"])
def test_ensemble_welch_reproduces_target_psd(method):
    """64 realisations of 16384 samples at 1 kHz; Welch (Hann, 1024 points) averaged over the
    ensemble and over 5-bin bands: auto- and cross-PSD within 5 % of the target on 5–190 Hz
    (scipy's csd(x, y) estimates conj(S[x, y]) in rpvuq's ordering)."""
    f, s = _target()
    dt, n = 1e-3, 16384
    x = realise_psd(f, s, n, dt, np.random.default_rng(1), n_samples=64, method=method)
    assert x.shape == (64, 2, n)
    fw, p11 = welch(x[:, 0], fs=1 / dt, nperseg=1024)
    _, p22 = welch(x[:, 1], fs=1 / dt, nperseg=1024)
    _, p12 = csd(x[:, 0], x[:, 1], fs=1 / dt, nperseg=1024)
    band = (fw > 5) & (fw < 190)
    est = {"11": p11.mean(0), "22": p22.mean(0), "12": np.conj(p12.mean(0))}
    ref = {"11": s[0, 0], "22": s[1, 1], "12": s[0, 1]}
    for key in est:
        target = np.interp(fw, f, ref[key].real) + 1j * np.interp(fw, f, ref[key].imag)
        e, t = est[key][band], target[band]
        k = (e.size // 5) * 5
        e5, t5 = e[:k].reshape(-1, 5).mean(1), t[:k].reshape(-1, 5).mean(1)
        assert np.max(np.abs(e5 - t5) / np.abs(t5)) < 0.05, key


def test_phase_method_variance_is_exact_and_covariance_matches():
    """Random phases: each realisation's mean square of channel 0 (one Cholesky term) equals the
    target's integral over the FFT bins, ∫ G₀₀ df from Δf/2 to (n/2 − 1/2)Δf (Parseval; the
    linear interpolant integrated in closed form), to 1e-10; channel 1's ensemble mean square
    within 3 %; the ensemble zero-lag covariance matches ∫ Re G₀₁ df within 3 % of σ₁σ₂."""
    f, s = _target()
    dt, n = 1e-3, 4096
    x = realise_psd(f, s, n, dt, np.random.default_rng(2), n_samples=200)
    df = 1 / (n * dt)

    def integral(g):  # exact ∫ of the linear interpolant: trapezoid minus [0, Δf/2]
        h, a = f[1] - f[0], df / 2
        return np.trapezoid(g, f) - (g[0] * a + (g[1] - g[0]) * a**2 / (2 * h))

    var1, var2, cov = integral(s[0, 0].real), integral(s[1, 1].real), integral(s[0, 1].real)
    np.testing.assert_allclose(np.mean(x[:, 0] ** 2, axis=1), var1, rtol=1e-10)
    assert np.mean(x[:, 1] ** 2) == pytest.approx(var2, rel=0.03)
    est = np.mean(x[:, 0] * x[:, 1])
    assert abs(est - cov) < 0.03 * np.sqrt(var1 * var2)


def test_bin_averaging_keeps_the_variance_of_a_narrow_peak(chain):
    """A 3.58 Hz, ζ = 4 % oscillator (half-power bandwidth 0.29 Hz) realised over 0.75 s only
    (Δf = 1.33 Hz): the ensemble mean square matches the stationary variance (3 %) because each
    bin carries the integral of its band, not a point value of the peak."""
    from rpvuq.spectral import modal_frequency_grid, modal_frf, response_auto_psd, spectral_moments

    _, _, b = chain([1.0], [(2 * np.pi * 3.58) ** 2])
    f = modal_frequency_grid([3.58], 0.04, 200.0, background_step_hz=0.05)
    psd = response_auto_psd(modal_frf(b, f, [0], [0]), np.ones(f.size))[0]
    with pytest.raises(ConfigError, match="n_time"):  # 1 % of the variance is below Δf/2
        realise_psd(f, psd, 750, 1e-3, np.random.default_rng(4))
    x = realise_psd(f, psd, 750, 1e-3, np.random.default_rng(4), n_samples=400, truncate=True)
    kept = representable_fraction(f, psd, 750, 1e-3)
    assert 0.985 < kept[0] < 0.995
    var = spectral_moments(f, psd).lambda0
    assert np.mean(x**2) == pytest.approx(kept * var, rel=0.03)


def test_single_channel_shape_and_reproducibility():
    f = np.linspace(1, 40, 51)
    a = realise_psd(f, np.ones(51), 256, 0.01, np.random.default_rng(3), n_samples=2)
    b = realise_psd(f, np.ones(51), 256, 0.01, np.random.default_rng(3), n_samples=2)
    assert a.shape == (2, 256)
    np.testing.assert_array_equal(a, b)
    c = realise_psd(f, np.ones((3, 51)), 256, 0.01, np.random.default_rng(3))
    assert c.shape == (1, 3, 256)


def test_target_outside_the_representable_band_is_an_error():
    """The reviewer's case: 1 unit²/Hz on 1–20 Hz (variance 19) with Δt = 0.1 s (Nyquist
    5 Hz): the realisation could hold only ∫ over [Δf/2, (n/2 − ½)Δf] ≈ 3.96 (20.8 %), so it
    is a ConfigError naming time_step, n_time and the limit needed (Δt <= 0.025 s); with
    truncate=True the realisation has that kept variance (exact for random phases, 1e-10),
    and representable_fraction states it. A record shorter than the target's lowest
    frequency (1 Hz: needs n Δt >= 0.5 s) is an error too."""
    f = np.array([1.0, 20.0])
    g = np.ones(2)
    with pytest.raises(ConfigError, match=r"time_step <= 0\.02\d+ s.*n_time"):
        realise_psd(f, g, 256, 0.1, np.random.default_rng(1))
    kept = representable_fraction(f, g, 256, 0.1)
    df = 1 / 25.6
    assert kept[0] == pytest.approx((127.5 * df - 1.0) / 19.0, rel=1e-12)
    x = realise_psd(f, g, 256, 0.1, np.random.default_rng(1), truncate=True)
    assert np.mean(x**2) == pytest.approx(19.0 * kept[0], rel=1e-10)
    with pytest.raises(ConfigError, match=r"n_time \* time_step\s*>= 0\.5"):
        realise_psd(f, g, 64, 0.004, np.random.default_rng(1))
    assert realise_psd(f, g, 512, 0.02, np.random.default_rng(1)).shape == (1, 512)


def test_non_hermitian_or_negative_targets_are_errors():
    """A non-Hermitian cross-PSD is not symmetrised silently; a negative auto-PSD and a
    coherence above 1 are rejected (ConfigError naming psd)."""
    f = np.linspace(1, 10, 5)
    s = np.zeros((2, 2, 5), complex)
    s[0, 0] = s[1, 1] = 1.0
    s[0, 1] = 0.5j  # S[1, 0] left 0: not Hermitian
    with pytest.raises(ConfigError, match="psd must be Hermitian"):
        realise_psd(f, s, 256, 0.01, np.random.default_rng(0))
    s[1, 0] = -0.5j
    assert realise_psd(f, s, 256, 0.01, np.random.default_rng(0)).shape == (1, 2, 256)
    s[0, 1], s[1, 0] = 1.5, 1.5
    with pytest.raises(ConfigError, match="positive semi-definite"):
        realise_psd(f, s, 256, 0.01, np.random.default_rng(0))
    with pytest.raises(ConfigError, match="psd"):
        realise_psd(f, -np.ones(5), 256, 0.01, np.random.default_rng(0))


def test_bad_arguments():
    f = np.linspace(0, 50, 51)
    with pytest.raises(ConfigError, match="rng"):
        realise_psd(f, np.ones(51), 256, 0.01, 42)
    with pytest.raises(ConfigError, match="n_time"):
        realise_psd(f, np.ones(51), 255, 0.01, np.random.default_rng())
    with pytest.raises(ConfigError, match="method"):
        realise_psd(f, np.ones(51), 256, 0.01, np.random.default_rng(), method="arma")
    bad = np.ones((2, 2, 51))
    bad[0, 1] = bad[1, 0] = 2.0  # not positive semi-definite
    with pytest.raises(ConfigError, match="semi-definite"):
        realise_psd(f, bad, 256, 0.01, np.random.default_rng())


@settings(max_examples=30, deadline=None)
@given(st.integers(1, 5), st.integers(0, 2**32 - 1), st.booleans())
def test_psd_factor_is_a_square_root(n, seed, singular):
    """L Lᴴ = G for Hermitian PSD G, full rank or rank one (fully coherent channels)."""
    rng = np.random.default_rng(seed)
    k = 1 if singular else n
    a = rng.standard_normal((n, k, 3)) + 1j * rng.standard_normal((n, k, 3))
    g = np.einsum("ijf,kjf->ikf", a, a.conj())
    root = psd_factor(g)
    np.testing.assert_allclose(
        np.einsum("ijf,kjf->ikf", root, root.conj()), g, atol=1e-10 * abs(g).max()
    )


def _peak_with_tiny_tail():
    """A 1e4 unit²/Hz peak at 40 Hz on 5–500 Hz whose tail is 1e-30 (exact zeros on 300–350
    Hz): beside the peak's variance 8.9e4 unit² a tail bin holds ~1e-33 unit², 38 orders below
    one ulp of the cumulative variance (the engine's spectrum far from its resonances)."""
    f = np.linspace(5.0, 500.0, 3001)
    g = 1e4 * np.exp(-(((f - 40.0) / 5.0) ** 2)) + 1e-30
    g[(f > 300.0) & (f < 350.0)] = 0.0
    return f, g


def test_tiny_and_zero_bins_of_one_channel_realise_with_the_right_mean_square():
    """Regression: the bin averages were differences of the cumulative integral, whose
    round-off (one ulp of 8.9e4, 1.5e-11) made tail bins negative: a ConfigError ('auto-PSDs
    must be >= 0') for a valid target. Now finite, and with random phases the mean square is
    Σ G_k Δf, the integral of the linear interpolant over the whole target (inside the band
    [Δf/2, (n/2 − ½)Δf]): np.trapezoid, to 1e-12 (round-off of a 2048-term sum). A target of
    1e-30 bins and zeros only realises at its own scale (mean square ~4e-28, to 1e-12)."""
    f, g = _peak_with_tiny_tail()
    for method in ("phase", "gaussian"):
        x = realise_psd(f, g, 4096, 2.5e-4, np.random.default_rng(0), method=method)
        assert np.all(np.isfinite(x))
    x = realise_psd(f, g, 4096, 2.5e-4, np.random.default_rng(0), n_samples=3)
    np.testing.assert_allclose(np.mean(x**2, axis=-1), np.trapezoid(g, f), rtol=1e-12)
    tiny = np.where(g < 1e-29, g, 0.0)  # the tail alone: 1e-30 on ~370 Hz
    x = realise_psd(f, tiny, 4096, 2.5e-4, np.random.default_rng(1))
    np.testing.assert_allclose(np.mean(x**2), np.trapezoid(tiny, f), rtol=1e-12)
    assert 3e-28 < np.trapezoid(tiny, f) < 5e-28


def test_tiny_bins_of_a_rank_one_cross_psd_stay_semi_definite():
    """Regression (the launch's engine: one force, a rank-one response cross-PSD h hᴴ g(f)):
    round-off of the cumulative differences in the tail made |S_ij|² > S_ii S_jj, a
    ConfigError, which the launch had hidden under a white floor of 1e-9 of the variance. Now
    each bin is a sum of convex combinations of the target's rank-one matrices: the
    realisation is finite and fully coherent, mean square of channel j = |h_j|² ∫ g df
    (random phases, exact: 1e-10 for the eigen-factor's round-off; the factor drops the
    round-off eigenvalues, ~eps λ_max, whose √eps-sized columns would otherwise add cross
    terms of 1e-8)."""
    f, g = _peak_with_tiny_tail()
    h = np.array([1.0, 0.5 + 0.3j, -2.0])
    s = h[:, None, None] * np.conj(h)[None, :, None] * g
    x = realise_psd(f, s, 4096, 2.5e-4, np.random.default_rng(2), n_samples=2)
    assert np.all(np.isfinite(x))
    np.testing.assert_allclose(
        np.mean(x**2, axis=-1), np.abs(h) ** 2 * np.trapezoid(g, f) * np.ones((2, 1)), rtol=1e-10
    )


def test_a_rank_one_realisation_changes_continuously_with_its_target():
    """The eigen-factor of a semi-definite bin is unique only up to each eigenvector's phase;
    turned so that its largest entry is real and positive, the realisation with the same
    random numbers is continuous in the target: a rank-one target times c² realises c times
    the same history (1e-10), and one whose shape h is perturbed by 1e-9 moves by ~1e-9 (bound
    1e-6 of the peak; an arbitrary phase per bin would move it by O(1))."""
    f, g = _peak_with_tiny_tail()
    rng = np.random.default_rng(5)
    h = np.array([[1.0], [0.5 + 0.3j], [-2.0]]) * np.exp(1j * np.linspace(0, 3, f.size))
    s = np.einsum("if,jf,f->ijf", h, np.conj(h), g)
    x = realise_psd(f, s, 4096, 2.5e-4, np.random.default_rng(3))
    scaled = realise_psd(f, 2.25 * s, 4096, 2.5e-4, np.random.default_rng(3))
    np.testing.assert_allclose(scaled, 1.5 * x, rtol=0, atol=1e-10 * np.abs(x).max())
    h2 = h * (1 + 1e-9 * (rng.standard_normal(h.shape) + 1j * rng.standard_normal(h.shape)))
    s2 = np.einsum("if,jf,f->ijf", h2, np.conj(h2), g)
    x2 = realise_psd(f, s2, 4096, 2.5e-4, np.random.default_rng(3))
    assert np.abs(x2 - x).max() < 1e-6 * np.abs(x).max()
