"""Sigma 2 machine state: memory, the register block, indicators and counters (docs/isa.md#state).

All state lives in numpy arrays so that the reference interpreter (``cpu.py``) and the compiled
one (``fast.py``) work on the very same storage:

- ``mem``: uint16[memory_words], addresses 0..memory_words-1 (address arithmetic is mod 2^16);
- ``regs``: uint16[8] in block order Z P L T X1 X2 E A (Z is always 0);
- ``flags``: int64[2] = OV, C;
- ``counts``: int64[N_COUNTERS], indexed by ``state.Counter``: instructions, memory cycles,
  MULs, DIVs, shift positions (the inputs of the timing model, ``timing.py``);
- ``profile``: None, or after ``enable_profile()`` int64[memory_words, N_COUNTERS], the same
  counts by instruction address (per-range time accounting, ``timing.range_microseconds``);
- ``events``: None, or with the profile int64[memory_words, N_EVENTS]: by instruction address,
  the instructions whose own result set OV and the shifts that lost significant bits
  (``semantics.EVENTS``, counted by the reference, the compiled interpreter and the translated
  code alike).

These are the raw arrays, under numpy's rules (``m.regs[7] = 70000`` raises, but a float is
truncated and a numpy integer of another type wraps). The methods and properties check their
arguments instead (``sigma2.checks``): a word is an int 0..FFFF, an address lies in memory, and
anything else raises ``ArgumentError`` / ``ArgumentTypeError`` before the state changes.
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np

from sigma2 import checks, cpu, interrupts, isa, job, semantics
from sigma2.errors import ArgumentError
from sigma2.image import Image, read_image
from sigma2.state import (
    MAX_BUDGET,
    N_COUNTERS,
    N_FLAGS,
    Counter,
    Counts,
    Flag,
    Snapshot,
    StopReason,
)
from sigma2.timing import DEFAULT_TIMING, TimingModel

DEFAULT_BUDGET_FAST = 100_000_000
"""``run(fast=True)``'s instruction budget when none is given: at most about half a second,
at the ~200 M instructions/s of the compiled interpreter (tools/bench/mips.py); a run that goes
on translated (``sigma2.tiers``) takes much less, and a loaded machine longer."""
DEFAULT_BUDGET_REFERENCE = 1_000_000
"""``run(fast=False)``'s instruction budget when none is given (a few seconds)."""
DEFAULT_TRANSLATE_AFTER = 2_000_000
"""Instructions a machine runs in the compiled interpreter before its fast runs go on in
translated code (about 10 ms; ``sigma2.tiers``): the default of ``translate_after``."""

DirectHandler = Callable[["Machine"], None]
"""A handler for one direct-control code: called with P already advanced past the RD/WD."""


class Machine:
    """One Sigma 2. ``Machine(memory_words=isa.MEMORY_WORDS)`` (65536); see the module docstring
    for the arrays. ``timing``: the model ``microseconds`` uses; ``translate_after``: the tier
    policy of the fast path (``sigma2.tiers``), the instructions the machine runs in the compiled
    interpreter before it goes on in translated code (0: at once; ``state.MAX_BUDGET``: never)."""

    def __init__(self, memory_words: int = isa.MEMORY_WORDS,
                 timing: TimingModel = DEFAULT_TIMING,
                 translate_after: int = DEFAULT_TRANSLATE_AFTER):
        memory_words = checks.integer(memory_words, "memory_words", 1, isa.WORD_MASK + 1)
        self.memory_words = memory_words
        """The memory size in words (fixed: ``mem`` is never replaced, only written)."""
        self.timing = timing
        self.translate_after = translate_after
        self.mem = np.zeros(memory_words, dtype=np.uint16)
        self.regs = np.zeros(8, dtype=np.uint16)
        self.flags = np.zeros(N_FLAGS, dtype=np.int64)
        self.counts = np.zeros(N_COUNTERS, dtype=np.int64)
        self.profile: np.ndarray | None = None
        self.events: np.ndarray | None = None
        self.direct_handlers: dict[tuple[int, int], DirectHandler] = {}

    # ------------------------------------------------------------ registers and indicators
    @property
    def timing(self) -> TimingModel:
        """The model ``microseconds`` uses (a ``TimingModel``)."""
        return self._timing

    @timing.setter
    def timing(self, model: TimingModel) -> None:
        self._timing = checks.instance(model, TimingModel, "timing")

    @property
    def translate_after(self) -> int:
        """Instructions run interpreted before the fast path translates (an int 0..MAX_BUDGET,
        counted by ``counts``)."""
        return self._translate_after

    @translate_after.setter
    def translate_after(self, instructions: int) -> None:
        self._translate_after = checks.integer(instructions, "translate_after", 0, MAX_BUDGET)

    @property
    def p(self) -> int:
        return int(self.regs[isa.P])

    @p.setter
    def p(self, value: int) -> None:
        self.regs[isa.P] = checks.word(value, "p")

    @property
    def ov(self) -> int:
        return int(self.flags[Flag.OV])

    @ov.setter
    def ov(self, value: int) -> None:
        self.flags[Flag.OV] = checks.indicator(value, "ov")

    @property
    def c(self) -> int:
        return int(self.flags[Flag.C])

    @c.setter
    def c(self, value: int) -> None:
        self.flags[Flag.C] = checks.indicator(value, "c")

    @property
    def instructions(self) -> int:
        return int(self.counts[Counter.INSTRUCTIONS])

    @property
    def cycles(self) -> int:
        """Memory cycles executed so far (docs/isa.md#cycles)."""
        return int(self.counts[Counter.CYCLES])

    @property
    def totals(self) -> Counts:
        """The counters so far, by name."""
        return Counts.from_array(self.counts)

    @property
    def microseconds(self) -> float:
        """Emulated time so far under ``self.timing``."""
        return self.timing.microseconds(self.counts)

    def enable_profile(self) -> None:
        """Start (or restart from zero) counting per instruction address: ``profile`` and
        ``events``."""
        self.profile = np.zeros((self.memory_words, N_COUNTERS), dtype=np.int64)
        self.events = np.zeros((self.memory_words, semantics.N_EVENTS), dtype=np.int64)

    def register(self, name: str) -> int:
        """A register by its assembler name (Z P L T X B E A, X1 / X2 or 0-7, either case)."""
        return int(self.regs[checks.register(name)])

    def set_register(self, name: str, value: int) -> None:
        """Set a register (named as for ``register``) to a word 0..FFFF; Z only to 0."""
        number = checks.register(name)
        value = checks.word(value, f"register {name}")
        if number == isa.Z and value:
            raise ArgumentError(f"register Z is always 0, not {value:04X}")
        self.regs[number] = value

    def on_direct(self, op: str, code: int, handler: DirectHandler) -> None:
        """Register ``handler`` for ``RD X'code'`` or ``WD X'code'`` (``op`` = "RD" or "WD",
        ``code`` 0..FF)."""
        if checks.text(op, "op") not in ("RD", "WD"):
            raise ArgumentError(f"op must be 'RD' or 'WD', not {op!r}")
        code = checks.integer(code, "code", 0, 0xFF)
        checks.callable_(handler, "handler")
        opcode = isa.CLASS_BY_MNEMONIC[op].op
        if (opcode, code) == (isa.OP_RD, isa.DIRECT_RESET_OV):
            raise ArgumentError("RD X'C0' (reset overflow) is built in")
        if isa.is_smp((opcode << 12) | code):
            raise ArgumentError(f"RD X'{code:02X}' is SMP: {isa.SMP_NOT_MODELLED}")
        self.direct_handlers[(opcode, code)] = handler

    # ------------------------------------------------------------ loading and snapshots
    def load_words(self, address: int, words) -> None:
        """Store ``words`` (a list, tuple or 1-D integer array of words 0..FFFF) from
        ``address`` on; they must fit in memory."""
        address = checks.address(address, "address", self.memory_words)
        words = checks.words(words, "words")
        if address + len(words) > self.memory_words:
            raise ArgumentError(f"{len(words)} words from {address:04X} do not fit in memory "
                                f"(0..{self.memory_words - 1:04X})")
        self.mem[address:address + len(words)] = words

    def load_image(self, path: str | Path) -> Image:
        """Load an image file (``sigma2.image``: ``LLLL WWWW`` lines, ``* entry LLLL``) and
        return it (``.cells``, ``.entry``, ``.start``). The whole file is checked before memory
        changes; a bad line raises ``SourceError``."""
        image = read_image(checks.path(path, "path"), self.memory_words)
        for address, word in image.cells:
            self.mem[address] = word
        return image

    def snapshot(self) -> Snapshot:
        """A copy of the whole state (for comparisons and restores)."""
        return Snapshot(self.mem.copy(), self.regs.copy(), self.flags.copy(), self.counts.copy())

    def restore(self, snap: Snapshot) -> None:
        """Put back a ``snapshot()`` of a machine of the same memory size (the whole snapshot is
        checked first: a ``Snapshot`` whose arrays have the shapes and ranges of this machine's)."""
        checks.instance(snap, Snapshot, "restore() argument")
        mem = checks.words(snap.mem, "snapshot mem")
        if len(mem) != self.memory_words:
            raise ArgumentError(f"a snapshot of {len(mem)} words does not fit a machine of "
                                f"{self.memory_words} words")
        regs = checks.words(snap.regs, "snapshot regs", len(self.regs))
        if regs[isa.Z]:
            raise ArgumentError(f"snapshot regs: Z is always 0, not {regs[isa.Z]:04X}")
        flags = checks.words(snap.flags, "snapshot flags", N_FLAGS)
        for name, bit in zip(Flag, flags):
            checks.indicator(bit, f"snapshot flag {name.name}")
        counts = checks.counts(snap.counts, "snapshot counts")
        self.mem[:], self.regs[:], self.flags[:], self.counts[:] = mem, regs, flags, counts

    # ------------------------------------------------------------ execution
    def step(self) -> None:
        """Execute one instruction with the reference interpreter (raises ``MachineFault``)."""
        cpu.step(self)

    def run(self, until: int | None = None, max_instructions: int | None = None,
            fast: bool = True, on_step: Callable[[int, int | None], None] | None = None
            ) -> StopReason:
        """Run until P reaches ``until`` (checked before each instruction but the first) or
        ``max_instructions`` have executed; a machine fault raises ``MachineFault``.

        A run is always bounded, so that a runaway program cannot hang the caller:
        ``max_instructions=None`` means ``DEFAULT_BUDGET_FAST`` (10^8, at most about half a
        second) on the fast path and ``DEFAULT_BUDGET_REFERENCE`` (10^6, a few seconds) on the
        reference one, and a run that spends it returns ``StopReason.BUDGET``. Ctrl-C (SIGINT)
        raises ``KeyboardInterrupt`` within a fraction of a second, at an instruction boundary
        (``sigma2.interrupts``). ``on_step(p, word)``, a tracer called after each instruction
        with its address and word (None if P was outside memory), needs the reference
        interpreter (``fast=False``).
        """
        until, max_instructions = _run_arguments(until, max_instructions, fast, on_step)
        if max_instructions is None:
            max_instructions = DEFAULT_BUDGET_FAST if fast else DEFAULT_BUDGET_REFERENCE
        with interrupts.deferred() as check:
            if fast:
                from sigma2 import tiers  # numba is imported for a fast run only (jit.py)
                status = tiers.drive(self, job.single_run(self, until, max_instructions), check)
                return StopReason.BREAKPOINT if status == job.STATUS_DONE else StopReason.BUDGET
            return self._run_reference(until, max_instructions, on_step, check)

    def _run_reference(self, until: int | None, budget: int, on_step, check) -> StopReason:
        """``cpu.run_reference`` in chunks of ``interrupts.REFERENCE_CHUNK`` steps, with an
        interrupt check between two (a chunk that ends on the breakpoint says BREAKPOINT: it
        tests the breakpoint before its budget)."""
        executed = 0
        while True:
            if executed >= budget:
                return StopReason.BUDGET
            chunk = min(interrupts.REFERENCE_CHUNK, budget - executed)
            if cpu.run_reference(self, until, chunk, on_step) is StopReason.BREAKPOINT:
                return StopReason.BREAKPOINT
            executed += chunk
            check()


def _run_arguments(until, max_instructions, fast, on_step) -> tuple[int | None, int | None]:
    """``run``'s arguments checked: ``until`` None or an address 0..FFFF, ``max_instructions``
    None or an int 0..MAX_BUDGET, ``fast`` a bool, ``on_step`` None or callable (and then
    ``fast=False``)."""
    if until is not None:
        until = checks.address(until, "until")
    if max_instructions is not None:
        max_instructions = checks.integer(max_instructions, "max_instructions", 0, MAX_BUDGET)
    if on_step is not None:
        checks.callable_(on_step, "on_step")
        if checks.flag(fast, "fast"):
            raise ArgumentError("run(on_step=...) traces the reference interpreter: "
                                "pass fast=False")
    else:
        checks.flag(fast, "fast")
    return until, max_instructions
