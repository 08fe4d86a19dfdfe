"""Benchmark: batched exact modal integration against scipy.signal.lfilter and the memory floor.

Runs ``rpvuq.dynamics.modal.integrate_modal`` on a (batch, modes, steps) load and, in the same
run and on the same arrays, the baseline: ``scipy.signal.lfilter`` running the same exact
second-order recursion (the transfer function of the exact step from load to q and to q̇, one
call per mode over the whole batch, initial conditions through ``zi``; q̈ from the equation of
motion). The memory floor is measured in the same run: allocate the output arrays and write
them (single-threaded ``fill``) and, with numba, a lane-parallel copy of the load into every
output (read the load, write the outputs: the traffic the integrator cannot avoid).

A second peer is ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-8, all modes of one sample as one
system, the load linear between samples), timed on one sample and the first 1,000 steps (quick:
100) and extrapolated linearly to the whole batch (its cost is per step and per sample).

Estimate: the memory-traffic floor measured in the same run (the load read once, every output
written once: (1 + outputs) × batch × modes × steps × 8 bytes, by a lane-parallel numba copy);
``rpvuq/estimate`` is rpvuq's time over that floor.

Fairness. lfilter runs the same exact recursion (the transfer functions of the exact step, from
the same :func:`rpvuq.dynamics.modal.step_coefficients`), gives the same outputs (q alone, or q,
q̇ and q̈ with q̈ from the equation of motion, as rpvuq) and agrees with rpvuq to about 1e-11
(note); it allocates its outputs as rpvuq does. It has no threads: the note gives rpvuq's time
on one numba thread too, the like-for-like ratio. The floor is measured in the same run, with
rpvuq's threads, and includes the first touch of freshly allocated outputs (page faults), as
both integrators pay it.

Profile (2026-12-19, the 2-core VM loaded by other work, load average 4–7; 8 × 100 × 20,000):
the whole time is the one compiled kernel call (cProfile shows nothing else above 1 %). The
previous kernel kept each lane's state, load sample and coefficients in small arrays,
interleaving eight lanes through them, so every step stored and reloaded the state on the
recursion's dependency chain: 0.16–0.19 s for three outputs and 0.11–0.12 s for q alone against
a floor of 0.08 and 0.036 s (2–3×). With the state of four lanes in local scalars the chains
stay in registers: 0.10–0.13 s and 0.06–0.07 s, bitwise the same results. On the loaded machine
the two-thread call was also held up by whichever thread the OS delayed (single calls up to 5×
the median): the groups of lanes are now handed out in chunks of 16 (``parallel_chunksize``).
What bounds the targets: lfilter's own time for q alone is 10–15× the floor (it moves the same
two arrays), so 10× lfilter there needs rpvuq within about 1.0–1.5× of the floor; with other
work on both cores rpvuq's kernel runs at 1.3–3.6× the floor measured beside it.

Why q alone was further from its floor (2026-12-20): it moves half the bytes of the three
outputs but does the same recursion, so its scalar kernel is bound by arithmetic: about 3 cycles
per lane-step in cache (one thread, 64 lanes × 2,000 steps: 8 multiplies or FMAs and 3 adds per
lane-step on scalars), 0.126 s for 64 × 100 × 20,000 against a floor of about 0.07 s. Making
each step cheaper needs the lanes in SIMD registers, while the data lie along time in each lane's
row. Tried, in alternating runs on 16 × 100 × 20,000 (2 threads) and in cache on one thread:
(1) a lane-innermost loop over transposed (T, L) tiles held in one 1-D work buffer (constant
offsets, so no alias checks): LLVM vectorises the recursion (packed FMAs, 0.8 cycles per
lane-step), but the tile transposes stay scalar at 0.6–0.7 cycles per element each way (with
signed indices every element also carries numba's wrap-around check; unsigned indices remove it
and turn the recursion's loads into gathers): 0.5–1.0× the scalar kernel; (2) the load terms
vectorised along time into an L1 buffer, the scalar chains left with the state products only:
1.0–1.15×; (3) the lane loop straight across the rows (gathers and scatters): 0.3×; (4) the
kernel now used (``rpvuq.dynamics.modal_lanes``): LLVM vector code through a numba intrinsic,
per chunk of 8 steps and 8 lanes one 64-byte load per row, an 8 × 8 transpose in registers, 8
steps with the state in zmm registers, the displacements transposed back and stored per row:
1.07 cycles per lane-step in cache (2 vectors of lanes side by side: 0.86) against 2.9. At
scale the 8–16 concurrent row streams per thread held it to 1.1–1.4× until a software prefetch
256 samples ahead on each load row: 64 × 100 × 20,000, q alone, 0.109–0.126 → 0.058–0.067 s
(1.6–2.1× in alternating runs, 2 threads); in three runs of this benchmark 0.064–0.071 s,
12.4–13.4× lfilter, 0.98–1.0× the floor (before: 0.126 s, 7.8×). Its samples equal the scalar
kernel's bit for bit (both spell out the step's two FMAs). For three outputs the transposed
stores to three arrays made the vector kernel 0.5–0.9× the scalar one; with the prefetch it ran
at 0.6–1.5× of it in alternating runs on 64 × 100 × 20,000 (median 0.8–1.2×), not a robust gain,
so the scalar kernel is kept for them (0.19–0.24 s, unchanged).

Sizes: 64 × 100 × 20,000 (1 GB per float64 array, about 8 GB in all; the batch is cut where the
machine has less free memory, and the row says so); quick: 4 × 100 × 5,000. Part of
``experiments/benchmarks/run.py`` (``--only modal_integration``).
"""

import os
import time

import numpy as np

try:
    import numba
except ImportError:  # the numpy backend and a single-threaded floor are used
    numba = None
import scipy.signal
from common import best_of

from rpvuq.dynamics.modal import integrate_modal, numba_available, step_coefficients


def lfilter_modal(omega, zeta, force, dt, q0, qd0, outputs=("q", "qd", "qdd")):
    """The exact step recursion run by scipy.signal.lfilter, one call per mode and output."""
    m = force.shape[1]
    c = step_coefficients(omega, zeta, dt)
    q = np.empty_like(force)
    qd = np.empty_like(force) if ("qd" in outputs or "qdd" in outputs) else None
    for i in range(m):
        a11, a12, b0, b1 = c.a11[i], c.a12[i], c.b0[i], c.b1[i]
        a21, a22, c0, c1 = c.a21[i], c.a22[i], c.c0[i], c.c1[i]
        den = [1.0, -(a11 + a22), a11 * a22 - a12 * a21]
        f = force[:, i]
        f0, f1 = f[:, 0], f[:, 1]
        x0, v0 = q0[:, i], qd0[:, i]
        x1 = a11 * x0 + a12 * v0 + b0 * f0 + b1 * f1
        v1 = a21 * x0 + a22 * v0 + c0 * f0 + c1 * f1
        jobs = [([b1, b0 - a22 * b1 + a12 * c1, a12 * c0 - a22 * b0], x0, x1, q)]
        if qd is not None:
            jobs.append(([c1, c0 - a11 * c1 + a21 * b1, a21 * b0 - a11 * c0], v0, v1, qd))
        for num, y0, y1, out in jobs:
            # transposed direct form II state that reproduces y0, y1 as the first two outputs
            zi = np.stack([y0 - num[0] * f0, y1 - num[0] * f1 - num[1] * f0 + den[1] * y0], -1)
            out[:, i], _ = scipy.signal.lfilter(num, den, f, axis=-1, zi=zi)
    qdd = None
    if "qdd" in outputs:
        qdd = force - (2.0 * zeta * omega)[:, None] * qd
        qdd -= (omega**2)[:, None] * q
    return {"q": q, "qd": qd if "qd" in outputs else None, "qdd": qdd}


def parallel_copy():
    """A numba lane-parallel kernel writing the load into each output (the traffic floor)."""
    from numba import njit, prange

    @njit(parallel=True, cache=True)
    def copy(force, outs):
        n_lanes, nt = force.shape
        for lane in prange(n_lanes):
            for j in range(len(outs)):
                out = outs[j]
                for k in range(nt):
                    out[lane, k] = force[lane, k]

    return copy


def rel_diff(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def ivp_modal(omega, zeta, force, dt, q0, qd0, n_steps):
    """scipy.integrate.solve_ivp (RK45, rtol 1e-8) on one sample: all modes as one system of
    2m first-order equations, the load linear between samples; q at the first ``n_steps``
    samples, shape (m, n_steps)."""
    from scipy.integrate import solve_ivp

    f = force[:, : n_steps + 1]
    w2, c = omega**2, 2.0 * zeta * omega
    m = omega.size

    def rhs(t, y):
        k = min(int(t / dt), n_steps - 1)
        s = t / dt - k
        load = (1.0 - s) * f[:, k] + s * f[:, k + 1]
        return np.concatenate([y[m:], load - c * y[m:] - w2 * y[:m]])

    t_eval = dt * np.arange(n_steps)
    sol = solve_ivp(
        rhs,
        (0.0, t_eval[-1]),
        np.concatenate([q0, qd0]),
        t_eval=t_eval,
        rtol=1e-8,
        atol=1e-12,
        max_step=dt,
    )
    return sol.y[:m]


def run(quick: bool) -> list:
    """Rows of the table (see the module docstring)."""
    from common import Row

    batch, modes, steps = (4, 100, 5000) if quick else (64, 100, 20000)
    ivp_steps = 100 if quick else 1000
    repeat = 1 if quick else 2
    shape = (batch, modes, steps)
    array_gb = np.prod(shape) * 8 / 1e9
    avail_gb = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE") / 1e9
    note = ""
    if 8.0 * array_gb > 0.9 * avail_gb:  # the full size needs about 8 GB
        batch = max(1, int(batch * 0.9 * avail_gb / (8.0 * array_gb)))
        note = f"batch cut to {batch}: {avail_gb:.1f} GB free; "
        shape = (batch, modes, steps)
        array_gb = np.prod(shape) * 8 / 1e9
    size = f"{batch} x {modes} modes x {steps} steps" + (" (quick)" if quick else "")
    rng = np.random.default_rng(20240601)
    omega = 2.0 * np.pi * np.linspace(0.0, 500.0, modes)  # rigid mode up to 500 Hz
    zeta = np.full(modes, 0.04)
    force = rng.standard_normal(shape)
    q0 = rng.standard_normal(shape[:2])
    qd0 = rng.standard_normal(shape[:2])
    dt = 1e-4
    have_numba = numba_available()
    backend = "numba" if have_numba else "numpy"
    small = np.ascontiguousarray(force[:1, :, :200])
    integrate_modal(omega, zeta, small, dt, q0[:1], qd0[:1], backend=backend)  # compile
    integrate_modal(omega, zeta, small, dt, q0[:1], qd0[:1], outputs="q", backend=backend)
    lanes = force.reshape(-1, steps)
    if have_numba:
        copy_kernel = parallel_copy()
        for k in (1, 3):
            copy_kernel(small.reshape(-1, 200), tuple(np.empty((100, 200)) for _ in range(k)))
        threads = numba.get_num_threads()

        def floor(k):
            outs = tuple(np.empty_like(lanes) for _ in range(k))
            copy_kernel(lanes, outs)
            return outs

        floor_label = f"parallel copy load -> outputs, {threads} thr"
    else:
        threads = 1

        def floor(k):
            outs = [np.empty_like(lanes) for _ in range(k)]
            for out in outs:
                np.copyto(out, lanes)
            return outs

        floor_label = "copy load -> outputs, 1 thr"
    rows = []
    keep = min(2, batch)
    for outputs, k in (("q,qd,qdd", 3), ("q", 1)):
        t_floor, _ = best_of(lambda k=k: floor(k), repeat)
        names = tuple(outputs.split(","))
        t_base, base = best_of(
            lambda n=names: lfilter_modal(omega, zeta, force, dt, q0, qd0, outputs=n), repeat
        )
        base = {n: base[n][:keep].copy() for n in names}
        t_ours, res = best_of(
            lambda n=names: integrate_modal(
                omega, zeta, force, dt, q0, qd0, outputs=n, backend=backend
            ),
            repeat,
        )
        diff = max(rel_diff(getattr(res, n)[:keep], base[n]) for n in names)
        ours = res.q[0, :, : ivp_steps + 1].copy()
        del res
        one_thread = ""
        if have_numba and threads > 1:
            # lfilter runs on one thread: rpvuq on one thread too, for the like-for-like ratio
            numba.set_num_threads(1)
            try:
                t_one, res = best_of(
                    lambda n=names: integrate_modal(
                        omega, zeta, force, dt, q0, qd0, outputs=n, backend=backend
                    ),
                    repeat,
                )
                del res
            finally:
                numba.set_num_threads(threads)
            one_thread = f"; on 1 thr {t_one:.3g} s ({t_base / t_one:.1f}x lfilter)"
        rows.append(
            Row(
                benchmark=f"modal integration ({outputs})",
                size=size,
                rpvuq_s=t_ours,
                peer="scipy.signal.lfilter, same recursion, 1 thr",
                peer_s=t_base,
                estimate_s=t_floor,
                estimate=f"measured floor: {floor_label}, {(k + 1) * array_gb:.2f} GB",
                target=">= 10x lfilter, <= 2x floor",
                met=t_base / t_ours >= 10.0 and t_ours / t_floor <= 2.0,
                note=f"{note}integrate_modal {backend} ({threads} thr); "
                f"{(k + 1) * array_gb / t_ours:.1f} GB/s, floor {(k + 1) * array_gb / t_floor:.1f}"
                f" GB/s; max rel. diff to lfilter {diff:.1e}{one_thread}",
            )
        )
    t0 = time.perf_counter()
    q_ivp = ivp_modal(omega, zeta, force[0], dt, q0[0], qd0[0], ivp_steps)
    t_ivp = time.perf_counter() - t0
    scale = batch * steps / ivp_steps
    diff = rel_diff(q_ivp, ours[:, :ivp_steps])
    t_q = rows[-1].rpvuq_s
    rows.append(
        Row(
            benchmark="modal integration (q) vs an ODE solver",
            size=size,
            rpvuq_s=t_q,
            peer=f"solve_ivp RK45 rtol 1e-8, 1 sample x {ivp_steps} steps, x{scale:g}",
            peer_s=t_ivp * scale,
            estimate_s=rows[-1].estimate_s,
            estimate=rows[-1].estimate,
            target=">= 100x solve_ivp",
            met=t_ivp * scale / t_q >= 100.0,
            note=f"solve_ivp timed on 1 sample x {ivp_steps} steps ({t_ivp:.2f} s), "
            f"extrapolated linearly; max rel. diff {diff:.1e}",
        )
    )
    return rows
