"""State-feedback backstepping tracking controller of thesis 5.5.2 (Theorem 5.5) for the
low-speed model M nu' + D_L nu = tau, eta' = R(psi) nu (5.14)-(5.15), with all positions
under integral action (C11 = I) and the gains (5.89)-(5.91).

Control law (5.74)-(5.78) with R^T(psi_e) e = R^T(psi) eta_e and R(psi_d) e = eta_e:

    e    = R^T(psi_d) (eta - eta_d),   nu_e = nu - R^T(psi_e) nu_d                  (5.74), (5.11)
    xi'  = -Lambda xi + eta_e                                                       (5.76)
    tau  = -Ki(r) R^T(psi) xi - Kp(r) R^T(psi) eta_e - Kd nu_e + tau_rff             (5.78)

    Ki(r) = (D_L + C2) Delta2^-1 Delta1 - M Delta2^-1 Delta1 Lambda + r M Delta2^-1 Delta1 S^T   (5.89)
    Kp(r) = Delta2 + (D_L + C2) C12 + M Delta2^-1 Delta1 + r M C12 S^T                            (5.90)
    Kd    = C2 + M C12                                                                           (5.91)

    tau_rff = D_L R^T(psi_e) nu_d + M (psi_e' S^T R^T(psi_e) nu_d + R^T(psi_e) nu_d')            (5.18) = (5.82)

with S = [[0, -1, 0], [1, 0, 0], [0, 0, 0]] (dR/dt = r R S, eq. (4.2)) and r the yaw rate.

Which reading of (5.89)-(5.91).  The printed (5.89) has r M Delta2^-1 S^T Delta1 and (5.86)
r M Delta2^-1 Delta1 S^T; the two are equal because Delta1 = diag(c, c, d) commutes with S.
The signs and the order C12 S^T (not S^T C12) follow from re-deriving the proof of Appendix
B.2 with C11 = I: with x = R^T(psi) xi and y = R^T(psi) eta_e one has x' = r S^T x - Lambda x
+ y and y' = r S^T y + nu_e, the virtual control (B.26) is alpha_1 = -Delta2^-1 Delta1 x -
C12 y (using (B.39)), and (B.45) gives tau = -(D_L + C2)(A x + C12 y) - Delta2 y - C2 nu_e -
M d/dt(A x + C12 y) + tau_rff with A = Delta2^-1 Delta1; expanding d/dt(A x + C12 y) =
r A S^T x - A Lambda x + A y + r C12 S^T y + C12 nu_e yields exactly (5.89)-(5.91) with the
plus signs in front of the r-terms.  The closed loop in (x, y, nu_e) is s' = A_cl(r) s and
with V = 1/2 xi^T Delta1 xi + 1/2 e^T Delta2 e + 1/2 z2^T M z2, z2 = nu_e + A x + C12 y
((B.29), (B.40)) the identity A_cl(r)^T P + P A_cl(r) = -T^T Q T holds for EVERY r, with
Q = blkdiag(Delta1 Lambda + Lambda^T Delta1, Delta2 C12 + C12^T Delta2, D_L + D_L^T + C2 + C2^T)
((B.38), (B.43)): V' <= -lambda_min(Q, P_z) V, the UGES of Theorem 5.5 (tests check this
numerically, :func:`lyapunov`).  The other readings (either r-term with the opposite sign,
or S^T C12 for C12 S^T) break the identity, so they are not UGES certificates.

Commutation.  Delta2 must commute with R(psi) (Theorem 5.5) and, with C11 = I, (5.77) asks
the same of Delta1; symmetric matrices commuting with R are diag(a, a, b).  (B.53) asks
Delta1 Lambda to commute with R too, so Lambda (diagonal, (5.76)) has Lambda_11 = Lambda_22.

The spec keys (``method: backstepping``) are documented with their reader,
:mod:`dpdesign.files.controller_spec`.

Matching rule (``match``).  Kd is matched exactly by C2 = Kd_pid - M C12.  With C12 =
diag(c), A = Delta2^-1 Delta1 = diag(alpha), Delta2 = diag(delta) and m_i = M_ii,
n_i = (D_L + Kd_pid)_ii, the diagonals of (5.89)-(5.90) at r = 0 equal the PID's
k_i = (Ki_pid)_ii, p_i = (Kp_pid)_ii when

    alpha_i = k_i / (n_i - m_i (c_i + Lambda_ii)),   delta_i = p_i - (n_i - m_i c_i) c_i - m_i alpha_i.

Surge and sway must share alpha and delta (commutation); eliminating c_i leaves one scalar
equation delta_1(alpha) = delta_2(alpha), solved by bracketing on a logarithmic grid over
the alphas with c_i > 0 and delta_i > 0 (Brent's method on each sign change).  Among valid
roots the one with the largest guaranteed rate rho = min(c_1, c_2, n_1/m_1 - c_1,
n_2/m_2 - c_2) is kept.  Yaw has one free parameter; c_3 = rho gives the yaw position loop
the rate of the slowest surge/sway block.  For a vessel with diagonal M and a pole-placement
PID (D_L + Kd_pid = 2 M Lambda_pid Omega diagonal) the r = 0 gains then equal the PID's to
rounding; otherwise the off-diagonal remainder is the mismatch reported in the
diagnostics.  The leak Lambda is the only structural difference at r = 0: the loop has
xi' = -Lambda xi + eta_e instead of xi' = eta_e (poles in the diagnostics).

The spec is parsed by :mod:`dpdesign.files.controller_spec`.  The gain file of a backstepping
design (docs/gain-file-format.md, written by :mod:`dpdesign.files.gainfile`) holds the r = 0 gains
Ki(0), Kp(0), Kd under ``gains`` (so every r_max, norm and report reader analyses the
commutating law (5.17) with those gains frozen and the pure integrator) and the parameters
under ``backstepping``; the backstepping law itself is UGES for any yaw rate (Theorem 5.5,
state feedback), see :data:`RMAX_SCOPE`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from scipy.linalg import eigh

from dpdesign.control.closedloop import AccelerationFilter, closed_loop, sorted_poles
from dpdesign.control.design import AnalysisSettings, Design
from dpdesign.control.pole_placement import PolePlacementSpec
from dpdesign.core.errors import SpecError
from dpdesign.core.spec import TypedSpec
from dpdesign.core.validate import symmetric_pd_violation
from dpdesign.modelling.kinematics import S
from dpdesign.modelling.vessel import Vessel

METHOD = "backstepping"
PARAMETERS = ("Delta1", "Delta2", "C12", "C2", "Lambda")

CONTROL_LAW = ("tau = -Ki(r) R^T(psi) xi - Kp(r) R^T(psi) eta_e - Kd nu_e + tau_rff, "
               "xi' = -Lambda xi + eta_e, nu_e = nu - R^T(psi_e) nu_d (5.76)-(5.78)")
GAIN_LAW = ("Ki(r) = (D_L + C2) Delta2^-1 Delta1 - M Delta2^-1 Delta1 Lambda + r M Delta2^-1 Delta1 S^T (5.89); "
            "Kp(r) = Delta2 + (D_L + C2) C12 + M Delta2^-1 Delta1 + r M C12 S^T (5.90); Kd = C2 + M C12 (5.91)")
#: What ``rmax check`` certifies for a backstepping gain file.
RMAX_SCOPE = ("r_max certified for the r = 0 linearisation (commutating law (5.17) with the gains Ki(0), "
              "Kp(0), Kd frozen, Corollary 5.1); the backstepping law is UGES for any yaw rate by "
              "Theorem 5.5 (state feedback)")
UNITS = {"Delta1": "N/(m s^2), N/(m s^2), N m/(rad s^2)", "Delta2": "N/m, N/m, N m/rad", "C12": "1/s",
         "C2": "N s/m, N s/m, N m s/rad", "Lambda": "1/s", "D_L": "kg/s, kg m/s, kg m^2/s",
         "dKi_dr": "N/(m s) per rad/s", "dKp_dr": "N/m per rad/s"}

#: relative tolerance of the commutation checks and of gain-file consistency
COMMUTE_RTOL = 1e-9
GAIN_CONSISTENCY_RTOL = 1e-9
#: points of the logarithmic bracketing grid of the matching rule
MATCH_GRID = 4001


@dataclass(frozen=True)
class BacksteppingLaw:
    """The parameters of Theorem 5.5 (C11 = I) with the design model; gains (5.89)-(5.91)."""

    Delta1: np.ndarray
    Delta2: np.ndarray
    C12: np.ndarray
    C2: np.ndarray
    Lambda: np.ndarray
    M: np.ndarray
    D_L: np.ndarray

    @property
    def A(self) -> np.ndarray:
        """Delta2^-1 Delta1 (diagonal, commutes with S)."""
        return np.linalg.solve(self.Delta2, self.Delta1)

    @property
    def dKi_dr(self) -> np.ndarray:
        """Yaw-rate term of (5.89): M Delta2^-1 Delta1 S^T."""
        return self.M @ self.A @ S.T

    @property
    def dKp_dr(self) -> np.ndarray:
        """Yaw-rate term of (5.90): M C12 S^T."""
        return self.M @ self.C12 @ S.T

    def Ki(self, r: float = 0.0) -> np.ndarray:
        """Integral gain (5.89) at yaw rate ``r`` (rad/s), N/(m s)."""
        A = self.A
        return (self.D_L + self.C2) @ A - self.M @ A @ self.Lambda + r * self.dKi_dr

    def Kp(self, r: float = 0.0) -> np.ndarray:
        """Proportional gain (5.90) at yaw rate ``r`` (rad/s), N/m."""
        return self.Delta2 + (self.D_L + self.C2) @ self.C12 + self.M @ self.A + r * self.dKp_dr

    @property
    def Kd(self) -> np.ndarray:
        """Derivative gain (5.91), N s/m."""
        return self.C2 + self.M @ self.C12

    def feedforward(self, psi_e: float, r_e: float, nu_d: np.ndarray, nud_d: np.ndarray) -> np.ndarray:
        """tau_rff of (5.18) = (5.82) for the low-speed model: D_L R^T(psi_e) nu_d
        + M (r_e S^T R^T(psi_e) nu_d + R^T(psi_e) nu_d'), r_e = psi_e' (rad/s)."""
        c, s = np.cos(psi_e), np.sin(psi_e)
        RTe = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
        nu_r = RTe @ nu_d
        return self.D_L @ nu_r + self.M @ (r_e * (S.T @ nu_r) + RTe @ nud_d)

    def conditions(self) -> dict[str, float]:
        """Smallest eigenvalues of (5.83), (5.84), (5.85); all must be positive."""
        def lmin(X):
            return float(np.linalg.eigvalsh(0.5 * (X + X.T))[0])
        return {
            "lambda_min_5_83": lmin(self.Delta1 @ self.Lambda + self.Lambda.T @ self.Delta1),
            "lambda_min_5_84": lmin(self.Delta2 @ self.C12 + self.C12.T @ self.Delta2),
            "lambda_min_5_85": lmin(self.D_L + self.D_L.T + self.C2 + self.C2.T),
        }


@dataclass(frozen=True)
class Lyapunov:
    """V = 1/2 s^T P s for s = [R^T(psi) xi, R^T(psi) eta_e, nu_e] (B.35), (B.40):
    P = T^T P_z T, z = T s = [xi', e', z2] rotated; A_cl(r)^T P + P A_cl(r) = -T^T Q T."""

    P: np.ndarray
    P_z: np.ndarray
    Q: np.ndarray
    T: np.ndarray
    rate: float  # lambda_min(Q, P_z): V' <= -rate V, 1/s


def closed_loop_matrix(law: BacksteppingLaw, r: float) -> np.ndarray:
    """A_cl(r) of s' = A_cl(r) s, s = [R^T(psi) xi, R^T(psi) eta_e, nu_e], at yaw rate ``r``,
    for the low-speed plant with the feed-forward (5.82) (9 x 9)."""
    Z, I = np.zeros((3, 3)), np.eye(3)
    Minv = np.linalg.inv(law.M)
    return np.block([[-law.Lambda + r * S.T, I, Z], [Z, r * S.T, I],
                     [-Minv @ law.Ki(r), -Minv @ law.Kp(r), -Minv @ (law.D_L + law.Kd)]])


def lyapunov(law: BacksteppingLaw) -> Lyapunov:
    """The Lyapunov function of Appendix B.2 in the coordinates of :func:`closed_loop_matrix`."""
    Z, I = np.zeros((3, 3)), np.eye(3)
    T = np.block([[I, Z, Z], [Z, I, Z], [law.A, law.C12, I]])
    P_z = np.block([[law.Delta1, Z, Z], [Z, law.Delta2, Z], [Z, Z, law.M]])
    Q = np.block([[law.Delta1 @ law.Lambda + law.Lambda.T @ law.Delta1, Z, Z],
                  [Z, law.Delta2 @ law.C12 + law.C12.T @ law.Delta2, Z],
                  [Z, Z, law.D_L + law.D_L.T + law.C2 + law.C2.T]])
    rate = float(eigh(0.5 * (Q + Q.T), 0.5 * (P_z + P_z.T), eigvals_only=True)[0])
    return Lyapunov(T.T @ P_z @ T, P_z, Q, T, rate)


def _commutes_with_S(X: np.ndarray) -> bool:
    scale = max(float(np.max(np.abs(X))), 1e-300)
    return float(np.max(np.abs(X @ S - S @ X))) <= COMMUTE_RTOL * scale


class LawError(ValueError):
    """Parameters that break Theorem 5.5, or a PID the matching rule cannot reproduce:
    ``parameter`` (None: the match as a whole), what was expected, what was found.  The
    readers of specs and gain files turn it into an error naming the key."""

    def __init__(self, parameter: str | None, expected: str, found: str):
        super().__init__(f"{parameter or 'match'}: expected {expected}; found {found}")
        self.parameter, self.expected, self.found = parameter, expected, found


def validate_law(law: BacksteppingLaw) -> dict[str, float]:
    """Refuse parameters that break Theorem 5.5 (:class:`LawError` naming the parameter).

    Checks, in order: Delta1, Delta2 symmetric positive definite and commuting with R(psi)
    ((5.77) with C11 = I; Theorem 5.5), Delta1 Lambda commuting with R (B.53), then (5.83)
    (blamed on Lambda), (5.84) (on C12) and (5.85) (on C2).  Returns :meth:`~BacksteppingLaw.conditions`.
    """
    for name in ("Delta1", "Delta2"):
        violation = symmetric_pd_violation(getattr(law, name), name)
        if violation is not None:
            raise LawError(name, *violation)
        if not _commutes_with_S(getattr(law, name)):
            rule = "(5.77) with C11 = I" if name == "Delta1" else "Theorem 5.5"
            raise LawError(name, f"{name} commuting with R(psi) ({rule}): diag(a, a, b)",
                           f"{np.round(getattr(law, name), 12).tolist()}")
    if not _commutes_with_S(law.Delta1 @ law.Lambda):
        raise LawError("Lambda", "Delta1 Lambda commuting with R(psi) (B.53): Lambda_11 = Lambda_22",
                       f"{np.round(np.diag(law.Lambda), 12).tolist()}")
    cond = law.conditions()
    checks = (("lambda_min_5_83", "Lambda", "Delta1 Lambda + Lambda^T Delta1 > 0 (5.83)", law.Delta1 @ law.Lambda),
              ("lambda_min_5_84", "C12", "Delta2 C12 + C12^T Delta2 > 0 (5.84)", law.Delta2 @ law.C12),
              ("lambda_min_5_85", "C2", "D_L + D_L^T + C2 + C2^T > 0 (5.85)", law.D_L + law.C2))
    for key, who, what, X in checks:
        scale = max(float(np.max(np.abs(X))), 1e-300)
        if not cond[key] > 1e-12 * scale:
            raise LawError(who, what, f"smallest eigenvalue {cond[key]:.6g}")
    return cond


@dataclass(frozen=True)
class Match:
    """Result of the matching rule: the PID it reproduces and the r = 0 mismatch."""

    pid_spec: Path
    pid_spec_as_written: str  # relative to the backstepping spec, for reproducible gain files
    pid_name: str
    Ki: np.ndarray
    Kp: np.ndarray
    Kd: np.ndarray
    rel_mismatch: dict[str, float]


def match_pid(M: np.ndarray, D_L: np.ndarray, Ki_pid: np.ndarray, Kp_pid: np.ndarray, Kd_pid: np.ndarray,
              Lambda: np.ndarray) -> BacksteppingLaw:
    """Parameters reproducing a commutating PID at r = 0 (module docstring, "Matching rule").

    :class:`LawError` (no parameter: the match as a whole) when no valid parameters exist.
    Inputs are not modified.
    """
    m = np.diag(M).copy()
    n = np.diag(D_L + Kd_pid).copy()
    p = np.diag(Kp_pid).copy()
    k = np.diag(Ki_pid).copy()
    lam = np.diag(Lambda).copy()
    if np.any(k <= 0):
        raise LawError(None, "a PID with positive integral gains on the diagonal (Delta1 = Delta2 Ki-derived "
                       "must be positive definite)", f"diag(Ki) = {k.tolist()}")
    w = n / m
    if np.any(w[:2] <= lam[:2]):
        raise LawError(None, "a leak Lambda below the PID's damping rates (D_L + Kd)_ii / M_ii",
                       f"Lambda {lam.tolist()}, rates {w.tolist()}")

    def c_of(alpha, i):
        return w[i] - lam[i] - k[i] / (m[i] * alpha)

    def delta_of(alpha, i, c):
        return p[i] - (n[i] - m[i] * c) * c - m[i] * alpha

    def gap(alpha):
        return delta_of(alpha, 0, c_of(alpha, 0)) - delta_of(alpha, 1, c_of(alpha, 1))

    lo = max(k[i] / (m[i] * (w[i] - lam[i])) for i in (0, 1))  # c_i > 0 above
    hi = min(p[i] / m[i] for i in (0, 1))                       # delta_i < 0 above
    if not lo < hi:
        raise LawError(None, "a PID whose surge and sway gains admit commuting Delta1, Delta2 (no alpha with "
                       "c_i > 0 and delta_i > 0)", f"alpha range ({lo:.4g}, {hi:.4g}) empty")
    from scipy.optimize import brentq

    grid = np.geomspace(lo * (1 + 1e-12), hi, MATCH_GRID)
    g = gap(grid)
    idx = np.nonzero(np.sign(g[:-1]) * np.sign(g[1:]) <= 0)[0]
    roots = [grid[j] if g[j] == 0 else brentq(gap, grid[j], grid[j + 1], xtol=1e-300, rtol=4 * np.finfo(float).eps)
             for j in idx]
    best = None
    for a in roots:
        c = np.array([c_of(a, 0), c_of(a, 1)])
        d = delta_of(a, 0, c[0])
        if np.all(c > 0) and d > 0 and np.all(n[:2] - m[:2] * c > 0):
            rho = float(min(c.min(), (w[:2] - c).min()))
            if best is None or rho > best[0]:
                best = (rho, a, c, d)
    if best is None:
        raise LawError(None, "a PID whose surge and sway gains admit commuting Delta1, Delta2 with C12 > 0 "
                       "(give 'parameters' instead)", f"no valid root among {len(roots)} candidate(s)")
    rho, a, c, d = best
    c3 = rho
    g3 = n[2] - m[2] * (c3 + lam[2])
    if not g3 > 0:
        raise LawError(None, "a yaw damping rate (D_L + Kd)_33 / M_33 above C12_33 + Lambda_33",
                       f"C12_33 = {c3:.4g}, Lambda_33 = {lam[2]:.4g}, rate {w[2]:.4g}")
    a3 = k[2] / g3
    d3 = delta_of(a3, 2, c3)
    if not d3 > 0:
        raise LawError(None, "a PID whose yaw gains admit Delta2_33 > 0 with C12_33 = min surge/sway rate "
                       "(give 'parameters' instead)", f"Delta2_33 = {d3:.6g}")
    Delta2 = np.diag([d, d, d3])
    A = np.diag([a, a, a3])
    C12 = np.diag([c[0], c[1], c3])
    return BacksteppingLaw(Delta2 @ A, Delta2, C12, Kd_pid - M @ C12, np.diag(lam), M.copy(), D_L.copy())


def relative_mismatch(a: np.ndarray, b: np.ndarray) -> float:
    """max |a - b| / max |b|: how far a gain is from another."""
    return float(np.max(np.abs(a - b)) / max(float(np.max(np.abs(b))), 1e-300))


@dataclass(frozen=True)
class PidMatch:
    """A spec's ``match`` as parsed, not yet resolved: the PID spec it names (parsed, not designed:
    the synthesis designs it, :func:`matched`), the leak Lambda, and where an error of the match is
    reported (the spec file and the key paths of ``match`` and ``match.Lambda``)."""

    pid: PolePlacementSpec
    Lambda: np.ndarray
    pid_spec: Path
    pid_spec_as_written: str  # relative to the backstepping spec, for reproducible gain files
    file: str
    key: str = "match"
    lambda_key: str = "match.Lambda"


@dataclass(frozen=True, kw_only=True)
class BacksteppingSpec(TypedSpec):
    """A validated ``method: backstepping`` spec: the law (parameters given, or matched to a PID:
    then ``law`` is None and ``pid_match`` says what to match until :func:`matched` resolves it)."""

    vessel: Vessel
    law: BacksteppingLaw | None
    match: Match | None
    analysis: AnalysisSettings
    pid_match: PidMatch | None = None


def matched(spec: BacksteppingSpec, pid: Design) -> BacksteppingSpec:
    """``spec`` with its ``match`` resolved against ``pid``, the design of its PID spec: the law the
    matching rule derives from the PID's gains (:func:`match_pid`, validated against Theorem 5.5)
    and the :class:`Match` record; a :class:`LawError` is reported as a
    :class:`~dpdesign.core.errors.SpecError` at ``match`` (``match.Lambda`` for the leak)."""
    m = spec.pid_match
    if m is None:
        return spec
    M, D_L = spec.vessel.M, spec.vessel.D
    try:
        law = match_pid(M, D_L, pid.Ki, pid.Kp, pid.Kd, m.Lambda)
        validate_law(law)
    except LawError as exc:
        key = m.lambda_key if exc.parameter == "Lambda" else m.key
        raise SpecError(m.file, key, exc.expected, exc.found) from None
    match = Match(m.pid_spec, m.pid_spec_as_written, pid.name, pid.Ki, pid.Kp, pid.Kd,
                  {"Ki": relative_mismatch(law.Ki(0.0), pid.Ki), "Kp": relative_mismatch(law.Kp(0.0), pid.Kp),
                   "Kd": relative_mismatch(law.Kd, pid.Kd)})
    return replace(spec, law=law, match=match, pid_match=None)


@dataclass
class BacksteppingDesign:
    """A backstepping design: the law, its r = 0 gains, diagnostics and the r = 0
    linearisation (a :class:`~dpdesign.control.design.Design` for analysis and the gain file)."""

    name: str
    vessel: Vessel
    law: BacksteppingLaw
    diagnostics: dict
    linearisation: Design
    match: Match | None = None
    description: str = ""
    spec_path: Path | None = None
    spec_sha256: str = ""

    Delta1 = property(lambda self: self.law.Delta1)
    Delta2 = property(lambda self: self.law.Delta2)
    C12 = property(lambda self: self.law.C12)
    C2 = property(lambda self: self.law.C2)
    Lambda = property(lambda self: self.law.Lambda)
    M = property(lambda self: self.law.M)
    D_L = property(lambda self: self.law.D_L)
    Ki0 = property(lambda self: self.law.Ki(0.0))
    Kp0 = property(lambda self: self.law.Kp(0.0))
    Kd = property(lambda self: self.law.Kd)


def diagnostics(law: BacksteppingLaw, match: Match | None) -> dict:
    """Conditions (5.83)-(5.85), the Lyapunov rate and the r = 0 poles (with the leak)."""
    lyap = lyapunov(law)
    return {
        **law.conditions(),
        "lyapunov_rate_1_s": lyap.rate,
        "poles_r0": [[float(z.real), float(z.imag)] for z in sorted_poles(closed_loop_matrix(law, 0.0))],
        "match": None if match is None else {"pid_spec": match.pid_spec_as_written, "pid_name": match.pid_name,
                                             "rel_mismatch": dict(match.rel_mismatch)},
    }


def design_backstepping(spec: BacksteppingSpec) -> BacksteppingDesign:
    """The law of ``spec`` with its diagnostics and its r = 0 linearisation (the commutating law
    (5.17) with the gains Ki(0), Kp(0), Kd and a pure integrator), which is what r_max, the
    norms and the gain file's ``gains`` describe."""
    law, vessel = spec.law, spec.vessel
    if law is None:
        raise ValueError(f"{spec.name}: a backstepping spec whose match is not resolved (matched(spec, "
                         "design_pole_placement(spec.pid_match.pid)))")
    filt = AccelerationFilter.none()
    Ki0, Kp0, Kd = law.Ki(0.0), law.Kp(0.0), law.Kd
    lin = Design(name=spec.name, method=METHOD, vessel=vessel, Ki=Ki0, Kp=Kp0, Kd=Kd, Ka=np.zeros((3, 0)),
                 filter=filt, tuning=None, closed_loop=closed_loop(law.M, law.D_L, Ki0, Kp0, Kd, None, filt, vessel.G),
                 channels=spec.analysis.channels, rmax_rtol=spec.analysis.rmax_rtol,
                 robust_lyapunov=spec.analysis.robust_lyapunov, description=spec.description,
                 spec_path=spec.path, spec_sha256=spec.sha256, M_a=None)
    return BacksteppingDesign(spec.name, vessel, law, diagnostics(law, spec.match), lin, spec.match,
                              spec.description, spec.path, spec.sha256)
