"""Plant-side thruster physics: shaft speeds and rudder angles follow their set-points with
rate limits, and produce the body force of (E.5)-(E.8) through the thrust configuration
(7.9): surge sum(T_i - D_i), sway sum(L_i) + T_bow, yaw sum(x_i F_y,i - y_i F_x,i).

Written in plain floats for the time loop; :func:`dpdesign.allocation.mapping.forward_tau`
is the independent (vectorised) implementation the tests compare it with.  Parameters come
from the vessel spec's ``thrusters``; rate limits (rev/s per s, rad/s) from the scenario.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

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
    """Actuator states (omega_i rev/s, delta_i rad) with rate-limited tracking."""

    def __init__(self, vessel: Vessel, limits: RateLimits):
        if not vessel.thrusters:
            raise ValueError(f"vessel {vessel.name!r} has no thrusters")
        self.names = tuple(t.name for t in vessel.thrusters)
        self.p = len(vessel.thrusters)
        self._par = thruster_parameters(vessel)
        self.limits = limits
        self.omega = [0.0] * self.p
        self.delta = [0.0] * self.p

    def track(self, omega_sp, delta_sp, h: float) -> None:
        """Move the actuators toward the set-points for ``h`` seconds (rate and range limits)."""
        dw, dd = self.limits.shaft_hz_per_s * h, self.limits.rudder_rad_s * h
        for i, par in enumerate(self._par):
            w = min(max(float(omega_sp[i]), -par[11]), par[11])
            e = w - self.omega[i]
            self.omega[i] += min(max(e, -dw), dw)
            if par[0]:
                d = min(max(float(delta_sp[i]), -par[12]), par[12])
                e = d - self.delta[i]
                self.delta[i] += min(max(e, -dd), dd)

    def tau(self) -> tuple[float, float, float]:
        """Body force (surge N, sway N, yaw N m) of the present actuator states, (E.5)-(E.8), (7.9)."""
        X = Y = N = 0.0
        for i, par in enumerate(self._par):
            rud, lx, ly, kTp, kTn, kLw, kL1, kL2, kDw, kD1, kD2 = par[:11]
            w = self.omega[i]
            T = kTp * w * w if w >= 0 else -kTn * w * w
            if rud:
                fx, fy = T, 0.0
                if w >= 0:
                    d = self.delta[i]
                    ad = abs(d)
                    fy = T * (1 + kLw * w) * (kL1 + kL2 * ad) * d
                    fx = T - T * (1 + kDw * w) * (kD1 * ad + kD2 * d * d)
            else:
                fx, fy = 0.0, T
            X += fx
            Y += fy
            N += lx * fy - ly * fx
        return X, Y, N
