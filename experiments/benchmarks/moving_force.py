"""Moving constant force on a simply supported beam: rpvuq against OpenSeesPy at equal accuracy.

Both tools solve the same problem -- a constant force ``P`` crossing a simply supported
Euler–Bernoulli beam at constant speed, followed by free vibration -- and both are judged
against Fryba's closed-form modal series for the dynamic amplification factor (DAF) of the
mid-span deflection. Each tool is refined (time step halved; mesh, and for rpvuq modes, grown)
until its DAF is within the target of Fryba's; the fastest setting that meets the target is
then timed (best of several runs) and the time ratio is printed.

OpenSeesPy is modelled the usual way: ``elasticBeamColumn`` elements with consistent mass,
Rayleigh damping at the first two modes, one ``Path`` time series per node carrying the
node's share of the moving force (linear distribution between the two nodes of the loaded
element), Newmark average acceleration, and a node recorder written by a single ``analyze``
call. It is an optional dependency of this benchmark only (``pip install openseespy``; on
Debian it needs ``apt-get install libblas3 liblapack3``).

rpvuq is refined like OpenSees: over its discretisations ``SETTINGS`` (elements, modes), cheapest
first, each with its time step halved until the target is met; the fastest that meets it is
timed. Both times include model building. rpvuq's main row times the kernel API that a user
calls on arrays: :func:`rpvuq.fe.planar_beam.planar_beam` (the dense planar matrices of the
frame model of :func:`rpvuq.models.beams.beam_model`, equal to it), its modal discretisation
(modes by LAPACK) and :func:`rpvuq.vsi.moving_force.moving_force_response` (modal force of the
moving load, exact two-state recursion): beam data to mid-span history, the path that
``run_beam_moving_load`` itself takes. A second row times the same run through the case layer,
``parse_case`` + ``run_beam_moving_load`` (validation of the case and an xarray Dataset of all
outputs on top), against the same OpenSees time. Estimate: ``FLOPS_PER_MODE_STEP`` (30) flop per
mode and step (the exact two-state recursion, 16, and the modal force of the moving load, about
14) times modes times steps, at the machine's measured DGEMM rate: the arithmetic of the
integration alone, so ``rpvuq/estimate`` is the factor lost to set-up and Python.

Profile (cProfile, 2026-12-19, the 2-core VM at load average 4–8 from other work). Before, one
case-layer run at alpha 0.25, dt 7 ms, 40 elements, 10 modes took 29 ms: the 3D frame model
(``beam_model``) 12 ms, 9 of them its assembly through scipy.sparse constructors; its modal
analysis (shift-invert, Rayleigh–Ritz) 5.5 ms; ``solve_monolithic`` 5.6 ms, of which the numba
kernel's parallel launch 2.4 ms for 10 lanes × 160 steps and the step coefficients (40 batched
4 × 4 products) 0.25 ms; the xarray Dataset 2.1 ms; ``parse_case`` 2.5 ms. Changes: the planar
dense beam (``planar_beam``, 0.05 ms) and LAPACK ``dsygvx`` on the inverted pencil (0.04 ms for
8 elements); small modal problems on the calling thread and the step coefficients compiled
(``integrate_modal`` 0.47 → 0.05 ms); the deflection rows alone for the moving load
(``BeamLine.deflection_rows``, 0.17 → 0.05 ms); the static start from the first load sample.
After, the kernel API takes 0.4–0.7 ms (8 elements, 6 modes, 161 steps; cProfile of 500
runs): the planar assembly 25 % (a dozen small numpy calls and the ``BeamLine`` checks), LAPACK
12 %, the modal force of the moving load 18 %, ``integrate_modal`` 20 % (a fifth of it compiled
code), the rest argument checks: Python and numpy call overhead on arrays of a few dozen
entries, not arithmetic, is what remains (``rpvuq/estimate`` 150–850).

Profile (timeit of each kernel call and cProfile of 3,000 runs, 2026-12-20, the 2-core VM at
load average 1–2) of the target case alpha 0.25, 1e-3 (4 elements, 4 modes, 162 samples), 0.25
ms in the quiet full run of 00:34: ``planar_beam`` 47 µs (of which the ``BeamLine`` checks 18
µs, the two ``as_strided`` views and the reduction to the free dofs most of the rest), the
modal basis 27 µs (``dsygvx`` 10 µs), ``moving_force_response`` 135 µs: the moving load 48 µs
(the Hermite rows of ``BeamLine.deflection_rows`` 28 µs, the basis gather by 2-D fancy indexing
15 µs), ``integrate_modal`` 45 µs (its compiled step coefficients 17 µs: a 4 × 4 array product and
allocation per series term; its argument checks 17 µs; the kernel itself 4 µs), argument checks
and the free-end weights of a supported beam the rest. Changes: the series in scalars (1.3 µs),
checks by min/max and ``math.isfinite``, the basis gathered by ``take`` and contracted by one
``einsum`` into the (modes, samples) layout, no weights where the beam has no free end, the
element blocks of K and M in one array filled through strided ``ndarray`` views (bitwise equal),
the diagonal modal matrices as views of one array, ``dsygvd`` (all pairs) for up to 32 free
dofs (6 µs against ``dsygvx``'s 9 µs at 8 dofs). After: 0.173 ms (``--only moving_force``,
00:47 UTC, load 1.5–1.9, before the last two changes), 53–55× OpenSees in four runs at load
1.5–3; ``deflection_rows`` and the ``BeamLine`` checks (in ``rpvuq.fe.shape``, about 45 µs
together) are now the largest single items. Then (2026-12-20): the ``BeamLine`` checks by its
ends and one min of the differences, its dof checks by dtype kind and min (18–29 -> 8–14 µs in
alternating timeit runs), and ``deflection_rows`` without the two ``np.clip`` calls (on the line
xi is in [0, 1] by construction; bitwise equal on 2,000 random lines): 34–54 -> 31–46 µs.

Timing rule (2026-12-20). The first row of the suite (α = 0.25, 1e-3) came out at 0.25 ms in a
quiet full run against 0.15 ms for the same setting timed later: the minimum of 30 runs of a
quarter of a millisecond (8 ms of samples) right after the start of the process is taken with
cold caches and clocks. Each setting of either tool is now timed over at least
``TIMING_SECONDS`` (0.1 s) of runs, the minimum taken: rpvuq at α = 0.25, 1e-3 0.150–0.155 ms,
66× OpenSees (9.9–10.3 ms) in two consecutive ``--only moving_force`` runs at load 1.0.

Part of ``experiments/benchmarks/run.py``; ``--only moving_force`` runs it alone.
"""

from __future__ import annotations

import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np
from common import Row, flop_rate

from rpvuq.config import parse_case
from rpvuq.fe.planar_beam import planar_beam
from rpvuq.study.beam import run_beam_moving_load
from rpvuq.vsi.discretisation import modal_discretisation
from rpvuq.vsi.moving_force import moving_force_response

# A 25 m steel railway-bridge-like beam (the classic Fryba example scale).
LENGTH = 25.0  # m
FLEXURAL_RIGIDITY = 2.0e10  # N m^2
MASS_PER_LENGTH = 1.0e4  # kg/m
FORCE = 1.0e5  # N
DAMPING_RATIO = 0.02
FREE_VIBRATION_PERIODS = 2.0  # of the fundamental, after the force leaves
#: rpvuq's discretisations, cheapest first: (elements, modes); each is refined in the time step
#: and the fastest one that meets the target is timed (Fryba reference: 60 modes)
SETTINGS = ((4, 4), (8, 6), (16, 10), (40, 10))
FLOPS_PER_MODE_STEP = 30


def first_frequency_rad() -> float:
    """Fundamental circular frequency of the simply supported beam [rad/s]."""
    return (np.pi / LENGTH) ** 2 * np.sqrt(FLEXURAL_RIGIDITY / MASS_PER_LENGTH)


def speed_for_alpha(alpha: float) -> float:
    """Speed [m/s] giving Fryba's speed parameter alpha = (pi v / L) / omega_1."""
    return alpha * first_frequency_rad() * LENGTH / np.pi


def fryba_midspan(time: np.ndarray, speed: float, n_modes: int = 60) -> np.ndarray:
    """Fryba's modal series for the mid-span deflection [m, down positive], damped.

    Mode j of the simply supported beam, phi_j = sin(j pi x / L), obeys
    q'' + 2 zeta w_j q' + w_j^2 q = 2P / (mu L) sin(j pi v t / L) while the force is on the
    beam (0 <= t <= L / v), starting from rest, and vibrates freely afterwards. Each mode is
    solved in closed form; the deflection is sum_j q_j sin(j pi / 2).
    """
    t = np.asarray(time, dtype=float)
    t_exit = LENGTH / speed
    j = np.arange(1, n_modes + 1)[:, None]
    w = (j * np.pi / LENGTH) ** 2 * np.sqrt(FLEXURAL_RIGIDITY / MASS_PER_LENGTH)
    zeta = DAMPING_RATIO
    wd = w * np.sqrt(1.0 - zeta**2)
    big_omega = j * np.pi * speed / LENGTH
    f0 = 2.0 * FORCE / (MASS_PER_LENGTH * LENGTH)
    den = (w**2 - big_omega**2) ** 2 + (2.0 * zeta * w * big_omega) ** 2
    a = f0 * (w**2 - big_omega**2) / den
    b = -f0 * 2.0 * zeta * w * big_omega / den
    c1 = -b
    c2 = (zeta * w * c1 - a * big_omega) / wd

    def forced(tt):
        decay = np.exp(-zeta * w * tt)
        q = a * np.sin(big_omega * tt) + b * np.cos(big_omega * tt)
        q += decay * (c1 * np.cos(wd * tt) + c2 * np.sin(wd * tt))
        qd = a * big_omega * np.cos(big_omega * tt) - b * big_omega * np.sin(big_omega * tt)
        qd += decay * (
            (-zeta * w * c1 + wd * c2) * np.cos(wd * tt)
            + (-zeta * w * c2 - wd * c1) * np.sin(wd * tt)
        )
        return q, qd

    on = t <= t_exit
    q = np.empty((n_modes, t.size))
    q[:, on] = forced(t[on])[0]
    q_exit, qd_exit = forced(np.array([t_exit]))
    tau = t[~on] - t_exit
    decay = np.exp(-zeta * w * tau)
    q[:, ~on] = decay * (
        q_exit * np.cos(wd * tau) + (qd_exit + zeta * w * q_exit) / wd * np.sin(wd * tau)
    )
    return (np.sin(j * np.pi / 2.0) * q).sum(axis=0)


def static_midspan() -> float:
    """PL^3 / 48 EI [m]."""
    return FORCE * LENGTH**3 / (48.0 * FLEXURAL_RIGIDITY)


def reference_daf(speed: float, free_time: float) -> float:
    """Fryba DAF: max mid-span deflection over the history / static.

    The maximum is found on a grid of 5,001 times and refined on grids of 2,001 times around
    the five largest local maxima (two passes, each 1,000 times finer): the peak is then located
    to (coarse step / 1e6)·T_end, far below 1e-4 of the DAF.
    """
    t_end = LENGTH / speed + free_time
    t = np.linspace(0.0, t_end, 5_001)
    w = fryba_midspan(t, speed)
    inner = np.flatnonzero((w[1:-1] >= w[:-2]) & (w[1:-1] >= w[2:])) + 1
    best = float(w.max())
    for k in inner[np.argsort(w[inner])[-5:]]:
        lo, hi = t[max(k - 1, 0)], t[min(k + 1, t.size - 1)]
        for _ in range(2):
            tt = np.linspace(lo, hi, 2_001)
            ww = fryba_midspan(tt, speed)
            j = int(np.argmax(ww))
            best = max(best, float(ww[j]))
            lo, hi = tt[max(j - 1, 0)], tt[min(j + 1, tt.size - 1)]
    return best / static_midspan()


def rpvuq_run(speed: float, free_time: float, time_step: float, elements: int, modes: int):
    """One rpvuq run through the kernel API; returns (seconds, DAF).

    Timed: the planar beam (:func:`rpvuq.fe.planar_beam.planar_beam`), its modal
    discretisation (modes by LAPACK), and :func:`rpvuq.vsi.moving_force.moving_force_response`
    (modal force of the moving load, exact recursion), i.e. everything from the beam's data to
    the mid-span history: the path that ``run_beam_moving_load`` takes below its case layer.
    """
    start = time.perf_counter()
    beam = planar_beam(LENGTH, FLEXURAL_RIGIDITY, MASS_PER_LENGTH, "simply_supported", elements)
    disc = modal_discretisation(beam, modes, DAMPING_RATIO)
    # the grid of the case layer: BeamMovingLoadCase.n_steps
    n_steps = math.ceil((LENGTH / speed + free_time) / time_step - 1e-9)
    resp = moving_force_response(disc, [FORCE], [0.0], speed, time_step=time_step, n_steps=n_steps)
    daf = float(-resp.midspan_deflection.min()) / static_midspan()
    return time.perf_counter() - start, daf


def rpvuq_case_run(speed: float, free_time: float, time_step: float, elements: int, modes: int):
    """The same run through the case layer (``parse_case`` + ``run_beam_moving_load``, which
    labels the result as an xarray Dataset); returns (seconds, DAF)."""
    start = time.perf_counter()
    case = parse_case(
        {
            "case": {"kind": "beam_moving_load", "name": "bench_moving_force"},
            "beam": {
                "length": LENGTH,
                "flexural_rigidity": FLEXURAL_RIGIDITY,
                "mass_per_length": MASS_PER_LENGTH,
                "damping_ratio": DAMPING_RATIO,
                "supports": "simply_supported",
                "elements": elements,
            },
            "vehicles": [{"kind": "force", "position": 0.0, "force": FORCE}],
            "motion": {"speed": speed, "acceleration": 0.0},
            "solver": {
                "method": "modal",
                "coupling": "monolithic",
                "modes": modes,
                "time_step": time_step,
                "gravity": True,
                "free_vibration": free_time,
            },
        },
        base_dir=Path.cwd(),
    )
    ds = run_beam_moving_load(case)
    elapsed = time.perf_counter() - start
    daf = float(-ds["midspan_deflection"].min()) / static_midspan()
    return elapsed, daf


def opensees_run(speed: float, free_time: float, time_step: float, elements: int):
    """One OpenSeesPy run with per-node Path load series; returns (seconds, DAF)."""
    ops = import_opensees()
    start = time.perf_counter()
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    x_nodes = np.linspace(0.0, LENGTH, elements + 1)
    for i, x in enumerate(x_nodes):
        ops.node(i + 1, float(x), 0.0)
    ops.fix(1, 1, 1, 0)
    ops.fix(elements + 1, 0, 1, 0)
    ops.geomTransf("Linear", 1)
    area = 1.0
    inertia = 1.0
    for e in range(elements):
        ops.element(
            "elasticBeamColumn",
            e + 1,
            e + 1,
            e + 2,
            area,
            FLEXURAL_RIGIDITY,
            inertia,
            1,
            "-mass",
            MASS_PER_LENGTH,
            "-cMass",
        )
    eig = ops.eigen(2)
    w1, w2 = np.sqrt(eig[0]), np.sqrt(eig[1])
    alpha_m = DAMPING_RATIO * 2.0 * w1 * w2 / (w1 + w2)
    beta_k = DAMPING_RATIO * 2.0 / (w1 + w2)
    ops.rayleigh(alpha_m, 0.0, 0.0, beta_k)

    t_end = LENGTH / speed + free_time
    n_steps = round(t_end / time_step)
    t = np.arange(n_steps + 1) * time_step
    x_load = np.clip(speed * t, 0.0, None)
    h = LENGTH / elements
    on = x_load <= LENGTH
    for i, xi in enumerate(x_nodes):
        share = np.where(on, np.clip(1.0 - np.abs(x_load - xi) / h, 0.0, None), 0.0)
        if not share.any():
            continue
        ops.timeSeries("Path", i + 1, "-dt", time_step, "-values", *(-FORCE * share).tolist())
        ops.pattern("Plain", i + 1, i + 1)
        ops.load(i + 1, 0.0, 1.0, 0.0)

    mid = elements // 2 + 1
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "mid.out")
        ops.recorder("Node", "-file", out, "-node", mid, "-dof", 2, "disp")
        ops.constraints("Plain")
        ops.numberer("RCM")
        ops.system("BandGeneral")
        ops.test("NormDispIncr", 1.0e-12, 10)
        ops.algorithm("Linear")
        ops.integrator("Newmark", 0.5, 0.25)
        ops.analysis("Transient")
        ops.analyze(n_steps, time_step)
        ops.wipe()  # flushes and closes the recorder
        w_mid = np.loadtxt(out)
    elapsed = time.perf_counter() - start
    daf = float(-np.min(w_mid)) / static_midspan()
    return elapsed, daf


def refine(runner, start_step: float, target: float, reference: float, **kwargs):
    """Halve the time step until |DAF/reference - 1| <= target; return (dt, daf, error).

    Gives up (RuntimeError) when a halving no longer reduces the error by 10 %: the remaining
    error then comes from the spatial or modal discretisation, not from the time step.
    """
    dt, previous = start_step, np.inf
    for _ in range(10):
        _, daf = runner(time_step=dt, **kwargs)
        err = abs(daf / reference - 1.0)
        if err <= target:
            return dt, daf, err
        if err > 0.9 * previous:
            break
        previous, dt = err, dt / 2.0
    raise RuntimeError(f"{runner.__name__} stalls at a DAF error of {err:.2e} > {target}")


def best_time(runner, repeat: int, min_seconds: float = 0.0, **kwargs) -> float:
    """The least of at least ``repeat`` timed runs, repeated until they add up to
    ``min_seconds`` (a run of a fraction of a millisecond right after another benchmark's
    set-up is slowed by cold caches and clocks: a longer sample steadies the minimum)."""
    times = [runner(**kwargs)[0] for _ in range(repeat)]
    while sum(times) < min_seconds:
        times.append(runner(**kwargs)[0])
    return min(times)


def import_opensees():
    """``openseespy.opensees``, or ImportError with the reason.

    The Linux wheel bundles libblas/liblapack but its extension does not find them unless the
    system has them (Debian: ``apt-get install libblas3 liblapack3``); failing that, the bundled
    copies are loaded first (``ctypes``, global symbols) and the import retried.
    """
    try:
        import openseespy.opensees as ops

        return ops
    except ImportError:
        raise
    except Exception as first:  # the wheel raises RuntimeError when its .so does not load
        import ctypes
        import importlib.util

        spec = importlib.util.find_spec("openseespylinux")
        lib = Path(spec.origin).parent / "lib" if spec and spec.origin else None
        names = ("libquadmath.so.0", "libgfortran.so.4", "libgomp.so.1", "libblas.so.3")
        try:
            for name in (*names, "liblapack.so.3"):
                ctypes.CDLL(str(lib / name), mode=ctypes.RTLD_GLOBAL)
            import openseespy.opensees as ops
        except Exception as exc:
            raise ImportError(f"openseespy does not load ({first}; {exc})") from exc
        return ops


#: Least total time of the timed runs of one setting [s] (rpvuq: a few hundred runs; OpenSees:
#: at least ten of its fastest settings, three of its slowest), the same rule for both tools.
TIMING_SECONDS = 0.1


def cheapest_rpvuq(start_step, target, ref, repeat, **common):
    """(seconds, DAF error, dt, elements, modes) of the fastest rpvuq setting meeting ``target``
    (SETTINGS in order, each refined in dt; stops once a finer setting is slower)."""
    best = None
    for elements, modes in SETTINGS:
        setting = {"elements": elements, "modes": modes, **common}
        try:
            dt, _, err = refine(rpvuq_run, start_step, target, ref, **setting)
        except RuntimeError:
            continue
        t = best_time(rpvuq_run, repeat, TIMING_SECONDS, time_step=dt, **setting)
        if best is None or t < best[0]:
            best = (t, err, dt, elements, modes)
        else:
            break
    if best is None:
        raise RuntimeError(f"rpvuq did not reach {target} with the settings {SETTINGS}")
    return best


def run(quick: bool) -> list:
    """Rows of the table: per (target, alpha) the kernel API and the case layer; see the module
    docstring."""
    alphas = [0.5] if quick else [0.25, 0.5, 1.0]
    targets = [1e-3] if quick else [1e-3, 1e-4]
    repeat = 1 if quick else 3
    meshes = (20, 40) if quick else (20, 40, 80, 160)
    size = f"alpha {'/'.join(map(str, alphas))}"
    try:
        import_opensees()
        missing = None
    except ImportError as exc:
        missing = f"OpenSeesPy not importable: {exc}"
    period = 2.0 * np.pi / first_frequency_rad()
    free_time = FREE_VIBRATION_PERIODS * period
    rows = []
    peer = "OpenSeesPy (per-node Path, Newmark)"
    for target in targets:
        for alpha in alphas:
            speed = speed_for_alpha(alpha)
            ref = reference_daf(speed, free_time)
            common = {"speed": speed, "free_time": free_time}
            # a tenth of the period, and at least 10 steps over the crossing (rpvuq's rule)
            start_step = min(period, LENGTH / speed) / 10
            # rpvuq runs take a fraction of a millisecond: many repeats steady the minimum
            t_r, err_r, dt_r, el_r, modes_r = cheapest_rpvuq(
                start_step, target, ref, 5 if quick else 30, **common
            )
            setting = {"elements": el_r, "modes": modes_r, "time_step": dt_r, **common}
            t_case = best_time(rpvuq_case_run, 3 if quick else 10, **setting)
            n_steps = (LENGTH / speed + free_time) / dt_r
            flops = FLOPS_PER_MODE_STEP * modes_r * n_steps
            label = f"moving force, DAF within {target:g} of Fryba, alpha {alpha:g}"
            rpvuq_size = f"rpvuq {el_r} el, {modes_r} modes, dt {dt_r:.2g} s (err {err_r:.1e})"
            row = Row(
                benchmark=label,
                size=rpvuq_size,
                rpvuq_s=t_r,
                peer=peer,
                estimate_s=flops / flop_rate(),
                estimate=f"{FLOPS_PER_MODE_STEP} flop x modes x steps",
                target=">= 50x",
                note="rpvuq: planar_beam + modal_discretisation + moving_force_response "
                "(kernel API, beam data to mid-span history); ",
            )
            case_row = Row(
                benchmark=f"{label}, via the case layer",
                size=rpvuq_size,
                rpvuq_s=t_case,
                peer=peer,
                estimate_s=flops / flop_rate(),
                estimate=row.estimate,
                note="rpvuq: parse_case + run_beam_moving_load (same kernel, xarray Dataset); ",
            )
            rows += [row, case_row]
            if missing:
                row.note += missing
                case_row.note += missing
                continue
            best = None
            for elements in meshes:
                try:
                    dt_o, _, err_o = refine(
                        opensees_run, start_step, target, ref, elements=elements, **common
                    )
                except RuntimeError:
                    continue
                t_o = best_time(
                    opensees_run,
                    repeat,
                    TIMING_SECONDS,
                    time_step=dt_o,
                    elements=elements,
                    **common,
                )
                if best is None or t_o < best[3]:
                    best = (elements, dt_o, err_o, t_o)
                else:
                    break  # finer meshes only cost more from here on
            if best is None:
                for r in (row, case_row):
                    r.note += f"OpenSees did not reach the target with up to {meshes[-1]} elements"
                continue
            elements, dt_o, err_o, t_o = best
            row.peer_s = case_row.peer_s = t_o
            row.met = t_o / t_r >= 50.0
            for r in (row, case_row):
                r.note += f"OpenSees {elements} el, dt {dt_o:.2g} s (err {err_o:.1e}); set-up incl."
    if quick:
        for row in rows:
            row.size += f"; quick: {size}, {meshes[-1]} el max"
    return rows
