"""Batched runs for a capability campaign: B runs of one vessel and one design advanced
together by the one simulator kernel (:mod:`dpdesign.sim.kernel`), the metrics accumulated per
window so that nothing of length n is kept unless the series are asked for.

The members of a batch differ only in what a capability campaign sweeps: the seed, the sea
state (H_s, T_p, direction), the drift coefficients, the current and the wind.  Everything
else (vessel, plant, timing, duration, sensors, estimator, controller, reference, allocation)
must be the same; :func:`simulate_batch` refuses a batch that mixes them.  A member's
trajectory is the single run's of the same seed (:func:`dpdesign.sim.loop.simulate`, B = 1)
up to rounding: tests/test_sim_batch.py checks 1e-12 relative on the trajectories.

Metrics: the Table 6.3 indicators and the power/energy of 7.4.2 (:mod:`dpdesign.sim.metrics`),
and the capability quantities of a campaign: the largest horizontal distance of the total
position from the set-point (the position footprint), the largest heading error, and the
thrust utilisation of the actuator bank (:meth:`~dpdesign.sim.actuation.ActuatorBank.capability`;
(omega_i / omega_max,i)^2 for the rudder allocation, T ~ omega^2 of (E.5)).

A member whose state stops being finite is a result, not an error: its status is
:attr:`RunStatus.DIVERGED` with the time of divergence; it is restarted at rest so that it does
not disturb the other members, and its metrics are not reported.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from dpdesign.control.law import ControlLaw
from dpdesign.core.errors import SpecError
from dpdesign.sim.kernel import BatchMember, RunStatus, check_gains_match, run_kernel
from dpdesign.sim.metrics import TABLE_SIGNALS, Indicators, RunMetrics
from dpdesign.sim.scenario import Scenario

__all__ = ["BatchMember", "BatchResult", "BatchRun", "CapabilityMetrics", "RunStatus", "simulate_batch"]


@dataclass(frozen=True)
class CapabilityMetrics:
    """What a capability criterion looks at, over the analysed window."""

    max_offset_m: float          # max over t of |(x, y)_total - (x_d, y_d)|
    max_heading_err_deg: float   # max over t of |psi_total - psi_d| (wrapped)
    util_peak: float             # max over t and i of the thrust utilisation (omega_i / omega_max,i)^2
    util_mean: float             # mean over t of max_i (omega_i / omega_max,i)^2
    # fraction of t with a thruster at its limit (the bank's capability; |omega_i| >= 0.999 omega_max,i)
    saturated_fraction: float


@dataclass(frozen=True)
class BatchRun:
    """One member's outcome: status, time of divergence or loss (s, or None), metrics (None unless OK),
    and the recorded series when asked for."""

    seed: int
    status: RunStatus
    diverged_at_s: float | None
    metrics: RunMetrics | None
    capability: CapabilityMetrics | None
    columns: dict[str, np.ndarray] | None = None


@dataclass(frozen=True)
class BatchResult:
    runs: tuple[BatchRun, ...]
    t: np.ndarray | None
    thrusters: tuple[str, ...]
    wall_s: float
    n_steps: int
    step_s: float
    meta: dict = field(default_factory=dict)


def _check_batch(members: list[BatchMember]) -> Scenario:
    if not members:
        raise ValueError("a batch needs at least one member")
    base = members[0].scenario
    same = ("duration_s", "analysis_start_s", "timing", "plant", "sensors", "controller", "reference",
            "allocation")
    for m in members[1:]:
        s = m.scenario
        for key in same:
            if getattr(s, key) != getattr(base, key):
                raise SpecError(str(s.path), key, f"the same {key} as the other runs of the batch "
                                f"({getattr(base, key)!r})", f"{getattr(s, key)!r}")
        if s.vessel is not base.vessel and s.vessel.sha256 != base.vessel.sha256:
            raise SpecError(str(s.path), "vessel", f"the vessel of the batch ({base.vessel.name})", s.vessel.name)
        if (s.estimator.kind, s.estimator.thrust_input) != (base.estimator.kind, base.estimator.thrust_input) or \
                s.estimator.observer is not base.estimator.observer:
            raise SpecError(str(s.path), "estimator", "the estimator of the other runs of the batch",
                            f"{s.estimator.kind} ({s.estimator.source})")
    return base


def simulate_batch(members: list[BatchMember], law: ControlLaw, alpha_max_deg: float | None = None,
                   keep_series: bool = False, progress: Callable[[float], None] | None = None,
                   lost_offset_m: float | None = None) -> BatchResult:
    """Run the members together with the controller of ``law`` (module docstring).

    ``keep_series``: also return, per member, the series x, y, psi, x_lf, y_lf, psi_lf,
    tau_surge, tau_sway, tau_yaw and the actuator bank's columns (omega_<thruster>,
    delta_<thruster>) on the whole grid (a diverged member's end at its divergence).
    ``lost_offset_m``: a member whose low-frequency position is farther than this from the
    set-point (checked every second) is stopped: its status is :attr:`RunStatus.LOST` with the
    time, its thrust demand is zero from then on (the allocation costs nothing), no metrics.
    """
    scn = _check_batch(members)
    check_gains_match(scn, law)
    out = run_kernel(members, law, alpha_max_deg, record="table" if keep_series else "none", progress=progress,
                     lost_offset_m=lost_offset_m)
    st = out.stats
    names = list(TABLE_SIGNALS)
    thr = out.thrusters
    a_lbl = "" if alpha_max_deg is None else f"-a{alpha_max_deg:g}"
    runs = []
    for b, (mem, run) in enumerate(zip(members, out.runs)):
        if run.status is not RunStatus.OK:
            runs.append(BatchRun(mem.seed, run.status, run.diverged_at_s, None, None, run.columns))
            continue
        ind = {nm: Indicators(float(st["mean"][i, b]), float(st["std"][i, b]), float(st["rms"][i, b]))
               for i, nm in enumerate(names)}
        rm = RunMetrics(f"{law.name}{a_lbl}-s{mem.seed}", law.name, mem.seed, alpha_max_deg, out.t_window, ind,
                        {x: float(st["peak_power"][i, b]) for i, x in enumerate(thr)},
                        {x: float(st["energy"][i, b]) for i, x in enumerate(thr)},
                        out.meta.get("power_unit", "(rev/s)^3"))
        cap = CapabilityMetrics(float(st["off_max"][b]), float(np.rad2deg(st["head_max"][b])),
                                float(st["util_peak"][b]), float(st["util_mean"][b]), float(st["sat_fraction"][b]))
        runs.append(BatchRun(mem.seed, RunStatus.OK, None, rm, cap, run.columns))
    meta = {"estimator": out.meta["estimator"], "single_allocations": int(out.meta.get("single_allocations", 0)),
            "batch": len(members)}
    return BatchResult(tuple(runs), out.t if keep_series else None, thr, out.wall_s, out.n_steps, out.step_s, meta)
