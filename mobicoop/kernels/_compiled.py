"""The decorators of mobicoop's compiled formulas: Numba's ``njit``, cached on disk, no
GIL, each dropping a stale cache index before its first call.

Why the guard: Numba's cache index pickles the argument types of each compiled
signature, and Numba unpickles it before it checks whether the source changed since
(numba 0.68, ``IndexDataCacheFile._load_index``). An index left by an older mobicoop whose
types no longer exist (a class renamed or removed) then raises ``AttributeError`` at the
function's first call instead of compiling again. An index older than its source file is
one Numba would discard anyway (its stamp hashes the source's modification time and
size), so it is removed here, before Numba reads it, and the function compiles again.
"""

from __future__ import annotations

import os

from numba import njit

__all__ = ["jit", "jit_fastmath", "drop_stale_index"]

_njit = njit(cache=True, nogil=True)
_njit_fastmath = njit(cache=True, nogil=True, fastmath={"reassoc", "contract"})


def drop_stale_index(dispatcher) -> bool:
    """Remove the on-disk cache index of ``dispatcher`` when it is older than its source
    file (module docstring); True when one was removed. Never raises: without a cache,
    an index or these Numba internals there is nothing to drop."""
    try:
        cache = dispatcher._cache
        index = cache._cache_file._index_path
        if os.stat(index).st_mtime < os.stat(cache._impl.locator._py_file).st_mtime:
            os.unlink(index)
            return True
    except (AttributeError, OSError, TypeError):
        pass
    return False


def jit(fn):
    """The decorator of every compiled formula of mobicoop: ``njit(cache=True,
    nogil=True)``, its stale cache index dropped."""
    dispatcher = _njit(fn)
    drop_stale_index(dispatcher)
    return dispatcher


def jit_fastmath(fn):
    """:func:`jit` allowing reassociation and fused multiply-add (``fastmath={"reassoc",
    "contract"}``), for the one kernel whose sums are checked to tolerance, not bit for bit."""
    dispatcher = _njit_fastmath(fn)
    drop_stale_index(dispatcher)
    return dispatcher
