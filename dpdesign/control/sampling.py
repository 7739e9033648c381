"""The sampled-data loop of a commutating PID / acceleration-feedback law as the simulator runs
it (:class:`dpdesign.sim.controller.DiscreteController`), in the form of
:class:`dpdesign.certify.sampled.SampledLoop`.

States z = [R^T(psi) xi, R^T(psi) eta_e, nu_e, a_f] of (5.25) / (5.50), with the controller's
states xi, a_f read as continuous-time signals driven by held inputs (the forward-Euler integral
xi_k+1 = xi_k + T eta_e,k is the exact integral of the held eta_e,k; the filter's ZOH is exact for
the held y_a,k), so they equal the discrete states at every sample.  Three signals are held over
[t_k, t_k+1):

* ``tau``: tau_k = -K z(t_k) in the body frame (K = [Ki, Kp, Kd, Ka], (5.24)), enters nu_e
  through M^-1; e_tau = tau_k + K z(t), q = d/dt (-K z).
* ``integral``: the integrator's input eta_e,k in the Earth frame; in z it enters the xi row as
  R^T(psi(t)) eta_e,k = z2(t) + e_int with e_int = R^T(psi(t)) (eta_e(t_k) - eta_e(t)) and
  eta_e' = R(psi) nu_e (a constant set point), so q = nu_e with the PLANAR scaling
  (:class:`dpdesign.certify.sampled.ScalingKind`); between samples the held value moves as
  w' = r S^T w in z.
* ``acceleration`` (with a filter): the filter's input y_a,k = Pi nu'(t_k) with the force
  tau_k of the new period, i.e. the acceleration the continuous loop would feed the filter at
  t_k, Pi A_c[nu rows] z(t_k) (``acceleration_input: estimate`` of a scenario with a perfect
  estimate); e_a = y_a,k - Pi A_c[nu rows] z(t), enters a_f through B_f.

What the certificate does not cover: the estimator (the states are taken as measured), the
IMU acceleration input (sampled before tau_k acts), thruster dynamics and allocation, Coriolis
and nonlinear damping (the design model M nu' + D nu + G R^T eta = tau of the closed loop),
heading-error wrapping, and the backstepping law (gains depend on r).
"""

from __future__ import annotations

import numpy as np

from dpdesign.certify.sampled import Channel, SampledLoop, SampledResult, SampledSolver, ScalingKind
from dpdesign.control.design import Design
from dpdesign.control.law import ControlLaw
from dpdesign.modelling.kinematics import S


def sampled_loop(law: ControlLaw) -> SampledLoop:
    """The sampled-data loop of ``law`` (module docstring); ValueError for a backstepping law."""
    if law.backstepping is not None:
        raise ValueError(f"{law.name}: the backstepping law's gains depend on r; its sampled loop is not "
                         "of the form z' = (A_c + r S_T) z + B e")
    cl = law.closed_loop()
    A, S_T, K = cl.A, cl.S_T, cl.K
    n, n_a = cl.n, cl.n_a
    Minv = np.linalg.inv(law.M)
    E = lambda k: np.eye(n)[3 * k:3 * k + 3]          # rows selecting block k of z (k = 0, 1, 2)
    B_tau = np.zeros((n, 3))
    B_tau[6:9] = Minv
    B_int = E(0).T.copy()
    L_tau, L_int = -K, E(1)
    chans = [Channel("tau", 3), Channel("integral", 3, ScalingKind.PLANAR)]
    Bs, Ls = [B_tau, B_int], [L_tau, L_int]
    if n_a:
        f = law.filter
        B_a = np.zeros((n, f.Pi.shape[0]))
        B_a[9:] = f.B_f
        L_a = f.Pi @ A[6:9]
        chans.append(Channel("acceleration", f.Pi.shape[0]))
        Bs.append(B_a)
        Ls.append(L_a)
    B, L = np.hstack(Bs), np.vstack(Ls)
    m = B.shape[1]
    # q: the derivative of the held signal (tau, acceleration), nu_e for the integral channel
    C0, C1, D = L @ A, L @ S_T, L @ B
    C0[3:6], C1[3:6], D[3:6] = E(2), 0.0, 0.0
    W1 = np.zeros((m, m))
    W1[3:6, 3:6] = S.T
    return SampledLoop(A, S_T, B, C0, C1, D, L, W1, tuple(chans))


def sampled_certificate(law: ControlLaw, r_rad_s: float, rtol: float | None = None) -> SampledResult:
    """T_max of the sampled certificate of ``law`` at the yaw rate ``r_rad_s`` (its reported r_max)."""
    solver = SampledSolver() if rtol is None else SampledSolver(rtol=rtol)
    return solver.solve(sampled_loop(law), r_rad_s)


def design_law(design: Design) -> ControlLaw:
    """The control law of a commutating design on its vessel's design model (what its gain file holds)."""
    v = design.vessel
    return ControlLaw(name=design.name, M=v.M, D=v.D, G=v.G, Ki=design.Ki, Kp=design.Kp, Kd=design.Kd,
                      Ka=design.Ka, filter=design.filter, method=design.method)


def sampled_certificates(law: ControlLaw, rmax_rad_s: float, yaw_rate_limit_deg_s: float | None,
                         rtol: float | None = None) -> tuple[SampledResult, SampledResult | None]:
    """T_max at the reported r_max and (when it is below r_max) at the vessel's yaw-rate limit."""
    solver = SampledSolver() if rtol is None else SampledSolver(rtol=rtol)
    loop = sampled_loop(law)
    at_rmax = solver.solve(loop, rmax_rad_s)
    at_limit = None
    if yaw_rate_limit_deg_s is not None and np.deg2rad(yaw_rate_limit_deg_s) < rmax_rad_s:
        at_limit = solver.solve(loop, float(np.deg2rad(yaw_rate_limit_deg_s)))
    return at_rmax, at_limit
