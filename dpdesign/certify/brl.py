"""The bounded-real certificate of a fixed state-feedback closed loop, formed in double-double.

For the closed loop A_cl = A - B_u K, C_cl = C_z - D_zu K (D_zw = 0) the strict bounded-real lemma
(thesis (5.31) in the Lyapunov matrix P = g X^-1; App. A): if P > 0 and

    R(P) = A_cl^T P + P A_cl + C_cl^T C_cl + c (P B_w)(P B_w)^T < 0,    c = 1 / g^2,

then A_cl is Hurwitz and ||T_zw||_inf < g.  (R < 0 is the Schur complement of
[[A_cl^T P + P A_cl + C_cl^T C_cl, P B_w], [B_w^T P, -g^2 I]] < 0.)

Why double-double: near the H-inf optimum the gain grows (||K|| ~ 3e4-6e4 at 40-80 states 1e-5 above
the optimum) and R(P) is a difference of terms ~1e7 times larger than its margin.  Formed in float64 the
rounding of A_cl^T P alone exceeds the margin, so no float64 check can tell; the Riccati solution of a
float64 solver is, moreover, only accurate to ~1e-9 of those terms.  Here

1. P is the stabilising solution of R(P) + eps g^2 I = 0 (scipy's CARE in float64, the margin eps
   taken from a descending ladder until the solution exists, is > 0 and stabilising), refined by
   Newton's method with the residual formed in double-double (each step one float64 Lyapunov
   equation), and kept as the double-double pair P = P_hi + P_lo;
2. R(P) is formed in double-double (:mod:`dpdesign.core.doubledouble`) with a rigorous entrywise
   bound E of its distance to the exact R(P) of those P, A, B, C, D and K;
3. after the exact congruence by T = diag(2^k) that gives P a unit diagonal, the check is
   lambda_max(T R T) < -(||T E' T||_F + 100 n eps ||T R T||_2), E' = E plus the rounding of R to
   float64 and of its symmetric part (the second term: the float64 eigenvalue solver's error, the
   tolerance of every float64 re-check here; ||T R T|| is the size of the residual, not of the
   large terms), and T P T > 0 by a Cholesky factorisation of T P_hi T - s I in float64 with
   s = 1.25 (||T P_lo T + rounding||_F + gamma_{n+1} / (1 - gamma_{n+1}) trace(T P_hi T))
   (Demmel's backward error of Cholesky, Higham Thm 10.3: a factorisation that completes proves
   lambda_min > s minus that error; P near-singular in some directions, lambda_min(T P T) ~ 6e-12
   at 80 states, is beyond the eigenvalue tolerance).

Both hold for the exact matrices of the closed loop (up to the eigensolver's tolerance), so the
level does not rest on the Riccati solver's accuracy.  The reported level is 1/sqrt(c) rounded up
(c itself rounded down from 1/g^2).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import scipy.linalg as sla

from dpdesign.core.doubledouble import DD, U, gamma

#: the margins eps of the Riccati equation R(P) + eps g^2 I = 0, as fractions of the relative distance
#: of the level above the closed loop's norm, largest first (a larger margin is a more robust certificate
#: but exists only further above the norm: at 80 states 1e-2 already has no stabilising solution)
EPS_FRACTIONS = (1e-3, 1e-4, 1e-5)
#: Newton steps of the double-double refinement of P (each one float64 Lyapunov equation)
REFINE_STEPS = 6
#: the refinement stops once the residual is this small against the margin eps g^2
REFINE_RTOL = 1e-6


class BrlOutcome(StrEnum):
    """How the certificate at one level ended."""

    CERTIFIED = "certified"
    NO_SOLUTION = "no stabilising Riccati solution with a margin"
    NOT_STRICT = "the inequality does not hold strictly at the refined solution"


@dataclass(frozen=True)
class BrlCertificate:
    """The outcome at one level g: P = P_hi + P_lo, the margin used, and the two checks
    (lambda, tol): lambda must be below -tol."""

    outcome: BrlOutcome
    level: float
    P_hi: np.ndarray | None = None
    P_lo: np.ndarray | None = None
    eps: float | None = None
    brl_lambda_max: float = float("nan")
    brl_tol: float = float("nan")
    p_lambda_max: float = float("nan")      # of -T P T
    p_tol: float = float("nan")
    residual: float = float("nan")          # max |R(P) + eps g^2 I| after refinement (float64)

    @property
    def ok(self) -> bool:
        return self.outcome == BrlOutcome.CERTIFIED


class ClosedLoop:
    """A_cl, C_cl of u = -K x in double-double, and float64 copies for the solvers."""

    def __init__(self, A, B_u, K, B_w, C_z, D_zu):
        K = DD.of(K)
        self.A = DD.of(A) - DD.of(B_u) @ K
        self.C = DD.of(C_z) - DD.of(D_zu) @ K
        self.B = DD.of(B_w)
        self.A64 = self.A.value()[0]
        self.C64 = self.C.value()[0]
        self.B64 = np.asarray(B_w, dtype=float)
        self.n = self.A64.shape[0]

    def riccati(self, P: DD, c: float) -> DD:
        """R(P) = A^T P + P A + C^T C + c (P B)(P B)^T in double-double (P symmetric)."""
        Y = self.A.T @ P
        W = P @ self.B
        return Y + Y.T + self.C.T @ self.C + W.scale(c) @ W.T


def _levels(g: float) -> tuple[float, float]:
    """(c, level): c <= 1/g^2 and level >= 1/sqrt(c), both in float64."""
    c = float(np.nextafter(1.0 / (g * g), 0.0))
    lev = 1.0 / np.sqrt(c)
    return c, float(np.nextafter(np.nextafter(lev, np.inf), np.inf))


def _refine(cl: ClosedLoop, P: np.ndarray, c: float, margin: float) -> tuple[DD, float]:
    """Newton's method on R(P) + margin I = 0 from P, residual in double-double."""
    Pd = DD.of(P)
    n = cl.n
    eye = margin * np.eye(n)
    res = np.inf
    for _ in range(REFINE_STEPS + 1):
        F = (cl.riccati(Pd, c) + DD.of(eye)).value()[0]
        F = 0.5 * (F + F.T)
        res = float(np.max(np.abs(F)))
        if not np.isfinite(res) or res <= REFINE_RTOL * margin:
            break
        Ph = Pd.hi + Pd.lo
        Ah = cl.A64 + cl.B64 @ (cl.B64.T @ Ph) * c
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                D = sla.solve_continuous_lyapunov(Ah.T, -F)
        except (np.linalg.LinAlgError, ValueError):
            break
        D = 0.5 * (D + D.T)
        if not np.all(np.isfinite(D)):
            break
        s = Pd + DD.of(D)
        Pd = DD(s.hi, s.lo, np.zeros_like(s.hi))     # P is defined as hi + lo: no error of its own
    return Pd, res


def _negative_check(M: np.ndarray, E: np.ndarray) -> tuple[float, float]:
    """(lambda_max(M), tol) for a symmetric float64 M within E (entrywise) of the exact matrix."""
    E = E + 2 * U * np.abs(M)          # the rounding of the symmetric part below
    M = 0.5 * (M + M.T)
    nrm = float(np.linalg.norm(M, 2))
    tol = float(np.linalg.norm(E, "fro")) * (1 + 1e-12) + 100.0 * M.shape[0] * 2 * U * nrm
    return float(np.linalg.eigvalsh(M)[-1]), tol


def _positive_check(M: np.ndarray, E: np.ndarray) -> tuple[float, float, bool]:
    """(lambda_max(-M), s, proven) for a symmetric float64 M within E of the exact matrix: proven when
    the Cholesky factorisation of M - s I completes (see the module docstring) and -M's largest
    eigenvalue (float64, for the record) is below -s."""
    n = M.shape[0]
    M = 0.5 * (M + M.T)
    g1 = gamma(n + 1)
    s = (float(np.linalg.norm(E + 2 * U * np.abs(M), "fro")) + g1 / (1.0 - g1) * float(np.trace(M))) * 1.25
    lam = float(np.linalg.eigvalsh(-M)[-1])
    try:
        np.linalg.cholesky(M - s * np.eye(n))
    except np.linalg.LinAlgError:
        return lam, s, False
    return lam, s, lam < -s


def certify_level(cl: ClosedLoop, g: float, norm: float) -> BrlCertificate:
    """The double-double bounded-real certificate of ``cl`` at (just above) level g, the closed loop's
    norm being ``norm`` < g: the margins eps of :data:`EPS_FRACTIONS` times (g/norm - 1), largest first."""
    c, level = _levels(g)
    n = cl.n
    nw = cl.B64.shape[1]
    Q = cl.C64.T @ cl.C64
    rel = max(g / norm - 1.0, 1e-16)
    last = BrlCertificate(BrlOutcome.NO_SOLUTION, level)
    for frac in EPS_FRACTIONS:
        eps = frac * rel
        try:
            with warnings.catch_warnings():     # a perturbed solution is fine: everything below re-checks it
                warnings.simplefilter("ignore", RuntimeWarning)
                P = sla.solve_continuous_are(cl.A64, cl.B64, Q + eps * g * g * np.eye(n), -g * g * np.eye(nw))
        except (np.linalg.LinAlgError, ValueError):
            continue
        P = 0.5 * (P + P.T)
        if not np.all(np.isfinite(P)) or np.linalg.eigvalsh(P)[0] <= 0:
            continue
        if np.max(np.linalg.eigvals(cl.A64 + cl.B64 @ (cl.B64.T @ P) * c).real) >= 0:
            continue        # not the stabilising solution: the margin is too large for this level
        Pd, res = _refine(cl, P, c, eps * g * g)
        R, E = cl.riccati(Pd, c).value()
        d = np.diag(Pd.hi)
        if np.any(d <= 0):
            continue
        t = 2.0 ** np.round(-0.5 * np.log2(d))
        try:
            lam, tol = _negative_check(t[:, None] * R * t[None, :], t[:, None] * (E + U * np.abs(R)) * t[None, :])
            Pt = t[:, None] * Pd.hi * t[None, :]
            plam, ptol, pos = _positive_check(Pt, np.abs(t[:, None] * Pd.lo * t[None, :]))
        except np.linalg.LinAlgError:       # an eigensolver that does not converge proves nothing
            continue
        ok = lam < -tol and pos
        last = BrlCertificate(BrlOutcome.CERTIFIED if ok else BrlOutcome.NOT_STRICT, level, Pd.hi, Pd.lo, eps,
                              lam, tol, plam, ptol, res)
        if ok:
            return last
    return last


__all__ = ["BrlCertificate", "BrlOutcome", "ClosedLoop", "certify_level"]
