"""No import cycles in sigma2 or kss747, not even function-level ones
(docs/how-to-change.md#no-import-cycles): every ``import`` statement of every module, at module
level or inside a function, is an edge; the graph must have no cycle."""
from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("sigma2", "kss747")


def module_files() -> dict[str, Path]:
    """Dotted module name -> file, for every .py file of the packages."""
    modules = {}
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            modules[".".join(parts)] = path
    return modules


def imported_modules(name: str, path: Path, modules: dict[str, Path]) -> set[str]:
    """The project modules a module imports anywhere in its text (most specific names: ``from
    sigma2 import isa`` imports sigma2.isa, ``from sigma2 import Machine`` the package)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[:len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            targets = [f"{base}.{alias.name}" if f"{base}.{alias.name}" in modules else base
                       for alias in node.names]
        else:
            continue
        for target in targets:
            while target and target not in modules:      # ``import a.b.c`` of a package
                target = target.rpartition(".")[0]
            if target and target != name:
                found.add(target)
    return found


def find_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """One cycle (as a path that returns to its start) per strongly connected component."""
    index, low, stack, on_stack, cycles = {}, {}, [], set(), []

    def visit(node: str) -> None:            # Tarjan's algorithm
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for succ in sorted(graph[node]):
            if succ not in index:
                visit(succ)
                low[node] = min(low[node], low[succ])
            elif succ in on_stack:
                low[node] = min(low[node], index[succ])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                cycles.append(cycle_path(graph, set(component), min(component)))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return cycles


def cycle_path(graph: dict[str, set[str]], component: set[str], start: str) -> list[str]:
    """A shortest path from ``start`` back to itself inside ``component`` (breadth first)."""
    paths = {start: [start]}
    queue = [start]
    while queue:
        node = queue.pop(0)
        for succ in sorted(graph[node] & component):
            if succ == start:
                return paths[node] + [start]
            if succ not in paths:
                paths[succ] = paths[node] + [succ]
                queue.append(succ)
    raise AssertionError("a strongly connected component without a cycle")


def test_the_import_graph_is_walked():
    modules = module_files()
    graph = {name: imported_modules(name, path, modules) for name, path in modules.items()}
    assert {"sigma2.isa", "sigma2.cpu", "sigma2.asm.assembler", "kss747.cli"} <= set(graph)
    assert "sigma2.isa" in graph["sigma2.cpu"]
    assert "sigma2.asm.assembler" in graph["sigma2.asm.xref"]      # a relative import


def test_find_cycles_names_a_cycle():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a", "d"}, "d": set()}
    assert find_cycles(graph) == [["a", "b", "c", "a"]]


def test_no_import_cycles():
    modules = module_files()
    graph = {name: imported_modules(name, path, modules) for name, path in modules.items()}
    cycles = find_cycles(graph)
    assert not cycles, "import cycles: " + "; ".join(" -> ".join(c) for c in cycles)


def test_jsbsim_is_imported_only_to_fly_a_flown_scenario():
    """``import kss747.harness`` and a kinematic flight leave JSBSim out (the
    catalog names the flown scenarios without it); flying a flown scenario brings it in. The
    flight cache keys on the jsbsim version read without importing it."""
    script = ("import sys\nfrom kss747 import cli, harness\nharness.fly('aileron-step', 1)\n"
              "print('jsbsim' in sys.modules)\n"
              "from kss747.aircraft import cache\nimport jsbsim\n"
              "print(cache.JSBSIM_VERSION == jsbsim.__version__)\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=600, check=True)
    assert done.stdout.split() == ["False", "True"], done.stderr


DEFERRED = {"kss747.cli": "Ctrl-C is handled while the command's modules import (__main__)",
            "kss747.aircraft.flown": "JSBSim", "kss747.aircraft": "JSBSim (named: flown)",
            "sigma2.tiers": "numba", "sigma2": "numba (``from sigma2 import tiers``)",
            "dask.distributed": "optional extra [dask]", "distributed.comm": "[dask]",
            "pyarrow": "optional extra [parquet]", "pyarrow.parquet": "[parquet]",
            "matplotlib": "matplotlib", "matplotlib.pyplot": "matplotlib",
            "matplotlib.backend_bases": "matplotlib", "matplotlib.text": "matplotlib",
            "matplotlib.transforms": "matplotlib", "matplotlib.figure": "matplotlib",
            "pandas": "optional extra [pandas]"}
"""The modules a function may import (docs/how-to-change.md#habits: imports at the top, except
a heavy optional dependency deferred on purpose), and why."""


def inner_imports(path: Path) -> list[tuple[int, str, str]]:
    """(line, module, the line's text) of every import inside a function of ``path``."""
    lines = path.read_text(encoding="utf-8").splitlines()
    found = []
    for fn in ast.walk(ast.parse("\n".join(lines), str(path))):
        if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for node in ast.walk(fn):
                if isinstance(node, ast.ImportFrom):
                    found.append((node.lineno, node.module or "", lines[node.lineno - 1]))
                elif isinstance(node, ast.Import):
                    found.extend((node.lineno, a.name, lines[node.lineno - 1])
                                 for a in node.names)
    return found


def test_imports_inside_functions_are_commented_deferrals():
    """Every import inside a function imports a ``DEFERRED`` module (a heavy optional
    dependency, or the project module that brings one) and says why in a comment on its line
    (``kss747/plots.py``, whose docstring says matplotlib is imported only when a figure is
    drawn, excepted from the per-line comment)."""
    bad = [f"{path.relative_to(ROOT)}:{line}: {text.strip()}"
           for path in module_files().values() for line, module, text in inner_imports(path)
           if module not in DEFERRED or ("#" not in text and not path.name == "plots.py")]
    assert not bad, bad


def test_no_test_module_imports_another():
    """docs/how-to-change.md#habits: what several test modules share is a fixture of
    ``tests/conftest.py`` or a module of ``tests/helpers`` (or a helper module such as
    ``tests/interrupting.py``), never another test module."""
    tests = {p.stem for p in (ROOT / "tests").rglob("test_*.py")}
    bad = []
    for path in sorted((ROOT / "tests").rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        for node in ast.walk(ast.parse(text, str(path))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            bad += [f"{path.relative_to(ROOT)}:{node.lineno}: {n}" for n in names
                    if n.split(".")[0] in tests]
        bad += [f"{path.relative_to(ROOT)}: {m}" for m in re.findall(r"^import (test_\w+)", text,
                                                                   re.M) if m in tests]
    assert not bad, bad
