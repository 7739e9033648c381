"""The second stage of the LMI synthesis, run on a certified first stage (:mod:`.unique`): the LMIs of
thesis 5.3.2 ((5.31) H-inf, (5.37) pole region, (5.41) r_max over one common X) re-solved at a decimal
level cap 0.1 % above the certified optimum with the strictly convex objective ||X||_F^2 + ||Y||_F^2.
Its minimiser is unique, so the returned gain does not depend on which near-optimal point the solver's
BLAS kernel led it to (uniqueness -> reproducibility); the gain K = -Y X^-1 (5.32) is rounded to a
power-of-two grid and every inequality re-checked in float64 at it, and the first stage's point stands
when that does not pass (``result.second_stage`` says why).
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

import numpy as np

from dpdesign.control.lmi.objectives import RMAX_DESIGN_MARGIN, check_lmis, hinf_form
from dpdesign.control.lmi.problems import BOUND_MARGIN
from dpdesign.control.lmi.results import Attempt, LmiResult
from dpdesign.control.lmi.unique import SecondStage, Uniqueness, level_cap, quantise_gain, second_stage_problem
from dpdesign.core import progress
from dpdesign.core.solvers import SOLVED, solve, solver_version

if TYPE_CHECKING:
    from dpdesign.control.lmi.context import SynthesisContext


def second_stage(ctx: SynthesisContext, res: LmiResult, k: int, groups: tuple[str, ...]) -> LmiResult:
    """The unique gain of :mod:`.unique` for the certified first-stage ``res`` (scaled coordinates
    ``k``): the LMIs re-solved at the decimal level cap above ``res``'s certified level with the
    margin :data:`.unique.MARGIN` and the strictly convex objective ||X||_F^2 + ||Y||_F^2, the gain
    rounded to its power-of-two grid (mirror zeros kept exact), and every inequality re-checked in
    float64 at (X, -K_q X) with the level at the cap.

    Parameters
    ----------
    ctx : SynthesisContext
        The running synthesis (goals, scalings, signature; its ``attempts`` get the solver call).
    res : LmiResult
        The certified first stage.
    k : int
        Index of the scaling ``res`` was solved in.
    groups : tuple of str
        The constraint sets of the first stage.

    Returns
    -------
    LmiResult
        The new result, or ``res`` itself with ``second_stage`` saying why it stands (the goals are not
        H-inf with the linear bounded-real form, the large-problem path, a solver status other than
        optimal, a failed re-check).
    """
    g = ctx.goals
    form = hinf_form(g.uses_hinf, g.uses_h2)
    if g.objective != "hinf" or form != "linear" or ctx.large or res.hinf_bound is None:
        res.second_stage = SecondStage(Uniqueness.FIRST_STAGE,
                                       reason="the second stage is posed for an H-inf objective alone "
                                              "(linear bounded-real form) below the large-problem size")
        return res
    ps, sc = ctx.scaled[k], ctx.scalings[k]
    cap = level_cap(res.hinf_bound)
    if g.hinf_bound is not None and cap > g.hinf_bound:
        cap = float(g.hinf_bound) * (1.0 - BOUND_MARGIN)
    cap_s = cap / sc.g_inf
    bounds = {}
    if g.hinf_bound is not None:
        bounds["hinf_bound"] = (1.0 - BOUND_MARGIN) * g.hinf_bound / sc.g_inf
    r_param = None if g.rmax_rad_s is None else g.rmax_rad_s * (1 + RMAX_DESIGN_MARGIN)
    t0 = time.perf_counter()
    v, prob = second_stage_problem(ps, g, groups, cap_s, r_param, bounds)
    out = solve(prob, "CLARABEL")
    ctx.attempts.append(Attempt(groups, "CLARABEL", sc.method, out.status, time.perf_counter() - t0, out.error,
                                note="second stage (unique gain)"))
    progress.report(f"lmi: second stage at level {cap:.8g}: {out.status} in {time.perf_counter() - t0:.2f} s")

    def stands(reason: str) -> LmiResult:
        res.second_stage = SecondStage(Uniqueness.FIRST_STAGE, cap, str(out.status), reason)
        return res

    if out.status not in SOLVED or v.X.value is None or v.Y.value is None:
        return stands(f"second stage not solved to optimality (status {out.status})")
    Xs = 0.5 * (v.X.value + v.X.value.T)
    if ctx.signature is not None:
        Xs = ctx.signature.symmetric_X(Xs)
    try:
        Ks = -np.linalg.solve(Xs, np.asarray(v.Y.value).T).T
    except np.linalg.LinAlgError:
        return stands("second stage: X singular")
    Kq = quantise_gain(Ks)
    if ctx.signature is not None:
        Kq = ctx.signature.symmetric_gain(Kq)
    Yq = -Kq @ Xs
    r_design = None if g.rmax_rad_s is None else g.rmax_rad_s * (1 + RMAX_DESIGN_MARGIN)
    chk = check_lmis(ps, g, groups, Xs, Yq, cap_s, None, r_design, form)
    bad = [name for name, c in chk["checks"].items() if not c.ok]
    if bad or chk["hinf_level"] is None or not np.isfinite(chk["hinf_level"]):
        return stands("float64 re-check of the rounded second-stage gain failed for " + ", ".join(bad))
    K = sc.unscale_gain(Kq)
    if g.max_gain is not None and not float(np.linalg.norm(K, 2)) <= g.max_gain:
        return stands("the second-stage gain exceeds design.max_gain")
    hinf_b = float(chk["hinf_level"] * sc.g_inf)
    if g.hinf_bound is not None and hinf_b > g.hinf_bound:
        return stands("the second stage's certified level exceeds the requested bound")
    out_res = LmiResult(ctx.plant, g, K, sc.unscale_X(Xs), (sc.S_u[:, None] * Yq) / sc.T[None, :], hinf_b, None,
                        r_design, chk["checks"], None, "CLARABEL", str(out.status), solver_version("CLARABEL"),
                        sc)
    out_res.second_stage = SecondStage(Uniqueness.UNIQUE, cap, str(out.status))
    out_res.gain_bound = res.gain_bound
    return out_res
