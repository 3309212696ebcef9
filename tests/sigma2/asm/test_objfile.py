"""Object files are untrusted input (docs/reliability.md#untrusted-files): ``read_object`` checks
the whole structure of sigma2/asm/OBJECT-FORMAT.md (types, ranges, references) and reports one
message per problem, naming the file and the JSON path; ``sigma2 link`` then refuses with exit
status 1."""
import json

import pytest
from click.testing import CliRunner

from sigma2.asm import assemble_lines
from sigma2.asm.objfile import MAX_PROBLEMS, object_text, read_object
from sigma2.cli import main
from sigma2.errors import SourceError, SourceErrors

SOURCE = """\
         DEF      MAIN
         REF      X
MAIN     CSECT
         LDA      1
         ADRL     X
         ADRL     MAIN
         END      MAIN
"""


def document() -> dict:
    return json.loads(object_text([assemble_lines(SOURCE.splitlines(), "ok.asm")]))


def write(tmp_path, doc=None, text=None):
    path = tmp_path / "bad.obj"
    path.write_text(text if text is not None else json.dumps(doc))
    return path


def problems(tmp_path, change=None, text=None) -> list[str]:
    """The messages for a changed copy of a good object file (the part after the file name)."""
    doc = document()
    if change:
        change(doc["modules"][0])
    path = write(tmp_path, doc, text)
    with pytest.raises((SourceError, SourceErrors)) as info:
        read_object(str(path))
    found = info.value.errors if isinstance(info.value, SourceErrors) else [info.value]
    assert all(e.file == str(path) for e in found)
    result = CliRunner().invoke(main, ["link", str(path), "--place", "MAIN=100", "-o", "-"])
    assert result.exit_code == 1 and result.exception.__class__ is SystemExit
    assert result.stdout == "" and "Traceback" not in result.output
    assert result.stderr.splitlines() == [f"error: {e}" for e in found]
    return [str(e)[len(str(path)) + 1:].lstrip() for e in found]


def test_the_good_file_reads(tmp_path):
    (module,) = read_object(str(write(tmp_path, document())))
    assert module.words[1].reloc == "E:X" and module.entry.section == "MAIN"


def test_deep_nesting_is_one_located_error(tmp_path):
    """'[' * 100000 gave RecursionError."""
    assert problems(tmp_path, text="[" * 100_000) == ["1:1: not a sigma2 object file: nested "
                                                      "too deeply"]


@pytest.mark.parametrize("number", ["9" * 5000, "1e400", "-1e400", "NaN", "Infinity", "2.0"])
def test_huge_integers_and_floats_are_refused_by_type(tmp_path, number):
    """A 5000-digit integer gave ValueError, a line of 1e400 OverflowError."""
    text = json.dumps(document()).replace('"line": 3', f'"line": {number}')
    found = problems(tmp_path, text=text)
    assert len(found) == 2 and found[0].startswith(
        "modules[0].sections[0].line: expected an integer 1..2147483647, found the number ")
    assert found[1].startswith("modules[0].symbols[0].line: ")


@pytest.mark.parametrize("change, expected", [
    (lambda m: m["words"][0].__setitem__(3, 5),                 # gave AttributeError
     "modules[0].words[0][3]: expected null, 'R:' and a CSECT of this module or 'E:' and one "
     "of its externals, found the number 5"),
    (lambda m: m["sections"][0].__setitem__("name", ["a"]),     # gave TypeError
     "modules[0].sections[0].name: expected a name of 1 to 8 characters, found a list"),
    (lambda m: m["words"][0].__setitem__(0, ["MAIN"]),
     "modules[0].words[0][0]: expected a section of this module, found a list"),
    (lambda m: m["words"][1].__setitem__(1, "00FF"),            # linked past the CSECT
     "modules[0].words[1][1]: location 00FF is past the end of section MAIN (size 3)"),
    (lambda m: m["words"][1].__setitem__(3, "E:NOPE"),          # linked as 0 with exit 0
     "modules[0].words[1][3]: expected null, 'R:' and a CSECT of this module or 'E:' and one "
     "of its externals, found 'E:NOPE'"),
    (lambda m: m["words"][1].__setitem__(2, "00ff"),
     "modules[0].words[1][2]: expected 4 upper-case hex digits, found '00ff'"),
    (lambda m: m["words"][1].__setitem__(2, "٠٠١٢"),
     "modules[0].words[1][2]: expected 4 upper-case hex digits, found '٠٠١٢'"),
    (lambda m: m["words"].__setitem__(0, ["MAIN", "0000", "8001", None]),
     "modules[0].words[0]: expected [section, location, word, relocation, line], found a list"),
    (lambda m: m["symbols"][0].__setitem__("section", "ELSEWHERE"),
     "modules[0].symbols[0].section: expected null or a CSECT of this module, found "
     "'ELSEWHERE'"),
    (lambda m: m["externals"][0].__setitem__("strength", "WEAK"),
     "modules[0].externals[0].strength: expected one of 'REF', 'SREF', found 'WEAK'"),
    (lambda m: m["sections"][0].__setitem__("size", 65537),
     "modules[0].sections[0].size: expected an integer 0..65536, found the number 65537"),
    (lambda m: m["sections"][0].__setitem__("kind", "dsect"),
     "modules[0].sections[0].kind: expected one of 'csect', 'asect', found 'dsect'"),
    (lambda m: m["sections"].append(dict(m["sections"][0])),
     "modules[0].sections[1]: 'MAIN' is given twice"),
    (lambda m: m["symbols"][0].__setitem__("name", "NOT A SYM"),
     "modules[0].symbols[0].name: expected a symbol of 1 to 8 characters, found 'NOT A SYM'"),
    (lambda m: m["symbols"][0].__setitem__("line", True),
     "modules[0].symbols[0].line: expected an integer 1..2147483647, found true"),
    (lambda m: m.__setitem__("entry", {"section": "MAIN"}),
     "modules[0].entry: field 'value' is missing"),
    (lambda m: m.__setitem__("extra", 1), "modules[0]: unknown field 'extra'"),
    (lambda m: m.pop("words"), "modules[0]: field 'words' is missing"),
])
def test_each_problem_is_one_message_at_its_json_path(tmp_path, change, expected):
    assert problems(tmp_path, change) == [expected]


def test_a_broken_section_does_not_cascade_into_its_references(tmp_path):
    found = problems(tmp_path, lambda m: m["sections"][0].__setitem__("kind", 7))
    assert found == ["modules[0].sections[0].kind: expected one of 'csect', 'asect', found the "
                     "number 7"]


def test_duplicate_keys_are_refused(tmp_path):
    text = '{"format": "sigma2-object", "version": 1, "version": 1, "modules": []}'
    assert problems(tmp_path, text=text) == ["1:1: malformed sigma2 object file: key 'version' "
                                             "is given twice in one object"]


def test_many_problems_are_capped_and_counted(tmp_path):
    found = problems(tmp_path, lambda m: m.__setitem__("words", [["MAIN", "x", "0000", None, 1]]
                                                       * (MAX_PROBLEMS + 20)))
    assert len(found) == MAX_PROBLEMS + 1 and found[-1] == "20 more problems not shown"


def test_two_entry_addresses_are_a_link_error(tmp_path):
    objects = []
    for name in ("A", "B"):
        src = tmp_path / f"{name}.asm"
        src.write_text(f"{name} CSECT\n DATA 1\n END {name}\n")
        objects.append(str(tmp_path / f"{name}.obj"))
        assert CliRunner().invoke(main, ["asm", str(src), "-o", objects[-1]]).exit_code == 0
    result = CliRunner().invoke(main, ["link", *objects, "--place", "A=100", "--place", "B=200",
                                       "-o", "-"])
    assert result.exit_code == 1
    assert result.stderr == (f"{tmp_path / 'B.asm'}: a second entry address (END operand): the "
                             f"first is given by {tmp_path / 'A.asm'}\n")


def test_a_link_with_no_words_is_an_error_not_an_image_nobody_can_read(tmp_path):
    """Found by tests/sigma2/test_fuzz_inputs.py: the linker wrote an image holding no words, which
    sigma2.image refuses."""
    src = tmp_path / "E.asm"
    src.write_text("E CSECT\n END\n")
    obj = str(tmp_path / "E.obj")
    assert CliRunner().invoke(main, ["asm", str(src), "-o", obj]).exit_code == 0
    result = CliRunner().invoke(main, ["link", obj, "-o", str(tmp_path / "e.img")])
    assert result.exit_code == 1 and not (tmp_path / "e.img").exists()
    assert result.stderr == f"{src}: nothing to load: the modules hold no words\n"


def test_an_empty_unplaced_csect_that_values_count_from_is_an_error(tmp_path):
    """A DEF'd label of an empty CSECT linked as its bare offset (base 0) with exit 0."""
    objs = []
    for name, text in (("A", " DEF L\nX CSECT\nL EQU $\n END\n"),
                       ("B", " REF L\nB CSECT\n ADRL L\n END\n"),
                       ("C", "Y CSECT\n END\n")):           # empty, nothing counts from it
        src = tmp_path / f"{name}.asm"
        src.write_text(text)
        objs.append(str(tmp_path / f"{name}.obj"))
        assert CliRunner().invoke(main, ["asm", str(src), "-o", objs[-1]]).exit_code == 0
    result = CliRunner().invoke(main, ["link", *objs, "--place", "B=100", "-o", "-"])
    assert result.exit_code == 1
    assert result.stderr == (f"{tmp_path / 'A.asm'}:2:1: CSECT X is not placed (--place X=ADDR) "
                             "(it holds no words, but values count from it)\n")
    result = CliRunner().invoke(main, ["link", *objs, "--place", "B=100", "--place", "X=300",
                                       "-o", "-"])
    assert result.exit_code == 0 and "0100 0300" in result.stdout
