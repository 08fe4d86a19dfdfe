"""Uncertainty quantification: input spaces, dask ensembles, Sobol indices and sparse PCE.

Samplers and analysers come in pairs (:func:`sobol_sample` / :func:`sobol_analyse`); the drivers
:func:`sobol` and :func:`pce` sample, evaluate (in-process or on dask through
:func:`run_ensemble`) and analyse, returning labelled Datasets with bootstrap bounds.
"""

from rpvuq.uq.bootstrap import INTERVALS, bootstrap_interval
from rpvuq.uq.ensemble import BLAS_ENV, Ensemble, local_cluster, run_ensemble, sample_rng
from rpvuq.uq.lars import lar_order, ols_path
from rpvuq.uq.maintenance import SegmentBasis, analyse_maintenance, run_maintenance, segment_basis
from rpvuq.uq.outputs import AGGREGATED_DIMS
from rpvuq.uq.pce import (
    MAX_DEGREE,
    PCE,
    Q_NORMS,
    hyperbolic_set,
    orthonormal_table,
    pce,
    pce_indices,
    recurrence_coefficients,
)

# the launch sensitivity study (case kind "sensitivity") registers itself with rpvuq.study
from rpvuq.uq.sensitivity import LaunchSampler, run_sensitivity, source_ranking
from rpvuq.uq.sobol import SobolDesign, first_order, sobol, sobol_analyse, sobol_sample, total_order
from rpvuq.uq.space import DISTRIBUTIONS, InputSpace, input_space

__all__ = [  # noqa: RUF022 (grouped by module)
    # input space
    "DISTRIBUTIONS",
    "InputSpace",
    "input_space",
    # Sobol by pick-freeze
    "SobolDesign",
    "first_order",
    "sobol",
    "sobol_analyse",
    "sobol_sample",
    "total_order",
    # sparse PCE
    "MAX_DEGREE",
    "PCE",
    "Q_NORMS",
    "hyperbolic_set",
    "lar_order",
    "ols_path",
    "orthonormal_table",
    "pce",
    "pce_indices",
    "recurrence_coefficients",
    # bootstrap and outputs
    "AGGREGATED_DIMS",
    "INTERVALS",
    "bootstrap_interval",
    # the launch sensitivity and rail-maintenance studies
    "LaunchSampler",
    "SegmentBasis",
    "analyse_maintenance",
    "run_maintenance",
    "segment_basis",
    "run_sensitivity",
    "source_ranking",
    # ensembles
    "BLAS_ENV",
    "Ensemble",
    "local_cluster",
    "run_ensemble",
    "sample_rng",
]
