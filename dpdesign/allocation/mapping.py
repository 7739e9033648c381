"""Propeller-rudder forward model (E.5)-(E.8) and its inverse (D.45)-(D.49).

Forward model (Appendix E.2.2), shaft speed ``omega`` in rev/s, rudder angle
``delta`` in rad:

* nominal thrust (E.5): ``T = k_Tp omega^2`` (omega >= 0), ``k_Tn |omega| omega`` (omega < 0);
* lift and drag (E.6)-(E.7), only for omega >= 0 (zero when reversing):
  ``L = T (1 + k_Lw omega)(k_Ld1 + k_Ld2 |delta|) delta``,
  ``D = T (1 + k_Dw omega)(k_Dd1 |delta| + k_Dd2 delta^2)``;
* body force (E.8) ``[T - D, L]``; a tunnel thruster gives the sway force ``T``.

Inverse mapping (D.4.3): given the force ``[F_x, F_y]`` a device must produce, the
equivalent angle (D.48) ``tan beta = F_y / F_x`` eliminates T and leaves a quadratic
in delta (D.45)-(D.47); the root of the sign of F_y nearest zero (the rising branch of
the lift curve) is taken, and T follows from (D.49).  In (E.6)-(E.7) the velocity
corrections ``(1 + k w)`` depend on the shaft speed itself, so (D.47)-(D.49) are
iterated on omega to a fixed point (the corrections vary by a few per cent over the
speed range, and the iteration contracts quickly); the result is exact for the
forward model to rounding, which :func:`forward_forces` confirms.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.allocation.actuators import ROTATABLE, ActuatorModel
from dpdesign.modelling.vessel import Thruster

#: iterations of the fixed point of the rudder inverse map (D.45)-(D.49)
MAX_ITER = 60


@dataclass(frozen=True)
class SetPoints:
    """Actuator set-points for a time series (m samples, p devices).

    omega_hz: shaft speeds, rev/s (m x p).
    delta_rad: rudder angles, rad (m x p; zero for devices without a rudder).
    rudder_limited: (m x p) True where the force angle needed more than
        ``max_rudder_angle_deg`` (the rudder was held at its limit; the force then
        differs from the demand) or a lateral force was asked for in reverse.
    iterations: fixed-point iterations used by (D.47)-(D.49).
    """

    omega_hz: np.ndarray
    delta_rad: np.ndarray
    rudder_limited: np.ndarray
    iterations: int


def _rudder(t: Thruster) -> dict[str, float]:
    return t.rudder or {}


def device_force(t: Thruster, omega: np.ndarray, delta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Body force [F_x, F_y] (N) of one thruster, (E.5)-(E.8); a tunnel gives [0, T]."""
    omega = np.asarray(omega, dtype=float)
    T = t.thrust(omega)
    if t.type != "propeller-rudder":
        return np.zeros_like(T), T
    r = _rudder(t)
    d = np.asarray(delta, dtype=float)
    ad = np.abs(d)
    fwd = omega >= 0
    L = np.where(fwd, T * (1 + r["k_Lw"] * omega) * (r["k_Ld1"] + r["k_Ld2"] * ad) * d, 0.0)
    D = np.where(fwd, T * (1 + r["k_Dw"] * omega) * (r["k_Dd1"] * ad + r["k_Dd2"] * d * d), 0.0)
    return T - D, L


def forward_forces(model: ActuatorModel, omega_hz: np.ndarray, delta_rad: np.ndarray) -> np.ndarray:
    """Device forces in extended-thrust layout (m x n), N, from set-points, (E.5)-(E.8)."""
    omega_hz = np.atleast_2d(np.asarray(omega_hz, dtype=float))
    delta_rad = np.atleast_2d(np.asarray(delta_rad, dtype=float))
    F = np.zeros((omega_hz.shape[0], model.n))
    for i, t in enumerate(model.thrusters):
        fx, fy = device_force(t, omega_hz[:, i], delta_rad[:, i])
        c = model.columns[i]
        if model.kinds[i] == ROTATABLE:
            F[:, c[0]], F[:, c[1]] = fx, fy
        else:
            F[:, c[0]] = fy
    return F


def forward_tau(model: ActuatorModel, omega_hz: np.ndarray, delta_rad: np.ndarray) -> np.ndarray:
    """Generalised force tau = B F (m x 3) produced by the set-points, (7.9) with (E.5)-(E.8)."""
    return forward_forces(model, omega_hz, delta_rad) @ model.B.T


def _omega_of_thrust(T: np.ndarray, t: Thruster) -> np.ndarray:
    """Inverse of (E.5): the shaft speed giving nominal thrust T."""
    return np.where(T >= 0, np.sqrt(np.maximum(T, 0.0) / t.k_Tp), -np.sqrt(np.maximum(-T, 0.0) / t.k_Tn))


def _delta_for_ratio(tb: np.ndarray, kL: np.ndarray, kD: np.ndarray, r: dict) -> tuple[np.ndarray, np.ndarray]:
    """Smallest positive root of (D.47)/(D.48) for ``tan beta = tb >= 0``.

    ``kL (c_L1 d + c_L2 d^2) = tb (1 - kD (c_D1 d + c_D2 d^2))``, i.e.
    ``a d^2 + b d - tb = 0`` with a = kL c_L2 + tb kD c_D2, b = kL c_L1 + tb kD c_D1.
    Returns (delta >= 0, ok) where ok is False if no real positive root exists.
    """
    a = kL * r["k_Ld2"] + tb * kD * r["k_Dd2"]
    b = kL * r["k_Ld1"] + tb * kD * r["k_Dd1"]
    disc = b * b + 4.0 * a * tb
    ok = (disc >= 0) & (b > 0)
    sq = np.sqrt(np.maximum(disc, 0.0))
    delta = np.where(ok, 2.0 * tb / np.where(ok, b + sq, 1.0), 0.0)  # stable form of (-b + sq) / (2a)
    return delta, ok


def inverse_device(t: Thruster, Fx: np.ndarray, Fy: np.ndarray, atol_N: float = 1e-12
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Set-points (omega [rev/s], delta [rad], limited, iterations) of one propeller-rudder
    pair producing [Fx, Fy] N, (D.48)-(D.49) with the sign cases of (E.5)-(E.7):

    * ``Fx < 0``: reverse thrust, rudder inactive (E.6)-(E.7): delta = 0, and a lateral
      force larger than ``atol_N`` cannot be produced (flagged ``limited``);
    * ``Fy = 0`` (within ``atol_N``): delta = 0, omega from (E.5);
    * otherwise delta from (D.48) with the sign of Fy, omega from (D.49), iterated.

    If the force angle needs more rudder than ``max_rudder_angle_deg`` the rudder is held
    at its limit, omega matches Fx, and the sample is flagged ``limited``.
    """
    r = _rudder(t)
    Fx = np.asarray(Fx, dtype=float)
    Fy = np.asarray(Fy, dtype=float)
    dmax = np.deg2rad(r["max_rudder_angle_deg"])
    lateral = np.abs(Fy) > atol_N
    rev = Fx < 0
    limited = rev & lateral
    use = lateral & ~rev
    sgn = np.where(Fy < 0, -1.0, 1.0)
    omega = _omega_of_thrust(np.where(use, 0.0, Fx), t)
    delta = np.zeros_like(Fx)
    its = 0
    if np.any(use):
        fx, ay = Fx[use], np.abs(Fy[use])
        tb = np.where(fx > 0, ay / np.where(fx > 0, fx, 1.0), np.inf)
        w = np.sqrt(np.hypot(fx, ay) / t.k_Tp)
        d = np.zeros_like(fx)
        lim = np.zeros(fx.shape, dtype=bool)
        # Each sample stops at its own first step with |w_new - w| / (1 + w_new) <= 1e-15 and
        # is frozen there, so its set-point does not depend on the other samples of the batch
        # (a batch-wide stop made the limit check at the 1e-12 slack flip between the
        # bisection's batch and the final one).
        active = np.ones(fx.shape, dtype=bool)
        for its in range(1, MAX_ITER + 1):
            kL, kD = 1 + r["k_Lw"] * w, 1 + r["k_Dw"] * w
            d_new, ok = _delta_for_ratio(np.where(np.isfinite(tb), tb, 0.0), kL, kD, r)
            lim_new = ~ok | (d_new > dmax) | ~np.isfinite(tb)
            d_new = np.where(lim_new, dmax, d_new)
            cd = 1.0 - kD * (r["k_Dd1"] * d_new + r["k_Dd2"] * d_new * d_new)  # (D.49): T = Fx / (1 - C_D kD)
            w_new = np.sqrt(np.maximum(fx, 0.0) / (t.k_Tp * np.maximum(cd, 1e-9)))
            conv = np.abs(w_new - w) / (1.0 + w_new) <= 1e-15
            d = np.where(active, d_new, d)
            lim = np.where(active, lim_new, lim)
            w = np.where(active, w_new, w)
            active &= ~conv
            if not np.any(active):
                break
        omega[use], delta[use] = w, sgn[use] * d
        limited[use] = lim
    return omega, delta, limited, its


def inverse_map(model: ActuatorModel, F: np.ndarray) -> SetPoints:
    """Set-points for device forces ``F`` (m x n, extended-thrust layout, N), (D.45)-(D.49).

    Does not apply shaft-speed limits (see :mod:`dpdesign.allocation.limits`); it never
    returns NaN for finite input.
    """
    F = np.atleast_2d(np.asarray(F, dtype=float))
    if F.ndim != 2 or F.shape[1] != model.n:
        raise ValueError(f"device forces must be (m, {model.n}); got shape {F.shape}")
    m = F.shape[0]
    omega = np.zeros((m, model.p))
    delta = np.zeros((m, model.p))
    limited = np.zeros((m, model.p), dtype=bool)
    its = 0
    for i, t in enumerate(model.thrusters):
        c = model.columns[i]
        if model.kinds[i] == ROTATABLE:
            atol = 1e-12 * model.F_max_N[i] + 1e-10 * np.hypot(F[:, c[0]], F[:, c[1]])
            omega[:, i], delta[:, i], limited[:, i], k = inverse_device(t, F[:, c[0]], F[:, c[1]], atol)
            its = max(its, k)
        else:
            omega[:, i] = _omega_of_thrust(F[:, c[0]], t)
    return SetPoints(omega_hz=omega, delta_rad=delta, rudder_limited=limited, iterations=its)


def max_force_angle_rad(t: Thruster, omega_hz: float | np.ndarray, n_delta: int = 4001) -> np.ndarray:
    """Largest force angle beta = atan2(L, T - D) reachable with |delta| <= max rudder angle
    at shaft speed omega >= 0, (E.6)-(E.8) (the rising branch of Fig. E.6's twisted sector)."""
    r = _rudder(t)
    w = np.atleast_1d(np.asarray(omega_hz, dtype=float))[:, None]
    d = np.linspace(0.0, np.deg2rad(r["max_rudder_angle_deg"]), n_delta)[None, :]
    CL = (1 + r["k_Lw"] * w) * (r["k_Ld1"] + r["k_Ld2"] * d) * d
    CD = (1 + r["k_Dw"] * w) * (r["k_Dd1"] * d + r["k_Dd2"] * d * d)
    beta = np.arctan2(CL, 1.0 - CD)
    # only the connected rising branch from delta = 0 counts (the inverse picks that root)
    rising = np.cumprod(np.diff(beta, axis=1, prepend=-1.0) > 0, axis=1).astype(bool)
    return np.max(np.where(rising, beta, 0.0), axis=1)


def inscribed_sector_deg(t: Thruster, n_omega: int = 201) -> float:
    """Half-width (deg) of the largest circular sector inscribed in the attainable force
    region of a propeller-rudder pair for 0 <= omega <= max_shaft_speed_hz (Fig. 7.4):
    the smallest, over shaft speed, of the largest reachable force angle."""
    if t.type != "propeller-rudder":
        raise ValueError(f"{t.name} has no rudder")
    w = np.linspace(0.0, t.max_shaft_speed_hz, n_omega)
    return float(np.rad2deg(np.min(max_force_angle_rad(t, w))))
