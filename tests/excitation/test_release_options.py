"""The release's parameter groups: checks at construction, and the flat-keyword front.

The groups are checked when built (a ConfigError names the field and the accepted range);
:func:`release` with flat keywords must give bit for bit what :func:`simulate_release` gives
with the same values grouped (the same arithmetic: a pure re-packing), and
:meth:`BrakeContact.from_motion` must read the contact state off the motion at its exit time.
"""

import numpy as np
import pytest

from rpvuq.errors import ConfigError
from rpvuq.excitation.release import (
    BrakeContact,
    KelvinVoigtBrake,
    ReleaseBodies,
    ReleaseOptions,
    ReleaseRecord,
    release,
    simulate_release,
)
from rpvuq.excitation.thrust import ThrustCurve, ThrustProfile
from rpvuq.fe.dofs import UX
from rpvuq.fe.structure import Structure
from rpvuq.models.body import BodyModel


def chain(masses, springs, *, points, held=True):
    """Point masses along x on x springs (other dofs fixed); the last node held along x."""
    n = len(masses)
    s = Structure(np.column_stack([np.arange(n, dtype=float), np.zeros(n), np.zeros(n)]))
    s = s.with_point_masses(np.arange(n), masses)
    if n > 1:
        s = s.with_springs(np.arange(n - 1), np.arange(1, n), 0, springs)
    s = s.with_fixed_dofs([6 * i + d for i in range(n) for d in range(1, 6)])
    restraint = [6 * (n - 1)] if held else []
    return BodyModel("chain", s, points=points, restraint_dofs=restraint, damping_ratio=0.04)


def toy():
    rs = chain([30.0, 50.0, 120.0], [6.0e5, 2.0e6], points={"nose": 0, "tail": 1})
    fr = chain([30.0, 50.0], [6.0e5], points={"nose": 0, "tail": 1}, held=False)
    return rs, rs.modes(n_modes=2), fr, fr.modes(n_modes=2)


@pytest.mark.parametrize(
    "kind, field, bad, accepted",
    [
        (BrakeContact, "contact_velocity", 0.0, "> 0"),
        (BrakeContact, "contact_acceleration", float("inf"), "finite"),
        (BrakeContact, "thrust", "x", "finite number"),
        (BrakeContact, "mass", -1.0, "> 0"),
        (BrakeContact, "t_contact", float("nan"), "finite"),
        (ReleaseOptions, "formulation", "d'Alembert", "'free' or 'held'"),
        (ReleaseOptions, "t_star", -1e-3, ">= 0"),
        (ReleaseOptions, "release_duration", -1.0, ">= 0"),
        (ReleaseOptions, "lift_fraction", 1.5, "0 .. 1"),
        (ReleaseOptions, "damping_ratio", 1.0, r"\[0, 1\)"),
        (ReleaseOptions, "free_damping_ratio", "x", r"\[0, 1\)"),
        (ReleaseRecord, "dt", 0.0, "positive"),
        (ReleaseRecord, "duration", 0.0, "> 0"),
        (ReleaseRecord, "band_hz", 3e3, "1/\\(2 dt\\)"),
        (ReleaseRecord, "time_origin", float("nan"), "finite"),
        (KelvinVoigtBrake, "stiffness", 0.0, "> 0"),
        (KelvinVoigtBrake, "damping", -1.0, ">= 0"),
    ],
)
def test_groups_check_their_fields_at_construction(kind, field, bad, accepted):
    with pytest.raises(ConfigError, match=f"^{field}.*(expected|accepted).*{accepted}"):
        kind(**{field: bad})


def test_thrust_function_is_checked_at_the_contact_instant():
    with pytest.raises(ConfigError, match="accepted finite values"):
        BrakeContact(thrust=lambda t: np.full(np.shape(t), np.nan), t_contact=0.5)


def test_bodies_are_checked():
    rs, basis, fr, fbasis = toy()
    with pytest.raises(ConfigError, match="rpv_shuttle must be a BodyModel"):
        ReleaseBodies(None, basis, fr, fbasis)
    with pytest.raises(ConfigError, match="free_basis has 18 dofs"):
        ReleaseBodies(rs, basis, fr, basis)
    with pytest.raises(ConfigError, match="free_x_basis must be a ModalBasis"):
        ReleaseBodies(rs, basis, fr, fbasis, free_x_basis="modes")
    moved = Structure(np.column_stack([[1.0, 2.0], np.zeros(2), np.zeros(2)]))
    moved = moved.with_point_masses(np.arange(2), [30.0, 50.0]).with_springs([0], [1], 0, [6e5])
    moved = moved.with_fixed_dofs([6 * i + d for i in range(2) for d in range(1, 6)])
    moved = BodyModel("moved", moved, points=fr.points, damping_ratio=0.04)
    with pytest.raises(ConfigError, match="must be the first nodes"):
        ReleaseBodies(rs, basis, moved, fbasis)
    assert ReleaseBodies(rs, basis, fr, fbasis).n_rpv_dofs == 12


def test_flat_keywords_give_the_grouped_result_bit_for_bit():
    rs, basis, fr, fbasis = toy()
    curve = ThrustCurve([0.0, 0.5], [4e3, 1e3])
    common = dict(contact_velocity=40.0, contact_acceleration=50.0, t_contact=0.0123)
    kw = dict(dt=1e-4, duration=0.02, gravity=False, output_points=("nose", "tail"))
    kw.update(output_direction=UX, band_hz=None, release_duration=1e-3, time_origin=0.0)
    flat = release(rs, basis, fr, fbasis, thrust=curve, **common, **kw)
    grouped = simulate_release(
        ReleaseBodies(rs, basis, fr, fbasis),
        BrakeContact(thrust=curve, **common),
        options=ReleaseOptions(gravity=False, release_duration=1e-3),
        record=ReleaseRecord(
            dt=1e-4,
            duration=0.02,
            output_points=("nose", "tail"),
            output_direction=UX,
            band_hz=None,
            time_origin=0.0,
        ),
    )
    assert flat.t_star == grouped.t_star
    np.testing.assert_array_equal(flat.acceleration, grouped.acceleration)
    np.testing.assert_array_equal(flat.brake.stroke, grouped.brake.stroke)
    np.testing.assert_array_equal(flat.projection.q, grouped.projection.q)
    with pytest.raises(ConfigError, match=r"unknown keyword\(s\) \['contact_speed'\]"):
        release(rs, basis, fr, fbasis, contact_speed=40.0)
    with pytest.raises(ConfigError, match="options must be a ReleaseOptions"):
        simulate_release(ReleaseBodies(rs, basis, fr, fbasis), BrakeContact(), options={})


def test_contact_from_the_motion_at_its_exit():
    p = ThrustProfile.for_exit(40.0, 14.0)
    c = BrakeContact.from_motion(p)
    t = p.exit_time
    assert (c.t_contact, c.contact_velocity) == (t, float(p.velocity(t)))
    assert c.contact_acceleration == float(p.acceleration(t))
    tau = np.array([0.0, 0.01, 0.1])
    np.testing.assert_array_equal(c.thrust_of(tau), p.thrust_force(t + tau))
    assert c.contact_velocity == pytest.approx(40.0, rel=1e-10)
