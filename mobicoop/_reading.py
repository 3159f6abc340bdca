"""Opening an input file safely: a regular file only, checked on the open descriptor.

Every reader of a user's file (trajectory, gains, sweep manifest and case files,
``SimulationResult.load``, ``ArmSpec.from_urdf``) opens it here. The file is opened
with ``O_NONBLOCK`` (so opening a FIFO with no writer does not block), then ``fstat`` of
that descriptor must say "regular file" before a single byte is read: a FIFO, a
character or block device, a socket or a folder is refused with one line, and a file
swapped for a FIFO between a check and the open cannot slip through.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import BinaryIO

from .exceptions import MobicoopError

__all__ = ["open_regular", "read_regular"]


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode):
        return "a character device"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def open_regular(
    path: str | os.PathLike, where: str, error: type[MobicoopError], cap: int | None = None
) -> BinaryIO:
    """A binary file object of ``path``, open for reading, that is a regular file.

    Args:
        path: The file. where: How the message names it ("trajectory file 't.json'").
        error: The exception class raised (a :class:`MobicoopError` subclass).
        cap: Largest size [bytes] accepted (None: any).

    Raises:
        ``error``: the file does not exist, cannot be opened, is not a regular file, or
        is larger than ``cap``.
    """
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(Path(path), flags)
    except FileNotFoundError:
        raise error(f"{where} does not exist") from None
    except OSError as exc:
        raise error(f"cannot read {where}: {exc.strerror or exc}") from exc
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise error(f"{where} is {_kind(st.st_mode)}, not a regular file; give a file")
        if cap is not None and st.st_size > cap:
            raise error(f"{where} has {st.st_size} bytes, more than the cap of {cap} bytes")
        if hasattr(os, "set_blocking"):
            os.set_blocking(fd, True)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def read_regular(
    path: str | os.PathLike, where: str, error: type[MobicoopError], cap: int | None = None
) -> bytes:
    """The bytes of a regular file (see :func:`open_regular`); at most ``cap + 1`` are
    read, so a file growing after the check is still caught by the caller's size test."""
    with open_regular(path, where, error, cap) as f:
        try:
            return f.read() if cap is None else f.read(cap + 1)
        except OSError as exc:
            raise error(f"cannot read {where}: {exc.strerror or exc}") from exc
