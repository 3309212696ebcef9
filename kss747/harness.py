"""Flying the KSS image: scenario -> input words -> frame runner -> ``Flight`` (ARCHITECTURE
"The flight, as data"). Nothing downstream re-runs the machine.

``fly(scenario, seconds)`` flies a scenario on a fresh machine loaded with the image
(``kss747.image``: ``build_image``, ``FRAME_START``, ``FRAME_END``, re-exported here);
``input_words`` gives exactly what is written before each frame; ``fly_words`` runs given
words through the frame protocol. The flight record is ``kss747.flight.Flight``; saving it
(``columns``, ``metadata`` in ``kss747.flight``; ``npz_bytes``, ``csv_text``) is
``kss747.flight_files``; both are re-exported here.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from kss747 import achieved as ach
from kss747 import catalog, checks
from kss747 import image as image_module
from kss747 import platform as pf
from kss747 import variables as V
from kss747.flight import Flight, cab_specific_force, columns, metadata, motion_poses
from kss747.flight_files import csv_text, npz_bytes
from kss747.image import (
    ASM_DIR,
    PLACEMENTS,
    KssImage,
    build_image,
    link_sources,
    source_files,
    symbol_addresses,
)
from kss747.scenarios import History, Scenario, check_history, check_seconds, frame_times
from sigma2 import Machine
from sigma2.errors import MachineFault
from sigma2.frames import FrameBudgetExceeded, FrameRun, run_frames
from sigma2.machine import DEFAULT_TRANSLATE_AFTER
from sigma2.state import MAX_BUDGET

__all__ = ["ASM_DIR", "BUDGET_PER_FRAME", "CHUNK_FRAMES", "FAST_SECOND_FRAMES",
           "FRAME_END", "FRAME_START",                    # noqa: F822 (module __getattr__)
           "Flight", "KssImage", "PLACEMENTS", "REFERENCE_CHUNK_FRAMES",
           "build_image", "cab_specific_force", "columns", "csv_text", "encode", "fly",
           "fly_words", "input_words", "link_sources", "metadata", "motion_poses", "npz_bytes",
           "shows_progress", "source_files", "symbol_addresses"]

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
    frame = image_module.frame_addresses()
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
    from sigma2 import tiers  # deferred: numba is imported only for a fast flight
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


def __getattr__(name: str) -> int:
    """``FRAME_START`` / ``FRAME_END`` (``kss747.image``), computed from the link on first use."""
    return getattr(image_module, name)
