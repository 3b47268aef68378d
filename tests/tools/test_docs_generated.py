"""The generated pages of docs/ are what tools/docs renders from the committed data
alone: each family's pages byte for byte, and the figures its rendering draws (slow);
a family's rendering does not load its measurement, and no module of tools/ or tests/
edits sys.path."""

import ast
import difflib
import importlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FAMILIES = ("validation", "bergh_tijdeman", "ablation", "periodic", "loop_orbits", "calibration")
# the others' figures are pam's own
DRAWING = ("validation", "bergh_tijdeman", "ablation", "calibration")


def _first_difference(committed: str, rendered: str) -> str:
    diff = difflib.unified_diff(committed.splitlines(), rendered.splitlines(), "committed",
                                "rendered", n=0, lineterm="")
    return "\n".join(line[:200] for line in list(diff)[:8])


@pytest.mark.parametrize("family", FAMILIES)
def test_pages_are_what_the_committed_data_renders(family):
    render = importlib.import_module(f"tools.docs.{family}.render")
    for path, text in render.documents().items():
        committed = path.read_text()
        assert text == committed, (
            f"{path.relative_to(ROOT)} is not what tools.docs.{family} renders from its data "
            f"(edit the templates, then run .venv/bin/python -m tools.docs.{family} "
            f"--render-only):\n{_first_difference(committed, text)}")


@pytest.mark.slow
@pytest.mark.parametrize("family", DRAWING)
def test_figures_are_what_the_committed_data_draws(family, tmp_path):
    render = importlib.import_module(f"tools.docs.{family}.render")
    render.draw(into=tmp_path)
    drawn = sorted(tmp_path.glob("*.png"))
    assert drawn
    for path in drawn:
        committed = render.OUT / path.name
        assert path.read_bytes() == committed.read_bytes(), f"{committed} is not what it draws"


def _tools_imports(module: str) -> set[str]:
    """The modules of tools/ that `module` (dotted) imports, directly."""
    path = ROOT.joinpath(*module.split(".")).with_suffix(".py")
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("tools"):
            found |= {f"{node.module}.{a.name}" if ROOT.joinpath(
                *node.module.split("."), f"{a.name}.py").exists() else node.module
                for a in node.names}
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("tools")}
    return {name for name in found if ROOT.joinpath(*name.split(".")).with_suffix(".py").exists()}


@pytest.mark.parametrize("family", FAMILIES)
def test_rendering_needs_no_measurement(family):
    """Everything tools.docs.<family>.render imports, however indirectly, within tools/."""
    seen, todo = set(), [f"tools.docs.{family}.render"]
    while todo:
        module = todo.pop()
        if module not in seen:
            seen.add(module)
            todo += sorted(_tools_imports(module))
    assert f"tools.docs.{family}.measure" not in seen
    assert f"tools.docs.{family}.__main__" not in seen


def test_no_module_edits_the_import_path():
    edits = [path.relative_to(ROOT) for folder in ("tools", "tests")
             for path in sorted((ROOT / folder).rglob("*.py"))
             if "sys.path.insert" in path.read_text() and path != Path(__file__).resolve()]
    assert not edits
