"""Sobol indices by pick-freeze on a scrambled Sobol sequence, with bootstrap bounds.

**Sampler** (:func:`sobol_sample`). A scrambled Sobol sequence of dimension 2d (scipy's
``qmc.Sobol``, Owen scrambling, seeded) gives n points; the first d columns form A, the last d
form B (unit hypercube). For each of the k inputs or groups G, AB_G is A with the columns of G
taken from B. The design is ``[A; B; AB_1; ...; AB_k]`` mapped to the inputs: **n (k + 2)**
rows, n a power of 2.

**Analyser** (:func:`sobol_analyse`). With f_A, f_B, f_AB_G the outputs (per output column),
V = var([f_A, f_B]) (the pooled population variance of the 2n independent runs) and

    S_G  = (1/n) Σ_j (f_B,j − m) (f_AB_G,j − f_A,j) / V    (Saltelli et al. 2010, Table 2 (b)),
    ST_G = (1/2n) Σ_j (f_A,j − f_AB_G,j)² / V              (Jansen 1999; Saltelli 2010, (f)),

with m the pooled mean of f_A and f_B (centring as Sobol' & Levitan 1999, Comput. Phys. Commun.
117, 52–61, which removes the estimator's sensitivity to the output's mean): the estimators of
``scipy.stats.sobol_indices`` (SALib's ``analyze.sobol`` does not centre) (Saltelli, A.,
Annoni, P., Azzini, I., Campolongo, F., Ratto, M., Tarantola, S., 2010, "Variance based
sensitivity analysis of model output. Design and estimator for the total sensitivity index",
Comput. Phys. Commun. 181, 259–270). Groups: S_G is the closed index of the inputs of G together
and ST_G their total index.

**Bounds.** B bootstrap replicates resample the n base rows (the same rows of A, B and every
AB_G) with replacement; every estimator is a ratio of means, so a replicate is a product of its
multinomial counts (B, n) with the per-row terms. The interval is the percentile or BCa interval
(:mod:`rpvuq.uq.bootstrap`) at ``confidence``: over many studies it covers the true index with
about that probability (asymptotically; QMC points make the estimator more accurate than the
i.i.d. bootstrap assumes, so the bounds err on the wide side).

Aggregated indices over ``time``/``frequency`` sum the partial variances and the variances over
that dimension before dividing (:mod:`rpvuq.uq.outputs`), replicate by replicate.
"""

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import xarray as xr
from scipy.stats import qmc

from rpvuq.errors import ConfigError
from rpvuq.uq.bootstrap import bootstrap_interval, check_confidence
from rpvuq.uq.ensemble import evaluate_model
from rpvuq.uq.outputs import AGGREGATED_DIMS, indices_dataset
from rpvuq.uq.space import InputSpace, input_space

__all__ = ["SobolDesign", "first_order", "sobol", "sobol_analyse", "sobol_sample", "total_order"]

_MEMORY = 4_000_000  # floats per bootstrap block


@dataclass(frozen=True)
class SobolDesign:
    """The pick-freeze design of :func:`sobol_sample`.

    Attributes
    ----------
    x : ndarray, shape (n (k + 2), d)
        Rows ``[A; B; AB_1; ...; AB_k]`` in input units.
    n : int
        Base sample size.
    labels : tuple of str, length k
        The inputs or groups whose AB matrices follow.
    dim : {"input", "group"}
    space : InputSpace
    seed : int
    """

    x: np.ndarray
    n: int
    labels: tuple[str, ...]
    dim: str
    space: InputSpace
    seed: int

    def split(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Split outputs (n (k + 2), m) into f_A (n, m), f_B (n, m), f_AB (k, n, m)."""
        y = np.asarray(y, dtype=float).reshape(self.x.shape[0], -1)
        n = self.n
        return y[:n], y[n : 2 * n], y[2 * n :].reshape(len(self.labels), n, -1)


def _groups(space: InputSpace, groups) -> InputSpace:
    if groups is None:
        return space
    if isinstance(groups, str) or not isinstance(groups, Sequence):
        raise ConfigError(f"groups = {groups!r}: expected one group name per input")
    return input_space(
        {"names": space.names, "bounds": space.bounds, "dists": space.dists, "groups": groups}
    )


def sobol_sample(problem, n: int, *, groups=None, seed: int = 0) -> SobolDesign:
    """The pick-freeze design for :func:`sobol_analyse`: n (k + 2) rows.

    Parameters
    ----------
    problem : dict or InputSpace
        SALib-style problem (:func:`rpvuq.uq.space.input_space`).
    n : int
        Base sample size, a power of 2, >= 8.
    groups : sequence of str, optional
        One group name per input, overriding ``problem['groups']``.
    seed : int
        Seed of the scrambling.
    """
    space = _groups(input_space(problem), groups)
    if isinstance(n, bool) or not isinstance(n, int) or n < 8 or n & (n - 1):
        raise ConfigError(f"n = {n!r}: expected a power of 2 >= 8 (the Sobol sequence's balance)")
    d = space.dimension
    u = qmc.Sobol(2 * d, scramble=True, seed=np.random.default_rng(seed)).random_base2(
        int(math.log2(n))
    )
    a, b = u[:, :d], u[:, d:]
    if space.grouped:
        labels, dim, members = space.group_names, "group", space.membership().T
    else:
        labels, dim, members = space.names, "input", np.eye(d, dtype=bool)
    ab = np.repeat(a[None], len(labels), axis=0)
    for g, cols in enumerate(members):
        ab[g][:, cols] = b[:, cols]
    x = space.from_unit(np.vstack([a, b, ab.reshape(-1, d)]))
    return SobolDesign(x, n, tuple(labels), dim, space, seed)


def first_order(f_a: np.ndarray, f_b: np.ndarray, f_ab: np.ndarray) -> np.ndarray:
    """Saltelli 2010 first-order (closed) indices on outputs centred by their pooled mean:
    f_A, f_B (n, m), f_AB (k, n, m) -> (k, m)."""
    var = np.var(np.stack([f_a, f_b]), axis=(0, 1))
    mean = np.mean(np.stack([f_a, f_b]), axis=(0, 1))
    return np.mean((f_b - mean) * (f_ab - f_a), axis=1) / var


def total_order(f_a: np.ndarray, f_b: np.ndarray, f_ab: np.ndarray) -> np.ndarray:
    """Jansen total indices: f_A, f_B (n, m), f_AB (k, n, m) -> (k, m)."""
    var = np.var(np.stack([f_a, f_b]), axis=(0, 1))
    return 0.5 * np.mean((f_a - f_ab) ** 2, axis=1) / var


def _moments(weights: np.ndarray, f_a, f_b, f_ab) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Variance (R, c) and partial variances (R, k, c) for rows weighted by (R, n) / n.

    The first-order numerator centres f_B on the (weighted) pooled mean m of f_A and f_B:
    E[(f_B − m)(f_AB − f_A)] = E[f_B Δ] − m E[Δ], Δ = f_AB − f_A, linear in the weights."""
    n = f_a.shape[0]
    w = weights / n
    m2 = w @ (f_a**2 + f_b**2) / 2
    m1 = w @ (f_a + f_b) / 2
    delta = f_ab - f_a
    vs = np.einsum("rn,knc->rkc", w, f_b * delta) - m1[:, None] * np.einsum("rn,knc->rkc", w, delta)
    vt = np.einsum("rn,knc->rkc", w, 0.5 * delta**2)
    return m2 - m1**2, vs, vt


def _jackknife_moments(f_a, f_b, f_ab) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`_moments` leaving out each row j in turn: (n, c), (n, k, c), (n, k, c)."""
    n = f_a.shape[0]

    def loo(g):  # g (n, ...) -> leave-one-out means (n, ...)
        return (g.sum(axis=0) - g) / (n - 1)

    m2 = loo((f_a**2 + f_b**2) / 2)
    m1 = loo((f_a + f_b) / 2)
    delta = np.moveaxis(f_ab - f_a, 1, 0)  # (n, k, c)
    vs = loo(f_b[:, None] * delta) - m1[:, None] * loo(delta)
    vt = loo(0.5 * delta**2)
    return m2 - m1**2, vs, vt


def sobol_analyse(
    design: SobolDesign,
    y,
    *,
    bootstrap: int = 1000,
    confidence: float = 0.95,
    interval: str = "percentile",
    aggregate: Sequence[str] = AGGREGATED_DIMS,
    failed: np.ndarray | None = None,
    replicates: bool = False,
) -> xr.Dataset:
    """Indices and bounds from the outputs at a :func:`sobol_sample` design.

    Parameters
    ----------
    design : SobolDesign
    y : array_like (n (k + 2), ...) or DataArray with ``sample``
        The outputs at ``design.x``; rows with non-finite outputs (or flagged in ``failed``)
        drop their base row j from A, B and every AB.
    bootstrap, confidence, interval :
        Replicates (0: no bounds), 1 − α, "percentile" or "bca".
    aggregate : dims aggregated when present in the output.
    replicates : bool
        Add the bootstrap replicates themselves, ``S1_replicates`` and ``ST_replicates`` over
        (``bootstrap``, ``input`` or ``group``, output dims): what the bounds are quantiles of,
        for statistics of several indices together (the probability that an ordering holds).
    """
    from rpvuq.uq.outputs import as_output_matrix

    check_confidence(confidence, interval, bootstrap)
    values, layout = as_output_matrix(y, design.x.shape[0])
    return _analyse(
        design, values, layout, bootstrap, confidence, interval, aggregate, failed, replicates
    )


def _analyse(
    design, values, layout, bootstrap, confidence, interval, aggregate, failed, replicates=False
):
    bad = ~np.all(np.isfinite(values), axis=1)
    if failed is not None:
        bad |= failed
    f_a, f_b, f_ab = design.split(values)
    k = len(design.labels)
    bad_rows = np.zeros(design.n, dtype=bool)
    for part in np.split(bad, k + 2):
        bad_rows |= part
    keep = ~bad_rows
    n = int(keep.sum())
    if n < 4:
        raise ConfigError(f"only {n} complete base rows of {design.n}: too many failed samples")
    f_a, f_b, f_ab = f_a[keep], f_b[keep], f_ab[:, keep]
    rng = np.random.default_rng([design.seed, 1])
    counts = rng.multinomial(n, np.full(n, 1.0 / n), size=bootstrap) if bootstrap else None
    cells = layout.cells(tuple(aggregate))
    m = values.shape[1]
    est = {"S1": np.empty((k, m)), "ST": np.empty((k, m))}
    if bootstrap:
        est.update({f"{s}_{b}": np.empty((k, m)) for s in ("S1", "ST") for b in ("low", "high")})
    kept = (
        {s: np.empty((bootstrap, k, m)) for s in ("S1", "ST")} if replicates and bootstrap else {}
    )
    agg_sums = {}  # name -> accumulated (R, k, cells) or (R, cells)
    reps = max(bootstrap, n if interval == "bca" else 0, 1)
    chunk = max(1, _MEMORY // (reps * (k + 1)))
    for c0 in range(0, m, chunk):
        cols = slice(c0, min(c0 + chunk, m))
        blocks = {"point": np.ones((1, n))}
        if bootstrap:
            blocks["boot"] = counts
            if interval == "bca":
                blocks["jack"] = None
        parts = (f_a[:, cols], f_b[:, cols], f_ab[:, :, cols])
        mom = {
            key: _moments(w, *parts) if w is not None else _jackknife_moments(*parts)
            for key, w in blocks.items()
        }
        for key, (var, vs, vt) in mom.items():
            ratio = {"S1": vs / var[:, None], "ST": vt / var[:, None]}
            if key == "point":
                est["S1"][:, cols], est["ST"][:, cols] = ratio["S1"][0], ratio["ST"][0]
            if cells is not None:
                mat = cells[1][cols]
                for name, part in (("var", var @ mat), ("S1", vs @ mat), ("ST", vt @ mat)):
                    agg_sums[(key, name)] = agg_sums.get((key, name), 0) + part
            mom[key] = ratio
        for s, reps in kept.items():
            reps[:, :, cols] = mom["boot"][s]
        if bootstrap:
            for s in ("S1", "ST"):
                jack = mom["jack"][s] if interval == "bca" else None
                low, high = bootstrap_interval(
                    mom["point"][s][0], mom["boot"][s], confidence, interval, jack
                )
                est[f"{s}_low"][:, cols], est[f"{s}_high"][:, cols] = low, high
    aggregated = None
    if cells is not None:
        agg = {}
        ratio = {
            (key, s): agg_sums[(key, s)] / agg_sums[(key, "var")][:, None]
            for key in {key for key, _ in agg_sums}
            for s in ("S1", "ST")
        }
        for s in ("S1", "ST"):
            agg[s] = ratio[("point", s)][0]
            if bootstrap:
                jack = ratio[("jack", s)] if interval == "bca" else None
                low, high = bootstrap_interval(
                    agg[s], ratio[("boot", s)], confidence, interval, jack
                )
                agg[f"{s}_low"], agg[f"{s}_high"] = low, high
        aggregated = (cells[0], agg)
    attrs = {
        "method": "pick-freeze (Saltelli 2010 first order, Jansen total) on scrambled Sobol",
        "n_evaluations": int(design.x.shape[0]),
        "n_base": int(design.n),
        "n_used": n,
        "n_failed": int(bad.sum()),
        "seed": int(design.seed),
        "bootstrap": int(bootstrap),
        "confidence": float(confidence),
        "interval": interval,
    }
    present = tuple(d for d in layout.dims if d in aggregate)
    ds = indices_dataset(
        est, design.labels, design.dim, layout, confidence, aggregated, present, attrs
    )
    for s, reps in kept.items():
        da = layout.wrap(reps, ("bootstrap", design.dim), {design.dim: list(design.labels)})
        da.attrs = {
            "units": "1",
            "long_name": f"bootstrap replicates of the {s} index of {layout.long_name}",
        }
        ds[f"{s}_replicates"] = da
    return ds


def sobol(
    func: Callable,
    problem,
    n: int,
    *,
    groups=None,
    seed: int = 0,
    bootstrap: int = 1000,
    confidence: float = 0.95,
    interval: str = "percentile",
    aggregate: Sequence[str] = AGGREGATED_DIMS,
    client=None,
    batch_size: int | None = None,
    store=None,
    replicates: bool = False,
) -> xr.Dataset:
    """Sobol first-order and total indices of ``func`` with bootstrap bounds.

    Parameters
    ----------
    func : callable
        ``func(x)`` with x (N, d) in input units -> (N,), (N, ...) or a DataArray with a
        ``sample`` dimension.
    problem : dict or InputSpace
        SALib-style problem (``names``, ``bounds``, optional ``dists``, ``groups``).
    n : int
        Base sample size (power of 2); ``n (k + 2)`` evaluations, k inputs or groups.
    groups : sequence of str, optional
        One group per input (overrides ``problem['groups']``); indices are then over ``group``.
    seed : int
        Scrambling and bootstrap seed.
    bootstrap, confidence, interval :
        Bootstrap replicates (0: no bounds), confidence 1 − α, "percentile" or "bca".
    aggregate : sequence of str
        Output dims whose variance-weighted indices are added (``S1_aggregated``, ...).
    client, batch_size, store :
        None: evaluate ``func`` in-process on the whole design. Else run it in batches on dask
        (:func:`rpvuq.uq.ensemble.run_ensemble`, ``batched=True``): a Client, an address, or
        (with only ``store``) a local cluster; failed samples are dropped and counted.
    replicates : bool
        Add the bootstrap replicates ``S1_replicates``, ``ST_replicates`` (see
        :func:`sobol_analyse`).

    Returns
    -------
    xarray.Dataset
        ``S1``, ``ST`` and (bootstrap > 0) ``S1_low``, ``S1_high``, ``ST_low``, ``ST_high`` over
        ``input`` (or ``group``) and the output dims; attrs ``n_evaluations``, ``n_failed``, ...
    """
    check_confidence(confidence, interval, bootstrap)
    design = sobol_sample(problem, n, groups=groups, seed=seed)
    values, layout, failed = evaluate_model(
        func, design.x, client=client, batch_size=batch_size, store=store
    )
    return _analyse(
        design, values, layout, bootstrap, confidence, interval, aggregate, failed, replicates
    )
