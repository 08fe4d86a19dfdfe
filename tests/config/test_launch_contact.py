"""The up-stop keys of a launch case's [contact] table (rpvuq.config.launch): defaults, ranges named
with their key path, the clearance-or-preload rule, the method they belong to, the round trip,
and ``motion.inertia_load`` with both motion profiles.
"""

import pytest

from rpvuq.config import case_to_dict, parse_case
from rpvuq.constants import DEFAULT_UPSTOP_CLEARANCE
from rpvuq.errors import ConfigError


def _case(contact=None, motion=None):
    data = {"case": {"kind": "launch", "name": "t"}, "solver": {"time_step": 2.5e-4}}
    if contact is not None:
        data["contact"] = contact
    if motion is not None:
        data["motion"] = motion
    return parse_case(data)


def test_upstop_defaults():
    """A rigid up-stop with 0.5 mm clearance and the running wheels' stiffness; with a preload
    the clearance defaults to 0. The defaults are filled in at use, so that a variant changing
    the preload or the contact stiffness carries them along."""
    case = _case()
    assert case.contact.upstop() == (DEFAULT_UPSTOP_CLEARANCE, 0.0, 5e7)
    assert DEFAULT_UPSTOP_CLEARANCE == 5e-4
    c = _case({"stiffness": 2e7, "upstop_preload": 800.0, "upstop_stiffness": 1e6}).contact
    assert c.upstop() == (0.0, 800.0, 1e6)
    assert _case({"stiffness": 2e7}).contact.upstop() == (DEFAULT_UPSTOP_CLEARANCE, 0.0, 2e7)
    assert case.with_values({"contact.upstop_preload": 500.0}).contact.upstop() == (
        0.0,
        500.0,
        5e7,
    )
    assert case.with_values({"contact.stiffness": 1e8}).contact.upstop()[2] == 1e8


@pytest.mark.parametrize(
    ("contact", "message"),
    [
        ({"upstop_clearance": 0.02}, r"contact\.upstop_clearance.*0\.01"),
        ({"upstop_clearance": -1e-4}, r"contact\.upstop_clearance"),
        ({"upstop_preload": 2e5}, r"contact\.upstop_preload.*\[0, 100000\]"),
        ({"upstop_stiffness": 10.0}, r"contact\.upstop_stiffness.*1e\+10"),
        (
            {"upstop_clearance": 1e-4, "upstop_preload": 100.0},
            r"contact\.upstop_clearance = 0\.0001 with contact\.upstop_preload = 100",
        ),
        ({"method": "large_mass", "upstop_clearance": 1e-4}, r"contact\.upstop_clearance.*large"),
        ({"upstop_gap": 1e-4}, r"contact\.upstop_gap"),
    ],
)
def test_upstop_values_out_of_range_are_refused_by_key(contact, message):
    with pytest.raises(ConfigError, match=message):
        _case(contact)


def test_upstop_keys_round_trip_and_large_mass_has_none():
    case = _case({"scenario": "running_and_upstop", "upstop_clearance": 2e-4})
    assert parse_case(case_to_dict(case)) == case
    assert case_to_dict(case)["contact"]["upstop_clearance"] == 2e-4
    preloaded = _case({"upstop_preload": 500.0})
    assert parse_case(case_to_dict(preloaded)) == preloaded
    rigid = _case({"method": "large_mass"}).contact
    assert (rigid.upstop_clearance, rigid.upstop_preload, rigid.upstop_stiffness) == (
        None,
        None,
        None,
    )
    assert rigid.upstop() is None


def test_inertia_load_is_accepted_with_both_profiles():
    for profile in ("constant_acceleration", "thrust"):
        case = _case(motion={"profile": profile, "inertia_load": True})
        assert case.motion.inertia_load and parse_case(case_to_dict(case)) == case
