"""Linear algebra for constants that every trial uses, in plain float arithmetic.

``numpy.linalg`` runs on OpenBLAS/LAPACK, whose kernels are chosen at run time for the
processor (Haswell, SkylakeX, Zen, ...) and round differently: the wheel pseudo-inverse
that turns every wheel command into a body velocity came out with other low bits under
``OPENBLAS_CORETYPE=Prescott`` than under the default here, and so did every trial. These
sums are correctly rounded (``math.fsum``) and the elimination is fixed, so the bits are the
same on every IEEE-754 machine.
"""

from __future__ import annotations

import math

import numpy as np


def pseudo_inverse(matrix: np.ndarray) -> np.ndarray:
    """``A^T (A A^T)^-1`` of an (n, m) matrix of full row rank n <= m (for a square one,
    its inverse), the same bits on every machine; ValueError if the rows are dependent."""
    a = np.asarray(matrix, dtype=np.float64)
    n, m = a.shape
    rows = a.tolist()
    gram = [[math.fsum(rows[i][k] * rows[j][k] for k in range(m)) for j in range(n)]
            for i in range(n)]
    inverse = _inverse(gram)
    return np.array([[math.fsum(rows[k][i] * inverse[k][j] for k in range(n))
                      for j in range(n)] for i in range(m)])


def _inverse(square: list[list[float]]) -> list[list[float]]:
    """Gauss-Jordan with partial pivoting (the first largest pivot: a fixed order)."""
    n = len(square)
    work = [row[:] + [1.0 if i == j else 0.0 for j in range(n)] for i, row in enumerate(square)]
    scale = max((abs(x) for row in square for x in row), default=0.0)
    for col in range(n):
        pivot = max(range(col, n), key=lambda r: abs(work[r][col]))
        if not abs(work[pivot][col]) > 1e-12 * scale:
            raise ValueError("the matrix's rows are linearly dependent: no exact inverse")
        work[col], work[pivot] = work[pivot], work[col]
        p = work[col][col]
        work[col] = [x / p for x in work[col]]
        for r in range(n):
            if r != col and work[r][col] != 0.0:
                f = work[r][col]
                work[r] = [x - f * y for x, y in zip(work[r], work[col], strict=True)]
    return [row[n:] for row in work]
