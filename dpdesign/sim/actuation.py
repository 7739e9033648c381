"""The actuator side of the closed loop: an *actuator bank* turns the commanded force tau_c into
the force the plant receives, for B runs at once (:mod:`dpdesign.sim.kernel`; one run is B = 1).

The interface (:class:`ActuatorBank`), as the kernel calls it:

* ``names`` -- the thrusters' names (``()`` for none);
* ``command(tau_c, k)`` -- a new demand tau_c (3, B) [surge N, sway N, yaw N m] at the control
  step of base step ``k`` (allocation, set-points); held until the next call;
* ``track(h)`` -- advance the devices over one base step of ``h`` s toward their set-points;
* ``tau() -> (3, B)`` -- the body force of the devices' present state (held over the step);
* ``record() -> dict[str, (B,) array]`` -- the per-device columns logged at every step (e.g.
  ``omega_<name>``, ``delta_<name>``); always the same keys, :attr:`columns`;
* ``capability(window) -> (utilisation, saturated)`` -- from a window of recorded columns
  (``{column: (m, B)}``): each device's thrust utilisation T_i / T_max,i and whether it is at
  its limit, both (m, p, B); the campaign's capability metrics use them;
* ``power(window) -> (m, p, B)`` -- each device's power proxy (Fig. 7.15: P ~ |n|^3);
* ``reset(idx)`` -- restart the runs ``idx`` (B-index array) at rest (after a divergence);
* ``meta() -> dict`` -- what the result records about the bank.

Implementations:

* :class:`IdealActuation`: tau = tau_c exactly, no devices (the linear-plant tests and
  design-model runs).
* :class:`RudderAllocation`: the thrust allocation of chapter 7 (:mod:`dpdesign.allocation`:
  force allocation 7.3.6, 7.4.2, inverse map (D.45)-(D.49), limits) feeding the rate-limited
  shaft speeds and rudder angles of :class:`~.thrusters.ThrusterBank` ((E.5)-(E.8)); with the
  float backend (``xp``, :mod:`dpdesign.core.backend`; one run) the bank's states are floats and
  ``record`` gives floats.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from dpdesign.allocation.allocator import ThrustAllocator
from dpdesign.allocation.force import AllocationSettings
from dpdesign.core.backend import ARRAYS, FLOATS
from dpdesign.modelling.vessel import Vessel
from dpdesign.sim.thrusters import RateLimits, ThrusterBank

#: a thruster counts as saturated when |omega| >= SATURATED * omega_max
SATURATED = 0.999

class ActuatorBank(Protocol):
    """An actuator bank of B runs (module docstring)."""

    names: tuple[str, ...]
    columns: tuple[str, ...]

    def command(self, tau_c: np.ndarray, k: int) -> None: ...

    def track(self, h: float) -> None: ...

    def tau(self) -> np.ndarray: ...

    def record(self) -> dict[str, np.ndarray]: ...

    def capability(self, window: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]: ...

    def power(self, window: dict[str, np.ndarray]) -> np.ndarray: ...

    def reset(self, idx: np.ndarray) -> None: ...

    def meta(self) -> dict: ...


class IdealActuation:
    """Produces exactly the commanded force (no devices)."""

    names: tuple[str, ...] = ()
    columns: tuple[str, ...] = ()

    def __init__(self, B: int = 1):
        self._tau = np.zeros((3, B))

    def command(self, tau_c: np.ndarray, k: int) -> None:
        self._tau = np.array(tau_c, dtype=float)

    def track(self, h: float) -> None:
        pass

    def tau(self) -> np.ndarray:
        return self._tau

    def record(self) -> dict[str, np.ndarray]:
        return {}

    def capability(self, window):
        m, B = next(iter(window.values())).shape if window else (0, self._tau.shape[1])
        return np.zeros((m, 0, B)), np.zeros((m, 0, B), dtype=bool)

    def power(self, window):
        return self.capability(window)[0]

    def reset(self, idx: np.ndarray) -> None:
        self._tau[:, idx] = 0.0

    def meta(self) -> dict:
        return {"allocation": type(self).__name__}


class RudderAllocation:
    """Chapter-7 allocation (:class:`ThrustAllocator`) and rate-limited thrusters of B runs."""

    def __init__(self, vessel: Vessel, settings: AllocationSettings, limits: RateLimits, B: int = 1, xp=ARRAYS):
        self.allocator = ThrustAllocator(vessel, settings)
        self.bank = ThrusterBank(vessel, limits, B, xp)
        self.names = self.bank.names
        self.p = self.bank.p
        self.columns = tuple(f"omega_{x}" for x in self.names) + tuple(f"delta_{x}" for x in self.names)
        self.wmax = self.bank.wmax
        self._omega_sp = xp.unbatch(np.zeros((self.p, B)))
        self._delta_sp = xp.unbatch(np.zeros((self.p, B)))

    def command(self, tau_c: np.ndarray, k: int) -> None:
        """Set-points of the demands (3, B) by the allocator's one pipeline
        (:meth:`ThrustAllocator.run`): on floats for one run, on (B,) arrays for a batch."""
        xp = self.bank.xp
        if xp is FLOATS:
            X, Y, N = np.asarray(tau_c, dtype=float)[:, 0].tolist()
            r = self.allocator.run(X, Y, N, FLOATS, produce=False)
            self._omega_sp, self._delta_sp = r["omega"], r["delta"]
        else:
            self._omega_sp, self._delta_sp = self.allocator.setpoints(tau_c)

    def track(self, h: float) -> None:
        self.bank.track(self._omega_sp, self._delta_sp, h)

    def tau(self) -> np.ndarray:
        return self.bank.tau()

    def record(self) -> dict[str, np.ndarray]:
        return dict(zip(self.columns, (*self.bank.omega, *self.bank.delta)))

    def _omega(self, window: dict[str, np.ndarray]) -> np.ndarray:
        return np.stack([window[f"omega_{x}"] for x in self.names], axis=1)       # (m, p, B)

    def capability(self, window):
        """Thrust utilisation (omega_i / omega_max,i)^2 (T ~ omega^2 of (E.5)) and |omega_i| >=
        SATURATED omega_max,i, each (m, p, B)."""
        ws = np.abs(self._omega(window)) / self.wmax[None, :, None]
        return ws * ws, ws >= SATURATED

    def power(self, window):
        """|omega_i|^3 (m, p, B), the shaft power up to a constant (7.4.2, Fig. 7.15)."""
        return np.abs(self._omega(window)) ** 3

    def reset(self, idx: np.ndarray) -> None:
        self.bank.reset(idx)
        self._omega_sp = self._omega_sp.copy()
        self._delta_sp = self._delta_sp.copy()
        self._omega_sp[:, idx] = 0.0
        self._delta_sp[:, idx] = 0.0

    def meta(self) -> dict:
        return {"allocation": type(self).__name__, "single_allocations": int(self.allocator.n_per_demand)}
