"""Plant-side thruster physics: shaft speeds and rudder angles follow their set-points with
rate limits, and produce the body force of (E.5)-(E.8) through the thrust configuration
(7.9): surge sum(T_i - D_i), sway sum(L_i) + T_bow, yaw sum(x_i F_y,i - y_i F_x,i).

Array-shaped: omega and delta are (p, B) for B runs advanced together
(:mod:`dpdesign.sim.kernel`), each thruster a contiguous row; the force is (3, B).  With the
float backend (``xp``, :mod:`dpdesign.core.backend`; one run) omega and delta are lists of p
floats, the set-points too, and the force a (3, 1) array.  Each device's force is the
allocation's forward model :func:`dpdesign.allocation.mapping.device_forces` (one formula);
:func:`dpdesign.allocation.mapping.forward_tau` sums it through the columns of B (7.9), the
tests compare the two sums.  Parameters come
from the vessel spec's ``thrusters``; rate limits (rev/s per s, rad/s) from the scenario.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.allocation.mapping import DeviceConstants, device_forces
from dpdesign.core.backend import ARRAYS
from dpdesign.modelling.vessel import Vessel


@dataclass(frozen=True)
class RateLimits:
    """Slew-rate limits: shaft speed (rev/s^2) and rudder angle (rad/s); inf = none."""

    shaft_hz_per_s: float = float("inf")
    rudder_rad_s: float = float("inf")


def thruster_parameters(vessel: Vessel) -> list[tuple]:
    """Per thruster: (has rudder, x m, y m, k_Tp, k_Tn, k_Lw, k_Ld1, k_Ld2, k_Dw, k_Dd1, k_Dd2,
    max shaft speed rev/s, max rudder angle rad), the constants of (E.5)-(E.8)."""
    out = []
    for t in vessel.thrusters:
        r = t.rudder or {}
        out.append((t.type == "propeller-rudder", float(t.position_m[0]), float(t.position_m[1]),
                    t.k_Tp, t.k_Tn, r.get("k_Lw", 0.0), r.get("k_Ld1", 0.0), r.get("k_Ld2", 0.0),
                    r.get("k_Dw", 0.0), r.get("k_Dd1", 0.0), r.get("k_Dd2", 0.0),
                    t.max_shaft_speed_hz, np.deg2rad(r.get("max_rudder_angle_deg", 0.0))))
    return out


class ThrusterBank:
    """Actuator states omega (p, B) rev/s and delta (p, B) rad of B runs, with rate-limited tracking."""

    def __init__(self, vessel: Vessel, limits: RateLimits, B: int = 1, xp=ARRAYS):
        if not vessel.thrusters:
            raise ValueError(f"vessel {vessel.name!r} has no thrusters")
        self.names = tuple(t.name for t in vessel.thrusters)
        self.p = len(vessel.thrusters)
        self._par = thruster_parameters(vessel)
        self._devs = tuple(DeviceConstants(t) for t in vessel.thrusters)
        self.wmax = np.array([t.max_shaft_speed_hz for t in vessel.thrusters])
        self.limits = limits
        self.xp = xp
        self.omega = xp.unbatch(np.zeros((self.p, B)))
        self.delta = xp.unbatch(np.zeros((self.p, B)))

    def track(self, omega_sp: np.ndarray, delta_sp: np.ndarray, h: float) -> None:
        """Move the actuators toward the set-points (p, B) for ``h`` seconds (rate and range limits)."""
        dw, dd = self.limits.shaft_hz_per_s * h, self.limits.rudder_rad_s * h
        lo, hi = self.xp.minimum, self.xp.maximum
        omega, delta = self.omega.copy(), self.delta.copy()
        for i, par in enumerate(self._par):
            w = lo(hi(omega_sp[i], -par[11]), par[11])
            e = w - omega[i]
            omega[i] = omega[i] + lo(hi(e, -dw), dw)
            if par[0]:
                d = lo(hi(delta_sp[i], -par[12]), par[12])
                e = d - delta[i]
                delta[i] = delta[i] + lo(hi(e, -dd), dd)
        self.omega, self.delta = omega, delta

    def tau(self) -> np.ndarray:
        """Body force (3, B) (surge N, sway N, yaw N m) of the present actuator states, (E.5)-(E.8)
        (:func:`~dpdesign.allocation.mapping.device_forces`), (7.9)."""
        X = Y = N = 0.0
        for i, (par, dev) in enumerate(zip(self._par, self._devs)):
            fx, fy = device_forces(dev, self.omega[i], self.delta[i], self.xp)
            lx, ly = par[1], par[2]
            X = X + fx
            Y = Y + fy
            N = N + (lx * fy - ly * fx)
        return self.xp.batch((X, Y, N))

    def reset(self, idx: np.ndarray) -> None:
        """Stop the thrusters of runs ``idx`` (after a divergence)."""
        self.omega[:, idx] = 0.0
        self.delta[:, idx] = 0.0
