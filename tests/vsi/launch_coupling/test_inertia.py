"""The quasi-static load transfer of the launch acceleration (rpvuq.vsi.launch_coupling:
``VehicleModal.inertia_trial``, ``launch_problem(..., inertia=True)``): the wheel loads' pitch
moment against the rigid-body moment balance, a time-varying acceleration, and the static and the
quasi-static paths against each other at a constant acceleration.
"""

import numpy as np
import pytest

from rpvuq.fe.assembly import assemble
from rpvuq.fe.dofs import DOFS_PER_NODE, RY, UX, UZ
from rpvuq.vsi import launch_coupling as lc

G = 9.80665


def _pitch_couple(body):
    """``m h`` [kg m]: the pitch couple per unit longitudinal acceleration of the d'Alembert
    load about the thrust point, ``r_θᵀ M r_x`` with ``r_θ`` the rigid rotation about y through
    it (ux = z − z_T, uz = −(x − x_T), ry = 1); for point masses ``m (z_G − z_T)``. Also the
    thrust point's (x, z)."""
    system = assemble(body.structure)
    nodes = body.structure.nodes
    thrust = nodes[int(body.restraint_dofs[0]) // DOFS_PER_NODE]
    r_x = np.zeros(system.n_dof)
    r_x[UX::DOFS_PER_NODE] = 1.0
    r_t = np.zeros(system.n_dof)
    r_t[UX::DOFS_PER_NODE] = nodes[:, 2] - thrust[2]
    r_t[UZ::DOFS_PER_NODE] = -(nodes[:, 0] - thrust[0])
    r_t[RY::DOFS_PER_NODE] = 1.0
    return float(r_t @ (system.mass @ r_x)), thrust


def _wheel_moment(body, veh, loads):
    """Σ_w (x_w − x_T) n_w f_w over the vertical (top/bottom) wheels, loads (n_w, ...)."""
    _, thrust = _pitch_couple(body)
    nodes = body.structure.nodes
    lever = np.array(
        [
            (nodes[body.wheel(w).node, 0] - thrust[0]) * n if "_side_" not in w else 0.0
            for w, n in zip(veh.wheels, veh.normal, strict=True)
        ]
    )
    return np.tensordot(lever, loads, axes=(0, 0))


@pytest.mark.parametrize("scenario", ["running_only", "all_wheels", "unilateral", "large_mass"])
def test_load_transfer_balances_the_pitch_couple(bodies, vehicle, large, scenario):
    """Per unit acceleration the wheel loads' pitch moment about the thrust point equals
    −m h (the d'Alembert couple, rear wheels gaining) and their vertical sum is zero, to the
    round-off of the sparse static solve (1e-7 of m h; measured 2e-9): the transfer is a full-FE
    static solve, no modal truncation enters (springs, and the wheels held for the large-mass
    contact)."""
    body = bodies[0]
    veh = large("running_only") if scenario == "large_mass" else vehicle(scenario)
    couple, _ = _pitch_couple(body)
    assert couple > 0.0  # the centre of gravity is above the thrust point
    moment = _wheel_moment(body, veh, veh.inertia_trial)
    assert abs(moment + couple) < 1e-7 * couple
    vertical = np.array(
        [0.0 if "_side_" in w else n for w, n in zip(veh.wheels, veh.normal, strict=True)]
    )
    assert abs(vertical @ veh.inertia_trial) < 1e-7 * couple
    rear = np.array(["_top_rear" in w for w in veh.wheels])
    front = np.array(["_top_front" in w for w in veh.wheels])
    assert np.all(veh.inertia_trial[rear] > 0.0) and np.all(veh.inertia_trial[front] < 0.0)


class _ThrustLike:
    """From rest, the acceleration rises smoothly to ``peak`` over ``rise`` [s], then holds."""

    def __init__(self, x0, peak=40.0, rise=0.1):
        self.x0, self.peak, self.rise = x0, peak, rise

    def acceleration(self, t):
        u = np.clip(np.asarray(t, float) / self.rise, 0.0, 1.0)
        return self.peak * u * u * (3.0 - 2.0 * u)

    def velocity(self, t):
        t = np.asarray(t, float)
        u = np.clip(t / self.rise, 0.0, 1.0)
        a, tau = self.peak, self.rise
        return a * tau * (u**3 - 0.5 * u**4) + a * np.maximum(t - tau, 0.0)

    def position(self, t):
        t = np.asarray(t, float)
        u = np.clip(t / self.rise, 0.0, 1.0)
        a, tau = self.peak, self.rise
        late = np.maximum(t - tau, 0.0)
        return (
            self.x0 + a * tau**2 * (u**4 / 4 - u**5 / 10) + 0.5 * a * tau * late + 0.5 * a * late**2
        )


def test_time_varying_acceleration_moves_load_quasi_statically(bodies, vehicle):
    """A thrust-like a(t) on smooth rigid rails: every wheel load is its static load plus the
    transfer f_a a(t) (to 1e-9 of m h a_max), and the pitch moment balance holds at every sample
    (1e-7, the static solve's round-off as above); without ``inertia`` nothing moves."""
    body = bodies[0]
    veh = vehicle("running_only")
    motion = _ThrustLike(-veh.wheel_x.min())
    prob = lc.launch_problem(veh, None, motion, None, time_step=1e-3, n_steps=300, inertia=True)
    res = lc.solve_iterative(prob)
    a = motion.acceleration(prob.time)
    expected = veh.static_load[:, None] + veh.inertia_trial[:, None] * a[None, :]
    couple, _ = _pitch_couple(body)
    scale = couple * motion.peak
    assert np.max(np.abs(res.wheel_load - expected)) < 1e-9 * scale
    moment = _wheel_moment(body, veh, res.wheel_load - veh.static_load[:, None])
    assert np.max(np.abs(moment + couple * a)) < 1e-7 * scale
    assert np.max(np.abs(res.acceleration)) == 0.0  # quasi-static: no accelerations
    still = lc.solve_iterative(
        lc.launch_problem(veh, None, motion, None, time_step=1e-3, n_steps=300)
    )
    assert np.max(np.abs(still.wheel_load - veh.static_load[:, None])) < 1e-9 * scale


def test_constant_acceleration_static_and_quasi_static_paths_agree(
    bodies, launcher_modes, problem, sine
):
    """At a constant acceleration, the transfer put into the static state (vehicle_modal's
    ``acceleration``) and the quasi-static transfer of the problem (``inertia=True``) are the same
    equations: wheel loads and accelerations agree to round-off (1e-9) on the flexible launcher,
    and the iteration agrees with the monolithic solve with the transfer on (1e-3 of the dynamic
    load at tolerance 1e-5)."""
    rails = sine(amplitude=5e-4, wavelength=2.0)
    plain = lc.vehicle_modal(bodies[0], "running_only", stiffness=2e7, n_modes=16)
    base = problem(plain, launcher_modes, rails, dt=1e-3)
    a = float(base.a[0])
    static = lc.vehicle_modal(bodies[0], "running_only", stiffness=2e7, n_modes=16, acceleration=a)
    by_static = lc.solve_monolithic(problem(static, launcher_modes, rails, dt=1e-3))
    quasi = lc.launch_problem(
        plain,
        launcher_modes,
        lc.constant_acceleration_motion(40.0, 16.0 - np.ptp(plain.wheel_x), -plain.wheel_x.min()),
        rails,
        time_step=1e-3,
        n_steps=base.nt - 1,
        inertia=True,
    )
    by_quasi = lc.solve_monolithic(quasi)
    scale = np.max(np.abs(by_static.wheel_load))
    assert np.max(np.abs(by_quasi.wheel_load - by_static.wheel_load)) < 1e-9 * scale
    acc = np.max(np.abs(by_static.acceleration))
    assert np.max(np.abs(by_quasi.acceleration - by_static.acceleration)) < 1e-9 * acc
    it = lc.solve_iterative(quasi, tolerance=1e-5)
    dyn = np.max(np.abs(by_quasi.wheel_load - quasi.static_load()))
    assert np.max(np.abs(it.wheel_load - by_quasi.wheel_load)) < 1e-3 * dyn
