"""Lazy package exports (:mod:`rpvuq.lazy`) and what a command imports.

The kernel packages load their public names on first use; every name a package lists must
resolve to the object of the submodule that holds it. ``rpvuq check`` must not import the
libraries only a run needs: xarray and pandas, scipy.signal, numba, scipy.interpolate (the
rails' splines) and scipy.optimize (with scipy.special and scipy.spatial). Checked in a fresh
interpreter, by module names, not by time (the times are the start-up benchmark's,
``experiments/benchmarks/startup.py``).
"""

import importlib
import pkgutil
import subprocess
import sys
import types
from pathlib import Path

import pytest

from rpvuq.lazy import lazy_exports

ROOT = Path(__file__).resolve().parents[1]
LAZY_PACKAGES = ("rpvuq.excitation", "rpvuq.spectral", "rpvuq.vsi", "rpvuq.fe")


@pytest.mark.parametrize("package", LAZY_PACKAGES)
def test_every_listed_name_resolves_to_its_submodule_object(package):
    module = importlib.import_module(package)
    for submodule, names in module._EXPORTS.items():
        source = importlib.import_module(f"{package}.{submodule}")
        for name in names:
            assert getattr(module, name) is getattr(source, name), f"{package}.{name}"
    lazy = [n for ns in module._EXPORTS.values() for n in ns]
    assert set(lazy) <= set(module.__all__) <= set(dir(module))
    # a lazy name equal to a submodule's would give way to the submodule once it is imported
    submodules = {info.name for info in pkgutil.iter_modules(module.__path__)}
    assert not set(lazy) & submodules
    for name in set(module.__all__) & submodules:  # those are imported eagerly, as the object
        assert not isinstance(getattr(module, name), types.ModuleType), f"{package}.{name}"


def test_a_name_listed_twice_is_refused():
    with pytest.raises(ValueError, match="'x' listed for a and b"):
        lazy_exports("pkg", {"a": ("x",), "b": ("x", "y")})


def test_an_unknown_name_is_an_attribute_error_naming_it():
    import rpvuq.fe

    with pytest.raises(AttributeError, match=r"'rpvuq\.fe' has no attribute 'no_such_thing'"):
        rpvuq.fe.no_such_thing  # noqa: B018
    assert not hasattr(rpvuq.fe, "no_such_thing")


def test_a_submodule_is_imported_when_first_named():
    """As when the package imported every submodule: ``rpvuq.spectral.inverse`` after a bare
    ``import rpvuq.spectral`` (checked in a fresh interpreter)."""
    loaded = _modules_after(
        "import rpvuq.spectral\n"
        "assert 'rpvuq.spectral.inverse' not in sys.modules\n"
        "assert rpvuq.spectral.inverse.inverse_input_psd is rpvuq.spectral.inverse_input_psd\n"
    )
    assert "rpvuq.spectral.inverse" in loaded


def test_a_resolved_name_is_kept_on_the_package():
    sys.modules.pop("_lazy_probe", None)
    probe = types.ModuleType("_lazy_probe")
    probe.__getattr__, probe.__dir__, probe.__all__ = lazy_exports("rpvuq.checks_probe_parent", {})
    assert probe.__all__ == []
    import rpvuq.excitation as exc

    value = exc.ThrustProfile
    assert vars(exc)["ThrustProfile"] is value  # the second look-up is a plain attribute


def _modules_after(code: str) -> set[str]:
    script = f"import sys\n{code}\nprint('\\n'.join(sorted(sys.modules)))"
    out = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT, check=True
    )
    return set(out.stdout.split())


RUN_ONLY = ("xarray", "pandas", "scipy.signal", "numba", "scipy.interpolate", "scipy.optimize")


def test_check_of_a_beam_case_imports_no_run_library():
    loaded = _modules_after(
        "from rpvuq.cli import main\n"
        "try:\n    main(['check', 'experiments/beam/simply_supported_moving_force.toml'])\n"
        "except SystemExit as e:\n    assert not e.code\n"
    )
    assert "rpvuq.study.beam" in loaded  # the check did run
    assert not loaded & set(RUN_ONLY)


def test_check_of_a_launch_case_imports_no_run_library():
    loaded = _modules_after(
        "from rpvuq.cli import main\n"
        "try:\n    main(['check', 'experiments/launch/reference.toml'])\n"
        "except SystemExit as e:\n    assert not e.code\n"
    )
    assert "rpvuq.vsi.launch_coupling.problem" in loaded  # the check built the VSI problem
    # the measured rails are read and checked, not fitted (no scipy.interpolate); the thrust
    # scale is found without scipy.optimize
    assert not loaded & set(RUN_ONLY)


def test_an_error_inside_a_submodule_import_is_not_read_as_a_missing_name(tmp_path, monkeypatch):
    """An AttributeError raised while a lazily named submodule is imported surfaces as an
    ImportError chained to it (not as "cannot import name", which would hide its traceback)."""
    package = tmp_path / "lazyprobe"
    package.mkdir()
    (package / "__init__.py").write_text(
        "from rpvuq.lazy import lazy_exports\n"
        "__getattr__, __dir__, __all__ = lazy_exports(__name__, {'broken': ('Thing',)})\n"
    )
    (package / "broken.py").write_text("import math\nThing = math.no_such_function\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    import lazyprobe

    with pytest.raises(
        ImportError, match=r"importing lazyprobe\.broken for 'Thing' failed"
    ) as info:
        lazyprobe.Thing  # noqa: B018
    assert isinstance(info.value.__cause__, AttributeError)


def _cube(x):
    return x * x * x


def test_compiled_kernels_are_built_once_and_compute_as_the_python_function():
    """``compiled`` returns the same numba dispatchers on every call (built once per set of
    functions), and they give the Python function's value (exact for this integer cube)."""
    from rpvuq.lazy import compiled

    first = compiled(_cube)
    assert compiled(_cube) is first
    assert first[0](7) == _cube(7) == 343
