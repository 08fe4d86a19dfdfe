"""The study layer: a validated case in, its labelled results out.

:func:`run_case` runs any registered case kind and returns its :class:`xarray.Dataset` (with
provenance attributes: the case, its file, the rpvuq version); :func:`case_modes` gives the natural
frequencies of the case's structure. Each kind registers its study beside its case class
(:func:`register_study`): :mod:`rpvuq.study.launch` (the RPV+shuttle along the launcher),
:mod:`rpvuq.study.beam` (vehicles crossing a beam), :mod:`rpvuq.study.sweep` (a case over a
grid of key values); each is imported when a case of its kind is first run or checked (the
case class names it in ``STUDY``). :func:`model_modes` reports a reference
model's modes against its targets.

The study layer turns case objects into the kernels' objects, calls the kernels, and translates
their errors into case-key words (:mod:`rpvuq.study.keys`); the kernels never import it.
"""

import importlib

from rpvuq.study.registry import (
    STUDIES,
    Study,
    case_modes,
    check_case,
    provenance,
    register_study,
    run_case,
    study_of,
)

#: Submodules and names loaded on first use (a beam case's check need not import the launch
#: study, nor ``rpvuq modes`` the sweeps): name -> (module, attribute or None for the module).
_LAZY = {
    "beam": ("rpvuq.study.beam", None),
    "launch": ("rpvuq.study.launch", None),
    "sweep": ("rpvuq.study.sweep", None),
    "model_modes": ("rpvuq.study.models", "model_modes"),
}


def __getattr__(name: str):
    if name not in _LAZY:
        raise AttributeError(f"module 'rpvuq.study' has no attribute {name!r}")
    module, attribute = _LAZY[name]
    value = importlib.import_module(module)
    return value if attribute is None else getattr(value, attribute)


__all__ = [
    "STUDIES",
    "Study",
    "beam",
    "case_modes",
    "check_case",
    "launch",
    "model_modes",
    "provenance",
    "register_study",
    "run_case",
    "study_of",
    "sweep",
]
