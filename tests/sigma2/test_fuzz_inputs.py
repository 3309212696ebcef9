"""hypothesis: object files and image files, mutated or random, give a documented error (a
located SourceError / SourceErrors, exit status 1) or a result, never another exception
(docs/reliability.md#fuzz). Bounded: small inputs, a few hundred examples, a few seconds each."""
import json

from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sigma2.asm import assemble_lines
from sigma2.asm.linker import image_text, link
from sigma2.asm.objfile import object_text, read_object
from sigma2.cli import main
from sigma2.errors import SourceError, SourceErrors
from sigma2.image import parse_image

SOURCE = """\
         DEF      MAIN,K
         SREF     MZ
         REF      HELP
MAIN     CSECT
         LDA      K
         ADRL     MZ
         ADRL     HELP+1
K        DATA     MAIN+2
T        ASECT
         ORG      X'10A8'
         DATA     7
         END      MAIN
"""
GOOD = json.loads(object_text([assemble_lines(SOURCE.splitlines(), "m.asm")]))

JSON_VALUES = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(-2**70, 2**70),
              st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=6),
              st.sampled_from(["MAIN", "T", "csect", "asect", "REF", "0000", "FFFF", "R:MAIN",
                               "E:MZ", "E:HELP"])),
    lambda children: st.one_of(st.lists(children, max_size=4),
                               st.dictionaries(st.text(max_size=6), children, max_size=3)),
    max_leaves=8)


def paths(value, prefix=()):
    """Every path into a JSON value (keys and indexes)."""
    yield prefix
    if isinstance(value, dict):
        for key, item in value.items():
            yield from paths(item, prefix + (key,))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            yield from paths(item, prefix + (index,))


ALL_PATHS = list(paths(GOOD))[1:]


def replaced(doc, path, value):
    doc = json.loads(json.dumps(doc))
    target = doc
    for step in path[:-1]:
        target = target[step]
    target[path[-1]] = value
    return doc


def check_read_and_link(tmp_path_factory, text: str) -> None:
    path = tmp_path_factory.mktemp("obj") / "f.obj"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    try:
        modules = read_object(str(path))
    except SourceErrors as errors:
        assert errors.errors and all(e.file == str(path) for e in errors.errors)
        return
    except SourceError as error:
        assert error.file == str(path)
        return
    places = {s.name: 0x2000 + 0x400 * i for m in modules for i, s in enumerate(m.sections)
              if s.kind == "csect"}
    image = link(modules, places)
    assert all(isinstance(e, SourceError) for e in image.errors + image.warnings)
    if not image.errors:
        parse_image(image_text(image, [str(path)]))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.tuples(st.sampled_from(ALL_PATHS), JSON_VALUES), min_size=1, max_size=3))
def test_mutated_object_files_are_read_or_refused(tmp_path_factory, edits):
    doc = GOOD
    for path, value in edits:
        try:
            doc = replaced(doc, path, value)
        except (KeyError, IndexError, TypeError):      # an earlier edit removed the place
            continue
    check_read_and_link(tmp_path_factory, json.dumps(doc))


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet="[]{}\",:0123456789.eE-+ntrufalsMAINRcsemodule", max_size=80))
def test_random_json_text_is_read_or_refused(tmp_path_factory, text):
    check_read_and_link(tmp_path_factory, '{"format": "sigma2-object", "version": 1, ' + text)


IMAGE_PIECES = st.sampled_from(["0400", "FFFF", "10C0", "2C00", "0", "12345", "zz", "٤", " ",
                                "\t", "\n", "\r\n", "*", "* entry ", "entry", "#", "\x00", "ﬀ"])


@settings(max_examples=400, deadline=None)
@given(st.lists(IMAGE_PIECES, max_size=30).map("".join), st.sampled_from([256, 65536]))
def test_random_image_text_is_an_image_or_a_located_error(text, memory_words):
    try:
        image = parse_image(text, "f.img", memory_words)
    except SourceError as error:
        assert error.file == "f.img" and 0 <= error.line <= text.count("\n") + 1
        return
    addresses = [a for a, _ in image.cells]
    assert addresses and len(set(addresses)) == len(addresses)
    assert all(0 <= a < memory_words and 0 <= w <= 0xFFFF for a, w in image.cells)
    assert image.entry is None or 0 <= image.entry < memory_words


@settings(max_examples=60, deadline=None)
@given(st.binary(max_size=60) | st.lists(IMAGE_PIECES, max_size=20).map(
    lambda pieces: "".join(pieces).encode("utf-8")), st.sampled_from(["run", "dasm"]))
def test_sigma2_run_and_dasm_on_any_file_give_a_result_or_one_message(tmp_path_factory, data,
                                                                    command):
    path = tmp_path_factory.mktemp("img") / "f.img"
    path.write_bytes(data)
    args = [command, str(path)] + (["--max", "50"] if command == "run" else [])
    result = CliRunner().invoke(main, args)
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert result.exit_code in (0, 1) and "Traceback" not in result.output
    if result.exit_code == 1:
        assert result.stderr.startswith("error: ") and result.stderr.count("\n") == 1
