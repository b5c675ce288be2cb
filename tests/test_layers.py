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


@pytest.mark.parametrize("layer", ["common", "solvers", "formulations", "plants"])
def test_a_layer_imports_only_the_layers_below_it(layer):
    above = set(ORDER[ORDER.index(layer) + 1:])
    wrong = {str(p.relative_to(ROOT)): sorted(_imported_packages(p) & above)
             for p in (ROOT / layer).rglob("*.py")}
    assert not {k: v for k, v in wrong.items() if v}, wrong
