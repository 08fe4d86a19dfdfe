"""Mutated case and model files: the only outcomes are a valid result or one of rpvuq's errors.

Hypothesis mutates valid inputs the way a careless edit or a hostile file would: a value
replaced by another type, a huge, tiny, negative or non-finite number, a deleted or an unknown
key, a table where a value was, a truncated or byte-flipped file. Each mutated input goes through
the public entry points (``parse_case`` then ``run_case`` for a small beam case; ``load_case``
and ``rpvuq check`` for the raw text; ``load_model`` for a model file). Any exception other than
an :class:`~rpvuq.errors.RpvuqError` fails the test, and so does a result with non-finite values.
"""

import copy
import math
import tomllib

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rpvuq.cli import EXIT_BAD_INPUT, EXIT_OK, main
from rpvuq.config import load_case, parse_case
from rpvuq.errors import RpvuqError
from rpvuq.paths import data_path
from rpvuq.study import model_modes, run_case

#: A beam case small enough to run in a few milliseconds.
BEAM = {
    "case": {"kind": "beam_moving_load", "name": "fuzz"},
    "beam": {"length": 10.0, "flexural_rigidity": 1e8, "mass_per_length": 200.0, "elements": 6},
    "vehicles": [
        {"kind": "force", "force": 1e4},
        {
            "kind": "sprung_mass",
            "position": -1.0,
            "sprung_mass": 300.0,
            "unsprung_mass": 30.0,
            "stiffness": 1.5e5,
            "damping": 500.0,
        },
    ],
    "motion": {"speed": 20.0, "acceleration": 1.0},
    "solver": {"time_step": 5e-3, "modes": 4},
}

VALUES = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(2**70), 2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, -1e-300, 1e308, -1e308, 5e-324]),
    st.text(max_size=8),
    st.lists(st.integers(-3, 3), max_size=3),
    st.dictionaries(st.text(max_size=4), st.integers(0, 3), max_size=2),
)


def _leaves(node, prefix=()):
    """(path, value) of every leaf of a nested dict/list mapping."""
    items = node.items() if isinstance(node, dict) else enumerate(node)
    for key, value in items:
        if isinstance(value, dict | list) and value:
            yield from _leaves(value, (*prefix, key))
        else:
            yield (*prefix, key), value


def _mutate(data, mutation, choice, value):
    data = copy.deepcopy(data)
    paths = [path for path, _ in _leaves(data)]
    path = paths[choice % len(paths)]
    parent = data
    for key in path[:-1]:
        parent = parent[key]
    if mutation == "replace":
        parent[path[-1]] = value
    elif mutation == "delete":
        del parent[path[-1]]
    elif isinstance(parent, dict):
        parent[f"unknown_{choice % 7}"] = value
    return data


def _finite(ds):
    for name, var in ds.data_vars.items():
        if var.dtype.kind == "f" and name not in ("relaxation",):
            assert np.all(np.isfinite(var.values)), name


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    mutation=st.sampled_from(["replace", "delete", "add"]),
    choice=st.integers(0, 10_000),
    value=VALUES,
)
def test_mutated_beam_cases_run_or_are_refused(mutation, choice, value):
    data = _mutate(BEAM, mutation, choice, value)
    try:
        case = parse_case(data)
        ds = run_case(case)
    except RpvuqError:
        return
    _finite(ds)


BEAM_TEXT = "\n".join(
    [
        '[case]\nkind = "beam_moving_load"\nname = "fuzz"',
        "[beam]\nlength = 10.0\nflexural_rigidity = 1e8\nmass_per_length = 200.0",
        '[[vehicles]]\nkind = "force"\nforce = 1e4',
        "[motion]\nspeed = 20.0",
        "[solver]\ntime_step = 5e-3\nmodes = 4",
    ]
)


@settings(max_examples=60, deadline=None)
@given(
    cut=st.integers(0, 400),
    flips=st.lists(st.tuples(st.integers(0, 400), st.integers(0, 255)), max_size=4),
)
def test_damaged_case_text_is_checked_or_refused_with_exit_2(tmp_path_factory, cut, flips):
    """A truncated or byte-flipped case file: ``rpvuq check`` exits 0 or 2, never with a
    traceback (main returns; an uncaught exception would fail the test)."""
    raw = bytearray(BEAM_TEXT.encode())
    for position, byte in flips:
        raw[position % len(raw)] = byte
    path = tmp_path_factory.mktemp("fuzz") / "case.toml"
    path.write_bytes(bytes(raw[: max(cut, len(raw) // 2)]))
    assert main(["check", str(path)]) in (EXIT_OK, EXIT_BAD_INPUT)


MODEL_TEXT = data_path("models", "free_rpv.toml").read_text()
MODEL = tomllib.loads(MODEL_TEXT)


@pytest.mark.filterwarnings("error::RuntimeWarning")
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    mutation=st.sampled_from(["replace", "delete", "add"]),
    choice=st.integers(0, 10_000),
    value=VALUES,
)
def test_mutated_model_files_load_or_are_refused(tmp_path_factory, mutation, choice, value):
    """A model definition with one mutated entry gives finite modes or an RpvuqError through
    the public study (``model_modes``: what ``rpvuq modes MODEL`` runs), without a
    RuntimeWarning on the way (an overflow in the build is a range the entry checks missed: the
    warning is an error here, so hypothesis reports the mutation)."""
    data = _mutate(MODEL, mutation, choice, value)
    path = tmp_path_factory.mktemp("model") / "model.toml"
    path.write_text(_toml(data))
    try:
        ds = model_modes(str(path), 3)
    except RpvuqError:
        return
    assert np.all(np.isfinite(ds["frequency_hz"].values))


def _kinds_of_leaves(data):
    """One numeric leaf path per kind of entry (top table and the last key name, indices and
    the names of points, materials and sections folded)."""
    out = {}
    for path, value in _leaves(data):
        if isinstance(value, bool) or not isinstance(value, int | float):
            continue
        keys = [k for k in path[1:] if isinstance(k, str)]
        kind = (path[0], keys[-1] if path[0] not in ("points", "parameters") and keys else "")
        out.setdefault(kind, path)
    return sorted(out.values(), key=str)


@pytest.mark.filterwarnings("error::RuntimeWarning")
@pytest.mark.parametrize("value", [1e308, -1e308, 5e-324, 1e-300])
def test_extreme_numbers_in_each_kind_of_model_entry_raise_no_warning(tmp_path, value):
    """Deterministic companion of the fuzz test: an extreme number in one entry of each kind
    (a coordinate, a modulus, a density, a mass, a stiffness, a parameter, ...) is refused or
    gives finite modes, and the build never overflows on the way (the entry checks hold every
    value in a physical range)."""
    paths = _kinds_of_leaves(MODEL)
    assert len(paths) > 15
    for path in paths:
        data = copy.deepcopy(MODEL)
        parent = data
        for key in path[:-1]:
            parent = parent[key]
        parent[path[-1]] = value
        file = tmp_path / "model.toml"
        file.write_text(_toml(data))
        try:
            ds = model_modes(str(file), 3)
        except RpvuqError:
            continue
        assert np.all(np.isfinite(ds["frequency_hz"].values)), path


def _toml(data, prefix=""):
    """A small TOML writer for the mutated mappings (tables, arrays of tables, values)."""
    lines, tables = [], []
    for key, value in data.items():
        name = f'"{key}"' if not str(key).isidentifier() else str(key)
        if isinstance(value, dict):
            tables.append((f"{prefix}{name}", value, False))
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            tables.extend((f"{prefix}{name}", v, True) for v in value)
        else:
            lines.append(f"{name} = {_value(value)}")
    out = "\n".join(lines)
    for name, table, array in tables:
        out += f"\n[[{name}]]\n" if array else f"\n[{name}]\n"
        out += _toml(table, f"{name}.")
    return out + "\n"


def _value(value):
    if value is None:
        return '"none"'
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return (
            "nan"
            if math.isnan(value)
            else ("inf" if value > 0 else "-inf")
            if math.isinf(value)
            else repr(value)
        )
    if isinstance(value, int):
        return str(value) if abs(value) < 2**63 else f"{float(value)!r}"
    if isinstance(value, str):
        return (
            '"'
            + value.replace("\\", "\\\\")
            .replace('"', '\\"')
            .encode("unicode_escape")
            .decode()
            .replace('\\\\"', '\\"')
            + '"'
        )
    if isinstance(value, list):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f'"{k}" = {_value(v)}' for k, v in value.items()) + "}"
    raise TypeError(value)


def test_case_files_are_data_never_code(tmp_path):
    """A case file is read as TOML and nothing else: text that would be code in Python or a
    pickle is an error (or an unknown key), never executed."""
    marker = tmp_path / "executed"
    payload = f'__import__("pathlib").Path("{marker}").touch()'
    path = tmp_path / "case.toml"
    path.write_text(BEAM_TEXT.replace('name = "fuzz"', f"name = {payload}"))
    with pytest.raises(RpvuqError):
        load_case(path)
    path.write_bytes(b"\x80\x04\x95" + payload.encode())  # a pickle header
    with pytest.raises(RpvuqError):
        load_case(path)
    assert not marker.exists()
