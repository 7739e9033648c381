"""The sampled-data r_max certificate (dpdesign.certify.sampled, dpdesign.control.sampling).

Named sources: the closed forms of (S1) on a scalar loop and a rotating 2-state loop (derived in the
test docstrings), the exact ZOH discretisation of the same loops, and the simulator's own controller
(dpdesign.sim.controller.DiscreteController) stepped on the design model."""

import numpy as np
import pytest
from shipped import GOLDEN

from dpdesign.certify.sampled import (
    SampledOutcome,
    SampledSolver,
    check_sampled_certificate,
    derivative_loop,
    exact_instability_period,
)
from dpdesign.control.closedloop import AccelerationFilter
from dpdesign.control.law import ControlLaw
from dpdesign.control.sampling import sampled_loop
from dpdesign.files.gainfile import load_gain_file
from dpdesign.sim.controller import DiscreteController
from dpdesign.sim.estimators import zoh

J = np.array([[0.0, -1.0], [1.0, 0.0]])


def scalar_loop(k: float):
    """x' = -k x(t_k): A_c = -k, B = 1 (the hold error e = u(t_k) - u(t)), u = L x with L = -k."""
    return derivative_loop(np.array([[-k]]), np.zeros((1, 1)), np.eye(1), np.array([[-k]]))


def rotating_loop(k: float):
    """z' = r J z - k z(t_k) in R^2 (the force held in the rotating frame): A_c = -k I, S_T = J."""
    return derivative_loop(-k * np.eye(2), J, np.eye(2), -k * np.eye(2))


def independent_check(loop, P, X, r, T):
    """Largest eigenvalues of (S1) at +/- r, built here from the block formula (not by the package)."""
    g = 2 * T / np.pi
    out = []
    for rr in (r, -r):
        A = loop.A + rr * loop.S_T
        C = loop.C0 + rr * loop.C1
        F = np.block([[A.T @ P + P @ A, P @ loop.B, g * C.T @ X],
                      [loop.B.T @ P, -X, g * loop.D.T @ X],
                      [g * X @ C, g * X @ loop.D, -X]])
        out.append(np.linalg.eigvalsh(0.5 * (F + F.T))[-1])
    return np.linalg.eigvalsh(P)[0], np.linalg.eigvalsh(X)[0], out


def test_scalar_closed_form_and_exact_bound():
    """x' = -k x(t_k).  (S1) with P = p, X = 1 (homogeneous), b = gamma k: the Schur-free form
    [[-2kp + b^2 k^2, p - b^2 k], [., b^2 - 1]] < 0 has det > 0 iff p^2 - 2p + b^2 < 0 (k = 1), solvable
    iff b < 1: T_max = pi / (2k).  The exact discretisation x_k+1 = (1 - kT) x_k loses stability at 2/k."""
    k = 2.5
    loop = scalar_loop(k)
    res = SampledSolver(rtol=1e-3).solve(loop, 0.0)
    assert res.outcome is SampledOutcome.CERTIFIED
    T_cf = np.pi / (2 * k)
    assert T_cf * (1 - 3e-3) <= res.T_max_s <= T_cf
    assert res.exact_unstable_s == pytest.approx(2 / k, rel=2e-4)
    assert res.T_max_s <= res.exact_unstable_s
    lam_P, lam_X, lam_F = independent_check(loop, res.P, res.X, 0.0, res.T_max_s)
    assert lam_P > 0 and lam_X > 0 and max(lam_F) < 0


def test_rotating_closed_form_and_ordering():
    """z' = r J z - k z(t_k).  All data commute with rotations, so (averaging a solution over them) P = p I,
    X = I without loss; per complex mode a = -k + i r the Hermitian form of (S1) is
    [[-2kp + b^2 |a|^2, p + b^2 conj(a)], [., b^2 - 1]] (b = gamma k, units k = 1), whose determinant is
    positive iff 2p - p^2 - b^2 (1 + r^2) > 0: T_max = pi / (2 sqrt(k^2 + r^2)), for every |r(t)| <= r.
    The exact ZOH loop at constant r (z_k+1 = (e^{irT} - k (e^{irT} - 1)/(ir)) z_k) is stable beyond it."""
    k, r = 1.5, 2.0
    loop = rotating_loop(k)
    res = SampledSolver(rtol=1e-3).solve(loop, r)
    assert res.outcome is SampledOutcome.CERTIFIED
    T_cf = np.pi / (2 * np.hypot(k, r))
    assert T_cf * (1 - 3e-3) <= res.T_max_s <= T_cf
    # the exact loop, from its complex closed form, on a grid of rates
    T = np.linspace(1e-4, 3.0, 30001)
    first = np.inf
    for rho in np.linspace(-r, r, 9):
        mu = 1 - k * T if rho == 0 else np.exp(1j * rho * T) - k * (np.exp(1j * rho * T) - 1) / (1j * rho)
        bad = np.flatnonzero(np.abs(mu) >= 1)
        if bad.size:
            first = min(first, T[bad[0]])
    assert res.exact_unstable_s == pytest.approx(first, abs=2e-4)
    assert res.T_max_s <= res.exact_unstable_s
    chk = check_sampled_certificate(loop, res.P, res.X, r, res.T_max_s)
    assert chk.ok and chk.lambda_max_plus < 0 and chk.lambda_max_minus < 0
    lam_P, lam_X, lam_F = independent_check(loop, res.P, res.X, r, res.T_max_s)
    assert lam_P > 0 and lam_X > 0 and max(lam_F) < 0


def test_above_closed_form_not_certified():
    """Just above the closed form the margin problem has no positive margin (the bound is tight)."""
    k, r = 1.5, 2.0
    res = SampledSolver(rtol=1e-3).solve(rotating_loop(k), r, T_cap=1.5)
    assert res.T_upper_s <= np.pi / (2 * np.hypot(k, r)) * (1 + 3e-3)


def test_rate_at_period_inverts_closed_form():
    """At a fixed T the largest certified rate is sqrt((pi / (2 T))^2 - k^2) (the rotating closed form)."""
    k, T = 1.5, 0.5
    rr = SampledSolver(rtol=1e-3).rate(rotating_loop(k), T, 10.0)
    r_cf = np.sqrt((np.pi / (2 * T)) ** 2 - k ** 2)
    assert rr.outcome is SampledOutcome.CERTIFIED
    assert r_cf * (1 - 3e-3) <= rr.r_rad_s <= r_cf <= rr.r_upper_rad_s * (1 + 1e-9)


def _yaw_free_law() -> ControlLaw:
    """A diagonal design with surge and sway acceleration feedback (low-pass T_f = 0.4 s)."""
    M, D = np.diag([25.0, 33.0, 2.8]), np.diag([2.0, 7.0, 0.5])
    filt = AccelerationFilter.lowpass(0.4, [0, 1])
    Ka = np.array([[0.5 * 25.0, 0.0], [0.0, 0.3 * 33.0], [0.0, 0.0]])
    return ControlLaw(name="yaw-free", M=M, D=D, G=np.zeros((3, 3)), Ki=np.diag([0.3, 0.4, 0.1]),
                      Kp=np.diag([20.0, 25.0, 3.0]), Kd=np.diag([30.0, 40.0, 4.0]), Ka=Ka, filter=filt)


def test_transition_is_the_simulators_controller():
    """The exact ZOH map of control.sampling is what DiscreteController does (forward-Euler integral, the
    filter's ZOH fed with the acceleration of the new period) on the design model M nu' + D nu = tau, at a
    fixed heading psi_d = 0.3 rad (yaw-free motion: r = 0, R(psi) constant), over 15 periods."""
    law = _yaw_free_law()
    T, psi = 0.2, 0.3
    loop = sampled_loop(law)
    Phi = loop.transition(0.0, T)
    R = np.array([[np.cos(psi), -np.sin(psi), 0], [np.sin(psi), np.cos(psi), 0], [0, 0, 1]])
    eta_d = np.array([1.0, -2.0, psi])
    ctrl = DiscreteController(law, T)
    ctrl.xi = np.array([[0.4], [-0.2], [0.0]])
    ctrl.a_f = np.array([[0.01], [-0.02]])
    eta = eta_d + np.array([0.5, 0.3, 0.0])
    nu = np.array([0.05, -0.1, 0.0])
    # plant [eta, nu] with tau held: eta' = R nu, M nu' = -D nu + tau
    Ap = np.zeros((6, 6))
    Ap[:3, 3:] = R
    Ap[3:, 3:] = -np.linalg.solve(law.M, law.D)
    Bp = np.vstack([np.zeros((3, 3)), np.linalg.inv(law.M)])
    Fp, Gp = zoh(Ap, Bp, T)

    def z_of():
        return np.concatenate([R.T @ ctrl.xi[:, 0], R.T @ (eta - eta_d), nu, ctrl.a_f[:, 0]])

    z = z_of()
    for _ in range(15):
        tau = ctrl.output(eta[:, None], nu[:, None], eta_d, np.zeros(3), np.zeros(3))[:, 0]
        y_a = np.linalg.solve(law.M, tau - law.D @ nu)      # the acceleration of [t_k, t_k+1)
        ctrl.advance(y_a[:, None])
        s = Fp @ np.concatenate([eta, nu]) + Gp @ tau
        eta, nu = s[:3], s[3:]
        z = Phi @ z
        assert np.allclose(z_of(), z, rtol=1e-9, atol=1e-12)


def test_shipped_pid_certified_below_exact_bound():
    """Cybership II's PID (tests/golden) at the vessel's yaw-rate limit: a float64-verified certificate, T_max
    below the first unstable period of the exact ZOH loop, and its certificate re-checked here."""
    g = load_gain_file(GOLDEN / "cs2-pid.gains.yaml")
    loop = sampled_loop(g)
    r = np.deg2rad(g.yaw_rate_limit_deg_s)
    res = SampledSolver().solve(loop, r)
    assert res.outcome is SampledOutcome.CERTIFIED and res.check.ok
    assert 0 < res.T_max_s <= res.T_upper_s <= res.exact_unstable_s
    assert res.exact_unstable_s == pytest.approx(exact_instability_period(loop, r, 10.0), rel=1e-6)
    lam_P, lam_X, lam_F = independent_check(loop, res.P, res.X, r, res.T_max_s)
    assert lam_P > 0 and lam_X > 0 and max(lam_F) < 0


def test_backstepping_law_refused():
    g = load_gain_file(GOLDEN / "cs2-backstepping.gains.yaml")
    with pytest.raises(ValueError, match="backstepping"):
        sampled_loop(g)


def test_transition_with_rotation_is_the_simulators_controller():
    """The same at a constant yaw rate r = 0.4 rad/s, as Corollary 5.1 models it (psi(t) = psi_0 + r t in
    R(psi), eta_e' = R(psi) nu_e, M nu_e' + D nu_e = tau): DiscreteController is given eta^ with the heading
    psi(t_k) and eta_d = eta^ - eta_e, so it rotates by R^T(psi_k) and integrates the Earth-frame eta_e,k; the
    plant is integrated between samples by an adaptive Runge-Kutta method (rtol 1e-11).  The exact ZOH
    map of control.sampling (the held integrator input rotating as w' = r S^T w in z) matches it."""
    from scipy.integrate import solve_ivp

    law = _yaw_free_law()
    T, r, psi0 = 0.2, 0.4, 0.3
    loop = sampled_loop(law)
    Phi = loop.transition(r, T)

    def Rot(p):
        return np.array([[np.cos(p), -np.sin(p), 0], [np.sin(p), np.cos(p), 0], [0, 0, 1]])

    ctrl = DiscreteController(law, T)
    ctrl.xi = np.array([[0.4], [-0.2], [0.05]])
    ctrl.a_f = np.array([[0.01], [-0.02]])
    eta_e, nu = np.array([0.5, 0.3, -0.1]), np.array([0.05, -0.1, 0.02])
    Minv = np.linalg.inv(law.M)

    def z_of(t):
        Rt = Rot(psi0 + r * t).T
        return np.concatenate([Rt @ ctrl.xi[:, 0], Rt @ eta_e, nu, ctrl.a_f[:, 0]])

    z = z_of(0.0)
    for k in range(15):
        t = k * T
        psi = psi0 + r * t
        eta_hat = np.array([10.0, 20.0, psi])
        tau = ctrl.output(eta_hat[:, None], nu[:, None], eta_hat - eta_e, np.zeros(3), np.zeros(3))[:, 0]
        ctrl.advance((Minv @ (tau - law.D @ nu))[:, None])

        def f(s, x, tau=tau):
            return np.concatenate([Rot(psi0 + r * s) @ x[3:], Minv @ (tau - law.D @ x[3:])])

        sol = solve_ivp(f, (t, t + T), np.concatenate([eta_e, nu]), rtol=1e-11, atol=1e-13)
        eta_e, nu = sol.y[:3, -1], sol.y[3:, -1]
        z = Phi @ z
        assert np.allclose(z_of(t + T), z, rtol=1e-7, atol=1e-10)
