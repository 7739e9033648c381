"""A certified upper bound on the worst-case H-inf norm of a closed-loop channel over a loading set:
the bounded-real lemma with a parameter-dependent Lyapunov matrix P(lambda) = sum_i lambda_i P_i.

**Bounded-real lemma** (strict form; Boyd, El Ghaoui, Feron & Balakrishnan, *Linear Matrix
Inequalities in System and Control Theory*, SIAM 1994, section 2.7.3; thesis (5.31)): if P > 0 and

    Phi(A, B, C, D, P, g) = [[A^T P + P A, P B, C^T], [B^T P, -g I, D^T], [C, D, -g I]] < 0

then A is Hurwitz and ||C (sI - A)^-1 B + D||_inf < g.

**Over the hull.** With (A, B, C, D)(lambda) = sum_i lambda_i (A_i, B_i, C_i, D_i) (for the DP
closed loop A and the disturbance input B are affine in (M^-1, M^-1 D), the outputs, rows of I and
of -K, do not depend on the loading: checked by the caller at interior loadings) and P(lambda)
affine, Phi is quadratic in lambda; with sum_j lambda_j = 1 the affine terms are written as
quadratic ones, so Phi(lambda) = sum_{i,j} lambda_i lambda_j Phi_ij with

    Phi_ij = [[A_i^T P_j + P_j A_i, P_j B_i, (C_i + C_j)^T / 2], [B_i^T P_j, -g I, (D_i + D_j)^T / 2],
              [(C_i + C_j) / 2, (D_i + D_j) / 2, -g I]],

and the theorem of :mod:`dpdesign.certify.pdl` (Phi_ii <= -s I, Phi_ij + Phi_ji <= 2 s / (N - 1) I,
the first strict, s > 0; its proof uses only this quadratic form in lambda and P_i > 0) gives
Phi(lambda) < 0 and P(lambda) > 0 at every loading of the hull: g bounds the H-inf norm of the
channel at every loading in the set, not only at the grid points where it was computed.

**Numerics.** One SDP per channel: minimise g subject to Phi_ii <= -eps I and
Phi_ij + Phi_ji <= 2 eps / (N - 1) I (eps = :data:`EPS_REL` times the grid's largest norm, so that
the solution is strictly feasible by more than the rounding), in coordinates balanced on the first
vertex (T A T^-1, T B, C T^-1: the norm is unchanged and Phi transforms by the congruence
blkdiag(T, I, I)), built once and handed to Clarabel directly, with the port-starboard mirror
reduction when the channel has it, and the input and output scaled by powers of two so that the
scaled norm is of order one (exact; the level scales back exactly).  The level reported is the solver's g rounded up by
:data:`LEVEL_BACKOFF` (a larger g only makes Phi more negative); it counts only after the float64
re-check in the original coordinates (:func:`~dpdesign.certify.pdl.simplex_check`: the sign of every
P_i, Phi_ii + s I and Phi_ij + Phi_ji - 2 s / (N - 1) I with rounding bounds); a solve that fails,
is inaccurate without a certificate that passes, or gives nothing that passes is retried with a
larger margin and then reported as :attr:`BoundOutcome.NOT_CERTIFIED`, never as a bound.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import scipy.sparse as sp

from dpdesign.certify.margin_sdp import smat, svec, svec_indices
from dpdesign.certify.pdl import PdlCheck, pair_weight, reduced_basis, simplex_check
from dpdesign.certify.scaling import commuting_balance
from dpdesign.core.solvers import clarabel_solve, clarabel_status

try:  # pragma: no cover - import guard
    import clarabel
except ImportError:  # pragma: no cover
    clarabel = None

#: the margin eps of the SDP relative to the largest norm over the grid (the problem's scale)
EPS_REL = (1e-6, 1e-4)
#: the certified level is the solver's g times (1 + this)
LEVEL_BACKOFF = 1e-6


class BoundOutcome(StrEnum):
    CERTIFIED = "certified"
    NOT_CERTIFIED = "not-certified"


@dataclass(frozen=True)
class HinfHullBound:
    """The certified upper bound g on the channel's H-inf norm over the hull (or why there is none)."""

    outcome: BoundOutcome
    level: float                       # nan when not certified
    check: PdlCheck | None
    status: str
    solves: int
    elapsed_s: float
    P: tuple[np.ndarray, ...] = ()
    io_scale: tuple[float, float] = (1.0, 1.0)   # (beta, kappa): the P_i and the check are for the channel with
    #                                             B / beta, C / kappa, D / (beta kappa), level / (beta kappa)

    @property
    def ok(self) -> bool:
        return self.outcome is BoundOutcome.CERTIFIED


def _blocks(As, Bs, Cs, Ds, Ps, g):
    """Phi_ij (symmetrised) with entrywise rounding bounds, for :func:`simplex_check`."""
    N = len(As)
    out = {}
    for i, j in itertools.product(range(N), repeat=2):
        A, B, P = As[i], Bs[i], Ps[j]
        C, D = 0.5 * (Cs[i] + Cs[j]), 0.5 * (Ds[i] + Ds[j])
        m, p = B.shape[1], C.shape[0]
        X = np.block([[A.T @ P + P @ A, P @ B, C.T], [B.T @ P, -g * np.eye(m), D.T], [C, D, -g * np.eye(p)]])
        aA, aB, aP = np.abs(A), np.abs(B), np.abs(P)
        E = np.block([[aA.T @ aP + aP @ aA, aP @ aB, np.zeros((A.shape[0], p))],
                      [aB.T @ aP, g * np.eye(m), np.zeros((m, p))],
                      [np.zeros((p, A.shape[0])), np.zeros((p, m)), g * np.eye(p)]])
        out[0, i, j] = (0.5 * (X + X.T), E)
    return out


def check_hull_bound(As, Bs, Cs, Ds, Ps, g: float) -> PdlCheck:
    """The bounded-real inequalities over the hull at level ``g`` with the P_i ``Ps``, in float64."""
    return simplex_check(_blocks(As, Bs, Cs, Ds, [0.5 * (P + P.T) for P in Ps], g), Ps, g)


def recheck_hull_bound(As, Bs, Cs, Ds, Ps, level: float, io_scale: tuple[float, float]) -> PdlCheck:
    """A stated hull bound re-verified in float64 without solving: :func:`check_hull_bound` of the
    channel scaled by the stated powers of two ``io_scale`` = (beta, kappa), as :func:`hull_hinf_bound`
    certified it, at ``level`` / (beta kappa) with the stated P_i."""
    beta, kappa = io_scale
    return check_hull_bound([np.asarray(A, dtype=float) for A in As], [np.asarray(B, dtype=float) / beta for B in Bs],
                            [np.asarray(C, dtype=float) / kappa for C in Cs],
                            [np.asarray(D, dtype=float) / (beta * kappa) for D in Ds], list(Ps),
                            level / (beta * kappa))


def _mirror_signs(As, Bs, Cs, J):
    """(sigma_B, sigma_C) with J B_i = sigma_B B_i and C_i J = sigma_C C_i at every vertex (and
    J A_i J = A_i), or None: then P_i = J P_i J loses nothing (averaging with the mirror image)."""
    if J is None or not all(np.array_equal(J[:, None] * A * J[None, :], A) for A in As):
        return None
    sb = sc = None
    for sgn in (1.0, -1.0):
        if all(np.array_equal(J[:, None] * B, sgn * B) for B in Bs):
            sb = sgn
        if all(np.array_equal(C * J[None, :], sgn * C) for C in Cs):
            sc = sgn
    return None if sb is None or sc is None else (sb, sc)


class HullBrlProblem:
    """min g s.t. Phi_ii <= -eps I, Phi_ij + Phi_ji <= 2 eps / (N - 1) I (scaled data), Clarabel directly;
    x = [reduced svec(P_1), ..., reduced svec(P_N), g].  ``common``: one P for every vertex (P_i = P,
    x = [reduced svec(P), g]) and the vertex conditions only: for a common P, Phi_ij + Phi_ji =
    Phi_ii + Phi_jj, so the pair conditions follow (quadratic H-inf bound, N cones instead of
    N (N + 1) / 2 and one P instead of N: for large loops)."""

    def __init__(self, As, Bs, Cs, Ds, J: np.ndarray | None, common: bool = False):
        if clarabel is None:  # pragma: no cover
            raise ImportError("clarabel is not installed")
        n, N = As[0].shape[0], len(As)
        self.common = common
        m, p = Bs[0].shape[1], Cs[0].shape[0]
        self.n, self.N = n, N
        K = n + m + p
        keep, E = reduced_basis(n, J)
        self._keep, nb = keep, len(keep)
        self._nb = nb
        iK, jK = svec_indices(K)
        wK = np.where(iK == jK, 1.0, np.sqrt(2.0))

        def sv(stack):
            return (wK[None, :] * stack[:, iK, jK]).T

        def lin(A, B):       # columns: svec of [[A^T E + E A, E B, 0], [B^T E, 0, 0], [0, 0, 0]]
            X = np.zeros((nb, K, K))
            X[:, :n, :n] = np.einsum("ji,kjl->kil", A, E) + np.einsum("kij,jl->kil", E, A)
            EB = np.einsum("kij,jl->kil", E, B)
            X[:, :n, n:n + m] = EB
            X[:, n:n + m, :n] = np.transpose(EB, (0, 2, 1))
            return sv(X)

        gcol = svec(np.diag(np.r_[np.zeros(n), -np.ones(m + p)]))
        self.m = (1 if common else N) * nb + 1
        c = pair_weight(N)
        L = [lin(A, B) for A, B in zip(As, Bs)]

        def const(Cm, Dm):
            X = np.zeros((K, K))
            X[n + m:, :n] = Cm
            X[:n, n + m:] = Cm.T
            X[n + m:, n:n + m] = Dm
            X[n:n + m, n + m:] = Dm.T
            return svec(X)

        rows, consts, eps_w = [], [], []
        for i in range(N):
            R = np.zeros((len(iK), self.m))
            k = 0 if common else i
            R[:, k * nb:(k + 1) * nb] = L[i]
            R[:, -1] = gcol
            rows.append(R)
            consts.append(const(Cs[i], Ds[i]))
            eps_w.append(1.0)            # Phi_ii + eps I <= 0
        for i, j in [] if common else itertools.combinations(range(N), 2):
            R = np.zeros((len(iK), self.m))
            R[:, j * nb:(j + 1) * nb] += L[i]
            R[:, i * nb:(i + 1) * nb] += L[j]
            R[:, -1] = 2 * gcol
            rows.append(R)
            consts.append(const(Cs[i] + Cs[j], Ds[i] + Ds[j]))
            eps_w.append(-c)             # Phi_ij + Phi_ji - c eps I <= 0
        self._A = sp.csc_matrix(np.vstack(rows))
        self._consts = consts
        self._epsw = eps_w
        self._sI = svec(np.eye(K))
        self._cones = [clarabel.PSDTriangleConeT(K)] * len(rows)
        self._q = np.zeros(self.m)
        self._q[-1] = 1.0
        self._Pq = sp.csc_matrix((self.m, self.m))
        self.settings = clarabel.DefaultSettings()
        self.settings.verbose = False

    def solve(self, eps: float):
        """(status, P_i (scaled coordinates) or None, g or None)."""
        # A x + s = b, s in PSD, s = -(Phi_lin x + Phi_const + w eps I)
        b = np.concatenate([-(cst + w * eps * self._sI) for cst, w in zip(self._consts, self._epsw)])
        sol = clarabel_solve(self._Pq, self._q, self._A, b, self._cones, self.settings)
        status = clarabel_status(sol.status)
        x = np.asarray(sol.x)
        if x.size != self.m or not np.all(np.isfinite(x)):
            return status, None, None
        n, nb = self.n, self._nb
        Ps = []
        for i in range(1 if self.common else self.N):
            v = np.zeros(n * (n + 1) // 2)
            v[self._keep] = x[i * nb:(i + 1) * nb]
            Ps.append(smat(v, n))
        return status, tuple(Ps * self.N if self.common else Ps), float(x[-1])


def _pow2(x: float) -> float:
    return float(2.0 ** np.round(np.log2(x))) if x > 0 and np.isfinite(x) else 1.0


def hull_hinf_bound(As, Bs, Cs, Ds, scale: float, mirror: np.ndarray | None = None,
                    common: bool = False, eps_rel: tuple[float, ...] = EPS_REL) -> HinfHullBound:
    """The certified H-inf bound over the hull of the vertex channels (A_i, B_i, C_i, D_i);
    ``scale``: a norm of the order of the result (the grid's largest), which sets the margin;
    ``common``: one P for every vertex (:class:`HullBrlProblem`; the same float64 check with every
    P_i = P); ``eps_rel``: the margins tried in turn (:data:`EPS_REL`)."""
    t0 = time.perf_counter()
    As = [np.asarray(A, dtype=float) for A in As]
    Bs = [np.asarray(B, dtype=float) for B in Bs]
    Cs = [np.asarray(C, dtype=float) for C in Cs]
    Ds = [np.asarray(D, dtype=float) for D in Ds]
    # exact power-of-two input / output scaling so that the scaled norm is of order one (a full-scale
    # vessel's w -> x channel is ~1e-7 in SI units): T^ = T / (beta kappa), the level scales back exactly
    beta = _pow2(max(float(np.max(np.abs(B))) for B in Bs))
    kappa = _pow2(max(scale, 1e-300) / beta)
    Bs = [B / beta for B in Bs]
    Cs = [C / kappa for C in Cs]
    Ds = [D / (beta * kappa) for D in Ds]
    scale = scale / (beta * kappa)
    d = commuting_balance(As[0], None)
    As_s = [(d[:, None] * A) / d[None, :] for A in As]
    Bs_s = [d[:, None] * B for B in Bs]
    Cs_s = [C / d[None, :] for C in Cs]
    J = None if mirror is None else np.asarray(mirror, dtype=float)
    J = J if J is not None and _mirror_signs(As_s, Bs_s, Cs_s, J) is not None else None
    prob = HullBrlProblem(As_s, Bs_s, Cs_s, Ds, J, common)
    status, solves = "not solved", 0
    for rel in eps_rel:
        status, Ps_s, g = prob.solve(rel * scale)
        solves += 1
        if Ps_s is None or g is None or not g > 0:
            continue
        Ps = tuple(d[:, None] * P * d[None, :] for P in Ps_s)
        level = g * (1 + LEVEL_BACKOFF)
        chk = check_hull_bound(As, Bs, Cs, Ds, Ps, level)
        if chk.ok:
            return HinfHullBound(BoundOutcome.CERTIFIED, float(level * beta * kappa), chk, str(status), solves,
                                 time.perf_counter() - t0, Ps, (beta, kappa))
    return HinfHullBound(BoundOutcome.NOT_CERTIFIED, float("nan"), None, str(status), solves,
                         time.perf_counter() - t0)


__all__ = ["BoundOutcome", "HinfHullBound", "HullBrlProblem", "check_hull_bound", "hull_hinf_bound",
           "recheck_hull_bound", "EPS_REL", "LEVEL_BACKOFF"]
