"""The common description of a body in the launch analysis: launcher, RPV+shuttle or free RPV.

A :class:`BodyModel` is a finite-element :class:`~rpvuq.fe.structure.Structure` plus the names the
launch analysis reads it by:

- **points**: named nodes (the sensor points ``nose``, ``frp_bulkhead_1``, ... on the RPV, the
  arm attachment points, the thrust point of the shuttle);
- **wheels** (RPV+shuttle only): the 12 wheel nodes, each with the rail it runs on, the global
  dof of its contact direction and the sign of the contact normal;
- **rails** (launcher only): the 6 rails, each an element chain along x read by moving wheels
  through a :class:`~rpvuq.fe.shape.BeamLine`;
- **parts**: named node sets (``rpv``, ``shuttle``, ...). The free RPV is numbered like the
  ``rpv`` part of the RPV+shuttle (free-RPV node ``i`` is RPV+shuttle node ``i`` for every node of
  the free RPV), so a state can be carried from one model to the other at release;
- **surface**: the RPV surface exposed to the rocket exhaust, as nodes with tributary areas and
  outward normals.

Rails, wheels and contact
-------------------------
Three rails per side: ``top`` (running wheels, contact along z), ``bottom``
(up-stop wheels, along z) and ``side`` (guide wheels, along y); a ``front`` and a ``rear`` wheel
on each. ``Wheel.normal`` is the global direction (+1 or -1 along ``Wheel.direction``) in which
the rail pushes the wheel when the contact is in compression: +1 (up) for a running wheel on a top
rail, -1 for an up-stop wheel under a bottom rail, -1 for a port guide wheel (port is +y) and +1
for a starboard one. A contact force ``f >= 0`` (compression) acts on the vehicle as
``+normal * f`` along ``direction`` at the wheel node, and on the rail as ``-normal * f``.

Positions along the launcher: a wheel at ``Wheel.x`` in the vehicle model (x along the direction
of travel, measured from the vehicle's reference point) sits at ``s(t) + Wheel.x`` on the rails,
where ``s(t)`` is the position of the vehicle's reference point on the launcher.
"""

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from rpvuq.constants import RAILS, SENSORS, WHEELS
from rpvuq.errors import ConfigError
from rpvuq.fe.assembly import assemble
from rpvuq.fe.dofs import DOFS_PER_NODE, UX, UY, UZ
from rpvuq.fe.modal import modal_analysis
from rpvuq.fe.shape import BeamLine
from rpvuq.fe.structure import GROUND, Structure

__all__ = [
    "RAILS",
    "SENSORS",
    "WHEELS",
    "BodyModel",
    "Rail",
    "Surface",
    "Wheel",
    "rail_of_wheel",
]


#: Most rigid-body modes a body can have (three translations, three rotations).
MAX_RIGID_MODES = 6


def rail_of_wheel(wheel: str) -> str:
    """The rail a wheel runs on: ``"port_top_front"`` -> ``"port_top"``."""
    if wheel not in WHEELS:
        raise ConfigError(f"wheel = {wheel!r} is not accepted; accepted: {WHEELS}")
    return wheel.rsplit("_", 1)[0]


def _direction_of_rail(rail: str) -> int:
    return UY if rail.endswith("_side") else UZ


@dataclass(frozen=True)
class Wheel:
    """A wheel point of the RPV+shuttle model.

    Attributes
    ----------
    name : str
        One of :data:`WHEELS`.
    rail : str
        The rail it runs on (one of :data:`RAILS`).
    node : int
        Its node in the vehicle model.
    direction : int
        Contact direction, local dof ``UZ`` (2) or ``UY`` (1).
    normal : float
        +1.0 or -1.0: the sense along ``direction`` in which the rail pushes the wheel in
        compression (see the module docstring).
    x : float
        Position along the direction of travel relative to the vehicle's reference point [m].
    """

    name: str
    rail: str
    node: int
    direction: int
    normal: float
    x: float

    def __post_init__(self):
        if self.rail != rail_of_wheel(self.name):
            raise ConfigError(f"wheel {self.name!r} runs on {rail_of_wheel(self.name)!r}")
        if self.direction != _direction_of_rail(self.rail):
            raise ConfigError(
                f"wheel {self.name!r}: direction must be {_direction_of_rail(self.rail)} "
                f"for rail {self.rail!r}, got {self.direction!r}"
            )
        if self.normal not in (1.0, -1.0):
            raise ConfigError(f"wheel {self.name!r}: normal must be +1 or -1, got {self.normal}")

    @property
    def dof(self) -> int:
        """Global dof of the contact direction at the wheel node."""
        return DOFS_PER_NODE * int(self.node) + int(self.direction)


@dataclass(frozen=True, eq=False)
class Rail:
    """A launcher rail read by moving wheels.

    Attributes
    ----------
    name : str
        One of :data:`RAILS`.
    nodes : ndarray of int, shape (n,)
        Its node chain in the launcher model, x increasing.
    line : BeamLine
        The chain as a running surface for the rail's direction (``w`` = ``uz`` with rotation
        ``ry`` and sign -1 for top and bottom rails; ``w`` = ``uy`` with ``rz`` and sign +1 for
        side rails). ``line.coordinates`` are launcher x positions [m].
    direction : int
        ``UZ`` (2) or ``UY`` (1).
    """

    name: str
    nodes: np.ndarray
    line: BeamLine
    direction: int

    @property
    def length(self) -> float:
        """Length of the rail [m]."""
        return self.line.length


@dataclass(frozen=True, eq=False)
class Surface:
    """Surface patches of the RPV exposed to the rocket exhaust.

    Attributes
    ----------
    nodes : ndarray of int, shape (p,)
        Node each patch's load acts on.
    area : ndarray, shape (p,)
        Tributary area [m²], > 0.
    normal : ndarray, shape (p, 3)
        Unit outward normal; the pressure acts along ``-normal``.
    """

    nodes: np.ndarray
    area: np.ndarray
    normal: np.ndarray


def _frozen(mapping):
    return MappingProxyType(dict(mapping))


@dataclass(frozen=True, eq=False)
class BodyModel:
    """A body of the launch analysis (see the module docstring).

    Attributes
    ----------
    name : str
        ``"launcher"``, ``"rpv_shuttle"``, ``"free_rpv"`` or a user's name.
    structure : Structure
        The finite-element model. For the RPV+shuttle the wheel nodes are *not* restrained:
        :meth:`on_rails` adds the rail contact.
    points : Mapping[str, int]
        Named nodes.
    wheels : tuple of Wheel
        The wheels (empty for the launcher and the free RPV).
    rails : tuple of Rail
        The rails (empty except for the launcher).
    parts : Mapping[str, ndarray of int]
        Named node sets.
    surface : Surface or None
        Exhaust-exposed surface (RPV models).
    restraint_dofs : ndarray of int
        Global dofs the body is held at in the launch frame besides wheel contact (e.g. the
        shuttle's ``ux`` at its thrust point, which the rockets / pin / brake act on).
    damping_ratio : float
        Modal damping ratio for every mode [-] (0.04 in the study).
    target_mass : float or None
        Target total mass [kg].
    target_frequency_hz : ndarray
        Target first elastic frequencies [Hz] (empty if none).
    parameters : Mapping[str, float]
        The (calibrated) parameter values the model was built with.
    """

    name: str
    structure: Structure
    points: Mapping[str, int] = field(default_factory=dict)
    wheels: tuple[Wheel, ...] = ()
    rails: tuple[Rail, ...] = ()
    parts: Mapping[str, np.ndarray] = field(default_factory=dict)
    surface: Surface | None = None
    restraint_dofs: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    damping_ratio: float = 0.04
    target_mass: float | None = None
    target_frequency_hz: np.ndarray = field(default_factory=lambda: np.zeros(0))
    parameters: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self):
        object.__setattr__(self, "points", _frozen(self.points))
        object.__setattr__(self, "parts", _frozen(self.parts))
        object.__setattr__(self, "parameters", _frozen(self.parameters))
        object.__setattr__(self, "wheels", tuple(self.wheels))
        object.__setattr__(self, "rails", tuple(self.rails))
        for name in ("restraint_dofs",):
            arr = np.array(getattr(self, name), dtype=np.int64).ravel()
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        freq = np.array(self.target_frequency_hz, dtype=float).ravel()
        freq.setflags(write=False)
        object.__setattr__(self, "target_frequency_hz", freq)
        n = self.structure.n_nodes
        for key, node in self.points.items():
            if not 0 <= int(node) < n:
                raise ConfigError(f"{self.name}: point {key!r} = node {node}, accepted 0..{n - 1}")
        if not 0.0 <= self.damping_ratio < 1.0:
            raise ConfigError(
                f"{self.name}: damping_ratio = {self.damping_ratio!r}, accepted [0, 1)"
            )

    # --- lookups ----------------------------------------------------------------------------
    def point_dof(self, point: str, direction: int = UZ) -> int:
        """Global dof of local dof ``direction`` at the named point."""
        if point not in self.points:
            raise ConfigError(
                f"{self.name}: point = {point!r} is not accepted; accepted: {tuple(self.points)}"
            )
        return DOFS_PER_NODE * int(self.points[point]) + int(direction)

    def wheel(self, name: str) -> Wheel:
        """The wheel called ``name``."""
        for w in self.wheels:
            if w.name == name:
                return w
        raise ConfigError(
            f"{self.name}: wheel = {name!r} is not accepted; accepted: "
            f"{tuple(w.name for w in self.wheels)}"
        )

    def rail(self, name: str) -> Rail:
        """The rail called ``name``."""
        for r in self.rails:
            if r.name == name:
                return r
        raise ConfigError(
            f"{self.name}: rail = {name!r} is not accepted; accepted: "
            f"{tuple(r.name for r in self.rails)}"
        )

    # --- derived structures -----------------------------------------------------------------
    def restrained(self) -> Structure:
        """The structure with :attr:`restraint_dofs` held."""
        if self.restraint_dofs.size == 0:
            return self.structure
        return self.structure.with_fixed_dofs(self.restraint_dofs)

    def on_rails(self, wheels=None, stiffness=None, damping=0.0) -> Structure:
        """The vehicle held at its wheels in their contact directions (rigid, uneven-free rails).

        Parameters
        ----------
        wheels : sequence of str, optional
            Wheels in contact (default: all of :attr:`wheels`).
        stiffness : float, optional
            Contact stiffness [N/m] of a spring from each wheel's contact dof to ground; ``None``
            holds the dofs rigidly (fixed dofs).
        damping : float
            Contact dashpot [N s/m] with the springs.

        Returns
        -------
        Structure
            With :attr:`restraint_dofs` held as well.
        """
        names = tuple(w.name for w in self.wheels) if wheels is None else tuple(wheels)
        chosen = [self.wheel(n) for n in names]
        s = self.restrained()
        if not chosen:
            return s
        if stiffness is None:
            return s.with_fixed_dofs([w.dof for w in chosen])
        if not (np.isfinite(stiffness) and stiffness > 0):
            raise ConfigError(f"contact stiffness = {stiffness!r} N/m, accepted > 0")
        nodes = np.array([w.node for w in chosen])
        dirs = np.array([w.direction for w in chosen])
        return s.with_springs(nodes, np.full(len(nodes), GROUND), dirs, stiffness, damping)

    def total_mass(self) -> float:
        """Total translational mass [kg] (elements and point masses, restrained dofs included)."""
        system = assemble(self.structure)
        r = np.zeros(system.n_dof)
        r[UX::DOFS_PER_NODE] = 1.0
        return float(r @ (system.mass @ r))

    def modes(self, structure: Structure | None = None, *, n_modes=None, max_frequency_hz=None):
        """Modal analysis of ``structure`` (default :meth:`restrained`, or :meth:`on_rails` for a
        vehicle with wheels) with this model's node coordinates.

        Returns
        -------
        ModalBasis

        Raises
        ------
        ConfigError
            When the basis holds more than six rigid-body modes: one body (what a model
            definition is checked to be) has at most six, so more is a mechanism or a part held
            by too few supports.
        """
        if structure is None:
            structure = self.on_rails() if self.wheels else self.restrained()
        system = assemble(structure)
        basis = modal_analysis(
            system.stiffness,
            system.mass,
            n_modes=n_modes,
            max_frequency_hz=max_frequency_hz,
            transform=system.transform,
            nodes=system.nodes,
        )
        n_rigid = int(np.count_nonzero(basis.is_rigid))
        if n_rigid > MAX_RIGID_MODES:
            raise ConfigError(
                f"model {self.name!r}: {n_rigid} rigid-body modes (zero-frequency) among the "
                f"first {basis.n_modes}; one body has at most {MAX_RIGID_MODES}: a part of the "
                "model is a mechanism or held by too few supports (fix, spring or join it)"
            )
        return basis


# Directions, for readers of this module.
DIRECTIONS = {"y": UY, "z": UZ}
