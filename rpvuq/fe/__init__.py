"""Finite elements: dof numbering, 3D frame elements, flat shell elements and laminate sections,
structures, constraints, sparse assembly,
modal analysis, a dense planar beam, and Hermite shape functions along beam lines."""

from rpvuq.fe.assembly import (
    AssembledSystem,
    assemble,
    assemble_element_matrices,
    element_dofs,
)
from rpvuq.fe.constraints import (
    LinearConstraints,
    RigidLinks,
    constraint_transform,
    rigid_link_constraints,
)
from rpvuq.fe.dofs import (
    DOF_NAMES,
    DOFS_PER_NODE,
    RX,
    RY,
    RZ,
    UX,
    UY,
    UZ,
    dof_index,
    node_dofs,
)
from rpvuq.fe.frame import (
    element_lengths,
    frame_mass,
    frame_stiffness,
    local_axes,
    local_mass,
    local_stiffness,
    transformation,
)
from rpvuq.fe.laminate import (
    Ply,
    ShellSection,
    isotropic_section,
    laminate_section,
    ply_stiffness,
)
from rpvuq.fe.modal import (
    ModalBasis,
    count_modes_below,
    modal_analysis,
    modal_analysis_of,
    modal_damping,
    rayleigh_coefficients,
    rayleigh_damping,
    rayleigh_ratios,
    rigid_body_vectors,
)
from rpvuq.fe.planar_beam import PLANAR_SUPPORTS, PlanarBeam, planar_beam, planar_beam_modes
from rpvuq.fe.shape import BeamLine, LineShape, hermite, interpolate, spread
from rpvuq.fe.shell import (
    DEFAULT_DRILLING,
    shell_area_load,
    shell_frame,
    shell_mass,
    shell_stiffness,
)
from rpvuq.fe.structure import (
    GROUND,
    FrameElements,
    PointMasses,
    ShellElements,
    Springs,
    Structure,
)

__all__ = [  # noqa: RUF022 - grouped by topic, sorted within each group
    # dof numbering
    "DOFS_PER_NODE",
    "DOF_NAMES",
    "RX",
    "RY",
    "RZ",
    "UX",
    "UY",
    "UZ",
    "dof_index",
    "node_dofs",
    # frame element
    "element_lengths",
    "frame_mass",
    "frame_stiffness",
    "local_axes",
    "local_mass",
    "local_stiffness",
    "transformation",
    # shell element and sections
    "DEFAULT_DRILLING",
    "Ply",
    "ShellSection",
    "isotropic_section",
    "laminate_section",
    "ply_stiffness",
    "shell_area_load",
    "shell_frame",
    "shell_mass",
    "shell_stiffness",
    # structure description
    "GROUND",
    "FrameElements",
    "PointMasses",
    "ShellElements",
    "Springs",
    "Structure",
    # constraints
    "LinearConstraints",
    "RigidLinks",
    "constraint_transform",
    "rigid_link_constraints",
    # assembly
    "AssembledSystem",
    "assemble",
    "assemble_element_matrices",
    "element_dofs",
    # modal analysis and damping
    "ModalBasis",
    "count_modes_below",
    "modal_analysis",
    "modal_analysis_of",
    "modal_damping",
    "rayleigh_coefficients",
    "rayleigh_damping",
    "rayleigh_ratios",
    "rigid_body_vectors",
    # dense planar Euler–Bernoulli beam (the fast route for small beams)
    "PLANAR_SUPPORTS",
    "PlanarBeam",
    "planar_beam",
    "planar_beam_modes",
    # shape functions
    "BeamLine",
    "LineShape",
    "hermite",
    "interpolate",
    "spread",
]
