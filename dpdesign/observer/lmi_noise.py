"""LMI synthesis of the observer's free gains for the smallest measurement-noise gain (thesis 4.4,
bounded-real lemma with Theorem 4.2 as a constraint): objective ``noise`` of ``free_gains: {rule: lmi}``.

Per position channel i (x, y, psi) the observer is a linear system from the measurement y_i to its
low-frequency estimate eta_i^ (at psi = 0, r = 0; the channel of (4.101)): z' = A_z(F) z + b_i(F) y_i,
eta_i^ = c_i z, with the free gains F = [K31; K61] (:mod:`dpdesign.observer.lmi_gains`) entering both
A_z(F) = A_z(0) - sum_j f_j G_j and the innovation column b_i(F) = b_i(0) + sum_j f_j e_ij.  Sensor
noise on y_i reaches the estimate through this channel; a gain above 1 amplifies it (the notch and
the roll-off of h_d keep the gain far below 1 from w0 / 5 up, so the largest gain sits in the
low-frequency loop of (eta, nu, b) that the free gains shape).  The objective is

    g = max_i ||c_i (sI - A_z(F))^-1 b_i(F)||_inf,

subject to the decay rate ``alpha_min`` at the yaw-rate limit r_lim (Theorem 4.2, (4.92) for
A_z + alpha_min I at +/- r_lim: the estimation error decays at least as exp(-alpha_min t) for every
|r| <= r_lim, hence the observer's r_max >= r_lim).  Without that constraint the smallest gain is
reached by an ever slower bias loop (k_b -> 0).  Default alpha_min: half the decay rate the
pole-placement free gains certify at r_lim (bisection to 1 %), i.e. the error may decay at most two
times slower than with the critical-lf rule.

With P fixed every inequality is linear in (F, g): the bounded-real inequality (KYP, thesis (A.33))

    [[A_z(F)^T P_i + P_i A_z(F),  P_i b_i(F),  c_i^T],
     [b_i(F)^T P_i,               -g,          0    ],
     [c_i,                        0,           -g   ]]  < 0            (one per channel)

and (4.92) for A_z(F) + alpha_min I with the decay certificate P_d.  As in
:mod:`dpdesign.observer.lmi_gains`, the synthesis alternates two convex steps:

1. *gain step* (P_i, P_d fixed): minimise g over F within 0 <= F <= ``gain_bound`` times the
   pole-placement gains (the structure of K31, K61 kept: A3b, no surge / sway-yaw coupling);
2. *certificate step* (F fixed): each channel's norm by the Hamiltonian level-set iteration
   (an independent method), a bounded-real P_i at 1.02 times it (strictly inside, so that the next
   gain step has an interior) and the decay certificate P_d at r_lim.

The starting F (pole placement) is feasible in the first gain step, so the objective never
increases.  Every gain step is re-checked in float64 at the decoded F with the fixed P's (the
bounded-real matrices and both decay inequalities, after exact power-of-two congruences) at the
smallest back-off of the level that passes; a step that does not lower the certified level by 1e-3
(relative) ends the iteration.  A failing or inaccurate gain step is retried rescaled and with SCS;
if none re-verifies the outcome is ``numerical`` and the last certified gains are kept.  The wave
gains are those of the pole placement: the notch at w0 is kept (the notch zeros are the observer's
wave-model poles), and h_d above w0 / 5 changes only through the low-frequency loop.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from dpdesign.certify.norms import hinf_hamiltonian
from dpdesign.certify.rmax import RmaxSolver, max_eig_scaled
from dpdesign.certify.scaling import commuting_balance, similarity
from dpdesign.core.errors import InfeasibleError
from dpdesign.core.solvers import DEFAULT_SOLVERS, SolverStatus, solve
from dpdesign.observer.lmi_gains import (
    LmiGainResult,
    LmiGainSpec,
    LmiObjective,
    LmiOutcome,
    LmiStep,
    decay_check,
    free_gain_directions,
    free_vector,
    with_free,
)
from dpdesign.observer.model import POSITION_CHANNELS, ObserverSystem, SimplifiedGains, SimplifiedModel, observer_system

#: the position channels (measurement, estimate)
CHANNELS = POSITION_CHANNELS
#: the bounded-real certificate of the certificate step is posed at this factor times the norm
INTERIOR = 1.001
#: relative accuracy of the default decay rate's bisection
DECAY_RTOL = 1e-2
#: a gain step that lowers the largest channel gain by less than this (relative) ends the iteration
STEP_RTOL = 1e-3
#: largest change of each free gain per gain step, as a fraction of its upper bound (halved up to
#: three times when the certified gains do not improve)
TRUST_RADIUS = 0.05


@dataclass(frozen=True)
class BrlCheck:
    """Float64 re-check of one channel's bounded-real inequality at level ``level``."""

    channel: str
    level: float
    lambda_min_P: float
    lambda_max: float
    tol_P: float
    tol: float

    @property
    def ok(self) -> bool:
        return self.lambda_min_P > self.tol_P and self.lambda_max < -self.tol

    def as_dict(self) -> dict:
        return {"channel": self.channel, "level": self.level, "lambda_min_P": self.lambda_min_P,
                "lambda_max": self.lambda_max, "tol_P": self.tol_P, "tol": self.tol, "ok": self.ok}


def _brl_matrix(A: np.ndarray, b: np.ndarray, c: np.ndarray, P: np.ndarray, g: float) -> tuple[np.ndarray, np.ndarray]:
    """The bounded-real matrix of the module docstring and an entrywise rounding bound of it."""
    n = A.shape[0]
    X = np.zeros((n + 2, n + 2))
    X[:n, :n] = A.T @ P + P @ A
    X[:n, n] = P @ b
    X[n, :n] = X[:n, n]
    X[:n, n + 1] = c
    X[n + 1, :n] = c
    X[n, n] = X[n + 1, n + 1] = -g
    aA, aP = np.abs(A), np.abs(P)
    E = np.zeros_like(X)
    E[:n, :n] = aA.T @ aP + aP @ aA
    E[:n, n] = E[n, :n] = aP @ np.abs(b)
    return X, E


def brl_check(A: np.ndarray, b: np.ndarray, c: np.ndarray, P: np.ndarray, g: float, channel: str = "") -> BrlCheck:
    """Eigenvalues of P and of the bounded-real matrix at level g in float64 (after exact power-of-two
    congruences, same inertia; the tolerance bounds the rounding of forming the matrices)."""
    P = 0.5 * (P + P.T)
    X, E = _brl_matrix(A, b, c, P, g)
    lam, tol = max_eig_scaled(X, E)
    lam_negP, tol_P = max_eig_scaled(-P, np.zeros_like(P))
    return BrlCheck(channel, float(g), -lam_negP, lam, tol_P, tol)


class _Channels:
    """The three position channels as affine functions of the free gains."""

    def __init__(self, model: SimplifiedModel, gains: SimplifiedGains):
        self.model, self.gains = model, gains
        zero = observer_system(model, with_free(gains, np.zeros(5)))
        self.A0 = zero.A
        _, self.Gs = free_gain_directions(model)
        self.cols = [zero.index(i, o) for i, o in CHANNELS]
        self.b0 = [zero.B[:, j] for _, j in self.cols]
        self.c = [zero.C[i] for i, _ in self.cols]
        # the innovation columns are affine in f with 0/1 directions: exact differences
        self.db = []
        for k in range(5):
            e = np.zeros(5)
            e[k] = 1.0
            sk = observer_system(model, with_free(gains, e))
            self.db.append([sk.B[:, j] - b0 for (_, j), b0 in zip(self.cols, self.b0)])
        # port-starboard symmetry: with J A_z J = A_z (no surge / sway-yaw coupling, checked exactly) the x
        # channel lives on the states of signature +1 and the y, psi channels on those of -1; each
        # channel's bounded-real inequality is posed on its own states (the others are uncontrollable
        # from its input), which is exact and about a third / two thirds of the size
        J = self.J = zero.mirror
        sym = all(np.array_equal(J[:, None] * M * J[None, :], M) for M in [self.A0, *self.Gs])
        self.states = []
        for i, sign in enumerate((1.0, -1.0, -1.0)):
            idx = np.flatnonzero(J == sign) if sym else np.arange(self.A0.shape[0])
            out = np.setdiff1d(np.arange(self.A0.shape[0]), idx)
            vecs = [self.b0[i]] + [self.db[k][i] for k in range(5)]
            if sym and any(np.any(v[out] != 0) for v in vecs) or np.any(self.c[i][out] != 0):
                idx = np.arange(self.A0.shape[0])
            self.states.append(idx)

    def A(self, f: np.ndarray) -> np.ndarray:
        return self.A0 - sum(f[j] * self.Gs[j] for j in range(5))

    def b(self, f: np.ndarray, i: int) -> np.ndarray:
        return self.b0[i] + sum(f[k] * self.db[k][i] for k in range(5))

    def channel(self, f: np.ndarray, i: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(A, b, c) of channel i on its own states at the gains f."""
        k = self.states[i]
        return self.A(f)[np.ix_(k, k)], self.b(f, i)[k], self.c[i][k]

    def norms(self, f: np.ndarray) -> list[float]:
        """Each channel's H-inf norm by the Hamiltonian level-set iteration."""
        out = []
        for i in range(3):
            A, b, c = self.channel(f, i)
            out.append(hinf_hamiltonian(A, b[:, None], c[None, :]).value)
        return out

    def system(self, f: np.ndarray) -> ObserverSystem:
        return observer_system(self.model, with_free(self.gains, f))


def _brl_P(A: np.ndarray, b: np.ndarray, c: np.ndarray, g: float, d: np.ndarray, solvers) -> np.ndarray | None:
    """A P proving ||c (sI - A)^-1 b||_inf < g (largest margin, balanced coordinates T = diag(d)),
    float64-checked in the original coordinates; None if no solver gives one."""
    import cvxpy as cp

    n = A.shape[0]
    As, bs, cs = similarity(A, d), d * b, c / d
    scale = max(np.linalg.norm(As, 2), 1e-300)
    for sv in solvers:
        Ps = cp.Variable((n, n), symmetric=True)
        s = cp.Variable()
        M = cp.bmat([[As.T @ Ps + Ps @ As, (Ps @ bs)[:, None], cs[:, None]],
                     [(Ps @ bs)[None, :], np.array([[-g]]), np.zeros((1, 1))],
                     [cs[None, :], np.zeros((1, 1)), np.array([[-g]])]])
        cons = [0.5 * (M + M.T) << -s * np.eye(n + 2), Ps >> s * np.eye(n) / scale,
                cp.trace(Ps) <= 1e3 * n / scale]
        out = solve(cp.Problem(cp.Maximize(s), cons), sv)
        if Ps.value is None or s.value is None or not s.value > 0:
            continue
        Pv = 0.5 * (Ps.value + Ps.value.T)
        P = d[:, None] * Pv * d[None, :]
        if out.solved and brl_check(A, b, c, P, g).ok:
            return P
    return None


def _decay_P(A: np.ndarray, S: np.ndarray, r: float, solvers, mirror: np.ndarray | None = None
             ) -> tuple[bool, np.ndarray | None]:
    """(decided, P): P certifies (4.92) for A at r (float64-checked); decided is False when no solver
    gave an accurate answer either way.  The margin SDP of :mod:`dpdesign.certify.rmax` (direct
    Clarabel data, the port-starboard symmetry when J A J = A), then the cvxpy form with each solver."""
    from dpdesign.certify.margin_sdp import DirectMarginProblem
    from dpdesign.certify.rmax import CvxpyMarginProblem, check_certificate

    d = commuting_balance(A, S)
    As = similarity(A, d)
    use_mirror = mirror is not None and np.array_equal(mirror[:, None] * A * mirror[None, :], A)
    tries = [("direct", DirectMarginProblem(As, S, mirror if use_mirror else None))]
    tries += [(sv, None) for sv in solvers]
    cvx = None
    for sv, prob in tries:
        if prob is not None:
            status, Ps, s = prob.solve(r)
        else:
            cvx = cvx or CvxpyMarginProblem(As, S)
            out, Ps, s = cvx.solve(r, sv)
            status = out.status
        if s is None:
            continue
        if s <= 0 and status == SolverStatus.OPTIMAL:
            return True, None            # the margin problem's optimum is not positive: no certificate
        if Ps is not None and s > 0:
            P = d[:, None] * Ps * d[None, :]
            if check_certificate(A, S, P, r).ok:
                return True, P
    return False, None


def certified_decay(A: np.ndarray, S: np.ndarray, r: float, solvers=DEFAULT_SOLVERS,
                    rtol: float = DECAY_RTOL, mirror: np.ndarray | None = None) -> tuple[float, np.ndarray | None]:
    """The largest alpha (to ``rtol``) with (4.92) certified for A + alpha I at +/- r, and its P
    (0 and None when even alpha = 0 has no certificate)."""
    _, P0 = _decay_P(A, S, r, solvers, mirror)
    if P0 is None:
        return 0.0, None
    lo, hi, P_lo = 0.0, float(-np.max(np.linalg.eigvals(A).real)), P0
    while hi - lo > rtol * max(hi, 1e-300):
        mid = 0.5 * (lo + hi)
        _, P = _decay_P(A + mid * np.eye(A.shape[0]), S, r, solvers, mirror)
        if P is None:
            hi = mid
        else:
            lo, P_lo = mid, P
    return lo, P_lo


def _gain_step(ch: _Channels, x_k: np.ndarray, Ps_brl: list[np.ndarray], P_dec: np.ndarray, S: np.ndarray,
               alpha: float, r: float, f_hi: np.ndarray, g_ref: float, radius: np.ndarray, solvers) -> tuple:
    """The linearised step of the module docstring: minimise the level t over (dx, dP_i, dP_d) with the
    products dP dA dropped and |dx| <= radius; returns (x, level, solver, status, attempts).  The
    level is a model prediction only: the certificate step decides what the new gains prove."""
    import cvxpy as cp

    n = ch.A0.shape[0]
    f_k = f_hi * x_k
    A_k = ch.A(f_k)
    d = commuting_balance(A_k, S)
    Ti = 1.0 / d
    Ak_s = similarity(A_k, d)
    Gss = [similarity(G, d) for G in ch.Gs]
    attempts = []
    for sv in solvers:
        dx = cp.Variable(5)
        t = cp.Variable()
        cons = [x_k + dx >= 0, x_k + dx <= 1, cp.abs(dx) <= radius]
        dA = -sum(dx[j] * (f_hi[j] * Gss[j]) for j in range(5))
        for i in range(3):
            k = ch.states[i]
            m = len(k)
            Ak_i, dA_i = Ak_s[np.ix_(k, k)], dA[k][:, k]
            # P = kappa P^ (||P^|| = 1), g = g_ref t: by the Schur complement and a diagonal congruence
            # of the last two rows, [[A^T P^ + P^ A, s1 P^ b, s2 c^T], [., -t, 0], [., 0, -t]] < 0 with
            # s1 = sqrt(kappa / g_ref), s2 = 1 / sqrt(kappa g_ref): blocks of order one
            Pk = Ti[k, None] * Ps_brl[i] * Ti[None, k]
            kappa = np.linalg.norm(Pk, 2)
            Pk = Pk / kappa
            dP = cp.Variable((m, m), symmetric=True)
            s1, s2 = np.sqrt(kappa / g_ref), 1.0 / np.sqrt(kappa * g_ref)
            b_k = (d * ch.b(f_k, i))[k]
            db = sum(dx[j] * (f_hi[j] * (d * ch.db[j][i])[k]) for j in range(5))
            top = Ak_i.T @ (Pk + dP) + (Pk + dP) @ Ak_i + dA_i.T @ Pk + Pk @ dA_i
            Pb = cp.reshape(s1 * ((Pk + dP) @ b_k + Pk @ db), (m, 1), order="F")
            cs = (s2 * ch.c[i][k] / d[k])[:, None]
            tt = cp.reshape(-t, (1, 1), order="F")
            M = cp.bmat([[top, Pb, cs], [Pb.T, tt, np.zeros((1, 1))], [cs.T, np.zeros((1, 1)), tt]])
            cons += [0.5 * (M + M.T) << -1e-9 * np.eye(m + 2), Pk + dP >> 1e-9 * np.eye(m),
                     cp.norm(dP, "fro") <= 1.0]
        Pd = Ti[:, None] * P_dec * Ti[None, :]
        Pd = Pd / np.linalg.norm(Pd, 2)
        dPd = cp.Variable((n, n), symmetric=True)
        Ad = Ak_s + alpha * np.eye(n)
        nrm = np.linalg.norm(Pd @ Ad + Ad.T @ Pd, 2)
        for sgn in (1.0, -1.0):
            L = ((Pd + dPd) @ Ad + Ad.T @ (Pd + dPd) + Pd @ dA + dA.T @ Pd
                 + sgn * r * ((Pd + dPd) @ S + S.T @ (Pd + dPd))) / nrm
            cons.append(0.5 * (L + L.T) << -1e-9 * np.eye(n))
        cons += [Pd + dPd >> 1e-9 * np.eye(n), cp.norm(dPd, "fro") <= 1.0]
        prob = cp.Problem(cp.Minimize(t), cons)
        out = solve(prob, sv)
        attempts.append({"solver": sv, "status": str(out.status), **({"error": out.error} if out.error else {})})
        if dx.value is None or t.value is None:
            continue
        return np.clip(x_k + dx.value, 0.0, 1.0), float(g_ref * t.value), sv, str(out.status), attempts
    return None, None, None, None, attempts


def _certificates(ch: _Channels, f: np.ndarray, solvers) -> tuple[list[float], list[np.ndarray] | None]:
    """Certificate step for the bounded-real part: each channel's norm (Hamiltonian) and a P_i at
    :data:`INTERIOR` times it; None for the P's when one channel has none."""
    norms = ch.norms(f)
    Ps = []
    for i in range(3):
        A, b, c = ch.channel(f, i)
        P = _brl_P(A, b, c, INTERIOR * norms[i], commuting_balance(A), solvers)
        if P is None:
            return norms, None
        Ps.append(P)
    return norms, Ps


def synthesise_noise_gains(model: SimplifiedModel, gains: SimplifiedGains, setting: LmiGainSpec,
                           yaw_rate_limit_rad_s: float, rtol: float = 1e-3,
                           solvers: tuple[str, ...] = DEFAULT_SOLVERS) -> LmiGainResult:
    """Free gains K31, K61 minimising the largest measurement-to-estimate gain of the position
    channels under the decay constraint of the module docstring, from the pole-placement values in
    ``gains`` (the wave-frequency gains are kept).  Raises :class:`InfeasibleError` when the
    pole-placement gains certify no decay at the yaw-rate limit (their r_max is below it)."""
    t0 = time.perf_counter()
    ch = _Channels(model, gains)
    f0 = np.clip(free_vector(gains), 0.0, None)
    scale = np.where(f0 > 0, f0, np.max(f0) if np.any(f0 > 0) else 1.0)
    f_hi = setting.gain_bound * scale
    S = model.S_z()
    r = setting.yaw_rate_rad_s if setting.yaw_rate_rad_s is not None else yaw_rate_limit_rad_s
    A_start = ch.A(f0)
    if setting.min_decay_rate_1_s is None:
        alpha_pp, _ = certified_decay(A_start, S, r, solvers, mirror=ch.J)
        if alpha_pp <= 0:
            raise InfeasibleError(
                f"the pole-placement observer certifies no decay rate at the yaw-rate limit {np.rad2deg(r):.4g} "
                "deg/s (its Theorem 4.2 r_max is below it): the noise objective needs a starting point that meets "
                "the limit; use objective rmax first or a smaller free_gains.yaw_rate_deg_s")
        alpha = 0.5 * alpha_pp
    else:
        alpha = setting.min_decay_rate_1_s
    _, P_dec = _decay_P(A_start + alpha * np.eye(A_start.shape[0]), S, r, solvers, ch.J)
    if P_dec is None:
        raise InfeasibleError(
            f"the pole-placement observer does not certify the decay rate {alpha:.4g} 1/s at the yaw-rate limit "
            f"{np.rad2deg(r):.4g} deg/s ((4.92) for A_z + alpha I): lower free_gains.min_decay_rate_1_s")
    norms, Ps = _certificates(ch, f0, solvers)
    start_norms = list(norms)
    start = value = max(norms)
    f, x, steps = f0, f0 / f_hi, []
    radius = np.full(5, TRUST_RADIUS)
    P_cert, cert_chk, outcome, note = None, None, LmiOutcome.IMPROVED, ""
    for _ in range(setting.iterations):
        if Ps is None:
            outcome, note = LmiOutcome.NUMERICAL, "no bounded-real certificate of the current gains for the gain step"
            break
        xn, _predicted, sv, status, attempts = _gain_step(ch, x, Ps, P_dec, S, alpha, r, f_hi, value, radius, solvers)
        if xn is None:
            outcome = LmiOutcome.NUMERICAL
            note = ("the gain step could not be solved by any solver "
                    f"({'; '.join(a['solver'] + ': ' + a['status'] for a in attempts)}); the last certified "
                    "gains are kept")
            break
        fn = f_hi * xn
        kb, kv = (float(fn[0]), float(fn[1])), tuple(float(v) for v in fn[2:])
        cert = _certify(ch, fn, S, alpha, r, solvers)
        ok = isinstance(cert, tuple)
        if not ok or max(cert[0]) >= value * (1 - STEP_RTOL):
            steps.append(LmiStep(value, value, kb, kv, sv, status, cert[3] if ok else {"rejected": cert or "numerical"},
                                 attempts, False, max(cert[0]) if ok else float("nan")))
            if np.max(radius) > TRUST_RADIUS / 8:
                radius = radius / 2       # the linearisation was too optimistic: a shorter step
                continue
            outcome = LmiOutcome.NUMERICAL if cert is None else LmiOutcome.CONVERGED
            note = ("the gain step's gains have no float64-verified certificate; the last certified gains are kept"
                    if cert is None else
                    f"no gain step within the trust region (down to {TRUST_RADIUS / 8:g} of each gain's bound) lowered "
                    f"the largest channel gain by {STEP_RTOL:g} (relative) with the decay rate certified")
            break
        radius = np.minimum(2 * radius, TRUST_RADIUS)
        new_norms, new_Ps, new_Pd, chk = cert
        steps.append(LmiStep(value, max(new_norms), kb, kv, sv, status, chk, attempts, True, max(new_norms)))
        P_cert, cert_chk = new_Ps, {**chk, "value": chk["level"], "objective": LmiObjective.NOISE.value}
        f, x, value, norms, Ps, P_dec = fn, xn, max(new_norms), new_norms, new_Ps, new_Pd
    system = ch.system(f)
    rm = RmaxSolver(rtol=rtol, solvers=solvers).solve(system.A, S, system.mirror)
    note = (note + "; " if note else "") + (
        f"decay rate {alpha:.4g} 1/s certified at the yaw-rate limit {np.rad2deg(r):.4g} deg/s; "
        "channel gains (x, y, psi) " + ", ".join(f"{g:.4g}" for g in norms))
    # the certificate of the kept gains: the decay P (its check is the gain file's "check"), and the
    # three bounded-real P_i, each on its channel's states
    return LmiGainResult(outcome, LmiObjective.NOISE, start, value, with_free(gains, f), system, rm,
                         None if P_cert is None else P_dec, cert_chk, steps, time.perf_counter() - t0, note,
                         extra={"min_decay_rate_1_s": alpha, "yaw_rate_rad_s": r, "certificate_level_factor": INTERIOR,
                                "channels": [f"{i}->{o}" for i, o in CHANNELS], "channel_gains": list(norms),
                                "pole_placement_channel_gains": start_norms,
                                "bounded_real_P": None if P_cert is None else list(P_cert),
                                "channel_states": [k.tolist() for k in ch.states]})


def _certify(ch: _Channels, f: np.ndarray, S: np.ndarray, alpha: float, r: float, solvers):
    """Certificate step at the gains f: the channel norms (Hamiltonian), bounded-real P_i at
    :data:`INTERIOR` times each (float64-checked) and the decay certificate at r_lim; None when a
    certificate could not be decided, "decay" when the decay rate is decidedly not certified."""
    A = ch.A(f)
    if np.max(np.linalg.eigvals(A).real) >= -alpha:
        return "decay"
    decided, P_d = _decay_P(A + alpha * np.eye(A.shape[0]), S, r, solvers, ch.J)
    if P_d is None:
        return "decay" if decided else None
    norms, Ps = _certificates(ch, f, solvers)
    if Ps is None:
        return None
    brls = [brl_check(*ch.channel(f, i), Ps[i], INTERIOR * norms[i], f"{CHANNELS[i][0]}->{CHANNELS[i][1]}")
            for i in range(3)]
    dec = decay_check(A, S, P_d, r, alpha)
    chk = {"level": INTERIOR * max(norms), "brl": [c.as_dict() for c in brls], "decay_1_s": alpha,
           "r_rad_s": dec.r, "lambda_min_P": dec.lambda_min_P, "lambda_max_plus": dec.lambda_max_plus,
           "lambda_max_minus": dec.lambda_max_minus, "tol_L": dec.tol_L, "ok": dec.ok and all(c.ok for c in brls)}
    return (norms, Ps, P_d, chk) if chk["ok"] else None


__all__ = ["BrlCheck", "brl_check", "certified_decay", "synthesise_noise_gains"]
