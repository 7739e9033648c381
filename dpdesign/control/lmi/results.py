"""The typed results of the multiobjective LMI state-feedback synthesis, thesis 5.3.2 (5.29)-(5.43):
the certified design :class:`LmiResult` (u = -K x with K = -Y X^-1 (5.32), its certified bounds and
diagnostics), one solver call :class:`Attempt`, how a returned design ended :class:`SynthesisOutcome`,
and the end of the user's time budget :class:`BudgetExhausted`.

Every part of the synthesis (the orchestrator :mod:`.synthesis`, the solve strategies of
:mod:`.strategies`, decode-and-certify :mod:`.decode`, the diagnosis :mod:`.diagnosis`) returns or
records these types; none of them solves anything.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

from dpdesign.control.closedloop import sorted_poles
from dpdesign.control.lmi.certificate import IndependentCertificate
from dpdesign.control.lmi.conditioning import Scaling
from dpdesign.control.lmi.gainbound import GainBound
from dpdesign.control.lmi.objectives import DesignGoals, LmiCheck
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.unique import SecondStage
from dpdesign.core.solvers import Certification

CONSERVATISM_NOTE = ("objectives combined over one common Lyapunov matrix X (5.31), (5.33), (5.37), (5.41): "
                     "conservative (each bound could be lower with its own Lyapunov matrix) but certified")


class SynthesisOutcome(StrEnum):
    """How the synthesis ended for a returned (certified) result: COMPLETE, the search finished (the
    result is the best level the method finds); TIME_LIMIT, the user's time budget ran out and the
    result is the best certified point found by then (its bound holds, but a lower one may exist).
    Without any certified point the budget's end is a :class:`~dpdesign.core.errors.TimeLimitError`."""

    COMPLETE = "complete"
    TIME_LIMIT = "time_limit"


class BudgetExhausted(Exception):
    """The user's time budget ran out (raised by :meth:`.synthesis.LmiSynthesiser.time_left` before a solver
    call and after one that did not give a candidate; :meth:`.synthesis.LmiSynthesiser.solve` turns it into
    its outcome)."""


@dataclass
class Attempt:
    """One solver call: which constraint sets, solver, scaling, status and time."""

    groups: tuple[str, ...]
    solver: str
    scaling: str
    status: str
    elapsed_s: float
    error: str | None = None
    note: str = ""
    interface: str = "cvxpy"

    def as_dict(self) -> dict:
        """The attempt as the gain file's ``attempts`` entry.

        Returns
        -------
        dict
        """
        return {"groups": list(self.groups), "solver": self.solver, "interface": self.interface,
                "scaling": self.scaling, "status": self.status, "error": self.error,
                "note": self.note}


@dataclass
class LmiResult:
    """A certified state-feedback design u = -K x with its bounds and diagnostics."""

    plant: LtiPlant
    goals: DesignGoals
    K: np.ndarray
    X: np.ndarray
    Y: np.ndarray
    hinf_bound: float | None        # certified ||T_zw||_inf bound (original units)
    h2_bound: float | None          # certified ||T_z2w||_2 bound
    rmax_design_rad_s: float | None  # the rate at which (5.41) was imposed
    lmi_checks: dict[str, LmiCheck]
    certificate: IndependentCertificate | None
    solver: str
    solver_status: str
    solver_version: str
    scaling: Scaling
    attempts: list[Attempt] = field(default_factory=list)
    synthesis_s: float = 0.0
    certificate_s: float = 0.0
    note: str = CONSERVATISM_NOTE
    #: the gain bound imposed (spec or automatic, :mod:`.gainbound`), None when the problem was solved unbounded
    gain_bound: GainBound | None = None
    #: the optimum of the objective alone (Riccati, :mod:`.riccati`): the answer of a pure objective,
    #: a lower bound of a multiobjective level; None where the Riccati route does not apply
    single_objective_optimum: float | None = None
    #: how the synthesis ended (:class:`SynthesisOutcome`)
    outcome: SynthesisOutcome = SynthesisOutcome.COMPLETE
    #: the H-inf level the common-X LMIs certify, when the closed loop's own bounded-real certificate
    #: (:func:`.decode.tighten_hinf`) certified the lower ``hinf_bound``; else None
    hinf_bound_lmi: float | None = None
    #: the second stage that makes the gain unique (:mod:`.unique`); None: not run (a Riccati or
    #: central design, whose gain is unique by construction)
    second_stage: SecondStage | None = None

    @property
    def gain_norm(self) -> float:
        """||K||_2 in original units, the size of the gain (float64 SVD)."""
        return float(np.linalg.norm(self.K, 2)) if self.K.size else 0.0

    @property
    def objective_value(self) -> float:
        return self.hinf_bound if self.goals.objective == "hinf" else self.h2_bound

    @property
    def status(self) -> Certification:
        return (Certification.CERTIFIED if self.certificate is not None and self.certificate.ok
                else Certification.LMI_CERTIFIED)

    @property
    def poles(self) -> np.ndarray:
        return sorted_poles(self.plant.A - self.plant.B_u @ self.K)

    def lmi_margins(self) -> dict:
        """The float64 re-check of every inequality, by name.

        Returns
        -------
        dict
        """
        return {k: c.as_dict() for k, c in self.lmi_checks.items()}
