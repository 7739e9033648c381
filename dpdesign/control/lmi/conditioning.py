"""Conditioning of the synthesis LMIs: exact power-of-two scalings of state, input and
performance outputs, for plants whose matrices span many orders of magnitude (a full-scale
vessel: M ~ 1e7 kg, yaw inertia ~ 4e9 kg m^2, so B_u ~ M^-1 ~ 1e-7 beside gains ~ 1e9).

With x~ = T x (T diagonal), u = S_u u~ and z~ = z / g (scalar g per norm),

    A~ = T A T^-1,  B~_u = T B_u S_u,  B~_w = T B_w,  C~_z = C_z T^-1 / g_inf,
    D~_zu = D_zu S_u / g_inf,  D~_zw = D_zw / g_inf,  C~_2 = C_2 T^-1 / g_2,  D~_2u = D_2u S_u / g_2,

and a solution of the scaled LMIs maps back as K = S_u K~ T, X = T^-1 X~ T^-1,
Y = S_u Y~ T^-1, ||T_zw||_inf = g_inf ||T~||_inf, ||T_zw||_2 = g_2 ||T~||_2.  Poles are
unchanged.  T commutes with S_T (equal entries on every pair of states S_T couples,
:func:`dpdesign.certify.scaling.merge_groups`), so T (A + r S_T) T^-1 = A~ + r S_T and the
prescribed-r_max LMI (5.41) keeps its form.  Every factor is a power of two, so the
congruence between scaled and original LMIs is exact in floating point.

The state scaling makes the expected X~ roughly unit-diagonal: an initial LQR gain
K_0 from the performance weights (scipy's Riccati solver) gives the closed loop
A - B_u K_0, whose controllability Gramian X_0 (of B_w, regularised) predicts X; then
T = diag(X_0)^(-1/2).  g_inf and g_2 are the norms of that initial closed loop, so the
scaled optimum is of order one.  With M ~ 1e7 kg and I_z ~ 4e9 kg m^2 (supply vessel)
the input scaling S_u ~ diag(M) does most of the work.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from dpdesign.certify.norms import h2, hinf_hamiltonian
from dpdesign.certify.scaling import commuting_balance, merge_groups, similarity
from dpdesign.control.lmi.plant import LtiPlant


def _pow2(x: np.ndarray | float) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    x = np.where(np.isfinite(x) & (x > 0), x, 1.0)
    return 2.0 ** np.round(np.log2(x))


@dataclass(frozen=True)
class Scaling:
    """Diagonal scalings (powers of two) and the scaled plant they produce."""

    T: np.ndarray       # state scaling diagonal, x~ = T x
    S_u: np.ndarray     # input scaling diagonal, u = S_u u~
    g_inf: float        # H-inf output scaling, z~ = z / g_inf
    g_2: float          # H2 output scaling
    K0: np.ndarray | None
    method: str

    def scale_plant(self, p: LtiPlant) -> LtiPlant:
        T, Su = self.T, self.S_u
        Ti = 1.0 / T
        A = (T[:, None] * p.A) * Ti[None, :]
        Bu = (T[:, None] * p.B_u) * Su[None, :]
        Bw = T[:, None] * p.B_w
        Cz = p.C_z * Ti[None, :] / self.g_inf
        Dzu = p.D_zu * Su[None, :] / self.g_inf
        Dzw = p.D_zw / self.g_inf
        C2 = p.h2_C * Ti[None, :] / self.g_2
        D2u = p.h2_D * Su[None, :] / self.g_2
        return LtiPlant(A=A, B_w=Bw, B_u=Bu, C_z=Cz, D_zu=Dzu, D_zw=Dzw, C_2=C2, D_2u=D2u, S_T=p.S_T,
                        state_names=p.state_names, input_names=p.input_names,
                        disturbance_names=p.disturbance_names, output_names=p.output_names,
                        h2_output_names=p.h2_output_names)

    def unscale_gain(self, K_s: np.ndarray) -> np.ndarray:
        """K = S_u K~ T."""
        return (self.S_u[:, None] * K_s) * self.T[None, :]

    def unscale_X(self, X_s: np.ndarray) -> np.ndarray:
        Ti = 1.0 / self.T
        return (Ti[:, None] * X_s) * Ti[None, :]

    def as_dict(self) -> dict:
        return {"method": self.method, "state_T_log2": np.log2(self.T).astype(int).tolist(),
                "input_S_u_log2": np.log2(self.S_u).astype(int).tolist(),
                "g_inf": self.g_inf, "g_2": self.g_2}


def identity_scaling(p: LtiPlant) -> Scaling:
    return Scaling(np.ones(p.n), np.ones(p.m), 1.0, 1.0, None, "none")


def initial_gain(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray) -> np.ndarray | None:
    """A stabilising LQR gain for the weights Q = C^T C, R = D^T D, S = C^T D (regularised),
    or None if the Riccati solver fails."""
    n, m = B.shape
    Q = C.T @ C
    R = D.T @ D
    S = C.T @ D
    qn = max(np.trace(Q) / n, 1e-12)
    rn = np.trace(R) / m
    if rn <= 1e-12 * qn:
        rn = qn
    Q = Q + 1e-6 * qn * np.eye(n)
    R = R + 1e-6 * rn * np.eye(m)
    try:
        P = sla.solve_continuous_are(A, B, Q, R, s=S)
        K = np.linalg.solve(R, B.T @ P + S.T)
    except (np.linalg.LinAlgError, ValueError):
        return None
    if not np.all(np.isfinite(K)) or np.max(np.linalg.eigvals(A - B @ K).real) >= 0:
        return None
    return K


def _input_scaling(p: LtiPlant) -> np.ndarray:
    """Per input, 1 / sqrt(||B_u e_j|| ||[D_zu; D_2u] e_j||) (either factor alone if the other is zero)."""
    b = np.linalg.norm(p.B_u, axis=0)
    dz = np.linalg.norm(np.vstack([p.D_zu, p.h2_D]), axis=0)
    s = np.ones(p.m)
    both = (b > 0) & (dz > 0)
    s[both] = 1.0 / np.sqrt(b[both] * dz[both])
    s[(b > 0) & ~both] = 1.0 / b[(b > 0) & ~both]
    s[(b == 0) & (dz > 0)] = 1.0 / dz[(b == 0) & (dz > 0)]
    return _pow2(s)


def _state_scaling(p: LtiPlant) -> tuple[np.ndarray, np.ndarray | None]:
    """T for the plant ``p`` from its initial LQR closed loop (balance, then Gramian)."""
    C = np.vstack([p.C_z, p.h2_C])
    D = np.vstack([p.D_zu, p.h2_D])
    K0 = initial_gain(p.A, p.B_u, C, D)
    if K0 is None:
        return commuting_balance(p.A, p.S_T), None
    Acl = p.A - p.B_u @ K0
    # stage 1: balance the initial closed loop (commuting with S_T); stage 2: in those
    # coordinates, equalise the diagonal of its (regularised) controllability Gramian
    d1 = commuting_balance(Acl, p.S_T)
    A1 = similarity(Acl, d1)
    E1 = d1[:, None] * p.B_w
    W = E1 @ E1.T
    wn = max(np.trace(W) / p.n, 1e-300)
    try:
        X1 = sla.solve_continuous_lyapunov(A1, -(W + 1e-4 * wn * np.eye(p.n)))
        d2 = 1.0 / np.sqrt(np.abs(np.diag(X1)))
    except (np.linalg.LinAlgError, ValueError):
        d2 = np.ones(p.n)
    return merge_groups(d1 * d2, p.S_T), K0


def choose_scaling(p: LtiPlant, scale: bool = True, passes: int = 3) -> Scaling:
    """Scaling for ``p`` as described in the module docstring (identity if ``scale`` is False).

    Input and state scalings are refined over ``passes`` passes, each computed on the plant
    scaled by the previous ones (the input scaling balances B_u against D_zu in the
    current state coordinates); the output scalings come last."""
    if not scale:
        return identity_scaling(p)
    T, S_u = np.ones(p.n), np.ones(p.m)
    K0 = None
    for _ in range(passes):
        S_u = S_u * _input_scaling(Scaling(T, S_u, 1.0, 1.0, None, "").scale_plant(p))
        ps = Scaling(T, S_u, 1.0, 1.0, None, "").scale_plant(p)
        dT, K0 = _state_scaling(ps)
        T = T * dT
    if K0 is None:
        return Scaling(T, S_u, 1.0, 1.0, None, "balance (initial LQR gain unavailable)")
    ps = Scaling(T, S_u, 1.0, 1.0, None, "").scale_plant(p)
    K0 = initial_gain(ps.A, ps.B_u, np.vstack([ps.C_z, ps.h2_C]), np.vstack([ps.D_zu, ps.h2_D]))
    g_inf = g_2 = 1.0
    if K0 is not None:
        K0u = (S_u[:, None] * K0) * T[None, :]  # the gain in original units
        try:
            if p.C_z.shape[0] and p.B_w.shape[1]:
                g_inf = float(hinf_hamiltonian(p.A - p.B_u @ K0u, p.B_w, p.C_z - p.D_zu @ K0u, p.D_zw).value)
            if p.h2_C.shape[0] and p.B_w.shape[1]:
                g_2 = float(h2(p.A - p.B_u @ K0u, p.B_w, p.h2_C - p.h2_D @ K0u))
        except Exception:  # noqa: BLE001 - the output scaling is only a heuristic
            pass
    return Scaling(T, S_u, float(_pow2(g_inf)), float(_pow2(g_2)), K0,
                   f"balanced initial LQR closed loop + Gramian ({passes} passes)")
