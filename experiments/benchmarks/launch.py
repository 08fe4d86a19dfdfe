"""Benchmark: one launch after set-up, and the set-up, by stage, on one core (two sources, the VSI
run alone; and all six sources through the public API).

Runs ``experiments/launch/reference.toml`` (bundled RPV+shuttle and launcher, running wheels on
the bundled measured rails, 40 m/s, k_c = 5e7 N/m, dt = 0.25 ms) through today's launch path,
two sources (track unevenness and launcher feedback), with the process pinned to one core and one
BLAS thread:

- **set-up**: ``rpvuq.study.launch.launch_problem_of_case`` timed by stage (models read, vehicle
  modes and contact statics ``vehicle_modal``, launcher modes ``launcher_modal``, rails, the
  problem on the time grid ``launch_problem``, the time-step accuracy rule), each stage a thin
  timing wrapper around the module attribute the study layer calls;
- **one launch**: ``solve_launch_problem`` (the case's IQN-ILS over 20 ms windows, tolerance
  1e-4), best of the repeats, after one untimed solve that loads the numba kernels;
- peers in the same run: the monolithic exact solve (contact forces solved at every step) and,
  in the full run, the monolithic Newmark solve, with their agreement (wheel loads).

Estimate (flop count of the iterative solve): per step and pass
``20 (m_v + m_L) + 8 n_w m_v + 14 n_w m_L`` flop — the exact modal recursions of both bodies
(20 flop per mode), the wheel forces onto the vehicle modes and its wheel motion back (8 per
wheel and mode) and the moving loads onto the launcher plus the six feedback terms (14 per wheel
and launcher mode) — times the samples and the passes (the largest iteration count of a window,
an upper bound), at the measured DGEMM rate.

Six sources (:data:`SIX_SOURCES`, the source study's case: track unevenness, launcher feedback,
initial transient, release, engine, rocket exhaust on one 0.87 s clock, 3,482 samples of
0.25 ms, six sensor points) through the public API: ``setup = prepare_launch(case)`` (timed, by
``setup.timings``), ``setup.run()`` once (the case's VSI run, solved once and kept, and the numba
cache loads), then **one more launch** ``setup.run(levels={"engine": 1.5, "rocket_exhaust":
1.5}, seeds={"engine": 3})``, the median of the repeats, each interleaved with the **former
path** in the same run (:func:`former_path`: every source's SRS by ``lfilter`` per frequency
and every spectrum recomputed each run, as before the SRS kernel), with the stages of a run
timed (random realisations, SRS, maximax PSD, the rest: Dataset assembly) and the spectra of
the two paths compared. Estimate: the SRS's flop (:func:`srs_flops`) at the DGEMM rate. The
full run adds a launch on other rails (track unevenness at level 0.5: the VSI problem rebuilt
and solved again); ``--quick`` runs one repeat on the case with a fully correlated exhaust
(its diffuse-field cross-PSDs are the largest stage of the set-up).

What cProfile showed of one more six-source launch (levels and a seed), before the SRS kernel
(23:45 UTC, load average 2.7–4.2, one core, 0.162 s under the profiler; 0.12–0.17 s per run
unprofiled, 0.29–0.35 s at the load of the source study's own run): the shock response
spectrum 0.131 s (``shock_response_spectrum``: 162 ``lfilter`` calls, one per frequency for the
36 source histories and again for the 6 combined ones, 0.118 s in scipy's C filter), the two
random realisations 0.016 s (``realise_psd``: the cross-PSD factors ``psd_factor`` 7 ms,
``eigh`` 4 ms), the maximax PSD 6 ms (FFTs 5 ms), the Dataset 4 ms, the VSI run 0 (kept).
After (23:51 UTC, load average 4.5–4.8): 0.098 s under the profiler, 0.080–0.089 s per run
unprofiled; the SRS 12 ms (one compiled pass over the 18 histories still computed: the random
sources' and the combined; the transients' and the case's VSI sources' spectra are kept from
the set-up and scaled), and the largest stage is now the random realisations, 0.067 s at that
load (``psd_factor``'s ``eigh`` of the 6 x 6 cross-PSDs per frequency 18 ms and
``check_cross_psd`` 13 ms: seed-independent work, redone every run), then the Dataset (xarray)
15 ms.

What cProfile showed of the six-source set-up (``prepare_launch`` on the source study's case,
one core, one BLAS thread, 20 Dec 00:08–00:27 UTC at load average 0.3–2.7): 1.78 s under the
profiler for a second call in a process, 1.36–1.46 s unprofiled; the first call in a process
(what the row times) 2.0–2.6 s, the difference being once-per-process loads: the numba SRS
kernel's cache (0.3 s, in the initial-transient stage, whose history itself takes 0.06 s), the
from-rest oscillator table ``rpvuq.spectral.peaks._oscillator_table`` (0.3 s, lru-cached, in the
rocket-exhaust stage) and 0.1 s in the VSI problem. By stage (second call, median of 4 at load
0.3–0.6) [s]: bodies 0.005, vsi_problem 0.22, thrust_profile 0.22, transient_modes 0.33,
initial_transient 0.04, release 0.21, engine 0.03, rocket_exhaust 0.38.

- Eigen-solutions: five, none computed twice and none a truncation of another, so no one
  solution can serve two stages: the vehicle on its 5e7 N/m contact springs (551 free dofs, 97
  modes to 500 Hz, the VSI problem), the launcher (1,638 dofs, 47 modes to 200 Hz, sparse), the
  RPV+shuttle with its wheels held rigidly (539 dofs, 154 modes to 1,100 Hz: the transient and
  random sources), the same free along x (540 dofs, 155 modes: the thrust point's x restraint
  removed) and the free RPV (306 dofs, 126 modes). The ~540-dof ones go to the dense solver,
  which computes and Rayleigh–Ritz-refines all ``n_free`` pairs before dropping those above
  the cut-off: 0.16 s each (``eigh`` 0.36 s over the nine calls, ``_refine`` 0.22 s). Asking
  for the modes by count instead (a Sturm count, then ``n_modes``: LAPACK's subset driver) was
  tried: 3× faster (transient_modes 0.31 → 0.11 s), but bisection and inverse iteration leave
  backward errors up to 5e5 ε λ_scale on the high modes (the full solve: ≤ 62 ε) and moved the
  set-up's results by 1e-9 (peaks) to 1.6e-7 (exhaust cross-PSD), so it is not taken; the
  remedy belongs in ``rpvuq.fe.modal`` (e.g. one shift-invert step with its sparse LU, then
  Rayleigh–Ritz, on the subset).
- Rocket exhaust (0.38 s): the diffuse coherence sin(kd)/(kd) on 46 × 46 patches × 3,068
  frequencies (``np.sinc`` 0.09–0.14 s), the from-rest peak 0.18–0.24 s (the closed-form pair
  integrals over all (j, k) of the live modes, a complex ``expm1`` per pair and time, 0.09–0.15
  s; ``nonstationary_peak_factor`` 0.04–0.07 s), then the products per frequency chunk
  (``_sandwich`` 0.04 s, ``check_cross_psd`` 0.02–0.04 s): already batched over the
  frequencies (nine chunks), no Python work per frequency. Engine: 0.03 s, likewise.
- Release (0.21 s): the brake phase's ``solve_ivp`` with a Python right-hand side (9,100 calls,
  0.18 s, ``rpvuq.excitation.release_brake``); the free RPV's modes 0.04 s; its modal sums are
  vectorised. Thrust profile (0.2–0.37 s): ``brentq`` on the thrust scale, 13 integrations of
  the motion with 739,000 Python calls of the acceleration (``thrust_motion._integrate``);
  since then (2026-12-20) the probes integrate only to the run's end and the root is found by
  ``thrust_scale.bracketed_root`` (11–19 evaluations, as brentq): 0.09–0.11 s.

Changed (the exhaust stage): the from-rest pair integrals over the pairs j ≤ k only (every term
is symmetric; j < k counted twice), contracted as matrix products, built from each mode's
e^{st} (a product per pair instead of a complex ``expm1`` per pair and time: the error is
round-off of the t = ∞ value); the diffuse coherence once per distinct patch distance (453 of
the 1,035 pairs), then spread. Exhaust stage (second call) 0.38 → 0.22 s, its from-rest peak
0.20–0.24 → 0.10 s and coherence 0.10–0.11 → 0.03 s (CPU); cross-PSDs bit for bit, peaks within
1.2e-14 relative of the former. The whole set-up, the former code (b07aa65) and this one in
alternating fresh processes (4 rounds, load 0.3–0.6): first call 2.33 → 2.05 s CPU (median),
second 1.45 → 1.32 s; through this benchmark, alternating (3 rounds, load 0.2–0.6): 1.57–1.80 →
1.51–1.60 s (ratio 1.03–1.13). What remains is outside the exhaust: the two once-per-process
loads (0.6 s), the dense eigen-solutions (0.55 s), the thrust profile and the brake ODE.

Where the set-up goes (the stage timers, full run on the loaded 2-core machine, 0.76 s in all):
the vehicle's modes and contact statics (``vehicle_modal``) 0.39 s, reading the measured rails
0.18 s, the launcher's modes 0.14 s, the rest under 0.05 s. Numba kernels are cached
(``cache=True``), so the first solve in a fresh process costs the cache load (0.2–1.9 s here)
rather than a compilation.
"""

import os
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from common import Row, best_of, flop_rate

ROOT = Path(__file__).resolve().parents[2]

#: (label, case file) of the two-source launches benchmarked (the VSI run alone).
CASES = (
    ("two sources (track unevenness, launcher feedback)", "experiments/launch/reference.toml"),
)
#: The six-source launch (the source study's case) run through the public API.
SIX_SOURCES = "experiments/source_contributions.toml"


@contextmanager
def one_core():
    """Pin the process to its first allowed core for the block (where the OS allows it)."""
    if not hasattr(os, "sched_setaffinity"):
        yield
        return
    before = os.sched_getaffinity(0)
    os.sched_setaffinity(0, {min(before)})
    try:
        yield
    finally:
        os.sched_setaffinity(0, before)


@contextmanager
def stage_timers(stages: dict, targets=None):
    """Wrap the study layer's stage functions (``targets``: {name: (module, attribute)}, by
    default the two-source set-up's) so that each call adds its seconds to ``stages[name]``;
    restored on exit."""
    import rpvuq.study.launch as study

    lc = study.lc
    targets = targets or {
        "models": (study, "load_model"),
        "vehicle modes + contact statics": (lc, "vehicle_modal"),
        "launcher modes": (lc, "launcher_modal"),
        "rails": (study, "launch_rails"),
        "problem on the grid": (lc, "launch_problem"),
        "time-step rule": (lc, "accurate_time_step"),
    }
    saved = {}
    for name, (owner, attr) in targets.items():
        func = getattr(owner, attr)
        saved[name] = (owner, attr, func)

        def timed(*args, _f=func, _n=name, **kwargs):
            t0 = time.perf_counter()
            try:
                return _f(*args, **kwargs)
            finally:
                stages[_n] = stages.get(_n, 0.0) + time.perf_counter() - t0

        setattr(owner, attr, timed)
    try:
        yield
    finally:
        for owner, attr, func in saved.values():
            setattr(owner, attr, func)


def flops_per_pass(problem) -> float:
    """The flop count of one pass of the coupled solve over the history (module docstring)."""
    m_v = problem.vehicle.n_modes
    m_l = 0 if problem.launcher is None else problem.launcher.n_modes
    n_w = len(problem.vehicle.wheels)
    return problem.nt * (20 * (m_v + m_l) + 8 * n_w * m_v + 14 * n_w * m_l)


def _load_error(res, ref):
    dyn = np.abs(ref.wheel_load - ref.static_load[:, None]).max()
    return float(np.abs(res.wheel_load - ref.wheel_load).max() / dyn)


def _launch_rows(label, path, quick):
    from rpvuq.config import load_case
    from rpvuq.study.launch import launch_problem_of_case, solve_launch_problem
    from rpvuq.vsi import launch_coupling as lc

    repeat = 1 if quick else 3
    case = load_case(ROOT / path)
    stages = {}
    with stage_timers(stages):
        t0 = time.perf_counter()
        problem, _ = launch_problem_of_case(case)
        setup = time.perf_counter() - t0
    stages["other"] = setup - sum(stages.values())
    t0 = time.perf_counter()
    solve_launch_problem(case, problem)
    first = time.perf_counter() - t0
    t_it, res = best_of(lambda: solve_launch_problem(case, problem), repeat)
    t_ex, ref = best_of(lambda: lc.solve_monolithic(problem), repeat)
    veh, lau = problem.vehicle, problem.launcher
    size = (
        f"{veh.n_modes} vehicle + {lau.n_modes} launcher modes, {len(veh.wheels)} wheels, "
        f"{problem.nt} steps"
    )
    passes = res.history.iterations if res.history is not None else 1
    breakdown = ", ".join(f"{k} {v:.2f}" for k, v in stages.items())
    rows = [
        Row(
            benchmark=f"one launch after set-up, {label}",
            size=size,
            rpvuq_s=t_it,
            peer="monolithic exact solve, same problem",
            peer_s=t_ex,
            estimate_s=passes * flops_per_pass(problem) / flop_rate(),
            estimate=f"{passes} passes x (20(m_v+m_L) + 8 n_w m_v + 14 n_w m_L) x steps",
            target="<= 0.2 s, one core",
            met=t_it <= 0.2,
            note=f"IQN-ILS 20 ms windows, {passes} iterations (most in a window); wheel loads "
            f"within {_load_error(res, ref):.1e} of monolithic; first solve {first:.2f} s (numba "
            "cache load); the VSI run alone (all six sources: the rows below)",
        ),
        Row(
            benchmark=f"launch set-up, {label}",
            size=size,
            rpvuq_s=setup,
            peer="—",
            target="<= 5 s, one core",
            met=setup <= 5.0,
            note=f"by stage [s]: {breakdown}",
        ),
    ]
    if not quick:
        t_nm, nm = best_of(lambda: lc.solve_monolithic(problem, method="newmark"), 1)
        rows.append(
            Row(
                benchmark=f"one launch, Newmark baseline, {label}",
                size=size,
                rpvuq_s=t_it,
                peer="monolithic Newmark (integrate_direct)",
                peer_s=t_nm,
                note=f"Newmark wheel loads {_load_error(nm, ref):.1e} off the exact solve",
            )
        )
    return rows


def lfilter_srs(acceleration, dt, frequency_hz, q=10.0):
    """The former SRS (the baseline): one ``scipy.signal.lfilter`` per frequency over the
    record padded with zeros for two periods of the lowest frequency, the maximum of |y|."""
    from scipy.signal import lfilter

    x = np.asarray(acceleration, dtype=float)
    f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
    zeta = 0.5 / q
    n_pad = int(np.ceil(2.0 / (f.min() * dt)))
    padded = np.concatenate([x, np.zeros((*x.shape[:-1], n_pad))], axis=-1)
    out = np.empty((*x.shape[:-1], f.size))
    for i, fn in enumerate(f):
        wn = 2.0 * np.pi * fn
        e = np.exp(-zeta * wn * dt)
        k = wn * np.sqrt(1.0 - zeta**2) * dt
        c, s = e * np.cos(k), e * np.sin(k)
        sp = s / k
        b = [1.0 - sp, 2.0 * (sp - c), e * e - sp]
        out[..., i] = np.abs(lfilter(b, [1.0, -2.0 * c, e * e], padded, axis=-1)).max(axis=-1)
    return out


@contextmanager
def former_path():
    """A run as it was before the SRS kernel: every source's SRS and maximax PSD computed each
    run (nothing kept from the set-up), the SRS by :func:`lfilter_srs`."""
    import rpvuq.study.launch_dataset as ld
    import rpvuq.study.launch_setup as ls

    srs, dataset = ld.shock_response_spectrum, ls.launch_dataset
    ld.shock_response_spectrum = lfilter_srs
    ls.launch_dataset = lambda *args: dataset(*args[:5])  # without the kept spectra
    try:
        yield
    finally:
        ld.shock_response_spectrum, ls.launch_dataset = srs, dataset


def _run_stages():
    """The stages of one run, as module attributes to time."""
    import rpvuq.study.launch as study
    import rpvuq.study.launch_dataset as ld
    import rpvuq.study.launch_setup as ls

    return {
        "random realisations": (ls.src, "random_history"),
        "SRS": (ld, "shock_response_spectrum"),
        "maximax PSD": (ld, "maximax_psd"),
        "VSI rails rebuilt": (study, "rebuild_problem"),
        "VSI solve": (study, "solve_launch_problem"),
    }


def srs_flops(ds, computed_sources: int) -> float:
    """Flop of the SRS a run computes: 9 per (history, frequency, sample), the samples with the
    residual's zeros (two periods of the lowest frequency), for the computed sources and the
    combined history at every location."""
    dt = float(ds.attrs["time_step"])
    f = ds["frequency"].values
    steps = ds["time"].size + int(np.ceil(2.0 / (f.min() * dt)))
    return 9.0 * (computed_sources + 1) * ds["location"].size * f.size * steps


def _six_source_rows(quick):
    """One more launch with all six sources from a prepared set-up (levels and a seed), against
    the former path in the same run; the set-up by stage; in the full run also other rails."""
    from rpvuq.config import load_case
    from rpvuq.study.launch import prepare_launch

    case = load_case(ROOT / SIX_SOURCES)
    if quick:  # the exhaust's diffuse-field cross-PSDs are most of the set-up
        case = case.with_values({"sources.rocket_exhaust.correlation": "full"})
    t0 = time.perf_counter()
    setup = prepare_launch(case)
    t_setup = time.perf_counter() - t0
    t0 = time.perf_counter()
    prepare_launch(case)  # again: without the once-per-process loads (module docstring)
    t_again = time.perf_counter() - t0
    t0 = time.perf_counter()
    ds = setup.run()
    first = time.perf_counter() - t0

    def more():
        return setup.run(levels={"engine": 1.5, "rocket_exhaust": 1.5}, seeds={"engine": 3})

    repeat = 1 if quick else 7
    new, old, stages = [], [], {}
    for _ in range(repeat):  # interleaved, so that both see the same load
        with stage_timers(stages, _run_stages()):
            t0 = time.perf_counter()
            got = more()
            new.append(time.perf_counter() - t0)
        with former_path():
            t0 = time.perf_counter()
            ref = more()
            old.append(time.perf_counter() - t0)
    t_new, t_old = float(np.median(new)), float(np.median(old))
    diff = max(
        float(np.abs(got[k] - ref[k]).max() / np.abs(ref[k]).max())
        for k in ("srs", "combined_srs", "maximax_psd", "combined_maximax_psd")
    )
    breakdown = ", ".join(f"{k} {1e3 * v / repeat:.1f}" for k, v in stages.items() if v)
    rest = 1e3 * (t_new - sum(stages.values()) / repeat)
    computed = sum(1 for s in setup.sources if s not in setup.spectra)
    size = (
        f"{len(setup.sources)} sources x {ds['location'].size} locations x {ds['time'].size} "
        f"samples, SRS at {ds['frequency'].size} frequencies"
        + (" (quick: exhaust fully correlated)" if quick else "")
    )
    label = "all six sources"
    rows = [
        Row(
            benchmark=f"one more launch after set-up, {label} (levels, a seed)",
            size=size,
            rpvuq_s=t_new,
            peer="former path: lfilter SRS of every source each run, same set-up",
            peer_s=t_old,
            estimate_s=srs_flops(ds, computed) / flop_rate(),
            estimate=f"SRS of {computed} sources + combined: 9 flop x lanes x freqs x steps",
            target="<= 0.2 s, one core",
            met=t_new <= 0.2,
            note=f"median of {repeat}, interleaved with the peer; by stage [ms]: {breakdown}, "
            f"dataset and the rest {rest:.1f}; spectra equal the former path's to {diff:.1e}; "
            f"first run {first:.2f} s (the case's VSI run, numba cache loads)",
        ),
        Row(
            benchmark=f"launch set-up, {label}",
            size=size,
            rpvuq_s=t_setup,
            peer="—",
            target="<= 5 s, one core",
            met=t_setup <= 5.0,
            note="by stage [s]: "
            + ", ".join(f"{k} {v:.2f}" for k, v in setup.timings.items())
            + f"; first in the process (numba SRS kernel, from-rest oscillator table loaded); "
            f"again in the same process {t_again:.2f} s",
        ),
    ]
    if not quick:
        stages = {}
        with stage_timers(stages, _run_stages()):
            t_rails, _ = best_of(lambda: setup.run(levels={"track_unevenness": 0.5}), 1)
        rows.append(
            Row(
                benchmark=f"one more launch after set-up, {label}, other rails (VSI again)",
                size=size,
                rpvuq_s=t_rails,
                peer="—",
                target="<= 0.2 s, one core",
                met=t_rails <= 0.2,
                note="rails at level 0.5; by stage [s]: "
                + ", ".join(f"{k} {v:.3f}" for k, v in stages.items() if v),
            )
        )
    return rows


def run(quick: bool) -> list:
    """Rows of the table (see the module docstring)."""
    rows = []
    with one_core():
        for label, path in CASES:
            rows.extend(_launch_rows(label, path, quick))
        rows.extend(_six_source_rows(quick))
    return rows
