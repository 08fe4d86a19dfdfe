"""Maximax PSD over sliding windows: Parseval, white Gaussian noise against the exact χ²
distribution of the maximum, sines in their bins, invariances."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate, stats

from rpvuq.errors import ConfigError
from rpvuq.spectral import maximax_psd, sliding_windows


@pytest.mark.parametrize("taper", ["boxcar", "hann"])
def test_parseval_for_every_window(taper):
    """One segment per window: Σ_k G_k Δf of each window equals Σ w² x² / Σ w² of its samples
    (the window's mean square for the boxcar), to 1e-12 (round-off of sums of ~400 terms)."""
    rng = np.random.default_rng(0)
    dt = 1e-3
    x = rng.standard_normal((3, 2000)) * np.array([[1.0], [10.0], [1e-3]])
    res = maximax_psd(x, dt, 0.4, overlap=0.5, taper=taper)
    assert res.window_psd.shape == (3, res.n_windows, 201)
    n = round(res.window_duration / dt)
    w = np.ones(n) if taper == "boxcar" else 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(n) / n)
    df = res.frequency_hz[1]
    for j, start in enumerate(np.rint(res.window_start / dt).astype(int)):
        seg = x[:, start : start + n]
        ref = np.sum(w**2 * seg**2, axis=-1) / np.sum(w**2)
        np.testing.assert_allclose(res.window_psd[:, j].sum(-1) * df, ref, rtol=1e-12)
    np.testing.assert_array_equal(res.psd, res.window_psd.max(axis=-2))


def test_parseval_with_welch_segments_tiling_the_window():
    """Boxcar segments that tile each window (segment_overlap = 0): the average of the segments'
    Σ G Δf is the window's mean square, to 1e-12."""
    rng = np.random.default_rng(1)
    dt = 2.5e-4
    x = rng.standard_normal(4000)
    res = maximax_psd(
        x, dt, 0.1, overlap=0.0, segment_duration=0.025, segment_overlap=0.0, taper="boxcar"
    )
    assert res.n_averages == 4 and res.n_windows == 10
    ms = np.mean(x.reshape(10, 400) ** 2, axis=-1)
    np.testing.assert_allclose(res.window_psd.sum(-1) * res.resolution_hz, ms, rtol=1e-12)


def test_white_gaussian_noise_against_the_distribution_of_the_maximum():
    """Unit white Gaussian noise at Δt = 1 ms has the one-sided PSD G = 2 σ² Δt = 2e-3 /Hz.
    With boxcar segments of 64 samples that tile windows of 512 (n_averages = 8) and 32
    non-overlapping windows, each interior bin of each window is exactly G χ²₁₆/16 and all
    31 × 32 of them are independent; the maximax at a bin has the distribution function
    F₁₆(16 x/G)³². Checked at the 31 interior bins (0 Hz and Nyquist have ν = 8):
    - it bounds G from above: P(any bin below G) = 31 F₁₆(16)³² = 1.3e-7;
    - it lies below the (1 − 1e-6/31) quantile of the maximum, 4.7 G (Bonferroni: 1e-6);
    - the band mean of maximax/G is the expected maximum, 1.872, within 5 standard errors
      (σ/√31 = 0.048 of the maximum's distribution, normal approximation: 6e-7); measured
      with this seed: 1.886, range 1.44–2.52.
    """
    dt, g, nu, n_w, n_bins = 1e-3, 2e-3, 16, 32, 31
    x = np.random.default_rng(12).standard_normal(n_w * 512)
    res = maximax_psd(
        x, dt, 0.512, overlap=0.0, segment_duration=0.064, segment_overlap=0.0, taper="boxcar"
    )
    assert (res.n_windows, res.n_averages, res.frequency_hz.size) == (n_w, 8, 33)
    ratio = res.psd[1:-1] / g

    def cdf(r):  # of maximax / G
        return stats.chi2.cdf(nu * r, nu) ** n_w

    assert n_bins * cdf(1.0) < 1e-6
    assert np.all(ratio > 1.0)
    upper = stats.chi2.ppf((1.0 - 1e-6 / n_bins) ** (1.0 / n_w), nu) / nu
    assert np.all(ratio < upper)
    mean = integrate.quad(lambda r: 1.0 - cdf(r), 0.0, 20.0)[0]
    second = integrate.quad(lambda r: 2.0 * r * (1.0 - cdf(r)), 0.0, 20.0)[0]
    std = np.sqrt(second - mean**2)
    assert abs(ratio.mean() - mean) < 5.0 * std / np.sqrt(n_bins)
    # each window's mean over the band is an unbiased estimate: the mean of all 31 × 32 values
    # is G within 5 standard errors (each value has variance G²·2/ν)
    assert abs(res.window_psd[:, 1:-1].mean() / g - 1.0) < 5.0 * np.sqrt(2 / nu / (n_w * n_bins))


@pytest.mark.parametrize("m", [3, 17])
def test_a_sine_puts_its_power_in_its_bin(m):
    """A sin(2π f₀ t) with f₀ = m Δf (a whole number of periods per window, any start):
    boxcar: bin m holds A²/(2Δf), every other bin zero (to 1e-12 of it); periodic Hann: bin m
    holds A²/(3Δf), its neighbours a quarter of it, Σ over the three bins times Δf = A²/2
    (exact for m >= 2), the rest zero; the same in every window."""
    dt, n, amp = 1e-3, 250, 3.0
    df = 1.0 / (n * dt)
    t = dt * np.arange(1337)
    x = amp * np.sin(2 * np.pi * m * df * t + 0.7)
    box = maximax_psd(x, dt, n * dt, overlap=0.3, taper="boxcar")
    expected = np.zeros(box.frequency_hz.size)
    expected[m] = amp**2 / (2 * df)
    for j in range(box.n_windows):
        np.testing.assert_allclose(
            box.window_psd[j], expected, rtol=1e-12, atol=1e-12 * expected[m]
        )
    hann = maximax_psd(x, dt, n * dt, overlap=0.3)
    expected[:] = 0.0
    expected[m], expected[m - 1], expected[m + 1] = amp**2 / (3 * df), *(amp**2 / (12 * df),) * 2
    np.testing.assert_allclose(hann.psd, expected, rtol=1e-12, atol=1e-12 * expected[m])
    assert hann.psd[m - 1 : m + 2].sum() * df == pytest.approx(amp**2 / 2, rel=1e-12)


@settings(max_examples=40, deadline=None)
@given(
    n_windows=st.integers(1, 6),
    n_window=st.integers(8, 64),
    shift=st.integers(-7, 7),
    taper=st.sampled_from(["hann", "boxcar"]),
    seed=st.integers(0, 2**32 - 1),
)
def test_invariant_to_a_shift_by_whole_windows(n_windows, n_window, shift, taper, seed):
    """A record periodic over its n_windows whole, non-overlapping windows, shifted (circularly)
    by whole windows: the windows are the same ones in another order, so the maximax is the
    same to round-off (1e-12)."""
    x = np.random.default_rng(seed).standard_normal(n_windows * n_window)
    dt = 1e-2
    a = maximax_psd(x, dt, n_window * dt, overlap=0.0, taper=taper)
    b = maximax_psd(np.roll(x, shift * n_window), dt, n_window * dt, overlap=0.0, taper=taper)
    np.testing.assert_allclose(b.psd, a.psd, rtol=1e-12, atol=1e-14 * a.psd.max())


@settings(max_examples=40, deadline=None)
@given(
    c=st.floats(1e-3, 1e3) | st.floats(-1e3, -1e-3),
    overlap=st.floats(0.0, 0.9),
    seed=st.integers(0, 2**32 - 1),
)
def test_scaling_by_c_scales_the_maximax_by_c_squared(c, overlap, seed):
    """maximax(c x) = c² maximax(x), to 1e-12."""
    x = np.random.default_rng(seed).standard_normal((2, 300))
    a = maximax_psd(x, 1e-3, 0.05, overlap=overlap, segment_duration=0.02)
    b = maximax_psd(c * x, 1e-3, 0.05, overlap=overlap, segment_duration=0.02)
    np.testing.assert_allclose(b.psd, c**2 * a.psd, rtol=1e-12, atol=1e-14 * c**2 * a.psd.max())


@settings(max_examples=60, deadline=None)
@given(
    n_time=st.integers(2, 5000),
    fraction=st.floats(0.0, 1.0),
    overlap=st.floats(0.0, 0.95),
)
def test_windows_cover_the_record_with_at_least_the_overlap(n_time, fraction, overlap):
    """The first window starts at 0, the last ends at the last sample, hops are at most
    (1 − overlap) n_window (+1 sample of rounding) and at least 0."""
    n_window = max(1, round(fraction * n_time))
    s = sliding_windows(n_time, n_window, overlap)
    assert s[0] == 0 and s[-1] + n_window == n_time
    assert np.all(np.diff(s) >= 0)
    assert np.all(np.diff(s) <= (1.0 - overlap) * n_window + 1.0)


def test_bad_arguments_name_themselves():
    x = np.zeros(100)
    with pytest.raises(ConfigError, match=r"window_duration = 0.2 s .*\[0.002, 0.1\] s"):
        maximax_psd(x, 1e-3, 0.2)
    with pytest.raises(ConfigError, match="window_duration"):
        maximax_psd(x, 1e-3, 0.0)
    with pytest.raises(ConfigError, match="overlap"):
        maximax_psd(x, 1e-3, 0.05, overlap=1.0)
    with pytest.raises(ConfigError, match="segment_duration"):
        maximax_psd(x, 1e-3, 0.05, segment_duration=0.06)
    with pytest.raises(ConfigError, match="segment_overlap"):
        maximax_psd(x, 1e-3, 0.05, segment_overlap=-0.1)
    with pytest.raises(ConfigError, match="taper"):
        maximax_psd(x, 1e-3, 0.05, taper="kaiser")
    with pytest.raises(ConfigError, match="time_step"):
        maximax_psd(x, -1e-3, 0.05)
    with pytest.raises(ConfigError, match="history must be finite"):
        maximax_psd(np.full(100, np.nan), 1e-3, 0.05)
