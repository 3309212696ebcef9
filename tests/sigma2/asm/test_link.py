"""The linker (``sigma2 link``) and the ``sigma2 asm`` command line."""
import json
import os
import re
import shutil
import stat
from pathlib import Path

import pytest
from click.testing import CliRunner

from kss747 import harness
from sigma2.asm import assemble_lines
from sigma2.asm.linker import link
from sigma2.asm.objfile import FORMAT, VERSION, module_record, object_text, read_object
from sigma2.cli import main
from sigma2.errors import SourceError
from sigma2.machine import Machine

MAIN = """\
         DEF      MAIN
         SREF     MOTION,MZ
         REF      HELPER
         CSECT
MAIN     LDA      MZ
         STA      MOTION,1
         B        HELPER
         DATA     MAIN+1
         ADRL     MOTION
         ADRL     MZ
         ADRL     HELPER
         END      MAIN
"""
OUTPUT = """\
         DEF      MOTION,MZ,HELPER
OUT      CSECT
         RES      6
MOTION   DATA     0
MZ       EQU      MOTION-4
HELPER   RCPY     L,P
         END
"""
HELPER_ONLY = """\
         DEF      HELPER
         CSECT
HELPER   RCPY     L,P
         END
"""
TABLE = """\
         ASECT
         ORG      X'10A8'
MFXWB    DATA     X'1234'
         END
"""


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def asm(tmp_path, name, text, *extra):
    src = write(tmp_path, name + ".asm", text)
    obj = str(tmp_path / (name + ".obj"))
    result = CliRunner().invoke(main, ["asm", src, "-o", obj, *extra])
    assert result.exit_code == 0, result.output
    return obj


@pytest.fixture
def objects(tmp_path):
    return [asm(tmp_path, "MAIN", MAIN), asm(tmp_path, "OUT", OUTPUT),
            asm(tmp_path, "TABLE", TABLE)]


def test_link_places_relocates_and_resolves(tmp_path, objects):
    image = str(tmp_path / "img")
    result = CliRunner().invoke(main, ["link", *objects, "--place", "MAIN=2000",
                                       "--place", "OUT=X'2400'", "-o", image])
    assert result.exit_code == 0, result.output
    m = Machine()
    m.load_image(image)
    assert [int(m.mem[a]) for a in range(0x2000, 0x2008)] == [
        0x8C05, 0xEE03, 0x4C04, 0x2001, 0x2406, 0x2402, 0x2407, 0]
    assert int(m.mem[0x10A8]) == 0x1234 and int(m.mem[0x2407]) == 0x7492
    assert "* entry 2000" in open(image).read()


def test_link_returns_a_linked_image_named_apart_from_an_image_file(objects):
    """Defect: sigma2.asm.linker.Image and sigma2.image.Image (an image file's cells) shared a
    name; the linker's result is LinkedImage, and no alias of the old name is left."""
    from sigma2.asm import linker
    from sigma2.image import Image
    linked = link([m for path in objects for m in read_object(path)],
                  {"MAIN": 0x2000, "OUT": 0x2400})
    assert type(linked) is linker.LinkedImage and linked._fields == (
        "words", "bases", "symbols", "entry", "errors", "warnings")
    assert linked.bases["MAIN"] == 0x2000 and not linked.errors
    assert not hasattr(linker, "Image") and linker.LinkedImage is not Image


def test_link_errors_are_located_at_the_source(tmp_path, objects):
    main_obj, out_obj, table_obj = objects
    twice = asm(tmp_path, "TWICE", "         DEF HELPER\nT2 CSECT\nHELPER DATA 0\n END\n")
    result = CliRunner().invoke(
        main, ["link", main_obj, twice, table_obj, out_obj, "--place", "MAIN=FFFE",
               "--place", "T2=2000", "-o", str(tmp_path / "img")])
    assert result.exit_code == 1 and not (tmp_path / "img").exists()
    err = result.stderr
    assert "MAIN.asm:4:1: CSECT MAIN at FFFE (7 words) passes the end of memory" in err
    assert "OUT.asm:2:1: CSECT OUT is not placed (--place OUT=ADDR)" in err
    assert "OUT.asm:6:1: HELPER is also defined at" in err
    assert [line.split("/")[-1] for line in err.splitlines() if "MAIN.asm" in line] == [
        "MAIN.asm:4:1: CSECT MAIN at FFFE (7 words) passes the end of memory (65536 words)"]


def test_asect_past_a_smaller_memory_and_unresolved_ref_are_one_message_each(tmp_path, objects):
    main_obj, _, table_obj = objects
    twice = asm(tmp_path, "TWICE", " REF HELPER\n CSECT\n ADRL HELPER\n ADRL HELPER\n END\n")
    result = CliRunner().invoke(main, ["link", main_obj, table_obj, twice, "--memory-words",
                                       "4096", "--place", "MAIN=0", "--place", "TWICE=10",
                                       "-o", "-"])
    assert result.exit_code == 1
    assert [line.split("/")[-1] for line in result.stderr.splitlines()] == [
        "MAIN.asm:9:1: warning: SREF MOTION is not defined by any module (linked as 0)",
        "MAIN.asm:10:1: warning: SREF MZ is not defined by any module (linked as 0)",
        "MAIN.asm:11:1: REF HELPER is not defined by any module",
        "TABLE.asm:3:1: address 10A8 is past the end of memory (4096 words)",
        "TWICE.asm:3:1: REF HELPER is not defined by any module"]


def test_unresolved_sref_is_a_warning_and_links_as_zero(tmp_path, objects):
    """docs/assembler.md#linker: an unresolved SREF is a warning, printed as the assembler prints
    its warnings (`file:line:column: warning: ...`), so it is told apart from an error."""
    result = CliRunner().invoke(main, ["link", objects[0], asm(tmp_path, "H", HELPER_ONLY),
                                       "--place", "MAIN=2000", "--place", "H=2100", "-o", "-"])
    assert result.exit_code == 0
    assert ("MAIN.asm:9:1: warning: SREF MOTION is not defined by any module (linked as 0)"
            in result.stderr)
    assert "2004 0000" in result.stdout


def test_link_overlap_and_unresolved_ref(tmp_path, objects):
    main_obj, out_obj, table_obj = objects
    result = CliRunner().invoke(
        main, ["link", main_obj, table_obj, "--place", "MAIN=10A2", "-o", str(tmp_path / "i")])
    assert result.exit_code == 1
    assert "REF HELPER is not defined by any module" in result.stderr
    assert "address 10A8 already holds the word of" in result.stderr


def test_link_unknown_placement_is_a_usage_error(tmp_path, objects):
    result = CliRunner().invoke(main, ["link", objects[2], "--place", "NOPE=10", "-o", "-"])
    assert result.exit_code == 2 and "no CSECT named NOPE" in result.output


@pytest.mark.parametrize("places, message", [
    (["MAIN=2000", "main=3000"], "MAIN is placed twice"), (["MAIN"], "'MAIN' is not NAME=ADDR"),
    ([" =10"], "is not NAME=ADDR"), (["MAIN=ZZ"], "'ZZ' is not a hexadecimal address"),
    (["MAIN=10000"], "'10000' is not a 16-bit address"),
])
def test_bad_place_options_are_usage_errors(objects, places, message):
    result = CliRunner().invoke(main, ["link", objects[0], "-o", "-",
                                       *[arg for p in places for arg in ("--place", p)]])
    assert result.exit_code == 2 and message in result.output and not result.stdout.startswith("*")


def test_the_same_object_twice_is_one_message_per_clash(objects):
    result = CliRunner().invoke(main, ["link", objects[1], objects[1], "--place", "OUT=2000",
                                       "-o", "-"])
    assert result.exit_code == 1
    src = objects[1][:-len("obj")] + "asm"
    assert result.stderr.splitlines() == [f"{src}:2:1: section OUT is also defined by {src}"] + [
        f"{src}:{n}:1: {name} is also defined at {src}:{n}"
        for n, name in ((4, "MOTION"), (5, "MZ"), (6, "HELPER"))]


def test_link_overlapping_csects(tmp_path, objects):
    a = asm(tmp_path, "A1", " CSECT\n RES 10\n END\n")
    b = asm(tmp_path, "B1", " CSECT\n DATA 1\n END\n")
    image = link(read_object(a) + read_object(b), {"A1": 0x100, "B1": 0x105})
    assert any("overlaps A1 at 0100-0109" in e.message for e in image.errors)


def test_object_format_is_versioned_json_and_round_trips(tmp_path):
    a = assemble_lines(MAIN.splitlines(), "MAIN.asm")
    doc = json.loads(object_text([a]))
    assert doc["format"] == FORMAT and doc["version"] == VERSION
    rec = doc["modules"][0]
    assert rec["words"][3] == ["MAIN", "0003", "0001", "R:MAIN", 8]
    assert rec["words"][4] == ["MAIN", "0004", "0000", "E:MOTION", 9]
    assert {e["name"]: e["strength"] for e in rec["externals"]} == {
        "MOTION": "SREF", "MZ": "SREF", "HELPER": "REF"}
    assert module_record(a)["symbols"][0]["name"] == "MAIN"


@pytest.mark.parametrize("content, message", [
    ("{", "not a sigma2 object file"), ('{"format": "x"}', "format 'sigma2-object' expected"),
    ('{"format": "sigma2-object", "version": 9}', "version 9"),
])
def test_bad_object_files_are_located_errors(tmp_path, content, message):
    path = write(tmp_path, "bad.obj", content)
    with pytest.raises(SourceError, match=message):
        read_object(path)
    result = CliRunner().invoke(main, ["link", path, "-o", "-"])
    assert result.exit_code == 1 and message in result.output and "Traceback" not in result.output


def test_asm_cli_reports_all_errors_writes_listing_and_no_object(tmp_path):
    src = write(tmp_path, "E.asm", " LDA NOWHERE\n DATA 1\n BOGUS\n END\n")
    listing, words, obj = (str(tmp_path / n) for n in ("e.lst", "e.words", "e.obj"))
    result = CliRunner().invoke(
        main, ["asm", src, "--listing", listing, "--words", words, "-o", obj])
    assert result.exit_code == 1
    assert result.stderr.splitlines() == [f"{src}:1:6: undefined symbol NOWHERE",
                                          f"{src}:3:2: unknown mnemonic BOGUS"]
    assert "*** ERROR column 6" in open(listing).read()
    assert open(words).read() == "E 0001 0001\n"
    assert not (tmp_path / "e.obj").exists()


def test_asm_cli_says_an_object_left_from_an_earlier_run_is_stale(tmp_path):
    src = write(tmp_path, "E.asm", " LDA NOWHERE\n END\n")
    obj = tmp_path / "e.obj"
    obj.write_text("from an earlier run")
    result = CliRunner().invoke(main, ["asm", src, "-o", str(obj)])
    assert result.exit_code == 1
    assert result.stderr.splitlines()[-1] == (f"{obj}: not written (1 error); the file there is "
                                              "from an earlier run")
    assert obj.read_text() == "from an earlier run"


def test_asm_cli_stdout_xref_option_and_missing_file(tmp_path):
    xref = write(tmp_path, "X.asm", " ASECT\nV EQU X'0851'\n END\n")
    src = write(tmp_path, "P.asm", " ADRL V\n END\n")
    result = CliRunner().invoke(main, ["asm", src, "--xref", xref, "--words", "-"])
    assert result.exit_code == 0 and result.output == "P 0000 0851\n"
    result = CliRunner().invoke(main, ["asm", str(tmp_path / "none.asm")])
    assert result.exit_code == 1            # the file as a whole, no line 1 column 1 in it
    assert result.output == f"{tmp_path / 'none.asm'}: cannot read source: No such file or " \
                            "directory\n"
    result = CliRunner().invoke(main, ["link", str(tmp_path / "none.obj"), "-o", "-"])
    assert result.exit_code == 1
    assert result.output == f"error: {tmp_path / 'none.obj'}: cannot read object file: No such " \
                            "file or directory\n"


def test_asm_cli_several_files_make_one_object_with_several_modules(tmp_path):
    a = write(tmp_path, "A.asm", " DEF A\n CSECT\nA DATA 1\n END\n")
    b = write(tmp_path, "B.asm", " REF A\n CSECT\n ADRL A\n END\n")
    obj = str(tmp_path / "ab.obj")
    result = CliRunner().invoke(main, ["asm", a, b, "-o", obj, "--words", "-"])
    assert result.exit_code == 0 and result.output == "A 0000 0001\nB 0000 0000\n"
    image = link(read_object(obj), {"A": 0x300, "B": 0x301})
    assert image.errors == [] and image.words == {0x300: 1, 0x301: 0x300}


def test_asm_cli_unwritable_output_is_refused_before_anything_is_written(tmp_path):
    src = write(tmp_path, "P.asm", " DATA 1\n END\n")
    listing = tmp_path / "p.lst"
    for bad in (str(tmp_path / "nodir" / "p.obj"), src):
        result = CliRunner().invoke(main, ["asm", src, "--listing", str(listing), "-o", bad])
        assert result.exit_code == 1 and result.exception.__class__ is SystemExit
        assert result.stderr.startswith(f"error: {bad}: cannot write: ")
        assert not listing.exists()
    assert "does not exist" in CliRunner().invoke(
        main, ["asm", src, "-o", str(tmp_path / "nodir" / "p.obj")]).stderr
    assert open(src).read() == " DATA 1\n END\n"          # the input was not overwritten
    result = CliRunner().invoke(main, ["link", str(tmp_path / "x.obj"), "-o",
                                       str(tmp_path / "nodir" / "img")])
    assert result.exit_code == 1 and "nodir/img: cannot write: directory" in result.stderr


def test_outputs_get_the_ordinary_file_permissions(tmp_path):
    src = write(tmp_path, "P.asm", " DATA 1\n END\n")
    old = os.umask(0o022)
    try:
        assert CliRunner().invoke(main, ["asm", src, "-o", str(tmp_path / "p.obj")]).exit_code == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "p.obj").st_mode) == 0o644


def test_asm_cli_an_unreadable_file_does_not_hide_the_errors_of_the_others(tmp_path):
    bad = write(tmp_path, "E.asm", " LDA NOWHERE\n END\n")
    result = CliRunner().invoke(main, ["asm", bad, str(tmp_path / "none.asm")])
    assert result.exit_code == 1
    assert result.stderr.splitlines() == [f"{bad}:1:6: undefined symbol NOWHERE",
                                          f"{tmp_path / 'none.asm'}: cannot read source: "
                                          "No such file or directory"]


def test_a_binary_object_file_is_a_located_error_not_a_traceback(tmp_path):
    path = tmp_path / "bin.obj"
    path.write_bytes(b'{"\xc8\x00')
    result = CliRunner().invoke(main, ["link", str(path), "-o", "-"])
    assert result.exit_code == 1 and result.exception.__class__ is SystemExit
    assert result.stderr == (f"error: {path}:1:3: cannot read object file: byte X'C8' is not "
                             "UTF-8 text\n")


def test_link_map_lists_csects_and_asect_blocks(tmp_path, objects):
    """`sigma2 link --map -`: each placed CSECT (start, end, size) and each contiguous block of
    ASECT words, in address order, with a total; the image is still written."""
    image = tmp_path / "img"
    result = CliRunner().invoke(main, ["link", *objects, "--place", "MAIN=2000",
                                       "--place", "OUT=2400", "-o", str(image), "--map", "-"])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0].split() == ["SECTION", "KIND", "START", "END", "WORDS", "MODULE", "SOURCE"]
    rows = [line.split()[:6] for line in lines[1:-1]]
    assert rows == [["ASECT", "ASECT", "10A8", "10A8", "1", "TABLE"],
                    ["MAIN", "CSECT", "2000", "2006", "7", "MAIN"],
                    ["OUT", "CSECT", "2400", "2407", "8", "OUT"]]
    assert lines[-1] == "3 blocks, 16 words"
    assert image.exists()


def test_link_map_splits_asect_blocks_and_goes_to_a_file(tmp_path):
    scattered = asm(tmp_path, "SCAT", "         ASECT\n         ORG      X'00BD'\n"
                    "         DATA     1,2\n         ORG      X'00C6'\n         DATA     3\n"
                    "         RES      4\n         DATA     5\n         END\n")
    map_file = tmp_path / "kss.map"
    result = CliRunner().invoke(main, ["link", scattered, "-o", str(tmp_path / "img"),
                                       "--map", str(map_file)])
    assert result.exit_code == 0, result.output
    rows = [line.split()[2:5] for line in map_file.read_text().splitlines()[1:-1]]
    assert rows == [["00BD", "00BE", "2"], ["00C6", "00C6", "1"], ["00CB", "00CB", "1"]]


def test_link_map_and_image_cannot_both_go_to_stdout(objects):
    result = CliRunner().invoke(main, ["link", objects[2], "-o", "-", "--map", "-"])
    assert result.exit_code == 2
    assert "-o and --map cannot both be - (standard output)" in result.output


@pytest.mark.parametrize("where, message", [("no/kss.map", "does not exist"),
                                             ("img", "names the same file")])
def test_link_map_path_is_checked_before_linking(tmp_path, objects, where, message):
    image = tmp_path / "img"
    result = CliRunner().invoke(main, ["link", objects[2], "-o", str(image),
                                       "--map", str(tmp_path / where)])
    assert result.exit_code == 1
    assert message in result.output
    assert not image.exists()


def readme_documented_link():
    """The commands and the two output blocks of docs/sources.md "The documented link"."""
    readme = (Path(__file__).resolve().parents[3] / "docs" / "sources.md").read_text()
    section = readme.split("### The documented link", 1)[1].split("\n### ", 1)[0]
    commands = re.sub(r"\\\n\s*", "", section)
    commands = [line.strip().split() for line in commands.splitlines()
                if line.startswith("    sigma2 ")]
    blocks = re.findall(r"```text\n(.*?)```", section, re.S)
    return commands, blocks


def test_the_readme_documented_link_prints_the_readme_map_and_runs_one_frame(tmp_path,
                                                                              monkeypatch):
    """docs/sources.md#the-documented-link, run as written in a copy of asm/: the same map, and
    `sigma2 run kss.img --until 300B` (the executive's frame end) prints what the page says."""
    commands, (printed_map, printed_run) = readme_documented_link()
    shutil.copytree(Path(__file__).resolve().parents[3] / "asm", tmp_path / "asm")
    monkeypatch.chdir(tmp_path)
    assert [c[:2] for c in commands] == [["sigma2", "asm"], ["sigma2", "link"]]
    outputs = []
    for command in commands + [["sigma2", "run", "kss.img", "--until", "300B"]]:
        result = CliRunner().invoke(main, command[1:])
        assert result.exit_code == 0, result.output
        outputs.append(result.output)
    assert outputs[1] == printed_map
    assert outputs[2] == printed_run
    assert (harness.FRAME_START, harness.FRAME_END) == (0x3000, 0x300B)    # as docs/sources.md says
