"""Model definitions as data: TOML files in, :class:`~rpvuq.models.body.BodyModel` out.

A definition file describes a frame model by name: materials, sections, named points, members
(chains of frame elements between points), point masses, springs, rigid links, fixed dofs, and
for the launch bodies the rails, wheels, exposed surface and the held dofs. Numbers that a
calibration adjusts refer to named **parameters**: wherever a number is accepted as a *value*
(marked below), a string of factors joined by ``*`` is accepted as well, each factor a number or
a parameter name, e.g. ``Iy = "4.0e-6 * frame_bending"``.

:func:`read_definition` checks every field once (a :class:`~rpvuq.errors.ConfigError` names the
key path, e.g. ``sections.wing.Iy``, ``members[3].elements``, and the accepted range) and returns
a :class:`ModelDefinition`; :meth:`ModelDefinition.build` evaluates the parameters and builds the
:class:`BodyModel`.

Entry checks beyond the types (:mod:`rpvuq.models.definition.checks` holds the figures):
every value lies in a physical range (moduli in [1e3, 1e13] Pa, densities 0 or in [0.1, 1e6]
kg/m³, thicknesses in [1 µm, 1 m], coordinates within 10 km, ...), a value with parameters at
their nominal values and at their calibration bounds, and again for parameters given to
:meth:`ModelDefinition.build`; the definition expands to at most ``MAX_NODES`` nodes,
``MAX_ELEMENTS`` elements and ``MAX_ENTRIES`` repeated entries, counted before the nodes are
made; and the model is one body: a part sharing no node with the rest (through members, panels,
rigid links and springs between points) must be held to the ground, and a point joined to
nothing must have its six dofs fixed, else it would add rigid-body modes.

File layout (every table optional unless said)
----------------------------------------------
``[model]`` (required)
    ``name`` (text), ``description`` (text), ``part`` (the part name of everything this file
    adds, default ``name``), ``extends`` (another definition file, relative to this one: its
    content comes first, its nodes are numbered first and its parameters are shared; its
    ``[model]`` table is replaced by this one), ``target_mass`` [kg] > 0,
    ``target_frequency_hz`` (increasing, > 0), ``damping_ratio`` in [0, 1) (default 0.04),
    ``restraint = {point = ..., dofs = [...]}`` (held in the launch frame).
``[parameters]``
    ``name = value`` or ``name = {value = v, lower = lo, upper = hi}`` (bounds for calibration,
    0 < lo <= v <= hi). Values > 0.
``[materials.NAME]``
    ``E``, ``G`` [Pa] and ``rho`` [kg/m³] (values).
``[sections.NAME]``
    ``material``, ``A`` [m²], ``Iy``, ``Iz``, ``J`` [m⁴] (values > 0), ``added_mass_per_length``
    [kg/m] >= 0 (value, default 0: non-structural mass spread along the member). The added
    mass is folded into the density (ρ_eff = ρ + added/A), so it also adds torsional inertia
    (added/A)(Iy + Iz) per length, as if it sat at the section's radius of gyration: a
    modelling assumption, not a derived one. On the bundled RPV it multiplies the fuselage's
    twist inertia by 4.6 (aluminium aft fuselage, 27 kg/m on A = 2.8e-3 m²) and 2.1 (FRP
    forward fuselage, 8 kg/m on 4.0e-3 m²), 3.5 over the whole fuselage; mass carried on the
    axis (fuel, systems) would add none. The calibrated ``fuselage_torsion`` (J) was fitted with
    this inertia.
``[points]``
    ``name = [x, y, z]`` [m].
``[[point_series]]``
    ``name`` (with ``{i}``), ``i = [first, last]`` or ``[first, last, step]``, ``start`` and
    ``step`` [m]: point ``k`` of the series lies at ``start + (i - first) * step``.
``[[members]]``
    ``name``, ``section``, ``points`` (a list of point names, or one name with ``{j}`` plus
    ``j = [first, last(, step)]``: the chain through those points), ``elements`` (elements
    per segment between consecutive points, 1..1000: one integer or one per segment),
    ``orientation`` (optional vector in the local x'-y' plane, see :mod:`rpvuq.fe.frame`).
``[[masses]]``
    ``point``, ``mass`` [kg] (value), ``inertia = [Ixx, Iyy, Izz]`` [kg m²] (values, default 0).
``[[springs]]``
    ``point``, ``to`` (a point or ``"ground"``), ``dofs`` (names out of ux, uy, uz, rx, ry, rz),
    ``stiffness`` (one value, or one per dof) [N/m or N m/rad], ``damping`` (same) [N s/m].
``[[rigid_links]]``
    ``master`` and ``slaves`` (point names).
``[[fixed]]``
    ``point`` (or ``edge``, see below) and ``dofs``.
``[[rails]]``
    ``name`` (one of :data:`~rpvuq.models.body.RAILS`) and ``member`` (its element chain, x
    strictly increasing, y and z constant; y > 0 for a port rail, y < 0 for a starboard one;
    one rail per member; on each side the top rail above the bottom one and the side rail
    outboard of both).
``[[wheels]]``
    ``name`` (one of :data:`~rpvuq.models.body.WHEELS`) and ``point``: on a node of the part
    ``"shuttle"`` if the model has one (else of the part of the declaring file), on the side its
    name says (port y > 0, starboard y < 0). The contact direction and normal follow the
    convention of :mod:`rpvuq.models.body`; ``Wheel.x`` is the point's x.
``[[surface]]``
    Either ``point``, ``area`` [m²] > 0 and ``normal``, or ``member``, ``width`` [m] > 0 and
    ``normal``: one patch per node of the member with its tributary length times the width;
    optional ``covered_length`` [m] in [0, member length): the first metres of the member
    (from its first point, along it) are not exposed (e.g. a wing root under the fuselage), the
    tributary lengths are cut there and nodes left with none get no patch.

Shell panels: ``[ply_materials.NAME]``, ``[shell_sections.NAME]`` (isotropic or a layup) and
``[[panels]]`` (quadrilaterals between four named points, meshed into ``n1 × n2`` shell
elements, joined to members and masses at coincident nodes), and ``[[fixed]]`` with
``edge = [a, b]``: see :mod:`rpvuq.models.definition.panels`.

Any entry of ``members``, ``panels``, ``masses``, ``springs``, ``rigid_links``, ``fixed``,
``rails``, ``wheels`` and ``surface`` may carry ``i = [first, last(, step)]``: it is repeated
for each ``i`` with ``{i}`` in its strings replaced (``{i+1}``-style arithmetic is not
supported; use a second series).

Node numbering: the base file's nodes first (points, then the interior nodes of its members and
panels, in file order), then this file's, so a model that extends another keeps the other's
numbering for its nodes — the free RPV's nodes are the first nodes of the RPV+shuttle.
"""

from rpvuq.models.definition.checks import Expression
from rpvuq.models.definition.model import ModelDefinition, Parameter, wheel_normal
from rpvuq.models.definition.reader import read_definition

__all__ = [
    "Expression",
    "ModelDefinition",
    "Parameter",
    "read_definition",
    "wheel_normal",
]
