"""Sections of a rail-maintenance study's Dataset (issue 15), by the variables it holds.

The maintenance study (:mod:`rpvuq.uq.maintenance`) writes the variables below; each section is
drawn when its first-named variable is there, and every other variable is optional. Dimensions:
``rail`` (the six rails of :data:`rpvuq.constants.RAILS`), ``segment`` (0, 1, ... along the
launcher), ``location`` (the equipment points), ``statistic`` (``"peak"``, ``"rms"``),
``maintenance`` (one what-if option per label), ``recommended`` (the recommended segments).
Any further dimension of a variable becomes another panel or table row.

Segment map — ``segment_ST(rail, segment, location, statistic)`` [1]: grouped total-effect index
of each rail segment's unevenness; ``segment_ST_low``, ``segment_ST_high`` [1] its bounds;
coordinates ``segment_start(segment)``, ``segment_end(segment)`` [m] along the launcher. Drawn
as a map rail × position per (location, statistic), and the :data:`TOP_SEGMENTS` most important
segments per output in a table.

What-if — ``whatif_mean(maintenance, location, statistic)`` [m/s²]: the expected peak/RMS
acceleration after the maintenance option; ``whatif_low``, ``whatif_high`` its bounds (the 5 %
and 95 % quantiles over the uncertain gains); ``whatif_mean_low``, ``whatif_mean_high`` the
confidence interval of the mean (attrs ``confidence``, ``interval``, ``bootstrap``);
``baseline_*`` (location, statistic) the same before; coordinate
``maintenance_description(maintenance)`` (free text, e.g. "grind port_top 3–5 by 0.5").

Exceedance — ``exceedance_baseline(location, ...)`` and ``exceedance_whatif(maintenance,
location, ...)`` [1]: the probability of exceeding ``allowable_acceleration(location, ...)``
[m/s²] (the qualification level of the case) before and after; attr ``required_probability``:
the probability with which each point must stay below its level.

Recommendation — ``recommended_rail(recommended)`` (str) and ``recommended_segment(recommended)``
(int): the segments to maintain; ``recommended_exceedance(location, ...)`` [1] and
``recommended_mean``/``_low``/``_high(location, statistic)`` [m/s²] after it; attrs
``recommendation_meets_requirement`` (1: every point below its level with the required
probability; 0: the best achievable), ``recommendation_launches`` (launches the search took),
optionally ``recommendation_proven`` (1: the exact search ran to its end, the set is minimal;
0: the best found within ``recommendation_budget``), ``recommendation_subsets`` (subsets
evaluated), ``recommendation_complete_size`` (every set up to that size was searched),
``recommendation_greedy`` (the greedy choice, text).

Qualification margins — ``allowable_acceleration(location, ...)`` [m/s²] against the upper bound
(else the mean) of the baseline and of the recommendation: margin = 20 log10(allowable /
predicted) [dB], positive when the prediction stays below the level. A level without a
``statistic`` dimension is a peak level (compared with ``statistic = "peak"``).
"""

import itertools

import numpy as np
import xarray as xr

from rpvuq.report.figures import embed, new_figure
from rpvuq.report.markup import element, join, number, table
from rpvuq.report.page import Section
from rpvuq.report.values import display, has, labels, variables_table

__all__ = ["TOP_SEGMENTS", "VARIABLES", "maintenance_sections"]

#: Segments listed per output in the segment table.
TOP_SEGMENTS = 5
#: The variable names the sections read, by section.
VARIABLES = {
    "segment map": ("segment_ST", "segment_ST_low", "segment_ST_high"),
    "what-if": (
        "whatif_mean",
        "whatif_low",
        "whatif_high",
        "baseline_mean",
        "baseline_low",
        "baseline_high",
        "whatif_mean_low",
        "whatif_mean_high",
        "baseline_mean_low",
        "baseline_mean_high",
    ),
    "exceedance": ("exceedance_baseline", "exceedance_whatif", "allowable_acceleration"),
    "recommendation": (
        "recommended_rail",
        "recommended_segment",
        "recommended_exceedance",
        "recommended_mean",
        "recommended_low",
        "recommended_high",
    ),
    "qualification margins": ("allowable_acceleration",),
}


def _combos(da: xr.DataArray, skip) -> list[dict[str, int]]:
    dims = [d for d in da.dims if d not in skip]
    return [
        dict(zip(dims, c, strict=True))
        for c in itertools.product(*(range(da.sizes[d]) for d in dims))
    ]


def _name(ds, where) -> str:
    return ", ".join(f"{labels(ds, d)[k]}" for d, k in where.items())


def _edges(ds) -> np.ndarray:
    n = ds.sizes["segment"]
    if "segment_start" in ds.variables and "segment_end" in ds.variables:
        start = np.asarray(ds["segment_start"].values, float)
        return np.append(start, float(ds["segment_end"].values[-1]))
    return np.arange(n + 1, dtype=float)


def _segment_map(ds, dpi) -> Section:
    st = ds["segment_ST"].transpose("rail", "segment", ...)
    combos = _combos(st, ("rail", "segment"))
    edges = _edges(ds)
    rails = labels(ds, "rail")
    unit = "m" if "segment_start" in ds.variables else "segment"
    figure, axes = new_figure(len(combos), 1, height=0.22 * len(rails) + 0.7, sharex=True)
    vmax = max(float(np.nanmax(st.values)), 1e-12)
    for ax, where in zip(axes.flat, combos, strict=True):
        values = np.asarray(st.isel(where).values, float)
        image = ax.pcolormesh(
            edges, np.arange(len(rails) + 1), values, cmap="viridis", vmin=0, vmax=vmax
        )
        ax.set_yticks(np.arange(len(rails)) + 0.5, rails)
        ax.invert_yaxis()
        ax.grid(False)
        ax.set_title(f"total-effect index per segment: {_name(ds, where)}")
    axes[-1, 0].set_xlabel(f"position along the launcher [{unit}]")
    figure.colorbar(image, ax=list(axes.flat), label="ST", shrink=0.8)
    rows = []
    low = ds["segment_ST_low"].transpose(*st.dims) if "segment_ST_low" in ds else None
    high = ds["segment_ST_high"].transpose(*st.dims) if "segment_ST_high" in ds else None
    for where in combos:
        values = np.asarray(st.isel(where).values, float)
        order = np.argsort(np.nan_to_num(-values, nan=np.inf), axis=None)[:TOP_SEGMENTS]
        for rank, flat in enumerate(order, start=1):
            r, s = np.unravel_index(flat, values.shape)
            bounds = ""
            if low is not None and high is not None:
                lo, hi = low.isel(where).values[r, s], high.isel(where).values[r, s]
                bounds = f"[{number(lo, 3)}, {number(hi, 3)}]"
            rows.append(
                [
                    _name(ds, where),
                    str(rank),
                    rails[r],
                    labels(ds, "segment")[s],
                    f"{number(edges[s])}–{number(edges[s + 1])}",
                    number(values[r, s], 3),
                    bounds,
                ]
            )
    heads = ("output", "rank", "rail", "segment", f"span [{unit}]", "ST", "bounds")
    body = join(
        [
            embed(
                figure,
                "Importance of each rail segment's unevenness along the launcher (grouped "
                "total-effect index) for all rails.",
                dpi=dpi,
            ),
            table(
                heads,
                rows,
                caption=f"The {TOP_SEGMENTS} most important segments per output.",
                numeric=(False, True, False, True, True, True, True),
            ),
        ]
    )
    return Section(
        "segments",
        "Segment importance along the launcher",
        body,
        1,
        frozenset(n for n in VARIABLES["segment map"] if n in ds),
    )


def _bounds_text(ds, prefix, where) -> str:
    mean = ds[f"{prefix}_mean"]
    shown, _ = display(mean)
    sub = {d: k for d, k in where.items() if d in mean.dims}
    text = number(float(shown.isel(sub).values))
    if f"{prefix}_low" in ds and f"{prefix}_high" in ds:
        lo = display(ds[f"{prefix}_low"])[0].isel(sub).values
        hi = display(ds[f"{prefix}_high"])[0].isel(sub).values
        text += f" [{number(float(lo))}, {number(float(hi))}]"
    return text


def _interval_text(ds, prefix, where) -> str:
    """``[low, high]`` of the interval of the mean of ``prefix``, or a dash."""
    names = (f"{prefix}_mean_low", f"{prefix}_mean_high")
    if not all(n in ds for n in names):
        return "–"
    lo, hi = (display(ds[n])[0] for n in names)
    sub = {d: k for d, k in where.items() if d in lo.dims}
    return f"[{number(float(lo.isel(sub).values))}, {number(float(hi.isel(sub).values))}]"


def _interval_caption(ds) -> str:
    if "whatif_mean_low" not in ds:
        return "Mean over the gains [5 %, 95 % over the gains] before and after."
    confidence = float(ds.attrs.get("confidence", 0.95))
    method = {"bca": "BCa", "percentile": "percentile"}.get(str(ds.attrs.get("interval")), "")
    replicates = ds.attrs.get("bootstrap")
    how = f"{method} bootstrap" + (f", {number(replicates)} replicates" if replicates else "")
    return (
        "Mean over the gains [5 %, 95 % over the gains: where one launch falls] before and "
        f"after; CI: the {number(100 * confidence)} % confidence interval of the mean ({how} "
        "over the draws: how closely the draws fix the mean)."
    )


def _whatif(ds, dpi) -> Section:
    after = ds["whatif_mean"].transpose("maintenance", ...)
    _, unit = display(after)
    combos = _combos(after, ())
    has_base = "baseline_mean" in ds
    rows = []
    for where in combos:
        m = where["maintenance"]
        rest = {d: k for d, k in where.items() if d != "maintenance"}
        cells = [labels(ds, "maintenance")[m], _name(ds, rest)]
        cells.append(_bounds_text(ds, "baseline", rest) if has_base else "–")
        cells.append(_interval_text(ds, "baseline", rest))
        cells.append(_bounds_text(ds, "whatif", where))
        cells.append(_interval_text(ds, "whatif", where))
        if has_base:
            before = float(ds["baseline_mean"].isel(rest).values)
            change = (
                100.0 * (float(after.isel(where).values) - before) / before if before else np.nan
            )
            cells.append(f"{change:+.1f}" if np.isfinite(change) else "–")
        else:
            cells.append("–")
        rows.append(cells)
    heads = (
        "maintenance",
        "point, statistic",
        f"before [{unit}]",
        f"before: CI of the mean [{unit}]",
        f"after [{unit}]",
        f"after: CI of the mean [{unit}]",
        "change of the mean [%]",
    )
    parts = []
    if "maintenance_description" in ds.variables:
        described = [
            (m, str(d))
            for m, d in zip(
                labels(ds, "maintenance"),
                np.asarray(ds["maintenance_description"].values).ravel(),
                strict=True,
            )
        ]
        parts.append(
            table(
                ("option", "what is done"),
                described,
                numeric=(False, False),
                caption="Maintenance options.",
            )
        )
    parts.append(_whatif_chart(ds, dpi))
    parts.append(
        table(
            heads,
            rows,
            caption=_interval_caption(ds),
            numeric=(False, False, True, True, True, True, True),
        )
    )
    return Section(
        "what-if",
        "What-if maintenance",
        join(parts),
        1,
        frozenset(n for n in VARIABLES["what-if"] if n in ds),
    )


def _whatif_chart(ds, dpi):
    after = ds["whatif_mean"].transpose("maintenance", "location", ...)
    panels = _combos(after, ("maintenance", "location"))
    options = labels(ds, "maintenance")
    locations = labels(ds, "location")
    figure, axes = new_figure(1, len(panels), height=2.6, width=8.0)
    series = ([("before", "baseline", {})] if "baseline_mean" in ds else []) + [
        (o, "whatif", {"maintenance": k}) for k, o in enumerate(options)
    ]
    width = 0.8 / len(series)
    x = np.arange(len(locations))
    for ax, where in zip(axes.flat, panels, strict=True):
        for j, (name, prefix, extra) in enumerate(series):
            sel = {**extra, **where}
            mean, unit = display(ds[f"{prefix}_mean"].transpose(..., "location"))
            mean = np.asarray(mean.isel({d: k for d, k in sel.items() if d in mean.dims}).values)
            err = None
            if f"{prefix}_low" in ds and f"{prefix}_high" in ds:
                lo = display(ds[f"{prefix}_low"].transpose(..., "location"))[0]
                hi = display(ds[f"{prefix}_high"].transpose(..., "location"))[0]
                lo = np.asarray(lo.isel({d: k for d, k in sel.items() if d in lo.dims}).values)
                hi = np.asarray(hi.isel({d: k for d, k in sel.items() if d in hi.dims}).values)
                err = np.clip(np.vstack([mean - lo, hi - mean]), 0, None)
            ax.bar(
                x + (j - (len(series) - 1) / 2) * width,
                mean,
                width,
                yerr=err,
                label=name,
                error_kw={"elinewidth": 0.8, "capsize": 2},
            )
        ax.set_xticks(x, locations)
        ax.set_ylabel(f"[{unit}]")
        ax.set_title(_name(ds, where))
    axes.flat[0].legend()
    return embed(
        figure,
        "Predicted acceleration before and after each maintenance option (bars: mean over the "
        "gains; error bars: 5 % to 95 % over the gains).",
        dpi=dpi,
    )


def _exceedance(ds, dpi) -> Section:
    names = [n for n in ("allowable_acceleration", "exceedance_baseline") if n in ds]
    parts = []
    required = ds.attrs.get("required_probability")
    if required is not None:
        parts.append(
            element(
                "p",
                f"Requirement: each point below its allowable level with "
                f"probability {number(required)} (exceedance at most "
                f"{number(1 - float(required))}).",
            )
        )
    base_table, _ = variables_table(ds, names, caption="Before maintenance.") if names else ("", 0)
    parts.append(base_table)
    if "exceedance_whatif" in ds:
        after_table, _ = variables_table(
            ds, ["exceedance_whatif"], caption="After each maintenance option."
        )
        parts.append(after_table)
    # chart: exceedance per location, before and after each option
    key = "exceedance_whatif" if "exceedance_whatif" in ds else "exceedance_baseline"
    ref = ds[key].transpose(..., "location")
    panels = _combos(ref, ("maintenance", "location"))
    locations = labels(ds, "location")
    figure, axes = new_figure(1, len(panels), height=2.4, width=8.0)
    series = [("before", ds["exceedance_baseline"])] if "exceedance_baseline" in ds else []
    if "exceedance_whatif" in ds:
        for k, option in enumerate(labels(ds, "maintenance")):
            series.append((option, ds["exceedance_whatif"].isel(maintenance=k)))
    width = 0.8 / len(series)
    x = np.arange(len(locations))
    for ax, where in zip(axes.flat, panels, strict=True):
        for j, (name, da) in enumerate(series):
            da = da.transpose(..., "location")
            values = np.asarray(da.isel({d: k for d, k in where.items() if d in da.dims}).values)
            ax.bar(x + (j - (len(series) - 1) / 2) * width, values, width, label=name)
        if required is not None:
            ax.axhline(1 - float(required), color="C3", lw=1.0, ls="--", label="allowed")
        ax.set_xticks(x, locations)
        ax.set_ylabel("P(exceed)")
        ax.set_title(_name(ds, where))
    axes.flat[0].legend()
    parts.insert(
        1 if required is not None else 0,
        embed(
            figure,
            "Probability of exceeding the allowable level per point, before and after.",
            dpi=dpi,
        ),
    )
    shown = [n for n in ("exceedance_baseline", "exceedance_whatif") if n in ds]
    return Section("exceedance", "Exceedance probabilities", join(parts), 1, frozenset(shown))


def _recommendation(ds, dpi) -> Section:
    rails = [str(r) for r in np.asarray(ds["recommended_rail"].values).ravel()]
    segments = [int(s) for s in np.asarray(ds["recommended_segment"].values).ravel()]
    meets = ds.attrs.get("recommendation_meets_requirement")
    launches = ds.attrs.get("recommendation_launches")
    edges = _edges(ds) if "segment" in ds.sizes else None
    proven = ds.attrs.get("recommendation_proven")
    verdict = {
        1: "brings every point below its allowable level with the required probability",
        0: "is the best achievable: no set of segments meets the requirement",
    }
    if proven is not None and not int(proven):
        verdict[0] = "is the best found within the search budget; it does not meet the requirement"
    text = f"Maintain {len(segments)} segment{'s' if len(segments) != 1 else ''}"
    if meets is not None:
        text += f"; this {verdict[int(bool(meets))]}"
    text += "."
    if launches is not None:
        text += f" The search took {number(launches)} launches."
    parts = [element("p", element("strong", text))]
    if proven is not None:
        parts.append(element("p", _search_text(ds, int(proven), bool(meets))))
    span = (
        (lambda s: f"{number(edges[s])}–{number(edges[s + 1])}")
        if edges is not None and "segment_start" in ds.variables
        else (lambda s: "")
    )
    parts.append(
        table(
            ("rail", "segment", "span [m]"),
            [(r, str(s), span(s)) for r, s in zip(rails, segments, strict=True)],
        )
    )
    after = [n for n in ("recommended_exceedance",) if n in ds]
    if after:
        parts.append(variables_table(ds, after, caption="After the recommended maintenance.")[0])
    figures = 0
    if edges is not None:
        all_rails = labels(ds, "rail") if "rail" in ds.sizes else sorted(set(rails))
        figure, axes = new_figure(height=0.22 * len(all_rails) + 0.8)
        ax = axes[0, 0]
        for r, s in zip(rails, segments, strict=True):
            if r in all_rails:
                ax.broken_barh(
                    [(edges[s], edges[s + 1] - edges[s])],
                    (all_rails.index(r) + 0.1, 0.8),
                    color="C3",
                )
        ax.set_yticks(np.arange(len(all_rails)) + 0.5, all_rails)
        ax.set_ylim(len(all_rails), 0)
        ax.set_xlim(edges[0], edges[-1])
        ax.set_xlabel(
            "position along the launcher [m]" if "segment_start" in ds.variables else "segment"
        )
        parts.insert(1, embed(figure, "Recommended segments (red) along the launcher.", dpi=dpi))
        figures = 1
    shown = [n for n in VARIABLES["recommendation"] if n in ds]
    return Section("recommendation", "Recommendation", join(parts), figures, frozenset(shown))


def _search_text(ds, proven: int, meets: bool) -> str:
    """How sure the recommendation is: proven minimal, or the best within the budget."""
    subsets = ds.attrs.get("recommendation_subsets")
    budget = ds.attrs.get("recommendation_budget")
    cost = f"{number(subsets)} subsets evaluated from the launches' basis" if subsets else ""
    if proven:
        what = "no smaller set meets it" if meets else "no set within the size limit comes closer"
        text = f"Exact search: proven ({what}; {cost})." if cost else f"Proven: {what}."
    else:
        limit = f" of {number(budget)} subsets" if budget is not None else ""
        text = (
            f"Exact search stopped at its budget{limit}: the best set found, not proven "
            f"minimal{f' ({cost})' if cost else ''}."
        )
        complete = ds.attrs.get("recommendation_complete_size")
        if complete:
            text += (
                f" Every set of up to {number(complete)} segment{'s' if complete != 1 else ''}"
                " was searched: none of them does better."
            )
    greedy = ds.attrs.get("recommendation_greedy")
    if greedy:
        text += f" The greedy choice was: {greedy}."
    return text


def _predicted(ds, prefix, level):
    """The upper bound (else the mean) of ``prefix`` on the statistic ``level`` is set for."""
    for suffix in ("_high", "_mean"):
        if f"{prefix}{suffix}" in ds:
            predicted = ds[f"{prefix}{suffix}"]
            if "statistic" in predicted.dims and "statistic" not in level.dims:
                if "peak" not in labels(ds, "statistic"):
                    return None, None
                predicted = predicted.sel(statistic="peak", drop=True)
            return predicted, suffix.strip("_")
    return None, None


def _margins(ds, dpi) -> Section:
    level = ds["allowable_acceleration"]
    series = []
    for prefix, name in (("baseline", "now"), ("recommended", "after the recommendation")):
        predicted, which = _predicted(ds, prefix, level)
        if predicted is not None:
            margin = 20 * np.log10(level / predicted)
            margin.attrs = {"units": "dB", "long_name": f"margin {name} ({which})"}
            series.append((f"margin_{prefix}", margin))
    table_ds = xr.Dataset({"allowable_acceleration": level, **dict(series)})
    body_table, _ = variables_table(
        table_ds, list(table_ds.data_vars), caption="Margin = 20 log10(allowable / predicted)."
    )
    figure, axes = new_figure(height=2.4, width=6.5)
    ax = axes[0, 0]
    flat = [(n, m.transpose("location", ...)) for n, m in series]
    locations = labels(ds, "location")
    x = np.arange(len(locations))
    bars = [
        (n, m.isel({d: k for d, k in where.items()}).values, _name(ds, where))
        for n, m in flat
        for where in _combos(m, ("location",))
    ]
    width = 0.8 / max(len(bars), 1)
    for j, (n, values, where) in enumerate(bars):
        ax.bar(
            x + (j - (len(bars) - 1) / 2) * width,
            values,
            width,
            label=n.removeprefix("margin_") + (f": {where}" if where else ""),
        )
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xticks(x, locations)
    ax.set_ylabel("margin [dB]")
    ax.legend()
    body = join(
        [
            embed(figure, "Qualification margins per point (positive: below the level).", dpi=dpi),
            body_table,
        ]
    )
    return Section(
        "margins", "Qualification margins", body, 1, frozenset({"allowable_acceleration"})
    )


def maintenance_sections(ds: xr.Dataset, dpi: float) -> list[Section]:
    """The maintenance sections whose variables the Dataset holds (see the module docstring)."""
    sections = []
    if has(ds, "segment_ST", "rail", "segment"):
        sections.append(_segment_map(ds, dpi))
    if has(ds, "whatif_mean", "maintenance"):
        sections.append(_whatif(ds, dpi))
    if has(ds, "exceedance_baseline", "location") or has(ds, "exceedance_whatif", "location"):
        sections.append(_exceedance(ds, dpi))
    if has(ds, "recommended_rail", "recommended") and has(ds, "recommended_segment", "recommended"):
        sections.append(_recommendation(ds, dpi))
    if has(ds, "allowable_acceleration", "location") and (
        "baseline_mean" in ds or "baseline_high" in ds
    ):
        sections.append(_margins(ds, dpi))
    return sections
