"""Sections of a sweep Dataset (:func:`rpvuq.study.sweep.sweep`, the ``sweep`` case kind).

A sweep's dimensions carry a ``case_key`` attribute (the swept case key). The per-run sections
(launch, beam) describe one run, so a sweep gets its own:

- **Sweep**: the swept keys and their values; for each swept dimension with numbers (e.g.
  ``exit_velocity``) and a ``peak_acceleration(source, location)``, one panel per location with
  the peak of each source against the swept value (the other swept dimensions at their first
  value); otherwise a table of the peaks per run.
- **Envelope** (when the sweep took one): per location and source, the maximum over the swept
  dimension and the value that gave it.
"""

import itertools

import numpy as np
import xarray as xr

from rpvuq.report.figures import embed, new_figure
from rpvuq.report.markup import element, join, number, table
from rpvuq.report.page import Section
from rpvuq.report.values import display, labels
from rpvuq.study.sweep import swept_dims

__all__ = ["is_sweep", "sweep_sections"]

_PEAK = "peak_acceleration"


def is_sweep(ds: xr.Dataset) -> bool:
    """Whether ``ds`` is a sweep's Dataset."""
    return bool(swept_dims(ds))


def _keys_table(ds: xr.Dataset, dims: list[str]):
    rows = [[ds[d].attrs["case_key"], d, ", ".join(labels(ds, d))] for d in dims]
    return table(("case key", "dimension", "values"), rows, numeric=(False, False, False))


def _numeric(ds: xr.Dataset, dim: str) -> bool:
    return np.issubdtype(np.asarray(ds[dim].values).dtype, np.number) and ds.sizes[dim] > 1


def _trend_figure(ds: xr.Dataset, dim: str, dims: list[str], dpi: float):
    peak, unit = display(ds[_PEAK])
    first = {d: 0 for d in dims if d != dim}
    peak = peak.isel(first).transpose(dim, "source", "location")
    locations = labels(ds, "location")
    ncols = 3 if len(locations) > 2 else len(locations)
    nrows = -(-len(locations) // ncols)
    figure, axes = new_figure(nrows, ncols, height=2.2, sharex=True)
    x = np.asarray(ds[dim].values, dtype=float)
    for k, location in enumerate(locations):
        ax = axes.flat[k]
        for j, source in enumerate(labels(ds, "source")):
            ax.plot(x, peak.values[:, j, k], marker="o", markersize=3, label=source)
        ax.set_title(location)
        ax.set_yscale("log")
        ax.set_xlabel(dim)
    for ax in axes.flat[len(locations) :]:
        ax.set_visible(False)
    axes.flat[0].set_ylabel(f"peak [{unit}]")
    axes.flat[0].legend()
    held = ", ".join(f"{d} = {labels(ds, d)[0]}" for d in first)
    caption = f"Peak z acceleration per source against {dim}" + (f" ({held})" if held else "")
    return embed(figure, caption, dpi=dpi)


def _runs_table(ds: xr.Dataset, dims: list[str]):
    peak, unit = display(ds[_PEAK])
    header = [*dims, "location", *labels(ds, "source")]
    rows = []
    for combo in itertools.product(*(range(ds.sizes[d]) for d in dims)):
        run = peak.isel(dict(zip(dims, combo, strict=True))).transpose("location", "source")
        for i, location in enumerate(labels(ds, "location")):
            head = [labels(ds, d)[c] for d, c in zip(dims, combo, strict=True)]
            rows.append([*head, location, *(number(v) for v in run.values[i])])
    numeric = [False] * (len(dims) + 1) + [True] * ds.sizes["source"]
    return table(header, rows, caption=f"Peak z acceleration per run [{unit}]", numeric=numeric)


def _envelope_sections(ds: xr.Dataset) -> list[Section]:
    sections = []
    for name in ds.data_vars:
        if not name.startswith(f"{_PEAK}_envelope_"):
            continue
        over = name.removeprefix(f"{_PEAK}_envelope_")
        worst, unit = display(ds[f"{_PEAK}_envelope"])
        which = ds[name]
        rest = [d for d in worst.dims if d not in ("source", "location")]
        rows = []
        for combo in itertools.product(*(range(worst.sizes[d]) for d in rest)):
            where = dict(zip(rest, combo, strict=True))
            w = worst.isel(where).transpose("location", "source")
            g = which.isel(where).transpose("location", "source")
            for i, location in enumerate(labels(ds, "location")):
                for j, source in enumerate(labels(ds, "source")):
                    head = [labels(ds, d)[c] for d, c in where.items()]
                    rows.append([*head, location, source, number(w.values[i, j]), g.values[i, j]])
        header = [*rest, "location", "source", f"maximum [{unit}]", over]
        numeric = [False] * (len(rest) + 2) + [True, False]
        body = join(
            [
                element(
                    "p",
                    f"The worst case over the {over} runs (the source study's way of handling "
                    f"an unknown {over}): the peak per source and location, and the {over} "
                    "that gave it.",
                ),
                table(header, rows, numeric=numeric),
            ]
        )
        sections.append(
            Section(
                f"envelope-{over}",
                f"Envelope over {over}",
                body,
                variables=frozenset({name, f"{_PEAK}_envelope"}),
            )
        )
    return sections


def sweep_sections(ds: xr.Dataset, dpi: float) -> list[Section]:
    """The sweep and envelope sections of ``ds`` ([] when it is not a sweep)."""
    dims = swept_dims(ds)
    if not dims:
        return []
    parts = [
        element("p", f"{int(np.prod([ds.sizes[d] for d in dims]))} runs of the base case."),
        _keys_table(ds, dims),
    ]
    figures = 0
    if _PEAK in ds.data_vars and {"source", "location"} <= set(ds[_PEAK].dims):
        for dim in dims:
            if _numeric(ds, dim):
                parts.append(_trend_figure(ds, dim, dims, dpi))
                figures += 1
        parts.append(_runs_table(ds, dims))
    shown = frozenset({_PEAK} if _PEAK in ds.data_vars else set())
    sweep = Section("sweep", "Sweep", join(parts), figures=figures, variables=shown)
    return [sweep, *_envelope_sections(ds)]
