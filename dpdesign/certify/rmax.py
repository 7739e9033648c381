"""Certified yaw-rate bound r_max of a commutating design, thesis Corollary 5.1.

The closed loop z' = (A_c + r S_T) z (5.25) is exponentially stable for all
|r(t)| <= r_max if some P = P^T > 0 satisfies

    A_c^T P + P A_c + r (P S_T + S_T^T P) < 0   and
    A_c^T P + P A_c - r (P S_T + S_T^T P) < 0          (5.28)

(linear in r, so both signs cover the whole interval).  The generalised
eigenvalue problem (5.28) is quasi-convex in r and is solved here as a
bisection on r of the well-posed *margin* problem

    maximise s  subject to  L_+(P) <= -s I,  L_-(P) <= -s I,  trace(P) = n

(homogeneous in P, so normalised; always feasible; s* > 0 iff r is
certifiable), posed in balanced coordinates that commute with S_T (see
:mod:`dpdesign.certify.scaling`).  Every feasible P is *polished*: the largest r it
proves is 1 / max |eig(L_1, -L_0)| (L_0 = A^T P + P A, L_1 = P S_T + S_T^T P).

Nothing is trusted without a float64 re-check in the original coordinates:
lambda_min(P) > 0 and lambda_max(L_+/-(P, r_max)) < 0, with a tolerance of a
few hundred units of round-off of the matrices involved.  A step whose solve
fails or is inaccurate is retried after rescaling and then with SCS; a step
that still cannot be decided closes the bracket as "not certified
(numerical)", never as "infeasible".  A rigorous upper bound comes from the
frozen-rate test: the LMI at r implies that A_c + rho S_T is Hurwitz for every
|rho| <= r.
"""

from __future__ import annotations

import time
import warnings as _warnings
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from dpdesign.certify.bracket import BracketEnd, DegreeBracket
from dpdesign.certify.margin_sdp import DirectMarginProblem
from dpdesign.certify.scaling import commuting_balance, merge_groups, similarity
from dpdesign.core.errors import InfeasibleError, NotCertifiedError
from dpdesign.core.solvers import DEFAULT_SOLVERS, SolveOutcome, solve, solver_version

#: default relative width of the final bracket (hi - lo) / lo
DEFAULT_RTOL = 1e-3
#: the certified value is the polished value reduced by this relative amount
POLISH_BACKOFF = 1e-5


@dataclass(frozen=True)
class CertificateCheck:
    """Float64 re-check of a Corollary 5.1 certificate at a given r.

    The eigenvalues are those of the matrices after an exact power-of-two
    congruence (see :func:`check_certificate`): their signs are those of the
    matrices in the original coordinates.
    """

    r: float
    lambda_min_P: float
    lambda_max_plus: float
    lambda_max_minus: float
    tol_P: float
    tol_L: float

    @property
    def ok(self) -> bool:
        return (self.lambda_min_P > self.tol_P and self.lambda_max_plus < -self.tol_L
                and self.lambda_max_minus < -self.tol_L)

    def as_dict(self) -> dict:
        return {"r_rad_s": self.r, "lambda_min_P": self.lambda_min_P,
                "lambda_max_plus": self.lambda_max_plus, "lambda_max_minus": self.lambda_max_minus,
                "tol_P": self.tol_P, "tol_L": self.tol_L, "ok": self.ok}


def lyapunov_terms(A: np.ndarray, S_T: np.ndarray, P: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """L_0 = A^T P + P A and L_1 = P S_T + S_T^T P of eq. (5.27)."""
    L0 = A.T @ P + P @ A
    L1 = P @ S_T + S_T.T @ P
    return 0.5 * (L0 + L0.T), 0.5 * (L1 + L1.T)


def _pow2_jacobi(X: np.ndarray) -> np.ndarray:
    """Powers of two t_i ~ 1/sqrt(|X_ii|): the congruence diag(t) X diag(t) is exact in floating point."""
    dg = np.abs(np.diag(X))
    dg = np.where(dg > 0, dg, 1.0)
    return 2.0 ** np.round(-0.5 * np.log2(dg))


def max_eig_scaled(X: np.ndarray, E: np.ndarray) -> tuple[float, float]:
    """lambda_max of X and a rounding bound, both after an exact power-of-two congruence.

    By Sylvester's law of inertia diag(t) X diag(t) has the same inertia as X; with t
    powers of two the congruence introduces no rounding, while the eigenvalue solver's
    error (relative to the norm) becomes small relative to the small eigenvalues.
    ``E`` bounds the entrywise rounding error of X (|A|^T|P| + |P||A| terms).
    """
    t = _pow2_jacobi(X)
    Xs = t[:, None] * X * t[None, :]
    Es = t[:, None] * E * t[None, :]
    n = X.shape[0]
    eps = np.finfo(float).eps
    tol = 4 * n * eps * (np.linalg.norm(Es, 2) + np.linalg.norm(Xs, 2))
    return float(np.linalg.eigvalsh(0.5 * (Xs + Xs.T))[-1]), float(tol)


def check_certificate(A: np.ndarray, S_T: np.ndarray, P: np.ndarray, r: float) -> CertificateCheck:
    """Eigenvalues of P and of both inequalities (5.28) at r, in float64.

    Each matrix is checked after an exact power-of-two congruence (same inertia);
    the tolerance bounds the rounding of forming the matrix and of the eigensolver.
    """
    P = 0.5 * (P + P.T)
    L0, L1 = lyapunov_terms(A, S_T, P)
    aA, aP, aS = np.abs(A), np.abs(P), np.abs(S_T)
    E = aA.T @ aP + aP @ aA + abs(r) * (aP @ aS + aS.T @ aP)
    lam_plus, tol_plus = max_eig_scaled(L0 + r * L1, E)
    lam_minus, tol_minus = max_eig_scaled(L0 - r * L1, E)
    lam_negP, tol_P = max_eig_scaled(-P, np.zeros_like(P))
    return CertificateCheck(
        r=float(r),
        lambda_min_P=-lam_negP,
        lambda_max_plus=lam_plus,
        lambda_max_minus=lam_minus,
        tol_P=tol_P,
        tol_L=max(tol_plus, tol_minus),
    )


def polished_rate(A: np.ndarray, S_T: np.ndarray, P: np.ndarray) -> float:
    """The largest r for which P satisfies (5.28): 1 / max |eig(L_1, -L_0)|.

    Returns 0 if -L_0 is not positive definite (P proves nothing).
    """
    L0, L1 = lyapunov_terms(A, S_T, 0.5 * (P + P.T))
    try:
        mu = sla.eigh(L1, -L0, eigvals_only=True)
    except (np.linalg.LinAlgError, sla.LinAlgError):
        return 0.0
    m = float(np.max(np.abs(mu))) if mu.size else 0.0
    return float("inf") if m == 0.0 else 1.0 / m


def frozen_rate_bound(A: np.ndarray, S_T: np.ndarray, r_start: float, cap: float) -> float:
    """Smallest rho > 0 found where A + rho S_T or A - rho S_T is not Hurwitz.

    Any such rho is a rigorous upper bound on the Corollary 5.1 r_max; returns
    ``inf`` if none is found below ``cap``.
    """
    def unstable(rho: float) -> bool:
        return max(np.max(np.linalg.eigvals(A + rho * S_T).real),
                   np.max(np.linalg.eigvals(A - rho * S_T).real)) >= 0.0

    rho_prev, rho = 0.0, max(r_start, 1e-12)
    while rho <= cap:
        if unstable(rho):
            lo, hi = rho_prev, rho
            while hi - lo > 1e-9 * hi:
                mid = 0.5 * (lo + hi)
                lo, hi = (lo, mid) if unstable(mid) else (mid, hi)
            return hi
        rho_prev, rho = rho, rho * 1.25
    return float("inf")


@dataclass
class RmaxStep:
    """One bisection step: the r tested and what each solver attempt said."""

    r: float
    attempts: list[dict]
    certified: bool
    outcome: BracketEnd | None = None
    note: str = ""

    def end(self, outcome: BracketEnd, r_verified: float | None = None) -> None:
        """Record how the step ended (the prose of :meth:`BracketEnd.describe` as its note)."""
        self.outcome = outcome
        self.note = outcome.describe(r_verified)


@dataclass
class RmaxResult(DegreeBracket):
    """Certified lower bound on r_max with the final bracket and its certificate."""

    rmax_rad_s: float
    upper_rad_s: float
    upper_reason: str
    upper_end: BracketEnd
    frozen_bound_rad_s: float
    rtol: float
    P: np.ndarray
    check: CertificateCheck
    scaling: np.ndarray
    solver: str
    solver_version: str
    steps: list[RmaxStep] = field(default_factory=list)
    elapsed_s: float = 0.0

    @property
    def bracket_rel_width(self) -> float:
        return (self.upper_rad_s - self.rmax_rad_s) / self.rmax_rad_s if self.rmax_rad_s > 0 else float("inf")

    @property
    def converged(self) -> bool:
        """True when the final bracket is within the requested relative width and its upper
        end was not set by numerical trouble."""
        return (self.bracket_rel_width <= self.rtol * (1 + 1e-9)
                and self.upper_end is not BracketEnd.NUMERICAL)

    @property
    def numerical_trouble(self) -> bool:
        """True when some step could not be decided for numerical reasons."""
        return any(s.outcome is BracketEnd.NUMERICAL for s in self.steps)

    @property
    def solves(self) -> int:
        return sum(len(s.attempts) for s in self.steps)


#: SCS settings of the one-rate margin SDP of :meth:`RmaxSolver.certify_rate` (the certificate is the float64
#: re-check of its P, so the solver needs only a P well inside both inequalities: 4.8 s at 80 states, where
#: the interior-point margin SDP takes 68 s)
RATE_SCS = {"eps_abs": 1e-4, "eps_rel": 1e-4, "max_iters": 20_000}
#: ... and the retry when that P does not certify (margins of ~1e-5 at trace P = n, e.g. Cybership II's PID)
RATE_SCS_FINE = {"eps_abs": 1e-7, "eps_rel": 1e-7, "max_iters": 50_000}
#: a margin below minus this from the first SCS solve ends the attempt (no retry at RATE_SCS_FINE): 10 times
#: its tolerance (Cybership II's PID loop, true margin +7e-6, comes back at -2.3e-5 from SCS at 1e-4)
RATE_SCS_NO_MARGIN = 1e-3
#: the one-rate solve of :meth:`RmaxSolver.certify_rate`: below RATE_SCS_STATES states interior point (Clarabel)
#: first, as in the bisection; from there SCS at RATE_SCS first (0.8 s at 40 states, 4.8 s at 80 where the
#: margin is well scaled), then Clarabel below RATE_CLARABEL_STATES (stiff closed loops, e.g. a DP plant with
#: decay 0.001 and a bandwidth of 100 rad/s, where SCS needs RATE_SCS_FINE and 30 s at 40 states; Clarabel
#: 2-3 s), then SCS at RATE_SCS_FINE
RATE_SCS_STATES = 40
RATE_CLARABEL_STATES = 60
#: from this many states a prescribed rate is checked by :meth:`RmaxSolver.certify_rate` (one margin SDP)
#: instead of the bisection (~20 of them: 27 s at 40 states, ~20 min at 80), by the LMI synthesis'
#: independent certificate and by ``dpdesign rmax check`` (unless ``--bisect``)
RATE_ONLY_STATES = 40


class CvxpyMarginProblem:
    """max s s.t. A~^T P + P A~ +/- r (P S + S^T P) <= -s I, trace P = n (cvxpy, r a Parameter)."""

    def __init__(self, A_scaled: np.ndarray, S_T: np.ndarray):
        import cvxpy as cp

        n = A_scaled.shape[0]
        self.n = n
        self.P = cp.Variable((n, n), symmetric=True)
        self.s = cp.Variable()
        self.r = cp.Parameter(nonneg=True)
        L0 = A_scaled.T @ self.P + self.P @ A_scaled
        L1 = self.P @ S_T + S_T.T @ self.P
        I = np.eye(n)
        self.problem = cp.Problem(cp.Maximize(self.s), [
            L0 + self.r * L1 << -self.s * I,
            L0 - self.r * L1 << -self.s * I,
            cp.trace(self.P) == n,
        ])

    def solve(self, r: float, solver: str, options: dict | None = None, time_limit: float | None = None):
        self.r.value = r
        out = solve(self.problem, solver, time_limit=time_limit, options=options)
        P = self.P.value
        s = None if self.s.value is None else float(self.s.value)
        return out, (None if P is None else 0.5 * (P + P.T)), s


class RmaxSolver:
    """Bisection for Corollary 5.1 with certification, rescaling and fall-back.

    Parameters: ``rtol`` is the relative width at which the bracket is final;
    ``solvers`` the fall-back order; ``scale`` False disables balancing (only
    for the benchmark's naive comparison and tests).
    """

    def __init__(self, rtol: float = DEFAULT_RTOL, solvers: tuple[str, ...] = DEFAULT_SOLVERS,
                 scale: bool = True, max_steps: int = 80, direct: bool = True):
        if not 0 < rtol < 1:
            raise ValueError(f"rtol must be in (0, 1); got {rtol}")
        self.rtol = rtol
        self.solvers = tuple(solvers)
        self.scale = scale
        self.max_steps = max_steps
        self.direct = direct

    def solve(self, A: np.ndarray, S_T: np.ndarray, mirror: np.ndarray | None = None) -> RmaxResult:
        """Certified r_max for z' = (A + r S_T) z, |r| <= r_max (any S_T, e.g. (5.25) or (4.92)).

        ``mirror`` (optional) is a +/-1 signature J of the states; when J A J = A and
        J S_T J = -S_T hold exactly (a port-starboard symmetric vessel), the margin SDP
        uses the symmetry reduction of :class:`DirectMarginProblem`.  The certificate is
        checked on both inequalities regardless.
        """
        t0 = time.perf_counter()
        A = np.asarray(A, dtype=float)
        n = A.shape[0]
        ev = np.linalg.eigvals(A)
        if np.max(ev.real) >= 0:
            raise InfeasibleError(
                f"the closed-loop matrix A_c is not Hurwitz (largest real part of its poles "
                f"{np.max(ev.real):.4g}); no yaw rate can be certified (r_max = 0)")
        d = commuting_balance(A, S_T) if self.scale else np.ones(n)
        if mirror is not None:
            J = np.asarray(mirror, dtype=float)
            if not (J.shape == (n,) and np.all(np.abs(J) == 1)
                    and np.array_equal(J[:, None] * A * J[None, :], A)
                    and np.array_equal(J[:, None] * S_T * J[None, :], -S_T)):
                mirror = None
        scalings = [d]
        As = similarity(A, d)
        # S_T commutes with diag(d); keep the exact matrix
        # initial certified lower bound from the Lyapunov solution in balanced coordinates
        P0s = sla.solve_continuous_lyapunov(As.T, -np.eye(n))
        best_P, best_r, best_solver = None, 0.0, "lyapunov"
        r0 = polished_rate(As, S_T, P0s)
        steps: list[RmaxStep] = []
        scale_A = max(np.max(np.abs(ev)), 1e-12)
        cap = 1e8 * scale_A
        if r0 > 0:
            cand = self._certify(A, S_T, d, P0s, r0, cap)
            if cand is not None:
                best_P, best_r = cand
        hard_hi = frozen_rate_bound(A, S_T, max(best_r, 1e-6 * scale_A), cap)
        hi = hard_hi if np.isfinite(hard_hi) else cap
        hi_end = BracketEnd.FROZEN_RATE_BOUND if np.isfinite(hard_hi) else BracketEnd.SEARCH_CAP
        hi_reason = hi_end.describe()
        lo = best_r
        problems: dict[tuple[int, str], object] = {}

        def run(k: int, backend: str, r: float):
            key = (k, "direct" if backend == "direct" else "cvxpy")
            if key not in problems:
                As_k = similarity(A, scalings[k])
                problems[key] = (DirectMarginProblem(As_k, S_T, mirror) if backend == "direct"
                                 else CvxpyMarginProblem(As_k, S_T))
            prob = problems[key]
            if backend == "direct":
                status, Ps, s = prob.solve(r)
                return SolveOutcome("CLARABEL", status, s), Ps, s
            return prob.solve(r, backend)

        first = "direct" if self.solvers[0] == "CLARABEL" and self.direct else self.solvers[0]

        feasible_pts: list[tuple[float, float]] = []  # (r, margin) in the first scaling
        numerical_in_a_row = 0
        for _ in range(self.max_steps):
            if lo > 0 and (hi - lo) <= self.rtol * lo:
                break
            if numerical_in_a_row >= 3:
                break  # say so (upper_reason) rather than bisect down on solver failures
            r = self._next_rate(lo, hi, feasible_pts)
            step = RmaxStep(r=r, attempts=[], certified=False)
            steps.append(step)
            decided = False
            plan = [(0, first)]  # (scaling index, backend)
            rescaled = fell_back = False
            while plan:
                k, backend = plan.pop(0)
                out, Ps, s = run(k, backend, r)
                att = {"solver": "CLARABEL" if backend == "direct" else backend,
                       "interface": "direct" if backend == "direct" else "cvxpy",
                       "status": out.status, "margin": s, "scaling": k}
                if out.error:
                    att["error"] = out.error
                step.attempts.append(att)
                if Ps is not None and s is not None and s > 0:
                    dk = scalings[k]
                    rp = polished_rate(similarity(A, dk), S_T, Ps)
                    cand = self._certify(A, S_T, dk, Ps, rp, hi) if rp >= r * (1 - 1e-9) else None
                    if cand is not None:
                        P_orig, rc = cand
                        if rc > best_r:
                            best_P, best_r, best_solver = P_orig, rc, att["solver"]
                        lo = max(lo, rc)
                        if k == 0 and out.solved:
                            feasible_pts.append((r, s))
                        if rc >= r:
                            step.certified = True
                            step.end(BracketEnd.CERTIFIED)
                        else:
                            step.end(BracketEnd.VERIFIED_BELOW, rc)
                        decided = True
                        break
                if out.solved and s is not None and s <= 0:
                    step.end(BracketEnd.NOT_CERTIFIABLE)
                    decided = True
                    break
                # a rescaled attempt first (cheap), using the best certificate's diagonal
                if not rescaled and best_P is not None and self.scale:
                    rescaled = True
                    dd = merge_groups(np.sqrt(np.abs(np.diag(best_P))), S_T)
                    scalings.append(dd)
                    plan.append((len(scalings) - 1, first))
                    continue
                if out.solved:
                    # optimal with a positive margin that float64 cannot confirm: the margin is
                    # below the verification resolution; more solvers will not change that
                    step.end(BracketEnd.BELOW_RESOLUTION)
                    decided = True
                    break
                if not fell_back:
                    fell_back = True
                    if first == "direct":
                        plan.append((0, "CLARABEL"))
                    plan.extend((0, sv) for sv in self.solvers[1:])
            if not step.certified:
                if not decided:
                    step.end(BracketEnd.NUMERICAL)
                    numerical_in_a_row += 1
                else:
                    numerical_in_a_row = 0
                hi = min(hi, r)
                hi_end, hi_reason = step.outcome, step.note
            else:
                numerical_in_a_row = 0
        elapsed = time.perf_counter() - t0
        if best_P is None:
            raise NotCertifiedError(
                "no r_max certificate could be verified in float64 (every solver attempt failed or "
                "returned a matrix that does not satisfy Corollary 5.1); the design may be badly scaled")
        check = check_certificate(A, S_T, best_P, best_r)
        if not check.ok:  # pragma: no cover - _certify guarantees it
            raise NotCertifiedError("internal: stored certificate does not re-verify")
        return RmaxResult(
            rmax_rad_s=best_r, upper_rad_s=hi, upper_reason=hi_reason, upper_end=hi_end,
            frozen_bound_rad_s=hard_hi, rtol=self.rtol, P=best_P, check=check,
            scaling=d, solver=best_solver,
            solver_version=solver_version(best_solver) if best_solver != "lyapunov" else "scipy " + _scipy_version(),
            steps=steps, elapsed_s=elapsed)

    def solve_on_grid(self, A: np.ndarray, S_T: np.ndarray, mirror: np.ndarray | None = None) -> RmaxResult:
        """:meth:`solve`, then :meth:`on_grid`: the bound a report writes."""
        return self.on_grid(self.solve(A, S_T, mirror), A, S_T, mirror)

    def on_grid(self, res: RmaxResult, A: np.ndarray, S_T: np.ndarray, mirror: np.ndarray | None = None) -> RmaxResult:
        """``res`` (a result of :meth:`solve` for ``A``, ``S_T``) on the decimal grid of
        :mod:`dpdesign.certify.grid` in deg/s: the certified value rounded down to the grid step
        10^floor(log10(rtol r_max)) deg/s, raised by fixed-rate margin SDPs (balanced coordinates of
        ``res``, each P re-checked in float64 at its grid rate) to the largest grid point certified; the
        upper end is the first grid point that is not.  The digits a report writes, reproducible across
        BLAS kernels; the returned certificate P is the one that re-verifies at the grid value."""
        from dpdesign.certify.grid import GRID_MIN_MARGIN, grid_bound

        t0 = time.perf_counter()
        A = np.asarray(A, dtype=float)
        n = A.shape[0]
        d = res.scaling
        if mirror is not None:
            J = np.asarray(mirror, dtype=float)
            if not (J.shape == (n,) and np.array_equal(J[:, None] * A * J[None, :], A)
                    and np.array_equal(J[:, None] * S_T * J[None, :], -S_T)):
                mirror = None
        prob = DirectMarginProblem(similarity(A, d), S_T, mirror)
        found: dict[float, np.ndarray] = {}
        steps = list(res.steps)

        def test(x_deg: float) -> BracketEnd:
            r = float(np.deg2rad(x_deg))
            status, Ps, s = prob.solve(r)
            step = RmaxStep(r=r, attempts=[{"solver": "CLARABEL", "interface": "direct", "status": status,
                                            "margin": s, "scaling": 0, "grid": True}], certified=False)
            steps.append(step)
            if Ps is not None and s is not None and 0 < s < GRID_MIN_MARGIN:
                step.end(BracketEnd.GRID_MARGIN)
                return BracketEnd.GRID_MARGIN
            if Ps is not None and s is not None and s > 0:
                P = d[:, None] * Ps * d[None, :]
                if check_certificate(A, S_T, P, r).ok:
                    found[x_deg] = P
                    step.certified = True
                    step.end(BracketEnd.CERTIFIED)
                    return BracketEnd.CERTIFIED
                step.end(BracketEnd.BELOW_RESOLUTION if status == "optimal" else BracketEnd.NUMERICAL)
                return step.outcome
            step.end(BracketEnd.NOT_CERTIFIABLE if status == "optimal" and s is not None else BracketEnd.NUMERICAL)
            return step.outcome

        gb = grid_bound(res.rmax_deg_s, res.upper_deg_s, self.rtol, test)
        P = found.get(gb.proof_point, res.P)
        r_lo = float(np.deg2rad(gb.lower))
        return RmaxResult(
            rmax_rad_s=r_lo, upper_rad_s=float(np.deg2rad(gb.upper)), upper_reason=gb.upper_end.describe(),
            upper_end=gb.upper_end, frozen_bound_rad_s=res.frozen_bound_rad_s, rtol=self.rtol, P=P,
            check=check_certificate(A, S_T, P, r_lo), scaling=d, solver=res.solver, solver_version=res.solver_version,
            steps=steps, elapsed_s=res.elapsed_s + time.perf_counter() - t0)

    def _next_rate(self, lo: float, hi: float, pts: list[tuple[float, float]]) -> float:
        """Next r to test: geometric bisection while the bracket is wide, then a
        safeguarded secant step on the margin s(r) (which vanishes at r_max),
        aimed just past the predicted root, else plain bisection."""
        if lo <= 0:
            return hi * 1e-3
        if hi / lo > 2.0:
            return float(np.sqrt(lo * hi))
        mid = 0.5 * (lo + hi)
        if len(pts) >= 2:
            (r1, s1), (r2, s2) = sorted(pts)[-2:]
            if s1 > s2 > 0 and r2 > r1:
                root = r2 + s2 * (r2 - r1) / (s1 - s2)
                guess = root * (1 + 0.3 * self.rtol)
                if lo * (1 + 0.5 * self.rtol) < guess < hi * (1 - 0.5 * self.rtol):
                    return float(guess)
                if guess >= hi * (1 - 0.5 * self.rtol):
                    return float(max(hi / (1 + 0.9 * self.rtol), mid))
                return float(min(lo * (1 + 0.9 * self.rtol), mid))
        return float(mid)

    def certify_rate(self, A: np.ndarray, S_T: np.ndarray, target: float,
                     hint: np.ndarray | None = None, time_limit=None, quick: bool = False) -> RmaxResult | None:
        """A certificate of Corollary 5.1 at a rate of at least ``target`` without the bisection (for closed
        loops of 40-80 states, where one interior-point margin SDP takes 2-70 s and the bisection ~20 of
        them): first the Lyapunov matrix ``hint`` (original coordinates, e.g. the certificate of a nearby
        closed loop), then the margin SDP at ``target`` in the balanced coordinates, by the solvers of
        :data:`RATE_SCS_STATES` / :data:`RATE_CLARABEL_STATES` in turn (a margin clearly below zero,
        :data:`RATE_SCS_NO_MARGIN`, ends the attempt); each matrix is polished (its own largest rate) and
        verified in float64 (:func:`check_certificate`) at the backed-off rate, which must reach ``target``.
        The bracket is not resolved: its upper end is the frozen-rate bound (or the search cap).  None when
        nothing certifies.  ``time_limit()``: seconds left for the solves (None: no limit), called before each
        (it may raise).  ``quick`` (from :data:`RATE_SCS_STATES` states): the first SCS solve only, for a
        search that has seen it certify on a nearby closed loop (a margin SCS cannot resolve then counts as
        not certified)."""
        t0 = time.perf_counter()
        A = np.asarray(A, dtype=float)
        n = A.shape[0]
        # necessary: A and both frozen matrices A +/- target S_T Hurwitz (else no P exists; eigenvalues only)
        ev = np.linalg.eigvals(A)
        if np.max(ev.real) >= 0 or any(np.max(np.linalg.eigvals(M).real) >= 0
                                       for M in (A + target * S_T, A - target * S_T)):
            return None
        scale_A = max(float(np.max(np.abs(ev))), 1e-12)
        cap = 1e8 * scale_A
        steps: list[RmaxStep] = []
        found, scaling = None, np.ones(n)
        if hint is not None and hint.shape == (n, n) and np.all(np.isfinite(hint)):
            step = RmaxStep(r=target, attempts=[{"solver": "hint", "interface": "polish", "status": "given"}],
                            certified=False)
            steps.append(step)
            cand = self._certify(A, S_T, np.ones(n), 0.5 * (hint + hint.T), polished_rate(A, S_T, hint), cap)
            if cand is not None and cand[1] >= target:
                found, solver = cand, "hint"
                step.certified = True
                step.end(BracketEnd.CERTIFIED)
        if found is None:
            d = commuting_balance(A, S_T) if self.scale else np.ones(n)
            As = similarity(A, d)
            prob = CvxpyMarginProblem(As, S_T)
            plan = ([("CLARABEL", None), ("SCS", RATE_SCS_FINE)] if n < RATE_SCS_STATES
                    else [("SCS", RATE_SCS), ("CLARABEL", None), ("SCS", RATE_SCS_FINE)] if n < RATE_CLARABEL_STATES
                    else [("SCS", RATE_SCS), ("SCS", RATE_SCS_FINE)])
            if quick and n >= RATE_SCS_STATES:
                plan = plan[:1]
            step = RmaxStep(r=target, attempts=[], certified=False)
            steps.append(step)
            out = marg = None
            for name, opts in plan:
                left = None if time_limit is None else time_limit()
                out, Ps, marg = prob.solve(target, name, options=opts, time_limit=left)
                step.attempts.append({"solver": name, "interface": "cvxpy", "status": out.status, "margin": marg,
                                      "scaling": 0, **({"eps": opts["eps_abs"]} if opts else {})})
                if Ps is not None and marg is not None and marg > 0:
                    cand = self._certify(A, S_T, d, Ps, polished_rate(As, S_T, Ps), cap)
                    if cand is not None and cand[1] >= target:
                        found, solver, scaling = cand, name, d
                        step.certified = True
                        step.end(BracketEnd.CERTIFIED)
                        break
                if name == "CLARABEL" and out.solved and marg is not None and marg <= 0:
                    break          # an accurate solver found no margin: SCS would not either
                if name == "SCS" and opts is RATE_SCS and marg is not None and marg < -RATE_SCS_NO_MARGIN:
                    break          # clearly no margin (beyond SCS's tolerance): the other solves would not find one
            if found is None:
                step.end(BracketEnd.NOT_CERTIFIABLE if out.solved and marg is not None and marg <= 0
                         else BracketEnd.NUMERICAL)
                return None
        P, rc = found
        hard_hi = frozen_rate_bound(A, S_T, rc, cap)
        hi, end = (hard_hi, BracketEnd.FROZEN_RATE_BOUND) if np.isfinite(hard_hi) else (cap, BracketEnd.SEARCH_CAP)
        return RmaxResult(
            rmax_rad_s=rc, upper_rad_s=max(hi, rc), upper_reason=end.describe(), upper_end=end,
            frozen_bound_rad_s=hard_hi, rtol=self.rtol, P=P, check=check_certificate(A, S_T, P, rc),
            scaling=scaling, solver=solver,
            solver_version=solver_version(solver) if solver != "hint" else "scipy " + _scipy_version(),
            steps=steps, elapsed_s=time.perf_counter() - t0)

    @staticmethod
    def _certify(A: np.ndarray, S_T: np.ndarray, d: np.ndarray, Ps: np.ndarray, rp: float,
                 cap: float = float("inf")):
        """Map a scaled P back (P = T P~ T) and verify it at a backed-off rate."""
        P = d[:, None] * Ps * d[None, :]
        if not np.isfinite(rp):
            rp = cap  # P proves every rate; certify up to the search cap
        for backoff in (POLISH_BACKOFF, 1e-4, 1e-3):
            rc = min(rp, cap) * (1 - backoff)
            if check_certificate(A, S_T, P, rc).ok:
                return P, rc
        return None


def _scipy_version() -> str:
    import scipy

    return scipy.__version__


def naive_rmax(A: np.ndarray, S: np.ndarray, rtol: float = 1e-3, verify: bool = False) -> tuple[float, int]:
    """Naive reference: plain bisection in the raw coordinates, rebuilding the cvxpy problem
    for every r and trusting the solver's status (no balancing, no polishing, no float64
    check).  Used by the benchmarks as the baseline and by the report to show how much a
    straightforward solve of (5.28) under-certifies; its value is *not* a certificate.
    ``verify``: count a step as feasible only if :func:`check_certificate` accepts the
    solver's P in float64 (the honest naive baseline of benchmarks/bench_observer.py)."""
    import cvxpy as cp

    n = A.shape[0]

    def feasible(r: float) -> bool:
        P = cp.Variable((n, n), symmetric=True)
        s = cp.Variable()
        L0 = A.T @ P + P @ A
        L1 = P @ S + S.T @ P
        prob = cp.Problem(cp.Maximize(s), [L0 + r * L1 << -s * np.eye(n), L0 - r * L1 << -s * np.eye(n),
                                           cp.trace(P) == n])
        with _warnings.catch_warnings():
            _warnings.simplefilter("ignore")
            try:
                prob.solve(solver="CLARABEL")
            except cp.error.SolverError:
                return False
        ok = prob.status == cp.OPTIMAL and s.value is not None and s.value > 0
        return ok and (not verify or check_certificate(A, S, P.value, r).ok)

    solves = 0
    lo, hi = 0.0, 1.0
    while True:
        solves += 1
        if not feasible(hi):
            break
        lo, hi = hi, 2 * hi
    while hi - lo > rtol * max(lo, 1e-12):
        mid = 0.5 * (lo + hi)
        solves += 1
        if feasible(mid):
            lo = mid
        else:
            hi = mid
    return lo, solves
