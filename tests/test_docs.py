"""The docs stay true to the code: every [A] rule is tagged at one place and listed in README."""
from __future__ import annotations

import re
from pathlib import Path

from sigma2 import isa

ROOT = Path(__file__).resolve().parent.parent
HOMES = ("cpu.py", "semantics.py", "alu.py", "isa.py", "timing.py", "asm/dec.py")


def test_every_assumption_is_tagged_at_exactly_one_place():
    tags = {}
    for name in HOMES:
        text = (ROOT / "sigma2" / name).read_text()
        for group in re.findall(r"\[A: ([a-z0-9, -]+)\]", text):
            for key in group.split(","):
                tags.setdefault(key.strip(), []).append(name)
    for key in isa.ASSUMPTIONS:
        assert len(tags.get(key, [])) == 1, (key, tags.get(key))
    assert set(tags) == set(isa.ASSUMPTIONS)


def test_readme_lists_every_assumption():
    readme = (ROOT / "README.md").read_text()
    for key, rule in isa.ASSUMPTIONS.items():
        assert f"| `{key}` | {rule} |" in readme


def test_how_to_change_names_files_that_exist():
    """README "How to change" (issue 8 point 8): every file it tells a maintainer to edit or run
    is there, so the checklist cannot silently go stale when a module moves."""
    import re
    from pathlib import Path
    root = Path(__file__).resolve().parents[1]
    text = (root / "README.md").read_text(encoding="utf-8")
    section = text.split("\n## How to change\n", 1)[1].split("\n## ", 1)[0]
    paths = {p for p in re.findall(r"`([\w./*-]+\.(?:py|asm))`", section) if "/" in p}
    assert len(paths) >= 15
    for path in paths:
        assert list(root.glob(path)), path


def test_no_source_line_is_over_100_characters():
    """Issue 8 point 7: the house style keeps every line of Python at most 100 characters."""
    from pathlib import Path
    root = Path(__file__).resolve().parents[1]
    long = [f"{path.relative_to(root)}:{number}"
            for folder in ("sigma2", "kss747", "tests", "tools")
            for path in sorted((root / folder).rglob("*.py"))
            for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
            if len(line) > 100]
    assert not long, long
