"""Benchmark: ensemble throughput of launch samples, 1 worker against 2 workers.

A dask ``LocalCluster`` on 127.0.0.1 (:func:`rpvuq.uq.local_cluster`: single-threaded worker
processes, one BLAS thread each) runs :func:`rpvuq.uq.run_ensemble` over launch samples
(``launch_sample.sample``: the reference launch, 97 + 47 modes, 2881 steps, rails scaled by a
factor in [0.5, 1.5]; run_ensemble's default batches, ``ceil(n / (4 workers))`` samples per
task). Each worker builds the problem once before the clock
starts (:func:`launch_sample.warm`, timed and reported apart): the figure is the throughput of
samples with the set-up reused. The cluster starts with two workers, is timed, is scaled
down to one (which keeps its set-up) and timed again on the same inputs (an untimed run of two
samples first); the outputs of both runs must agree bit for bit (per-sample generators, one
BLAS thread).

Estimate: two workers' ideal time is half of one worker's (the peer), so ``ratio`` is the
speed-up and the parallel efficiency is speed-up / 2; the row's ``rpvuq/estimate`` is the
one-worker time per sample over the one-core flop estimate of the launch benchmark.

On a 2-core machine shared with other work the second worker competes with that work: the
machine's load average is in the row.

What the profile showed (2026-12-19, the shared 2-core machine at load average 7-9): a sample
costs 0.078 s of CPU (0.24 s wall at that load): the windowed iterative coupling, einsum in
the rail and feedback windows, QR of the IQN-ILS update; numba is not on this path. A dask task
round trip cost 6-33 ms on the same machine (200 trivial tasks on 2 workers), 8-40 % of a
sample: one sample per task (this benchmark's earlier setting) spent that per sample, so the
benchmark now uses run_ensemble's default batches. Serialising the model is not a cost: a
sensitivity LaunchSampler pickles to 3 KB in 0.13 ms (its set-ups stay in each worker's
per-process cache), so it is not scattered (a broadcast scatter also hangs when a worker dies
during it). Worker processes start with NUMBA_NUM_THREADS = 1 beside the BLAS variables
(numba's prange kernels start a thread per core otherwise).

Measured after the change, alternating runs on the shared machine (load average 3.0-4.3):
default batches 45, 68, 90, 94, 97 % efficiency (5.0-16.7 samples/s on 2 workers); one sample
per task 49, 55, 87, 93 %. The machine's load decides the figure more than the batching does;
the target (>= 85 % and >= 8 samples/s) was met in 3 of 5 default runs.
"""

import os
import time
from pathlib import Path

import numpy as np
from common import Row

HERE = Path(__file__).resolve().parent


def _timed_ensemble(run_ensemble, sample, x, client):
    t0 = time.perf_counter()
    ens = run_ensemble(sample, x, client=client, seed=0)
    return time.perf_counter() - t0, ens


def run(quick: bool) -> list:
    """Rows of the table (see the module docstring)."""
    n = 4 if quick else 24
    root = str(HERE.parents[1])
    paths = [str(HERE), root, *filter(None, os.environ.get("PYTHONPATH", "").split(os.pathsep))]
    os.environ["PYTHONPATH"] = os.pathsep.join(dict.fromkeys(paths))  # the workers' imports
    import launch_sample
    from distributed import Client

    from rpvuq.uq import local_cluster, run_ensemble

    x = np.random.default_rng(7).uniform(0.5, 1.5, size=(n, 1))
    t0 = time.perf_counter()
    cluster = local_cluster(n_workers=2)
    client = Client(cluster, set_as_default=False)
    try:
        client.wait_for_workers(2, timeout=120)
        start = time.perf_counter() - t0
        warm = max(client.run(launch_sample.warm).values())  # both workers at once
        run_ensemble(launch_sample.sample, x[:2], client=client, batch_size=1)  # untimed
        t2, e2 = _timed_ensemble(run_ensemble, launch_sample.sample, x, client)
        cluster.scale(1)  # the remaining worker keeps its set-up
        deadline = time.monotonic() + 60.0
        while len(client.scheduler_info()["workers"]) > 1:
            if time.monotonic() > deadline:
                raise RuntimeError("the cluster did not scale down to one worker in 60 s")
            time.sleep(0.05)
        t1, e1 = _timed_ensemble(run_ensemble, launch_sample.sample, x, client)
    finally:
        client.close()
        cluster.close()
    v1, v2 = np.asarray(e1.values), np.asarray(e2.values)
    same = bool(np.array_equal(v1, v2)) and e1.n_failed == 0 and e2.n_failed == 0
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    speedup = t1 / t2
    per_s = n / t2
    return [
        Row(
            benchmark="ensemble throughput, launch samples, 2 workers",
            size=f"{n} samples, default batches" + (" (quick)" if quick else ""),
            rpvuq_s=t2,
            peer="the same ensemble on 1 worker",
            peer_s=t1,
            target=">= 85 % efficiency, >= 8 samples/s on 2 cores",
            met=speedup / 2.0 >= 0.85 and per_s >= 8.0,
            note=f"{per_s:.2f} samples/s (1 worker {n / t1:.2f}); efficiency "
            f"{100 * speedup / 2:.0f} %; outputs of both runs {'equal' if same else 'DIFFER'}; "
            f"cluster start {start:.1f} s, per-worker set-up {warm:.1f} s (not timed); "
            f"load average {load:.1f}",
            ratio_label="speed-up",
        )
    ]
