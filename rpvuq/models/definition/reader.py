"""Reading a model definition: TOML layers (``model.extends``), one checked table at a time;
the file layout is described in :mod:`rpvuq.models.definition`."""

import itertools
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from rpvuq.checks import Real
from rpvuq.errors import ConfigError
from rpvuq.errors import show_value as _show
from rpvuq.fe.dofs import DOFS_PER_NODE
from rpvuq.fe.structure import GROUND
from rpvuq.files import contained, read_text
from rpvuq.models.body import RAILS, WHEELS
from rpvuq.models.definition.checks import (
    _MAX_ELEMENTS_PER_SEGMENT,
    _SERIES_NAME,
    AREA,
    COORDINATE,
    DAMPING,
    DENSITY,
    DIRECTION,
    INERTIA,
    LINE_MASS,
    MAX_ELEMENTS,
    MAX_ENTRIES,
    MAX_NODES,
    MIN_ELEMENT_LENGTH,
    MODULUS,
    POINT_INERTIA,
    POINT_MASS,
    STIFFNESS,
    _dofs,
    _err,
    _expression,
    _integer,
    _keys,
    _real,
    _series,
    _subst,
    _text,
    _vector,
    size_error,
)
from rpvuq.models.definition.connectivity import check_connected
from rpvuq.models.definition.model import ModelDefinition, Parameter
from rpvuq.models.definition.panels import (
    edge_nodes,
    read_panel,
    read_ply_materials,
    read_shell_sections,
)
from rpvuq.paths import data_directory

__all__ = ["read_definition"]

_TOP_KEYS = (
    "model",
    "parameters",
    "materials",
    "sections",
    "ply_materials",
    "shell_sections",
    "points",
    "point_series",
    "members",
    "panels",
    "masses",
    "springs",
    "rigid_links",
    "fixed",
    "rails",
    "wheels",
    "surface",
)


#: Largest model definition file accepted [bytes] (the bundled shell RPV is about 60 kB).
MAX_MODEL_BYTES = 8 * 2**20
#: A model's target mass [kg] and target frequencies [Hz].
TARGET_MASS = Real(0.0, 1e8, lo_open=True, unit="kg")
TARGET_FREQUENCY = Real(1e-3, 1e5, unit="Hz")
_WHY_NODES = (
    f"6 dofs each, {6 * MAX_NODES:,} dofs: ten times the bundled shell RPV+shuttle; the sparse "
    "eigen-solution's factor grows faster than the dofs"
)
_WHY_ELEMENTS = "the element matrices are assembled in memory before the eigen-solution"


def _load_toml(path: Path) -> dict:
    """A model file's TOML, read as a regular UTF-8 file of bounded size; its content is never
    echoed in an error."""
    text = read_text(path, what="model definition file", max_bytes=MAX_MODEL_BYTES)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: TOML syntax error: {exc}") from None
    except RecursionError:
        raise ConfigError(f"{path}: TOML syntax error: arrays or tables nested too deep") from None


def _layers(path: Path, seen=()) -> list[tuple[Path, dict]]:
    """The files of a definition, base first (following ``model.extends``)."""
    path = path.resolve()
    if path in seen:
        raise ConfigError(f"{path}: model.extends forms a cycle")
    data = _load_toml(path)
    model = data.get("model", {})
    if isinstance(model, Mapping) and "extends" in model:
        base = model["extends"]
        where = f"{path.name}: model.extends"
        if not isinstance(base, str) or not base:
            raise _err(where, base, "the name of a definition file, relative to this one")
        target = path.parent / base
        try:
            target = contained(target, (path.parent, data_directory()), where)
        except ConfigError:
            raise ConfigError(
                f"{where} = {base!r}: lies outside the folder of {path.name} and the bundled "
                "data; a definition extends only files beside it"
            ) from None
        if not target.is_file():
            raise ConfigError(
                f"{where} = {base!r}: file not found (looked for {str(target)!r}, relative to "
                f"{str(path)!r})"
            )
        return [*_layers(target, (*seen, path)), (path, data)]
    return [(path, data)]


class _Builder:
    """Accumulates the checked content of the layers of one definition."""

    def __init__(self):
        self.parameters: dict[str, Parameter] = {}
        self.materials: dict[str, dict] = {}
        self.sections: dict[str, dict] = {}
        self.coords: list[np.ndarray] = []
        self.node_part: list[str] = []
        self.points: dict[str, int] = {}
        self.point_paths: dict[str, str] = {}
        self.members: list[dict] = []
        self.ply_materials: dict[str, dict] = {}
        self.shell_sections: dict[str, dict] = {}
        self.panels: list[dict] = []
        self.masses: list[dict] = []
        self.springs: list[dict] = []
        self.rigid_links: list[tuple[int, int]] = []
        self.member_by_name: dict[str, dict] = {}  # look-ups in O(1): a file may hold 1e5
        self.panel_names: set[str] = set()
        self.slaves: set[int] = set()
        self.fixed: list[int] = []
        self.rails: list[dict] = []
        self.wheels: list[dict] = []
        self.surface: list[tuple] = []
        self.parts: list[str] = []
        self.expressions: list = []
        self.n_elements = 0
        self.n_entries = 0

    # -- helpers --------------------------------------------------------------------------
    def node_of(self, value: Any, path: str) -> int:
        name = _text(value, path, what="a point name")
        if name not in self.points:
            raise ConfigError(f"{path} = {_show(value)}: no such point")
        return self.points[name]

    def reserve(self, path: str, nodes: int = 0, elements: int = 0):
        """Refuse (naming ``path``) ``nodes`` more nodes and ``elements`` more elements when the
        model would pass :data:`MAX_NODES` or :data:`MAX_ELEMENTS`; called before they are
        allocated."""
        if len(self.coords) + nodes > MAX_NODES:
            raise size_error(path, "nodes", len(self.coords) + nodes, MAX_NODES, _WHY_NODES)
        if self.n_elements + elements > MAX_ELEMENTS:
            total = self.n_elements + elements
            raise size_error(path, "elements", total, MAX_ELEMENTS, _WHY_ELEMENTS)
        self.n_elements += elements

    def add_point(self, name: str, xyz: np.ndarray, part: str, path: str):
        self.reserve(path, nodes=1)
        if name in self.points:
            raise ConfigError(f"{path}: point {name!r} is defined twice")
        self.points[name] = len(self.coords)
        self.point_paths[name] = path
        self.coords.append(xyz)
        self.node_part.append(part)

    def expr(self, value, path, rule):
        out = _expression(value, path, self.parameters, rule)
        self.expressions.append(out)
        return out

    # -- tables ---------------------------------------------------------------------------
    def read(self, path: Path, data: dict, part: str):
        f = f"{path.name}:"
        unknown = sorted(set(data) - set(_TOP_KEYS))
        if unknown:
            raise ConfigError(f"{f} {unknown[0]}: unknown table; accepted: {', '.join(_TOP_KEYS)}")
        self.parts.append(part)
        self._parameters(path, data.get("parameters", {}))
        self._materials(f, data.get("materials", {}))
        self._sections(f, data.get("sections", {}))
        read_ply_materials(self, f, data.get("ply_materials", {}))
        read_shell_sections(self, f, data.get("shell_sections", {}))
        self._points(f, data.get("points", {}), data.get("point_series", []), part)
        readers = (
            ("members", self._member),
            ("panels", self._panel),
            ("masses", self._mass),
            ("springs", self._spring),
            ("rigid_links", self._rigid_link),
            ("fixed", self._fixed),
            ("rails", self._rail),
            ("wheels", self._wheel),
            ("surface", self._surface),
        )
        for key, _ in readers:  # the entries with their repeats, counted before any is read
            entries = data.get(key, [])
            if not isinstance(entries, list):
                raise _err(f"{f} {key}", entries, f"an array of tables [[{key}]]")
            for k, entry in enumerate(entries):
                where = f"{f} {key}[{k}]"
                if not isinstance(entry, Mapping):
                    raise _err(where, entry, "a table")
                self.n_entries += len(_series(entry, where))
                if self.n_entries > MAX_ENTRIES:
                    why = "members, panels, masses, springs, ... counted with their repeats"
                    total = self.n_entries
                    raise size_error(f"{where}.i", "entries", total, MAX_ENTRIES, why)
        for key, reader in readers:
            entries = data.get(key, [])
            for k, entry in enumerate(entries):
                where = f"{f} {key}[{k}]"
                for i, sub in _series(entry, where):
                    item = {a: _subst(b, i) for a, b in entry.items() if a != "i"}
                    reader(item, sub, part)

    def _parameters(self, path: Path, table):
        where = f"{path.name}: parameters"
        if not isinstance(table, Mapping):
            raise _err(where, table, "a table")
        for name, spec in table.items():
            p = f"{where}.{name}"
            _text(name, p)
            if name in self.parameters:
                raise ConfigError(f"{p}: already defined in {self.parameters[name].source.name}")
            if isinstance(spec, Mapping):
                spec = _keys(spec, p, ("value",), ("lower", "upper"))
                value = _real(spec["value"], f"{p}.value", lo=0.0, lo_open=True)
                lower = _real(spec.get("lower", value), f"{p}.lower", lo=0.0, lo_open=True)
                upper = _real(spec.get("upper", value), f"{p}.upper", lo=0.0, lo_open=True)
                if not lower <= value <= upper:
                    raise ConfigError(
                        f"{p} = {_show(dict(spec))}: expected lower <= value <= upper"
                    )
            else:
                value = _real(spec, p, lo=0.0, lo_open=True)
                lower = upper = value
            self.parameters[name] = Parameter(name, value, lower, upper, path)

    def _materials(self, f, table):
        if not isinstance(table, Mapping):
            raise _err(f"{f} materials", table, "a table of [materials.NAME]")
        for name, spec in table.items():
            p = f"{f} materials.{name}"
            _text(name, p)
            if name in self.materials:
                raise ConfigError(f"{p}: material {name!r} is defined twice")
            spec = _keys(spec, p, ("E", "G", "rho"), ())
            self.materials[name] = {
                "E": self.expr(spec["E"], f"{p}.E", MODULUS),
                "G": self.expr(spec["G"], f"{p}.G", MODULUS),
                "rho": self.expr(spec["rho"], f"{p}.rho", DENSITY),
            }

    def _sections(self, f, table):
        if not isinstance(table, Mapping):
            raise _err(f"{f} sections", table, "a table of [sections.NAME]")
        for name, spec in table.items():
            p = f"{f} sections.{name}"
            _text(name, p)
            if name in self.sections:
                raise ConfigError(f"{p}: section {name!r} is defined twice")
            spec = _keys(spec, p, ("material", "A", "Iy", "Iz", "J"), ("added_mass_per_length",))
            material = _text(spec["material"], f"{p}.material")
            if material not in self.materials:
                raise ConfigError(
                    f"{p}.material = {material!r}: no such material; accepted: "
                    + ", ".join(sorted(self.materials))
                )
            sec = {"material": material}
            for key, rule in (("A", AREA), ("Iy", INERTIA), ("Iz", INERTIA), ("J", INERTIA)):
                sec[key] = self.expr(spec[key], f"{p}.{key}", rule)
            sec["added_mass_per_length"] = self.expr(
                spec.get("added_mass_per_length", 0.0), f"{p}.added_mass_per_length", LINE_MASS
            )
            self.sections[name] = sec

    def _points(self, f, table, series, part):
        if not isinstance(table, Mapping):
            raise _err(f"{f} points", table, "a table name = [x, y, z]")
        for name, xyz in table.items():
            p = f"{f} points.{name}"
            _text(name, p)
            self.add_point(name, _vector(xyz, p), part, p)
        if not isinstance(series, list):
            raise _err(f"{f} point_series", series, "an array of tables")
        for k, entry in enumerate(series):
            p = f"{f} point_series[{k}]"
            entry = _keys(entry, p, ("name", "i", "start", "step"), ())
            name = _text(entry["name"], f"{p}.name", _SERIES_NAME, "a name with {i}")
            if "{i}" not in name:
                raise ConfigError(f"{p}.name = {name!r}: expected a name with {{i}} in it")
            start = _vector(entry["start"], f"{p}.start")
            step = _vector(entry["step"], f"{p}.step")
            indices = _series(entry, p)
            first, last = indices[0][0], indices[-1][0]
            end = start + (last - first) * step
            if np.max(np.abs(end)) > COORDINATE.hi:
                raise ConfigError(
                    f"{p}: the last point of the series lies at {end.tolist()}; accepted: "
                    f"coordinates {COORDINATE.describe()}"
                )
            self.reserve(f"{p}.i", nodes=len(indices))
            for i, _ in indices:
                self.add_point(name.replace("{i}", str(i)), start + (i - first) * step, part, p)

    def _member(self, entry, p, part):
        entry = _keys(entry, p, ("name", "section", "points", "elements"), ("orientation", "j"))
        name = _text(entry["name"], f"{p}.name")
        if name in self.member_by_name:
            raise ConfigError(f"{p}.name = {name!r}: member defined twice")
        section = _text(entry["section"], f"{p}.section")
        if section not in self.sections:
            raise ConfigError(
                f"{p}.section = {section!r}: no such section; accepted: "
                + ", ".join(sorted(self.sections))
            )
        pts = entry["points"]
        if isinstance(pts, str) and "j" in entry:
            if "{j}" not in pts:
                raise _err(f"{p}.points", pts, "a point name with {j} (with the key j)")
            pts = [pts.replace("{j}", str(j)) for j, _ in _series(entry, p, "j")]
        elif "j" in entry:
            raise ConfigError(f"{p}.j: only with points = a name holding {{j}}")
        if not isinstance(pts, list) or len(pts) < 2:
            raise _err(f"{p}.points", pts, "an array of at least 2 point names")
        chain_points = [self.node_of(v, f"{p}.points[{k}]") for k, v in enumerate(pts)]
        n_seg = len(chain_points) - 1
        counts = entry["elements"]
        if isinstance(counts, list):
            if len(counts) != n_seg:
                raise _err(
                    f"{p}.elements", counts, f"one integer or an array of {n_seg} (one per segment)"
                )
            counts = [
                _integer(c, f"{p}.elements[{k}]", 1, _MAX_ELEMENTS_PER_SEGMENT)
                for k, c in enumerate(counts)
            ]
        else:
            counts = [_integer(counts, f"{p}.elements", 1, _MAX_ELEMENTS_PER_SEGMENT)] * n_seg
        self.reserve(f"{p}.elements", nodes=sum(counts) - n_seg, elements=sum(counts))
        orientation = np.zeros(3)
        if "orientation" in entry:
            orientation = _vector(entry["orientation"], f"{p}.orientation", DIRECTION)
            if not np.any(orientation):
                raise ConfigError(f"{p}.orientation: expected a non-zero vector")
        chain = [chain_points[0]]
        for k, (a, b) in enumerate(itertools.pairwise(chain_points)):
            xa, xb = self.coords[a], self.coords[b]
            length = float(np.linalg.norm(xb - xa))
            if length <= 0:
                raise ConfigError(f"{p}.points[{k}..{k + 1}]: the two points coincide")
            if length / counts[k] < MIN_ELEMENT_LENGTH:
                raise ConfigError(
                    f"{p}.elements: segment {k} ({length:.4g} m) in {counts[k]} elements of "
                    f"{length / counts[k]:.3g} m; accepted: elements of at least "
                    f"{MIN_ELEMENT_LENGTH:g} m"
                )
            axis = (xb - xa) / length
            if np.any(orientation) and np.linalg.norm(np.cross(axis, orientation)) < 1e-8 * (
                np.linalg.norm(orientation)
            ):
                raise ConfigError(f"{p}.orientation is parallel to segment {k}")
            n_el = counts[k]
            for j in range(1, n_el):
                self.coords.append(xa + (xb - xa) * j / n_el)
                self.node_part.append(part)
                chain.append(len(self.coords) - 1)
            chain.append(b)
        member = {
            "name": name,
            "section": section,
            "nodes": np.array(chain, dtype=np.int64),
            "orientation": orientation,
            "part": part,
            "path": p,
        }
        self.members.append(member)
        self.member_by_name[name] = member

    def _mass(self, entry, p, part):
        entry = _keys(entry, p, ("point", "mass"), ("inertia",))
        node = self.node_of(entry["point"], f"{p}.point")
        mass = self.expr(entry["mass"], f"{p}.mass", POINT_MASS)
        inertia = entry.get("inertia", [0.0, 0.0, 0.0])
        if not isinstance(inertia, list) or len(inertia) != 3:
            raise _err(f"{p}.inertia", inertia, "an array [Ixx, Iyy, Izz] of values [kg m²]")
        inertia = [self.expr(v, f"{p}.inertia[{k}]", POINT_INERTIA) for k, v in enumerate(inertia)]
        self.masses.append({"node": node, "mass": mass, "inertia": inertia})

    def _per_dof(self, value, path, n, rule):
        if isinstance(value, list):
            if len(value) != n:
                raise _err(path, value, f"one value or an array of {n} values [{rule.unit}]")
            return [self.expr(v, f"{path}[{k}]", rule) for k, v in enumerate(value)]
        return [self.expr(value, path, rule)] * n

    def _spring(self, entry, p, part):
        entry = _keys(entry, p, ("point", "to", "dofs", "stiffness"), ("damping",))
        node_i = self.node_of(entry["point"], f"{p}.point")
        to = entry["to"]
        node_j = GROUND if to == "ground" else self.node_of(to, f"{p}.to")
        if node_j == node_i:
            raise ConfigError(f"{p}.to = {to!r}: a spring needs two different points")
        dofs = _dofs(entry["dofs"], f"{p}.dofs")
        k = self._per_dof(entry["stiffness"], f"{p}.stiffness", len(dofs), STIFFNESS)
        c = self._per_dof(entry.get("damping", 0.0), f"{p}.damping", len(dofs), DAMPING)
        for d, kk, cc in zip(dofs, k, c, strict=True):
            self.springs.append(
                {"node_i": node_i, "node_j": node_j, "dof": d, "stiffness": kk, "damping": cc}
            )

    def _rigid_link(self, entry, p, part):
        entry = _keys(entry, p, ("master", "slaves"), ())
        master = self.node_of(entry["master"], f"{p}.master")
        slaves = entry["slaves"]
        if not isinstance(slaves, list) or not slaves:
            raise _err(f"{p}.slaves", slaves, "a non-empty array of point names")
        for k, s in enumerate(slaves):
            node = self.node_of(s, f"{p}.slaves[{k}]")
            if node == master:
                raise ConfigError(f"{p}.slaves[{k}] = {s!r}: the master cannot be its own slave")
            if node in self.slaves:
                raise ConfigError(f"{p}.slaves[{k}] = {s!r}: already a slave of another link")
            self.rigid_links.append((master, node))
            self.slaves.add(node)

    def _panel(self, entry, p, part):
        read_panel(self, entry, p, part)

    def _fixed(self, entry, p, part):
        if "edge" in entry:
            entry = _keys(entry, p, ("edge", "dofs"), ())
            nodes = edge_nodes(self, entry["edge"], f"{p}.edge")
        else:
            entry = _keys(entry, p, ("point", "dofs"), ())
            nodes = [self.node_of(entry["point"], f"{p}.point")]
        dofs = _dofs(entry["dofs"], f"{p}.dofs")
        self.fixed.extend(DOFS_PER_NODE * node + d for node in nodes for d in dofs)

    def _member_chain(self, value, path):
        name = _text(value, path, what="a member name")
        if name in self.member_by_name:
            return self.member_by_name[name]
        raise ConfigError(f"{path} = {name!r}: no such member")

    def _rail(self, entry, p, part):
        entry = _keys(entry, p, ("name", "member"), ())
        name = entry["name"]
        if name not in RAILS:
            raise ConfigError(f"{p}.name = {_show(name)} is not accepted: expected one of {RAILS}")
        if any(r["name"] == name for r in self.rails):
            raise ConfigError(f"{p}.name = {name!r}: rail defined twice")
        chain = self._member_chain(entry["member"], f"{p}.member")["nodes"]
        xyz = np.array([self.coords[n] for n in chain])
        if np.any(np.diff(xyz[:, 0]) <= 0) or np.ptp(xyz[:, 1]) > 1e-9 or np.ptp(xyz[:, 2]) > 1e-9:
            raise ConfigError(
                f"{p}.member = {entry['member']!r}: a rail must be a straight chain along +x "
                "(x strictly increasing, y and z constant)"
            )
        _check_side(name, float(xyz[0, 1]), f"{p}.member = {entry['member']!r}", "rail")
        for other in self.rails:
            if other["member"] == entry["member"]:
                raise ConfigError(
                    f"{p}.member = {entry['member']!r}: already the member of rail "
                    f"{other['name']!r}; each rail needs its own member"
                )
        self.rails.append(
            {"name": name, "nodes": chain, "member": entry["member"], "path": f"{p}.member"}
        )

    def _wheel(self, entry, p, part):
        entry = _keys(entry, p, ("name", "point"), ())
        name = entry["name"]
        if name not in WHEELS:
            raise ConfigError(f"{p}.name = {_show(name)} is not accepted: expected one of {WHEELS}")
        if any(w["name"] == name for w in self.wheels):
            raise ConfigError(f"{p}.name = {name!r}: wheel defined twice")
        node = self.node_of(entry["point"], f"{p}.point")
        _check_side(name, float(self.coords[node][1]), f"{p}.point = {entry['point']!r}", "wheel")
        self.wheels.append({"name": name, "node": node, "path": f"{p}.point", "part": part})

    def _surface(self, entry, p, part):
        if "member" in entry:
            entry = _keys(entry, p, ("member", "width", "normal"), ("covered_length",))
            chain = self._member_chain(entry["member"], f"{p}.member")["nodes"]
            width = _real(entry["width"], f"{p}.width", lo=0.0, lo_open=True, hi=1e3, unit="m")
            normal = self._normal(entry["normal"], f"{p}.normal")
            xyz = np.array([self.coords[n] for n in chain])
            s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xyz, axis=0), axis=1))])
            covered = _real(entry.get("covered_length", 0.0), f"{p}.covered_length", lo=0.0)
            if covered >= s[-1]:
                raise ConfigError(
                    f"{p}.covered_length = {covered:g} is out of range: expected a length in "
                    f"[0, {s[-1]:g}) [m] (the member's length)"
                )
            # tributary interval of each node along the member, cut to the exposed [covered, L]
            mid = (s[:-1] + s[1:]) / 2
            start = np.maximum(np.concatenate([[0.0], mid]), covered)
            end = np.concatenate([mid, [s[-1]]])
            exposed = np.maximum(end - start, 0.0)
            for n, length in zip(chain, exposed, strict=True):
                if length > 0:
                    self.surface.append((int(n), float(length * width), normal))
        else:
            entry = _keys(entry, p, ("point", "area", "normal"), ())
            node = self.node_of(entry["point"], f"{p}.point")
            area = _real(entry["area"], f"{p}.area", lo=0.0, lo_open=True, hi=1e6, unit="m²")
            self.surface.append((node, area, self._normal(entry["normal"], f"{p}.normal")))

    @staticmethod
    def _normal(value, path):
        v = _vector(value, path, DIRECTION)
        norm = float(np.linalg.norm(v))
        if norm == 0:
            raise ConfigError(f"{path} = {_show(value)}: expected a non-zero vector")
        return v / norm


def _check_side(name: str, y: float, where: str, what: str) -> None:
    """A port rail or wheel lies at y > 0, a starboard one at y < 0 (``rpvuq.models.body``)."""
    port = name.startswith("port")
    if (y > 0) if port else (y < 0):
        return
    side, accepted = ("port", "y > 0") if port else ("starboard", "y < 0")
    raise ConfigError(
        f"{where}: {what} {name!r} is on the {side} side, so its y must be {accepted} [m] "
        f"(port = +y); got y = {y:g}"
    )


def _check_rail_levels(builder: _Builder) -> None:
    """On each side: the top rail above the bottom rail, the side rail outboard of the top and
    bottom rails (the layout of :mod:`rpvuq.models.body`)."""
    at = {r["name"]: (r, builder.coords[r["nodes"][0]]) for r in builder.rails}
    for side in ("port", "starboard"):
        top, bottom, guide = (at.get(f"{side}_{kind}") for kind in ("top", "bottom", "side"))
        if top and bottom and not top[1][2] > bottom[1][2]:
            raise ConfigError(
                f"{bottom[0]['path']} = {bottom[0]['member']!r}: rail {side}_bottom must lie "
                f"below rail {side}_top (z < {top[1][2]:g} m); got z = {bottom[1][2]:g}"
            )
        for inner in (top, bottom):
            if guide and inner and not abs(guide[1][1]) > abs(inner[1][1]):
                raise ConfigError(
                    f"{guide[0]['path']} = {guide[0]['member']!r}: rail {side}_side must lie "
                    f"outboard of rail {inner[0]['name']} (|y| > {abs(inner[1][1]):g} m); got "
                    f"y = {guide[1][1]:g}"
                )


def _check_wheel_parts(builder: _Builder) -> None:
    """Every wheel on a node of the part ``"shuttle"`` if the model has one, else on a node of
    the part of the file that declares it."""
    for w in builder.wheels:
        required = "shuttle" if "shuttle" in builder.parts else w["part"]
        actual = builder.node_part[w["node"]]
        if actual != required:
            raise ConfigError(
                f"{w['path']}: wheel {w['name']!r} must be on a node of part {required!r}; "
                f"the point is in part {actual!r}"
            )


def _model_table(path: Path, data: dict, builder: _Builder) -> dict:
    p = f"{path.name}: model"
    if "model" not in data:
        raise ConfigError(f"{path.name}: model: missing required table [model]")
    spec = _keys(
        data["model"],
        p,
        ("name",),
        (
            "description",
            "part",
            "extends",
            "target_mass",
            "target_frequency_hz",
            "damping_ratio",
            "restraint",
        ),
    )
    out = {"name": _text(spec["name"], f"{p}.name")}
    desc = spec.get("description", "")
    if not isinstance(desc, str):
        raise _err(f"{p}.description", desc, "a string")
    out["description"] = desc
    out["part"] = _text(spec.get("part", out["name"]), f"{p}.part")
    out["target_mass"] = None
    if "target_mass" in spec:
        out["target_mass"] = TARGET_MASS.check(spec["target_mass"], f"{p}.target_mass")
    freq = spec.get("target_frequency_hz", [])
    if not isinstance(freq, list):
        raise _err(
            f"{p}.target_frequency_hz",
            freq,
            f"an array of increasing numbers, each {TARGET_FREQUENCY.describe()}",
        )
    freq = [TARGET_FREQUENCY.check(v, f"{p}.target_frequency_hz[{k}]") for k, v in enumerate(freq)]
    if any(b <= a for a, b in itertools.pairwise(freq)):
        raise ConfigError(f"{p}.target_frequency_hz = {freq}: expected increasing numbers")
    out["target_frequency_hz"] = tuple(freq)
    damping = spec.get("damping_ratio", 0.04)
    damping = _real(damping, f"{p}.damping_ratio", lo=0.0)
    if damping >= 1.0:
        raise ConfigError(f"{p}.damping_ratio = {damping!r} is out of range: expected [0, 1)")
    out["damping_ratio"] = damping
    out["restraint_spec"] = spec.get("restraint")
    return out


def read_definition(path) -> ModelDefinition:
    """Read and check a model definition file (and the files it extends).

    Parameters
    ----------
    path : str or Path
        The TOML file.

    Returns
    -------
    ModelDefinition
    """
    path = Path(path)
    layers = _layers(path)
    builder = _Builder()
    model = None
    for layer_path, data in layers:
        model = _model_table(layer_path, data, builder)
        if model["part"] in builder.parts:
            raise ConfigError(
                f"{layer_path.name}: model.part = {model['part']!r} is used by a base file"
            )
        builder.read(layer_path, data, model["part"])
    if not builder.coords:
        raise ConfigError(f"{path.name}: the model has no points")
    _check_rail_levels(builder)
    _check_wheel_parts(builder)
    check_connected(builder)
    restraint = []
    spec = model["restraint_spec"]
    if spec is not None:
        p = f"{layers[-1][0].name}: model.restraint"
        spec = _keys(spec, p, ("point", "dofs"), ())
        node = builder.node_of(spec["point"], f"{p}.point")
        restraint = [DOFS_PER_NODE * node + d for d in _dofs(spec["dofs"], f"{p}.dofs")]
    return ModelDefinition(
        name=model["name"],
        description=model["description"],
        path=path.resolve(),
        parameters=builder.parameters,
        nodes=np.array(builder.coords, dtype=float),
        node_part=np.array(builder.node_part),
        points=builder.points,
        materials=builder.materials,
        sections=builder.sections,
        members=builder.members,
        ply_materials=builder.ply_materials,
        shell_sections=builder.shell_sections,
        panels=builder.panels,
        masses=builder.masses,
        springs=builder.springs,
        rigid_links=builder.rigid_links,
        fixed=builder.fixed,
        rails=builder.rails,
        wheels=builder.wheels,
        surface=builder.surface,
        restraint=restraint,
        target_mass=model["target_mass"],
        target_frequency_hz=model["target_frequency_hz"],
        damping_ratio=model["damping_ratio"],
        parts=tuple(builder.parts),
        expressions=tuple(builder.expressions),
    )
