"""Robust r_max over a loading set: the largest yaw rate for which ONE Lyapunov matrix P satisfies
Corollary 5.1 at every vertex (quadratic stability),

    (A_k + r S_T)^T P + P (A_k + r S_T) < 0  and  (A_k - r S_T)^T P + P (A_k - r S_T) < 0,  P > 0,

for every vertex A_k of the closed loop over the loading set.  The inequalities are affine in
A_k, so P proves every closed loop in the convex hull of the vertices
(:mod:`dpdesign.modelling.loading` says which set of vessels that is), for every |r| <= r_max.

The bisection is that of :class:`~dpdesign.certify.rmax.RmaxSolver` with the margin SDP stacked
over the vertices (:class:`~dpdesign.certify.margin_sdp.DirectMarginProblem` with a list of
matrices, cvxpy with SCS as the fall-back), in the coordinates that commute with S_T balanced on
the first vertex; every P is mapped back and re-verified in float64 at every vertex
(:func:`~dpdesign.certify.rmax.check_certificate`).  A rigorous upper end is the smallest
frozen-rate bound of the vertices (the first rate at which some A_k +/- r S_T is not Hurwitz:
no P can exist there); a rate where the solver proves the stacked SDP has no positive margin is
"not certifiable" for a common P (a parameter-dependent P may still exist:
:mod:`dpdesign.certify.pdl` certifies one, and for a loading constant in time it is usually far
less conservative).

With one vertex this is the nominal r_max (same SDP, same coordinates, the same bracket to within
the tolerance).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from dpdesign.certify.bracket import BracketEnd, DegreeBracket
from dpdesign.certify.margin_sdp import DirectMarginProblem
from dpdesign.certify.rmax import CertificateCheck, check_certificate, frozen_rate_bound, polished_rate
from dpdesign.certify.scaling import commuting_balance, merge_groups, similarity
from dpdesign.core.errors import InfeasibleError, NotCertifiedError
from dpdesign.core.solvers import SolverStatus

#: backed-off rates at which a polished P is verified (as RmaxSolver)
_BACKOFFS = (1e-6, 1e-4, 1e-3)


@dataclass
class RobustRmaxResult(DegreeBracket):
    """The robust r_max with its certificate: one P, re-verified at every vertex."""

    rmax_rad_s: float
    upper_rad_s: float
    upper_end: BracketEnd
    P: np.ndarray
    vertices: tuple[str, ...]
    checks: tuple[CertificateCheck, ...]       # per vertex, at rmax_rad_s
    limiting_vertex: str                        # the vertex whose inequality is tightest at P
    rtol: float
    solves: int = 0
    elapsed_s: float = 0.0
    solver: str = "CLARABEL"
    attempts: list = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return all(c.ok for c in self.checks)


def _cvxpy_margin(As_s: list[np.ndarray], S_T: np.ndarray, r: float):
    """The stacked margin SDP through cvxpy with SCS (the fall-back)."""
    import cvxpy as cp

    from dpdesign.core.solvers import solve

    n = As_s[0].shape[0]
    P = cp.Variable((n, n), symmetric=True)
    s = cp.Variable()
    L1 = P @ S_T + S_T.T @ P
    cons = [cp.trace(P) == n]
    for A in As_s:
        L0 = A.T @ P + P @ A
        cons += [L0 + r * L1 << -s * np.eye(n), L0 - r * L1 << -s * np.eye(n)]
    out = solve(cp.Problem(cp.Maximize(s), cons), "SCS")
    Pv = None if P.value is None else 0.5 * (P.value + P.value.T)
    return out.status, Pv, (None if s.value is None else float(s.value))


def robust_rmax(As: list[np.ndarray], names: list[str], S_T: np.ndarray, rtol: float = 1e-3,
                mirror: np.ndarray | None = None, max_steps: int = 60) -> RobustRmaxResult:
    """Certified robust r_max of the closed loops ``As`` (the vertices, named by ``names``);
    a vertex whose closed loop is not Hurwitz is refused naming it (no rate is certified)."""
    t0 = time.perf_counter()
    As = [np.asarray(A, dtype=float) for A in As]
    n = As[0].shape[0]
    for A, name in zip(As, names):
        ev = np.linalg.eigvals(A)
        if np.max(ev.real) >= 0:
            raise InfeasibleError(f"at the loading vertex '{name}' the closed loop is not Hurwitz (largest real part "
                                  f"of its poles {np.max(ev.real):.4g}): the design does not stabilise the vessel "
                                  "there, so no yaw rate can be certified over the loading set")
    d = commuting_balance(As[0], S_T)
    As_s = [similarity(A, d) for A in As]
    if mirror is not None:
        J = np.asarray(mirror, dtype=float)
        if not all(np.array_equal(J[:, None] * A * J[None, :], A) for A in As) or \
                not np.array_equal(J[:, None] * S_T * J[None, :], -S_T):
            mirror = None
    scale = max(max(np.max(np.abs(np.linalg.eigvals(A))) for A in As), 1e-12)
    cap = 1e8 * scale

    def certify(Ps: np.ndarray, limit: float):
        """P mapped back and verified at every vertex at a backed-off polished rate, or None."""
        rp = min(polished_rate(A, S_T, Ps) for A in As_s)
        if not rp > 0:
            return None
        P = d[:, None] * Ps * d[None, :]
        for b in _BACKOFFS:
            rc = min(rp, limit) * (1 - b)
            if all(check_certificate(A, S_T, P, rc).ok for A in As):
                return P, rc
        return None

    best_P, lo = None, 0.0
    # a first certificate from the Lyapunov solution of each vertex (the best common one)
    for A in As_s:
        cand = certify(sla.solve_continuous_lyapunov(A.T, -np.eye(n)), cap)
        if cand is not None and cand[1] > lo:
            best_P, lo = cand
    hard = min(frozen_rate_bound(A, S_T, max(lo, 1e-6 * scale), cap) for A in As)
    hi = hard if np.isfinite(hard) else cap
    hi_end = BracketEnd.FROZEN_RATE_BOUND if np.isfinite(hard) else BracketEnd.SEARCH_CAP
    problems = {0: (d, DirectMarginProblem(As_s, S_T, mirror))}
    attempts, solves, solver = [], 0, "lyapunov"
    for _ in range(max_steps):
        if lo > 0 and hi - lo <= rtol * lo:
            break
        r = hi * 1e-3 if lo <= 0 else (float(np.sqrt(lo * hi)) if hi / lo > 2 else 0.5 * (lo + hi))
        decided = False
        # Clarabel in the balanced coordinates, then in coordinates rescaled by the best
        # certificate's diagonal (as RmaxSolver), then SCS through cvxpy if Clarabel gave nothing;
        # a rate still undecided closes the bracket as numerical (said so in the result)
        for backend in ("direct", "rescaled", "SCS"):
            if backend == "rescaled":
                if best_P is None:
                    continue
                if 1 not in problems:
                    dd = merge_groups(np.sqrt(np.abs(np.diag(best_P))), S_T)
                    problems[1] = (dd, DirectMarginProblem([similarity(A, dd) for A in As], S_T, mirror))
            if backend == "SCS" and any(a["r_rad_s"] == r and a["margin"] is not None for a in attempts):
                break   # Clarabel answered (inaccurately): SCS (10 s, first-order) is for when it returns nothing
            dk, prob = problems[0 if backend != "rescaled" else 1]
            if backend == "SCS":
                status, Ps, s = _cvxpy_margin(As_s, S_T, r)
            else:
                status, Ps, s = prob.solve(r)
                if Ps is not None and dk is not d:       # back to the first balanced coordinates
                    Ps = (dk[:, None] * Ps * dk[None, :]) / (d[:, None] * d[None, :])
            solves += 1
            attempts.append({"r_rad_s": r, "solver": "SCS" if backend == "SCS" else "CLARABEL",
                             "scaling": backend, "status": status, "margin": s})
            if Ps is not None and s is not None and s > 0:
                cand = certify(Ps, hi)
                if cand is not None:
                    if cand[1] > lo:
                        best_P, lo = cand
                        solver = "SCS" if backend == "SCS" else "CLARABEL"
                    decided = cand[1] >= r * (1 - 1e-9)
                    if not decided:       # verified below r: r itself stays open, narrow from above
                        hi, hi_end = r, BracketEnd.VERIFIED_BELOW
                        decided = True
                    break
            if status in (SolverStatus.OPTIMAL,) and s is not None and s <= 0:
                hi, hi_end = r, BracketEnd.NOT_CERTIFIABLE
                decided = True
                break
        if not decided:
            hi, hi_end = r, BracketEnd.NUMERICAL
    if best_P is None:
        raise NotCertifiedError("no common Lyapunov matrix over the loading vertices could be verified in float64 "
                                "(every attempt failed or returned a matrix that does not satisfy Corollary 5.1 at "
                                "every vertex)")
    checks = tuple(check_certificate(A, S_T, best_P, lo) for A in As)
    Ps_best = best_P / (d[:, None] * d[None, :])
    rates = [polished_rate(A, S_T, Ps_best) for A in As_s]
    return RobustRmaxResult(rmax_rad_s=lo, upper_rad_s=hi, upper_end=hi_end, P=best_P, vertices=tuple(names),
                            checks=checks, limiting_vertex=names[int(np.argmin(rates))], rtol=rtol, solves=solves,
                            elapsed_s=time.perf_counter() - t0, solver=solver, attempts=attempts)


def robust_on_grid(res: RobustRmaxResult, As: list[np.ndarray], S_T: np.ndarray,
                   mirror: np.ndarray | None = None) -> RobustRmaxResult:
    """``res`` (of :func:`robust_rmax` for the vertices ``As``) on the decimal grid of
    :mod:`dpdesign.certify.grid` in deg/s (the digits a report writes, reproducible across BLAS kernels):
    the certified value rounded down to the grid, raised by fixed-rate stacked margin SDPs (each P
    re-checked in float64 at every vertex at its grid rate) to the largest grid point certified."""
    from dpdesign.certify.grid import GRID_MIN_MARGIN, grid_bound

    t0 = time.perf_counter()
    As = [np.asarray(A, dtype=float) for A in As]
    d = commuting_balance(As[0], S_T)
    As_s = [similarity(A, d) for A in As]
    if mirror is not None:
        J = np.asarray(mirror, dtype=float)
        if not all(np.array_equal(J[:, None] * A * J[None, :], A) for A in As) or \
                not np.array_equal(J[:, None] * S_T * J[None, :], -S_T):
            mirror = None
    prob = DirectMarginProblem(As_s, S_T, mirror)
    found: dict[float, np.ndarray] = {}
    attempts = list(res.attempts)

    def holds(P: np.ndarray, r: float) -> bool:
        return all(check_certificate(A, S_T, P, r).ok for A in As)

    def test(x_deg: float) -> BracketEnd:
        r = float(np.deg2rad(x_deg))
        status, Ps, s = prob.solve(r)
        attempts.append({"r_rad_s": r, "solver": "CLARABEL", "scaling": "grid", "status": status, "margin": s})
        if Ps is not None and s is not None and 0 < s < GRID_MIN_MARGIN:
            return BracketEnd.GRID_MARGIN
        if Ps is not None and s is not None and s > 0:
            P = d[:, None] * Ps * d[None, :]
            if holds(P, r):
                found[x_deg] = P
                return BracketEnd.CERTIFIED
            return BracketEnd.BELOW_RESOLUTION if status == SolverStatus.OPTIMAL else BracketEnd.NUMERICAL
        return (BracketEnd.NOT_CERTIFIABLE if status == SolverStatus.OPTIMAL and s is not None
                else BracketEnd.NUMERICAL)

    gb = grid_bound(res.rmax_deg_s, res.upper_deg_s, res.rtol, test)
    P = found.get(gb.proof_point, res.P)
    lo = float(np.deg2rad(gb.lower))
    Ps_best = P / (d[:, None] * d[None, :])
    rates = [polished_rate(A, S_T, Ps_best) for A in As_s]
    return RobustRmaxResult(rmax_rad_s=lo, upper_rad_s=float(np.deg2rad(gb.upper)), upper_end=gb.upper_end, P=P,
                            vertices=res.vertices, checks=tuple(check_certificate(A, S_T, P, lo) for A in As),
                            limiting_vertex=res.vertices[int(np.argmin(rates))], rtol=res.rtol,
                            solves=res.solves + gb.tests, elapsed_s=res.elapsed_s + time.perf_counter() - t0,
                            solver=res.solver, attempts=attempts)


@dataclass(frozen=True)
class GridCheck:
    """The frozen-parameter sanity check at points inside the loading set, at the robust r_max:
    every A(p) +/- r S_T Hurwitz, and the robust P proving it (implied by the vertex conditions;
    checked, not assumed)."""

    points: int
    unstable: tuple[str, ...]          # points where A(p) +/- r S_T has an eigenvalue with Re >= 0
    not_proved: tuple[str, ...]        # points where the robust P fails the float64 re-check
    max_real_part: float               # the largest real part of A(p) +/- r S_T over the grid

    @property
    def ok(self) -> bool:
        return not self.unstable and not self.not_proved


def frozen_grid_check(As: list[np.ndarray], names: list[str], S_T: np.ndarray, P: np.ndarray,
                      r: float) -> GridCheck:
    """:class:`GridCheck` of the closed loops ``As`` at the points ``names``."""
    unstable, not_proved, worst = [], [], -np.inf
    for A, name in zip(As, names):
        re = max(float(np.max(np.linalg.eigvals(A + sgn * r * S_T).real)) for sgn in (1.0, -1.0))
        worst = max(worst, re)
        if re >= 0:
            unstable.append(name)
        if not check_certificate(A, S_T, P, r).ok:
            not_proved.append(name)
    return GridCheck(len(As), tuple(unstable), tuple(not_proved), worst)


__all__ = ["RobustRmaxResult", "robust_rmax", "robust_on_grid", "GridCheck", "frozen_grid_check"]
