"""Output files: validated before anything runs, written atomically, nothing left on failure.

The rules every output path of mobicoop follows (``simulate --json/--log/--html``,
``bench --json``, ``export-mjcf``, sweep and paper folders):

* its folder exists and is a folder; the path is not a folder, not a special file (a
  device such as ``/dev/stdout``, a FIFO, a socket) and not under ``/proc``, ``/sys`` or
  ``/dev`` (symbolic links are followed before deciding);
* one path is not given for two outputs (``--json`` and ``--log`` on one file);
* writability is proven, not guessed: :class:`OutputSet` creates each output's temporary
  file in its target folder *before* the run (``os.access`` says yes to root on a
  read-only mount, and nothing about a full disk), the results are written into those
  temporary files, and only when all of them are written are they renamed into place.
  On any failure every temporary file is removed and no output appears.

:func:`check_writable` and :func:`write_atomic` are the one-file forms (a temporary
file in the same folder, then ``os.replace``).
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path

from .exceptions import ConfigurationError

__all__ = [
    "check_writable",
    "check_folder",
    "write_atomic",
    "OutputSet",
    "remove_stale_temps",
    "lock_folder",
    "FORBIDDEN_ROOTS",
]

#: Pseudo-filesystems no output may go to.
FORBIDDEN_ROOTS = ("/proc", "/sys", "/dev")
_TMP_SUFFIX = ".tmp"


def _show(path) -> str:
    s = str(path)
    return repr(s if len(s) <= 80 else s[:77] + "...")


def _under_forbidden(real: str) -> str | None:
    for root in FORBIDDEN_ROOTS:
        if real == root or real.startswith(root + os.sep):
            return root
    return None


def _is_std_stream(real: Path) -> bool:
    """Whether ``real`` is the file behind fd 0, 1 or 2 (``/dev/stdout`` resolved to a
    regular file when the output is redirected)."""
    try:
        st = os.stat(real)
    except OSError:
        return False
    for fd in (0, 1, 2):
        try:
            s = os.fstat(fd)
        except OSError:
            continue
        if (s.st_dev, s.st_ino) == (st.st_dev, st.st_ino):
            return True
    return False


def _resolved(path: Path) -> Path:
    """The real path (links followed, relative made absolute), for comparison and checks."""
    return Path(os.path.realpath(os.path.abspath(os.fspath(path))))


def check_writable(path: str | os.PathLike, what: str = "output") -> Path:
    """Raise :class:`ConfigurationError` unless ``path`` can be an output file.

    Checks the folder exists, the path is not a folder, not a special file (device,
    FIFO, socket) and not under ``/proc``, ``/sys`` or ``/dev``. (Writability itself is
    proven by creating the temporary file: :class:`OutputSet`, :func:`write_atomic`.)

    Returns:
        ``path`` as a :class:`~pathlib.Path`.
    """
    if not isinstance(path, str | os.PathLike):
        raise ConfigurationError(f"{what} path must be a file path, got {type(path).__name__}")
    if os.fspath(path) == "" or "\x00" in os.fspath(path):
        raise ConfigurationError(f"{what} path {_show(path)} is not a valid file name")
    path = Path(path)
    real = _resolved(path)
    root = _under_forbidden(os.path.abspath(os.fspath(path))) or _under_forbidden(str(real))
    if root is not None:
        raise ConfigurationError(
            f"cannot write {what} {_show(path)}: it is under {root} (a pseudo-filesystem); "
            f"give a path on a real folder"
        )
    if _is_std_stream(real):
        raise ConfigurationError(
            f"cannot write {what} {_show(path)}: it is this process's standard input, output "
            f"or error; give a file path"
        )
    folder = real.parent
    if not folder.exists():
        raise ConfigurationError(f"cannot write {what} {_show(path)}: folder {_show(folder)} does not exist")
    if not folder.is_dir():
        raise ConfigurationError(f"cannot write {what} {_show(path)}: {_show(folder)} is not a folder")
    try:
        st = os.stat(real)
    except FileNotFoundError:
        return path
    except OSError as exc:
        raise ConfigurationError(f"cannot write {what} {_show(path)}: {exc.strerror}") from exc
    if stat.S_ISDIR(st.st_mode):
        raise ConfigurationError(f"cannot write {what} {_show(path)}: it is a directory")
    if not stat.S_ISREG(st.st_mode):
        raise ConfigurationError(
            f"cannot write {what} {_show(path)}: it is a special file (device, FIFO or "
            f"socket), not a regular file"
        )
    return path


def check_folder(path: str | os.PathLike, what: str = "output folder") -> Path:
    """Raise unless ``path`` is (or can be created as) a folder outside /proc, /sys, /dev.

    Nothing is created. An existing non-folder, a missing ancestor that is a file, or
    an existing folder that refuses a probe file are refused.
    """
    if not isinstance(path, str | os.PathLike) or str(path) == "" or "\x00" in str(path):
        raise ConfigurationError(f"{what} {path!r} is not a valid folder name")
    path = Path(path)
    real = _resolved(path)
    root = _under_forbidden(os.path.abspath(os.fspath(path))) or _under_forbidden(str(real))
    if root is not None:
        raise ConfigurationError(f"cannot use {what} {_show(path)}: it is under {root} (a pseudo-filesystem)")
    probe = real
    while not probe.exists():
        if probe.parent == probe:
            break
        probe = probe.parent
    if not probe.is_dir():
        raise ConfigurationError(f"cannot use {what} {_show(path)}: {_show(probe)} is not a folder")
    try:  # prove the nearest existing ancestor takes files (root ignores permission bits)
        fd, tmp = tempfile.mkstemp(prefix=".mobicoop-probe.", suffix=_TMP_SUFFIX, dir=probe)
    except OSError as exc:
        raise ConfigurationError(
            f"cannot use {what} {_show(path)}: cannot create files in {_show(probe)} ({exc.strerror})"
        ) from exc
    os.close(fd)
    os.unlink(tmp)
    return path


#: Longest part of an output's name kept in its temporary file's name [characters]: a
#: name may have 255 bytes, and ".NAME.PID.XXXXXXXX.tmp" adds up to 26.
_STEM_CHARS = 180


def _stem(real: Path) -> str:
    """The output's name as its temporary files carry it: cut to :data:`_STEM_CHARS`
    characters (and to whole UTF-8 characters), so that any valid name has a temp name."""
    name = real.name
    while len(name.encode("utf-8")) > _STEM_CHARS:
        name = name[:-1]
    return name


def _mode_from_umask() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def write_atomic(path: str | os.PathLike, writer: Callable, binary: bool = False) -> None:
    """Write through ``writer(file)`` into a temporary file next to ``path``, then rename.

    On any failure the temporary file is removed and ``path`` is untouched.
    """
    path = check_writable(path)
    real = _resolved(path)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{_stem(real)}.", suffix=_TMP_SUFFIX, dir=real.parent)
    except OSError as exc:
        raise ConfigurationError(f"cannot write {_show(path)}: {exc.strerror}") from exc
    try:
        with os.fdopen(fd, "wb" if binary else "w") as f:
            writer(f)
        os.chmod(tmp, _mode_from_umask())  # mkstemp creates 0600; give the usual file mode
        os.replace(tmp, real)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def remove_stale_temps(folder: str | os.PathLike) -> int:
    """Remove mobicoop's leftover temporary files (``.NAME.XXXX.tmp``) in ``folder``.

    Returns the number removed. Only files of this pattern are touched.
    """
    n = 0
    folder = Path(folder)
    if not folder.is_dir():
        return 0
    for p in folder.iterdir():
        if p.name.startswith(".") and p.name.endswith(_TMP_SUFFIX) and p.is_file():
            with contextlib.suppress(FileNotFoundError):
                p.unlink()
                n += 1
    return n


def lock_folder(folder: Path, lock_name: str, busy: str) -> int:
    """An exclusive advisory lock on ``folder`` through its file ``lock_name`` (released
    by the kernel when the process dies); :class:`ConfigurationError` with the message
    ``busy`` when another process holds it. Returns the file descriptor to close."""
    import fcntl

    fd = os.open(folder / lock_name, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as exc:
        os.close(fd)
        raise ConfigurationError(busy) from exc
    return fd


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's live process
        return True
    return True


def _remove_dead_writers_temps(real: Path) -> None:
    """Remove the temporary files ``.NAME.PID.XXXX.tmp`` of ``real`` whose writing process
    PID is gone (a killed earlier run); a live writer's, and any other file, are kept."""
    prefix = f".{_stem(real)}."
    with contextlib.suppress(OSError):
        for p in real.parent.iterdir():
            name = p.name
            if not (name.startswith(prefix) and name.endswith(_TMP_SUFFIX)):
                continue
            pid = name[len(prefix) :].split(".", 1)[0]
            if pid.isdigit() and int(pid) != os.getpid() and not _pid_alive(int(pid)) and p.is_file():
                with contextlib.suppress(FileNotFoundError):
                    p.unlink()


class OutputSet:
    """A set of output files reserved before a run and renamed into place together.

    ``OutputSet({"--json": "m.json", "--log": "run.npz"})`` validates every path
    (:func:`check_writable`, no path twice) and creates one temporary file per output in
    its target folder. :meth:`temp` gives the temporary path to write into; leaving the
    ``with`` block normally renames them all into place, leaving it by an exception
    removes them all. ``None`` paths are skipped. The temporary names carry the writer's
    PID (``.NAME.PID.XXXX.tmp``): those of a writer that no longer runs (a ``kill -9``)
    are removed when the next set for the same NAME is made.
    """

    def __init__(self, paths: Mapping[str, str | os.PathLike | None]):
        self._final: dict[str, Path] = {}
        self._tmp: dict[str, Path] = {}
        seen: dict[Path, str] = {}
        for flag, p in paths.items():
            if p is None:
                continue
            check_writable(p, flag)
            real = _resolved(Path(p))
            other = seen.get(real)
            if other is None:
                for q, name in seen.items():
                    if real.exists() and q.exists() and os.path.samefile(real, q):
                        other = name
            if other is not None:
                raise ConfigurationError(
                    f"{other} and {flag} name the same file {_show(p)}: give each output its own path"
                )
            seen[real] = flag
            self._final[flag] = real
        try:
            for flag, real in self._final.items():
                _remove_dead_writers_temps(real)
                try:
                    fd, tmp = tempfile.mkstemp(
                        prefix=f".{_stem(real)}.{os.getpid()}.", suffix=_TMP_SUFFIX, dir=real.parent
                    )
                except OSError as exc:
                    raise ConfigurationError(
                        f"cannot write {flag} {_show(paths[flag])}: cannot create a file in "
                        f"{_show(real.parent)} ({exc.strerror})"
                    ) from exc
                os.close(fd)
                self._tmp[flag] = Path(tmp)
        except BaseException:
            self.discard()
            raise

    def __contains__(self, flag: str) -> bool:
        return flag in self._tmp

    def temp(self, flag: str) -> Path:
        """The temporary file to write output ``flag`` into (same folder as the target)."""
        return self._tmp[flag]

    def write(self, flag: str, writer: Callable, binary: bool = False) -> None:
        """Write output ``flag``'s content through ``writer(file)`` (into its temp file)."""
        with open(self._tmp[flag], "wb" if binary else "w") as f:
            writer(f)

    def commit(self) -> list[Path]:
        """Rename every temporary file into place; returns the final paths."""
        mode = _mode_from_umask()
        done = []
        for flag, tmp in list(self._tmp.items()):
            os.chmod(tmp, mode)
            os.replace(tmp, self._final[flag])
            del self._tmp[flag]
            done.append(self._final[flag])
        return done

    def discard(self) -> None:
        """Remove every temporary file still pending."""
        for tmp in self._tmp.values():
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
        self._tmp.clear()

    def __enter__(self) -> OutputSet:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.commit()
        else:
            self.discard()
