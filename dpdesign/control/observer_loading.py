"""The observer-controller loop over the vessel's loading set: the observer and the controller keep
the nominal model (M, D), the vessel is at a loading (M_i, D_i) of :mod:`dpdesign.modelling.loading`.

The loop is (5.71)-(5.72) of :func:`~dpdesign.control.outputfeedback.output_feedback_loop` with the
plant at the loading (``plant=(M_i, D_i)``), states [eta, nu, z, xi, a_f], x' = A x + B w.  The
estimation error is e = [eta - eta^; nu - nu^] = C_e x + D_e w.  At the nominal loading the error
obeys the observer's own dynamics and is driven by w only (separation, Theorem 5.4 for the linear
case); with a loading mismatch the observer's model of the vessel is wrong and the vessel's own
motion (the controller's thrust and the measured acceleration through M_i^-1) drives the error too:
the H-inf norm of w -> e over the set captures both.

**Which matrices are affine over the hull** (the convention of docs/loading.md).  The plant enters
only through nu' = M^-1 (-D nu - G eta + tau + w): the rows of nu' and, through the measured
accelerations (y_udot, y_vdot, ...), the observer's and the acceleration filter's rows.  When the
observer has no feed-through into eta^, nu^ from measured accelerations (true of the shipped
observers, thesis 4.4), tau = K_tau x does not depend on the plant and A, B are affine in
(M^-1, M^-1 D) while C_e, D_e do not depend on it; for ``ranges`` the loop at a loading of the box is
sum_i lambda_i (A_i, B_i, C_i, D_i) with the box weights (multilinear in (1/f_m, 1/f_i, f_d)).  This
premise is checked numerically at interior loadings (relative 1e-10) before any hull certificate;
a loop that fails it gets the vertex and grid evidence only (``affine = False``, not certified).

**Theorem used** (:mod:`dpdesign.certify.quadratic`): with one Lyapunov matrix P per decoupled block
(surge; sway and yaw), A_i^T P + P A_i < 0 at every vertex proves every loop of the hull Hurwitz
(also for a loading that varies in time), and the bounded-real inequality (5.31) at every vertex
bounds ||w -> e||_inf at every loading of the hull.  Both re-checked in float64 with rounding bounds.
The bound's P is tried first as the stability certificate (the top-left block of (5.31)); the
stability SDP runs only when that check does not pass.

**Certified** (over the whole hull): :attr:`ObserverLoadingAnalysis.stability` ``certified`` and
:attr:`ObserverLoadingAnalysis.error_bound` (with ``bound_outcome`` certified).  **Grid evidence**
(at the points only): every frozen loop Hurwitz at the vertices, the grid and random interior
loadings (a necessary condition), and the largest error norm over them (Hamiltonian bisection,
:func:`~dpdesign.certify.norms.hinf_hamiltonian`): a lower bound of the worst case, so
bound / grid maximum >= 1 measures the conservatism of one P.  A loading where the loop is not
Hurwitz makes the result ``not-hurwitz`` and no bound; a failed or inaccurate SDP gives
``not-certified``, never a certificate.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from dpdesign.certify.norms import hinf_hamiltonian
from dpdesign.certify.pdl_brl import BoundOutcome
from dpdesign.certify.quadratic import (
    QuadraticBound,
    QuadraticOutcome,
    quadratic_hinf_bound,
    quadratic_stability,
    stability_from_bound,
)
from dpdesign.control.closedloop import Channel
from dpdesign.control.law import ControlLaw
from dpdesign.control.outputfeedback import OutputFeedbackLoop, output_feedback_loop
from dpdesign.modelling.loading import LoadingSet, LoadingVertex, interior_points
from dpdesign.observer.linear import ObserverMatrices

#: random interior loadings (seeded) added to the grid, and used for the affinity premise
INTERIOR = 5
#: relative tolerance of the affinity premise
AFFINE_RTOL = 1e-10


class LoopStability(StrEnum):
    """Stability of the observer-controller loop over the loading set."""

    CERTIFIED = "certified"             # one P per block at every vertex (the whole hull)
    NOT_HURWITZ = "not-hurwitz"         # some vertex or grid loop is unstable: unstable over the set
    NOT_CERTIFIED = "not-certified"     # every point Hurwitz, no certificate for the hull


@dataclass(frozen=True)
class LoopPoint:
    """The frozen loop at one loading: its slowest pole and its error norm (inf when unstable)."""

    name: str
    max_real_pole: float
    error_hinf: float
    vertex: bool


@dataclass(frozen=True)
class ObserverLoadingAnalysis:
    """The loop of one observer and one controller over one loading set (module docstring)."""

    observer: str
    design: str
    n_states: int
    points: tuple[LoopPoint, ...]           # the vertices, then the grid and interior loadings
    affine: bool
    stability: LoopStability
    stability_detail: str
    nominal_error_hinf: float
    bound: QuadraticBound | None
    elapsed_s: float
    stability_s: float = 0.0

    @property
    def frozen_stable(self) -> bool:
        return all(p.max_real_pole < 0 for p in self.points)

    @property
    def worst(self) -> LoopPoint:
        return max(self.points, key=lambda p: p.error_hinf)

    @property
    def error_grid_max(self) -> float:
        return self.worst.error_hinf

    @property
    def bound_outcome(self) -> BoundOutcome:
        return BoundOutcome.NOT_CERTIFIED if self.bound is None else self.bound.outcome

    @property
    def error_bound(self) -> float:
        """The certified upper bound of ||w -> e||_inf over the hull (nan when not certified)."""
        return self.bound.level if self.bound is not None and self.bound.ok else float("nan")

    @property
    def ratio(self) -> float:
        """certified bound / grid maximum (>= 1; nan without a bound)."""
        return self.error_bound / self.error_grid_max

    def as_dict(self) -> dict:
        w = self.worst
        return {"observer": self.observer, "design": self.design, "states": self.n_states,
                "affine_over_hull": self.affine, "stability": str(self.stability),
                "stability_detail": self.stability_detail, "frozen_stable": self.frozen_stable,
                "points": len(self.points), "slowest_pole": max(p.max_real_pole for p in self.points),
                "error_hinf_nominal": self.nominal_error_hinf, "error_hinf_grid_max": w.error_hinf,
                "error_hinf_grid_max_at": w.name, "error_hinf_bound": self.error_bound,
                "bound_outcome": str(self.bound_outcome), "ratio": self.ratio,
                "bound_blocks": [] if self.bound is None else
                [{"states": len(b.states), "inputs": list(b.inputs), "outputs": list(b.outputs),
                  "outcome": str(r.outcome), "level": r.level, "status": r.status}
                 for b, r in zip(self.bound.blocks, self.bound.bounds)],
                "stability_s": self.stability_s, "elapsed_s": self.elapsed_s}


def loop_at(gains: ControlLaw, obs: ObserverMatrices, v: LoadingVertex | None) -> OutputFeedbackLoop:
    """The loop with the plant at the loading ``v`` (None: the nominal model)."""
    return output_feedback_loop(gains, obs, None if v is None else (v.M, v.D))


def error_hinf(ch: Channel) -> float:
    """||w -> e||_inf of a stable loop (Hamiltonian bisection), inf for an unstable one."""
    if np.max(np.linalg.eigvals(ch.A).real) >= 0:
        return float("inf")
    return hinf_hamiltonian(ch.A, ch.B, ch.C, ch.D).value


def affine_over_hull(loading: LoadingSet, vertex_channels: list[Channel], channel_at) -> bool:
    """The premise of the hull certificates: the channel at interior loadings is the weighted sum of
    the vertex channels (A, B, C and D)."""
    for v, w in interior_points(loading, INTERIOR, seed=1):
        ch = channel_at(v)
        for key in ("A", "B", "C", "D"):
            X = getattr(ch, key)
            Y = sum(wi * getattr(c, key) for wi, c in zip(w, vertex_channels))
            if not np.allclose(X, Y, rtol=AFFINE_RTOL, atol=AFFINE_RTOL * max(1.0, float(np.max(np.abs(X))))):
                return False
    return True


def observer_loading_analysis(gains: ControlLaw, obs: ObserverMatrices, loading: LoadingSet,
                              grid: bool = True) -> ObserverLoadingAnalysis:
    """Stability of the loop over ``loading`` and the estimation-error gain (module docstring).
    ``grid``: add the set's grid (:meth:`~dpdesign.modelling.loading.LoadingSet.grid`) to the vertices
    and the seeded interior loadings for the frozen evidence."""
    t0 = time.perf_counter()
    verts = list(loading.vertices)
    loops = [loop_at(gains, obs, v) for v in verts]
    chans = [lp.error_channel() for lp in loops]
    seen = {(v.M.tobytes(), v.D.tobytes()) for v in verts}
    extra = [v for v in (loading.grid() if grid else []) if (v.M.tobytes(), v.D.tobytes()) not in seen]
    extra += [v for v, _ in interior_points(loading, INTERIOR)]
    points = [LoopPoint(v.name, lp.max_real_pole, error_hinf(c), True) for v, lp, c in zip(verts, loops, chans)]
    for v in extra:
        lp = loop_at(gains, obs, v)
        points.append(LoopPoint(v.name, lp.max_real_pole, error_hinf(lp.error_channel()), False))
    nominal = error_hinf(loop_at(gains, obs, None).error_channel())
    affine = affine_over_hull(loading, chans, lambda v: loop_at(gains, obs, v).error_channel())
    unstable = [p for p in points if not p.max_real_pole < 0]
    bound, stab_s = None, 0.0
    if unstable:
        worst = max(unstable, key=lambda p: p.max_real_pole)
        stab, detail = LoopStability.NOT_HURWITZ, (f"the loop is not Hurwitz at '{worst.name}' (pole real part "
                                                   f"{worst.max_real_pole:.4g}) and {len(unstable) - 1} more point(s)")
    elif not affine:
        stab = LoopStability.NOT_CERTIFIED
        detail = "the loop is not affine over the hull: vertex and grid evidence only"
    else:

        def scale(b) -> float:
            s, i, o = np.array(b.states), np.array(b.inputs), np.array(b.outputs)
            return max(hinf_hamiltonian(c.A[np.ix_(s, s)], c.B[np.ix_(s, i)], c.C[np.ix_(o, s)],
                                        c.D[np.ix_(o, i)]).value for c in chans)

        bound = quadratic_hinf_bound([c.A for c in chans], [c.B for c in chans], [c.C for c in chans],
                                     [c.D for c in chans], scale)
        qs = stability_from_bound([lp.A for lp in loops], bound)
        if qs is None:
            qs = quadratic_stability([lp.A for lp in loops], [v.name for v in verts])
        stab_s = qs.elapsed_s
        if qs.ok:
            stab, detail = LoopStability.CERTIFIED, (f"one P per block (blocks of {', '.join(map(str, qs.blocks))} "
                                                     f"states) at the {len(verts)} vertices, float64-checked"
                                                     + (f" ({qs.detail})" if qs.detail else ""))
        elif qs.outcome is QuadraticOutcome.NOT_HURWITZ:
            stab, detail = LoopStability.NOT_HURWITZ, qs.detail
        else:
            stab, detail = LoopStability.NOT_CERTIFIED, qs.detail
    return ObserverLoadingAnalysis(obs.name, gains.name, loops[0].n, tuple(points), affine, stab, detail, nominal,
                                   bound, time.perf_counter() - t0, stab_s)


__all__ = ["LoopStability", "LoopPoint", "ObserverLoadingAnalysis", "observer_loading_analysis", "loop_at",
           "error_hinf", "affine_over_hull", "INTERIOR", "AFFINE_RTOL"]
