"""The maintenance-study sections on the synthetic Dataset of conftest (one segment dominant).

The Dataset says it is synthetic and the page says so; the dominant segment comes first in every
output's ranking; the what-if change, the recommendation (not meeting the requirement, with the
cost of the search) and the margins 20 log10(allowable / predicted upper bound) are the
Dataset's numbers (to the four significant digits shown: relative 5e-4). On a Dataset of the
study itself (its analysis on a made-up segment basis: no launch) the what-if table shows the
interval of the mean beside the spread over the gains, and the recommendation says whether the
exact search proved it.
"""

import math

import numpy as np
import pytest

from rpvuq.config import load_case
from rpvuq.report import build_report
from rpvuq.report.maintenance import TOP_SEGMENTS
from rpvuq.uq.maintenance import SegmentBasis, analyse_maintenance


def _page(report, parse):
    return parse(report("maintenance_ds"))


def test_the_page_says_the_data_is_synthetic(report, parse):
    assert "Synthetic data: the numbers in this report are made up" in _page(
        report, parse
    ).section_text("summary")


def test_the_dominant_segment_ranks_first_for_every_output(maintenance_ds, dominant, report, parse):
    rows = _page(report, parse).sections["segments"]["rows"]
    assert rows[0] == ["output", "rank", "rail", "segment", "span [m]", "ST", "bounds"]
    outputs = maintenance_ds.sizes["location"] * maintenance_ds.sizes["statistic"]
    assert len(rows) == 1 + outputs * TOP_SEGMENTS
    firsts = [r for r in rows[1:] if r[1] == "1"]
    assert len(firsts) == outputs
    for row in firsts:
        assert (row[2], int(row[3])) == dominant and row[4] == "7–8"
        assert float(row[5]) == 0.6 and row[6] == "[0.48, 0.72]"


def test_whatif_change_is_after_over_before(maintenance_ds, report, parse):
    rows = _page(report, parse).sections["what-if"]["rows"]
    table = [r for r in rows if len(r) == 7 and r[0] != "maintenance"]
    assert len(table) == maintenance_ds["whatif_mean"].size
    for option, point, _, ci_before, _, ci_after, change in table:
        assert ci_before == ci_after == "–"  # the synthetic Dataset has no interval of the mean
        location, statistic = point.split(", ")
        sel = {"location": location, "statistic": statistic}
        before = float(maintenance_ds["baseline_mean"].sel(sel))
        after = float(maintenance_ds["whatif_mean"].sel(maintenance=option, **sel))
        assert abs(float(change) - 100 * (after - before) / before) <= 0.05 + 1e-9


def test_recommendation_states_the_verdict_and_the_cost(report, parse):
    page = _page(report, parse)
    text = page.section_text("recommendation")
    assert "Maintain 2 segments; this is the best achievable" in text
    assert "The search took 4096 launches." in text
    assert page.sections["recommendation"]["rows"][1:3] == [
        ["port_top", "6", "6–7"],
        ["port_top", "7", "7–8"],
    ]


def test_margins_are_the_level_over_the_upper_bound_in_db(maintenance_ds, report, parse):
    rows = _page(report, parse).sections["margins"]["rows"]
    assert rows[0][0] == "location" and len(rows) == 1 + maintenance_ds.sizes["location"]
    for location, level_g, now, after in rows[1:]:
        level = float(maintenance_ds["allowable_acceleration"].sel(location=location))
        high = maintenance_ds["baseline_high"].sel(location=location, statistic="peak")
        rec = maintenance_ds["recommended_high"].sel(location=location, statistic="peak")
        assert math.isclose(float(level_g), level / 9.80665, rel_tol=5e-4)
        assert math.isclose(float(now), 20 * np.log10(level / float(high)), rel_tol=5e-4)
        assert math.isclose(float(after), 20 * np.log10(level / float(rec)), rel_tol=5e-4)


def test_exceedance_states_the_requirement(report, parse):
    text = _page(report, parse).section_text("exceedance")
    assert "probability 0.95 (exceedance at most 0.05)" in text


_BASE = (
    '[case]\nkind = "launch"\nname = "toy"\n[rails]\nkind = "sine"\n[solver]\ntime_step = 5e-4\n'
)
_CASE = (
    '[case]\nkind = "maintenance"\nname = "study"\n[base]\ncase = "base.toml"\n'
    '[segments]\nlength = 4.0\nrails = ["port_top"]\nvariation = 0.3\n'
    '[method]\nsamples = 32\nbootstrap = 100\ndraws = 512\ninterval = "bca"\n'
    '[[whatif]]\nname = "grind 1"\nsegments = ["port_top:1"]\ngain = 0.2\n'
    "[qualification]\nlevels = { nose = 1.2 }\n"
)


@pytest.fixture(scope="module")
def study_ds(tmp_path_factory):
    """The study's own Dataset on a made-up basis of 4 segments (bursts at their own times)."""
    folder = tmp_path_factory.mktemp("study")
    (folder / "base.toml").write_text(_BASE)
    (folder / "m.toml").write_text(_CASE)
    case = load_case(folder / "m.toml")
    t = np.linspace(0.0, 1.0, 200)
    bursts = np.exp(-(((t[None] - (np.arange(4)[:, None] + 0.5) / 4) / 0.1) ** 2))
    basis = np.array([1.0, 2.0, 0.5, 0.8])[:, None, None] * bursts[:, None, :]
    fixed = 0.05 * np.ones((1, t.size))
    segments = [("port_top", k) for k in range(4)]
    return analyse_maintenance(case, SegmentBasis(segments, fixed, basis, ["nose"]), launches=6)


def test_the_whatif_table_shows_the_interval_of_the_mean(study_ds, parse):
    page = parse(build_report(study_ds, dpi=40))
    rows = page.sections["what-if"]["rows"]
    assert "after: CI of the mean [g]" in [r[5] for r in rows if len(r) == 7]
    row = next(r for r in rows if r[:2] == ["grind 1", "nose, peak"])
    sel = {"maintenance": "grind 1", "location": "nose", "statistic": "peak"}
    low, high = (float(study_ds[f"whatif_mean_{s}"].sel(sel)) / 9.80665 for s in ("low", "high"))
    shown = [float(v) for v in row[5].strip("[]").split(", ")]
    assert shown == pytest.approx([low, high], rel=5e-4)
    text = page.section_text("what-if")
    assert "CI: the 95 % confidence interval of the mean (BCa bootstrap, 100 replicates" in text


def test_the_recommendation_says_the_search_proved_it(study_ds, parse):
    text = parse(build_report(study_ds, dpi=40)).section_text("recommendation")
    subsets = study_ds.attrs["recommendation_subsets"]
    assert f"Exact search: proven (no smaller set meets it; {subsets} subsets evaluated" in text
    assert "The search took 6 launches." in text


def test_an_unproven_recommendation_says_how_far_the_search_went(study_ds, parse):
    ds = study_ds.assign_attrs(
        recommendation_proven=0,
        recommendation_meets_requirement=0,
        recommendation_budget=100,
        recommendation_complete_size=2,
    )
    text = parse(build_report(ds, dpi=40)).section_text("recommendation")
    assert "is the best found within the search budget; it does not meet the requirement" in text
    assert (
        "Exact search stopped at its budget of 100 subsets: the best set found, not proven" in text
    )
    assert "Every set of up to 2 segments was searched: none of them does better." in text
