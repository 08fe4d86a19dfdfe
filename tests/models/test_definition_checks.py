"""Tests of the entry checks of rpvuq.models.definition: size caps before allocation, physical
ranges of the material and section values, and one connected body (no rigid-body mode the
model should not have).

References: the node and element counts of a definition by hand (points + interior nodes of
each member); the six rigid-body modes of a free body, counted in its modal basis; the bundled
shell models (the largest shipped, 1,055 nodes) against the caps.
"""

import time
from pathlib import Path

import pytest

from rpvuq.errors import ConfigError
from rpvuq.models import load_definition, read_definition
from rpvuq.models.definition.checks import MAX_ELEMENTS, MAX_ENTRIES, MAX_NODES

HEAD = """
[model]
name = "probe"

[parameters]
stiff = { value = 1.0, lower = 0.5, upper = 2.0 }

[materials.steel]
E = "210.0e9 * stiff"
G = 81.0e9
rho = 7850.0

[sections.bar]
material = "steel"
A = 1.0e-3
Iy = 1.0e-7
Iz = 1.0e-7
J = 1.0e-7
"""

# Two members, "left" and "right", joined at point b: one free body.
TWO_BARS = (
    HEAD
    + """
[points]
a = [0.0, 0.0, 0.0]
b = [1.0, 0.0, 0.0]
c = [2.0, 0.0, 0.5]

[[members]]
name = "left"
section = "bar"
points = ["a", "b"]
elements = 4

[[members]]
name = "right"
section = "bar"
points = ["b", "c"]
elements = 4
"""
)


def write(tmp_path: Path, text: str, name: str = "probe.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


# -- size caps ----------------------------------------------------------------------------------


def test_a_short_file_asking_for_ten_million_nodes_is_refused_before_allocation(tmp_path):
    """10,000 points then members of 1,000 elements each: 10,000 + 9,999 × 999 nodes asked
    for; the first member past the cap is refused, naming its key and the maximum."""
    text = (
        HEAD
        + """
[[point_series]]
name = "p{i}"
i = [0, 9999]
start = [0.0, 0.0, 0.0]
step = [1.0, 0.0, 0.0]

[[members]]
name = "m{i}"
i = [0, 9998]
section = "bar"
points = ["p{i}", "p0"]
elements = 1000
"""
    )
    start = time.perf_counter()
    with pytest.raises(ConfigError) as info:
        read_definition(write(tmp_path, text))
    elapsed = time.perf_counter() - start
    # the 10,000 points fit exactly; the first member adds 999 interior nodes
    assert str(info.value).startswith(
        "probe.toml: members[0](i=0).elements: the model would have 10,999 nodes; accepted: "
        f"at most {MAX_NODES:,} nodes in a model ("
    )
    assert elapsed < 10.0  # refused at the first member, not after building 1e7 nodes


def test_the_point_series_itself_is_capped(tmp_path):
    text = HEAD + (
        '\n[[point_series]]\nname = "p{i}"\ni = [0, 9999]\nstart = [0.0, 0.0, 0.0]\n'
        'step = [1.0e-3, 0.0, 0.0]\n\n[[point_series]]\nname = "q{i}"\ni = [0, 1]\n'
        "start = [0.0, 1.0, 0.0]\nstep = [1.0, 0.0, 0.0]\n"
    )
    with pytest.raises(ConfigError, match=r"point_series\[1\]\.i: the model would have 10,002 "):
        read_definition(write(tmp_path, text))


def test_a_panel_past_the_element_cap_is_refused_before_it_is_meshed(tmp_path):
    panels = """
[shell_sections.skin]
material = "steel"
thickness = 2.0e-3

[points]
a = [0.0, 0.0, 0.0]
b = [1.0, 0.0, 0.0]
c = [1.0, 1.0, 0.0]
d = [0.0, 1.0, 0.0]

[[panels]]
name = "plate"
section = "skin"
points = ["a", "b", "c", "d"]
elements = [150, 150]
"""
    with pytest.raises(ConfigError) as info:
        read_definition(write(tmp_path, HEAD + panels))
    assert str(info.value).startswith(
        f"probe.toml: panels[0].elements: the model would have 22,500 elements; accepted: at "
        f"most {MAX_ELEMENTS:,} elements"
    )


def test_repeated_entries_are_capped_in_total(tmp_path):
    """Counted before any entry is read: 2 members, then masses of 10,000 repeats each."""
    per_entry = 10_000
    n = MAX_ENTRIES // per_entry + 1
    masses = "".join(
        f'\n[[masses]]\ni = [1, {per_entry}]\npoint = "a"\nmass = 1.0\n' for _ in range(n)
    )
    last = (MAX_ENTRIES - 2) // per_entry  # the first entry past the cap
    start = time.perf_counter()
    with pytest.raises(ConfigError, match=rf"masses\[{last}\]\.i: the model would have "):
        read_definition(write(tmp_path, TWO_BARS + masses))
    assert time.perf_counter() - start < 5.0  # no mass was read


def test_the_bundled_models_lie_well_inside_the_caps():
    for name in ("rpv_shuttle_shell", "launcher"):
        d = load_definition(name)
        elements = sum(len(m["nodes"]) - 1 for m in d.members)
        elements += sum(len(p["connectivity"]) for p in d.panels)
        assert 5 * len(d.nodes) <= MAX_NODES and 5 * elements <= MAX_ELEMENTS


# -- physical ranges -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            'E = "210.0e9 * stiff"',
            "E = 1e-300",
            "materials.steel.E = 1e-300 is out of range: expected a number in [1000, 1e+13] [Pa]",
        ),
        (
            'E = "210.0e9 * stiff"',
            'E = "1e-300 * stiff"',
            "materials.steel.E = '1e-300 * stiff' evaluates to 1e-300 and is out of range: "
            "expected a number in [1000, 1e+13] [Pa]",
        ),
        (
            "lower = 0.5",
            "lower = 1e-10",
            "materials.steel.E = '210.0e9 * stiff' evaluates to 21.0 with the parameters at "
            "their lower bounds and is out of range: expected a number in [1000, 1e+13] [Pa]",
        ),
        (
            "rho = 7850.0",
            "rho = 1e-300",
            "materials.steel.rho = 1e-300 is out of range: expected 0 or a number in "
            "[0.1, 1e+06] [kg/m³]",
        ),
        (
            "Iy = 1.0e-7",
            "Iy = 1e300",
            "sections.bar.Iy = 1e+300 is out of range: expected a number in [1e-21, 1000] [m⁴]",
        ),
        (
            "c = [2.0, 0.0, 0.5]",
            "c = [2.0, 0.0, 1e308]",
            "points.c[2] = 1e+308 is out of range: expected a number in [-10000, 10000] [m]",
        ),
        (
            "elements = 4\n",
            "elements = 1000\n",
            None,  # 1 m in 1,000 elements of 1 mm: accepted
        ),
    ],
)
def test_values_outside_their_physical_range_are_refused(tmp_path, old, new, message):
    assert old in TWO_BARS
    path = write(tmp_path, TWO_BARS.replace(old, new, 1))
    if message is None:
        read_definition(path)
        return
    with pytest.raises(ConfigError) as info:
        read_definition(path)
    assert str(info.value) == f"probe.toml: {message}"


def test_a_massless_member_is_accepted_and_zero_point_masses_too(tmp_path):
    text = TWO_BARS.replace("rho = 7850.0", "rho = 0.0")
    text += '\n[[masses]]\npoint = "c"\nmass = 2.0\ninertia = [0.0, 0.0, 0.0]\n'
    d = read_definition(write(tmp_path, text))
    assert d.mass_of_parts() == {"probe": 2.0}


def test_overridden_parameters_are_checked_against_the_same_ranges(tmp_path):
    d = read_definition(write(tmp_path, TWO_BARS))
    d.build({"stiff": 10.0})  # 2.1e12 Pa: in range, outside the calibration bounds
    with pytest.raises(ConfigError) as info:
        d.build({"stiff": 1e-12})
    assert str(info.value) == (
        "probe.toml: materials.steel.E = '210.0e9 * stiff' evaluates to 0.21 with stiff = "
        "1e-12 and is out of range: expected a number in [1000, 1e+13] [Pa]"
    )


def test_elements_shorter_than_a_micrometre_are_refused(tmp_path):
    text = TWO_BARS.replace("c = [2.0, 0.0, 0.5]", "c = [1.0, 0.0, 1e-7]")
    with pytest.raises(ConfigError, match=r"members\[1\]\.elements: segment 0 .* at least 1e-06 m"):
        read_definition(write(tmp_path, text))


# -- one connected body ----------------------------------------------------------------------


def test_a_free_body_in_one_piece_has_exactly_six_rigid_body_modes(tmp_path):
    model = read_definition(write(tmp_path, TWO_BARS)).build()
    assert int(model.modes(n_modes=9).is_rigid.sum()) == 6


def test_a_member_sharing_no_node_with_the_rest_is_refused_by_name(tmp_path):
    text = TWO_BARS.replace('points = ["b", "c"]', 'points = ["c", "d"]')
    text = text.replace("c = [2.0, 0.0, 0.5]", "c = [2.0, 0.0, 0.5]\nd = [3.0, 0.0, 0.5]")
    with pytest.raises(ConfigError) as info:
        read_definition(write(tmp_path, text))
    assert str(info.value) == (
        "probe.toml: members[1] ('right'): shares no node with the rest of the model (5 nodes) "
        "and is not held (no fixed dof or spring to ground), so it would add rigid-body modes; "
        "join it by a shared point, a rigid link or a spring, or remove it"
    )
    # joined by a rigid link: one body again, with six rigid-body modes
    linked = text + '\n[[rigid_links]]\nmaster = "b"\nslaves = ["c"]\n'
    model = read_definition(write(tmp_path, linked)).build()
    assert int(model.modes(n_modes=9).is_rigid.sum()) == 6
    # or held to the ground by its own springs: accepted as a part of its own
    held = text + (
        '\n[[springs]]\npoint = "c"\nto = "ground"\ndofs = ["ux", "uy", "uz", "rx", "ry", "rz"]'
        "\nstiffness = 1.0e6\n"
    )
    read_definition(write(tmp_path, held))


def test_a_point_joined_to_nothing_is_refused_unless_fully_fixed(tmp_path):
    text = TWO_BARS.replace("c = [2.0, 0.0, 0.5]", "c = [2.0, 0.0, 0.5]\nspare = [5.0, 0.0, 0.0]")
    with pytest.raises(ConfigError) as info:
        read_definition(write(tmp_path, text))
    assert str(info.value) == (
        "probe.toml: points.spare: point 'spare' is joined to nothing (no member, panel, rigid "
        "link or spring) and its 6 dofs are not all fixed, so it would add rigid-body modes; "
        "join it or remove it"
    )
    partly = text + '\n[[fixed]]\npoint = "spare"\ndofs = ["ux", "uy", "uz"]\n'
    with pytest.raises(ConfigError, match=r"point 'spare'"):
        read_definition(write(tmp_path, partly))
    fully = text + '\n[[fixed]]\npoint = "spare"\ndofs = ["ux", "uy", "uz", "rx", "ry", "rz"]\n'
    read_definition(write(tmp_path, fully))


def test_a_part_held_by_too_few_supports_shows_as_extra_rigid_body_modes(tmp_path):
    """The part "right" is held to the ground by one spring along z only: the connectivity
    check accepts it (it is held), the modes count 6 + 5 rigid-body modes and are refused."""
    text = TWO_BARS.replace('points = ["b", "c"]', 'points = ["c", "d"]')
    text = text.replace("c = [2.0, 0.0, 0.5]", "c = [2.0, 0.0, 0.5]\nd = [3.0, 0.0, 0.5]")
    text += '\n[[springs]]\npoint = "c"\nto = "ground"\ndofs = ["uz"]\nstiffness = 1.0e6\n'
    model = read_definition(write(tmp_path, text)).build()
    with pytest.raises(ConfigError) as info:
        model.modes(n_modes=14)
    assert str(info.value).startswith(
        "model 'probe': 11 rigid-body modes (zero-frequency) among the first 14; one body has "
        "at most 6"
    )
