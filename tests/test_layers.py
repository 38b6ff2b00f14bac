"""The package layers of :mod:`wbc.layers`: no import of a higher layer, no cycle in a layer.

Every import of every module under ``wbc/`` counts: at the top, inside functions,
in ``try`` blocks and ``if TYPE_CHECKING:``, and ``importlib.import_module`` of a
constant name.
"""

from __future__ import annotations

import ast
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

from wbc.layers import LAYERS, layer_of, package_of

ROOT = Path(__file__).resolve().parents[1] / "wbc"


@dataclass(frozen=True)
class Import:
    """One import statement: ``module`` (line ``line``) imports ``target``."""

    module: str
    line: int
    target: str

    def __str__(self) -> str:
        return f"{self.module} (line {self.line}) imports {self.target}"


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _exists(module: str) -> bool:
    base = ROOT.parent.joinpath(*module.split("."))
    return base.with_suffix(".py").is_file() or base.is_dir()


def imports_of(source: str, module: str, is_package: bool = False) -> list[Import]:
    """Every import of a ``wbc`` module in ``source`` (the text of ``module``), anywhere."""
    found: list[Import] = []
    package = module if is_package else module.rpartition(".")[0]
    for node in ast.walk(ast.parse(source)):
        targets: list[str] = []
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - node.level + 1])
                base = f"{base}.{node.module}" if node.module else base
            else:
                base = node.module or ""
            # ``from wbc.x import y`` imports the module wbc.x.y when there is one
            targets = [
                f"{base}.{alias.name}" if _exists(f"{base}.{alias.name}") else base
                for alias in node.names
            ]
        elif (
            isinstance(node, ast.Call)
            and getattr(node.func, "attr", getattr(node.func, "id", None))
            in ("import_module", "__import__")
            and node.args
            and isinstance(node.args[0], ast.Constant)
            and isinstance(node.args[0].value, str)
        ):
            targets = [node.args[0].value]
        found += [
            Import(module, node.lineno, t) for t in targets if t == "wbc" or t.startswith("wbc.")
        ]
    return found


def _all_imports() -> list[Import]:
    out: list[Import] = []
    for path in sorted(ROOT.rglob("*.py")):
        out += imports_of(path.read_text(), _module_name(path), path.name == "__init__.py")
    return out


def _between_packages() -> list[Import]:
    """The imports of one package by another."""
    return [imp for imp in _all_imports() if package_of(imp.module) != package_of(imp.target)]


def _layer_name(module: str) -> str:
    return f"{package_of(module)}, layer {layer_of(module)} '{LAYERS[layer_of(module)][0]}'"


def test_the_scanner_sees_imports_in_functions_and_try_blocks() -> None:
    source = (
        "import numpy\n"
        "from wbc.errors import WbcError\n"
        "try:\n    from wbc.qpbench.problem import QPRecord\nexcept ImportError:\n    pass\n"
        "def f():\n    from wbc.cli import main\n    import wbc.viz.live\n"
        "    importlib.import_module('wbc.bench')\n"
        "from . import fall\nfrom ..robot import model\n"
    )
    found = {(i.line, i.target) for i in imports_of(source, "wbc.sim.runner")}
    assert found == {
        (2, "wbc.errors"),
        (4, "wbc.qpbench.problem"),
        (8, "wbc.cli.main"),
        (9, "wbc.viz.live"),
        (10, "wbc.bench"),
        (11, "wbc.sim.fall"),
        (12, "wbc.robot.model"),
    }


def test_every_package_is_in_one_layer() -> None:
    listed = [package for _, packages in LAYERS for package in packages]
    assert len(listed) == len(set(listed)), "a package is in two layers"
    present = {"wbc"} | {
        f"wbc.{p.stem}"
        for p in ROOT.iterdir()
        if (p.suffix == ".py" and p.stem != "__init__") or (p.is_dir() and any(p.glob("*.py")))
    }
    assert sorted(present - set(listed)) == [], "packages missing from wbc.layers.LAYERS"
    assert sorted(set(listed) - present) == [], "wbc.layers.LAYERS lists missing packages"


def test_no_package_imports_a_higher_layer() -> None:
    bad = [
        f"{imp}: {_layer_name(imp.module)} imports {_layer_name(imp.target)}"
        for imp in _between_packages()
        if layer_of(imp.target) > layer_of(imp.module)
    ]
    assert bad == [], "imports of a higher layer:\n" + "\n".join(bad)


def _cycles(edges: dict[str, dict[str, Import]]) -> list[list[str]]:
    """Strongly connected components of more than one package (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in edges.get(v, {}):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def test_no_import_cycle_between_packages() -> None:
    edges: dict[str, dict[str, Import]] = defaultdict(dict)
    for imp in _between_packages():
        edges[package_of(imp.module)].setdefault(package_of(imp.target), imp)
    report = []
    for component in _cycles(edges):
        report.append(" <-> ".join(component))
        report += [
            f"  {imp}" for a in component for b, imp in sorted(edges[a].items()) if b in component
        ]
    assert report == [], "import cycles between packages:\n" + "\n".join(report)
