"""The package's imports run one way, down (the layering of the design of record).

Every ``import`` and ``from ... import`` in ``rpvuq`` (at module level or inside a function: a lazy
import is still a dependency) is read with :mod:`ast`, without importing anything. The module
graph must have no circle, and no layer may import a layer above it:

    cli -> report, uq, study, config, io -> kernels -> ground

with the kernels ``fe``, ``dynamics``, ``spectral``, ``excitation``, ``models``, ``vsi`` and the
ground ``errors``, ``checks``, ``constants``, ``paths``, ``lazy``.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "rpvuq"
KERNELS = ("fe", "dynamics", "spectral", "excitation", "models", "vsi")
#: The rooms each room may not import (beside itself: a room may import its own modules).
FORBIDDEN = {
    **{kernel: ("config", "study", "uq", "report", "io", "cli") for kernel in KERNELS},
    "ground": ("config", "study", "uq", "report", "io", "cli", *KERNELS),
    "io": ("config", "study", "uq", "report", "cli"),
    "config": ("study", "uq", "report", "io", "cli"),
    "study": ("uq", "report", "cli"),
    "uq": ("report", "cli"),
    "report": ("cli",),
}
GROUND = ("errors", "checks", "constants", "paths", "lazy")


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def imports_of(name: str) -> set[str]:
    """The rpvuq modules ``name`` imports (a name imported from a package that is one of its
    submodules counts as that submodule)."""
    path = MODULES[name]
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1])
                base = f"{base}.{node.module}" if node.module else base
            targets = [
                f"{base}.{alias.name}" if f"{base}.{alias.name}" in MODULES else base
                for alias in node.names
            ]
        else:
            continue
        out.update(t for t in targets if t in MODULES and t != name)
    return out


GRAPH = {name: imports_of(name) for name in MODULES}


def room(name: str) -> str:
    parts = name.split(".")
    if len(parts) == 1:
        return "package"
    return "ground" if parts[1] in GROUND else parts[1]


def test_the_graph_reads_the_package():
    assert "rpvuq.study.launch" in GRAPH and "rpvuq.config" in GRAPH["rpvuq.study.launch"]
    assert "rpvuq.constants" in GRAPH["rpvuq.models.body"]


def test_no_import_circles():
    """Depth-first search for a back edge; the message names the circle."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node):
        state[node] = 1
        stack.append(node)
        for nxt in sorted(GRAPH[node]):
            if state.get(nxt) == 1:
                circle = [*stack[stack.index(nxt) :], nxt]
                pytest.fail("import circle: " + " -> ".join(circle))
            if nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = 2

    for node in sorted(GRAPH):
        if node not in state:
            visit(node)


@pytest.mark.parametrize("source", sorted(FORBIDDEN))
def test_no_layer_imports_a_layer_above_it(source):
    bad = [
        f"{name} -> {target}"
        for name in GRAPH
        if room(name) == source
        for target in GRAPH[name]
        if room(target) in FORBIDDEN[source]
    ]
    assert not bad, "imports that run back up:\n" + "\n".join(bad)
