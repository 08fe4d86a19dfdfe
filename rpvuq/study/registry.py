"""What each case kind computes: ``run_case(case) -> Dataset`` and ``case_modes(case)``.

A case kind registers its study here (:func:`register_study`) next to its case class in
:mod:`rpvuq.config`; the command line, the ensembles and the reports call :func:`run_case` and
:func:`case_modes` and never dispatch on the kind themselves.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import inspect
import json
import re
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from rpvuq.config import CASE_KINDS, case_to_dict
from rpvuq.errors import ConfigError, RpvuqError

if TYPE_CHECKING:  # xarray is imported by the studies that build Datasets, not to check a case
    import xarray as xr

__all__ = [
    "STUDIES",
    "Study",
    "case_modes",
    "check_case",
    "numerical_faults",
    "provenance",
    "register_study",
    "run_case",
    "study_of",
]


@dataclass(frozen=True)
class Study:
    """The computations of one case kind.

    Attributes
    ----------
    run : callable
        ``run(case) -> xarray.Dataset``: the case's results.
    modes : callable
        ``modes(case, n_modes) -> xarray.Dataset``: natural frequencies of the case's structure
        (``n_modes`` None for the case's own default), with ``frequency_hz`` over ``mode``.
    check : callable, optional
        ``check(case)``: the checks that need models and data files but no solve (what
        ``rpvuq check`` adds to the case file's own checks).
    """

    run: Callable[..., xr.Dataset]
    modes: Callable[..., xr.Dataset]
    check: Callable[..., None] | None = None


#: The registered studies by case kind.
STUDIES: dict[str, Study] = {}


def register_study(kind: str, *, run, modes, check=None) -> Study:
    """Register the study of the case kind ``kind``; returns it."""
    if not isinstance(kind, str) or not kind:
        raise ConfigError(f"kind = {kind!r}: expected a non-empty case kind name")
    if not (callable(run) and callable(modes)):
        raise ConfigError(f"run, modes: expected callables for the {kind!r} study")
    study = Study(run=run, modes=modes, check=check)
    STUDIES[kind] = study
    return study


def study_of(kind: str) -> Study:
    """The registered study of the case kind ``kind``, its module imported on first use."""
    if kind not in STUDIES:
        home = getattr(CASE_KINDS.get(kind), "STUDY", None)
        if isinstance(home, str):
            importlib.import_module(home)  # registers the kind's study
    if kind not in STUDIES:
        raise ConfigError(
            f"case.kind = {kind!r}: no study for this kind; accepted: "
            + ", ".join(map(repr, sorted(CASE_KINDS)))
        )
    return STUDIES[kind]


def _study(case) -> Study:
    kind = getattr(case, "kind", None)
    home = getattr(type(case), "STUDY", None)
    if kind not in STUDIES and isinstance(home, str):
        importlib.import_module(home)  # the module of the kind's study registers it
    if kind not in STUDIES:
        raise ConfigError(
            f"case.kind = {kind!r}: no study for this kind; accepted: "
            + ", ".join(map(repr, sorted(STUDIES)))
        )
    return STUDIES[kind]


def provenance(case) -> dict[str, str]:
    """Attributes that say which case, and which versions of rpvuq and the libraries whose
    arithmetic it uses, produced a Dataset."""
    import scipy

    from rpvuq import __version__

    return {
        "case_name": case.name,
        "case_kind": case.kind,
        "case_description": case.case.description,
        "case_file": "" if case.source_path is None else str(case.source_path),
        "case_json": json.dumps(case_to_dict(case), sort_keys=True),
        "rpvuq_version": __version__,
        "numpy_version": np.__version__,
        "scipy_version": scipy.__version__,
        "xarray_version": importlib.metadata.version("xarray"),
    }


def run_case(case, *, client=None) -> xr.Dataset:
    """Run a validated case (any registered kind); its Dataset with provenance attributes.

    ``client`` (a ``distributed.Client`` or a scheduler address such as
    ``"tcp://host:8786"``) runs the evaluations of a study on that dask cluster, used as it is
    (``rpvuq run --scheduler ADDRESS``); only kinds whose study takes a ``client`` accept it.

    Raises
    ------
    ConfigError
        A kind without a study, or a case the models refuse (the message names the case key).
    ConvergenceError
        An iterative solve that did not converge.
    RpvuqError
        A numerical fault (overflow, a singular or non-finite system) in the solve.
    """
    study = _study(case)
    options = {}
    if client is not None:
        if "client" not in inspect.signature(study.run).parameters:
            raise ConfigError(
                f"scheduler = {client!r}: the {case.kind!r} study does not run on a dask "
                "cluster; run it without a scheduler"
            )
        options["client"] = client
    with numerical_faults(f"{case.name}: the {case.kind} solve"):
        ds = study.run(case, **options)
    return ds.assign_attrs(provenance(case))


#: How numpy/scipy word a non-finite array they were handed.
_NON_FINITE = re.compile(r"\b(inf|infs|nan|nans|finite)\b", re.IGNORECASE)


@contextmanager
def numerical_faults(what: str) -> Iterator[None]:
    """Within the block, a numerical fault (overflow, a singular system, a non-finite array
    handed to numpy or scipy) becomes one :class:`RpvuqError` that says what failed; other
    errors (bugs) pass unchanged."""
    try:
        yield
    except (ArithmeticError, np.linalg.LinAlgError) as exc:
        raise _fault(what, exc) from exc
    except ValueError as exc:
        if isinstance(exc, RpvuqError) or not _NON_FINITE.search(str(exc)):
            raise
        raise _fault(what, exc) from exc


def _fault(what: str, exc: BaseException) -> RpvuqError:
    return RpvuqError(
        f"{what}: numerical fault ({type(exc).__name__}: {exc}); the values are accepted one "
        "by one but overflow together: check their magnitudes"
    )


def check_case(case) -> None:
    """Run the checks of a case that need its models and data files but no solve (nothing for
    a kind that has none); raises ConfigError naming the case key."""
    study = _study(case)
    if study.check is not None:
        study.check(case)


def case_modes(case, n_modes: int | None = None) -> xr.Dataset:
    """Natural frequencies of a case's structure (``frequency_hz`` over ``mode``), with
    provenance attributes; ``n_modes`` None takes the case's default."""
    with numerical_faults(f"{case.name}: the modes of the {case.kind} case"):
        ds = _study(case).modes(case, n_modes)
    return ds.assign_attrs(provenance(case))
