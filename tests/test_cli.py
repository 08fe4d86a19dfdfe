"""Tests of rpvuq.cli, the ``rpvuq`` command line.

``modes`` is checked against the analytic Euler–Bernoulli frequencies of a simply supported beam,
f_n = (n² π / (2 L²)) sqrt(EI / m), to 0.1 %. The error paths are checked on exit status and on
the one-line message on stderr (never a traceback). One test runs ``python -m rpvuq`` in a
subprocess; the rest call :func:`rpvuq.cli.main` in-process.
"""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from rpvuq.cli import EXIT_BAD_INPUT, EXIT_ERROR, EXIT_NOT_CONVERGED, EXIT_OK, main
from rpvuq.config import load_case
from rpvuq.errors import ConvergenceError, RpvuqError
from rpvuq.io import read_dataset
from rpvuq.study import STUDIES, Study, study_of

EXPERIMENTS = Path(__file__).resolve().parents[1] / "experiments" / "beam"
DEFAULT_CASE = EXPERIMENTS / "simply_supported_moving_force.toml"


def malformed_case(tmp_path: Path) -> Path:
    text = DEFAULT_CASE.read_text().replace("mass_per_length = 9000.0", "mass_per_length = -9000.0")
    path = tmp_path / "malformed.toml"
    path.write_text(text)
    return path


def one_error_line(stderr: str) -> str:
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    assert "Traceback" not in stderr
    assert lines[0].startswith("rpvuq: error: ")
    return lines[0]


def test_python_m_rpvuq_check_on_a_malformed_case_exits_2_naming_the_field(tmp_path):
    path = malformed_case(tmp_path)
    result = subprocess.run(
        [sys.executable, "-m", "rpvuq", "check", str(path)],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert result.returncode == 2
    line = one_error_line(result.stderr)
    assert "malformed.toml" in line and "beam.mass_per_length = -9000.0" in line
    assert "(0, 1e+06] [kg/m]" in line
    assert result.stdout == ""


def test_check_prints_a_one_line_summary(capsys):
    assert main(["check", str(DEFAULT_CASE)]) == EXIT_OK
    out, err = capsys.readouterr()
    assert err == ""
    assert out.count("\n") == 1
    assert out.startswith("ok: simply_supported_moving_force: beam_moving_load")


@pytest.mark.parametrize(
    ("replace", "expected"),
    [
        (("[beam]", "[beam]\nlenght = 3.0"), "beam.lenght: unknown key"),
        (("speed = 74.34", "speed = true"), "motion.speed = True"),
        (("time_step = 5.0e-4", "time_step = "), "TOML syntax error"),
        (('kind = "force"', 'kind = "rocket"'), "vehicles[0].kind = 'rocket'"),
    ],
)
def test_check_reports_bad_cases_on_one_line(tmp_path, capsys, replace, expected):
    path = tmp_path / "case.toml"
    path.write_text(DEFAULT_CASE.read_text().replace(*replace, 1))
    assert main(["check", str(path)]) == EXIT_BAD_INPUT
    out, err = capsys.readouterr()
    assert out == ""
    line = one_error_line(err)
    assert "case.toml" in line and expected in line


def test_missing_case_file_and_argument_errors(tmp_path, capsys):
    assert main(["check", str(tmp_path / "absent.toml")]) == EXIT_BAD_INPUT
    assert "absent.toml: case file not found" in one_error_line(capsys.readouterr().err)
    # Argument errors are one line too, naming the command and where its help is.
    assert main([]) == EXIT_BAD_INPUT
    assert "(see 'rpvuq --help')" in one_error_line(capsys.readouterr().err)
    assert main(["simulate", str(DEFAULT_CASE)]) == EXIT_BAD_INPUT
    assert "invalid choice: 'simulate'" in one_error_line(capsys.readouterr().err)
    assert main(["modes", str(DEFAULT_CASE), "-n", "two"]) == EXIT_BAD_INPUT
    line = one_error_line(capsys.readouterr().err)
    assert "modes: argument -n/--n-modes: invalid int value" in line
    assert line.endswith("(see 'rpvuq modes --help')")
    assert main(["run"]) == EXIT_BAD_INPUT
    assert "run: the following arguments are required: CASE.toml" in one_error_line(
        capsys.readouterr().err
    )
    assert main(["--version"]) == EXIT_OK


def parse_table(out: str) -> np.ndarray:
    rows = [line.split() for line in out.splitlines() if line.split() and line.split()[0].isdigit()]
    return np.array(rows, dtype=float)


def analytic_hz(case, n_modes: int) -> np.ndarray:
    beam = case.beam
    n = np.arange(1, n_modes + 1)
    return (
        n**2
        * math.pi
        / (2 * beam.length**2)
        * math.sqrt(beam.flexural_rigidity / beam.mass_per_length)
    )


def test_modes_prints_frequencies_within_0p1_percent_of_euler_bernoulli(capsys):
    case = load_case(DEFAULT_CASE)
    assert main(["modes", str(DEFAULT_CASE)]) == EXIT_OK
    out, err = capsys.readouterr()
    assert err == ""
    table = parse_table(out)
    assert table.shape == (case.solver.modes, 4)
    np.testing.assert_array_equal(table[:, 0], np.arange(1, case.solver.modes + 1))
    exact = analytic_hz(case, case.solver.modes)
    np.testing.assert_allclose(table[:, 1], exact, rtol=1e-3)
    np.testing.assert_allclose(table[:, 2], exact, rtol=1e-6)  # printed to 6 decimals
    np.testing.assert_allclose(table[:, 3], (table[:, 1] - exact) / exact, atol=1e-5)


def test_modes_writes_the_modes_dataset(tmp_path, capsys):
    case = load_case(DEFAULT_CASE)
    output = tmp_path / "modes.nc"
    assert main(["modes", str(DEFAULT_CASE), "-n", "3", "-o", str(output)]) == EXIT_OK
    assert len(parse_table(capsys.readouterr().out)) == 3
    ds = read_dataset(output)
    assert ds.sizes["mode"] == 3 and ds.sizes["direction"] == 6
    np.testing.assert_allclose(ds["frequency_hz"], analytic_hz(case, 3), rtol=1e-3)
    np.testing.assert_allclose(ds["analytic_frequency_hz"], analytic_hz(case, 3), rtol=1e-12)
    assert ds["frequency_hz"].attrs["units"] == "Hz"
    assert ds.attrs["case_name"] == case.name
    assert "n1.uz" in ds["dof"].values


def test_modes_rejects_a_mode_count_outside_the_free_dofs(tmp_path, capsys):
    n_free = load_case(DEFAULT_CASE).beam.n_free_dofs
    for bad in ("0", str(n_free + 1)):
        assert main(["modes", str(DEFAULT_CASE), "-n", bad]) == EXIT_BAD_INPUT
        line = one_error_line(capsys.readouterr().err)
        assert f"-n/--n-modes = {bad}" in line and f"[1, {n_free}]" in line
    missing = tmp_path / "no" / "modes.nc"
    assert main(["modes", str(DEFAULT_CASE), "-o", str(missing)]) == EXIT_BAD_INPUT
    assert "does not exist" in one_error_line(capsys.readouterr().err)


# --------------------------------------------------------------------------------------------
# run: command-line plumbing with a stand-in solver (the physics is tested in tests/vsi)


def stand_in_solver(monkeypatch, run):
    """Register ``run`` as the beam_moving_load study (its modes unchanged)."""
    kind = "beam_moving_load"
    monkeypatch.setitem(STUDIES, kind, Study(run=run, modes=study_of(kind).modes))


def fake_result(case) -> xr.Dataset:
    time = np.arange(0.0, case.duration, case.solver.time_step)
    deflection = -5e-3 * np.sin(np.pi * np.clip(time / case.exit_time, 0.0, 1.0))
    return xr.Dataset(
        {
            "midspan_deflection": (
                "time",
                deflection,
                {"units": "m", "long_name": "mid-span deflection, up positive"},
            ),
            "contact_force": (
                ("vehicle", "time"),
                np.full((len(case.vehicles), time.size), 2e5),
                {"units": "N", "long_name": "contact force"},
            ),
        },
        coords={"time": ("time", time, {"units": "s", "long_name": "time"})},
        attrs={"duration": case.duration},
    )


def test_run_writes_the_default_output_and_prints_a_summary(tmp_path, monkeypatch, capsys):
    calls = []

    def run(case):
        calls.append(case)
        return fake_result(case)

    stand_in_solver(monkeypatch, run)
    monkeypatch.chdir(tmp_path)
    assert main(["run", str(DEFAULT_CASE)]) == EXIT_OK
    out, err = capsys.readouterr()
    assert err == ""
    assert calls == [load_case(DEFAULT_CASE)]
    output = tmp_path / "simply_supported_moving_force.nc"
    ds = read_dataset(output)
    xr.testing.assert_equal(ds, fake_result(calls[0]))
    assert ds.attrs["case_name"] == "simply_supported_moving_force"
    assert "mid-span deflection: min -0.005 m" in out
    assert "vehicle 0 contact force: min 200000, max 200000 N" in out
    assert f"wrote {Path('simply_supported_moving_force.nc')}" in out


def test_run_with_output_option(tmp_path, monkeypatch, capsys):
    stand_in_solver(monkeypatch, fake_result)
    output = tmp_path / "result.nc"
    assert main(["run", str(DEFAULT_CASE), "-o", str(output)]) == EXIT_OK
    assert output.is_file() and f"wrote {output}" in capsys.readouterr().out


def test_run_checks_the_output_directory_before_solving(tmp_path, monkeypatch, capsys):
    def run(case):
        raise AssertionError("the solver must not run")

    stand_in_solver(monkeypatch, run)
    code = main(["run", str(DEFAULT_CASE), "-o", str(tmp_path / "no" / "r.nc")])
    assert code == EXIT_BAD_INPUT
    assert "does not exist" in one_error_line(capsys.readouterr().err)


def test_run_reports_non_convergence_and_other_errors_on_one_line(tmp_path, monkeypatch, capsys):
    def diverging(case):
        raise ConvergenceError("contact forces changed by 0.3 after 50 iterations\n(limit 1e-6)")

    stand_in_solver(monkeypatch, diverging)
    monkeypatch.chdir(tmp_path)
    assert main(["run", str(DEFAULT_CASE)]) == EXIT_NOT_CONVERGED
    line = one_error_line(capsys.readouterr().err)
    assert "not converged" in line and "after 50 iterations (limit 1e-6)" in line
    assert list(tmp_path.iterdir()) == []

    def failing(case):
        raise RpvuqError("the contact was lost")

    stand_in_solver(monkeypatch, failing)
    assert main(["run", str(DEFAULT_CASE)]) == EXIT_ERROR
    assert "the contact was lost" in one_error_line(capsys.readouterr().err)


# --------------------------------------------------------------------------------------------
# run: the real solver on the bundled cases


def moving_force_series(case, time: np.ndarray, n_terms: int = 59) -> np.ndarray:
    """Mid-span deflection [m, up positive] of an undamped simply supported beam under a constant
    force F crossing at speed v (valid while the force is on the span, 0 <= v t <= L):

    w(L/2, t) = 2 F L³ / (π⁴ EI) Σ sin(nπ/2) / (n² (n² − α²)) (sin(n π v t / L) − (α/n) sin(ω_n t))

    with ω_n = n² π² sqrt(EI / m) / L² and α = π v / (L ω_1); downward deflection is negative.
    """
    beam, force, speed = case.beam, case.vehicles[0].force, case.motion.speed
    length, rigidity = beam.length, beam.flexural_rigidity
    omega_1 = math.pi**2 * math.sqrt(rigidity / beam.mass_per_length) / length**2
    alpha = math.pi * speed / (length * omega_1)
    total = np.zeros_like(time)
    for n in range(1, n_terms + 1):
        total += (
            math.sin(n * math.pi / 2)
            / (n**2 * (n**2 - alpha**2))
            * (
                np.sin(n * math.pi * speed * time / length)
                - alpha / n * np.sin(n**2 * omega_1 * time)
            )
        )
    return -2 * force * length**3 / (math.pi**4 * rigidity) * total


def test_run_of_the_default_case_matches_the_moving_force_series(tmp_path, capsys):
    """Mid-span deflection within 0.5 % of the static F L³ / (48 EI) of the series while the force
    is on the span; the peak is about 1.705 times the static deflection (the case file's note)."""
    case = load_case(DEFAULT_CASE)
    output = tmp_path / "default.nc"
    assert main(["run", str(DEFAULT_CASE), "-o", str(output)]) == EXIT_OK
    out = capsys.readouterr().out
    ds = read_dataset(output)
    static = case.vehicles[0].force * case.beam.length**3 / (48 * case.beam.flexural_rigidity)
    time = ds["time"].values
    on_span = time <= case.beam.length / case.motion.speed
    expected = moving_force_series(case, time[on_span])
    deflection = ds["midspan_deflection"].values[on_span]
    np.testing.assert_allclose(deflection, expected, rtol=0, atol=5e-3 * static)
    assert deflection.min() / static == pytest.approx(-1.705, abs=0.005)
    assert f"mid-span deflection: min {ds['midspan_deflection'].values.min():.6g} m" in out
    assert ds.attrs["case_file"] == str(DEFAULT_CASE.resolve())
    assert out.startswith(f"{case.name}: beam_moving_load")


def test_run_of_the_iterative_case_reports_its_iterations(tmp_path, capsys):
    output = tmp_path / "bump.nc"
    assert main(["run", str(EXPERIMENTS / "sprung_mass_bump.toml"), "-o", str(output)]) == EXIT_OK
    ds = read_dataset(output)
    assert f"iterative coupling: {ds.sizes['iteration']} iterations" in capsys.readouterr().out
    assert ds.sizes["iteration"] >= 2


# --- rpvuq modes MODEL (launch bodies against their targets) ----------------------------------
MODEL_DIRECTORY = Path(__file__).resolve().parents[1] / "data" / "models"


def _model_table(out: str) -> dict[int, tuple[float, float, float]]:
    rows = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[0].isdigit() and parts[2] != "-":
            rows[int(parts[0])] = tuple(float(p) for p in parts[1:])
    return rows


@pytest.mark.parametrize(
    ("model", "targets"),
    [
        ("launcher", (8.31, 9.37, 14.48, 17.08, 20.53)),
        ("rpv_shuttle", (3.58, 6.00, 6.85, 7.05, 9.26)),
        ("free_rpv", (6.85, 7.10, 9.30, 9.86, 12.62)),
    ],
)
def test_modes_of_a_bundled_model_prints_model_vs_target_within_1_percent(capsys, model, targets):
    assert main(["modes", model]) == EXIT_OK
    out, err = capsys.readouterr()
    assert err == ""
    assert out.startswith(f"{model}: ")
    rows = _model_table(out)
    assert sorted(rows) == [1, 2, 3, 4, 5]
    for number, (frequency, target, error) in rows.items():
        assert target == targets[number - 1]
        assert error == pytest.approx((frequency - target) / target, rel=1e-2, abs=1e-9)
        assert abs(error) < 0.01
    if model == "free_rpv":
        assert "6 rigid-body modes" in out
    else:
        mass_line = out.strip().splitlines()[-1]
        assert mass_line.startswith("mass: ") and "target" in mass_line
        assert abs(float(mass_line.split("rel_error")[1])) < 1e-3


def test_modes_of_a_model_file_with_more_modes_than_targets_and_a_dataset(tmp_path, capsys):
    output = tmp_path / "launcher_modes.nc"
    path = MODEL_DIRECTORY / "launcher.toml"
    assert main(["modes", str(path), "-n", "7", "-o", str(output)]) == EXIT_OK
    out, _ = capsys.readouterr()
    lines = [line for line in out.splitlines() if line.split() and line.split()[0].isdigit()]
    assert len(lines) == 7 and lines[-1].split()[2:] == ["-", "-"]
    ds = read_dataset(output)
    np.testing.assert_allclose(
        ds["frequency_hz"].values[:5], [8.31, 9.37, 14.48, 17.08, 20.53], rtol=1e-2
    )
    assert ds.attrs["model_name"] == "launcher"


def test_modes_of_a_misspelt_model_name_exits_2_listing_the_models(capsys):
    assert main(["modes", "launchr"]) == EXIT_BAD_INPUT
    _, err = capsys.readouterr()
    line = one_error_line(err)
    assert "'launchr'" in line and "launcher, rpv_shuttle, free_rpv" in line


def test_modes_of_a_model_file_with_a_bad_field_names_the_key(tmp_path, capsys):
    text = (MODEL_DIRECTORY / "launcher.toml").read_text().replace("rho = 7850.0", "rho = -1.0")
    path = tmp_path / "bad_launcher.toml"
    path.write_text(text)
    assert main(["modes", str(path)]) == EXIT_BAD_INPUT
    _, err = capsys.readouterr()
    line = one_error_line(err)
    assert "materials.steel.rho = -1.0" in line and "out of range" in line


# --------------------------------------------------------------------------------------------
# launch cases


LAUNCH_CASE = EXPERIMENTS.parent / "launch" / "reference.toml"


def _reduced_launch_case(tmp_path):
    """The reference launch case with fewer modes and a coarser step (a quick CLI run)."""
    text = LAUNCH_CASE.read_text()
    text = text.replace("time_step = 2.5e-4", "time_step = 5.0e-4")
    text = text.replace("vehicle_max_frequency = 500.0", "vehicle_max_frequency = 60.0")
    text = text.replace("launcher_max_frequency = 200.0", "launcher_max_frequency = 40.0")
    path = tmp_path / "quick_launch.toml"
    path.write_text(text)
    return path


def test_modes_of_a_launch_case_prints_each_body_against_its_targets(capsys):
    """The vehicle on rigid rails and the launcher are printed against the study's figures,
    within the models' 1 % calibration tolerance."""
    assert main(["modes", str(LAUNCH_CASE), "-n", "5"]) == EXIT_OK
    out = capsys.readouterr().out
    for body in ("vehicle_on_contact", "vehicle_on_rigid_rails", "launcher"):
        assert f"{body}:" in out
    rows = [line.split() for line in out.splitlines() if line.strip()[:1].isdigit()]
    errors = [float(row[-1]) for row in rows if row[-1] != "-"]
    assert len(errors) == 10  # five targets for each of the two bodies that state them
    assert max(abs(e) for e in errors) < 0.01


def test_run_of_a_launch_case_writes_the_per_source_dataset(tmp_path, capsys):
    """`rpvuq run` on a launch case: the Dataset holds acceleration(source, location, time)
    with both coupling sources, and the printed peaks are those of the Dataset."""
    out_file = tmp_path / "launch.nc"
    assert main(["run", str(_reduced_launch_case(tmp_path)), "-o", str(out_file)]) == EXIT_OK
    out = capsys.readouterr().out
    ds = read_dataset(out_file)
    assert set(ds["source"].values) == {"track_unevenness", "launcher_feedback"}
    assert ds["acceleration"].dims == ("source", "location", "time")
    peak = float(np.abs(ds["acceleration"].sel(source="track_unevenness", location="nose")).max())
    assert "peak |z acceleration| [g]: nose, frp_bulkhead_1" in out  # tables in g
    row = next(line.split() for line in out.splitlines() if line.strip().startswith("track_"))
    assert row[1] == f"{peak / 9.80665:.3g}"  # the nose column
    assert "iterative coupling" in out


# --------------------------------------------------------------------------------------------
# case variants and the safety of outputs


def test_set_changes_a_key_and_is_validated(capsys):
    assert (
        main(["check", str(DEFAULT_CASE), "--set", "motion.speed=50", "--set", "beam.elements=20"])
        == EXIT_OK
    )
    out = capsys.readouterr().out
    assert "v0 = 50 m/s" in out and "(20 elements)" in out
    assert main(["check", str(DEFAULT_CASE), "--set", "motion.speed=-5"]) == EXIT_BAD_INPUT
    line = one_error_line(capsys.readouterr().err)
    assert "with --set" in line and "motion.speed = -5 is out of range" in line
    assert main(["check", str(DEFAULT_CASE), "--set", "motion.speed"]) == EXIT_BAD_INPUT
    assert "expected KEY=VALUE" in one_error_line(capsys.readouterr().err)


def test_run_never_replaces_a_result_or_an_input_unless_told(tmp_path, monkeypatch, capsys):
    """An existing result needs --overwrite; the case file itself, a read-only result and a
    device are never replaced; each refusal comes before the solve (the stand-in counts)."""
    calls = []
    stand_in_solver(monkeypatch, lambda case: calls.append(case) or fake_result(case))
    case = tmp_path / "case.toml"
    case.write_text(DEFAULT_CASE.read_text())
    out = tmp_path / "out.nc"
    assert main(["run", str(case), "-o", str(out)]) == EXIT_OK
    first = out.read_bytes()
    refusals = [
        (["-o", str(out)], "exists; pass overwrite=True (--overwrite)"),
        (["-o", str(case), "--overwrite"], "is an input of the run"),
        (["-o", "/dev/null", "--overwrite"], "not a regular file"),
    ]
    for options, message in refusals:
        assert main(["run", str(case), *options]) == EXIT_BAD_INPUT
        line = one_error_line(capsys.readouterr().err)
        assert line.startswith("rpvuq: error: -o/--output = ") and message in line
    assert len(calls) == 1 and out.read_bytes() == first
    assert case.read_text() == DEFAULT_CASE.read_text()
    out.chmod(0o444)
    assert main(["run", str(case), "-o", str(out), "--overwrite"]) == EXIT_BAD_INPUT
    assert "read-only" in one_error_line(capsys.readouterr().err)
    out.chmod(0o644)
    assert main(["run", str(case), "-o", str(out), "--overwrite"]) == EXIT_OK
    assert len(calls) == 2


def test_sigterm_during_the_run_leaves_no_temporary_file(tmp_path, monkeypatch, capsys):
    """SIGTERM while the result is being written: exit 128 + 15, one error line, no hidden
    temporary file left and no result file."""
    import os
    import signal

    import rpvuq.io

    stand_in_solver(monkeypatch, fake_result)
    real = rpvuq.io.os.fsync

    def fsync_then_term(fd):
        real(fd)
        os.kill(os.getpid(), signal.SIGTERM)

    monkeypatch.setattr(rpvuq.io.os, "fsync", fsync_then_term)
    out = tmp_path / "out.nc"
    assert main(["run", str(DEFAULT_CASE), "-o", str(out)]) == 128 + signal.SIGTERM
    assert "stopped by SIGTERM" in one_error_line(capsys.readouterr().err)
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_hostile_case_files_are_refused_at_once(tmp_path, capsys):
    """A FIFO (would block a reader), a device, a binary file, a link loop, TOML nested 5,000
    deep and a NUL in the name: each exit 2 with one line naming the file, no traceback."""
    import os

    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    binary = tmp_path / "bin.toml"
    binary.write_bytes(bytes(range(256)) * 8)
    loop = tmp_path / "loop.toml"
    loop.symlink_to(tmp_path / "loop2.toml")
    (tmp_path / "loop2.toml").symlink_to(loop)
    deep = tmp_path / "deep.toml"
    deep.write_text("a = " + "[" * 5000 + "]" * 5000 + "\n")
    cases = [
        (fifo, "not a regular file"),
        ("/dev/zero", "not a regular file"),
        (binary, "not a UTF-8 text file"),
        (loop, "symbolic links"),
        (deep, "nested too deep"),
        (str(tmp_path / "a\0b.toml"), "NUL"),
    ]
    for path, message in cases:
        for command in ("check", "run", "modes"):
            assert main([command, str(path)]) == EXIT_BAD_INPUT, (command, path)
            line = one_error_line(capsys.readouterr().err)
            assert message in line, (command, line)


def test_check_opens_a_launch_case_data_files(tmp_path, capsys):
    """``rpvuq check`` reads the models and the rail file (no solve): a rail file that covers 1 m
    of the 16 m launcher is refused naming the key; ``--fast`` checks the case file only."""
    rails = tmp_path / "short.csv"
    names = ("port_top", "port_bottom", "port_side", "starboard_top", "starboard_bottom")
    header = "x [m]," + ",".join(f"{r} [m]" for r in (*names, "starboard_side"))
    rails.write_text(header + "\n" + "\n".join(f"{x / 10},0,0,0,0,0,0" for x in range(11)) + "\n")
    reference = Path(__file__).resolve().parents[1] / "experiments" / "launch" / "reference.toml"
    case = tmp_path / "case.toml"
    case.write_text(
        reference.read_text().replace(
            'kind = "measured"', 'kind = "measured"\nfile = "short.csv"', 1
        )
    )
    assert main(["check", str(case)]) == EXIT_BAD_INPUT
    line = one_error_line(capsys.readouterr().err)
    assert "case.toml: rails.file" in line and "covers x in [0, 1] m" in line
    assert main(["check", "--fast", str(case)]) == EXIT_OK


def test_run_says_its_stages_on_a_terminal_only(tmp_path, monkeypatch, capsys):
    """Stage lines go to stderr when it is a terminal, never with --quiet or when piped."""
    stand_in_solver(monkeypatch, fake_result)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    assert main(["run", str(DEFAULT_CASE), "-o", str(tmp_path / "a.nc")]) == EXIT_OK
    err = capsys.readouterr().err
    assert "rpvuq: running simply_supported_moving_force" in err and "solved in" in err
    assert main(["run", str(DEFAULT_CASE), "-o", str(tmp_path / "b.nc"), "--quiet"]) == EXIT_OK
    assert capsys.readouterr().err == ""
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False)
    assert main(["run", str(DEFAULT_CASE), "-o", str(tmp_path / "c.nc")]) == EXIT_OK
    assert capsys.readouterr().err == ""


def test_bundled_cases_run_by_name_from_anywhere(tmp_path, monkeypatch, capsys):
    """``rpvuq check reference`` from another folder finds the bundled case (the checkout's
    experiments/ here, ``share/rpvuq/experiments`` after a regular install)."""
    from rpvuq.paths import bundled_cases

    monkeypatch.chdir(tmp_path)
    names = bundled_cases()
    assert {"reference", "source_contributions", "maintenance"} <= set(names)
    assert main(["check", "--fast", "reference"]) == EXIT_OK
    assert capsys.readouterr().out.startswith("ok: reference: launch")
