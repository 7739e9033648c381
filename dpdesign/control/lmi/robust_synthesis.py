"""Robust LMI synthesis over a loading set: ONE state feedback u = -K x (the PID gains and the
acceleration-feedback gain together, x = [xi, eta_e, nu_e, a_f]) for every vertex plant, by a
common X and Y in the inequalities of 5.3.2 at every vertex (:mod:`.objectives`):

* the bounded-real lemma (5.31) at every vertex with one level g: ||T_zw||_inf < g for every plant
  in the convex hull of the vertices (quadratic H-inf performance: the inequality is affine in
  the plant matrices, which are affine in (M^-1, M^-1 D), :mod:`dpdesign.modelling.loading`);
* the pole region (5.37) at every vertex;
* the prescribed r_max (5.41) at every vertex: with P = X^-1 one Lyapunov matrix proves
  Corollary 5.1 for every plant in the hull (the robust r_max of :mod:`dpdesign.certify.robust`).

The nominal plant is one of the vertices (the design must also hold where it was made). The
problem is posed in the scaled coordinates of the nominal plant (:func:`.conditioning.choose_scaling`,
the same powers of two for every vertex) and solved with Clarabel, then SCS; every inequality is
re-checked in float64 at every vertex at the decoded (X, Y, g), and the closed loop of K is
certified independently at every vertex (:func:`.certificate.certify_closed_loop`: poles in the
region, Hamiltonian H-inf at most the bound, r_max at least the prescribed value) and by the
robust r_max of one P.  Objective: H-inf (an H2 objective over the set is not offered).

As for the nominal synthesis (:mod:`.unique`), the optimum over the common X is flat, so a second
stage makes the gain unique and reproducible across BLAS kernels: the same LMIs at every vertex
with the level capped at :func:`.unique.level_cap` of the first stage's certified level, the
margin :data:`.unique.MARGIN` and the strictly convex objective ||X||_F^2 + ||Y||_F^2; the gain is
rounded (:func:`.unique.quantise_gain`) and every inequality re-checked in float64 at every vertex
at (X, -K_q X) with the level at the cap.  If it does not pass, the first stage's point stands
(``result.second_stage`` says why).  For the shipped ``cs2-lmi-robust`` (nine plants) Clarabel ends the
second stage "optimal_inaccurate" at the margin the rounding needs (also at margins down to 1e-6, a
cap 1 % above the optimum, without the nominal plant's implied LMIs, with or without equilibration;
with its gap tolerance loosened to 1e-7 it solves, but the two BLAS kernels'
gains still differ by 2e-4), so its first-stage point stands and its gain depends on the BLAS kernel.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from dpdesign.certify.robust import RobustRmaxResult, robust_rmax
from dpdesign.control.lmi.certificate import IndependentCertificate, certify_closed_loop
from dpdesign.control.lmi.conditioning import choose_scaling
from dpdesign.control.lmi.objectives import (EPS_LMI, RMAX_DESIGN_MARGIN, DesignGoals, brl_matrix, check_lmis,
                                             region_matrix, rmax_matrices, sym)
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.results import Attempt, LmiResult
from dpdesign.control.lmi.unique import MARGIN, SecondStage, Uniqueness, level_cap, quantise_gain
from dpdesign.core.errors import NumericalError, SpecError
from dpdesign.core.solvers import SolverStatus, solve, solver_version

SOLVERS = ("CLARABEL", "SCS")


@dataclass
class RobustLmiResult:
    """The robust design: ``result`` is its view on the nominal plant (what the gain file's
    ``lmi`` section holds), the rest what holds at every vertex."""

    result: LmiResult
    vertices: tuple[str, ...]
    hinf_bound: float                              # certified at every vertex with the common X
    vertex_certificates: tuple[IndependentCertificate, ...]
    robust_rmax: RobustRmaxResult | None
    vertex_hinf_levels: tuple[float, ...]
    attempts: list = field(default_factory=list)
    elapsed_s: float = 0.0

    @property
    def ok(self) -> bool:
        return all(c.ok for c in self.vertex_certificates) and (self.robust_rmax is None or self.robust_rmax.ok)

    @property
    def worst_hinf_achieved(self) -> tuple[float, str]:
        vals = [(c.hinf_achieved or 0.0, n) for c, n in zip(self.vertex_certificates, self.vertices)]
        return max(vals)

    def as_dict(self) -> dict:
        w = self.worst_hinf_achieved
        d = {"vertices": list(self.vertices), "hinf_bound": self.hinf_bound,
             "vertex_hinf_levels": list(self.vertex_hinf_levels),
             "worst_hinf_achieved": w[0], "worst_hinf_at": w[1],
             "vertex_certificates": [{"vertex": n, **c.as_dict()} for n, c in zip(self.vertices,
                                                                                  self.vertex_certificates)],
             "ok": self.ok, "elapsed_s": self.elapsed_s}
        if self.robust_rmax is not None:
            d["robust_rmax_deg_s"] = self.robust_rmax.rmax_deg_s
            d["robust_rmax_limiting_vertex"] = self.robust_rmax.limiting_vertex
        return d


def robust_lmi_synthesis(nominal: LtiPlant, vertex_plants: list[LtiPlant], names: list[str], goals: DesignGoals,
                         rmax_rtol: float = 1e-3) -> RobustLmiResult:
    """One K for ``nominal`` and every plant of ``vertex_plants`` (named ``names``); raises
    NumericalError with what to change when no solver attempt re-verifies at every vertex."""
    import cvxpy as cp

    t0 = time.perf_counter()
    if goals.objective != "hinf":
        raise SpecError(None, "design.objective", "objective: hinf for a robust design over the loading set",
                        f"objective: {goals.objective}")
    plants = [nominal] + list(vertex_plants)
    labels = ["nominal"] + list(names)
    sc = choose_scaling(nominal)
    scaled = [sc.scale_plant(p) for p in plants]
    n, m = nominal.n, nominal.m
    groups = goals.groups()
    r_design = None if goals.rmax_rad_s is None else goals.rmax_rad_s * (1 + RMAX_DESIGN_MARGIN)
    X = cp.Variable((n, n), symmetric=True)
    Y = cp.Variable((m, n))
    g = cp.Variable(nonneg=True)

    def constraints(eps: float) -> list:
        cons = [X >> eps * np.eye(n)]
        for ps in scaled:
            F = brl_matrix(ps, X, Y, g, lib=cp)
            cons.append(sym(F) << -eps * np.eye(F.shape[0]))
            for piece in goals.region:
                R = region_matrix(piece, ps, X, Y, lib=cp)
                cons.append(sym(R) << -eps * np.eye(R.shape[0]))
            if r_design is not None:
                Lp, Lm = rmax_matrices(ps, X, Y, r_design)
                cons += [sym(Lp) << -eps * np.eye(n), sym(Lm) << -eps * np.eye(n)]
        if goals.hinf_bound is not None:
            cons.append(g <= goals.hinf_bound / sc.g_inf)
        return cons

    prob = cp.Problem(cp.Minimize(g), constraints(EPS_LMI))
    attempts, reasons = [], []

    def recheck(Xs: np.ndarray, Ys: np.ndarray, gv: float) -> tuple[list[float], list[str]]:
        levels, bad = [], []
        for lab, ps in zip(labels, scaled):
            chk = check_lmis(ps, goals, groups, Xs, Ys, gv, None, r_design)
            bad += [f"{lab}: {k}" for k, c in chk["checks"].items() if not c.ok]
            levels.append(chk["hinf_level"] * sc.g_inf if chk["hinf_level"] is not None else float("nan"))
        return levels, bad

    def second_stage(first_bound: float):
        """(Xs, Ys, g, K, levels, SecondStage) of the unique point, or (None, ..., SecondStage) when the
        first stage stands."""
        cap = level_cap(first_bound)
        if goals.hinf_bound is not None and cap > goals.hinf_bound:
            cap = float(goals.hinf_bound)
        cap_s = cap / sc.g_inf
        p2 = cp.Problem(cp.Minimize(cp.sum_squares(X) + cp.sum_squares(Y)), constraints(MARGIN) + [g <= cap_s])
        ts = time.perf_counter()
        out2 = solve(p2, "CLARABEL")
        attempts.append(Attempt(groups, "CLARABEL", sc.method, out2.status, time.perf_counter() - ts, out2.error,
                                note=f"second stage (unique gain), robust over {len(plants)} plants"))
        if out2.status != SolverStatus.OPTIMAL or X.value is None or Y.value is None:
            return None, SecondStage(Uniqueness.FIRST_STAGE, cap, str(out2.status),
                                     f"second stage not solved to optimality (status {out2.status})")
        Xs2 = 0.5 * (X.value + X.value.T)
        try:
            Kq = quantise_gain(-np.linalg.solve(Xs2, np.asarray(Y.value).T).T)
        except np.linalg.LinAlgError:
            return None, SecondStage(Uniqueness.FIRST_STAGE, cap, str(out2.status), "second stage: X singular")
        Yq = -Kq @ Xs2
        levels2, bad2 = recheck(Xs2, Yq, cap_s)
        if bad2 or not np.all(np.isfinite(levels2)) or (goals.hinf_bound is not None
                                                        and max(levels2) > goals.hinf_bound):
            return None, SecondStage(Uniqueness.FIRST_STAGE, cap, str(out2.status),
                                     "float64 re-check of the rounded second-stage gain failed at "
                                     + ", ".join(bad2[:4]))
        return (Xs2, Yq, cap_s, sc.unscale_gain(Kq), levels2), SecondStage(Uniqueness.UNIQUE, cap, str(out2.status))
    for solver in SOLVERS:
        ts = time.perf_counter()
        out = solve(prob, solver)
        attempts.append(Attempt(groups, solver, sc.method, out.status, time.perf_counter() - ts, out.error,
                                note=f"robust over {len(plants)} plants"))
        if X.value is None or Y.value is None or g.value is None or out.status not in (
                SolverStatus.OPTIMAL, SolverStatus.OPTIMAL_INACCURATE):
            reasons.append(f"{solver}: {out.status}")
            continue
        Xs, Ys, gv = 0.5 * (X.value + X.value.T), np.array(Y.value), float(g.value)
        levels, bad = recheck(Xs, Ys, gv)
        if bad or not np.all(np.isfinite(levels)):
            reasons.append(f"{solver} ({out.status}): float64 re-check failed at " + ", ".join(bad[:4]))
            continue
        bound = float(max(levels))
        if goals.hinf_bound is not None and bound > goals.hinf_bound:
            reasons.append(f"{solver}: certified level {bound:.8g} exceeds the bound after round-off")
            continue
        K = sc.unscale_gain(-np.linalg.solve(Xs, Ys.T).T)
        first = (Xs, Ys, gv, K, levels)
        unique, stage = second_stage(bound)
        found = None
        for Xc, Yc, gc, Kc, lv in ((unique, first) if unique is not None else (first,)):
            bc = float(max(lv))
            certs = tuple(certify_closed_loop(p, goals, Kc, bc, None, rmax_rtol) for p in plants)
            rr = None
            if goals.rmax_rad_s is not None:
                rr = robust_rmax([p.closed_loop(Kc)["A"] for p in plants], labels, nominal.S_T, rmax_rtol)
            if not all(c.ok for c in certs) or (rr is not None and rr.rmax_rad_s < goals.rmax_rad_s):
                if unique is not None and Kc is unique[3]:
                    stage = SecondStage(Uniqueness.FIRST_STAGE, stage.level_cap, stage.status,
                                        "independent certificate of the second stage's gain did not pass at "
                                        "every vertex")
                    continue
                if rr is not None and rr.rmax_rad_s < goals.rmax_rad_s:
                    reasons.append(f"{solver}: robust r_max {rr.rmax_deg_s:.1f} deg/s below the prescribed value")
                    break
            found = (Xc, Yc, gc, Kc, lv, bc, certs, rr)
            break
        if found is None:
            continue
        Xs, Ys, gv, K, levels, bound, certs, rr = found
        nominal_chk = check_lmis(scaled[0], goals, groups, Xs, Ys, gv, None, r_design)
        res = LmiResult(nominal, goals, K, sc.unscale_X(Xs), (sc.S_u[:, None] * Ys) / sc.T[None, :], bound, None,
                        r_design, nominal_chk["checks"], certs[0], solver, out.status, solver_version(solver), sc,
                        attempts=attempts, synthesis_s=time.perf_counter() - t0)
        res.second_stage = stage
        return RobustLmiResult(res, tuple(labels), bound, certs, rr, tuple(levels), attempts,
                               time.perf_counter() - t0)
    raise NumericalError(
        "numerical trouble in the robust LMI synthesis over the loading set (not a proof of infeasibility): "
        f"no solver attempt re-verified at every vertex ({'; '.join(reasons)}). What to change in the spec: "
        "a smaller loading set (narrower ranges or fewer conditions), a looser design.rmax_deg_s or "
        "design.hinf_bound, a bounded region (a disk) if there is none, or design.robust: false to design "
        "for the nominal model and certify over the set")


__all__ = ["RobustLmiResult", "robust_lmi_synthesis"]
