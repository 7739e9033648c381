"""The actuator bank of a vessel with thrust-level devices (azimuths, tunnels given in thrust,
plain main propellers): the per-step constrained allocation of
:class:`~dpdesign.allocation.thrust_level.ThrustLevelAllocator` feeding the devices of
:class:`~dpdesign.sim.devices.DeviceBank`, with the scenario's failure events
(:mod:`dpdesign.sim.failures`), for B runs at once.  It implements the kernel's actuator-bank
interface (:mod:`dpdesign.sim.actuation`).

Per control step the allocation plans from the devices' present thrust and angle (the thruster
feedback a DP system reads), over the control period: thrust and azimuth-rate windows, sectors,
power caps, losses.  A failure acts on the device at its time (:meth:`DeviceBank.fail`); the
allocation learns of it ``detection_delay_s`` later: from then on it plans without a device that
failed to zero, and with a stuck device's force as a known constant.

An allocation step that no solver can verify is never used: the batch is re-done member by member,
and a member still without a verified allocation holds its previous set-points for that step (both
counted in the run's metadata, ``allocation_batch_retries``, ``allocations_held_unverified``).

Logged per device and step (the run CSV's columns): ``thrust_<name>`` the delivered thrust after
losses, N (signed along a fixed device's axis: a tunnel's positive towards starboard; >= 0 along a
rotatable device's force direction), ``azimuth_<name>`` for rotatable devices (pod angle, deg,
body frame, 0 = ahead, positive towards starboard), ``power_<name>`` kW
(P = P_rated (|T| / T_rated)^1.5, NaN without a rating) and ``load_<name>`` the thrust
utilisation |T| / T_cap (T before losses, T_cap the power-limited maximum).
"""

from __future__ import annotations

import numpy as np

from dpdesign.allocation.thrust_level import ThrustLevelAllocator, ThrustLevelResult
from dpdesign.core.errors import NumericalError
from dpdesign.modelling.vessel import Vessel
from dpdesign.sim.devices import DeviceBank
from dpdesign.sim.failures import FailureEvent, FailureMode, FailureSchedule

#: a device counts as saturated when its thrust utilisation is at least this
SATURATED = 0.999


def thrust_level_vessel(vessel: Vessel) -> bool:
    """True when every thruster of the vessel is a thrust-level device (this bank applies)."""
    return bool(vessel.thrusters) and all(t.thrust_level for t in vessel.thrusters)


class ThrustLevelActuation:
    """Allocation and thrust-level devices of B runs; ``events[b]`` are run b's failures."""

    def __init__(self, vessel: Vessel, step_s: float, control_period_s: float, B: int = 1,
                 events: list[tuple[FailureEvent, ...]] | None = None):
        self.allocator = ThrustLevelAllocator(vessel)
        self.devices = DeviceBank(tuple(vessel.thrusters), B)
        self.names = self.devices.names
        self.p, self.B = self.devices.p, B
        self.dt = control_period_s
        rot = [t.rotatable for t in vessel.thrusters]
        self.columns = (tuple(f"thrust_{x}" for x in self.names)
                        + tuple(f"azimuth_{x}" for x, r in zip(self.names, rot) if r)
                        + tuple(f"power_{x}" for x in self.names) + tuple(f"load_{x}" for x in self.names))
        self._rot = np.flatnonzero(rot)
        self._rev_div = np.where(self.devices.rev > 0.0, self.devices.rev, 1.0)
        ev = events if events is not None else [()] * B
        if len(ev) != B:
            raise ValueError(f"{len(ev)} event lists for {B} runs")
        self.schedules = [FailureSchedule(self.names, tuple(e), step_s) for e in ev]
        #: per run, (step, event) still to act on the devices / to be known to the allocation
        self._to_act = [sorted(zip(s.acts, s.events), key=lambda x: x[0]) for s in self.schedules]
        self._to_know = [sorted(zip(s.known, s.events), key=lambda x: x[0]) for s in self.schedules]
        self.has_events = any(s.events for s in self.schedules)
        #: what the allocation knows: failed (not available) and stuck, per (member, device)
        self.known_failed = np.zeros((B, self.p), dtype=bool)
        self.known_stuck = np.zeros((B, self.p), dtype=bool)
        self._k = 0
        self._warm: ThrustLevelResult | None = None
        self._speed: np.ndarray | None = None
        self.n_saturated = 0
        self.n_steps = 0
        #: batch steps re-done member by member, and member steps without a verified allocation (set-points held)
        self.n_batch_retries = 0
        self.n_failed = 0

    # ------------------------------------------------------------------ failures
    def _act(self, k: int) -> None:
        """The failures of step k act on the devices (before the interval [t_k, t_k+1))."""
        for b, todo in enumerate(self._to_act):
            while todo and todo[0][0] <= k:
                e = todo.pop(0)[1]
                m = np.zeros(self.B, dtype=bool)
                m[b] = True
                self.devices.fail(tuple(self.names.index(n) for n in e.thrusters), e.mode, m)

    def _know(self, k: int) -> None:
        """The allocation learns of the failures detected by step k."""
        for b, todo in enumerate(self._to_know):
            while todo and todo[0][0] <= k:
                e = todo.pop(0)[1]
                for n in e.thrusters:
                    known = self.known_stuck if e.mode is FailureMode.STUCK else self.known_failed
                    known[b, self.names.index(n)] = True

    # ------------------------------------------------------------------ the interface
    def command(self, tau_c: np.ndarray, k: int) -> None:
        self._k = k
        if self.has_events:
            self._know(k)
        dev = self.devices
        avail = ~self.known_failed
        stuck = self.known_stuck & avail
        tc = np.asarray(tau_c, dtype=float)
        if self.B > 1:
            try:
                r = self.allocator.step_batch(tc.T, dev.T.T, dev.alpha.T, self.dt,
                                              available=avail if self.has_events else None,
                                              stuck=stuck if stuck.any() else None, warm=self._warm)
            except NumericalError:      # a member the batch path could not verify: member by member
                self.n_batch_retries += 1
                r = None
            if r is not None:
                self._warm = r
                self.n_saturated += int(np.count_nonzero(r.saturated))
                self.n_steps += self.B
                dev.set_points(r.T_N.T, r.alpha_deg.T)
                return
            self._warm = None
        T_sp, a_sp = dev.T_sp.copy(), dev.alpha_sp.copy()
        for b in range(self.B):        # the per-member path (scalar arithmetic): the cheaper one for one run
            try:
                r = self.allocator.step(tc[:, b], dev.T[:, b], dev.alpha[:, b], self.dt,
                                        available=avail[b] if self.has_events else None,
                                        stuck=stuck[b] if stuck[b].any() else None,
                                        warm=self._warm if self.B == 1 else None)
            except NumericalError:      # no verified allocation: the set-points of the last step are held
                self.n_failed += 1
                continue
            if self.B == 1:
                self._warm = r
            self.n_saturated += int(np.count_nonzero(r.saturated))
            T_sp[:, b], a_sp[:, b] = r.T_N[0], r.alpha_deg[0]
        self.n_steps += self.B
        dev.set_points(T_sp, a_sp)

    def track(self, h: float) -> None:
        if self.has_events:
            self._act(self._k)
        self.devices.track(h)
        self._k += 1

    def inflow(self, speed_m_s: np.ndarray) -> None:
        """The speed through the water |u - u_c| of each run (B,), m/s, for the speed-loss tables."""
        self._speed = np.abs(np.asarray(speed_m_s, dtype=float))

    def tau(self) -> np.ndarray:
        return self.devices.forces(self._speed)[2]

    def record(self) -> dict[str, np.ndarray]:
        dev = self.devices
        F = dev.delivered_cached(self._speed)
        load = np.abs(dev.T) / np.where(dev.T >= 0.0, dev.cap, self._rev_div)
        # the columns in self.columns order (thrust, azimuth, power, load), rows of one array
        return dict(zip(self.columns, np.concatenate((F, dev.alpha[self._rot], dev.power_kW(), load))))

    def _stack(self, window: dict[str, np.ndarray], prefix: str) -> np.ndarray:
        return np.stack([window[f"{prefix}_{x}"] for x in self.names], axis=1)       # (m, p, B)

    def capability(self, window):
        """Thrust utilisation |T| / T_cap per device and whether it is at its cap, each (m, p, B)."""
        u = self._stack(window, "load")
        return u, u >= SATURATED

    def power(self, window):
        """Power per device, kW (m, p, B), from the thrust-power relation of the vessel file."""
        return np.nan_to_num(self._stack(window, "power"), nan=0.0)

    def reset(self, idx: np.ndarray) -> None:
        self.devices.reset(idx)
        self._warm = None

    def meta(self) -> dict:
        return {"allocation": type(self).__name__, "allocation_solver": self.allocator.solver_name,
                "saturated_allocations": int(self.n_saturated), "allocations": int(self.n_steps),
                "allocation_batch_retries": int(self.n_batch_retries),
                "allocations_held_unverified": int(self.n_failed),
                "power_unit": "kW"}
