"""The LMI strategy: the multiobjective LMIs of thesis 5.3.2 over one common X -- (5.31) H-inf,
(5.33) H2, (5.37) pole region, (5.41) prescribed r_max, Theorems 5.2-5.3 -- minimising the objective,
attempt by attempt: the first solver on the scaled plant first; Clarabel directly on the conic data,
then through cvxpy (a different formulation of the same LMIs, without the symmetry reduction), then
the other solvers.  Each solved point is decoded (K = -Y X^-1 (5.32)) and re-checked in float64
(:func:`dpdesign.control.lmi.decode.decode_and_check`; on the large-problem path a point whose common X
fails is certified on its closed loop instead), made unique by the second stage (:mod:`..second_stage`)
and checked independently on its closed loop (:mod:`..certificate`).

Before any solve, the closed-form conflicts of :mod:`..advice` (an empty region, uncontrollable modes)
are refused.  A solver's proof of infeasibility becomes the diagnosis of :mod:`..diagnosis`
(:class:`~dpdesign.core.errors.InfeasibleError`); no certified attempt at all, its
:func:`~dpdesign.control.lmi.diagnosis.undecided_error`.  With ``watch_high_gain`` the strategy stops
(:class:`HighGain`) as soon as a solver's X is numerically singular: the infimum approached by high
gain (:func:`.gainbound.high_gain`), which :mod:`.gain_bound` then bounds.
"""

from __future__ import annotations

import time

from dpdesign.control.lmi.advice import fixed_mode_conflict, infeasible
from dpdesign.control.lmi.certificate import certify_closed_loop
from dpdesign.control.lmi.context import SynthesisContext
from dpdesign.control.lmi.decode import decode_and_check
from dpdesign.control.lmi.diagnosis import relaxation_proof, undecided_error
from dpdesign.control.lmi.gainbound import high_gain
from dpdesign.control.lmi.objectives import hinf_level
from dpdesign.control.lmi.regions import region_intersection
from dpdesign.control.lmi.results import LmiResult
from dpdesign.control.lmi.strategies.base import StrategyName
from dpdesign.control.lmi.unique import SecondStage, Uniqueness
from dpdesign.core.solvers import INFEASIBLE, SolverStatus, time_limit_reached


class HighGain(Exception):
    """The unbounded problem's infimum is approached by high gain (:func:`.gainbound.high_gain`);
    ``level``: the solver's (inaccurate, uncertified) minimum level, original units."""

    def __init__(self, level: float | None):
        super().__init__("high gain")
        self.level = level


def attempt_plan(ctx: SynthesisContext) -> list[tuple[int, str, str]]:
    """The LMI attempts in order: per solver, its interfaces (direct first where it has one, cvxpy as the
    fall-back), each over every scaling.

    Parameters
    ----------
    ctx : SynthesisContext

    Returns
    -------
    list of tuple
        (scaling index, solver, interface).
    """
    plan: list[tuple[int, str, str]] = []
    for s in ctx.solvers:
        ifaces = ["direct"] if ctx.direct_for(s) else []
        if ctx.cvxpy_fallback or not ifaces:
            ifaces.append("cvxpy")
        plan.extend((k, s, i) for i in ifaces for k in range(len(ctx.scalings)))
    return plan


class LmiStrategy:
    """The LMIs minimising the objective (module docstring).

    Parameters
    ----------
    watch_high_gain : bool
        Stop with :class:`HighGain` as soon as a direct solve's X is numerically singular.
    """

    name = StrategyName.LMI

    def __init__(self, watch_high_gain: bool = False):
        self.watch_high_gain = watch_high_gain

    def accepts(self, ctx: SynthesisContext) -> bool:
        """Every problem: the LMIs pose every goal (the last strategy of the chain).

        Parameters
        ----------
        ctx : SynthesisContext

        Returns
        -------
        bool
        """
        return True

    def solve(self, ctx: SynthesisContext) -> LmiResult:
        """The first attempt of :func:`attempt_plan` that certifies.

        Parameters
        ----------
        ctx : SynthesisContext

        Returns
        -------
        LmiResult
            Never None: without a certified attempt it raises InfeasibleError, NumericalError or
            NotCertifiedError (or :class:`HighGain` when watching).
        """
        t0 = time.perf_counter()
        groups = ctx.goals.groups()
        geo = region_intersection(ctx.goals.region)
        if geo.empty:  # closed form: no point for the poles (the spec parser refuses this first)
            raise infeasible({"message": f"infeasible: {geo.message(ctx.goals.region)}",
                              "conflicts": [["region"]], "verdicts": {}, "advice": ["make the pieces overlap"]})
        fixed = fixed_mode_conflict(ctx.scaled[0], ctx.goals)
        if fixed is not None:
            raise infeasible(fixed)
        problems: list[str] = []
        proof_tried = False
        for k, solver, iface in attempt_plan(ctx):
            if (solver != "CLARABEL" and not proof_tried
                    and any(a.status == SolverStatus.INFEASIBLE_INACCURATE for a in ctx.attempts)):
                # Clarabel came close to an infeasibility proof: the relaxation proof (Clarabel,
                # to optimality) is cheaper and more reliable than a first-order fall-back
                proof_tried = True
                proof = relaxation_proof(ctx)
                if proof is not None:
                    raise infeasible(ctx.diagnose(proof=proof))
            status, v = ctx.run(groups, k=k, solver=solver, interface=iface)
            where = f"{solver}{' direct' if iface == 'direct' else ''} ({ctx.scalings[k].method})"
            if self.watch_high_gain and status not in INFEASIBLE and high_gain(v.X.value) and iface == "direct":
                raise HighGain(None if hinf_level(v) is None or ctx.goals.objective != "hinf"
                               else hinf_level(v) * ctx.scalings[k].g_inf)
            if status in INFEASIBLE:
                diag = ctx.diagnose(k, solver)
                raise infeasible(diag)
            if not ctx.candidate(status):
                problems.append(f"{where}: status {status}"
                                + (f", {ctx.attempts[-1].error}" if ctx.attempts[-1].error else ""))
                if time_limit_reached(status):  # the caller's time budget, not numerical trouble: stop here
                    problems.append("Clarabel time limit reached; no further attempts")
                    break
                continue
            res = decode_and_check(ctx, v, k, groups, solver, status)
            if isinstance(res, str) and ctx.large:
                rep = ctx.closed_loop_result(v, k, solver, status)
                if rep is not None:
                    ctx.attempts[-1].note = f"{res}; certified on the closed loop instead"
                    res = rep
            if isinstance(res, str):
                problems.append(f"{where}: {res}")
                ctx.attempts[-1].note = res
                if ctx.large and iface == "direct" and getattr(ctx.problem(k, groups, ctx.goals.objective,
                                                                            iface)[1], "hit_time_limit", False):
                    problems.append("SCS time limit reached; no further attempts")
                    break
                continue
            cand = self._unique_and_certified(ctx, res, k, groups, where, problems, t0)
            ctx.setup_counted = True
            if cand is None:
                continue
            cand.attempts = list(ctx.attempts)
            return cand
        raise undecided_error(ctx, problems, proof_tried)

    @staticmethod
    def _unique_and_certified(ctx: SynthesisContext, res: LmiResult, k: int, groups: tuple[str, ...], where: str,
                              problems: list[str], t0: float) -> LmiResult | None:
        """The second stage's unique gain of the certified first stage ``res`` and the independent
        closed-loop check: the unique gain if it passes, else the first stage (its ``second_stage`` saying
        why), else None (the failure added to ``problems``)."""
        unique = ctx.second_stage(res, k, groups)
        for cand in ((unique, res) if unique is not res else (res,)):
            cand.synthesis_s = time.perf_counter() - t0 + (0.0 if ctx.setup_counted else ctx.setup_s)
            if ctx.independent:
                t1 = time.perf_counter()
                cand.certificate = certify_closed_loop(ctx.plant, ctx.goals, cand.K, cand.hinf_bound,
                                                       cand.h2_bound, ctx.rmax_rtol,
                                                       None if ctx.signature is None else ctx.signature.x)
                cand.certificate_s = time.perf_counter() - t1
                if not cand.certificate.ok:
                    if cand is unique and unique is not res:
                        res.second_stage = SecondStage(Uniqueness.FIRST_STAGE, unique.second_stage.level_cap,
                                                       unique.second_stage.status,
                                                       "independent closed-loop check of the second stage "
                                                       "failed: " + "; ".join(cand.certificate.failures))
                        continue
                    problems.append(f"{where}: independent closed-loop check failed: "
                                    + "; ".join(cand.certificate.failures))
                    return None
                ctx.tighten_hinf(cand)
            return cand
        return None
