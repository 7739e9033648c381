"""Diagonal state scalings that commute with a rotation structure S_T.

The slow integral action makes Lyapunov margins tiny in raw coordinates (Ki = 0.02 beside
Kp ~ 30 for Cybership II: the states' time scales differ by orders of magnitude).  A similarity z~ = T z with T diagonal
commutes with S_T (e.g. blkdiag(S^T, S^T, 0) of eq. (5.25), or the observer's
S_z of (4.92)) exactly when T has equal entries on every pair of states that
S_T couples.  Then A + r S_T -> T (A + r S_T) T^-1 keeps r_max unchanged while
the LMI becomes well conditioned.  The scaling is the Parlett-Reinsch balancing
of A (``scipy.linalg.matrix_balance``) with the entries of every coupled group
replaced by their geometric mean, rounded to powers of two so that the
transformation is exact in floating point.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla


def coupled_groups(S_T: np.ndarray) -> list[np.ndarray]:
    """Connected groups of states coupled by the nonzero pattern of S_T (size >= 2)."""
    n = S_T.shape[0]
    adj = (S_T != 0) | (S_T.T != 0)
    seen = np.zeros(n, dtype=bool)
    groups = []
    for i in range(n):
        if seen[i] or not adj[i].any():
            continue
        stack, comp = [i], []
        seen[i] = True
        while stack:
            k = stack.pop()
            comp.append(k)
            for j in np.flatnonzero(adj[k]):
                if not seen[j]:
                    seen[j] = True
                    stack.append(j)
        groups.append(np.array(sorted(comp)))
    return groups


def merge_groups(d: np.ndarray, S_T: np.ndarray | None) -> np.ndarray:
    """Replace the entries of every S_T-coupled group by their geometric mean; round to 2^k."""
    d = np.array(d, dtype=float)
    d[~np.isfinite(d) | (d <= 0)] = 1.0
    if S_T is not None:
        for g in coupled_groups(S_T):
            d[g] = np.exp(np.mean(np.log(d[g])))
    return 2.0 ** np.round(np.log2(d))


def commuting_balance(A: np.ndarray, S_T: np.ndarray | None = None) -> np.ndarray:
    """Return the diagonal d of T = diag(d) such that T A T^-1 is balanced and T S_T = S_T T."""
    _, (sc, _perm) = sla.matrix_balance(np.abs(A), permute=False, separate=True)
    # matrix_balance returns A_bal = diag(sc)^-1 A diag(sc); T = diag(1/sc)
    return merge_groups(1.0 / sc, S_T)


def similarity(A: np.ndarray, d: np.ndarray) -> np.ndarray:
    """T A T^-1 for T = diag(d)."""
    return (d[:, None] * A) / d[None, :]
