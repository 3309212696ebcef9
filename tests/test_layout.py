"""docs/how-to-change.md#habits: the tests mirror the package layout. A test module lives in
the folder of the package it tests (``tests/sigma2/asm/`` for ``sigma2/asm/``,
``tests/kss747/sweep/`` for ``kss747/sweep/`` ...); only the checks of the whole project sit
at the top of ``tests/``."""
from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PROJECT_WIDE = frozenset({"test_docs.py", "test_spec_docs.py", "test_imports.py",
                          "test_module_sizes.py", "test_public_names.py", "test_layout.py"})
"""The top-level test modules: rules over every package, the docs and the layout itself."""
NOT_TESTS = frozenset({"helpers", "__pycache__"})


def misplaced(root: Path = ROOT) -> list[str]:
    """Test modules at the top that are no project-wide check, and test folders with no
    package folder of that path (``tests/X/Y`` needs ``X/Y/__init__.py``)."""
    tests = root / "tests"
    bad = [p.name for p in tests.glob("test_*.py") if p.name not in PROJECT_WIDE]
    for path in sorted(tests.rglob("test_*.py")):
        folder = path.parent.relative_to(tests)
        if folder.parts and folder.parts[0] not in NOT_TESTS and not (
                root / folder / "__init__.py").is_file():
            bad.append(str(path.relative_to(tests)))
    return bad


def test_every_test_module_sits_in_its_package_s_folder():
    assert not misplaced()


def test_the_rule_sees_a_misplaced_module(tmp_path):
    (tmp_path / "kss747" / "sweep").mkdir(parents=True)
    (tmp_path / "kss747" / "__init__.py").write_text("")
    (tmp_path / "kss747" / "sweep" / "__init__.py").write_text("")
    for where in ("tests/kss747/sweep", "tests/kss747/nowhere", "tests"):
        (tmp_path / where).mkdir(parents=True, exist_ok=True)
    (tmp_path / "tests/kss747/sweep/test_a.py").write_text("")
    (tmp_path / "tests/kss747/nowhere/test_b.py").write_text("")
    (tmp_path / "tests/test_c.py").write_text("")
    (tmp_path / "tests/test_docs.py").write_text("")
    assert sorted(misplaced(tmp_path)) == ["kss747/nowhere/test_b.py", "test_c.py"]


def test_the_mirrored_folders_do_not_shadow_the_packages():
    """``tests/kss747/aircraft`` has no ``__init__.py``: were it found before the package (a
    plain ``pytest`` puts ``tests/`` on the path, and an editable install's finder comes after
    the path), ``kss747.aircraft`` would be an empty namespace package. pyproject's
    ``pythonpath = ["."]`` puts the repository first; every mirrored package must be its own."""
    import importlib
    tests = ROOT / "tests"
    folders = {p.parent.relative_to(tests) for p in tests.rglob("test_*.py")}
    packages = {folder.parts[:n] for folder in folders if folder.parts
                and folder.parts[0] not in NOT_TESTS for n in range(1, len(folder.parts) + 1)}
    assert packages
    for parts in sorted(packages):
        module = importlib.import_module(".".join(parts))
        assert module.__file__ == str(ROOT.joinpath(*parts, "__init__.py")), parts
