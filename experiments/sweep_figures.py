"""The two sweeps of the source study: exit velocity and contact scenario.

Runs ``experiments/exit_velocity.toml`` (the six-source launch at 30, 36, 40 and 44 m/s) and
``experiments/contact_scenarios.toml`` (the same launch over the four contact scenarios, with
their envelope) through the command line, writes what it prints to ``exit_velocity.txt`` and
``contact_scenarios.txt`` beside the cases, and draws

- ``exit_velocity.png``: the peak z acceleration of each source against the exit velocity at
  the six sensor points (is a slower launch gentler?), and
- ``contact_scenarios.png``: the peak per source and scenario at the six sensor points, the
  envelope marked.

Run from the repository root: ``python experiments/sweep_figures.py`` (about 4 minutes on one
core); ``--plot-only`` redraws from the ``.nc`` files of an earlier run (kept in
``experiments/sweeps/``, not checked in).
"""

import argparse
import contextlib
import io
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from rpvuq.cli import main as rpvuq
from rpvuq.constants import GRAVITY

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "sweeps"


def run(name: str) -> Path:
    """Run the bundled sweep case ``name``; its text beside the case, its Dataset in sweeps/."""
    RESULTS.mkdir(exist_ok=True)
    output = RESULTS / f"{name}.nc"
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        status = rpvuq(["run", str(HERE / f"{name}.toml"), "-o", str(output), "--overwrite", "-q"])
    if status:
        raise SystemExit(f"rpvuq run {name} failed with exit status {status}")
    printed = text.getvalue().replace(str(output), f"{name}.nc")
    (HERE / f"{name}.txt").write_text(printed)
    print(printed, end="")
    return output


def plot_exit_velocity(path: Path) -> None:
    with xr.open_dataset(path) as ds:
        peak = ds["peak_acceleration"].load() / GRAVITY
    velocity = peak["exit_velocity"].values
    fig, axes = plt.subplots(2, 3, figsize=(11, 6), sharex=True, constrained_layout=True)
    for ax, location in zip(axes.flat, peak["location"].values, strict=True):
        for source in peak["source"].values:
            values = peak.sel(location=location, source=source).values
            ax.plot(velocity, values, marker="o", label=str(source))
        ax.set_title(str(location))
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("exit velocity [m/s]")
    for ax in axes[:, 0]:
        ax.set_ylabel("peak |z acceleration| [g]")
    axes.flat[0].legend(fontsize=7)
    fig.suptitle("Peak z acceleration per source against the exit velocity")
    fig.savefig(HERE / "exit_velocity.png", dpi=110)
    plt.close(fig)


def plot_contact_scenarios(path: Path) -> None:
    with xr.open_dataset(path) as ds:
        peak = ds["peak_acceleration"].load() / GRAVITY
        worst = ds["peak_acceleration_envelope"].load() / GRAVITY
    scenarios = list(peak["scenario"].values)
    sources = list(peak["source"].values)
    width = 0.8 / len(scenarios)
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5), sharex=True, constrained_layout=True)
    x = np.arange(len(sources))
    for ax, location in zip(axes.flat, peak["location"].values, strict=True):
        for k, scenario in enumerate(scenarios):
            values = peak.sel(location=location, scenario=scenario).sel(source=sources).values
            ax.bar(x + (k - (len(scenarios) - 1) / 2) * width, values, width, label=scenario)
        envelope = worst.sel(location=location).sel(source=sources).values
        ax.scatter(x, envelope, marker="_", s=400, color="black", label="envelope", zorder=3)
        ax.set_title(str(location))
        ax.set_yscale("log")
        ax.set_xticks(x, sources, rotation=35, ha="right", fontsize=7)
        ax.grid(True, axis="y", which="both", alpha=0.3)
    for ax in axes[:, 0]:
        ax.set_ylabel("peak |z acceleration| [g]")
    axes.flat[0].legend(fontsize=7)
    fig.suptitle("Peak z acceleration per source and contact scenario (black line: the envelope)")
    fig.savefig(HERE / "contact_scenarios.png", dpi=110)
    plt.close(fig)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot-only", action="store_true", help="redraw from sweeps/*.nc")
    args = parser.parse_args(argv)
    exit_velocity = RESULTS / "exit_velocity.nc" if args.plot_only else run("exit_velocity")
    scenarios = RESULTS / "contact_scenarios.nc" if args.plot_only else run("contact_scenarios")
    plot_exit_velocity(exit_velocity)
    plot_contact_scenarios(scenarios)


if __name__ == "__main__":
    main()
