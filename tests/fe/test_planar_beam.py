"""Tests of rpvuq.fe.planar_beam: the dense planar beam against the 3D frame model and the
Euler–Bernoulli frequencies.

References: the reduced matrices of :func:`rpvuq.models.beams.beam_model` on their uz, ry dofs
(the same element blocks, so equal to round-off of the assembly sums), the modal analysis of
that model (:func:`rpvuq.fe.modal.modal_analysis_of`, shift-invert with Rayleigh–Ritz
refinement), and the analytic frequencies (consistent mass: upper bounds converging as h⁴).
"""

import numpy as np
import pytest

from rpvuq.errors import ConfigError
from rpvuq.fe.dofs import DOFS_PER_NODE, UZ
from rpvuq.fe.modal import modal_analysis_of
from rpvuq.fe.planar_beam import PLANAR_SUPPORTS, planar_beam, planar_beam_modes
from rpvuq.models.beams import beam_model, euler_bernoulli_frequencies_hz

BEAM = (25.0, 2.0e10, 1.0e4)  # length [m], EI [N m²], m [kg/m]


def planar_index(model):
    """Planar dof (2 node + 0 for uz, + 1 for ry) of each independent dof of the frame model."""
    t = model.system.transform.toarray()
    glob = [int(np.flatnonzero(t[:, j])[0]) for j in range(t.shape[1])]
    return [2 * (g // DOFS_PER_NODE) + (0 if g % DOFS_PER_NODE == UZ else 1) for g in glob]


@pytest.mark.parametrize("supports", list(PLANAR_SUPPORTS))
def test_matrices_equal_the_frame_model(supports):
    """K and M on the free dofs equal the frame model's reduced matrices to 1e-14 of their
    largest entry (the same element blocks summed at the nodes)."""
    beam = planar_beam(*BEAM, supports, 8)
    model = beam_model(*BEAM, supports, 8)
    k3, m3, _ = model.system.reduced()
    order = [list(beam.free).index(p) for p in planar_index(model)]
    for planar, frame in ((beam.stiffness, k3), (beam.mass, m3)):
        mine = planar[np.ix_(order, order)]
        frame = frame.toarray()
        assert np.max(np.abs(mine - frame)) <= 1e-14 * np.max(np.abs(frame))


@pytest.mark.parametrize("supports", ["simply_supported", "clamped", "cantilever"])
def test_modes_equal_the_frame_model(supports):
    """Frequencies within 1e-10 relative of the frame model's modal analysis, the mid-span
    rows equal up to each mode's sign, and the shapes M-orthonormal to 1e-11."""
    beam = planar_beam(*BEAM, supports, 40)
    omega, shapes = planar_beam_modes(beam, 10)
    model = beam_model(*BEAM, supports, 40)
    basis = modal_analysis_of(model.system, n_modes=10)
    assert np.max(np.abs(omega / basis.omega - 1.0)) <= 1e-10
    mid = shapes[beam.midspan_dof]
    assert np.allclose(np.abs(mid), np.abs(basis.shapes[model.midspan_dof]), atol=1e-12)
    free = shapes[beam.free]
    assert np.max(np.abs(free.T @ beam.mass @ free - np.eye(10))) <= 1e-11


def test_frequencies_converge_to_euler_bernoulli_from_above():
    """Consistent mass gives upper bounds; the error of the first three simply supported
    frequencies falls by 2⁴ = 16 per halving of h (measured ratio within [12, 20])."""
    exact = 2.0 * np.pi * euler_bernoulli_frequencies_hz("simply_supported", 3, *BEAM)
    errors = []
    for elements in (8, 16, 32):
        omega, _ = planar_beam_modes(planar_beam(*BEAM, "simply_supported", elements), 3)
        assert np.all(omega >= exact)
        errors.append(omega / exact - 1.0)
    ratio = np.array(errors[0]) / np.array(errors[1])
    assert np.all((ratio > 12.0) & (ratio < 20.0))


def test_free_beam_has_two_rigid_body_modes():
    """Free–free: heave and pitch come out at exactly 0; the first elastic frequency matches
    the frame model to 1e-10."""
    omega, _ = planar_beam_modes(planar_beam(*BEAM, "free", 20), 4)
    assert np.all(omega[:2] == 0.0) and np.all(omega[2:] > 0.0)
    basis = modal_analysis_of(beam_model(*BEAM, "free", 20).system, n_modes=4)
    assert abs(omega[2] / basis.omega[2] - 1.0) <= 1e-10


@pytest.mark.parametrize(
    "args, match",
    [
        ((0.0, 1.0, 1.0, "free", 4), "length"),
        ((1.0, -1.0, 1.0, "free", 4), "flexural_rigidity"),
        ((1.0, 1.0, np.inf, "free", 4), "mass_per_length"),
        ((1.0, 1.0, 1.0, "pinned", 4), "supports"),
        ((1.0, 1.0, 1.0, "free", 5), "elements"),
    ],
)
def test_bad_arguments_raise_config_error(args, match):
    with pytest.raises(ConfigError, match=match):
        planar_beam(*args)


def test_bad_mode_count_raises_config_error():
    beam = planar_beam(*BEAM, "simply_supported", 4)  # 8 free dofs
    for n in (0, 9, 2.0, True):
        with pytest.raises(ConfigError, match="n_modes"):
            planar_beam_modes(beam, n)
