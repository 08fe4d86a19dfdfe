"""Tests of rpvuq.config: case files to validated, frozen case objects.

References are independent of the parser: the bundled cases' numbers are re-derived from their
stated physics (speed parameter, exit speed), travel times are checked against the kinematics
x(t) = v t + a t²/2 to a relative 1e-9, and every rejection is checked on its message text.
"""

import copy
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rpvuq.config import (
    CASE_KINDS,
    MAX_WORKING_BYTES,
    BeamMovingLoadCase,
    MotionSpec,
    case_to_dict,
    free_dofs,
    load_case,
    parse_case,
    register_case_kind,
)
from rpvuq.errors import ConfigError

EXPERIMENTS = Path(__file__).resolve().parents[2] / "experiments" / "beam"
BUNDLED = sorted(EXPERIMENTS.glob("*.toml"))


def valid_data() -> dict:
    """A small valid beam_moving_load mapping with every vehicle kind."""
    return {
        "case": {"kind": "beam_moving_load", "name": "unit"},
        "beam": {
            "length": 10.0,
            "flexural_rigidity": 1.0e8,
            "mass_per_length": 200.0,
            "damping_ratio": 0.02,
            "supports": "simply_supported",
            "elements": 10,
        },
        "vehicles": [
            {"kind": "force", "position": 0.0, "force": 1.0e4},
            {
                "kind": "sprung_mass",
                "position": -2.0,
                "sprung_mass": 300.0,
                "unsprung_mass": 30.0,
                "stiffness": 1.5e5,
                "damping": 500.0,
            },
            {"kind": "mass", "position": -1.0, "mass": 100.0},
        ],
        "motion": {"speed": 10.0, "acceleration": 2.0},
        "solver": {"method": "modal", "coupling": "monolithic", "modes": 5, "time_step": 1e-3},
    }


def parse(data: dict, base_dir: Path | str = "."):
    return parse_case(data, base_dir)


def _parent(data: dict, path: str, create: bool):
    """The table holding the last key of ``path`` (``a.b``, ``vehicles[1].c``), and that key."""
    *parents, last = path.split(".")
    node = data
    for part in parents:
        if "[" in part:
            name, index = part[:-1].split("[")
            node = node[name][int(index)]
        else:
            node = node.setdefault(part, {}) if create else node[part]
    return node, last


def set_path(data: dict, path: str, value) -> dict:
    """Copy of ``data`` with the key path (``a.b``, ``vehicles[1].c``) set to ``value``."""
    out = copy.deepcopy(data)
    node, last = _parent(out, path, create=True)
    node[last] = value
    return out


def drop_path(data: dict, path: str) -> dict:
    """Copy of ``data`` without the key path."""
    out = copy.deepcopy(data)
    node, last = _parent(out, path, create=False)
    del node[last]
    return out


def rejects(data: dict, *fragments: str, base_dir: Path | str = ".") -> str:
    """Assert that parsing fails with a ConfigError whose message holds every fragment."""
    with pytest.raises(ConfigError) as info:
        parse(data, base_dir)
    message = str(info.value)
    for fragment in fragments:
        assert fragment in message, f"{fragment!r} not in {message!r}"
    return message


# --------------------------------------------------------------------------------------------
# the bundled cases


def test_bundled_cases_are_all_there():
    names = {path.name for path in BUNDLED}
    assert {
        "simply_supported_moving_force.toml",
        "moving_mass.toml",
        "sprung_mass_bump.toml",
        "two_forces_newmark.toml",
    } <= names


@pytest.mark.parametrize("path", BUNDLED, ids=lambda path: path.stem)
def test_bundled_case_round_trips(path):
    case = load_case(path)
    assert isinstance(case, BeamMovingLoadCase)
    assert case.name == path.stem
    assert case.source_path == path.resolve()
    again = parse_case(case_to_dict(case), case.base_dir, source_path=case.source_path)
    assert again == case
    assert hash(again) == hash(case)


def test_default_case_has_speed_parameter_one_half():
    """alpha = v / (2 f1 L) with f1 = (pi / (2 L²)) sqrt(EI / m) (Euler–Bernoulli), to 1 %."""
    case = load_case(EXPERIMENTS / "simply_supported_moving_force.toml")
    beam = case.beam
    f1 = math.pi / (2 * beam.length**2) * math.sqrt(beam.flexural_rigidity / beam.mass_per_length)
    alpha = case.motion.speed / (2 * f1 * beam.length)
    assert alpha == pytest.approx(0.5, rel=0.01)
    assert beam.supports == "simply_supported"
    assert [vehicle.kind for vehicle in case.vehicles] == ["force"]
    assert case.solver.method == "modal"


def test_sprung_mass_case_reaches_exit_speed_and_reads_the_bump():
    """Exit speed sqrt(v0² + 2 a L) about 40 m/s (the source study's); bump 2 mm high."""
    case = load_case(EXPERIMENTS / "sprung_mass_bump.toml")
    motion, length = case.motion, case.beam.length
    exit_speed = math.sqrt(motion.speed**2 + 2 * motion.acceleration * length)
    assert exit_speed == pytest.approx(40.0, rel=0.01)
    assert case.exit_time == pytest.approx((exit_speed - motion.speed) / motion.acceleration)
    assert case.solver.coupling == "iterative"
    profile = case.profile
    assert profile.path == (EXPERIMENTS / "bump_profile.csv").resolve()
    assert profile.x[0] <= 0.0 and profile.x[-1] >= length
    assert np.all(np.diff(profile.x) > 0)
    assert profile.height.max() == pytest.approx(2.0e-3, rel=1e-3)
    assert profile.height.min() == 0.0


def test_two_forces_case_has_a_vehicle_entering_later():
    case = load_case(EXPERIMENTS / "two_forces_newmark.toml")
    positions = sorted(vehicle.position for vehicle in case.vehicles)
    assert positions[0] < 0.0
    assert case.solver.method == "newmark"
    # the last (rear) vehicle leaves once it has covered length - its position at speed v
    assert case.exit_time == pytest.approx((case.beam.length - positions[0]) / case.motion.speed)


# --------------------------------------------------------------------------------------------
# values, defaults, immutability


def test_defaults_are_filled_in():
    data = valid_data()
    for key in ("damping_ratio", "supports", "elements"):
        del data["beam"][key]
    del data["vehicles"][0]["position"]
    del data["motion"]["acceleration"]
    data["solver"] = {"time_step": 1e-3}
    case = parse(data)
    assert case.beam.damping_ratio == 0.0
    assert case.beam.supports == "simply_supported"
    assert case.beam.elements == 20
    assert case.vehicles[0].position == 0.0
    assert case.motion.acceleration == 0.0
    solver = case.solver
    assert (solver.method, solver.coupling, solver.modes) == ("modal", "monolithic", 10)
    assert (solver.gravity, solver.free_vibration) == (True, 0.0)
    assert (solver.tolerance, solver.max_iterations, solver.relaxation) == (1e-6, 50, 1.0)
    assert case.profile is None


def test_default_modes_never_exceed_the_free_dofs():
    """Two simply supported elements: 3 nodes x (uz, ry) minus 2 fixed uz = 4 free dofs."""
    data = set_path(valid_data(), "beam.elements", 2)
    del data["solver"]["modes"]
    assert parse(data).solver.modes == 4


def test_unused_vehicle_fields_are_none_and_ints_become_floats():
    data = set_path(valid_data(), "beam.length", 10)
    case = parse(data)
    assert isinstance(case.beam.length, float) and case.beam.length == 10.0
    force, sprung, mass = case.vehicles
    assert force.mass is None and force.stiffness is None and force.force == 1.0e4
    assert sprung.force is None and sprung.mass is None and sprung.total_mass == 330.0
    assert mass.total_mass == 100.0 and force.total_mass == 0.0


def test_case_is_frozen():
    case = parse(valid_data())
    with pytest.raises(dataclasses.FrozenInstanceError):
        case.beam = None
    with pytest.raises(dataclasses.FrozenInstanceError):
        case.beam.length = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        case.vehicles[0].force = 0.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        case.solver.time_step = 1.0
    with pytest.raises(TypeError):
        case.vehicles[0] = None


def test_profile_arrays_are_read_only(tmp_path):
    (tmp_path / "p.csv").write_text("x,height\n-1,0\n5,0.001\n11,0\n")
    case = parse(set_path(valid_data(), "profile", {"file": "p.csv"}), tmp_path)
    np.testing.assert_array_equal(case.profile.x, [-1.0, 5.0, 11.0])
    np.testing.assert_array_equal(case.profile.height, [0.0, 0.001, 0.0])
    with pytest.raises(ValueError, match="read-only"):
        case.profile.x[0] = 0.0
    with pytest.raises(ValueError, match="read-only"):
        case.profile.height[1] = 0.0


def test_profile_csv_skips_comments_and_blank_lines(tmp_path):
    (tmp_path / "p.csv").write_text("# synthetic\n\n x , height \n0,0\n# mid\n10,1e-3\n\n")
    case = parse(set_path(valid_data(), "profile", {"file": "p.csv"}), tmp_path)
    np.testing.assert_array_equal(case.profile.x, [0.0, 10.0])


def test_equal_cases_compare_equal_and_differ_when_a_value_differs():
    assert parse(valid_data()) == parse(valid_data())
    assert parse(valid_data()) != parse(set_path(valid_data(), "beam.length", 11.0))


def test_case_to_dict_omits_keys_the_configuration_rejects():
    data = set_path(valid_data(), "solver", {"method": "newmark", "time_step": 1e-3})
    out = case_to_dict(parse(data))
    assert "modes" not in out["solver"] and "tolerance" not in out["solver"]
    assert set(out["vehicles"][0]) == {"kind", "position", "force"}
    with pytest.raises(ConfigError, match="case"):
        case_to_dict({"not": "a case"})


def test_summary_is_one_line():
    summary = parse(valid_data()).summary()
    assert "\n" not in summary and summary.startswith("unit: beam_moving_load")


# --------------------------------------------------------------------------------------------
# rejections


@pytest.mark.parametrize(
    ("path", "accepted"),
    [
        ("lenght", "beam, case, motion, profile, solver, vehicles"),
        ("case.title", "kind, name"),
        ("beam.lenght", "damping_ratio, elements, flexural_rigidity"),
        ("vehicles[0].mass", "force, kind, position"),
        ("vehicles[1].force", "damping, kind, position, sprung_mass, stiffness, unsprung_mass"),
        ("motion.jerk", "acceleration, speed"),
        ("solver.integrator", "coupling, free_vibration, gravity"),
    ],
)
def test_unknown_keys_are_rejected_with_the_accepted_keys(path, accepted):
    rejects(set_path(valid_data(), path, 1.0), path, "unknown", accepted)


def test_unknown_profile_key_is_rejected(tmp_path):
    (tmp_path / "p.csv").write_text("x,height\n0,0\n10,0\n")
    data = set_path(valid_data(), "profile", {"file": "p.csv", "scale": 2.0})
    rejects(data, "profile.scale", "unknown", "accepted keys of profile: file", base_dir=tmp_path)


@pytest.mark.parametrize(
    ("path", "value", "expected"),
    [
        ("beam.length", "ten", "expected a number in (0, 10000] [m], got a string"),
        ("beam.length", True, "expected a number in (0, 10000] [m], got a boolean"),
        ("beam.flexural_rigidity", False, "got a boolean"),
        ("vehicles[0].force", True, "got a boolean"),
        ("vehicles[1].stiffness", [1.0], "got an array"),
        ("motion.speed", {"v": 1}, "got a table"),
        ("beam.elements", 20.0, "an even integer in [2, 1000]"),
        ("beam.elements", True, "got a boolean"),
        ("beam.supports", 3, "one of 'simply_supported', 'clamped', 'cantilever'"),
        ("solver.gravity", 1, "true or false, got an integer"),
        ("solver.modes", 2.5, "got a real number"),
        ("case.name", 7, "got an integer"),
        ("vehicles[0].kind", 1, "one of 'force', 'mass', 'sprung_mass'"),
    ],
)
def test_wrong_types_are_rejected(path, value, expected):
    rejects(set_path(valid_data(), path, value), path, repr(value), expected)


@pytest.mark.parametrize(
    ("path", "value", "expected"),
    [
        ("beam.length", 0.0, "in (0, 10000] [m]"),
        ("beam.length", -3, "in (0, 10000] [m]"),
        ("beam.length", math.inf, "in (0, 10000] [m]"),
        ("beam.flexural_rigidity", -1.0, "in (0, 1e+15] [N m^2]"),
        ("beam.mass_per_length", 0, "in (0, 1e+06] [kg/m]"),
        ("beam.mass_per_length", math.nan, "in (0, 1e+06] [kg/m]"),
        ("beam.damping_ratio", 1.0, "in [0, 1)"),
        ("beam.damping_ratio", -0.01, "in [0, 1)"),
        ("beam.elements", 11, "even integer"),
        ("beam.elements", 0, "even integer in [2, 1000]"),
        ("beam.elements", 4000, "more lose the first mode"),
        ("beam.supports", "pinned", "'cantilever'"),
        ("vehicles[0].position", 10.0, "< beam.length = 10"),
        ("vehicles[0].force", math.inf, "in [-1e+08, 1e+08]"),
        ("vehicles[2].mass", 0.0, "in (0, 1e+07] [kg]"),
        ("vehicles[1].sprung_mass", -1.0, "in (0, 1e+07] [kg]"),
        ("vehicles[1].unsprung_mass", -1.0, "in [0, 1e+07] [kg]"),
        ("vehicles[1].stiffness", 0.0, "in (0, 1e+12] [N/m]"),
        ("vehicles[1].damping", -1.0, "in [0, 1e+10] [N s/m]"),
        ("vehicles[1].kind", "bogie", "'sprung_mass'"),
        ("motion.speed", -1.0, "in [0, 1000] [m/s]"),
        ("solver.method", "euler", "'modal', 'newmark'"),
        ("solver.coupling", "staggered", "'monolithic', 'iterative'"),
        ("solver.modes", 0, "in [1, 20]"),
        ("solver.modes", 21, "in [1, 20] (free dofs of the simply_supported beam model)"),
        ("solver.time_step", 0.0, "> 0 [s]"),
        ("solver.time_step", 10.0, "steps while the last vehicle crosses"),
        ("solver.time_step", 1e-9, "steps"),
        ("solver.free_vibration", -0.5, "in [0, 1000] [s]"),
        ("beam.mass_per_length", 1e308, "in (0, 1e+06] [kg/m]"),
        ("vehicles[0].force", 1e308, "in [-1e+08, 1e+08]"),
        ("beam.length", 1e308, "in (0, 10000] [m]"),
        ("case.name", "my case", "letters, digits"),
        ("case.name", "", "non-empty"),
    ],
)
def test_out_of_range_values_are_rejected(path, value, expected):
    rejects(set_path(valid_data(), path, value), path, expected)


@pytest.mark.parametrize(
    ("path", "value", "expected"),
    [
        ("solver.tolerance", 0.0, "in (0, 1)"),
        ("solver.tolerance", 1.0, "in (0, 1)"),
        ("solver.max_iterations", 0, "integer in [1, 10000]"),
        ("solver.relaxation", 0.0, "in (0, 1]"),
        ("solver.relaxation", 1.5, "in (0, 1]"),
    ],
)
def test_out_of_range_iterative_keys_are_rejected(path, value, expected):
    data = set_path(valid_data(), "solver.coupling", "iterative")
    rejects(set_path(data, path, value), path, expected)


@pytest.mark.parametrize(
    ("path", "expected"),
    [
        ("case", "missing required table [case]"),
        ("case.kind", "one of 'beam_moving_load'"),
        ("case.name", "missing required key"),
        ("beam", "missing required table [beam]"),
        ("beam.length", "missing required key: expected a number in (0, 10000] [m]"),
        ("beam.flexural_rigidity", "missing required key"),
        ("beam.mass_per_length", "missing required key"),
        ("vehicles", "missing required table [vehicles]"),
        ("vehicles[0].kind", "missing required key"),
        ("vehicles[0].force", "missing required key"),
        ("vehicles[1].sprung_mass", "missing required key"),
        ("vehicles[1].unsprung_mass", "missing required key"),
        ("vehicles[1].stiffness", "missing required key: expected a number in (0, 1e+12] [N/m]"),
        ("vehicles[1].damping", "missing required key"),
        ("vehicles[2].mass", "missing required key"),
        ("motion", "missing required table [motion]"),
        ("motion.speed", "missing required key"),
        ("solver", "missing required table [solver]"),
        ("solver.time_step", "missing required key"),
    ],
)
def test_missing_required_keys_are_named(path, expected):
    rejects(drop_path(valid_data(), path), path, expected)


def test_vehicles_must_be_a_non_empty_array_of_tables():
    rejects(set_path(valid_data(), "vehicles", []), "vehicles", "at least one")
    rejects(set_path(valid_data(), "vehicles", {"kind": "force"}), "vehicles", "array of tables")
    rejects(set_path(valid_data(), "vehicles", [3.0]), "vehicles[0]", "expected a table")


def test_unknown_case_kind_is_rejected_with_the_known_kinds():
    rejects(set_path(valid_data(), "case.kind", "not_a_kind"), "case.kind", "'beam_moving_load'")


def test_keys_without_effect_are_rejected():
    newmark = set_path(valid_data(), "solver.method", "newmark")
    rejects(newmark, "solver.modes", "method = 'modal'")
    for key, value in (("tolerance", 1e-5), ("max_iterations", 10), ("relaxation", 0.5)):
        rejects(set_path(valid_data(), f"solver.{key}", value), f"solver.{key}", "'iterative'")
    iterative = set_path(valid_data(), "solver.coupling", "iterative")
    for key, value in (("tolerance", 1e-5), ("max_iterations", 10), ("relaxation", 0.5)):
        assert getattr(parse(set_path(iterative, f"solver.{key}", value)).solver, key) == value


def test_negative_acceleration_that_stops_the_vehicle_is_rejected():
    """The rearmost vehicle (x0 = -2 m) must cover 12 m; it stops after v² / (2 |a|).

    v = 10 m/s: a = -4 m/s² stops after 12.5 m (it leaves), a = -4.2 m/s² after 11.9 m (it
    stops on the beam); the limit is a > -v² / (2 * 12 m) = -4.1667 m/s².
    """
    parse(set_path(valid_data(), "motion", {"speed": 10.0, "acceleration": -4.0}))
    data = set_path(valid_data(), "motion", {"speed": 10.0, "acceleration": -4.2})
    message = rejects(data, "motion.acceleration = -4.2", "> -4.16667", "stopping")
    assert "last vehicle" in message


def test_motion_that_never_starts_is_rejected():
    data = set_path(valid_data(), "motion", {"speed": 0.0, "acceleration": 0.0})
    rejects(data, "motion.acceleration", "> 0")
    data = set_path(valid_data(), "motion", {"speed": 0.0, "acceleration": -1.0})
    rejects(data, "motion.acceleration", "> 0")
    assert parse(set_path(valid_data(), "motion", {"speed": 0, "acceleration": 1})).exit_time > 0


def test_clamped_and_cantilever_free_dofs():
    """Planar beam: 2 (n + 1) dofs minus 4 (clamped both ends) or 2 (cantilever root)."""
    assert free_dofs("clamped", 4) == 6
    assert free_dofs("cantilever", 4) == 8
    assert free_dofs("simply_supported", 4) == 8
    data = set_path(valid_data(), "beam.supports", "clamped")
    rejects(set_path(data, "solver.modes", 19), "solver.modes", "[1, 18]")
    with pytest.raises(ConfigError, match="supports"):
        free_dofs("free", 4)


# --------------------------------------------------------------------------------------------
# profile files


def write_profile(tmp_path: Path, text: str) -> dict:
    (tmp_path / "surface.csv").write_text(text, encoding="utf-8")
    return set_path(valid_data(), "profile", {"file": "surface.csv"})


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("", "empty file"),
        ("x,z\n0,0\n10,0\n", "line 1: header 'x,z', expected 'x,height'"),
        ("x,height\n0,0\n5,0\n5,1\n10,0\n", "line 4: x = 5 after x = 5"),
        ("x,height\n0,0\n6,0\n4,1\n10,0\n", "line 4: x = 4 after x = 6: x must be strictly"),
        ("x,height\n0,0\n5,nan\n10,0\n", "line 3"),
        ("x,height\n0,0\n5,inf\n10,0\n", "values must be finite"),
        ("x,height\n0,0\n5,bump\n10,0\n", "line 3: '5,bump' is not two numbers"),
        ("x,height\n0,0\n5,0,1\n10,0\n", "line 3: 3 columns, expected 2"),
        ("x,height\n0,0\n", "1 data row(s), expected at least 2"),
        ("x,height\n0.5,0\n10,0\n", "x covers [0.5, 10] m, expected it to cover the beam [0, 10]"),
        ("x,height\n0,0\n9.9,0\n", "cover the beam [0, 10] m"),
    ],
)
def test_bad_profile_files_are_rejected_naming_file_and_line(tmp_path, text, expected):
    data = write_profile(tmp_path, text)
    rejects(data, "profile.file = 'surface.csv'", "surface.csv", expected, base_dir=tmp_path)


def test_missing_or_undecodable_profile_file(tmp_path):
    data = set_path(valid_data(), "profile", {"file": "nowhere.csv"})
    rejects(data, "profile.file = 'nowhere.csv'", "file not found", base_dir=tmp_path)
    (tmp_path / "latin.csv").write_bytes(b"x,height\n0,\xff\n")
    data = set_path(valid_data(), "profile", {"file": "latin.csv"})
    rejects(data, "profile.file = 'latin.csv'", "UTF-8", base_dir=tmp_path)
    rejects(set_path(valid_data(), "profile", {"file": 3}), "profile.file", "got an integer")
    rejects(set_path(valid_data(), "profile", {}), "profile.file", "missing required key")


# --------------------------------------------------------------------------------------------
# files


def test_load_case_errors_name_the_file(tmp_path):
    with pytest.raises(ConfigError, match=r"absent\.toml: case file not found"):
        load_case(tmp_path / "absent.toml")
    with pytest.raises(ConfigError, match="is a directory"):
        load_case(tmp_path)
    broken = tmp_path / "broken.toml"
    broken.write_text('[case]\nkind = "beam_moving_load"\nname = \n')
    with pytest.raises(ConfigError, match=r"broken\.toml: TOML syntax error.*line 3"):
        load_case(broken)
    bad = tmp_path / "bad.toml"
    bad.write_text('[case]\nkind = "beam_moving_load"\nname = "b"\n[beam]\nlength = -1\n')
    with pytest.raises(ConfigError, match=r"bad\.toml: beam\.length = -1 is out of range"):
        load_case(bad)
    with pytest.raises(ConfigError, match="path"):
        load_case(3)


def test_profile_resolves_against_the_case_file_directory(tmp_path, monkeypatch):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "p.csv").write_text("x,height\n0,0\n10,0\n")
    text = (
        '[case]\nkind = "beam_moving_load"\nname = "rel"\n'
        "[beam]\nlength = 10\nflexural_rigidity = 1e8\nmass_per_length = 200\n"
        '[[vehicles]]\nkind = "force"\nforce = 1e3\n'
        "[motion]\nspeed = 10\n"
        '[profile]\nfile = "p.csv"\n'
        "[solver]\ntime_step = 0.01\n"
    )
    (tmp_path / "sub" / "case.toml").write_text(text)
    monkeypatch.chdir(tmp_path)
    case = load_case("sub/case.toml")
    assert case.profile.path == (tmp_path / "sub" / "p.csv").resolve()
    assert case.base_dir == (tmp_path / "sub").resolve()  # absolute: independent of the cwd
    assert case.source_path == (tmp_path / "sub" / "case.toml").resolve()


# --------------------------------------------------------------------------------------------
# registry


def test_a_new_case_kind_plugs_in():
    @dataclasses.dataclass(frozen=True)
    class Toy:
        KIND = "toy"
        name: str

        @classmethod
        def from_dict(cls, data, *, base_dir, source_path=None, allow_external_files=False):
            return cls(name=data["case"]["name"])

        def to_dict(self):
            return {"case": {"kind": "toy", "name": self.name}}

        def summary(self):
            return self.name

    register_case_kind(Toy)
    try:
        toy = parse_case({"case": {"kind": "toy", "name": "t"}})
        assert toy == Toy(name="t")
        assert case_to_dict(toy) == {"case": {"kind": "toy", "name": "t"}}
        assert "'toy'" in rejects(set_path(valid_data(), "case.kind", "not_a_kind"), "case.kind")
    finally:
        del CASE_KINDS["toy"]
    with pytest.raises(ConfigError, match="KIND"):
        register_case_kind(type("NoKind", (), {}))
    with pytest.raises(ConfigError, match="already registered"):
        register_case_kind(type("Clash", (Toy,), {"KIND": "beam_moving_load"}))


# --------------------------------------------------------------------------------------------
# properties


@settings(max_examples=60, deadline=None)
@given(
    speed=st.just(0.0) | st.floats(1e-3, 200.0),
    acceleration=st.just(0.0) | st.floats(1e-3, 100.0) | st.floats(-50.0, -1e-3),
    distance=st.floats(1e-3, 100.0),
)
def test_time_to_travel_solves_the_kinematics(speed, acceleration, distance):
    """x(t) = v t + a t²/2 reaches ``distance`` at the returned t (rel. 1e-9), or never."""
    motion = MotionSpec(speed=speed, acceleration=acceleration)
    time = motion.time_to_travel(distance)
    if math.isinf(time):
        assert speed**2 + 2 * acceleration * distance < 0 or (speed == 0 and acceleration <= 0)
    else:
        travelled = speed * time + 0.5 * acceleration * time**2
        assert travelled == pytest.approx(distance, rel=1e-9)
        assert speed + acceleration * time >= -1e-9 * max(speed, 1.0)  # still moving forward


positive = st.floats(1e-6, 1e12, allow_nan=False, allow_infinity=False)


@settings(max_examples=60, deadline=None)
@given(
    length=st.floats(0.5, 100.0),
    rigidity=st.floats(1e-6, 1e15),
    mass=st.floats(1e-6, 1e6),
    zeta=st.floats(0.0, 1.0, exclude_max=True),
    half_elements=st.integers(1, 50),
    force=st.floats(-1e7, 1e7),
    unsprung=st.floats(0.0, 1e4),
    damping=st.floats(0.0, 1e6),
    speed=st.floats(0.1, 100.0),
    acceleration=st.floats(0.0, 100.0),
    as_int=st.booleans(),
)
def test_valid_values_parse_and_round_trip(
    length,
    rigidity,
    mass,
    zeta,
    half_elements,
    force,
    unsprung,
    damping,
    speed,
    acceleration,
    as_int,
):
    """Any values inside the documented ranges parse, unchanged, and survive case_to_dict."""
    data = valid_data()
    beam = {
        "length": max(1, round(length)) if as_int else length,
        "flexural_rigidity": rigidity,
        "mass_per_length": mass,
        "damping_ratio": zeta,
        "elements": 2 * half_elements,
    }
    data["beam"].update(beam)
    data["vehicles"][0].update(force=force, position=0.0)
    data["vehicles"][1].update(unsprung_mass=unsprung, damping=damping, position=-1.0)
    data["vehicles"][2]["position"] = 0.0
    data["motion"] = {"speed": speed, "acceleration": acceleration}

    def time_to(d):  # x = v t + a t^2 / 2 reaches d
        return 2 * d / (speed + math.sqrt(speed**2 + 2 * acceleration * d))

    length_m = float(beam["length"])
    crossing = time_to(length_m + 1.0) - time_to(1.0)  # the last vehicle starts at x = -1
    data["solver"] = {"modes": 1, "time_step": min(1e-3, crossing / 20)}
    case = parse(data)
    for key, value in beam.items():
        assert getattr(case.beam, key) == value
    assert case.vehicles[0].force == force
    assert case.vehicles[1].unsprung_mass == unsprung
    assert case.vehicles[1].damping == damping
    assert (case.motion.speed, case.motion.acceleration) == (speed, acceleration)
    assert parse(case_to_dict(case)) == case


negative = st.floats(max_value=-1e-300)  # -0.0 excluded: it equals the bound 0
non_positive = st.floats(max_value=0.0)

RANGES = {
    "beam.length": non_positive,
    "beam.flexural_rigidity": non_positive,
    "beam.mass_per_length": non_positive,
    "beam.damping_ratio": st.floats(1.0) | negative,
    "beam.elements": st.integers(max_value=1) | st.integers(1, 500).map(lambda n: 2 * n + 1),
    "vehicles[2].mass": non_positive,
    "vehicles[1].sprung_mass": non_positive,
    "vehicles[1].unsprung_mass": negative,
    "vehicles[1].stiffness": non_positive,
    "vehicles[1].damping": negative,
    "vehicles[0].position": st.floats(min_value=10.0),
    "motion.speed": negative,
    "solver.time_step": non_positive,
    "solver.free_vibration": negative,
    "solver.modes": st.integers(max_value=0) | st.integers(min_value=21),
}


@settings(max_examples=120, deadline=None)
@given(data=st.data())
def test_values_outside_the_ranges_are_rejected_naming_the_field(data):
    """Out-of-range numbers (nan and ±inf included) and booleans are rejected by key path."""
    path = data.draw(st.sampled_from(sorted(RANGES)))
    value = data.draw(RANGES[path] | st.booleans() | st.sampled_from([math.nan, math.inf]))
    rejects(set_path(valid_data(), path, value), path)


def test_run_whose_working_arrays_would_not_fit_is_refused():
    """(n_steps + 1) x 8 bytes x (8 row arrays x 3 vehicles x generalised coordinates + 6
    history arrays x (coordinates + sprung masses)) must stay below MAX_WORKING_BYTES: a newmark
    run on 1000 elements (2000 free dofs) at 5 us steps over the 1.08 s crossing needs ~97 GiB
    and is refused naming solver.time_step; the same beam at 1 ms (0.5 GiB) is accepted."""
    data = set_path(valid_data(), "beam.elements", 1000)
    data = set_path(data, "solver", {"method": "newmark", "time_step": 5e-6})
    with pytest.raises(ConfigError, match=r"solver\.time_step.*beam\.elements.*GiB"):
        parse(data)
    case = parse(set_path(data, "solver.time_step", 1e-3))
    n = case.beam.n_free_dofs
    assert 8 * (case.n_steps + 1) * (8 * 3 * n + 6 * (n + 1)) <= MAX_WORKING_BYTES


# --------------------------------------------------------------------------------------------
# variants


def test_with_values_is_the_edited_mapping_parsed_again():
    """A variant equals the case parsed from the edited mapping, and keeps the checks."""
    case = parse(valid_data())
    variant = case.with_values({"motion.speed": 12.5, "vehicles[1].sprung_mass": 250.0})
    edited = valid_data()
    edited["motion"]["speed"] = 12.5
    edited["vehicles"][1]["sprung_mass"] = 250.0
    assert variant == parse(edited)
    assert case.motion.speed == 10.0  # the original is unchanged (frozen)
    with pytest.raises(ConfigError, match=r"motion\.speed = -1.0 is out of range"):
        case.with_values({"motion.speed": -1.0})
    with pytest.raises(ConfigError, match=r"motion\.sped: unknown key"):
        case.with_values({"motion.sped": 1.0})
    with pytest.raises(ConfigError, match="index 5 is not one of them"):
        case.with_values({"vehicles[5].mass": 1.0})


def test_data_files_outside_the_case_folder_need_permission(tmp_path):
    """A profile outside the case's folder tree (and the bundled data) is refused, with the key
    and the way to allow it; allowed, it is read."""
    inside, outside = tmp_path / "case", tmp_path / "elsewhere"
    inside.mkdir()
    outside.mkdir()
    (outside / "p.csv").write_text("x,height\n0,0\n20,0\n")
    data = set_path(valid_data(), "profile", {"file": "../elsewhere/p.csv"})
    rejects(
        data,
        "profile.file",
        "outside the case file's folder",
        "allow_external_files",
        base_dir=inside,
    )
    assert parse_case(data, inside, allow_external_files=True).profile is not None
    data["case"]["allow_external_files"] = True
    case = parse_case(data, inside)
    assert case.profile.path == (outside / "p.csv").resolve()
    assert case_to_dict(case)["case"]["allow_external_files"] is True
