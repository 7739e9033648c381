"""Induced norms of a stable continuous-time channel (A, B, C, D), thesis App. A.

* H-inf (L2-induced gain), eq. (A.23)-(A.35): two independent methods,
  the Hamiltonian level-set iteration (Boyd-Balakrishnan / Bruinsma-Steinbuch:
  gamma > ||G||_inf iff the Hamiltonian H(gamma) has no eigenvalue on the
  imaginary axis) and the bounded-real lemma LMI (KYP), each certified;
* H2 from the controllability Gramian W: ||G||_2 = sqrt(trace(C W C^T));
* energy-to-peak (L2 -> L-inf, Wilson 1989): sqrt(lambda_max(C W C^T)).
  For a single-output channel it equals the H2 norm.

The state is balanced first (:func:`scipy.linalg.matrix_balance`); norms are
invariant under that similarity.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from dpdesign.core.errors import InputError, NotCertifiedError
from dpdesign.core.solvers import DEFAULT_SOLVERS, solve


@dataclass(frozen=True)
class HinfResult:
    """||G||_inf with the bracket of the level-set iteration and the peak frequency."""

    value: float
    lower: float
    upper: float
    peak_frequency_rad_s: float
    iterations: int
    method: str


@dataclass(frozen=True)
class LmiHinfResult:
    """Bounded-real-lemma bound with its float64 certificate check."""

    value: float
    certified_bound: float
    lambda_max_brl: float
    solver: str
    status: str


def _check_stable(A: np.ndarray) -> None:
    if A.size and np.max(np.linalg.eigvals(A).real) >= 0:
        raise InputError(None, None, "a stable (Hurwitz) closed loop for a norm computation",
                         f"a pole with real part {np.max(np.linalg.eigvals(A).real):.4g}")


def _balance(A: np.ndarray, B: np.ndarray, C: np.ndarray, mode: str = "io"):
    """Diagonal power-of-two similarity balancing A together with the input-to-output path.

    The input and the output are folded into one extra node of the balanced graph,
    [[|A|, |B| 1], [1^T |C|, 0]], so that channels whose B and C differ by many orders of
    magnitude (w -> tau of a full-scale vessel: B ~ M^-1 ~ 1e-7, C ~ K ~ 1e9) end up with
    comparable entries.  Norms are invariant under the similarity.
    """
    n = A.shape[0]
    if mode == "state":  # balance A alone
        _, (sc, _p) = sla.matrix_balance(A, permute=False, separate=True)
        d = 2.0 ** np.round(np.log2(1.0 / sc))
        return (d[:, None] * A) / d[None, :], d[:, None] * B, C / d[None, :]
    Z = np.zeros((n + 1, n + 1))
    Z[:n, :n] = np.abs(A)
    Z[:n, n] = np.abs(B).sum(axis=1)
    Z[n, :n] = np.abs(C).sum(axis=0)
    _, (sc, _p) = sla.matrix_balance(Z, permute=False, separate=True)
    d = 2.0 ** np.round(np.log2(sc[n] / sc[:n]))
    return (d[:, None] * A) / d[None, :], d[:, None] * B, C / d[None, :]


def prune_structural(A: np.ndarray, B: np.ndarray, C: np.ndarray):
    """Remove states that are structurally unreachable from B or unobservable from C.

    Reachability is taken on the sparsity graph of A (exact zeros), so the
    transfer function is unchanged exactly; the decoupled sway and yaw states of
    a surge channel, for instance, disappear.
    """
    n = A.shape[0]
    nz = A != 0
    reach = np.any(B != 0, axis=1)
    while True:
        new = reach | np.any(nz[:, reach], axis=1)
        if np.array_equal(new, reach):
            break
        reach = new
    obs = np.any(C != 0, axis=0)
    while True:
        new = obs | np.any(nz[obs, :], axis=0)
        if np.array_equal(new, obs):
            break
        obs = new
    keep = np.flatnonzero(reach & obs)
    if keep.size == n:
        return A, B, C
    return A[np.ix_(keep, keep)], B[keep, :], C[:, keep]


def freqresp(A, B, C, D, w: float) -> np.ndarray:
    n = A.shape[0]
    return C @ np.linalg.solve(1j * w * np.eye(n) - A, B) + D


def sigma_max(A, B, C, D, w: float) -> float:
    return float(np.linalg.svd(freqresp(A, B, C, D, w), compute_uv=False)[0])


def _hamiltonian(A, B, C, D, gamma):
    """Hamiltonian of the level set gamma (general D, R = gamma^2 I - D^T D > 0)."""
    m = B.shape[1]
    R = gamma**2 * np.eye(m) - D.T @ D
    Ri = np.linalg.inv(R)
    S = gamma**2 * np.eye(C.shape[0]) - D @ D.T
    Si = np.linalg.inv(S)
    H11 = A + B @ Ri @ D.T @ C
    H12 = gamma * B @ Ri @ B.T
    H21 = -gamma * C.T @ Si @ C
    return np.block([[H11, H12], [H21, -H11.T]])


def hinf_hamiltonian(A, B, C, D=None, rtol: float = 1e-9, max_iter: int = 200) -> HinfResult:
    """||G||_inf by the Hamiltonian level-set iteration (quadratically convergent)."""
    A, B, C = (np.asarray(x, dtype=float) for x in (A, B, C))
    D = np.zeros((C.shape[0], B.shape[1])) if D is None else np.asarray(D, dtype=float)
    _check_stable(A)
    A, B, C = _balance(A, B, C)
    poles = np.linalg.eigvals(A)
    cands = [0.0] + [abs(p) for p in poles] + [abs(p.imag) for p in poles]
    sig_d = float(np.linalg.svd(D, compute_uv=False)[0]) if D.size else 0.0
    vals = [(sigma_max(A, B, C, D, w), w) for w in cands]
    lb, w_peak = max(vals)
    lb = max(lb, sig_d)
    if lb == 0.0:
        return HinfResult(0.0, 0.0, 0.0, 0.0, 0, "hamiltonian")
    scale = max(np.max(np.abs(poles)), 1e-300)
    for it in range(1, max_iter + 1):
        gamma = (1 + 2 * rtol) * lb
        ev = np.linalg.eigvals(_hamiltonian(A, B, C, D, gamma))
        tol_im = 1e-7 * np.maximum(1e-6 * scale, np.abs(ev))
        imag = np.sort(np.abs(ev[np.abs(ev.real) <= tol_im].imag))
        imag = imag[imag > 0] if imag.size > 1 else imag
        if imag.size == 0:
            return HinfResult(lb, lb, gamma, w_peak, it, "hamiltonian")
        pts = np.unique(np.concatenate([imag, [0.0]]))
        mids = 0.5 * (pts[:-1] + pts[1:]) if pts.size > 1 else pts
        mids = np.concatenate([mids, imag])
        best = max((sigma_max(A, B, C, D, w), w) for w in mids)
        if best[0] <= lb * (1 + rtol):
            return HinfResult(lb, lb, gamma, w_peak, it, "hamiltonian")
        lb, w_peak = best
    raise NotCertifiedError(f"H-inf level-set iteration did not converge in {max_iter} iterations")


def hinf_sweep(A, B, C, D=None, n: int = 4000, w_min: float | None = None,
               w_max: float | None = None) -> tuple[float, float]:
    """Dense log-spaced frequency sweep refined by a bounded scalar search (lower bound)."""
    from scipy.optimize import minimize_scalar

    A, B, C = (np.asarray(x, dtype=float) for x in (A, B, C))
    D = np.zeros((C.shape[0], B.shape[1])) if D is None else np.asarray(D, dtype=float)
    poles = np.abs(np.linalg.eigvals(A))
    lo = w_min if w_min is not None else 1e-3 * max(np.min(poles), 1e-12)
    hi = w_max if w_max is not None else 1e3 * np.max(poles)
    ws = np.logspace(np.log10(lo), np.log10(hi), n)
    vals = np.array([sigma_max(A, B, C, D, w) for w in ws])
    k = int(np.argmax(vals))
    a, b = np.log10(ws[max(k - 1, 0)]), np.log10(ws[min(k + 1, n - 1)])
    res = minimize_scalar(lambda lw: -sigma_max(A, B, C, D, 10**lw), bounds=(a, b), method="bounded",
                          options={"xatol": 1e-12})
    best = max(vals[k], -res.fun, sigma_max(A, B, C, D, 0.0))
    return float(best), float(10**res.x)


def _hinf_lmi_once(A, B, C, D, solvers, last):
    """One balanced attempt of :func:`hinf_lmi`; returns (result or None, last outcome)."""
    import cvxpy as cp

    # normalise the channel gain so that the optimum is O(1) for the solver
    g0 = max(hinf_sweep(A, B, C, D, n=200)[0], 1e-300)
    Bs, Ds = B / g0, D / g0
    n, m = A.shape[0], B.shape[1]
    P = cp.Variable((n, n), symmetric=True)
    t = cp.Variable()
    M = cp.bmat([[A.T @ P + P @ A + C.T @ C, P @ Bs + C.T @ Ds],
                 [Bs.T @ P + Ds.T @ C, Ds.T @ Ds - t * np.eye(m)]])
    prob = cp.Problem(cp.Minimize(t), [0.5 * (M + M.T) << 0, P >> 0])
    for solver in solvers:
        out = solve(prob, solver)
        last = out
        if t.value is None or P.value is None or not (t.value > 0):
            continue
        Pv = 0.5 * (P.value + P.value.T)
        tv = float(t.value)
        # the optimal P makes the top-left block singular in some direction; push it
        # strictly inside with the Lyapunov solution P_L (A^T P_L + P_L A = -I)
        P_L = sla.solve_continuous_lyapunov(A.T, -np.eye(n))
        P_L = 0.5 * (P_L + P_L.T)
        normP = np.linalg.norm(Pv, 2)
        for eps in (0.0, 1e-10, 1e-8, 1e-6, 1e-5, 1e-4):
            Pc = Pv + eps * normP / np.linalg.norm(P_L, 2) * P_L
            for delta in (1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3):
                tc = tv * (1 + delta)
                Mv = np.block([[A.T @ Pc + Pc @ A + C.T @ C, Pc @ Bs + C.T @ Ds],
                               [Bs.T @ Pc + Ds.T @ C, Ds.T @ Ds - tc * np.eye(m)]])
                lam = float(np.linalg.eigvalsh(0.5 * (Mv + Mv.T))[-1])
                tol = 1e3 * np.finfo(float).eps * np.linalg.norm(Mv, 2)
                if lam < -tol and np.linalg.eigvalsh(Pc)[0] > 0:
                    return LmiHinfResult(float(np.sqrt(tv)) * g0, float(np.sqrt(tc)) * g0, lam, solver,
                                         out.status), out
    return None, last


def hinf_lmi(A, B, C, D=None, solvers: tuple[str, ...] = DEFAULT_SOLVERS) -> LmiHinfResult:
    """Bounded-real lemma (KYP, eq. (A.33)-(A.35)) in its gamma^2 form:

        min t  s.t.  [[A^T P + P A + C^T C, P B + C^T D], [B^T P + D^T C, D^T D - t I]] <= 0,
                     P >= 0,                                   ||G||_inf = sqrt(t*)

    after structural pruning, balancing and normalising the channel gain; then a
    float64 check of the matrix at (P, t (1 + delta)) for the smallest delta that passes.
    """
    A, B, C = (np.asarray(x, dtype=float) for x in (A, B, C))
    D = np.zeros((C.shape[0], B.shape[1])) if D is None else np.asarray(D, dtype=float)
    _check_stable(A)
    A0, B0, C0 = prune_structural(A, B, C)
    last = None
    balanced = {mode: _balance(A0, B0, C0, mode) for mode in ("io", "state")}
    for solver in solvers:  # rescale and retry with each solver before falling back to the next
        for mode in ("io", "state"):
            res, last = _hinf_lmi_once(*balanced[mode], D, (solver,), last)
            if res is not None:
                return res
    raise NotCertifiedError(
        f"bounded-real LMI: no solver returned a certificate that re-verifies in float64 "
        f"(last status: {last.status if last else 'none'})")


def controllability_gramian(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """W with A W + W A^T + B B^T = 0."""
    W = sla.solve_continuous_lyapunov(A, -B @ B.T)
    return 0.5 * (W + W.T)


def output_gramian(A, B, C, D=None) -> np.ndarray | None:
    """C W C^T for a stable strictly proper channel (None if D != 0: both norms infinite)."""
    A, B, C = (np.asarray(x, dtype=float) for x in (A, B, C))
    _check_stable(A)
    if D is not None and np.any(np.asarray(D) != 0):
        return None
    A, B, C = _balance(A, B, C)
    W = controllability_gramian(A, B)
    Y = C @ W @ C.T
    return 0.5 * (Y + Y.T)


def h2(A, B, C, D=None) -> float:
    """||G||_2 = sqrt(trace(C W C^T)); infinite if D != 0."""
    Y = output_gramian(A, B, C, D)
    return float("inf") if Y is None else float(np.sqrt(max(np.trace(Y), 0.0)))


def energy_to_peak(A, B, C, D=None) -> float:
    """L2 -> L-inf induced norm sqrt(lambda_max(C W C^T)) (Wilson 1989); infinite if D != 0."""
    Y = output_gramian(A, B, C, D)
    return float("inf") if Y is None else float(np.sqrt(max(np.linalg.eigvalsh(Y)[-1], 0.0)))


@dataclass(frozen=True)
class ChannelNorms:
    """All norms of one channel, with the agreement of the two H-inf methods."""

    label: str
    hinf: float
    hinf_lmi: float
    hinf_rel_diff: float
    hinf_peak_rad_s: float
    h2: float
    energy_to_peak: float

    def as_dict(self) -> dict:
        return {"hinf": self.hinf, "hinf_lmi": self.hinf_lmi, "hinf_rel_diff": self.hinf_rel_diff,
                "hinf_peak_frequency_rad_s": self.hinf_peak_rad_s, "h2": self.h2,
                "energy_to_peak": self.energy_to_peak}


#: agreement required between the Hamiltonian and the LMI H-inf values
HINF_AGREEMENT_RTOL = 1e-4


def channel_norms(label: str, A, B, C, D=None, lmi: bool = True) -> ChannelNorms:
    """H-inf (two methods, checked to agree), H2 and energy-to-peak of one channel."""
    hh = hinf_hamiltonian(A, B, C, D)
    if lmi:
        hl = hinf_lmi(A, B, C, D)
        lmi_val = hl.value
        rel = abs(lmi_val - hh.value) / max(hh.value, 1e-300)
        if rel > HINF_AGREEMENT_RTOL:
            raise NotCertifiedError(
                f"channel {label}: H-inf by Hamiltonian {hh.value:.8g} and by the bounded-real LMI "
                f"{lmi_val:.8g} differ by {rel:.2e} (> {HINF_AGREEMENT_RTOL:g} relative)")
    else:
        lmi_val, rel = float("nan"), float("nan")
    return ChannelNorms(label, hh.value, lmi_val, rel, hh.peak_frequency_rad_s,
                        h2(A, B, C, D), energy_to_peak(A, B, C, D))
