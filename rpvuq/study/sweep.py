"""Sweeps: one case run over a grid of values of some of its keys, as one Dataset.

``sweep(case, {"motion.exit_velocity": [36.0, 40.0], "contact.scenario": ["running_only",
"all_wheels"]})`` runs every combination (each variant validated as a case file is, through
:meth:`rpvuq.config.Case.with_values`) and stacks the results along one new dimension per key,
named after the key's last part (``exit_velocity``, ``scenario``) with the key itself in the
coordinate's ``case_key`` attribute. Variables over dimensions whose coordinates differ between
runs (``time`` of launches at different exit velocities, ``iteration``) are aligned on the union
of their coordinates, NaN where a run has no value; attributes that differ between runs are
dropped from the stacked Dataset (each run's own attributes are in ``run_attrs``).

:func:`envelope` takes the worst case over a swept dimension (the study's way of handling
unknown wheel contact: run every scenario, keep the maximum). The ``sweep`` case kind
(:class:`rpvuq.config.SweepCase`) is both in a file; its study is registered here.
"""

import itertools
import json
import logging
from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from rpvuq.checks import bad_type
from rpvuq.config.sweep import sweep_dimension
from rpvuq.errors import ConfigError
from rpvuq.study.registry import (
    case_modes,
    check_case,
    provenance,
    register_study,
    run_case,
)

__all__ = ["ENVELOPE_VARIABLES", "envelope", "sweep", "sweep_dimension", "swept_dims"]

#: Progress of a sweep (the command line shows it on a terminal).
_log = logging.getLogger(__name__)

#: Variables an envelope takes the maximum of (those a run holds): peaks, RMS and spectra.
ENVELOPE_VARIABLES = (
    "peak_acceleration",
    "combined_peak_acceleration",
    "rms_acceleration",
    "combined_rms_acceleration",
    "srs",
    "combined_srs",
    "maximax_psd",
    "combined_maximax_psd",
)


def swept_dims(ds: xr.Dataset) -> list[str]:
    """The dimensions of ``ds`` that a sweep made (their coordinate has a ``case_key``)."""
    return [d for d in ds.dims if d in ds.coords and "case_key" in ds[d].attrs]


def _label(value):
    """A coordinate label for a swept value (lists, e.g. wheel lists, as comma-joined text)."""
    if isinstance(value, list | tuple):
        return ",".join(map(str, value))
    return value


def sweep(case, values: Mapping[str, Sequence]) -> xr.Dataset:
    """Run ``case`` for every combination of ``values`` ({dotted key: values}); one Dataset.

    Returns
    -------
    xarray.Dataset
        The runs stacked along one dimension per key (in the order given), a
        ``run_attrs(...)`` variable with each run's attributes as JSON, and the base case's
        provenance attributes.

    Raises
    ------
    ConfigError
        An empty grid, a key that is not a case key, two keys on one dimension name, or a value
        the case refuses (the message names the key).
    """
    if not isinstance(values, Mapping) or not values:
        raise bad_type("values", values, "a non-empty mapping {dotted key: sequence of values}")
    keys = list(values)
    dims = [sweep_dimension(k) for k in keys]
    if len(set(dims)) != len(dims):
        raise ConfigError(f"values: the keys {keys} give the dimensions {dims}; two coincide")
    grids = []
    for key in keys:
        grid = values[key]
        if isinstance(grid, str) or not isinstance(grid, Sequence) or len(grid) == 0:
            raise bad_type(key, grid, "a non-empty sequence of values to sweep")
        grids.append(list(grid))
    variants = [
        case.with_values(dict(zip(keys, combo, strict=True))) for combo in itertools.product(*grids)
    ]
    runs = []
    for number, (combo, variant) in enumerate(
        zip(itertools.product(*grids), variants, strict=True), start=1
    ):
        where = ", ".join(f"{k} = {_label(v)}" for k, v in zip(keys, combo, strict=True))
        _log.info("%s: sweep run %d of %d (%s)", case.name, number, len(variants), where)
        ds = run_case(variant)
        ds["run_attrs"] = (
            (),
            json.dumps(ds.attrs, sort_keys=True, default=str),
            {"units": "1", "long_name": "the run's attributes (JSON)"},
        )
        coords = {d: [_label(v)] for d, v in zip(dims, combo, strict=True)}
        runs.append(ds.expand_dims(coords))
    shape = [len(g) for g in grids]
    nested = np.empty(shape, dtype=object)
    for index, ds in zip(itertools.product(*map(range, shape)), runs, strict=True):
        nested[index] = ds
    stacked = xr.combine_nested(
        nested.tolist(), concat_dim=dims, join="outer", combine_attrs="drop_conflicts"
    )
    first = runs[0]
    for name, variable in stacked.data_vars.items():
        if name in first and not {"units", "long_name"} <= set(variable.attrs):
            # the runs described it differently (e.g. a count in its long_name): keep the
            # first run's words and say so; each run's own attributes are in run_attrs
            kept = dict(first[name].attrs)
            kept["long_name"] = f"{kept.get('long_name', name)} (first run's description)"
            variable.attrs.update(kept)
    for dim, key in zip(dims, keys, strict=True):
        stacked[dim].attrs.update({"case_key": key, "long_name": f"swept {key}"})
    return stacked.assign_attrs(provenance(case))


def envelope(ds: xr.Dataset, dim: str) -> xr.Dataset:
    """The maximum over the swept dimension ``dim`` of every :data:`ENVELOPE_VARIABLES` entry.

    Parameters
    ----------
    ds : xarray.Dataset
        A sweep's Dataset with the dimension ``dim``.
    dim : str
        The swept dimension (e.g. ``scenario``).

    Returns
    -------
    xarray.Dataset
        For each variable ``v`` present: ``v_envelope`` (its maximum over ``dim``, same units)
        and ``v_envelope_<dim>`` (the ``dim`` label that gave it; the first of equal maxima).
        NaN entries (a run without that value) are skipped; all-NaN stays NaN with label "".
    """
    if not isinstance(ds, xr.Dataset) or dim not in ds.dims:
        raise bad_type("dim", dim, "a dimension of the sweep Dataset")
    out = xr.Dataset()
    labels = np.asarray(ds[dim].values)
    for name in ENVELOPE_VARIABLES:
        if name not in ds or dim not in ds[name].dims:
            continue
        variable = ds[name]
        values = np.moveaxis(np.asarray(variable.values, dtype=float), variable.dims.index(dim), 0)
        dims = tuple(d for d in variable.dims if d != dim)
        finite = ~np.isnan(values)
        best = np.where(finite, values, -np.inf).argmax(axis=0)
        worst = np.take_along_axis(values, best[None], axis=0)[0]
        which = np.where(finite.any(axis=0), labels.astype(str)[best], "")
        what = variable.attrs.get("long_name", name)
        out[f"{name}_envelope"] = (
            dims,
            worst,
            {**variable.attrs, "long_name": f"{what}, maximum over {dim}"},
        )
        out[f"{name}_envelope_{dim}"] = (
            dims,
            which.astype(str),
            {"units": "1", "long_name": f"{dim} that gave the maximum {what}"},
        )
    return out.assign_coords({d: ds[d] for d in out.dims if d in ds.coords})


def _run_sweep_case(case) -> xr.Dataset:
    ds = sweep(case.base, case.grid())
    for key in case.envelope:
        ds = ds.merge(envelope(ds, sweep_dimension(key)))
    return ds


def _check_sweep_case(case) -> None:
    """Every variant of the grid validated, and the base case's own checks."""
    keys = list(case.values)
    for combo in itertools.product(*case.grid().values()):
        case.base.with_values(dict(zip(keys, combo, strict=True)))
    check_case(case.base)


register_study(
    "sweep",
    run=_run_sweep_case,
    modes=lambda case, n_modes=None: case_modes(case.base, n_modes),
    check=_check_sweep_case,
)
