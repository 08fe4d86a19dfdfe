"""The ``maintenance`` case keys: round trip, the search and interval keys, the launch count.

References: ``parse_case(case_to_dict(case))`` gives an equal case (a replacement what-if
included); the keys' ranges are those the module docstring states; the launch count is one per
segment, two more, and one per replacing what-if.
"""

import pytest

from rpvuq.config import case_to_dict, load_case, parse_case
from rpvuq.errors import ConfigError

BASE = '[case]\nkind = "launch"\nname = "toy"\n[rails]\nkind = "sine"\n[solver]\ntime_step = 5e-4\n'
CASE = """
[case]
kind = "maintenance"
name = "keys"
[base]
case = "base.toml"
[segments]
length = 4.0
rails = ["port_top", "starboard_top"]
[method]
interval = "bca"
[[whatif]]
name = "grind"
segments = ["port_top:1"]
gain = 0.2
[[whatif]]
name = "new rail"
segments = ["starboard_top:2", "starboard_top:3"]
profile = "new.csv"
[recommend]
budget = 300
"""


def _files(folder):
    (folder / "base.toml").write_text(BASE)
    rows = "\n".join(f"{x / 10:.1f},{1e-5 * (x % 7):.6f}" for x in range(60, 161))
    (folder / "new.csv").write_text("x [m],starboard_top [m]\n" + rows + "\n")
    (folder / "m.toml").write_text(CASE)
    return folder / "m.toml"


def test_a_case_survives_its_round_trip(tmp_path):
    case = load_case(_files(tmp_path))
    again = parse_case(case_to_dict(case), tmp_path, source_path=case.source_path)
    assert again == case
    assert case.interval == "bca" and case.budget == 300 and case.max_segments == 12
    assert case.whatifs[1].profile == (tmp_path / "new.csv").resolve()
    assert case.whatifs[1].gain == 0.0
    assert case.launches == 2 * 4 + 2 + 1
    assert case.summary().endswith("; 11 launches")


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("recommend.budget", 0, r"recommend\.budget = 0 is out of range"),
        ("method.interval", "normal", r"method\.interval = 'normal'"),
        ("whatif[1].profile", "", r"whatif\[1\]\.profile"),
    ],
)
def test_bad_values_are_refused(tmp_path, key, value, message):
    case = load_case(_files(tmp_path))
    with pytest.raises(ConfigError, match=message):
        case.with_values({key: value})
