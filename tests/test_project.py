"""Habits that keep the code in shape: no import cycles, small modules, CI runs the README test."""

from __future__ import annotations

import ast
import importlib
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "igpath"
MAX_LINES = 500

# No known cycles left (io.results <-> io.mission went with the format registry, issue 9 part 5);
# the test holds the line for good.
KNOWN_CYCLES: set[frozenset[str]] = set()


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def _module_level_imports(path: Path, name: str) -> set[str]:
    """Modules of the package that ``path`` imports when it is imported (TYPE_CHECKING too).

    Imports inside functions run later and are the way to break a cycle, so they are not
    counted; ``if TYPE_CHECKING:`` blocks are, like every other module-level statement.
    """
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()

    def visit(nodes: list[ast.stmt]) -> None:
        for node in nodes:
            if isinstance(node, ast.Import):
                found.update(a.name for a in node.names if a.name.startswith("igpath"))
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")
                    base = base[: len(base) - (node.level - 1)]
                    target = ".".join(base + ([node.module] if node.module else []))
                else:
                    target = node.module or ""
                if not target.startswith("igpath"):
                    continue
                for alias in node.names:  # "from . import igp" imports a submodule
                    sub = f"{target}.{alias.name}"
                    found.add(sub if sub in MODULES else target)
            elif isinstance(node, ast.If | ast.Try | ast.With):
                for block in ("body", "orelse", "finalbody", "handlers"):
                    children = getattr(node, block, [])
                    for child in children:
                        visit(child.body if isinstance(child, ast.ExceptHandler) else [child])

    visit(tree.body)
    found.discard(name)
    return {m for m in found if m in MODULES}


def _cycles(graph: dict[str, set[str]]) -> list[set[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[set[str]] = []

    def strong(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph[v]:
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = set()
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(component)

    for v in graph:
        if v not in index:
            strong(v)
    return out


GRAPH = {name: _module_level_imports(path, name) for name, path in MODULES.items()}


def test_the_import_graph_is_read_from_the_source():
    # A sanity check of the reader itself, on edges that must be there.
    assert "igpath.planning.base" in GRAPH["igpath.environment"]
    assert "igpath.workspace" in GRAPH["igpath.planning.base"]  # a TYPE_CHECKING import
    assert "igpath.planning.igp" in GRAPH["igpath.planning.builtin"]  # from . import igp
    assert "igpath.planning.builtin" not in GRAPH["igpath.planning.registry"]  # lazy, in a def
    assert _cycles({"a": {"b"}, "b": {"a"}, "c": {"a"}}) == [{"a", "b"}]


def test_no_import_cycles_at_module_level():
    cycles = [c for c in _cycles(GRAPH) if frozenset(c) not in KNOWN_CYCLES]
    assert not cycles, f"import cycles (TYPE_CHECKING imports count): {cycles}"


@pytest.mark.parametrize("name", sorted(set(MODULES) - {"igpath.__main__"}))  # runs the CLI
def test_every_module_imports_on_its_own(name):
    importlib.import_module(name)


@pytest.mark.parametrize("name", sorted(MODULES))
def test_no_module_is_over_the_size_limit(name):
    lines = MODULES[name].read_text(encoding="utf-8").count("\n")
    assert lines <= MAX_LINES, f"{name} has {lines} lines; split it (limit ~{MAX_LINES})"


def test_ci_runs_the_readmes_test_command():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    match = re.search(r"\. \.venv/bin/activate && (python -m pip install -e '\.\[test\]'.*)",
                      readme)
    assert match, "the README's test command is missing"
    last = (ROOT / ".ci" / "run").read_text(encoding="utf-8").strip().splitlines()[-1]
    assert last == match.group(1)
    assert "ruff check ." in last


def test_ruff_is_configured_with_the_complexity_check():
    import tomllib

    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    lint = config["tool"]["ruff"]["lint"]
    assert "C90" in lint["select"] and lint["mccabe"]["max-complexity"] == 15
    assert any(dep.startswith("ruff") for dep in config["project"]["optional-dependencies"]["test"])
