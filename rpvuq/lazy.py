"""Packages whose public names are imported from their submodules on first use (PEP 562).

A package's ``__init__`` lists which submodule holds each public name; importing the package
then costs nothing, and ``rpvuq.excitation.ThrustProfile`` (or ``from rpvuq.excitation import
ThrustProfile``) imports ``rpvuq.excitation.thrust`` when it is first asked for. What one
command needs is what it imports: ``rpvuq check`` of a case does not pay for the solvers and
spectral libraries it never calls.
"""

import importlib

__all__ = ["lazy_exports"]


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
        try:
            module = owner[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        value = getattr(importlib.import_module(f"{package}.{module}"), name)
        setattr(importlib.import_module(package), name, value)
        return value

    def __dir__():
        return sorted(set(vars(importlib.import_module(package))) | set(public))

    return __getattr__, __dir__, public
