"""Every case file shipped under ``experiments/`` reads as a valid case (the file checks of
``rpvuq check --fast``), so an experiment cannot rot when a key changes."""

import tomllib
from pathlib import Path

import pytest

from rpvuq.config import CASE_KINDS, load_case

EXPERIMENTS = Path(__file__).resolve().parents[2] / "experiments"
CASES = sorted(
    p for p in EXPERIMENTS.rglob("*.toml") if "case" in tomllib.loads(p.read_text(encoding="utf-8"))
)


def test_there_are_bundled_cases_of_several_kinds():
    kinds = {tomllib.loads(p.read_text())["case"]["kind"] for p in CASES}
    assert {"launch", "beam_moving_load", "sweep", "sensitivity", "maintenance"} <= kinds


@pytest.mark.parametrize("path", CASES, ids=lambda p: str(p.relative_to(EXPERIMENTS)))
def test_bundled_case_reads(path):
    case = load_case(path)
    assert type(case) is CASE_KINDS[case.kind]
    assert case.summary()
