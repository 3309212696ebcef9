"""The ``sigma2`` command: ``asm | link | dasm | run``.

Library code raises typed errors (``sigma2.errors``); this module alone turns them into one
located message on stderr and a non-zero exit code, never a traceback.
"""
from __future__ import annotations

import functools
import sys
from pathlib import Path

import click

from sigma2 import isa, notices
from sigma2.asm import assemble_file, load_xrefs
from sigma2.asm.linker import link, linked_image_text, map_text, memory_map
from sigma2.asm.listing import listing_text, words_text
from sigma2.asm.objfile import object_text, read_object
from sigma2.disasm import disassemble
from sigma2.errors import Sigma2Error, SourceError, SourceErrors, UsageError, one_line_warnings
from sigma2.image import read_image
from sigma2.machine import Machine
from sigma2.options import Count, parse_address
from sigma2.outputs import OutputSet

PROGRAM = (("the sigma2 package", str(Path(__file__).resolve().parent)),)
"""The program's own files: no output may be one of them (``sigma2.outputs``)."""


def _fails_cleanly(command):
    """Turn a library error into its one located message on stderr and exit status 1 (a
    ``UsageError``: a usage error, exit status 2)."""
    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        try:
            return command(*args, **kwargs)
        except UsageError as error:
            raise click.UsageError(str(error)) from None
        except Sigma2Error as error:
            click.echo(f"error: {error}", err=True)
            sys.exit(1)
        except BrokenPipeError:           # stdout closed by the reader (`| head`): click
            raise                         # exits 1 quietly, as other tools do
        except OSError as error:          # a file, or printing itself (stdout on /dev/full)
            where = error.filename or "standard output"
            click.echo(f"error: {where}: {error.strerror or error}", err=True)
            sys.exit(1)
    return wrapper


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="sigma2-kss747", prog_name="sigma2")
@click.pass_context
def main(ctx: click.Context) -> None:
    """SDS Sigma 2 emulator, assembler and tools (docs/isa.md)."""
    one_line_warnings()          # a refused cache: one line on stderr
    ctx.with_resource(notices.listen(notices.to_terminal))   # "compiling the emulator"


def target_note(word: int, address: int) -> str:
    """For a P-relative word, the absolute address it refers to (a listing aid)."""
    dec = isa.decode(word)
    target = isa.relative_target(dec, address) if dec.defined and dec.mnemonic else None
    return "" if target is None else f"  ; {target:04X}"


@main.command("dasm")
@click.argument("image", type=click.Path(dir_okay=False))
@_fails_cleanly
def dasm_command(image: str) -> None:
    """Disassemble an image file (``LLLL WWWW`` lines)."""
    for address, word in read_image(image).cells:
        line = f"{address:04X} {word:04X}  {disassemble(word):<20}{target_note(word, address)}"
        click.echo(line.rstrip())


def machine_state(m) -> str:
    """The registers P..A and the indicators, as one line."""
    regs = " ".join(f"{name}={int(m.regs[i]):04X}" for i, name in enumerate(isa.REGISTER_NAMES)
                    if i != isa.Z)
    return f"{regs} OV={m.ov} C={m.c}"


RUN_MAX = 10**10
"""``sigma2 run --max`` at most: about a minute on the fast path (Ctrl-C stops it sooner)."""
RUN_DEFAULT = {"fast": 10_000_000, "reference": 1_000_000, "trace": 10_000}
"""``--max`` when none is given: fast path (a fraction of a second), ``--reference`` (a few
seconds), ``--trace`` (lines of output)."""
TRACE_MAX = 1_000_000
"""``--trace`` prints a line per instruction: ``--max`` at most this with ``--trace``."""
INTERRUPTED = 130
"""Exit status after Ctrl-C (128 + SIGINT), as shells report it."""


@main.command("run")
@click.argument("image", type=click.Path(dir_okay=False))
@click.option("--start", callback=parse_address, help="Start address (hex; default: the "
              "image's '* entry' line, else its first address).")
@click.option("--until", callback=parse_address, help="Stop when P reaches this address (hex).")
@click.option("--max", "max_instructions", type=Count(0, RUN_MAX),
              help=f"Instruction budget, at most {RUN_MAX:.0e} [default: "
                   f"{RUN_DEFAULT['fast']:,}; --reference {RUN_DEFAULT['reference']:,}; "
                   f"--trace {RUN_DEFAULT['trace']:,}].")
@click.option("--trace", is_flag=True, help="Print every step (reference interpreter; "
              f"--max at most {TRACE_MAX:,}).")
@click.option("--reference", is_flag=True, help="Use the reference interpreter, not the fast one.")
@_fails_cleanly
def run_command(image, start, until, max_instructions, trace, reference) -> None:
    """Load IMAGE and run it; print why it stopped, the registers, indicators and timing.
    Ctrl-C stops the run at an instruction boundary, prints the state and exits with 130."""
    path = "trace" if trace else "reference" if reference else "fast"
    if max_instructions is None:
        max_instructions = RUN_DEFAULT[path]
    if trace and max_instructions > TRACE_MAX:
        raise click.BadParameter(f"--trace prints a line per instruction: at most "
                                 f"{TRACE_MAX:,}, not {max_instructions:,}", param_hint="--max")
    m = Machine()
    loaded = m.load_image(image)
    m.p = start if start is not None else loaded.start
    try:
        if trace:
            def echo_step(p: int, word: int) -> None:
                click.echo(f"{p:04X} {word:04X}  {disassemble(word):<20} {machine_state(m)}")
            reason = m.run(until=until, max_instructions=max_instructions, fast=False,
                           on_step=echo_step)
        else:
            reason = m.run(until=until, max_instructions=max_instructions, fast=path == "fast")
        click.echo(f"stopped: {reason.value} at P={m.p:04X}")
    except KeyboardInterrupt:
        click.echo(f"interrupted (Ctrl-C) at P={m.p:04X}, between two instructions")
        run_summary(m)
        sys.exit(INTERRUPTED)
    run_summary(m)


def run_summary(m) -> None:
    """The registers and indicators, then the counters and the modelled time."""
    click.echo(machine_state(m))
    click.echo(f"{m.instructions} instructions, {m.cycles} memory cycles, "
               f"{m.microseconds:.1f} us ({m.timing.describe()})")


def report_errors(errors) -> None:
    """Print located errors, one ``file:line:column: message`` line each, on stderr."""
    for error in errors:
        click.echo(str(error), err=True)


def report_warnings(warnings) -> None:
    """Print located warnings, ``file:line:column: warning: message``, on stderr."""
    for line in dict.fromkeys(f"{w.file}:{w.line}:{w.column}: warning: {w.message}"
                              for w in warnings):
        click.echo(line, err=True)


@main.command("asm")
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("-x", "--xref", "xrefs", multiple=True, type=click.Path(dir_okay=False),
              help="X-REF definitions file (repeatable): its absolute symbols are known to the "
                   "program, flagged X.")
@click.option("--listing", type=click.Path(dir_okay=False, allow_dash=True),
              help="Write the Appendix-B listing (with symbol table) to PATH or - (stdout).")
@click.option("--words", type=click.Path(dir_okay=False, allow_dash=True),
              help="Write 'SECTION LLLL WWWW' lines to PATH or - (stdout).")
@click.option("-o", "--output", type=click.Path(dir_okay=False),
              help="Write the object file (written only when there are no errors).")
@_fails_cleanly
def asm_command(files, xrefs, listing, words, output) -> None:
    """Assemble FILE... (one module each) against the X-REF files.

    No output may be a file the assembly reads (a FILE, an X-REF file, or one named on a
    ``*#XREF`` line) or the file of another output; all are checked before anything is written,
    and put in place together at the end (the object file only when there is no error).
    """
    with OutputSet({"--listing": listing, "--words": words, "-o": output}, files + xrefs,
                   PROGRAM) as outputs:
        assemblies = []
        symbols, errors = load_xrefs(list(xrefs), loaded=assemblies)
        xref_count = len(assemblies)
        for path in files:
            try:
                assemblies.append(assemble_file(path, symbols))
                errors += assemblies[-1].errors
            except SourceError as error:  # an unreadable file: the others are still assembled
                errors.append(error)
        outputs.refuse_inputs(path for a in assemblies for path in a.inputs)
        programs = assemblies[xref_count:]
        if listing:
            outputs.write(listing, "".join(listing_text(a) for a in programs))
        if words:
            outputs.write(words, "".join(words_text(a) for a in programs))
        if output and not errors:
            outputs.write(output, object_text(programs))
        outputs.commit()
    report_warnings(w for a in assemblies for w in a.warnings)
    report_errors(errors)
    if errors:
        if output and Path(output).exists():
            click.echo(f"{output}: not written ({len(errors)} error"
                       f"{'' if len(errors) == 1 else 's'}); the file there is from an earlier "
                       "run", err=True)
        sys.exit(1)


def parse_placement(ctx, param, values):
    """``--place NAME=ADDR`` options (ADDR hexadecimal) as a dict."""
    placements = {}
    for value in values:
        name, sep, address = value.partition("=")
        name = name.strip().upper()
        if not sep or not name:
            raise click.BadParameter(f"{value!r} is not NAME=ADDR")
        if name in placements:
            raise click.BadParameter(f"{name} is placed twice")
        placements[name] = parse_address(ctx, param, address)
    return placements


@main.command("link")
@click.argument("objects", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("--place", "placements", multiple=True, callback=parse_placement,
              help="Place CSECT NAME at ADDR (hex), e.g. --place MAINMN1=2000 (repeatable).")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False, allow_dash=True),
              help="The image file to write (LLLL WWWW lines), or - for stdout.")
@click.option("--memory-words", type=Count(1, isa.MEMORY_WORDS), default=isa.MEMORY_WORDS,
              show_default=True,
              help="Memory size the image must fit in.")
@click.option("--map", "map_path", type=click.Path(dir_okay=False, allow_dash=True),
              help="Write the memory map (section, kind, start, end, words, module) to PATH or "
                   "- (stdout).")
@_fails_cleanly
def link_command(objects, placements, output, memory_words, map_path) -> None:
    """Link OBJECT files into a memory image that the machine loads."""
    with OutputSet({"-o": output, "--map": map_path}, objects, PROGRAM) as outputs:
        modules, problems = [], []
        for path in objects:               # every problem of every object file, then stop
            try:
                modules += read_object(path)
            except SourceErrors as error:
                problems += error.errors
            except SourceError as error:
                problems.append(error)
        if problems:
            for problem in problems:
                click.echo(f"error: {problem}", err=True)
            sys.exit(1)
        try:
            image = link(modules, placements, memory_words)
        except ValueError as e:
            raise click.BadParameter(str(e), param_hint="--place") from None
        report_warnings(image.warnings)
        report_errors(image.errors)
        if image.errors:
            sys.exit(1)
        outputs.write(output, linked_image_text(image, list(objects)))
        if map_path:
            outputs.write(map_path, map_text(memory_map(modules, image)))
        outputs.commit()
