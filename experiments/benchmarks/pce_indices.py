"""Benchmark: Sobol indices of a 165-term PCE from its squared coefficients
(:func:`rpvuq.uq.pce_indices`) against ``chaospy.Sens_m`` + ``chaospy.Sens_t`` on the same
expansion.

The expansion is d = 3 at total degree 8 (165 terms), orthonormal in the Ishigami input law
(uniform on [−π, π]), with random coefficients; rpvuq's indices are the median of 200 calls,
chaospy's one call of each function. The indices must agree to 1e-12 (both are exact for the
expansion: chaospy integrates the polynomial's conditional variances symbolically, rpvuq sums
the squared coefficients by support).

Quick mode: d = 3 at degree 2 (10 terms): chaospy takes about 4 s at 20 terms and 50–170 s at 165
terms on the loaded 2-core machine, so the 165-term row is in the full run only. (d = 8 at degree 3,
also 165 terms, took chaospy more than 5 minutes and is not run.)

Estimate (memory traffic): the indices read the multi-indices (P × d int64) and the
coefficients (P float64) once and write 2d floats: (8 P d + 8 P) bytes at the measured copy
bandwidth. For P = 165 that is 5 kB, so the figure is dominated by the call overhead of a few
numpy operations (microseconds), not by the arithmetic.
"""

import time

import numpy as np
from common import Row, copy_bandwidth, median_of

from rpvuq.uq import input_space, pce_indices


def run(quick: bool) -> list:
    """Rows of the table (see the module docstring)."""
    import chaospy
    import numpoly

    d, degree = (3, 2) if quick else (3, 8)
    problem = {"names": [f"x{i}" for i in range(d)], "bounds": [[-np.pi, np.pi]] * d}
    joint = input_space(problem).joint()
    expansion = chaospy.generate_expansion(degree, joint, normed=True)
    alpha = numpoly.glexindex(start=0, stop=degree + 1, dimensions=d, graded=True, reverse=True)
    c = np.random.default_rng(0).standard_normal(len(expansion))
    poly = chaospy.sum(expansion * c, axis=0)
    eye = np.eye(d, dtype=bool)
    ours, (s1, st, _) = median_of(lambda: pce_indices(alpha, c, eye), 200)
    start = time.perf_counter()
    s1_ref, st_ref = chaospy.Sens_m(poly, joint), chaospy.Sens_t(poly, joint)
    theirs = time.perf_counter() - start
    diff = float(max(np.abs(s1 - s1_ref).max(), np.abs(st - st_ref).max()))
    p = len(expansion)
    ratio = theirs / ours
    return [
        Row(
            benchmark=f"Sobol indices of a {p}-term PCE",
            size=f"d = {d}, degree {degree}, {p} terms"
            + (" (quick: 165 terms in the full run)" if quick else ""),
            rpvuq_s=ours,
            peer="chaospy.Sens_m + Sens_t",
            peer_s=theirs,
            estimate_s=(8 * p * d + 8 * p) / copy_bandwidth(),
            estimate="(8 P d + 8 P) bytes at copy bandwidth",
            target=">= 1000x, equal to 1e-12",
            met=ratio >= 1000 and diff <= 1e-12,
            note=f"max abs. difference {diff:.1e}",
        )
    ]
