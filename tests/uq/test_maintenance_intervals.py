"""The what-if bounds: the 5–95 % spread over the gains and the bootstrap interval of the mean.

References: the interval of a mean covers the true mean of a normal sample at its confidence
(binomial check over repeated samples), its width is about 2 z σ/√n (central limit theorem);
on a synthetic segment basis (no launch) the Dataset carries both kinds of bounds with units,
the interval of the mean inside the spread and around the mean, and the spread over the gains
equal to the draws' own quantiles.
"""

import numpy as np
import pytest
from scipy import stats

from rpvuq.config import load_case
from rpvuq.config.maintenance import INTERVALS as CONFIG_INTERVALS
from rpvuq.uq.bootstrap import INTERVALS
from rpvuq.uq.maintenance import SegmentBasis, analyse_maintenance, mean_interval


@pytest.mark.parametrize("interval", ["percentile", "bca"])
def test_the_interval_of_the_mean_covers_it_at_its_confidence(interval):
    """200 samples of 100 normal values (σ = 2): the 90 % interval holds the mean 0 in a
    fraction consistent with 0.9 (binomial, two-sided 0.1 % level), width 2 · 1.645 σ/√n to
    10 %."""
    rng = np.random.default_rng(7)
    hits, widths = 0, []
    trials = 200
    for _ in range(trials):
        x = rng.normal(0.0, 2.0, size=(100, 1))
        low, high = mean_interval(x, rng, 400, 0.9, interval)
        hits += int(low[0] <= 0.0 <= high[0])
        widths.append(high[0] - low[0])
    lo, hi = stats.binom.ppf([0.0005, 0.9995], trials, 0.9)
    assert lo <= hits <= hi
    assert np.mean(widths) == pytest.approx(2 * 1.645 * 2.0 / 10.0, rel=0.1)


def test_config_and_bootstrap_accept_the_same_intervals():
    assert CONFIG_INTERVALS == INTERVALS


BASE = """
[case]
kind = "launch"
name = "toy"
[rails]
kind = "sine"
[sources]
launcher_feedback = false
[solver]
time_step = 5e-4
"""


def _case(tmp_path, extra=""):
    (tmp_path / "base.toml").write_text(BASE)
    text = (
        '[case]\nkind = "maintenance"\nname = "bounds"\n[base]\ncase = "base.toml"\n'
        '[segments]\nlength = 4.0\nrails = ["port_top"]\nvariation = 0.3\n'
        "[method]\nsamples = 32\nbootstrap = 200\ndraws = 1024\n"
        '[[whatif]]\nname = "grind 1"\nsegments = ["port_top:1"]\ngain = 0.2\n'
        "[qualification]\nlevels = { nose = 2.0, gimbal = 3.0 }\n" + extra
    )
    (tmp_path / "m.toml").write_text(text)
    return load_case(tmp_path / "m.toml")


def _basis(case, seed=0):
    """A made-up basis of the case's 4 segments: each a burst at its own time."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 1.0, 200)
    locations = ["nose", "gimbal", "engine_mount"]
    bursts = np.exp(-(((t[None] - (np.arange(4)[:, None] + 0.5) / 4) / 0.1) ** 2))
    basis = rng.normal(size=(4, 3, 1)) * bursts[:, None, :] * np.sin(40 * t)[None, None]
    fixed = 0.05 * np.sin(13 * t)[None].repeat(3, axis=0)
    return SegmentBasis([("port_top", k) for k in range(4)], fixed, basis, locations)


@pytest.mark.parametrize("interval", ["percentile", "bca"])
def test_the_dataset_carries_both_bounds(tmp_path, interval):
    case = _case(tmp_path).with_values({"method.interval": interval})
    ds = analyse_maintenance(case, _basis(case))
    for prefix in ("baseline", "whatif", "recommended"):
        mean, low, high = (ds[f"{prefix}_{s}"] for s in ("mean", "low", "high"))
        m_low, m_high = ds[f"{prefix}_mean_low"], ds[f"{prefix}_mean_high"]
        for v in (mean, low, high, m_low, m_high):
            assert v.attrs["units"] == "m/s^2" and v.attrs["long_name"]
        assert "95 % bootstrap confidence interval of the mean" in m_low.attrs["long_name"]
        assert "5 % quantile over the gains" in low.attrs["long_name"]
        assert np.all((low <= m_low) & (m_low <= mean) & (mean <= m_high) & (m_high <= high))
    # the spread is the draws' own 5 % and 95 % quantiles; the interval about 2 z s/√n wide
    rng = np.random.default_rng(case.seed)
    draws = rng.uniform(0.7, 1.3, size=(case.draws, 4))
    values = _basis(case).evaluate(draws)
    np.testing.assert_allclose(ds["baseline_low"], np.quantile(values, 0.05, axis=0))
    np.testing.assert_allclose(ds["baseline_high"], np.quantile(values, 0.95, axis=0))
    width = ds["baseline_mean_high"] - ds["baseline_mean_low"]
    clt = 2 * 1.96 * values.std(axis=0, ddof=1) / np.sqrt(case.draws)
    np.testing.assert_allclose(width, clt, rtol=0.25)
    assert ds.attrs["interval"] == interval and ds.attrs["confidence"] == 0.95


def test_the_search_is_reported(tmp_path):
    case = _case(tmp_path)
    ds = analyse_maintenance(case, _basis(case), launches=6)
    assert ds.attrs["recommendation_proven"] == 1  # 4 segments: searched to the end
    assert ds.attrs["recommendation_subsets"] > 0 and ds.attrs["recommendation_budget"] == 20_000
    assert ds.attrs["recommendation_launches"] == 6
    f = ds.attrs["recommendation_value"]
    assert ds.attrs["recommendation_meets_requirement"] == int(f <= 1.0)
