"""LMI synthesis of the free gains of the simplified observer (thesis 4.4, Theorem 4.2).

The wave-frequency gains (K11, K21, K42, K62, K53, K_f, T_f^-1) stay those of the pole
placement of 4.4.3 (:mod:`dpdesign.observer.tuning`): they make the transfer functions from
a measurement to its low-frequency estimate equal h_d(s) of (4.101) *exactly* (an exact
polynomial placement), and a Lyapunov inequality cannot express "this transfer function
equals that one"; as frequency-domain constraints they could only be bounded, not met.  The
notch zeros themselves do not depend on the free gains (they are the poles of the
observer's wave model, internal-model principle), so the notch depth at w0 is kept whatever
the free gains are.  What the LMI chooses is the free gains of (4.79): the bias gain K31 and
the velocity-from-position gain K61, F = [K31; K61] with

    A_z(F) = A_z(0) - E F C_1,   C_1 the position innovation rows, E the (b, nu) rows,

K31 = diag(k_b, k_b, k_b,psi) (A3b: commutes with R(psi)) and K61 = diag(k_v) (no surge /
sway-yaw coupling, the port-starboard symmetry the r_max solver uses).

Inequalities, Theorem 4.2 (4.92) at both signs of r: with Y = P E F the terms
P A_z(F) + A_z(F)^T P +/- r (P S_z + S_z^T P) are linear in Y.  Decoding F from Y needs
P E = E P_2 (P block diagonal between the (b, nu) states and the others), a Lyapunov
function that decouples the bias and velocity errors from the position error of the same
low-frequency loop; instead the synthesis alternates two convex steps, each an LMI:

1. *gain step* (P fixed, the last certificate): maximise r (objective ``rmax``) or the
   decay rate alpha (objective ``decay``, the inequalities of A_z + alpha I at the yaw-rate
   limit) over F in the structure above, 0 <= F <= ``gain_bound`` times the
   pole-placement gains; both inequalities are linear in (F, r) or (F, alpha) because P is
   fixed (Y = P E F);
2. *certificate step* (F fixed): the certified r_max of Theorem 4.2 by
   :class:`~dpdesign.certify.rmax.RmaxSolver` (objective ``rmax``) or the margin SDP at the
   yaw-rate limit (``decay``), which gives the P of the next gain step.

The first P is the certificate of the pole-placement observer, so the pole-placement F is
feasible in the first gain step and the objective never decreases: each accepted gain step
is re-checked in float64 at the decoded F with the fixed P (eigenvalues of P and of both
inequalities, in the exact power-of-two balanced coordinates of
:func:`~dpdesign.certify.rmax.check_certificate`), and a step that does not improve the
certified value by ``1e-4`` (relative) ends the iteration.  A gain step whose solver fails
or returns an inaccurate point is retried rescaled (P's diagonal) and then with SCS; if
none re-verifies the iteration stops with outcome ``numerical`` and keeps the last
certified gains (never silently "optimal").
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from enum import StrEnum

import numpy as np

from dpdesign.certify.rmax import RmaxResult, RmaxSolver, check_certificate
from dpdesign.certify.scaling import commuting_balance, merge_groups, similarity
from dpdesign.core.solvers import DEFAULT_SOLVERS, solve
from dpdesign.observer.model import ObserverSystem, SimplifiedGains, SimplifiedModel, observer_system


class LmiObjective(StrEnum):
    """What the gain step maximises."""

    RMAX = "rmax"      # the certified observer r_max of Theorem 4.2
    DECAY = "decay"    # the decay rate alpha certified at the yaw-rate limit (A_z + alpha I, (4.92))
    NOISE = "noise"    # the largest measurement-to-estimate gain of the position channels (lmi_noise)


class LmiOutcome(StrEnum):
    """How the alternation ended."""

    IMPROVED = "improved"              # the last gain step improved the certified objective, limit of steps
    CONVERGED = "converged"            # a gain step improved the objective by less than the tolerance
    NUMERICAL = "numerical"            # a gain step could not be decided; the last certified gains kept


@dataclass(frozen=True)
class LmiGainSpec:
    """The ``free_gains: {rule: lmi}`` settings."""

    objective: LmiObjective = LmiObjective.RMAX
    iterations: int = 4
    gain_bound: float = 10.0
    yaw_rate_rad_s: float | None = None   # decay / noise objective: r of the inequalities (default: the vessel's limit)
    #: noise objective: the decay rate kept at the yaw-rate limit (default: half the pole placement's)
    min_decay_rate_1_s: float | None = None


@dataclass
class LmiStep:
    """One gain step: the value before and after, the gains, and the float64 re-check."""

    value_before: float
    value_after: float
    k_b: tuple[float, float]
    k_v: tuple[float, float, float]
    solver: str
    status: str
    check: dict
    attempts: list[dict] = field(default_factory=list)
    #: False for the last step when it did not improve (or did not re-verify): its gains were not kept
    accepted: bool = True
    #: the value the gain step's point proves at its gains (re-checked in float64; nan if not)
    proposed: float = float("nan")


@dataclass
class LmiGainResult:
    """The synthesised free gains with the certificates of the last accepted gain step."""

    outcome: LmiOutcome
    objective: LmiObjective
    start_value: float
    value: float
    gains: SimplifiedGains
    system: ObserverSystem
    rmax: RmaxResult
    P_gain_step: np.ndarray | None
    gain_step_check: dict | None
    steps: list[LmiStep]
    elapsed_s: float
    note: str = ""
    #: objective-specific numbers (noise: the decay rate kept, the channel gains, the decay certificate)
    extra: dict = field(default_factory=dict)

    @property
    def units(self) -> str:
        return {LmiObjective.RMAX: "rad/s", LmiObjective.DECAY: "1/s", LmiObjective.NOISE: "m/m"}[self.objective]

    def as_dict(self) -> dict:
        return {"rule": "lmi", "objective": self.objective.value, "outcome": self.outcome.value,
                "units": self.units, "pole_placement_value": self.start_value, "value": self.value,
                "k_b": [float(self.gains.K31[0, 0]), float(self.gains.K31[2, 2])],
                "k_v": np.diag(self.gains.K61).tolist(), "note": self.note,
                "gain_step_certificate": None if self.P_gain_step is None else {
                    "P": self.P_gain_step, "check": self.gain_step_check},
                "steps": [{"value_before": s.value_before, "value_after": s.value_after, "k_b": list(s.k_b),
                           "k_v": list(s.k_v), "solver": s.solver, "status": s.status, "check": s.check,
                           "accepted": s.accepted, "proposed": None if not np.isfinite(s.proposed) else s.proposed,
                           "attempts": s.attempts} for s in self.steps],
                "elapsed_s": self.elapsed_s, **({"details": self.extra} if self.extra else {})}


def free_gain_directions(model: SimplifiedModel) -> tuple[np.ndarray, list[np.ndarray]]:
    """A_z(F) = A_z(0) - sum_j f_j G_j: the matrices G_j = E_j C_1,j of the five free parameters
    (k_b,xy, k_b,psi, k_v,u, k_v,v, k_v,r), in the observer's state order."""
    _, _, C, _ = model.matrices()
    nz, sl = model.n_z, model.slices
    C1 = np.zeros((3, nz))
    C1[:, :model.n_x] = C[0:3]

    def g(row: int, cols: tuple[int, ...]) -> np.ndarray:
        G = np.zeros((nz, nz))
        for c in cols:
            G[row + c] += C1[c]
        return G

    b0, v0 = sl["b"].start, sl["nu"].start
    Gs = [np.zeros((nz, nz)), g(b0, (2,))]
    Gs[0][b0] += C1[0]
    Gs[0][b0 + 1] += C1[1]
    Gs += [g(v0, (i,)) for i in range(3)]
    return C1, Gs


def with_free(gains: SimplifiedGains, f: np.ndarray) -> SimplifiedGains:
    return replace(gains, K31=np.diag([f[0], f[0], f[1]]), K61=np.diag(f[2:5]))


def free_vector(gains: SimplifiedGains) -> np.ndarray:
    return np.array([gains.K31[0, 0], gains.K31[2, 2], *np.diag(gains.K61)], dtype=float)


def decay_check(A: np.ndarray, S: np.ndarray, P: np.ndarray, r: float, alpha: float):
    """Float64 check of the decay certificate: (4.92) for A + alpha I at +/- r."""
    return check_certificate(A + alpha * np.eye(A.shape[0]), S, P, r)


def margin_P(A: np.ndarray, S: np.ndarray, r: float, solvers=DEFAULT_SOLVERS) -> np.ndarray | None:
    """A P certifying (4.92) for A at r (margin SDP in balanced coordinates), float64-checked."""
    from dpdesign.certify.rmax import CvxpyMarginProblem

    d = commuting_balance(A, S)
    prob = CvxpyMarginProblem(similarity(A, d), S)
    for sv in solvers:
        out, Ps, s = prob.solve(r, sv)
        if Ps is None or s is None or s <= 0:
            continue
        P = d[:, None] * Ps * d[None, :]
        if check_certificate(A, S, P, r).ok:
            return P
    return None


#: the gain step of the r_max objective starts from the margin-SDP certificate at this fraction
#: of the certified r_max: a strictly feasible point (the r_max certificate itself sits on the
#: boundary, where the gain step has no interior and the interior-point solvers fail)
INTERIOR = 0.98


def _interior_P(A: np.ndarray, S: np.ndarray, rm: RmaxResult, solvers) -> np.ndarray:
    P = margin_P(A, S, INTERIOR * rm.rmax_rad_s, solvers)
    return rm.P if P is None else P


def _gain_step(A0: np.ndarray, Gs: list[np.ndarray], S: np.ndarray, P: np.ndarray, f_lo: np.ndarray,
               f_hi: np.ndarray, objective: LmiObjective, r_fixed: float, solvers) -> tuple:
    """Maximise r (or alpha) over the free gains with P fixed; returns (f, value, solver, status, attempts)."""
    import cvxpy as cp

    n = A0.shape[0]
    A_ref = A0 - sum(((f_lo + f_hi) / 2)[j] * Gs[j] for j in range(len(Gs)))
    plans = [("balanced", commuting_balance(A_ref, S), solvers[0])]
    plans.append(("rescaled", merge_groups(np.sqrt(np.abs(np.diag(P))), S), solvers[0]))
    plans += [("balanced", plans[0][1], sv) for sv in solvers[1:]]
    attempts = []
    for label, d, sv in plans:
        Ti = 1.0 / d
        Ps = Ti[:, None] * P * Ti[None, :]
        Ps = 0.5 * (Ps + Ps.T)
        c = n / np.trace(Ps)
        Ps = c * Ps
        g = cp.Variable(len(Gs))          # f = f_hi * g, g in [f_lo / f_hi, 1]: variables of order one
        v = cp.Variable()

        def lyap(M):
            Ms = similarity(M, d)  # noqa: B023 - run at once
            return Ps @ Ms + Ms.T @ Ps  # noqa: B023 - run at once

        nrm = np.linalg.norm(lyap(A_ref), 2)
        L0 = (lyap(A0) - sum(g[j] * (f_hi[j] * lyap(Gs[j])) for j in range(len(Gs)))) / nrm
        L1 = (Ps @ S + S.T @ Ps) / nrm
        Ps = Ps / nrm
        eps = 1e-9
        if objective is LmiObjective.RMAX:
            Lp, Lm = L0 + v * L1, L0 - v * L1
        else:
            Lp, Lm = L0 + 2 * v * Ps + r_fixed * L1, L0 + 2 * v * Ps - r_fixed * L1
        cons = [0.5 * (Lp + Lp.T) << -eps * np.eye(n), 0.5 * (Lm + Lm.T) << -eps * np.eye(n),
                g >= f_lo / f_hi, g <= 1]
        prob = cp.Problem(cp.Maximize(v), cons)
        out = solve(prob, sv)
        attempts.append({"solver": sv, "coordinates": label, "status": str(out.status),
                         **({"error": out.error} if out.error else {})})
        if g.value is None or v.value is None:
            continue
        return np.asarray(f_hi * g.value, float), float(v.value), sv, str(out.status), attempts
    return None, None, None, None, attempts


def synthesise_free_gains(model: SimplifiedModel, gains: SimplifiedGains, setting: LmiGainSpec,
                          yaw_rate_limit_rad_s: float, rtol: float = 1e-3,
                          solvers: tuple[str, ...] = DEFAULT_SOLVERS) -> LmiGainResult:
    """Free gains K31, K61 of ``gains`` by the alternation of the module docstring, starting from
    the pole-placement values in ``gains`` (the wave-frequency gains are kept)."""
    t0 = time.perf_counter()
    f0 = np.clip(free_vector(gains), 0.0, None)
    scale = np.where(f0 > 0, f0, np.max(f0) if np.any(f0 > 0) else 1.0)
    f_lo, f_hi = np.zeros_like(f0), setting.gain_bound * scale
    A0 = observer_system(model, with_free(gains, np.zeros(5))).A
    _, Gs = free_gain_directions(model)
    sysm = observer_system(model, with_free(gains, f0))
    S = sysm.S_z
    rsolver = RmaxSolver(rtol=rtol, solvers=solvers)
    rm = rsolver.solve(sysm.A, S, sysm.mirror)
    r_dec = setting.yaw_rate_rad_s if setting.yaw_rate_rad_s is not None else yaw_rate_limit_rad_s
    if setting.objective is LmiObjective.RMAX:
        P, value = _interior_P(sysm.A, S, rm, solvers), rm.rmax_rad_s
    else:
        P = margin_P(sysm.A, S, r_dec, solvers)
        value = 0.0
    start = value
    f, best_sys, best_rm = f0, sysm, rm
    steps: list[LmiStep] = []
    P_cert, cert_chk, outcome, note = None, None, LmiOutcome.IMPROVED, ""
    for _ in range(setting.iterations):
        if P is None:
            outcome, note = LmiOutcome.NUMERICAL, "no certificate P at the yaw-rate limit for the gain step"
            break
        fn, v, sv, status, attempts = _gain_step(A0, Gs, S, P, f_lo, f_hi, setting.objective, r_dec, solvers)
        if fn is None:
            outcome = LmiOutcome.NUMERICAL
            note = ("the gain step could not be solved by any solver "
                    f"({'; '.join(a['solver'] + ' ' + a['coordinates'] + ': ' + a['status'] for a in attempts)}); "
                    "the last certified gains are kept")
            break
        fn = np.clip(fn, f_lo, f_hi)
        An = A0 - sum(fn[j] * Gs[j] for j in range(5))
        chk = None
        for backoff in (1e-5, 1e-4, 1e-3, 1e-2):
            vv = v * (1 - backoff)
            c = (check_certificate(An, S, P, vv) if setting.objective is LmiObjective.RMAX
                 else decay_check(An, S, P, r_dec, vv))
            if c.ok:
                chk = c
                break
        if chk is None or vv <= value * (1 + 1e-4):
            outcome = LmiOutcome.NUMERICAL if chk is None else LmiOutcome.CONVERGED
            note = ("the gain step's point does not re-verify in float64 at the decoded gains; the last certified "
                    "gains are kept" if chk is None else
                    "the gain step improved the certified value by less than 1e-4 (relative)")
            steps.append(LmiStep(value, value, (float(fn[0]), float(fn[1])),
                                 tuple(float(x) for x in fn[2:]), sv, status,
                                 {} if chk is None else chk.as_dict(), attempts, False,
                                 vv if chk is not None else float("nan")))
            break
        gn = with_free(gains, fn)
        sn = observer_system(model, gn)
        rmn = rsolver.solve(sn.A, S, sn.mirror)
        if setting.objective is LmiObjective.RMAX:
            new_value, Pn = max(rmn.rmax_rad_s, vv), _interior_P(sn.A, S, rmn, solvers)
        else:
            new_value, Pn = vv, margin_P(sn.A + vv * np.eye(sn.A.shape[0]), S, r_dec, solvers)
        steps.append(LmiStep(value, new_value, (float(fn[0]), float(fn[1])), tuple(float(x) for x in fn[2:]),
                             sv, status, chk.as_dict(), attempts, True, vv))
        P_cert, cert_chk = P, {**chk.as_dict(), "value": vv, "objective": setting.objective.value}
        f, best_sys, best_rm, value, P = fn, sn, rmn, new_value, Pn
    return LmiGainResult(outcome, setting.objective, start, value, with_free(gains, f), best_sys, best_rm,
                         P_cert, cert_chk, steps, time.perf_counter() - t0, note)


__all__ = ["LmiGainResult", "LmiGainSpec", "LmiObjective", "LmiOutcome", "LmiStep", "decay_check",
           "free_gain_directions", "free_vector", "margin_P", "synthesise_free_gains", "with_free"]
