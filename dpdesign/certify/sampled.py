"""The r_max certificate of the *sampled-data* loop: Corollary 5.1 with sample-and-hold.

The controller runs every T (zero-order hold).  Write the sampled loop as the continuous
one, z' = A(r) z with A(r) = A_c + r S_T (5.25), driven by the hold errors

    z' = A(r) z + B e,   e_i(t) = w_i(t_k) - w_i(t)  on [t_k, t_k+1),  t_k+1 - t_k <= T,

where w_i is a signal the controller holds (the force tau, the integrator's input, the
filter's input) and w_i(t) the value the continuous law would use at t.  Each hold error is
e_i = -Delta_i q_i with (Delta q)(t) = int_{t_k}^t q(s) ds and q = (C_0 + r C_1) z + D e
the signal whose integral the hold misses (q = w', or for a signal held in a rotating frame
its derivative in that frame, see :attr:`ScalingKind.PLANAR`).

**Theorem** (sampled Corollary 5.1).  If P = P^T and X = blkdiag(X_i), X_i = X_i^T of the
structure of :class:`ScalingKind`, satisfy, at r = +r and r = -r,

    F(r) = [[A(r)^T P + P A(r),  P B,        g C(r)^T X],
            [B^T P,              -X,         g D^T X   ],
            [g X C(r),           g X D,      -X        ]]  < 0,     g = 2 T / pi,     (S1)

then for every sampling with intervals <= T and every yaw rate |r(t)| <= r the loop is
stable: ||z||_{L2}^2 + ||e||_{L2}^2 <= z(0)^T P z(0) / eps with eps > 0 the margin of (S1), so
z' = A(r) z + B e is in L2 too and z -> 0.

*Proof.*  (S1) is affine in r, so it holds on the whole interval [-r, r] (as (5.28)).  By
Schur complements (the (3,3) block -X < 0) it is
[[A^T P + P A, P B], [B^T P, -X]] + g^2 [C D]^T X [C D] < 0, i.e. along solutions

    d/dt (z^T P z) + g^2 |X^1/2 q|^2 - |X^1/2 e|^2 <= -eps (|z|^2 + |e|^2).

On each interval X_i^1/2 e_i vanishes at t_k and has derivative -X_i^1/2 q_i (or, PLANAR,
its norm is that of a signal which does, because X_i commutes with the rotation), so the
one-sided Wirtinger inequality int_0^h |f|^2 <= (2h/pi)^2 int_0^h |f'|^2 (f(0) = 0) gives
int |X^1/2 e|^2 <= g^2 int |X^1/2 q|^2 over every interval: the hold operator has L2-induced
gain <= 2T/pi for any sampling with intervals <= T (L. Mirkin, "Some remarks on the use of
time-varying delay to model sample-and-hold circuits", IEEE TAC 52(6):1109-1112, 2007;
K. Liu, E. Fridman, "Wirtinger's inequality and Lyapunov-based sampled-data stabilization",
Automatica 48(1):102-108, 2012; E. Fridman, "Introduction to Time-Delay Systems", Birkhauser
2014, on sampled-data control).  Integrating over [0, t_N] gives the bound.  (The exponential rate is not claimed
here; the certificate is the L2 bound.)  The scaling X is the usual D-scaling of the
small-gain theorem: Delta acts identically on every component of a channel, so it commutes
with any X_i (:attr:`ScalingKind.FULL`).

**What is certified.**  The largest T for which (S1) holds at a rate r, ``T_max``
(:meth:`SampledSolver.solve`; the gain file's ``sampled_data`` holds it at the design's reported
r_max and at the vessel's yaw-rate limit), or the largest rate at a period
(:meth:`SampledSolver.rate`).  The reported r_max is the edge of the continuous certificate (its
margin is ~0), and (S1) at T > 0 is strictly harder than (5.28), so at that rate no positive T
is certifiable at solver resolution; the yaw-rate limit is the rate that matters.  Both are
bisections of the margin problem max s s.t. F(+/-r) <= -s I, trace(P) + trace(X) = n + m (the
same well-posed form as :mod:`dpdesign.certify.rmax`); each
accepted (P, X) is re-verified in float64 (:func:`check_sampled_certificate`, eigenvalues after
an exact power-of-two congruence, as :func:`dpdesign.certify.rmax.check_certificate`).  An
inaccurate solver status never certifies.  The independent sanity bound is the exact ZOH
discretisation at constant r (:meth:`SampledLoop.transition`, spectral radius over one period):
a certificate at T implies stability of every constant-rate, constant-period loop with period
<= T, so ``T_max`` <= the first period where the exact discretised loop goes unstable
(:func:`exact_instability_period`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np
import scipy.linalg as sla

from dpdesign.certify.rmax import max_eig_scaled
from dpdesign.certify.scaling import commuting_balance
from dpdesign.core.solvers import DEFAULT_SOLVERS, SolveOutcome, solve, solver_version

#: the L2-induced gain of the hold operator Delta per second of the longest interval (Mirkin 2007)
HOLD_GAIN_PER_S = 2.0 / np.pi
#: default relative width of the final T bracket
DEFAULT_T_RTOL = 1e-2
#: the certified T is the tested one; r grid points of the exact-ZOH check over [-r_max, r_max]
EXACT_R_POINTS = 9
#: the exact-ZOH scan's step in T, as a fraction of the fastest closed-loop time constant
EXACT_T_START = 1e-2
#: a certificate is accepted only if its float64 margin exceeds the rounding tolerance by this factor
CHECK_FACTOR = 1.0


class ScalingKind(StrEnum):
    """The structure of a channel's scaling X_i, which must commute with its hold operator.

    FULL: X_i any symmetric matrix (the operator is Delta on each component).  PLANAR (3
    components): X_i = diag(a, a, c), for a signal held in the Earth frame and used in the
    body frame, e_i(t) = R^T(psi(t)) (w(t_k) - w(t)) with w' = R(psi) q: diag(a, a, c)
    commutes with every rotation about the vertical, so |X_i^1/2 e_i| = |X_i^1/2 (w(t_k) - w(t))|
    and |X_i^1/2 R q| = |X_i^1/2 q|."""

    FULL = "full"
    PLANAR = "planar"


class SampledOutcome(StrEnum):
    """How the T_max search ended.

    CERTIFIED: a float64-verified certificate at T_max > 0.  NOT_CERTIFIABLE: the solver found
    no margin even at the smallest period tried (e.g. r at the edge of the continuous
    certificate).  NUMERICAL: no solve could be decided (solver failure or inaccurate status)."""

    CERTIFIED = "certified"
    NOT_CERTIFIABLE = "not-certifiable"
    NUMERICAL = "numerical"


@dataclass(frozen=True)
class Channel:
    """One held signal: its ``size``, scaling structure and name."""

    name: str
    size: int
    kind: ScalingKind = ScalingKind.FULL


@dataclass(frozen=True)
class SampledLoop:
    """The sampled-data loop of the module docstring.

    LMI data: ``A`` (A_c), ``S_T``, ``B`` (n x m), ``C0``, ``C1`` (m x n), ``D`` (m x m) with
    q = (C0 + r C1) z + D e.  Exact-ZOH data: the held values w (m) are reset to ``L`` z at
    every sample and move as w' = r ``W1`` w between samples; e = w - L z.  ``channels``
    partition the m hold errors."""

    A: np.ndarray
    S_T: np.ndarray
    B: np.ndarray
    C0: np.ndarray
    C1: np.ndarray
    D: np.ndarray
    L: np.ndarray
    W1: np.ndarray
    channels: tuple[Channel, ...]

    @property
    def n(self) -> int:
        return self.A.shape[0]

    @property
    def m(self) -> int:
        return self.B.shape[1]

    def lmi(self, P: np.ndarray, X: np.ndarray, r: float, T: float) -> np.ndarray:
        """F(r) of (S1) at the given P, X (symmetrised)."""
        g = HOLD_GAIN_PER_S * T
        A = self.A + r * self.S_T
        C = self.C0 + r * self.C1
        F = np.block([[A.T @ P + P @ A, P @ self.B, g * C.T @ X],
                      [self.B.T @ P, -X, g * self.D.T @ X],
                      [g * X @ C, g * X @ self.D, -X]])
        return 0.5 * (F + F.T)

    def lmi_rounding(self, P: np.ndarray, X: np.ndarray, r: float, T: float) -> np.ndarray:
        """Entrywise bound (up to a factor of the unit round-off) on the rounding of :meth:`lmi`."""
        g = HOLD_GAIN_PER_S * T
        aA = np.abs(self.A) + abs(r) * np.abs(self.S_T)
        aC = np.abs(self.C0) + abs(r) * np.abs(self.C1)
        aP, aX, aB, aD = np.abs(P), np.abs(X), np.abs(self.B), np.abs(self.D)
        return np.block([[aA.T @ aP + aP @ aA, aP @ aB, g * aC.T @ aX],
                         [aB.T @ aP, aX, g * aD.T @ aX],
                         [g * aX @ aC, g * aX @ aD, aX]])

    def transitions(self, rates: np.ndarray, T: float) -> np.ndarray:
        """z_{k+1} = Phi z_k of the exact ZOH loop at each constant rate and period T ((len(rates), n, n)):
        Phi = [I 0] expm([[A(r) - B L, B], [0, r W1]] T) [I; L] (the held values w reset to L z_k)."""
        n, m = self.n, self.m
        rates = np.atleast_1d(np.asarray(rates, dtype=float))
        blk = np.zeros((rates.size, n + m, n + m))
        blk[:, :n, :n] = self.A - self.B @ self.L
        blk[:, :n, :n] += rates[:, None, None] * self.S_T
        blk[:, :n, n:] = self.B
        blk[:, n:, n:] = rates[:, None, None] * self.W1
        E = sla.expm(blk * T)
        return E[:, :n, :n] + E[:, :n, n:] @ self.L

    def transition(self, r: float, T: float) -> np.ndarray:
        """:meth:`transitions` at one rate (n x n)."""
        return self.transitions(np.array([r]), T)[0]

    def spectral_radius(self, r: float, T: float) -> float:
        return float(np.max(np.abs(np.linalg.eigvals(self.transition(r, T)))))


def derivative_loop(A: np.ndarray, S_T: np.ndarray, B: np.ndarray, L: np.ndarray,
                    channels: tuple[Channel, ...] | None = None) -> SampledLoop:
    """The loop whose held signals are w = L z in a non-rotating frame (W1 = 0): q = w' = L z',
    so C0 = L A, C1 = L S_T, D = L B; ``channels`` default to one FULL channel."""
    m = B.shape[1]
    ch = channels if channels is not None else (Channel("w", m),)
    return SampledLoop(A, S_T, B, L @ A, L @ S_T, L @ B, L, np.zeros((m, m)), ch)


@dataclass(frozen=True)
class SampledCheck:
    """Float64 re-check of (S1) at (P, X) for the rate r and period T (eigenvalues after an
    exact power-of-two congruence, signs as in the original coordinates)."""

    r: float
    T: float
    lambda_min_P: float
    lambda_min_X: float
    lambda_max_plus: float
    lambda_max_minus: float
    tol_P: float
    tol_X: float
    tol_F: float

    @property
    def ok(self) -> bool:
        return (self.lambda_min_P > self.tol_P and self.lambda_min_X > self.tol_X
                and max(self.lambda_max_plus, self.lambda_max_minus) < -CHECK_FACTOR * self.tol_F)

    def as_dict(self) -> dict:
        return {"r_rad_s": self.r, "T_s": self.T, "lambda_min_P": self.lambda_min_P,
                "lambda_min_X": self.lambda_min_X, "lambda_max_plus": self.lambda_max_plus,
                "lambda_max_minus": self.lambda_max_minus, "tol_P": self.tol_P, "tol_X": self.tol_X,
                "tol_F": self.tol_F, "ok": self.ok}


def check_sampled_certificate(loop: SampledLoop, P: np.ndarray, X: np.ndarray, r: float,
                              T: float) -> SampledCheck:
    """Eigenvalues of P, X and of F(+r), F(-r) of (S1) in float64."""
    P, X = 0.5 * (P + P.T), 0.5 * (X + X.T)
    lp, tp = max_eig_scaled(loop.lmi(P, X, r, T), loop.lmi_rounding(P, X, r, T))
    lm, tm = max_eig_scaled(loop.lmi(P, X, -r, T), loop.lmi_rounding(P, X, -r, T))
    nP, tP = max_eig_scaled(-P, np.zeros_like(P))
    nX, tX = max_eig_scaled(-X, np.zeros_like(X))
    return SampledCheck(float(r), float(T), -nP, -nX, lp, lm, tP, tX, max(tp, tm))


def exact_instability_period(loop: SampledLoop, r_max: float, T_cap: float, r_points: int = EXACT_R_POINTS) -> float:
    """The first period T at which the exact ZOH loop at some constant r of a grid of [-r_max, r_max]
    (``r_points`` rates) has spectral radius >= 1; ``inf`` if none below ``T_cap``.  An upper bound on
    every sampled certificate's T_max for that r_max (at the grid's rates).

    The scan runs over the uniform grid T_j = j h, h = :data:`EXACT_T_START` / (the fastest closed-loop
    pole), where the augmented exponential is a matrix power, E(j h) = E(h)^j; the first crossing is then
    bisected with :meth:`SampledLoop.transitions` to a relative width of 1e-4."""
    rates = np.linspace(-r_max, r_max, r_points) if r_max > 0 else np.zeros(1)
    n, m = loop.n, loop.m

    def unstable(T: float) -> bool:
        return bool(np.max(np.abs(np.linalg.eigvals(loop.transitions(rates, T)))) >= 1.0)

    def radius(E: np.ndarray) -> float:
        Phi = E[:, :n, :n] + E[:, :n, n:] @ loop.L
        return float(np.max(np.abs(np.linalg.eigvals(Phi))))

    fastest = float(np.max(np.abs(np.linalg.eigvals(loop.A))))
    h = EXACT_T_START / max(fastest, 1e-12)
    blk = np.zeros((rates.size, n + m, n + m))
    blk[:, :n, :n] = loop.A - loop.B @ loop.L
    blk[:, :n, :n] += rates[:, None, None] * loop.S_T
    blk[:, :n, n:] = loop.B
    blk[:, n:, n:] = rates[:, None, None] * loop.W1
    Eh = sla.expm(blk * h)
    E = Eh.copy()
    j = 1
    while j * h <= T_cap:
        if radius(E) >= 1.0 and unstable(j * h):
            lo, hi = (j - 1) * h, j * h
            while hi - lo > 1e-4 * hi:
                mid = 0.5 * (lo + hi)
                lo, hi = (lo, mid) if unstable(mid) else (mid, hi)
            return hi
        E = E @ Eh
        j += 1
    return float("inf")


@dataclass
class SampledStep:
    """One tested period: solver attempts and whether a verified certificate came out."""

    T: float
    attempts: list[dict]
    certified: bool


@dataclass
class SampledResult:
    """T_max of the sampled certificate at the rate ``r_rad_s``, with its bracket and certificate."""

    outcome: SampledOutcome
    r_rad_s: float
    T_max_s: float
    T_upper_s: float
    exact_unstable_s: float
    P: np.ndarray | None
    X: np.ndarray | None
    check: SampledCheck | None
    solver: str
    solver_version: str
    rtol: float
    steps: list[SampledStep] = field(default_factory=list)
    elapsed_s: float = 0.0

    @property
    def certified(self) -> bool:
        return self.outcome is SampledOutcome.CERTIFIED

    @property
    def solves(self) -> int:
        return sum(len(s.attempts) for s in self.steps)

    def covers(self, T_c: float) -> bool:
        """Whether the certificate covers the control period ``T_c`` (T_c <= T_max)."""
        return self.certified and T_c <= self.T_max_s


class SampledMarginProblem:
    """max s s.t. F(+r) <= -s I, F(-r) <= -s I, trace P + trace X = n + m (cvxpy; r and T Parameters),
    in the balanced coordinates z~ = diag(d) z, e~ = diag(c)^-1 e (q~ = diag(c)^-1 q)."""

    def __init__(self, loop: SampledLoop, d: np.ndarray, c: np.ndarray):
        import cvxpy as cp

        n, m = loop.n, loop.m
        self.n, self.m, self.d, self.c = n, m, d, c
        A = (d[:, None] * loop.A) / d[None, :]
        S = (d[:, None] * loop.S_T) / d[None, :]
        B = d[:, None] * loop.B * c[None, :]
        C0 = loop.C0 / d[None, :] / c[:, None]
        C1 = loop.C1 / d[None, :] / c[:, None]
        D = loop.D * c[None, :] / c[:, None]
        self.P = cp.Variable((n, n), symmetric=True)
        blocks: list = []
        for ch in loop.channels:
            if ch.kind is ScalingKind.FULL:
                blocks.append(cp.Variable((ch.size, ch.size), symmetric=True))
            else:
                v = cp.Variable(2)
                blocks.append(cp.diag(cp.hstack([v[0], v[0], v[1]])))
        self.X = blocks[0] if len(blocks) == 1 else cp.bmat(
            [[Bi if i == j else np.zeros((loop.channels[i].size, loop.channels[j].size))
              for j in range(len(blocks))] for i, Bi in enumerate(blocks)])
        self.s = cp.Variable()
        self.r = cp.Parameter(nonneg=True)
        self.g = cp.Parameter(nonneg=True)
        self.gr = cp.Parameter(nonneg=True)      # g * r (a product of parameters is not DPP)
        I = np.eye(n + 2 * m)
        P, X = self.P, self.X
        cons = [cp.trace(P) + cp.trace(X) == n + m]
        L0 = A.T @ P + P @ A
        L1 = S.T @ P + P @ S
        G0 = C0.T @ X
        G1 = C1.T @ X
        for sign in (1.0, -1.0):
            top = L0 + sign * self.r * L1
            right = self.g * G0 + sign * self.gr * G1
            F = cp.bmat([[top, P @ B, right],
                         [B.T @ P, -X, self.g * (D.T @ X)],
                         [right.T, self.g * (X @ D), -X]])
            cons.append(0.5 * (F + F.T) << -self.s * I)
        self.problem = cp.Problem(cp.Maximize(self.s), cons)

    def solve(self, r: float, T: float, solver: str) -> tuple[SolveOutcome, np.ndarray | None, np.ndarray | None,
                                                              float | None]:
        """(outcome, P, X in the original coordinates, margin s) at rate r and period T."""
        g = HOLD_GAIN_PER_S * T
        self.r.value, self.g.value, self.gr.value = float(r), g, g * float(r)
        out = solve(self.problem, solver)
        if self.P.value is None or self.X.value is None or self.s.value is None:
            return out, None, None, None
        Ps = 0.5 * (self.P.value + self.P.value.T)
        Xs = np.asarray(self.X.value, dtype=float)
        # P = T^T P~ T with T = diag(d); X = C^-1 X~ C^-1 with C = diag(c)  (e = C e~)
        P = self.d[:, None] * Ps * self.d[None, :]
        X = (0.5 * (Xs + Xs.T)) / self.c[:, None] / self.c[None, :]
        return out, P, X, float(self.s.value)


def channel_balance(loop: SampledLoop, d: np.ndarray) -> np.ndarray:
    """Scaling c of the hold errors (e = diag(c) e~, q = diag(c) q~): powers of two that equalise the
    norms of the columns of diag(d) B and of the rows of C0 diag(d)^-1, one value per PLANAR pair."""
    Bs = d[:, None] * loop.B
    Cs = loop.C0 / d[None, :] + loop.C1 / d[None, :]
    cb = np.linalg.norm(Bs, axis=0)
    cc = np.linalg.norm(Cs, axis=1)
    c = np.sqrt(np.where((cb > 0) & (cc > 0), cc / np.where(cb > 0, cb, 1.0), 1.0))
    i = 0
    for ch in loop.channels:
        if ch.kind is ScalingKind.PLANAR:
            c[i:i + 2] = np.sqrt(c[i] * c[i + 1])
        i += ch.size
    return 2.0 ** np.round(np.log2(c))


@dataclass
class SampledRate:
    """The largest rate certified by (S1) at a fixed period ``T_s``: [r_rad_s, r_upper_rad_s]."""

    outcome: SampledOutcome
    T_s: float
    r_rad_s: float
    r_upper_rad_s: float
    check: SampledCheck | None
    steps: list[SampledStep] = field(default_factory=list)


#: the searches give up below this fraction of the bracket's upper end (the first trial is half of it)
SEARCH_FLOOR = 1e-6


class SampledSolver:
    """T_max of (S1) at a rate r (:meth:`solve`), or the largest rate at a period (:meth:`rate`):
    bisections with the float64 check and solver fall-back (Clarabel, then SCS).

    ``rtol``: final relative width of the bracket; ``solvers``: the fall-back order.  A step counts as
    certified only when a solver reports ``optimal`` with a positive margin *and* its (P, X) passes
    :func:`check_sampled_certificate`; an accurate non-positive margin decides "not certifiable"; anything
    else (errors, inaccurate statuses, a check that fails) is undecided and closes the bracket from above
    without being called infeasible."""

    def __init__(self, rtol: float = DEFAULT_T_RTOL, solvers: tuple[str, ...] = DEFAULT_SOLVERS,
                 max_steps: int = 40):
        if not 0 < rtol < 1:
            raise ValueError(f"rtol must be in (0, 1); got {rtol}")
        self.rtol = rtol
        self.solvers = tuple(solvers)
        self.max_steps = max_steps

    def _problem(self, loop: SampledLoop) -> SampledMarginProblem:
        d = commuting_balance(loop.A, loop.S_T)
        return SampledMarginProblem(loop, d, channel_balance(loop, d))

    def _test(self, prob: SampledMarginProblem, loop: SampledLoop, r: float, T: float, step: SampledStep):
        """(verdict, certificate): True certified, False not certifiable, None undecided."""
        for name in self.solvers:
            out, P, X, s = prob.solve(r, T, name)
            step.attempts.append({"solver": name, "status": str(out.status), "margin": s})
            if out.solved and P is not None and X is not None and s is not None:
                if s <= 0:
                    return False, None
                chk = check_sampled_certificate(loop, P, X, r, T)
                if chk.ok:
                    step.certified = True
                    return True, (P, X, chk, name)
        return None, None

    def _bisect(self, test, hi: float):
        """Largest x in (0, hi) with test(x) true (test monotone): (lo, hi, certificate, undecided, tried).
        The first trial is hi / 2; when it fails, :data:`SEARCH_FLOOR` * hi (when that fails too, nothing
        is certified and the search ends), then geometric and arithmetic bisection."""
        lo, best, undecided, tried = 0.0, None, 0, 0
        floor = SEARCH_FLOOR * hi
        x = 0.5 * hi
        for _ in range(self.max_steps):
            verdict, cert = test(x)
            tried += 1
            if verdict:
                lo, best = x, cert
            else:
                hi = x
                undecided += verdict is None
            if lo > 0 and hi - lo <= self.rtol * lo:
                break
            if lo == 0.0:
                if x <= floor:
                    break
                x = floor
            else:
                x = float(np.sqrt(lo * hi)) if hi / lo > 2.0 else 0.5 * (lo + hi)
        return lo, hi, best, undecided, tried

    def solve(self, loop: SampledLoop, r: float, T_cap: float | None = None) -> SampledResult:
        """T_max at rate ``r`` (rad/s).  The bracket's upper end starts at the exact-ZOH instability
        period (or ``T_cap``, default 10 / the fastest pole)."""
        t0 = time.perf_counter()
        fastest = float(np.max(np.abs(np.linalg.eigvals(loop.A))))
        cap = T_cap if T_cap is not None else 10.0 / max(fastest, 1e-12)
        T_exact = exact_instability_period(loop, r, cap)
        prob = self._problem(loop)
        steps: list[SampledStep] = []

        def test(T: float):
            step = SampledStep(T, [], False)
            steps.append(step)
            return self._test(prob, loop, r, T, step)

        lo, hi, best, undecided, tried = self._bisect(test, min(T_exact, cap))
        if best is None:
            outcome = SampledOutcome.NUMERICAL if undecided == tried else SampledOutcome.NOT_CERTIFIABLE
            return SampledResult(outcome, float(r), 0.0, hi, T_exact, None, None, None, "", "", self.rtol, steps,
                                 time.perf_counter() - t0)
        P, X, chk, name = best
        return SampledResult(SampledOutcome.CERTIFIED, float(r), lo, hi, T_exact, P, X, chk, name,
                             solver_version(name), self.rtol, steps, time.perf_counter() - t0)

    def rate(self, loop: SampledLoop, T: float, r_hi: float) -> SampledRate:
        """The largest rate in [0, r_hi) that (S1) certifies at period ``T`` (r = 0 tested first)."""
        prob = self._problem(loop)
        steps: list[SampledStep] = []

        def test(r: float):
            step = SampledStep(T, [], False)
            steps.append(step)
            return self._test(prob, loop, r, T, step)

        verdict, cert0 = test(0.0)
        if not verdict:
            outcome = SampledOutcome.NUMERICAL if verdict is None else SampledOutcome.NOT_CERTIFIABLE
            return SampledRate(outcome, float(T), 0.0, 0.0, None, steps)
        lo, hi, best, _, _ = self._bisect(test, r_hi)
        chk = (best or cert0)[2]
        return SampledRate(SampledOutcome.CERTIFIED, float(T), lo, hi, chk, steps)
