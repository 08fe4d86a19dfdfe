"""Sections of a launch's Dataset (:mod:`rpvuq.study.launch`): sources, histories, wheel loads.

What is shown follows what the Dataset holds, whatever the sources are (two today, six with the
full set):

- **Sources per sensor point** (needs ``location`` and ``source``): one row per (location,
  source), one column per variable over exactly (source, location) (``peak_acceleration``,
  ``rms_acceleration``, ...), accelerations in g. Without ``rms_acceleration`` the RMS over time
  of ``acceleration(source, location, time)`` is shown instead. Variables over (location, time)
  in m/s² (``acceleration_total``, ``combined_acceleration``) add rows of their peak |a| and RMS.
  A bar chart gives the peak per source at each point.
- **Acceleration histories**: one panel per sensor point, one line per source and the totals, in
  g. Numeric attrs named ``event_<name>`` [s] inside the time span are marked on every panel.
- **Wheel loads**: ``wheel_load(wheel, time)`` per rail (wheels ``<rail>_front``/``_rear``) with
  ``static_wheel_load`` dashed, and a table of static, minimum and maximum load, the largest
  ``wheel_load_amplification`` and the share of the time a wheel is off its rail
  (``contact_active``).
- **Motion and coupling**: ``v``, ``a`` over time, ``coupling_residual(iteration)``.
- **Qualification spectra** (needs ``combined_srs(location, frequency)`` or
  ``combined_maximax_psd(location, psd_frequency)``): the combined history's SRS [g] and maximax
  PSD [g²/Hz] side by side, log-log, one line per sensor point, the qualification spectra
  (``qualification_srs``, ``qualification_psd``) dashed; a table per point of the largest SRS
  and maximax PSD with their frequencies and the smallest margins (``srs_min_margin_db``,
  ``psd_min_margin_db``).
"""

import numpy as np
import xarray as xr

from rpvuq.constants import GRAVITY
from rpvuq.report.figures import embed, new_figure
from rpvuq.report.markup import element, join, number, table
from rpvuq.report.page import Section
from rpvuq.report.values import ACCELERATION_UNITS, display, has, label, labels

__all__ = ["EVENT_PREFIX", "launch_sections"]

#: Attributes ``event_<name>`` holding a time [s] are drawn on the histories.
EVENT_PREFIX = "event_"


def _totals(ds: xr.Dataset) -> list[str]:
    """Variables over exactly (location, time) in m/s²: the sums of the sources."""
    return [
        n
        for n, da in ds.data_vars.items()
        if set(da.dims) == {"location", "time"}
        and str(da.attrs.get("units", "")).strip() in ACCELERATION_UNITS
    ]


def _per_source(ds: xr.Dataset) -> list[str]:
    names = [n for n, da in ds.data_vars.items() if set(da.dims) == {"source", "location"}]
    first = [n for n in ("peak_acceleration", "rms_acceleration") if n in names]
    return first + [n for n in names if n not in first]


def _rms(da: xr.DataArray) -> xr.DataArray:
    return np.sqrt((da**2).mean("time"))


def _source_table(ds: xr.Dataset):
    columns = _per_source(ds)
    arrays = {n: display(ds[n].transpose("location", "source")) for n in columns}
    heads = [label(ds[n], n) for n in columns]
    computed = None
    if "rms_acceleration" not in columns and has(ds, "acceleration", "source", "location", "time"):
        computed = display(
            _rms(ds["acceleration"])
            .transpose("location", "source")
            .assign_attrs(units=ds["acceleration"].attrs.get("units", ""))
        )
        heads.append("RMS over the history")
    units = [u for _, u in arrays.values()] + ([computed[1]] if computed else [])
    heads = [f"{h} [{u}]" if u and u != "1" else h for h, u in zip(heads, units, strict=True)]
    totals = _totals(ds)
    rows = []
    for i, loc in enumerate(labels(ds, "location")):
        for j, src in enumerate(labels(ds, "source")):
            cells = [loc, src] + [number(v[0].values[i, j]) for v in arrays.values()]
            if computed:
                cells.append(number(computed[0].values[i, j]))
            rows.append(cells)
        for name in totals:
            values, _ = display(ds[name].transpose("location", "time"))
            peak = float(np.nanmax(np.abs(values.values[i])))
            rms = float(np.sqrt(np.nanmean(values.values[i] ** 2)))
            cells = [loc, element("strong", label(ds[name], name))]
            for n in columns:
                cells.append(
                    number(peak)
                    if n == "peak_acceleration"
                    else number(rms)
                    if n == "rms_acceleration"
                    else ""
                )
            if computed:
                cells.append(number(rms))
            rows.append(cells)
    numeric = [False, False] + [True] * (len(heads))
    caption = "Per source and sensor point (totals: peak |a| and RMS of the summed history)."
    return table(["location", "source", *heads], rows, caption=caption, numeric=numeric), columns


def _peak_chart(ds: xr.Dataset, dpi: float):
    name = "peak_acceleration" if "peak_acceleration" in ds else None
    if name is None:
        values = np.abs(ds["acceleration"]).max("time").assign_attrs(ds["acceleration"].attrs)
    else:
        values = ds[name]
    shown, unit = display(values.transpose("location", "source"))
    locations, sources = labels(ds, "location"), labels(ds, "source")
    figure, axes = new_figure(height=2.8)
    ax = axes[0, 0]
    width = 0.8 / max(len(sources), 1)
    x = np.arange(len(locations))
    for j, source in enumerate(sources):
        ax.bar(x + (j - (len(sources) - 1) / 2) * width, shown.values[:, j], width, label=source)
    ax.set_xticks(x, locations)
    ax.set_ylabel(f"peak |a| [{unit}]")
    ax.legend(ncols=min(len(sources), 3))
    return embed(figure, f"Peak acceleration per source at each sensor point [{unit}].", dpi=dpi)


def _events(ds: xr.Dataset) -> list[tuple[str, float]]:
    t = np.asarray(ds["time"].values, float)
    out = []
    for key, value in ds.attrs.items():
        if not key.startswith(EVENT_PREFIX) or isinstance(value, (str, bytes)):
            continue
        try:
            time = float(value)
        except (TypeError, ValueError):
            continue
        if t.size and t[0] <= time <= t[-1]:
            out.append((key.removeprefix(EVENT_PREFIX).replace("_", " "), time))
    return out


def _histories(ds: xr.Dataset, dpi: float):
    locations, sources = labels(ds, "location"), labels(ds, "source")
    acc, unit = display(ds["acceleration"].transpose("source", "location", "time"))
    totals = [(n, display(ds[n].transpose("location", "time"))[0]) for n in _totals(ds)]
    t = np.asarray(ds["time"].values, float)
    ncols = 2 if len(locations) > 1 else 1
    nrows = -(-len(locations) // ncols)
    figure, axes = new_figure(nrows, ncols, height=1.9, sharex=True)
    events = _events(ds)
    for i, loc in enumerate(locations):
        ax = axes.flat[i]
        for j, src in enumerate(sources):
            ax.plot(t, acc.values[j, i], lw=0.8, label=src)
        for k, (name, values) in enumerate(totals):
            ax.plot(
                t,
                values.values[i],
                lw=0.9,
                color="k",
                ls=("-", "--", ":")[k % 3],
                label=label(ds[name], name),
            )
        for name, time in events:
            ax.axvline(time, color="0.4", lw=0.7, ls=":")
            ax.annotate(
                name,
                (time, 1.0),
                xycoords=("data", "axes fraction"),
                fontsize=6.5,
                rotation=90,
                va="top",
                ha="right",
                color="0.3",
            )
        ax.set_title(loc)
        ax.set_ylabel(f"a [{unit}]")
    for ax in axes.flat[len(locations) :]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    handles, names = axes.flat[0].get_legend_handles_labels()
    figure.legend(handles, names, loc="outside lower center", ncols=min(len(names), 4))
    caption = f"z acceleration at the sensor points per source [{unit}]"
    if events:
        caption += "; dotted lines: " + ", ".join(f"{n} ({t:.3g} s)" for n, t in events)
    return embed(figure, caption + ".", dpi=dpi)


def _rail_of(wheel: str) -> str:
    for end in ("_front", "_rear"):
        if wheel.endswith(end):
            return wheel[: -len(end)]
    return wheel


def _wheel_section(ds: xr.Dataset, dpi: float) -> Section:
    load = ds["wheel_load"].transpose("wheel", "time")
    wheels = labels(ds, "wheel")
    rails = list(dict.fromkeys(_rail_of(w) for w in wheels))
    t = np.asarray(ds["time"].values, float)
    ncols = 2 if len(rails) > 1 else 1
    nrows = -(-len(rails) // ncols)
    figure, axes = new_figure(nrows, ncols, height=1.8, sharex=True)
    static = ds["static_wheel_load"] if has(ds, "static_wheel_load", "wheel") else None
    unit = load.attrs.get("units", "N")
    for r, rail in enumerate(rails):
        ax = axes.flat[r]
        for k, wheel in enumerate(wheels):
            if _rail_of(wheel) != rail:
                continue
            (line,) = ax.plot(t, load.values[k] / 1e3, lw=0.8, label=wheel.removeprefix(rail + "_"))
            if static is not None:
                ax.axhline(float(static.values[k]) / 1e3, color=line.get_color(), lw=0.7, ls="--")
        ax.set_title(rail)
        ax.set_ylabel(f"load [k{unit}]")
        ax.legend()
    for ax in axes.flat[len(rails) :]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    shown = ["wheel_load"]
    rows = []
    for k, wheel in enumerate(wheels):
        cells = [
            wheel,
            number(float(static.values[k])) if static is not None else "–",
            number(float(np.nanmin(load.values[k]))),
            number(float(np.nanmax(load.values[k]))),
        ]
        if has(ds, "wheel_load_amplification", "wheel"):
            amp = ds["wheel_load_amplification"].transpose("wheel", ...).values[k]
            cells.append(number(float(np.nanmax(amp))) if np.any(np.isfinite(amp)) else "–")
        if has(ds, "contact_active", "wheel", "time"):
            active = ds["contact_active"].transpose("wheel", "time").values[k]
            cells.append(f"{100.0 * float(np.mean(active < 0.5)):.1f}")
        rows.append(cells)
    heads = ["wheel", f"static [{unit}]", f"min [{unit}]", f"max [{unit}]"]
    if has(ds, "wheel_load_amplification", "wheel"):
        heads.append("max dynamic/static")
        shown.append("wheel_load_amplification")
    if has(ds, "contact_active", "wheel", "time"):
        heads.append("time off the rail [%]")
        shown.append("contact_active")
    if static is not None:
        shown.append("static_wheel_load")
    body = join(
        [
            embed(
                figure,
                f"Wheel loads per rail [k{unit}], compressive positive; dashed: static.",
                dpi=dpi,
            ),
            table(heads, rows, caption="Wheel loads over the run."),
        ]
    )
    return Section("wheel-loads", "Wheel loads", body, 1, frozenset(shown))


def _motion_section(ds: xr.Dataset, dpi: float) -> Section | None:
    motion = [n for n in ("v", "a") if has(ds, n, "time") and ds[n].ndim == 1]
    iteration = [n for n in ("coupling_residual",) if has(ds, n, "iteration")]
    if not motion and not iteration:
        return None
    panels = len(motion) + len(iteration)
    figure, axes = new_figure(1, panels, height=2.0)
    for ax, name in zip(axes.flat, motion, strict=False):
        ax.plot(ds["time"].values, ds[name].values, lw=1.0)
        ax.set_xlabel("time [s]")
        ax.set_title(f"{label(ds[name], name)} [{ds[name].attrs.get('units', '')}]")
    for ax, name in zip(axes.flat[len(motion) :], iteration, strict=False):
        values = np.asarray(ds[name].values, float)
        ax.semilogy(ds["iteration"].values, np.where(values > 0, values, np.nan), "o-", ms=3)
        ax.set_xlabel("iteration")
        ax.set_title("coupling residual")
    notes = []
    if "converged" in ds.attrs:
        notes.append("converged" if int(ds.attrs["converged"]) else "NOT converged")
    if "iterations" in ds.attrs:
        notes.append(f"{ds.attrs['iterations']} iterations")
    caption = "Velocity and acceleration of the vehicle along the launcher" + (
        "; coupling residual per iteration (" + ", ".join(notes) + ")" if iteration else ""
    )
    return Section(
        "motion",
        "Motion and coupling",
        embed(figure, caption + ".", dpi=dpi),
        1,
        frozenset(motion + iteration),
    )


#: ``units`` of a PSD of accelerations in m/s² (shown in g²/Hz).
_PSD_UNITS = frozenset({"(m/s^2)^2/Hz", "(m/s²)²/Hz", "m^2 s-4 Hz-1"})

#: (spectrum, its frequency dimension, qualification, smallest margin, axis label) per panel.
_SPECTRA = (
    ("combined_srs", "frequency", "qualification_srs", "srs_min_margin_db", "SRS"),
    ("combined_maximax_psd", "psd_frequency", "qualification_psd", "psd_min_margin_db", "PSD"),
)


def _spectrum(da: xr.DataArray) -> tuple[np.ndarray, str]:
    """Values to show and their unit: accelerations in g, PSDs of accelerations in g²/Hz."""
    if str(da.attrs.get("units", "")).strip() in _PSD_UNITS:
        return np.asarray(da.values, float) / GRAVITY**2, "g²/Hz"
    shown, unit = display(da)
    return np.asarray(shown.values, float), unit


def _positive(values: np.ndarray) -> np.ndarray:
    return np.where(values > 0, values, np.nan)


def _spectra_section(ds: xr.Dataset, dpi: float) -> Section | None:
    panels = [p for p in _SPECTRA if has(ds, p[0], "location", p[1])]
    if not panels:
        return None
    locations = labels(ds, "location")
    figure, axes = new_figure(1, len(panels), height=2.8)
    heads, columns, shown = ["location"], [], set()
    for ax, (name, dim, qual, margin, word) in zip(axes.flat, panels, strict=True):
        values, unit = _spectrum(ds[name].transpose("location", dim))
        f = np.asarray(ds[dim].values, float)
        for i, loc in enumerate(locations):
            ax.loglog(f, _positive(values[i]), lw=0.9, label=loc)
        if has(ds, qual, dim):
            q, _ = _spectrum(ds[qual])
            ax.loglog(f, _positive(q), color="k", ls="--", lw=1.0, label="qualification")
            shown.add(qual)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(f"{word} [{unit}]")
        ax.set_title(f"combined {'maximax ' if word == 'PSD' else ''}{word}")
        shown.add(name)
        top = np.nanargmax(np.where(np.isfinite(values), values, -np.inf), axis=-1)
        columns.append([number(values[i, top[i]]) for i in range(len(locations))])
        columns.append([number(f[top[i]]) for i in range(len(locations))])
        heads += [f"largest {word} [{unit}]", "at [Hz]"]
        if has(ds, margin, "location"):
            columns.append([number(v) for v in ds[margin].transpose("location").values])
            heads.append(f"smallest {word} margin [dB]")
            shown.add(margin)
    handles, names = axes.flat[0].get_legend_handles_labels()
    figure.legend(handles, names, loc="outside lower center", ncols=min(len(names), 4))
    notes = []
    if "srs_q" in ds.attrs:
        notes.append(f"SRS maximax, Q = {float(ds.attrs['srs_q']):g}")
    if "psd_window" in ds.attrs:
        notes.append(
            f"maximax PSD over {ds.attrs.get('psd_windows', '?')} Hann windows of "
            f"{float(ds.attrs['psd_window']):g} s (overlap >= {ds.attrs.get('psd_overlap', '?')})"
        )
    caption = "Combined history at each sensor point: " + "; ".join(notes or ["spectra"])
    rows = [[loc, *(col[i] for col in columns)] for i, loc in enumerate(locations)]
    body = join(
        [
            embed(figure, caption + "; dashed: qualification.", dpi=dpi),
            table(
                heads,
                rows,
                caption="Largest combined spectra and smallest qualification margins.",
                numeric=[False] + [True] * (len(heads) - 1),
            ),
        ]
    )
    return Section("spectra", "Qualification spectra", body, 1, frozenset(shown))


def launch_sections(ds: xr.Dataset, dpi: float) -> list[Section]:
    """The launch sections that the Dataset's variables allow (none for another kind)."""
    sections = []
    per_source = _per_source(ds)
    has_history = has(ds, "acceleration", "source", "location", "time")
    if per_source or has_history:
        body, columns = _source_table(ds)
        shown = set(columns) | set(_totals(ds))
        parts = [body]
        figures = 0
        if "peak_acceleration" in per_source or has_history:
            parts.insert(0, _peak_chart(ds, dpi))
            figures = 1
        sections.append(
            Section("sources", "Sources per sensor point", join(parts), figures, frozenset(shown))
        )
    if has_history:
        sections.append(
            Section(
                "histories",
                "Acceleration histories",
                _histories(ds, dpi),
                1,
                frozenset({"acceleration", *_totals(ds)}),
            )
        )
    if has(ds, "wheel_load", "wheel", "time"):
        sections.append(_wheel_section(ds, dpi))
    if per_source or has_history:
        motion = _motion_section(ds, dpi)
        if motion is not None:
            sections.append(motion)
        spectra = _spectra_section(ds, dpi)
        if spectra is not None:
            sections.append(spectra)
    return sections
