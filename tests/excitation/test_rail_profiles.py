"""Rail profiles, the RailSet, CSV files and the support motion at the wheels.

References: closed-form derivatives of sines; the chain rule for R(x(t)) with x = x0 + a t²/2,
v = a t (D²R/Dt² = a R' + v² R''); finite differences in time; a hand-written CSV.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import signal

from rpvuq.errors import ConfigError
from rpvuq.excitation import (
    HermiteGridProfile,
    RailSet,
    SplineProfile,
    TrigSeriesProfile,
    fra_psd,
    generate_rail_set,
    load_rail_set,
    read_rail_csv,
    support_motion_of_wheels,
    wheel_support_motion,
    write_rail_csv,
)
from rpvuq.excitation.rail_profiles import DEFAULT_RAIL_FILE
from rpvuq.models.body import RAILS, WHEELS, Wheel, rail_of_wheel

A_EXIT = 40.0**2 / (2 * 14.0)  # 57.14 m/s²: rest -> 40 m/s over 14 m


def _sine(amp, k, phase):
    return TrigSeriesProfile([k], [amp * np.sin(phase)], [amp * np.cos(phase)])  # A sin(kx+θ)


def test_sine_support_acceleration_closed_form():
    """R = A sin(κx + θ), x = x0 + a t²/2 from rest: R̈ = A[κ a cos φ − κ² a² t² sin φ]."""
    amp, k, th = 2e-4, 2 * np.pi / 0.8, 0.3
    t = np.linspace(0.0, np.sqrt(2 * 14.0 / A_EXIT), 4001)
    offsets = np.array([0.0, -1.2])  # front and rear wheel on the rail, 1.2 m apart
    x0 = 1.5 + offsets
    x = x0[:, None] + 0.5 * A_EXIT * t**2
    v, a = A_EXIT * t, np.full_like(t, A_EXIT)
    phi = k * x + th
    ref_r = amp * np.sin(phi)
    ref_v = amp * k * v * np.cos(phi)
    ref_a = amp * (k * a * np.cos(phi) - k**2 * v**2 * np.sin(phi))
    xs = np.linspace(0.0, 16.0, 1601)
    profiles = {
        "series": (_sine(amp, k, th), 1e-12),
        "hermite": (HermiteGridProfile(0.0, 0.01, *_sine(amp, k, th).evaluate(xs)), 1e-6),
        "spline": (SplineProfile(xs, amp * np.sin(k * xs + th), smoothing="none"), 2e-3),
    }
    for prof, tol in profiles.values():
        rs = RailSet({"port_top": prof})
        r, dr, ddr = wheel_support_motion(rs, ["port_top", "port_top"], x, v, a)
        assert r.shape == dr.shape == ddr.shape == x.shape
        scale = np.max(np.abs(ref_a))
        np.testing.assert_allclose(r, ref_r, atol=tol * amp)
        np.testing.assert_allclose(dr, ref_v, atol=tol * np.max(np.abs(ref_v)))
        np.testing.assert_allclose(ddr, ref_a, atol=tol * scale)
    # time lag: the rear wheel sees what the front wheel saw when it was at the same x
    r, _, _ = wheel_support_motion(
        RailSet({"port_top": _sine(amp, k, th)}), ["port_top"] * 2, x, v, a
    )
    t_front = np.sqrt(2 * (x[1] - x0[0]) / A_EXIT, where=x[1] >= x0[0], out=np.full_like(t, np.nan))
    ok = np.isfinite(t_front)
    np.testing.assert_allclose(r[1, ok], np.interp(t_front[ok], t, r[0]), atol=2e-3 * amp)
    # the support acceleration grows to ≈ (κ v)² A = 19.7 m/s² at 40 m/s for this 0.8 m sine
    bound = amp * (k**2 * 40.0**2 + k * A_EXIT)
    assert 0.95 * bound < scale <= bound


def test_support_acceleration_matches_time_differences():
    """D²R/Dt² of a generated rail against second differences of R(x(t)) in time."""
    rs = generate_rail_set(fra_psd(6, scale=0.1), None, 16.0, 0.01, np.random.default_rng(0))
    t = np.linspace(0.0, 0.6, 60001)
    dt = t[1] - t[0]
    x = np.stack([0.5 + 0.5 * A_EXIT * t**2, 0.5 + 0.5 * A_EXIT * t**2 + 0.7])
    v = A_EXIT * t
    r, dr, ddr = wheel_support_motion(rs, ["port_side", "starboard_bottom"], x, v, A_EXIT)
    fd1 = np.gradient(r, dt, axis=1)
    fd2 = (r[:, 2:] - 2 * r[:, 1:-1] + r[:, :-2]) / dt**2
    np.testing.assert_allclose(fd1[:, 1:-1], dr[:, 1:-1], atol=1e-4 * np.abs(dr).max())
    np.testing.assert_allclose(fd2, ddr[:, 1:-1], atol=2e-3 * np.abs(ddr).max())


def test_support_motion_of_body_wheels():
    wheels = [
        Wheel(
            name=w,
            rail=rail_of_wheel(w),
            node=i,
            direction=1 if "side" in w else 2,
            normal=1.0,
            x=(1.0 if w.endswith("front") else -1.0),
        )
        for i, w in enumerate(WHEELS)
    ]
    rs = generate_rail_set(fra_psd(6, scale=0.1), None, 16.0, 0.01, np.random.default_rng(1))
    s = np.linspace(2.0, 14.0, 50)
    v = np.linspace(10.0, 40.0, 50)
    got = support_motion_of_wheels(rs, wheels, s, v, A_EXIT)
    assert got[2].shape == (12, 50)
    for i, w in enumerate(wheels):
        _, r1, r2 = rs.evaluate(w.rail, s + w.x)
        np.testing.assert_allclose(got[2][i], A_EXIT * r1 + v**2 * r2, rtol=1e-12)
    with pytest.raises(ConfigError, match="n_wheels"):
        wheel_support_motion(rs, ["port_top"], np.zeros((2, 5)), 0.0, 0.0)
    with pytest.raises(ConfigError, match="rail"):
        rs.evaluate("middle", 1.0)


@settings(max_examples=30, deadline=None)
@given(
    amp=st.floats(1e-6, 1e-2),
    wavelength=st.floats(0.2, 40.0),
    phase=st.floats(0.0, 2 * np.pi),
    x=st.floats(-5.0, 25.0),
)
def test_sine_derivatives_exact(amp, wavelength, phase, x):
    k = 2 * np.pi / wavelength
    r, r1, r2 = _sine(amp, k, phase).evaluate(np.array([x]))
    assert r[0] == pytest.approx(amp * np.sin(k * x + phase), abs=1e-12 * amp)
    assert r1[0] == pytest.approx(amp * k * np.cos(k * x + phase), abs=1e-12 * amp * k)
    assert r2[0] == pytest.approx(-amp * k * k * np.sin(k * x + phase), abs=1e-11 * amp * k * k)


@settings(max_examples=20, deadline=None)
@given(wavelength=st.floats(0.25, 30.0), phase=st.floats(0.0, 2 * np.pi))
def test_hermite_grid_reproduces_a_sine(wavelength, phase):
    """Quintic Hermite through exact R, R', R'' at 0.01 m: R'' within 1e-3 of κ²A even for the
    shortest wavelength of the default band (κh = 0.25)."""
    k = 2 * np.pi / wavelength
    xs = np.linspace(0.0, 16.0, 1601)
    h = HermiteGridProfile(0.0, 0.01, *_sine(1.0, k, phase).evaluate(xs))
    xq = np.linspace(0.0, 16.0, 777) + 0.0031
    xq = xq[xq <= 16.0]
    got = h.evaluate(xq)
    ref = _sine(1.0, k, phase).evaluate(xq)
    assert np.max(np.abs(got[0] - ref[0])) < 1e-7
    assert np.max(np.abs(got[2] - ref[2])) < 1e-3 * k * k


@pytest.mark.parametrize(
    "noise,rules",
    [
        (1e-6, {0.2: 0.3, "gcv": 0.4}),  # measured 0.21, 0.32
        (5e-6, {0.3: 0.6, "gcv": 0.6}),  # measured 0.48, 0.51
    ],
)
def test_smoothing_spline_keeps_noise_out_of_curvature(noise, rules):
    """A generated rail (0.25 mm RMS, wavelengths 32–0.25 m, no defects) + white noise at
    0.01 m. Interpolated, R'' is ~50 × (1 µm) or ~250 × (5 µm) its own RMS off; smoothed (a
    cut-off just above the band or GCV) its RMS error is below the stated fraction of RMS R''
    (what is lost is signal above the cut-off, where noise dominates), and below 0.1 once both
    are low-passed at 8 rad/m (0.8 m: 50 Hz at 40 m/s)."""
    rs = generate_rail_set(
        fra_psd(6, scale=0.1), None, 16.0, 0.01, np.random.default_rng(2), rails=("port_top",)
    )
    x = np.linspace(0.0, 16.0, 1601)
    r, _, r2 = rs.evaluate("port_top", x)
    noisy = r + np.random.default_rng(1).normal(0.0, noise, x.size)
    inner = (x > 0.5) & (x < 15.5)
    b, a = signal.butter(4, 8.0 / (np.pi / 0.01))  # low-pass at 8 rad/m (Nyquist π/Δx)

    def err(q2, lowpass=False):
        ref = r2
        if lowpass:
            q2, ref = signal.filtfilt(b, a, q2), signal.filtfilt(b, a, r2)
        return np.sqrt(np.mean((q2 - ref)[inner] ** 2)) / np.std(ref[inner])

    raw = SplineProfile(x, noisy, smoothing="none").evaluate(x)[2]
    assert err(raw) > 40 * noise / 1e-6
    for rule, tol in rules.items():
        q = SplineProfile(x, noisy, smoothing=rule).evaluate(x)
        assert err(q[2]) < tol
        assert err(q[2], lowpass=True) < 0.1
        assert np.sqrt(np.mean((q[0] - r)[inner] ** 2)) < noise  # height below the noise


def test_cutoff_rule_transfer():
    """Cut-off wavelength λ_s: a sine at λ_s comes out at half amplitude, at 4 λ_s intact."""
    xs = np.linspace(0.0, 16.0, 1601)
    inner = (xs > 4) & (xs < 12)
    for lam in (0.25, 1.0):
        for wl, expect, tol in ((lam, 0.5, 0.01), (4 * lam, 1.0, 0.005)):
            sp = SplineProfile(xs, np.sin(2 * np.pi / wl * xs), smoothing=lam)
            assert np.max(np.abs(sp.evaluate(xs)[0][inner])) == pytest.approx(expect, abs=tol)
    # the rule assumes uniform spacing: on random stations of the same mean spacing a sine at
    # λ_s keeps ~0.65 of its amplitude (documented in the module docstring)
    xr = np.sort(np.random.default_rng(0).uniform(0.0, 16.0, 1601))
    sp = SplineProfile(xr, np.sin(2 * np.pi / 0.3 * xr), smoothing=0.3)
    amp = np.max(np.abs(sp.evaluate(np.linspace(4.0, 12.0, 2000))[0]))
    assert 0.6 < amp < 0.7


def test_spline_outside_continues_along_tangent():
    xs = np.linspace(0.0, 16.0, 161)
    sp = SplineProfile(xs, 1e-4 * np.sin(xs), smoothing="none")
    r, r1, r2 = sp.evaluate(np.array([16.0, 17.0, -1.0]))
    assert r[1] == pytest.approx(r[0] + r1[0], rel=1e-12)
    assert r1[1] == pytest.approx(r1[0]) and r2[1] == 0.0 and r2[2] == 0.0


def test_csv_round_trip_units_and_missing(tmp_path):
    p = tmp_path / "rails.csv"
    p.write_text(
        "x [m],port_top [mm],starboard_side [um]\n"
        + "\n".join(f"{0.1 * i:.1f},{0.01 * i:.3f},{'' if i == 3 else 5 * i}" for i in range(20))
        + "\n"
    )
    x, z = read_rail_csv(p)
    assert list(z) == ["port_top", "starboard_side"]
    np.testing.assert_allclose(z["port_top"], 1e-5 * np.arange(20))
    assert np.isnan(z["starboard_side"][3])
    assert z["starboard_side"][4] == pytest.approx(20e-6)
    rs = load_rail_set(p, smoothing="none")
    assert rs.rails == ("port_top", "starboard_side") and rs.kind == "measured"
    assert rs.evaluate("port_top", 0.75)[0] == pytest.approx(7.5e-5)
    q = tmp_path / "out.csv"
    write_rail_csv(q, x, {"port_top": z["port_top"]})
    assert q.read_text().splitlines()[0] == "x [m],port_top [m]"
    np.testing.assert_allclose(read_rail_csv(q)[1]["port_top"], z["port_top"], atol=1e-9)
    # resampling: a RailSet written at another spacing reads back as its own evaluation
    r2 = tmp_path / "resampled.csv"
    rs.to_csv(r2, spacing=0.05)
    xr, zr = read_rail_csv(r2)
    assert xr.size == 39 and xr[-1] == pytest.approx(1.9)
    np.testing.assert_allclose(
        zr["starboard_side"], rs.evaluate("starboard_side", xr)[0], atol=1e-9
    )


@pytest.mark.parametrize(
    "header,match",
    [
        ("x [m],middle [m]", "rail columns"),
        ("x [m],port_top [ft]", "unit"),
        ("port_top [m],x [m]", "first column"),
    ],
)
def test_csv_errors(tmp_path, header, match):
    p = tmp_path / "bad.csv"
    p.write_text(header + "\n" + "\n".join(f"{i},{i}" for i in range(10)) + "\n")
    with pytest.raises(ConfigError, match=match):
        read_rail_csv(p)


_ROWS = "\n".join(f"{i},{i}" for i in range(8))


@pytest.mark.parametrize(
    "text,match",
    [
        # no units: the file and the column are named
        ("x,port_top\n" + _ROWS, r"bad\.csv: column 1 'x': unit '' is not accepted"),
        ("x [m],port_top\n" + _ROWS, r"bad\.csv: column 2 'port_top': unit"),
        # semicolons (a spreadsheet's export with a decimal comma)
        ("x [m];port_top [m]\n" + _ROWS.replace(",", ";"), r"bad\.csv: line 1 .*semicolons"),
        # ragged rows: too few and too many cells, with the file's line number
        ("x [m],port_top [m]\n" + _ROWS + "\n9\n", r"bad\.csv: line 10 has 1 cells.*2"),
        ("x [m],port_top [m]\n" + _ROWS.replace("3,3", "3,3,3"), r"line 5 has 3 cells"),
        # a non-number cell: line and column
        (
            "x [m],port_top [m]\n" + _ROWS + "\n9,abc\n",
            r"bad\.csv: line 10, column 'port_top \[m\]': 'abc' is not a finite number",
        ),
        # an infinite cell is not a missing sample (only empty / nan are)
        (
            "x [m],port_top [m]\n" + _ROWS + "\n9,inf\n",
            r"line 10, column 'port_top \[m\]': 'inf' is not a finite number",
        ),
        # a cell over the csv module's field limit: an error, not a traceback, and not echoed
        ("x [m],port_top [m]\n" + _ROWS + "\n9," + "1" * 140_000 + "\n", r"not a rail CSV"),
        # x not increasing: the line where it stops increasing
        ("x [m],port_top [m]\n" + _ROWS.replace("5,5", "4,5"), r"bad\.csv: line 7: x = 4"),
        ("", r"bad\.csv: empty"),
        ("x [m],port_top [m]\n0,0\n1,1\n", r"bad\.csv: 2 rows of data"),
    ],
)
def test_csv_errors_name_file_line_and_column(tmp_path, text, match):
    p = tmp_path / "bad.csv"
    p.write_text(text, encoding="utf-8")
    with pytest.raises(ConfigError, match=match):
        load_rail_set(p, smoothing="none")


def test_csv_rail_with_too_few_samples_and_bom(tmp_path):
    p = tmp_path / "few.csv"
    p.write_text(
        "x [m],port_top [m],port_side [m]\n"
        + "\n".join(f"{i},{i * 1e-3},{i * 1e-3 if i < 3 else ''}" for i in range(8))
        + "\n"
    )
    with pytest.raises(ConfigError, match=r"few\.csv: rail 'port_side' has 3 valid samples.*>= 5"):
        load_rail_set(p, smoothing="none")
    assert load_rail_set(p, smoothing="none", rails=["port_top"]).rails == ("port_top",)
    # a UTF-8 byte order mark (spreadsheet export) is not part of the first column's name
    q = tmp_path / "bom.csv"
    q.write_text("\ufeffx [m],port_top [mm]\n" + _ROWS + "\n", encoding="utf-8")
    x, z = read_rail_csv(q)
    np.testing.assert_allclose(x, np.arange(8.0))
    np.testing.assert_allclose(z["port_top"], 1e-3 * np.arange(8))
    with pytest.raises(ConfigError, match="smoothing"):
        load_rail_set(q, smoothing=None)


def _make_rail_profiles():
    """experiments/rails/make_rail_profiles.py, the script that wrote the bundled set."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "experiments" / "rails" / "make_rail_profiles.py"
    spec = importlib.util.spec_from_file_location("_make_rail_profiles", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_bundled_rail_set():
    """data/rails: six dissimilar rails over [0, 16] m, a fraction of a millimetre RMS."""
    rs = load_rail_set()
    assert rs.rails == RAILS and rs.x_range == (0.0, 16.0) and rs.kind == "measured"
    x = np.linspace(0.0, 16.0, 1601)
    prof = rs.sample(x)  # (6, 3, n)
    rms = prof[:, 0].std(axis=1)
    assert np.all((rms > 0.1e-3) & (rms < 1e-3))
    iu = np.triu_indices(6, 1)
    corr = np.corrcoef(prof[:, 0])[iu]  # correlated through the long waves, not equal
    assert np.all((corr > 0.5) & (corr < 0.995))
    curv = np.corrcoef(prof[:, 2])[iu]  # curvature: dissimilar
    assert np.all(np.abs(curv) < 0.9)
    assert np.all(np.isfinite(prof))


def test_bundled_rail_set_keeps_the_curvature_of_its_clean_field():
    """The bundled CSV is what make_rail_profiles() writes (its seed), and the default
    smoothing of load_rail_set keeps the clean field's curvature: per rail, std of the smoothed
    R'' / std of the clean R'' in [0.8, 1.0] (measured 0.83–0.90; below 1: the defects' edges
    above the 52 rad/m cut-off are lost), correlation > 0.85 (0.89–0.97), and the peak support
    acceleration at port_top over the 0 → 40 m/s run within 10 % of the clean field's (48.4 vs
    48.3 m/s²). With the former 5 µm noise and 0.3 m cut-off the ratios were 0.35–0.55."""
    mk = _make_rail_profiles()
    xs, clean, measured = mk.make_rail_profiles()
    xf, zf = read_rail_csv(DEFAULT_RAIL_FILE)
    np.testing.assert_allclose(xf, xs, atol=1e-12)
    for r in RAILS:  # the file holds the script's output (9 decimals in m)
        np.testing.assert_allclose(zf[r], measured[r], atol=1e-9)
    rs = load_rail_set()
    x = np.linspace(0.0, 16.0, 1601)
    for r in RAILS:
        c2, d2 = clean.evaluate(r, x)[2], rs.evaluate(r, x)[2]
        assert 0.8 <= d2.std() / c2.std() <= 1.0, r
        assert np.corrcoef(c2, d2)[0, 1] > 0.85, r
    t = np.linspace(0.0, 40.0 / A_EXIT, 20001)
    xw = (1.0 + 0.5 * A_EXIT * t**2)[None]
    peaks = [
        np.abs(wheel_support_motion(s, ["port_top"], xw, A_EXIT * t, A_EXIT)[2]).max()
        for s in (rs, clean)
    ]
    assert peaks[0] == pytest.approx(peaks[1], rel=0.1)


def test_shaped_profile_envelope_ramp_against_finite_differences():
    """ShapedProfile's product rule (eR)'' = e''R + 2e'R' + eR'' on an enveloped rail without
    defects, in the envelope's ramp (10-16 m, ×1 -> ×1.6), against central differences
    (h = 1e-4 m) relative to that rail's own max |R''| there: measured 2.7e-7 (R'') and 6.5e-8
    (R'); asserted 2e-5 and 1e-6. The cross term 2e'R' is 9 % of max |R''| here (e'R' alone,
    the factor 2 dropped, would be off by 4.6 %), so the check sees it."""
    from rpvuq.excitation import SmoothStepEnvelope
    from rpvuq.excitation.rail_profiles import ShapedProfile

    psd = fra_psd(6, scale=0.1)
    env = SmoothStepEnvelope(10.0, 16.0, 1.0, 1.6)
    rng = np.random.default_rng(4)
    rs = generate_rail_set(psd, None, 16.0, 0.01, rng, envelope=env)  # as the defects test
    p = rs.profile("port_side")
    assert isinstance(p, ShapedProfile) and p.defects == ()
    h = 1e-4
    x = np.linspace(10.0, 15.9, 1181)
    r0, r1, r2 = p.evaluate(x)
    rp, rm = p.evaluate(x + h)[0], p.evaluate(x - h)[0]
    assert np.max(np.abs((rp - 2 * r0 + rm) / h**2 - r2)) < 2e-5 * np.max(np.abs(r2))
    assert np.max(np.abs((rp - rm) / (2 * h) - r1)) < 1e-6 * np.max(np.abs(r1))
    _, b1, _ = p.base.evaluate(x)
    assert np.max(np.abs(2 * env.evaluate(x)[1] * b1)) > 0.05 * np.max(np.abs(r2))


def test_invalid_inputs_raise(tmp_path):
    from rpvuq.excitation import CosineDefect, SmoothStepEnvelope

    with pytest.raises(ConfigError, match="does not exist"):
        load_rail_set(tmp_path / "missing.csv")
    with pytest.raises(ConfigError, match="x_end"):
        SmoothStepEnvelope(16.0, 10.0)
    with pytest.raises(ConfigError, match="length"):
        CosineDefect(1.0, 0.0, 1e-4)
    with pytest.raises(ConfigError, match="smoothing"):
        SplineProfile(np.arange(10.0), np.zeros(10), smoothing="lots")
    with pytest.raises(ConfigError, match="increasing"):
        SplineProfile(np.arange(10.0)[::-1], np.zeros(10))
    with pytest.raises(ConfigError, match="rails"):
        RailSet({"middle": SplineProfile(np.arange(10.0), np.zeros(10))})


@pytest.mark.parametrize(
    ("smoothing", "message"),
    [("bogus", "'gcv', 'none' or a cut-off"), (-0.1, "accepted: > 0"), (float("nan"), "> 0")],
)
def test_a_bad_smoothing_rule_is_refused_when_the_profile_is_made(smoothing, message):
    """The spline is fitted when first evaluated (a checked rail file is not fitted), but its
    rule is checked at once."""
    x = np.linspace(0.0, 1.0, 8)
    with pytest.raises(ConfigError, match=message):
        SplineProfile(x, np.sin(x), smoothing=smoothing)


def test_a_rail_file_with_an_absurd_value_or_a_short_rail_is_refused_or_narrowed(tmp_path):
    """What rpvuq check reads without fitting must be what a run can use: a cell beyond the
    physical bound of rail unevenness (0.1 m) is refused naming the file and rail (it passed
    check and overflowed the run's spline before); a rail sampled over part of the file
    narrows the set's x_range to where every rail has samples (the launch's coverage check
    then refuses it, where it used to be flat past its last sample without a word)."""
    from rpvuq.excitation import load_rail_set, read_rail_csv, write_rail_csv

    x, z = read_rail_csv(DEFAULT_RAIL_FILE)
    huge = dict(z)
    huge["port_top"] = z["port_top"].copy()
    huge["port_top"][100] = 1e306
    write_rail_csv(tmp_path / "huge.csv", x, huge)
    with pytest.raises(ConfigError, match=r"huge\.csv: rail 'port_top': \|R\| up to 1e\+306 m"):
        load_rail_set(tmp_path / "huge.csv")
    short = dict(z)
    short["port_top"] = np.where(x <= 8.0, z["port_top"], np.nan)
    write_rail_csv(tmp_path / "short.csv", x, short)
    assert load_rail_set(tmp_path / "short.csv").x_range == (x[0], x[x <= 8.0][-1])
    assert load_rail_set(DEFAULT_RAIL_FILE).x_range == (x[0], x[-1])
