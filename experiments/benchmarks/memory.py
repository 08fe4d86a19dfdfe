"""Benchmark: peak memory of a 10,000-sample study, measured in a fresh process each.

Two studies of a synthetic launch-sized model (3 inputs; six sensor histories of 2881 steps,
the reference launch's size, made of damped sinusoids whose amplitudes, frequencies and damping
are the inputs; its outputs are the six peaks |a|max):

- **peaks and indices**: :func:`rpvuq.uq.sobol` on the peaks, 2048 × (3 + 2) = 10,240
  evaluations in-process, 200 bootstrap replicates;
- **histories streamed**: the same Sobol design (2048 × 5 = 10,240 samples) run by
  :func:`rpvuq.uq.run_ensemble` on the histories (10,240 × 6 × 2881), batches of 500 streamed
  to a Zarr store (``store=``) on an in-process dask cluster, the ensemble keeping only each
  sample's six peaks (``reduce=``), and the indices of the peaks
  (:func:`rpvuq.uq.sobol_analyse`, 200 bootstrap replicates) from what it kept.

Both run in order in one fresh ``python`` process (the small study first; the peak never
decreases); the figure is that process's peak resident set
(:func:`peak_rss`: ``VmHWM``, or ``ru_maxrss``) after each study, against its resident set after
the imports, and
the "estimate" is the bytes of the arrays the study cannot do without (evaluations × outputs ×
8; for the streamed study the peaks plus one batch of histories). Quick mode: 256 × 5
evaluations in both.

What it shows: with ``reduce`` the ensemble keeps the summaries only, at most two batches are
in flight and each is released once written, so the peak is a few batches (a batch of 500
histories is 69 MB, and the model's temporaries a few times that) above the imports, whatever
the number of samples; the histories are on disk (``Ensemble.outputs()`` opens them lazily).
Before the Zarr store and ``reduce`` (run_ensemble kept every history and returned them all)
this study peaked at 2.97 GB.
"""

import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from common import Row

NT, SENSORS, DT = 2881, 6, 2.5e-4
PROBLEM = {"names": ["amplitude", "frequency", "damping"], "bounds": [[0.5, 1.5]] * 3}


def histories(x):
    """(b, 6, 2881) sensor histories [m/s²] of inputs x (b, 3)."""
    t = DT * np.arange(NT)
    f = 20.0 * (1.0 + np.arange(SENSORS))[None, :, None] * x[:, 1, None, None]
    decay = np.exp(-2.0 * x[:, 2, None, None] * t)
    return x[:, 0, None, None] * decay * np.sin(2.0 * np.pi * f * t)


def peaks(x):
    """(b, 6) peaks of :func:`histories`, computed batch by batch (the histories never held)."""
    return np.concatenate(
        [np.abs(histories(x[i : i + 500])).max(axis=2) for i in range(0, len(x), 500)]
    )


def peak_of(y):
    """The peaks |a|max over the last axis of a batch's histories (the ensemble's ``reduce``)."""
    return np.abs(y).max(axis=-1)


def peak_rss() -> int:
    """This process's peak resident set [bytes]: ``VmHWM`` of /proc/self/status where there is
    one (``ru_maxrss`` survives ``execve`` on Linux and would report the parent's peak),
    else ``resource.getrusage(RUSAGE_SELF).ru_maxrss``."""
    status = Path("/proc/self/status")
    if status.exists():
        for line in status.read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def _child(mode: str, n: int, base: int) -> dict:
    import tempfile

    from distributed import Client, LocalCluster

    from rpvuq.uq import run_ensemble, sobol, sobol_analyse, sobol_sample

    t0 = time.perf_counter()
    if mode == "peaks":
        ds = sobol(peaks, PROBLEM, n, bootstrap=200)
        evals, need = int(ds.attrs["n_evaluations"]), int(ds.attrs["n_evaluations"]) * SENSORS * 8
        extra = {"S1_shape": list(ds.S1.shape)}
    else:
        design = sobol_sample(PROBLEM, n)
        with (
            tempfile.TemporaryDirectory() as store,
            LocalCluster(n_workers=1, threads_per_worker=1, processes=False) as cluster,
            Client(cluster, set_as_default=False) as client,
        ):
            ens = run_ensemble(
                histories,
                design.x,
                client=client,
                store=store,
                batched=True,
                batch_size=500,
                seed=None,
                reduce=peak_of,
            )
            disk = sum(p.stat().st_size for p in Path(store).rglob("*") if p.is_file())
            ds = sobol_analyse(design, ens.values, bootstrap=200)
        evals = int(design.x.shape[0])
        need = evals * SENSORS * 8 + 500 * SENSORS * NT * 8  # the peaks kept and one batch
        extra = {
            "disk_bytes": disk,
            "peaks_shape": list(ens.values.shape),
            "S1_shape": list(ds.S1.shape),
            "histories_bytes": evals * SENSORS * NT * 8,
        }
    seconds = time.perf_counter() - t0
    peak = peak_rss()
    return {"seconds": seconds, "base": base, "peak": peak, "n": evals, "need": need, **extra}


def _children(sizes: dict) -> list:
    """Run the studies of ``sizes`` ({mode: n}) in order in one fresh process (the small one
    first: ru_maxrss never decreases); one dict per study."""
    import distributed  # noqa: F401 (imported before the base is taken)

    import rpvuq.uq  # noqa: F401

    base = peak_rss()
    return [_child(mode, n, base) for mode, n in sizes.items()]


def _measure(sizes):
    arg = json.dumps(sizes)
    out = subprocess.run(
        [sys.executable, __file__, "--child", arg], capture_output=True, text=True, check=True
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def run(quick: bool) -> list:
    """Rows of the table (see the module docstring)."""
    rows = []
    sizes = {"peaks": 256 if quick else 2048, "histories": 256 if quick else 2048}
    labels = ("memory: peaks and indices", "memory: histories streamed to disk")
    for label, r in zip(labels, _measure(sizes), strict=True):
        grown = r["peak"] - r["base"]
        note = (
            f"peak RSS {r['peak'] / 1e9:.2f} GB ({grown / 1e9:.2f} GB above the "
            f"{r['base'] / 1e9:.2f} GB after imports); arrays needed {r['need'] / 1e6:.1f} MB"
        )
        if "disk_bytes" in r:
            note += (
                f"; {r['disk_bytes'] / 1e9:.2f} GB written to the store "
                f"({r['histories_bytes'] / 1e9:.2f} GB of histories)"
            )
        rows.append(
            Row(
                benchmark=label,
                size=f"{r['n']} evaluations" + (" (quick)" if quick else ""),
                rpvuq_s=r["seconds"],
                peer="—",
                target="<= 2 GB peak, histories streamed to disk",
                met=r["peak"] <= 2e9,
                note=note,
                ratio_label="RSS growth / arrays needed",
                ratio_value=grown / r["need"],
                extra={k: r[k] for k in ("peak", "base", "need")},
            )
        )
    return rows


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--child":
        print(json.dumps(_children(json.loads(sys.argv[2]))))
