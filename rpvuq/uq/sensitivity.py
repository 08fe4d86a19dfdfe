"""The launch sensitivity study: which source of excitation drives each sensor point's peak.

:func:`run_sensitivity` runs a :class:`rpvuq.config.SensitivityCase`: its uncertain inputs
(dotted keys of a base launch case, each in a group: the source it acts through, or ``global``)
are sampled by the case's method (:func:`rpvuq.uq.pce` or :func:`rpvuq.uq.sobol`), each sample
is a validated variant of the base case (:meth:`rpvuq.config.Case.with_values`) launched by
:class:`rpvuq.uq.launch_sampler.LaunchSampler` (source levels and the rail field's
Karhunen-Loeve coordinates on a prepared set-up; inputs that change the structure or the contact
on a set-up prepared for their values, one per distinct value), and the output is the peak
|z acceleration| of the combined history at every sensor point. The grouped total indices then
rank the groups per point.

Dataset: ``S1``, ``ST`` and their bounds over (``group``, ``location``) as the drivers give them
(plus ``loo_error`` etc. for pce); ``ranking(location, rank)`` the groups by decreasing ST;
``ranking_probability(location)`` the share of bootstrap replicates in which that whole
ordering holds and ``first_probability(group, location)`` the share in which each group ranks
first (both methods: the PCE's bootstrap coefficients, the pick-freeze bootstrap replicates;
NaN with bootstrap = 0); the samples as
``sample_input(sample, input)`` and ``sample_peak(sample, location)`` [m/s²]. Attributes: the
method, evaluations, ``n_failed`` (launches refused or not solved, left out; ``first_error`` the
first one's message when this process ran it), ``set_ups`` (launches prepared in this process: 0
when a cluster ran them) and the base case's name.
"""

import numpy as np
import xarray as xr

from rpvuq.config import SensitivityCase
from rpvuq.errors import ConfigError
from rpvuq.study.registry import register_study
from rpvuq.uq.ensemble import evaluate_model
from rpvuq.uq.launch_sampler import LaunchSampler
from rpvuq.uq.pce import pce, pce_indices
from rpvuq.uq.sobol import sobol_analyse, sobol_sample

__all__ = ["LaunchSampler", "run_sensitivity", "source_ranking"]


def _problem(case: SensitivityCase) -> dict:
    names, bounds, dists = [], [], []
    for item in case.inputs:
        names.append(item.key)
        if item.categorical:  # a category index, uniform on [0, k)
            bounds.append([0.0, float(len(item.values))])
            dists.append("unif")
        else:
            bounds.append(list(item.bounds))
            dists.append(item.dist)
    return {"names": names, "bounds": bounds, "dists": dists}


def source_ranking(st: np.ndarray, groups, replicates: np.ndarray | None = None):
    """The groups ranked by total index per output, and how sure that ranking is.

    Parameters
    ----------
    st : ndarray, shape (g, m)
        Total indices of g groups for m outputs.
    groups : sequence of str, length g
    replicates : ndarray, shape (B, g, m), optional
        Bootstrap replicates of ``st``.

    Returns
    -------
    ranking : ndarray of str, shape (m, g)
        Group names by decreasing ST.
    probability : ndarray, shape (m,)
        Share of replicates with exactly that ordering (NaN without replicates).
    first : ndarray, shape (g, m)
        Share of replicates in which each group ranks first (NaN without replicates).
    """
    st = np.asarray(st, float)
    order = np.argsort(-st, axis=0, kind="stable")  # (g, m)
    ranking = np.asarray(groups)[order].T
    g, m = st.shape
    if replicates is None or len(replicates) == 0:
        return ranking, np.full(m, np.nan), np.full((g, m), np.nan)
    rep_order = np.argsort(-np.asarray(replicates, float), axis=1, kind="stable")  # (B, g, m)
    probability = np.mean(np.all(rep_order == order[None], axis=1), axis=0)
    first = np.stack([np.mean(rep_order[:, 0, :] == k, axis=0) for k in range(g)])
    return ranking, probability, first


def _pce_replicates(result, membership: np.ndarray) -> np.ndarray:
    """(B, g, m) grouped total indices of the PCE's bootstrap coefficients."""
    reps = []
    for alpha, coefficients in zip(result.alpha, result.bootstrap_coefficients, strict=True):
        _, st, _ = pce_indices(alpha, coefficients, membership)  # (B, g)
        reps.append(st)
    return np.stack(reps, axis=-1)


def run_sensitivity(case: SensitivityCase, *, client=None) -> xr.Dataset:
    """Run a sensitivity case (module docstring); its indices, ranking and samples.

    ``client``: None evaluates in this process; a ``distributed.Client`` or a scheduler address
    runs the launches in batches on that cluster, unchanged (:func:`rpvuq.uq.run_ensemble`;
    each worker keeps its set-ups between batches; a failed launch is recorded and left out).
    """
    if not isinstance(case, SensitivityCase):
        raise ConfigError(f"case = {type(case).__name__}: expected a SensitivityCase")
    sampler = LaunchSampler(case)
    problem = _problem(case)
    groups = [item.group for item in case.inputs]
    common = {"groups": groups, "seed": case.seed, "bootstrap": case.bootstrap}
    replicates = None
    if case.method == "pce":
        result = pce(
            sampler, problem, case.samples, confidence=case.confidence, client=client, **common
        )
        ds = result.dataset
        names = list(ds["group"].values)
        membership = np.array([[g == name for name in names] for g in groups])
        if case.bootstrap:
            replicates = _pce_replicates(result, membership)
        x, peaks = result.x, result.y
    else:
        design = sobol_sample(problem, case.samples, groups=groups, seed=case.seed)
        # rows sharing structural values side by side: one set-up each (launch_sampler)
        order = sampler.order(design.x)
        values, layout, failed = evaluate_model(sampler, design.x[order], client=client)
        back = np.empty_like(order)
        back[order] = np.arange(order.size)
        values, failed = values[back], failed[back]
        y = layout.wrap(values, ("sample",), {})
        y.attrs = {"units": layout.units, "long_name": layout.long_name}
        ds = sobol_analyse(
            design,
            y,
            bootstrap=case.bootstrap,
            confidence=case.confidence,
            failed=failed,
            replicates=True,
        )
        names = list(ds["group"].values)
        if case.bootstrap:
            replicates = ds["ST_replicates"].transpose("bootstrap", "group", "location").values
        ds = ds.drop_vars(["S1_replicates", "ST_replicates"], errors="ignore")
        x, peaks = design.x, values
    st = ds["ST"].transpose("group", "location").values
    ranking, probability, first = source_ranking(st, names, replicates)
    return (
        ds.assign(
            ranking=(
                ("location", "rank"),
                ranking,
                {"units": "1", "long_name": "groups by decreasing ST"},
            ),
            ranking_probability=(
                ("location",),
                probability,
                {"units": "1", "long_name": "share of bootstrap replicates with this ordering"},
            ),
            first_probability=(
                ("group", "location"),
                first,
                {
                    "units": "1",
                    "long_name": "share of bootstrap replicates ranking the group first",
                },
            ),
            sample_input=(
                ("sample", "input"),
                x,
                {"units": "various", "long_name": "sampled input"},
            ),
            sample_peak=(
                ("sample", "location"),
                peaks,
                {"units": "m/s^2", "long_name": "peak |combined z acceleration|"},
            ),
        )
        .assign_coords(
            rank=("rank", np.arange(1, len(names) + 1), {"units": "1", "long_name": "rank"}),
            input=("input", [i.key for i in case.inputs], {"long_name": "uncertain input"}),
        )
        .assign_attrs(
            base_case=case.base.name,
            evaluations=int(ds.attrs.get("n_evaluations", x.shape[0])),
            set_ups=int(sampler.builds),
            first_error=sampler.errors[0] if sampler.errors else "",
            n_failed=int(ds.attrs.get("n_failed", 0)),
            duration=float("nan"),
        )
    )


def _base_modes(case, n_modes=None):
    """The modes of a sensitivity case are those of its base launch case."""
    from rpvuq.study import case_modes

    return case_modes(case.base, n_modes)


register_study(SensitivityCase.KIND, run=run_sensitivity, modes=_base_modes)
