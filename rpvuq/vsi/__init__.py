"""Vehicle–structure interaction: moving loads, moving masses and moving oscillators on a beam.

Kernels are pure numpy; :mod:`rpvuq.study.beam` turns a ``beam_moving_load`` case into them and
labels the results (xarray). The derivation of the coupled equations is in
:mod:`rpvuq.vsi.monolithic`; the staggered scheme of the source study is in
:mod:`rpvuq.vsi.iterative`.
"""

from rpvuq.lazy import lazy_exports

# fmt: off
_EXPORTS = {
    "contact": (
        "check_problem", "contact_response", "initial_state", "running_surface",
    ),
    "discretisation": (
        "BeamDiscretisation", "ContactRows", "beam_under_moving_loads",
        "finite_element_discretisation", "modal_discretisation",
    ),
    "iterative": (
        "aitken_factor", "solve_iterative",
    ),
    "monolithic": (
        "CoupledSystem", "solve_monolithic",
    ),
    "motion": (
        "MotionProfile",
    ),
    "moving_force": (
        "MovingForceResponse", "moving_force_response",
    ),
    "profile": (
        "UnevennessProfile", "profile_derivatives",
    ),
    "response": (
        "IterationHistory", "MovingLoadResponse",
    ),
    "vehicles": (
        "GRAVITY", "MovingForce", "MovingMass", "SprungMass", "VehicleSet", "sprung_mass_response",
    ),
}
# fmt: on

__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
