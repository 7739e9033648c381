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

Both are array-shaped: the estimates are (3, B) (or three arrays (B,)) for B runs advanced
together by :mod:`dpdesign.sim.kernel`, the states xi (3, B), a_f (n_a, B) and tau (3, B); the
reference (eta_d, nu_d, nu_d') is the runs' common one, (3,).  With (3,) estimates and states
(B dropped) they compute the same law for one run.  With the float backend (``xp``,
:mod:`dpdesign.core.backend`; one run) eta^ is three floats and the rest (3, 1) arrays.
"""

from __future__ import annotations

import math

import numpy as np

from dpdesign.control.law import ControlLaw
from dpdesign.core.backend import ARRAYS
from dpdesign.core.errors import GainFileError
from dpdesign.modelling.kinematics import S
from dpdesign.sim.estimators import zoh


def _col(v: np.ndarray, like) -> np.ndarray:
    """The (3,) reference ``v`` as a column broadcasting against ``like`` ((3,) or (3, B))."""
    return v if np.ndim(like) <= 1 else v[:, None]


def _rot_T(c, s, v, xp=ARRAYS) -> np.ndarray:
    """R^T(psi) v for every run: c = cos(psi), s = sin(psi), v (3, B) (or three (B,))."""
    v0, v1, v2 = xp.unbatch(v)
    return xp.batch([c * v0 + s * v1, -s * v0 + c * v1, v2])


def _wrapped_error(eta_hat, eta_d: np.ndarray, xp=ARRAYS) -> np.ndarray:
    """eta_e = eta^ - eta_d with the heading error wrapped to [-pi, pi)."""
    e2 = eta_hat[2] - eta_d[2]
    return xp.batch([eta_hat[0] - eta_d[0], eta_hat[1] - eta_d[1], (e2 + math.pi) % (2.0 * math.pi) - math.pi])


class DiscreteController:
    """Controller state (xi, a_f) of B runs and one update per control step; inputs are not mutated."""

    def __init__(self, gains: ControlLaw, T_c: float, feedforward: bool = False, B: int = 1, xp=ARRAYS):
        self.xp = xp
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
        self.xi = np.zeros((3, B))
        self.a_f = np.zeros((self.n_a, B))
        self._eta_e = np.zeros((3, B))

    def output(self, eta_hat, nu_hat, eta_d: np.ndarray, nu_d: np.ndarray, nud_d: np.ndarray) -> np.ndarray:
        """tau_k (body, N, N, N m) from the current controller state (xi_k, a_f,k); no state change."""
        xp = self.xp
        e = _wrapped_error(eta_hat, eta_d, xp)
        nu_e = nu_hat - _col(nu_d, nu_hat)
        c, s = xp.cos(eta_hat[2]), xp.sin(eta_hat[2])
        tau = -(self.Ki @ _rot_T(c, s, self.xi, xp)) - self.Kp @ _rot_T(c, s, e, xp) - self.Kd @ nu_e
        if self.n_a:
            tau -= self.Ka @ self.a_f
        if self.feedforward:
            tau += _col(self.M @ nud_d + self.D @ nu_d, nu_hat)
        self._eta_e = e
        return tau

    def advance(self, y_a: np.ndarray) -> None:
        """State update to k + 1 after :meth:`output`: xi += T_c eta_e,k, a_f by its ZOH with y_a,k."""
        if self.n_a:
            self.a_f = self.Phi_f @ self.a_f + self.Gamma_f @ y_a
        self.xi = self.xi + self.T_c * self._eta_e

    def reset(self, idx: np.ndarray) -> None:
        """Restart runs ``idx`` at rest (after a divergence)."""
        self.xi[:, idx] = 0.0
        self.a_f[:, idx] = 0.0


class BacksteppingController:
    """The backstepping law (5.76)-(5.78), sampled every T_c with zero-order hold on tau:

        tau = -Ki(r^) R^T(psi^) xi - Kp(r^) R^T(psi^) eta_e - Kd nu_e  [+ tau_rff (5.18)]
        xi' = -Lambda xi + eta_e

    with eta_e = eta^ - eta_d (heading error wrapped to [-pi, pi)), psi_e = eta_e[2],
    nu_e = nu^ - R^T(psi_e) nu_d ((5.11), as in the proof of Theorem 5.5; = nu^ - nu_d at
    psi_e = 0) and the estimated yaw rate r^ = nu^[2] in Ki(r) = Ki(0) + r dKi/dr and
    Kp(r) = Kp(0) + r dKp/dr (applied per run: Ki(r) v = Ki(0) v + r (dKi/dr v)).  The leaky
    integrator is advanced by its exact ZOH discretisation over one control period,
    xi_{k+1} = e^{-Lambda T_c} xi_k + Lambda^-1 (I - e^{-Lambda T_c}) eta_e,k (tau_k depends
    only on xi_k).  The optional feed-forward is the exact (5.18) = (5.82), D_L R^T(psi_e) nu_d
    + M ((r^ - r_d) S^T R^T(psi_e) nu_d + R^T(psi_e) nu_d'), which is M nu_d' + D_L nu_d at
    psi_e = 0.  The law has no acceleration feedback; ``advance`` ignores y_a.  Inputs are not
    mutated.
    """

    def __init__(self, gains: ControlLaw, T_c: float, feedforward: bool = False, B: int = 1, xp=ARRAYS):
        self.xp = xp
        law = gains.backstepping
        if law is None:
            raise GainFileError(str(gains.path), "backstepping", "a gain file with a backstepping section",
                                f"method {gains.method!r} without one")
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
        self.xi = np.zeros((3, B))
        self._eta_e = np.zeros((3, B))

    def output(self, eta_hat, nu_hat, eta_d: np.ndarray, nu_d: np.ndarray, nud_d: np.ndarray) -> np.ndarray:
        """tau_k (body, N, N, N m) from the current integrator state xi_k; no state change."""
        xp = self.xp
        e = _wrapped_error(eta_hat, eta_d, xp)
        r = nu_hat[2]
        c, s = xp.cos(eta_hat[2]), xp.sin(eta_hat[2])
        psi_e = xp.unbatch(e)[2]
        ce, se = xp.cos(psi_e), xp.sin(psi_e)
        nu_r = _rot_T(ce, se, _col(nu_d, nu_hat) + 0.0 * e, xp)
        nu_e = nu_hat - nu_r
        xr, er = _rot_T(c, s, self.xi, xp), _rot_T(c, s, e, xp)
        tau = -(self.Ki0 @ xr + r * (self.dKi @ xr)) - (self.Kp0 @ er + r * (self.dKp @ er)) - self.Kd @ nu_e
        if self.feedforward:
            tau += self.D_L @ nu_r + self.M @ ((r - float(nu_d[2])) * (S.T @ nu_r)
                                               + _rot_T(ce, se, _col(nud_d, nu_hat) + 0.0 * e, xp))
        self._eta_e = e
        return tau

    def advance(self, y_a: np.ndarray) -> None:
        """Integrator update to k + 1 after :meth:`output` (exact ZOH); ``y_a`` is not used."""
        self.xi = self.Phi @ self.xi + self.Gamma @ self._eta_e

    def reset(self, idx: np.ndarray) -> None:
        """Restart runs ``idx`` at rest (after a divergence)."""
        self.xi[:, idx] = 0.0


def make_controller(gains: ControlLaw, T_c: float, feedforward: bool = False, B: int = 1, xp=ARRAYS):
    """The controller of a gain file for B runs (backend ``xp``): :class:`BacksteppingController`
    when it holds a ``backstepping`` section, else :class:`DiscreteController`."""
    cls = BacksteppingController if gains.backstepping is not None else DiscreteController
    return cls(gains, T_c, feedforward, B, xp)
