"""The package's layering (issue 19 item 3): data flows down, imports sit at module top.

``LAYERS`` is the map of the package, lowest first. A module may import modules of its own
layer or of a lower one, never of a higher one: the data structures know nothing of the
solvers, the solvers nothing of the studies, the studies nothing of the report or the
command line. The rule holds for every import, also one inside a function.

An import of mgc inside a function is allowed where a measured cost or a cycle says so, and
the reason is written next to it: a comment on the import's line or above its group. The
command line's modules (``mgc.cli``) defer their work by design: ``mgc --help`` builds every
sub-command's parser, and stays free of numpy and the solvers
(``tests/cli/test_help.py`` checks what it imports).
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

import networkx as nx
import pytest

ROOT = Path(__file__).resolve().parents[1] / "mgc"

#: The layers, lowest first; a name covers the module and everything under it.
LAYERS: list[tuple[str, list[str]]] = [
    ("base", ["mgc.errors", "mgc.tolerances", "mgc._csr", "mgc._lazy", "mgc._moved",
              "mgc.params", "mgc.budget", "mgc.validation", "mgc.recipes", "mgc.library"]),
    ("files", ["mgc.files", "mgc.plotting", "mgc._process"]),
    ("instance", ["mgc.instance"]),
    ("data", ["mgc.objective", "mgc.io", "mgc.result", "mgc.network"]),
    ("solvers", ["mgc.solvers"]),
    ("facade", ["mgc"]),
    ("checks and models", ["mgc.verify", "mgc.motion", "mgc.sensing"]),
    ("scenes", ["mgc.scenes"]),
    ("instances", ["mgc.generators", "mgc.importing"]),
    ("studies", ["mgc.theory", "mgc.search", "mgc.studies", "mgc.testing"]),
    ("simulation", ["mgc.sim"]),
    ("report", ["mgc.report"]),
    ("command line", ["mgc.cli", "mgc.__main__"]),
]
LEVEL = {name: i for i, (_, names) in enumerate(LAYERS) for name in names}
#: Packages whose modules defer their imports by design (see the module docstring).
DEFERRING = ("mgc.cli",)


def _module(path: Path) -> str:
    parts = ["mgc", *path.relative_to(ROOT).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module(p): p for p in sorted(ROOT.rglob("*.py"))}


def unit(module: str) -> str | None:
    """The entry of ``LAYERS`` that covers ``module``."""
    parts = module.split(".")
    for n in range(len(parts), 0, -1):
        if ".".join(parts[:n]) in LEVEL:
            return ".".join(parts[:n])
    return None


def targets(module: str, node: ast.Import | ast.ImportFrom) -> list[str]:
    """The mgc modules an import statement in ``module`` loads (``from pkg import sub`` is
    the submodule ``pkg.sub``)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names if a.name.split(".")[0] == "mgc"]
    if node.level:
        base = module.split(".")
        if MODULES[module].name != "__init__.py":
            base = base[:-1]
        base = base[:len(base) - node.level + 1]
        name = ".".join(base + ([node.module] if node.module else []))
    else:
        name = node.module or ""
    if name.split(".")[0] != "mgc":
        return []
    subs = [f"{name}.{a.name}" for a in node.names if f"{name}.{a.name}" in MODULES]
    return subs if len(subs) == len(node.names) else [name, *subs]


@functools.cache
def imports(module: str) -> list[tuple[ast.Import | ast.ImportFrom, bool]]:
    """Every import statement of ``module`` and whether it runs at import time (module top,
    or in a top-level ``if`` / ``try``; ``if TYPE_CHECKING:`` blocks are left out). Parsed
    once a test process: three tests walk every module's imports."""
    tree = ast.parse(MODULES[module].read_text())
    top: set[int] = set()
    checking: set[int] = set()
    for stmt in tree.body:
        inner = {id(n) for n in ast.walk(stmt)}
        if isinstance(stmt, ast.If) and "TYPE_CHECKING" in ast.unparse(stmt.test):
            checking |= inner
        elif isinstance(stmt, (ast.Import, ast.ImportFrom, ast.If, ast.Try)):
            top |= inner
    return [(n, id(n) in top) for n in ast.walk(tree)
            if isinstance(n, (ast.Import, ast.ImportFrom)) and id(n) not in checking]


def test_every_module_has_a_layer():
    assert [m for m in MODULES if unit(m) is None] == []
    assert [name for name in LEVEL if name not in MODULES] == []


def test_imports_point_down():
    """No module imports a module of a higher layer (at its top or inside a function)."""
    upward = []
    for module in MODULES:
        for node, _ in imports(module):
            for target in targets(module, node):
                if LEVEL[unit(target)] > LEVEL[unit(module)]:
                    upward.append(f"{module}:{node.lineno} imports {target} "
                                  f"({LAYERS[LEVEL[unit(target)]][0]} above "
                                  f"{LAYERS[LEVEL[unit(module)]][0]})")
    assert upward == []


def test_no_import_cycle_at_import_time():
    graph = nx.DiGraph()
    for module in MODULES:
        for node, at_top in imports(module):
            if at_top:
                graph.add_edges_from((module, t) for t in targets(module, node)
                                     if t != module and t in MODULES)
    assert list(nx.simple_cycles(graph)) == []


def test_a_deferred_import_says_why():
    """Outside the command line, an mgc import inside a function carries its reason."""
    silent = []
    for module, path in MODULES.items():
        if module.startswith(DEFERRING):
            continue
        lines = path.read_text().splitlines()
        for node, at_top in imports(module):
            if at_top or not targets(module, node):
                continue
            row = node.lineno - 2  # the line above (a group of imports shares one comment)
            while row >= 0 and lines[row].strip().startswith(("from ", "import ")):
                row -= 1
            if "#" not in lines[node.lineno - 1] and not lines[row].strip().startswith("#"):
                silent.append(f"{module}:{node.lineno}: {ast.unparse(node)}")
    assert silent == []


@pytest.mark.parametrize("module, target, upward", [("mgc.instance", "mgc.cli.solve", True),
                                                    ("mgc.cli.solve", "mgc.instance", False),
                                                    ("mgc.sim.robots", "mgc.sim.world", False)])
def test_the_layer_rule_itself(module, target, upward):
    assert (LEVEL[unit(target)] > LEVEL[unit(module)]) is upward
