"""Benchmark: start-up time of ``import rpvuq``, ``import rpvuq.cli`` and ``rpvuq check``.

Each command runs in a fresh ``python`` subprocess (one BLAS thread, the worktree first on
``PYTHONPATH``), several times (full: 5, quick: 1); the figure is the median wall time
(quick: ``import rpvuq.cli`` is the bare start plus its ``-X importtime`` cumulative time). The
peer, measured in the same run, is the bare interpreter (``python -c pass``): the floor no
import can go below. The import-time breakdown comes from one ``python -X importtime -c
"import rpvuq.cli"``: the cumulative time of the heaviest modules is in the row's note.

What the profile showed, and what was done (2026-12-20). ``import rpvuq.cli`` cost 0.6 s:
``rpvuq.config.maintenance`` needs one module of ``rpvuq.excitation``, whose ``__init__``
imported every excitation module (the release solvers, scipy.optimize). The kernel packages
``excitation``, ``spectral``, ``vsi`` and ``fe`` now load their names on first use
(:mod:`rpvuq.lazy`), scipy.signal (a window function in the maximax PSD) and
scipy.interpolate (the unevenness spline) are imported where they are used, and the study's run
layer (xarray and pandas, the sources' kernels, :mod:`rpvuq.study.launch_setup`) where a launch
is run: ``import rpvuq.cli`` 0.6 -> 0.19 s, the beam case's check 0.7-0.9 -> 0.57 s,
the reference launch's 1.5-1.7 -> 1.2-1.6 s (one BLAS thread, the machine shared with other
work; in the quiet full run of 02:06 UTC 0.15, 0.40 and 1.11 s). ``tests/test_lazy.py``
keeps xarray, pandas, scipy.signal and numba out of both checks.

A launch case's check stays above the 1 s target (1.11 s quiet: imports 0.7 s, mostly scipy's
``interpolate``, which loads ``optimize`` and ``special``, ``linalg`` and ``sparse``, all used
by the check; its own work 0.37 s), because of what it does: issue 17
requires that what ``check`` passes ``run`` does not refuse for input reasons, so the check
loads the models, computes the retained modes of both bodies for the time-step rule (dense
``eigh``, ~40 % of the check), smooths the measured rails (scipy's ``make_smoothing_spline``
with GCV, ~15 %) and solves the thrust scale for the exit velocity (a root on RK4 runs, ~20 %;
the probes now integrate only to the run's end, 0.45 -> 0.23 s). The note of that row gives the
split measured in the same run; ``rpvuq check --fast`` (the file alone) takes about 0.4 s.

After the full run of 02:06 UTC the check stopped fitting the measured rails (a rail file is
read and checked; :class:`~rpvuq.excitation.rail_profiles.SplineProfile` fits its spline at the
first evaluation, and the check's VSI problem is sampled on smooth rails): no scipy.interpolate
and no six smoothing splines. Alternating runs at 02:20 UTC (the host slower than in the full
run: the beam case's check 0.64 s there against 0.40 s), medians of 5–6: the reference launch's
check 1.57 s before that change, 1.42 s after, 2.98 s at the start of the day's work (commit
5331e9b); the beam case's 0.97 -> 0.64 s.

Then the thrust scale's root stopped using ``scipy.optimize.brentq``: importing scipy.optimize
loads scipy.special, scipy.fft and scipy.spatial, which nothing else in the check needs
(``rpvuq.excitation.thrust_scale.bracketed_root``, a bracketed regula falsi, takes as many
evaluations). Alternating runs with a bisection stand-in for brentq (02:25 UTC): 1.39 -> 1.09 s
medians of 6.
"""

import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from common import Row

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "experiments" / "launch" / "reference.toml"
BEAM_CASE = ROOT / "experiments" / "beam" / "simply_supported_moving_force.toml"


def _env():
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    return env


def _median_wall(args, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(args, check=True, capture_output=True, env=_env(), cwd=ROOT)
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def _python(*args):
    """(stdout, stderr) of ``python ARGS`` in a fresh interpreter (the worktree first)."""
    out = subprocess.run(
        [sys.executable, *args], check=True, capture_output=True, text=True, env=_env(), cwd=ROOT
    )
    return out.stdout, out.stderr


def import_breakdown(module="rpvuq.cli", top=8):
    """(cumulative seconds of ``module``, [(name, cumulative seconds)] of the :data:`WATCHED`
    modules, largest first), as ``python -X importtime`` reports them (a module is counted
    where it is first imported)."""
    _, out = _python("-X", "importtime", "-c", f"import {module}")
    rows = []
    for line in out.splitlines():
        m = re.match(r"import time:\s+(\d+) \|\s+(\d+) \|(\s*)(\S+)", line)
        if m:
            rows.append((m.group(4), int(m.group(2)) / 1e6))
    total = next((c for name, c in rows if name == module), None)
    chosen = [(n, c) for n, c in rows if n in WATCHED]
    chosen.sort(key=lambda r: -r[1])
    return total, chosen[:top]


#: The modules whose cumulative import time the note quotes.
WATCHED = (
    "rpvuq.io",
    "xarray",
    "pandas",
    "rpvuq.config",
    "rpvuq.config.launch",
    "rpvuq.config.beam",
    "rpvuq.vsi.launch_coupling",
    "rpvuq.models",
    "scipy.interpolate",
    "scipy.sparse",
    "numpy",
)


#: The work of a launch case's check, by the function that does it (cProfile's cumulative time).
CHECK_WORK = {
    "modal_analysis": "eigen-solves (time-step rule)",
    "read_rail_csv": "rail files read and checked",
    "thrust_scale_for_exit": "thrust scale for the exit velocity",
}

_PROFILE_CHECK = """
import cProfile, json, pstats, sys, time
t0 = time.perf_counter()
import rpvuq.cli, rpvuq.study.launch
t1 = time.perf_counter()
profile = cProfile.Profile()
profile.enable()
try:
    rpvuq.cli.main(["check", sys.argv[1]])
except SystemExit as exc:
    assert not exc.code
profile.disable()
t2 = time.perf_counter()
stats = pstats.Stats(profile).stats
work = {}
for (_, _, name), (_, _, _, cumulative, _) in stats.items():
    if name in json.loads(sys.argv[2]):
        work[name] = work.get(name, 0.0) + cumulative
print(json.dumps({"imports": t1 - t0, "check": t2 - t1, "work": work}))
"""


def check_breakdown(case=CASE):
    """Seconds of ``rpvuq check CASE`` in one fresh interpreter: the imports of the CLI and the
    launch study, the check itself (profiled: times are inflated by cProfile, the shares are
    what the note quotes) and the cumulative time of each :data:`CHECK_WORK` function."""
    import json

    out, _ = _python("-c", _PROFILE_CHECK, str(case), json.dumps(list(CHECK_WORK)))
    return json.loads(out.splitlines()[-1])


def _check_note(parts) -> str:
    imports, check = parts["imports"], parts["check"]
    shares = ", ".join(
        f"{CHECK_WORK[name]} {100 * t / check:.0f} %" for name, t in parts["work"].items()
    )
    return (
        f"imports (rpvuq.cli + rpvuq.study.launch) {imports:.2f} s; the check itself "
        f"{check:.2f} s under cProfile, of it: {shares}"
    )


def run(quick: bool) -> list:
    """Rows of the table (see the module docstring)."""
    repeat = 1 if quick else 5
    py = sys.executable
    bare = _median_wall([py, "-c", "pass"], repeat)
    total, heavy = import_breakdown()
    breakdown = ", ".join(f"{n} {c:.2f}" for n, c in heavy)
    rows = []
    for label, args in (
        ("start-up: import rpvuq", [py, "-c", "import rpvuq"]),
        ("start-up: import rpvuq.cli", [py, "-c", "import rpvuq.cli"]),
        ("start-up: rpvuq check (reference launch)", [py, "-m", "rpvuq", "check", str(CASE)]),
        ("start-up: rpvuq check (beam case)", [py, "-m", "rpvuq", "check", str(BEAM_CASE)]),
        ("start-up: import rpvuq.models.beams", [py, "-c", "import rpvuq.models.beams"]),
    ):
        if quick and args[-1] == "import rpvuq.cli":
            t = bare + total  # quick: the importtime run's figure, not a separate one
        else:
            t = _median_wall(args, repeat)
        rows.append(
            Row(
                benchmark=label,
                size=f"median of {repeat} runs" + (" (quick)" if quick else ""),
                rpvuq_s=t,
                peer="bare interpreter (python -c pass)",
                peer_s=bare,
                estimate_s=bare,
                estimate="the bare interpreter's start",
                target="<= 1 s",
                met=t <= 1.0,
                ratio_label="peer/rpvuq",
            )
        )
    rows[1].note = f"-X importtime: rpvuq.cli {total:.2f} s cumulative; {breakdown}"
    rows[2].note = _check_note(check_breakdown())
    return rows
