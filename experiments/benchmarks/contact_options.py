"""Benchmark: one VSI solve of the reference launch per contact option, against the spring path.

``experiments/launch/reference.toml`` (RPV+shuttle on the launcher, measured rails, 40 m/s,
dt = 0.25 ms, 2881 samples, the case's iterative coupling: IQN-ILS over 20 ms windows) is built
once per contact scenario (``contact.scenario``: ``running_only``, the spring path of issue 12;
``running_and_upstop`` with the case's up-stops, 0.5 mm clearance, compression-only;
``all_wheels``; ``unilateral``) and its VSI solve (:func:`rpvuq.study.launch.solve_launch_problem`,
the models, modes and problem built before) timed, the scenarios in turn, best of ``repeat``
rounds, so that a load change on the shared machine hits every option alike. Target (issue 12):
every option within 3x of ``running_only`` measured in the same run. Also timed in the same run:

- before: the same solves with the per-step pure-numpy contact solve and ``einsum`` shape rows
  (the paths the compiled kernels replaced; the compiled ones agree with them to round-off,
  ``tests/vsi/launch_coupling/test_active_set.py``, ``test_shape_rows.py``);
- a new rail field (issue 12: 0.2 s for one more launch): ``launch_problem`` on the same models
  and motion with the rails scaled by 1.1, then its solve (what ``LaunchSetup.run(rails=...)``
  does for the VSI part).

What the profiler showed (cProfile of one solve, loaded 2-core machine, before the kernels):
``running_only`` 0.07-0.11 s, 178 vehicle passes over 36 windows (7 per window): the diagonal
vehicle pass (numpy, 30 %), the IQN-ILS update (its QR, 25 %), the launcher's shape rows at the
wheels by ``einsum`` (6 products per pass, 20 %), the launcher pass (10 %), the static state
(``initial_state``, 2 solves). ``running_and_upstop`` 0.9 s (4 compression-only up-stops):
90 % in the per-step Python loop of ``stepping._step_solve`` / ``_contact_step`` (16,880 steps,
~50 us each: a dense 2m x 2m product for the block-diagonal FOH step, ``np.eye``,
``array_equal``, ``any`` per active-set sweep). ``unilateral`` / ``all_wheels``: the same loop
over 292 / 307 passes (12 and 11 per window: the contact switches slow the iteration's
convergence, 1.6x the spring path's passes whatever the kernel costs). After: the window of
steps is one numba call (``launch_coupling.active_set``; 10-14 us per step under load, inverse
per contact state by numpy once), the shape rows one numba pass (``launch_coupling.shape_rows``);
what is left is the IQN-ILS update (numpy QR per iteration, 20-25 %), the numba kernels (35 %)
and the numpy glue per pass.

Measured (2026-12-19, the shared 2-core machine, load average 4.7, best of 3; numpy paths →
compiled in the same run): ``running_only`` 0.070 → 0.060 s; ``running_and_upstop`` 0.71 →
0.080 s (1.3x the spring path); ``all_wheels`` 1.23 → 0.148 s (2.5x); ``unilateral`` 1.26 →
0.136 s (2.3x); compiled and numpy wheel loads within 6e-13 of the dynamic load; a new rail
field 0.067 s (``launch_problem`` 0.007 s, solve 0.060 s). A whole launch with other rails
through ``LaunchSetup.run(rails=...)`` took 0.27 s (0.44 s with the numpy paths and the
stability check redone, same run), the SRS 0.1 s of it.

Part of ``run.py``; ``--quick``: ``running_only`` and ``unilateral``, one round, no "before".
"""

import dataclasses
import time
from pathlib import Path

import numpy as np
from common import Row

CASE = Path(__file__).resolve().parents[1] / "launch" / "reference.toml"
SCENARIOS = ("running_only", "running_and_upstop", "all_wheels", "unilateral")


class _NumpyPaths:
    """The pure-numpy contact steps and einsum shape rows, for the 'before' timings."""

    def __enter__(self):
        import rpvuq.vsi.launch_coupling.shape_rows as shape_rows
        import rpvuq.vsi.launch_coupling.stepping as stepping

        self._saved = (stepping.compiled_available, shape_rows._kernels)
        stepping.compiled_available = lambda: False
        shape_rows._kernels = lambda: None
        return self

    def __exit__(self, *exc):
        import rpvuq.vsi.launch_coupling.shape_rows as shape_rows
        import rpvuq.vsi.launch_coupling.stepping as stepping

        stepping.compiled_available, shape_rows._kernels = self._saved


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def measure(repeat=3, before=True, scenarios=SCENARIOS):
    """Seconds per scenario (best of ``repeat`` rounds), the 'before' seconds (or None), the
    new-rail-field seconds (build, solve) and the largest relative wheel-load difference
    between the compiled and numpy paths."""
    from rpvuq.config import load_case
    from rpvuq.study.launch import (
        launch_bodies,
        launch_motion,
        launch_problem_of_case,
        launch_rails,
        solve_launch_problem,
    )
    from rpvuq.vsi import launch_coupling as lc

    case = load_case(CASE)
    bodies = launch_bodies(case)
    runs = {}
    for name in scenarios:
        c = case.with_values({"contact.scenario": name})
        problem, _ = launch_problem_of_case(c, bodies=bodies)
        solve_launch_problem(c, problem)  # warm: numba, caches
        runs[name] = (c, problem)
    best = dict.fromkeys(scenarios, np.inf)
    old = dict.fromkeys(scenarios, np.inf) if before else None
    diff = dict.fromkeys(scenarios, 0.0)
    for _ in range(repeat):
        for name, (c, problem) in runs.items():
            t, new = _timed(lambda c=c, p=problem: solve_launch_problem(c, p))
            best[name] = min(best[name], t)
            if before:
                with _NumpyPaths():
                    t, ref = _timed(lambda c=c, p=problem: solve_launch_problem(c, p))
                old[name] = min(old[name], t)
                dyn = np.max(np.abs(ref.wheel_load - ref.static_load[:, None]))
                diff[name] = max(diff[name], np.max(np.abs(new.wheel_load - ref.wheel_load)) / dyn)
    # a new rail field on the spring path: a new problem on the same models and motion
    c, p = runs["running_only"]
    motion, _ = launch_motion(c, bodies[0])
    rails = _Scaled(launch_rails(c), 1.1)
    build, solve = np.inf, np.inf
    for _ in range(repeat):
        tb, prob = _timed(
            lambda: lc.launch_problem(
                p.vehicle,
                p.launcher,
                motion,
                rails,
                time_step=p.dt,
                n_steps=p.nt - 1,
                inertia=p.inertia,
            )
        )
        ts, _ = _timed(lambda prob=prob: solve_launch_problem(c, prob))
        build, solve = min(build, tb), min(solve, ts)
    return best, old, (build, solve), diff


@dataclasses.dataclass(frozen=True)
class _Scaled:
    """Rails scaled by a factor (a new rail field of the same shape)."""

    rails: object
    factor: float

    def evaluate(self, rail, x):
        return tuple(self.factor * np.asarray(v) for v in self.rails.evaluate(rail, x))


def run(quick: bool) -> list[Row]:
    repeat = 1 if quick else 3
    scenarios = ("running_only", "unilateral") if quick else SCENARIOS
    best, old, (build, solve), diff = measure(repeat, not quick, scenarios)
    base = best["running_only"]
    size = "reference launch, 2881 samples, iterative (20 ms windows)" + (
        " (quick: 1 round, 2 options)" if quick else f", best of {repeat} rounds"
    )
    rows = []
    for name in scenarios:
        ratio = best[name] / base
        note = ""
        if old is not None:
            ratio_old = old[name] / old["running_only"]
            note = (
                f"before (numpy steps, einsum) {old[name]:.3f} s = {ratio_old:.1f}x its spring "
                f"path; compiled vs numpy wheel loads {diff[name]:.1e} of the dynamic load"
            )
        rows.append(
            Row(
                benchmark=f"contact option {name}: one VSI solve",
                size=size,
                rpvuq_s=best[name],
                peer="running_only (spring path), same run",
                peer_s=base,
                target="<= 3x the spring path",
                met=None if name == "running_only" else bool(ratio <= 3.0),
                note=note,
                ratio_label="option/spring",
                ratio_value=ratio,
                extra={"before_s": None if old is None else old[name], "load_diff": diff[name]},
            )
        )
    total = build + solve
    rows.append(
        Row(
            benchmark="new rail field: VSI problem + solve (running_only)",
            size=size,
            rpvuq_s=total,
            peer="",
            target="<= 0.2 s (issue 12, whole launch)",
            met=bool(total <= 0.2),
            note=f"launch_problem {build:.3f} s, solve {solve:.3f} s",
            extra={"build_s": build, "solve_s": solve},
        )
    )
    return rows


if __name__ == "__main__":
    from common import table

    print(table(run(False)))
