"""Environment checks, made before any work: a problem of the environment is named as
such (the variable and the fix), never reported as a bug of mobicoop."""

from __future__ import annotations

import os
import socket

from .exceptions import ConfigurationError, EnvironmentProblem

__all__ = ["check_numba", "check_matplotlib", "check_listen_host"]


def check_numba() -> None:
    """Refuse ``NUMBA_DISABLE_JIT`` set: the kernels are written for Numba's compiler (run
    as plain Python their recursion and typed containers fail part-way through a run)."""
    value = os.environ.get("NUMBA_DISABLE_JIT", "").strip()
    if value not in ("", "0"):
        raise EnvironmentProblem(
            f"the environment variable NUMBA_DISABLE_JIT={value[:20]!r} turns Numba's compiler off, "
            "which mobicoop's kernels need; unset it (unset NUMBA_DISABLE_JIT) or set it to 0"
        )


def check_matplotlib() -> None:
    """Refuse an ``MPLBACKEND`` that matplotlib rejects on import (the figures are drawn
    on bare Figures and need no backend, but matplotlib validates the variable)."""
    value = os.environ.get("MPLBACKEND")
    if not value:
        return
    try:
        from matplotlib import rcsetup  # the import itself validates it, the first time

        rcsetup.validate_backend(value)  # and this when matplotlib was already imported
    except ValueError as exc:
        raise EnvironmentProblem(
            f"the environment variable MPLBACKEND={value[:40]!r} is not a backend matplotlib "
            "knows; unset it (unset MPLBACKEND) or set MPLBACKEND=Agg"
        ) from exc


def check_listen_host(host) -> None:
    """Refuse a ``--host`` this machine cannot listen on (tried: bind a TCP socket to it,
    port 0, and close it), before any work."""
    if not isinstance(host, str) or not host or len(host) > 255:
        raise ConfigurationError(f"--host must be an address such as '127.0.0.1', got {str(host)[:60]!r}")
    try:
        infos = socket.getaddrinfo(host, 0, type=socket.SOCK_STREAM)
    except (socket.gaierror, UnicodeError) as exc:
        raise ConfigurationError(
            f"--host {host[:60]!r} is not an address of this machine ({exc}); give one such as 127.0.0.1"
        ) from None
    last = None
    for family, kind, proto, _, addr in infos:
        try:
            with socket.socket(family, kind, proto) as s:
                s.bind(addr)
                return
        except OSError as exc:
            last = exc
    raise ConfigurationError(
        f"--host {host[:60]!r}: cannot listen there ({getattr(last, 'strerror', last)}); give an "
        "address of this machine such as 127.0.0.1"
    )
