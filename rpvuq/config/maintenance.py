"""The ``maintenance`` case: which rail portions to maintain, how much it helps, how sure.

A maintenance case names a base ``launch`` case (its rails: measured, random or sine, with the
track unevenness source on), cuts the rails into segments, and treats each segment's unevenness
as uncertain (a gain on it, uniform in [1 − variation, 1 + variation]). Keys::

    [case]          kind = "maintenance", name
    [base]          case = "launch.toml" (relative to this file)
    [segments]      length in [0.25, 16] [m] = 1.0; rails = the six rails (a subset may be
                    named); variation in [0, 1) = 0.3
    [method]        samples: base samples of the Sobol design, a power of 2 in [16, 2^16] = 256;
                    seed >= 0 = 0; bootstrap in [0, 10000] = 200; confidence in (0, 1) = 0.95;
                    draws: Monte Carlo draws of the what-if predictions in [256, 2^20] = 4096;
                    interval = "percentile" | "bca" = "percentile" (the bootstrap intervals:
                    of the indices, and of the predicted means over the draws)
    [qualification] levels = {location = allowable peak [m/s²], ...} (sensor points);
                    probability in (0, 1) = 0.9: each point must stay below its level with it
    [[whatif]]      name (text), segments = ["rail:index", ...], and either gain in [0, 1]
                    = 0.3 (a grinding factor on the segments' unevenness) or profile = "FILE"
                    (a rail CSV, the ``data/rails`` format, relative to this file: the
                    segments run on its profile instead; each named segment's rail needs a
                    column, sampled over the segment and the joining ramps, segment length
                    / 20 either side, within the launcher)
    [recommend]     gain in [0, 1] = 0.3 (the grinding factor searched with);
                    max_segments in [1, 1000] = 12; budget in [1, 10^7] = 20000: the most
                    subsets the exact search evaluates after its greedy start
"""

import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from rpvuq.config.cases import (
    Case,
    CaseInfo,
    case_file,
    read_base_case,
    read_top_level,
    register_case_kind,
)
from rpvuq.config.rules import (
    REQUIRED,
    Choice,
    Deferred,
    Integer,
    Real,
    Text,
    bad_type,
    read_table,
)
from rpvuq.constants import LAUNCHER_LENGTH, RAILS, SENSORS
from rpvuq.errors import ConfigError
from rpvuq.errors import show_value as _show
from rpvuq.excitation.rail_profiles import read_rail_csv
from rpvuq.excitation.rail_segments import segment_edges

__all__ = ["MaintenanceCase", "WhatIf"]

_NAME = Text(re.compile(r".{1,200}"), "a label of at most 200 characters")
_SEGMENT = re.compile(r"([a-z_]+):(\d+)")


@dataclass(frozen=True)
class WhatIf:
    """One ``[[whatif]]`` option: grind ``segments`` ((rail, index) pairs) by ``gain``, or, with
    a ``profile`` file, replace their unevenness by that file's (``gain`` is then 0: nothing of
    the old profile is left on them)."""

    name: str
    segments: tuple[tuple[str, int], ...]
    gain: float
    profile: Path | None = None

    def describe(self) -> str:
        """What the option does, in a few words."""
        names = ", ".join(f"{r}:{s}" for r, s in self.segments)
        if self.profile is not None:
            return f"replace {names} by the profile of {self.profile.name}"
        return f"grind {names} to {self.gain:g}"


def _segments_of(value: Any, path: str, rails: tuple[str, ...], n: int):
    if not isinstance(value, list) or not value:
        raise bad_type(path, value, "a non-empty list of 'rail:index' strings")
    out = []
    for i, item in enumerate(value):
        match = _SEGMENT.fullmatch(item) if isinstance(item, str) else None
        if match is None or match.group(1) not in rails or int(match.group(2)) >= n:
            raise ConfigError(
                f"{path}[{i}] = {_show(item)} is not accepted: expected 'rail:index' with a rail "
                f"of {rails} and an index in [0, {n - 1}]"
            )
        out.append((match.group(1), int(match.group(2))))
    if len(set(out)) != len(out):
        raise ConfigError(f"{path}: a segment is named twice")
    return tuple(out)


@register_case_kind
@dataclass(frozen=True)
class MaintenanceCase(Case):
    """A ``maintenance`` case (module docstring)."""

    KIND: ClassVar[str] = "maintenance"
    STUDY: ClassVar[str] = "rpvuq.uq.maintenance"
    _TABLES: ClassVar[tuple[str, ...]] = (
        "case",
        "base",
        "segments",
        "method",
        "qualification",
        "whatif",
        "recommend",
    )

    case: CaseInfo
    base: Any
    base_file: Path
    segment_length: float
    rails: tuple[str, ...]
    variation: float
    samples: int
    seed: int
    bootstrap: int
    confidence: float
    draws: int
    interval: str
    levels: dict
    probability: float
    whatifs: tuple[WhatIf, ...]
    recommend_gain: float
    max_segments: int
    budget: int
    source_path: Path | None
    base_dir: Path

    @property
    def n_segments(self) -> int:
        """Segments per rail (the last one may reach past the launcher's end)."""
        return int(-(-LAUNCHER_LENGTH // self.segment_length))

    @classmethod
    def from_dict(
        cls,
        data: Mapping,
        *,
        base_dir: Path,
        source_path: Path | None = None,
        allow_external_files: bool = False,
    ) -> "MaintenanceCase":
        """Validate a parsed ``maintenance`` mapping (see :func:`rpvuq.config.parse_case`)."""
        info = read_top_level(cls, data, allow_external_files)
        base_dir = Path(base_dir)
        base, base_file = read_base_case(data, base_dir, info)
        if base.contact.scenario != "running_only" and base.contact.method != "large_mass":
            raise ConfigError(
                f"base.case: contact.scenario = {_show(base.contact.scenario)} is not accepted "
                "with spring contact: the segment basis needs a response linear in the rails, "
                "and the up-stops' clearance and the unilateral wheels make it piecewise linear; "
                "accepted: 'running_only' (or contact.method = 'large_mass')"
            )
        if not base.sources.track_unevenness.enabled or base.rails.kind == "smooth":
            raise ConfigError(
                "base.case: its rails are smooth or its track_unevenness source is off; a "
                "maintenance study needs uneven rails"
            )
        seg = read_table(data.get("segments", {}), "segments", _SEGMENT_RULES)
        rails = seg["rails"]
        if rails is None:
            rails = RAILS
        elif (
            not isinstance(rails, list)
            or not rails
            or any(r not in RAILS for r in rails)
            or len(set(rails)) != len(rails)
        ):
            raise bad_type("segments.rails", rails, f"a list of distinct rails of {RAILS}")
        rails = tuple(r for r in RAILS if r in rails)
        method = read_table(data.get("method", {}), "method", _METHOD_RULES)
        if method["samples"] & (method["samples"] - 1):
            raise ConfigError(
                f"method.samples = {method['samples']}: expected a power of 2 (Sobol design)"
            )
        qual = read_table(data.get("qualification", {}), "qualification", _QUAL_RULES)
        levels = _levels(qual["levels"])
        n = int(-(-LAUNCHER_LENGTH // seg["length"]))
        whatifs = tuple(
            _whatif(entry, f"whatif[{i}]", rails, n, seg["length"], base_dir, info)
            for i, entry in enumerate(data.get("whatif", []))
        )
        rec = read_table(data.get("recommend", {}), "recommend", _RECOMMEND_RULES)
        return cls(
            case=info,
            base=base,
            base_file=base_file,
            segment_length=seg["length"],
            rails=rails,
            variation=seg["variation"],
            samples=method["samples"],
            seed=method["seed"],
            bootstrap=method["bootstrap"],
            confidence=method["confidence"],
            draws=method["draws"],
            interval=method["interval"],
            levels=levels,
            probability=qual["probability"],
            whatifs=whatifs,
            recommend_gain=rec["gain"],
            max_segments=rec["max_segments"],
            budget=rec["budget"],
            source_path=source_path,
            base_dir=base_dir,
        )

    def to_dict(self) -> dict[str, Any]:
        """The TOML-style mapping of this case."""
        return {
            "case": self.case.to_dict(),
            "base": {"case": str(self.base_file)},
            "segments": {
                "length": self.segment_length,
                "rails": list(self.rails),
                "variation": self.variation,
            },
            "method": {
                k: getattr(self, k)
                for k in ("samples", "seed", "bootstrap", "confidence", "draws", "interval")
            },
            "qualification": {"levels": dict(self.levels), "probability": self.probability},
            "whatif": [_whatif_dict(w) for w in self.whatifs],
            "recommend": {
                "gain": self.recommend_gain,
                "max_segments": self.max_segments,
                "budget": self.budget,
            },
        }

    def summary(self) -> str:
        """One line describing the case."""
        return (
            f"{self.name}: maintenance of {self.base.name}, {len(self.rails)} rails x "
            f"{self.n_segments} segments of {self.segment_length:g} m "
            f"(gains +-{self.variation:g}), "
            f"{len(self.whatifs)} what-if options, {len(self.levels)} qualification levels; "
            f"{self.launches} launches"
        )

    @property
    def launches(self) -> int:
        """Launches the study takes: one per segment, one with the studied segments flat, one
        with the case's own rails, one per what-if that replaces segments by a profile."""
        replaced = sum(w.profile is not None for w in self.whatifs)
        return len(self.rails) * self.n_segments + 2 + replaced


#: Bootstrap interval methods (those of :mod:`rpvuq.uq.bootstrap`, which config may not import;
#: a test checks that the two agree).
INTERVALS = ("percentile", "bca")

_SEGMENT_RULES = {
    "length": (Real(0.25, LAUNCHER_LENGTH, unit="m"), 1.0),
    "rails": (Deferred(), None),
    "variation": (Real(0.0, 1.0, hi_open=True), 0.3),
}
_METHOD_RULES = {
    "samples": (Integer(16, 2**16), 256),
    "seed": (Integer(0, 2**63 - 1), 0),
    "bootstrap": (Integer(0, 10_000), 200),
    "confidence": (Real(0.0, 1.0, lo_open=True, hi_open=True), 0.95),
    "draws": (Integer(256, 2**20), 4096),
    "interval": (Choice(INTERVALS), "percentile"),
}
_QUAL_RULES = {
    "levels": (Deferred(), {}),
    "probability": (Real(0.0, 1.0, lo_open=True, hi_open=True), 0.9),
}
_RECOMMEND_RULES = {
    "gain": (Real(0.0, 1.0), 0.3),
    "max_segments": (Integer(1, 1000), 12),
    "budget": (Integer(1, 10**7), 20_000),
}


def _levels(value: Any) -> dict:
    if not isinstance(value, Mapping):
        raise bad_type("qualification.levels", value, "a table {location = level [m/s²]}")
    out = {}
    for key, level in value.items():
        if key not in SENSORS:
            raise ConfigError(
                f"qualification.levels.{key}: not a sensor point; accepted: {', '.join(SENSORS)}"
            )
        out[key] = Real(0.0, lo_open=True, unit="m/s^2").check(level, f"qualification.levels.{key}")
    return out


def _whatif(entry: Any, path: str, rails, n, length, base_dir, info) -> WhatIf:
    rules = {
        "name": (_NAME, REQUIRED),
        "segments": (Deferred(), REQUIRED),
        "gain": (Real(0.0, 1.0), 0.3),
        "profile": (_PROFILE_FILE, None),
    }
    values = read_table(entry, path, rules)
    segments = _segments_of(values["segments"], f"{path}.segments", rails, n)
    if values["profile"] is None:
        return WhatIf(values["name"], segments, values["gain"])
    if "gain" in entry:
        raise ConfigError(
            f"{path}: gain and profile both given; accepted: a grinding gain or a replacement "
            "profile"
        )
    key = f"{path}.profile"
    profile = case_file(values["profile"], base_dir, key, info)
    _check_profile(profile, key, segments, length)
    return WhatIf(values["name"], segments, 0.0, profile)


def _check_profile(path: Path, key: str, segments, length: float) -> None:
    """The profile file reads as a rail CSV, has each segment's rail, and samples it over the
    segment and the ramps that join it (length / 20 either side, within the launcher)."""
    try:
        x, columns = read_rail_csv(path)
    except ConfigError as exc:
        raise ConfigError(f"{key}: {exc}") from None
    for rail, k in segments:
        if rail not in columns:
            raise ConfigError(
                f"{key} = '{path.name}': has no column for rail {rail!r} (segment {rail}:{k}); "
                f"its rails: {', '.join(columns) or 'none'}"
            )
        edges = segment_edges(0.0, length, k + 2)[k : k + 2]
        lo = max(edges[0] - length / 20.0, 0.0)
        hi = min(edges[1] + length / 20.0, LAUNCHER_LENGTH)
        valid = x[~np.isnan(columns[rail])]
        if valid.size == 0 or valid[0] > lo + 1e-9 or valid[-1] < hi - 1e-9:
            have = f"[{valid[0]:g}, {valid[-1]:g}] m" if valid.size else "no samples"
            raise ConfigError(
                f"{key} = '{path.name}': rail {rail!r} is sampled over {have}; segment {rail}:{k} "
                f"needs x in [{lo:g}, {hi:g}] m (the segment and its joining ramps)"
            )


def _whatif_dict(w: WhatIf) -> dict:
    out = {"name": w.name, "segments": [f"{r}:{k}" for r, k in w.segments]}
    if w.profile is None:
        out["gain"] = w.gain
    else:
        out["profile"] = str(w.profile)
    return out


_PROFILE_FILE = Text(re.compile(r".{1,4096}", re.DOTALL), "a rail CSV file relative to this file")
