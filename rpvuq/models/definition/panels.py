"""Shell panels of a model definition: ply materials, shell sections (isotropic or layered) and
quadrilateral panels meshed into four-node shell elements (:mod:`rpvuq.fe.shell`).

Tables (see :mod:`rpvuq.models.definition` for the rest of the file layout)
---------------------------------------------------------------------------
``[ply_materials.NAME]``
    ``E1``, ``E2``, ``G12``, ``G13``, ``G23`` [Pa] > 0, ``nu12`` [-] and ``rho`` [kg/m³] >= 0
    (values; ``nu12`` a plain number, ``nu12² E2/E1 < 1``).
``[shell_sections.NAME]``
    Either ``material`` (a ``[materials]`` entry: isotropic, ``ν = E/(2G) - 1`` in (-1, 0.5))
    and ``thickness`` [m] (value), or ``layup``: an array of ``{ply = NAME, thickness = value,
    angle = deg}`` from the bottom (the side opposite the panel normal) up, the angle measured
    from the panel's orientation about its normal; optional ``shear_correction`` in (0, 1]
    (default 5/6). The section follows by classical lamination theory
    (:mod:`rpvuq.fe.laminate`).
``[[panels]]``
    ``name``, ``section``, ``points = [a, b, c, d]`` (four named points, counter-clockwise
    about the panel normal), ``elements = [n1, n2]`` (elements along a→b and along b→c,
    1..200 each), optional ``orientation`` (the reference direction of the layup, default the
    global x axis, see :func:`rpvuq.fe.shell.shell_frame`), optional ``drilling`` factor > 0.
    The panel is the bilinear surface through the four points, meshed into ``n1 × n2``
    elements. A panel node that coincides (within 1e-9 of the panel size) with a node that
    exists when the panel is read (a point, a node of a member or panel read before it, in this
    file or a base file) is that node, so panels, members and masses join at shared nodes; the
    corners are the named points themselves.
``[[fixed]]`` with ``edge = [a, b]``
    fixes ``dofs`` at every node on the straight segment from point ``a`` to point ``b``
    (within 1e-9 of its length), e.g. a panel edge.
"""

from collections.abc import Mapping
from typing import Any

import numpy as np

from rpvuq.checks import Real
from rpvuq.errors import ConfigError
from rpvuq.errors import show_value as _show
from rpvuq.fe.laminate import Ply, laminate_section
from rpvuq.fe.shell import DEFAULT_DRILLING, shell_frame
from rpvuq.models.definition.checks import (
    DENSITY,
    DIRECTION,
    MODULUS,
    THICKNESS,
    _err,
    _integer,
    _keys,
    _real,
    _text,
    _vector,
)

__all__ = ["panel_areas", "shell_section"]

_MAX_PANEL_ELEMENTS = 200
_MERGE_TOL = 1e-9
_PLY_KEYS = ("E1", "E2", "G12", "G13", "G23", "nu12", "rho")
#: The major Poisson ratio of a ply [-] (``nu12² E2/E1 < 1`` is checked besides).
POISSON = Real(-1e3, 1e3, unit="-")
#: A ply angle [deg].
ANGLE = Real(-360.0, 360.0, unit="deg")
#: The drilling-stiffness factor of a panel (default 0.05, :mod:`rpvuq.fe.shell`).
DRILLING = Real(0.0, 100.0, lo_open=True)


def read_ply_materials(builder, f: str, table: Any) -> None:
    """Check ``[ply_materials]`` into ``builder.ply_materials``."""
    if not isinstance(table, Mapping):
        raise _err(f"{f} ply_materials", table, "a table of [ply_materials.NAME]")
    for name, spec in table.items():
        p = f"{f} ply_materials.{name}"
        _text(name, p)
        if name in builder.ply_materials:
            raise ConfigError(f"{p}: ply material {name!r} is defined twice")
        spec = _keys(spec, p, _PLY_KEYS, ())
        out = {}
        for key in ("E1", "E2", "G12", "G13", "G23"):
            out[key] = builder.expr(spec[key], f"{p}.{key}", MODULUS)
        out["rho"] = builder.expr(spec["rho"], f"{p}.rho", DENSITY)
        out["nu12"] = POISSON.check(spec["nu12"], f"{p}.nu12")
        e1, e2 = (
            out[k].value({n: q.value for n, q in builder.parameters.items()}) for k in ("E1", "E2")
        )
        if out["nu12"] ** 2 * e2 / e1 >= 1.0:
            raise ConfigError(
                f"{p}.nu12 = {out['nu12']!r} is out of range: expected nu12² E2/E1 < 1"
            )
        builder.ply_materials[name] = out


def read_shell_sections(builder, f: str, table: Any) -> None:
    """Check ``[shell_sections]`` into ``builder.shell_sections``."""
    if not isinstance(table, Mapping):
        raise _err(f"{f} shell_sections", table, "a table of [shell_sections.NAME]")
    nominal = {n: q.value for n, q in builder.parameters.items()}
    for name, spec in table.items():
        p = f"{f} shell_sections.{name}"
        _text(name, p)
        if name in builder.shell_sections:
            raise ConfigError(f"{p}: shell section {name!r} is defined twice")
        if isinstance(spec, Mapping) and "layup" in spec:
            spec = _keys(spec, p, ("layup",), ("shear_correction",))
            layup = spec["layup"]
            if not isinstance(layup, list) or not layup:
                raise _err(f"{p}.layup", layup, "a non-empty array of {ply, thickness, angle}")
            plies = []
            for k, ply in enumerate(layup):
                q = f"{p}.layup[{k}]"
                ply = _keys(ply, q, ("ply", "thickness"), ("angle",))
                material = _text(ply["ply"], f"{q}.ply")
                if material not in builder.ply_materials:
                    raise ConfigError(
                        f"{q}.ply = {material!r}: no such ply material; accepted: "
                        + (", ".join(sorted(builder.ply_materials)) or "none")
                    )
                plies.append(
                    {
                        "ply": material,
                        "thickness": builder.expr(ply["thickness"], f"{q}.thickness", THICKNESS),
                        "angle": ANGLE.check(ply.get("angle", 0.0), f"{q}.angle"),
                    }
                )
            section = {"layup": plies}
        else:
            spec = _keys(spec, p, ("material", "thickness"), ("shear_correction",))
            material = _text(spec["material"], f"{p}.material")
            if material not in builder.materials:
                raise ConfigError(
                    f"{p}.material = {material!r}: no such material; accepted: "
                    + ", ".join(sorted(builder.materials))
                )
            mat = builder.materials[material]
            nu = mat["E"].value(nominal) / (2.0 * mat["G"].value(nominal)) - 1.0
            if not -1.0 < nu < 0.5:
                raise ConfigError(
                    f"{p}.material = {material!r}: E/(2G) - 1 = {nu:.4g} is not a Poisson ratio "
                    "in (-1, 0.5); accepted: an isotropic material, E/3 < G < E/2"
                )
            section = {
                "material": material,
                "thickness": builder.expr(spec["thickness"], f"{p}.thickness", THICKNESS),
            }
        kappa = _real(
            spec.get("shear_correction", 5.0 / 6.0), f"{p}.shear_correction", lo=0.0, lo_open=True
        )
        if kappa > 1.0:
            raise ConfigError(f"{p}.shear_correction = {kappa!r} is out of range: expected (0, 1]")
        section["shear_correction"] = kappa
        builder.shell_sections[name] = section


def shell_section(spec: dict, materials: dict, ply_materials: dict, values: Mapping):
    """The :class:`~rpvuq.fe.laminate.ShellSection` of a checked section with parameter
    ``values``."""
    if "layup" in spec:
        plies = []
        for ply in spec["layup"]:
            m = ply_materials[ply["ply"]]
            plies.append(
                Ply(
                    **{k: m[k].value(values) for k in ("E1", "E2", "G12", "G13", "G23", "rho")},
                    nu12=m["nu12"],
                    thickness=ply["thickness"].value(values),
                    angle=ply["angle"],
                )
            )
    else:
        m = materials[spec["material"]]
        e, g = m["E"].value(values), m["G"].value(values)
        plies = [Ply.isotropic(e, e / (2.0 * g) - 1.0, m["rho"].value(values),
                               spec["thickness"].value(values))]  # fmt: skip
    return laminate_section(plies, spec["shear_correction"])


def _mesh_nodes(builder, points: np.ndarray, tol: float, part: str, path: str) -> np.ndarray:
    """Node numbers of ``points`` (m, 3): an existing node within ``tol`` [m], else a new one
    (refused, naming ``path``, past the model's node cap)."""
    out = np.empty(len(points), dtype=np.int64)
    found = np.zeros(len(points), dtype=bool)
    if builder.coords:
        from scipy.spatial import cKDTree  # lazy: scipy.spatial only for models with panels

        dist, near = cKDTree(np.asarray(builder.coords)).query(points, distance_upper_bound=tol)
        found = np.isfinite(dist)
        out[found] = near[found]
    builder.reserve(path, nodes=int(np.count_nonzero(~found)))
    for k in np.flatnonzero(~found):  # new nodes, numbered in mesh order
        builder.coords.append(points[k])
        builder.node_part.append(part)
        out[k] = len(builder.coords) - 1
    return out


def read_panel(builder, entry: Any, p: str, part: str) -> None:
    """Check and mesh one ``[[panels]]`` entry into ``builder.panels``."""
    entry = _keys(entry, p, ("name", "section", "points", "elements"), ("orientation", "drilling"))
    name = _text(entry["name"], f"{p}.name")
    if name in builder.panel_names:
        raise ConfigError(f"{p}.name = {name!r}: panel defined twice")
    section = _text(entry["section"], f"{p}.section")
    if section not in builder.shell_sections:
        raise ConfigError(
            f"{p}.section = {section!r}: no such shell section; accepted: "
            + (", ".join(sorted(builder.shell_sections)) or "none")
        )
    pts = entry["points"]
    if not isinstance(pts, list) or len(pts) != 4:
        raise _err(f"{p}.points", pts, "an array of 4 point names")
    corners = [builder.node_of(v, f"{p}.points[{k}]") for k, v in enumerate(pts)]
    if len(set(corners)) != 4:
        raise ConfigError(f"{p}.points = {_show(pts)}: expected 4 different points")
    counts = entry["elements"]
    if not isinstance(counts, list) or len(counts) != 2:
        raise _err(f"{p}.elements", counts, "an array [n1, n2] of integers")
    n1, n2 = (
        _integer(c, f"{p}.elements[{k}]", 1, _MAX_PANEL_ELEMENTS) for k, c in enumerate(counts)
    )
    builder.reserve(f"{p}.elements", elements=n1 * n2)
    orientation = np.zeros(3)
    if "orientation" in entry:
        orientation = _vector(entry["orientation"], f"{p}.orientation", DIRECTION)
        if not np.any(orientation):
            raise ConfigError(f"{p}.orientation: expected a non-zero vector")
    drilling = DRILLING.check(entry.get("drilling", DEFAULT_DRILLING), f"{p}.drilling")
    xa, xb, xc, xd = (np.asarray(builder.coords[c], dtype=float) for c in corners)
    try:
        shell_frame(np.array([xa, xb, xc, xd]), orientation)
    except ConfigError as exc:
        raise ConfigError(
            f"{p}.points = {_show(pts)}: the panel must be a convex quadrilateral, its points "
            f"counter-clockwise about its normal ({exc})"
        ) from None
    size = max(np.linalg.norm(xc - xa), np.linalg.norm(xd - xb))
    tol = _MERGE_TOL * max(size, 1.0)
    s_, t_ = np.meshgrid(np.arange(n1 + 1) / n1, np.arange(n2 + 1) / n2, indexing="ij")
    s_, t_ = s_.ravel()[:, None], t_.ravel()[:, None]
    points = (1 - s_) * (1 - t_) * xa + s_ * (1 - t_) * xb + s_ * t_ * xc + (1 - s_) * t_ * xd
    grid = _mesh_nodes(builder, points, tol, part, f"{p}.elements").reshape(n1 + 1, n2 + 1)
    grid[0, 0], grid[-1, 0], grid[-1, -1], grid[0, -1] = corners
    conn = np.column_stack(
        [grid[:-1, :-1].ravel(), grid[1:, :-1].ravel(), grid[1:, 1:].ravel(), grid[:-1, 1:].ravel()]
    )
    if len(np.unique(conn)) != (n1 + 1) * (n2 + 1):
        raise ConfigError(f"{p}: two nodes of the panel mesh coincide (a degenerate quadrilateral)")
    try:
        shell_frame(np.asarray(builder.coords)[conn], orientation)
    except ConfigError as exc:
        raise ConfigError(f"{p}: {exc}") from None
    builder.panel_names.add(name)
    builder.panels.append(
        {
            "name": name,
            "section": section,
            "connectivity": conn,
            "orientation": orientation,
            "drilling": drilling,
            "part": part,
            "path": p,
        }
    )


def edge_nodes(builder, value: Any, path: str) -> list[int]:
    """Nodes on the straight segment between the two named points of ``value``."""
    if not isinstance(value, list) or len(value) != 2:
        raise _err(path, value, "an array of 2 point names")
    a, b = (builder.node_of(v, f"{path}[{k}]") for k, v in enumerate(value))
    xa, xb = np.asarray(builder.coords[a]), np.asarray(builder.coords[b])
    length = float(np.linalg.norm(xb - xa))
    if length == 0:
        raise ConfigError(f"{path} = {_show(value)}: the two points coincide")
    coords = np.asarray(builder.coords)
    s = (coords - xa) @ (xb - xa) / length**2
    off = np.linalg.norm(coords - xa - s[:, None] * (xb - xa), axis=1)
    tol = _MERGE_TOL * max(length, 1.0)
    on = (off <= tol) & (s >= -tol / length) & (s <= 1 + tol / length)
    return [int(n) for n in np.flatnonzero(on)]


def panel_areas(nodes: np.ndarray, connectivity: np.ndarray) -> np.ndarray:
    """Areas [m²] of the elements projected on their mean planes (the areas the shell mass
    uses), shape (n_el,)."""
    _, xy, _ = shell_frame(nodes[connectivity])
    x, y = xy[..., 0], xy[..., 1]
    return 0.5 * np.abs(np.sum(x * np.roll(y, -1, axis=1) - y * np.roll(x, -1, axis=1), axis=1))
