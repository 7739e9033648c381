"""Multiobjective LMI state-feedback synthesis with certificates and diagnosis,
thesis 5.3.2 (5.29)-(5.43) and Theorems 5.2-5.3.

:class:`LmiSynthesizer` scales the plant (:mod:`dpdesign.control.lmi.conditioning`), builds one
problem per set of constraints -- the conic data handed to Clarabel directly, with the
mirror-symmetry reduction when the plant has one (:mod:`dpdesign.control.lmi.conic`), and a cvxpy
problem for the fall-backs (bounds and r_max are parameters in both, so re-solving with new
values reuses the built problem) -- solves it, decodes K = -Y X^-1 (5.32), re-checks
every inequality in float64 (:func:`dpdesign.control.lmi.objectives.check_lmis`) and then checks
the closed loop independently (:mod:`dpdesign.control.lmi.certificate`).  Before the LMIs: the Riccati
optimum of a pure H-inf or H2 objective (:mod:`.riccati`), and for H-inf with a region of half-planes
and disks the lowest central Riccati controller in the region (:mod:`.central`; from 40 states it is
the design when certified, below both run and the lower certified level is kept).  After the LMIs'
solve, the second stage of :mod:`.unique` (H-inf objective) re-solves them at a decimal level cap 0.1 %
above the certified optimum with the strictly convex objective ||X||_F^2 + ||Y||_F^2: its minimiser is
unique, so the returned gain does not depend on which near-optimal point the solver's BLAS kernel led
it to (uniqueness -> reproducibility); the gain is rounded to a power-of-two grid and every inequality
re-checked in float64 at it, and the first stage's point stands when that does not pass.

Outcomes: a certified :class:`LmiResult`; :class:`~dpdesign.core.errors.InfeasibleError` (exit 4)
when the solver proves the problem infeasible, with the minimal conflicting constraint
sets found by re-solving subsets and what to relax; :class:`~dpdesign.core.errors.NumericalError`
(exit 3) when no solver attempt gives a decided, certified answer (an inaccurate status is
never taken as success or as infeasibility); with a time budget (``time_limit_s``, the spec's
``design.time_limit_s``), the best certified point found when it runs out
(:attr:`SynthesisOutcome.TIME_LIMIT`) or :class:`~dpdesign.core.errors.TimeLimitError` (exit 5)
without one.  Every solver call and level-search step reports a progress line
(:mod:`dpdesign.core.progress`).
"""

from __future__ import annotations

import itertools
import time
import warnings
from dataclasses import dataclass, field, replace
from enum import StrEnum

import numpy as np

from dpdesign.control.closedloop import sorted_poles
from dpdesign.control.lmi import central, riccati
from dpdesign.control.lmi.certificate import IndependentCertificate, certify_closed_loop
from dpdesign.control.lmi.conditioning import Scaling, choose_scaling, identity_scaling
from dpdesign.control.lmi.conic import SCS_SETTINGS, DirectLmiProblem, DirectVariables, mirror_signature
from dpdesign.control.lmi.gainbound import (
    LEVEL_RTOL,
    MAX_LEVEL_SOLVES,
    GainBound,
    GainBoundOrigin,
    LevelEnd,
    automatic_bound,
    high_gain,
)
from dpdesign.control.lmi.objectives import (
    EPS_LMI,
    GROUP_TEXT,
    RMAX_DESIGN_MARGIN,
    DesignGoals,
    LmiCheck,
    build_constraints,
    check_lmis,
    hinf_form,
    hinf_level,
)
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.regions import describe_piece, real_section, region_intersection
from dpdesign.control.lmi.unique import SecondStage, Uniqueness, level_cap, quantise_gain, second_stage_problem
from dpdesign.core import progress
from dpdesign.core.errors import InfeasibleError, NotCertifiedError, NumericalError, TimeLimitError
from dpdesign.core.solvers import (
    DEFAULT_SOLVERS,
    INACCURATE,
    INFEASIBLE,
    SOLVED,
    Certification,
    SolveOutcome,
    SolverStatus,
    failure_text,
    solve,
    solver_version,
    time_limit_reached,
)

#: relative margin by which requested norm bounds are tightened in the LMIs
BOUND_MARGIN = 1e-6
#: large-problem path: plants with at least this many states are solved with
#: ``large_problem_solver`` (SCS, first order) instead of Clarabel, whose interior-point
#: iterations cost about n^6 (80 states: no iteration within 5 minutes)
LARGE_PROBLEM_STATES = 60
#: LMI margin (scaled coordinates, F <= -eps I) on the large-problem path: a first-order
#: solution violates the LMIs by about its residual, so the margin must absorb that before
#: the float64 re-check passes; it costs about this much (relative) in the certified bound
LARGE_PROBLEM_EPS = 1e-3
#: SCS tolerances on the large-problem path (over :data:`dpdesign.control.lmi.conic.SCS_SETTINGS`)
LARGE_PROBLEM_SCS = {"eps_abs": 1e-5, "eps_rel": 1e-5}

#: levels relative to the achieved norm at which the closed loop's own bounded-real certificate is tried
#: (:meth:`LmiSynthesizer.tighten_hinf`)
TIGHTEN_DELTAS = (1e-6, 1e-5, 1e-4)

#: advice on the scaling of a plant given as matrices (``kind: lti-plant``)
LTI_SCALING_ADVICE = ("rescale the plant: choose the units of states, inputs and disturbances in A, B_w, B_u, C_z "
                      "and D_zu so that their entries lie within a few decades of each other and a unit "
                      "disturbance moves each weighted output by about one")

CONSERVATISM_NOTE = ("objectives combined over one common Lyapunov matrix X (5.31), (5.33), (5.37), (5.41): "
                     "conservative (each bound could be lower with its own Lyapunov matrix) but certified")


class Verdict(StrEnum):
    """Whether a subproblem of the diagnosis is feasible (a solver decided) or not decided."""

    FEASIBLE = "feasible"
    INFEASIBLE = "infeasible"
    UNDECIDED = "undecided"

    def describe(self, status: str = "") -> str:
        """The prose of the diagnosis: an undecided verdict names the last solver status."""
        return f"undecided ({status})" if self is Verdict.UNDECIDED else self.value


class SynthesisOutcome(StrEnum):
    """How the synthesis ended for a returned (certified) result: COMPLETE, the search finished (the
    result is the best level the method finds); TIME_LIMIT, the user's time budget ran out and the
    result is the best certified point found by then (its bound holds, but a lower one may exist).
    Without any certified point the budget's end is a :class:`~dpdesign.core.errors.TimeLimitError`."""

    COMPLETE = "complete"
    TIME_LIMIT = "time_limit"


class BudgetExhausted(Exception):
    """The user's time budget ran out (raised by :meth:`LmiSynthesizer.time_left` before a solver call and
    after one that did not give a candidate; :meth:`LmiSynthesizer.solve` turns it into its outcome)."""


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
    #: (:meth:`LmiSynthesizer.tighten_hinf`) certified the lower ``hinf_bound``; else None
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
        return {k: c.as_dict() for k, c in self.lmi_checks.items()}


class LmiSynthesizer:
    """Synthesis for one plant and one set of goals (see module docstring).

    ``solvers``: fall-back order (names of :mod:`dpdesign.core.solvers`); ``scale``: use the
    conditioning of :mod:`dpdesign.control.lmi.conditioning` (a second attempt without it is made
    on numerical trouble); ``independent``: run the closed-loop certificate after the solve;
    ``rmax_rtol``: bracket width of that certificate's r_max bisection; ``direct``: solve
    with Clarabel called directly on conic data built once (:mod:`dpdesign.control.lmi.conic`), the
    cvxpy formulation then being a fall-back; ``symmetry``: use the mirror-symmetry
    reduction when the plant has one (exact, see :mod:`dpdesign.control.lmi.conic`).

    Large-problem path: ``large_problem`` True forces it, False disables it, None (default)
    chooses it for plants with at least ``large_problem_states`` (:data:`LARGE_PROBLEM_STATES`)
    states.  Then ``large_problem_solver`` (SCS) replaces ``solvers``; it runs on the same
    direct conic data (rows permuted to SCS's lower-triangular svec order; the workspace is
    kept and warm-started when only a bound changes), the cvxpy formulation with the same
    solver and settings being the fall-back; the LMI margin is :data:`LARGE_PROBLEM_EPS`
    and ``scs_settings`` (e.g. ``{"time_limit_secs": 120}``) update :data:`LARGE_PROBLEM_SCS`.
    A reduced-accuracy SCS outcome ("optimal_inaccurate", e.g. at the time limit) is only a
    candidate: as always the float64 re-check decides, and the certified bound it reports
    (the level backed off on the ladder of :func:`~dpdesign.control.lmi.objectives.certify_hinf_level`)
    can be a little above the optimum, never below what the LMIs prove.
    """

    def __init__(self, plant: LtiPlant, goals: DesignGoals, solvers: tuple[str, ...] = DEFAULT_SOLVERS,
                 scale: bool = True, independent: bool = True, rmax_rtol: float = 1e-3,
                 eps: float = EPS_LMI, direct: bool = True, symmetry: bool = True,
                 clarabel_settings: dict | None = None, cvxpy_fallback: bool = True,
                 large_problem: bool | None = None, large_problem_solver: str = "SCS",
                 large_problem_states: int = LARGE_PROBLEM_STATES, scs_settings: dict | None = None,
                 scaling_advice: str = LTI_SCALING_ADVICE, well_posed: bool = True, riccati: bool = True,
                 time_limit_s: float | None = None, central: bool = True):
        t_setup = time.perf_counter()
        #: the user's time budget of :meth:`solve` (seconds; None: the goals' ``time_limit_s``, else none):
        #: each solver call gets the time left as its own limit, and the budget is checked before and
        #: after every call (bisection steps, attempts, diagnosis)
        self.time_limit_s = goals.time_limit_s if time_limit_s is None else float(time_limit_s)
        self._deadline: float | None = None
        self._t_solve = t_setup
        #: the best certified point of the running :meth:`solve` (what a time limit returns)
        self._best: LmiResult | None = None
        #: detect an infimum approached by high gain and solve the bounded version (:mod:`.gainbound`);
        #: False: the objective minimised as given (the baseline of benchmarks/bench_lmi.py)
        self.well_posed = bool(well_posed)
        #: the Riccati optimum for a pure objective, and as the lower bound of a multiobjective one
        #: (False: the LMIs only, the baseline of benchmarks/bench_lmi.py)
        self.riccati = bool(riccati)
        #: try the central Riccati family for H-inf + pole region at scale (:mod:`.central`); False: the LMIs
        #: only (the baseline rows of benchmarks/bench_lmi.py --scale)
        self.use_central = bool(central)
        #: the first advice after numerical trouble: how to rescale this kind of plant's spec
        self.scaling_advice = scaling_advice
        if goals.rmax_rad_s is not None and plant.S_T is None:
            raise ValueError("a prescribed r_max needs the rotation structure S_T of the plant")
        if goals.uses_h2 and np.any(plant.D_zw != 0) and plant.C_2 is None:
            raise ValueError("the H2 norm is infinite with a feed-through D_zw != 0; give a separate H2 "
                             "output C_2, D_2u")
        self.plant = plant
        self.goals = goals
        self.large = (plant.n >= large_problem_states) if large_problem is None else bool(large_problem)
        if self.large:
            solvers = (large_problem_solver,)
            eps = max(eps, LARGE_PROBLEM_EPS)
        self.scs_settings = {**SCS_SETTINGS, **LARGE_PROBLEM_SCS, **(scs_settings or {})}
        self.solvers = tuple(solvers)
        self.independent = independent
        self.rmax_rtol = rmax_rtol
        self.eps = eps
        self.scalings = [choose_scaling(plant, scale)]
        if scale:
            self.scalings.append(identity_scaling(plant))
        #: the plant in each of the coordinates of ``scalings``
        self.scaled = [s.scale_plant(plant) for s in self.scalings]
        sc0 = self.scalings[0]
        #: ||K_LQR||_2 of the performance weights (original units): the scale of an automatic gain bound
        self.lqr_gain_norm = (None if sc0.K0 is None else float(np.linalg.norm(sc0.unscale_gain(sc0.K0), 2)))
        # the scalings are diagonal, so they keep the sparsity pattern and the signature
        self.signature = mirror_signature(plant) if symmetry else None
        self.direct = bool(direct) and ("CLARABEL" in self.solvers or self.large)
        self.clarabel_settings = dict(clarabel_settings or {})
        self.cvxpy_fallback = bool(cvxpy_fallback)
        self._problems: dict = {}
        #: time spent scaling the plant (counted in the first result's synthesis_s)
        self.setup_s = time.perf_counter() - t_setup
        self._setup_counted = False
        self.attempts: list[Attempt] = []
        #: the last r_max certificate P of a central member (:meth:`_rate_certificate`), polished for the next one
        self._rmax_hint: np.ndarray | None = None
        self._rmax_quick = False

    # -- problem cache ---------------------------------------------------------------
    def problem(self, k: int, groups: tuple[str, ...], objective: str, interface: str = "cvxpy",
                feasibility: bool = False):
        """(variables, problem) of the constraint ``groups`` and ``objective`` in the coordinates of
        scaling ``k``, ``interface`` "direct" or "cvxpy"; built once, then re-used.  ``feasibility``
        (direct only): the objective's level fixed by its bound, no objective (:mod:`.gainbound`)."""
        key = (k, groups, objective, interface, feasibility)
        if key not in self._problems:
            goals = replace(self.goals, objective=objective)
            if interface == "direct":
                use_hinf = objective == "hinf" or "hinf_bound" in groups
                use_h2 = objective == "h2" or "h2_bound" in groups
                prob = DirectLmiProblem(self.scaled[k], goals, groups, self.eps, self.signature,
                                        hinf_form(use_hinf, use_h2), settings=self.clarabel_settings,
                                        scs_settings=self.scs_settings, feasibility=feasibility)
                self._problems[key] = (prob.variables, prob)
            else:
                import cvxpy as cp

                v, cons, obj = build_constraints(self.scaled[k], goals, groups, self.eps)
                self._problems[key] = (v, cp.Problem(obj, cons))
        return self._problems[key]

    def _set(self, v, k: int, values: dict):
        """Parameter values in scaled units; norm bounds are imposed BOUND_MARGIN inside, so
        that an active bound still certifies below the requested value after the float64
        ladder of :func:`dpdesign.control.lmi.objectives.certify_hinf_level` / ``certify_h2_level``."""
        sc = self.scalings[k]
        shrink = 1.0 - BOUND_MARGIN
        if "hinf_bound" in v.params:
            v.params["hinf_bound"].value = shrink * values["hinf_bound"] / sc.g_inf
        if "hinf_bound_sq" in v.params:
            v.params["hinf_bound_sq"].value = (shrink * values["hinf_bound"] / sc.g_inf) ** 2
        if "h2_bound_sq" in v.params:
            v.params["h2_bound_sq"].value = (shrink * values["h2_bound"] / sc.g_2) ** 2
        if "rmax" in v.params:
            v.params["rmax"].value = values["rmax"] * (1 + RMAX_DESIGN_MARGIN)

    def _values(self) -> dict:
        g = self.goals
        return {"hinf_bound": g.hinf_bound, "h2_bound": g.h2_bound, "rmax": g.rmax_rad_s}

    def run(self, groups: tuple[str, ...], objective: str | None = None, values: dict | None = None,
            k: int = 0, solver: str | None = None, interface: str | None = None, feasibility: bool = False):
        """Solve one subproblem; returns (status, variables).  ``interface`` 'direct' (Clarabel
        on conic data built once, the default for Clarabel) or 'cvxpy'."""
        objective = objective or self.goals.objective
        solver = solver or self.solvers[0]
        if interface is None:
            interface = "direct" if (self._direct_for(solver)) else "cvxpy"
        left = self.time_left()
        v, prob = self.problem(k, groups, objective, interface, feasibility)
        self._set(v, k, {**self._values(), **(values or {})})
        if left is not None and interface == "direct":    # the solver's own limit: the time left
            prob.settings.time_limit = left
            prob.scs_settings["time_limit_secs"] = left
        t0 = time.perf_counter()
        if self.large and solver == "SCS" and interface == "cvxpy":
            out = self._solve_cvxpy_scs(prob, left)
        else:
            out = solve(prob, solver) if left is None else solve(prob, solver, left)
        dt = time.perf_counter() - t0
        self.attempts.append(Attempt(groups, solver, self.scalings[k].method, out.status, dt, out.error,
                                     interface=interface))
        what = "+".join(groups) if groups else "objective only"
        progress.report(f"lmi: solve {len(self.attempts)}: {solver}{' direct' if interface == 'direct' else ''} "
                        f"({self.scalings[k].method.split(' ')[0]}) {objective}"
                        f"{' feasibility' if feasibility else ''} [{what}]: {out.status} in {dt:.2f} s, "
                        f"{time.perf_counter() - self._t_solve:.1f} s so far")
        if self._deadline is not None and time.perf_counter() >= self._deadline and not self._candidate(out.status):
            raise BudgetExhausted()
        return out.status, v

    def time_left(self) -> float | None:
        """Seconds left of the user's budget (None: no budget); :class:`BudgetExhausted` when none is left."""
        if self._deadline is None:
            return None
        left = self._deadline - time.perf_counter()
        if left <= 0:
            raise BudgetExhausted()
        return left

    def _direct_for(self, solver: str) -> bool:
        return self.direct and (solver == "CLARABEL" or (self.large and solver == "SCS"))

    def _solve_cvxpy_scs(self, prob, time_limit: float | None = None):
        """The cvxpy formulation with SCS and the large-problem settings (as the direct path)."""
        import cvxpy as cp

        opts = dict(self.scs_settings)
        if time_limit is not None:
            opts["time_limit_secs"] = float(time_limit)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                prob.solve(solver="SCS", **opts)
        except (cp.error.SolverError, ValueError, ArithmeticError) as exc:
            return SolveOutcome("SCS", SolverStatus.SOLVER_ERROR, None, failure_text(exc, "SCS"))
        return SolveOutcome("SCS", SolverStatus.of(str(prob.status)), prob.value)

    def _candidate(self, status: str) -> bool:
        """Statuses whose solution is decoded and re-checked in float64."""
        return status in SOLVED or (self.large and status == SolverStatus.OPTIMAL_INACCURATE)

    # -- main entry ------------------------------------------------------------------
    def solve(self) -> LmiResult:
        """The certified design: for a pure H-inf or H2 objective the Riccati optimum first
        (:mod:`.riccati`, certified with the same float64 re-checks; the LMIs if it does not apply);
        for H-inf with a region of half-planes and disks the central Riccati family
        (:meth:`_best_of_central_and_lmi`); otherwise the LMIs minimising the objective, and for a
        multiobjective design whose infimum is approached by high gain (the solver's X numerically singular), the well-posed fixed-level
        search under ||K||_2 <= max_gain of :mod:`.gainbound` (spec or automatic bound).  A
        multiobjective result carries the single-objective optimum as the lower bound of its level.

        With a time budget (``time_limit_s``): when it runs out, the best certified point found by then
        is returned with ``outcome`` :attr:`SynthesisOutcome.TIME_LIMIT`, or, without one,
        :class:`~dpdesign.core.errors.TimeLimitError` (exit 5) is raised."""
        self._t_solve = time.perf_counter()
        self._deadline = None if self.time_limit_s is None else self._t_solve + self.time_limit_s
        self._best: LmiResult | None = None
        try:
            if self.goals.single_objective and self.riccati:
                res = self._solve_riccati()
                if res is not None:
                    return res
            res = self._best_of_central_and_lmi()
        except BudgetExhausted:
            return self._time_up()
        if not self.goals.single_objective and self.riccati:
            res.single_objective_optimum = self.single_objective_optimum()
        return res

    def _time_up(self) -> LmiResult:
        """The end of the user's time budget: the best certified point so far, marked TIME_LIMIT, or
        :class:`~dpdesign.core.errors.TimeLimitError`."""
        spent = time.perf_counter() - self._t_solve
        head = (f"time limit of {self.time_limit_s:g} s reached after {spent:.1f} s and {len(self.attempts)} solver "
                f"calls ({self.plant.n} states)")
        best = self._best
        if best is not None:
            best.outcome = SynthesisOutcome.TIME_LIMIT
            if best.gain_bound is not None:
                best.gain_bound = replace(best.gain_bound, end=LevelEnd.TIME_LIMIT)
            best.attempts = list(self.attempts)
            best.synthesis_s = spent
            progress.report(f"lmi: {head}; best certified {self.goals.objective} level {best.objective_value:.8g} "
                            "(not shown optimal)")
            return best
        err = TimeLimitError(f"{head} before any design was certified (not a proof of infeasibility, not "
                             "numerical trouble). Give more time (--time-limit / design.time_limit_s), or a smaller "
                             "problem: fewer states, a looser bound, no prescribed r_max")
        err.attempts = [a.as_dict() for a in self.attempts]
        raise err

    @property
    def central_applies(self) -> bool:
        """Whether the central Riccati family is tried (:mod:`.central`): a Riccati-enabled synthesis whose
        goals it applies to."""
        return self.riccati and self.use_central and central.applies(self.plant, self.goals)

    def _best_of_central_and_lmi(self) -> LmiResult:
        """The central Riccati family where it applies (:mod:`.central`), then the LMIs: from
        :data:`.central.CENTRAL_STATES` states a certified central member is the design (the LMIs run only
        without one); below, both run and the lower certified H-inf level is the design (a central member
        also stands when the LMIs end in numerical trouble, or prove their common-X problem infeasible)."""
        cres = self._solve_central() if self.central_applies else None
        if cres is not None and self.plant.n >= central.CENTRAL_STATES:
            return cres
        try:
            res = self._solve_bounded()
        except (NumericalError, NotCertifiedError, InfeasibleError):
            if cres is None:
                raise
            cres.attempts = list(self.attempts)
            return cres
        if cres is not None and res.hinf_bound is not None and cres.hinf_bound < res.hinf_bound:
            cres.attempts = list(self.attempts)
            cres.note += f"; the common-X LMIs certified {res.hinf_bound:.8g}"
            return cres
        if cres is not None:
            res.note += f"; the central Riccati family certified {cres.hinf_bound:.8g} (not lower)"
        return res

    def _solve_central(self) -> LmiResult | None:
        """The lowest member of the central H-inf family with its poles in the region (:func:`.central.search`),
        certified on its closed loop (:meth:`certify_closed_loop_gain`) and by the independent certificate;
        None (the LMIs then run) when the family has no member in the region or it does not certify."""
        t0 = time.perf_counter()
        ps, sc = self.scaled[0], self.scalings[0]
        bracket = self.gamma_bracket()
        if bracket is None:
            return None
        kmax = self.goals.max_gain
        rmax_checks = [0]
        self._rmax_hint, self._rmax_quick = None, False     # this search's own history only

        def gain_ok(Ks: np.ndarray) -> bool:
            return kmax is None or float(np.linalg.norm(sc.unscale_gain(Ks), 2)) <= kmax

        def rate_ok(Ks: np.ndarray) -> bool:
            rmax_checks[0] += 1
            t1 = time.perf_counter()
            rm = self._rate_certificate(sc.unscale_gain(Ks))
            progress.report(f"lmi: central H-inf family: member {rmax_checks[0]} in the region, r_max "
                            f"{self.goals.rmax_rad_s:.6g} rad/s {'certified by ' + rm.solver if rm else 'not certified'} "
                            f"({time.perf_counter() - t1:.2f} s, {time.perf_counter() - t0:.1f} s so far)")
            return rm is not None

        # the lowest member in the region (and under the gain bound); with r_max, it stands if its closed loop
        # meets r_max, else the members above it are searched with r_max as a further condition
        d = central.search(ps, self.goals.region, bracket, None if kmax is None else gain_ok, self.time_left)
        if d is not None and self.goals.rmax_rad_s is not None and not rate_ok(d.K):
            d = central.search(ps, self.goals.region, bracket, lambda Ks: gain_ok(Ks) and rate_ok(Ks),
                               self.time_left, central.RMAX_EXCESS_RTOL, after=d.excess)
        elapsed = time.perf_counter() - t0
        where = f"central H-inf family ({sc.method})"
        if d is None:
            self.attempts.append(Attempt(self.goals.groups(), "riccati-central", sc.method, central.CentralOutcome.NO_MEMBER,
                                         elapsed, note=f"{where}: no level up to {central.MAX_EXCESS:g} times above the "
                                         "optimum puts the poles in the region; the LMIs follow", interface="riccati"))
            progress.report(f"lmi: {where}: no member in the region ({elapsed:.2f} s); the LMIs follow")
            return None
        # a mirror-symmetric plant's central gain is symmetric to round-off; the exact zeros keep the
        # closed loop's symmetry exact (what the r_max certificate's mirror reduction needs)
        Ks = d.K if self.signature is None else self.signature.symmetric_gain(d.K)
        self._rmax_quick = False        # the design's own certificate: every solver if the hint does not do
        res = self.certify_closed_loop_gain(Ks, 0, "riccati-central", SolverStatus.OPTIMAL)
        note = (f"{where}: level g* (1 + {d.excess:.3g}) with g* = {d.optimum * sc.g_inf:.8g}, {d.steps} Riccati "
                f"equations, region {'active' if d.region_active else 'inactive'}")
        if self.goals.rmax_rad_s is not None:
            note += f", r_max certified on {rmax_checks[0]} member(s) in the region"
        if res is not None and self.independent:
            t1 = time.perf_counter()
            res.certificate = certify_closed_loop(self.plant, self.goals, res.K, res.hinf_bound, None, self.rmax_rtol,
                                                  None if self.signature is None else self.signature.x,
                                                  None if self._deadline is None else self.time_left)
            res.certificate_s = time.perf_counter() - t1
            if not res.certificate.ok:
                note += "; independent closed-loop check failed: " + "; ".join(res.certificate.failures)
                res = None
        if res is not None:
            note += f"; certified H-inf level {res.hinf_bound:.8g}"
        self.attempts.append(Attempt(self.goals.groups(), "riccati-central", sc.method,
                                     central.CentralOutcome.CERTIFIED if res is not None
                                     else central.CentralOutcome.NOT_CERTIFIED,
                                     time.perf_counter() - t0, note=note, interface="riccati"))
        if res is None:
            progress.report(f"lmi: {where}: member not certified; the LMIs follow")
            return None
        res.solver_version = "scipy " + riccati.sla_version()
        if kmax is not None:
            res.gain_bound = GainBound(float(kmax), GainBoundOrigin.SPEC, self.lqr_gain_norm)
        res.note = (f"H-inf with the pole region by the central Riccati family (not the common-X LMIs): {note}; "
                    "each promise certified on the closed loop with its own Lyapunov matrix (region pieces, "
                    "bounded-real)")
        res.synthesis_s = time.perf_counter() - t0 + (0.0 if self._setup_counted else self.setup_s)
        self._setup_counted = True
        res.attempts = list(self.attempts)
        self._best = res
        progress.report(f"lmi: {where}: certified H-inf level {res.hinf_bound:.8g} in {res.synthesis_s:.2f} s")
        return res

    def gamma_bracket(self) -> tuple[float, float] | None:
        """The gamma-iteration's bracket of the H-inf optimum of the scaled plant (:func:`.riccati.gamma_bracket`),
        computed once per synthesizer: every regularisation of the Riccati design, the single-objective
        lower bound and the central family's search use it."""
        if not hasattr(self, "_gamma_bracket"):
            self._gamma_bracket = riccati.gamma_bracket(self.scaled[0])
        return self._gamma_bracket

    def _riccati_design(self, reg: float = riccati.REG):
        ps = self.scaled[0]
        if self.goals.objective == "hinf":
            return riccati.hinf_riccati(ps, self.goals.suboptimality or riccati.DEFAULT_SUBOPTIMALITY, reg=reg,
                                        bracket=self.gamma_bracket())
        return riccati.h2_riccati(ps)

    def single_objective_optimum(self) -> float | None:
        """The optimum of the objective alone (no bound, region or r_max), from the Riccati
        equations (original units), or None where they do not apply: a lower bound of any level
        the multiobjective design can certify."""
        try:
            d = self._riccati_design()
        except (np.linalg.LinAlgError, ValueError):
            return None
        if d is None:
            return None
        sc = self.scalings[0]
        return float(d.optimum * (sc.g_inf if self.goals.objective == "hinf" else sc.g_2))

    def _solve_riccati(self) -> LmiResult | None:
        """The Riccati design as an LmiResult after the float64 re-check of its LMIs and the
        independent closed-loop certificate, or None (the LMI path then runs)."""
        t0 = time.perf_counter()
        ps, sc, hinf = self.scaled[0], self.scalings[0], self.goals.objective == "hinf"
        d = chk = None
        sub = self.goals.suboptimality or riccati.DEFAULT_SUBOPTIMALITY
        for reg in (riccati.REGS if hinf else (0.0,)):
            try:
                d = self._riccati_design(reg)
            except (np.linalg.LinAlgError, ValueError):
                d = None
            if d is None:
                if not hinf:
                    return None
                continue
            if not hinf:
                chk = check_lmis(ps, self.goals, (), d.X, d.Y, None, d.Z, None)
                cands = [chk]
            else:
                # (5.31) itself at X = g P^-1, Y = -K X; where P is too ill-conditioned for that, the
                # bounded-real inequality in P (the analysis Riccati solution with a margin at a level
                # a little above, else the design's P)
                cands = [check_lmis(ps, self.goals, (), d.X, d.Y, d.level, None, None)]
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
                norm = self._closed_loop_norm(ps, d.K)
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
        res = LmiResult(self.plant, self.goals, K, sc.unscale_X(d.X), (sc.S_u[:, None] * d.Y) / sc.T[None, :], hinf_b,
                        h2_b, None, chk["checks"], None, "riccati", SolverStatus.OPTIMAL,
                        "scipy " + riccati.sla_version(), sc)
        res.single_objective_optimum = float(d.optimum * (sc.g_inf if hinf else sc.g_2))
        res.synthesis_s = time.perf_counter() - t0
        if self.independent:
            t1 = time.perf_counter()
            res.certificate = certify_closed_loop(self.plant, self.goals, K, hinf_b, h2_b, self.rmax_rtol,
                                                  None if self.signature is None else self.signature.x)
            res.certificate_s = time.perf_counter() - t1
            if not res.certificate.ok:
                return None
        return res

    @staticmethod
    def _closed_loop_norm(ps: LtiPlant, Ks: np.ndarray) -> float | None:
        """The H-inf norm of the closed loop of ``Ks`` (scaled plant ``ps``): the upper end of the Hamiltonian
        level-set bracket, or None when it cannot be computed (not Hurwitz, numerical failure)."""
        from dpdesign.certify.norms import hinf_hamiltonian

        try:
            return float(hinf_hamiltonian(ps.A - ps.B_u @ Ks, ps.B_w, ps.C_z - ps.D_zu @ Ks).upper)
        except (np.linalg.LinAlgError, ValueError, NotCertifiedError):
            return None

    def closed_loop_result(self, v, k: int, solver: str, status: str) -> LmiResult | None:
        """A first-order solution whose common X fails its float64 re-check, certified on its closed loop
        instead (large-problem path): K = -Y X^-1 is fixed and :meth:`certify_closed_loop_gain` certifies
        each promise with its own Lyapunov matrix.  None when it does not apply or does not pass."""
        if v.X.value is None or v.Y.value is None:
            return None
        Xs = 0.5 * (v.X.value + v.X.value.T)
        try:
            Ks = -np.linalg.solve(Xs, np.asarray(v.Y.value).T).T
        except np.linalg.LinAlgError:
            return None
        res = self.certify_closed_loop_gain(Ks, k, solver, status, Xs, np.asarray(v.Y.value))
        if res is not None:
            res.note = (CONSERVATISM_NOTE + "; the solver's common X failed its float64 re-check, so every promise "
                        "is certified on the closed loop of K with its own Lyapunov matrix (region pieces, "
                        "bounded-real)")
        return res

    def certify_closed_loop_gain(self, Ks: np.ndarray, k: int, solver: str, status: str,
                                 Xs: np.ndarray | None = None, Ys: np.ndarray | None = None) -> LmiResult | None:
        """The goals certified for the fixed gain ``Ks`` (scaled coordinates ``k``; H-inf objective, D_zw = 0,
        no H2 goal, an r_max goal only with S_T, region pieces half-planes and disks), each promise with its own
        Lyapunov matrix: per region piece (5.37) that of :func:`.central.region_certificate`, for H-inf the
        closed loop's bounded-real certificate (:meth:`_closed_loop_certificate`) just above its achieved norm,
        for r_max (Corollary 5.1) that of :meth:`_rate_certificate` at the prescribed rate, each re-checked in
        float64 (the bounded-real one in double-double where float64 cannot tell).  ``Xs``, ``Ys``: the solver's
        variables kept in the result (else X = g P^-1 of the bounded-real P).  The caller's independent
        closed-loop certificate (poles, Hamiltonian norm) follows as for every result.  None when any of it does
        not apply or does not pass."""
        g = self.goals
        if (g.objective != "hinf" or g.uses_h2 or np.any(self.plant.D_zw != 0)
                or (g.rmax_rad_s is not None and self.plant.S_T is None)
                or any(pc.kind not in central.KINDS for pc in g.region)):
            return None
        ps, sc = self.scaled[k], self.scalings[k]
        if not np.all(np.isfinite(Ks)):
            return None
        Acl = ps.A - ps.B_u @ Ks
        if np.max(np.linalg.eigvals(Acl).real) >= 0:
            return None
        K = sc.unscale_gain(Ks)
        if g.max_gain is not None and not float(np.linalg.norm(K, 2)) <= g.max_gain:
            return None
        checks = central.region_certificate(Acl, g.region)
        if checks is None or not all(c.ok for c in checks.values()):
            return None
        g_ach = self._closed_loop_norm(ps, Ks)
        found = None if g_ach is None else self._closed_loop_certificate(ps, Ks, g_ach)
        if found is None:
            return None
        level, hchk, P = found
        hinf_b = float(level * sc.g_inf)
        if g.hinf_bound is not None and hinf_b > g.hinf_bound:
            return None
        checks["hinf_closed_loop_P_positive"] = hchk["P_positive"]
        checks["hinf_closed_loop_brl"] = hchk["hinf_brl_riccati"]
        if g.rmax_rad_s is not None:
            rm = self._rate_certificate(K)
            if rm is None:
                return None
            c = rm.check
            checks["rmax (own P) P_positive"] = LmiCheck("rmax P positive", -c.lambda_min_P, c.tol_P)
            checks["rmax (own P) +r"] = LmiCheck("rmax (5.28) +r", c.lambda_max_plus, c.tol_L)
            checks["rmax (own P) -r"] = LmiCheck("rmax (5.28) -r", c.lambda_max_minus, c.tol_L)
        if Xs is None or Ys is None:
            Xs = level * np.linalg.inv(P)
            Xs = 0.5 * (Xs + Xs.T)
            Ys = -Ks @ Xs
        return LmiResult(self.plant, g, K, sc.unscale_X(Xs), (sc.S_u[:, None] * np.asarray(Ys)) / sc.T[None, :],
                         hinf_b, None, g.rmax_rad_s, checks, None, solver, status, solver_version(solver), sc)

    def _rate_certificate(self, K: np.ndarray):
        """The r_max certificate (Corollary 5.1) of the closed loop of ``K`` (original units) at a rate of at
        least the prescribed one, its own P (:meth:`dpdesign.certify.rmax.RmaxSolver.certify_rate`: the last
        certificate found polished, else one SCS margin SDP), or None; the P found is kept for the next call."""
        from dpdesign.certify.rmax import RmaxSolver

        A = self.plant.closed_loop(K)["A"]      # not Hurwitz: certify_rate returns None
        rm = RmaxSolver(rtol=self.rmax_rtol).certify_rate(A, self.plant.S_T, float(self.goals.rmax_rad_s),
                                                           self._rmax_hint, self.time_left, quick=self._rmax_quick)
        if rm is not None and rm.check.ok:
            self._rmax_hint = rm.P
            # SCS's first solve certified here: the margin SDP is well scaled for this plant, so the next members
            # need no interior-point or finer solve (a margin it cannot resolve then counts as not certified)
            self._rmax_quick = self._rmax_quick or (rm.solver == "SCS" and len(rm.steps[-1].attempts) == 1)
            return rm
        return None

    def tighten_hinf(self, res: LmiResult) -> None:
        """The closed loop's own H-inf certificate (an H-inf objective, D_zw = 0): the common Lyapunov
        matrix of the multiobjective LMIs certifies a level above the closed loop's norm (the LMI margin,
        the first-order solver's residual, the conservatism of one X for every objective); once K is
        fixed, the bounded-real inequality (5.31) in the Lyapunov matrix P of the closed loop alone (its
        Riccati solution with a margin, re-checked in float64:
        :func:`.riccati.closed_loop_hinf_certificate`, in the result's scaled coordinates) certifies a level just
        above the achieved norm of the independent certificate.  The lower level replaces ``hinf_bound``
        (the LMI level is kept in ``hinf_bound_lmi``); region and r_max keep their LMI certificates.
        Only on the large-problem path, whose LMI margin :data:`LARGE_PROBLEM_EPS` costs ~1 % in the LMI
        level (an interior-point level is within ~1e-4 of its closed loop's norm already, and the shipped
        designs' certified values stay as their golden files record them)."""
        cert = res.certificate
        if "hinf_closed_loop_brl" in res.lmi_checks:   # certified on the closed loop already
            return
        if (not self.large or self.goals.objective != "hinf" or res.hinf_bound is None or cert is None or not cert.ok
                or cert.hinf_achieved is None or np.any(self.plant.D_zw != 0)):
            return
        sc = res.scaling
        k = next((i for i, s in enumerate(self.scalings) if s is sc), None)
        if k is None:
            return
        ps = self.scaled[k]
        Ks = (res.K / sc.S_u[:, None]) / sc.T[None, :]      # exact: powers of two
        found = self._closed_loop_certificate(ps, Ks, cert.hinf_achieved / sc.g_inf, res.hinf_bound / sc.g_inf)
        if found is None:
            return
        level, checks, _ = found
        if level * sc.g_inf < res.hinf_bound:
            res.hinf_bound_lmi = res.hinf_bound
            res.hinf_bound = float(level * sc.g_inf)
            res.lmi_checks = {**res.lmi_checks, "hinf_closed_loop_P_positive": checks["P_positive"],
                              "hinf_closed_loop_brl": checks["hinf_brl_riccati"]}

    @staticmethod
    def _closed_loop_certificate(ps: LtiPlant, Ks: np.ndarray, norm: float, below: float = np.inf):
        """The closed loop of ``Ks`` (scaled plant ``ps``, H-inf norm ``norm`` there) certified just above its norm,
        (level, checks, P), or None: the float64 certificate (:func:`.riccati.closed_loop_hinf_certificate`) at
        norm (1 + 1e-6), and the double-double one (:func:`.riccati.accurate_hinf_certificate`, 3e-6 to 1e-4
        above: a near-optimal high-gain closed loop whose float64 rounding exceeds its margin) at the levels below
        the float64 one; the lower certified level is returned; else the float64 one further up
        (:data:`TIGHTEN_DELTAS`).  Levels at or above ``below`` are not tried."""
        first, rest = TIGHTEN_DELTAS[0], TIGHTEN_DELTAS[1:]
        found = None
        if norm * (1.0 + first) < below:
            found = riccati.closed_loop_hinf_certificate(ps, Ks, norm * (1.0 + first))
            if found is not None:
                # the float64 re-check may pass only after its back-off (objectives.LADDER, up to 1e-4): the
                # double-double certificate is then tried below that level, and the lower one kept
                below = min(below, found[0])
        deltas = tuple(d for d in riccati.ACCURATE_DELTAS if norm * (1.0 + d) < below)
        accurate = riccati.accurate_hinf_certificate(ps, Ks, norm, deltas) if deltas else None
        if accurate is not None and (found is None or accurate[0] < found[0]):
            return accurate
        if found is not None:
            return found
        for delta in rest:
            if norm * (1.0 + delta) >= below:
                return None
            found = riccati.closed_loop_hinf_certificate(ps, Ks, norm * (1.0 + delta))
            if found is not None:
                return found
        return None

    def _solve_bounded(self) -> LmiResult:
        base = self.goals
        if base.single_objective or not self.well_posed:
            return self._solve_lmi()
        first = None
        try:
            res = self._solve_lmi(watch_high_gain=True)
            if base.max_gain is not None:
                res.gain_bound = GainBound(float(base.max_gain), GainBoundOrigin.SPEC, self.lqr_gain_norm)
            return res
        except _HighGain as hg:
            first = hg.level
        except (NumericalError, NotCertifiedError):
            if base.max_gain is None:   # minimised without a bound: today's outcome stands
                raise
        kmax, origin = base.max_gain, GainBoundOrigin.SPEC
        if kmax is None:
            kmax, origin = automatic_bound(self.lqr_gain_norm), GainBoundOrigin.AUTOMATIC
        res = None if kmax is None else self._level_search(float(kmax), origin, first)
        return res if res is not None else self._solve_lmi()   # today's path, with its own diagnosis

    def _level_search(self, kmax: float, origin: GainBoundOrigin, first: float | None) -> LmiResult | None:
        """Bisection on the objective's level with fixed-level feasibility problems (central
        solutions, :mod:`.gainbound`), accepting a level when its solution re-verifies in float64,
        passes the independent closed-loop check and has ||K||_2 <= ``kmax``.  None if no level did."""
        t0 = time.perf_counter()
        obj = self.goals.objective
        key = "hinf_bound" if obj == "hinf" else "h2_bound"
        groups = tuple(dict.fromkeys(self.goals.groups() + (key,)))
        user = getattr(self.goals, key)
        solver = self.solvers[0]
        sc = self.scalings[0]
        base = self.goals
        self.goals = replace(base, max_gain=kmax)
        lo, hi, best, n_solves, end = 0.0, None, None, 0, LevelEnd.BRACKET
        gain_limited = False
        level = (first if first and np.isfinite(first) else (sc.g_inf if obj == "hinf" else sc.g_2)) * 1.5
        if user is not None:
            level = min(level, user)
        try:
            while n_solves < MAX_LEVEL_SOLVES:
                n_solves += 1
                status, v = self.run(groups, obj, {key: level}, 0, solver, "direct", feasibility=True)
                ok = False
                if self._candidate(status):
                    res = self._decode_and_check(v, 0, groups, solver, status)
                    if isinstance(res, str):
                        gain_limited = gain_limited or "max_gain" in res
                    else:
                        res.certificate = certify_closed_loop(self.plant, self.goals, res.K, res.hinf_bound,
                                                              res.h2_bound, self.rmax_rtol,
                                                              None if self.signature is None else self.signature.x)
                        ok = res.certificate.ok
                        if ok:
                            self.tighten_hinf(res)
                            best, hi = res, min(level, res.objective_value)
                            best.gain_bound = GainBound(kmax, origin, self.lqr_gain_norm, LevelEnd.BRACKET, lo,
                                                        first, n_solves)
                            best.goals = base
                            self._best = best
                if not ok:
                    lo = level
                    if hi is None and user is not None:
                        break
                progress.report(f"lmi: level search step {n_solves}: {obj} level {level:.8g} "
                                f"{'certified' if ok else 'not certified'}; bracket [{lo:.8g}, "
                                f"{'-' if hi is None else f'{hi:.8g}'}], {time.perf_counter() - self._t_solve:.1f} s")
                if hi is not None and hi - lo <= LEVEL_RTOL * hi:
                    break
                level = 0.5 * (lo + hi) if hi is not None else level * 2.0
        finally:
            self.goals = base
        if best is None:
            return None
        if gain_limited:
            end = LevelEnd.GAIN_LIMITED
        best.goals = base
        best.attempts = list(self.attempts)
        best.synthesis_s = time.perf_counter() - t0
        best.gain_bound = GainBound(kmax, origin, self.lqr_gain_norm, end, lo, first, n_solves)
        best.second_stage = SecondStage(Uniqueness.FIRST_STAGE, reason="the gain-bounded level search's central "
                                                                         "solution (no second stage)")
        return best

    def _solve_lmi(self, watch_high_gain: bool = False) -> LmiResult:
        """The LMI attempts of the plan; ``watch_high_gain``: stop (:class:`_HighGain`) as soon as a
        solver's X is numerically singular (the infimum approached by high gain)."""
        t0 = time.perf_counter()
        groups = self.goals.groups()
        geo = region_intersection(self.goals.region)
        if geo.empty:  # closed form: no point for the poles (the spec parser refuses this first)
            raise _infeasible({"message": f"infeasible: {geo.message(self.goals.region)}",
                               "conflicts": [["region"]], "verdicts": {}, "advice": ["make the pieces overlap"]})
        fixed = self._fixed_mode_conflict()
        if fixed is not None:
            raise _infeasible(fixed)
        # first solver, scaled first; Clarabel directly, then through cvxpy (a different
        # formulation of the same LMIs, without the symmetry reduction), then the others
        plan = []
        for s in self.solvers:
            ifaces = ["direct"] if self._direct_for(s) else []
            if self.cvxpy_fallback or not ifaces:
                ifaces.append("cvxpy")
            plan.extend((k, s, i) for i in ifaces for k in range(len(self.scalings)))
        problems = []
        proof_tried = False
        for k, solver, iface in plan:
            if (solver != "CLARABEL" and not proof_tried
                    and any(a.status == SolverStatus.INFEASIBLE_INACCURATE for a in self.attempts)):
                # Clarabel came close to an infeasibility proof: the relaxation proof (Clarabel,
                # to optimality) is cheaper and more reliable than a first-order fall-back
                proof_tried = True
                proof = self._relaxation_proof()
                if proof is not None:
                    raise _infeasible(self.diagnose(proof=proof))
            status, v = self.run(groups, k=k, solver=solver, interface=iface)
            where = f"{solver}{' direct' if iface == 'direct' else ''} ({self.scalings[k].method})"
            if watch_high_gain and status not in INFEASIBLE and high_gain(v.X.value) and iface == "direct":
                raise _HighGain(None if hinf_level(v) is None or self.goals.objective != "hinf"
                                else hinf_level(v) * self.scalings[k].g_inf)
            if status in INFEASIBLE:
                diag = self.diagnose(k, solver)
                raise _infeasible(diag)
            if not self._candidate(status):
                problems.append(f"{where}: status {status}"
                                + (f", {self.attempts[-1].error}" if self.attempts[-1].error else ""))
                if time_limit_reached(status):  # the caller's time budget, not numerical trouble: stop here
                    problems.append("Clarabel time limit reached; no further attempts")
                    break
                continue
            res = self._decode_and_check(v, k, groups, solver, status)
            if isinstance(res, str) and self.large:
                rep = self.closed_loop_result(v, k, solver, status)
                if rep is not None:
                    self.attempts[-1].note = f"{res}; certified on the closed loop instead"
                    res = rep
            if isinstance(res, str):
                problems.append(f"{where}: {res}")
                self.attempts[-1].note = res
                if self.large and iface == "direct" and getattr(self.problem(k, groups, self.goals.objective,
                                                                              iface)[1], "hit_time_limit", False):
                    problems.append("SCS time limit reached; no further attempts")
                    break
                continue
            unique = self.second_stage(res, k, groups)
            for cand in ((unique, res) if unique is not res else (res,)):
                cand.synthesis_s = time.perf_counter() - t0 + (0.0 if self._setup_counted else self.setup_s)
                if self.independent:
                    t1 = time.perf_counter()
                    cand.certificate = certify_closed_loop(self.plant, self.goals, cand.K, cand.hinf_bound,
                                                           cand.h2_bound, self.rmax_rtol,
                                                           None if self.signature is None else self.signature.x)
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
                        cand = None
                        break
                    self.tighten_hinf(cand)
                break
            self._setup_counted = True
            if cand is None:
                continue
            cand.attempts = list(self.attempts)
            return cand
        proof = None if proof_tried else self._relaxation_proof()
        if proof is not None:
            raise _infeasible(self.diagnose(proof=proof))
        reach = self._rmax_reach() if self.goals.rmax_rad_s is not None and not self.large else None
        lead = ""
        if reach is not None:
            verdict, r_found = reach
            want = self.goals.rmax_rad_s
            if verdict is Verdict.INFEASIBLE:
                diag = {"message": f"infeasible: {GROUP_TEXT['rmax']} {want:.6g} rad/s "
                                   f"({np.rad2deg(want):.6g} deg/s) cannot be met with the other constraints: a solver "
                                   f"proved the design infeasible already at {r_found:.6g} rad/s "
                                   f"({np.rad2deg(r_found):.6g} deg/s), and a larger r_max is harder (5.41)",
                        "conflicts": [["rmax"]], "verdicts": {}, "advice": ["lower the prescribed r_max"]}
                raise _infeasible(diag)
            lead = (f" The largest prescribed r_max found with the other constraints (its LMIs re-verified in "
                    f"float64) is "
                    f"{r_found:.6g} rad/s ({np.rad2deg(r_found):.6g} deg/s), against the {want:.6g} rad/s "
                    f"({np.rad2deg(want):.6g} deg/s) requested: lower the request, or widen the pole region."
                    if r_found > 0 else
                    " No smaller prescribed r_max was certified with the other constraints either (the search "
                    "went down to a small fraction of the request).")
        advice = self.numerical_advice()
        inacc = any(a.status in INACCURATE for a in self.attempts)
        cls = NumericalError if inacc or not any("check" in p for p in problems) else NotCertifiedError
        err = cls("numerical trouble in the LMI synthesis (not a proof of infeasibility): no solver attempt "
                  "returned a solution that re-verifies in float64." + lead + " What to change in the spec: "
                  + "; ".join(f"({i + 1}) {a}" for i, a in enumerate(advice))
                  + ". Solver attempts: " + "; ".join(problems) + ".")
        err.advice = advice
        raise err

    def numerical_advice(self) -> list[str]:
        """What to change in the spec after numerical trouble, from what the goals contain: the
        scaling (:attr:`scaling_advice`), each bound, the prescribed r_max, a second norm, the pole
        region (bounded or not, its spread, each piece)."""
        g = self.goals
        out = [self.scaling_advice]
        for key, name, val in (("hinf_bound", "H-inf", g.hinf_bound), ("h2_bound", "H2", g.h2_bound)):
            if val is not None:
                out.append(f"loosen the {name} bound design.{key} = {val:g} (a bound near the optimum is the hardest "
                           "to solve), or drop it: an impossible bound is then reported with the best achievable "
                           "value")
        if (g.objective == "hinf" and g.h2_bound is not None) or (g.objective == "h2" and g.hinf_bound is not None):
            other = "h2_bound" if g.objective == "hinf" else "hinf_bound"
            out.append(f"drop the second norm design.{other} (both norms over one common Lyapunov matrix is "
                       "numerically the hardest combination)")
        if g.rmax_rad_s is not None:
            out.append(f"lower the prescribed r_max (design.rmax_deg_s / rmax_rad_s, now "
                       f"{np.rad2deg(g.rmax_rad_s):.4g} deg/s) or drop it: the certified r_max of the design is "
                       "computed afterwards in any case")
        region = g.region
        bounded = [i for i, pc in enumerate(region) if np.isfinite(real_section(pc)[0])]
        if not region:
            out.append("add a bounded pole region, e.g. design.region: [{type: disk, radius_rad_s: R}] with R a few "
                       "times the intended closed-loop bandwidth: without one the solver can push poles and gains "
                       "without bound")
        elif not bounded:
            out.append("add a disk {type: disk, radius_rad_s: R} to design.region (R a few times the intended "
                       "bandwidth): the pieces given leave the region unbounded, so poles and gains can grow "
                       "without bound")
        if region:
            slow = max([-real_section(pc)[1] for pc in region] + [0.0])
            fast = min(-real_section(pc)[0] for pc in region)
            if slow > 0 and np.isfinite(fast) and fast / slow > 1e3:
                out.append(f"narrow the pole region: it spans decay rates from {slow:g} to {fast:g} rad/s "
                           f"(a ratio of {fast / slow:.2g}); a smaller disk or a smaller decay rate within about "
                           "three decades of each other is easier to solve")
            if len(region) > 1:
                out.append("drop one piece of design.region at a time to find the one that makes it hard: "
                           + ", ".join(f"piece {i + 1} ({describe_piece(pc)})" for i, pc in enumerate(region)))
        return out

    def certified_at(self, groups, k: int, solver: str, values: dict) -> Verdict:
        """FEASIBLE when some attempt of the ladder returns a solution whose every LMI re-verifies
        in float64, INFEASIBLE when a solver proves infeasibility, else UNDECIDED."""
        for kk, sv, iface in self._ladder(k, solver):
            status, v = self.run(groups, None, values, kk, sv, iface)
            if status in INFEASIBLE:
                return Verdict.INFEASIBLE
            if status in SOLVED and not isinstance(self._decode_and_check(v, kk, groups, sv, status,
                                                                          values.get("rmax")), str):
                return Verdict.FEASIBLE
        return Verdict.UNDECIDED

    def _rmax_reach(self, steps: int = 12) -> tuple[Verdict, float] | None:
        """For an undecided design with a prescribed r_max: (INFEASIBLE, r) if a solver proves the
        design infeasible at some r <= the request (so at the request: feasibility only gets harder
        as r grows, the LMIs (5.41) at +/-r imply them at every smaller rate), else (FEASIBLE, the
        largest r found whose design re-verifies in float64, 0.0 if none); None when the design
        without the r_max constraint is not decided feasible either.  A geometric search below the
        request: decades down from it, then bisection in log r to 10 %."""
        groups = self.goals.groups()
        k, solver = 0, self.solvers[0]
        if self._decided(tuple(g for g in groups if g != "rmax"), k, solver)[0] is not Verdict.FEASIBLE:
            return None
        lo, hi = 0.0, self.goals.rmax_rad_s
        for _ in range(steps):
            r = hi / 10.0 if lo == 0.0 else float(np.sqrt(lo * hi))
            verdict = self.certified_at(groups, k, solver, {"rmax": r})
            if verdict is Verdict.INFEASIBLE:
                return Verdict.INFEASIBLE, r
            if verdict is Verdict.FEASIBLE:
                lo = r
            else:
                hi = r
            if lo > 0.0 and hi / lo < 1.1:
                break
        return Verdict.FEASIBLE, lo

    def _decode_and_check(self, v, k: int, groups, solver: str, status: str, rmax_rad_s: float | None = None,
                          skip_bound: str | None = None):
        """The LmiResult of a solved problem after the float64 re-check of every LMI (at the
        prescribed r_max, or at ``rmax_rad_s`` when the problem was solved for that rate), or
        the reason it fails as a string."""
        if v.X.value is None or v.Y.value is None:
            return "solver returned no solution"
        ps = self.scaled[k]
        sc = self.scalings[k]
        Xs = 0.5 * (v.X.value + v.X.value.T)
        Ys = np.array(v.Y.value)
        g = None if v.g is None else float(v.g.value)
        Z = None if v.Z is None else np.array(v.Z.value)
        r = rmax_rad_s if rmax_rad_s is not None else self.goals.rmax_rad_s
        r_design = None if r is None else r * (1 + RMAX_DESIGN_MARGIN)
        chk = check_lmis(ps, self.goals, groups, Xs, Ys, g, Z, r_design, getattr(v, "hinf_form", "linear"))
        bad = [name for name, c in chk["checks"].items() if not c.ok]
        if bad:
            return ("float64 re-check failed for " + ", ".join(
                f"{n} (lambda_max {chk['checks'][n].lambda_max:.3g}, tol {chk['checks'][n].tol:.3g})" for n in bad))
        Ks = -np.linalg.solve(Xs, Ys.T).T
        if self.signature is not None and isinstance(v, DirectVariables):
            # X = J X J, Y = J_u Y J (exact zeros): K = J_u K J, so the closed loop keeps the mirror
            # symmetry exactly (the solve above already gives exact zeros; this only makes it explicit)
            Ks = self.signature.symmetric_gain(Ks)
        K = sc.unscale_gain(Ks)
        if self.goals.max_gain is not None:
            kn = float(np.linalg.norm(K, 2))
            if not kn <= self.goals.max_gain:
                return f"||K||_2 = {kn:.6g} exceeds the gain bound design.max_gain = {self.goals.max_gain:.6g}"
        hinf_b = None if chk["hinf_level"] is None else chk["hinf_level"] * sc.g_inf
        h2_b = None if chk["h2_level_sq"] is None else float(np.sqrt(chk["h2_level_sq"])) * sc.g_2
        for name, grp, bound, b in (("H-inf", "hinf_bound", self.goals.hinf_bound, hinf_b),
                                    ("H2", "h2_bound", self.goals.h2_bound, h2_b)):
            if grp != skip_bound and bound is not None and b is not None and b > bound:
                return f"certified {name} level {b:.8g} exceeds the requested bound {bound:.8g} after round-off"
        X = sc.unscale_X(Xs)
        Y = (sc.S_u[:, None] * Ys) / sc.T[None, :]
        return LmiResult(self.plant, self.goals, K, X, Y, hinf_b, h2_b, r_design, chk["checks"], None, solver,
                         status, solver_version(solver), sc)

    def second_stage(self, res: LmiResult, k: int, groups: tuple[str, ...]) -> LmiResult:
        """The unique gain of :mod:`.unique` for the certified first-stage ``res`` (scaled coordinates
        ``k``): the LMIs re-solved at the decimal level cap above ``res``'s certified level with the
        margin :data:`.unique.MARGIN` and the strictly convex objective ||X||_F^2 + ||Y||_F^2, the gain
        rounded to its power-of-two grid (mirror zeros kept exact), and every inequality re-checked in
        float64 at (X, -K_q X) with the level at the cap.  Returns the new result, or ``res`` itself with
        ``second_stage`` saying why it stands (the goals are not H-inf with the linear bounded-real form,
        the large-problem path, a solver status other than optimal, a failed re-check)."""
        g = self.goals
        form = hinf_form(g.uses_hinf, g.uses_h2)
        if g.objective != "hinf" or form != "linear" or self.large or res.hinf_bound is None:
            res.second_stage = SecondStage(Uniqueness.FIRST_STAGE,
                                           reason="the second stage is posed for an H-inf objective alone "
                                                  "(linear bounded-real form) below the large-problem size")
            return res
        ps, sc = self.scaled[k], self.scalings[k]
        cap = level_cap(res.hinf_bound)
        if g.hinf_bound is not None and cap > g.hinf_bound:
            cap = float(g.hinf_bound) * (1.0 - BOUND_MARGIN)
        cap_s = cap / sc.g_inf
        bounds = {}
        if g.hinf_bound is not None:
            bounds["hinf_bound"] = (1.0 - BOUND_MARGIN) * g.hinf_bound / sc.g_inf
        r_param = None if g.rmax_rad_s is None else g.rmax_rad_s * (1 + RMAX_DESIGN_MARGIN)
        t0 = time.perf_counter()
        v, prob = second_stage_problem(ps, g, groups, cap_s, r_param, bounds)
        out = solve(prob, "CLARABEL")
        self.attempts.append(Attempt(groups, "CLARABEL", sc.method, out.status, time.perf_counter() - t0, out.error,
                                     note="second stage (unique gain)"))
        progress.report(f"lmi: second stage at level {cap:.8g}: {out.status} in {time.perf_counter() - t0:.2f} s")

        def stands(reason: str) -> LmiResult:
            res.second_stage = SecondStage(Uniqueness.FIRST_STAGE, cap, str(out.status), reason)
            return res

        if out.status not in SOLVED or v.X.value is None or v.Y.value is None:
            return stands(f"second stage not solved to optimality (status {out.status})")
        Xs = 0.5 * (v.X.value + v.X.value.T)
        if self.signature is not None:
            sx = self.signature.x
            Xs = np.where(np.outer(sx, sx) > 0, Xs, 0.0)
        try:
            Ks = -np.linalg.solve(Xs, np.asarray(v.Y.value).T).T
        except np.linalg.LinAlgError:
            return stands("second stage: X singular")
        Kq = quantise_gain(Ks)
        if self.signature is not None:
            Kq = self.signature.symmetric_gain(Kq)
        Yq = -Kq @ Xs
        r_design = None if g.rmax_rad_s is None else g.rmax_rad_s * (1 + RMAX_DESIGN_MARGIN)
        chk = check_lmis(ps, g, groups, Xs, Yq, cap_s, None, r_design, form)
        bad = [name for name, c in chk["checks"].items() if not c.ok]
        if bad or chk["hinf_level"] is None or not np.isfinite(chk["hinf_level"]):
            return stands("float64 re-check of the rounded second-stage gain failed for " + ", ".join(bad))
        K = sc.unscale_gain(Kq)
        if g.max_gain is not None and not float(np.linalg.norm(K, 2)) <= g.max_gain:
            return stands("the second-stage gain exceeds design.max_gain")
        hinf_b = float(chk["hinf_level"] * sc.g_inf)
        if g.hinf_bound is not None and hinf_b > g.hinf_bound:
            return stands("the second stage's certified level exceeds the requested bound")
        out_res = LmiResult(self.plant, g, K, sc.unscale_X(Xs), (sc.S_u[:, None] * Yq) / sc.T[None, :], hinf_b, None,
                            r_design, chk["checks"], None, "CLARABEL", str(out.status), solver_version("CLARABEL"),
                            sc)
        out_res.second_stage = SecondStage(Uniqueness.UNIQUE, cap, str(out.status))
        out_res.gain_bound = res.gain_bound
        return out_res

    def _relaxation_proof(self) -> str | None:
        """When the full problem is undecided: a norm bound below the optimum of a relaxation
        (the same problem without that norm bound -- first keeping the other norm bound, then
        without any -- that norm minimised, solved to optimality) is infeasible; the relative
        slack 1e-6 is far above the solver's duality gap."""
        g = self.goals
        for grp, obj, bound in (("hinf_bound", "hinf", g.hinf_bound), ("h2_bound", "h2", g.h2_bound)):
            if bound is None:
                continue
            for rest in dict.fromkeys([tuple(x for x in g.groups() if x != grp),
                                       tuple(x for x in g.groups() if x not in ("hinf_bound", "h2_bound"))]):
                proof = self._relaxation_value(grp, obj, bound, rest)
                if proof is not None:
                    return proof
        return None

    def _exact_bounds(self) -> dict:
        """Bound values that :meth:`_set` maps onto the requested bounds exactly (no BOUND_MARGIN):
        a relaxation must not be tightened."""
        return {key: (None if val is None else val / (1.0 - BOUND_MARGIN))
                for key, val in (("hinf_bound", self.goals.hinf_bound), ("h2_bound", self.goals.h2_bound))}

    def _relaxation_value(self, grp: str, obj: str, bound: float, rest: tuple[str, ...]) -> str | None:
        for k in range(len(self.scalings)):
            status, v = self.run(rest, obj, self._exact_bounds(), k, self.solvers[0])
            if status not in SOLVED:
                continue
            sc = self.scalings[k]
            val = hinf_level(v) * sc.g_inf if obj == "hinf" else \
                float(np.sqrt(max(np.trace(v.Z.value), 0.0))) * sc.g_2
            if val > bound * (1 + 1e-6):
                with_ = (" with " + " and ".join(GROUP_TEXT[o] for o in rest)) if rest else ""
                return (f"infeasible: {GROUP_TEXT[grp]} {bound:.8g} is below the optimum {val:.8g} of that norm"
                        f"{with_} (the combined problem was numerically undecided; this relaxation "
                        f"was solved to optimality)")
            break
        return None

    # -- diagnosis -------------------------------------------------------------------
    def _ladder(self, k: int, solver: str) -> list[tuple[int, str, str | None]]:
        """Attempts for a diagnosis subproblem: Clarabel directly (both scalings), then ``solver``."""
        out: list[tuple[int, str, str | None]] = []
        if self.large:
            prim = self.solvers[0]
            if self.direct:
                out += [(k, prim, "direct")] + [(j, prim, "direct") for j in range(len(self.scalings)) if j != k]
            return out + [(k, prim, "cvxpy")]
        if self.direct:
            out += [(k, "CLARABEL", "direct")] + [(j, "CLARABEL", "direct") for j in range(len(self.scalings)) if j != k]
        if not (solver == "CLARABEL" and self.direct):
            out.append((k, solver, "cvxpy"))
        return out

    def _decided(self, groups, k, solver, values=None) -> tuple[Verdict, str]:
        """Whether the subproblem of ``groups`` is feasible, by the ladder of attempts, with the
        last solver status (what left it undecided)."""
        status = "not run"
        for kk, sv, iface in self._ladder(k, solver):
            status, _ = self.run(groups, None, values, kk, sv, iface)
            if status in SOLVED:
                return Verdict.FEASIBLE, status
            if status in INFEASIBLE:
                return Verdict.INFEASIBLE, status
        return Verdict.UNDECIDED, status

    def diagnose(self, k: int = 0, solver: str | None = None, proof: str | None = None) -> dict:
        """Minimal conflicting constraint sets (re-solving subsets) and what to relax, led by the best
        achievable value of every norm bound in a conflict (:meth:`best_achievable`); ``proof``: how
        the infeasibility was proven when the combined problem was undecided."""
        solver = solver or self.solvers[0]
        groups = self.goals.groups()
        verdict: dict[tuple[str, ...], str] = {}   # the prose of each subset's verdict
        base, status = self._decided((), k, solver)
        verdict[()] = base.describe(status)
        conflicts: list[tuple[str, ...]] = []
        undecided: list[tuple[str, ...]] = []
        if base is Verdict.INFEASIBLE:
            conflicts.append(())
        else:
            for size in range(1, len(groups) + 1):
                for sub in itertools.combinations(groups, size):
                    if any(set(c) <= set(sub) for c in conflicts):
                        continue
                    if size == len(groups):
                        v, status = Verdict.INFEASIBLE, ""   # the full problem, already solved
                    else:
                        v, status = self._decided(sub, k, solver)
                    verdict[sub] = v.describe(status)
                    if v is Verdict.INFEASIBLE:
                        conflicts.append(sub)
                    elif v is Verdict.UNDECIDED:
                        undecided.append(sub)
        advice = []
        for c in conflicts:
            advice.extend(self._advice(c, k, solver))
        obj = self.goals.objective
        if conflicts == [()]:
            msg = (f"infeasible: the {obj} objective's LMIs alone have no solution, so the plant is not "
                   "stabilisable by state feedback (check (A, B_u))")
        else:
            parts = [" + ".join(GROUP_TEXT[g] for g in c) + (" (alone, with the objective's LMIs)" if len(c) == 1
                                                             else " together") for c in conflicts]
            msg = "infeasible: " + "; ".join(parts) + " cannot be met"
            if len(conflicts) == 1 and len(conflicts[0]) > 1:
                msg += " (each subset can: the combination conflicts)"
            if advice:
                msg += ". Relax: " + "; ".join(advice)
        if undecided:
            msg += ". Numerically undecided subsets: " + ", ".join("+".join(u) for u in undecided)
        lead = self.best_achievable([c for c in conflicts if c], k, solver)
        why = proof.removeprefix("infeasible: ") if proof else ""
        if lead:
            msg = ("infeasible: " + "; ".join(lead) + "." + (f" Proof: {why}." if why else "")
                   + " Diagnosis: " + msg.removeprefix("infeasible: "))
        elif why:
            msg = f"infeasible: {why}" + (". " + msg if conflicts else "")
        return {"message": msg, "conflicts": [list(c) for c in conflicts],
                "verdicts": {"+".join(s) or "objective only": v for s, v in verdict.items()}, "advice": advice}

    def _advice(self, conflict: tuple[str, ...], k: int, solver: str) -> list[str]:
        out = []
        g = self.goals
        for grp in conflict:
            others = tuple(x for x in conflict if x != grp)
            if grp in ("hinf_bound", "h2_bound"):
                best = self._best_level(grp, others, k, solver)
                if best is not None:
                    val, certified = best
                    req = g.hinf_bound if grp == "hinf_bound" else g.h2_bound
                    with_ = ("with " + " and ".join(GROUP_TEXT[o] for o in others)) if others else "without other constraints"
                    out.append(f"{GROUP_TEXT[grp]} {req:.6g} is below the smallest achievable {val:.6g} {with_}"
                               + (" (certified)" if certified else " (a solver's optimum, not re-verified in float64)"))
            elif grp == "rmax":
                out.append(self.rmax_advice(conflict, k, solver))
            elif grp == "region":
                out.append("widen the pole region (smaller decay rate, larger disk, wider sector)"
                           + self._uncontrollable_hint())
        return out

    def _best_level(self, grp: str, rest: tuple[str, ...], k: int, solver: str) -> tuple[float, bool] | None:
        """The bound ``grp`` ("hinf_bound" or "h2_bound") dropped and its norm minimised subject to the
        constraint sets ``rest``: (value, True) when the minimiser re-verifies in float64 (the value is
        the certified level), (the solver's optimum, False) when it does not, None when no solver
        solved it."""
        obj = "hinf" if grp == "hinf_bound" else "h2"
        found = None
        for kk, sv, iface in self._ladder(k, solver):
            status, v = self.run(rest, obj, None, kk, sv, iface)
            if status not in SOLVED:
                continue
            sc = self.scalings[kk]
            res = self._decode_and_check(v, kk, rest, sv, status, skip_bound=grp)
            if not isinstance(res, str):
                val = res.hinf_bound if obj == "hinf" else res.h2_bound
                if val is not None:
                    return float(val), True
            if found is None:
                found = (hinf_level(v) * sc.g_inf if obj == "hinf" else
                         float(np.sqrt(max(np.trace(v.Z.value), 0.0))) * sc.g_2, False)
        return found

    def rmax_advice(self, conflict: tuple[str, ...], k: int = 0, solver: str | None = None) -> str:
        """The prescribed r_max of an infeasible ``conflict``: the largest rate certified with the rest
        of the conflict (:meth:`_largest_certified_rmax`), or that none was; never an uncertified rate."""
        solver = solver or self.solvers[0]
        others = tuple(x for x in conflict if x != "rmax")
        lo, tried = self._largest_certified_rmax(conflict, k, solver)
        want = self.goals.rmax_rad_s
        head = f"{GROUP_TEXT['rmax']} {want:.6g} rad/s ({np.rad2deg(want):.6g} deg/s)"
        with_ = ("with " + " and ".join(GROUP_TEXT[o] for o in others)) if others else "alone"
        if lo > 0:
            return (f"{head}: the largest certified {with_} is {lo:.4g} rad/s ({np.rad2deg(lo):.4g} deg/s; "
                    "a design at that rate re-verified in float64)")
        return (f"{head}: no prescribed r_max was certified {with_} (tried down to {tried:.3g} rad/s, "
                f"{np.rad2deg(tried):.3g} deg/s), so no achievable r_max is known: relax "
                + (" and ".join(GROUP_TEXT[o] for o in others) if others else "the request") + " first")

    def _largest_certified_rmax(self, groups: tuple[str, ...], k: int, solver: str,
                                steps: int = 10) -> tuple[float, float]:
        """(the largest prescribed r_max below the request at which the constraint sets ``groups``
        give a design whose LMIs re-verify in float64, 0.0 if none; the smallest rate tried): decades
        down from the request, then bisection in log r to 10 %."""
        lo, hi = 0.0, self.goals.rmax_rad_s
        for _ in range(steps):
            r = hi / 10.0 if lo == 0.0 else float(np.sqrt(lo * hi))
            if self.certified_at(groups, k, solver, {"rmax": r}) is Verdict.FEASIBLE:
                lo = r
            else:
                hi = r
            if lo > 0.0 and hi / lo < 1.1:
                break
        return lo, hi

    def best_achievable(self, conflicts: list[tuple[str, ...]], k: int = 0, solver: str | None = None) -> list[str]:
        """For every norm bound in the ``conflicts``: that bound dropped, its norm minimised subject to
        every other constraint of the design, and the outcome in an engineer's words."""
        solver = solver or self.solvers[0]
        g = self.goals
        out = []
        for grp, name, req in (("hinf_bound", "H-inf", g.hinf_bound), ("h2_bound", "H2", g.h2_bound)):
            if req is None or not any(grp in c for c in conflicts):
                continue
            rest = tuple(x for x in g.groups() if x != grp)
            others = (" (" + ", ".join(GROUP_TEXT[o] for o in rest) + ")") if rest else ""
            best = self._best_level(grp, rest, k, solver)
            head = f"the {name} bound {req:.6g} is not achievable with the other constraints{others}"
            if best is None:
                out.append(f"{head}; its best achievable value is not known: no solver solved the problem "
                           f"that minimises the {name} norm subject to the other constraints")
            elif best[1]:
                out.append(f"{head}; the best achievable is {best[0]:.6g} (certified)")
            else:
                out.append(f"{head}; a solver's minimum is {best[0]:.6g} (not re-verified in float64, so not "
                           "certified)")
        return out

    def _uncontrollable_modes(self) -> list[complex]:
        """Eigenvalues lambda of A with rank [A - lambda I, B_u] < n (PBH test in the scaled
        coordinates, numerical rank at 1e-10): poles of A - B_u K for every K."""
        p = self.scaled[0]
        bad = []
        ref = max(np.linalg.norm(np.hstack([p.A, p.B_u]), 2), 1e-300)
        for lam in np.linalg.eigvals(p.A):
            s = np.linalg.svd(np.hstack([p.A - lam * np.eye(p.n), p.B_u]), compute_uv=False)
            if s[-1] <= 1e-10 * ref:
                bad.append(complex(lam))
        return bad

    def _fixed_mode_conflict(self) -> dict | None:
        """Closed-form infeasibility: an uncontrollable mode unstable or outside the region."""
        modes = self._uncontrollable_modes()
        unstable = [lam for lam in modes if lam.real >= 0]
        if unstable:
            msg = (f"infeasible: uncontrollable open-loop poles {', '.join(f'{z:.4g}' for z in unstable)} are not "
                   "stable; no state feedback stabilises the plant")
            return {"message": msg, "conflicts": [[]], "verdicts": {}, "advice": []}
        hint = self._uncontrollable_hint()
        if hint:
            msg = (f"infeasible: the pole region cannot be met by any state feedback{hint}. Relax: widen the pole "
                   "region to contain them")
            return {"message": msg, "conflicts": [["region"]], "verdicts": {}, "advice": ["widen the pole region"]}
        return None

    def _uncontrollable_hint(self) -> str:
        bad = self._uncontrollable_modes()
        if not bad:
            return ""
        inside = []
        for lam in bad:
            out = [pc.label for pc in self.goals.region if pc.margin(complex(lam)) >= 0]
            if out:
                inside.append(f"{complex(lam):.4g} (outside {', '.join(out)})")
        return ("; uncontrollable open-loop poles that no feedback moves: " + ", ".join(inside)) if inside else ""


class _HighGain(Exception):
    """Internal: the unbounded problem's infimum is approached by high gain (:func:`.gainbound.high_gain`);
    ``level``: the solver's (inaccurate, uncertified) minimum level, original units."""

    def __init__(self, level: float | None):
        super().__init__("high gain")
        self.level = level


def _infeasible(diag: dict) -> InfeasibleError:
    err = InfeasibleError(diag["message"])
    err.diagnosis = diag
    return err
