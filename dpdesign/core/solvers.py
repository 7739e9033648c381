"""Solver layer: solver outcomes as values, their named sets, fall-back order and provenance.

House style (cvxpy ``settings.py``): an inaccurate status is not optimal, and no
status is trusted on its own; callers re-check every certificate in float64.  cvxpy is
imported only when a cvxpy problem is solved (the direct Clarabel paths never need it).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from enum import StrEnum
from importlib import metadata


class SolverStatus(StrEnum):
    """What a solver said (cvxpy's status names; Clarabel's and SCS's are mapped onto them).
    A status is a string too, so records and messages carry its name."""

    OPTIMAL = "optimal"
    OPTIMAL_INACCURATE = "optimal_inaccurate"
    INFEASIBLE = "infeasible"
    INFEASIBLE_INACCURATE = "infeasible_inaccurate"
    UNBOUNDED = "unbounded"
    UNBOUNDED_INACCURATE = "unbounded_inaccurate"
    INFEASIBLE_OR_UNBOUNDED = "infeasible_or_unbounded"
    USER_LIMIT = "user_limit"
    SOLVER_ERROR = "solver_error"

    @classmethod
    def of(cls, status: str) -> SolverStatus:
        """The status of a solver record: one of the names, or a ``solver_error (...)`` text
        carrying a solver's own outcome (e.g. Clarabel's MaxTime) that maps onto none."""
        try:
            return cls(status)
        except ValueError:
            return cls.SOLVER_ERROR


class Certification(StrEnum):
    """What a design's certificate establishes, after the float64 re-checks.

    CERTIFIED: every inequality re-checked in float64 at the decoded solution and (LMI
    designs) the closed loop checked independently; LMI_CERTIFIED: the float64 LMI checks
    passed but the independent closed-loop check was not run; INFEASIBLE: a solver proved
    that no certificate of the requested form exists (the structured P of Theorem 4.1)."""

    CERTIFIED = "certified"
    LMI_CERTIFIED = "lmi-certified"
    INFEASIBLE = "infeasible"


SOLVED = frozenset({SolverStatus.OPTIMAL})
INACCURATE = frozenset({SolverStatus.OPTIMAL_INACCURATE, SolverStatus.INFEASIBLE_INACCURATE,
                        SolverStatus.UNBOUNDED_INACCURATE})
INFEASIBLE = frozenset({SolverStatus.INFEASIBLE})
UNBOUNDED = frozenset({SolverStatus.UNBOUNDED})

_CLARABEL_STATUS = {
    "Solved": SolverStatus.OPTIMAL,
    "AlmostSolved": SolverStatus.OPTIMAL_INACCURATE,
    "PrimalInfeasible": SolverStatus.INFEASIBLE,
    "AlmostPrimalInfeasible": SolverStatus.INFEASIBLE_INACCURATE,
    "DualInfeasible": SolverStatus.UNBOUNDED,
    "AlmostDualInfeasible": SolverStatus.UNBOUNDED_INACCURATE,
}
#: SCS ``status_val`` (2: solved to reduced accuracy, e.g. at max_iters or the time limit)
_SCS_STATUS = {1: SolverStatus.OPTIMAL, 2: SolverStatus.OPTIMAL_INACCURATE, -2: SolverStatus.INFEASIBLE,
               -7: SolverStatus.INFEASIBLE_INACCURATE, -1: SolverStatus.UNBOUNDED,
               -6: SolverStatus.UNBOUNDED_INACCURATE}


def clarabel_status(status) -> str:
    """A Clarabel ``SolverStatus`` as a :class:`SolverStatus`, or ``solver_error (<its name>)``
    for the outcomes no status names (MaxIterations, MaxTime, NumericalError, ...)."""
    return _CLARABEL_STATUS.get(str(status).split(".")[-1], f"solver_error ({status})")


def is_solver_panic(exc: BaseException) -> bool:
    """Whether ``exc`` is a Rust panic raised through pyo3 by a compiled solver (Clarabel):
    ``pyo3_runtime.PanicException`` derives from ``BaseException``, so ``except Exception`` misses it."""
    return type(exc).__name__ == "PanicException"


@dataclass(frozen=True)
class PanickedSolve:
    """What a Clarabel solve that panicked gives instead of its solution: no point, and a status that
    :func:`clarabel_status` maps to ``solver_error (Panic: ...)`` (a solver failure: retried, rescaled,
    fallen back from, never success or infeasibility)."""

    message: str
    x: tuple = ()
    iterations: int = 0

    @property
    def status(self) -> str:
        return f"Panic: {self.message}"


def clarabel_solve(P, q, A, b, cones, settings):
    """``clarabel.DefaultSolver(P, q, A, b, cones, settings).solve()``, with a solver panic returned as a
    :class:`PanickedSolve` (status ``solver_error``) instead of escaping as a ``BaseException``."""
    import clarabel

    try:
        return clarabel.DefaultSolver(P, q, A, b, cones, settings).solve()
    except BaseException as exc:   # only a solver panic is caught; the rest re-raised
        if is_solver_panic(exc):
            return PanickedSolve(str(exc) or "Clarabel panicked")
        raise


def time_limit_reached(status: str) -> bool:
    """True for Clarabel's MaxTime outcome (``solver_error (... MaxTime)``): the caller's time
    budget ran out, which is neither numerical trouble nor a reason to try another solver."""
    return SolverStatus.of(status) is SolverStatus.SOLVER_ERROR and "MaxTime" in status


def scs_status(info: dict) -> str:
    """SCS's ``info`` as a :class:`SolverStatus`, or ``solver_error (<its status>)``."""
    return _SCS_STATUS.get(int(info["status_val"]), f"solver_error ({info['status']})")


#: Default order: Clarabel (interior point, accurate) then SCS (first order, robust).
DEFAULT_SOLVERS = ("CLARABEL", "SCS")

_SOLVER_OPTIONS = {
    "CLARABEL": {},
    "SCS": {"eps_abs": 1e-8, "eps_rel": 1e-8, "max_iters": 20_000},
}

_PACKAGES = {"CLARABEL": "clarabel", "SCS": "scs"}


def package_version(name: str) -> str:
    """The installed version of a distribution, for provenance records."""
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:  # pragma: no cover - depends on install
        return "unknown"


def solver_version(name: str) -> str:
    """The installed version of a solver (``CLARABEL``, ``SCS``) or package."""
    return package_version(_PACKAGES.get(name, name.lower()))


@dataclass
class SolveOutcome:
    """What one solver call returned, before any certificate check.  ``status`` is a
    :class:`SolverStatus` or, for an outcome no status names, a ``solver_error (...)`` text."""

    solver: str
    status: str
    value: float | None
    error: str | None = None

    @property
    def solved(self) -> bool:
        return self.status in SOLVED


#: sentences of solver-library advice that a dpdesign user cannot act on (cvxpy's SolverError and
#: inaccuracy texts: "Try another solver, or solve with verbose=True ..."); dpdesign's messages
#: say what to change in the spec instead
_LIBRARY_ADVICE = ("another solver", "verbose", "solver settings", "solver_opts")


def failure_text(exc: BaseException, solver: str) -> str:
    """What a solver exception says, in dpdesign's words: the first line without the library's
    advice (cvxpy's ``Solver 'X' failed. Try another solver, ...`` becomes ``X stopped without a
    solution``)."""
    text = str(exc).splitlines()[0] if str(exc) else repr(exc)
    kept = [part.strip() for part in text.split(". ")
            if part.strip() and not any(a in part.lower() for a in _LIBRARY_ADVICE)]
    kept = [f"{solver} stopped without a solution" if part.startswith(f"Solver '{solver}' failed") else part
            for part in kept]
    return ". ".join(kept).rstrip(".") or f"{solver} stopped without a solution"


#: the time-limit option of each solver (seconds), as cvxpy passes it on
TIME_LIMIT_OPTION = {"CLARABEL": "time_limit", "SCS": "time_limit_secs"}


def solve(problem, solver: str = "CLARABEL", time_limit: float | None = None,
          options: dict | None = None) -> SolveOutcome:
    """Solve the cvxpy ``problem`` with one solver, capturing solver errors as outcomes;
    ``time_limit`` (seconds): the solver's own time limit (:data:`TIME_LIMIT_OPTION`); ``options``: settings
    that replace the house defaults of that solver."""
    import cvxpy as cp

    opts = {**_SOLVER_OPTIONS.get(solver, {}), **(options or {})}
    if time_limit is not None and solver in TIME_LIMIT_OPTION:
        opts[TIME_LIMIT_OPTION[solver]] = float(time_limit)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            problem.solve(solver=solver, **opts)
    except (cp.error.SolverError, ValueError, ArithmeticError) as exc:
        return SolveOutcome(solver, SolverStatus.SOLVER_ERROR, None, failure_text(exc, solver))
    except BaseException as exc:   # a solver panic (a BaseException) is a solver error
        if is_solver_panic(exc):
            return SolveOutcome(solver, SolverStatus.SOLVER_ERROR, None, f"{solver} panicked: {exc}")
        raise
    return SolveOutcome(solver, SolverStatus.of(str(problem.status)), problem.value)
