"""The layers import one way: common < solvers < formulations < plants < hardware < pipeline.
Each module's imports are read from its source (ast), so a lazy import inside a function
counts too."""
import ast

import pytest

from conftest import ROOT

ORDER = ("common", "solvers", "formulations", "plants", "hardware", "pipeline")


def _imported_packages(path) -> set[str]:
    tree = ast.parse(path.read_text())
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module.split(".")[0])
    return names & set(ORDER)


@pytest.mark.parametrize("layer", ["common", "solvers", "formulations", "plants", "hardware"])
def test_a_layer_imports_only_the_layers_below_it(layer):
    above = set(ORDER[ORDER.index(layer) + 1:])
    wrong = {str(p.relative_to(ROOT)): sorted(_imported_packages(p) & above)
             for p in (ROOT / layer).rglob("*.py")}
    assert not {k: v for k, v in wrong.items() if v}, wrong


def _module_name(path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _module_level_imports(path, modules: set[str]) -> set[str]:
    """The project modules `path` imports when it is imported (not inside a function)."""
    found = set()

    def visit(body):
        for node in body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
                continue
            if isinstance(node, ast.Import):
                found.update(a.name for a in node.names)
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                found.add(node.module)
                found.update(f"{node.module}.{a.name}" for a in node.names)
            for field in ("body", "orelse", "finalbody", "handlers"):
                visit(getattr(node, field, []) or [])
    visit(ast.parse(path.read_text()).body)
    return found & modules


def import_cycles(paths) -> list[list[str]]:
    """The strongly connected groups of more than one module in the module-level import
    graph of `paths` (Tarjan's algorithm)."""
    modules = {_module_name(p): p for p in paths}
    graph = {m: _module_level_imports(p, set(modules)) - {m} for m, p in modules.items()}
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def connect(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                out.append(sorted(group))
    for v in sorted(graph):
        if v not in index:
            connect(v)
    return out


def test_no_two_modules_import_each_other():
    paths = [p for layer in ORDER for p in (ROOT / layer).rglob("*.py")]
    assert import_cycles(paths) == []


def test_the_cycle_finder_finds_a_cycle(tmp_path, monkeypatch):
    monkeypatch.setattr(__import__(__name__), "ROOT", tmp_path)
    (tmp_path / "solvers").mkdir()
    (tmp_path / "solvers" / "a.py").write_text("from solvers.b import x\n")
    (tmp_path / "solvers" / "b.py").write_text("import solvers.c\n")
    (tmp_path / "solvers" / "c.py").write_text("def f():\n    import solvers.a\n")
    assert import_cycles(list((tmp_path / "solvers").glob("*.py"))) == []
    (tmp_path / "solvers" / "c.py").write_text("from solvers import a\n")
    assert import_cycles(list((tmp_path / "solvers").glob("*.py"))) == [
        ["solvers.a", "solvers.b", "solvers.c"]]
