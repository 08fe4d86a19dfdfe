"""Contact-scenario study of the reference launch (40 m/s) and of the 36 m/s launch.

The source study could not tell which wheels carry load and took the peak response as the
maximum over several contact scenarios. This script runs reference.toml and exit_36.toml over
running_only, running_and_upstop, all_wheels and unilateral, prints the peak |z acceleration| per
sensor, source and scenario with the envelope (max over scenarios), and writes the table to
experiments/launch/scenario_study.txt.

    python experiments/launch/scenario_study.py
"""

from pathlib import Path

from rpvuq.config import load_case
from rpvuq.study.launch_scenarios import run_scenario_study

HERE = Path(__file__).resolve().parent
SCENARIOS = ("running_only", "running_and_upstop", "all_wheels", "unilateral")


def main():
    lines = []
    for name in ("reference.toml", "exit_36.toml"):
        case = load_case(HERE / name)
        study = run_scenario_study(case, SCENARIOS)
        locs = list(study["location"].values)
        c = case.contact
        contact = (
            f"large-mass contact, mass ratio {c.mass_ratio or 'default'}"
            if c.stiffness is None
            else f"k_c = {c.stiffness:g} N/m"
        )
        lines.append(f"\n{case.name}: exit velocity {case.motion.exit_velocity:g} m/s, {contact}")
        lines.append(f"{'scenario':20s} {'source':18s} " + " ".join(f"{loc:>16s}" for loc in locs))
        for sc in study["scenario"].values:
            for src in study["source"].values:
                peaks = study["peak_acceleration"].sel(scenario=sc, source=src).values
                lines.append(f"{sc:20s} {src:18s} " + " ".join(f"{p:16.3f}" for p in peaks))
        for src in study["source"].values:
            env = study["envelope"].sel(source=src).values
            lines.append(f"{'envelope':20s} {src:18s} " + " ".join(f"{p:16.3f}" for p in env))
        amp = study["max_amplification"].values
        lines.append(
            "max wheel-load amplification: "
            + ", ".join(
                f"{sc} {a:.2f}" for sc, a in zip(study["scenario"].values, amp, strict=True)
            )
        )
        lines.append(
            "coupling iterations (max per window): "
            + ", ".join(
                f"{sc} {int(i)}"
                for sc, i in zip(study["scenario"].values, study["iterations"].values, strict=True)
            )
        )
        print("\n".join(lines[-(len(study["scenario"]) * 2 + 6) :]), flush=True)
    (HERE / "scenario_study.txt").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
