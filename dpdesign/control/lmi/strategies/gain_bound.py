"""The gain-bound strategy (issue 14, item 1; :mod:`dpdesign.control.lmi.gainbound`): a multiobjective
design of thesis 5.3.2 whose LMI infimum over one common X ((5.31), (5.37), (5.41)) is approached only
by high gain -- X turning singular, K = -Y X^-1 (5.32) growing without bound -- is made well-posed:
the LMIs are first solved as given (:class:`.lmi_attempts.LmiStrategy` watching for a singular X);
when the infimum is approached by high gain, or the solve ends in numerical trouble with a spec's
``design.max_gain``, the objective's level is bisected with fixed-level feasibility problems (their
central solutions) under ||K||_2 <= max_gain (the spec's bound, else the automatic one of
:func:`.gainbound.automatic_bound`), a level accepted when its solution re-verifies in float64, passes
the independent closed-loop check and meets the gain bound.  None when no level does: the LMIs are
then solved as given (the next strategy) with their own diagnosis.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from dpdesign.control.lmi.certificate import certify_closed_loop
from dpdesign.control.lmi.context import SynthesisContext
from dpdesign.control.lmi.decode import decode_and_check
from dpdesign.control.lmi.gainbound import (
    LEVEL_RTOL,
    MAX_LEVEL_SOLVES,
    GainBound,
    GainBoundOrigin,
    LevelEnd,
    automatic_bound,
)
from dpdesign.control.lmi.results import LmiResult
from dpdesign.control.lmi.strategies.base import StrategyName
from dpdesign.control.lmi.strategies.lmi_attempts import HighGain, LmiStrategy
from dpdesign.control.lmi.unique import SecondStage, Uniqueness
from dpdesign.core import progress
from dpdesign.core.errors import NotCertifiedError, NumericalError


class GainBoundStrategy:
    """The LMIs as given, and the gain-bounded level search where their infimum is approached by high gain
    (module docstring)."""

    name = StrategyName.GAIN_BOUND

    def accepts(self, ctx: SynthesisContext) -> bool:
        """A multiobjective design (a bound, region, r_max or gain bound) with ``well_posed`` on.

        Parameters
        ----------
        ctx : SynthesisContext

        Returns
        -------
        bool
        """
        return bool(not ctx.goals.single_objective and ctx.well_posed)

    def solve(self, ctx: SynthesisContext) -> LmiResult | None:
        """The LMIs as given if they certify without high gain, else the level search.

        Parameters
        ----------
        ctx : SynthesisContext

        Returns
        -------
        LmiResult or None
            None when the level search certified no level (or no gain bound is known).
        """
        base = ctx.goals
        first = None
        try:
            res = LmiStrategy(watch_high_gain=True).solve(ctx)
            if base.max_gain is not None:
                res.gain_bound = GainBound(float(base.max_gain), GainBoundOrigin.SPEC, ctx.lqr_gain_norm)
            return res
        except HighGain as hg:
            first = hg.level
        except (NumericalError, NotCertifiedError):
            if base.max_gain is None:   # minimised without a bound: today's outcome stands
                raise
        kmax, origin = base.max_gain, GainBoundOrigin.SPEC
        if kmax is None:
            kmax, origin = automatic_bound(ctx.lqr_gain_norm), GainBoundOrigin.AUTOMATIC
        return None if kmax is None else level_search(ctx, float(kmax), origin, first)


def level_search(ctx: SynthesisContext, kmax: float, origin: GainBoundOrigin, first: float | None) -> LmiResult | None:
    """Bisection on the objective's level with fixed-level feasibility problems (central
    solutions, :mod:`.gainbound`), accepting a level when its solution re-verifies in float64,
    passes the independent closed-loop check and has ||K||_2 <= ``kmax``.

    Parameters
    ----------
    ctx : SynthesisContext
        Its ``goals`` carry ``max_gain = kmax`` while the search runs.
    kmax : float
        The gain bound (original units).
    origin : GainBoundOrigin
        Who set it.
    first : float or None
        The unbounded solve's (uncertified) minimum level, the search's start.

    Returns
    -------
    LmiResult or None
        The lowest certified level found, None if no level did.
    """
    t0 = time.perf_counter()
    obj = ctx.goals.objective
    key = "hinf_bound" if obj == "hinf" else "h2_bound"
    groups = tuple(dict.fromkeys(ctx.goals.groups() + (key,)))
    user = getattr(ctx.goals, key)
    solver = ctx.solvers[0]
    sc = ctx.scalings[0]
    base = ctx.goals
    ctx.goals = replace(base, max_gain=kmax)
    lo, hi, best, n_solves, end = 0.0, None, None, 0, LevelEnd.BRACKET
    gain_limited = False
    level = (first if first and np.isfinite(first) else (sc.g_inf if obj == "hinf" else sc.g_2)) * 1.5
    if user is not None:
        level = min(level, user)
    try:
        while n_solves < MAX_LEVEL_SOLVES:
            n_solves += 1
            status, v = ctx.run(groups, obj, {key: level}, 0, solver, "direct", feasibility=True)
            ok = False
            if ctx.candidate(status):
                res = decode_and_check(ctx, v, 0, groups, solver, status)
                if isinstance(res, str):
                    gain_limited = gain_limited or "max_gain" in res
                else:
                    res.certificate = certify_closed_loop(ctx.plant, ctx.goals, res.K, res.hinf_bound,
                                                          res.h2_bound, ctx.rmax_rtol,
                                                          None if ctx.signature is None else ctx.signature.x)
                    ok = res.certificate.ok
                    if ok:
                        ctx.tighten_hinf(res)
                        best, hi = res, min(level, res.objective_value)
                        best.gain_bound = GainBound(kmax, origin, ctx.lqr_gain_norm, LevelEnd.BRACKET, lo,
                                                    first, n_solves)
                        best.goals = base
                        ctx.best = best
            if not ok:
                lo = level
                if hi is None and user is not None:
                    break
            progress.report(f"lmi: level search step {n_solves}: {obj} level {level:.8g} "
                            f"{'certified' if ok else 'not certified'}; bracket [{lo:.8g}, "
                            f"{'-' if hi is None else f'{hi:.8g}'}], {time.perf_counter() - ctx.t_solve:.1f} s")
            if hi is not None and hi - lo <= LEVEL_RTOL * hi:
                break
            level = 0.5 * (lo + hi) if hi is not None else level * 2.0
    finally:
        ctx.goals = base
    if best is None:
        return None
    if gain_limited:
        end = LevelEnd.GAIN_LIMITED
    best.goals = base
    best.attempts = list(ctx.attempts)
    best.synthesis_s = time.perf_counter() - t0
    best.gain_bound = GainBound(kmax, origin, ctx.lqr_gain_norm, end, lo, first, n_solves)
    best.second_stage = SecondStage(Uniqueness.FIRST_STAGE, reason="the gain-bounded level search's central "
                                                                     "solution (no second stage)")
    return best
