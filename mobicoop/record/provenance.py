"""Where a result came from: the versions of the software that computed it and, when the
package runs from a git checkout, the commit.

Recorded in every result's metadata (:meth:`mobicoop.sim.simulator.Simulator.run`) so that a
number can be traced to the code and libraries that produced it.
"""

from __future__ import annotations

import platform
import subprocess
from functools import lru_cache
from importlib import metadata
from pathlib import Path

__all__ = ["versions", "git_commit"]

_PACKAGES = {"pinocchio": "pin", "numpy": "numpy", "numba": "numba", "proxsuite": "proxsuite"}


@lru_cache(maxsize=1)
def versions() -> dict:
    """{"mobicoop", "pinocchio", "numpy", "numba", "proxsuite", "python"}: version
    strings (None for a distribution that is not installed)."""
    from .. import __version__

    out: dict[str, str | None] = {"mobicoop": __version__}
    for key, dist in _PACKAGES.items():
        try:
            out[key] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[key] = None
    out["python"] = platform.python_version()
    return out


@lru_cache(maxsize=1)
def git_commit() -> str | None:
    """The commit (40 hex digits) of the git checkout the package is imported from, or
    None (an installed wheel, no git, not a repository, a timeout). Never raises."""
    root = Path(__file__).resolve().parents[2]
    if not (root / ".git").exists():  # a checkout (or a worktree, whose .git is a file)
        return None
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=2.0, check=False
        )
    except (OSError, subprocess.SubprocessError):
        return None
    sha = out.stdout.strip()
    if out.returncode != 0 or len(sha) != 40 or any(c not in "0123456789abcdef" for c in sha):
        return None
    return sha
