"""Packages whose public names are imported from their submodules on first use (PEP 562).

A package's ``__init__`` lists which submodule holds each public name; importing the package
then costs nothing, and ``rpvuq.excitation.ThrustProfile`` (or ``from rpvuq.excitation import
ThrustProfile``) imports ``rpvuq.excitation.thrust`` when it is first asked for, and a
submodule (``rpvuq.excitation.engine``) is imported when it is first named. What one
command needs is what it imports: ``rpvuq check`` of a case does not pay for the solvers and
spectral libraries it never calls.
"""

import functools
import importlib

__all__ = ["compiled", "lazy_exports"]


def lazy_exports(package: str, exports: dict[str, tuple[str, ...]]):
    """``(__getattr__, __dir__, __all__)`` for the package ``package`` whose public names live
    in its submodules: ``exports`` maps a submodule's name (relative to ``package``) to the
    names it provides. A name listed twice is a :class:`ValueError` (at import of the package:
    a programming error, not user input)."""
    owner = {}
    for module, names in exports.items():
        for name in names:
            if name in owner:
                raise ValueError(f"{package}: {name!r} listed for {owner[name]} and {module}")
            owner[name] = module
    public = list(owner)

    def __getattr__(name: str):
        if name not in owner:
            # a submodule not imported yet (``rpvuq.fe.modal`` after ``import rpvuq.fe``), as
            # when the package imported all of them; anything else is not there
            try:
                return importlib.import_module(f"{package}.{name}")
            except ModuleNotFoundError as exc:
                if exc.name != f"{package}.{name}":
                    raise
                raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        try:
            module = importlib.import_module(f"{package}.{owner[name]}")
        except AttributeError as exc:
            # an AttributeError raised inside the submodule's import would otherwise read as
            # "no such name" here, hiding its traceback
            raise ImportError(f"importing {package}.{owner[name]} for {name!r} failed") from exc
        value = getattr(module, name)
        setattr(importlib.import_module(package), name, value)
        return value

    def __dir__():
        return sorted(set(vars(importlib.import_module(package))) | set(public))

    return __getattr__, __dir__, public


@functools.cache
def compiled(*functions):
    """The numba-compiled (``njit(cache=True)``) versions of ``functions``, compiled on the first
    call for them and kept (numba imported here: a module with compiled kernels does not pay
    for numba until one is used); None where numba cannot be imported (a pure-numpy path then
    serves)."""
    try:
        from numba import njit
    except ImportError:  # pragma: no cover - numba is a dependency
        return None
    return tuple(njit(cache=True)(f) for f in functions)
