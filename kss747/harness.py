"""The linked KSS B-747 image and the frame protocol: an open API for any Sigma 2.

``build_image()`` assembles every source shipped in the package (``asm/*.asm``: the 1975
MAINMN1, MAINMN2 and motion X-REF block; ``asm/reconstructed/*.asm``: our EXT. X-REF, FLIGHT
INT. X-REF, the LOOKY sine/cosine routines and the executive) with ``sigma2.asm``, links them
at ``PLACEMENTS`` exactly as ``sigma2 link`` does, and returns a frozen ``KssImage``:

- ``memory``: uint16[65536], read-only: the image before frame 0 (unlinked words are 0);
- ``symbols``: name -> address/value of every symbol of every module and X-REF file (labels,
  EQUs, DEFs; relocatable ones at their linked address). A name that several modules define
  with different values (only ``BIT4&8``: MAINMN1's and MAINMN2's own DATA X'0880') has no bare
  entry; it is there once per definer as ``MODULE.NAME`` (``MAINMN1.BIT4&8``);
- ``sections``: CSECT name -> (first, last) address: MAINMN1, MAINMN2, LOOKY, EXEC;
- ``entry``: the executive's entry (``FRAME_START``).

The frame protocol (asm/reconstructed/EXEC.asm): before each frame write the input words (and
ACTFLG04, DISOP075), set P = ``FRAME_START`` and run until P = ``FRAME_END``. The other registers
and indicators carry over from the previous frame (all zero before frame 0); the results do not
depend on them. ``FRAME_START`` and ``FRAME_END`` are module attributes computed from the link's
symbols (EXEC, FRAMEEND) on first use.

The sources are package data (``kss747/asm`` is the repository's ``asm/`` directory), so this
works from an installed wheel and from any working directory. The image is built once per
process (``functools.lru_cache``). Assembly or link errors raise ``ImageBuildError`` with every
located message.
"""
from __future__ import annotations

import functools
import io
import json
import tempfile
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Callable, Mapping

import numpy as np

from kss747 import achieved as ach
from kss747 import catalog, channels, checks, flight_plots, notebook
from kss747 import platform as pf
from kss747 import variables as V
from kss747.errors import ImageBuildError
from kss747.frame import FRAME_S
from kss747.scenarios import (AIRCRAFT_KEYS, History, Scenario, check_history, check_seconds,
                              frame_times)
from sigma2 import Machine, isa
from sigma2.asm import assemble_file
from sigma2.asm.linker import link
from sigma2.asm.objfile import object_text, read_object
from sigma2.asm.symbols import ORIGIN_EXTERNAL
from sigma2.errors import ArgumentError, ArgumentTypeError, MachineFault
from sigma2.frames import FrameBudgetExceeded, FrameRun, run_frames
from sigma2.machine import DEFAULT_TRANSLATE_AFTER
from sigma2.state import MAX_BUDGET
from sigma2.timing import DEFAULT_TIMING, TimingModel

__all__ = ["ASM_DIR", "BUDGET_PER_FRAME", "CHUNK_FRAMES", "FAST_SECOND_FRAMES", "FRAME_END",
           "FRAME_START", "Flight", "KssImage", "PLACEMENTS", "REFERENCE_CHUNK_FRAMES",
           "build_image", "cab_specific_force", "columns", "csv_text", "encode", "fly",
           "fly_words", "input_words", "link_sources", "metadata", "motion_poses", "npz_bytes",
           "shows_progress", "source_files", "symbol_addresses"]

ASM_DIR = Path(__file__).resolve().parent / "asm"
"""The assembly sources shipped with the package (the repository's ``asm/``)."""
PLACEMENTS = MappingProxyType({"MAINMN1": 0x2000, "MAINMN2": 0x2400, "LOOKY": 0x2800,
                               "EXEC": 0x3000, "MOTOUT": 0x3100})
"""Load address of each CSECT: clear of the page-zero cells, the flight variables (0800-08FF),
ACTFLG04 (0FE0) and the X-REF block (10A8-10D6)."""


@dataclass(frozen=True)
class KssImage:
    """The linked image before frame 0 (see the module docstring)."""

    memory: np.ndarray                          # uint16[65536], read-only
    symbols: Mapping[str, int]                  # name -> address / value
    sections: Mapping[str, tuple[int, int]]     # CSECT -> (first, last) address
    entry: int                                  # FRAME_START
    sources: tuple[str, ...]                    # the assembled files, in link order


def source_files(asm_dir: Path = ASM_DIR) -> list[Path]:
    """``asm/*.asm`` then ``asm/reconstructed/*.asm``, each sorted by name."""
    asm_dir = Path(checks.path(asm_dir, "asm_dir"))
    files = sorted(asm_dir.glob("*.asm")) + sorted((asm_dir / "reconstructed").glob("*.asm"))
    if not files:
        raise ImageBuildError(f"no assembly sources under {asm_dir}", [])
    return files


def _symbol_table(assemblies, bases: Mapping[str, int]) -> dict[str, int]:
    """Every non-external symbol at its linked value; conflicting names qualified."""
    found: dict[str, dict[int, list[str]]] = {}
    for a in assemblies:
        for name, s in a.symbols.items():
            if s.origin == ORIGIN_EXTERNAL:
                continue
            base = bases[s.value.section] if s.value.section else 0
            found.setdefault(name, {}).setdefault((base + s.value.offset) & isa.WORD_MASK,
                                                  []).append(a.name)
    table: dict[str, int] = {}
    for name, values in found.items():
        if len(values) == 1:
            table[name] = next(iter(values))
            continue
        for value, modules in values.items():
            for module in modules:
                table[f"{module}.{name}"] = value
    return table


def link_sources(files: list[Path], placements: Mapping[str, int] = PLACEMENTS) -> KssImage:
    """Assemble ``files`` (one module each, X-REF files named by their ``*#XREF`` lines) and link
    them at ``placements``; ``ImageBuildError`` on any assembly or link error. ``files``: a
    list of paths; ``placements``: CSECT -> address (``kss747.checks``)."""
    files = [checks.path(f, f"files[{i}]")
             for i, f in enumerate(checks.sequence(files, "files", "paths"))]
    placements = checks.mapping(placements, "placements", "of CSECT -> address")
    assemblies = [assemble_file(str(f)) for f in files]
    errors = [e for a in assemblies for e in a.errors]
    if errors:
        raise ImageBuildError("the KSS sources do not assemble", errors)
    with tempfile.TemporaryDirectory() as tmp:      # the same object-file path as the CLI
        obj = Path(tmp) / "kss.obj"
        obj.write_text(object_text(assemblies), encoding="utf-8")
        modules = read_object(str(obj))
    try:
        image = link(modules, dict(placements), isa.MEMORY_WORDS)
    except (ArgumentError, ArgumentTypeError) as e:
        raise ImageBuildError("the KSS placements do not fit the sources", [e]) from None
    if image.errors or image.warnings:
        raise ImageBuildError("the KSS image does not link cleanly",
                              image.errors + image.warnings)
    if image.entry is None:
        raise ImageBuildError("no module names an entry (END label)", [])
    memory = np.zeros(isa.MEMORY_WORDS, dtype=np.uint16)
    for address, word in image.words.items():
        memory[address] = word
    memory.flags.writeable = False
    sizes = {s.name: s.size for m in modules for s in m.sections if s.kind == "csect"}
    sections = {name: (base, base + sizes[name] - 1) for name, base in image.bases.items()}
    return KssImage(memory, MappingProxyType(_symbol_table(assemblies, image.bases)),
                    MappingProxyType(sections), image.entry, tuple(str(f) for f in files))


@functools.lru_cache(maxsize=1)
def build_image() -> KssImage:
    """The KSS image from the package's sources, built once per process."""
    return link_sources(source_files())


def _frame_addresses() -> dict[str, int]:
    symbols = build_image().symbols
    return {"FRAME_START": symbols["EXEC"], "FRAME_END": symbols["FRAMEEND"]}


def __getattr__(name: str) -> int:
    """``FRAME_START`` / ``FRAME_END``: the executive's entry and frame-end word, from the link."""
    if name in ("FRAME_START", "FRAME_END"):
        return _frame_addresses()[name]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


# ------------------------------------------------------------------------------------------------
# flying frames: scenario -> input words -> frame runner -> Flight (ARCHITECTURE "The flight,
# as data"). Nothing downstream re-runs the machine.
# ------------------------------------------------------------------------------------------------

BUDGET_PER_FRAME = 20_000
"""Instructions one frame may take before the run stops with a typed error (a frame of the
1975 programs takes 670 to 780; with the output program MOTOUT, 1,565 frozen to 2,343 in the
named scenarios)."""
CHUNK_FRAMES = 2_000
"""Frames per frame-runner call on the fast path when a progress callback is given."""
REFERENCE_CHUNK_FRAMES = 100
"""The same on the reference path (about a second of it)."""
FAST_SECOND_FRAMES = 300_000
"""About a second of frames on the fast path, interpreted then translated (a flight-hour,
72,000 frames, takes 0.22 s through ``fly``: tools/bench/kss_mips.py)."""


def shows_progress(frames: int, fast: bool) -> bool:
    """Whether a flight of ``frames`` is expected to take over a second, so that ``kss747 fly``
    shows a progress bar: beyond ``FAST_SECOND_FRAMES`` on the fast path,
    ``REFERENCE_CHUNK_FRAMES`` on the reference one."""
    return frames > (FAST_SECOND_FRAMES if fast else REFERENCE_CHUNK_FRAMES)


@notebook.summarised(notebook.flight_summary)
@dataclass(frozen=True, eq=False)
class Flight:
    """One flight of MAINMN1 + MAINMN2, every frame as data (SI unless named words).

    t          (F,) s, frame k at k * 0.05 s (values are read at the frame's end)
    words      {symbol: uint16[F]} every output and state of ``kss747.variables`` at frame end
    si         {symbol: float64[F]} the same in SI (``variables.to_si``)
    inputs_si  {symbol: float64[F]} the scenario's inputs (``History.si``, before quantisation)
    input_words (addresses int[n], uint16[F, n]): exactly what was written before each frame
    discretes  {name: bool[F]} the scenario's discrete inputs
    legs       (F, 6) m, actuator lengths of ``poses``: the motion output block [MXC, MYC, MZ,
               MYAWC, MPITCHC, MROLLC], heave MZ = MZC + BUMPS (``variables.MOTION_BLOCK``)
    limits     ``kss747.platform.check_limits`` report of those poses
    counts     int64[F, len(range_names), N_COUNTERS] per frame and address range, the
               counters of ``sigma2.state.Counter`` (instructions, cycles, MULs, DIVs, shifts)
    range_names names of the ``counts`` ranges (the image's sections, then "other")
    saturated  {input symbol: bool[F]} frames clipped (only with saturate=True; else all False)
    scenario   the scenario's name; ``meta``: its History.meta; ``history``: the History
    interpreter "reference", "fast" (the compiled interpreter) or "translated" (the compiled
               interpreter, then the translated code: ``sigma2.tiers``); ``memory``:
               uint16[65536] after the last frame
    geometry   the motion base the legs are computed for (``kss747.platform``)
    actuator_legs (F, 6) m, the lengths MOTOUT's actuator words MLEG1..6 command (limited to
               the stroke and the leg speed: ``kss747.motout``)
    achieved   ``kss747.achieved.Achieved``: what the base makes of them (legs, poses, the cab's
               specific force and rates, the frames where a limit acted)
    profile    None, or with ``fly(..., profile=True)`` int64[65536, N_COUNTS]: the same
               counters per instruction address, summed over the flight (``Machine.profile``)
    events     None, or with the profile int64[65536, N_EVENTS]: per instruction address the
               instructions that set OV and the shifts that lost bits (``Machine.events``)
    """

    t: np.ndarray
    words: Mapping[str, np.ndarray]
    si: Mapping[str, np.ndarray]
    inputs_si: Mapping[str, np.ndarray]
    input_words: tuple[np.ndarray, np.ndarray]
    discretes: Mapping[str, np.ndarray]
    legs: np.ndarray
    limits: pf.LimitReport
    counts: np.ndarray
    range_names: tuple[str, ...]
    saturated: Mapping[str, np.ndarray]
    scenario: str
    meta: Mapping[str, object]
    history: History
    interpreter: str
    memory: np.ndarray
    geometry: pf.Geometry
    actuator_legs: np.ndarray
    achieved: ach.Achieved
    profile: np.ndarray | None = None
    events: np.ndarray | None = None

    @property
    def frames(self) -> int:
        return len(self.t)

    @property
    def poses(self) -> np.ndarray:
        """(F, 6) [x, y, z (m), psi, theta, phi (rad)]: the motion output block in SI, the six
        commands with the heave word MZ = MZC + BUMPS (what the legs are computed from)."""
        return motion_poses(self.si)

    @property
    def cab_specific_force(self) -> np.ndarray:
        """(F, 3) m/s^2, the specific force the program gives the cab (``cab_specific_force``)."""
        return cab_specific_force(self.si)

    def frame_us(self, model: TimingModel = DEFAULT_TIMING) -> np.ndarray:
        """(F,) modelled CPU time of each frame, us (all ranges)."""
        return self.range_us(model).sum(axis=1)

    def range_us(self, model: TimingModel = DEFAULT_TIMING) -> np.ndarray:
        """(F, ranges) modelled CPU time per frame per range, us (``model.microseconds``)."""
        return model.microseconds(self.counts)

    def saturated_frames(self) -> dict[str, np.ndarray]:
        """{input symbol: frame numbers} for the inputs that saturated in some frame."""
        return {s: np.flatnonzero(m) for s, m in self.saturated.items() if m.any()}

    def to_dataframe(self):
        """The saved columns (``columns``) as a pandas DataFrame indexed by t (s), the units in
        ``attrs["units"]``, ``metadata`` in ``attrs["meta"]`` (``notebook.dataframe``; needs
        the ``pandas`` extra)."""
        return notebook.dataframe(columns(self), metadata(self))

    def plot(self, path=None, *, window: tuple[float, float] | None = None,
             layout: str = "full"):
        """The flight's matplotlib Figure (``flight_plots.plot_flight``), written to ``path``
        only if one is given."""
        return flight_plots.plot_flight(path, self, window=window, layout=layout)


def motion_poses(si: Mapping[str, np.ndarray]) -> np.ndarray:
    """(F, 6) platform poses [x, y, z (m), psi, theta, phi (rad)] of the motion output block
    (``variables.MOTION_BLOCK``: heave MZ = MZC + BUMPS, the word the motion output program
    reads, Part 2 lines 631-647), from recorded SI values."""
    return np.stack([si[s] for s in V.MOTION_BLOCK], axis=1)


def cab_specific_force(si: Mapping[str, np.ndarray]) -> np.ndarray:
    """(F, 3) m/s^2: the specific force (acceleration minus gravity) the program gives the cab,
    in cab axes: R^T (a - g), a = [MXMDD, MYMDD, MZMDD] (the inertial accelerations after the
    translational washout, from which the position commands are integrated, Appendix A
    section 8) and R = Rz(MYAWSM) Ry(MPITCHSM) Rx(MROLLSM) (the simulator's Euler angles)."""
    acc = np.stack([si["MXMDD"], si["MYMDD"], si["MZMDD"]], axis=1)
    rot = pf.rotation_matrices(si["MYAWSM"], si["MPITCHSM"], si["MROLLSM"])
    return np.einsum("nji,nj->ni", rot, acc - np.array([0.0, 0.0, V.G]))


def _scenario(scenario: Scenario | str) -> Scenario:
    """A ``Scenario`` as given (a str name, a callable history), else
    ``catalog.get(scenario)`` (a name or a file path)."""
    if not isinstance(scenario, Scenario):
        return catalog.get(scenario)
    checks.text(scenario.name, "the scenario's name")
    checks.callable_(scenario.history, "the scenario's history")
    return scenario


def _history(scenario: Scenario, seconds: float) -> History:
    """``scenario``'s history of ``seconds`` (``check_seconds``), checked whole with as many
    frames as asked (``scenarios.check_history``) before anything runs."""
    frames = len(frame_times(check_seconds(seconds)))
    return check_history(scenario.history(seconds), frames,
                         f"the history of scenario {scenario.name!r:.80}")


def symbol_addresses(symbols, image: KssImage | None = None) -> np.ndarray:
    """int64[n]: the linked address of each of ``symbols`` (``variables.address``) in ``image``
    (default ``build_image()``)."""
    image = image or build_image()
    return np.array([V.address(s, image.symbols) for s in symbols], dtype=np.int64)


def encode(history: History, saturate: bool = False, image: KssImage | None = None):
    """A History -> (addresses int[n], words uint16[F, n], saturated {symbol: bool[F]}).

    The n words are ``variables.INPUTS`` in that order: the analogue inputs (range-checked
    against the word and the program's own range, ``variables.program_limits``), BUMPS, then
    the discretes VBOG, VVXBP, ACTFLG04, DISOP075. ``InputRangeError`` unless ``saturate``
    (located at the file and row for a history read from a file, ``History.source``).
    The History is checked whole first (``scenarios.check_history``)."""
    history = check_history(history)
    checks.flag(saturate, "saturate")
    image = checks.optional(image, checks.instance, KssImage, "image") or build_image()
    si, discretes = history.si, history.discretes
    limits = V.program_limits(image.memory, image.symbols)
    discrete_of = {symbol: name for name, (symbol, _, _) in V.DISCRETE_WORDS.items()}
    columns, saturated = [], {}
    for symbol in V.INPUTS:
        if symbol in discrete_of:
            name = discrete_of[symbol]
            columns.append(V.discrete_words(name, discretes[name])[1])
            continue
        try:
            words, clipped = V.to_words(symbol, si[symbol], saturate, limits.get(symbol))
        except V.InputRangeError as exc:       # a file's value: name the file and its row
            where = history.source(exc.frame)
            if where is None:
                raise
            raise exc.at(where) from None
        columns.append(words)
        saturated[symbol] = clipped
    return symbol_addresses(V.INPUTS, image), np.stack(columns, axis=1), saturated


def input_words(scenario: Scenario | str, seconds: float, *, saturate: bool = False):
    """(addresses int[n], words uint16[frames, n]): exactly what the harness writes before each
    frame of ``scenario`` (a Scenario, a catalog name or a scenario file) for ``seconds``."""
    checks.flag(saturate, "saturate")
    addresses, words, _ = encode(_history(_scenario(scenario), seconds), saturate)
    return addresses, words


def _check_options(fast, progress, image, profile, translate_after) -> None:
    """The options of a flight (``kss747.checks``): ``fast`` and ``profile`` bools,
    ``progress`` a callable or None, ``image`` a ``KssImage`` or None, ``translate_after`` an
    int 0..MAX_BUDGET."""
    checks.flag(fast, "fast")
    checks.integer(translate_after, "translate_after", 0, MAX_BUDGET)
    checks.flag(profile, "profile")
    checks.optional(progress, checks.callable_, "progress")
    checks.optional(image, checks.instance, KssImage, "image")


def fly_words(addresses, words, record, *, image: KssImage | None = None, fast: bool = True,
              progress: Callable[[int], None] | None = None, profile: bool = False,
              translate_after: int = DEFAULT_TRANSLATE_AFTER) -> tuple[Machine, FrameRun]:
    """The frame protocol on a fresh machine loaded with ``image`` (default ``build_image()``),
    for any input words (no range check: ``fly`` checks them first).

    Before frame k ``words[k]`` (uint16[F, n]) is written at ``addresses`` (int[n]) and P =
    FRAME_START; the machine runs to FRAME_END (at most ``BUDGET_PER_FRAME`` instructions, else
    ``FrameBudgetExceeded`` naming the frame of the whole flight; a ``MachineFault`` likewise);
    then the words at ``record`` (int[r]) are recorded. Registers and indicators carry over
    from frame to frame (zero before frame 0). The counters are kept per ``image.sections``.
    ``progress(frames_done)`` is called after each chunk of ``CHUNK_FRAMES`` frames
    (``REFERENCE_CHUNK_FRAMES`` on the reference path); ``profile=True`` also counts per
    instruction address (``Machine.profile``); ``translate_after`` is the machine's tier policy
    (``sigma2.tiers``: instructions interpreted before the fast path translates). Returns the
    machine after the last frame and the whole flight's ``FrameRun``. The options are checked
    first (``_check_options``)."""
    _check_options(fast, progress, image, profile, translate_after)
    image = image or build_image()
    machine = Machine(translate_after=translate_after)
    machine.mem[:] = image.memory
    if profile:
        machine.enable_profile()
    frames = len(words)
    step = (CHUNK_FRAMES if fast else REFERENCE_CHUNK_FRAMES) if progress else max(frames, 1)
    frame = _frame_addresses()
    runs = []
    for first in range(0, max(frames, 1), step):      # one (empty) run for 0 frames
        try:
            runs.append(run_frames(machine, frame["FRAME_START"], frame["FRAME_END"], addresses,
                                   words[first:first + step], record, ranges=image.sections,
                                   budget_per_frame=BUDGET_PER_FRAME, fast=fast))
        except FrameBudgetExceeded as exc:      # frame numbers of the whole flight
            raise FrameBudgetExceeded(exc.frame + first, exc.executed, exc.p) from None
        except MachineFault as exc:
            raise exc.in_frame(exc.frame + first) from None
        if progress:
            progress(min(first + step, frames))
    if len(runs) == 1:
        return machine, runs[0]
    return machine, FrameRun(np.concatenate([r.recorded for r in runs]),
                             np.concatenate([r.counts for r in runs]),
                             runs[0].range_names, frames)


def _engine(machine: Machine, fast: bool) -> str:
    """Which engine flew a fresh machine: "reference", "fast", or "translated" once the
    flight went past the machine's ``translate_after`` instructions."""
    if not fast:
        return "reference"
    from sigma2 import tiers                # numba is imported only for a fast flight
    return "translated" if tiers.ran_translated(machine) else "fast"


def fly(scenario: Scenario | str, seconds: float, *, fast: bool = True, saturate: bool = False,
        progress: Callable[[int], None] | None = None, image: KssImage | None = None,
        profile: bool = False, translate_after: int = DEFAULT_TRANSLATE_AFTER) -> Flight:
    """Fly ``scenario`` for ``seconds`` on a fresh machine loaded with ``image`` (default
    ``build_image()``; another image must have its symbols, e.g. one with patched constants).

    The input words of each frame (``encode``: ``InputRangeError`` for a word out of range
    unless ``saturate``) go through the frame protocol (``fly_words``, with ``progress``,
    ``profile`` and ``translate_after``), which records every output and state word at each
    frame end. Arguments are checked before anything runs (``kss747.checks``)."""
    _check_options(fast, progress, image, profile, translate_after)
    checks.flag(saturate, "saturate")
    sc = _scenario(scenario)
    history = _history(sc, seconds)
    image = image or build_image()
    input_at, words, saturated = encode(history, saturate, image)
    machine, run = fly_words(input_at, words, symbol_addresses(V.RECORDED, image), image=image,
                             fast=fast, progress=progress, profile=profile,
                             translate_after=translate_after)
    recorded = run.recorded
    out_words = {s: recorded[:, i] for i, s in enumerate(V.RECORDED)}
    si = V.columns_to_si(V.RECORDED, recorded)
    poses = motion_poses(si)
    geometry = pf.default_geometry()
    limits = pf.check_limits(poses, geometry=geometry)   # its lengths are leg_lengths(poses)
    actuator_legs, achieved = ach.of_words(out_words, image, geometry)
    return Flight(t=history.t, words=out_words, si=si, inputs_si=dict(history.si),
                  input_words=(input_at, words), discretes=dict(history.discretes),
                  legs=limits.lengths.copy(), limits=limits,
                  counts=run.counts, range_names=run.range_names, saturated=saturated,
                  scenario=sc.name, meta=dict(history.meta), history=history,
                  interpreter=_engine(machine, fast), memory=machine.mem.copy(),
                  geometry=geometry, actuator_legs=actuator_legs, achieved=achieved,
                  profile=machine.profile, events=machine.events)


# ------------------------------------------------------------------------------------------------
# a flight as columns with units (kss747 fly --out / --csv)
# ------------------------------------------------------------------------------------------------

def columns(flight: Flight) -> dict[str, tuple[str, np.ndarray]]:
    """Every saved column, name -> (unit, float64[F]): ``t``; the scenario's inputs as
    ``in_<SYMBOL>`` (SI, before quantisation: a saved flight flies again as a scenario file);
    the discretes (0/1); every output and state by symbol (SI, from the recorded words); the
    legs ``leg1``..``leg6`` (m, the float transform of the commands); the commanded cab's
    specific force ``cab_fx``.. (m/s^2, ``cab_specific_force``); the aircraft's channels
    (``scenarios.AIRCRAFT_KEYS`` it has: attitude, rates, accelerations, specific force at the
    pilot's eye and at the program's station ``fx_station``..); what the base achieves
    (``Achieved.columns``). Names and units: ``kss747.channels``."""
    checks.instance(flight, Flight, "flight")
    out = {"t": ("s", flight.t)}
    for s, x in flight.inputs_si.items():
        out[f"in_{s}"] = (V.variable(s).unit, np.asarray(x, float))
    for name, x in flight.discretes.items():
        out[name] = ("1", x.astype(float))
    for s in V.RECORDED:
        out[s] = (V.variable(s).unit, flight.si[s])
    for i in range(6):
        out[f"leg{i + 1}"] = ("m", flight.legs[:, i])
    cab = flight.cab_specific_force
    for i, axis in enumerate("xyz"):
        out[f"cab_f{axis}"] = (channels.unit(f"cab_f{axis}"), cab[:, i])
    for key in AIRCRAFT_KEYS:
        if key in flight.history.aircraft:
            out[key] = (channels.unit(key), np.asarray(flight.history.aircraft[key], float))
    return out | flight.achieved.columns()


def metadata(flight: Flight) -> dict:
    """The run as plain JSON data: scenario and its meta, interpreter, units, scales,
    saturated frames, timing model."""
    checks.instance(flight, Flight, "flight")
    return {
        "program": "KSS B-747 main motion simulation (MAINMN1 + MAINMN2, 1975) on sigma2",
        "scenario": flight.scenario,
        "scenario_meta": {k: _plain(v) for k, v in flight.meta.items()},
        "frames": flight.frames, "frame_s": FRAME_S, "interpreter": flight.interpreter,
        "units": {name: unit for name, (unit, _) in columns(flight).items()},
        "scales": {s: V.variable(s).scale for s in (*V.INPUTS, *V.RECORDED)},
        "saturated_frames": {s: f.tolist() for s, f in flight.saturated_frames().items()},
        "timing_model": DEFAULT_TIMING.describe(),
    }


def _plain(value):
    if isinstance(value, np.generic):
        return value.item()
    plain = (str, int, float, bool, type(None), list, dict)
    return value if isinstance(value, plain) else str(value)


def npz_bytes(flight: Flight) -> bytes:
    """The flight as an NPZ archive: every ``columns`` entry, the raw recorded words as
    ``words_<SYMBOL>`` (uint16), ``input_addresses`` / ``input_words`` (what was written before
    each frame) and ``meta`` (a JSON string, ``metadata``)."""
    arrays = {name: x for name, (_, x) in columns(flight).items()}
    arrays.update({f"words_{s}": w for s, w in flight.words.items()})
    arrays["input_addresses"], arrays["input_words"] = flight.input_words
    arrays["meta"] = np.array(json.dumps(metadata(flight)))
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    return buffer.getvalue()


def csv_text(flight: Flight) -> str:
    """The flight as CSV: a ``# kss747 fly`` line with ``metadata`` as JSON, a ``# units`` line,
    the header of ``columns`` names, one row per frame (floats written exactly, repr)."""
    cols = columns(flight)
    lines = ["# kss747 fly " + json.dumps(metadata(flight)),
             "# units," + ",".join(unit for unit, _ in cols.values()), ",".join(cols)]
    table = np.stack([x for _, x in cols.values()], axis=1)
    lines += [",".join(map(repr, row.tolist())) for row in table]
    return "\n".join(lines) + "\n"
