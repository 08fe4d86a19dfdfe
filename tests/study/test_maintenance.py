"""The rail-maintenance study (kind ``maintenance``) on the toy bodies.

References: the track response is linear in the rail unevenness, so the segment basis rebuilds
the case's own track response (superposition, to round-off); a what-if predicted from the basis
equals a launch run with those segments ground (to round-off); a rail file with one large defect
makes that defect's segment the most important for the peak at every sensor point, and the
recommendation grinds it first.
"""

import numpy as np
import pytest

from rpvuq.cli import main
from rpvuq.config import load_case
from rpvuq.constants import RAILS
from rpvuq.errors import ConfigError
from rpvuq.excitation.rail_segments import SegmentedRails
from rpvuq.io import read_dataset
from rpvuq.study import launch, run_case
from rpvuq.study.launch import launch_rails, prepare_launch

from .toys import MAINTENANCE_BASE, toy_model

pytestmark = pytest.mark.filterwarnings("ignore:free_basis reaches:UserWarning")


@pytest.fixture(autouse=True)
def toy_models(monkeypatch):
    monkeypatch.setattr(launch, "load_model", toy_model)


BASE = MAINTENANCE_BASE


def _rails(path, defect_at=5.5):
    """Six rails with a small ripple, a 2 mm defect on port_top around ``defect_at`` m."""
    x = np.linspace(-0.5, 16.5, 1701)
    cols = {}
    for i, rail in enumerate(RAILS):
        z = 1e-4 * np.sin(2 * np.pi * x / 1.7 + i)
        if rail == "port_top":
            z = z + 2e-3 * np.exp(-(((x - defect_at) / 0.15) ** 2))
        cols[rail] = z
    header = "x [m]," + ",".join(f"{r} [m]" for r in RAILS)
    rows = [",".join([f"{x[j]:.4f}"] + [f"{cols[r][j]:.9f}" for r in RAILS]) for j in range(x.size)]
    path.write_text(header + "\n" + "\n".join(rows) + "\n")


def _case(tmp_path, extra="", segments='length = 2.0\nrails = ["port_top", "starboard_top"]'):
    _rails(tmp_path / "rails.csv")
    (tmp_path / "base.toml").write_text(BASE)
    text = (
        '[case]\nkind = "maintenance"\nname = "grind"\n[base]\ncase = "base.toml"\n'
        f"[segments]\n{segments}\nvariation = 0.3\n[method]\nsamples = 64\nbootstrap = 50\n"
        "draws = 512\n" + extra
    )
    path = tmp_path / "maintenance.toml"
    path.write_text(text)
    return load_case(path)


def test_the_dominant_segment_comes_out_first_and_is_recommended(tmp_path, capsys):
    extra = (
        '[[whatif]]\nname = "grind the defect"\nsegments = ["port_top:2"]\ngain = 0.2\n'
        "[qualification]\nprobability = 0.9\n"
    )
    # the nose's level (60 m/s²) lies between its peak with the defect (mean about 127 m/s² on
    # the toy) and its 95 % value after grinding the defect to the searched gain 0.3 (about 48)
    case = _case(tmp_path, extra + "levels = { nose = 60.0 }\n")
    out = tmp_path / "maintenance.nc"  # through the command line, as a user runs it
    assert main(["run", str(case.source_path), "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "nose: segments by ST of the peak: port_top:2" in printed
    assert "recommended (meets; 18 launches): port_top:2" in printed
    ds = read_dataset(out)
    assert ds.attrs["superposition_error"] < 1e-9  # linear in the rails: exact superposition
    st = ds["segment_ST"].sel(statistic="peak")
    for loc in ds["location"].values:
        flat = st.sel(location=loc).stack(seg=("rail", "segment"))
        assert flat.idxmax("seg").item() == ("port_top", 2)  # the defect at 5.5 m: 4-6 m
    before = ds["baseline_mean"].sel(statistic="peak").values
    after = ds["whatif_mean"].sel(maintenance="grind the defect", statistic="peak").values
    assert np.all(after < before)
    assert ds.attrs["launches"] == 2 * 8 + 2
    # the recommendation grinds the defect's segment first, and that is enough
    assert (str(ds["recommended_rail"].values[0]), int(ds["recommended_segment"].values[0])) == (
        "port_top",
        2,
    )
    assert ds.attrs["recommendation_meets_requirement"] == 1
    assert float(ds["exceedance_baseline"].sel(location="nose")) > 0.5
    assert float(ds["recommended_exceedance"].sel(location="nose")) <= 1 - 0.9


def test_a_what_if_is_the_launch_with_those_segments_ground(tmp_path):
    """Without gain uncertainty the what-if is deterministic: its prediction equals a launch on
    the segmented rails to round-off (1e-9 of the peak)."""
    extra = '[[whatif]]\nname = "one"\nsegments = ["port_top:2", "starboard_top:5"]\ngain = 0.3\n'
    case = _case(tmp_path, extra).with_values({"segments.variation": 0.0})
    ds = run_case(case)
    base = case.base
    setup = prepare_launch(base)
    gains = {"port_top": np.ones(8), "starboard_top": np.ones(8)}
    gains["port_top"][2] = gains["starboard_top"][5] = 0.3
    rails = SegmentedRails(launch_rails(base), gains, segment_length=2.0)
    off = {name: 0.0 for name in setup.sources if name != "track_unevenness"}
    direct = setup.run(rails=rails, levels=off)
    a = np.nan_to_num(direct["acceleration"].sel(source="track_unevenness").values)
    peak = np.abs(a).max(axis=-1)
    predicted = ds["whatif_mean"].sel(maintenance="one", statistic="peak").values
    np.testing.assert_allclose(predicted, peak, rtol=0, atol=1e-9 * peak.max())


def test_bad_maintenance_cases_are_refused(tmp_path):
    with pytest.raises(ConfigError, match=r"whatif\[0\]\.segments\[0\] = 'port_top:99'"):
        _case(tmp_path, '[[whatif]]\nname = "x"\nsegments = ["port_top:99"]\n')
    with pytest.raises(ConfigError, match=r"qualification\.levels\.wing: not a sensor point"):
        _case(tmp_path, "[qualification]\nlevels = { wing = 3.0 }\n")
    for scenario in ("unilateral", "running_and_upstop", "all_wheels"):  # piecewise linear
        uni = BASE.replace("[contact]\n", f'[contact]\nscenario = "{scenario}"\n')
        (tmp_path / "uni.toml").write_text(uni)
        with pytest.raises(ConfigError, match=f"'{scenario}'.*needs a response linear"):
            _case(tmp_path).with_values({"base.case": str(tmp_path / "uni.toml")})
    with pytest.raises(ConfigError, match=r"segments\.length = 0\.1 is out of range"):
        _case(tmp_path, segments="length = 0.1")


def test_on_a_cluster_the_result_is_the_in_process_one_bit_for_bit(tmp_path):
    """``client=`` runs the Sobol design in batches on the cluster at that address, unchanged
    (its workers still there, the batches ran there); the Dataset equals the in-process one."""
    from distributed import Client

    from rpvuq.uq import local_cluster

    case = _case(tmp_path).with_values({"method.samples": 16, "method.draws": 256})
    here = run_case(case)
    cluster = local_cluster(n_workers=2, processes=False)
    try:
        with Client(cluster, set_as_default=False) as client:
            workers = set(client.scheduler_info()["workers"])
            there = run_case(case, client=cluster.scheduler_address)
            assert set(client.scheduler_info()["workers"]) == workers
        assert "run_batch" in cluster.scheduler.task_prefixes
    finally:
        cluster.close()
    assert here.attrs == there.attrs and set(here.data_vars) == set(there.data_vars)
    assert "segment_ST" in here
    for name in here.data_vars:
        np.testing.assert_array_equal(there[name].values, here[name].values, err_msg=name)
