"""The package map of pam/__init__.py, as the imports have it: every module of every
subpackage imports its own subpackage freely and, of the others, only those its
subpackage's docstring says it may import (all before it in the map), through their
public interface; the project's tooling (tools/) and the benchmark (bench/) use the public
interfaces too, and bench/ is one package without circles."""

import ast
import graphlib
import importlib
import re
from pathlib import Path

import pam

ROOT = Path(pam.__file__).parent
REPO = ROOT.parents[1]
# lowest first, as pam/__init__.py lists them
PACKAGES = ["criteria", "orbits", "model", "engine", "regime", "acoustics", "studies", "loop",
            "calibration", "cli"]
CONSUMERS = ("tools", "bench")  # above cli: every interface is theirs to use


def _public(package: str) -> set[str]:
    return set(importlib.import_module(f"pam.{package}").__all__)


def may_import(package: str) -> set[str]:
    """The subpackages `package` may import, as its docstring's "May import ..." says."""
    doc = " ".join(importlib.import_module(f"pam.{package}").__doc__.split())
    said = re.search(r"May import (.+?)(?:[.;:] |\.$)", doc)
    assert said, f"pam.{package}'s docstring does not say what it may import"
    before = set(PACKAGES[:PACKAGES.index(package)])
    if said.group(1).startswith("every other"):
        return before
    named = set(re.findall(r"pam\.(\w+)", said.group(1)))
    assert said.group(1).startswith("no other") or named, said.group(1)
    assert named <= before, f"pam.{package} may import {named - before}, not before it"
    return named


def violations(path: Path, own: str | None, allowed: set[str]) -> list[str]:
    """What in `path` (of subpackage `own`, which may import `allowed`) breaks the map:
    an import of another subpackage not allowed, of one of its modules, or of a name
    outside its `__all__`, and the same through attributes (pam.X.name, and X.name after
    `from pam import X`)."""
    tree = ast.parse(path.read_text())
    where = path.relative_to(REPO)
    found: list[str] = []
    aliases: dict[str, str] = {}  # local name -> subpackage it stands for

    def reach(package: str, text: str) -> bool:
        if package == own:
            return False
        if package not in PACKAGES:
            found.append(f"{where}: {text}: pam.{package} is not a subpackage of the map")
        elif package not in allowed:
            found.append(f"{where}: {text}: pam.{own} may not import pam.{package}")
        else:
            return True
        return False

    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] != "pam" or len(parts) == 1:
                    continue
                if reach(parts[1], f"import {alias.name}"):
                    if len(parts) > 2:
                        found.append(f"{where}: import {alias.name}: a module of pam.{parts[1]}")
                    elif alias.asname:
                        aliases[alias.asname] = parts[1]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            parts = node.module.split(".")
            if parts[0] != "pam":
                continue
            names = [a.name for a in node.names]
            if len(parts) == 1:
                for alias in node.names:
                    if alias.name != "__version__" and reach(alias.name, f"from pam import "
                                                                         f"{alias.name}"):
                        aliases[alias.asname or alias.name] = alias.name
            elif reach(parts[1], f"from {node.module} import {', '.join(names)}"):
                if len(parts) > 2:
                    found.append(f"{where}: from {node.module} import ...: a module of "
                                 f"pam.{parts[1]}")
                else:
                    found += [f"{where}: from {node.module} import {name}: not in "
                              f"pam.{parts[1]}.__all__"
                              for name in names if name not in _public(parts[1])]
    for node in ast.walk(tree):
        if not isinstance(node, ast.Attribute):
            continue
        base, package = node.value, None
        if isinstance(base, ast.Name) and base.id in aliases:
            package = aliases[base.id]
        elif (isinstance(base, ast.Attribute) and isinstance(base.value, ast.Name)
              and base.value.id == "pam" and base.attr in PACKAGES and base.attr != own
              and reach(base.attr, f"pam.{base.attr}.{node.attr}")):
            package = base.attr
        if package is not None and node.attr not in _public(package):
            found.append(f"{where}:{node.lineno}: {ast.unparse(node)}: not in "
                         f"pam.{package}.__all__")
    return found


def test_modules_import_only_the_layers_above_them():
    # every module sits in a subpackage of the map, each with its purpose and interface
    assert sorted(p.name for p in ROOT.glob("*.py")) == ["__init__.py"]
    assert {p.name for p in ROOT.iterdir() if (p / "__init__.py").is_file()} == set(PACKAGES)
    listed = [line.split(":")[0].split(". ")[1] for line in pam.__doc__.splitlines()
              if line[:1].isdigit()]
    assert listed == PACKAGES
    for package in PACKAGES:
        module = importlib.import_module(f"pam.{package}")
        assert module.__doc__, package
        assert all(hasattr(module, name) for name in module.__all__), package
    found = []
    for package in PACKAGES:
        allowed = may_import(package)
        for path in sorted((ROOT / package).rglob("*.py")):
            found += violations(path, package, allowed)
    for folder in CONSUMERS:
        for path in sorted((REPO / folder).rglob("*.py")):
            found += violations(path, None, set(PACKAGES))
    assert not found, "\n".join(found)


def bench_imports() -> dict[str, set[str]]:
    """Each module of the bench package and the modules of the package it imports."""
    folder = REPO / "bench"
    modules = {p.stem for p in folder.glob("*.py")}
    graph: dict[str, set[str]] = {}
    for path in sorted(folder.glob("*.py")):
        found: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                parts = node.module.split(".")
                if parts[0] == "bench":
                    found |= {parts[1]} if len(parts) > 1 else {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom):  # relative: from . import x, from .x import
                found |= {node.module.split(".")[0]} if node.module else {
                    a.name for a in node.names}
            elif isinstance(node, ast.Import):
                found |= {a.name.split(".")[1] for a in node.names
                          if a.name.startswith("bench.")}
        assert found <= modules, f"bench/{path.name} imports {found - modules}"
        graph[path.stem] = found - {path.stem}
    return graph


def test_bench_is_one_package_without_circles():
    graph = bench_imports()
    assert {"__init__", "__main__"} <= graph.keys()
    order = list(graphlib.TopologicalSorter(graph).static_order())  # CycleError on a circle
    assert set(order) == graph.keys()
    # the shared modules, as bench/__init__.py lists them, import only those before them
    doc = ast.get_docstring(ast.parse((REPO / "bench" / "__init__.py").read_text()))
    shared = re.findall(r"^- (\w+): ", doc, flags=re.MULTILINE)
    assert shared and set(shared) <= graph.keys(), shared
    for i, name in enumerate(shared):
        assert graph[name] <= set(shared[:i]), f"bench.{name} imports {graph[name]}"
    for path in (REPO / "bench").glob("*.py"):
        assert "sys.path" not in path.read_text(), f"bench/{path.name} edits sys.path"
