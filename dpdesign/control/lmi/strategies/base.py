"""The interface of the solve strategies of the LMI synthesis (thesis 5.3.2): a :class:`Strategy`
says whether it accepts the running synthesis' problem (:meth:`Strategy.accepts`) and applies itself
(:meth:`Strategy.solve`: a certified :class:`~dpdesign.control.lmi.results.LmiResult`, or None when it
has no design and the next strategy is tried; a typed error when it decides the problem, e.g.
:class:`~dpdesign.core.errors.InfeasibleError`), in the manner of cvxpy's solving chain, whose
reductions each say whether they accept a problem and then apply themselves.

A strategy reads and calls the running synthesis through :class:`~dpdesign.control.lmi.context.SynthesisContext`
(the plant, its scalings, the goals, the solver calls with the time budget, the decode-and-certify and
diagnosis entry points).
"""

from __future__ import annotations

from enum import StrEnum
from typing import Protocol

from dpdesign.control.lmi.context import SynthesisContext
from dpdesign.control.lmi.results import LmiResult


class StrategyName(StrEnum):
    """The solve strategies (:mod:`dpdesign.control.lmi.strategies`)."""

    #: the Riccati optimum of a pure H-inf or H2 objective (:mod:`.riccati_optimum`)
    RICCATI = "riccati"
    #: the lowest central Riccati H-inf controller in a region of half-planes and disks (:mod:`.central_family`)
    CENTRAL = "riccati-central"
    #: the fixed-level search under ||K||_2 <= max_gain of a high-gain infimum (:mod:`.gain_bound`)
    GAIN_BOUND = "gain-bound"
    #: the LMIs minimising the objective, solver by solver and scaling by scaling (:mod:`.lmi_attempts`)
    LMI = "lmi"


class Strategy(Protocol):
    """One way to a certified design."""

    name: StrategyName

    def accepts(self, ctx: SynthesisContext) -> bool:
        """Whether the strategy applies to the running synthesis' plant, goals and options.

        Parameters
        ----------
        ctx : SynthesisContext
            The running synthesis.

        Returns
        -------
        bool
        """
        ...

    def solve(self, ctx: SynthesisContext) -> LmiResult | None:
        """The certified design of an accepted problem.

        Parameters
        ----------
        ctx : SynthesisContext
            The running synthesis: its solver calls, attempts and time budget.

        Returns
        -------
        LmiResult or None
            None: the next strategy is tried.  Raises the typed errors of :mod:`dpdesign.core.errors`
            when it decides the problem, and :class:`~dpdesign.control.lmi.results.BudgetExhausted` when
            the time budget ran out.
        """
        ...
