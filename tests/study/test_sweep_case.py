"""The ``sweep`` case kind: a base case over a grid of key values, with envelopes.

References: the envelope over contact scenarios equals the one that
:func:`rpvuq.study.launch_scenarios.run_scenario_study` computes on its own (a second method,
bit for bit); :func:`rpvuq.study.sweep.envelope` equals numpy's maximum over the axis on random
arrays with NaN holes (hypothesis); the sweep case runs from the command line.
"""

from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from rpvuq.cli import EXIT_BAD_INPUT, EXIT_OK, main
from rpvuq.config import MAX_SWEEP_RUNS, SweepCase, load_case
from rpvuq.errors import ConfigError
from rpvuq.study import launch_scenarios, run_case
from rpvuq.study.sweep import envelope
from tests.toy_launch import TOY_LAUNCH, use_toy_models

BEAM_CASE = (
    Path(__file__).resolve().parents[2]
    / "experiments"
    / "beam"
    / "simply_supported_moving_force.toml"
)


def _write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(text)
    return path


@pytest.fixture
def toy_models(monkeypatch):
    use_toy_models(monkeypatch)


def test_scenario_envelope_equals_the_scenario_study(tmp_path, toy_models):
    _write(tmp_path, "toy.toml", TOY_LAUNCH)
    sweep_file = _write(
        tmp_path,
        "scenarios.toml",
        '[case]\nkind = "sweep"\nname = "scenarios"\n[base]\ncase = "toy.toml"\n'
        '[values]\n"contact.scenario" = ["running_only", "all_wheels"]\n'
        '[envelope]\nover = ["contact.scenario"]\n',
    )
    case = load_case(sweep_file)
    assert isinstance(case, SweepCase) and case.runs == 2
    ds = run_case(case)
    study = launch_scenarios.run_scenario_study(case.base, scenarios=("running_only", "all_wheels"))
    np.testing.assert_array_equal(
        ds["peak_acceleration_envelope"].transpose("source", "location").values,
        study["envelope"].transpose("source", "location").values,
    )
    np.testing.assert_array_equal(
        ds["peak_acceleration_envelope_scenario"].transpose("source", "location").values,
        study["envelope_scenario"].transpose("source", "location").values,
    )
    assert ds["scenario"].attrs["case_key"] == "contact.scenario"
    assert ds.attrs["case_kind"] == "sweep"


def test_a_beam_sweep_runs_from_the_command_line(tmp_path, capsys):
    base = BEAM_CASE.read_text()
    _write(tmp_path, "beam.toml", base)
    sweep_file = _write(
        tmp_path,
        "speeds.toml",
        '[case]\nkind = "sweep"\nname = "speeds"\n[base]\ncase = "beam.toml"\n'
        '[values]\n"motion.speed" = [40.0, 50.0]\n',
    )
    out = tmp_path / "speeds.nc"
    assert main(["run", str(sweep_file), "-o", str(out), "-q"]) == EXIT_OK
    printed = capsys.readouterr().out
    assert "speed = 40.0:" in printed and "speed = 50.0:" in printed
    with xr.open_dataset(out) as ds:
        one = run_case(load_case(tmp_path / "beam.toml").with_values({"motion.speed": 50.0}))
        cell = ds["midspan_deflection"].sel(speed=50.0).sel(time=one["time"])
        np.testing.assert_array_equal(cell.values, one["midspan_deflection"].values)


@pytest.mark.parametrize(
    ("tables", "message"),
    [
        ('[values]\n"motion.speed" = [40.0, -1.0]\n', r'values\."motion\.speed"\[1\] = -1\.0'),
        ('[values]\n"motion.sped" = [40.0]\n', r"motion\.sped: unknown key"),
        ('[values]\n"motion.speed" = []\n', "non-empty array"),
        ('[values]\n"motion.speed" = [40.0, 40.0]\n', "given twice"),
        ("[values]\nspeed = [40.0]\n", "a dotted case key"),
        (
            '[values]\n"motion.speed" = [40.0]\n[envelope]\nover = ["beam.length"]\n',
            r"envelope\.over\[0\] = 'beam\.length': not a swept key",
        ),
        (
            '[values]\n"motion.speed" = ['
            + ", ".join(str(40.0 + k) for k in range(MAX_SWEEP_RUNS + 1))
            + "]\n",
            f"at most {MAX_SWEEP_RUNS}",
        ),
    ],
)
def test_bad_sweep_cases_are_refused_naming_the_key(tmp_path, capsys, tables, message):
    _write(tmp_path, "beam.toml", BEAM_CASE.read_text())
    text = '[case]\nkind = "sweep"\nname = "s"\n[base]\ncase = "beam.toml"\n' + tables
    path = _write(tmp_path, "s.toml", text)
    with pytest.raises(ConfigError, match=message):
        load_case(path)
    assert main(["check", str(path)]) == EXIT_BAD_INPUT
    assert "Traceback" not in capsys.readouterr().err


@settings(max_examples=40, deadline=None)
@given(
    arrays(np.float64, (3, 2, 4), elements=st.floats(-1e6, 1e6) | st.just(np.nan)),
)
def test_envelope_is_the_maximum_over_the_swept_dimension(values):
    ds = xr.Dataset(
        {"peak_acceleration": (("scenario", "source", "location"), values, {"units": "m/s^2"})},
        coords={"scenario": ["a", "b", "c"]},
    )
    env = envelope(ds, "scenario")
    expected = np.where(
        np.isnan(values).all(axis=0), np.nan, np.nanmax(np.nan_to_num(values, nan=-np.inf), axis=0)
    )
    np.testing.assert_array_equal(env["peak_acceleration_envelope"].values, expected)
    which = env["peak_acceleration_envelope_scenario"].values
    for index in np.ndindex(which.shape):
        if np.isnan(expected[index]):
            assert which[index] == ""
        else:
            row = ["a", "b", "c"].index(which[index])
            assert values[(row, *index)] == expected[index]
    assert env["peak_acceleration_envelope"].attrs["units"] == "m/s^2"


def test_a_variable_the_runs_describe_differently_keeps_units_and_a_name(tmp_path, monkeypatch):
    """Run-specific words in a long_name (a window count) must not leave the stacked variable
    without units or long_name (the Dataset conventions, checked when it is written)."""
    from rpvuq.study import STUDIES, Study, study_of

    def run(case):
        speed = case.motion.speed
        return xr.Dataset(
            {"y": ((), speed, {"units": "m", "long_name": f"deflection at {speed:g} m/s"})}
        )

    kind = "beam_moving_load"
    monkeypatch.setitem(STUDIES, kind, Study(run=run, modes=study_of(kind).modes))
    base = load_case(BEAM_CASE)
    from rpvuq.study.sweep import sweep

    ds = sweep(base, {"motion.speed": [40.0, 50.0]})
    assert ds["y"].attrs["units"] == "m"
    assert ds["y"].attrs["long_name"] == "deflection at 40 m/s (first run's description)"
    np.testing.assert_array_equal(ds["y"].values, [40.0, 50.0])


def test_a_sweep_says_which_run_it_is_on_a_terminal(tmp_path):
    """On a terminal (a pseudo-terminal here) ``rpvuq run`` shows the sweep's progress on
    stderr, one line per run; piped, it stays silent."""
    import os
    import pty
    import subprocess
    import sys

    _write(tmp_path, "beam.toml", BEAM_CASE.read_text())
    sweep_file = _write(
        tmp_path,
        "speeds.toml",
        '[case]\nkind = "sweep"\nname = "speeds"\n[base]\ncase = "beam.toml"\n'
        '[values]\n"motion.speed" = [40.0, 50.0]\n',
    )
    command = [sys.executable, "-m", "rpvuq", "run", str(sweep_file), "-o"]
    leader, follower = pty.openpty()
    try:
        done = subprocess.run(
            [*command, str(tmp_path / "a.nc")],
            stdout=subprocess.PIPE,
            stderr=follower,
            timeout=120,
            check=True,
        )
        os.close(follower)
        follower = None
        said = b""
        while True:
            try:
                chunk = os.read(leader, 4096)
            except OSError:  # the terminal is closed once the child has gone
                break
            if not chunk:
                break
            said += chunk
    finally:
        if follower is not None:
            os.close(follower)
        os.close(leader)
    text = said.decode()
    assert "rpvuq: simply_supported_moving_force: sweep run 1 of 2 (motion.speed = 40.0)" in text
    assert "sweep run 2 of 2 (motion.speed = 50.0)" in text
    assert b"wrote" in done.stdout
    piped = subprocess.run(
        [*command, str(tmp_path / "b.nc")], capture_output=True, timeout=120, check=True
    )
    assert piped.stderr == b""
