"""Pick-freeze Sobol indices: scipy's estimators on the same evaluations, interval coverage on
Ishigami, the G-function and grouped indices of an additive function, aggregation over time."""

import numpy as np
import pytest
import xarray as xr
from scipy.stats import sobol_indices

from rpvuq.errors import ConfigError
from rpvuq.uq import first_order, sobol, sobol_analyse, sobol_sample, total_order
from rpvuq.uq.testfunctions import (
    ISHIGAMI_PROBLEM,
    ishigami,
    ishigami_indices,
    sobol_g,
    sobol_g_indices,
    sobol_g_problem,
)


def test_same_indices_as_scipy_on_the_same_evaluations():
    """scipy.stats.sobol_indices fed f_A, f_B, f_AB of our design gives the same S1 and ST:
    the same estimators, so equal up to the round-off of means of 1024 terms of size ~f²
    (~200): atol 1e-12."""
    design = sobol_sample(ISHIGAMI_PROBLEM, 1024, seed=3)
    y = ishigami(design.x)
    f_a, f_b, f_ab = design.split(y)
    ref = sobol_indices(func={"f_A": f_a.T, "f_B": f_b.T, "f_AB": f_ab.transpose(0, 2, 1)}, n=1024)
    ds = sobol_analyse(design, y, bootstrap=0)
    np.testing.assert_allclose(ds["S1"].values, ref.first_order, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ds["ST"].values, ref.total_order, rtol=0, atol=1e-12)
    assert ds.attrs["n_evaluations"] == 1024 * 5
    np.testing.assert_allclose(first_order(f_a, f_b, f_ab)[:, 0], ref.first_order, atol=1e-12)
    np.testing.assert_allclose(total_order(f_a, f_b, f_ab)[:, 0], ref.total_order, atol=1e-12)


@pytest.mark.parametrize("interval", ["percentile", "bca"])
def test_ishigami_bounds_cover_at_their_confidence(interval):
    """20 independent studies (seeds) × 6 indices at 90 % confidence: each interval covers the
    exact value with probability >= 0.9 (the QMC estimator is more accurate than the bootstrap
    assumes), so with 120 intervals at 0.9 the count of covers is binomial with mean 108 and
    sd 3.3; fewer than 96 (3.6 sd below) fails with probability < 2e-4."""
    s1, st, _ = ishigami_indices()
    covered = 0
    for seed in range(20):
        ds = sobol(
            ishigami,
            ISHIGAMI_PROBLEM,
            256,
            seed=seed,
            bootstrap=200,
            confidence=0.9,
            interval=interval,
        )
        for name, exact in (("S1", s1), ("ST", st)):
            low, high = ds[f"{name}_low"].values, ds[f"{name}_high"].values
            covered += int(np.sum((low <= exact) & (exact <= high)))
    assert covered >= 96


def test_sobol_g_function():
    """G-function a = (0, 1, 4.5, 9, 99): exact indices inside the 99.9 % intervals of one
    study of n = 4096, and those intervals narrower than 0.25."""
    a = np.array([0.0, 1.0, 4.5, 9.0, 99.0])
    s1, st, _ = sobol_g_indices(a)
    ds = sobol(lambda x: sobol_g(x, a), sobol_g_problem(5), 4096, bootstrap=300, confidence=0.999)
    for name, exact in (("S1", s1), ("ST", st)):
        low, high = ds[f"{name}_low"].values, ds[f"{name}_high"].values
        assert np.all((low <= exact) & (exact <= high)), (name, low, exact, high)
        assert np.all(high - low < 0.25)


def test_grouped_indices_of_an_additive_function():
    """f = x1 + 2 x2 + x3 + 3 x4, x1, x2 ~ U(0, 1), x3 ~ N(0, 0.5), x4 ~ lognormal(0, 0.3):
    V1 = 1/12, V2 = 4/12, V3 = 0.25, V4 = 9 (e^{σ²} − 1) e^{σ²}; with groups {x1, x2},
    {x3, x4} S_G = ST_G = ΣV_G / ΣV. Inside the 99.9 % intervals, labelled over 'group'."""
    problem = {
        "names": ["x1", "x2", "x3", "x4"],
        "bounds": [[0, 1], [0, 1], [0, 0.5], [0, 0.3]],
        "dists": ["unif", "unif", "norm", "lognorm"],
        "groups": ["mech", "mech", "env", "env"],
    }
    v = np.array([1 / 12, 4 / 12, 0.25, 9 * (np.exp(0.09) - 1) * np.exp(0.09)])
    exact = np.array([v[:2].sum(), v[2:].sum()]) / v.sum()
    ds = sobol(lambda x: x @ [1.0, 2.0, 1.0, 3.0], problem, 2048, confidence=0.999)
    assert list(ds["group"].values) == ["mech", "env"]
    assert ds.attrs["n_evaluations"] == 2048 * 4
    for name in ("S1", "ST"):
        assert np.all(ds[f"{name}_low"].values <= exact), name
        assert np.all(exact <= ds[f"{name}_high"].values), name
    for variable in ds.data_vars.values():
        assert variable.attrs["units"] and variable.attrs["long_name"]


def test_replicates_are_what_the_bounds_are_quantiles_of():
    """replicates=True returns the bootstrap replicates: their 2.5 % and 97.5 % quantiles (numpy's
    linear rule, the bounds' own) are the percentile bounds to round-off, per output; their
    mean sits near the estimate (within the bounds)."""
    design = sobol_sample(ISHIGAMI_PROBLEM, 256, seed=3)
    y = ishigami(design.x)
    y2 = np.column_stack([y, y**2])
    ds = sobol_analyse(design, y2, bootstrap=300, replicates=True)
    for name in ("S1", "ST"):
        reps = ds[f"{name}_replicates"]
        assert reps.dims == ("bootstrap", "input", "output") and reps.shape == (300, 3, 2)
        low, high = np.quantile(reps.values, [0.025, 0.975], axis=0)
        np.testing.assert_allclose(low, ds[f"{name}_low"].values, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(high, ds[f"{name}_high"].values, rtol=1e-12, atol=1e-15)
        mean = reps.mean("bootstrap").values
        assert np.all((ds[f"{name}_low"].values <= mean) & (mean <= ds[f"{name}_high"].values))
    assert "ST_replicates" not in sobol_analyse(design, y2, bootstrap=300)


def test_outputs_over_time_and_their_aggregated_indices():
    """y(t) = cos(t) x1 + sin(t) x2 (x uniform on [0, 1], DataArray over 'time'): per step
    S1_x1(t) = cos² t, and the variance-weighted aggregate Σ cos² / Σ (cos² + sin²) = 1/n_t Σ
    cos² t. Estimates within 0.02 (n = 2048, additive: the pick-freeze error is ~1/n)."""
    t = np.linspace(0.0, 1.5, 7)
    problem = {"names": ["x1", "x2"], "bounds": [[0, 1], [0, 1]]}

    def func(x):
        y = np.cos(t) * x[:, :1] + np.sin(t) * x[:, 1:]
        da = xr.DataArray(y, dims=("sample", "time"), coords={"time": t})
        return da.assign_attrs(units="m", long_name="deflection")

    ds = sobol(func, problem, 2048, bootstrap=100)
    assert ds["S1"].dims == ("input", "time")
    np.testing.assert_allclose(ds["S1"].sel(input="x1").values, np.cos(t) ** 2, atol=0.02)
    agg = float(ds["S1_aggregated"].sel(input="x1"))
    assert agg == pytest.approx(np.mean(np.cos(t) ** 2), abs=0.02)
    assert ds["S1_aggregated_low"].sel(input="x1") <= ds["S1_aggregated_high"].sel(input="x1")
    assert "deflection" in ds["S1"].attrs["long_name"]


def test_failed_rows_are_dropped_and_counted():
    """NaN outputs drop their base row from A, B and every AB; the count is reported."""

    def func(x):
        y = ishigami(x)
        y[::50] = np.nan
        return y

    ds = sobol(func, ISHIGAMI_PROBLEM, 256, bootstrap=0)
    assert ds.attrs["n_failed"] == len(range(0, 256 * 5, 50))
    assert ds.attrs["n_used"] < 256


def test_bad_arguments():
    with pytest.raises(ConfigError, match="power of 2"):
        sobol(ishigami, ISHIGAMI_PROBLEM, 100)
    with pytest.raises(ConfigError, match="confidence"):
        sobol(ishigami, ISHIGAMI_PROBLEM, 64, confidence=95)
    with pytest.raises(ConfigError, match="interval"):
        sobol(ishigami, ISHIGAMI_PROBLEM, 64, interval="normal")
