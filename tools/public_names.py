"""Public names defined in more than one module of ``sigma2`` and ``kss747``
(docs/how-to-change.md#habits).

A public thing is a module-level ``def`` or ``class`` whose name does not start with ``_``;
re-exports (imports) do not count. ``python tools/public_names.py`` prints every name defined
twice or more with the modules that define it; ``tests/test_public_names.py`` holds the list to
``ALLOWED``."""
from __future__ import annotations

import ast
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("sigma2", "kss747")


def module_name(path: Path, root: Path = ROOT) -> str:
    parts = path.relative_to(root).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def definitions(root: Path = ROOT) -> dict[str, list[str]]:
    """Public name -> the modules that define it (sorted), for every ``def`` and ``class`` at
    module level under ``PACKAGES``."""
    found: dict[str, list[str]] = defaultdict(list)
    for package in PACKAGES:
        for path in sorted((root / package).rglob("*.py")):
            tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
            for node in tree.body:
                if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)) \
                        and not node.name.startswith("_"):
                    found[node.name].append(module_name(path, root))
    return {name: sorted(set(mods)) for name, mods in found.items()}


def collisions(root: Path = ROOT) -> dict[str, list[str]]:
    """The public names defined in more than one module."""
    return {n: m for n, m in sorted(definitions(root).items()) if len(m) > 1}


def main() -> int:
    twins = collisions()
    for name, modules in twins.items():
        print(f"{name:24s} {', '.join(modules)}")
    print(f"{len(twins)} public name(s) defined in more than one module", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
