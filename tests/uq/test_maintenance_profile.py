"""Replacing rail segments by a given profile: the rails, the case keys and the what-if.

References: on a replaced segment the segmented rail is the given profile itself away from the
joining ramps and the old one outside them, with R̃' and R̃'' the derivatives of R̃ (central
differences, error ~ h² R'''': 1e-4 of the peak); the profile's part enters linearly (half the
profile weight gives half its contribution); without gain uncertainty a replacement what-if
predicted from the basis equals a launch run on the edited rails (round-off, 1e-9 of the peak);
a profile that misses a rail or the segment's span, or comes with a gain, is refused.
"""

import numpy as np
import pytest

from rpvuq.config import load_case
from rpvuq.constants import RAILS
from rpvuq.errors import ConfigError
from rpvuq.excitation.rail_profiles import load_rail_set
from rpvuq.excitation.rail_segments import SegmentedRails
from rpvuq.study import launch, run_case
from rpvuq.study.launch import launch_rails, prepare_launch
from tests.study.toys import MAINTENANCE_BASE, toy_model

pytestmark = pytest.mark.filterwarnings("ignore:free_basis reaches:UserWarning")

BASE = MAINTENANCE_BASE


class Sine:
    """R = A sin(k x + φ) on every rail: closed-form derivatives."""

    def __init__(self, amplitude, wavelength, phase=0.0):
        self.a, self.k, self.phase = amplitude, 2 * np.pi / wavelength, phase

    def evaluate(self, rail, x):
        arg = self.k * np.asarray(x, float) + self.phase + RAILS.index(rail)
        a, k = self.a, self.k
        return a * np.sin(arg), a * k * np.cos(arg), -a * k * k * np.sin(arg)


X = np.linspace(-1.0, 17.0, 7201)


def test_a_replaced_segment_runs_on_the_profile_joined_smoothly():
    old, new = Sine(1e-3, 1.3), Sine(2e-4, 0.7, 0.4)
    gains, weights = np.ones(16), np.zeros(16)
    gains[4], weights[4] = 0.0, 1.0  # segment [4, 5] m replaced
    rails = SegmentedRails(
        old,
        {"port_top": gains},
        segment_length=1.0,
        profile=new,
        profile_gains={"port_top": weights},
    )
    r, dr, ddr = rails.evaluate("port_top", X)
    inside = (X > 4.06) & (X < 4.94)
    outside = (X < 3.94) | (X > 5.06)
    np.testing.assert_allclose(r[inside], new.evaluate("port_top", X[inside])[0], atol=1e-18)
    np.testing.assert_allclose(r[outside], old.evaluate("port_top", X[outside])[0], atol=1e-18)
    # derivatives: central differences converge to R̃', R̃'' at second order (error ratio 4 as
    # the step halves; > 3 asserted where the error is above round-off, away from the ramps'
    # ends, where the quintic step is C² but not C³)
    pts = np.linspace(3.8, 5.2, 57)
    ends = np.array([3.95, 4.05, 4.95, 5.05])
    smooth = np.min(np.abs(pts[:, None] - ends[None]), axis=1) > 4e-3
    exact = rails.evaluate("port_top", pts)
    errors = []
    for h in (2e-3, 1e-3):
        plus, mid, minus = (rails.evaluate("port_top", pts + d)[0] for d in (h, 0.0, -h))
        errors.append(
            (
                np.abs((plus - minus) / (2 * h) - exact[1]),
                np.abs((plus - 2 * mid + minus) / h**2 - exact[2]),
            )
        )
    for k, scale in enumerate((np.abs(dr).max(), np.abs(ddr).max())):
        coarse, fine = errors[0][k], errors[1][k]
        big = (coarse > 1e-9 * scale) & smooth
        assert big.sum() > 10 and np.all(fine[big] < coarse[big] / 3), k
        assert fine[smooth].max() < 1e-3 * scale, k
    np.testing.assert_array_equal(
        rails.evaluate("port_side", X)[0], old.evaluate("port_side", X)[0]
    )  # a rail without gains or profile is untouched


def test_the_profile_enters_linearly():
    old, new = Sine(1e-3, 1.3), Sine(2e-4, 0.7, 0.4)
    gains = {"port_top": np.ones(16)}

    def rails(weight):
        w = np.zeros(16)
        w[[2, 3, 9]] = weight
        return SegmentedRails(
            old, gains, segment_length=1.0, profile=new, profile_gains={"port_top": w}
        ).evaluate("port_top", X)

    base, half, full = rails(0.0), rails(0.5), rails(1.0)
    for b, m, f in zip(base, half, full, strict=True):
        scale = np.abs(f).max()
        np.testing.assert_allclose(m - b, 0.5 * (f - b), rtol=0, atol=1e-14 * scale)


def test_a_profile_needs_its_weights():
    with pytest.raises(ConfigError, match="profile_gains: needed with a profile"):
        SegmentedRails(Sine(1e-3, 1.3), {}, segment_length=1.0, profile=Sine(1e-4, 1.0))
    with pytest.raises(ConfigError, match="every rail needs the same number of segments"):
        SegmentedRails(
            Sine(1e-3, 1.3),
            {"port_top": np.ones(16)},
            segment_length=1.0,
            profile=Sine(1e-4, 1.0),
            profile_gains={"port_top": np.ones(8)},
        )


def _write_rails(path, rails=RAILS, x=None, defect=True):
    """Rail CSV: a small ripple per rail, with a 2 mm defect on port_top at 5.5 m."""
    x = np.linspace(-0.5, 16.5, 1701) if x is None else x
    cols = {}
    for i, rail in enumerate(rails):
        z = 1e-4 * np.sin(2 * np.pi * x / 1.7 + i)
        if rail == "port_top" and defect:
            z = z + 2e-3 * np.exp(-(((x - 5.5) / 0.15) ** 2))
        cols[rail] = z
    header = "x [m]," + ",".join(f"{r} [m]" for r in rails)
    rows = [",".join([f"{x[j]:.4f}"] + [f"{cols[r][j]:.9f}" for r in rails]) for j in range(x.size)]
    path.write_text(header + "\n" + "\n".join(rows) + "\n")


def _case(tmp_path, whatif):
    _write_rails(tmp_path / "rails.csv")
    (tmp_path / "base.toml").write_text(BASE)
    text = (
        '[case]\nkind = "maintenance"\nname = "replace"\n[base]\ncase = "base.toml"\n'
        '[segments]\nlength = 2.0\nrails = ["port_top", "starboard_top"]\nvariation = 0.0\n'
        "[method]\nsamples = 64\nbootstrap = 50\ndraws = 256\n" + whatif
    )
    path = tmp_path / "maintenance.toml"
    path.write_text(text)
    return load_case(path)


@pytest.fixture
def toy_models(monkeypatch):
    monkeypatch.setattr(launch, "load_model", toy_model)


def test_a_replacement_is_the_launch_on_the_edited_rails(tmp_path, toy_models):
    """A new rail over 2-6 m of port_top (a 0.3 mm ripple, no defect) instead of the measured
    one: the what-if's peak and RMS equal those of a launch on those rails (1e-9 of the peak),
    and removing the defect lowers every point's peak."""
    x = np.linspace(1.5, 6.5, 501)
    _write_rails(tmp_path / "new.csv", rails=("port_top",), x=x, defect=False)
    whatif = '[[whatif]]\nname = "new rail"\nsegments = ["port_top:1", "port_top:2"]\n'
    case = _case(tmp_path, whatif + 'profile = "new.csv"\n')
    ds = run_case(case)
    assert ds.attrs["launches"] == 2 * 8 + 2 + 1  # + one for the replacement
    setup = prepare_launch(case.base)
    gains = {"port_top": np.ones(8), "starboard_top": np.ones(8)}
    weights = {"port_top": np.zeros(8)}
    gains["port_top"][[1, 2]] = 0.0
    weights["port_top"][[1, 2]] = 1.0
    rails = SegmentedRails(
        launch_rails(case.base),
        gains,
        segment_length=2.0,
        profile=load_rail_set(tmp_path / "new.csv"),
        profile_gains=weights,
    )
    off = {name: 0.0 for name in setup.sources if name != "track_unevenness"}
    direct = setup.run(rails=rails, levels=off)
    a = np.nan_to_num(direct["acceleration"].sel(source="track_unevenness").values)
    peak, rms = np.abs(a).max(axis=-1), np.sqrt(np.mean(a * a, axis=-1))
    after = ds["whatif_mean"].sel(maintenance="new rail")
    np.testing.assert_allclose(after.sel(statistic="peak"), peak, rtol=0, atol=1e-9 * peak.max())
    np.testing.assert_allclose(after.sel(statistic="rms"), rms, rtol=0, atol=1e-9 * peak.max())
    assert np.all(peak < ds["baseline_mean"].sel(statistic="peak").values)
    assert "replace port_top:1, port_top:2 by the profile of new.csv" in str(
        ds["maintenance_description"].values[0]
    )


def test_bad_profiles_are_refused(tmp_path):
    _write_rails(tmp_path / "short.csv", rails=("port_top",), x=np.linspace(2.0, 3.0, 101))
    _write_rails(tmp_path / "other.csv", rails=("port_side",))
    head = '[[whatif]]\nname = "x"\nsegments = ["port_top:1"]\n'
    with pytest.raises(ConfigError, match=r"rail 'port_top' is sampled over \[2, 3\] m; segment "):
        _case(tmp_path, head + 'profile = "short.csv"\n')
    with pytest.raises(ConfigError, match="has no column for rail 'port_top'"):
        _case(tmp_path, head + 'profile = "other.csv"\n')
    with pytest.raises(ConfigError, match="gain and profile both given"):
        _case(tmp_path, head + 'profile = "other.csv"\ngain = 0.2\n')
    with pytest.raises(ConfigError, match=r"whatif\[0\]\.profile = '.*/\.\./x\.csv': lies outside"):
        _case(tmp_path, head + 'profile = "../x.csv"\n')
    with pytest.raises(ConfigError, match=r"whatif\[0\]\.profile = 'none\.csv': file not found"):
        _case(tmp_path, head + 'profile = "none.csv"\n')
