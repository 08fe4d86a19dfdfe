"""Tests of rpvuq.models.definition: reading model definitions (TOML) and building BodyModels.

References: a small frame written out here, whose mass is summed by hand (ρ A L of each member
plus the point masses) and whose cantilever frequency is the Euler–Bernoulli one,
f1 = (1.8751² / 2π L²) sqrt(EI / m) (to 0.1 % with 16 elements); the mass scaling law
f ∝ 1 / sqrt(mass scale) and the stiffness law f ∝ sqrt(stiffness scale) as hypothesis
properties; the bundled models' total mass against the definition's sum of parts; every
definition error names its key path.
"""

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rpvuq.errors import ConfigError
from rpvuq.fe.dofs import DOFS_PER_NODE, UZ
from rpvuq.models import BUNDLED_MODELS, load_definition, load_model, read_definition
from rpvuq.models.definition import wheel_normal

FRAME = """
[model]
name = "frame"
target_mass = 100.0
target_frequency_hz = [1.0, 2.0]

[parameters]
stiff = { value = 1.0, lower = 0.1, upper = 10.0 }
heavy = 1.0

[materials.steel]
E = "210.0e9 * stiff"
G = "81.0e9 * stiff"
rho = "7850.0 * heavy"

[sections.tube]
material = "steel"
A = 1.0e-3
Iy = 2.0e-6
Iz = 3.0e-6
J = 4.0e-6
added_mass_per_length = "2.0 * heavy"

[points]
root = [0.0, 0.0, 0.0]
corner = [2.0, 0.0, 0.0]
tip = [2.0, 1.5, 0.0]

[[point_series]]
name = "post_{i}"
i = [0, 2]
start = [0.0, 0.0, -1.0]
step = [1.0, 0.0, 0.0]

[[members]]
name = "beam"
section = "tube"
points = ["root", "corner"]
elements = 16

[[members]]
name = "arm"
section = "tube"
points = ["corner", "tip"]
elements = [3]

[[members]]
name = "leg_{i}"
i = [0, 2, 2]
section = "tube"
points = ["post_{i}", "root"]
elements = 1

[[masses]]
point = "tip"
mass = "5.0 * heavy"
inertia = [0.1, 0.2, "0.3 * heavy"]

[[springs]]
point = "post_0"
to = "ground"
dofs = ["ux", "uy", "uz"]
stiffness = [1.0e7, "2.0e7 * stiff", 3.0e7]

[[fixed]]
point = "root"
dofs = ["ux", "uy", "uz", "rx", "ry", "rz"]

[[rigid_links]]
master = "root"
slaves = ["post_1"]
"""


def write(tmp_path: Path, text: str, name: str = "frame.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_frame_nodes_members_and_mass_by_hand(tmp_path):
    d = read_definition(write(tmp_path, FRAME))
    # 3 points + 3 series points, then 15 + 2 interior nodes of beam and arm (legs have none)
    assert len(d.nodes) == 6 + 15 + 2
    assert d.points["post_2"] == 5
    np.testing.assert_allclose(d.nodes[d.points["post_2"]], [2.0, 0.0, -1.0])
    names = [m["name"] for m in d.members]
    assert names == ["beam", "arm", "leg_0", "leg_2"]
    line = 7850.0 * 1.0e-3 + 2.0  # kg/m
    legs = 1.0 + math.hypot(2.0, 1.0)  # post_0 -> root and post_2 -> root
    by_hand = line * (2.0 + 1.5 + legs) + 5.0
    assert d.mass_of_parts() == {"frame": pytest.approx(by_hand, rel=1e-12)}
    model = d.build()
    assert model.total_mass() == pytest.approx(by_hand, rel=1e-12)
    assert model.target_mass == 100.0
    np.testing.assert_array_equal(model.target_frequency_hz, [1.0, 2.0])
    assert model.parameters == {"stiff": 1.0, "heavy": 1.0}
    s = model.structure
    assert len(s.springs) == 3 and s.springs.stiffness.tolist() == [1.0e7, 2.0e7, 3.0e7]
    assert s.fixed_dofs.tolist() == list(range(6))
    np.testing.assert_allclose(s.point_masses.inertia, [[0.1, 0.2, 0.3]])


def test_parameters_enter_where_they_are_named(tmp_path):
    d = read_definition(write(tmp_path, FRAME))
    base = d.build()
    heavy = d.build({"heavy": 2.0, "stiff": 3.0})
    assert heavy.total_mass() == pytest.approx(2.0 * base.total_mass(), rel=1e-12)
    np.testing.assert_allclose(heavy.structure.elements.E, 3.0 * base.structure.elements.E)
    assert heavy.structure.springs.stiffness.tolist() == [1.0e7, 6.0e7, 3.0e7]
    with pytest.raises(ConfigError, match=r"parameters\['nosuch'\].*accepted: heavy, stiff"):
        d.build({"nosuch": 1.0})
    with pytest.raises(
        ConfigError, match=r"parameters\['heavy'\] = -1.0 is out of range: expected a number > 0"
    ):
        d.build({"heavy": -1.0})


CANTILEVER = """
[model]
name = "cantilever"

[parameters]
mass_scale = 1.0
stiffness_scale = 1.0

[materials.steel]
E = "210.0e9 * stiffness_scale"
G = "81.0e9 * stiffness_scale"
rho = "7850.0 * mass_scale"

[sections.bar]
material = "steel"
A = 1.0e-3
Iy = 1.0e-7
Iz = 4.0e-7
J = 2.0e-7

[points]
root = [0.0, 0.0, 0.0]
tip = [1.5, 0.0, 0.0]

[[members]]
name = "bar"
section = "bar"
points = ["root", "tip"]
elements = 16

[[fixed]]
point = "root"
dofs = ["ux", "uy", "uz", "rx", "ry", "rz"]
"""


@pytest.fixture(scope="module")
def cantilever(tmp_path_factory):
    return read_definition(write(tmp_path_factory.mktemp("cantilever"), CANTILEVER))


def test_cantilever_first_vertical_bending_is_euler_bernoulli(cantilever):
    basis = cantilever.build().modes(n_modes=1)
    m = 7850.0 * 1.0e-3
    exact = 1.875104069**2 / (2 * math.pi * 1.5**2) * math.sqrt(210.0e9 * 1.0e-7 / m)
    assert basis.frequency_hz[0] == pytest.approx(exact, rel=1e-3)


@settings(max_examples=15, deadline=None)
@given(
    mass=st.floats(min_value=0.05, max_value=20.0),
    stiffness=st.floats(min_value=0.05, max_value=20.0),
)
def test_frequencies_scale_as_sqrt_of_stiffness_over_mass(cantilever, mass, stiffness):
    base = cantilever.build().modes(n_modes=4).frequency_hz
    scaled = cantilever.build({"mass_scale": mass, "stiffness_scale": stiffness})
    np.testing.assert_allclose(
        scaled.modes(n_modes=4).frequency_hz, base * math.sqrt(stiffness / mass), rtol=1e-9
    )


@pytest.mark.parametrize("name", sorted(BUNDLED_MODELS))
def test_bundled_total_mass_is_the_sum_of_its_parts(name):
    d = load_definition(name)
    parts = d.mass_of_parts()
    model = load_model(name)
    assert model.total_mass() == pytest.approx(sum(parts.values()), rel=1e-12)
    for part, nodes in model.parts.items():
        assert parts[part] > 0 and len(nodes) > 0


def test_extends_keeps_the_base_numbering_and_shares_parameters(tmp_path):
    write(tmp_path, CANTILEVER, "base.toml")
    child = """
[model]
name = "child"
part = "extra"
extends = "base.toml"

[parameters]
spring = 2.0

[points]
free_end = [2.0, 0.0, 0.0]

[[springs]]
point = "tip"
to = "free_end"
dofs = ["uz"]
stiffness = "1.0e5 * spring * stiffness_scale"
"""
    d = read_definition(write(tmp_path, child, "child.toml"))
    base = read_definition(tmp_path / "base.toml")
    np.testing.assert_array_equal(d.nodes[: len(base.nodes)], base.nodes)
    assert d.points["free_end"] == len(base.nodes)
    assert d.parts == ("cantilever", "extra")
    assert set(d.parameters) == {"mass_scale", "stiffness_scale", "spring"}
    assert d.build({"stiffness_scale": 3.0}).structure.springs.stiffness[0] == 6.0e5


def test_wheel_normals_follow_the_body_convention():
    assert wheel_normal("port_top_front") == 1.0
    assert wheel_normal("starboard_bottom_rear") == -1.0
    assert wheel_normal("port_side_rear") == -1.0
    assert wheel_normal("starboard_side_front") == 1.0


def test_rail_line_reads_the_rail_dofs():
    model = load_model("launcher")
    rail = model.rail("port_top")
    x = np.array([0.0, 5.25, 16.0])
    shape = rail.line.evaluate(x)
    u = np.zeros(model.structure.n_dof)
    u[DOFS_PER_NODE * rail.nodes + UZ] = 1e-3  # uniform lift of the rail
    np.testing.assert_allclose(np.einsum("pk,pk->p", u[shape.dofs], shape.N), 1e-3, rtol=1e-12)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ('name = "frame"', 'name = "frame"\ncolour = "red"', "model.colour: unknown key"),
        ('rho = "7850.0 * heavy"', "rho = -7850.0", "materials.steel.rho = -7850.0"),
        (
            "A = 1.0e-3",
            "A = 0.0",
            "sections.tube.A = 0.0 is out of range: expected a number in [1e-10, 100] [m²]",
        ),
        ("A = 1.0e-3", 'A = "1.0e-3 * nosuch"', "parameter 'nosuch' is not defined"),
        ("A = 1.0e-3", 'A = "1.0e-3 + stiff"', "sections.tube.A = '1.0e-3 + stiff'"),
        ('material = "steel"', 'material = "wood"', "sections.tube.material = 'wood': no such"),
        ("elements = 16", "elements = 0", "members[0].elements = 0 is out of range"),
        ("elements = [3]", "elements = [3, 4]", "members[1].elements"),
        ('points = ["root", "corner"]', 'points = ["root", "nowhere"]', "members[0].points[1]"),
        ('dofs = ["ux", "uy", "uz"]', 'dofs = ["ux", "uy", "up"]', "springs[0].dofs[2] = 'up'"),
        ("stiffness = [1.0e7,", "stiffness = [-1.0e7,", "springs[0].stiffness[0] = -10000000.0"),
        ("i = [0, 2, 2]", "i = [2, 0]", "members[2].i = [2, 0] is out of range"),
        (
            "stiff = { value = 1.0, lower = 0.1",
            "stiff = { value = 0.01, lower = 0.1",
            "parameters.stiff",
        ),
        ("target_mass = 100.0", "target_mass = -5", "model.target_mass = -5"),
        ("[1.0, 2.0]", "[2.0, 1.0]", "model.target_frequency_hz"),
        ('mass = "5.0 * heavy"', "mass = true", "masses[0].mass = True"),
        ("tip = [2.0, 1.5, 0.0]", "tip = [2.0, 1.5]", "points.tip = [2.0, 1.5]"),
    ],
)
def test_definition_errors_name_the_key(tmp_path, old, new, message):
    assert old in FRAME
    path = write(tmp_path, FRAME.replace(old, new, 1))
    with pytest.raises(ConfigError) as info:
        read_definition(path)
    assert message in str(info.value)
    assert str(info.value).startswith("frame.toml: ")


def test_rail_must_be_straight_along_x(tmp_path):
    text = FRAME + '\n[[rails]]\nname = "port_top"\nmember = "arm"\n'
    with pytest.raises(ConfigError, match=r"rails\[0\]\.member = 'arm': a rail must be"):
        read_definition(write(tmp_path, text))


def test_wheel_name_must_be_one_of_the_twelve(tmp_path):
    text = FRAME + '\n[[wheels]]\nname = "port_middle_front"\npoint = "tip"\n'
    with pytest.raises(ConfigError, match=r"wheels\[0\]\.name = 'port_middle_front'"):
        read_definition(write(tmp_path, text))


def test_missing_file_and_syntax_error(tmp_path):
    with pytest.raises(ConfigError, match="file not found"):
        read_definition(tmp_path / "none.toml")
    with pytest.raises(ConfigError, match="TOML syntax error"):
        read_definition(write(tmp_path, "[model\nname = 1"))


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        # length errors report the length received
        (
            'inertia = [0.1, 0.2, "0.3 * heavy"]',
            "inertia = [0.1, 0.2]",
            "masses[0].inertia = [0.1, 0.2]: expected an array [Ixx, Iyy, Izz] of values "
            "[kg m²], got an array of length 2",
        ),
        (
            "stiffness = [1.0e7,",
            "stiffness = [1.0e6, 1.0e7,",
            "springs[0].stiffness = [1000000.0, 10000000.0, '2.0e7 * stiff', 30000000.0]: "
            "expected one value or an array of 3 values [N/m or N m/rad], got an array of length 4",
        ),
        (
            "elements = [3]",
            "elements = [3, 4]",
            "members[1].elements = [3, 4]: expected one integer or an array of 1 (one per "
            "segment), got an array of length 2",
        ),
        (
            "tip = [2.0, 1.5, 0.0]",
            "tip = [2.0, 1.5]",
            "points.tip = [2.0, 1.5]: expected an array of 3 numbers (a number in [-10000, 10000] "
            "[m]), got an array of length 2",
        ),
    ],
)
def test_length_errors_report_the_length_received(tmp_path, old, new, message):
    assert old in FRAME
    with pytest.raises(ConfigError) as info:
        read_definition(write(tmp_path, FRAME.replace(old, new, 1)))
    assert str(info.value) == "frame.toml: " + message


@pytest.mark.parametrize("spec", ["[2, 0]", "[0, 2, 0]", "[0]"])
def test_bad_j_range_is_reported_at_members_j(tmp_path, spec):
    text = FRAME.replace('points = ["root", "corner"]', f'points = "post_{{j}}"\nj = {spec}', 1)
    with pytest.raises(ConfigError) as info:
        read_definition(write(tmp_path, text))
    assert str(info.value).startswith(f"frame.toml: members[0].j = {spec}")
    assert ".j.i" not in str(info.value)


def test_missing_extends_target_names_the_extending_file_and_key(tmp_path):
    child = '[model]\nname = "child"\npart = "extra"\nextends = "nosuch.toml"\n'
    with pytest.raises(ConfigError) as info:
        read_definition(write(tmp_path, child, "child.toml"))
    assert str(info.value).startswith("child.toml: model.extends = 'nosuch.toml': file not found")
    assert str(tmp_path / "nosuch.toml") in str(info.value)


# A body with a rail chain at y = +0.45 m and a second part (file) carrying a wheel point.
RAIL_BASE = """
[model]
name = "rails"
part = "track"

[materials.steel]
E = 210.0e9
G = 81.0e9
rho = 7850.0

[sections.bar]
material = "steel"
A = 1.0e-3
Iy = 1.0e-7
Iz = 1.0e-7
J = 1.0e-7

[points]
a = [0.0, 0.45, 0.0]
b = [4.0, 0.45, 0.0]
c = [0.0, -0.45, 0.0]
d = [4.0, -0.45, 0.0]

[[members]]
name = "left"
section = "bar"
points = ["a", "b"]
elements = 4

[[members]]
name = "right"
section = "bar"
points = ["c", "d"]
elements = 4

[[members]]
name = "cross"
section = "bar"
points = ["a", "c"]
elements = 1
"""


def test_rail_side_must_match_its_name(tmp_path):
    good = RAIL_BASE + '\n[[rails]]\nname = "port_top"\nmember = "left"\n'
    read_definition(write(tmp_path, good))
    bad = RAIL_BASE + '\n[[rails]]\nname = "port_top"\nmember = "right"\n'
    with pytest.raises(ConfigError) as info:
        read_definition(write(tmp_path, bad))
    assert str(info.value) == (
        "frame.toml: rails[0].member = 'right': rail 'port_top' is on the port side, so its y "
        "must be y > 0 [m] (port = +y); got y = -0.45"
    )
    bad = RAIL_BASE + '\n[[rails]]\nname = "starboard_side"\nmember = "left"\n'
    with pytest.raises(ConfigError, match=r"rails\[0\]\.member = 'left'.*must be y < 0"):
        read_definition(write(tmp_path, bad))


def test_wheel_side_must_match_its_name(tmp_path):
    bad = RAIL_BASE + '\n[[wheels]]\nname = "starboard_top_rear"\npoint = "a"\n'
    with pytest.raises(ConfigError, match=r"wheels\[0\]\.point = 'a': wheel 'starboard_top_rear'"):
        read_definition(write(tmp_path, bad))


def test_wheels_must_be_on_the_shuttle_part(tmp_path):
    write(tmp_path, RAIL_BASE, "base.toml")
    shuttle = """
[model]
name = "vehicle"
part = "shuttle"
extends = "base.toml"

[points]
wheel = [0.0, 0.45, 0.0]

[[rigid_links]]
master = "a"
slaves = ["wheel"]

[[wheels]]
name = "port_top_rear"
point = "{point}"
"""
    d = read_definition(write(tmp_path, shuttle.replace("{point}", "wheel"), "vehicle.toml"))
    assert d.wheels[0]["node"] == d.points["wheel"]
    with pytest.raises(ConfigError) as info:
        read_definition(write(tmp_path, shuttle.replace("{point}", "a"), "vehicle.toml"))
    assert str(info.value) == (
        "vehicle.toml: wheels[0].point: wheel 'port_top_rear' must be on a node of part "
        "'shuttle'; the point is in part 'track'"
    )
    # a wheel declared in the base file on its own node, but the model has a shuttle part
    base_wheel = RAIL_BASE + '\n[[wheels]]\nname = "port_top_front"\npoint = "b"\n'
    write(tmp_path, base_wheel, "base.toml")
    with pytest.raises(ConfigError, match=r"base.toml: wheels\[0\]\.point: .*part 'shuttle'"):
        read_definition(write(tmp_path, shuttle.replace("{point}", "wheel"), "vehicle.toml"))
    # without a shuttle part: the wheel belongs to the part of its own file
    read_definition(tmp_path / "base.toml")


def test_bundled_wheels_are_refused_on_rpv_nodes(tmp_path):
    import shutil

    for name in ("free_rpv.toml", "rpv_shuttle.toml"):
        shutil.copy(load_definition(name.removesuffix(".toml")).path, tmp_path / name)
    path = tmp_path / "rpv_shuttle.toml"
    text = path.read_text()
    old = 'name = "port_top_rear"\npoint = "port_top_rear_wheel"'
    assert old in text
    path.write_text(text.replace(old, 'name = "port_top_rear"\npoint = "port_wing_mid"'))
    with pytest.raises(ConfigError, match=r"rpv_shuttle.toml: wheels\[0\]\.point: .*'rpv'"):
        read_definition(path)


def test_surface_covered_length_cuts_the_tributary_lengths_by_hand(tmp_path):
    # member "beam": root -> corner, 16 elements of 0.125 m; node k has tributary
    # [0.125 (k - 1/2), 0.125 (k + 1/2)] cut to [0, 2]; covered 0.30 m: nodes 0 and 1 lie
    # wholly under it, node 2 keeps 0.3125 - 0.30 = 0.0125 m, the rest their full lengths.
    surface = '\n[[surface]]\nmember = "beam"\nwidth = 0.5\nnormal = [0.0, 0.0, -1.0]\n'
    d = read_definition(
        write(tmp_path, FRAME + surface.replace("width", "covered_length = 0.3\nwidth"))
    )
    full = read_definition(write(tmp_path, FRAME + surface, "full.toml"))
    areas = np.array([s[1] for s in d.surface])
    assert len(full.surface) == 17 and len(d.surface) == 15
    chain = d.members[0]["nodes"]
    assert [s[0] for s in d.surface] == chain[2:].tolist()
    expected = 0.5 * np.array([0.0125] + [0.125] * 13 + [0.0625])
    np.testing.assert_allclose(areas, expected, rtol=1e-12)
    assert areas.sum() == pytest.approx(0.5 * (2.0 - 0.3), rel=1e-12)
    assert sum(s[1] for s in full.surface) == pytest.approx(0.5 * 2.0, rel=1e-12)
    with pytest.raises(ConfigError) as info:
        read_definition(
            write(tmp_path, FRAME + surface.replace("width", "covered_length = 2.0\nwidth"))
        )
    assert "surface[0].covered_length = 2 is out of range: expected a length in [0, 2) [m]" in str(
        info.value
    )


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            'name = "port_top"\nmember = "port_top_rail"',
            'name = "port_top"\nmember = "port_side_rail"',
            "launcher.toml: rails[2].member = 'port_side_rail': already the member of rail "
            "'port_top'; each rail needs its own member",
        ),
        (
            'name = "port_top"\nmember = "port_top_rail"\n\n[[rails]]\nname = "port_bottom"\n'
            'member = "port_bottom_rail"',
            'name = "port_top"\nmember = "port_bottom_rail"\n\n[[rails]]\nname = "port_bottom"\n'
            'member = "port_top_rail"',
            "launcher.toml: rails[1].member = 'port_top_rail': rail port_bottom must lie below "
            "rail port_top (z < 1.05 m); got z = 1.2",
        ),
        (
            'name = "starboard_top"\nmember = "starboard_top_rail"\n\n[[rails]]\n'
            'name = "starboard_bottom"\nmember = "starboard_bottom_rail"\n\n[[rails]]\n'
            'name = "starboard_side"\nmember = "starboard_side_rail"',
            'name = "starboard_side"\nmember = "starboard_top_rail"\n\n[[rails]]\n'
            'name = "starboard_bottom"\nmember = "starboard_bottom_rail"\n\n[[rails]]\n'
            'name = "starboard_top"\nmember = "starboard_side_rail"',
            "launcher.toml: rails[3].member = 'starboard_top_rail': rail starboard_side must "
            "lie outboard of rail starboard_top (|y| > 0.55 m); got y = -0.45",
        ),
    ],
)
def test_bundled_rails_are_refused_on_the_wrong_member(tmp_path, old, new, message):
    text = load_definition("launcher").path.read_text()
    assert old in text
    path = write(tmp_path, text.replace(old, new, 1), "launcher.toml")
    with pytest.raises(ConfigError) as info:
        read_definition(path)
    assert str(info.value) == message


def test_side_rail_must_be_outboard(tmp_path):
    text = RAIL_BASE.replace("c = [0.0, -0.45, 0.0]\nd = [4.0, -0.45, 0.0]", "")
    text = text.replace('[[members]]\nname = "right"', '[[members]]\nname = "guide"')
    text = text.replace('points = ["c", "d"]', 'points = ["e", "f"]')
    text = text.replace('points = ["a", "c"]', 'points = ["a", "e"]')
    text = text.replace("[points]\n", "[points]\ne = [0.0, 0.40, -0.1]\nf = [4.0, 0.40, -0.1]\n")
    text += '\n[[rails]]\nname = "port_top"\nmember = "left"\n'
    text += '\n[[rails]]\nname = "port_side"\nmember = "guide"\n'
    with pytest.raises(ConfigError) as info:
        read_definition(write(tmp_path, text))
    assert str(info.value) == (
        "frame.toml: rails[1].member = 'guide': rail port_side must lie outboard of rail "
        "port_top (|y| > 0.45 m); got y = 0.4"
    )


def test_hostile_model_files_are_refused_cleanly(tmp_path):
    """A binary file, a FIFO, TOML nested 5,000 deep: one ConfigError naming the file; a
    dangling link beside a model file does not stop it from loading (issue 17)."""
    import os

    from rpvuq.models import load_definition
    from rpvuq.paths import data_path

    binary = tmp_path / "bin.toml"
    binary.write_bytes(bytes(range(256)) * 4)
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    deep = tmp_path / "deep.toml"
    deep.write_text("a = " + "[" * 5000 + "]" * 5000 + "\n")
    for path, message in [
        (binary, "not a UTF-8 text file"),
        (fifo, "not a regular file"),
        (deep, "nested too deep"),
    ]:
        with pytest.raises(ConfigError, match=message):
            read_definition(path)
    model = tmp_path / "free_rpv.toml"
    model.write_text(data_path("models", "free_rpv.toml").read_text())
    (tmp_path / "dangling.toml").symlink_to(tmp_path / "nowhere.toml")
    assert load_definition(model).name


def test_extends_stays_beside_the_file(tmp_path):
    """``model.extends`` may not leave the file's folder (``../..``, absolute paths): the
    refusal names the key and does not read, or quote, the target."""
    inner = tmp_path / "inner"
    inner.mkdir()
    (tmp_path / "secret.toml").write_text('[model]\nname = "secret"\n')
    for base in ("../secret.toml", str(tmp_path / "secret.toml"), "../../../../etc/passwd"):
        path = inner / "m.toml"
        path.write_text(f'[model]\nname = "m"\nextends = "{base}"\n')
        with pytest.raises(
            ConfigError, match=r"model\.extends = .* lies outside the folder"
        ) as err:
            read_definition(path)
        assert "secret" not in str(err.value).replace("secret.toml", "")
