"""sigma2 option values (--place, --start, --until, --max, --memory-words) and register names:
ASCII digits only, bounded, a usage error (exit status 2, no traceback) otherwise
(docs/reliability.md#numbers)."""
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st

from sigma2.cli import Count, main, parse_address
from sigma2.machine import MAX_BUDGET

IMAGE = "0400 10C0\n0401 10C0\n0402 2C00\n"      # RD X'C0', RD X'C0', then an undefined word


@pytest.fixture
def image(tmp_path):
    path = tmp_path / "p.img"
    path.write_text(IMAGE)
    return str(path)


@pytest.mark.parametrize("value", ["٤٠٠", "４００", "ﬀ", "4_00", "0x_400", "X'4_0'", "+400",
                                   "-1", "", "0x", "X''", "10000", "0" * 4 + "10000"])
def test_start_and_until_take_ascii_hex_only(image, value):
    """int('٤٠٠', 16) is 0x400 and 'ﬀ'.upper() is 'FF': both were accepted as addresses."""
    for option in ("--start", "--until"):
        result = CliRunner().invoke(main, ["run", image, option, value, "--max", "2"])
        assert result.exit_code == 2, (option, value, result.output)
        assert "Traceback" not in result.output and "address" in result.output


@pytest.mark.parametrize("value, address", [
    ("401", 0x401), ("X'0401'", 0x401), ("x'401'", 0x401), ("0x401", 0x401),
    ("00000401", 0x401), (" 401 ", 0x401)])
def test_the_documented_address_spellings(image, value, address):
    result = CliRunner().invoke(main, ["run", image, "--start", value, "--max", "1"])
    assert result.exit_code == 0 and f"at P={address + 1:04X}" in result.output


@pytest.mark.parametrize("value", ["١٠", "1_0", "+10", "1e3", "10.0", "-1", str(MAX_BUDGET + 1),
                                   "9" * 5000, ""])
def test_max_takes_ascii_decimal_only(image, value):
    """click's int() took '١٠' as 10 and '1_0' as 10; 5000 digits hit the int-digit limit."""
    result = CliRunner().invoke(main, ["run", image, "--max", value])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert "--max" in result.output


def test_place_and_memory_words_take_ascii_digits_only(tmp_path):
    src = tmp_path / "ok.asm"
    src.write_text("         LDA  1\n         END\n")
    obj = str(tmp_path / "ok.obj")
    assert CliRunner().invoke(main, ["asm", str(src), "-o", obj]).exit_code == 0
    for args in (["--place", "OK=٢٠٠٠"], ["--place", "OK=2_000"], ["--place", "OK=ﬀ"],
                 ["--place", "OK=100", "--memory-words", "٦٥"]):
        result = CliRunner().invoke(main, ["link", obj, *args, "-o", "-"])
        assert result.exit_code == 2 and "Traceback" not in result.output, args
    result = CliRunner().invoke(main, ["link", obj, "--place", "OK=x'200'", "-o", "-"])
    assert result.exit_code == 0 and "0200 8001" in result.stdout


@settings(max_examples=400, deadline=None)
@given(st.text(max_size=12))
def test_address_values_are_an_address_or_a_usage_error(text):
    import click
    try:
        address = parse_address(None, None, text)
    except click.BadParameter:
        return
    assert 0 <= address <= 0xFFFF and all(c in "0123456789abcdefABCDEFxX' \t" for c in text)


@settings(max_examples=400, deadline=None)
@given(st.one_of(st.text(max_size=25), st.integers(-2, 2**70).map(str)))
def test_count_values_are_a_count_or_a_usage_error(text):
    import click
    try:
        count = Count(0, MAX_BUDGET).convert(text, None, None)
    except click.BadParameter:
        return
    assert 0 <= count <= MAX_BUDGET and str(count) == (text.strip(" \t").lstrip("0") or "0")


OPTION_TEXT = st.one_of(st.text(max_size=8), st.sampled_from(["400", "X'401'", "0x402", "0", "2"]),
                        st.integers(0, 2**64).map(str))


@settings(max_examples=60, deadline=None)
@given(OPTION_TEXT, OPTION_TEXT, OPTION_TEXT)
def test_run_options_give_a_result_or_a_documented_error(tmp_path_factory, start, until, budget):
    """Every word of this image stops a run within 3 instructions (a fault or RD X'C0'), so any
    accepted option values give a result quickly."""
    path = tmp_path_factory.mktemp("opts") / "p.img"
    path.write_text(IMAGE)
    result = CliRunner().invoke(main, ["run", str(path), "--start", start, "--until", until,
                                       "--max", budget])
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert "Traceback" not in result.output
    if result.exit_code == 0:
        assert result.output.startswith("stopped: ")
    elif result.exit_code == 1:
        assert result.output.startswith("error: machine fault at ")
    else:
        assert "Invalid value for" in result.output


@pytest.mark.parametrize("name", ["٣", "²", "３"])
def test_register_digits_are_ascii_only(name):
    """isa.register_number took '٣' as register 3 and raised a bare int() error for '²'."""
    from sigma2 import Machine
    with pytest.raises(ValueError, match="no register"):
        Machine().register(name)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.text(alphabet="AMIN=0123456789abcdefxX'_ ٤ﬀ", max_size=10), max_size=3))
def test_place_values_are_placements_or_a_usage_error(values):
    import click

    from sigma2.cli import parse_placement
    try:
        placements = parse_placement(None, None, values)
    except click.BadParameter:
        return
    assert len(placements) == len(values)
    assert all(name and 0 <= address <= 0xFFFF for name, address in placements.items())


def test_a_long_bad_value_is_quoted_short(image):
    result = CliRunner().invoke(main, ["run", image, "--max", "9" * 5000])
    assert result.exit_code == 2 and "'99999999999999999999'... (5000 characters)" in result.output
    assert len(result.output) < 400
