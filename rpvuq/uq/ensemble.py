"""Ensembles of model evaluations in batches on dask.distributed, reproducible and resumable.

:func:`run_ensemble` evaluates a model at the rows of an input matrix ``x`` (n, d), ``batch_size``
rows per dask task.

- **Cluster.** ``client=None`` starts a local cluster bound to 127.0.0.1 with one single-threaded
  worker process per core (``os.cpu_count()``) and closes it at the end; each worker is spawned
  with ``OMP_NUM_THREADS = MKL_NUM_THREADS = OPENBLAS_NUM_THREADS = NUMBA_NUM_THREADS = 1``
  (one BLAS and one numba thread: on a loaded machine more threads per process slow a launch
  down several times; numba's ``prange`` kernels otherwise start a thread per core in every
  worker). A
  ``distributed.Client`` or a scheduler address (``"tcp://host:8786"``) is used unchanged, so a
  study outgrows one machine without a code change. (An in-process cluster, ``processes=False``,
  shares the parent's BLAS threads; set those variables before starting Python.)
- **Randomness.** Sample i gets its own generator
  ``numpy.random.default_rng(SeedSequence(seed, spawn_key=(i,)))``, which depends on (seed, i)
  only: the results are bit-identical for any worker count and any batch size.
- **Failures.** An exception raised by the model for one sample is caught; the sample's outputs
  are NaN and its ``error`` holds ``"TypeName: message"``. :attr:`Ensemble.n_failed` counts them.
  (A *batched* model that raises is re-run sample by sample to find the culprits.)
- **Store.** With ``store=DIR`` every finished batch is written to a Zarr store there
  (:mod:`rpvuq.uq.ensemble_store`: one array over all samples, a batch per chunk, a small mark
  file per finished batch written after its values) by the client as it arrives; a rerun
  evaluates only the batches not marked (checking that the store's run and each batch's input
  rows are this run's), so an interrupted study resumes where it stopped (with the stored
  ``batch_size``). :func:`open_outputs` opens the stored outputs lazily.
- **Memory.** ``reduce`` keeps only a summary of each batch (``reduce(y)`` of the batch's
  outputs as a DataArray (sample, ...), e.g. the peak over ``time``): :attr:`Ensemble.values`
  holds the summaries, the full outputs go to the store only (computed on the worker; with no
  store they never leave it). At most ``max_in_flight`` batches (default two per worker) are
  submitted at a time and each result is released once written, so the memory of a study is a
  few batches plus the summaries, whatever the number of samples.
- **Lost workers.** A batch whose worker dies is run again by dask on another worker; its
  samples' generators depend on (seed, i) only, so the result is the same.

A per-sample model is ``func(x_i, rng) -> array_like or DataArray`` with ``x_i`` of shape (d,)
and a fixed output shape; a batched model (``batched=True``) is ``func(x_batch) -> (b, ...)``
or a DataArray with a ``sample`` dimension, deterministic in its inputs.
"""

import logging
import math
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from rpvuq.errors import ConfigError
from rpvuq.uq.ensemble_store import EnsembleStore, open_outputs
from rpvuq.uq.outputs import OutputLayout, as_output_matrix

#: Batches done and the time left (the command line shows it on a terminal).
_log = logging.getLogger(__name__)

__all__ = [
    "BLAS_ENV",
    "Ensemble",
    "evaluate_model",
    "local_cluster",
    "open_outputs",
    "run_ensemble",
    "sample_rng",
]

#: Environment of the worker processes of the default cluster: one BLAS thread each.
BLAS_ENV = {
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "NUMBA_NUM_THREADS": "1",
}


def sample_rng(seed: int, index: int) -> np.random.Generator:
    """The generator of sample ``index`` of an ensemble seeded with ``seed``."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(int(index),)))


@dataclass(frozen=True)
class Ensemble:
    """The result of :func:`run_ensemble`.

    Attributes
    ----------
    values : xarray.DataArray, dims (sample, *output dims)
        The outputs (their ``reduce`` summaries when one was given); NaN for failed samples.
    error : ndarray of str, shape (n,)
        ``""`` for a sample that succeeded, else ``"TypeName: message"``.
    n_batches : int
    n_resumed : int
        Batches read from the store instead of evaluated.
    store : Path or None
        The store directory (its full outputs: :meth:`outputs`).
    """

    values: xr.DataArray
    error: np.ndarray
    n_batches: int
    n_resumed: int
    store: Path | None = None

    def outputs(self) -> xr.DataArray:
        """The full outputs in the store, lazily (:func:`open_outputs`)."""
        if self.store is None:
            raise ConfigError("outputs(): the ensemble ran without a store")
        return open_outputs(self.store)

    @property
    def failed(self) -> np.ndarray:
        """Boolean (n,): samples whose evaluation raised."""
        return self.error != ""

    @property
    def n_failed(self) -> int:
        """The number of failed samples."""
        return int(np.count_nonzero(self.failed))

    def to_dataset(self) -> xr.Dataset:
        """The values and errors as a Dataset with units/long_name attrs."""
        error = xr.DataArray(
            self.error.astype(object),
            dims=("sample",),
            attrs={"units": "1", "long_name": "error of the evaluation ('' if none)"},
        )
        name = self.values.name or "y"
        return xr.Dataset(
            {name: self.values, "error": error},
            attrs={"n_samples": self.error.size, "n_failed": self.n_failed},
        )


def _error_text(exc: Exception) -> str:
    return f"{type(exc).__name__}: {exc}" or type(exc).__name__


def _per_sample(func, rows, outputs, errors, start, seed):
    layout = None
    for k, row in enumerate(rows):
        try:
            result = func(row, sample_rng(seed, start + k) if seed is not None else None)
            if isinstance(result, xr.DataArray):
                result = result.expand_dims("sample")
            else:
                result = np.asarray(result, dtype=float)[None]
            values, this = as_output_matrix(result, 1)
        except Exception as exc:  # a failed sample is recorded, never dropped
            errors[k] = _error_text(exc)
            continue
        if layout is None:
            layout = this
        elif this.shape != layout.shape:
            errors[k] = f"ConfigError: output shape {this.shape}, expected {layout.shape}"
            continue
        outputs[k] = values[0]
    return layout


def _evaluate_batch(func, rows: np.ndarray, start: int, seed: int, batched: bool) -> dict:
    """Outputs (b, m) of one batch with NaN rows for failures, the error texts and the output
    layout (None if every sample failed)."""
    b = rows.shape[0]
    errors = [""] * b
    if batched:
        try:
            values, layout = as_output_matrix(func(rows), b)
            return {"start": start, "values": values, "errors": errors, "layout": layout}
        except Exception:
            pass  # find the failing samples one by one

        def single(row, _rng):
            return _squeeze_sample(func(row[None]))

        func = single
    outputs: dict[int, np.ndarray] = {}
    layout = _per_sample(func, rows, outputs, errors, start, seed)
    m = layout.size if layout is not None else 0
    values = np.full((b, m), np.nan)
    for k, v in outputs.items():
        values[k] = v
    return {"start": start, "values": values, "errors": errors, "layout": layout}


def _reduced(part: dict, reduce) -> dict:
    """``part`` with ``reduced``/``reduced_layout``: ``reduce`` of its outputs (as a DataArray
    (sample, ...))."""
    b = len(part["errors"])
    if reduce is None or part["layout"] is None:
        return {**part, "reduced": part["values"], "reduced_layout": part["layout"]}
    layout = part["layout"]
    y = layout.wrap(part["values"], ("sample",), {})
    y.name = layout.name
    y.attrs = {"units": layout.units, "long_name": layout.long_name}
    values, small = as_output_matrix(reduce(y), b)
    if small.name == "y":
        small = OutputLayout(
            small.dims, small.shape, small.coords, layout.name, layout.units, layout.long_name
        )
    return {**part, "reduced": values, "reduced_layout": small}


def _run_batch(func, rows, start, seed, batched, reduce=None, keep=True) -> dict:
    """Evaluate one batch (runs on a worker): its outputs (``keep``: the full ones, for the
    store) and their ``reduce`` summaries."""
    part = _reduced(_evaluate_batch(func, rows, start, seed, batched), reduce)
    if not keep:
        part["values"] = None
    return part


def _squeeze_sample(result):
    if isinstance(result, xr.Dataset | xr.DataArray):
        return result.isel(sample=0)
    return np.asarray(result, dtype=float)[0]


def local_cluster(n_workers: int | None = None, processes: bool = True):
    """A local dask cluster on 127.0.0.1 (tcp, also in-process): ``n_workers`` (default one per
    core) single-threaded workers, HTTP server on a free 127.0.0.1 port, worker processes
    spawned with :data:`BLAS_ENV`."""
    from distributed import LocalCluster

    kwargs = {"env": dict(BLAS_ENV)} if processes else {}
    return LocalCluster(
        n_workers=n_workers or os.cpu_count() or 1,
        threads_per_worker=1,
        processes=processes,
        host="127.0.0.1",
        protocol="tcp://",
        dashboard_address="127.0.0.1:0",
        **kwargs,
    )


def _connect(client):
    """(client, owned resources to close)."""
    from distributed import Client

    if client is None:
        cluster = local_cluster()
        new = Client(cluster, set_as_default=False)  # never the dask default for others
        return new, (new, cluster)
    if isinstance(client, str):
        new = Client(client, set_as_default=False)
        return new, (new,)
    if isinstance(client, Client):
        return client, ()
    raise ConfigError(
        f"client = {client!r}: expected None (local cluster), a distributed.Client or a "
        "scheduler address"
    )


def _check_inputs(x, batch_size):
    x = np.asarray(x, dtype=float)
    if x.ndim != 2 or x.shape[0] == 0:
        raise ConfigError(f"x has shape {x.shape}: expected (n_samples, n_inputs), n_samples >= 1")
    if batch_size is not None and (
        isinstance(batch_size, bool) or not isinstance(batch_size, int) or batch_size < 1
    ):
        raise ConfigError(f"batch_size = {batch_size!r}: expected an integer >= 1")
    return x


def _progress(done: int, total: int, started: float) -> None:
    elapsed = time.monotonic() - started
    left = elapsed / done * (total - done) if done else float("nan")
    print(f"\rbatches {done}/{total}, {left:6.1f} s left", end="", file=sys.stderr, flush=True)
    if done == total:
        print(file=sys.stderr)


def run_ensemble(
    func: Callable,
    x: np.ndarray,
    *,
    seed: int | None = 0,
    batch_size: int | None = None,
    client=None,
    store: str | Path | None = None,
    batched: bool = False,
    progress: bool = False,
    reduce: Callable | None = None,
    max_in_flight: int | None = None,
) -> Ensemble:
    """Evaluate ``func`` at every row of ``x`` in batches on a dask cluster.

    Parameters
    ----------
    func : callable
        ``func(x_i, rng)`` per sample (``x_i`` shape (d,), ``rng`` the sample's Generator), or
        with ``batched=True`` ``func(x_batch)`` on (b, d). Must be picklable for process workers.
    x : ndarray, shape (n, d)
    seed : int or None
        Root of the per-sample generators; None passes ``rng=None``.
    batch_size : int, optional
        Rows per task; default the store's when resuming, else ``ceil(n / (4 workers))``.
    client : None, distributed.Client or str
        None: a local cluster (see the module docstring), closed at the end.
    store : path of a directory, optional
        Stream the batches' outputs to a Zarr store there and resume from the batches present.
    batched : bool
    progress : bool
        Print batches done and the time left to stderr.
    reduce : callable, optional
        ``reduce(y)`` of a batch's outputs (a DataArray (sample, ...)) -> its summaries
        (sample, ...): what :attr:`Ensemble.values` keeps (the full outputs go to the store).
    max_in_flight : int, optional
        Batches submitted at a time (default two per worker).

    Returns
    -------
    Ensemble
    """
    x = _check_inputs(x, batch_size)
    n = x.shape[0]
    for name, value in (("max_in_flight", max_in_flight),):
        if value is not None and (
            isinstance(value, bool) or not isinstance(value, int) or value < 1
        ):
            raise ConfigError(f"{name} = {value!r}: expected an integer >= 1")
    dask_client, owned = _connect(client)
    try:
        workers = max(1, len(dask_client.scheduler_info().get("workers", {})))
        default = max(1, math.ceil(n / (4 * workers)))
        opened = None
        if store is not None:
            opened = EnsembleStore(store, n, batch_size, seed, batched, default=default)
            batch_size = opened.batch_size
        batch_size = batch_size or default
        parts, todo = [], []
        for start in range(0, n, batch_size):
            stop = min(start + batch_size, n)
            if opened is not None and opened.finished(start, stop, x[start:stop]):
                parts.append({**_reduced(opened.read(start, stop), reduce), "values": None})
            else:
                todo.append((start, stop))
        n_resumed = len(parts)
        parts += _submit_all(
            dask_client,
            func,
            x,
            todo,
            seed,
            batched,
            reduce,
            opened,
            max_in_flight or 2 * workers,
            progress,
        )
    finally:
        for resource in owned:
            resource.close()
    return _assemble(parts, n, n_resumed + len(todo), n_resumed, opened)


def _submit_all(client, func, x, todo, seed, batched, reduce, store, window, progress):
    """Run the batches ``todo`` ([(start, stop)]) with at most ``window`` in flight, taken in
    submission order (no default dask client needed); each result is written to the store and
    released as it arrives. Returns the parts (summaries only)."""
    from collections import deque

    keep = store is not None
    queue = deque(todo)
    started = time.monotonic()
    parts = []

    def submit():
        start, stop = queue.popleft()
        return client.submit(
            _run_batch, func, x[start:stop], start, seed, batched, reduce, keep, pure=False
        )

    running = deque(submit() for _ in range(min(window, len(queue))))
    while running:
        future = running.popleft()
        part = future.result()
        future.release()
        if queue:
            running.append(submit())
        if store is not None:
            start = part["start"]
            rows = x[start : start + len(part["errors"])]
            store.write(start, part["values"], part["layout"], part["errors"], rows)
        part["values"] = None  # the summaries are kept, the full outputs are in the store
        parts.append(part)
        if progress:
            _progress(len(parts), len(todo), started)
        elapsed = time.monotonic() - started
        _log.info(
            "ensemble: %d of %d batches done, %.0f s left",
            len(parts),
            len(todo),
            elapsed / len(parts) * (len(todo) - len(parts)),
        )
    return parts


def _assemble(parts: list[dict], n: int, n_batches: int, n_resumed: int, store) -> Ensemble:
    layouts = [p["reduced_layout"] for p in parts if p["reduced_layout"] is not None]
    layout = layouts[0] if layouts else OutputLayout((), (), {})
    for other in layouts:
        if other.shape != layout.shape:
            raise ConfigError(f"batches returned outputs of shapes {layout.shape}, {other.shape}")
    values = np.full((n, layout.size), np.nan)
    error = np.empty(n, dtype=object)
    for part in parts:
        b = len(part["errors"])
        rows = slice(part["start"], part["start"] + b)
        if part["reduced_layout"] is not None:
            values[rows] = part["reduced"]
        error[rows] = part["errors"]
    if not layouts:
        error[error == ""] = "ConfigError: no output"
    da = layout.wrap(values, ("sample",), {"sample": np.arange(n)})
    da.name = layout.name
    da.attrs = {"units": layout.units, "long_name": layout.long_name}
    return Ensemble(
        da, error.astype(str), n_batches, n_resumed, None if store is None else store.path
    )


def evaluate_model(func: Callable, x: np.ndarray, *, client=None, batch_size=None, store=None):
    """Evaluate a batched model for the drivers: in-process when ``client`` is None (errors
    propagate), else with :func:`run_ensemble` (``batched=True``; failed samples flagged).

    Returns
    -------
    (values (n, m), OutputLayout, failed (n,) bool)
    """
    x = _check_inputs(x, batch_size)
    if client is None and store is None:
        values, layout = as_output_matrix(func(x), x.shape[0])
        return values, layout, np.zeros(x.shape[0], dtype=bool)
    ens = run_ensemble(
        func, x, seed=None, batch_size=batch_size, client=client, store=store, batched=True
    )
    values, layout = as_output_matrix(ens.values, x.shape[0])
    return values, layout, ens.failed
