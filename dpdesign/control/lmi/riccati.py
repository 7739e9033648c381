"""The closed-form optimum of a pure H-inf or H2 state-feedback objective (no bound, region or
r_max): the Riccati solutions, certified like every LMI result.

* **H2**: the LQR Riccati equation with the cross term N = C_z^T D_zu,
  A^T P + P A - (P B_u + N) R^-1 (B_u^T P + N^T) + C_z^T C_z = 0, R = D_zu^T D_zu > 0,
  K = R^-1 (B_u^T P + N^T); ||T_zw||_2^2 = trace(B_w^T P B_w).
* **H-inf** (D_zw = 0): the game Riccati equation with B = [B_u, B_w], R_g = diag(R, -g^2 I),
  S = [N, 0]: a stabilising solution P >= 0 exists exactly when g exceeds the optimum
  (full-information state feedback); bisection on g (the "gamma-iteration", :func:`gamma_bracket`,
  each step one ordered real Schur form of the 2n x 2n Hamiltonian) to a relative width far below
  ``suboptimality``, then K at g* (1 + suboptimality): near the optimum the gain grows without bound,
  so the accepted suboptimality is the user's choice (as with hinfsyn).  The optimal P is singular
  when stable modes are not seen by z (P >= 0 is accepted to round-off, :data:`PSD_RTOL`); the design
  is then posed with regularised weights (:data:`REGS`).  At 40-80 states the near-optimal closed
  loop has a high gain (||K|| ~ 3e4-6e4, ||A_cl|| ~ 6e4) and the float64 re-check cannot tell: its
  rounding exceeds the inequality's margin (it passed only with the design regularised by 1e-4,
  2.1e-4 above the optimum at 80 states).  The closed loop is then certified by its own bounded-real
  inequality formed in double-double (:func:`accurate_hinf_certificate`, :mod:`dpdesign.certify.brl`):
  random_plant(40) and random_plant(80) are certified 1.4e-5 above the optimum.

The design is returned as LMI variables so that the synthesis re-checks it in float64 with the
same inequalities as an LMI result (:func:`.objectives.check_lmis`): for H-inf, X = g P^-1 and
Y = -K X satisfy the bounded-real matrix (5.31) at level g (its Schur complement is the Riccati
inequality of P); for H2, X is the closed-loop Gramian with a small margin, Z its output
covariance (5.33).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from dpdesign.certify import brl
from dpdesign.control.lmi.plant import LtiPlant

#: relative width of the final gamma bracket (far below any suboptimality a user asks for)
GAMMA_RTOL = 1e-8
#: accepted suboptimality of the H-inf level when the spec gives none
DEFAULT_SUBOPTIMALITY = 1e-5


@dataclass(frozen=True)
class RiccatiDesign:
    """K with its LMI variables (scaled coordinates of the plant given) and the levels."""

    K: np.ndarray
    X: np.ndarray
    Y: np.ndarray
    level: float            # the level at which X, Y are posed (H-inf: g; H2: nu)
    optimum: float          # the optimum (H-inf: the bracket's lower end; H2: the ARE's nu)
    Z: np.ndarray | None = None
    P: np.ndarray | None = None     # H-inf: the game Riccati solution (the certificate's Lyapunov matrix)


def _stable(A: np.ndarray) -> bool:
    return bool(np.max(np.linalg.eigvals(A).real) < 0)


def _weights(p: LtiPlant, C: np.ndarray, D: np.ndarray):
    R = D.T @ D
    if np.min(np.linalg.eigvalsh(0.5 * (R + R.T))) <= 1e-12 * max(1.0, float(np.max(np.abs(R)))):
        return None       # singular control weighting: no Riccati solution (the LMI path handles it)
    return R, C.T @ D, C.T @ C


def h2_riccati(p: LtiPlant) -> RiccatiDesign | None:
    """The H2-optimal state feedback of ``p`` (its H2 output), or None when the Riccati route
    does not apply (singular D^T D, no stabilising solution)."""
    C, D = p.h2_C, p.h2_D
    w = _weights(p, C, D)
    if w is None:
        return None
    R, N, Q = w
    try:
        P = sla.solve_continuous_are(p.A, p.B_u, Q, R, s=N)
    except (np.linalg.LinAlgError, ValueError):
        return None
    K = np.linalg.solve(R, p.B_u.T @ P + N.T)
    Acl = p.A - p.B_u @ K
    if not _stable(Acl):
        return None
    nu = float(np.sqrt(max(np.trace(p.B_w.T @ P @ p.B_w), 0.0)))
    # LMI variables of (5.33) with a margin: A_cl X + X A_cl^T + B_w B_w^T = -eps I
    eps = 1e-9 * max(1.0, float(np.max(np.abs(p.B_w @ p.B_w.T))))
    X = sla.solve_continuous_lyapunov(Acl, -(p.B_w @ p.B_w.T + eps * np.eye(p.n)))
    X = 0.5 * (X + X.T)
    Y = -K @ X
    CX = C @ X + D @ Y
    Z = CX @ np.linalg.solve(X, CX.T)
    Z = 0.5 * (Z + Z.T) + eps * np.eye(Z.shape[0])
    return RiccatiDesign(K, X, Y, float(np.sqrt(np.trace(Z))), nu, Z)


#: relative regularisation of C_z^T C_z in the game Riccati equation: P > 0 and a strict
#: bounded-real inequality (margin REG ||Q|| on every direction) for the float64 re-check
REG = 1e-9


#: the regularisations tried in turn until the float64 re-check passes (a larger one gives a strict
#: margin where states are weakly weighted, at a level a little above the optimum)
REGS = (1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 2e-5, 5e-5, 1e-4)
#: round-off allowed below zero in the eigenvalues of an unregularised game Riccati solution (relative)
PSD_RTOL = 1e-9


def _game(p: LtiPlant, R, N, Q, g: float, reg: float = 0.0):
    """The stabilising solution of the game Riccati equation at level g (with C_z^T C_z + reg ||.|| I)
    and its K, or None."""
    nw = p.B_w.shape[1]
    if reg:
        Q = Q + reg * max(float(np.max(np.abs(Q))), 1e-300) * np.eye(p.n)
    B = np.hstack([p.B_u, p.B_w])
    Rg = sla.block_diag(R, -g * g * np.eye(nw))
    S = np.hstack([N, np.zeros((p.n, nw))])
    try:
        P = sla.solve_continuous_are(p.A, B, Q, Rg, s=S)
    except (np.linalg.LinAlgError, ValueError):
        return None
    P = 0.5 * (P + P.T)
    if not np.all(np.isfinite(P)):
        return None
    ev = np.linalg.eigvalsh(P)
    # P >= 0: a singular P (states unobservable from z, stable) is the optimum's own, so the
    # unregularised test allows round-off; the regularised design needs P > 0 for X = g P^-1
    if (ev[0] <= 0) if reg else (ev[0] < -PSD_RTOL * max(ev[-1], 1e-300)):
        return None
    K = np.linalg.solve(R, p.B_u.T @ P + N.T)
    if not _stable(p.A - p.B_u @ K) or not _stable(p.A - p.B_u @ K + p.B_w @ p.B_w.T @ P / (g * g)):
        return None
    return P, K


def _game_solution(Ar: np.ndarray, Gu: np.ndarray, Bw: np.ndarray, Qr: np.ndarray, A: np.ndarray,
                   Bu: np.ndarray, Rinv_BuT: np.ndarray, Rinv_NT: np.ndarray, g: float):
    """(P, K) when level g is feasible for the game Riccati equation, else None; in its standard form
    A_r^T P + P A_r - P (B_u R^-1 B_u^T - B_w B_w^T / g^2) P + Q_r = 0 (A_r = A - B_u R^-1 N^T,
    Q_r = Q - N R^-1 N^T >= 0): the stable invariant subspace [U_1; U_2] of its Hamiltonian (ordered
    real Schur form, 2n x 2n: cheaper than the (2n + m)-pencil QZ of scipy's solver) has n vectors,
    U_1 invertible, P = U_2 U_1^-1 symmetric and >= 0 (to round-off), and A - B_u K Hurwitz."""
    n = Ar.shape[0]
    G = Gu - Bw @ Bw.T / (g * g)
    H = np.block([[Ar, -G], [-Qr, -Ar.T]])
    try:
        _, U, sdim = sla.schur(H, output="real", sort="lhp")
    except (np.linalg.LinAlgError, ValueError):
        return None
    if sdim != n:
        return None
    U1, U2 = U[:n, :n], U[n:, :n]
    if np.linalg.cond(U1) > 1e12:
        return None
    P = np.linalg.solve(U1.T, U2.T).T
    asym = np.linalg.norm(P - P.T, 1)
    P = 0.5 * (P + P.T)
    if not np.all(np.isfinite(P)) or asym > 1e-6 * max(np.linalg.norm(P, 1), 1e-300):
        return None
    ev = np.linalg.eigvalsh(P)
    if ev[0] < -PSD_RTOL * max(ev[-1], 1e-300):
        return None
    K = Rinv_BuT @ P + Rinv_NT
    return (P, K) if _stable(A - Bu @ K) else None


class GameSolver:
    """The game Riccati equation of one plant at any level g (the data of :func:`_game_solution` formed
    once): ``solve(g)`` gives (P, K) of the central controller K = R^-1 (B_u^T P + N^T), or None when g
    is not feasible; ``ok`` is False when the Riccati route does not apply (D_zw != 0, singular
    D_zu^T D_zu)."""

    def __init__(self, p: LtiPlant):
        self.p = p
        w = None if np.any(p.D_zw != 0) else _weights(p, p.C_z, p.D_zu)
        self.ok = w is not None
        if not self.ok:
            return
        #: (R, N, Q) of :func:`_weights`: D_zu^T D_zu, C_z^T D_zu, C_z^T C_z
        self.weights = w
        R, N, Q = w
        self.Rinv_BuT, self.Rinv_NT = np.linalg.solve(R, p.B_u.T), np.linalg.solve(R, N.T)
        self.Ar, Qr = p.A - p.B_u @ self.Rinv_NT, Q - N @ self.Rinv_NT
        self.Qr = 0.5 * (Qr + Qr.T)
        Gu = p.B_u @ self.Rinv_BuT
        self.Gu = 0.5 * (Gu + Gu.T)

    def solve(self, g: float):
        return _game_solution(self.Ar, self.Gu, self.p.B_w, self.Qr, self.p.A, self.p.B_u, self.Rinv_BuT,
                              self.Rinv_NT, g)


def gamma_bracket(p: LtiPlant, start: float | None = None) -> tuple[float, float] | None:
    """The gamma-iteration: (lo, hi) with lo infeasible (0 when none was found) and hi feasible for
    the game Riccati equation of ``p``, hi - lo <= GAMMA_RTOL hi; None when the Riccati route does not
    apply (D_zw != 0, singular D^T D, no feasible level).  ``start``: a level known to be feasible
    (e.g. an H2 design's H-inf norm), else found by doubling from 1 (the scaled plant's optimum is of
    order one, :mod:`.conditioning`)."""
    game = GameSolver(p)
    if not game.ok:
        return None
    R, N, Q = game.weights

    def feasible(g: float) -> bool:
        return game.solve(g) is not None

    hi = start if start is not None else 1.0
    for _ in range(80):
        if feasible(hi):
            break
        hi *= 2.0
    else:
        return None
    lo = 0.0
    for _ in range(200):
        if hi - lo <= GAMMA_RTOL * hi:
            break
        mid = 0.5 * (lo + hi) if lo > 0 else hi / 2.0
        if feasible(mid):
            hi = mid
        else:
            lo = mid
    # the design is posed with scipy's solver at hi (1 + suboptimality); if that solver disagrees at hi
    # itself, the bracket's upper end is not trusted: move it up until both agree
    for _ in range(40):
        if _game(p, R, N, Q, hi) is not None:
            break
        hi *= 1.0 + 1e-6
    return lo, hi


def hinf_riccati(p: LtiPlant, suboptimality: float = DEFAULT_SUBOPTIMALITY,
                 start: float | None = None, reg: float = REG,
                 bracket: tuple[float, float] | None = None) -> RiccatiDesign | None:
    """The H-inf state feedback at (1 + ``suboptimality``) times the optimum, or None when the
    Riccati route does not apply (D_zw != 0, singular D^T D, no feasible level found).  ``bracket``:
    the result of :func:`gamma_bracket` (computed here when not given; one bracket serves every
    regularisation ``reg``)."""
    if bracket is None:
        bracket = gamma_bracket(p, start)
    if bracket is None:
        return None
    lo, hi = bracket
    R, N, Q = _weights(p, p.C_z, p.D_zu)
    # the bracket is that of the plant itself (lo infeasible: a lower bound of every level); the design
    # is posed with the regularised weights, at the first level above the bracket where it exists
    g = hi * (1.0 + suboptimality)
    sol = None
    for _ in range(20):
        sol = _game(p, R, N, Q, g, reg)
        if sol is not None:
            break
        g *= 1.0 + max(suboptimality, reg)
    if sol is None:
        return None
    P, K = sol
    X = g * np.linalg.inv(P)
    X = 0.5 * (X + X.T)
    return RiccatiDesign(K, X, -K @ X, g, max(lo, hi / (1.0 + GAMMA_RTOL)), P=P)


def analysis_P(p: LtiPlant, K: np.ndarray, g: float) -> np.ndarray | None:
    """A Lyapunov matrix with a strict margin for the closed loop u = -K x at level g: the
    stabilising solution of the bounded-real Riccati equation
    A_cl^T P + P A_cl + C_cl^T C_cl + eps I + P B_w B_w^T P / g^2 = 0 for the largest eps (of a
    descending ladder) for which it exists (g above the closed loop's norm: some eps > 0 works)."""
    Acl = p.A - p.B_u @ K
    Ccl = p.C_z - p.D_zu @ K
    Q = Ccl.T @ Ccl
    nw = p.B_w.shape[1]
    for eps in (1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12):
        try:
            P = sla.solve_continuous_are(Acl, p.B_w, Q + eps * g * g * np.eye(p.n), -g * g * np.eye(nw))
        except (np.linalg.LinAlgError, ValueError):
            continue
        P = 0.5 * (P + P.T)
        if np.all(np.isfinite(P)) and np.min(np.linalg.eigvalsh(P)) > 0 and \
                _stable(Acl + p.B_w @ p.B_w.T @ P / (g * g)):
            return P
    return None


#: the margins eps g^2 I of :func:`closed_loop_hinf_certificate`, largest first (a larger margin is a
#: stricter inequality, hence more robust to round-off, but exists only further above the norm)
CERTIFICATE_EPS = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10)


def closed_loop_hinf_certificate(p: LtiPlant, K: np.ndarray, g: float) -> tuple[float, dict, np.ndarray] | None:
    """The float64-certified H-inf level of the closed loop u = -K x at (about) g with its checks and its
    Lyapunov matrix P, or None: for each
    margin eps of :data:`CERTIFICATE_EPS` the stabilising solution P of
    A_cl^T P + P A_cl + C_cl^T C_cl + eps g^2 I + P B_w B_w^T P / g^2 = 0 (when it exists, P > 0),
    re-checked by :func:`hinf_certificate`; the first that passes gives (level, checks, P)."""
    Acl = p.A - p.B_u @ K
    Ccl = p.C_z - p.D_zu @ K
    Q = Ccl.T @ Ccl
    nw = p.B_w.shape[1]
    for eps in CERTIFICATE_EPS:
        try:
            P = sla.solve_continuous_are(Acl, p.B_w, Q + eps * g * g * np.eye(p.n), -g * g * np.eye(nw))
        except (np.linalg.LinAlgError, ValueError):
            continue
        P = 0.5 * (P + P.T)
        if not np.all(np.isfinite(P)) or np.min(np.linalg.eigvalsh(P)) <= 0:
            continue
        level, checks = hinf_certificate(p, K, P, g)
        if np.isfinite(level) and all(c.ok for c in checks.values()):
            return level, checks, P
    return None


#: the relative distances above the closed loop's norm at which :func:`accurate_hinf_certificate` tries,
#: smallest first (closer than ~3e-6 scipy's Riccati solver no longer returns the stabilising solution
#: at 80 states)
ACCURATE_DELTAS = (3e-6, 1e-5, 3e-5, 1e-4)


def accurate_hinf_certificate(p: LtiPlant, K: np.ndarray, norm: float,
                              deltas: tuple[float, ...] = ACCURATE_DELTAS) -> tuple[float, dict, np.ndarray] | None:
    """The closed loop u = -K x certified at the first level norm (1 + delta) where the bounded-real
    inequality in the closed loop's own Lyapunov matrix holds with its terms formed in double-double
    (:mod:`dpdesign.certify.brl`), for a near-optimal high-gain closed loop whose float64 re-check
    (:func:`hinf_certificate`) cannot tell: its rounding exceeds the margin.  ``norm``: the closed
    loop's H-inf norm (the Hamiltonian upper bound).  Returns (level, checks, P) like
    :func:`closed_loop_hinf_certificate`, or None (D_zw != 0, or no level of ``deltas`` certifies)."""
    from dpdesign.control.lmi.objectives import LmiCheck

    if np.any(p.D_zw != 0) or not np.isfinite(norm) or norm <= 0:
        return None
    cl = brl.ClosedLoop(p.A, p.B_u, K, p.B_w, p.C_z, p.D_zu)
    for d in deltas:
        c = brl.certify_level(cl, norm * (1.0 + d), norm)
        if c.ok:
            dd = "double-double"
            checks = {"P_positive": LmiCheck("P_positive", c.p_lambda_max, c.p_tol, dd),
                      "hinf_brl_riccati": LmiCheck("hinf_brl_riccati", c.brl_lambda_max, c.brl_tol, dd)}
            return c.level, checks, c.P_hi + c.P_lo
    return None


def hinf_certificate(p: LtiPlant, K: np.ndarray, P: np.ndarray, g: float) -> tuple[float, dict]:
    """The float64 re-check of the bounded-real inequality in the Lyapunov matrix P of the closed
    loop u = -K x (the form equivalent to (5.31) with X = g P^-1, but without inverting a P whose
    condition number can be 1e15 when some states are not weighted):
    P > 0 and [[A_cl^T P + P A_cl + C_cl^T C_cl, P B_w], [B_w^T P, -g'^2 I]] < 0, at the smallest
    g' = g (1 + delta) of the ladder where it holds.  Returns (g', checks)."""
    from dpdesign.control.lmi.objectives import LADDER, neg_check

    Acl = p.A - p.B_u @ K
    Ccl = p.C_z - p.D_zu @ K
    L = Acl.T @ P + P @ Acl + Ccl.T @ Ccl
    PB = P @ p.B_w
    # checked after the congruence by T = diag(2^k) that gives P a unit diagonal: exact in float64,
    # it preserves definiteness (Sylvester), and it brings the weakly weighted directions (where P is
    # of the order of the regularisation) up to the scale of the rest
    t = 2.0 ** np.round(-0.5 * np.log2(np.maximum(np.diag(P), 1e-300)))
    P_t, L_t, PB_t = t[:, None] * P * t[None, :], t[:, None] * L * t[None, :], t[:, None] * PB
    pos = neg_check("P_positive", -P_t)
    chk = None
    for d in LADDER:
        gc = g * (1.0 + d)
        F = np.block([[L_t, PB_t], [PB_t.T, -gc * gc * np.eye(p.B_w.shape[1])]])
        chk = neg_check("hinf_brl_riccati", F)
        if chk.ok:
            return gc, {"P_positive": pos, "hinf_brl_riccati": chk}
    return float("nan"), {"P_positive": pos, "hinf_brl_riccati": chk}


def sla_version() -> str:
    import scipy

    return scipy.__version__


__all__ = [
    "DEFAULT_SUBOPTIMALITY",
    "RiccatiDesign",
    "accurate_hinf_certificate",
    "closed_loop_hinf_certificate",
    "gamma_bracket",
    "h2_riccati",
    "hinf_certificate",
    "hinf_riccati",
    "sla_version",
]
