"""rpvuq.report.build_report: one self-contained page per Dataset, its sections by what it holds.

Every case kind's real output (see conftest) is reported; the page is parsed with html.parser and
checked for references to anything outside it (no src/href but in-page anchors and data: PNGs,
no link, script, @import or url()), for the sections and figures each kind must have, and for
the numbers the tables show against the Dataset (accelerations in g = 9.80665 m/s², to the four
significant digits shown: a relative difference of at most half a unit, 5e-4).
"""

import base64
import importlib.metadata
import json
import re

import numpy as np
import pytest
import xarray as xr

import rpvuq
from rpvuq.constants import GRAVITY, SENSORS, SOURCES
from rpvuq.errors import ConfigError
from rpvuq.report import build_report
from rpvuq.report.page import STYLE_SHEET

DPI = 40

#: Sections (id: figures) each kind's report must have beyond summary/inputs/versions/contents.
EXPECTED = {
    "launch_ds": {"sources": 1, "histories": 1, "wheel-loads": 1, "motion": 1, "spectra": 1},
    "beam_ds": {"beam-response": 1},
    "beam_modes_ds": {"modes": 1},
    "launch_modes_ds": {"modes": 1},
    "sobol_ds": {"sensitivity": 1},
    "pce_ds": {"sensitivity": 1, "surrogate": 0},
    "sobol_time_ds": {"sensitivity": 2},
    "maintenance_ds": {
        "segments": 1,
        "what-if": 1,
        "exceedance": 1,
        "recommendation": 1,
        "margins": 1,
    },
}
ALWAYS = ("summary", "inputs", "versions", "contents")


def _close(cell: str, value: float, rtol: float = 5e-4) -> bool:
    return abs(float(cell) - value) <= rtol * abs(value) + 1e-12


@pytest.mark.parametrize("kind", list(EXPECTED))
def test_each_kind_gets_its_sections_and_figures(kind, report, parse):
    page = parse(report(kind))
    order = list(page.sections)
    assert order[0] == "summary" and order[-3:] == list(ALWAYS[1:])
    assert set(page.sections) == {*ALWAYS, *EXPECTED[kind]}
    for key, figures in EXPECTED[kind].items():
        assert page.sections[key]["images"] == figures, key
    for key in ALWAYS:
        assert page.sections[key]["images"] == 0
    images = [a["src"] for t, a in page.tags if t == "img"]
    assert len(images) == sum(EXPECTED[kind].values())
    for src in images:  # each a real PNG
        assert base64.b64decode(src.split(",", 1)[1])[:8] == b"\x89PNG\r\n\x1a\n"


_REFERENCING = ("src", "href", "srcset", "action", "data", "poster", "xlink:href", "formaction")


@pytest.mark.parametrize("kind", list(EXPECTED))
def test_the_page_is_one_file_with_no_external_reference(kind, report, parse):
    text = report(kind)
    assert text.startswith("<!DOCTYPE html>") and text.rstrip().endswith("</html>")
    page = parse(text)
    tags = {t for t, _ in page.tags}
    assert not tags & {"script", "link", "iframe", "object", "embed", "base", "form", "audio"}
    for tag, attrs in page.tags:
        for name, value in attrs.items():
            if name in _REFERENCING:
                ok = value.startswith("#") or value.startswith("data:image/png;base64,")
                assert ok, f"<{tag} {name}={value[:60]!r}>"
        assert not (tag == "meta" and "http-equiv" in attrs), attrs
        assert "style" not in attrs or "url(" not in attrs["style"]
    assert page.styles and all("@import" not in s and "url(" not in s for s in page.styles)
    assert all("http" not in s for s in page.styles)
    anchors = {a["href"][1:] for t, a in page.tags if t == "a"}
    assert anchors == set(page.sections)  # the contents point at the sections


def test_print_rules_keep_figures_and_rows_whole():
    printed = STYLE_SHEET[STYLE_SHEET.index("@media print") :]
    rule = re.search(r"([^{}]*)\{\s*break-inside: avoid;\s*page-break-inside: avoid;", printed)
    assert rule and {"figure", "tr"} <= {s.strip() for s in rule[1].split(",")}
    assert "nav.toc { display: none; }" in printed


def _rows(page, key):
    return page.sections[key]["rows"]


def test_launch_source_table_is_the_dataset_in_g(launch_ds, report, parse):
    page = parse(report("launch_ds"))
    rows = _rows(page, "sources")
    header = rows[0]
    assert header[:2] == ["location", "source"] and header[2].endswith("[g]")
    rms_var = launch_ds["rms_acceleration"]  # the launch Dataset's own RMS per source
    assert header[3] == f"{rms_var.attrs['long_name']} [g]"
    body = {(r[0], r[1]): r[2:] for r in rows[1:]}
    assert len(body) == len(SENSORS) * (launch_ds.sizes["source"] + 1)
    for loc in SENSORS:
        for src in launch_ds["source"].values:
            peak, rms = body[loc, str(src)][:2]
            assert _close(
                peak, float(launch_ds["peak_acceleration"].sel(source=src, location=loc)) / GRAVITY
            )
            assert _close(rms, float(rms_var.sel(source=src, location=loc)) / GRAVITY)
        total = launch_ds["combined_acceleration"].sel(location=loc).values
        peak, rms = body[loc, launch_ds["combined_acceleration"].attrs["long_name"]][:2]
        assert _close(peak, float(np.nanmax(np.abs(total))) / GRAVITY)


def test_launch_spectra_table_is_the_dataset(launch_ds, report, parse):
    """The combined SRS [g] and maximax PSD [g²/Hz] at each point: the table's largest values
    and their frequencies are the Dataset's."""
    rows = _rows(parse(report("launch_ds")), "spectra")
    assert rows[0][1:] == ["largest SRS [g]", "at [Hz]", "largest PSD [g²/Hz]", "at [Hz]"]
    for row in rows[1:]:
        srs = launch_ds["combined_srs"].sel(location=row[0])
        psd = launch_ds["combined_maximax_psd"].sel(location=row[0])
        assert _close(row[1], float(srs.max()) / GRAVITY)
        assert _close(row[2], float(srs["frequency"][np.argmax(srs.values)]))
        assert _close(row[3], float(psd.max()) / GRAVITY**2)
        assert _close(row[4], float(psd["psd_frequency"][np.argmax(psd.values)]))
    assert len(rows) == 1 + launch_ds.sizes["location"]


def test_launch_wheel_table_is_the_dataset(launch_ds, report, parse):
    rows = _rows(parse(report("launch_ds")), "wheel-loads")
    assert rows[0][:4] == ["wheel", "static [N]", "min [N]", "max [N]"]
    for row in rows[1:]:
        load = launch_ds["wheel_load"].sel(wheel=row[0]).values
        assert _close(row[1], float(launch_ds["static_wheel_load"].sel(wheel=row[0])))
        assert _close(row[2], float(np.nanmin(load))) and _close(row[3], float(np.nanmax(load)))
        off = float(np.mean(launch_ds["contact_active"].sel(wheel=row[0]).values < 0.5))
        assert abs(float(row[5]) - 100 * off) <= 0.05 + 1e-9


def test_beam_extremes_are_the_dataset(beam_ds, report, parse):
    rows = _rows(parse(report("beam_ds")), "beam-response")
    deflection = beam_ds["midspan_deflection"].values * 1e3  # mm
    first = rows[1]
    assert first[0] == "mid-span deflection" and first[2] == "mm"
    assert _close(first[3], deflection.min()) and _close(first[5], deflection.max())
    force = beam_ds["contact_force"].isel(vehicle=0).values
    row = next(r for r in rows if r[0] == beam_ds["contact_force"].attrs["long_name"])
    assert _close(row[3], force.min()) and _close(row[5], force.max())


def test_modes_table_lists_every_mode_with_its_reference(beam_modes_ds, report, parse):
    rows = _rows(parse(report("beam_modes_ds")), "modes")
    assert rows[0][:3] == [
        "mode",
        "natural frequency [Hz]",
        beam_modes_ds["analytic_frequency_hz"].attrs["long_name"] + " [Hz]",
    ]
    assert len(rows) == 1 + beam_modes_ds.sizes["mode"]
    for row, f in zip(rows[1:], beam_modes_ds["frequency_hz"].values, strict=True):
        assert _close(row[1], f)


def test_sensitivity_ranking_is_the_exact_ishigami_order(sobol_ds, report, parse):
    """Exact Ishigami ST = (0.5576, 0.4424, 0.2437): x1, x2, x3; the cells show the estimates
    and bounds of the Dataset to three significant digits."""
    rows = _rows(parse(report("sobol_ds")), "sensitivity")
    assert rows[0] == ["output", "rank", "input", "ST [low, high]", "S1 [low, high]"]
    assert [r[2] for r in rows[1:]] == ["x1", "x2", "x3"]
    for row in rows[1:]:
        numbers = [float(v) for v in re.findall(r"-?\d+\.?\d*(?:e-?\d+)?", row[3])]
        want = [float(sobol_ds[n].sel(input=row[2])) for n in ("ST", "ST_low", "ST_high")]
        assert all(_close(str(g), w, 5e-3) for g, w in zip(numbers, want, strict=True))


def test_aggregated_indices_and_outputs_are_shown(sobol_time_ds, report, parse):
    page = parse(report("sobol_time_ds"))
    text = page.section_text("sensitivity")
    assert "Aggregated over time / frequency" in text
    outputs = {r[0] for r in _rows(page, "sensitivity")[1:]}
    assert {
        "location = gimbal, time = 0.1",
        "location = nose, time = 1.0",
        "location = nose",
    } <= outputs


def test_pce_quality_table(pce_ds, report, parse):
    page = parse(report("pce_ds"))
    rows = _rows(page, "surrogate")
    assert {"loo_error", "n_terms", "degree"} <= {v for v in pce_ds.data_vars}
    head = rows[0]
    assert any("leave-one-out" in h for h in head) and len(rows) == 2
    if bool(pce_ds["loo_large"]):
        assert "their bounds miss the truncation error" in page.section_text("surrogate")


def test_provenance_inputs_and_versions(launch_ds, report, parse):
    page = parse(report("launch_ds"))
    inputs = dict((r[0], r[1]) for r in _rows(page, "inputs")[1:])
    case = json.loads(launch_ds.attrs["case_json"])
    assert inputs["solver.time_step"] == "0.002" and inputs["case.name"] == case["case"]["name"]
    assert inputs["rails.kind"] == "sine"
    versions = {r[0]: r[1:] for r in _rows(page, "versions")[1:]}
    assert list(versions) == ["rpvuq", "numpy", "scipy", "xarray", "matplotlib"]
    assert versions["rpvuq"] == [launch_ds.attrs["rpvuq_version"], rpvuq.__version__]
    for package in ("numpy", "scipy", "xarray"):  # recorded by rpvuq.study.provenance
        assert versions[package] == [launch_ds.attrs[f"{package}_version"]] * 2
    assert versions["matplotlib"] == ["not recorded", importlib.metadata.version("matplotlib")]
    contents = {r[0]: r[4] for r in _rows(page, "contents")[1:]}
    assert set(contents) == set(launch_ds.data_vars)
    assert contents["acceleration"] == "Acceleration histories"


DESCRIPTION = 'Rails <script>alert("x")</script> & <b>bold</b>\n\nsecond "paragraph"'


@pytest.mark.parametrize("where", ["attr", "case_json"])
def test_case_text_is_escaped(where, beam_ds, parse):
    """The case's text (here on the beam case's attrs, without its figures) appears as text."""
    ds = xr.Dataset(
        {"load": ("vehicle", [1.0], {"units": "N", "long_name": "load <u>of</u> the vehicle"})},
        coords={"vehicle": ["<i>car</i> & co"]},
        attrs=dict(beam_ds.attrs),
    )
    if where == "attr":
        ds.attrs["case_description"] = DESCRIPTION
    else:
        case = json.loads(ds.attrs["case_json"])
        case["case"]["description"] = DESCRIPTION
        ds.attrs["case_json"] = json.dumps(case)
    ds.attrs["case_name"] = "</title><script>x()</script>"
    ds.attrs["note"] = "<img src=http://example.com/x.png>"
    text = build_report(ds, title="A <b>title</b> & more", dpi=DPI)
    page = parse(text)
    assert not {t for t, _ in page.tags} & {"script", "b", "i", "u", "img"}
    words = "".join(page.text)
    assert 'Rails <script>alert("x")</script> & <b>bold</b>' in words
    assert 'second "paragraph"' in words and "A <b>title</b> & more" in words
    assert "<img src=http://example.com/x.png>" in words and "load <u>of</u> the vehicle" in words
    assert "&lt;script&gt;" in text and "&amp;" in text
    assert "Description" in page.section_text("summary")
    if where == "case_json":  # the inputs table shows it as text too
        inputs = dict((r[0], r[1]) for r in page.sections["inputs"]["rows"][1:])
        assert inputs["case.description"] == DESCRIPTION


def test_a_dataset_without_description_says_so(beam_ds, report, parse):
    assert "The case has no description." in parse(report("beam_ds")).section_text("summary")


LOCATIONS = ["gimbal", "nose"]


def _six_source_launch() -> xr.Dataset:
    """The launch Dataset as the six-source study is to write it (synthetic numbers)."""
    rng = np.random.default_rng(6)
    t = np.linspace(0.0, 0.7, 141)
    acc = rng.normal(0.0, 3.0, (len(SOURCES), len(LOCATIONS), t.size))
    a = {"units": "m/s^2"}
    return xr.Dataset(
        {
            "acceleration": (("source", "location", "time"), acc, {**a, "long_name": "z acc"}),
            "combined_acceleration": (
                ("location", "time"),
                np.sqrt((acc**2).sum(0)),
                {**a, "long_name": "combined acceleration"},
            ),
            "peak_acceleration": (
                ("source", "location"),
                np.abs(acc).max(-1),
                {**a, "long_name": "peak"},
            ),
            "rms_acceleration": (
                ("source", "location"),
                np.sqrt((acc**2).mean(-1)),
                {**a, "long_name": "RMS"},
            ),
            "band_psd": ("frequency", np.ones(5), {"units": "m2/s4/Hz", "long_name": "band"}),
        },
        coords={"source": list(SOURCES), "location": LOCATIONS, "time": t},
        attrs={"synthetic": 1, "event_pin_break": 0.05, "event_release": 0.65, "band": "0-500"},
    )


def test_six_sources_combined_acceleration_and_unknown_variables(parse):
    ds = _six_source_launch()
    page = parse(build_report(ds, dpi=DPI))
    assert set(page.sections) == {*ALWAYS, "sources", "histories"}
    rows = _rows(page, "sources")
    assert rows[0][2:] == ["peak [g]", "RMS [g]"]  # the Dataset's RMS, not recomputed
    assert len(rows) == 1 + len(LOCATIONS) * (len(SOURCES) + 1)
    combined = [r for r in rows if r[1] == "combined acceleration"]
    assert len(combined) == len(LOCATIONS)
    for row in combined:
        c = ds["combined_acceleration"].sel(location=row[0]).values
        assert _close(row[2], float(np.abs(c).max()) / GRAVITY)
        assert _close(row[3], float(np.sqrt(np.mean(c**2))) / GRAVITY)
    text = page.section_text("histories")
    assert "pin break (0.05 s)" in text and "release (0.65 s)" in text
    contents = {r[0]: r[4] for r in _rows(page, "contents")[1:]}
    assert contents["band_psd"] == "not shown"
    assert "Synthetic data" in page.section_text("summary")


def test_an_unknown_or_empty_dataset_still_reports(parse):
    ds = xr.Dataset({"foo": ("x", [1.0, 2.0], {"units": "m", "long_name": "foo"})})
    page = parse(build_report(ds, dpi=DPI))
    assert list(page.sections) == list(ALWAYS)
    assert "carries no case" in page.section_text("inputs")
    page = parse(build_report(xr.Dataset(), dpi=DPI))
    assert list(page.sections) == list(ALWAYS)


@pytest.mark.parametrize(
    ("args", "word"),
    [(("not a dataset",), "ds"), ((xr.Dataset(),), "title"), ((xr.Dataset(),), "dpi")],
)
def test_bad_arguments_are_config_errors(args, word):
    kwargs = {"title": 3} if word == "title" else {"dpi": 0} if word == "dpi" else {}
    with pytest.raises(ConfigError, match=word):
        build_report(*args, **kwargs)


def test_many_inputs_and_outputs_are_cut_and_the_page_says_so(sobol_time_ds, monkeypatch, parse):
    """With the caps lowered (2 inputs of 3, 1 output of 4 per family) only the most important
    inputs of the first output are drawn and listed, and the notes say how many there are."""
    from rpvuq.report import sensitivity

    monkeypatch.setattr(sensitivity, "MAX_RANKED", 2)
    monkeypatch.setattr(sensitivity, "MAX_OUTPUTS", 1)
    page = parse(build_report(sobol_time_ds, dpi=DPI))
    rows = page.sections["sensitivity"]["rows"]
    ranked = [r for r in rows if r[0] == "location = gimbal, time = 0.1"]
    assert [r[1] for r in ranked] == ["1", "2"]
    order = sobol_time_ds["ST"].sel(location="gimbal", time=0.1).to_series()
    assert [r[2] for r in ranked] == list(order.sort_values(ascending=False).index[:2])
    text = page.section_text("sensitivity")
    assert "3 inputs; the 2 most important per output are shown." in text
    assert "4 outputs; the first 1 are shown" in text
    assert page.sections["sensitivity"]["images"] == 2
