"""docs/how-to-change.md#habits: no module of ``sigma2`` or ``kss747`` is over 450 lines,
except the data tables named here (none today: ``kss747/variables.py``, the variables table,
is exactly 450)."""
from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MAX_LINES = 450
DATA_TABLES: dict[str, str] = {}
"""Path -> why it may be longer (a data table, not code)."""


def long_modules(root: Path = ROOT) -> dict[str, int]:
    """Every module under sigma2/ or kss747/ over ``MAX_LINES`` lines, with its line count."""
    found = {}
    for package in ("sigma2", "kss747"):
        for path in sorted((root / package).rglob("*.py")):
            lines = len(path.read_text(encoding="utf-8").splitlines())
            if lines > MAX_LINES:
                found[str(path.relative_to(root))] = lines
    return found


def test_no_module_is_over_450_lines():
    over = {p: n for p, n in long_modules().items() if p not in DATA_TABLES}
    assert not over, over


def test_the_rule_sees_a_long_module(tmp_path):
    (tmp_path / "kss747").mkdir()
    (tmp_path / "sigma2").mkdir()
    (tmp_path / "kss747" / "long.py").write_text("x = 1\n" * (MAX_LINES + 1))
    (tmp_path / "sigma2" / "short.py").write_text("x = 1\n" * MAX_LINES)
    assert long_modules(tmp_path) == {"kss747/long.py": MAX_LINES + 1}
