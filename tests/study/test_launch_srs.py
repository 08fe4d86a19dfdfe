"""Shock response spectra (rpvuq.study.launch_srs) against closed forms.

- A step of base acceleration A: the absolute acceleration of the oscillator is the step response
  of (2 zeta wn s + wn^2) / (s^2 + 2 zeta wn s + wn^2), whose maximum is computed here from its
  closed form on a fine grid (a second method: continuous time against the recursive filter).
- A sine at the natural frequency, long against the decay time 1/(zeta wn): the steady amplitude
  A sqrt(1 + (2 zeta)^2) / (2 zeta) = A Q sqrt(1 + 1/Q^2).
- A slow sine seen by a stiff oscillator (f_n 100 x the input): the base's own peak, to the
  transmissibility 1 + O((f/f_n)^2).
"""

import numpy as np
import pytest

from rpvuq.errors import ConfigError
from rpvuq.study.launch_srs import (
    interpolate_log,
    load_qualification_psd,
    psd_margin_db,
    qualification_margin_db,
    shock_response_spectrum,
    srs_frequencies,
)


def _step_peak(fn, q):
    zeta = 0.5 / q
    wn = 2 * np.pi * fn
    wd = wn * np.sqrt(1 - zeta**2)
    t = np.linspace(0.0, 5.0 / fn, 200_001)
    # absolute acceleration of the mass for a unit base acceleration step (closed form)
    e = np.exp(-zeta * wn * t)
    y = 1.0 - e * (np.cos(wd * t) - (zeta * wn / wd) * np.sin(wd * t))
    return float(np.abs(y).max())


@pytest.mark.parametrize("q", [10.0, 5.0])
def test_step_against_the_closed_form(q):
    dt, fn = 1e-4, 10.0
    a = np.ones(20_000)
    a[0] = 0.0  # at rest, then the step (linear over the first sample)
    srs = shock_response_spectrum(a, dt, [fn], q)[0]
    # the one-sample ramp delays the step by dt/2: relative error O((wn dt)^2) ~ 4e-5
    assert abs(srs / _step_peak(fn, q) - 1.0) < 1e-3


def test_resonant_sine_reaches_q_times_the_input():
    dt, fn, q = 2.5e-4, 20.0, 10.0
    t = np.arange(0.0, 8.0, dt)
    srs = shock_response_spectrum(np.sin(2 * np.pi * fn * t), dt, [fn], q)[0]
    assert abs(srs / (q * np.sqrt(1 + 1 / q**2)) - 1.0) < 2e-3


def test_stiff_oscillator_follows_the_base():
    dt = 2.5e-4
    t = np.arange(0.0, 2.0, dt)
    a = 3.0 * np.sin(2 * np.pi * 2.0 * t) * np.sin(np.pi * t / 2.0) ** 2
    srs = shock_response_spectrum(a, dt, [200.0], 10.0)[0]
    assert abs(srs / np.abs(a).max() - 1.0) < 1e-3


def test_batches_frequencies_and_the_margin():
    f = srs_frequencies(5.0, 500.0)
    assert f[0] == 5.0 and f[-1] == 500.0 and f.size == 81  # 80 twelfth-octaves, and the top
    rng = np.random.default_rng(0)
    x = rng.standard_normal((2, 3, 4000))
    both = shock_response_spectrum(x, 2.5e-4, f, 10.0)
    one = shock_response_spectrum(x[1, 2], 2.5e-4, f, 10.0)
    assert both.shape == (2, 3, f.size) and np.array_equal(both[1, 2], one)
    assert np.allclose(shock_response_spectrum(2.0 * x, 2.5e-4, f, 10.0), 2.0 * both)
    qual = interpolate_log([1.0, 1000.0], [1.0, 1000.0], f)
    np.testing.assert_allclose(qual, f, rtol=1e-12)
    np.testing.assert_allclose(qualification_margin_db(qual / 10.0, qual), 20.0)
    with pytest.raises(
        ConfigError, match=r"frequency_hz: expected frequencies in \(0, 1/\(8 dt\)\]"
    ):
        shock_response_spectrum(x, 1e-3, [200.0])
    with pytest.raises(ConfigError, match=r"q = 0.1 is out of range"):
        shock_response_spectrum(x, 1e-3, [10.0], 0.1)


def test_qualification_psd_table_and_its_margin(tmp_path):
    """A PSD table read log-log (a power law of slope 3 dB/octave, f¹, is exact), NaN outside it;
    the margin is a power ratio: a PSD a tenth of the qualification is 10 dB below it."""
    good = tmp_path / "q.csv"
    good.write_text("# a comment\nfrequency_hz, psd\n10, 0.01\n1000, 1.0\n")
    f, g = load_qualification_psd(good)
    at = interpolate_log(f, g, [5.0, 20.0, 640.0, 2000.0])
    np.testing.assert_allclose(at[1:3], [0.02, 0.64], rtol=1e-12)
    assert np.isnan(at[0]) and np.isnan(at[3])
    np.testing.assert_allclose(psd_margin_db(at[1:3] / 10.0, at[1:3]), 10.0, rtol=1e-12)
    bad = tmp_path / "bad.csv"
    bad.write_text("frequency_hz, psd\n10, 0.01\n20, x\n")
    with pytest.raises(ConfigError, match=r"line 3: expected 'frequency_hz, psd'"):
        load_qualification_psd(bad)


@pytest.fixture(scope="module")
def toy_launch():
    """A prepared launch with all six sources on the toy bodies (1 ms clock, 100 Hz band)."""
    import rpvuq.study.launch as module
    from rpvuq.config import parse_case
    from rpvuq.constants import SOURCES

    from .toys import toy_model

    every = {name: True for name in SOURCES}
    every["rocket_exhaust"] = {"correlation": "full"}
    data = {
        "case": {"kind": "launch", "name": "toy_all"},
        "rails": {"kind": "sine", "amplitude": 1e-3, "wavelength": 1.5},
        "contact": {"stiffness": 2e7},
        "solver": {"time_step": 1e-3, "vehicle_modes": 10, "launcher_modes": 6, "tolerance": 1e-6},
        "sources": every,
        "analysis": {"band_hz": 100.0},
    }
    saved = module.load_model
    module.load_model = toy_model
    try:
        with pytest.warns(UserWarning, match="free_basis reaches"):
            return module.prepare_launch(parse_case(data))
    finally:
        module.load_model = saved


@pytest.mark.parametrize(
    "levels",
    [
        {},
        {"initial_transient": 2.0, "release": 0.25, "engine": 3.0},
        {"initial_transient": 1.7, "release": 0.3, "rocket_exhaust": 0.6},
        {"initial_transient": 0.0, "track_unevenness": 0.5},
    ],
)
def test_spectra_kept_across_runs_are_those_of_the_runs_histories(toy_launch, levels):
    """The set-up keeps the SRS and maximax PSD of the sources that change only by their level
    (the transients; the VSI sources of the case's own run) and scales them; a run's Dataset
    must hold the spectra of its own histories as computed afresh: bit for bit at level 1 and
    at levels that are powers of 2 (exact scaling), to round-off otherwise (the SRS bound of
    tests/spectral/test_srs.py, 8 eps / (ζ ω_min Δt); the PSD: an FFT's round-off,
    ~eps log2(n) per bin, times 64)."""
    from rpvuq.spectral import maximax_psd

    setup = toy_launch
    ds = setup.run(levels=levels, seeds={"engine": 5})
    assert {"initial_transient", "release"} <= set(setup.spectra)
    if "track_unevenness" not in levels:
        assert {"track_unevenness", "launcher_feedback"} <= set(setup.spectra)
    dt, f, a = setup.clock.dt, ds["frequency"].values, ds.attrs
    x = ds["acceleration"].values
    srs = shock_response_spectrum(x, dt, f, a["srs_q"])
    both = maximax_psd(x, dt, a["psd_window"], overlap=a["psd_overlap"])
    keep = np.isin(both.frequency_hz, ds["psd_frequency"].values)
    psd = both.psd[..., keep]
    srs_tol = 8.0 * np.finfo(float).eps / ((0.5 / a["srs_q"]) * 2 * np.pi * f.min() * dt)
    psd_tol = 64.0 * np.finfo(float).eps * np.log2(round(a["psd_window"] / dt))
    for i, name in enumerate(ds["source"].values):
        level = levels.get(str(name), 1.0)
        got_srs, got_psd = ds["srs"].values[i], ds["maximax_psd"].values[i]
        if level == 0.0 or np.log2(level) % 1 == 0:  # exact scaling
            assert np.array_equal(got_srs, srs[i]), name
            assert np.array_equal(got_psd, psd[i]), name
        else:
            assert np.abs(got_srs - srs[i]).max() <= srs_tol * srs[i].max(), name
            assert np.abs(got_psd - psd[i]).max() <= psd_tol * psd[i].max(), name
    whole = shock_response_spectrum(ds["combined_acceleration"].values, dt, f, a["srs_q"])
    assert np.array_equal(ds["combined_srs"].values, whole)
