"""Parameter-dependent robust r_max over a loading set: one Lyapunov matrix P_i per vertex, affine
over the hull, proven by vertex and vertex-pair LMIs (less conservative than the one P of
:mod:`dpdesign.certify.robust`, which stays available and is reported beside it).

**Theorem** (affine parameter-dependent Lyapunov matrix on a simplex; the vertex and pair
conditions of Ramos & Peres, "An LMI condition for the robust stability of uncertain
continuous-time linear systems", IEEE Trans. Automatic Control 47(4), 675-678, 2002; the margin s
and the relaxation of the pair terms by 2 s / (N - 1) are stated and proved here, so the
certificate rests on the proof below, not on the citation).  Let A(lambda) = sum_i lambda_i A_i
over the unit simplex (N >= 2 vertices), P(lambda) = sum_i lambda_i P_i and
Q_ij = A_i^T P_j + P_j A_i.  If for some s > 0

    P_i > 0,    Q_ii <= -s I  (every i),    Q_ij + Q_ji <= 2 s / (N - 1) I  (every i < j),

with the first two strict, then P(lambda) > 0 and A(lambda)^T P(lambda) + P(lambda) A(lambda) < 0
for every lambda in the simplex.  *Proof.* A(lambda)^T P(lambda) + P(lambda) A(lambda) =
sum_i lambda_i^2 Q_ii + sum_{i<j} lambda_i lambda_j (Q_ij + Q_ji) <= s (-sum_i lambda_i^2 +
(1 - sum_i lambda_i^2) / (N - 1)) I = -s (N sum_i lambda_i^2 - 1) / (N - 1) I <= 0 (using
2 sum_{i<j} lambda_i lambda_j = 1 - sum_i lambda_i^2 and sum_i lambda_i^2 >= 1/N), and strictly,
because the strict vertex inequalities leave a margin eps > 0 with Q_ii <= -(s + eps) I, which
adds -eps sum_i lambda_i^2 I <= -(eps / N) I.  P(lambda) > 0 as a convex combination.  With one
vertex the conditions are Corollary 5.1 itself (the nominal r_max).

**Applied to Corollary 5.1.** The loading is constant in time (a frozen parameter) and the yaw
rate varies, |r(t)| <= r_max.  S_T does not depend on the loading, so for each sign the matrices
A_i +/- r S_T are the vertices of the hull of the set's closed loops shifted by +/- r S_T, and the
theorem with the SAME P_i for both signs gives, for every loading lambda in the hull, one matrix
P(lambda) satisfying both inequalities (5.28) at r_max, hence (affine in r) at every |r| <= r_max:
V = z^T P(lambda) z proves exponential stability of z' = (A(lambda) + r(t) S_T) z for every
yaw-rate history within the bound.  The vertex and pair LMIs are the proof; :func:`interior_check`
re-checks (5.28) with P(lambda) at loadings inside the set, as evidence.  Not covered: a loading
that changes while the vessel turns (a time-varying lambda adds dP/dt to V'; the common P covers
that too).  The hull is that of the vertex closed loops in (M^-1, M^-1 D)
(:mod:`dpdesign.modelling.loading`; for ``ranges`` the box of factors maps into it by
multilinearity, with the product weights as lambda: :meth:`LoadingSet.weights_of`).

A dilated (Finsler) form with one slack pair common to the vertices (Peaucelle, Arzelier,
Bachelier & Bernussou, Systems & Control Letters 40(1), 2000) was tried first: on the Cybership II
PID it certifies 661 deg/s against 690.7 here, with a 2n x 2n LMI per vertex whose shared slack
makes the interior-point step ~20 times slower.

**Numerics** (as :mod:`dpdesign.certify.robust`): bisection on r of the margin SDP

    maximise s  s.t.  Q_ii(r) <= -s I,  Q_ij(r) + Q_ji(r) <= 2 s / (N - 1) I,  sum_i trace P_i = n N

(Q at A_i + r S_T and at A_i - r S_T) in the coordinates that commute with S_T balanced on the
first vertex, built once and handed to Clarabel directly; with a port-starboard mirror J
(J A_i J = A_i, J S_T J = -S_T at every vertex) P_i = J P_i J and the + inequalities only (exact,
by averaging a solution with its mirror image).  Every solution is mapped back to the original
coordinates, polished (the largest rate at which its P_i pass the float64 check, by bisection) and
re-verified in float64 (:func:`check_pdl`: eigenvalues of every P_i, Q_ii and Q_ij + Q_ji after an
exact power-of-two congruence, each with its rounding bound added on the unsafe side, against the
theorem's inequalities).  A solve that fails or is inaccurate narrows nothing on its own: it is
retried in coordinates rescaled by the best certificate and then through cvxpy with SCS, and a
rate still undecided closes the bracket as numerical (:class:`~dpdesign.certify.bracket.BracketEnd`),
never as infeasible.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from dpdesign.certify.bracket import BracketEnd, DegreeBracket
from dpdesign.certify.margin_sdp import smat, svec, svec_indices
from dpdesign.certify.rmax import CertificateCheck, check_certificate, frozen_rate_bound, max_eig_scaled, polished_rate
from dpdesign.certify.scaling import commuting_balance, merge_groups, similarity
from dpdesign.core.errors import InfeasibleError, NotCertifiedError
from dpdesign.core.solvers import SolverStatus, clarabel_solve, clarabel_status

try:  # pragma: no cover - import guard
    import clarabel
except ImportError:  # pragma: no cover
    clarabel = None

#: backed-off rates at which a certificate is verified when it fails at the solver's rate
BACKOFFS = (1e-6, 1e-4, 1e-3)
#: the first rates tried below a frozen-loading bound hi: hi (1 - f rtol) for f in turn (then bisection)
PROBES = (0.5, 4.0, 20.0, 100.0)
#: bisection steps of the polish (the largest rate the float64 check accepts, above the solver's rate, to
#: rtol / 4: each step is one float64 check of every vertex and pair, ~25 ms for 8 vertices)
POLISH_STEPS = 4


def pair_weight(N: int) -> float:
    """The factor 2 / (N - 1) of the pair inequalities (0 for one vertex: no pairs)."""
    return 2.0 / (N - 1) if N > 1 else 0.0


def _q(A: np.ndarray, P: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A^T P + P A (symmetrised) and the entrywise bound |A|^T |P| + |P| |A| of its rounding."""
    X = A.T @ P + P @ A
    aA, aP = np.abs(A), np.abs(P)
    return 0.5 * (X + X.T), aA.T @ aP + aP @ aA


@dataclass(frozen=True)
class PdlCheck:
    """Float64 re-check of the theorem's inequalities at rate r with the margin s chosen from the
    unscaled eigenvalues (midway between the largest pair term / (2 / (N - 1)) and the smallest
    -lambda_max(Q_ii)): the sign of every P_i, of Q_ii + s I and of Q_ij + Q_ji - 2 s / (N - 1) I
    (both signs of r), each after an exact power-of-two congruence (same inertia), with its rounding
    bound added on the unsafe side.  The ``*_scaled`` values are those congruence-scaled largest
    eigenvalues plus tolerance: only their sign means something (< 0 required)."""

    r: float
    n_vertices: int
    s: float                            # the margin the inequalities were checked with (> 0)
    min_P_scaled: float                 # min_i of -(lambda_max(-T P_i T) + tol)  (> 0 required)
    vertex_scaled: tuple[float, ...]    # per vertex, max over the signs of Q_ii + s I   (< 0 required)
    pair_scaled: float                  # max over pairs and signs of Q_ij + Q_ji - c s I (< 0 required)
    worst_pair: tuple[int, int] | None

    @property
    def ok(self) -> bool:
        return (self.s > 0 and self.min_P_scaled > 0 and max(self.vertex_scaled) < 0
                and (self.n_vertices == 1 or self.pair_scaled < 0))

    def as_dict(self) -> dict:
        return {"r_rad_s": self.r, "s": self.s, "P_scaled": self.min_P_scaled,
                "vertex_scaled": max(self.vertex_scaled), "pair_scaled": self.pair_scaled, "ok": self.ok}


def simplex_check(blocks: dict, Ps, r: float) -> PdlCheck:
    """The theorem's inequalities for the matrices ``blocks[(k, i, j)] = (Q_ij, rounding bound)`` of
    one or more families k (e.g. the two signs of r), with ``Ps`` the P_i, in float64
    (:class:`PdlCheck`): the margin s from the unscaled eigenvalues, then the signs."""
    Ps = [0.5 * (P + P.T) for P in Ps]
    N = len(Ps)
    c = pair_weight(N)
    minP = np.inf
    for P in Ps:
        lam, tol = max_eig_scaled(-P, np.zeros_like(P))
        minP = min(minP, -lam - tol)
    fams = sorted({k for k, _, _ in blocks})
    pairs = {(k, i, j): (blocks[k, i, j][0] + blocks[k, j, i][0], blocks[k, i, j][1] + blocks[k, j, i][1])
             for k in fams for i, j in itertools.combinations(range(N), 2)}
    s_d = min(-np.linalg.eigvalsh(blocks[k, i, i][0])[-1] for k in fams for i in range(N))
    s_p = max((np.linalg.eigvalsh(X)[-1] / c for X, _ in pairs.values()), default=-np.inf)
    s = 0.5 * (max(s_p, 0.0) + s_d)
    m = blocks[fams[0], 0, 0][0].shape[0]
    I = np.eye(m)
    vert = [-np.inf] * N
    for k in fams:
        for i in range(N):
            X, E = blocks[k, i, i]
            lam, tol = max_eig_scaled(X + s * I, E)
            vert[i] = max(vert[i], lam + tol)
    worst, pair_val = None, -np.inf
    for (_, i, j), (X, E) in pairs.items():
        lam, tol = max_eig_scaled(X - c * s * I, E)
        if lam + tol > pair_val:
            pair_val, worst = lam + tol, (i, j)
    return PdlCheck(float(r), N, float(s), float(minP), tuple(float(v) for v in vert), float(pair_val), worst)


def check_pdl(As: list[np.ndarray], S_T: np.ndarray, Ps, r: float) -> PdlCheck:
    """The theorem's inequalities for the vertices ``As`` with ``Ps`` at rate ``r`` (both signs), in
    float64 (:class:`PdlCheck`)."""
    Ps = [0.5 * (P + P.T) for P in Ps]
    N = len(As)
    blocks = {}
    for sgn in (1.0, -1.0):
        Bs = [A + sgn * r * S_T for A in As]
        for i, j in itertools.product(range(N), repeat=2):
            blocks[sgn, i, j] = _q(Bs[i], Ps[j])
    return simplex_check(blocks, Ps, r)


@dataclass(frozen=True)
class PdlCertificate:
    """The vertex matrices P_i (original coordinates); P(lambda) = sum_i lambda_i P_i."""

    P: tuple[np.ndarray, ...]

    def at(self, weights) -> np.ndarray:
        w = np.asarray(weights, dtype=float)
        return sum(wi * Pi for wi, Pi in zip(w, self.P))


def reduced_basis(n: int, J: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """The svec entries a symmetric n x n variable keeps under the mirror signature J (entries
    (a, b) with J_a J_b > 0; all without J) and their orthonormal basis matrices E_k (nb, n, n):
    P = sum_k p_k E_k with p the reduced svec (off-diagonal entries scaled by 1/sqrt(2))."""
    ii, jj = svec_indices(n)
    keep = np.array([k for k, (a, b) in enumerate(zip(ii, jj)) if J is None or J[a] * J[b] > 0])
    E = np.zeros((len(keep), n, n))
    for k, idx in enumerate(keep):
        a, b = ii[idx], jj[idx]
        if a == b:
            E[k, a, a] = 1.0
        else:
            E[k, a, b] = E[k, b, a] = 1.0 / np.sqrt(2.0)
    return keep, E


class PdlMarginProblem:
    """The margin SDP of the module docstring for the (scaled) vertices ``As``, built once and solved
    for many r by Clarabel directly; x = [reduced svec(P_1), ..., reduced svec(P_N), s]."""

    def __init__(self, As: list[np.ndarray], S_T: np.ndarray, mirror: np.ndarray | None = None):
        if clarabel is None:  # pragma: no cover
            raise ImportError("clarabel is not installed")
        As = [np.asarray(A, dtype=float) for A in As]
        n, N = As[0].shape[0], len(As)
        self.n, self.N = n, N
        J = None if mirror is None else np.asarray(mirror, dtype=float)
        ii, jj = svec_indices(n)
        keep, E = reduced_basis(n, J)
        self._keep = keep
        nb = len(keep)
        self._nb = nb
        w = np.where(ii == jj, 1.0, np.sqrt(2.0))

        def lin(B):          # columns svec(B^T E_k + E_k B)
            X = np.einsum("ji,kjl->kil", B, E) + np.einsum("kij,jl->kil", E, B)
            return (w[None, :] * X[:, ii, jj]).T

        C1 = lin(S_T)
        msv = n * (n + 1) // 2
        self.m = N * nb + 1
        sI = svec(np.eye(n))
        c = pair_weight(N)
        rows0, rows1 = [], []
        signs = (1.0,) if J is not None else (1.0, -1.0)
        C0 = [lin(A) for A in As]
        for sgn in signs:
            for i in range(N):
                R0, R1 = np.zeros((msv, self.m)), np.zeros((msv, self.m))
                R0[:, i * nb:(i + 1) * nb] = C0[i]
                R1[:, i * nb:(i + 1) * nb] = sgn * C1
                R0[:, -1] = sI
                rows0.append(R0)
                rows1.append(R1)
            for i, j in itertools.combinations(range(N), 2):
                R0, R1 = np.zeros((msv, self.m)), np.zeros((msv, self.m))
                R0[:, j * nb:(j + 1) * nb] += C0[i]           # A_i^T P_j + P_j A_i
                R0[:, i * nb:(i + 1) * nb] += C0[j]           # A_j^T P_i + P_i A_j
                R1[:, j * nb:(j + 1) * nb] += sgn * C1
                R1[:, i * nb:(i + 1) * nb] += sgn * C1
                R0[:, -1] = -c * sI                            # Q_ij + Q_ji - c s I <= 0
                rows0.append(R0)
                rows1.append(R1)
        top = np.zeros(self.m)
        for i in range(N):
            top[i * nb:(i + 1) * nb] = (ii == jj)[keep]
        self._top = top[None, :]
        self._R0 = np.vstack(rows0)
        self._R1 = np.vstack(rows1)
        self._b = np.concatenate([[float(n * N)], np.zeros(self._R0.shape[0])])
        self._cones = [clarabel.ZeroConeT(1)] + [clarabel.PSDTriangleConeT(n)] * len(rows0)
        self._q = np.zeros(self.m)
        self._q[-1] = -1.0
        self._Pq = sp.csc_matrix((self.m, self.m))
        self.settings = clarabel.DefaultSettings()
        self.settings.verbose = False

    def decode(self, x: np.ndarray) -> tuple[np.ndarray, ...]:
        n, nb = self.n, self._nb
        out = []
        for i in range(self.N):
            v = np.zeros(n * (n + 1) // 2)
            v[self._keep] = x[i * nb:(i + 1) * nb]
            out.append(smat(v, n))
        return tuple(out)

    def solve(self, r: float):
        """(status, the P_i in the problem's coordinates or None, margin s or None)."""
        A = sp.csc_matrix(np.vstack([self._top, self._R0 + r * self._R1]))
        sol = clarabel_solve(self._Pq, self._q, A, self._b, self._cones, self.settings)
        status = clarabel_status(sol.status)
        x = np.asarray(sol.x)
        if x.size != self.m or not np.all(np.isfinite(x)):
            return status, None, None
        return status, self.decode(x), float(x[-1])


def cvxpy_pdl_margin(As_s: list[np.ndarray], S_T: np.ndarray, r: float, solver: str = "SCS"):
    """The same margin SDP through cvxpy (both signs, no mirror reduction): the SCS fall-back and the
    tests' independent formulation.  Returns (status, P_i or None, s or None)."""
    import cvxpy as cp

    from dpdesign.core.solvers import solve

    n, N = As_s[0].shape[0], len(As_s)
    Ps = [cp.Variable((n, n), symmetric=True) for _ in As_s]
    s = cp.Variable()
    c = pair_weight(N)
    cons = [sum(cp.trace(P) for P in Ps) == n * N]
    I = np.eye(n)
    for sg in (1.0, -1.0):
        Bs = [A + sg * r * S_T for A in As_s]
        cons += [Bs[i].T @ Ps[i] + Ps[i] @ Bs[i] << -s * I for i in range(N)]
        cons += [Bs[i].T @ Ps[j] + Ps[j] @ Bs[i] + Bs[j].T @ Ps[i] + Ps[i] @ Bs[j] << c * s * I
                 for i, j in itertools.combinations(range(N), 2)]
    out = solve(cp.Problem(cp.Maximize(s), cons), solver)
    if s.value is None or any(P.value is None for P in Ps):
        return out.status, None, None
    return out.status, tuple(0.5 * (P.value + P.value.T) for P in Ps), float(s.value)


@dataclass
class PdlRmaxResult(DegreeBracket):
    """The parameter-dependent robust r_max with its certificate, re-verified at the vertices."""

    rmax_rad_s: float
    upper_rad_s: float
    upper_end: BracketEnd
    certificate: PdlCertificate
    vertices: tuple[str, ...]
    check: PdlCheck                    # at rmax_rad_s
    vertex_rates: tuple[float, ...]    # per vertex, the largest rate P_i proves at A_i alone
    rtol: float
    solves: int = 0
    elapsed_s: float = 0.0
    solver: str = "CLARABEL"
    attempts: list = field(default_factory=list)

    @property
    def limiting_vertex(self) -> str:
        """The vertex whose own inequality is tightest at the certificate (the largest polished rate
        of Corollary 5.1 with its P_i alone is the smallest there)."""
        return self.vertices[int(np.argmin(self.vertex_rates))]

    @property
    def ok(self) -> bool:
        return self.check.ok


def mirror_of(As, S_T, mirror):
    """``mirror`` when J A J = A at every vertex and J S_T J = -S_T hold exactly, else None."""
    if mirror is None:
        return None
    J = np.asarray(mirror, dtype=float)
    if all(np.array_equal(J[:, None] * A * J[None, :], A) for A in As) and \
            np.array_equal(J[:, None] * S_T * J[None, :], -S_T):
        return J
    return None


def pdl_rmax(As: list[np.ndarray], names: list[str], S_T: np.ndarray, rtol: float = 1e-3,
             mirror: np.ndarray | None = None, start: tuple[float, np.ndarray] | None = None,
             upper: float | None = None, max_steps: int = 60) -> PdlRmaxResult:
    """Certified parameter-dependent r_max of the vertex closed loops ``As`` (named ``names``).
    ``start``: (rate, P) of a common-P certificate (e.g. :func:`~dpdesign.certify.robust.robust_rmax`'s),
    P_i = P a first certificate and the lower end of the bisection.  ``upper``: a decided upper end of
    Corollary 5.1 at one loading of the set (the frozen-loading bound: P(lambda) there would be such a
    certificate, so none of this form exists above it); the first rate tried is just below it (the
    parameter-dependent value is often that bound).  A vertex whose closed loop is not Hurwitz is
    refused, naming it."""
    t0 = time.perf_counter()
    As = [np.asarray(A, dtype=float) for A in As]
    for A, name in zip(As, names):
        ev = np.linalg.eigvals(A)
        if np.max(ev.real) >= 0:
            raise InfeasibleError(f"at the loading vertex '{name}' the closed loop is not Hurwitz (largest real part "
                                  f"of its poles {np.max(ev.real):.4g}): no yaw rate can be certified over the set")
    d = commuting_balance(As[0], S_T)
    J = mirror_of(As, S_T, mirror)
    scale = max(max(np.max(np.abs(np.linalg.eigvals(A))) for A in As), 1e-12)
    cap = 1e8 * scale

    def certify(Ps_s, dk: np.ndarray, r: float, limit: float):
        """The P_i mapped back, verified in float64 at r (or a backed-off rate) and polished up to
        ``limit``: (P_i, rate) or None."""
        Ps = tuple(dk[:, None] * P * dk[None, :] for P in Ps_s)
        good = None
        for b in (0.0,) + BACKOFFS:
            if check_pdl(As, S_T, Ps, r * (1 - b)).ok:
                good = r * (1 - b)
                break
        if good is None:
            return None
        top = min(limit, good * (1 + 4 * max(rtol, 1e-3)))
        for _ in range(POLISH_STEPS if top > good else 0):
            mid = 0.5 * (good + top)
            if check_pdl(As, S_T, Ps, mid).ok:
                good = mid
            else:
                top = mid
        return Ps, good

    best, lo = None, 0.0
    if start is not None and start[0] > 0:
        r0, P0 = start
        if check_pdl(As, S_T, [P0] * len(As), r0).ok:
            best, lo = tuple(P0 for _ in As), float(r0)
    hard = min(frozen_rate_bound(A, S_T, max(lo, 1e-6 * scale), cap) for A in As)
    hi = hard if np.isfinite(hard) else cap
    hi_end = BracketEnd.FROZEN_RATE_BOUND if np.isfinite(hard) else BracketEnd.SEARCH_CAP
    if upper is not None and lo < upper < hi:
        hi, hi_end = float(upper), BracketEnd.FROZEN_LOADING_BOUND
    # from just below the frozen-loading bound down: the parameter-dependent value is usually within
    # a fraction of a percent of it, where a bisection from the common-P value needs ~10 solves
    probes = [f * rtol for f in PROBES] if upper is not None and lo > 0 else []
    problems = {0: (d, PdlMarginProblem([similarity(A, d) for A in As], S_T, J))}
    attempts, solves, solver = [], 0, "common-P" if best is not None else "none"
    for _ in range(max_steps):
        if lo > 0 and hi - lo <= rtol * lo:
            break
        r = hi * 1e-3 if lo <= 0 else (float(np.sqrt(lo * hi)) if hi / lo > 2 else 0.5 * (lo + hi))
        while probes:
            cand_r = hi * (1 - probes.pop(0))
            if cand_r > lo * (1 + 0.5 * rtol):
                r = cand_r
                break
        decided = False
        for backend in ("direct", "rescaled", "SCS"):
            if backend == "rescaled":
                if best is None:
                    continue
                if 1 not in problems:
                    dd = merge_groups(np.sqrt(np.abs(np.diag(sum(best) / len(best)))), S_T)
                    problems[1] = (dd, PdlMarginProblem([similarity(A, dd) for A in As], S_T, J))
            if backend == "SCS" and any(a["r_rad_s"] == r and a["margin"] is not None for a in attempts):
                break     # Clarabel answered (inaccurately): SCS (first order) is for when it returns nothing
            if backend == "SCS":
                dk = d
                status, Ps_s, s = cvxpy_pdl_margin([similarity(A, d) for A in As], S_T, r)
            else:
                dk, prob = problems[0 if backend == "direct" else 1]
                status, Ps_s, s = prob.solve(r)
            solves += 1
            attempts.append({"r_rad_s": r, "solver": "SCS" if backend == "SCS" else "CLARABEL",
                             "scaling": backend, "status": str(status), "margin": s})
            if Ps_s is not None and s is not None and s > 0:
                cand = certify(Ps_s, dk, r, hi)
                if cand is not None:
                    if cand[1] > lo:
                        best, lo = cand
                        solver = "SCS" if backend == "SCS" else "CLARABEL"
                    decided = cand[1] >= r * (1 - 1e-9)
                    if not decided:       # verified below r only: r stays open, narrow from above
                        hi, hi_end = r, BracketEnd.VERIFIED_BELOW
                        decided = True
                    break
            if status == SolverStatus.OPTIMAL and s is not None and s <= 0:
                hi, hi_end = r, BracketEnd.NOT_CERTIFIABLE
                decided = True
                break
        if not decided:
            hi, hi_end = r, BracketEnd.NUMERICAL
    if best is None:
        raise NotCertifiedError("no parameter-dependent certificate over the loading vertices could be verified in "
                                "float64 (every attempt failed or returned matrices that do not satisfy the vertex "
                                "and pair inequalities)")
    return PdlRmaxResult(rmax_rad_s=lo, upper_rad_s=max(hi, lo), upper_end=hi_end,
                         certificate=PdlCertificate(tuple(best)), vertices=tuple(names),
                         check=check_pdl(As, S_T, best, lo),
                         vertex_rates=tuple(polished_rate(A, S_T, P) for A, P in zip(As, best)), rtol=rtol,
                         solves=solves,
                         elapsed_s=time.perf_counter() - t0, solver=solver, attempts=attempts)


@dataclass(frozen=True)
class InteriorCheck:
    """Corollary 5.1 with P(lambda) re-checked in float64 at loadings inside the set (evidence: the
    vertex and pair conditions are the proof)."""

    points: int
    not_proved: tuple[str, ...]
    worst_lambda: float               # the largest lambda_max of (5.28) over the points (< 0)

    @property
    def ok(self) -> bool:
        return not self.not_proved


def interior_check(As: list[np.ndarray], weights, names: list[str], S_T: np.ndarray, cert: PdlCertificate,
                   r: float) -> InteriorCheck:
    """:func:`~dpdesign.certify.rmax.check_certificate` of A(lambda) with P(lambda) at rate ``r`` for
    the closed loops ``As`` of loadings with hull weights ``weights``."""
    checks: list[CertificateCheck] = [check_certificate(A, S_T, cert.at(w), r) for A, w in zip(As, weights)]
    worst = max((max(c.lambda_max_plus, c.lambda_max_minus) for c in checks), default=-np.inf)
    return InteriorCheck(len(checks), tuple(nm for nm, c in zip(names, checks) if not c.ok), float(worst))


__all__ = ["simplex_check", "PdlCertificate", "PdlRmaxResult", "PdlCheck", "PdlMarginProblem", "InteriorCheck",
           "check_pdl", "cvxpy_pdl_margin", "pair_weight", "pdl_rmax", "interior_check", "mirror_of"]
