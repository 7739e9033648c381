"""Allocation in the loop: commanded force tau_c -> actuator set-points (omega, delta).

* :class:`IdealActuation`: tau = tau_c exactly, no thrusters (the linear-plant tests and
  design-model runs).
* :class:`AllocatedActuation`: the thrust allocation of :mod:`dpdesign.allocation`
  (7.3.6, 7.4.2, (D.45)-(D.49)) feeding the rate-limited :class:`~.thrusters.ThrusterBank`.
  It calls ``ThrustAllocator.allocate_one(tau)`` when the allocation package provides it
  and otherwise the vectorised ``allocate`` on a 1 x 3 demand (same result, slower).
"""

from __future__ import annotations

import numpy as np

from dpdesign.allocation.allocator import ThrustAllocator
from dpdesign.allocation.force import AllocationSettings
from dpdesign.modelling.vessel import Vessel
from dpdesign.sim.thrusters import RateLimits, ThrusterBank


class IdealActuation:
    """Produces exactly the commanded force."""

    names: tuple[str, ...] = ()
    p = 0

    def __init__(self):
        self._tau = (0.0, 0.0, 0.0)

    def command(self, tau_c: np.ndarray) -> None:
        self._tau = (float(tau_c[0]), float(tau_c[1]), float(tau_c[2]))

    def track(self, h: float) -> None:
        pass

    def tau(self) -> tuple[float, float, float]:
        return self._tau

    def state(self) -> tuple[list, list]:
        return [], []


class AllocatedActuation:
    """ThrustAllocator set-points tracked by rate-limited thrusters."""

    def __init__(self, vessel: Vessel, settings: AllocationSettings, limits: RateLimits):
        self.allocator = ThrustAllocator(vessel, settings)
        self.bank = ThrusterBank(vessel, limits)
        self.names, self.p = self.bank.names, self.bank.p
        self._one = getattr(self.allocator, "allocate_one", None)
        self._omega_sp = np.zeros(self.p)
        self._delta_sp = np.zeros(self.p)
        self.fast_path = self._one is not None

    def command(self, tau_c: np.ndarray) -> None:
        if self._one is not None:
            res = self._one(np.asarray(tau_c, dtype=float))
            self._omega_sp = np.asarray(res.omega_hz, dtype=float).reshape(-1)
            self._delta_sp = np.asarray(res.delta_rad, dtype=float).reshape(-1)
        else:
            res = self.allocator.allocate(np.asarray(tau_c, dtype=float)[None, :])
            self._omega_sp, self._delta_sp = res.omega_hz[0], res.delta_rad[0]

    def track(self, h: float) -> None:
        self.bank.track(self._omega_sp, self._delta_sp, h)

    def tau(self) -> tuple[float, float, float]:
        return self.bank.tau()

    def state(self) -> tuple[list, list]:
        return self.bank.omega, self.bank.delta
