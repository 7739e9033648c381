"""Independent references for the LMI synthesis tests: state-feedback optima from Riccati
equations (scipy.linalg.solve_continuous_are), and the test plants.

* H-inf: gamma > gamma* iff the game Riccati equation
  A^T P + P A + C^T C - (P [B, E] + [C^T D, 0]) blkdiag(D^T D, -gamma^2 I)^-1 (.)^T = 0
  has a stabilising solution P >= 0 (D^T D > 0, D_zw = 0); bisection on gamma.
* H2: the LQR Riccati equation with Q = C^T C, R = D^T D, S = C^T D gives
  min ||T_zw||_2 = sqrt(trace(E^T P E)).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from dpdesign.control.lmi.plant import LtiPlant, dp_plant
from dpdesign.modelling.kinematics import S_T


def _game_ok(A, B, E, C, D, g) -> bool:
    n, p = A.shape[0], E.shape[1]
    R = sla.block_diag(D.T @ D, -g**2 * np.eye(p))
    S = np.hstack([C.T @ D, np.zeros((n, p))])
    try:
        P = sla.solve_continuous_are(A, np.hstack([B, E]), C.T @ C, R, s=S)
    except (np.linalg.LinAlgError, ValueError):
        return False
    if not np.all(np.isfinite(P)):
        return False
    P = 0.5 * (P + P.T)
    BE = np.hstack([B, E])
    res = A.T @ P + P @ A + C.T @ C - (P @ BE + S) @ np.linalg.solve(R, BE.T @ P + S.T)
    scale = np.linalg.norm(A.T @ P, 2) + np.linalg.norm(C.T @ C, 2) + np.linalg.norm(P @ BE, 2) ** 2 / g**2
    if np.linalg.norm(res, 2) > 1e-7 * scale:  # an inaccurate solution proves nothing
        return False
    if np.linalg.eigvalsh(P)[0] < -1e-9 * np.linalg.norm(P, 2):
        return False
    # the solution must be the stabilising one: A - B K + gamma^-2 E E^T P Hurwitz
    K = np.linalg.solve(D.T @ D, B.T @ P + D.T @ C)
    A_game = A - B @ K + E @ E.T @ P / g**2
    return bool(np.max(np.linalg.eigvals(A_game).real) < 0)


def hinf_riccati_optimum(A, B, E, C, D, rtol: float = 1e-8) -> float:
    lo, hi = 0.0, 1.0
    while not _game_ok(A, B, E, C, D, hi):
        lo, hi = hi, 2 * hi
    while hi - lo > rtol * hi:
        mid = 0.5 * (lo + hi)
        if _game_ok(A, B, E, C, D, mid):
            hi = mid
        else:
            lo = mid
    return hi


def h2_riccati_optimum(A, B, E, C, D) -> float:
    P = sla.solve_continuous_are(A, B, C.T @ C, D.T @ D, s=C.T @ D)
    return float(np.sqrt(np.trace(E.T @ P @ E)))


def _plant(A, B, E, C, D) -> LtiPlant:
    return LtiPlant(A=A, B_w=E, B_u=B, C_z=C, D_zu=D, D_zw=np.zeros((C.shape[0], E.shape[1])))


def generic_plants() -> dict[str, LtiPlant]:
    """Plants with known state-feedback optima; every one has C_z^T D_zu != 0."""
    rng = np.random.default_rng(20030101)
    out = {}
    # 1. random, 4 states, 2 inputs, cross-weighted
    A = rng.standard_normal((4, 4))
    B = rng.standard_normal((4, 2))
    E = rng.standard_normal((4, 2))
    C = np.vstack([rng.standard_normal((2, 4)), 0.5 * rng.standard_normal((2, 4))])
    D = np.vstack([0.3 * rng.standard_normal((2, 2)), np.eye(2)])
    out["random4"] = _plant(A, B, E, C, D)
    # 2. the same plant in badly scaled units: x' = T x (T from 1e-3 to 1e3), u' = u / 1e4
    T = np.diag(np.logspace(-3, 3, 4))
    Ti = np.linalg.inv(T)
    Su = np.diag([1e4, 1e-2])
    out["random4-illscaled"] = _plant(T @ A @ Ti, T @ B @ Su, T @ E, C @ Ti, D @ Su)
    # 3. open-loop unstable, 6 states, single input
    A = rng.standard_normal((6, 6)) + 0.5 * np.eye(6)
    B = rng.standard_normal((6, 1))
    E = rng.standard_normal((6, 3))
    C = np.vstack([rng.standard_normal((3, 6)), rng.standard_normal((1, 6))])
    D = np.vstack([np.zeros((3, 1)), [[2.0]]])
    out["unstable6"] = _plant(A, B, E, C, D)
    # 4. lightly damped two-mass spring (x1, x2, v1, v2), force on mass 1, disturbance on mass 2
    k, c, m1, m2 = 100.0, 0.05, 1.0, 0.1
    A = np.array([[0, 0, 1, 0], [0, 0, 0, 1], [-k / m1, k / m1, -c / m1, c / m1],
                  [k / m2, -k / m2, c / m2, -c / m2]])
    B = np.array([[0], [0], [1 / m1], [0]])
    E = np.array([[0], [0], [0], [1 / m2]])
    C = np.array([[0, 1.0, 0, 0], [0, 0, 0, 0.1], [0.2, 0, 0, 0]])
    D = np.array([[0.0], [0.0], [0.5]])
    out["two-mass"] = _plant(A, B, E, C, D)
    # 5. the supply vessel's DP plant (9 states, SI units, M ~ 1e7, I_z ~ 4e9), no filter
    M = np.array([[6.7644e6, 0, 0], [0, 1.13412e7, -3.40157e7], [0, -3.40157e7, 4.45238e9]])
    Dv = np.array([[7.7032e4, 0, 0], [0, 2.54549e5, -2.03312e6], [0, -6.72242e5, 3.84811e8]])
    dp = dp_plant(M, Dv, disturbances={"w_surge": 1e5, "w_sway": 1e5, "w_yaw": 1e7},
                  hinf_outputs={"xi_x": 1e-3, "xi_y": 1e-3, "xi_psi": 0.1, "x": 1.0, "y": 1.0, "psi": 100.0,
                                "u": 1.0, "tau_surge": 1e-5, "tau_sway": 1e-5, "tau_yaw": 1e-7})
    p = dp.plant
    # make the cross term explicit: a thrust weight that also sees the velocity
    Cz = p.C_z.copy()
    Cz[-3:, 6:9] = 0.1 * np.eye(3)
    # a current-like disturbance on eta_e' (0.1 m/s, 0.1 m/s, 1e-3 rad/s): a force disturbance
    # collocated with tau would make the H-inf problem singular (infimum at infinite gain)
    E = np.zeros((9, 3))
    E[3:6, :] = np.diag([0.1, 0.1, 1e-3])
    out["supply-vessel-dp"] = LtiPlant(A=p.A, B_w=E, B_u=p.B_u, C_z=Cz, D_zu=p.D_zu,
                                       D_zw=np.zeros((Cz.shape[0], 3)))
    return out


def rotation_plant() -> LtiPlant:
    """Double integrator pairs in x, y, psi with integral states (DP structure, unit mass)."""
    n = 9
    A = np.zeros((n, n))
    A[0:3, 3:6] = np.eye(3)
    A[3:6, 6:9] = np.eye(3)
    A[6:9, 6:9] = -0.1 * np.eye(3)
    B = np.zeros((n, 3))
    B[6:9, :] = np.eye(3)
    E = np.zeros((n, 3))
    E[3:6, :] = 0.3 * np.eye(3)
    C = np.vstack([np.diag(np.r_[0.1 * np.ones(3), np.ones(3), 0.3 * np.ones(3)]), np.zeros((3, n))])
    D = np.vstack([np.zeros((9, 3)), 0.5 * np.eye(3)])
    return LtiPlant(A, E, B, C, D, np.zeros((12, 3)), S_T=S_T(n, 2))
