"""The gain-file control law, discretised (thesis (5.16)-(5.17), (5.44)):

    tau = -Ki R^T(psi^) xi - Kp R^T(psi^) eta_e - Kd nu_e - Ka a_f  [+ M nu_d' + D nu_d]
    xi' = eta_e,   a_f' = A_f a_f + B_f Pi y_a

with eta_e = eta^ - eta_d (heading error wrapped to [-pi, pi)), nu_e = nu^ - nu_d, sampled
every control period T_c with zero-order hold on tau.  The integral is advanced by forward
Euler, xi_{k+1} = xi_k + T_c eta_e,k (tau_k then depends only on xi_k, no algebraic loop),
and the filter by its exact ZOH discretisation.  y_a is the acceleration the design
measures (Pi selects surge, sway): the estimator's nu'^ (the thesis's experiments: "the
estimated low-frequency acceleration", 6.3.2) or the gravity-compensated IMU signal.
The optional feed-forward uses the gain file's design model M, D (not in the gain-file law,
off by default).

:class:`BacksteppingController` runs the backstepping law of thesis 5.5 (5.76)-(5.78) with
the yaw-rate dependent gains (5.89)-(5.91) of a gain file's ``backstepping`` section (see
:mod:`dpdesign.control.backstepping`), and :func:`make_controller` picks the class from the file.
"""

from __future__ import annotations

import math

import numpy as np

from dpdesign.control.law import ControlLaw
from dpdesign.core.errors import GainFileError
from dpdesign.modelling.kinematics import S
from dpdesign.sim.estimators import zoh


class DiscreteController:
    """Controller state (xi, a_f) and one update per control step; inputs are not mutated."""

    def __init__(self, gains: ControlLaw, T_c: float, feedforward: bool = False):
        self.gains = gains
        self.name = gains.name
        self.T_c = T_c
        self.Ki, self.Kp, self.Kd, self.Ka = gains.Ki, gains.Kp, gains.Kd, gains.Ka
        f = gains.filter
        self.n_a = f.n_a
        if self.n_a:
            self.Phi_f, self.Gamma_f = zoh(f.A_f, f.B_f @ f.Pi, T_c)
        else:
            self.Phi_f, self.Gamma_f = np.zeros((0, 0)), np.zeros((0, 3))
        self.feedforward = feedforward
        self.M, self.D = gains.M, gains.D
        self.xi = np.zeros(3)
        self.a_f = np.zeros(self.n_a)
        self._eta_e = np.zeros(3)

    def output(self, eta_hat: np.ndarray, nu_hat: np.ndarray, eta_d: np.ndarray, nu_d: np.ndarray,
               nud_d: np.ndarray) -> np.ndarray:
        """tau_k (body, N, N, N m) from the current controller state (xi_k, a_f,k); no state change."""
        eta_e = eta_hat - eta_d
        eta_e[2] = (eta_e[2] + math.pi) % (2.0 * math.pi) - math.pi
        nu_e = nu_hat - nu_d
        c, s = math.cos(eta_hat[2]), math.sin(eta_hat[2])
        RT = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
        tau = -(self.Ki @ (RT @ self.xi)) - self.Kp @ (RT @ eta_e) - self.Kd @ nu_e
        if self.n_a:
            tau -= self.Ka @ self.a_f
        if self.feedforward:
            tau += self.M @ nud_d + self.D @ nu_d
        self._eta_e = eta_e
        return tau

    def advance(self, y_a: np.ndarray) -> None:
        """State update to k + 1 after :meth:`output`: xi += T_c eta_e,k, a_f by its ZOH with y_a,k."""
        if self.n_a:
            self.a_f = self.Phi_f @ self.a_f + self.Gamma_f @ y_a
        self.xi = self.xi + self.T_c * self._eta_e

    def step(self, eta_hat: np.ndarray, nu_hat: np.ndarray, y_a: np.ndarray, eta_d: np.ndarray,
             nu_d: np.ndarray, nud_d: np.ndarray) -> np.ndarray:
        """tau_k and the state update to k + 1 with an acceleration y_a known before tau_k."""
        tau = self.output(eta_hat, nu_hat, eta_d, nu_d, nud_d)
        self.advance(y_a)
        return tau


class BacksteppingController:
    """The backstepping law (5.76)-(5.78), sampled every T_c with zero-order hold on tau:

        tau = -Ki(r^) R^T(psi^) xi - Kp(r^) R^T(psi^) eta_e - Kd nu_e  [+ tau_rff (5.18)]
        xi' = -Lambda xi + eta_e

    with eta_e = eta^ - eta_d (heading error wrapped to [-pi, pi)), psi_e = eta_e[2],
    nu_e = nu^ - R^T(psi_e) nu_d ((5.11), as in the proof of Theorem 5.5; = nu^ - nu_d at
    psi_e = 0) and the estimated yaw rate r^ = nu^[2] in Ki(r) = Ki(0) + r dKi/dr and
    Kp(r) = Kp(0) + r dKp/dr.  The leaky integrator is advanced by its exact ZOH
    discretisation over one control period, xi_{k+1} = e^{-Lambda T_c} xi_k +
    Lambda^-1 (I - e^{-Lambda T_c}) eta_e,k (tau_k depends only on xi_k).  The optional
    feed-forward is the exact (5.18) = (5.82), D_L R^T(psi_e) nu_d + M ((r^ - r_d) S^T
    R^T(psi_e) nu_d + R^T(psi_e) nu_d'), which is M nu_d' + D_L nu_d at psi_e = 0.  The law
    has no acceleration feedback; ``advance`` ignores y_a.  Inputs are not mutated.
    """

    def __init__(self, gains: ControlLaw, T_c: float, feedforward: bool = False):
        law = gains.backstepping
        if law is None:
            raise GainFileError(str(gains.path), "backstepping", "a gain file with a backstepping section",
                                f"method {gains.doc.get('method')!r} without one")
        self.gains = gains
        self.law = law
        self.name = gains.name
        self.T_c = T_c
        self.Ki0, self.dKi = law.Ki(0.0), law.dKi_dr
        self.Kp0, self.dKp = law.Kp(0.0), law.dKp_dr
        self.Kd = law.Kd
        self.M, self.D_L = law.M, law.D_L
        self.Phi, self.Gamma = zoh(-law.Lambda, np.eye(3), T_c)
        self.feedforward = feedforward
        self.xi = np.zeros(3)
        self._eta_e = np.zeros(3)

    def output(self, eta_hat: np.ndarray, nu_hat: np.ndarray, eta_d: np.ndarray, nu_d: np.ndarray,
               nud_d: np.ndarray) -> np.ndarray:
        """tau_k (body, N, N, N m) from the current integrator state xi_k; no state change."""
        eta_e = eta_hat - eta_d
        eta_e[2] = (eta_e[2] + math.pi) % (2.0 * math.pi) - math.pi
        r = float(nu_hat[2])
        c, s = math.cos(eta_hat[2]), math.sin(eta_hat[2])
        RT = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
        ce, se = math.cos(eta_e[2]), math.sin(eta_e[2])
        RTe = np.array([[ce, se, 0.0], [-se, ce, 0.0], [0.0, 0.0, 1.0]])
        nu_r = RTe @ nu_d
        nu_e = nu_hat - nu_r
        tau = -((self.Ki0 + r * self.dKi) @ (RT @ self.xi)) - (self.Kp0 + r * self.dKp) @ (RT @ eta_e) \
            - self.Kd @ nu_e
        if self.feedforward:
            tau += self.D_L @ nu_r + self.M @ ((r - float(nu_d[2])) * (S.T @ nu_r) + RTe @ nud_d)
        self._eta_e = eta_e
        return tau

    def advance(self, y_a: np.ndarray) -> None:
        """Integrator update to k + 1 after :meth:`output` (exact ZOH); ``y_a`` is not used."""
        self.xi = self.Phi @ self.xi + self.Gamma @ self._eta_e

    def step(self, eta_hat: np.ndarray, nu_hat: np.ndarray, y_a: np.ndarray, eta_d: np.ndarray,
             nu_d: np.ndarray, nud_d: np.ndarray) -> np.ndarray:
        """tau_k and the state update to k + 1."""
        tau = self.output(eta_hat, nu_hat, eta_d, nu_d, nud_d)
        self.advance(y_a)
        return tau


def make_controller(gains: ControlLaw, T_c: float, feedforward: bool = False):
    """The controller of a gain file: :class:`BacksteppingController` when it holds a
    ``backstepping`` section, else :class:`DiscreteController`."""
    cls = BacksteppingController if gains.backstepping is not None else DiscreteController
    return cls(gains, T_c, feedforward)
