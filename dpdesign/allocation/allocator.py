"""Thrust allocation from commanded force to set-points: force allocation (7.3.6,
7.4.2), inverse mapping (D.45)-(D.49), limits (:mod:`dpdesign.allocation.limits`).

>>> alloc = ThrustAllocator(load_vessel("specs/vessels/cybership2.yaml"))   # doctest: +SKIP
>>> res = alloc.allocate(tau_c)   # tau_c: (m, 3) [surge N, sway N, yaw N m]   # doctest: +SKIP
>>> one = alloc.allocate_one((0.5, 0.1, 0.02))   # one control step, plain floats   # doctest: +SKIP
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dpdesign.allocation.actuators import ActuatorModel, actuator_model
from dpdesign.allocation.fast import SingleForce, SinglePoint, SingleSampleAllocator
from dpdesign.allocation.force import AllocationSettings, ForceAllocation, SectorAllocator, active_rudders, demand_array
from dpdesign.allocation.limits import bisect_scale, check_limits
from dpdesign.allocation.mapping import SetPoints, forward_tau, inscribed_sector_deg, inverse_map
from dpdesign.modelling.vessel import Vessel


@dataclass(frozen=True)
class AllocationResult:
    """Set-points and diagnostics for m demands.

    tau_c: the demands (m x 3); tau_allocated: the demand actually allocated after
    limit handling; tau_produced: B F(omega, delta) through the forward model (E.5)-(E.8).
    omega_hz (m x p) shaft speeds, rev/s; delta_rad (m x p) rudder angles.
    saturated: (m,) a limit changed the demand (scale < 1) or held a rudder.
    scale_xy, scale_yaw: factors applied to (surge, sway) and yaw (limits strategy).
    rudder_limited: (m,) a rudder was held at max_rudder_angle_deg.
    rudder: (m,) index of the thruster whose rudder was used (7.4.2), -1 for none.
    force: the :class:`~dpdesign.allocation.force.ForceAllocation` of tau_allocated.
    """

    tau_c: np.ndarray
    tau_allocated: np.ndarray
    tau_produced: np.ndarray
    omega_hz: np.ndarray
    delta_rad: np.ndarray
    saturated: np.ndarray
    scale_xy: np.ndarray
    scale_yaw: np.ndarray
    rudder_limited: np.ndarray
    rudder: np.ndarray
    names: tuple[str, ...]
    force: ForceAllocation = field(repr=False)


class ThrustAllocator:
    """Allocation for one vessel: everything from the vessel spec and the settings.

    ``alpha_max_deg`` per rudder: ``settings.alpha_max_deg`` or, if ``None``, the sector
    inscribed in the attainable region at the rudder limit (Fig. 7.4).
    """

    def __init__(self, vessel: Vessel, settings: AllocationSettings | None = None):
        self.settings = settings or AllocationSettings()
        self.model: ActuatorModel = actuator_model(vessel)
        self.alpha_max_deg = {k: (self.settings.alpha_max_deg if self.settings.alpha_max_deg is not None
                                  else inscribed_sector_deg(self.model.thrusters[k]))
                              for k in self.model.sector_devices}
        self.rudders = active_rudders(self.model, self.settings)
        self.force = SectorAllocator(self.model, self.settings,
                                     {k: np.deg2rad(a) for k, a in self.alpha_max_deg.items()})
        self.single = SingleSampleAllocator(self.force)

    def allocate_one(self, tau_c) -> SinglePoint:
        """One demand [surge N, sway N, yaw N m] (any sequence of 3 finite numbers): the same
        set-points as one row of :meth:`allocate`, computed with plain floats (fast path for
        a simulator's control step, :mod:`dpdesign.allocation.fast`)."""
        return self.single.allocate(tau_c)

    def allocate_force_one(self, tau_c) -> SingleForce:
        """Force allocation only (7.3.6, 7.4.2) of one demand, plain floats; the same as one
        row of ``self.force.allocate``."""
        return self.single.force(tau_c)

    def map_demands(self, tau: np.ndarray) -> tuple[ForceAllocation, SetPoints, np.ndarray]:
        """Force allocation, inverse map and limit check of the demands ``tau`` (no scaling)."""
        fa = self.force.allocate(tau)
        sp = inverse_map(self.model, fa.F_N)
        return fa, sp, check_limits(self.model, sp, fa.ok).ok

    def allocate(self, tau_c: np.ndarray) -> AllocationResult:
        """Allocate a time series of demands (m x 3) [surge N, sway N, yaw N m]."""
        tau_c = demand_array(tau_c)
        m = tau_c.shape[0]
        s_xy, s_n = np.ones(m), np.ones(m)
        _, _, ok = self.map_demands(tau_c)
        bad = np.flatnonzero(~ok)
        if bad.size:
            T = tau_c[bad]

            def feas_xy(s):
                return self.map_demands(np.column_stack([s * T[:, 0], s * T[:, 1], T[:, 2]]))[2]

            yaw_ok = feas_xy(np.zeros(len(bad)))
            sxy = np.zeros(len(bad))
            if np.any(yaw_ok):
                idx = np.flatnonzero(yaw_ok)
                T1 = T[idx]
                sxy[idx] = bisect_scale(
                    lambda s: self.map_demands(np.column_stack([s * T1[:, 0], s * T1[:, 1], T1[:, 2]]))[2],
                    np.zeros(len(idx)), np.ones(len(idx)))
            sn = np.ones(len(bad))
            if np.any(~yaw_ok):
                idx = np.flatnonzero(~yaw_ok)
                T2 = T[idx]
                sn[idx] = bisect_scale(
                    lambda s: self.map_demands(np.column_stack([0 * s, 0 * s, s * T2[:, 2]]))[2],
                    np.zeros(len(idx)), np.ones(len(idx)))
            s_xy[bad], s_n[bad] = sxy, sn
        tau_a = tau_c * np.column_stack([s_xy, s_xy, s_n])
        fa, sp, ok = self.map_demands(tau_a)
        # A sample the bisection left exactly at its boundary (the 1e-12 slack of the limit
        # check, or a rudder-selection tie of 7.4.2) can flip when it is evaluated again in
        # another batch: the force step's sums round differently with the batch size (~1e-15).
        # Such samples are stepped back from the boundary, 2^-40 (~1e-12) of the scale first,
        # 16 times more each round, and the whole batch is evaluated again.
        step = 2.0 ** -40
        for _ in range(8):
            if np.all(ok):
                break
            flip = np.flatnonzero(~ok)
            on_xy = s_xy[flip] > 0
            s_xy[flip[on_xy]] *= 1.0 - step
            s_n[flip[~on_xy]] *= 1.0 - step
            step *= 16.0
            tau_a = tau_c * np.column_stack([s_xy, s_xy, s_n])
            fa, sp, ok = self.map_demands(tau_a)
        if not np.all(ok):  # pragma: no cover - bisection invariant
            raise ArithmeticError("limit handling left samples outside the limits")
        limited = np.any(sp.rudder_limited, axis=1)
        # the limit check allows a relative slack of 1e-12; clip so that no set-point is ever
        # outside the spec's limits (the produced force is computed from the clipped values)
        wmax = np.array([t.max_shaft_speed_hz for t in self.model.thrusters])
        omega = np.clip(sp.omega_hz, -wmax[None, :], wmax[None, :])
        return AllocationResult(
            tau_c=tau_c, tau_allocated=tau_a, tau_produced=forward_tau(self.model, omega, sp.delta_rad),
            omega_hz=omega, delta_rad=sp.delta_rad,
            saturated=(s_xy < 1) | (s_n < 1) | limited, scale_xy=s_xy, scale_yaw=s_n,
            rudder_limited=limited, rudder=fa.device, names=self.model.names, force=fa)


def allocate(vessel: Vessel, tau_c: np.ndarray, settings: AllocationSettings | None = None) -> AllocationResult:
    """Vectorised thrust allocation of a whole time series (m x 3) for ``vessel``."""
    return ThrustAllocator(vessel, settings).allocate(tau_c)
