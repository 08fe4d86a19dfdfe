"""The release of a thrust-driven launch whose rockets burn out before the brake (issue 12).

The scaled thrust curve reaches a low exit velocity only by a longer run: the rockets burn out,
friction and drag decelerate the shuttle, the arms' force on the RPV falls to zero before brake
contact and the RPV separates then (rpvuq.excitation.release_early). On the toy bodies
(tests/study/toys.py) this happens below about 36 m/s (at 36 m/s contact is 6 ms before burn-out);
on the bundled models below about 38 m/s.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from rpvuq.cli import main
from rpvuq.config import parse_case
from rpvuq.excitation.thrust_curve import G
from rpvuq.fe.assembly import assemble
from rpvuq.io import read_dataset
from rpvuq.study import launch
from rpvuq.study.launch import prepare_launch

from .test_launch_sources import _data, _toml
from .toys import toy_model

pytestmark = pytest.mark.filterwarnings("ignore:free_basis reaches:UserWarning")


@pytest.fixture(autouse=True)
def toy_models(monkeypatch):
    monkeypatch.setattr(launch, "load_model", toy_model)


def _case_data(velocity=None):
    """The release alone (the others off, smooth rails), thrust-driven at ``velocity``."""
    off = ("track_unevenness", "launcher_feedback", "initial_transient", "engine")
    data = _data({name: False for name in (*off, "rocket_exhaust")})
    data["rails"] = {"kind": "smooth"}
    if velocity is not None:
        data["motion"] = {"profile": "thrust", "exit_velocity": velocity}
    return data


def test_low_exit_velocity_thrust_driven_launch_runs_from_the_command_line(tmp_path):
    """`rpvuq run CASE --set motion.profile="thrust" --set motion.exit_velocity=30` exits 0, with
    the release before brake contact (after the thrust's tail-off began, before burn-out)."""
    path = tmp_path / "toy.toml"
    path.write_text(_toml(_case_data()))
    out = tmp_path / "toy.nc"
    argv = ["run", str(path), "--set", 'motion.profile="thrust"', "--set"]
    assert main([*argv, "motion.exit_velocity=30", "-o", str(out), "--quiet"]) == 0
    a = read_dataset(out).attrs
    assert a["release_kind"] == "before_brake"
    assert a["first_motion"] < a["release"] < a["burn_end"] < a["brake_contact"]
    assert a["release_contact_arm_force"] < 0.0


@pytest.mark.parametrize("velocity, kind", [(40.0, "at_brake"), (30.0, "before_brake")])
def test_the_release_kind_follows_the_arm_force_at_contact(velocity, kind):
    """Above the exit velocity at which the rockets outlast the run the release is on the brake
    (after contact), below it before, where the run's acceleration crosses zero in the thrust's
    tail-off (N ≈ m_rpv a), with no arm force left; the release history is zero before it."""
    setup = prepare_launch(parse_case(_case_data(velocity)))
    ds = setup.run()
    a = ds.attrs
    assert a["release_kind"] == kind
    assert (a["release"] > a["brake_contact"]) == (kind == "at_brake")
    assert (a["release_contact_arm_force"] > 0.0) == (kind == "at_brake")
    if kind == "at_brake":
        return
    p = setup.thrust_profile
    end = p.thrust.end_time
    # N = Γ_rpvᵀΓ_x a + Γ_rpvᵀΓ_z g (the thrust acts at the held thrust point): exactly m_rpv a
    # for a complete mode set; the toy's 15 held modes leave Γ_rpvᵀΓ_z g = -29 N of x force
    # under gravity (mass fraction 0.9992), which moves the zero 0.6 ms before that of a
    mass = assemble(setup.vehicle_body.structure).mass
    n_rpv = 6 * setup.free_body.structure.n_nodes
    r_x, r_z = np.zeros(mass.shape[0]), np.zeros(mass.shape[0])
    r_x[0::6], r_z[2::6] = 1.0, 1.0
    r_rpv = np.where(np.arange(r_x.size) < n_rpv, r_x, 0.0)
    phi = setup.transient_basis.shapes
    g_rpv, g_x, g_z = (phi.T @ (mass @ r) for r in (r_rpv, r_x, r_z))
    t_zero = brentq(
        lambda t: g_rpv @ g_x * float(p.acceleration(t)) + g_rpv @ g_z * G,
        end - 0.02,
        end,
        xtol=1e-14,
    )
    assert a["release"] == pytest.approx(t_zero, abs=1e-12)
    # the root of N: no arm force left at the separation (Brent's 1e-14 s times N' ~ 1e6 N/s)
    assert abs(a["release_arm_force"]) < 1e-6 * abs(a["release_contact_arm_force"])
    rel = ds["acceleration"].sel(source="release").values
    t = ds["time"].values
    assert np.all(rel[:, t < a["release"]] == 0.0)
    assert np.abs(rel[:, t >= a["release"]]).max() > 0.0
    assert np.all(np.isfinite(ds["combined_acceleration"].values))
    np.testing.assert_array_equal(ds["combined_acceleration"].values, rel)


def test_an_early_release_out_of_reach_is_refused_in_case_words(monkeypatch):
    """A kernel refusal of the early release (here: re-contact) comes back naming the case keys
    motion.profile and motion.exit_velocity and what they accept."""
    from rpvuq.errors import ConfigError
    from rpvuq.study import launch_sources

    def refuse(*args, **kwargs):
        raise ConfigError("the shuttle would catch the RPV again (re-contact is not modelled)")

    monkeypatch.setattr(launch_sources, "early_release", refuse)
    with pytest.raises(ConfigError) as info:
        prepare_launch(parse_case(_case_data(30.0)))
    message = str(info.value)
    assert "motion.profile = 'thrust'" in message and "motion.exit_velocity = 30 m/s" in message
    assert "re-contact" in message and "'constant_acceleration' takes any exit velocity" in message
