"""The running LMI synthesis as its parts see it (thesis 5.3.2): :class:`SynthesisContext` is what the
solve strategies (:mod:`.strategies`), decode-and-certify (:mod:`.decode`), the second stage
(:mod:`.second_stage`) and the diagnosis (:mod:`.diagnosis`) read and call -- the plant (5.29), its
scalings and scaled copies (:mod:`.conditioning`), the goals, the solver calls with the user's time
budget, and the public entry points that tests and callers may replace on one synthesiser.
:class:`dpdesign.control.lmi.synthesis.LmiSynthesiser` implements it.  :class:`RateHint` is the r_max
certificates' history (Corollary 5.1) a central-family search keeps between its members.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from dpdesign.control.lmi.conditioning import Scaling
from dpdesign.control.lmi.conic import Signature
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.results import Attempt, LmiResult


class RateHint:
    """The r_max certificates' history of one central-family search: the last P found (polished for the
    next member) and whether SCS's first solve was enough (``quick``)."""

    def __init__(self):
        self.P: np.ndarray | None = None
        self.quick = False

    def reset(self) -> None:
        """Forget the history (a new search).

        Returns
        -------
        None
        """
        self.P, self.quick = None, False


class SynthesisContext(Protocol):
    """The running synthesis as the strategies, :mod:`.decode` and :mod:`.diagnosis` see it."""

    plant: LtiPlant
    #: the goals of the running solve (the gain-bound search sets its bound here while it runs)
    goals: DesignGoals
    scalings: list[Scaling]
    scaled: list[LtiPlant]
    signature: Signature | None
    solvers: tuple[str, ...]
    large: bool
    direct: bool
    cvxpy_fallback: bool
    independent: bool
    rmax_rtol: float
    riccati: bool
    use_central: bool
    well_posed: bool
    lqr_gain_norm: float | None
    attempts: list[Attempt]
    deadline: float | None
    t_solve: float
    best: LmiResult | None
    setup_s: float
    setup_counted: bool
    rate_hint: RateHint

    def time_left(self) -> float | None:
        """Seconds left of the user's budget (None: none); raises BudgetExhausted when none is left."""

    def run(self, groups: tuple[str, ...], objective: str | None = None, values: dict | None = None,
            k: int = 0, solver: str | None = None, interface: str | None = None,
            feasibility: bool = False) -> tuple[str, Any]:
        """Solve one subproblem through the problem cache, within the budget; (status, variables)."""

    def problem(self, k: int, groups: tuple[str, ...], objective: str, interface: str = "cvxpy",
                feasibility: bool = False) -> tuple:
        """(variables, problem) of the constraint sets and objective in scaling ``k``, built once."""

    def candidate(self, status: str) -> bool:
        """Whether a solver status's point is decoded and re-checked in float64."""

    def direct_for(self, solver: str) -> bool:
        """Whether ``solver`` is called on the direct conic data."""

    def gamma_bracket(self) -> tuple[float, float] | None:
        """The gamma-iteration's bracket of the H-inf optimum of the first scaled plant, computed once."""

    def second_stage(self, res: LmiResult, k: int, groups: tuple[str, ...]) -> LmiResult:
        """The unique gain of a certified first stage (:func:`.second_stage.second_stage`), or ``res``."""

    def tighten_hinf(self, res: LmiResult) -> None:
        """The closed loop's own H-inf certificate where lower (:func:`.decode.tighten_hinf`)."""

    def closed_loop_result(self, v, k: int, solver: str, status: str) -> LmiResult | None:
        """A point certified on its closed loop instead (:func:`.decode.closed_loop_result`)."""

    def certify_closed_loop_gain(self, Ks: np.ndarray, k: int, solver: str, status: str,
                                 Xs: np.ndarray | None = None, Ys: np.ndarray | None = None) -> LmiResult | None:
        """A fixed gain certified per promise (:func:`.decode.certify_closed_loop_gain`)."""

    def diagnose(self, k: int = 0, solver: str | None = None, proof: str | None = None) -> dict:
        """The diagnosis of an infeasible problem (:func:`.diagnosis.diagnose`)."""

    def certified_at(self, groups, k: int, solver: str, values: dict):
        """Whether constraint sets certify at parameter values (:func:`.diagnosis.certified_at`)."""

    def rmax_advice(self, conflict: tuple[str, ...], k: int = 0, solver: str | None = None) -> str:
        """The largest certified r_max of a conflict (:func:`.diagnosis.rmax_advice`)."""

    def best_achievable(self, conflicts: list[tuple[str, ...]], k: int = 0,
                        solver: str | None = None) -> list[str]:
        """The best achievable value of each norm bound in a conflict (:func:`.diagnosis.best_achievable`)."""

    def numerical_advice(self) -> list[str]:
        """What to change in the spec after numerical trouble (:func:`.advice.numerical_advice`)."""
