"""numba for the compiled engines: the shared kernels made callable from compiled code, and an
on-disk cache stamped with every source compiled in.

Importing this module imports numba (about half a second), which is why ``sigma2`` imports it
only for a fast run (``machine.Machine.run``, ``frames.run_frames``: the engines behind
``tiers``), never at ``import sigma2``.

- ``alu.py``'s kernels, ``semantics.execute``, ``predecode.entry`` and a frame's start and
  end (``job.begin_frame`` / ``end_frame``) are plain Python; here they are registered with
  numba (inlined where the engines call them), so that the interpreter (``fast.py``), the
  block discovery (``blocks.py``), the translator's driver (``translate.py``) and its kernel
  library (``kernels.py``) all compile the same functions.
- ``StampedLocator``: numba stamps a function's cache with its own file only, so an edited
  kernel (``alu.py``, ``semantics.py``, ``isa.py``) or callee (the interpreter, called from
  ``translate.py``) would run stale from it; a file registered here (``register``) has its
  cache stamped with the contents of the files whose code its functions compile in too.
"""
from __future__ import annotations

import hashlib
import sys
from pathlib import Path

from numba.core import caching, event
from numba.extending import register_jitable

from sigma2 import alu, isa, job, notices, predecode, semantics

CACHE_IMPL = getattr(caching, "CacheImpl", None) or caching._CacheImpl   # numba < 0.60: private


class StampedLocator(caching._CacheLocator):
    """Numba's cache of the functions of a registered file (``SOURCES``: the file -> the other
    files whose code is compiled into its functions), stamped also with their contents."""

    SOURCES: dict[Path, tuple[Path, ...]] = {}
    INNER = tuple(CACHE_IMPL._locator_classes)

    def __init__(self, inner, sources: tuple[Path, ...]):
        self._inner, self._sources = inner, sources

    @classmethod
    def register(cls, file: str, *modules) -> None:
        """Stamp the cache of ``file``'s compiled functions with these modules' sources."""
        cls.SOURCES[Path(file).resolve()] = tuple(Path(m.__file__) for m in modules)

    @classmethod
    def from_function(cls, py_func, py_file):
        sources = cls.SOURCES.get(Path(py_file).resolve())
        if sources is None:
            return None
        for locator_class in cls.INNER:
            inner = locator_class.from_function(py_func, py_file)
            if inner is not None:
                return cls(inner, sources)
        return None

    def get_cache_path(self):
        return self._inner.get_cache_path()

    def get_disambiguator(self):
        return self._inner.get_disambiguator()

    def get_source_stamp(self):
        contents = b"".join(path.read_bytes() for path in self._sources)
        return self._inner.get_source_stamp(), hashlib.sha256(contents).hexdigest()


CACHE_IMPL._locator_classes.insert(0, StampedLocator)


class CompileNotice(event.Listener):
    """numba's ``numba:compile`` event, which it raises only once its cache missed:
    ``notices.compiling`` (a command line's "compiling the emulator" line)."""

    def on_start(self, ev) -> None:
        notices.compiling()

    def on_end(self, ev) -> None:
        pass


event.register("numba:compile", CompileNotice())

KERNEL_MODULES = (alu, isa, predecode, semantics, sys.modules[__name__])
"""The modules whose functions (and numba set-up) are compiled into every engine: stamp them
all."""
KERNELS = (isa.signed, isa.sext9, alu.direct_base, alu.post_index, alu.add16, alu.compare,
           alu.multiply, alu.divide, alu.branch_taken, alu.copy_combine, alu.shift_count,
           alu.shift, predecode.entry)
FRAME_STEPS = (job.begin_frame, job.end_frame)
"""A frame's start and end, compiled into both loops (whose caches ``fast.py`` and
``translate.py`` stamp with ``job.py``)."""
for _kernel in KERNELS + FRAME_STEPS + (semantics.read_register, semantics.write_register,
                                        semantics.execute, semantics.execute_counted):
    register_jitable(forceinline=True)(_kernel)
