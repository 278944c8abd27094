"""The package's import structure (issue 11): no import cycles, and lower layers never import upper ones.

Every ``import`` / ``from ... import`` statement of every module under ``src/trackdamage`` is read with :mod:`ast`,
at module level and inside functions alike (a function-level import is a dependency too, only a later one). An edge
``A -> B`` means module A imports module B. Package ``__init__`` files are treated as Python runs them:

* ``from pkg import name`` is an edge to ``pkg.name`` when that is a module, and to ``pkg`` itself (whose
  ``__init__`` runs first) unless ``pkg`` is a package containing the importer (already being initialised, so a
  submodule importing its own package's re-exports is no cycle);
* ``import a.b.c`` is an edge to ``a.b.c`` and to those of its parent packages that do not contain the importer.

To place a new module in the layers, add its top-level name to one tuple below (one line).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import trackdamage

SRC = Path(trackdamage.__file__).resolve().parent

#: subpackages/modules below the engine's driver: they never import the layers of UPPER
LOWER = ("contact", "profiles", "excitation", "defects", "damage", "track", "vehicle", "solver")
#: what drives or consumes runs
UPPER = ("simulation", "campaign", "analysis", "cli", "paper", "surrogate", "plots")
#: the run driver never imports what is built on top of runs
ABOVE_SIMULATION = ("campaign", "analysis", "cli")

#: import edges (importer, imported) left out of the checks, each with the issue that removes it. Empty: every
#: cycle and upward import of the current code has been removed.
ALLOWED: dict[tuple[str, str], str] = {}


def module_files(root: Path, package: str) -> dict[str, tuple[Path, bool]]:
    """Dotted module name -> (file, is a package ``__init__``) for every ``.py`` file under ``root``."""
    out = {}
    for f in sorted(root.rglob("*.py")):
        parts = list(f.relative_to(root).with_suffix("").parts)
        is_pkg = parts[-1] == "__init__"
        if is_pkg:
            parts = parts[:-1]
        out[".".join([package, *parts])] = (f, is_pkg)
    return out


def _ancestors(mod: str, is_pkg: bool) -> set[str]:
    """Packages that contain ``mod`` (and ``mod`` itself if it is a package)."""
    parts = mod.split(".")
    n = len(parts) if is_pkg else len(parts) - 1
    return {".".join(parts[:k]) for k in range(1, n + 1)}


def import_graph(root: Path, package: str) -> dict[str, dict[str, int]]:
    """``{importer: {imported: line}}`` between modules of ``package`` (rules in the module docstring)."""
    mods = module_files(root, package)
    graph: dict[str, dict[str, int]] = {}
    for mod, (f, is_pkg) in mods.items():
        inside = _ancestors(mod, is_pkg)
        edges: dict[str, int] = {}

        def add(target: str, line: int) -> None:
            if target in mods and target != mod and target not in inside:
                edges.setdefault(target, line)

        def add_with_parents(target: str, line: int) -> None:
            parts = target.split(".")
            for k in range(1, len(parts) + 1):
                add(".".join(parts[:k]), line)

        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"), str(f))):
            if isinstance(node, ast.Import):
                for a in node.names:
                    add_with_parents(a.name, node.lineno)
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base_parts = mod.split(".") if is_pkg else mod.split(".")[:-1]
                    base_parts = base_parts[: len(base_parts) - (node.level - 1)]
                    base = ".".join(base_parts + ([node.module] if node.module else []))
                else:
                    base = node.module or ""
                add_with_parents(base, node.lineno)
                for a in node.names:
                    add(f"{base}.{a.name}", node.lineno)
        graph[mod] = edges
    return graph


def find_cycle(graph: dict[str, dict[str, int]]) -> list[str] | None:
    """One import cycle ``[a, b, ..., a]`` of ``graph``, or None (iterative depth-first search)."""
    WHITE, GREY, BLACK = 0, 1, 2
    colour = dict.fromkeys(graph, WHITE)
    for start in sorted(graph):
        if colour[start] != WHITE:
            continue
        path = [start]
        stack = [iter(sorted(graph[start]))]
        colour[start] = GREY
        while stack:
            nxt = next(stack[-1], None)
            if nxt is None:
                colour[path.pop()] = BLACK
                stack.pop()
                continue
            if colour.get(nxt, BLACK) == GREY:
                return path[path.index(nxt):] + [nxt]
            if colour.get(nxt) == WHITE:
                colour[nxt] = GREY
                path.append(nxt)
                stack.append(iter(sorted(graph[nxt])))
    return None


def _layer(mod: str) -> str:
    parts = mod.split(".")
    return parts[1] if len(parts) > 1 else ""


@pytest.fixture(scope="module")
def graph():
    g = import_graph(SRC, "trackdamage")
    return {m: {t: ln for t, ln in e.items() if (m, t) not in ALLOWED} for m, e in g.items()}


def test_the_scan_sees_the_package(graph):
    """The scan finds the known modules and both module-level and function-level imports."""
    assert "trackdamage.simulation" in graph and "trackdamage.vehicle.bobo" in graph
    assert "trackdamage.solver.system" in graph["trackdamage.vehicle.bobo"]  # module level
    assert "trackdamage.analysis.modal" in graph["trackdamage.cli.cmd_modes"]  # inside a function


def test_no_import_cycles(graph):
    cycle = find_cycle(graph)
    assert cycle is None, "import cycle: " + " -> ".join(
        f"{a} (line {graph[a][b]})" for a, b in zip(cycle, cycle[1:])) + f" -> {cycle[-1]}"


@pytest.mark.parametrize("lower, forbidden", [*((lo, UPPER) for lo in LOWER), ("simulation", ABOVE_SIMULATION)])
def test_lower_layers_never_import_upper_ones(graph, lower, forbidden):
    bad = [f"{m} imports {t} (line {ln})" for m, edges in graph.items() if _layer(m) == lower
           for t, ln in edges.items() if _layer(t) in forbidden]
    assert not bad, "; ".join(bad)


def test_the_checks_catch_a_cycle_and_an_upward_import(tmp_path):
    """The scanner and the cycle search on a small package with a function-level cycle through an ``__init__``."""
    pkg = tmp_path / "pk"
    (pkg / "solver").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "solver" / "__init__.py").write_text("from .core import run\n")
    (pkg / "solver" / "core.py").write_text("from . import helpers\n\ndef run():\n    from ..simulation import X\n")
    (pkg / "solver" / "helpers.py").write_text("from ..solver import core  # via the package\n")
    (pkg / "simulation.py").write_text("import pk.solver.core\nX = 1\n")
    g = import_graph(pkg, "pk")
    assert g["pk.solver.core"] == {"pk.solver.helpers": 1, "pk.simulation": 4}
    assert g["pk.solver.helpers"] == {"pk.solver.core": 1}  # its own package pk.solver is no edge
    assert set(g["pk.simulation"]) == {"pk.solver", "pk.solver.core"}
    cycle = find_cycle(g)
    assert cycle is not None and cycle[0] == cycle[-1] and len(cycle) >= 3
    assert find_cycle({"a": {"b": 1}, "b": {"c": 1}, "c": {}}) is None


def test_shared_constants_are_the_engines():
    """:mod:`trackdamage.constants` (what the checks use) holds the engine's own values."""
    from trackdamage import constants, simulation

    assert constants.GRAVITY == simulation.GRAVITY
    assert constants.FLANGE_BACK_SPACING == simulation.FLANGE_BACK_SPACING
