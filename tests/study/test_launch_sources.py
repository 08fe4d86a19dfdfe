"""All six sources in one launch (rpvuq.study.launch_setup, launch_sources, launch_dataset).

The launches run on the toy bodies (tests/study/toys.py: the toy RPV+shuttle with a surface, the
toy launcher, the free toy RPV) with a 1 ms clock and a 100 Hz analysis band, so that one launch
with every source takes a few seconds. What is checked: the sources superpose (off removes
exactly its part, a doubled amplitude doubles exactly its part, the combined history is the
sum), the random sources' realisations have their spectra's RMS within the sampling scatter of
a record of that length and bandwidth, the band-limited transient peaks do not depend on the
modes kept above the band, and the run works through run_case and the CLI.
"""

import numpy as np
import pytest

from rpvuq.cli import main
from rpvuq.config import parse_case
from rpvuq.constants import SOURCES, WHEELS
from rpvuq.errors import ConfigError
from rpvuq.io import read_dataset
from rpvuq.study import launch, run_case
from rpvuq.study.launch import prepare_launch

from .toys import toy_model

# the coarse toy free RPV needs a mode above the toy RPV+shuttle's top to reach the cut-off
pytestmark = pytest.mark.filterwarnings("ignore:free_basis reaches:UserWarning")


@pytest.fixture(autouse=True)
def toy_models(monkeypatch):
    monkeypatch.setattr(launch, "load_model", toy_model)


def _data(sources=None, analysis=None):
    every = {name: True for name in SOURCES}
    every["rocket_exhaust"] = {"correlation": "full"}  # cheap on the toy; any model superposes
    return {
        "case": {"kind": "launch", "name": "toy_all"},
        "rails": {"kind": "sine", "amplitude": 1e-3, "wavelength": 1.5},
        "contact": {"stiffness": 2e7},
        "solver": {"time_step": 1e-3, "vehicle_modes": 10, "launcher_modes": 6, "tolerance": 1e-6},
        "sources": {**every, **(sources or {})},
        "analysis": {"band_hz": 100.0, **(analysis or {})},
    }


def _case(sources=None, analysis=None):
    return parse_case(_data(sources, analysis))


@pytest.fixture(scope="module")
def reference():
    import rpvuq.study.launch as module

    saved = module.load_model
    module.load_model = toy_model
    try:
        setup = prepare_launch(_case())
        return setup, setup.run()
    finally:
        module.load_model = saved


def _scale(ds):
    return float(np.abs(ds["acceleration"]).max())


def test_every_source_on_one_clock(reference):
    _, ds = reference
    assert tuple(ds["source"].values) == SOURCES
    assert ds["acceleration"].dims == ("source", "location", "time")
    assert list(ds["wheel"].values) == list(WHEELS)
    a = ds.attrs
    assert a["firing"] == 0.0 < a["first_motion"] < a["brake_contact"] < a["release"]
    assert a["release"] - a["brake_contact"] < 0.02  # the arms let go within ms of contact
    assert a["release_kind"] == "at_brake"  # constant acceleration: pressed on the arms at contact
    assert a["band_hz"] == 100.0 and a["band_low_hz"] == 0.0
    t = ds["time"].values
    acc = ds["acceleration"]
    # the initial transient acts until brake contact, the release from it, the exhaust while
    # the rockets burn; the VSI sources during the run only
    assert np.all(acc.sel(source="initial_transient").values[:, t > a["brake_contact"]] == 0)
    assert np.all(acc.sel(source="release").values[:, t < a["brake_contact"] - 1e-12] == 0)
    assert np.all(acc.sel(source="rocket_exhaust").values[:, t > a["burn_end"] + 1e-12] == 0)
    assert np.all(acc.sel(source="track_unevenness").values[:, t > a["brake_contact"]] == 0)
    for name, var in {**ds.data_vars, **ds.coords}.items():
        assert "long_name" in var.attrs, name
        if name not in ("location", "source", "wheel"):
            assert "units" in var.attrs, name
    assert list(ds["peak_kind"].values) == ["absolute"] * 4 + ["expected"] * 2


def test_the_combined_history_is_the_sum_of_its_parts(reference):
    _, ds = reference
    total = ds["acceleration"].values.sum(0)
    assert np.array_equal(ds["combined_acceleration"].values, total)
    rms = np.sqrt(np.mean(total**2, axis=-1))
    np.testing.assert_allclose(ds["combined_rms_acceleration"], rms, rtol=1e-12)


@pytest.mark.parametrize("off", ["initial_transient", "release", "engine", "rocket_exhaust"])
def test_switching_one_source_off_removes_exactly_its_contribution(reference, off):
    _, ds = reference
    without = run_case(_case({off: False}))
    assert off not in without["source"].values
    kept = [s for s in SOURCES if s != off]
    np.testing.assert_array_equal(
        without["acceleration"].values, ds["acceleration"].sel(source=kept).values
    )
    removed = ds["combined_acceleration"] - without["combined_acceleration"]
    part = ds["acceleration"].sel(source=off)
    # the sums differ by the source's history, to the round-off of summing six histories
    assert float(np.abs(removed - part).max()) <= 1e-13 * _scale(ds)


@pytest.mark.parametrize("name", ["initial_transient", "release", "engine"])
def test_doubling_one_source_doubles_its_contribution_and_nothing_else(reference, name):
    _, ds = reference
    doubled = run_case(_case({name: {"scale": 2.0}}))
    one = ds["acceleration"].sel(source=name).values
    two = doubled["acceleration"].sel(source=name).values
    assert float(np.abs(two - 2.0 * one).max()) <= 1e-12 * float(np.abs(one).max())
    np.testing.assert_allclose(
        doubled["peak_acceleration"].sel(source=name),
        2.0 * ds["peak_acceleration"].sel(source=name),
        rtol=1e-12,
    )
    others = [s for s in SOURCES if s != name]
    np.testing.assert_array_equal(
        doubled["acceleration"].sel(source=others).values,
        ds["acceleration"].sel(source=others).values,
    )


def test_levels_of_a_prepared_launch_scale_without_a_new_setup(reference):
    setup, ds = reference
    again = setup.run(levels={"rocket_exhaust": 2.0})
    np.testing.assert_allclose(
        again["acceleration"].sel(source="rocket_exhaust"),
        2.0 * ds["acceleration"].sel(source="rocket_exhaust"),
        rtol=1e-12,
    )
    np.testing.assert_array_equal(
        again["acceleration"].sel(source="release"), ds["acceleration"].sel(source="release")
    )
    with pytest.raises(ConfigError, match="levels: 'launcher_feedback' is not accepted"):
        setup.run(levels={"launcher_feedback": 2.0})


@pytest.mark.parametrize("name", ["engine", "rocket_exhaust"])
def test_realisations_have_the_rms_of_their_spectra(reference, name):
    """Each realisation's mean square over the time the source acts (T) against the spectral
    variance: a Gaussian record's sample variance scatters by 1/sqrt(B_e T) relative, B_e =
    (int G)^2 / int G^2 the statistical bandwidth; 4 sigma on the RMS (half the relative
    variance scatter), plus what the record's frequency grid cannot represent."""
    setup, ds = reference
    response = setup.random[name]
    f, g = response.frequency_hz, response.psd
    variance = np.trapezoid(g, f, axis=-1)
    bandwidth = variance**2 / np.trapezoid(g**2, f, axis=-1)
    t = ds["time"].values
    active = t <= (ds.attrs["burn_end"] if name == "rocket_exhaust" else t[-1]) + 1e-12
    duration = active.sum() * setup.clock.dt
    history = ds["acceleration"].sel(source=name).values[:, active]
    rms = np.sqrt(np.mean(history**2, axis=-1))
    expected = ds["rms_acceleration"].sel(source=name).values
    np.testing.assert_allclose(expected, response.rms, rtol=1e-12)
    tolerance = 4.0 * 0.5 / np.sqrt(bandwidth * duration) + 0.02
    assert np.all(np.abs(rms / expected - 1.0) < tolerance), (rms / expected, tolerance)


def test_random_sources_are_seeded(reference):
    setup, ds = reference
    same = setup.run()
    np.testing.assert_array_equal(same["acceleration"].values, ds["acceleration"].values)
    other = setup.run(seeds={"engine": 5})
    assert not np.array_equal(
        other["acceleration"].sel(source="engine"), ds["acceleration"].sel(source="engine")
    )


def test_initial_transient_peaks_do_not_depend_on_the_modes_above_the_band(reference):
    """Toy bodies: cut-off 2 and 4 x the 100 Hz band (about N and 2N modes): the band-limited
    initial-transient peaks agree within 5 %."""
    setup, ds = reference
    data = _data(
        {name: name == "initial_transient" for name in SOURCES}, {"max_frequency_hz": 400.0}
    )
    data["rails"] = {"kind": "smooth"}
    wide = prepare_launch(parse_case(data))
    assert wide.transient_basis.n_modes >= 1.5 * setup.transient_basis.n_modes
    a = ds["peak_acceleration"].sel(source="initial_transient").values
    b = wide.run()["peak_acceleration"].sel(source="initial_transient").values
    assert np.all(np.abs(b / a - 1.0) < 0.05), b / a


def test_release_peaks_converge_with_the_modes_on_the_bundled_models(monkeypatch):
    """The bundled RPV+shuttle and free RPV, 500 Hz band, 0.2 ms clock, mode cut-off 1000 and
    2000 Hz (RPV+shuttle 154 -> 216 modes, free RPV 126 -> 161): the band-limited release and
    initial-transient peaks agree within 5 % (measured 0.2 % and 1e-4). The raw release peak
    does not converge (engine mount 52 -> 109 m/s^2 from 1050 to 2100 Hz): the arms' force
    vanishes as a step at t*, which excites every free-RPV mode kept with an acceleration
    independent of its frequency; the band limit, with every kept mode below the clock's
    Nyquist frequency so that none aliases into the band, removes them. (About 8 s with the
    modes cached.)"""
    from rpvuq.models import load_model

    monkeypatch.setattr(launch, "load_model", load_model)
    peaks = []
    for top in (1000.0, 2000.0):
        data = {
            "case": {"kind": "launch", "name": "modes"},
            "solver": {"time_step": 2e-4},
            "sources": {
                "track_unevenness": False,
                "launcher_feedback": False,
                "initial_transient": True,
                "release": {"after": 0.05},
            },
            "analysis": {"max_frequency_hz": top},
        }
        setup = prepare_launch(parse_case(data))
        peaks.append(setup.run()["peak_acceleration"].values)
    assert np.all(np.abs(peaks[1] / peaks[0] - 1.0) < 0.05), peaks[1] / peaks[0]


def test_mode_cutoff_below_twice_the_band_is_refused_naming_the_key():
    with pytest.raises(ConfigError, match=r"analysis\.max_frequency_hz = 150\.0 .*\[200, "):
        _case(analysis={"max_frequency_hz": 150.0})
    with pytest.raises(ConfigError, match=r"analysis\.band_hz = 600 .*1/\(2 solver\.time_step\)"):
        run_case(_case(analysis={"band_hz": 600.0}))


def _toml(data, prefix=""):
    """A TOML text of nested tables of scalars (what _data holds)."""
    lines, tables = [], []
    for key, value in data.items():
        if isinstance(value, dict):
            tables.append((key, value))
        else:
            text = str(value).lower() if isinstance(value, bool) else repr(value)
            lines.append(f"{key} = {text}".replace("'", '"'))
    for key, value in tables:
        lines += ["", f"[{prefix}{key}]", _toml(value, f"{prefix}{key}.")]
    return "\n".join(lines)


def test_the_launch_runs_from_the_command_line(tmp_path, capsys):
    path = tmp_path / "toy_all.toml"
    path.write_text(_toml(_data()))
    out = tmp_path / "toy_all.nc"
    assert main(["run", str(path), "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    rows = {line.split()[0] for line in printed.splitlines()[2:] if line.strip()}
    assert set(SOURCES) <= rows  # one table row per source (in g)
    back = read_dataset(out)
    assert tuple(back["source"].values) == SOURCES
    assert back.attrs["band_hz"] == 100.0


def test_srs_of_the_launch(reference):
    """SRS per source and combined (maximax, Q = 10): the combined one is at most the sum of the
    sources' (the filter is linear, the maximum subadditive), and a source doubled doubles its
    SRS; a qualification table gives the margin in dB."""
    _, ds = reference
    assert ds["srs"].dims == ("source", "location", "frequency")
    assert ds.attrs["srs_q"] == 10.0 and float(ds["frequency"][-1]) == 100.0
    total = ds["srs"].sum("source")
    assert bool((ds["combined_srs"] <= total * (1 + 1e-12)).all())


def test_qualification_margin(tmp_path):
    table = tmp_path / "qual.csv"
    table.write_text("# flat 50 g\nfrequency_hz,acceleration\n1.0,490.3325\n1000.0,490.3325\n")
    data = _data({name: name in ("initial_transient", "engine") for name in SOURCES})
    data["rails"] = {"kind": "smooth"}
    data["analysis"]["qualification_srs"] = "qual.csv"
    ds = run_case(parse_case(data, base_dir=tmp_path))
    expected = 20 * np.log10(490.3325 / ds["combined_srs"].values)
    np.testing.assert_allclose(ds["srs_margin_db"].values, expected, rtol=1e-12)
    np.testing.assert_allclose(ds["srs_min_margin_db"].values, expected.min(-1), rtol=1e-12)


def test_thrust_driven_launch_with_every_source():
    """motion.profile = "thrust": the VSI run is on the clock from firing (held until the pin
    breaks), the exit velocity is reached at brake contact, and the other sources follow the
    same profile (first motion at its pin break, the release after contact)."""
    data = _data({"engine": False, "rocket_exhaust": False})
    data["motion"] = {"profile": "thrust", "exit_velocity": 36.0}
    setup = prepare_launch(parse_case(data))
    ds = setup.run()
    a = ds.attrs
    assert a["vsi_start"] == 0.0
    assert a["first_motion"] == setup.thrust_profile.break_time
    assert abs(setup.contact_velocity - 36.0) < 0.1  # the last sample at or before the end
    v = ds["v"].values
    assert np.all(v[ds["time"].values < a["first_motion"]] == 0.0)
    assert a["brake_contact"] < a["release"] < a["brake_contact"] + 0.02
    assert a["release_kind"] == "at_brake" and a["release_contact_arm_force"] > 0.0
    assert float(np.abs(ds["acceleration"].sel(source="release")).max()) > 0.0


def test_maximax_psd_of_the_launch(reference):
    """maximax_psd(source, location, psd_frequency) and the combined one on the bins k/T_w in
    (0, band] (T_w = 0.2 s: 5 Hz bins to 100 Hz), the kernel's values on the Dataset's own
    histories (1e-12). Independent checks: a window's |X| of the sum is at most the sum of the
    sources' |X| (triangle inequality), so sqrt(combined maximax) <= Σ sqrt(maximax per
    source) (1e-12); and a source's level c scales its maximax PSD by c² and leaves the
    others' as they are."""
    from rpvuq.spectral import maximax_psd

    setup, ds = reference
    assert ds["maximax_psd"].dims == ("source", "location", "psd_frequency")
    assert ds["maximax_psd"].attrs["units"] == "(m/s^2)^2/Hz"
    f = ds["psd_frequency"].values
    np.testing.assert_allclose(f, 5.0 * np.arange(1, 21), rtol=1e-12)
    a = ds.attrs
    assert (a["psd_window"], a["psd_overlap"], a["psd_resolution_hz"]) == (0.2, 0.5, 5.0)
    direct = maximax_psd(ds["combined_acceleration"].values, setup.clock.dt, 0.2)
    np.testing.assert_allclose(ds["combined_maximax_psd"].values, direct.psd[:, 1:21], rtol=1e-12)
    assert a["psd_windows"] == direct.n_windows >= 2
    bound = np.sqrt(ds["maximax_psd"]).sum("source") ** 2
    assert bool((ds["combined_maximax_psd"] <= bound * (1 + 1e-12)).all())
    again = setup.run(levels={"engine": 3.0})
    np.testing.assert_allclose(
        again["maximax_psd"].sel(source="engine"),
        9.0 * ds["maximax_psd"].sel(source="engine"),
        rtol=1e-12,
    )
    others = [s for s in ds["source"].values if s != "engine"]
    np.testing.assert_array_equal(
        again["maximax_psd"].sel(source=others), ds["maximax_psd"].sel(source=others)
    )


def test_a_psd_window_longer_than_the_clock_is_refused_at_entry():
    """The clock of the toy launch is known only once the motion is: prepare_launch refuses a
    window longer than it, naming the key and the accepted range, before any source is
    computed."""
    with pytest.raises(
        ConfigError,
        match=r"analysis\.psd_window = 5\.0 is out of range: expected a duration "
        r"in \[0\.1, 0\.\d+\] \[s\] \(at most the launch clock",
    ):
        prepare_launch(_case(analysis={"psd_window": 5.0}))


def test_qualification_psd_margin(tmp_path):
    """A flat 0.04 g²/Hz table: the margin is 10 log10(qualification / combined maximax PSD)
    (1e-12), its minimum over frequency the smallest margin."""
    table = tmp_path / "qual_psd.csv"
    level = 0.04 * 9.80665**2
    table.write_text(f"# flat 0.04 g^2/Hz\nfrequency_hz,psd\n1.0,{level}\n1000.0,{level}\n")
    data = _data({name: name in ("initial_transient", "engine") for name in SOURCES})
    data["rails"] = {"kind": "smooth"}
    data["analysis"]["qualification_psd"] = "qual_psd.csv"
    ds = run_case(parse_case(data, base_dir=tmp_path))
    np.testing.assert_allclose(ds["qualification_psd"].values, level, rtol=1e-12)
    expected = 10 * np.log10(level / ds["combined_maximax_psd"].values)
    np.testing.assert_allclose(ds["psd_margin_db"].values, expected, rtol=1e-12)
    np.testing.assert_allclose(ds["psd_min_margin_db"].values, expected.min(-1), rtol=1e-12)
    assert "srs_margin_db" not in ds  # each qualification is optional on its own
