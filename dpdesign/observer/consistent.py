"""The observer with consistent wave model of thesis 4.3, (4.7)-(4.60), and its
structured-P certificate (Lemma 4.1, Theorem 4.1).

Model (4.21)-(4.23), state x = [x_w (3 n_w), eta, b, nu] at psi = 0:

    x_w' = A_w x_w,  eta' = nu,  b' = -T_b^-1 b,  nu' = M^-1 (-G eta + b - D nu + tau)

with one wave model (4.9) producing position, velocity and acceleration,
p_w = C_p x_w, v_w = C_v x_w, a_w = C_a x_w (4.12)-(4.15).  Measurements at
psi = 0 (4.25)-(4.30): y1 = eta + C_p x_w, y2 = Upsilon2 (nu + C_v x_w),
y3 = Upsilon3 (nu' + (C_a - r S C_v) x_w).  Gains (4.34) at psi = 0::

    K = [[K11, K12 Upsilon2^T, 0], [K21, K22 Upsilon2^T, 0], [K31, K32 Upsilon2^T, 0],
         [K41, K42 Upsilon2^T, K43 Upsilon3^T]]

and the error dynamics A_o(r) = A - K C_y(r) = A_0 + r A_1 (4.37)-(4.43), A_1
nonzero only through the Coriolis-like term of y3 (A_1,21 = K43 Pi3 S C_v).

Gains (a documented rule; the thesis gives none for this observer): K11, K21
from the notch pole placement of 4.4.3 on the position channels (the 4.3 wave
model (4.9) is the cascade (4.103)), K31, K41 by the critical-lf free-gain rule
of :mod:`dpdesign.observer.tuning`, K12 = K22 = K32 = 0, K42 = diag(w_c) on the
measured velocities, K43 = diag(K_f weights) on the measured accelerations.

Theorem 4.1 with Lemma 4.1: with H = blkdiag(R, ..., R) on the Earth-fixed
states, H^T dH/dt = r S_blk, so (4.55)-(4.56) read P11 S_blk = S_blk P11 and
S_blk P12 = 0.  P is parametrised on exactly that subspace: every 3x3 block of
P11 is [[a, -b, 0], [b, a, 0], [0, 0, c]] and the x- and y-rows of every 3-row
block of P12 vanish, so the decoded P meets both equalities up to round-off
(checked in float64 to 1e-9).  The LMIs (4.57)-(4.58) are imposed at the minimum
and maximum yaw rate (one LMI at r = 0 when A_1 = 0, Remark 4.1: UGES; with
acceleration feedback USGES for the yaw-rate interval).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

from dpdesign.certify.scaling import commuting_balance, similarity
from dpdesign.core.errors import InfeasibleError, NumericalError
from dpdesign.core.solvers import DEFAULT_SOLVERS, Certification, solve, solver_version
from dpdesign.modelling.kinematics import S as S_SKEW
from dpdesign.observer.assumptions import AssumptionError, require_commuting, require_pi_commutes
from dpdesign.observer.model import SensorConfig
from dpdesign.observer.tuning import NotchSpec, harmonised_free_gains, notch_channel
from dpdesign.observer.wave import WaveModel


@dataclass(frozen=True)
class ConsistentGains:
    """Gain blocks of (4.34) (constant parts, psi = 0)."""

    K11: np.ndarray
    K12: np.ndarray
    K21: np.ndarray
    K22: np.ndarray
    K31: np.ndarray
    K32: np.ndarray
    K41: np.ndarray
    K42: np.ndarray
    K43: np.ndarray

    def as_dict(self) -> dict:
        return {k: np.asarray(getattr(self, k)).tolist() for k in self.__dataclass_fields__}


@dataclass(frozen=True)
class ConsistentObserver:
    """Model, gains and error dynamics A_o(r) = A_0 + r A_1 of the 4.3 observer."""

    M: np.ndarray
    D: np.ndarray
    G: np.ndarray
    Tb_inv: np.ndarray
    sensors: SensorConfig
    wave: WaveModel
    gains: ConsistentGains

    @property
    def n_w(self) -> int:
        return self.wave.order

    @property
    def n(self) -> int:
        return 3 * self.n_w + 9

    @property
    def n_earth(self) -> int:
        return 3 * self.n_w + 6

    def model(self, r: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """A of (4.22) and C_y(0, r) of (4.29)."""
        n, nw3 = self.n, 3 * self.n_w
        e, b, v = slice(nw3, nw3 + 3), slice(nw3 + 3, nw3 + 6), slice(nw3 + 6, nw3 + 9)
        Minv = np.linalg.inv(self.M)
        Aw, Cp = self.wave.matrices()
        Cv, Ca = self.wave.velocity_output(), self.wave.acceleration_output()
        A = np.zeros((n, n))
        A[:nw3, :nw3] = Aw
        A[e, v] = np.eye(3)
        A[b, b] = -np.diag(self.Tb_inv)
        A[v, e], A[v, b], A[v, v] = -Minv @ self.G, Minv, -Minv @ self.D
        U2, U3 = self.sensors.Upsilon2, self.sensors.Upsilon3
        n2, n3 = self.sensors.n_y2, self.sensors.n_y3
        C = np.zeros((3 + n2 + n3, n))
        C[0:3, :nw3], C[0:3, e] = Cp, np.eye(3)
        C[3:3 + n2, :nw3], C[3:3 + n2, v] = U2 @ Cv, U2
        r3 = slice(3 + n2, 3 + n2 + n3)
        C[r3, :nw3] = U3 @ (Ca - r * S_SKEW @ Cv)
        C[r3, e], C[r3, b], C[r3, v] = -U3 @ Minv @ self.G, U3 @ Minv, -U3 @ Minv @ self.D
        return A, C

    def K(self) -> np.ndarray:
        """K(0) of (4.34)."""
        g, U2, U3 = self.gains, self.sensors.Upsilon2, self.sensors.Upsilon3
        n2, n3 = self.sensors.n_y2, self.sensors.n_y3
        K = np.zeros((self.n, 3 + n2 + n3))
        rows = [slice(0, 3 * self.n_w), slice(3 * self.n_w, 3 * self.n_w + 3),
                slice(3 * self.n_w + 3, 3 * self.n_w + 6), slice(3 * self.n_w + 6, 3 * self.n_w + 9)]
        for rsl, K1, K2 in zip(rows, (g.K11, g.K21, g.K31, g.K41), (g.K12, g.K22, g.K32, g.K42)):
            K[rsl, 0:3] = K1
            K[rsl, 3:3 + n2] = K2 @ U2.T
        K[rows[3], 3 + n2:] = g.K43 @ U3.T
        return K

    def error_dynamics(self) -> tuple[np.ndarray, np.ndarray]:
        """(A_0, A_1) of (4.37)-(4.43): A_o(r) = A - K C_y(r) = A_0 + r A_1."""
        A, C0 = self.model(0.0)
        _, C1 = self.model(1.0)
        K = self.K()
        return A - K @ C0, -K @ (C1 - C0)


def check_assumptions(D, Tb_inv, wave: WaveModel, sensors: SensorConfig, gains: ConsistentGains | None = None,
                      file: str | None = None) -> None:
    """A2a, A3a, A4a, A5 of 4.3; raises :class:`AssumptionError` naming the first that fails."""
    if not (D[0, 0] > 0 and D[1, 1] > 0):
        raise AssumptionError("A2a", f"d11 = {D[0, 0]:g}, d22 = {D[1, 1]:g}", file, "vessel")
    if Tb_inv[0] != Tb_inv[1]:
        raise AssumptionError("A3a", f"T_b^-1 differs in North and East ({Tb_inv[0]:g} vs {Tb_inv[1]:g})",
                              file, "bias")
    if wave.omega0_rad_s[0] != wave.omega0_rad_s[1] or wave.zeta[0] != wave.zeta[1]:
        raise AssumptionError("A3a", f"the wave model has w0 = {wave.omega0_rad_s[:2].tolist()}, "
                              f"zeta = {wave.zeta[:2].tolist()} in North and East", file, "wave_models.position")
    require_pi_commutes("A4a", sensors.velocity, "velocity", file, "sensors.velocity")
    require_pi_commutes("A4a", sensors.acceleration, "acceleration", file, "sensors.acceleration")
    if gains is not None:
        require_commuting("A5", {"K11": gains.K11, "K21": gains.K21, "K31": gains.K31,
                                 "K12": gains.K12, "K22": gains.K22, "K32": gains.K32}, file=file, key="gains")


def consistent_observer(M, D, G, Tb_inv, sensors: SensorConfig, wave: WaveModel, position: NotchSpec,
                        velocity_omega_c: np.ndarray | None = None, accel_weight: np.ndarray | None = None,
                        omega_b: np.ndarray | None = None, file: str | None = None) -> ConsistentObserver:
    """Build the 4.3 observer with the gain rule of the module docstring, checking A2a-A5."""
    Tb_inv = np.asarray(Tb_inv, dtype=float)
    check_assumptions(D, Tb_inv, wave, sensors, None, file)
    Minv = np.linalg.inv(M)
    MinvD = Minv @ D
    pos = [notch_channel(wave, i, position.delta[i], position.omega_c_rad_s[i]) for i in range(3)]
    K11 = np.zeros((3 * wave.order, 3))
    for i, dsg in enumerate(pos):
        for k in range(wave.order):
            K11[3 * k + i, i] = dsg.k_w[k]
    K21 = np.diag([d.k_lf for d in pos])
    fg = harmonised_free_gains(np.array([p.omega_c_rad_s for p in pos]), np.diag(MinvD), Tb_inv,
                               1.0 / np.diag(Minv), omega_b)
    K31, K41 = np.diag([f.k_b for f in fg]), np.diag([f.k_v for f in fg])
    Z = np.zeros((3 * wave.order, 3))
    K42 = np.zeros((3, 3))
    for k, i in enumerate(sensors.velocity):
        K42[i, i] = 0.0 if velocity_omega_c is None else float(velocity_omega_c[k])
    K43 = np.zeros((3, 3))
    for k, i in enumerate(sensors.acceleration):
        K43[i, i] = 1.0 if accel_weight is None else float(accel_weight[k])
    gains = ConsistentGains(K11, Z, K21, np.zeros((3, 3)), K31, np.zeros((3, 3)), K41, K42, K43)
    check_assumptions(D, Tb_inv, wave, sensors, gains, file)
    return ConsistentObserver(np.array(M, float), np.array(D, float), np.array(G, float), Tb_inv.copy(),
                              sensors, wave, gains)


# --------------------------------------------------------------------------- structured P
def structured_basis(n_earth: int, n_body: int) -> np.ndarray:
    """Basis (n x n x m) of the symmetric P satisfying (4.55)-(4.56) exactly."""
    nb, n = n_earth // 3, n_earth + n_body
    mats = []

    def add(entries):
        E = np.zeros((n, n))
        for (i, j), val in entries:
            E[i, j] += val
        mats.append(E)

    for I in range(nb):
        for J in range(I, nb):
            xi, yi, pi = 3 * I, 3 * I + 1, 3 * I + 2
            xj, yj, pj = 3 * J, 3 * J + 1, 3 * J + 2
            # a: the I_2 part of block (I, J) (and its transpose)
            ent = [((xi, xj), 1.0), ((yi, yj), 1.0)]
            if I != J:
                ent += [((xj, xi), 1.0), ((yj, yi), 1.0)]
            add(ent)
            # c: the psi-psi entry
            add([((pi, pj), 1.0)] + ([((pj, pi), 1.0)] if I != J else []))
            if I != J:  # b: the S part of block (I, J); block (J, I) = its transpose
                add([((xi, yj), -1.0), ((yi, xj), 1.0), ((yj, xi), -1.0), ((xj, yi), 1.0)])
    for I in range(nb):
        for k in range(n_body):
            add([((3 * I + 2, n_earth + k), 1.0), ((n_earth + k, 3 * I + 2), 1.0)])
    for k in range(n_body):
        for l in range(k, n_body):
            add([((n_earth + k, n_earth + l), 1.0)] + ([((n_earth + l, n_earth + k), 1.0)] if k != l else []))
    return np.stack(mats, axis=-1)


class Stability(StrEnum):
    """What a structured-P certificate proves (Theorem 4.1, Remark 4.1)."""

    UGES = "UGES"      # uniformly globally exponentially stable (no acceleration feedback)
    USGES = "USGES"    # uniformly semi-globally exponentially stable for the yaw-rate range


@dataclass
class StructuredPResult:
    """Outcome of the Theorem 4.1 LMI: status certified or infeasible (never a solver failure)."""

    status: Certification
    classification: str
    yaw_rates_rad_s: tuple[float, ...]
    P: np.ndarray | None
    epsilon: float
    lambda_min_P: float
    lambda_max: tuple[float, ...]
    equality_residual_commute: float
    equality_residual_P12: float
    tol: float
    solver: str
    solver_version: str
    attempts: list[dict] = field(default_factory=list)
    elapsed_s: float = 0.0
    stability: Stability | None = None

    @property
    def ok(self) -> bool:
        return self.status is Certification.CERTIFIED

    def as_dict(self) -> dict:
        return {"status": self.status, "classification": self.classification,
                "yaw_rates_rad_s": list(self.yaw_rates_rad_s), "epsilon": self.epsilon,
                "lambda_min_P": self.lambda_min_P, "lambda_max_lmi": list(self.lambda_max),
                "equality_residual_P11_commutes_S": self.equality_residual_commute,
                "equality_residual_S_P12": self.equality_residual_P12, "tol": self.tol,
                "solver": self.solver, "solver_version": self.solver_version, "attempts": self.attempts}


def check_structured(A0: np.ndarray, A1: np.ndarray, n_earth: int, P: np.ndarray, rates) -> dict:
    """Float64 check of P: eigenvalues of P and of every LMI, and both equalities (4.55)-(4.56)."""
    P = 0.5 * (P + P.T)
    n = P.shape[0]
    Sb = np.kron(np.eye(n_earth // 3), S_SKEW)
    P11, P12 = P[:n_earth, :n_earth], P[:n_earth, n_earth:]
    scale = max(float(np.max(np.abs(P))), 1e-300)
    lam = []
    eps = np.finfo(float).eps
    normP = np.linalg.norm(P, 2)
    tol = 0.0
    for r in rates:
        Ao = A0 + r * A1
        L = P @ Ao + Ao.T @ P
        lam.append(float(np.linalg.eigvalsh(0.5 * (L + L.T))[-1]))
        tol = max(tol, 100 * n * eps * 2 * np.linalg.norm(Ao, 2) * normP)
    return {"lambda_min_P": float(np.linalg.eigvalsh(P)[0]), "lambda_max": tuple(lam),
            "res_commute": float(np.max(np.abs(P11 @ Sb - Sb @ P11))) / scale,
            "res_P12": float(np.max(np.abs(Sb @ P12))) / scale if P12.size else 0.0,
            "tol": float(tol), "tol_P": float(100 * n * eps * normP)}


def structured_p_certificate(obs: ConsistentObserver, r_min: float, r_max: float,
                             solvers: tuple[str, ...] = DEFAULT_SOLVERS) -> StructuredPResult:
    """Theorem 4.1: find a structured P with P A_o(r) + A_o(r)^T P <= -eps I at r_min and r_max.

    Raises :class:`InfeasibleError` if A_0 is not Hurwitz and :class:`NumericalError`
    if every solver fails; returns status 'infeasible' only when a solver reports an
    optimal non-positive margin.
    """
    import cvxpy as cp

    t0 = time.perf_counter()
    if np.any(obs.Tb_inv[:2] <= 0):
        raise InfeasibleError(
            "the structured-P certificate of Theorem 4.1 needs a finite bias time constant in North and East "
            "(T_b^-1 > 0): with S_blk P12 = 0 the derivative of V has no b_x^2, b_y^2 term when the bias is a pure "
            "integrator, so no strict inequality (4.57) can hold (thesis 4.4.2: the 4.3 design requires "
            "T_b^-1 > 0); give the 4.3 check a finite bias time constant")
    A0, A1 = obs.error_dynamics()
    ev = np.linalg.eigvals(A0)
    if np.max(ev.real) >= 0:
        raise InfeasibleError(f"A_0 of the 4.3 observer is not Hurwitz (largest real part {np.max(ev.real):.4g}); "
                              "Theorem 4.1 needs A_o(0) Hurwitz")
    global_ = not np.any(A1)
    rates = (0.0,) if global_ else (float(r_min), float(r_max))
    if not global_ and not r_min <= r_max:
        raise ValueError(f"need r_min <= r_max; got {r_min}, {r_max}")
    n, ne = obs.n, obs.n_earth
    S_full = np.zeros((n, n))
    S_full[:ne, :ne] = np.kron(np.eye(ne // 3), S_SKEW.T)
    d = commuting_balance(A0, S_full)
    basis = structured_basis(ne, n - ne)
    m = basis.shape[-1]
    Phi = basis.reshape(n * n, m)
    v = cp.Variable(m)
    s = cp.Variable()
    cons = [np.trace(basis).reshape(1, m) @ v == n]
    for r in rates:
        As = similarity(A0 + r * A1, d)
        L = np.einsum("ijk,jl->ilk", basis, As)
        L = (L + np.transpose(L, (1, 0, 2))).reshape(n * n, m)
        Le = cp.reshape(L @ v, (n, n), order="F")
        cons.append(0.5 * (Le + Le.T) << -s * np.eye(n))
    prob = cp.Problem(cp.Maximize(s), cons)
    attempts = []
    for sv in solvers:
        out = solve(prob, sv)
        att = {"solver": sv, "status": out.status, "margin": None if s.value is None else float(s.value)}
        if out.error:
            att["error"] = out.error
        attempts.append(att)
        if v.value is None or s.value is None:
            continue
        Ps = (Phi @ v.value).reshape(n, n)
        P = d[:, None] * Ps * d[None, :]
        # re-verified in the balanced coordinates: T = diag(d) has power-of-two entries equal on the
        # states S couples, so T A T^-1 is exact in float64 and P = T Ps T is a congruence, which
        # preserves definiteness (Sylvester) and the structure (T commutes with S); in the raw
        # coordinates of a full-scale vessel (bias states in N beside positions in m) P's condition
        # number near 1e16 would hide a margin the balanced problem shows clearly
        chk = check_structured(similarity(A0, d), similarity(A1, d), ne, 0.5 * (Ps + Ps.T), rates)
        eq_ok = chk["res_commute"] <= 1e-9 and chk["res_P12"] <= 1e-9
        if (chk["lambda_min_P"] > chk["tol_P"] and max(chk["lambda_max"]) < -chk["tol"] and eq_ok):
            cls = ("UGES: globally exponentially stable (no acceleration feedback, Remark 4.1)" if global_ else
                   f"USGES: semi-globally exponentially stable for yaw rates in [{r_min:.4g}, {r_max:.4g}] rad/s "
                   "(acceleration feedback, Theorem 4.1)")
            return StructuredPResult(Certification.CERTIFIED, cls, rates, P, -max(chk["lambda_max"]),
                                     chk["lambda_min_P"], chk["lambda_max"], chk["res_commute"], chk["res_P12"],
                                     chk["tol"], sv, solver_version(sv), attempts, time.perf_counter() - t0,
                                     Stability.UGES if global_ else Stability.USGES)
        if out.solved and float(s.value) <= 0:
            return StructuredPResult(Certification.INFEASIBLE, "not certified: no structured P satisfies (4.57)-(4.58) "
                                     "(solver optimal, margin <= 0)", rates, None, 0.0, float("nan"), (),
                                     float("nan"), float("nan"), 0.0, sv, solver_version(sv), attempts,
                                     time.perf_counter() - t0)
    tried = "; ".join(f"{a['solver']}: {getattr(a['status'], 'value', a['status'])}"
                      + (f", margin {a['margin']:.3g}" if a.get("margin") is not None else "") for a in attempts)
    raise NumericalError("the structured-P LMI of Theorem 4.1 could not be decided: every solver failed or "
                         f"returned a P that does not re-verify in float64 ({tried}). The check is optional: "
                         "a shorter consistent_observer.yaw_rate_range_deg_s or a smaller "
                         "consistent_observer.bias_time_constant_s usually helps; without the "
                         "consistent_observer section the observer is designed and its r_max certified as before")
