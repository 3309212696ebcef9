"""The per-source-line profile of a flight (``kss747 timing --listing``): the Appendix-B
listing of each program with its executions and microseconds per frame per line."""
from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from kss747.audit.lines import annotated
from kss747.errors import TimingReportError
from sigma2.asm import assemble_file, module_name
from sigma2.state import Counter
from sigma2.timing import TimingModel


def listing_profile(assembly, bases: Mapping[str, int], profile: np.ndarray,
                    model: TimingModel, frames: int) -> str:
    """The listing of an error-free ``sigma2.asm`` assembly (Appendix B layout) with, before
    each row that holds a word, the executions of its address over the flight and its modelled
    us per frame; ``bases`` maps each CSECT to its load address. A statement prints one row per
    word (at least one), so rows and words are walked together, each row's location column
    checked against its word."""
    if assembly.errors:
        raise TimingReportError(f"{assembly.file}: the assembly has errors; no profile")

    def note(address: int) -> str:
        counts = profile[address]
        return f"{counts[Counter.INSTRUCTIONS]:9d} {model.microseconds(counts) / frames:11.3f}"
    header = (f"{'EXECS':>9} {'US/FRAME':>11} | executions over {frames} frames and modelled us "
              f"per frame; {model.describe()}")
    return header + "\n" + annotated(assembly, bases, note, 21)


def program_listings(sources: Sequence[str], sections: Mapping[str, tuple[int, int]],
                     profile: np.ndarray, model: TimingModel, frames: int) -> str:
    """``listing_profile`` of every source whose module is one of ``sections`` (the image's
    CSECTs: MAINMN1, MAINMN2, LOOKY, EXEC), in the order of ``sections``, each headed by its
    name and total us per frame."""
    by_module = {module_name(path): path for path in sources}
    parts = []
    for name, (first, last) in sections.items():
        if name not in by_module:
            continue
        assembly = assemble_file(by_module[name])
        us = model.microseconds(profile[first:last + 1].sum(axis=0)) / frames
        head = (f"==== {name} ({Path(by_module[name]).name}), {first:04X}-{last:04X}: "
                f"{us:.1f} us per frame")
        parts.append(head + "\n" + listing_profile(assembly, {name: first}, profile, model,
                                                   frames))
    return "\n".join(parts)
