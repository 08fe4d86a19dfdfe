"""Finite elements: dof numbering, 3D frame elements, flat shell elements and laminate sections,
structures, constraints, sparse assembly,
modal analysis, a dense planar beam, and Hermite shape functions along beam lines."""

from rpvuq.fe.planar_beam import planar_beam
from rpvuq.lazy import lazy_exports

# ``planar_beam`` names both a submodule and its function: imported above so that the
# package's name is the function (a lazy name would give way to the submodule once that is
# imported)

# fmt: off
_EXPORTS = {
    "assembly": (
        "AssembledSystem", "assemble", "assemble_element_matrices", "element_dofs",
    ),
    "constraints": (
        "LinearConstraints", "RigidLinks", "constraint_transform", "rigid_link_constraints",
    ),
    "dofs": (
        "DOF_NAMES", "DOFS_PER_NODE", "RX", "RY", "RZ", "UX", "UY", "UZ", "dof_index", "node_dofs",
    ),
    "frame": (
        "element_lengths", "frame_mass", "frame_stiffness", "local_axes", "local_mass",
        "local_stiffness", "transformation",
    ),
    "laminate": (
        "Ply", "ShellSection", "isotropic_section", "laminate_section", "ply_stiffness",
    ),
    "modal": (
        "ModalBasis", "count_modes_below", "modal_analysis", "modal_analysis_of", "modal_damping",
        "rayleigh_coefficients", "rayleigh_damping", "rayleigh_ratios", "rigid_body_vectors",
    ),
    "planar_beam": (
        "PLANAR_SUPPORTS", "PlanarBeam", "planar_beam_modes",
    ),
    "shape": (
        "BeamLine", "LineShape", "hermite", "interpolate", "spread",
    ),
    "shell": (
        "DEFAULT_DRILLING", "shell_area_load", "shell_frame", "shell_mass", "shell_stiffness",
    ),
    "structure": (
        "GROUND", "FrameElements", "PointMasses", "ShellElements", "Springs", "Structure",
    ),
}
# fmt: on

__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
__all__ = [*__all__, "planar_beam"]
