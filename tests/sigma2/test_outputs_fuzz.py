"""The output rule (docs/reliability.md#outputs), fuzzed: random output paths - the inputs and the
program's files reached directly, through ``.`` and ``..``, absolute, relative and chained symbolic
links, links to their directories and hard links; directories; new names; one file named for two
outputs - given to one ``OutputSet`` and committed never change a byte or an inode of an input or a
protected file, never add a file to a protected directory, and leave no temporary file. What is
accepted is written, each output holding its own data."""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from sigma2.errors import SourceError, UsageError
from sigma2.outputs import OutputSet

TARGETS = ["input0", "input1", "prog0", "prog1", "new", "new_in_prog", "dir_in", "dir_prog",
           "existing", "null"]
WAYS = ["direct", "dot", "dotdot", "symlink_abs", "symlink_rel", "symlink_chain", "hardlink",
        "dir_link"]


def tree(root: Path) -> tuple[list[Path], list[Path]]:
    """The inputs and the protected files of one example."""
    (root / "in").mkdir()
    (root / "prog" / "sub").mkdir(parents=True)
    (root / "out").mkdir()
    inputs = [root / "in" / "scenario.csv", root / "in" / "spec.toml"]
    protected = [root / "prog" / "MAINMN1.asm", root / "prog" / "sub" / "FLTXREF.asm"]
    for path in inputs + protected + [root / "out" / "existing"]:
        path.write_text(f"the original {path.name}\n")
    return inputs, protected


def output_path(root: Path, target: str, way: str, i: int) -> str:
    t = {"input0": root / "in" / "scenario.csv", "input1": root / "in" / "spec.toml",
         "prog0": root / "prog" / "MAINMN1.asm", "prog1": root / "prog" / "sub" / "FLTXREF.asm",
         "new": root / "out" / f"new{i}", "new_in_prog": root / "prog" / f"new{i}",
         "dir_in": root / "in", "dir_prog": root / "prog", "existing": root / "out" / "existing",
         "null": Path(os.devnull)}[target]
    here = root / "out"
    if way == "dot":
        return str(t.parent / "." / t.name)
    if way == "dotdot":
        return str(t.parent / ".." / t.parent.name / t.name)
    if way in ("symlink_abs", "symlink_rel", "symlink_chain"):
        link = here / f"link{i}"
        link.symlink_to(t if way == "symlink_abs" else os.path.relpath(t, here))
        if way == "symlink_chain":
            (here / f"chain{i}").symlink_to(link.name)
            link = here / f"chain{i}"
        return str(link)
    if way == "hardlink" and t.is_file() and t.parent != Path(os.devnull).parent:
        os.link(t, here / f"hard{i}")
        return str(here / f"hard{i}")
    if way == "dir_link":
        (here / f"dir{i}").symlink_to(t.parent)
        return str(here / f"dir{i}" / t.name)
    return str(t)


def state(paths: list[Path]) -> dict:
    return {p: (p.read_bytes(), os.stat(p).st_ino) for p in paths}


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(TARGETS), st.sampled_from(WAYS)), min_size=1,
                max_size=4))
def test_random_output_paths_never_write_an_input(outputs):
    with tempfile.TemporaryDirectory() as d:
        root = Path(d)
        inputs, protected = tree(root)
        paths = [output_path(root, t, w, i) for i, (t, w) in enumerate(outputs)]
        before, prog = state(inputs + protected), sorted((root / "prog").rglob("*"))
        try:
            with OutputSet({f"--o{i}": p for i, p in enumerate(paths)}, map(str, inputs),
                           [("the program", str(root / "prog"))]) as out:
                for i, path in enumerate(paths):
                    out.write(path, f"output {i}\n")
                out.commit()
            accepted = True
        except (SourceError, UsageError):
            accepted = False
        assert state(inputs + protected) == before
        assert sorted((root / "prog").rglob("*")) == prog
        assert not [p for p in root.rglob("*") if p.name.endswith((".tmp", ".old"))]
        if accepted:
            assert not any(t in ("input0", "input1", "prog0", "prog1", "new_in_prog")
                           for t, _ in outputs)
            for i, path in enumerate(paths):
                if path != os.devnull and not outputs[i][0] == "null":
                    assert Path(path).read_text() == f"output {i}\n", (outputs, i)
