"""The launch sensitivity case (kind ``sensitivity``): read, run, rank.

The launches run on the small toy bodies (rpvuq.vsi.toy_bodies, swapped in for the bundled
models through ``rpvuq.study.launch.load_model``), on rigid rails (no launcher feedback, whose
quasi-static part under the moving weight would not scale with the unevenness). Reference: the
response is then linear in the rail unevenness, so the peak is proportional to the sine rails'
amplitude (checked sample by sample), and a group of inputs that changes nothing carries no
variance (its pick-freeze swaps leave every output equal: ST = 0 exactly).
"""

import json

import numpy as np
import pytest

from rpvuq.config import load_case
from rpvuq.errors import ConfigError
from rpvuq.io import read_dataset, write_dataset
from rpvuq.study import run_case
from rpvuq.uq import source_ranking
from tests.toy_launch import TOY_LAUNCH, use_toy_models

BASE = TOY_LAUNCH


@pytest.fixture(autouse=True)
def toy_models(monkeypatch):
    use_toy_models(monkeypatch)


def _case(tmp_path, inputs, method='name = "pce"\nsamples = 8\nbootstrap = 50'):
    (tmp_path / "base.toml").write_text(BASE)
    text = (
        '[case]\nkind = "sensitivity"\nname = "ranking"\n[base]\ncase = "base.toml"\n'
        f"[method]\n{method}\n" + "".join(f"[[inputs]]\n{entry}\n" for entry in inputs)
    )
    path = tmp_path / "study.toml"
    path.write_text(text)
    return load_case(path)


AMPLITUDE = (
    'key = "rails.amplitude"\ngroup = "track_unevenness"\ndist = "unif"\nbounds = [5e-4, 2e-3]'
)
INERT = 'key = "solver.monolithic_method"\ngroup = "global"\nvalues = ["exact", "exact"]'


def test_a_linear_source_carries_the_whole_variance(tmp_path):
    """Peak = c × amplitude: ST(track_unevenness) = 1 to round-off; the samples are the base
    case's variants (each peak equals its own run's)."""
    case = _case(tmp_path, [AMPLITUDE])
    assert case.evaluations == 8 and case.groups == ("track_unevenness",)
    ds = run_case(case)
    np.testing.assert_allclose(ds["ST"].values, 1.0, atol=1e-9)
    assert ds.attrs["evaluations"] == 8 and ds.attrs["case_kind"] == "sensitivity"
    ratio = ds["sample_peak"].values / ds["sample_input"].values[:, :1]
    np.testing.assert_allclose(ratio, np.broadcast_to(ratio[:1], ratio.shape), rtol=1e-9)
    x = float(ds["sample_input"].values[3, 0])
    one = run_case(case.base.with_values({"rails.amplitude": x}))
    np.testing.assert_allclose(
        ds["sample_peak"].values[3], np.abs(one["combined_acceleration"]).max("time").values, rtol=0
    )
    assert json.loads(ds.attrs["case_json"])["method"]["name"] == "pce"
    back = read_dataset(write_dataset(ds, tmp_path / "ranking.nc"))  # every variable labelled
    np.testing.assert_array_equal(back["ST"].values, ds["ST"].values)


def test_sobol_ranks_the_group_that_moves_the_peak_first(tmp_path):
    """A categorical input without effect (both categories the same) in ``global`` and the
    amplitude in ``track_unevenness``: Sobol puts track_unevenness first at every point and
    the inert group's total index is 0 (its swaps change nothing, exactly), in every bootstrap
    replicate too, so the ordering's probability is 1."""
    method = 'name = "sobol"\nsamples = 8\nbootstrap = 20'
    ds = run_case(_case(tmp_path, [AMPLITUDE, INERT], method))
    assert ds.attrs["evaluations"] == 8 * (2 + 2)
    assert np.all(ds["ranking"].sel(rank=1).values == "track_unevenness")
    np.testing.assert_allclose(ds["ST"].sel(group="global").values, 0.0, atol=1e-12)
    # every bootstrap replicate keeps ST(global) = 0 < ST(track): the ordering holds in all
    np.testing.assert_array_equal(ds["ranking_probability"].values, 1.0)
    np.testing.assert_array_equal(ds["first_probability"].sel(group="track_unevenness"), 1.0)
    assert "ST_replicates" not in ds


def test_the_case_is_checked_when_it_is_read(tmp_path):
    bad_group = AMPLITUDE.replace("track_unevenness", "weather")
    with pytest.raises(ConfigError, match=r"inputs\[0\]\.group = 'weather' is not accepted"):
        _case(tmp_path, [bad_group])
    bad_key = AMPLITUDE.replace("rails.amplitude", "rails.amplitud")
    with pytest.raises(ConfigError, match=r"inputs\[0\] \(rails\.amplitud = .*unknown key"):
        _case(tmp_path, [bad_key])
    too_big = AMPLITUDE.replace("2e-3", "5.0")  # beyond the sine amplitude's range
    with pytest.raises(ConfigError, match=r"rails\.amplitude = 5\.0 is out of range"):
        _case(tmp_path, [too_big])
    with pytest.raises(ConfigError, match=r"categorical inputs need method\.name = 'sobol'"):
        _case(tmp_path, [AMPLITUDE, INERT])
    with pytest.raises(ConfigError, match="a power of 2 for sobol"):
        _case(tmp_path, [AMPLITUDE], 'name = "sobol"\nsamples = 6')


def test_source_ranking_probabilities():
    """Two groups, three outputs, four replicates: the ordering's share and who ranks first."""
    st = np.array([[0.7, 0.2, 0.5], [0.3, 0.6, 0.4]])
    reps = np.array([st, st[::-1], st, st])  # one replicate swaps every ordering
    ranking, probability, first = source_ranking(st, ["a", "b"], reps)
    assert ranking.tolist() == [["a", "b"], ["b", "a"], ["a", "b"]]
    np.testing.assert_allclose(probability, 0.75)
    np.testing.assert_allclose(first, [[0.75, 0.25, 0.75], [0.25, 0.75, 0.25]])
    _, p, f = source_ranking(st, ["a", "b"])
    assert np.all(np.isnan(p)) and np.all(np.isnan(f))
