"""``kss747 cache``: where the flight cache (``kss747.aircraft.cache``) and the translation
cache (``sigma2.translate``) are, what they hold, their size and limit, and clearing them.

Both are surveyed as they are (``sigma2.cache_entries``: nothing is made, no use recorded);
``report`` gives one dict per cache (the ``--json`` form), ``format_report`` the text, and
``clear_cache`` removes a cache's entries (its leftovers of killed writers too) and nothing else
that lies in its directory.
"""
from __future__ import annotations

import datetime
import os
import re
import warnings
from collections.abc import Callable
from dataclasses import dataclass

from kss747.aircraft import cache as flights
from kss747.errors import OutputError
from sigma2 import cache_entries, translate
from sigma2.cache_entries import Survey, format_size
from sigma2.errors import CacheWarning, SettingError, SourceError


@dataclass(frozen=True)
class Kind:
    """One cache: its name, the variables that place it and bound it, how its entries are
    named, its default limit."""
    name: str
    key: str
    variable: str
    limit_variable: str
    directory: Callable[[], object]
    limit: Callable[[], int]
    entry: re.Pattern
    default: int


FLIGHTS = Kind("flight cache", "flight_cache", "KSS747_CACHE", flights.LIMIT_VARIABLE,
               flights.cache_dir, flights.size_limit, flights.ENTRY, flights.LIMIT)
TRANSLATIONS = Kind("translation cache", "translation_cache", "SIGMA2_TRANSLATE_DIR",
                    translate.LIMIT_VARIABLE, translate.cache_directory, translate.cache_limit,
                    translate.ENTRY, translate.LIMIT)
KINDS = (FLIGHTS, TRANSLATIONS)


def _where(kind: Kind) -> str:
    try:
        return str(kind.directory())
    except RuntimeError:                 # Path.home(): no home directory
        raise OutputError(f"the {kind.name}: no home directory to put it in (set "
                          f"{kind.variable})") from None


def _survey(kind: Kind) -> Survey:
    try:
        return cache_entries.survey(_where(kind), kind.entry)
    except SourceError as exc:
        raise OutputError(f"the {kind.name}: {exc}") from None


def _limit(kind: Kind) -> int:
    """The cache's limit; a bad translation limit is a warning (the translator then uses the
    default, ``translate._keep``), a bad flight limit an ``OutputError`` (as for ``fly``)."""
    try:
        return kind.limit()
    except SettingError as exc:
        warnings.warn(f"{exc}; the default {format_size(kind.default)} is used", CacheWarning)
        return kind.default


def _when(seconds: float) -> str:
    return datetime.datetime.fromtimestamp(seconds).astimezone().isoformat(timespec="seconds")


def _entry(kind: Kind, survey: Survey, entry) -> dict:
    item = {"file": entry.name, "bytes": entry.size, "last_use": _when(entry.last_use)}
    if kind is FLIGHTS:
        item.update(flights.describe_entry(survey.directory, entry.name))
    return item


def report(kind: Kind, listed: bool) -> dict:
    """The cache ``kind`` as it is: ``directory``, ``set_by`` (its variable, or None: the
    default place), ``exists``, ``refused`` (why it is not used, or None), ``entries``,
    ``bytes``, ``limit_bytes``, ``limit_set_by``, ``leftovers``, ``other_files``; with
    ``listed`` also ``list``, each entry least recently used first (``_entry``)."""
    survey, limit = _survey(kind), _limit(kind)
    out = {"directory": survey.directory,
           "set_by": kind.variable if os.environ.get(kind.variable) else None,
           "exists": survey.exists, "refused": survey.refused, "entries": len(survey.entries),
           "bytes": survey.size, "limit_bytes": limit,
           "limit_set_by": kind.limit_variable if os.environ.get(kind.limit_variable) else None,
           "leftovers": len(survey.leftovers), "other_files": survey.others}
    if listed:
        out["list"] = [_entry(kind, survey, e) for e in survey.entries]
    return out


def clear_cache(kind: Kind) -> dict:
    """Remove every entry (and leftover) of the cache ``kind``: ``directory``, ``removed``
    (files), ``bytes`` removed, and what is left (``other_files``, ``entries``: written
    meanwhile by another process)."""
    where = _where(kind)
    try:
        removed = cache_entries.clear(where, kind.entry)
    except SourceError as exc:
        raise OutputError(f"the {kind.name}: {exc}") from None
    after = _survey(kind)
    return {"directory": after.directory, "exists": after.exists, "removed": len(removed),
            "bytes": sum(e.size for e in removed), "entries": len(after.entries),
            "other_files": after.others}


def _plural(n: int, word: str, words: str | None = None) -> str:
    return f"{n:,} {word if n == 1 else words or word + 's'}"


def _params(params: dict) -> str:
    return ", ".join(f"{k}={v}" for k, v in params.items()) or "-"


def _listing(kind: Kind, items: list[dict]) -> list[str]:
    if kind is TRANSLATIONS:
        return [f"    {i['last_use'][:19].replace('T', ' ')}  {format_size(i['bytes']):>8s}  "
                f"{i['file']}" for i in items]
    lines = [f"    {'last use':19s}  {'size':>8s}  {'duration':>8s}  {'scenario':11s} "
             "parameters"]
    for i in items:
        head = f"    {i['last_use'][:19].replace('T', ' ')}  {format_size(i['bytes']):>8s}  "
        if "damaged" in i:
            lines.append(head + f"{'?':>8s}  damaged: {i['damaged']} (removed at the next "
                                "eviction or --clear)")
            continue
        stale = "" if i["current"] else "  (stale: an older program or jsbsim; never read)"
        lines.append(head + f"{i['seconds']:>6g} s  {i['scenario']:11s} "
                            f"{_params(i['params'])}{stale}")
    return lines


def format_report(kind: Kind, r: dict) -> str:
    """The text of ``report(kind, ...)``."""
    placed = f"${kind.variable}" if r["set_by"] else f"default; ${kind.variable} unset"
    lines = [f"{kind.name}: {r['directory']} ({placed})"]
    limit = (f"at most {format_size(r['limit_bytes'])} ("
             + (f"${kind.limit_variable}" if r["limit_set_by"]
                else f"default; ${kind.limit_variable} unset")
             + "); the least recently used go first")
    if not r["exists"]:
        lines.append(f"  not made yet: no entries; {limit}")
        return "\n".join(lines)
    if r["refused"]:
        lines.append(f"  NOT USED: {r['refused']} (a cache must be private to its user)")
    lines.append(f"  {_plural(r['entries'], 'entry', 'entries')}, {format_size(r['bytes'])} "
                 f"of {limit}")
    if r["leftovers"]:
        lines.append(f"  {_plural(r['leftovers'], 'leftover')} of interrupted writes "
                     "(removed at the next eviction or --clear)")
    if r["other_files"]:
        lines.append(f"  {_plural(r['other_files'], 'other file')} in the directory, left "
                     f"as {'it is' if r['other_files'] == 1 else 'they are'}")
    if "list" in r:
        lines += _listing(kind, r["list"])
    return "\n".join(lines)


def format_cleared(kind: Kind, c: dict) -> str:
    """The text of ``clear_cache(kind)``."""
    if not c["exists"]:
        return f"{kind.name}: {c['directory']} does not exist: nothing to remove"
    text = (f"{kind.name}: removed {_plural(c['removed'], 'file')} "
            f"({format_size(c['bytes'])}) from {c['directory']}")
    if c["entries"]:
        text += f"; {c['entries']:,} written meanwhile by another process"
    if c["other_files"]:
        text += (f"; {_plural(c['other_files'], 'other file')} left as "
                 f"{'it is' if c['other_files'] == 1 else 'they are'}")
    return text
