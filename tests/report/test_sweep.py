"""The report of a sweep: its runs side by side, and the envelope with what gave it.

The Dataset is synthetic (seeded random peaks on two swept dimensions, the envelope from
:func:`rpvuq.study.sweep.envelope`); the tables must show its numbers in g to the report's four
significant digits.
"""

import numpy as np
import xarray as xr

from rpvuq.constants import GRAVITY, SENSORS, SOURCES
from rpvuq.report import build_report
from rpvuq.study.sweep import envelope


def _sweep_dataset() -> xr.Dataset:
    rng = np.random.default_rng(7)
    shape = (3, 2, len(SOURCES), len(SENSORS))
    peak = xr.DataArray(
        rng.uniform(0.1, 50.0, shape),
        dims=("exit_velocity", "scenario", "source", "location"),
        coords={
            "exit_velocity": [30.0, 36.0, 40.0],
            "scenario": ["running_only", "all_wheels"],
            "source": list(SOURCES),
            "location": list(SENSORS),
        },
        attrs={"units": "m/s^2", "long_name": "peak z acceleration"},
    )
    ds = xr.Dataset({"peak_acceleration": peak})
    ds["exit_velocity"].attrs["case_key"] = "motion.exit_velocity"
    ds["scenario"].attrs["case_key"] = "contact.scenario"
    ds = ds.merge(envelope(ds, "scenario"))
    return ds.assign_attrs(case_name="synthetic_sweep", case_kind="sweep", synthetic=1)


def test_sweep_report_shows_the_runs_and_the_envelope(parse):
    ds = _sweep_dataset()
    page = parse(build_report(ds, dpi=40))
    assert {"sweep", "envelope-scenario"} <= set(page.sections)
    assert page.sections["sweep"]["images"] == 1  # exit velocity is numeric; scenario is not
    rows = page.sections["sweep"]["rows"]
    assert rows[0] == ["case key", "dimension", "values"]
    assert rows[1] == ["motion.exit_velocity", "exit_velocity", "30.0, 36.0, 40.0"]
    runs = rows[rows.index(["exit_velocity", "scenario", "location", *SOURCES]) :]
    body = {(r[0], r[1], r[2]): r[3:] for r in runs[1:] if len(r) == 3 + len(SOURCES)}
    assert len(body) == 3 * 2 * len(SENSORS)
    for (velocity, scenario, location), cells in body.items():
        expected = ds["peak_acceleration"].sel(
            exit_velocity=float(velocity), scenario=scenario, location=location
        )
        got = np.array(cells, dtype=float)
        np.testing.assert_allclose(got, expected.sel(source=list(SOURCES)) / GRAVITY, rtol=5e-4)
    rows = page.sections["envelope-scenario"]["rows"]
    for velocity, location, source, worst, which in rows[1:]:
        cell = ds["peak_acceleration"].sel(exit_velocity=float(velocity), location=location)
        column = cell.sel(source=source)
        assert which == str(column["scenario"].values[int(np.argmax(column.values))])
        np.testing.assert_allclose(float(worst), float(column.max()) / GRAVITY, rtol=5e-4)
