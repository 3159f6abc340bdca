"""Small dense linear algebra, compiled (Numba): the 3-, 6- and 12-sized products of the
control loop and the physics step.

Why by hand: at these sizes a NumPy or BLAS call costs more in call overhead than the
loop itself, and the compiled cycles cannot call NumPy's Python layer anyway
(docs/development.md). Each function is checked against
NumPy in ``tests/test_linalg.py``.
"""

from __future__ import annotations

import math

import numpy as np

from ._compiled import jit, jit_fastmath

__all__ = ["jit", "cross3", "mv", "mtv", "mm", "all_finite", "cholesky_solve"]


@jit
def cross3(a, b):
    """a x b for 3-vectors."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


@jit
def mv(A, x):
    """A x for a small matrix A (m, n) and vector x (n,)."""
    m, n = A.shape
    out = np.empty(m)
    for r in range(m):
        acc = 0.0
        for k in range(n):
            acc += A[r, k] * x[k]
        out[r] = acc
    return out


@jit
def mtv(A, x):
    """A^T x for a small matrix A (m, n) and vector x (m,)."""
    m, n = A.shape
    out = np.zeros(n)
    for k in range(m):
        xk = x[k]
        for c in range(n):
            out[c] += A[k, c] * xk
    return out


@jit
def mm(A, B):
    """A B for small matrices."""
    m, n = A.shape
    p = B.shape[1]
    out = np.zeros((m, p))
    for r in range(m):
        for k in range(n):
            a = A[r, k]
            for c in range(p):
                out[r, c] += a * B[k, c]
    return out


@jit
def all_finite(x):
    """True when every entry of the 1-D array x is finite (``np.isfinite(x).all()``)."""
    for k in range(x.shape[0]):
        if not math.isfinite(x[k]):
            return False
    return True


@jit_fastmath
def cholesky_solve(S, B):
    """X with S X = B for symmetric positive definite S (n, n), B (n, m): Cholesky
    S = C C^T and two triangular solves; NaN when S is not positive definite.

    Why by hand: the loop projection solves one 12 x 12 system per physics step, where
    reassociated sums (vectorised dot products) beat Numba's LAPACK ``solve``
    (docs/development.md)."""
    n = S.shape[0]
    C = np.empty((n, n))  # lower triangle used
    dinv = np.empty(n)  # 1 / C[j, j]: multiplications in the loops, not divisions
    for j in range(n):
        acc = S[j, j]
        for k in range(j):
            acc -= C[j, k] * C[j, k]
        if not acc > 0.0:
            return np.full(B.shape, np.nan)
        d = math.sqrt(acc)
        C[j, j] = d
        dinv[j] = 1.0 / d
        for i in range(j + 1, n):
            acc = S[i, j]
            for k in range(j):
                acc -= C[i, k] * C[j, k]
            C[i, j] = acc * dinv[j]
    m = B.shape[1]
    X = np.empty((n, m))
    for c in range(m):
        for i in range(n):  # C y = b
            acc = B[i, c]
            for k in range(i):
                acc -= C[i, k] * X[k, c]
            X[i, c] = acc * dinv[i]
        for i in range(n - 1, -1, -1):  # C^T x = y
            acc = X[i, c]
            for k in range(i + 1, n):
                acc -= C[k, i] * X[k, c]
            X[i, c] = acc * dinv[i]
    return X
