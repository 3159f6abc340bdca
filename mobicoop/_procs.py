"""Worker hygiene: pool processes and helper servers die with the process that started them.

A ``kill -9`` of ``mobicoop sweep`` or ``mobicoop paper`` gives its children no chance
to be told; without care the pool workers (about 250 MB each) are adopted by init and
live on. Two mechanisms, both set up in the child:

* Linux's parent-death signal: ``prctl(PR_SET_PDEATHSIG, SIGKILL)`` (through ``ctypes``
  on libc) makes the kernel send SIGKILL to the child when the thread that forked it
  exits. Set in the pool initializer, and in ``preexec_fn`` of helper subprocesses.
* A watchdog thread, for systems without prctl and for the corner where the forking
  thread is not the main one: every ``WATCHDOG_PERIOD_S`` it compares ``os.getppid()``
  with the parent's pid recorded at start and calls ``os._exit`` when they differ (the
  parent died and the child was re-parented).
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import functools
import multiprocessing
import os
import signal
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor

__all__ = [
    "pool",
    "ParentBoundPool",
    "Interrupted",
    "interrupts_as_exceptions",
    "die_with_parent",
    "set_parent_death_signal",
    "WATCHDOG_PERIOD_S",
]

WATCHDOG_PERIOD_S = 1.0
_PR_SET_PDEATHSIG = 1


def set_parent_death_signal(sig: int = signal.SIGKILL) -> bool:
    """Ask the kernel to send ``sig`` to this process when its parent dies (Linux only).

    Returns True when set. Safe to call in ``preexec_fn`` (no Python-level locks).
    """
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        return libc.prctl(_PR_SET_PDEATHSIG, int(sig), 0, 0, 0) == 0
    except (OSError, AttributeError):  # pragma: no cover - no libc / no prctl
        return False


def _watchdog(parent: int) -> None:
    ev = threading.Event()
    while not ev.wait(WATCHDOG_PERIOD_S):
        if os.getppid() != parent:
            os._exit(70)  # the parent is gone: exit now, without cleanup handlers


def die_with_parent(parent: int | None = None) -> None:
    """Make this (child) process exit when its parent dies: PDEATHSIG plus a watchdog.

    Args:
        parent: The parent's pid as seen at start (default: ``os.getppid()`` now).
    """
    parent = os.getppid() if parent is None else parent
    set_parent_death_signal(signal.SIGKILL)
    if os.getppid() != parent:  # the parent died before the signal was armed
        os._exit(70)
    threading.Thread(target=_watchdog, args=(parent,), name="mobicoop-parent-watchdog", daemon=True).start()


def _init_worker(parent: int) -> None:
    die_with_parent(parent)
    # Ctrl-C in a terminal reaches the whole process group: the parent decides (it
    # cancels the queued work and ends the workers); a worker must not print a traceback.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


class ParentBoundPool(ProcessPoolExecutor):
    """``ProcessPoolExecutor(max_workers)`` whose workers die with this process.

    Leaving its ``with`` block by an exception (an interrupt, an error) does not wait for
    the queued work as ``ProcessPoolExecutor`` does: :meth:`abort` cancels what has not
    started and ends the workers at once.
    """

    def __init__(self, max_workers: int | None = None):
        ctx = multiprocessing.get_context("fork") if sys.platform.startswith("linux") else None
        super().__init__(
            max_workers=max_workers, mp_context=ctx, initializer=_init_worker, initargs=(os.getpid(),)
        )

    def abort(self, timeout_s: float = 2.0) -> None:
        """Cancel every queued task and end the workers (SIGTERM, then SIGKILL after
        ``timeout_s``); the results already handed out are kept by their callers."""
        procs = list((getattr(self, "_processes", None) or {}).values())
        self.shutdown(wait=False, cancel_futures=True)
        for p in procs:
            with contextlib.suppress(OSError, ValueError, AttributeError):
                p.terminate()
        deadline = time.monotonic() + timeout_s
        for p in procs:
            with contextlib.suppress(OSError, ValueError, AttributeError, AssertionError):
                p.join(max(0.0, deadline - time.monotonic()))
                if p.is_alive():
                    p.kill()
                    p.join(1.0)

    def __exit__(self, exc_type, exc, tb):
        if exc_type is not None:
            self.abort()
            return False
        return super().__exit__(exc_type, exc, tb)


class Interrupted(KeyboardInterrupt):
    """SIGTERM (or SIGHUP) received: raised in the main thread like Ctrl-C's
    KeyboardInterrupt, so that every ``finally`` and cleanup runs; ``signum`` says which."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def _raise_interrupted(signum, frame):
    raise Interrupted(signum)


#: Delay [s] before an interruption swallowed by a C callback is raised again.
REDELIVER_S = 0.01
_swallowed: list[int] = []  # the signal of an interruption a C callback swallowed


def _raise_swallowed(signum, frame):
    """SIGALRM's handler: raise the swallowed interruption again (nothing if none)."""
    if _swallowed:
        sig = _swallowed.pop()
        if sig == signal.SIGINT:
            raise KeyboardInterrupt
        raise Interrupted(sig)


def _redeliver(unraisable, previous=None):
    """``sys.unraisablehook`` within :func:`interrupts_as_exceptions`: an interruption
    raised while C code was calling back into Python (Numba's compiler notifies its
    object cache through a ctypes callback) cannot propagate and would be lost, the run
    going on; it is raised again from a one-shot timer a moment later, in plain Python.
    Anything else goes to the previous hook."""
    exc = unraisable.exc_value
    if isinstance(exc, KeyboardInterrupt) and hasattr(signal, "setitimer"):
        _swallowed[:] = [exc.signum if isinstance(exc, Interrupted) else signal.SIGINT]
        signal.setitimer(signal.ITIMER_REAL, REDELIVER_S)
        return
    (previous or sys.__unraisablehook__)(unraisable)


@contextlib.contextmanager
def interrupts_as_exceptions():
    """Within the block, in the main thread: SIGTERM and SIGHUP raise
    :class:`Interrupted` (SIGINT already raises KeyboardInterrupt), so a terminated run
    cleans up like an interrupted one; an interruption that a C callback swallowed is
    raised again (:func:`_redeliver`). The previous handlers come back after it."""
    old = {}
    hook = sys.unraisablehook
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGTERM, getattr(signal, "SIGHUP", None)):
            if sig is not None:
                old[sig] = signal.signal(sig, _raise_interrupted)
        if _alarm_is_free():
            old[signal.SIGALRM] = signal.signal(signal.SIGALRM, _raise_swallowed)
            sys.unraisablehook = functools.partial(_redeliver, previous=hook)
    try:
        yield
    finally:
        if signal.SIGALRM in old:
            signal.setitimer(signal.ITIMER_REAL, 0.0)
            _swallowed.clear()
            sys.unraisablehook = hook
        for sig, handler in old.items():
            signal.signal(sig, handler)


def _alarm_is_free() -> bool:
    """Whether SIGALRM can be borrowed: a POSIX timer, no handler of someone else's
    (pytest-timeout's, ``signal.alarm`` users') and no timer already running."""
    if not hasattr(signal, "setitimer"):
        return False
    return (
        signal.getsignal(signal.SIGALRM) in (signal.SIG_DFL, None)
        and signal.getitimer(signal.ITIMER_REAL)[0] == 0
    )


def pool(workers: int) -> ProcessPoolExecutor:
    """A process pool whose workers die with this process (see the module docstring).

    On Linux the workers are forked (so their parent is this process, which the
    watchdog checks; a forkserver would be their parent instead).
    """
    return ParentBoundPool(max_workers=workers)
