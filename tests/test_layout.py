"""The package's layout: no import cycle between sphbc's modules (imports inside functions
count too: a lazy import that closes a cycle is still a cycle in the design), no module
over 500 lines without a reason written at its top, and the flat layout's module paths
(sphbc/_moved.py) load the moved modules themselves."""
import ast
import importlib
from pathlib import Path

import pytest

from sphbc import _moved

PACKAGE = Path(__file__).resolve().parents[1] / "sphbc"
MAX_LINES = 500


def module_name(path):
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES = {module_name(p): p for p in PACKAGE.rglob("*.py")}


def _resolve(name):
    """The module file an imported dotted name stands for (the old paths through MOVED)."""
    name = _moved.MOVED.get(name, name)
    return name if name in MODULES else None


def imports_of(name):
    """The sphbc modules that module ``name`` imports, anywhere in its body."""
    path = MODULES[name]
    is_package = path.name == "__init__.py"
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if _resolve(alias.name):
                    found.add(_resolve(alias.name))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".")
                base = base[:len(base) - node.level + (1 if is_package else 0)]
                origin = ".".join(base + ([node.module] if node.module else []))
            else:
                origin = node.module or ""
            if not origin.startswith("sphbc"):
                continue
            for alias in node.names:
                target = _resolve(f"{origin}.{alias.name}") or _resolve(origin)
                if target:
                    found.add(target)
    found.discard(name)
    return found


def cycles(graph):
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    return out


def test_no_import_cycle():
    # a package's __init__ that re-exports its submodules is where importers of the
    # package land; the submodules importing each other directly do not go through it
    graph = {m: imports_of(m) for m in MODULES}
    assert cycles(graph) == []


def test_the_cycle_finder_finds_one():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


@pytest.mark.parametrize("name", sorted(MODULES))
def test_no_module_over_500_lines_without_a_reason(name):
    text = MODULES[name].read_text()
    doc = ast.get_docstring(ast.parse(text)) or ""
    lines = len(text.splitlines())
    assert lines <= MAX_LINES or "over 500 lines" in doc, (
        f"{name}: {lines} lines; split it, or say at its top why it is over 500 lines")


@pytest.mark.parametrize("old", sorted(_moved.MOVED))
def test_the_old_module_paths_are_the_moved_modules(old):
    assert importlib.import_module(old) is importlib.import_module(_moved.MOVED[old])
