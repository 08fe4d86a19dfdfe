"""The figures of README.md from a maintenance result file, and the summary lines of
maintenance.txt that ``rpvuq run`` does not print.

    rpvuq run maintenance -o maintenance.nc
    python experiments/maintenance/figures.py maintenance.nc

prints the search's cost and each point's peak and exceedance before and after, and writes,
beside this script:

- ``segment_importance.png``: the total-effect index ST of each segment's unevenness for the
  peak acceleration, one panel per rail along the launcher, one bar per sensor point, error
  bars the bootstrap bounds;
- ``whatif.png``: per point with a qualification level, the peak before, after each what-if
  and after the recommendation: bar = mean over the gains, thin error bar = 5 % to 95 % over
  the gains, thick black bar = the confidence interval of the mean, dashed line = the level,
  number above = P(peak > level).
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from rpvuq.io import read_dataset

HERE = Path(__file__).resolve().parent


def segment_importance(ds, path: Path) -> None:
    st = ds["segment_ST"].sel(statistic="peak").transpose("rail", "segment", "location")
    low = ds["segment_ST_low"].sel(statistic="peak").transpose(*st.dims).values
    high = ds["segment_ST_high"].sel(statistic="peak").transpose(*st.dims).values
    start, end = ds["segment_start"].values, ds["segment_end"].values
    centre, span = 0.5 * (start + end), end - start
    locations = [str(v) for v in ds["location"].values]
    rails = [str(v) for v in ds["rail"].values]
    width = 0.8 * span / len(locations)
    fig, axes = plt.subplots(len(rails), 1, figsize=(9, 1.5 * len(rails) + 0.8), sharex=True)
    for r, (ax, rail) in enumerate(zip(np.atleast_1d(axes), rails, strict=True)):
        for j, location in enumerate(locations):
            value = st.values[r, :, j]
            err = np.clip(np.vstack([value - low[r, :, j], high[r, :, j] - value]), 0, None)
            offset = (j - (len(locations) - 1) / 2) * width
            ax.bar(centre + offset, value, width, yerr=err, label=location, color=f"C{j}")
        if np.nanmax(np.abs(st.values[r])) < 1e-6:
            ax.text(
                0.5,
                0.5,
                "no wheel runs on this rail in the base launch: every ST is 0",
                transform=ax.transAxes,
                ha="center",
                va="center",
                fontsize=8,
                color="0.4",
            )
        ax.set_ylabel(rail.replace("_", "\n"), rotation=0, ha="right", va="center", fontsize=8)
        ax.set_ylim(0, 1.05)
        ax.set_yticks([0, 0.5, 1])
        for edge in start[1:]:
            ax.axvline(edge, color="0.85", lw=0.6, zorder=0)
    axes[0].legend(ncol=len(locations), fontsize=7, loc="lower left", bbox_to_anchor=(0, 1.02))
    axes[-1].set_xlabel(f"position along the launcher [m] (segments of {span[0]:g} m)")
    axes[-1].set_xlim(start[0], end[-1])
    fig.suptitle("ST of the peak |z acceleration| per rail segment (error bars: 95 % bounds)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _series(ds):
    """(label, prefix, selection) of the baseline, each what-if and the recommendation."""
    out = [("now", "baseline", {})]
    out += [(str(m), "whatif", {"maintenance": m}) for m in ds["maintenance"].values]
    chosen = ", ".join(
        f"{r}:{int(k)}"
        for r, k in zip(
            ds["recommended_rail"].values, ds["recommended_segment"].values, strict=True
        )
    )
    out.append((f"recommended ({chosen})", "recommended", {}))
    return out


def _exceedance(ds, prefix, sel, location) -> float:
    name = {
        "baseline": "exceedance_baseline",
        "whatif": "exceedance_whatif",
        "recommended": "recommended_exceedance",
    }[prefix]
    return float(ds[name].sel(location=location, **sel))


def whatif(ds, path: Path) -> None:
    level = ds["allowable_acceleration"]
    points = [str(p) for p, v in zip(ds["location"].values, level.values, strict=True) if v == v]
    series = _series(ds)
    fig, axes = plt.subplots(1, len(points), figsize=(3.2 * len(points) + 0.6, 4.2), sharey=False)
    for ax, point in zip(np.atleast_1d(axes), points, strict=True):
        for i, (label, prefix, sel) in enumerate(series):
            where = {"location": point, "statistic": "peak", **sel}
            mean = float(ds[f"{prefix}_mean"].sel(where))
            lo, hi = (float(ds[f"{prefix}_{s}"].sel(where)) for s in ("low", "high"))
            ax.bar(i, mean, 0.7, color=f"C{i}", label=label)
            ax.errorbar(i, mean, [[mean - lo], [hi - mean]], color="0.3", lw=0.8, capsize=3)
            if f"{prefix}_mean_low" in ds:
                c_lo, c_hi = (float(ds[f"{prefix}_mean_{s}"].sel(where)) for s in ("low", "high"))
                ax.plot([i, i], [c_lo, c_hi], color="k", lw=4, solid_capstyle="butt")
            p = _exceedance(ds, prefix, sel, point)
            ax.text(i, hi, f"{p:.2f}", ha="center", va="bottom", fontsize=7)
        ax.axhline(float(level.sel(location=point)), color="C3", ls="--", lw=1)
        ax.set_xticks(range(len(series)), [str(i) for i in range(len(series))])
        ax.set_title(point, fontsize=9)
        ax.set_ylabel("peak |z acceleration| [m/s²]")
    handles, labels = np.atleast_1d(axes)[0].get_legend_handles_labels()
    names = [f"{i}: {text}" for i, text in enumerate(labels)]
    fig.legend(handles, names, loc="lower left", ncol=1, fontsize=7, frameon=False)
    fig.suptitle("Peak before and after maintenance (numbers: P(peak > level), dashed: level)")
    fig.tight_layout(rect=(0, 0.04 * len(series) + 0.02, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def summary(ds) -> list[str]:
    """Lines: the search, then per point with a level and per option the peak's mean, its
    confidence interval and 5-95 % spread, and P(peak > level)."""
    a = ds.attrs
    proof = "proven minimal" if a.get("recommendation_proven") else "best within the budget"
    lines = [
        f"search: {proof}; {a['recommendation_subsets']} subsets evaluated "
        f"({a['recommendation_pruned']} branches pruned) over {a['recommendation_candidates']} "
        f"candidate segments, sizes up to {a['recommendation_complete_size']} complete, "
        f"budget {a['recommendation_budget']}; f = {a['recommendation_value']:.3f}; "
        f"greedy choice: {a['recommendation_greedy']}"
    ]
    level = ds["allowable_acceleration"]
    for point in [
        str(p) for p, v in zip(ds["location"].values, level.values, strict=True) if v == v
    ]:
        lines.append(f"{point}: level {float(level.sel(location=point)):.2f} m/s^2 (peak)")
        for label, prefix, sel in _series(ds):
            where = {"location": point, "statistic": "peak", **sel}
            v = {s: float(ds[f"{prefix}_{s}"].sel(where)) for s in _STATS}
            p = _exceedance(ds, prefix, sel, point)
            lines.append(
                f"  {label}: mean {v['mean']:.2f} [CI {v['mean_low']:.2f}, {v['mean_high']:.2f}]"
                f" 5-95 % {v['low']:.2f}-{v['high']:.2f} m/s^2; P(exceed) {p:.3f}"
            )
    return lines


_STATS = ("mean", "mean_low", "mean_high", "low", "high")


def main(argv=None) -> None:
    args = sys.argv[1:] if argv is None else argv
    ds = read_dataset(args[0] if args else "maintenance.nc")
    print("\n".join(summary(ds)))
    segment_importance(ds, HERE / "segment_importance.png")
    whatif(ds, HERE / "whatif.png")


if __name__ == "__main__":
    main()
