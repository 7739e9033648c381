"""Robust LMI synthesis over a loading set: ONE state feedback u = -K x (the PID gains and the
acceleration-feedback gain together, x = [xi, eta_e, nu_e, a_f]) for every vertex plant, by a
common X and Y in the inequalities of 5.3.2 at every vertex (:mod:`.objectives`):

* the bounded-real lemma (5.31) at every vertex with one level g: ||T_zw||_inf < g for every plant
  in the convex hull of the vertices (quadratic H-inf performance: the inequality is affine in
  the plant matrices, which are affine in (M^-1, M^-1 D), :mod:`dpdesign.modelling.loading`);
* the H2 inequalities (5.33) at every vertex with one Z (objective ``h2``, or an ``h2_bound``):
  a guaranteed H2 cost over the hull, below;
* the pole region (5.37) at every vertex;
* the prescribed r_max (5.41) at every vertex: with P = X^-1 one Lyapunov matrix proves
  Corollary 5.1 for every plant in the hull (the robust r_max of :mod:`dpdesign.certify.robust`).

Robust H2 (quadratic guaranteed cost).  Theorem: if X > 0, Y and Z satisfy, at every vertex i,

    L_i + B_w,i B_w,i^T < 0,   L_i = A_i X + X A_i^T + B_u,i Y + Y^T B_u,i^T,
    [[Z, C_2,i X + D_2u,i Y], [(C_2,i X + D_2u,i Y)^T, X]] >= 0,

then every plant of the convex hull, (A, B_u, B_w, C_2, D_2u) = sum_i l_i (A_i, ...) with l_i >= 0,
sum l_i = 1, has with K = -Y X^-1 a stable closed loop with ||T_zw||_2^2 < trace Z.  Proof: the
second inequality is affine in (C_2, D_2u), so it holds at the combination; L is affine in (A, B_u),
and B -> B B^T is matrix-convex (sum l_i B_i B_i^T - B B^T = sum l_i (B_i - B)(B_i - B)^T >= 0), so
L + B_w B_w^T <= sum l_i (L_i + B_w,i B_w,i^T) < 0.  Then X exceeds the controllability Gramian W
of (A - B_u K, B_w), and by the Schur complement Z >= C_cl X C_cl^T with C_cl = C_2 - D_2u K, so
||T_zw||_2^2 = trace(C_cl W C_cl^T) < trace(C_cl X C_cl^T) <= trace Z.  The common X is the
quadratic-stability / guaranteed-cost device of Boyd, El Ghaoui, Feron and Balakrishnan, "Linear
Matrix Inequalities in System and Control Theory" (SIAM, 1994), applied to the H2 LMIs of Scherer,
Gahinet and Chilali, "Multiobjective output-feedback control via LMI optimization" (IEEE TAC 42(7),
1997).  The H2 norm needs a zero feed-through from w to the H2 output (D_zw = 0 when the H2 output
is the H-inf output), as for the nominal H2 design.  The bound sqrt(trace Z) is "guaranteed" over
the hull, and conservative: the exact worst case over the hull may be lower, each plant's own
norm lower still.  With an H-inf objective or bound beside it (a mixed design) the bounded-real LMI
takes its gamma^2-normalised form (:func:`.objectives.hinf_form`), as in the nominal synthesis.

The nominal plant is one of the vertices (the design must also hold where it was made). The
problem is posed in the scaled coordinates of the nominal plant (:func:`.conditioning.choose_scaling`,
the same powers of two for every vertex) and solved with Clarabel, then SCS; every inequality is
re-checked in float64 at every vertex at the decoded (X, Y, g, Z) (the H2 bound is the largest
certified trace of Z + delta I over the vertices, one Z valid at all of them), and the closed loop
of K is certified independently at every vertex (:func:`.certificate.certify_closed_loop`: poles in
the region, Hamiltonian H-inf and Gramian H2 norms at most the bounds, r_max at least the prescribed
value) and by the robust r_max of one P.  The H2 bound is also checked, as evidence, at loadings
inside the set (``interior`` plants, by default :data:`INTERIOR_SAMPLES` seeded Dirichlet
combinations of the vertex plants, :func:`hull_plant`).

Mirror symmetry.  When every plant has the same port-starboard signature J (J A_i J = A_i, J B_u,i J_u
= B_u,i, ... and J S_T J = -S_T: :func:`.conic.common_mirror_signature`; Cybership II over its loading
set), the mirror image (J X J, J_u Y J, g, J_2 Z J_2) of a feasible point is feasible for the LMIs of
every vertex (the congruences of :mod:`.conic`, the two r_max LMIs exchanged), so by convexity their
average, which has exact zeros where the signatures differ, is feasible with the same levels.  The
solver's point is replaced by that average before the float64 re-check, and the gain has J_u K J = K
exactly.  Then every vertex's closed loop keeps J A_cl J = A_cl exactly and the robust r_max and hull
certificates use the symmetry reduction (:mod:`dpdesign.certify.robust`, :mod:`dpdesign.certify.pdl`,
:mod:`dpdesign.certify.pdl_brl`: half-size cones; for the shipped ``cs2-lmi-robust`` the one-P and
the P_i r_max certificates went from 2.8 s and 15.4 s to 0.7 s and 0.6 s).

As for the nominal synthesis (:mod:`.unique`), the optimum over the common X is flat, so for an H-inf
objective alone a second stage makes the gain unique and reproducible across BLAS kernels: the same
LMIs at every vertex with the level capped at :func:`.unique.level_cap` of the first stage's
certified level, the margin :data:`.unique.MARGIN` and the strictly convex objective
||X||_F^2 + ||Y||_F^2; the gain is rounded (:func:`.unique.quantise_gain`) and every inequality
re-checked in float64 at every vertex at (X, -K_q X) with the level at the cap.  If it does not pass,
the first stage's point stands (``result.second_stage`` says why).  For the shipped
``cs2-lmi-robust`` (nine plants) Clarabel ends the second stage "optimal_inaccurate" at the margin
the rounding needs (also at margins down to 1e-6, a cap 1 % above the optimum, without the nominal
plant's implied LMIs, with or without equilibration; with its gap tolerance loosened to 1e-7 it
solves, but the two BLAS kernels' gains still differ by 2e-4), so its first-stage point (averaged with
its mirror image) stands and its gain depends on the BLAS kernel.  An H2 objective or a mixed design
has no second stage (as in the nominal synthesis, :func:`.second_stage.unique_gain`): its first-stage point stands and
``result.second_stage`` says so.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from dpdesign.certify.norms import h2
from dpdesign.certify.robust import RobustRmaxResult, robust_rmax
from dpdesign.control.lmi.certificate import IndependentCertificate, certify_closed_loop
from dpdesign.control.lmi.conditioning import choose_scaling
from dpdesign.control.lmi.conic import common_mirror_signature
from dpdesign.control.lmi.objectives import (EPS_LMI, RMAX_DESIGN_MARGIN, DesignGoals, brl_matrix, brl_sq_matrix,
                                             check_lmis, h2_matrices, hinf_form, region_matrix, rmax_matrices, sym)
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.problems import BOUND_MARGIN
from dpdesign.control.lmi.results import Attempt, LmiResult
from dpdesign.control.lmi.unique import MARGIN, SecondStage, Uniqueness, level_cap, quantise_gain
from dpdesign.core.errors import NumericalError, SpecError
from dpdesign.core.solvers import SolverStatus, solve, solver_version

SOLVERS = ("CLARABEL", "SCS")
#: the objectives a robust design minimises over the set
ROBUST_OBJECTIVES = ("hinf", "h2")
#: random plants inside the hull at which the guaranteed H2 bound is checked (evidence), and their seed
INTERIOR_SAMPLES = 20
INTERIOR_SEED = 0
#: why an H2 or mixed robust design keeps its first-stage point
NO_SECOND_STAGE = ("the second stage is posed for an H-inf objective alone (linear bounded-real form); an H2 or "
                   "mixed robust design keeps its first-stage point")


def hull_plant(plants: Sequence[LtiPlant], weights: np.ndarray) -> LtiPlant:
    """The plant sum_i w_i P_i of the convex hull of ``plants`` (every matrix combined; S_T and the
    names of the first plant).

    Parameters
    ----------
    plants : sequence of LtiPlant
        The vertex plants (same dimensions; all with or all without a separate H2 output).
    weights : ndarray
        Non-negative weights, one per plant, summing to one.

    Returns
    -------
    LtiPlant
        The combined plant.
    """
    w = np.asarray(weights, dtype=float)
    if w.shape != (len(plants),) or np.any(w < 0) or abs(float(np.sum(w)) - 1.0) > 1e-12:
        raise ValueError("hull weights: one non-negative weight per plant, summing to one")

    def comb(get):
        return sum(wi * get(p) for wi, p in zip(w, plants))

    p0 = plants[0]
    sep = p0.C_2 is not None
    return LtiPlant(A=comb(lambda p: p.A), B_w=comb(lambda p: p.B_w), B_u=comb(lambda p: p.B_u),
                    C_z=comb(lambda p: p.C_z), D_zu=comb(lambda p: p.D_zu), D_zw=comb(lambda p: p.D_zw),
                    C_2=comb(lambda p: p.h2_C) if sep else None, D_2u=comb(lambda p: p.h2_D) if sep else None,
                    S_T=p0.S_T, state_names=p0.state_names, input_names=p0.input_names,
                    disturbance_names=p0.disturbance_names, output_names=p0.output_names,
                    h2_output_names=p0.h2_output_names)


def hull_samples(plants: Sequence[LtiPlant], count: int = INTERIOR_SAMPLES,
                 seed: int = INTERIOR_SEED) -> list[tuple[str, LtiPlant]]:
    """``count`` seeded random plants of the hull of ``plants`` (Dirichlet(1) weights), named.

    Parameters
    ----------
    plants : sequence of LtiPlant
        The vertex plants.
    count : int
        How many.
    seed : int
        Seed of ``numpy.random.default_rng``.

    Returns
    -------
    list of (str, LtiPlant)
    """
    rng = np.random.default_rng(seed)
    return [(f"hull point {k + 1}", hull_plant(plants, rng.dirichlet(np.ones(len(plants)))))
            for k in range(count)]


@dataclass(frozen=True)
class InteriorH2:
    """The guaranteed H2 bound checked at plants inside the set (evidence, not proof): the largest
    Gramian H2 norm of the closed loop among ``points`` plants and where."""

    points: int
    max_h2: float
    max_at: str
    bound: float

    @property
    def ok(self) -> bool:
        return bool(self.max_h2 <= self.bound)

    def as_dict(self) -> dict:
        return {"points": self.points, "max_h2": self.max_h2, "max_at": self.max_at, "bound": self.bound,
                "ok": self.ok}


def interior_h2(samples: Sequence[tuple[str, LtiPlant]], K: np.ndarray, bound: float) -> InteriorH2:
    """The Gramian H2 norm (:func:`dpdesign.certify.norms.h2`) of the closed loop of ``K`` at every
    sample plant, against ``bound``.

    Parameters
    ----------
    samples : sequence of (str, LtiPlant)
        Named plants inside the set.
    K : ndarray
        The gain, u = -K x.
    bound : float
        The guaranteed H2 bound.

    Returns
    -------
    InteriorH2
    """
    vals = []
    for name, p in samples:
        cl = p.closed_loop(K)
        stable = bool(np.max(np.linalg.eigvals(cl["A"]).real) < 0)
        vals.append((float(h2(cl["A"], cl["B"], cl["C2"])) if stable else float("inf"), name))
    top = max(vals) if vals else (0.0, "")
    return InteriorH2(len(vals), top[0], top[1], float(bound))


@dataclass
class RobustLmiResult:
    """The robust design: ``result`` is its view on the nominal plant (what the gain file's
    ``lmi`` section holds), the rest what holds at every vertex.  ``hinf_bound`` (H-inf objective or
    bound) and ``h2_bound`` (H2 objective or bound: the guaranteed cost over the hull) are certified
    at every vertex with the common X; None when the design has no such norm."""

    result: LmiResult
    vertices: tuple[str, ...]
    hinf_bound: float | None                       # certified at every vertex with the common X
    vertex_certificates: tuple[IndependentCertificate, ...]
    robust_rmax: RobustRmaxResult | None
    vertex_hinf_levels: tuple[float, ...]
    attempts: list = field(default_factory=list)
    elapsed_s: float = 0.0
    #: the guaranteed H2 bound sqrt(trace Z) over the hull (original units), or None
    h2_bound: float | None = None
    #: per vertex, the H2 level its own float64 re-check certifies with the common (X, Y, Z)
    vertex_h2_levels: tuple[float, ...] = ()
    #: the H2 bound checked at plants inside the set (evidence), None without an H2 norm
    interior: InteriorH2 | None = None
    #: the parameter-dependent synthesis' own record (:meth:`.pdl_synthesis.PdlSynthesisResult.as_dict`),
    #: None for the common X (whose record is unchanged)
    parameter_dependent: dict | None = None

    @property
    def ok(self) -> bool:
        return (all(c.ok for c in self.vertex_certificates) and (self.robust_rmax is None or self.robust_rmax.ok)
                and (self.interior is None or self.interior.ok))

    @property
    def worst_hinf_achieved(self) -> tuple[float, str]:
        vals = [(c.hinf_achieved or 0.0, n) for c, n in zip(self.vertex_certificates, self.vertices)]
        return max(vals)

    @property
    def worst_h2_achieved(self) -> tuple[float, str]:
        """The largest Gramian H2 norm of the closed loop over the vertices, and where."""
        vals = [(c.h2_achieved or 0.0, n) for c, n in zip(self.vertex_certificates, self.vertices)]
        return max(vals)

    def as_dict(self) -> dict:
        d: dict = {"vertices": list(self.vertices)}
        if self.hinf_bound is not None:
            w = self.worst_hinf_achieved
            d.update({"hinf_bound": self.hinf_bound, "vertex_hinf_levels": list(self.vertex_hinf_levels),
                      "worst_hinf_achieved": w[0], "worst_hinf_at": w[1]})
        if self.h2_bound is not None:
            w2 = self.worst_h2_achieved
            d.update({"h2_bound": self.h2_bound, "h2_guarantee": "quadratic guaranteed cost: one (X, Z) at every "
                      "vertex proves ||T_zw||_2 <= h2_bound for every plant of the convex hull",
                      "vertex_h2_levels": list(self.vertex_h2_levels),
                      "vertex_h2_norms": [c.h2_achieved for c in self.vertex_certificates],
                      "worst_h2_achieved": w2[0], "worst_h2_at": w2[1],
                      "interior_h2": None if self.interior is None else self.interior.as_dict()})
        d.update({"vertex_certificates": [{"vertex": n, **c.as_dict()} for n, c in zip(self.vertices,
                                                                                       self.vertex_certificates)],
                  "ok": self.ok, "elapsed_s": self.elapsed_s})
        if self.robust_rmax is not None:
            d["robust_rmax_deg_s"] = self.robust_rmax.rmax_deg_s
            d["robust_rmax_limiting_vertex"] = self.robust_rmax.limiting_vertex
        if self.parameter_dependent is not None:
            d["parameter_dependent"] = self.parameter_dependent
        return d


def robust_lmi_synthesis(nominal: LtiPlant, vertex_plants: list[LtiPlant], names: list[str], goals: DesignGoals,
                         rmax_rtol: float = 1e-3,
                         interior: Sequence[tuple[str, LtiPlant]] | None = None) -> RobustLmiResult:
    """One K for ``nominal`` and every plant of ``vertex_plants`` (named ``names``); raises
    NumericalError with what to change when no solver attempt re-verifies at every vertex.

    Parameters
    ----------
    nominal : LtiPlant
        The nominal plant (a vertex of its own; its scaling is used for all).
    vertex_plants : list of LtiPlant
        The vertex plants of the set.
    names : list of str
        Their names.
    goals : DesignGoals
        Objective ``hinf`` or ``h2`` (:data:`ROBUST_OBJECTIVES`), bounds, region, r_max.
    rmax_rtol : float
        Relative bracket of the independent r_max certificates.
    interior : sequence of (str, LtiPlant), optional
        Named plants inside the set at which an H2 bound is checked as evidence (None:
        :func:`hull_samples` of the vertex plants).

    Returns
    -------
    RobustLmiResult
    """
    import cvxpy as cp

    t0 = time.perf_counter()
    if goals.objective not in ROBUST_OBJECTIVES:
        raise SpecError(None, "design.objective", "objective: hinf or h2 for a robust design over the loading set",
                        f"objective: {goals.objective}")
    plants = [nominal] + list(vertex_plants)
    labels = ["nominal"] + list(names)
    use_hinf, use_h2 = goals.uses_hinf, goals.uses_h2
    if use_h2 and any(p.C_2 is None and np.any(p.D_zw != 0) for p in plants):
        raise SpecError(None, "design", "a separate H2 output (C_2, D_2u): the H2 norm with the feed-through "
                        "D_zw != 0 is infinite", "an H2 objective or bound with D_zw != 0 and no C_2")
    form = hinf_form(use_hinf, use_h2)
    sc = choose_scaling(nominal)
    scaled = [sc.scale_plant(p) for p in plants]
    # port-starboard symmetry shared by every plant: the solver's point is replaced by its average with
    # its mirror image (feasible with the same levels, module docstring), so the gain is exactly symmetric
    sig = common_mirror_signature(plants)
    mirror = None if sig is None else sig.x
    n, m = nominal.n, nominal.m
    groups = goals.groups()
    r_design = None if goals.rmax_rad_s is None else goals.rmax_rad_s * (1 + RMAX_DESIGN_MARGIN)
    X = cp.Variable((n, n), symmetric=True)
    Y = cp.Variable((m, n))
    g = cp.Variable(nonneg=True) if use_hinf else None        # t = g^2 in the 'square' form
    Z = cp.Variable((nominal.h2_C.shape[0],) * 2, symmetric=True) if use_h2 else None

    def constraints(eps: float) -> list:
        cons = [X >> eps * np.eye(n)]
        for ps in scaled:
            if g is not None:
                F = brl_sq_matrix(ps, X, Y, g, lib=cp) if form == "square" else brl_matrix(ps, X, Y, g, lib=cp)
                cons.append(sym(F) << -eps * np.eye(F.shape[0]))
            if Z is not None:
                L, W = h2_matrices(ps, X, Y, Z, lib=cp)
                cons += [sym(L) << -eps * np.eye(n), sym(W) >> 0]
            for piece in goals.region:
                R = region_matrix(piece, ps, X, Y, lib=cp)
                cons.append(sym(R) << -eps * np.eye(R.shape[0]))
            if r_design is not None:
                Lp, Lm = rmax_matrices(ps, X, Y, r_design)
                cons += [sym(Lp) << -eps * np.eye(n), sym(Lm) << -eps * np.eye(n)]
        if goals.hinf_bound is not None and g is not None:
            if form == "square":    # as the nominal synthesis: room for the float64 re-check's ladder
                cons.append(g <= ((1.0 - BOUND_MARGIN) * goals.hinf_bound / sc.g_inf) ** 2)
            else:
                cons.append(g <= goals.hinf_bound / sc.g_inf)
        if goals.h2_bound is not None and Z is not None:
            cons.append(cp.trace(Z) <= ((1.0 - BOUND_MARGIN) * goals.h2_bound / sc.g_2) ** 2)
        return cons

    prob = cp.Problem(cp.Minimize(g if goals.objective == "hinf" else cp.trace(Z)), constraints(EPS_LMI))
    attempts, reasons = [], []
    samples = [] if not use_h2 else list(interior) if interior is not None else hull_samples(plants)

    def recheck(Xs: np.ndarray, Ys: np.ndarray, gv: float | None,
                Zs: np.ndarray | None) -> tuple[list[float], list[float], list[str]]:
        levels, levels2, bad = [], [], []
        for lab, ps in zip(labels, scaled):
            chk = check_lmis(ps, goals, groups, Xs, Ys, gv, Zs, r_design, form)
            bad += [f"{lab}: {k}" for k, c in chk["checks"].items() if not c.ok]
            if gv is not None:
                levels.append(chk["hinf_level"] * sc.g_inf if chk["hinf_level"] is not None else float("nan"))
            if Zs is not None:
                tz = chk["h2_level_sq"]
                levels2.append(float(np.sqrt(tz)) * sc.g_2 if tz is not None and np.isfinite(tz) else float("nan"))
        return levels, levels2, bad

    def second_stage(first_bound: float):
        """(Xs, Ys, g, K, levels, SecondStage) of the unique point, or (None, ..., SecondStage) when the
        first stage stands."""
        assert g is not None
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
        Ys2 = np.asarray(Y.value)
        if sig is not None:
            Xs2, Ys2 = sig.symmetric_X(Xs2), sig.symmetric_gain(Ys2)
        try:
            Kq = quantise_gain(-np.linalg.solve(Xs2, Ys2.T).T)
        except np.linalg.LinAlgError:
            return None, SecondStage(Uniqueness.FIRST_STAGE, cap, str(out2.status), "second stage: X singular")
        if sig is not None:
            Kq = sig.symmetric_gain(Kq)
        Yq = -Kq @ Xs2
        levels2, _, bad2 = recheck(Xs2, Yq, cap_s, None)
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
        if X.value is None or Y.value is None or (g is not None and g.value is None) or (
                Z is not None and Z.value is None) or out.status not in (
                SolverStatus.OPTIMAL, SolverStatus.OPTIMAL_INACCURATE):
            reasons.append(f"{solver}: {out.status}")
            continue
        Xs, Ys = 0.5 * (X.value + X.value.T), np.array(Y.value)
        gv = None if g is None else float(np.asarray(g.value))
        Zs = None if Z is None else sym(np.asarray(Z.value))
        if sig is not None:
            Xs, Ys = sig.symmetric_X(Xs), sig.symmetric_gain(Ys)
            Zs = None if Zs is None else sig.symmetric_Z(Zs)
        levels, levels_h2, bad = recheck(Xs, Ys, gv, Zs)
        if bad or not np.all(np.isfinite(levels)) or not np.all(np.isfinite(levels_h2)):
            reasons.append(f"{solver} ({out.status}): float64 re-check failed at " + ", ".join(bad[:4]))
            continue
        bound = float(max(levels)) if levels else None
        bound2 = float(max(levels_h2)) if levels_h2 else None
        if goals.hinf_bound is not None and bound is not None and bound > goals.hinf_bound:
            reasons.append(f"{solver}: certified level {bound:.8g} exceeds the bound after round-off")
            continue
        if goals.h2_bound is not None and bound2 is not None and bound2 > goals.h2_bound:
            reasons.append(f"{solver}: certified H2 level {bound2:.8g} exceeds the bound after round-off")
            continue
        Ks = -np.linalg.solve(Xs, Ys.T).T
        K = sc.unscale_gain(Ks if sig is None else sig.symmetric_gain(Ks))
        first = (Xs, Ys, gv, K, levels)
        if goals.objective == "hinf" and form == "linear" and bound is not None:
            unique, stage = second_stage(bound)
        else:
            unique, stage = None, SecondStage(Uniqueness.FIRST_STAGE, reason=NO_SECOND_STAGE)
        found = None
        for Xc, Yc, gc, Kc, lv in ((unique, first) if unique is not None else (first,)):
            bc = float(max(lv)) if lv else None
            certs = tuple(certify_closed_loop(p, goals, Kc, bc, bound2, rmax_rtol, mirror) for p in plants)
            rr = None
            if goals.rmax_rad_s is not None:
                rr = robust_rmax([p.closed_loop(Kc)["A"] for p in plants], labels, nominal.S_T, rmax_rtol, mirror)
            inside = None if bound2 is None else interior_h2(samples, Kc, bound2)
            if not all(c.ok for c in certs) or (rr is not None and rr.rmax_rad_s < goals.rmax_rad_s) or (
                    inside is not None and not inside.ok):
                if unique is not None and Kc is unique[3]:
                    stage = SecondStage(Uniqueness.FIRST_STAGE, stage.level_cap, stage.status,
                                        "independent certificate of the second stage's gain did not pass at "
                                        "every vertex")
                    continue
                if rr is not None and rr.rmax_rad_s < goals.rmax_rad_s:
                    reasons.append(f"{solver}: robust r_max {rr.rmax_deg_s:.1f} deg/s below the prescribed value")
                    break
                if inside is not None and not inside.ok:
                    reasons.append(f"{solver}: H2 norm {inside.max_h2:.8g} at {inside.max_at} inside the set "
                                   f"exceeds the guaranteed bound {bound2:.8g}")
                    break
            found = (Xc, Yc, gc, Kc, lv, bc, certs, rr, inside)
            break
        if found is None:
            continue
        Xs, Ys, gv, K, levels, bound, certs, rr, inside = found
        nominal_chk = check_lmis(scaled[0], goals, groups, Xs, Ys, gv, Zs, r_design, form)
        res = LmiResult(nominal, goals, K, sc.unscale_X(Xs), (sc.S_u[:, None] * Ys) / sc.T[None, :], bound, bound2,
                        r_design, nominal_chk["checks"], certs[0], solver, out.status, solver_version(solver), sc,
                        attempts=attempts, synthesis_s=time.perf_counter() - t0)
        res.second_stage = stage
        return RobustLmiResult(res, tuple(labels), bound, certs, rr, tuple(levels), attempts,
                               time.perf_counter() - t0, bound2, tuple(levels_h2), inside)
    raise NumericalError(
        "numerical trouble in the robust LMI synthesis over the loading set (not a proof of infeasibility): "
        f"no solver attempt re-verified at every vertex ({'; '.join(reasons)}). What to change in the spec: "
        "a smaller loading set (narrower ranges or fewer conditions), a looser design.rmax_deg_s, "
        "design.hinf_bound or design.h2_bound, a bounded region (a disk) if there is none, or design.robust: "
        "false to design for the nominal model and certify over the set")


__all__ = ["INTERIOR_SAMPLES", "INTERIOR_SEED", "ROBUST_OBJECTIVES", "InteriorH2", "RobustLmiResult", "hull_plant",
           "hull_samples", "interior_h2", "robust_lmi_synthesis"]
