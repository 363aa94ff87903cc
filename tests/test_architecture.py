"""The package's shape (issue 10): no import circle, layers kept, small modules.

The layers contract itself is ``[tool.importlinter]`` in ``pyproject.toml``, run by
``.ci/run`` (``lint-imports``); these tests check what a contract cannot say.
"""

from __future__ import annotations

from pathlib import Path

import grimp
import pytest

import gsscli

PACKAGE = Path(gsscli.__file__).parent
MAX_LINES = 400


@pytest.fixture(scope="module")
def graph() -> grimp.ImportGraph:
    return grimp.build_graph("gsscli", include_external_packages=True)


def _cycle(graph: grimp.ImportGraph, root: str = "gsscli") -> list[str] | None:
    """One import circle between gsscli modules (every import, also inside functions)."""
    modules = sorted(m for m in graph.modules if m.split(".")[0] == root)
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> list[str] | None:
        state[m] = 1
        stack.append(m)
        for n in sorted(graph.find_modules_directly_imported_by(m)):
            if n.split(".")[0] != root:
                continue
            if state.get(n) == 1:
                return [*stack[stack.index(n):], n]
            if n not in state and (found := visit(n)):
                return found
        stack.pop()
        state[m] = 2
        return None

    for m in modules:
        if m not in state and (found := visit(m)):
            return found
    return None


def test_no_import_circle(graph: grimp.ImportGraph) -> None:
    assert _cycle(graph) is None, " -> ".join(_cycle(graph) or [])


def test_cycle_finder_finds_a_planted_circle() -> None:
    g = grimp.ImportGraph()
    for m in ("p", "p.a", "p.b", "p.c"):
        g.add_module(m)
    g.add_import(importer="p.a", imported="p.b")
    g.add_import(importer="p.b", imported="p.c")
    g.add_import(importer="p.c", imported="p.a")
    assert _cycle(g, root="p") == ["p.a", "p.b", "p.c", "p.a"]


def test_package_root_holds_a_few_modules() -> None:
    root = sorted(p.name for p in PACKAGE.glob("*.py"))
    assert root == ["__init__.py", "__main__.py", "errors.py", "plotting.py"]


@pytest.mark.parametrize("path", sorted(PACKAGE.rglob("*.py")),
                         ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_module_over_400_lines(path: Path) -> None:
    n = len(path.read_text(encoding="utf-8").splitlines())
    assert n <= MAX_LINES, f"{path.relative_to(PACKAGE)}: {n} lines"


def test_scorer_loads_neither_rich_nor_matplotlib_nor_typer(graph: grimp.ImportGraph) -> None:
    for external in ("rich", "matplotlib", "typer"):
        for core in ("gsscli.model.scoring", "gsscli.model.decision"):
            assert not graph.chain_exists(importer=core, imported=external), (core, external)
