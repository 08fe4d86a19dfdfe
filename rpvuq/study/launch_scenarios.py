"""One launch case over several contact scenarios, with the envelope of the peaks.

The source study handled unknown wheel contact by running every scenario and keeping the worst;
:func:`run_scenario_study` does that for one case in Python and adds what a scenario comparison
wants beside the peaks (the largest wheel load and its amplification, the coupling
iterations). The ``sweep`` case kind does the same from a file, for any key
(:mod:`rpvuq.study.sweep`, whose envelope equals this one bit for bit).
"""

import numpy as np
import xarray as xr

from rpvuq.study.launch import require_launch_case, run_launch
from rpvuq.study.launch_dataset import variable

__all__ = ["run_scenario_study"]


def run_scenario_study(
    case, scenarios=("running_only", "running_and_upstop", "all_wheels", "unilateral")
):
    """Run a case over contact scenarios; peak accelerations per scenario and their envelope.

    Parameters
    ----------
    case : rpvuq.config.LaunchCase
    scenarios : sequence of (str or sequence of str)
        Contact scenarios (names or wheel lists).

    Returns
    -------
    xarray.Dataset
        ``peak_acceleration(scenario, source, location)``, ``peak_acceleration_total(scenario,
        location)``, ``envelope(source, location)`` and ``envelope_total(location)`` (max over
        scenarios) [m/s²], ``envelope_scenario(source, location)`` (the scenario that gave it),
        ``peak_wheel_load(scenario)`` [N] and ``max_amplification(scenario)``
        (largest wheel-load amplification over time and the wheels whose static compression is at
        least 10 % of the largest), ``iterations(scenario)``.
    """
    require_launch_case(case)
    names, peaks, totals, loads, amps, iters = [], [], [], [], [], []
    for sc in scenarios:
        ds = run_launch(case, scenario=sc)
        names.append(sc if isinstance(sc, str) else "custom:" + ",".join(sc))
        peaks.append(ds["peak_acceleration"].values)
        totals.append(np.abs(ds["combined_acceleration"].values).max(-1))
        loads.append(float(ds["wheel_load"].max()))
        static = ds["static_wheel_load"].values
        main = static >= 0.1 * static.max()  # wheels in compression that carry the weight
        amps.append(float(np.nanmax(ds["wheel_load_amplification"].values[main])))
        iters.append(int(ds.attrs["iterations"]))
        sources, locations = ds["source"].values, ds["location"].values
    peaks, totals = np.array(peaks), np.array(totals)
    return xr.Dataset(
        {
            "peak_acceleration": variable(
                ("scenario", "source", "location"), peaks, "m/s^2", "peak |z acceleration|"
            ),
            "peak_acceleration_total": variable(
                ("scenario", "location"), totals, "m/s^2", "peak |z acceleration|, all sources"
            ),
            "envelope": variable(
                ("source", "location"), peaks.max(0), "m/s^2", "max over scenarios of the peak"
            ),
            "envelope_total": variable(
                ("location",), totals.max(0), "m/s^2", "max over scenarios of the total peak"
            ),
            "envelope_scenario": variable(
                ("source", "location"),
                np.array(names)[peaks.argmax(0)],
                "1",
                "contact scenario that gave the envelope",
            ),
            "peak_wheel_load": variable(("scenario",), loads, "N", "largest wheel load"),
            "max_amplification": variable(
                ("scenario",),
                amps,
                "1",
                "largest dynamic over static wheel load (weight-carrying wheels)",
            ),
            "iterations": variable(
                ("scenario",), iters, "1", "coupling iterations (max per window)"
            ),
        },
        coords={
            "scenario": ("scenario", np.array(names), {"long_name": "contact scenario"}),
            "source": ("source", sources, {"long_name": "source of excitation"}),
            "location": ("location", locations, {"long_name": "sensor point"}),
        },
        attrs={"case_name": case.name, "case_kind": case.kind},
    )
