"""A control law over a vessel's loading set (:mod:`dpdesign.modelling.loading`): the closed
loop (5.21) / (5.50) at every vertex with the gains held, the robust r_max (one P for all
vertices, :mod:`dpdesign.certify.robust`), the worst-case induced norms over the vertices with
the vertex that attains each, and the frozen-parameter check on a grid inside the set.

The worst case over the vertices is a lower bound of the worst case over the set (the norm is
not convex in the parameters); the grid adds interior points to it, and the report says so.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.certify.norms import h2, hinf_hamiltonian
from dpdesign.certify.robust import GridCheck, RobustRmaxResult, frozen_grid_check, robust_on_grid, robust_rmax
from dpdesign.control.closedloop import AccelerationFilter, ClosedLoop, closed_loop
from dpdesign.modelling.loading import LoadingSet, LoadingVertex


@dataclass(frozen=True)
class WorstCase:
    """The largest H-inf and H2 norm of one channel over the vertices and grid points."""

    hinf: float
    hinf_at: str
    h2: float
    h2_at: str
    nominal_hinf: float
    nominal_h2: float


@dataclass(frozen=True)
class RobustAnalysis:
    loading: LoadingSet
    rmax: RobustRmaxResult
    worst: dict[str, WorstCase]          # channel label "w_surge->x" -> worst case
    grid: GridCheck


def loop_at(v: LoadingVertex, Ki, Kp, Kd, Ka, filt: AccelerationFilter, G) -> ClosedLoop:
    """The closed loop of the fixed gains with the model (M, D) of ``v``."""
    return closed_loop(v.M, v.D, Ki, Kp, Kd, Ka, filt, G)


def robust_analysis(loading: LoadingSet, nominal: ClosedLoop, Ki, Kp, Kd, Ka, filt: AccelerationFilter, G,
                    channels, rtol: float) -> RobustAnalysis:
    """Robust r_max, worst-case norms of ``channels`` ((input, output) pairs) and the grid check."""
    verts = list(loading.vertices)
    loops = [loop_at(v, Ki, Kp, Kd, Ka, filt, G) for v in verts]
    rr = robust_rmax([c.A for c in loops], [v.name for v in verts], nominal.S_T, rtol, nominal.mirror)
    grid = loading.grid()
    grid_loops = [loop_at(v, Ki, Kp, Kd, Ka, filt, G) for v in grid]
    gc = frozen_grid_check([c.A for c in grid_loops], [v.name for v in grid], nominal.S_T, rr.P, rr.rmax_rad_s)
    worst = {}
    points = list(zip([v.name for v in verts], loops)) + [(v.name, c) for v, c in zip(grid, grid_loops)]
    for inp, out in channels:
        hs, h2s = [], []
        for name, cl in points:
            ch = cl.channel(inp, out)
            hs.append((hinf_hamiltonian(ch.A, ch.B, ch.C, ch.D).value, name))
            h2s.append((h2(ch.A, ch.B, ch.C) if not np.any(ch.D) else float("inf"), name))
        ch0 = nominal.channel(inp, out)
        hi, h2i = max(hs), max(h2s)
        worst[f"{inp}->{out}"] = WorstCase(hi[0], hi[1], h2i[0], h2i[1],
                                           hinf_hamiltonian(ch0.A, ch0.B, ch0.C, ch0.D).value,
                                           h2(ch0.A, ch0.B, ch0.C) if not np.any(ch0.D) else float("inf"))
    return RobustAnalysis(loading, rr, worst, gc)


def robust_rmax_of(law, loading: LoadingSet, rtol: float, on_grid: bool = False) -> RobustRmaxResult:
    """The robust r_max of a control law (its Ki, Kp, Kd, Ka, filter, G) over ``loading``; ``on_grid``:
    put on the decimal grid of :mod:`dpdesign.certify.grid` (:func:`~dpdesign.certify.robust.robust_on_grid`,
    the digits a report writes)."""
    loops = [loop_at(v, law.Ki, law.Kp, law.Kd, law.Ka, law.filter, law.G) for v in loading.vertices]
    nominal = law.closed_loop()
    As = [c.A for c in loops]
    res = robust_rmax(As, [v.name for v in loading.vertices], nominal.S_T, rtol, nominal.mirror)
    return robust_on_grid(res, As, nominal.S_T, nominal.mirror) if on_grid else res


__all__ = ["RobustAnalysis", "WorstCase", "robust_analysis", "robust_rmax_of", "loop_at"]
