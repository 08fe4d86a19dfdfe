"""``rpvuq run --scheduler ADDRESS``: a study's evaluations on an existing dask cluster.

The cluster is started by the test (in-process workers on 127.0.0.1, so the toy bodies swapped
in for the bundled models reach them). Reference: the same case run in this process; the
launches are deterministic, so the indices and samples are equal bit for bit. The cluster is
left as it was (same workers, still running) and it ran the batches (its scheduler saw them).
"""

import numpy as np
import pytest
from distributed import Client

from rpvuq.cli import EXIT_BAD_INPUT, EXIT_OK, main
from rpvuq.config import load_case
from rpvuq.io import read_dataset
from rpvuq.study import run_case
from rpvuq.uq import local_cluster
from tests.toy_launch import TOY_LAUNCH, use_toy_models

BASE = TOY_LAUNCH
STUDY = """
[case]
kind = "sensitivity"
name = "on_a_cluster"
[base]
case = "base.toml"
[method]
name = "pce"
samples = 8
bootstrap = 0
[[inputs]]
key = "contact.stiffness"
group = "global"
dist = "unif"
bounds = [1e7, 4e7]
[[inputs]]
key = "rails.amplitude"
group = "track_unevenness"
dist = "unif"
bounds = [5e-4, 2e-3]
"""


@pytest.fixture(autouse=True)
def toy_models(monkeypatch):
    use_toy_models(monkeypatch)


def test_run_uses_the_cluster_at_the_address_unchanged(tmp_path, capsys):
    (tmp_path / "base.toml").write_text(BASE)
    (tmp_path / "study.toml").write_text(STUDY)
    cluster = local_cluster(n_workers=2, processes=False)
    client = Client(cluster, set_as_default=False)
    try:
        address = cluster.scheduler_address
        assert address.startswith("tcp://127.0.0.1:")
        workers = set(client.scheduler_info()["workers"])
        out = tmp_path / "out.nc"
        argv = ["run", str(tmp_path / "study.toml"), "-o", str(out), "--scheduler", address]
        assert main(argv) == EXIT_OK
        assert set(client.scheduler_info()["workers"]) == workers  # the same cluster, running
        assert "run_batch" in cluster.scheduler.task_prefixes  # the batches ran there
        remote = read_dataset(out)
        local = run_case(load_case(tmp_path / "study.toml"))
        for name in ("S1", "ST", "sample_input", "sample_peak"):
            np.testing.assert_array_equal(remote[name].values, local[name].values)
        assert remote.attrs["n_failed"] == 0
        # a kind whose study does not run on a cluster says so (exit status 2, one line)
        capsys.readouterr()
        argv = ["run", str(tmp_path / "base.toml"), "-o", str(tmp_path / "b.nc")]
        assert main([*argv, "--scheduler", address]) == EXIT_BAD_INPUT
        assert "the 'launch' study does not run on a dask cluster" in capsys.readouterr().err
    finally:
        client.close()
        cluster.close()
