"""The report's sampled-data section: for every design whose gain file carries a ``sampled_data``
section (``dpdesign synth --sampled``, or a project with ``sampled_data: true``), the largest control
period T_max for which the sampled loop the simulator runs (tau held, the integral by forward Euler,
the filter by its ZOH) is certified stable for every |r(t)| up to the vessel's yaw-rate limit, the
first period at which the exact ZOH loop at a constant rate of that interval goes unstable (an
independent upper bound on any certificate), and what the certificate gives at the design's reported
(continuous-loop) r_max; beside them the control period of every simulation of the report that runs
the design (:mod:`dpdesign.certify.sampled`, :mod:`dpdesign.files.sampled_section`).

Digits: T_max is the lower end of a bisection on T, written to 3 significant digits rounded down (a
bound stays a bound); the exact-ZOH period is an upper bound, rounded up."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.certify.grid import significant
from dpdesign.files.gainfile import GainFile

#: significant digits of the periods in the report
DIGITS = 3


def _rounded(x: float | None, up: bool) -> float | None:
    """``x`` to :data:`DIGITS` significant digits, rounded up or down (None and 0 kept)."""
    return None if x is None else significant(x, DIGITS, up)


@dataclass(frozen=True)
class SampledRow:
    """One design's sampled-data facts (periods in s, rates in deg/s)."""

    design: str
    limit_deg_s: float
    #: certified T_max at the yaw-rate limit, rounded down; None: not certified at the limit
    T_max_s: float | None
    #: the exact ZOH loop at a constant rate in [-limit, limit] unstable from this period (rounded up)
    exact_unstable_s: float | None
    #: the gain file's (continuous-loop) r_max, as certified
    rmax_deg_s: float
    #: certified T_max at the reported r_max (rounded down; 0: no positive period)
    rmax_T_max_s: float
    #: (scenario, control period) of the report's simulations that run the design
    simulated: tuple[tuple[str, float], ...] = ()

    @property
    def covered(self) -> bool | None:
        """Every simulated control period at most T_max (None: no simulation runs the design)."""
        if not self.simulated:
            return None
        return self.T_max_s is not None and all(T <= self.T_max_s for _, T in self.simulated)


def sampled_rows(gainfiles: list[GainFile], simulations: list | None = None) -> list[SampledRow]:
    """The rows of the designs whose gain files carry the section, in the report's order."""
    rows = []
    for g in gainfiles:
        sec = g.sampled
        if sec is None:
            continue
        lim = sec.at_yaw_rate_limit
        sims = tuple((s.scenario, float(s.info["control_period_s"])) for s in simulations or []
                     if g.name in (s.info.get("designs") or []) and s.info.get("control_period_s") is not None)
        rows.append(SampledRow(
            g.name, g.yaw_rate_limit_deg_s,
            None if lim is None or not lim.certified else _rounded(lim.T_max_s, up=False),
            None if lim is None else _rounded(lim.exact_unstable_s, up=True),
            float(np.rad2deg(sec.at_rmax.r_rad_s)), _rounded(sec.at_rmax.T_max_s, up=False) or 0.0, sims))
    return rows


def _s(x: float | None) -> str:
    return "—" if x is None else f"{x:g}"


def render_sampled_section(rows: list[SampledRow]) -> str:
    """The Markdown section (empty without rows)."""
    if not rows:
        return ""
    L = ["## Sampled-data certificate: the controller as it runs", "",
         "The r_max above certifies the continuous loop. The controller runs sampled: tau is computed every "
         "control period T and held, the integral advanced by forward Euler, the acceleration filter by its "
         "zero-order hold. The hold error is the output of an operator of L2 gain at most 2T/π (Mirkin 2007; "
         "Wirtinger's inequality, Liu and Fridman 2012), so an LMI in P and a scaling X at r = ±r proves the "
         "sampled loop stable for every sampling with intervals at most T and every |r(t)| ≤ r, re-checked "
         "in float64. T_max is the largest such T (bisection, rounded down); the exact ZOH loop at a constant "
         "rate of [-r, r] goes unstable from the period in the next column (an upper bound on any "
         "certificate). `dpdesign simulate` warns when a scenario's control period exceeds T_max at the "
         "yaw-rate limit.", "",
         "| design | yaw-rate limit [deg/s] | T_max certified [s] | exact ZOH unstable from [s] | "
         "T_max at the gain file's r_max [s] | simulated at T [s] |",
         "|---|---:|---:|---:|---:|---|"]
    for r in rows:
        sims = ", ".join(f"{name} {T:g}" + ("" if r.T_max_s is not None and T <= r.T_max_s else " (above T_max)")
                         for name, T in r.simulated) or "—"
        L.append(f"| {r.design} | {r.limit_deg_s:g} | {_s(r.T_max_s)} | {_s(r.exact_unstable_s)} | "
                 f"{r.rmax_T_max_s:g} | {sims} |")
    edge = [r.design for r in rows if r.rmax_T_max_s == 0]
    if edge:
        L += ["", "At the gain file's r_max (" + ", ".join(f"`{d}`" for d in edge) + ") no positive period is "
              "certified: that r_max is the edge of the continuous loop's certificate, and any hold makes the "
              "condition strictly harder, so it is the continuous-time figure; the certified rate of the "
              "controller as it runs is the yaw-rate limit up to T_max."]
    return "\n".join(L) + "\n"


__all__ = ["DIGITS", "SampledRow", "render_sampled_section", "sampled_rows"]
