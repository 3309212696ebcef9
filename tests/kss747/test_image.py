"""kss747.harness.build_image: the linked KSS image, its symbols and sections, built from the
package's own sources (docs/harness.md#image), also from an installed wheel and any working
directory.
"""
import hashlib
import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

from kss747 import harness
from kss747.errors import ImageBuildError, Kss747Error
from kss747.harness import PLACEMENTS, build_image, link_sources, source_files

ROOT = Path(__file__).resolve().parents[2]


def test_image_is_built_once_and_read_only():
    image = build_image()
    assert build_image() is image
    assert image.memory.dtype == np.uint16 and image.memory.shape == (65536,)
    with pytest.raises(ValueError):
        image.memory[0] = 1
    with pytest.raises(TypeError):
        image.symbols["MXC"] = 0


def test_every_module_and_xref_symbol_is_there_at_its_linked_address():
    """Addresses the listings print (docs/kss-system.md#memory-map; Part 3 ORG X'10A8')."""
    s = build_image().symbols
    assert (s["MFXWB"], s["MXC"], s["MROLLC"]) == (0x10A8, 0x10C3, 0x10C8)      # MOTION X-REF
    assert (s["LOOKYSIN"], s["LOOKYCOS"], s["PROGRETN"]) == (0x00E8, 0x00E9, 0x00FD)
    assert (s["BUMPS"], s["VBOG"], s["ACTFLG04"]) == (0x0820, 0x08B3, 0x0FE0)
    assert s["MAINMN1"] == PLACEMENTS["MAINMN1"] and s["MAINMN2"] == PLACEMENTS["MAINMN2"]
    assert s["SINE"] == PLACEMENTS["LOOKY"] and s["EXEC"] == PLACEMENTS["EXEC"]
    first, last = build_image().sections["MOTOUT"]
    assert all(first <= s[name] <= last for name in ("MOTOUT", "MLEG1", "MLEG6", "MLEGR1"))
    assert PLACEMENTS["MAINMN1"] < s["BXM"] <= build_image().sections["MAINMN1"][1]
    assert s["KR2"] > 0 and s["$BASE8"] == 0x0800
    assert s["MZ"] == s["MOTION"] - 4


def test_a_name_defined_differently_is_qualified_by_module():
    """BIT4&8 is each program's own DATA X'0880' (P1 347, P2): no bare entry, one per module."""
    image = build_image()
    assert "BIT4&8" not in image.symbols
    for module in ("MAINMN1", "MAINMN2"):
        address = image.symbols[f"{module}.BIT4&8"]
        first, last = image.sections[module]
        assert first <= address <= last and image.memory[address] == 0x0880


def test_sections_and_memory_agree_with_the_link():
    image = build_image()
    assert set(image.sections) == set(PLACEMENTS)
    for name, (first, last) in image.sections.items():
        assert first == PLACEMENTS[name] and last > first
    ranges = sorted(image.sections.values())
    assert all(a[1] < b[0] for a, b in zip(ranges, ranges[1:]))           # no overlap
    assert image.memory[image.symbols["BASE10"]] == 0x1000
    assert image.memory[image.symbols["LOOKYSIN"]] == image.symbols["SINE"]
    assert image.memory[image.symbols["LOOKYCOS"]] == image.symbols["COSINE"]
    assert image.entry == harness.FRAME_START


def test_sources_come_from_the_package_not_the_working_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    files = source_files()
    assert {f.name for f in files} == {"MAINMN1.asm", "MAINMN2.asm", "MOTXREF.asm", "EXEC.asm",
                                       "EXTXREF.asm", "FLTXREF.asm", "LOOKY.asm", "MOTOUT.asm"}
    assert all(f.is_absolute() for f in files)
    again = link_sources(files)
    np.testing.assert_array_equal(again.memory, build_image().memory)


def broken_copy(tmp_path: Path) -> Path:
    copy = tmp_path / "asm"
    shutil.copytree(ROOT / "asm", copy)
    return copy


def test_assembly_errors_raise_a_typed_error_with_located_messages(tmp_path):
    copy = broken_copy(tmp_path)
    exec_file = copy / "reconstructed" / "EXEC.asm"
    exec_file.write_text(exec_file.read_text().replace("STA    PROGRETN\n",
                                                       "STA    PROGRETM\n", 1))
    with pytest.raises(ImageBuildError) as caught:
        link_sources(source_files(copy))
    assert isinstance(caught.value, Kss747Error)
    assert any("EXEC.asm:" in e and "PROGRETM" in e for e in caught.value.errors)


def test_overlapping_placements_raise_a_typed_error():
    with pytest.raises(ImageBuildError, match="overlaps"):
        link_sources(source_files(), {**PLACEMENTS, "LOOKY": 0x2100})


def test_build_image_works_from_an_installed_wheel(tmp_path):
    """The sources are package data: build a wheel, unpack it, build the image from it in a
    fresh interpreter whose working directory holds no asm/."""
    tree = tmp_path / "tree"
    tree.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, tree / name)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for name in ("sigma2", "kss747", "asm"):
        shutil.copytree(ROOT / name, tree / name, symlinks=True, ignore=ignore)
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps",
                            "--no-build-isolation", "-q", "-w", str(tmp_path / "dist"),
                            str(tree)], capture_output=True, text=True)
    assert build.returncode == 0, build.stdout + build.stderr
    wheel, = (tmp_path / "dist").glob("*.whl")
    site = tmp_path / "site"
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        z.extractall(site)
    assert {"kss747/asm/MAINMN1.asm", "kss747/asm/reconstructed/LOOKY.asm",
            "kss747/asm/reconstructed/EXEC.asm"} <= names
    work = tmp_path / "elsewhere"
    work.mkdir()
    probe = ("import json, hashlib; from kss747 import harness; i = harness.build_image(); "
             "print(json.dumps([harness.ASM_DIR.as_posix(), harness.FRAME_END, "
             "hashlib.sha256(i.memory.tobytes()).hexdigest()]))")
    run = subprocess.run([sys.executable, "-s", "-c", probe], cwd=work, capture_output=True,
                         text=True, env={"PYTHONPATH": str(site), "PATH": "",   # the run's caches
                                         **{k: os.environ[k] for k in ("KSS747_CACHE",
                                                                       "SIGMA2_TRANSLATE_DIR")}})
    assert run.returncode == 0, run.stderr
    asm_dir, frame_end, digest = json.loads(run.stdout)
    assert asm_dir.startswith(site.resolve().as_posix())
    assert frame_end == harness.FRAME_END
    assert digest == hashlib.sha256(build_image().memory.tobytes()).hexdigest()
