r"""The rail-maintenance study: which rail segments drive the track-induced vibration, what
grinding or replacing them would change, and the fewest to maintain so that every point meets
its level.

The track response is exactly linear in the segment gains (:mod:`rpvuq.uq.maintenance_basis`:
one launch per segment, plus one per what-if that replaces segments by a profile), so every
sample afterwards is a matrix product. The superposition is checked: with all gains 1 the basis
gives the case's own track response (``superposition_error``).

Outputs (the variables :mod:`rpvuq.report.maintenance` draws), each gain uniform in
[1 − v, 1 + v] over ``draws`` Monte Carlo draws:

- ``segment_ST(rail, segment, location, statistic)`` with bounds: pick-freeze Sobol of the
  peak and RMS of the track response over its window;
- ``baseline_*``, ``whatif_*(maintenance, location, statistic)``, ``recommended_*`` [m/s²]:
  ``_mean`` the mean over the draws; ``_low``/``_high`` the 5 % and 95 % quantiles over the
  draws (the spread the gains cause: where one launch falls); ``_mean_low``/``_mean_high`` the
  bootstrap confidence interval of the mean (resampling the draws, percentile or BCa at
  ``confidence``: how well the draws pin the mean down);
- ``exceedance_*`` [1]: the probability that the peak exceeds the case's level;
- the recommendation: the fewest segments whose grinding to ``recommend.gain`` brings every
  point with a level below it with the required probability, or the closest to that, by the
  exact search of :mod:`rpvuq.uq.maintenance_search` (attrs ``recommendation_proven``,
  ``recommendation_subsets``: subsets evaluated, ``recommendation_launches``).

A what-if that replaces segments by a profile takes the profile as given (no gain uncertainty on
it); the other segments keep their uncertain gains.
"""

import numpy as np
import xarray as xr

from rpvuq.config import MaintenanceCase
from rpvuq.constants import RAILS
from rpvuq.errors import ConfigError
from rpvuq.excitation.rail_segments import segment_edges
from rpvuq.study.registry import register_study
from rpvuq.uq.bootstrap import bootstrap_interval
from rpvuq.uq.maintenance_basis import SegmentBasis, segment_basis
from rpvuq.uq.maintenance_search import search_segments
from rpvuq.uq.sobol import sobol

__all__ = [
    "SegmentBasis",
    "analyse_maintenance",
    "mean_interval",
    "run_maintenance",
    "segment_basis",
]

_STATISTICS = ("peak", "rms")


def _draws(case, rng, k) -> np.ndarray:
    v = case.variation
    return rng.uniform(1.0 - v, 1.0 + v, size=(case.draws, k))


def mean_interval(values, rng, bootstrap: int, confidence: float, interval: str = "percentile"):
    """Bootstrap confidence interval of the mean over the first axis.

    Parameters
    ----------
    values : array_like, shape (n, ...)
        The draws.
    rng : numpy.random.Generator
        Draws the resamples (n indices with replacement, ``bootstrap`` times).
    bootstrap : int
        Replicates B >= 20.
    confidence : float
        In (0, 1).
    interval : {"percentile", "bca"}
        As :func:`rpvuq.uq.bootstrap.bootstrap_interval` (BCa with the leave-one-out means).

    Returns
    -------
    (low, high) : ndarrays of shape values.shape[1:]
    """
    x = np.asarray(values, float)
    n = x.shape[0]
    if n < 2 or bootstrap < 20:
        raise ConfigError(f"values: {n} draws, bootstrap = {bootstrap}: expected >= 2 and >= 20")
    per = max(1, int(2e7 // max(x.size, 1)))  # replicates per batch: ~2e7 numbers at a time
    reps = np.empty((bootstrap, *x.shape[1:]))
    for start in range(0, bootstrap, per):
        stop = min(start + per, bootstrap)
        idx = rng.integers(0, n, size=(stop - start, n))
        reps[start:stop] = x[idx].mean(axis=1)
    jack = (x.sum(axis=0)[None] - x) / (n - 1) if interval == "bca" else None
    return bootstrap_interval(x.mean(axis=0), reps, confidence, interval, jack)


def _summary(values: np.ndarray, case, rng) -> dict:
    """Mean, 5 % and 95 % over the draws, and the interval of the mean: (L, 2) each."""
    out = {
        "mean": values.mean(axis=0),
        "low": np.quantile(values, 0.05, axis=0),
        "high": np.quantile(values, 0.95, axis=0),
    }
    if case.bootstrap:
        out["mean_low"], out["mean_high"] = mean_interval(
            values, rng, case.bootstrap, case.confidence, case.interval
        )
    return out


def _exceedance(peaks: np.ndarray, levels: np.ndarray) -> np.ndarray:
    """P(peak > level) per location from (draws, L) peaks; NaN where there is no level."""
    with np.errstate(invalid="ignore"):
        return np.where(np.isnan(levels), np.nan, np.mean(peaks > levels[None], axis=0))


def _grind(gains, index, factor):
    g = gains.copy()
    g[:, index] *= factor
    return g


def _whatif_values(basis, draws, whatif, index_of):
    """(draws, L, 2) after a what-if: its segments ground (gain times the factor) or replaced
    (gain 0 on them, the profile's response added)."""
    index = [index_of[s] for s in whatif.segments]
    extra = basis.replacements.get(whatif.name) if whatif.profile is not None else None
    return basis.evaluate(_grind(draws, index, whatif.gain), extra)


def _recommend(case, basis, draws, levels):
    """The exact search on the points with a level: (result or None, gains after it)."""
    has_level = ~np.isnan(levels)
    if not has_level.any():
        return None, draws
    response = basis.response(draws)[:, has_level]
    result = search_segments(
        response,
        basis.basis[:, has_level],
        draws,
        levels[has_level],
        case.probability,
        case.recommend_gain,
        case.max_segments,
        case.budget,
    )
    return result, _grind(draws, list(result.chosen), case.recommend_gain)


def _stat_vars(prefix: str, summary: dict, what: str, case, dims=("location", "statistic")):
    """The Dataset variables of a summary (mean, spread, interval of the mean)."""
    acc = {"units": "m/s^2"}
    conf = f"{100 * case.confidence:g} % bootstrap confidence interval of the mean"
    names = {
        "mean": f"mean over the gains {what}",
        "low": f"5 % quantile over the gains {what}",
        "high": f"95 % quantile over the gains {what}",
        "mean_low": f"{conf} {what}, lower end",
        "mean_high": f"{conf} {what}, upper end",
    }
    return {
        f"{prefix}_{key}": (dims, value, {**acc, "long_name": names[key]})
        for key, value in summary.items()
    }


def run_maintenance(case: MaintenanceCase, *, client=None) -> xr.Dataset:
    """Run a maintenance case (module docstring).

    ``client``: None evaluates the Sobol design in this process; a ``distributed.Client`` or a
    scheduler address (``rpvuq run --scheduler ADDRESS``) evaluates it in batches on that
    cluster, unchanged (:func:`rpvuq.uq.ensemble.run_ensemble`), with the same result. The
    segment basis' launches (one set-up, one run per segment) stay in this process.
    """
    if not isinstance(case, MaintenanceCase):
        raise ConfigError(f"case = {type(case).__name__}: expected a MaintenanceCase")
    basis, error, launches = segment_basis(case)
    return analyse_maintenance(case, basis, error, launches, client=client)


def _indices(case, basis, client=None):
    """Sobol indices of the segment gains (None without gain uncertainty)."""
    if case.variation == 0:
        return None
    k = len(basis.segments)
    names = [f"{r}:{s}" for r, s in basis.segments]
    problem = {"names": names, "bounds": [[1 - case.variation, 1 + case.variation]] * k}

    def func(x):
        return xr.DataArray(
            basis.evaluate(x),
            dims=("sample", "location", "statistic"),
            coords={"location": basis.locations, "statistic": list(_STATISTICS)},
        )

    return sobol(
        func,
        problem,
        case.samples,
        seed=case.seed,
        bootstrap=case.bootstrap,
        confidence=case.confidence,
        interval=case.interval,
        client=client,
    )


def analyse_maintenance(
    case: MaintenanceCase, basis: SegmentBasis, error=0.0, launches=0, *, client=None
):
    """The maintenance Dataset from a case's segment basis (no launch: matrix products only).

    ``error`` and ``launches`` are the basis' superposition error and launch count (attrs);
    ``client`` as in :func:`run_maintenance` (the Sobol design's evaluations).
    """
    k, n_seg = len(basis.segments), case.n_segments
    locations = basis.locations
    indices = _indices(case, basis, client)
    rng = np.random.default_rng(case.seed)
    draws = _draws(case, rng, k)
    boot = np.random.default_rng(np.random.SeedSequence(case.seed).spawn(1)[0])
    levels = np.array([case.levels.get(loc, np.nan) for loc in locations])
    base_values = basis.evaluate(draws)
    index_of = {seg: i for i, seg in enumerate(basis.segments)}
    what_values = [_whatif_values(basis, draws, w, index_of) for w in case.whatifs]
    result, rec_gains = _recommend(case, basis, draws, levels)
    chosen = list(result.chosen) if result is not None else []
    rec_values = basis.evaluate(rec_gains)

    edges = segment_edges(0.0, case.segment_length, n_seg)
    coords = {
        "rail": ("rail", [r for r in RAILS if r in case.rails], {"long_name": "rail"}),
        "segment": ("segment", np.arange(n_seg), {"units": "1", "long_name": "segment index"}),
        "segment_start": (
            "segment",
            edges[:-1],
            {"units": "m", "long_name": "segment start along the launcher"},
        ),
        "segment_end": (
            "segment",
            edges[1:],
            {"units": "m", "long_name": "segment end along the launcher"},
        ),
        "location": ("location", locations, {"long_name": "sensor point"}),
        "statistic": ("statistic", list(_STATISTICS), {"long_name": "peak or RMS over the window"}),
        "maintenance": ("maintenance", [w.name for w in case.whatifs], {"long_name": "what-if"}),
        "maintenance_description": (
            "maintenance",
            [w.describe() for w in case.whatifs],
            {"long_name": "what the option does"},
        ),
        "recommended": ("recommended", np.arange(len(chosen)), {"units": "1", "long_name": "rank"}),
    }
    data = {
        **_stat_vars("baseline", _summary(base_values, case, boot), "before", case),
        **_stat_vars(
            "recommended", _summary(rec_values, case, boot), "after the recommendation", case
        ),
        "recommended_rail": (
            ("recommended",),
            np.array([basis.segments[i][0] for i in chosen], dtype=str),
            {"units": "1", "long_name": "rail to maintain"},
        ),
        "recommended_segment": (
            ("recommended",),
            np.array([basis.segments[i][1] for i in chosen], dtype=int),
            {"units": "1", "long_name": "segment to maintain"},
        ),
    }
    if case.whatifs:
        summaries = [_summary(v, case, boot) for v in what_values]
        stacked = {key: np.stack([s[key] for s in summaries]) for key in summaries[0]}
        dims = ("maintenance", "location", "statistic")
        data.update(_stat_vars("whatif", stacked, "after the option", case, dims))
    if case.levels:
        prob = {"units": "1"}
        data["allowable_acceleration"] = (
            ("location",),
            levels,
            {"units": "m/s^2", "long_name": "allowable peak |z acceleration|"},
        )
        data["exceedance_baseline"] = (
            ("location",),
            _exceedance(base_values[:, :, 0], levels),
            {**prob, "long_name": "P(peak > level) before"},
        )
        data["recommended_exceedance"] = (
            ("location",),
            _exceedance(rec_values[:, :, 0], levels),
            {**prob, "long_name": "P(peak > level) after the recommendation"},
        )
        if case.whatifs:
            data["exceedance_whatif"] = (
                ("maintenance", "location"),
                np.stack([_exceedance(v[:, :, 0], levels) for v in what_values]),
                {**prob, "long_name": "P(peak > level) after the option"},
            )
    if indices is not None:
        for name in ("ST", "ST_low", "ST_high", "S1"):
            if name not in indices:
                continue
            values = indices[name].transpose("input", "location", "statistic").values
            grid = values.reshape(len(case.rails), n_seg, len(locations), len(_STATISTICS))
            data[f"segment_{name}"] = (
                ("rail", "segment", "location", "statistic"),
                grid,
                {"units": "1", "long_name": f"{name} of the segment's unevenness"},
            )
    attrs = dict(
        required_probability=float(case.probability),
        recommendation_launches=int(launches),
        launches=int(launches),
        superposition_error=float(error),
        evaluations=int(indices.attrs.get("n_evaluations", 0)) if indices is not None else 0,
        base_case=case.base.name,
        confidence=float(case.confidence),
        interval=case.interval,
        bootstrap=int(case.bootstrap),
    )
    attrs.update(_search_attrs(case, basis, result))
    return xr.Dataset(data, coords=coords).assign_attrs(attrs)


def _search_attrs(case, basis, result) -> dict:
    """What the search found and what it cost."""
    if result is None:  # no level: nothing to meet
        return {"recommendation_meets_requirement": 1, "recommendation_proven": 1}
    names = [f"{basis.segments[i][0]}:{basis.segments[i][1]}" for i in result.greedy]
    return {
        "recommendation_meets_requirement": int(result.meets),
        "recommendation_proven": int(result.proven),
        "recommendation_subsets": int(result.evaluations),
        "recommendation_pruned": int(result.pruned),
        "recommendation_budget": int(case.budget),
        "recommendation_complete_size": int(result.complete_size),
        "recommendation_candidates": int(result.candidates),
        "recommendation_value": float(result.value),
        "recommendation_greedy": ", ".join(names) or "none",
    }


def _base_modes(case, n_modes=None):
    """The modes of a maintenance case are those of its base launch case."""
    from rpvuq.study import case_modes

    return case_modes(case.base, n_modes)


register_study(MaintenanceCase.KIND, run=run_maintenance, modes=_base_modes)
