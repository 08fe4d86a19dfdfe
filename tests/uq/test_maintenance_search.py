"""The exact search for the fewest segments to maintain, against brute force.

References: every subset of at most ``max_segments`` evaluated (brute force) gives the smallest
key (fewest segments that meet, then the largest margin; else the closest to meeting); the
branch and bound must reach the same key, with fewer evaluations than there are subsets on a
case where the bound bites. A hand-made case where the greedy choice gets stuck (the segment
that lowers the peak most first, then no single segment helps) while two others meet.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rpvuq.errors import ConfigError
from rpvuq.uq.maintenance_search import (
    RTOL,
    brute_force_segments,
    greedy_segments,
    search_segments,
)


def _key(value, size):
    return (0, size, value) if value <= 1.0 else (1, value, size)


def _case(seed, draws=12, k=6, points=2, steps=24):
    """A random basis: segments act at overlapping times (some of opposite sign), gains in
    [0.7, 1.3], levels at 0.75 of the baseline's 90 % peak."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 1.0, steps)
    centres = rng.uniform(0, 1, k)
    shape = np.exp(-(((t[None] - centres[:, None]) / 0.15) ** 2))  # (k, T)
    basis = rng.normal(size=(k, points, 1)) * shape[:, None, :]
    fixed = 0.1 * rng.normal(size=(points, steps))
    gains = rng.uniform(0.7, 1.3, (draws, k))
    response = fixed[None] + np.einsum("dk,klt->dlt", gains, basis)
    base = np.quantile(np.abs(response).max(axis=-1), 0.9, axis=0)
    return response, basis, gains, 0.75 * base


@given(st.integers(0, 2**32 - 1), st.sampled_from([0.0, 0.3]), st.integers(1, 6))
@settings(max_examples=25, deadline=None)
def test_the_search_finds_the_brute_force_optimum(seed, factor, max_segments):
    response, basis, gains, levels = _case(seed)
    args = (response, basis, gains, levels, 0.9, factor, max_segments)
    found = search_segments(*args)
    best, value = brute_force_segments(*args)
    assert found.proven and found.complete_size == max_segments
    # sets whose f differ by less than RTOL are ties (either may be found first): equal keys
    # up to that
    assert _key(found.value, len(found.chosen)) == pytest.approx(_key(value, len(best)), rel=RTOL)
    assert found.meets == (value <= 1.0)


def test_the_bound_prunes_and_the_count_is_reported():
    """With many segments and a level that a few large ones decide, the search evaluates far
    fewer subsets than there are (2^12 here)."""
    response, basis, gains, levels = _case(3, k=12)
    found = search_segments(response, basis, gains, levels, 0.9, 0.0, 12)
    best, value = brute_force_segments(response, basis, gains, levels, 0.9, 0.0, 12)
    assert found.proven and _key(found.value, len(found.chosen)) == pytest.approx(
        _key(value, len(best)), rel=RTOL
    )
    assert found.pruned > 0
    assert found.evaluations < 2**12


def test_greedy_gets_stuck_where_two_other_segments_meet():
    """One point, two instants, gains 1, grinding to 0: segment X adds (3, 3), Y (4, 0), Z
    (0, 4); the peak is 7, the level 3.5. Greedy removes X first (peak 4, the most a single
    segment lowers it), then removing Y or Z leaves 4: no progress, not met. Removing Y and Z
    leaves (3, 3): met with two segments."""
    basis = np.array([[[3.0, 3.0]], [[4.0, 0.0]], [[0.0, 4.0]]])  # (K=3, L=1, T=2)
    response = basis.sum(axis=0)[None]  # one draw
    gains = np.ones((1, 3))
    args = (response, basis, gains, np.array([3.5]), 0.5, 0.0, 3)
    chosen, value, _ = greedy_segments(*args)
    assert chosen == (0,) and value == pytest.approx(4.0 / 3.5)
    found = search_segments(*args)
    assert sorted(found.chosen) == [1, 2] and found.meets and found.proven
    assert found.value == pytest.approx(3.0 / 3.5) and found.greedy == (0,)
    assert sorted(brute_force_segments(*args)[0]) == [1, 2]


def test_a_budget_stops_the_search_unproven():
    response, basis, gains, levels = _case(5, k=12)
    full = search_segments(response, basis, gains, levels, 0.9, 0.0, 12)
    found = search_segments(response, basis, gains, levels, 0.9, 0.0, 12, budget=20)
    assert full.proven and full.evaluations > found.evaluations + 20
    _, _, start = greedy_segments(response, basis, gains, levels, 0.9, 0.0, 12)
    start += 12  # the greedy choice and the 12 single segments come first
    assert not found.proven and found.evaluations == start + 20 + 1  # + the answer, from scratch
    assert found.complete_size < full.complete_size == 12
    assert _key(found.value, len(found.chosen)) >= _key(full.value, len(full.chosen))


def test_bad_arguments_are_refused():
    response, basis, gains, levels = _case(0)
    with pytest.raises(ConfigError, match=r"gains \(3, 6\)"):
        search_segments(response, basis, gains[:3], levels, 0.9, 0.3, 2)
    with pytest.raises(ConfigError, match="probability = 1"):
        search_segments(response, basis, gains, levels, 1.0, 0.3, 2)
    with pytest.raises(ConfigError, match="levels"):
        search_segments(response, basis, gains, -levels, 0.9, 0.3, 2)


def test_segments_that_change_nothing_are_never_chosen():
    """Rails no wheel runs on have a zero basis: the hand-made case with three such segments
    added gives the same answer, searched over the three that act; a round-off-sized change of
    f never counts as progress (the greedy choice stops where it stopped)."""
    basis = np.array([[[3.0, 3.0]], [[4.0, 0.0]], [[0.0, 4.0]]])
    padded = np.concatenate([basis, np.zeros((3, 1, 2))])
    response = basis.sum(axis=0)[None]
    args = (response, padded, np.ones((1, 6)), np.array([3.5]), 0.5, 0.0, 6)
    found = search_segments(*args)
    assert sorted(found.chosen) == [1, 2] and found.candidates == 3 and found.proven
    assert found.complete_size == 6 and found.greedy == (0,)
    assert greedy_segments(*args)[0] == (0,)
