"""Build the report of a result Dataset and write it to a file, atomically.

:func:`build_report` asks every section module for the sections the Dataset's variables allow
(:data:`SECTION_BUILDERS`, in page order: launch, beam, modes, sensitivity, maintenance; a sweep's
runs side by side instead, :mod:`rpvuq.report.sweep`), puts the case summary first and the
inputs, versions and the Dataset's contents last, and returns one HTML document. A Dataset of a
kind no module knows still gets the summary, inputs, versions and contents; a Dataset with the
attr ``synthetic`` set (to 1 or a sentence) carries a banner saying its numbers are made up.

:func:`write_report` writes that document like :func:`rpvuq.io.write_dataset` writes a Dataset:
the path is checked first (:func:`rpvuq.files.check_output_path`: never onto a directory, device,
FIFO or read-only file, an existing file only with ``overwrite=True``), then the text goes to a
hidden temporary file beside the target, is flushed to disk and moved over it with
``os.replace``; on any failure the temporary file is removed and the target left as it was.
"""

import os
from datetime import UTC, datetime
from pathlib import Path

import xarray as xr

from rpvuq.errors import ConfigError
from rpvuq.files import check_output_path, write_atomically
from rpvuq.report.beam import beam_sections
from rpvuq.report.figures import DPI, style
from rpvuq.report.launch import launch_sections
from rpvuq.report.maintenance import maintenance_sections
from rpvuq.report.markup import element, join
from rpvuq.report.modes import modes_sections
from rpvuq.report.page import Section, document
from rpvuq.report.provenance import (
    contents_section,
    inputs_section,
    summary_section,
    versions_section,
)
from rpvuq.report.sensitivity import sensitivity_sections
from rpvuq.report.sweep import is_sweep, sweep_sections

__all__ = ["SECTION_BUILDERS", "build_report", "write_report"]

#: ``builder(ds, dpi) -> list[Section]`` in page order; each returns [] for a Dataset it does
#: not recognise.
SECTION_BUILDERS = (
    launch_sections,
    beam_sections,
    modes_sections,
    sensitivity_sections,
    maintenance_sections,
)


def _title(ds: xr.Dataset) -> str:
    name = ds.attrs.get("case_name")
    kind = ds.attrs.get("case_kind")
    if name:
        return f"rpvuq report: {name}" + (f" ({kind})" if kind else "")
    if "S1" in ds or "ST" in ds:
        return "rpvuq report: sensitivity study"
    return "rpvuq report"


def _synthetic_banner(ds: xr.Dataset):
    flag = ds.attrs.get("synthetic")
    if flag is None or (not isinstance(flag, str) and not flag) or flag in ("0", ""):
        return None
    text = "Synthetic data: the numbers in this report are made up to show its layout."
    if isinstance(flag, str) and flag not in ("1", "true", "yes"):
        text += f" {flag}"
    return element("div", element("p", text), class_="synthetic")


def build_report(ds: xr.Dataset, *, title: str | None = None, dpi: float = DPI) -> str:
    """One self-contained HTML document reporting ``ds``.

    Parameters
    ----------
    ds : xarray.Dataset
        Any rpvuq result (a launch, a beam case, modes, a sensitivity or maintenance study).
    title : str, optional
        The page title (default from the case name and kind). Escaped like all text.
    dpi : float
        Resolution of the embedded figures [dots per inch].

    Returns
    -------
    str
        The HTML document (figures embedded as base64 PNG, style sheet inline, no script).

    Raises
    ------
    ConfigError
        If ``ds`` is not a Dataset, ``title`` not a string or ``dpi`` not in [20, 600].
    """
    if not isinstance(ds, xr.Dataset):
        raise ConfigError(f"ds = {type(ds).__name__}: expected an xarray.Dataset")
    if title is not None and not isinstance(title, str):
        raise ConfigError(f"title = {title!r}: expected a string or None")
    if isinstance(dpi, bool) or not isinstance(dpi, (int, float)) or not 20 <= dpi <= 600:
        raise ConfigError(f"dpi = {dpi!r}: expected a number in [20, 600]")
    title = title if title is not None and title.strip() else _title(ds)
    builders = (sweep_sections,) if is_sweep(ds) else SECTION_BUILDERS  # runs side by side
    with style():
        found = [s for builder in builders for s in builder(ds, dpi)]
    summary = summary_section(ds)
    banner = _synthetic_banner(ds)
    if banner is not None:
        summary = Section(summary.key, summary.title, join([banner, summary.body]))
    shown = {}
    for section in found:
        for name in section.variables:
            shown.setdefault(name, section.title)
    sections = [
        summary,
        *found,
        inputs_section(ds),
        versions_section(ds),
        contents_section(ds, shown),
    ]
    stamp = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    kind = ds.attrs.get("case_kind", "")
    subtitle = f"Written {stamp} by rpvuq" + (f" from a {kind} case" if kind else "")
    return document(title, subtitle, sections)


def write_report(
    ds: xr.Dataset,
    path: str | Path,
    *,
    overwrite: bool = False,
    title: str | None = None,
    dpi: float = DPI,
) -> Path:
    """Write the report of ``ds`` (:func:`build_report`) to ``path``, atomically.

    Returns
    -------
    Path
        The written file.

    Raises
    ------
    ConfigError
        For the Dataset or arguments (:func:`build_report`), a path
        :func:`rpvuq.io.check_output_path` refuses (an existing file without ``overwrite``, a
        non-regular or read-only file, a missing directory) or a write the system refuses.
    """
    check_output_path(path, overwrite=overwrite)  # refused before the report is built
    text = build_report(ds, title=title, dpi=dpi)

    def write(temporary: Path) -> None:
        with temporary.open("x", encoding="utf-8") as stream:
            stream.write(text)
            stream.flush()
            os.fsync(stream.fileno())

    return write_atomically(path, write, overwrite=overwrite)
