"""Time-step checks (rpvuq.vsi.launch_coupling.timestep): the frozen one-step map against one step
of the monolithic stepping, the spectral radius against the growth of a kicked launcher, the
refusal of an unstable step, the blow-up guard.
"""

import numpy as np
import pytest

from rpvuq.errors import ConfigError, RpvuqError
from rpvuq.vsi import launch_coupling as lc
from rpvuq.vsi.launch_coupling import timestep


@pytest.mark.parametrize(
    "kw",
    [
        {"stiffness": 2e7, "dashpot": 2e3, "n_modes": 16},
        {"method": "large_mass", "n_modes": 16},
    ],
)
def test_step_map_is_one_step_of_the_monolithic_stepping(bodies, launcher_modes, kw, frozen):
    """The frozen one-step map applied to a random state equals one step of the monolithic
    stepping (step_monolithic, springs and large mass) less the affine part (1e-12; measured
    2e-16)."""
    veh = lc.vehicle_modal(bodies[0], "running_only", **kw)
    prob = frozen(veh, launcher_modes, 1e-3)
    matrix = lc.step_map(prob, 1)
    m_v, m_l, n_w = veh.n_modes, launcher_modes.n_modes, veh.normal.size
    cut = np.cumsum([0, 2 * m_v, m_l, m_l, n_w, n_w])

    def step(x):
        parts = [x[cut[i] : cut[i + 1]].copy() for i in range(5)]
        e_prev = None if veh.large else x[cut[5] :].copy()
        state = lc.StepState(*parts, np.ones(n_w), e_prev)
        end = lc.step_monolithic(prob, state, 0, 1)["state"]
        out = [end.y_v, end.q_l, end.qd_l, end.f, end.e]
        return np.concatenate(out + ([] if veh.large else [end.e_prev]))

    x = np.random.default_rng(3).normal(size=matrix.shape[0])
    diff = step(x) - step(0.0 * x)
    assert np.max(np.abs(diff - matrix @ x)) < 1e-12 * np.max(np.abs(diff))


def test_unstable_time_step_is_refused_naming_the_step(bodies, problem, frozen, sine):
    """The spectral radius of the frozen map is the per-step growth of a kicked launcher (the
    review measured 1.18 / 1.38 / 1.04 at 10 / 8 / 5 ms on these bodies, k_c = 5e7, 20 launcher
    modes); the solvers refuse such a step with the largest stable one (4.4 ms), and a
    diverging result reported as converged is no longer possible."""
    veh = lc.vehicle_modal(bodies[0], "running_only", stiffness=5e7)
    lau = lc.launcher_modal(bodies[1], n_modes=20)
    radius = {dt: lc.spectral_radius(frozen(veh, lau, dt), samples=[1]) for dt in (1e-2, 5e-3)}
    assert radius[1e-2] == pytest.approx(1.178, abs=2e-3)
    assert radius[5e-3] == pytest.approx(1.040, abs=2e-3)
    # the growth of a kicked frozen launcher over 200 steps is that radius
    prob = frozen(veh, lau, 1e-2, 400)
    state = lc.initial_state(prob, rigid=False)
    state.qd_l = state.qd_l + 1e-3
    out = lc.step_monolithic(prob, state, 0, prob.nt - 1)
    d = np.abs(out["f"] - veh.static_load[:, None]).max(0)
    assert (d[-1] / d[200]) ** (1 / 200) == pytest.approx(radius[1e-2], rel=3e-3)  # 1.1769
    run = problem(veh, lau, sine(), dt=5e-3)
    for solve in (lc.solve_monolithic, lambda p: lc.solve_iterative(p, window=0.02)):
        with pytest.raises(ConfigError, match=r"problem\.dt = 0\.005 s.*unstable"):
            solve(run)
    stable = lc.stable_time_step(frozen(veh, lau, 1e-2), samples=[1])
    assert 4.2e-3 < stable < 4.6e-3
    assert lc.check_time_step(problem(veh, lau, sine(), dt=2e-3)) <= lc.STABLE_RADIUS


def test_blow_up_guard(launcher_modes, monkeypatch, vehicle, problem, sine):
    """A dynamic wheel load above 100 m g raises instead of being returned."""
    veh = vehicle()
    prob = problem(veh, launcher_modes, sine(amplitude=1e-3), dt=1e-3)
    monkeypatch.setattr(timestep, "BLOW_UP_WEIGHTS", 1e-3)
    with pytest.raises(RpvuqError, match="blew up"):
        lc.solve_monolithic(prob)


def test_monolithic_stepping_needs_a_launcher(vehicle, problem, sine):
    """A rigid launcher has no coupled step: step_monolithic refuses it naming the argument."""
    prob = problem(vehicle(), None, sine(), dt=1e-3)
    with pytest.raises(ConfigError, match=r"problem\.launcher = None"):
        lc.step_monolithic(prob, lc.initial_state(prob, rigid=True), 0, 2)


def test_stability_check_is_reused_for_other_rails_only(launcher_modes, vehicle, problem, sine):
    """A problem that differs only in its rails reuses the stable radius of the models (the
    frozen maps do not read the rails): it equals the radius computed afresh; another step
    recomputes it."""
    veh = vehicle("running_only")
    first = problem(veh, launcher_modes, sine(amplitude=1e-3), dt=1e-3)
    rho = lc.check_time_step(first)
    other = problem(veh, launcher_modes, sine(amplitude=2e-3, wavelength=0.9), dt=1e-3)
    assert lc.check_time_step(other) == rho
    assert timestep.spectral_radius(other) == pytest.approx(rho, rel=1e-12, abs=0)
    finer = problem(veh, launcher_modes, sine(amplitude=1e-3), dt=5e-4)
    assert lc.check_time_step(finer) == pytest.approx(timestep.spectral_radius(finer), rel=1e-12)
    assert lc.check_time_step(finer) != rho
