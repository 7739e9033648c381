"""Thruster failures in a scenario: what fails, when, how, and when the allocation learns of it.

A DP class 2 or 3 vessel must keep position after the worst-case single failure (IMO
MSC.1/Circ.1580), typically the loss of one switchboard or engine room: a redundancy group of
thrusters (:class:`~dpdesign.modelling.vessel.RedundancyGroup`).  A scenario's ``events`` list
states the failures of a run:

* at ``time_s`` the named thruster, or every thruster of the named redundancy group, fails in
  ``mode`` :attr:`FailureMode.ZERO` (its thrust drops to zero at once: a blackout of its
  switchboard) or :attr:`FailureMode.STUCK` (it holds the thrust and azimuth it had);
* the allocation learns of it ``detection_delay_s`` later (0 allowed): until then it still
  plans with the failed device, and the force that device was given is missing (ZERO) or wrong
  (STUCK); from then on it allocates over the remaining devices, with a stuck device's force as
  a known constant.

The physical effect is applied by the thruster bank of the simulator; this module holds the
typed events, their schedule on the time grid, and the transient metrics of a failure: the
largest position and heading excursion after the event, the time to return inside a stated
radius, the peak power per remaining thruster.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np

#: the default radius of the recovery metric, as a fraction of the vessel's length
RETURN_RADIUS_OF_LENGTH = 0.02


class FailureMode(str, Enum):
    """How a thruster fails."""

    #: thrust zero from the event on (loss of power)
    ZERO = "zero"
    #: thrust and azimuth frozen at their values at the event
    STUCK = "stuck"


@dataclass(frozen=True)
class FailureEvent:
    """One failure: ``target`` (a thruster's or a redundancy group's name) resolved to the
    thrusters it takes out, at ``time_s``, in ``mode``, known to the allocation after
    ``detection_delay_s``; ``return_radius_m`` is the radius of the recovery metric."""

    time_s: float
    target: str
    thrusters: tuple[str, ...]
    mode: FailureMode = FailureMode.ZERO
    detection_delay_s: float = 0.0
    return_radius_m: float = 1.0

    @property
    def detected_s(self) -> float:
        return self.time_s + self.detection_delay_s


@dataclass(frozen=True)
class FailureSchedule:
    """The events on the time grid of a run with thrusters ``names``: per event the step at which
    it acts on the plant and the step at which the allocation knows of it (the first grid point at
    or after each time)."""

    names: tuple[str, ...]
    events: tuple[FailureEvent, ...]
    step_s: float

    def _step(self, t: float) -> int:
        return math.ceil(t / self.step_s - 1e-9)

    @property
    def acts(self) -> tuple[int, ...]:
        return tuple(self._step(e.time_s) for e in self.events)

    @property
    def known(self) -> tuple[int, ...]:
        return tuple(self._step(e.detected_s) for e in self.events)



@dataclass(frozen=True)
class FailureTransient:
    """What a failure did to one run (after ``event.time_s`` to the end of the run).

    max_offset_m: the largest horizontal distance of the total position from the set-point.
    max_heading_err_deg: the largest heading error (wrapped).
    return_s: time from the event until the position is inside ``return_radius_m`` and stays
    there to the end of the run (0 when it never left; None when it does not return).
    peak_power_kW: per thruster still working after the event, the peak power after it.
    """

    event: FailureEvent
    max_offset_m: float
    max_heading_err_deg: float
    return_s: float | None
    peak_power_kW: dict[str, float]


def failure_transient(event: FailureEvent, t: np.ndarray, x: np.ndarray, y: np.ndarray, psi: np.ndarray,
                      eta_d: np.ndarray, power_kW: dict[str, np.ndarray]) -> FailureTransient:
    """The transient metrics of ``event`` from the series of one run (total position x, y m, psi
    rad, set-points eta_d (n, 3), power per thruster kW, all on the grid ``t``)."""
    i0 = int(np.searchsorted(t, event.time_s - 1e-9))
    sl = slice(i0, None)
    d = np.hypot(x[sl] - eta_d[sl, 0], y[sl] - eta_d[sl, 1])
    he = np.abs((psi[sl] - eta_d[sl, 2] + math.pi) % (2.0 * math.pi) - math.pi)
    outside = np.flatnonzero(d > event.return_radius_m)
    if outside.size == 0:
        ret: float | None = 0.0
    elif outside[-1] == d.size - 1:
        ret = None
    else:
        ret = float(t[i0 + outside[-1] + 1] - t[i0])
    peak = {n: float(np.nanmax(p[sl])) for n, p in power_kW.items() if n not in event.thrusters and p.size}
    return FailureTransient(event, float(np.max(d)) if d.size else 0.0,
                            float(np.rad2deg(np.max(he))) if he.size else 0.0, ret, peak)
