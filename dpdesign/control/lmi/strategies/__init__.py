"""The solve strategies of the LMI synthesis (thesis 5.3.2 (5.29)-(5.43), Theorems 5.2-5.3), each
behind the :class:`~.base.Strategy` interface (``accepts(ctx)``, ``solve(ctx)``):

* :class:`~.riccati_optimum.RiccatiStrategy`: the Riccati optimum of a pure H-inf or H2 objective
  (:mod:`dpdesign.control.lmi.riccati`), certified with the same float64 re-checks;
* :class:`~.central_family.CentralStrategy`: for H-inf with a region of half-planes and disks, the
  lowest central Riccati controller in the region (:mod:`dpdesign.control.lmi.central`);
* :class:`~.gain_bound.GainBoundStrategy`: a multiobjective design whose infimum is approached by high
  gain, solved by the fixed-level search under ||K||_2 <= max_gain (:mod:`dpdesign.control.lmi.gainbound`);
* :class:`~.lmi_attempts.LmiStrategy`: the LMIs minimising the objective, solver by solver and scaling
  by scaling, with the diagnosis of an infeasible or undecided problem (the last of the chain: it
  accepts every problem).

The orchestrator :class:`dpdesign.control.lmi.synthesis.LmiSynthesiser` picks them (:data:`CHAIN`):
the Riccati optimum first; then the central family where it applies (from
:data:`dpdesign.control.lmi.central.CENTRAL_STATES` states a certified member is the design); then the
first LMI strategy that accepts and returns a design (:data:`LMI_CHAIN`, :func:`first_result`), the
lower certified H-inf level of it and a central member being kept.  The robust design over a loading
set (:mod:`dpdesign.control.lmi.robust_synthesis`) is a design of its own, not a strategy of this
synthesiser.
"""

from __future__ import annotations

from collections.abc import Sequence

from dpdesign.control.lmi.context import SynthesisContext
from dpdesign.control.lmi.results import LmiResult
from dpdesign.control.lmi.strategies.base import Strategy, StrategyName
from dpdesign.control.lmi.strategies.central_family import CentralStrategy
from dpdesign.control.lmi.strategies.gain_bound import GainBoundStrategy
from dpdesign.control.lmi.strategies.lmi_attempts import HighGain, LmiStrategy
from dpdesign.control.lmi.strategies.riccati_optimum import RiccatiStrategy

#: the LMI strategies in the order they are tried (the last accepts every problem)
LMI_CHAIN: tuple[Strategy, ...] = (GainBoundStrategy(), LmiStrategy())
#: every strategy in the order the orchestrator considers them
CHAIN: tuple[Strategy, ...] = (RiccatiStrategy(), CentralStrategy(), *LMI_CHAIN)


def accepted(strategies: Sequence[Strategy], ctx: SynthesisContext) -> list[StrategyName]:
    """The names of the strategies that accept the running synthesis' problem, in order.

    Parameters
    ----------
    strategies : sequence of Strategy
    ctx : SynthesisContext

    Returns
    -------
    list of StrategyName
    """
    return [s.name for s in strategies if s.accepts(ctx)]


def first_result(strategies: Sequence[Strategy], ctx: SynthesisContext) -> LmiResult | None:
    """The design of the first strategy that accepts the problem and returns one.

    Parameters
    ----------
    strategies : sequence of Strategy
    ctx : SynthesisContext

    Returns
    -------
    LmiResult or None
        None when no strategy returned a design.
    """
    for strategy in strategies:
        if strategy.accepts(ctx):
            res = strategy.solve(ctx)
            if res is not None:
                return res
    return None


__all__ = ["CHAIN", "LMI_CHAIN", "CentralStrategy", "GainBoundStrategy", "HighGain", "LmiStrategy",
           "RiccatiStrategy", "Strategy", "StrategyName", "accepted", "first_result"]
