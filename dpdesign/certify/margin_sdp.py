"""Direct Clarabel formulation of the r_max margin problem (no cvxpy overhead).

The bisection of :mod:`dpdesign.certify.rmax` solves the same semidefinite program a
dozen times with only r changing.  Through cvxpy every call costs a
re-canonicalisation of several milliseconds; here the conic data are built once
as ``A(r) = A_0 + r A_1`` and handed to Clarabel directly.

Problem (x = [svec(P), s]):  minimise -s  subject to
    -(A~^T P + P A~ + r L_1(P) + s I)  in PSD,
    -(A~^T P + P A~ - r L_1(P) + s I)  in PSD,
    trace(P) = n.

Clarabel's PSD triangle cone takes the upper triangle of the slack matrix,
stacked by columns, off-diagonal entries scaled by sqrt(2).  The formulation is
cross-checked against the cvxpy one in the tests; every P it returns is
verified in float64 by the caller anyway.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from dpdesign.core.solvers import clarabel_solve, clarabel_status

try:  # pragma: no cover - import guard
    import clarabel
except ImportError:  # pragma: no cover
    clarabel = None



def svec_indices(n: int) -> tuple[np.ndarray, np.ndarray]:
    """(i, j) with i <= j, ordered by column j then row i (upper triangle, column-major)."""
    ii, jj = [], []
    for j in range(n):
        for i in range(j + 1):
            ii.append(i)
            jj.append(j)
    return np.array(ii), np.array(jj)


def svec(X: np.ndarray) -> np.ndarray:
    i, j = svec_indices(X.shape[0])
    w = np.where(i == j, 1.0, np.sqrt(2.0))
    return w * X[i, j]


def smat(v: np.ndarray, n: int) -> np.ndarray:
    i, j = svec_indices(n)
    w = np.where(i == j, 1.0, 1.0 / np.sqrt(2.0))
    X = np.zeros((n, n))
    X[i, j] = w * v
    X[j, i] = w * v
    return X


def _basis(n: int) -> list[np.ndarray]:
    """Symmetric basis E_k with svec(E_k) = e_k."""
    i, j = svec_indices(n)
    out = []
    for a, b in zip(i, j):
        E = np.zeros((n, n))
        if a == b:
            E[a, a] = 1.0
        else:
            E[a, b] = E[b, a] = 1.0 / np.sqrt(2.0)
        out.append(E)
    return out


class DirectMarginProblem:
    """The margin SDP of :mod:`dpdesign.certify.rmax`, built once, solved for many r.

    With a ``mirror`` signature J = diag(+/-1) such that J A J = A and J S_T J = -S_T
    (port-starboard symmetry: y, psi, v, r change sign), P -> J P J maps solutions of
    the +r inequality onto the -r one, so by convexity one may take P = J P J and impose
    the +r inequality only: fewer variables and one PSD cone instead of two.
    """

    def __init__(self, A_scaled, S_T: np.ndarray, mirror: np.ndarray | None = None):
        """``A_scaled``: one matrix, or a sequence of them (the vertices of a loading set, one P
        for all: the robust r_max of :mod:`dpdesign.certify.robust`)."""
        if clarabel is None:  # pragma: no cover
            raise ImportError("clarabel is not installed")
        As = [A_scaled] if isinstance(A_scaled, np.ndarray) else list(A_scaled)
        n = As[0].shape[0]
        self.n = n
        full = _basis(n)
        ii, jj = svec_indices(n)
        if mirror is not None:
            keep = [k for k, (a, b) in enumerate(zip(ii, jj)) if mirror[a] * mirror[b] > 0]
        else:
            keep = list(range(len(full)))
        self._keep = np.array(keep)
        basis = [full[k] for k in keep]
        m = len(basis)
        self.m = m
        self.mirrored = mirror is not None
        msv = n * (n + 1) // 2
        self._C0 = []
        C1 = np.empty((msv, m))
        for k, E in enumerate(basis):
            C1[:, k] = svec(E @ S_T + S_T.T @ E)
        for A in As:
            C0 = np.empty((msv, m))
            for k, E in enumerate(basis):
                C0[:, k] = svec(A.T @ E + E @ A)
            self._C0.append(C0)
        self._C1 = C1
        self._sI = svec(np.eye(n))
        self._trace_row = (ii == jj).astype(float)[self._keep]
        q = np.zeros(m + 1)
        q[-1] = -1.0
        self._q = q
        self._P = sp.csc_matrix((m + 1, m + 1))
        n_cones = len(As) * (1 if self.mirrored else 2)
        self._b = np.concatenate([[float(n)], np.zeros(n_cones * msv)])
        self._cones = [clarabel.ZeroConeT(1)] + [clarabel.PSDTriangleConeT(n)] * n_cones
        self.settings = clarabel.DefaultSettings()
        self.settings.verbose = False

    def _A(self, r: float) -> sp.csc_matrix:
        top = np.concatenate([self._trace_row, [0.0]])[None, :]
        rows = [top]
        # A x + slack = b with slack in PSD means slack = -(L(P) + s I)
        for C0 in self._C0:
            rows.append(np.hstack([C0 + r * self._C1, self._sI[:, None]]))
            if not self.mirrored:
                rows.append(np.hstack([C0 - r * self._C1, self._sI[:, None]]))
        return sp.csc_matrix(np.vstack(rows))

    def solve(self, r: float):
        """Return (status, P (n x n) or None, margin s or None)."""
        sol = clarabel_solve(self._P, self._q, self._A(r), self._b, self._cones, self.settings)
        status = clarabel_status(sol.status)
        x = np.asarray(sol.x)
        if x.size != self.m + 1 or not np.all(np.isfinite(x)):
            return status, None, None
        v = np.zeros(self.n * (self.n + 1) // 2)
        v[self._keep] = x[: self.m]
        return status, smat(v, self.n), float(x[-1])
