"""The Riccati strategy: the optimum of a pure H-inf or H2 objective (no bound, region, r_max or gain
bound) from the Riccati equations of :mod:`dpdesign.control.lmi.riccati`, certified like every LMI
design: the variables X = g P^-1, Y = -K X re-checked in float64 in the bounded-real inequality (5.31)
(H-inf; where P is too ill-conditioned for that, the bounded-real inequality in P itself, the analysis
Riccati solution with a margin a little above, else the design's P, and for a near-optimal high-gain
loop its own bounded-real certificate formed in double-double) or in the H2 inequalities (5.33), then
the independent closed-loop certificate (:mod:`dpdesign.control.lmi.certificate`).  None (the LMIs then
run) when no regularisation of the design certifies.

:func:`single_objective_optimum` is the same optimum as a lower bound of a multiobjective level.
"""

from __future__ import annotations

import time

import numpy as np

from dpdesign.control.lmi import riccati
from dpdesign.control.lmi.certificate import certify_closed_loop
from dpdesign.control.lmi.context import SynthesisContext
from dpdesign.control.lmi.decode import closed_loop_norm
from dpdesign.control.lmi.objectives import check_lmis
from dpdesign.control.lmi.results import LmiResult
from dpdesign.control.lmi.strategies.base import StrategyName
from dpdesign.core.solvers import SolverStatus


def riccati_design(ctx: SynthesisContext, reg: float = riccati.REG) -> riccati.RiccatiDesign | None:
    """The Riccati design of the objective in the first scaling's coordinates.

    Parameters
    ----------
    ctx : SynthesisContext
    reg : float
        The regularisation of the H-inf game Riccati equation (:data:`.riccati.REGS`).

    Returns
    -------
    RiccatiDesign or None
        None where the Riccati route does not apply; raises numpy's LinAlgError or ValueError when
        the equations fail.
    """
    ps = ctx.scaled[0]
    if ctx.goals.objective == "hinf":
        return riccati.hinf_riccati(ps, ctx.goals.suboptimality or riccati.DEFAULT_SUBOPTIMALITY, reg=reg,
                                    bracket=ctx.gamma_bracket())
    return riccati.h2_riccati(ps)


def single_objective_optimum(ctx: SynthesisContext) -> float | None:
    """The optimum of the objective alone (no bound, region or r_max), from the Riccati
    equations: a lower bound of any level the multiobjective design can certify.

    Parameters
    ----------
    ctx : SynthesisContext

    Returns
    -------
    float or None
        Original units; None where the equations do not apply.
    """
    try:
        d = riccati_design(ctx)
    except (np.linalg.LinAlgError, ValueError):
        return None
    if d is None:
        return None
    sc = ctx.scalings[0]
    return float(d.optimum * (sc.g_inf if ctx.goals.objective == "hinf" else sc.g_2))


class RiccatiStrategy:
    """The Riccati optimum of a pure objective (module docstring)."""

    name = StrategyName.RICCATI

    def accepts(self, ctx: SynthesisContext) -> bool:
        """A pure H-inf or H2 objective with the Riccati route enabled.

        Parameters
        ----------
        ctx : SynthesisContext

        Returns
        -------
        bool
        """
        return bool(ctx.goals.single_objective and ctx.riccati)

    def solve(self, ctx: SynthesisContext) -> LmiResult | None:
        """The Riccati design as an LmiResult after the float64 re-check of its LMIs and the
        independent closed-loop certificate.

        Parameters
        ----------
        ctx : SynthesisContext

        Returns
        -------
        LmiResult or None
            None: the LMI path then runs.
        """
        t0 = time.perf_counter()
        ps, sc, hinf = ctx.scaled[0], ctx.scalings[0], ctx.goals.objective == "hinf"
        d = chk = None
        sub = ctx.goals.suboptimality or riccati.DEFAULT_SUBOPTIMALITY
        for reg in (riccati.REGS if hinf else (0.0,)):
            try:
                d = riccati_design(ctx, reg)
            except (np.linalg.LinAlgError, ValueError):
                d = None
            if d is None:
                if not hinf:
                    return None
                continue
            if not hinf:
                chk = check_lmis(ps, ctx.goals, (), d.X, d.Y, None, d.Z, None)
                cands = [chk]
            else:
                # (5.31) itself at X = g P^-1, Y = -K X; where P is too ill-conditioned for that, the
                # bounded-real inequality in P (the analysis Riccati solution with a margin at a level
                # a little above, else the design's P)
                cands = [check_lmis(ps, ctx.goals, (), d.X, d.Y, d.level, None, None)]
                g_a = d.level * (1.0 + sub)
                Pa = riccati.analysis_P(ps, d.K, g_a)
                for P_, g_ in ((Pa, g_a), (d.P, d.level)):
                    if P_ is not None:
                        level, checks = riccati.hinf_certificate(ps, d.K, P_, g_)
                        cands.append({"checks": checks, "hinf_level": level, "h2_level_sq": None})
            passed = [c for c in cands if all(x.ok for x in c["checks"].values())
                      and not (hinf and not np.isfinite(c["hinf_level"]))]
            if not passed and hinf:
                # a near-optimal high-gain closed loop (40-80 states) whose float64 rounding exceeds its
                # margin: its own bounded-real certificate with the terms formed in double-double
                norm = closed_loop_norm(ps, d.K)
                found = None if norm is None else riccati.accurate_hinf_certificate(ps, d.K, norm)
                if found is not None:
                    passed = [{"checks": found[1], "hinf_level": found[0], "h2_level_sq": None}]
            if passed:   # the lowest certified level of this design
                chk = min(passed, key=lambda c: c["hinf_level"] if hinf else 0.0)
                break
        else:
            return None
        hinf_b = None if chk["hinf_level"] is None else chk["hinf_level"] * sc.g_inf
        h2_b = None if chk["h2_level_sq"] is None else float(np.sqrt(chk["h2_level_sq"])) * sc.g_2
        K = sc.unscale_gain(d.K)
        res = LmiResult(ctx.plant, ctx.goals, K, sc.unscale_X(d.X), (sc.S_u[:, None] * d.Y) / sc.T[None, :], hinf_b,
                        h2_b, None, chk["checks"], None, "riccati", SolverStatus.OPTIMAL,
                        "scipy " + riccati.sla_version(), sc)
        res.single_objective_optimum = float(d.optimum * (sc.g_inf if hinf else sc.g_2))
        res.synthesis_s = time.perf_counter() - t0
        if ctx.independent:
            t1 = time.perf_counter()
            res.certificate = certify_closed_loop(ctx.plant, ctx.goals, K, hinf_b, h2_b, ctx.rmax_rtol,
                                                  None if ctx.signature is None else ctx.signature.x)
            res.certificate_s = time.perf_counter() - t1
            if not res.certificate.ok:
                return None
        return res
