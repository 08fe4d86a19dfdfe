"""The ``rpvuq`` command line: ``rpvuq run | check | modes | report``.

- ``rpvuq check CASE.toml`` validates a case file and prints a one-line summary.
- ``rpvuq modes CASE.toml [-n N] [-o OUT.nc]`` computes the natural frequencies of the structure
  the case defines, prints them in a table (for a beam case next to the analytic Euler–Bernoulli
  frequencies and the relative error) and writes the modes Dataset if asked.
- ``rpvuq modes MODEL [-n N] [-o OUT.nc]`` with a bundled model
  (:data:`rpvuq.constants.BUNDLED_MODELS`) or a model definition TOML (a ``[model]`` table, see
  :mod:`rpvuq.models.definition`): its first elastic frequencies (a vehicle on rigid rails) next
  to the target frequencies with the relative error per mode, and the total mass vs its target.
- ``rpvuq run CASE.toml [-o OUT.nc] [--set KEY=VALUE]... [--overwrite]`` runs the case, writes
  its Dataset (default ``<case name>.nc`` in the current directory, never replacing a file
  without ``--overwrite``) and prints a short summary.
- ``rpvuq report RESULTS.nc [-o REPORT.html]`` writes the self-contained HTML report of a
  result (:mod:`rpvuq.report`).

Exit status: 0 on success; 2 on bad input (a :class:`~rpvuq.errors.ConfigError` from the case file
or the arguments, or an argument error argparse reports); 3 when an iterative computation does not
converge (:class:`~rpvuq.errors.ConvergenceError`); 1 for any other deliberate rpvuq error. These
print one line ``rpvuq: error: ...`` on stderr, without a traceback.
"""

import argparse
import contextlib
import gc
import itertools
import logging
import signal
import sys
import time
import tomllib
from collections.abc import Sequence
from pathlib import Path

import numpy as np

import rpvuq
from rpvuq.config import input_files, load_case
from rpvuq.config.cases import MAX_CASE_BYTES
from rpvuq.constants import BUNDLED_MODELS, GRAVITY
from rpvuq.errors import ConfigError, ConvergenceError, RpvuqError
from rpvuq.files import read_text

# The study layer, the models and io (xarray) are imported by the commands that use them, so
# that `rpvuq check` and `rpvuq --help` start without loading the solvers.


__all__ = ["EXIT_BAD_INPUT", "EXIT_ERROR", "EXIT_NOT_CONVERGED", "EXIT_OK", "console", "main"]

EXIT_OK = 0
EXIT_ERROR = 1
EXIT_BAD_INPUT = 2
EXIT_NOT_CONVERGED = 3

_PROG = "rpvuq"


def _error(message: str) -> None:
    """Print ``rpvuq: error: <message>`` on one line to stderr."""
    line = " ".join(str(message).split())
    print(f"{_PROG}: error: {line}", file=sys.stderr)


# --------------------------------------------------------------------------------------------
# printing


def _table(header: tuple[str, ...], widths: tuple[int, ...], rows) -> list[str]:
    """Right-aligned columns; each row a tuple of already formatted cells."""
    lines = ["  ".join(f"{h:>{w}}" for h, w in zip(header, widths, strict=True))]
    for row in rows:
        lines.append("  ".join(f"{c:>{w}}" for c, w in zip(row, widths, strict=True)))
    return lines


def _against(frequency, reference, fmt_ref: str = ">10.3f", fmt_err: str = ">+10.2e"):
    """The reference and relative-error cells of a frequency (dashes for a NaN reference)."""
    if np.isnan(reference):
        return "-", "-"
    return f"{reference:{fmt_ref}}", f"{(frequency - reference) / reference:{fmt_err}}"


def _print_model_modes(ds) -> None:
    a = ds.attrs
    held = a["n_restraints"]
    held = f", {held} restraint dof{'s' if held != 1 else ''} held" if held else ""
    print(
        f"{a['model_name']}: {a['n_dof']} dofs, {a['n_free']} free, {a['support']}{held}; "
        f"{a['n_rigid']} rigid-body modes"
    )
    rows = []
    for number, f, t in zip(
        ds["mode"].values, ds["frequency_hz"].values, ds["target_frequency_hz"].values, strict=True
    ):
        rows.append((str(number), f"{f:.6f}", *_against(f, t)))
    header = ("mode", "frequency_hz", "target_hz", "rel_error")
    print("\n".join(_table(header, (4, 14, 10, 10), rows)))
    mass, target = a["mass"], a["target_mass"]
    if np.isnan(target):
        print(f"mass: {mass:.3f} kg")
    else:
        error = (mass - target) / target
        print(f"mass: {mass:.3f} kg  target {target:.3f} kg  rel_error {error:+.2e}")


def _print_body_modes(name: str, ds) -> None:
    print(f"{name}: natural frequencies of the bodies [Hz]")
    for body in ds["body"].values:
        freq = ds["frequency_hz"].sel(body=body).values
        target = ds["target_frequency_hz"].sel(body=body).values
        print(f"{body}:")
        rows = [
            (str(n), f"{f:.6f}", *_against(f, t))
            for n, (f, t) in enumerate(zip(freq, target, strict=True), start=1)
            if not np.isnan(f)
        ]
        print(
            "\n".join(
                _table(("mode", "frequency_hz", "target_hz", "rel_error"), (4, 14, 10, 10), rows)
            )
        )


def _print_case_modes(name: str, ds) -> None:
    if "body" in ds.dims:
        _print_body_modes(name, ds)
        return
    print(f"{name}: {ds.sizes['mode']} modes")
    freq = ds["frequency_hz"].values
    if "analytic_frequency_hz" not in ds:
        rows = [(str(n), f"{f:.6f}") for n, f in enumerate(freq, start=1)]
        print("\n".join(_table(("mode", "frequency_hz"), (4, 14), rows)))
        return
    rows = [
        (str(n), f"{f:.6f}", *_against(f, e, ">14.6f", ">10.2e"))
        for n, (f, e) in enumerate(zip(freq, ds["analytic_frequency_hz"].values, strict=True), 1)
    ]
    print(
        "\n".join(
            _table(("mode", "frequency_hz", "analytic_hz", "rel_error"), (4, 14, 14, 10), rows)
        )
    )


def _peak_tables(peak, title: str, which=None) -> list[str]:
    """Tables of ``peak(source, location)`` in g, one per combination of any other (swept)
    dimensions; ``which`` (same dimensions) adds the label that gave each cell."""
    scale = GRAVITY if peak.attrs.get("units") == "m/s^2" else 1.0  # tables in g
    unit = "g" if scale == GRAVITY else peak.attrs.get("units", "")
    others = [d for d in peak.dims if d not in ("source", "location")]
    lines = []
    for combo in itertools.product(*(range(peak.sizes[d]) for d in others)):
        where = dict(zip(others, combo, strict=True))
        cells = peak.isel(where).transpose("source", "location")
        labels = None if which is None else which.isel(where).transpose("source", "location")
        swept = ", ".join(f"{d} = {peak[d].values[i]}" for d, i in where.items())
        locations = list(cells["location"].values)
        head = f"{title} [{unit}]" + (f" at {swept}" if swept else "")
        lines.append(f"{head}: " + ", ".join(locations))
        width = max(len(str(s)) for s in cells["source"].values)
        for source in cells["source"].values:
            row = cells.sel(source=source).values
            texts = [f"{val / scale:6.3g}" for val in row]
            if labels is not None:
                texts = [
                    f"{t} ({lab})"
                    for t, lab in zip(texts, labels.sel(source=source).values, strict=True)
                ]
            lines.append(f"  {source:<{width}}  " + "  ".join(texts))
    return lines


def _summary_lines(ds) -> list[str]:
    """The summary lines of a result: :func:`_peak_lines` of a run, or of each run of a sweep
    (its dimensions carry a ``case_key``) followed by the sweep's envelopes."""
    from rpvuq.study.sweep import swept_dims

    swept = swept_dims(ds)
    if not swept:
        return _peak_lines(ds)
    runs = ds.drop_vars([name for name in ds.data_vars if "_envelope" in name])
    lines = []
    for combo in itertools.product(*(range(ds.sizes[d]) for d in swept)):
        where = dict(zip(swept, combo, strict=True))
        lines.append(", ".join(f"{d} = {ds[d].values[i]}" for d, i in where.items()) + ":")
        lines += [f"  {line}" for line in _peak_lines(runs.isel(where))]
    for name in ds.data_vars:
        if name.startswith("peak_acceleration_envelope_"):
            over = name.removeprefix("peak_acceleration_envelope_")
            title = f"envelope over {over} (the {over} that gave it)"
            lines += _peak_tables(ds["peak_acceleration_envelope"], title, which=ds[name])
    return lines


def _peak_lines(ds) -> list[str]:
    """A few summary lines of a run's Dataset (whichever of the known variables it holds)."""
    lines = []
    if "midspan_deflection" in ds and "time" in ds["midspan_deflection"].dims:
        deflection = ds["midspan_deflection"]
        values = np.asarray(deflection.values, dtype=float)
        time = np.asarray(deflection["time"].values, dtype=float)
        low, high = int(np.nanargmin(values)), int(np.nanargmax(values))
        unit = deflection.attrs.get("units", "")
        lines.append(
            f"mid-span deflection: min {values[low]:.6g} {unit} at t = {time[low]:.4g} s, "
            f"max {values[high]:.6g} {unit} at t = {time[high]:.4g} s"
        )
    for name, label in (("contact_force", "contact force"), ("vehicle_acceleration", "|accel.|")):
        if name not in ds or "vehicle" not in ds[name].dims:
            continue
        variable = ds[name].transpose("vehicle", ...)
        unit = variable.attrs.get("units", "")
        for index, values in enumerate(np.asarray(variable.values, dtype=float)):
            if name == "contact_force":
                text = f"min {np.nanmin(values):.6g}, max {np.nanmax(values):.6g} {unit}"
            else:
                text = f"peak {np.nanmax(np.abs(values)):.6g} {unit}"
            lines.append(f"vehicle {index} {label}: {text}")
    if "peak_acceleration" in ds and {"source", "location"} <= set(ds["peak_acceleration"].dims):
        lines += _peak_tables(ds["peak_acceleration"], "peak |z acceleration|")
    if "iteration" in ds.sizes:
        count = ds.sizes["iteration"]
        if "coupling_residual" in ds:  # a sweep pads shorter iteration histories with NaN
            count = int(np.count_nonzero(np.isfinite(ds["coupling_residual"].values)))
        lines.append(f"iterative coupling: {count} iterations")
    if "segment_ST" in ds:
        st = ds["segment_ST"].sel(statistic="peak")
        for location in ds["location"].values:
            flat = st.sel(location=location).stack(seg=("rail", "segment"))
            top = flat.sortby(flat, ascending=False)[:3]
            names = ", ".join(
                f"{rail}:{int(k)} ({float(v):.2f})"
                for (rail, k), v in zip(top["seg"].values, top.values, strict=True)
            )
            lines.append(f"{location}: segments by ST of the peak: {names}")
        if "recommended_rail" in ds:
            chosen = ", ".join(
                f"{r}:{int(k)}"
                for r, k in zip(
                    ds["recommended_rail"].values, ds["recommended_segment"].values, strict=True
                )
            )
            meets = (
                "meets" if ds.attrs.get("recommendation_meets_requirement") else "best achievable"
            )
            lines.append(
                f"recommended ({meets}; {ds.attrs.get('launches', 0)} launches): {chosen or 'none'}"
            )
    if "ranking" in ds and "location" in ds["ranking"].dims:
        for location in ds["location"].values:
            order = " > ".join(ds["ranking"].sel(location=location).values)
            p = float(ds["ranking_probability"].sel(location=location))
            sure = f" (ordering holds in {100 * p:.0f} % of bootstrap replicates)" if p == p else ""
            lines.append(f"{location}: {order}{sure}")
    return lines


# --------------------------------------------------------------------------------------------
# commands

#: The command line's words for the study functions' arguments (:mod:`rpvuq.study.keys`).
_OPTION_KEYS = {"n_modes": "-n/--n-modes", "path": "-o/--output"}


def _parse_set(items) -> dict:
    """``--set KEY=VALUE`` options as {key: value}; VALUE is read as a TOML value (numbers,
    booleans, quoted strings, arrays), and as a plain string when it is not one."""
    values = {}
    for item in items or ():
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"--set {item!r}: expected KEY=VALUE, e.g. motion.exit_velocity=36")
        try:
            value = tomllib.loads(f"v = {text.strip()}")["v"]
        except (tomllib.TOMLDecodeError, RecursionError):
            value = text.strip()
        values[key.strip()] = value
    return values


def _case_file(argument: str) -> str:
    """A case file argument: a path, or the name of a bundled case (``reference``,
    ``source_contributions``: found in the checkout or the installed data)."""
    from rpvuq.paths import bundled_case

    if Path(argument).suffix or Path(argument).exists() or "\0" in argument:
        return argument
    path = bundled_case(argument)
    return argument if path is None else str(path)


def _load(args):
    """The case of ``args.case`` with its ``--set`` values (validated as the file is)."""
    args.case = _case_file(args.case)
    case = load_case(args.case, allow_external_files=args.allow_external_files)
    values = _parse_set(args.set)
    if not values:
        return case
    try:
        return case.with_values(values)
    except ConfigError as exc:
        raise ConfigError(f"{args.case} with --set: {exc}") from None


def _cmd_check(args) -> int:
    case = _load(args)
    if not args.fast:  # the models and data files (no solve)
        from rpvuq.study import check_case

        try:
            check_case(case)
        except ConfigError as exc:
            raise ConfigError(f"{args.case}: {exc}") from None
    print(f"ok: {case.summary()}")
    return EXIT_OK


def _is_model(argument: str) -> bool:
    """Whether ``rpvuq modes`` got a model (a bundled name or a model definition TOML with a
    ``[model]`` table) rather than a case file."""
    if argument in BUNDLED_MODELS:
        return True
    path = Path(argument)
    if path.suffix != ".toml" or "\0" in argument or not path.is_file():
        return False
    try:
        data = tomllib.loads(read_text(path, what="model or case file", max_bytes=MAX_CASE_BYTES))
    except (ConfigError, tomllib.TOMLDecodeError, RecursionError):
        return False  # load_case reports it
    return "model" in data and "case" not in data


def _cmd_modes(args) -> int:
    from rpvuq.study import case_modes, model_modes
    from rpvuq.study.keys import case_keys

    output = _output(args, [args.case] if Path(args.case).is_file() else [])
    if _is_model(args.case):
        with case_keys(_OPTION_KEYS):
            ds = model_modes(args.case, args.n_modes)
        _print_model_modes(ds)
        ds = ds.assign_attrs(model_source=str(args.case), rpvuq_version=rpvuq.__version__)
    else:
        args.case = _case_file(args.case)
        if not Path(args.case).suffix and not Path(args.case).exists():
            raise ConfigError(
                f"{args.case!r} is neither a file, a bundled case nor a bundled model; models: "
                f"{', '.join(BUNDLED_MODELS)} (or a case / model definition .toml file)"
            )
        case = load_case(args.case, allow_external_files=args.allow_external_files)
        with case_keys(_OPTION_KEYS):
            ds = case_modes(case, args.n_modes)
        _print_case_modes(case.name, ds)
    if output is not None:
        _write(ds, output, args.overwrite)
        print(f"wrote {output}")
    return EXIT_OK


def _output(args, inputs=()) -> Path | None:
    """The checked ``-o`` path (None if not given), before anything is computed."""
    from rpvuq.io import check_output_path
    from rpvuq.study.keys import case_keys

    if args.output is None:
        return None
    with case_keys(_OPTION_KEYS):
        return check_output_path(args.output, overwrite=args.overwrite, inputs=inputs)


def _write(ds, output: Path, overwrite: bool) -> None:
    from rpvuq.io import write_dataset
    from rpvuq.study.keys import case_keys

    with case_keys(_OPTION_KEYS):
        write_dataset(ds, output, overwrite=overwrite)


def _cmd_run(args) -> int:
    from rpvuq.study import run_case

    case = _load(args)
    if args.output is None:
        args.output = f"{case.name}.nc"
    output = _output(args, input_files(case))
    say = _stage_printer(args.quiet)
    say(f"running {case.summary()}")
    started = time.monotonic()
    with _progress(say):
        ds = run_case(case) if args.scheduler is None else run_case(case, client=args.scheduler)
    say(f"solved in {time.monotonic() - started:.1f} s; writing {output}")
    _write(ds, output, args.overwrite)
    simulated = ""
    if "time" in ds.coords and ds.sizes.get("time", 0) > 1:
        span = float(ds["time"].values[-1] - ds["time"].values[0])
        simulated = f", {span:.4g} s simulated"
    print(f"{case.name}: {case.kind}{simulated}")
    for line in _summary_lines(ds):
        print(f"  {line}")
    print(f"wrote {output}")
    return EXIT_OK


_OVERWRITE_HELP = "replace an existing output file (never an input of the run or a non-file)"


def _stage_printer(quiet: bool):
    """``say(text)``: a stage line on stderr when it is a terminal and not ``--quiet``."""
    if quiet or not sys.stderr.isatty():
        return lambda text: None
    return lambda text: print(f"{_PROG}: {text}", file=sys.stderr, flush=True)


@contextlib.contextmanager
def _progress(say):
    """Within the block, the studies' progress messages (the ``rpvuq`` logger at INFO: set-up
    stages, sweep runs, ensemble batches) go to ``say``."""

    class Say(logging.Handler):
        def emit(self, record):
            say(record.getMessage())

    logger = logging.getLogger("rpvuq")
    handler, level = Say(logging.INFO), logger.level
    logger.addHandler(handler)
    logger.setLevel(logging.INFO)
    try:
        yield
    finally:
        logger.removeHandler(handler)
        logger.setLevel(level)


_EXTERNAL_HELP = (
    "read data and model files outside the case file's folder and the bundled data "
    "(as case.allow_external_files = true)"
)


def _case_options(parser) -> None:
    parser.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="change one case key (dotted, e.g. motion.exit_velocity=36); repeatable",
    )
    parser.add_argument("--allow-external-files", action="store_true", help=_EXTERNAL_HELP)


class _Stopped(BaseException):
    """SIGTERM or SIGHUP, raised where the process is so that clean-ups run."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def _stop(signum, _frame):
    raise _Stopped(signum)


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, like every other rpvuq error."""

    def error(self, message: str):
        command = self.prog.removeprefix(_PROG).strip()
        where = f"{command}: " if command else ""
        _error(f"{where}{message} (see '{self.prog} --help')")
        raise SystemExit(EXIT_BAD_INPUT)


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog=_PROG,
        description="Launch dynamics of a remotely piloted air vehicle on a flexible launcher.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {rpvuq.__version__}")
    commands = parser.add_subparsers(title="commands", required=True, metavar="COMMAND")

    run = commands.add_parser("run", help="run a case and write its result Dataset")
    run.add_argument("case", metavar="CASE.toml", help="the case file")
    run.add_argument(
        "-o", "--output", metavar="OUT.nc", help="result file (default: <case name>.nc here)"
    )
    run.add_argument("--overwrite", action="store_true", help=_OVERWRITE_HELP)
    run.add_argument(
        "-q", "--quiet", action="store_true", help="no stage lines on stderr (none when piped)"
    )
    run.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run a study's evaluations on this existing dask cluster (e.g. tcp://host:8786), "
        "used unchanged (sensitivity cases; default: in this process)",
    )
    _case_options(run)
    run.set_defaults(handler=_cmd_run)

    check = commands.add_parser("check", help="validate a case file, print a one-line summary")
    check.add_argument("case", metavar="CASE.toml", help="the case file")
    _case_options(check)
    check.add_argument(
        "--fast",
        action="store_true",
        help="check the case file only (not its models and data files; starts in under a second)",
    )
    check.set_defaults(handler=_cmd_check)

    modes = commands.add_parser(
        "modes",
        help="natural frequencies of a case's structure, or of a model vs its targets",
    )
    modes.add_argument(
        "case",
        metavar="CASE.toml|MODEL",
        help="a case file, a bundled model (" + ", ".join(BUNDLED_MODELS) + ") or a model "
        "definition TOML",
    )
    modes.add_argument("-o", "--output", metavar="OUT.nc", help="write the modes Dataset here")
    modes.add_argument("--overwrite", action="store_true", help=_OVERWRITE_HELP)
    modes.add_argument("--allow-external-files", action="store_true", help=_EXTERNAL_HELP)
    modes.add_argument(
        "-n",
        "--n-modes",
        type=int,
        metavar="N",
        help="number of modes (default: solver.modes of the case; for a model its number of "
        "target frequencies, elastic modes only)",
    )
    modes.set_defaults(handler=_cmd_modes)

    from rpvuq.report.command import add_report_command

    add_report_command(commands)
    return parser


def console() -> int:
    """The ``rpvuq`` console script and ``python -m rpvuq``: :func:`main` on ``sys.argv``.

    The objects a command built are then left to the process's exit (``gc.freeze``): the
    interpreter's last garbage collection over them took about 0.1 s of a launch case's
    ``rpvuq check`` (alternating runs, 2026-12-20); every file is closed and every temporary
    removed before :func:`main` returns. Not done by :func:`main` itself, which a program may
    call many times."""
    code = main()
    gc.freeze()
    return code


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line with ``argv`` (default ``sys.argv[1:]``); return the exit status."""
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # an argument error (one line printed) or --help/--version
        return exc.code if isinstance(exc.code, int) else EXIT_BAD_INPUT
    previous = {sig: signal.signal(sig, _stop) for sig in (signal.SIGTERM, signal.SIGHUP)}
    try:
        return args.handler(args)
    except _Stopped as exc:
        _error(f"stopped by {signal.Signals(exc.signum).name}; no result written")
        return 128 + exc.signum
    except ConvergenceError as exc:
        _error(f"not converged: {exc}")
        return EXIT_NOT_CONVERGED
    except ConfigError as exc:
        _error(exc)
        return EXIT_BAD_INPUT
    except RpvuqError as exc:
        _error(exc)
        return EXIT_ERROR
    except KeyboardInterrupt:
        _error("interrupted")
        return 130
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
