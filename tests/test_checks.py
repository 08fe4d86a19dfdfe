"""Tests of rpvuq.checks: the shared argument rules and their one message style.

References: the three message forms of the module docstring, written out; the accepted sets by
construction (bounds open or closed, 0 beside a range).
"""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from rpvuq.checks import Real, real
from rpvuq.errors import ConfigError


def test_the_messages_name_the_argument_the_value_and_the_range():
    with pytest.raises(ConfigError) as info:
        real("damping", -1.0, lo=0.0, unit="N s/m")
    assert str(info.value) == "damping = -1.0 is out of range: expected a number >= 0 [N s/m]"
    with pytest.raises(ConfigError) as info:
        real("mass", "heavy", lo=0.0, lo_open=True)
    assert str(info.value) == "mass = 'heavy': expected a number > 0, got a string"
    with pytest.raises(ConfigError) as info:
        real("ratio", 1.0, lo=0.0, hi=1.0, hi_open=True)
    assert str(info.value) == "ratio = 1.0 is out of range: expected a number in [0, 1)"


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, 10**400, True])
def test_non_finite_huge_and_boolean_values_are_refused(bad):
    with pytest.raises(ConfigError, match=r"^x = "):
        real("x", bad)


def test_numpy_scalars_and_zero_d_arrays_count_as_their_value():
    assert real("x", np.float32(0.5), lo=0.0) == 0.5
    assert real("x", np.array(2.5), lo=0.0) == 2.5
    assert real("x", np.int64(3)) == 3.0
    with pytest.raises(ConfigError, match="got a ndarray"):
        real("x", np.array([1.0, 2.0]))


def test_or_zero_accepts_zero_beside_the_range_and_nothing_between():
    rule = Real(0.1, 1e6, unit="kg/m³", or_zero=True)
    assert rule.check(0, "rho") == 0.0 and rule.check(0.1, "rho") == 0.1
    with pytest.raises(ConfigError) as info:
        rule.check(1e-300, "rho")
    assert str(info.value) == (
        "rho = 1e-300 is out of range: expected 0 or a number in [0.1, 1e+06] [kg/m³]"
    )


@given(
    lo=st.floats(-1e6, 1e6),
    width=st.floats(0.0, 1e6),
    value=st.floats(allow_nan=False, allow_infinity=False),
    lo_open=st.booleans(),
)
def test_a_value_is_accepted_exactly_when_it_lies_in_the_range(lo, width, value, lo_open):
    hi = lo + width
    inside = (value > lo if lo_open else value >= lo) and value <= hi
    try:
        assert real("x", value, lo=lo, hi=hi, lo_open=lo_open) == value
        accepted = True
    except ConfigError:
        accepted = False
    assert accepted == inside
