"""The compiled shape-row products of rpvuq.vsi.launch_coupling.shape_rows against einsum (the
numpy path) and against the definition, one sample at a time."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rpvuq.vsi.launch_coupling.shape_rows import deflection_terms, modal_wheel_force

EPS = np.finfo(float).eps


@settings(max_examples=20, deadline=None)
@given(
    n_w=st.integers(1, 12),
    m=st.integers(1, 30),
    width=st.integers(1, 40),
    offset=st.integers(0, 10),
    seed=st.integers(0, 2**31 - 1),
)
def test_compiled_products_match_einsum_and_the_definition(n_w, m, width, offset, seed):
    rng = np.random.default_rng(seed)
    nt = offset + width + 3
    psi, psi_x, psi_xx = (rng.standard_normal((n_w, nt, m)) for _ in range(3))
    q, qd, qdd = (rng.standard_normal((m, width)) for _ in range(3))
    load = rng.standard_normal((n_w, width))
    fast = deflection_terms(psi, psi_x, psi_xx, offset, q, qd, qdd)
    slow = deflection_terms(psi, psi_x, psi_xx, offset, q, qd, qdd, backend="numpy")
    # each entry a sum of m products of standard normals: round-off ~ m eps sum |products|
    bound = 4.0 * m * EPS * (np.abs(psi).max() * np.abs(q).max() * m + 1.0)
    assert fast.shape == (6, n_w, width)
    assert np.max(np.abs(fast - slow)) <= bound
    t = width - 1  # the definition at one sample: Y_xt = Ψ_x(t) q̇(t), Y_tt = Ψ(t) q̈(t)
    j = offset + t
    np.testing.assert_allclose(fast[3][:, t], psi_x[:, j] @ qd[:, t], rtol=0, atol=bound)
    np.testing.assert_allclose(fast[5][:, t], psi[:, j] @ qdd[:, t], rtol=0, atol=bound)
    force = modal_wheel_force(psi, offset, load)
    ref = modal_wheel_force(psi, offset, load, backend="numpy")
    assert force.shape == (m, width)
    bound_f = 4.0 * n_w * EPS * (np.abs(psi).max() * np.abs(load).max() * n_w + 1.0)
    assert np.max(np.abs(force - ref)) <= bound_f
    np.testing.assert_allclose(force[:, 0], -psi[:, offset].T @ load[:, 0], rtol=0, atol=bound_f)


def test_feedback_refuses_a_slice_of_another_width(vehicle, launcher_modes, problem):
    from rpvuq.errors import ConfigError

    prob = problem(vehicle(), launcher_modes, None, dt=2e-3)
    q = np.zeros((launcher_modes.n_modes, 5))
    with pytest.raises(ConfigError, match="samples"):
        prob.feedback(q, q, q, samples=slice(0, 6))
