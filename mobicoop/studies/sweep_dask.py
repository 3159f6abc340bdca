"""A sweep on a Dask distributed cluster: the scheduler probed before anything is
created (:func:`probe_scheduler`), then every case sent to it (:func:`run_dask`).

The ``dask`` extra; ``distributed`` is imported only when ``--scheduler`` is given.
"""

from __future__ import annotations

import socket
import struct
import threading
import time
from collections.abc import Callable

from ..exceptions import ConfigurationError, MissingExtraError, MobicoopError

__all__ = ["probe_scheduler", "run_dask", "SCHEDULER_TIMEOUT_S"]

#: Bound on connecting to a Dask scheduler and reading its handshake [s].
SCHEDULER_TIMEOUT_S = 5.0


def probe_scheduler(address: str, timeout: float = SCHEDULER_TIMEOUT_S) -> None:
    """Raise :class:`MobicoopError` unless a Dask scheduler answers at ``address`` within
    ``timeout`` seconds: TCP connect, then read and decode its handshake (a Dask server
    speaks first on a new connection), with one deadline for both."""
    try:
        from distributed.protocol import loads
        from distributed.protocol.utils import unpack_frames
    except ImportError as exc:
        raise MissingExtraError("dask[distributed]", "dask") from exc
    a = str(address)
    if not a.startswith("tcp://"):
        raise ConfigurationError(f"--scheduler must look like tcp://HOST:PORT, got {a[:60]!r}")
    host, sep, port_s = a[len("tcp://") :].rpartition(":")
    host = host.strip("[]")
    if not sep or not host or not port_s.isdigit() or not 0 < int(port_s) < 65536:
        raise ConfigurationError(f"--scheduler must look like tcp://HOST:PORT, got {a[:60]!r}")
    deadline = time.monotonic() + timeout

    def left() -> float:
        r = deadline - time.monotonic()
        if r <= 0:
            raise TimeoutError("no Dask handshake")
        return r

    def recv_exact(sock, n):
        buf = bytearray()
        while len(buf) < n:
            sock.settimeout(left())
            chunk = sock.recv(n - len(buf))
            if not chunk:
                raise ConnectionError("connection closed")
            buf += chunk
        return bytes(buf)

    try:
        with socket.create_connection((host, int(port_s)), timeout=timeout) as sock:
            (n,) = struct.unpack("Q", recv_exact(sock, 8))
            if not 0 < n < 1_000_000:
                raise ValueError("not a Dask frame")
            msg = loads(unpack_frames(recv_exact(sock, n)))
            if not (isinstance(msg, dict) and "pickle-protocol" in msg):
                raise ValueError("not a Dask handshake")
    except (OSError, TimeoutError) as exc:
        why = (
            "no Dask handshake"
            if isinstance(exc, TimeoutError)
            else (getattr(exc, "strerror", None) or str(exc))
        )
        raise MobicoopError(
            f"cannot reach the Dask scheduler at {a[:60]!r} within {timeout:g} s: {why}"
        ) from exc
    except Exception as exc:  # noqa: BLE001 - anything that is not a Dask handshake
        raise MobicoopError(
            f"cannot reach the Dask scheduler at {a[:60]!r}: the service there "
            f"is not a Dask scheduler ({type(exc).__name__})"
        ) from exc


def _connect_client(Client, scheduler: str):
    """``Client(scheduler)`` with one hard deadline (3 x :data:`SCHEDULER_TIMEOUT_S`) on
    connect and handshake: the scheduler may have gone since :func:`probe_scheduler`."""
    box: dict = {}

    def connect():
        try:
            box["client"] = Client(scheduler, timeout=f"{SCHEDULER_TIMEOUT_S}s")
        except BaseException as exc:  # noqa: BLE001 - handed to the caller's thread
            box["error"] = exc

    th = threading.Thread(target=connect, name="mobicoop-dask-connect", daemon=True)
    th.start()
    th.join(3 * SCHEDULER_TIMEOUT_S)
    where = f"cannot reach the Dask scheduler at {str(scheduler)[:60]!r}"
    if th.is_alive():
        raise MobicoopError(f"{where}: no answer within {3 * SCHEDULER_TIMEOUT_S:g} s")
    if "error" in box:
        exc = box["error"]
        if isinstance(exc, OSError | TimeoutError):
            raise MobicoopError(f"{where}: {exc}") from exc
        raise exc
    return box["client"]


def run_dask(run_case: Callable, todo: list, scheduler: str, store, bar) -> None:
    """``run_case`` of every case of ``todo`` on the scheduler; ``store(case, row)`` as each
    finishes, ``bar.update(1)`` too (``bar`` may be None)."""
    try:
        from distributed import Client
        from distributed import as_completed as dask_completed
    except ImportError as exc:
        raise MissingExtraError("dask[distributed]", "dask") from exc
    client = _connect_client(Client, scheduler)
    try:
        futures = client.map(run_case, todo, pure=False)
        index = {f.key: c for f, c in zip(futures, todo, strict=True)}
        for fut in dask_completed(futures):
            store(index[fut.key], fut.result())
            if bar:
                bar.update(1)
    finally:
        client.close()
