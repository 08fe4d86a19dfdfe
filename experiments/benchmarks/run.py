"""The benchmark suite: rpvuq against its peers and against the arithmetic limit, in one table.

Runs every benchmark module of this folder (each a ``run(quick) -> list[Row]``, see
``common.py``), prints one Markdown table and writes the rows as JSON::

    python experiments/benchmarks/run.py [--quick] [--only NAME ...] [--json PATH]

The JSON goes to ``--json PATH`` or, for a run of the whole suite, ``last_run.json`` here
(``last_run_quick.json`` with ``--quick``, ignored by git). ``--quick`` uses small sizes (stated
in each row) so that the whole suite runs in under a minute (``tests/test_benchmarks.py`` runs
it, untimed). One BLAS thread throughout (set before numpy
loads); numba keeps its threads. A missing optional peer (OpenSeesPy) is a note in its row, not
a failure. ``bench_shell_modal.py`` is separate (its own CLI).
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import datetime  # noqa: E402
import importlib  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

#: The benchmark modules, in the order of the table.
BENCHMARKS = (
    "moving_force",
    "modal_integration",
    "launch",
    "ensemble",
    "pce_indices",
    "ishigami",
    "memory",
    "startup",
    "assembly",
    "coupled_newmark",
    "contact_options",
)


def machine() -> str:
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return (
        f"{platform.node()}, {os.cpu_count()} CPUs, load average {load:.1f} at start, "
        f"Python {platform.python_version()}, {platform.machine()}"
    )


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes, under one minute")
    parser.add_argument("--only", nargs="+", choices=BENCHMARKS, help="run these benchmarks")
    parser.add_argument(
        "--json",
        type=Path,
        help="write the rows there (default: last_run.json here, last_run_quick.json with "
        "--quick; the full one is the record of the README's table)",
    )
    args = parser.parse_args(argv)
    from common import table

    host = machine()  # the load average at the start
    started = time.perf_counter()
    rows, seconds = [], {}
    for name in args.only or BENCHMARKS:
        t0 = time.perf_counter()
        module = importlib.import_module(name)
        rows.extend(module.run(args.quick))
        seconds[name] = time.perf_counter() - t0
        print(f"[{name}: {seconds[name]:.1f} s]", file=sys.stderr, flush=True)
    total = time.perf_counter() - started
    stamp = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    print(f"rpvuq benchmarks ({'quick' if args.quick else 'full'}), {stamp}, {machine()}")
    print(table(rows))
    print(f"suite: {total:.0f} s (" + ", ".join(f"{k} {v:.0f}" for k, v in seconds.items()) + ")")
    path = args.json
    if path is None and not args.only:  # a partial run does not replace the record
        path = HERE / ("last_run_quick.json" if args.quick else "last_run.json")
    if path is not None:
        doc = {
            "date": stamp,
            "machine": host,
            "quick": args.quick,
            "seconds": seconds,
            "rows": [r.as_dict() for r in rows],
        }
        path.write_text(json.dumps(doc, indent=1, default=float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
