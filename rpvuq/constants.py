"""Names and numbers every layer shares: the one home of the launch vocabulary.

The rails, wheels, sensor points and sources of excitation are named here once; the kernels, the
case-file layer, the study layer and the datasets all use these tuples (and their order).
"""

__all__ = [  # noqa: RUF022 (grouped)
    "GRAVITY",
    "LAUNCHER_LENGTH",
    "RAILS",
    "RAIL_TYPES",
    "MAX_RAIL_UNEVENNESS",
    "SENSORS",
    "SIDES",
    "SOURCES",
    "WHEELS",
    "WHEEL_ENDS",
    "BUNDLED_MODELS",
    # the launch coupling's vocabulary
    "ACCELERATORS",
    "CONTACT_METHODS",
    "DEFAULT_MASS_RATIO",
    "MASS_RATIO_RANGE",
    "SCENARIOS",
    "DEFAULT_UPSTOP_CLEARANCE",
    "UPSTOP_CLEARANCE_RANGE",
    "UPSTOP_PRELOAD_RANGE",
]

#: Standard gravity [m/s²] (the value g of every "in g" figure).
GRAVITY = 9.80665

#: Length of the launcher's rails [m]: the bundled launcher carries its rails on x in [0, 16].
LAUNCHER_LENGTH = 16.0

#: Largest rail unevenness |R| [m] accepted from a rail file or the sine rails' amplitude.
MAX_RAIL_UNEVENNESS = 0.1

#: The launcher's two sides (y > 0 is port).
SIDES = ("port", "starboard")
#: The three rails of a side: running wheels on the top rail, up-stop wheels under the bottom
#: rail, guide wheels on the side rail.
RAIL_TYPES = ("top", "bottom", "side")
#: The six rails: ``port_top, port_bottom, port_side, starboard_top, ...``.
RAILS = tuple(f"{side}_{kind}" for side in SIDES for kind in RAIL_TYPES)
#: A front and a rear wheel per rail.
WHEEL_ENDS = ("front", "rear")
#: The twelve wheels: ``port_top_front, port_top_rear, ...``.
WHEELS = tuple(f"{rail}_{end}" for rail in RAILS for end in WHEEL_ENDS)
#: The RPV's sensor points, in the order the launch datasets use for ``location``.
SENSORS = (
    "nose",
    "frp_bulkhead_1",
    "metal_bulkhead_1",
    "gimbal",
    "equipment_bay",
    "engine_mount",
)
#: The bundled reference models (``data/models/<name>.toml``): the launcher, the RPV+shuttle
#: and the free RPV as beam-and-mass sticks, and the two RPV bodies with shell skins and plates.
BUNDLED_MODELS = ("launcher", "rpv_shuttle", "free_rpv", "rpv_shuttle_shell", "free_rpv_shell")
#: The six sources of excitation, in the order the launch datasets use for ``source``.
SOURCES = (
    "track_unevenness",
    "launcher_feedback",
    "initial_transient",
    "release",
    "engine",
    "rocket_exhaust",
)

# --------------------------------------------------------------------------------------------
# the launch coupling's vocabulary (rpvuq.vsi.scenarios, rpvuq.vsi.launch_coupling); here so
# that the case-file layer can name them without importing the solvers

#: Named contact scenarios (a list of wheel names is accepted too).
SCENARIOS = ("running_only", "running_and_upstop", "all_wheels", "unilateral")
#: Contact formulations of the vehicle model.
CONTACT_METHODS = ("springs", "large_mass")
#: Update rules of the iterative coupling.
ACCELERATORS = ("aitken", "iqn_ils", "constant")
#: Default large mass per contact dof over the vehicle's total mass (large_mass method): errors
#: about 1e-4 on wheel loads, 3e-7 on sensor accelerations (toy bodies,
#: :mod:`rpvuq.vsi.launch_coupling.large_mass`).
DEFAULT_MASS_RATIO = 1.0e6
#: Accepted range of that ratio: from 1e3 the errors fall as 1/ratio (wheel loads 8 % there,
#: 26 % at 1e2 on the toy bodies); above 1e7 the slow large-mass modes of the bundled
#: RPV+shuttle fall below the modal analysis' rigid-body bound.
MASS_RATIO_RANGE = (1.0e3, 1.0e7)
#: Accepted up-stop clearance [m] (:class:`rpvuq.vsi.scenarios.UpstopLaw`): from touching (0) to
#: 10 mm, beyond which an up-stop no longer guides the shuttle.
UPSTOP_CLEARANCE_RANGE = (0.0, 1.0e-2)
#: Default up-stop clearance [m]: 0.5 mm, more than the largest narrowing of the top-to-bottom
#: rail gap of the bundled rail profiles (0.21 mm), so that the up-stops never squeeze the
#: wheels on them and catch the shuttle only when it lifts off its running rails.
DEFAULT_UPSTOP_CLEARANCE = 5.0e-4
#: Accepted up-stop preload [N] of a spring-loaded up-stop: up to 1e5 N, some 25 times the
#: weight of the bundled RPV+shuttle.
UPSTOP_PRELOAD_RANGE = (0.0, 1.0e5)
