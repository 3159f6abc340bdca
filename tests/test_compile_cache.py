"""A stale compiled-code cache never breaks a call: an index that an older version left
behind, naming a class that no longer exists, is dropped before Numba reads it when it is
older than its source (which is how an upgrade or a checkout leaves it)."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
import textwrap

import numba
import pytest

MODULE = textwrap.dedent(
    """
    from mobicoop.kernels._compiled import jit


    @jit
    def plus_one(x):
        return x + 1.0
    """
)
CALL = "import sys; sys.path.insert(0, sys.argv[1]); import staged; print(staged.plus_one(1.0))"


def _stale_index(tmp_path) -> tuple[str, float]:
    """Write the module and, at its function's index path, an index whose payload names a
    class that does not exist (what a renamed type leaves); returns (index path, source
    modification time)."""
    src = tmp_path / "staged.py"
    src.write_text(MODULE)
    probe = CALL.replace("staged.plus_one(1.0)", "staged.plus_one._cache._cache_file._index_path")
    index = subprocess.run(
        [sys.executable, "-c", probe, str(tmp_path)], capture_output=True, text=True, check=True, timeout=300
    ).stdout.strip()
    os.makedirs(os.path.dirname(index), exist_ok=True)
    with open(index, "wb") as f:
        pickle.dump(numba.__version__, f)  # the header Numba checks first
        f.write(b"cmobicoop.kernels.chains\nNoSuchTablesType\n.")  # a GLOBAL of a missing class
    return index, os.stat(src).st_mtime


def _call(tmp_path):
    return subprocess.run(
        [sys.executable, "-c", CALL, str(tmp_path)], capture_output=True, text=True, timeout=300
    )


def test_an_index_older_than_its_source_is_dropped_and_the_function_compiles(tmp_path):
    index, t_src = _stale_index(tmp_path)
    os.utime(index, (t_src - 60.0, t_src - 60.0))  # written before the source last changed
    proc = _call(tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert proc.stdout.strip() == "2.0"
    # the fresh index Numba wrote is read back by the next process (no recompilation error)
    assert os.stat(index).st_mtime >= t_src and _call(tmp_path).stdout.strip() == "2.0"


def test_the_case_is_real_an_index_newer_than_its_source_still_breaks_numba(tmp_path):
    """The control: the same index, newer than the source, is what Numba itself unpickles
    and fails on (numba 0.68); the guard leaves such an index alone (it cannot tell it
    stale without unpickling it, which could import half the package)."""
    index, t_src = _stale_index(tmp_path)
    os.utime(index, (t_src + 60.0, t_src + 60.0))
    proc = _call(tmp_path)
    if proc.returncode == 0:
        pytest.skip(f"numba {numba.__version__} reads a damaged index without failing")
    assert "NoSuchTablesType" in proc.stderr
