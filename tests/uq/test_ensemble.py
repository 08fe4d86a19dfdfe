"""Ensembles on dask: bit-identical results for 1 and 2 workers and two batch sizes, failed
samples recorded with their error, streaming to a store and resuming from it, drivers on a
cluster equal to in-process."""

import sys

import numpy as np
import pytest
import xarray as xr
from distributed import Client

from rpvuq.errors import ConfigError
from rpvuq.uq import local_cluster, run_ensemble, sample_rng, sobol
from rpvuq.uq.testfunctions import ISHIGAMI_PROBLEM, ishigami


def noisy(x, rng):
    """A random model: three outputs from the inputs and the sample's generator."""
    return np.sin(x).sum() + rng.standard_normal(3)


def fragile(x, rng):
    if x[0] > 0.7:
        raise ValueError(f"no convergence at x0 = {x[0]:.3f}")
    return x * 2.0


@pytest.fixture(scope="module")
def clients():
    """In-process clusters on 127.0.0.1 with 1 and 2 single-threaded workers."""
    clusters = [local_cluster(n_workers=k, processes=False) for k in (1, 2)]
    made = [Client(c, set_as_default=False) for c in clusters]
    yield made
    for client, cluster in zip(made, clusters, strict=True):
        client.close()
        cluster.close()


def test_bit_identical_for_workers_and_batch_sizes(clients):
    """Sample i draws from SeedSequence(seed, spawn_key=(i,)) only: 1 worker with batches of 3
    and 2 workers with batches of 7 give identical bits, equal to a plain loop."""
    x = np.random.default_rng(0).uniform(size=(20, 2))
    one = run_ensemble(noisy, x, seed=11, batch_size=3, client=clients[0])
    two = run_ensemble(noisy, x, seed=11, batch_size=7, client=clients[1])
    np.testing.assert_array_equal(one.values.values, two.values.values)
    loop = np.array([noisy(row, sample_rng(11, i)) for i, row in enumerate(x)])
    np.testing.assert_array_equal(one.values.values, loop)
    assert one.n_failed == 0 and one.n_batches == 7 and two.n_batches == 3
    other = run_ensemble(noisy, x, seed=12, batch_size=7, client=clients[1])
    assert not np.array_equal(other.values.values, two.values.values)


def test_failed_samples_are_recorded(clients):
    x = np.random.default_rng(1).uniform(size=(12, 2))
    ens = run_ensemble(fragile, x, batch_size=5, client=clients[1])
    bad = x[:, 0] > 0.7
    assert ens.n_failed == bad.sum() > 0
    np.testing.assert_array_equal(ens.failed, bad)
    assert all(e.startswith("ValueError: no convergence") for e in ens.error[bad])
    assert np.all(np.isnan(ens.values.values[bad]))
    np.testing.assert_array_equal(ens.values.values[~bad], 2 * x[~bad])
    assert ens.to_dataset().attrs["n_failed"] == bad.sum()


def test_store_and_resume(clients, tmp_path):
    """Batches stream to the Zarr store; a rerun reads them all, a batch whose mark is missing
    (its writing interrupted) is recomputed, the stored outputs open lazily and equal the
    returned ones, and a store of another run (other seed, other batch size) is refused."""
    x = np.random.default_rng(2).uniform(size=(10, 2))
    first = run_ensemble(noisy, x, seed=5, batch_size=4, client=clients[1], store=tmp_path)
    marks = sorted((tmp_path / "batches").glob("batch_*.json"))
    assert len(marks) == 3 and first.store == tmp_path
    np.testing.assert_array_equal(first.outputs().values, first.values.values)
    again = run_ensemble(noisy, x, seed=5, client=clients[1], store=tmp_path)  # stored size
    assert again.n_resumed == 3
    np.testing.assert_array_equal(again.values.values, first.values.values)
    marks[1].unlink()
    third = run_ensemble(noisy, x, seed=5, batch_size=4, client=clients[1], store=tmp_path)
    assert third.n_resumed == 2
    np.testing.assert_array_equal(third.values.values, first.values.values)
    with pytest.raises(ConfigError, match="seed"):
        run_ensemble(noisy, x, seed=6, batch_size=4, client=clients[1], store=tmp_path)
    with pytest.raises(ConfigError, match="batch_size = 3"):
        run_ensemble(noisy, x, seed=5, batch_size=3, client=clients[1], store=tmp_path)


def histories(x):
    """(b, 2, 50) damped sines of inputs x (b, 2), labelled (sample, channel, time)."""
    t = np.linspace(0.0, 1.0, 50)
    y = x[:, :1, None] * np.exp(-t) * np.sin(2 * np.pi * (1 + np.arange(2))[None, :, None] * t)
    return xr.DataArray(y, dims=("sample", "channel", "time"), coords={"time": t}, name="a")


def peak(y):
    return np.abs(y).max("time")


def test_reduce_keeps_the_summaries_and_streams_the_histories(clients, tmp_path):
    """With reduce, the ensemble holds the peaks only and the store the whole histories: both
    equal the model evaluated in one call; resuming recomputes the peaks from the store."""
    x = np.random.default_rng(3).uniform(0.5, 1.5, size=(9, 2))
    full = histories(x)
    ens = run_ensemble(
        histories,
        x,
        seed=None,
        batched=True,
        batch_size=4,
        client=clients[1],
        store=tmp_path,
        reduce=peak,
        max_in_flight=1,
    )
    assert ens.values.dims == ("sample", "channel") and ens.values.name == "a"
    np.testing.assert_array_equal(ens.values.values, peak(full).values)
    stored = ens.outputs()
    assert stored.dims == ("sample", "channel", "time")
    np.testing.assert_array_equal(stored.values, full.values)
    np.testing.assert_array_equal(stored["time"].values, full["time"].values)
    again = run_ensemble(
        histories, x, seed=None, batched=True, client=clients[0], store=tmp_path, reduce=peak
    )
    assert again.n_resumed == 3
    np.testing.assert_array_equal(again.values.values, ens.values.values)
    bare = run_ensemble(histories, x, seed=None, batched=True, client=clients[0], reduce=peak)
    np.testing.assert_array_equal(bare.values.values, ens.values.values)


def slow_noisy(x, rng):
    """:func:`noisy` that takes 0.2 s (time for a worker to be killed under it)."""
    import time

    time.sleep(0.2)
    return np.sin(x).sum() + rng.standard_normal(3)


def test_a_killed_worker_does_not_change_the_result(tmp_path):
    """Two worker processes; one is killed (SIGKILL) while batches run: dask reruns its batches
    on the other (or its restarted process) and the result equals a plain loop, bit for bit."""
    import os
    import signal
    import threading

    import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    x = np.random.default_rng(4).uniform(size=(12, 2))
    cluster = local_cluster(n_workers=2)
    client = Client(cluster, set_as_default=False)
    try:
        client.wait_for_workers(2, timeout=60)
        victim = sorted(client.scheduler_info()["workers"])[0]
        pid = client.run(os.getpid, workers=[victim])[victim]
        killer = threading.Timer(0.5, os.kill, (pid, signal.SIGKILL))
        killer.start()
        ens = run_ensemble(slow_noisy, x, seed=3, batch_size=2, client=client, store=tmp_path)
        killer.join()
        assert victim not in client.scheduler_info()["workers"]  # it did die
    finally:
        cloudpickle.unregister_pickle_by_value(sys.modules[__name__])
        client.close()
        cluster.close()
    loop = np.array([noisy(row, sample_rng(3, i)) for i, row in enumerate(x)])
    np.testing.assert_array_equal(ens.values.values, loop)
    assert ens.n_failed == 0


def test_sobol_on_a_cluster_equals_in_process(clients):
    """The driver's batches on 2 workers give the same indices as one in-process call."""
    local = sobol(ishigami, ISHIGAMI_PROBLEM, 64, bootstrap=0)
    remote = sobol(ishigami, ISHIGAMI_PROBLEM, 64, bootstrap=0, client=clients[1], batch_size=50)
    np.testing.assert_array_equal(local["S1"].values, remote["S1"].values)
    np.testing.assert_array_equal(local["ST"].values, remote["ST"].values)


def test_progress_line(clients, capsys):
    import logging

    said = []

    class Keep(logging.Handler):
        def emit(self, record):
            said.append(record.getMessage())

    logger, handler = logging.getLogger("rpvuq.uq.ensemble"), Keep(logging.INFO)
    level = logger.level
    logger.addHandler(handler)
    logger.setLevel(logging.INFO)
    try:
        run_ensemble(noisy, np.zeros((6, 2)), batch_size=2, client=clients[1], progress=True)
    finally:
        logger.removeHandler(handler)
        logger.setLevel(level)
    assert "batches 3/3" in capsys.readouterr().err
    # the same progress reaches the rpvuq logger (which rpvuq run shows on a terminal)
    assert len(said) == 3 and said[-1] == "ensemble: 3 of 3 batches done, 0 s left"


def test_bad_arguments(clients):
    with pytest.raises(ConfigError, match="batch_size"):
        run_ensemble(noisy, np.zeros((3, 2)), batch_size=0, client=clients[0])
    with pytest.raises(ConfigError, match="client"):
        run_ensemble(noisy, np.zeros((3, 2)), client=3.5)
