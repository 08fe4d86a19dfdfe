"""Benchmark: start-up time of ``import rpvuq``, ``import rpvuq.cli`` and ``rpvuq check``.

Each command runs in a fresh ``python`` subprocess (one BLAS thread, the worktree first on
``PYTHONPATH``), several times (full: 5, quick: 1); the figure is the median wall time
(quick: ``import rpvuq.cli`` is the bare start plus its ``-X importtime`` cumulative time). The
peer, measured in the same run, is the bare interpreter (``python -c pass``): the floor no
import can go below. The import-time breakdown comes from one ``python -X importtime -c
"import rpvuq.cli"``: the cumulative time of the heaviest modules is in the row's note.

What the profile shows (the targets' ≤ 1 s): ``import rpvuq`` itself is light (rpvuq.errors
only); ``rpvuq.cli`` pulls in ``rpvuq.io`` (xarray, hence pandas: about 0.7–1.2 s) and
``rpvuq.config``, whose ``rpvuq.config.launch`` imports ``rpvuq.vsi.launch_coupling`` (the
whole ``rpvuq.vsi``, ``rpvuq.fe`` and ``scipy.interpolate``/``scipy.optimize``: 0.6–0.7 s)
and ``rpvuq.config.beam`` imports ``rpvuq.models.beams`` (``rpvuq.models`` and its definition
package). ``rpvuq check`` needs neither xarray nor the solvers: importing ``rpvuq.io`` inside
the commands that write results (``run``, ``modes``), and in ``rpvuq.config`` taking the few
constants it needs from the kernels from a light module (or importing the kernels inside the
validators that use them), would leave numpy, scipy's core and the config modules — the changes
that would meet the target, in files this suite does not own.

The models package (issue 16/17): ``rpvuq.models`` now loads its names on first use (PEP 562),
and scipy.spatial (panels) and scipy.sparse.csgraph (the connectivity check) are imported where
a definition is read, so ``import rpvuq.models.beams`` (what a beam case's ``check`` needs from
the models) costs rpvuq.fe and its scipy.sparse/scipy.linalg only: CPU time 0.48 -> 0.34 s,
``import rpvuq.models`` 0.54 -> 0.04 s (median of 5, one BLAS thread, the shared 2-core machine
under load). ``rpvuq check`` of the beam case stays at 1.7-1.8 s CPU: after the models it
imports ``rpvuq.study``, whose ``__init__`` imports both studies (``rpvuq.study.launch``:
scipy.signal, scipy.stats, xarray/pandas) to register them, about 1 s of it; ``rpvuq.fe``'s
``__init__`` imports every fe module (scipy.sparse, scipy.linalg) for one constant. Registering
the studies by kind name (imported when a case of that kind is checked or run) and a lazy
``rpvuq.fe`` would leave the beam case's check about numpy, the config modules and rpvuq.fe.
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


def import_breakdown(module="rpvuq.cli", top=8):
    """(cumulative seconds of ``module``, [(name, cumulative seconds)] of the :data:`WATCHED`
    modules, largest first), as ``python -X importtime`` reports them (a module is counted
    where it is first imported)."""
    out = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", f"import {module}"],
        check=True,
        capture_output=True,
        text=True,
        env=_env(),
        cwd=ROOT,
    ).stderr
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
    return rows
