"""Diagonal state scalings that commute with the rotation structure S_T.

The slow integral action makes Lyapunov margins tiny in raw coordinates
(``../shared/GUIDE.md`` section 3).  A similarity z~ = T z with T diagonal and
equal entries on the x and y states of every rotated 3-block commutes with
S_T = blkdiag(S^T, S^T, 0), so A + r S_T -> T (A + r S_T) T^-1 keeps r_max
unchanged while the LMI becomes well conditioned.  The scaling is the
Parlett-Reinsch balancing of A (``scipy.linalg.matrix_balance``) with the x/y
entries of rotated blocks replaced by their geometric mean, rounded to powers
of two so that the transformation is exact in floating point.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla


def commuting_balance(A: np.ndarray, n_rotated_blocks: int = 2) -> np.ndarray:
    """Return the diagonal d of T = diag(d) such that T A T^-1 is balanced."""
    n = A.shape[0]
    _, (sc, _perm) = sla.matrix_balance(np.abs(A), permute=False, separate=True)
    d = 1.0 / sc  # matrix_balance returns A_bal = diag(sc)^-1 A diag(sc); T = diag(1/sc)
    for k in range(n_rotated_blocks):
        i = 3 * k
        g = np.sqrt(d[i] * d[i + 1])
        d[i] = d[i + 1] = g
    d = 2.0 ** np.round(np.log2(d))
    assert d.shape == (n,)
    return d


def similarity(A: np.ndarray, d: np.ndarray) -> np.ndarray:
    """T A T^-1 for T = diag(d)."""
    return (d[:, None] * A) / d[None, :]
