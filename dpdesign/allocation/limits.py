"""Thrust magnitude and rudder limits (not treated by the thesis, Assumption 2 of 7.3).

Strategy (documented, deterministic, never NaN, never outside the limits):

1. allocate ``tau_c`` (7.3.6) and map it to set-points (D.45)-(D.49);
2. a sample is *within limits* when every |omega_i| <= max_shaft_speed_hz (relative
   slack 1e-12) and the force allocation found a feasible point;
3. otherwise the yaw moment is kept first: the largest ``s`` in [0, 1] with
   ``[s X, s Y, N]`` within limits is found by bisection; if even ``[0, 0, N]`` is
   not, the largest ``s'`` with ``[0, 0, s' N]`` (``tau = 0`` is always within limits);
4. the rudder angle never exceeds max_rudder_angle_deg: where a force angle needs
   more (a sector wider than the inscribed one, :func:`~dpdesign.allocation.mapping.inscribed_sector_deg`)
   the inverse mapping holds the rudder at its limit and flags ``rudder_limited``.

Bisection keeps a feasible lower end, so the returned set-points are always within
the limits; its bracket is below 2^-50 of the demand.  The produced force (forward
model (E.5)-(E.8)) and the scale factors are reported.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.allocation.actuators import ActuatorModel
from dpdesign.allocation.mapping import SetPoints

BISECTION_STEPS = 50


@dataclass(frozen=True)
class LimitCheck:
    """Per-sample limit diagnostics: ``ok`` (m,), and per device ``omega_excess`` (m x p),
    |omega| / max_shaft_speed_hz (> 1 means over the limit)."""

    ok: np.ndarray
    omega_ratio: np.ndarray


def check_limits(model: ActuatorModel, sp: SetPoints, force_ok: np.ndarray) -> LimitCheck:
    """Shaft-speed limits of the vessel spec against set-points ``sp``."""
    wmax = np.array([t.max_shaft_speed_hz for t in model.thrusters])
    ratio = np.abs(sp.omega_hz) / wmax[None, :]
    return LimitCheck(ok=np.all(ratio <= 1.0 + 1e-12, axis=1) & force_ok, omega_ratio=ratio)


def bisect_scale(feasible, lo: np.ndarray, hi: np.ndarray, steps: int = BISECTION_STEPS) -> np.ndarray:
    """Largest s in [lo, hi] per sample with ``feasible(s)`` true, by bisection; requires
    ``feasible(lo)`` true and returns a value where it holds (``feasible`` is vectorised)."""
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        ok = feasible(mid)
        lo = np.where(ok, mid, lo)
        hi = np.where(ok, hi, mid)
    return lo
