"""A Rust panic inside Clarabel (pyo3's ``PanicException``, a ``BaseException`` that ``except Exception``
misses) is a solver failure like any other: returned as status ``solver_error`` (dpdesign.core.solvers
``clarabel_solve``, used by every direct Clarabel call: the margin SDPs of the r_max bisection, the
parameter-dependent r_max and H-inf hull certificates, the LMI synthesis's conic problems), so the callers
retry, fall back to SCS or say so, instead of ending the command with a traceback.  The panic is
simulated: a class of that name raised from ``clarabel.DefaultSolver``."""

from __future__ import annotations

import clarabel
import numpy as np
import pytest

from dpdesign.certify.rmax import RmaxSolver
from dpdesign.core.solvers import PanickedSolve, SolverStatus, clarabel_solve, clarabel_status, is_solver_panic


class PanicException(BaseException):
    """Named as pyo3's: what a panic in compiled Rust code raises in Python."""


def _panicking(monkeypatch):
    def panic(*a, **k):
        raise PanicException("index out of bounds (simulated)")

    monkeypatch.setattr(clarabel, "DefaultSolver", panic)


def test_a_panic_is_a_solver_error_and_other_base_exceptions_pass(monkeypatch):
    _panicking(monkeypatch)
    sol = clarabel_solve(None, None, None, None, None, None)
    assert isinstance(sol, PanickedSolve) and len(sol.x) == 0
    assert SolverStatus.of(clarabel_status(sol.status)) is SolverStatus.SOLVER_ERROR
    assert is_solver_panic(PanicException()) and not is_solver_panic(KeyboardInterrupt())

    def interrupt(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(clarabel, "DefaultSolver", interrupt)
    with pytest.raises(KeyboardInterrupt):
        clarabel_solve(None, None, None, None, None, None)


def test_rmax_bisection_survives_a_panicking_clarabel(monkeypatch):
    """With every Clarabel solve panicking, the r_max bisection of a stable 2-state loop falls back to SCS
    (the margin SDP's fall-back): the same certified bracket as without the panic, within its tolerance."""
    A = np.array([[-1.0, 0.5], [-0.5, -2.0]])
    S = np.array([[0.0, -1.0], [1.0, 0.0]])
    ref = RmaxSolver(rtol=1e-2).solve(A, S)
    _panicking(monkeypatch)
    res = RmaxSolver(rtol=1e-2).solve(A, S)
    assert res.rmax_rad_s == pytest.approx(ref.rmax_rad_s, rel=2e-2)
