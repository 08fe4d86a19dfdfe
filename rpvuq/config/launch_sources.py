"""The ``[sources]`` and ``[analysis]`` tables of a ``launch`` case: the six sources, each with
its model's parameters and an ``enabled`` switch, and the analysis band they share.

A source is given either as a boolean (``[sources] engine = true``, the form of earlier case
files: the source with its default parameters) or as a table ``[sources.<name>]`` with
``enabled`` (default true inside a table) and the source's parameters. A source not mentioned
keeps today's behaviour: ``track_unevenness`` and ``launcher_feedback`` on, the other four off.

Keys, defaults and ranges (the kernels' defaults; units in brackets)::

    [sources.track_unevenness]  enabled, scale = 1 in [0, 100] (factor on the rails'
                                unevenness R; the feedback it causes scales with it in part)
    [sources.launcher_feedback] enabled
    [sources.initial_transient] enabled, scale = 1 in [0, 100] (factor on the response),
                                pin_strength = 16.9e3 in (0, 1e6] [N], static_friction = 0.02
                                in [0, 1], break_duration = 0 in [0, 0.05] [s] (the pin's load
                                falls linearly to zero over it; 0: at once)
    [sources.release]           enabled, scale = 1 in [0, 100], lift_fraction = 0 in [0, 1],
                                brake_stiffness = 2e5 in (0, 1e9] [N/m], brake_damping = 4e3
                                in [0, 1e7] [N s/m], release_duration = 0 in [0, 0.05] [s],
                                after = 0.1 in (0, 2] [s] (the clock runs on that long after
                                brake contact)
    [sources.engine]            enabled, scale = 1 in [0, 100] (factor on the amplitude: the
                                PSD times scale²), file = bundled base PSD (a CSV of the
                                data/engine format, relative to the case file), low_hz = 5 in
                                [0, 100] [Hz], seed = 0 (>= 0)
    [sources.rocket_exhaust]    enabled, scale = 1 in [0, 100] (factor on the amplitude, as
                                the engine's), efficiency = 0.006 in (0, 0.1],
                                exhaust_velocity = 2200 in (0, 1e4] [m/s], directivity = 1
                                in (0, 8], correlation = "diffuse" | "exponential"
                                (correlation_length [m] > 0) | "full" | "propagating" |
                                "independent", seed = 1 (>= 0)
    [analysis]                  band_hz = 500 in (0, 2000] [Hz] (the band 0-band_hz of every
                                source), max_frequency_hz = 2 band_hz (the mode cut-off of the
                                transient and random sources, >= 2 band_hz), peak_method =
                                "der_kiureghian" | "vanmarcke" | "davenport", srs_q = 10 in
                                [0.5, 1000], srs_low_hz = 5 in (0, band_hz) [Hz],
                                qualification_srs = CSV (optional), psd_window = 0.2 (or
                                the clock if shorter) in [10/band_hz, 10] [s] (and at most the
                                clock, checked when it is built), psd_overlap = 0.5 in [0, 0.9],
                                qualification_psd = CSV (optional)
"""

from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from rpvuq.config.cases import CaseInfo, case_file
from rpvuq.config.rules import (
    Bool,
    Choice,
    Integer,
    Real,
    Text,
    bad_type,
    out_of_range,
    read_table,
)
from rpvuq.constants import SOURCES
from rpvuq.errors import ConfigError

__all__ = [
    "EXHAUST_CORRELATIONS",
    "LAUNCH_PEAK_METHODS",
    "LAUNCH_SOURCES",
    "PSD_BINS_IN_BAND",
    "PSD_WINDOW_DEFAULT",
    "PSD_WINDOW_MAX",
    "AnalysisSpec",
    "EngineSpec",
    "FeedbackSpec",
    "InitialTransientSpec",
    "LaunchSourcesSpec",
    "ReleaseSpec",
    "RocketExhaustSpec",
    "TrackUnevennessSpec",
    "read_analysis",
    "read_sources",
]

#: Sources a launch case can switch on (``[sources]``), in the Dataset's order.
LAUNCH_SOURCES = SOURCES
#: Sources on when a case does not mention them (the launch as it was before the other four).
_ON_BY_DEFAULT = ("track_unevenness", "launcher_feedback")
#: Peak-factor methods of the random sources (:data:`rpvuq.spectral.PEAK_METHODS`).
LAUNCH_PEAK_METHODS = ("der_kiureghian", "vanmarcke", "davenport")
#: Spatial correlation models of the exhaust pressure (:mod:`rpvuq.excitation.exhaust`).
EXHAUST_CORRELATIONS = ("diffuse", "exponential", "independent", "full", "propagating")

#: Fewest bins of the maximax PSD (spacing 1/psd_window) across the analysis band.
PSD_BINS_IN_BAND = 10
#: Longest accepted ``analysis.psd_window`` [s] (before the clock is known).
PSD_WINDOW_MAX = 10.0
#: ``analysis.psd_window`` when the case gives none [s] (the whole clock if shorter).
PSD_WINDOW_DEFAULT = 0.2

_SCALE = (Real(0.0, 100.0), 1.0)
_SEED = Integer(0, 2**63 - 1)
_FILE = Text(__import__("re").compile(r".+"), "a file path")


@dataclass(frozen=True)
class TrackUnevennessSpec:
    """``[sources.track_unevenness]``: ``scale`` multiplies the rails' unevenness."""

    enabled: bool = True
    scale: float = 1.0


@dataclass(frozen=True)
class FeedbackSpec:
    """``[sources.launcher_feedback]``: the launcher's flexibility fed back (coupled minus
    rigid-rail response)."""

    enabled: bool = True


@dataclass(frozen=True)
class InitialTransientSpec:
    """``[sources.initial_transient]``: thrust build-up against the shear pin, its break, the
    start (:func:`rpvuq.excitation.transient.initial_transient`, free formulation)."""

    enabled: bool = False
    scale: float = 1.0
    pin_strength: float = 16.9e3
    static_friction: float = 0.02
    break_duration: float = 0.0


@dataclass(frozen=True)
class ReleaseSpec:
    """``[sources.release]``: brake, the RPV leaving the arms, free flight
    (:func:`rpvuq.excitation.release.release`, free formulation)."""

    enabled: bool = False
    scale: float = 1.0
    lift_fraction: float = 0.0
    brake_stiffness: float = 2.0e5
    brake_damping: float = 4.0e3
    release_duration: float = 0.0
    after: float = 0.1


@dataclass(frozen=True)
class EngineSpec:
    """``[sources.engine]``: engine force PSD by the inverse, stationary response
    (:func:`rpvuq.excitation.engine.engine_response`) and a seeded realisation."""

    enabled: bool = False
    scale: float = 1.0
    file: Path | None = None
    low_hz: float = 5.0
    seed: int = 0


@dataclass(frozen=True)
class RocketExhaustSpec:
    """``[sources.rocket_exhaust]``: jet noise on the RPV surface while the rockets burn
    (:func:`rpvuq.excitation.exhaust.exhaust_response`) and a seeded realisation; ``scale``
    multiplies its amplitude (history, RMS and expected peak; the pressure PSD times scale²)."""

    enabled: bool = False
    scale: float = 1.0
    efficiency: float = 0.006
    exhaust_velocity: float = 2200.0
    directivity: float = 1.0
    correlation: str = "diffuse"
    correlation_length: float | None = None
    seed: int = 1


_SPECS = {
    "track_unevenness": TrackUnevennessSpec,
    "launcher_feedback": FeedbackSpec,
    "initial_transient": InitialTransientSpec,
    "release": ReleaseSpec,
    "engine": EngineSpec,
    "rocket_exhaust": RocketExhaustSpec,
}
_RULES = {
    "track_unevenness": {"scale": _SCALE},
    "launcher_feedback": {},
    "initial_transient": {
        "scale": _SCALE,
        "pin_strength": (Real(0.0, 1e6, lo_open=True, unit="N"), 16.9e3),
        "static_friction": (Real(0.0, 1.0), 0.02),
        "break_duration": (Real(0.0, 0.05, unit="s"), 0.0),
    },
    "release": {
        "scale": _SCALE,
        "lift_fraction": (Real(0.0, 1.0), 0.0),
        "brake_stiffness": (Real(0.0, 1e9, lo_open=True, unit="N/m"), 2.0e5),
        "brake_damping": (Real(0.0, 1e7, unit="N s/m"), 4.0e3),
        "release_duration": (Real(0.0, 0.05, unit="s"), 0.0),
        "after": (Real(0.0, 2.0, lo_open=True, unit="s"), 0.1),
    },
    "engine": {
        "scale": _SCALE,
        "file": (_FILE, None),
        "low_hz": (Real(0.0, 100.0, unit="Hz"), 5.0),
        "seed": (_SEED, 0),
    },
    "rocket_exhaust": {
        "scale": _SCALE,
        "efficiency": (Real(0.0, 0.1, lo_open=True), 0.006),
        "exhaust_velocity": (Real(0.0, 1e4, lo_open=True, unit="m/s"), 2200.0),
        "directivity": (Real(0.0, 8.0, lo_open=True), 1.0),
        "correlation": (Choice(EXHAUST_CORRELATIONS), "diffuse"),
        "correlation_length": (Real(0.0, 1e3, lo_open=True, unit="m"), None),
        "seed": (_SEED, 1),
    },
}


@dataclass(frozen=True)
class LaunchSourcesSpec:
    """The ``[sources]`` table: one spec per source (module docstring).

    Attributes
    ----------
    track_unevenness, launcher_feedback, initial_transient, release, engine, rocket_exhaust
        The sources' specs (each with ``enabled``).
    """

    track_unevenness: TrackUnevennessSpec = TrackUnevennessSpec()
    launcher_feedback: FeedbackSpec = FeedbackSpec()
    initial_transient: InitialTransientSpec = InitialTransientSpec()
    release: ReleaseSpec = ReleaseSpec()
    engine: EngineSpec = EngineSpec()
    rocket_exhaust: RocketExhaustSpec = RocketExhaustSpec()

    @property
    def names(self) -> tuple[str, ...]:
        """The enabled sources, in :data:`LAUNCH_SOURCES` order."""
        return tuple(s for s in LAUNCH_SOURCES if getattr(self, s).enabled)

    def to_dict(self) -> dict[str, Any]:
        """The TOML-style ``[sources]`` mapping (a table per source)."""
        out = {}
        for name in LAUNCH_SOURCES:
            spec = getattr(self, name)
            table = {}
            for f in fields(spec):
                value = getattr(spec, f.name)
                if value is not None:
                    table[f.name] = str(value) if isinstance(value, Path) else value
            out[name] = table
        return out


def _read_source(name: str, value: Any, base_dir: Path, info: CaseInfo):
    path = f"sources.{name}"
    if isinstance(value, bool):
        return _SPECS[name](enabled=value)
    if not isinstance(value, Mapping):
        raise bad_type(path, value, f"true, false or a table [{path}]")
    rules = {"enabled": (Bool(), True), **_RULES[name]}
    values = read_table(value, path, rules)
    if values.get("file") is not None:
        values["file"] = case_file(values["file"], base_dir, f"{path}.file", info)
    if name == "rocket_exhaust":
        exponential = values["correlation"] == "exponential"
        if exponential and values["correlation_length"] is None:
            raise ConfigError(
                f"{path}.correlation_length: missing: expected a number in (0, 1000] [m] "
                "with correlation = 'exponential'"
            )
        if not exponential and values["correlation_length"] is not None:
            raise ConfigError(
                f"{path}.correlation_length = {values['correlation_length']:g}: not used by "
                f"correlation = {values['correlation']!r}; remove it"
            )
    return _SPECS[name](**values)


def read_sources(data: Any, base_dir: Path, info: CaseInfo) -> LaunchSourcesSpec:
    """The ``[sources]`` table (module docstring); at least one source must be on."""
    data = {} if data is None else data
    if not isinstance(data, Mapping):
        raise bad_type("sources", data, "a table [sources]")
    unknown = sorted(set(data) - set(LAUNCH_SOURCES))
    if unknown:
        raise ConfigError(
            ", ".join(f"sources.{k}" for k in unknown)
            + ": unknown key; accepted keys of sources: "
            + ", ".join(LAUNCH_SOURCES)
        )
    specs = {
        name: _read_source(name, data[name], base_dir, info)
        for name in LAUNCH_SOURCES
        if name in data
    }
    spec = LaunchSourcesSpec(**specs)
    if not spec.names:
        raise ConfigError(
            "sources: every source is off; expected at least one of " + ", ".join(LAUNCH_SOURCES)
        )
    return spec


@dataclass(frozen=True)
class AnalysisSpec:
    """The ``[analysis]`` table.

    Attributes
    ----------
    band_hz : float
        Top of the analysis band 0-band_hz [Hz] of every source, in (0, 2000]; default 500 (the
        study's engine and exhaust band).
    max_frequency_hz : float or None
        Mode cut-off [Hz] of the transient and random sources' mode sets, >= 2 band_hz; default
        (None) 2 band_hz.
    peak_method : str
        Peak factor of the random sources' expected peaks; default ``"der_kiureghian"``.
    srs_q : float
        Quality factor of the shock response spectra, in [0.5, 1000]; default 10.
    srs_low_hz : float
        Lowest SRS frequency [Hz], in (0, band_hz); default 5 (the SRS runs in 1/12 octaves
        to the band's top, or to 1/(8 solver.time_step) if lower).
    qualification_srs : Path or None
        A qualification SRS (CSV ``frequency_hz, acceleration`` [Hz, m/s²], relative to the
        case file) the combined SRS is compared with (``srs_margin_db``).
    psd_window : float or None
        Duration [s] of the sliding windows of the maximax PSD, in [10/band_hz, 10] (at least
        10 bins of ``1/psd_window`` across the band) and at most the launch clock (checked by
        :func:`rpvuq.study.launch_srs.psd_window` once the clock is built). Default (None):
        :data:`PSD_WINDOW_DEFAULT` = 0.2 s, or the whole clock if that is shorter: a 5 Hz
        resolution (the SRS's lowest frequency and the engine's band start; the first elastic
        modes are 3.6-9.3 Hz) and 8 windows over the 0.87 s clock of the reference launch.
    psd_overlap : float
        Least overlap of neighbouring windows, a fraction in [0, 0.9]; default 0.5 (the usual
        choice for the Hann taper, which weights the windows' ends down).
    qualification_psd : Path or None
        A qualification PSD (CSV ``frequency_hz, psd`` [Hz, (m/s²)²/Hz], relative to the case
        file) the combined maximax PSD is compared with (``psd_margin_db``).
    """

    band_hz: float = 500.0
    max_frequency_hz: float | None = None
    peak_method: str = "der_kiureghian"
    srs_q: float = 10.0
    srs_low_hz: float = 5.0
    qualification_srs: Path | None = None
    psd_window: float | None = None
    psd_overlap: float = 0.5
    qualification_psd: Path | None = None

    @property
    def mode_cutoff_hz(self) -> float:
        """The mode cut-off in use [Hz]."""
        return 2.0 * self.band_hz if self.max_frequency_hz is None else self.max_frequency_hz


def read_analysis(data: Any, base_dir: Path, info: CaseInfo) -> AnalysisSpec:
    """The ``[analysis]`` table (:class:`AnalysisSpec`)."""
    rules = {
        "band_hz": (Real(0.0, 2000.0, lo_open=True, unit="Hz"), 500.0),
        "max_frequency_hz": (Real(0.0, 1e4, lo_open=True, unit="Hz"), None),
        "peak_method": (Choice(LAUNCH_PEAK_METHODS), "der_kiureghian"),
        "srs_q": (Real(0.5, 1000.0), 10.0),
        "srs_low_hz": (Real(0.0, 2000.0, lo_open=True, unit="Hz"), 5.0),
        "qualification_srs": (_FILE, None),
        "psd_window": (Real(0.0, PSD_WINDOW_MAX, lo_open=True, unit="s"), None),
        "psd_overlap": (Real(0.0, 0.9), 0.5),
        "qualification_psd": (_FILE, None),
    }
    values = read_table({} if data is None else data, "analysis", rules)
    if values["srs_low_hz"] >= values["band_hz"]:
        raise out_of_range(
            "analysis.srs_low_hz",
            values["srs_low_hz"],
            f"a number in (0, {values['band_hz']:g}) [Hz] (below analysis.band_hz)",
        )
    for key in ("qualification_srs", "qualification_psd"):
        if values[key] is not None:
            values[key] = case_file(values[key], base_dir, f"analysis.{key}", info)
    shortest = PSD_BINS_IN_BAND / values["band_hz"]
    if values["psd_window"] is not None and values["psd_window"] < shortest * (1.0 - 1e-12):
        raise out_of_range(
            "analysis.psd_window",
            values["psd_window"],
            f"a duration in [{shortest:g}, {PSD_WINDOW_MAX:g}] [s] (at least "
            f"{PSD_BINS_IN_BAND} bins of 1/psd_window across the band 0-analysis.band_hz)",
        )
    top = values["max_frequency_hz"]
    if top is not None and top < 2.0 * values["band_hz"]:
        raise out_of_range(
            "analysis.max_frequency_hz",
            top,
            f"a number in [{2.0 * values['band_hz']:g}, 10000] [Hz] (at least 2 x "
            "analysis.band_hz: the band-limited transients converge from there on)",
        )
    return AnalysisSpec(**values)
