"""Solver layer: named status sets, fall-back order and provenance.

House style (cvxpy ``settings.py``): an inaccurate status is not optimal, and no
status is trusted on its own; callers re-check every certificate in float64.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from importlib import metadata

import cvxpy as cp

SOLVED = frozenset({cp.OPTIMAL})
INACCURATE = frozenset({cp.OPTIMAL_INACCURATE, cp.INFEASIBLE_INACCURATE, cp.UNBOUNDED_INACCURATE})
INFEASIBLE = frozenset({cp.INFEASIBLE})
UNBOUNDED = frozenset({cp.UNBOUNDED})

#: Default order: Clarabel (interior point, accurate) then SCS (first order, robust).
DEFAULT_SOLVERS = ("CLARABEL", "SCS")

_SOLVER_OPTIONS = {
    "CLARABEL": {},
    "SCS": {"eps_abs": 1e-8, "eps_rel": 1e-8, "max_iters": 20_000},
}

_PACKAGES = {"CLARABEL": "clarabel", "SCS": "scs"}


def solver_version(name: str) -> str:
    try:
        return metadata.version(_PACKAGES.get(name, name.lower()))
    except metadata.PackageNotFoundError:  # pragma: no cover - depends on install
        return "unknown"


@dataclass
class SolveOutcome:
    """What one solver call returned, before any certificate check."""

    solver: str
    status: str
    value: float | None
    error: str | None = None

    @property
    def solved(self) -> bool:
        return self.status in SOLVED

    @property
    def inaccurate(self) -> bool:
        return self.status in INACCURATE

    @property
    def infeasible(self) -> bool:
        return self.status in INFEASIBLE

    @property
    def failed(self) -> bool:
        return self.error is not None or self.status not in (SOLVED | INACCURATE | INFEASIBLE | UNBOUNDED)


def solve(problem: cp.Problem, solver: str = "CLARABEL") -> SolveOutcome:
    """Solve ``problem`` with one solver, capturing solver errors as outcomes."""
    opts = _SOLVER_OPTIONS.get(solver, {})
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            problem.solve(solver=solver, **opts)
    except (cp.error.SolverError, ValueError, ArithmeticError) as exc:
        return SolveOutcome(solver, "solver_error", None, str(exc).splitlines()[0] if str(exc) else repr(exc))
    return SolveOutcome(solver, str(problem.status), problem.value)
