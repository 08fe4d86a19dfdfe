"""The checked model definition (:class:`ModelDefinition`) and its build into a
:class:`~rpvuq.models.body.BodyModel`; the file layout is described in
:mod:`rpvuq.models.definition`."""

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rpvuq.checks import Real
from rpvuq.errors import ConfigError
from rpvuq.fe.dofs import DOFS_PER_NODE, RY, RZ, UY, UZ
from rpvuq.fe.shape import BeamLine
from rpvuq.fe.structure import Structure
from rpvuq.models.body import BodyModel, Rail, Surface, Wheel, rail_of_wheel
from rpvuq.models.definition.panels import panel_areas, shell_section

__all__ = ["ModelDefinition", "Parameter", "wheel_normal"]

POSITIVE = Real(0.0, lo_open=True)


@dataclass(frozen=True)
class Parameter:
    """A named model parameter.

    Attributes
    ----------
    name : str
    value : float
        Nominal (or calibrated) value, > 0.
    lower, upper : float
        Bounds for calibration (``lower <= value <= upper``).
    source : Path
        The definition file that declares it.
    """

    name: str
    value: float
    lower: float
    upper: float
    source: Path


def _direction_of_rail(rail: str) -> int:
    return UY if rail.endswith("_side") else UZ


def wheel_normal(wheel: str) -> float:
    """The contact normal of a wheel (see :mod:`rpvuq.models.body`): +1 for a running wheel on
    a top rail, -1 for an up-stop wheel under a bottom rail, -1 for a port guide wheel, +1 for a
    starboard one."""
    rail = rail_of_wheel(wheel)
    if rail.endswith("_top"):
        return 1.0
    if rail.endswith("_bottom"):
        return -1.0
    return -1.0 if rail.startswith("port") else 1.0


@dataclass(frozen=True, eq=False)
class ModelDefinition:
    """A checked model definition (see the module docstring); build it with :meth:`build`.

    Attributes
    ----------
    name, description : str
    path : Path
        The file it was read from.
    parameters : dict[str, Parameter]
        Declared parameters (those of the base files too).
    nodes : ndarray, shape (n_nodes, 3)
        Node coordinates [m].
    node_part : ndarray of str, shape (n_nodes,)
        Part of each node.
    points : dict[str, int]
        Named nodes.
    members : list of dict
        ``{"name", "section", "nodes" (chain, ndarray), "orientation", "part"}``.
    panels : list of dict
        ``{"name", "section" (a shell section), "connectivity" (n_el, 4), "orientation",
        "drilling", "part"}``.
    """

    name: str
    description: str
    path: Path
    parameters: dict
    nodes: np.ndarray
    node_part: np.ndarray
    points: dict
    materials: dict
    sections: dict
    members: list
    masses: list
    springs: list
    rigid_links: list
    fixed: list
    rails: list
    wheels: list
    surface: list
    restraint: list
    target_mass: float | None
    target_frequency_hz: tuple
    damping_ratio: float
    parts: tuple = field(default=())
    ply_materials: dict = field(default_factory=dict)
    shell_sections: dict = field(default_factory=dict)
    panels: list = field(default_factory=list)
    expressions: tuple = field(default=())

    # ---------------------------------------------------------------------------------------
    def parameter_values(self, parameters: Mapping[str, float] | None = None) -> dict:
        """The declared parameter values, overridden by ``parameters`` (names must be declared,
        values finite and > 0)."""
        values = {n: p.value for n, p in self.parameters.items()}
        for key, v in (parameters or {}).items():
            if key not in values:
                raise ConfigError(
                    f"parameters[{key!r}]: not a parameter of model {self.name!r}; accepted: "
                    + ", ".join(sorted(values))
                )
            values[key] = POSITIVE.check(v, f"parameters[{key!r}]")
        if parameters:  # every value stays in its physical range (checked at entry otherwise)
            given = ", ".join(f"{k} = {v!r}" for k, v in parameters.items())
            for expression in self.expressions:
                if set(expression.names) & set(parameters):
                    expression.checked(values, f" with {given}")
        return values

    def element_arrays(self, parameters: Mapping[str, float] | None = None) -> dict:
        """Per-element arrays of the frame elements: connectivity (n_el, 2), E, G, A, Iy, Iz, J,
        rho (effective density with the added mass, ρ + added_mass_per_length/A: the added mass
        also gets the torsional inertia (added/A)(Iy + Iz), see the module docstring) and
        orientation (n_el, 3)."""
        p = self.parameter_values(parameters)
        conn, cols = [], {k: [] for k in ("E", "G", "A", "Iy", "Iz", "J", "rho")}
        orient = []
        for m in self.members:
            sec = self.sections[m["section"]]
            mat = self.materials[sec["material"]]
            area = sec["A"].value(p)
            values = {
                "E": mat["E"].value(p),
                "G": mat["G"].value(p),
                "A": area,
                "Iy": sec["Iy"].value(p),
                "Iz": sec["Iz"].value(p),
                "J": sec["J"].value(p),
                "rho": mat["rho"].value(p) + sec["added_mass_per_length"].value(p) / area,
            }
            chain = m["nodes"]
            n = len(chain) - 1
            conn.append(np.column_stack([chain[:-1], chain[1:]]))
            for k, v in values.items():
                cols[k].append(np.full(n, v))
            orient.append(np.broadcast_to(m["orientation"], (n, 3)))
        out = {k: np.concatenate(v) if v else np.zeros(0) for k, v in cols.items()}
        out["connectivity"] = np.concatenate(conn) if conn else np.zeros((0, 2), np.int64)
        out["orientation"] = np.concatenate(orient) if orient else np.zeros((0, 3))
        return out

    def structure(self, parameters: Mapping[str, float] | None = None) -> Structure:
        """The finite-element structure with the given parameter values."""
        p = self.parameter_values(parameters)
        el = self.element_arrays(p)
        s = Structure(nodes=self.nodes)
        if len(el["connectivity"]):
            s = s.with_frame_elements(
                el["connectivity"],
                E=el["E"],
                G=el["G"],
                A=el["A"],
                Iy=el["Iy"],
                Iz=el["Iz"],
                J=el["J"],
                rho=el["rho"],
                orientation=el["orientation"],
            )
        for panel in self.panels:
            section = self.shell_section(panel["section"], p)
            s = s.with_shell_elements(
                panel["connectivity"],
                section,
                drilling=panel["drilling"],
                orientation=panel["orientation"],
            )
        if self.masses:
            s = s.with_point_masses(
                [m["node"] for m in self.masses],
                [m["mass"].value(p) for m in self.masses],
                np.array([[e.value(p) for e in m["inertia"]] for m in self.masses]),
            )
        if self.springs:
            s = s.with_springs(
                [sp["node_i"] for sp in self.springs],
                [sp["node_j"] for sp in self.springs],
                [sp["dof"] for sp in self.springs],
                [sp["stiffness"].value(p) for sp in self.springs],
                [sp["damping"].value(p) for sp in self.springs],
            )
        if self.rigid_links:
            s = s.with_rigid_links(
                [link[0] for link in self.rigid_links], [link[1] for link in self.rigid_links]
            )
        if self.fixed:
            s = s.with_fixed_dofs(self.fixed)
        return s

    def shell_section(self, name: str, parameters: Mapping[str, float] | None = None):
        """The :class:`~rpvuq.fe.laminate.ShellSection` of shell section ``name``."""
        if name not in self.shell_sections:
            raise ConfigError(
                f"name = {name!r}: no such shell section; accepted: "
                + (", ".join(sorted(self.shell_sections)) or "none")
            )
        values = self.parameter_values(parameters)
        return shell_section(self.shell_sections[name], self.materials, self.ply_materials, values)

    def mass_of_parts(self, parameters: Mapping[str, float] | None = None) -> dict:
        """Mass [kg] per part from the definition: ``(rho A + added mass per length) L`` of
        every member (L its polyline length), the areal mass times the element areas of every
        panel, plus the point masses. Independent of assembly."""
        p = self.parameter_values(parameters)
        out = {part: 0.0 for part in self.parts}
        for m in self.members:
            sec = self.sections[m["section"]]
            mat = self.materials[sec["material"]]
            line_mass = mat["rho"].value(p) * sec["A"].value(p)
            line_mass += sec["added_mass_per_length"].value(p)
            xyz = self.nodes[m["nodes"]]
            length = float(np.sum(np.linalg.norm(np.diff(xyz, axis=0), axis=1)))
            out[m["part"]] += line_mass * length
        for panel in self.panels:
            areal = self.shell_section(panel["section"], p).I0
            area = panel_areas(self.nodes, panel["connectivity"]).sum()
            out[panel["part"]] += areal * float(area)
        for m in self.masses:
            out[self.node_part[m["node"]]] += m["mass"].value(p)
        return out

    def build(self, parameters: Mapping[str, float] | None = None) -> BodyModel:
        """The :class:`BodyModel` with the declared parameter values, overridden by
        ``parameters`` ({name: value > 0})."""
        p = self.parameter_values(parameters)
        structure = self.structure(p)
        rails = []
        for r in self.rails:
            chain = r["nodes"]
            direction = _direction_of_rail(r["name"])
            if direction == UZ:  # w = uz, rotation ry = -dw/dx
                disp, rot, sign = UZ, RY, -1
            else:  # w = uy, rotation rz = +dw/dx
                disp, rot, sign = UY, RZ, 1
            line = BeamLine(
                coordinates=self.nodes[chain, 0],
                displacement_dofs=DOFS_PER_NODE * chain + disp,
                rotation_dofs=DOFS_PER_NODE * chain + rot,
                rotation_sign=sign,
            )
            rails.append(Rail(name=r["name"], nodes=chain, line=line, direction=direction))
        wheels = [
            Wheel(
                name=w["name"],
                rail=rail_of_wheel(w["name"]),
                node=w["node"],
                direction=_direction_of_rail(rail_of_wheel(w["name"])),
                normal=wheel_normal(w["name"]),
                x=float(self.nodes[w["node"], 0]),
            )
            for w in self.wheels
        ]
        surface = None
        if self.surface:
            surface = Surface(
                nodes=np.array([s[0] for s in self.surface], dtype=np.int64),
                area=np.array([s[1] for s in self.surface]),
                normal=np.array([s[2] for s in self.surface]),
            )
        parts = {part: np.flatnonzero(self.node_part == part) for part in self.parts}
        return BodyModel(
            name=self.name,
            structure=structure,
            points=dict(self.points),
            wheels=tuple(wheels),
            rails=tuple(rails),
            parts=parts,
            surface=surface,
            restraint_dofs=np.array(self.restraint, dtype=np.int64),
            damping_ratio=self.damping_ratio,
            target_mass=self.target_mass,
            target_frequency_hz=np.array(self.target_frequency_hz, dtype=float),
            parameters=p,
        )
