"""The number rule (docs/reliability.md#numbers): one number rule for every numeric option of both
CLIs (``sigma2.options`` over ``sigma2.text``): ASCII decimal notation (hexadecimal for addresses),
blanks around it allowed, in range, else a usage error (exit status 2) - `--seconds 1_0` and
Arabic-Indic digits were taken by fly, timing and compare, `--workers 1_0` by sweep.

The fuzz tests hold every numeric option against a strict ASCII parser written here on its own
terms (``reference``): what the option accepts is what that parser gives, what it refuses is a
usage error, and nothing else ever happens (no traceback)."""
from __future__ import annotations

import math

import click
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st

from kss747.cli import cli as kss747_main
from sigma2.cli import main as sigma2_main
from sigma2.options import Count, Real, parse_address

DIGITS, HEX = set("0123456789"), set("0123456789abcdefABCDEF")


def reference(kind: str, text: str):
    """The value a strict ASCII parser gives ``text`` (``kind``: count, real, address), or None
    where it gives none."""
    s = text.strip(" \t")
    if kind == "count":
        return int(s) if s and set(s) <= DIGITS else None
    if kind == "real":
        if not s or not set(s) <= DIGITS | set("+-.eE"):
            return None
        try:
            value = float(s)                    # on this alphabet: decimal notation only
        except ValueError:
            return None
        return value if math.isfinite(value) else None
    for prefix, suffix in (("X'", "'"), ("x'", "'"), ("0x", ""), ("0X", ""), ("", "")):
        if s.startswith(prefix) and s.endswith(suffix) and len(s) > len(prefix + suffix):
            digits = s[len(prefix):len(s) - len(suffix)]
            if set(digits) <= HEX:
                return int(digits, 16)
    return None


def numeric_options():
    """(CLI, command, option, kind, low, high) for every numeric option of both CLIs."""
    found = []
    for cli in (sigma2_main, kss747_main):
        for name, command in cli.commands.items():
            for p in command.params:
                if isinstance(p.type, Count):
                    found.append((cli, name, p.opts[-1], "count", p.type.low, p.type.high))
                elif isinstance(p.type, Real):
                    found.append((cli, name, p.opts[-1], "real", p.type.low, p.type.high))
                elif p.callback is parse_address:
                    found.append((cli, name, p.opts[-1], "address", 0, 0xFFFF))
    return found


OPTIONS = numeric_options()
REQUIRED = {"run": ["absent.img"], "sweep": ["absent.toml"], "link": ["absent.obj", "-o", "x"]}


def test_every_numeric_option_of_both_clis_takes_the_one_rule():
    """No option keeps click's own int or float (which take '1_0' and '١٠'); the list below is
    every numeric option there is."""
    for cli in (sigma2_main, kss747_main):
        for command in cli.commands.values():
            for p in command.params:
                assert not isinstance(p.type, (click.types.IntParamType,
                                               click.types.FloatParamType)), (command.name, p)
    assert sorted((name, option) for _, name, option, *_ in OPTIONS) == [
        ("audit", "--seconds"), ("compare", "--seconds"), ("fly", "--seconds"),
        ("link", "--memory-words"), ("omct", "--scale"), ("omct", "--test"), ("run", "--max"),
        ("run", "--start"), ("run", "--until"), ("sweep", "--workers"), ("timing", "--seconds")]


NUMBER_TEXT = st.one_of(
    st.text(max_size=14),
    st.text(alphabet="0123456789+-.eE_ \t\n٠١٢٣٤٥٦٧٨٩０１xX'abcdefABCDEF", max_size=12),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-10, 10**25).map(str),
    st.sampled_from(["1_0", "١٠", "１０", "+10", " 10 ", "10.", ".5", "1e2", "1E+2", "nan",
                     "inf", "0x10", "X'10'", "ﬀ", "²", "10\n", "\u00a010"]))


@settings(max_examples=600, deadline=None)
@given(st.sampled_from(OPTIONS), NUMBER_TEXT)
def test_every_numeric_option_accepts_what_a_strict_ascii_parser_gives(option, text):
    """Parsing only (``make_context``): the value or a usage error."""
    cli, name, flag, kind, low, high = option
    command = cli.commands[name]
    args = [*REQUIRED.get(name, []), flag, text]
    expected = reference(kind, text)
    try:
        ctx = command.make_context(name, args)
    except click.UsageError as error:
        assert error.exit_code == 2
        assert expected is None or not low <= expected <= high, (flag, text, error)
        return
    param = next(p for p in command.params if p.opts[-1] == flag)
    value = ctx.params[param.name]
    if param.multiple:                       # omct --test N, repeatable: given once here
        (value,) = value
    assert expected is not None and low <= expected <= high, (flag, text, value)
    assert value == expected and type(value) is (float if kind == "real" else int)


CHEAP = {"fly": ["fly", "--scenario", "nope"], "timing": ["timing", "--scenario", "nope"],
         "compare": ["compare", "--scenario", "nope"], "sweep": ["sweep", "absent.toml"],
         "run": ["run", "absent.img"], "link": ["link", "absent.obj", "-o", "-"],
         "omct": ["omct", "--plot", "absent-directory"],
         "audit": ["audit", "--scenario", "nope"]}
"""Command lines that fail (exit status 1) right after their options are parsed."""


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(OPTIONS), NUMBER_TEXT)
def test_a_numeric_option_at_the_command_line_is_a_usage_error_or_runs_on(tmp_path_factory,
                                                                          option, text):
    """The whole command: exit status 2 exactly when the strict parser refuses the value (or
    it is out of range), else the command goes on (and fails on its missing input: 1); never
    a traceback."""
    cli, name, flag, kind, low, high = option
    expected = reference(kind, text)
    result = CliRunner().invoke(cli, [*CHEAP[name], flag, text])
    assert isinstance(result.exception, SystemExit), result.exception
    assert "Traceback" not in result.output
    usage = expected is None or not low <= expected <= high
    assert result.exit_code == (2 if usage else 1), (flag, text, result.output)


@pytest.mark.parametrize("command", [["fly", "--scenario", "rest"],
                                     ["timing", "--scenario", "rest"],
                                     ["compare", "--scenario", "rest"]])
@pytest.mark.parametrize("value", ["1_0", "١٠", "۱۰", "１０", "1\u00a0"])
def test_seconds_like_1_0_or_arabic_indic_digits_are_refused_by_every_command(command, value):
    """The reproducers: `--seconds 1_0` flew 10 s; Arabic-Indic (and Persian, full-width)
    digits were taken as digits."""
    result = CliRunner().invoke(kss747_main, [*command, "--seconds", value])
    assert result.exit_code == 2 and "is not a decimal number" in result.output, result.output
    assert "peak" not in result.output and "Traceback" not in result.output


@pytest.mark.parametrize("value", ["1_0", "١", "2.0", "0", "1025"])
def test_workers_takes_a_decimal_count_only(tmp_path, value):
    spec = tmp_path / "s.toml"
    spec.write_text('scenarios = ["rest"]\nseconds = 0.1\n')
    result = CliRunner().invoke(kss747_main, ["sweep", str(spec), "--workers", value])
    assert result.exit_code == 2 and "runs of" not in result.output, result.output
