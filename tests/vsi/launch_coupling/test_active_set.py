"""The compiled window of the per-step contact solve (rpvuq.vsi.launch_coupling.active_set)
against the pure-numpy step-by-step solve of rpvuq.vsi.launch_coupling.stepping: compression-only
wheels that lift off and land again, up-stops with a clearance, and the dense (non-diagonal
damping) vehicle step."""

import numpy as np
import pytest

from rpvuq.errors import ConfigError
from rpvuq.vsi import launch_coupling as lc
from rpvuq.vsi.launch_coupling.active_set import compiled_available
from rpvuq.vsi.scenarios import upstop_law

pytestmark = pytest.mark.skipif(not compiled_available(), reason="numba is not installed")

EPS = np.finfo(float).eps


def _both(prob, j0, j1, rail, state):
    return [lc.step_vehicle(prob, state, j0, j1, rail, backend=b) for b in ("numba", "numpy")]


def _check_agree(prob, compiled, numpy_out):
    """Wheel loads, weights and modal states to round-off scaled by their magnitudes (each step
    sums 2m + n_w products; the error may grow linearly over the steps), contact states equal."""
    veh = prob.vehicle
    f1, e1, act1, q1, qd1, end1 = compiled
    f0, e0, act0, q0, qd0, end0 = numpy_out
    steps = f0.shape[1]
    terms = 2 * veh.n_modes + veh.normal.size
    for new, ref in ((f1, f0), (e1, e0), (q1, q0), (qd1, qd0)):
        tol = 10.0 * steps * terms * EPS * np.max(np.abs(ref))
        assert np.max(np.abs(new - ref)) <= tol
    np.testing.assert_array_equal(act1, act0)
    np.testing.assert_array_equal(end1.alpha, end0.alpha)
    np.testing.assert_allclose(end1.e_prev, end0.e_prev, rtol=0, atol=1e-9 * np.abs(e0).max())


@pytest.mark.parametrize("case", ["unilateral", "upstop_clearance", "dashpots"])
def test_compiled_window_matches_numpy_steps(case, bodies, launcher_modes, vehicle, problem, sine):
    if case == "unilateral":
        veh = vehicle("unilateral")
    elif case == "upstop_clearance":
        veh = lc.vehicle_modal(
            bodies[0],
            "running_and_upstop",
            stiffness=2e7,
            n_modes=16,
            upstop=upstop_law(clearance=2e-4),
        )
    else:  # contact dashpots: non-diagonal damping, the dense vehicle step
        veh = vehicle("all_wheels", dashpot=2e3)
    prob = problem(veh, launcher_modes, sine(amplitude=3e-3, wavelength=2.5), dt=1e-3)
    j1 = prob.nt - 1
    rail = prob.rail_window(0, j1)[:3]
    start = lc.initial_state(prob, rigid=True)
    compiled, numpy_out = _both(prob, 0, j1, rail, start)
    _check_agree(prob, compiled, numpy_out)
    act = compiled[2]
    if case != "dashpots":  # the contact state does switch: the active set is exercised
        only = veh.compression_only
        assert (~act[only]).any() and act[only].any()
    # a window from the middle, from the state the whole pass had there, and a second call on
    # the same problem (the inverses per contact state kept from the first): the same numbers
    j0, j2 = j1 // 3, j1 // 3 + 40
    f, e, act, q, qd, _ = compiled
    mid = lc.StepState(
        np.concatenate([q[:, j0], qd[:, j0]]),
        start.q_l,
        start.qd_l,
        f[:, j0].copy(),
        e[:, j0].copy(),
        act[:, j0].astype(float),
        e[:, j0 - 1].copy(),
    )
    window = tuple(x[:, j0 : j2 + 1] for x in rail)
    again, numpy_window = _both(prob, j0, j2, window, mid)
    _check_agree(prob, again, numpy_window)
    scale = np.max(np.abs(f))
    assert np.max(np.abs(again[0] - f[:, j0 : j2 + 1])) <= 1e3 * EPS * scale


def test_backend_is_checked(vehicle, problem, launcher_modes):
    veh = vehicle("unilateral")
    prob = problem(veh, launcher_modes, None, dt=1e-3)
    rail = prob.rail_window(0, 4)[:3]
    with pytest.raises(ConfigError, match="backend"):
        lc.step_vehicle(prob, lc.initial_state(prob, rigid=True), 0, 4, rail, backend="gpu")
