"""Multiobjective LMI state-feedback synthesis with certificates and diagnosis,
thesis 5.3.2 (5.29)-(5.43) and Theorems 5.2-5.3: the orchestrator.

:class:`LmiSynthesiser` scales the plant (:mod:`dpdesign.control.lmi.conditioning`), builds one
problem per set of constraints -- the conic data handed to Clarabel directly, with the
mirror-symmetry reduction when the plant has one (:mod:`dpdesign.control.lmi.conic`), and a cvxpy
problem for the fall-backs (bounds and r_max are parameters in both, so re-solving with new
values reuses the built problem; :mod:`.problems`) -- and picks the solve strategy
(:mod:`.strategies`, each behind ``accepts`` / ``solve``): before the LMIs, the Riccati optimum of a
pure H-inf or H2 objective (:mod:`.strategies.riccati_optimum`, :mod:`.riccati`), and for H-inf with a
region of half-planes and disks the lowest central Riccati controller in the region
(:mod:`.strategies.central_family`, :mod:`.central`; from 40 states it is the design when certified,
below both run and the lower certified level is kept); then the LMIs (:mod:`.strategies.lmi_attempts`),
with the gain-bounded level search of a high-gain infimum (:mod:`.strategies.gain_bound`).  Every
solved point is decoded, K = -Y X^-1 (5.32), every inequality re-checked in float64
(:func:`dpdesign.control.lmi.objectives.check_lmis`, :mod:`.decode`) and the closed loop checked
independently (:mod:`dpdesign.control.lmi.certificate`).  After the LMIs' solve, the second stage of
:mod:`.unique` (H-inf objective, :mod:`.second_stage`) re-solves them at a decimal level cap 0.1 %
above the certified optimum with the strictly convex objective ||X||_F^2 + ||Y||_F^2: its minimiser is
unique, so the returned gain does not depend on which near-optimal point the solver's BLAS kernel led
it to (uniqueness -> reproducibility); the gain is rounded to a power-of-two grid and every inequality
re-checked in float64 at it, and the first stage's point stands when that does not pass.

Outcomes: a certified :class:`~.results.LmiResult`; :class:`~dpdesign.core.errors.InfeasibleError` (exit 4)
when the solver proves the problem infeasible, with the minimal conflicting constraint
sets found by re-solving subsets and what to relax (:mod:`.diagnosis`, :mod:`.advice`);
:class:`~dpdesign.core.errors.NumericalError` (exit 3) when no solver attempt gives a decided, certified
answer (an inaccurate status is never taken as success or as infeasibility); with a time budget
(``time_limit_s``, the spec's ``design.time_limit_s``), owned here, the best certified point found when
it runs out (:attr:`~.results.SynthesisOutcome.TIME_LIMIT`) or :class:`~dpdesign.core.errors.TimeLimitError`
(exit 5) without one.  Every solver call and level-search step reports a progress line
(:mod:`dpdesign.core.progress`).

The result types (:mod:`.results`) and :class:`~.diagnosis.Verdict` are re-exported here.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from dpdesign.control.lmi import advice, decode, diagnosis, riccati
from dpdesign.control.lmi import second_stage as second_stage_module
from dpdesign.control.lmi.conditioning import choose_scaling, identity_scaling
from dpdesign.control.lmi.conic import SCS_SETTINGS, mirror_signature
from dpdesign.control.lmi.context import RateHint
from dpdesign.control.lmi.diagnosis import Verdict
from dpdesign.control.lmi.gainbound import LevelEnd
from dpdesign.control.lmi.objectives import EPS_LMI, DesignGoals
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.problems import BOUND_MARGIN, ProblemCache, goal_values, set_values, solve_cvxpy_scs
from dpdesign.control.lmi.results import CONSERVATISM_NOTE, Attempt, BudgetExhausted, LmiResult, SynthesisOutcome
from dpdesign.control.lmi.strategies import LMI_CHAIN, CentralStrategy, RiccatiStrategy, first_result
from dpdesign.control.lmi.strategies.riccati_optimum import single_objective_optimum
from dpdesign.core import progress
from dpdesign.core.errors import InfeasibleError, NotCertifiedError, NumericalError, TimeLimitError
from dpdesign.core.solvers import DEFAULT_SOLVERS, SOLVED, SolverStatus, solve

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
#: advice on the scaling of a plant given as matrices (``kind: lti-plant``), :mod:`.advice`
LTI_SCALING_ADVICE = advice.LTI_SCALING_ADVICE


class LmiSynthesiser:
    """Synthesis for one plant and one set of goals (see module docstring); the
    :class:`~.context.SynthesisContext` of its strategies.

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
        #: the end of the running :meth:`solve`'s budget (perf_counter seconds), None without one
        self.deadline: float | None = None
        #: when the running :meth:`solve` started (perf_counter seconds)
        self.t_solve = t_setup
        #: the best certified point of the running :meth:`solve` (what a time limit returns)
        self.best: LmiResult | None = None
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
        #: the built problems (:mod:`.problems`)
        self.problems = ProblemCache(self.scaled, self.eps, self.signature, self.clarabel_settings,
                                     self.scs_settings)
        #: time spent scaling the plant (counted in the first result's synthesis_s)
        self.setup_s = time.perf_counter() - t_setup
        #: whether ``setup_s`` was counted in a result's synthesis_s already
        self.setup_counted = False
        self.attempts: list[Attempt] = []
        #: the last r_max certificate P of a central member (:func:`.decode.rate_certificate`), polished for the next
        self.rate_hint = RateHint()
        self._gamma_bracket_cache: list = []

    # -- solver calls and the time budget ----------------------------------------------
    def problem(self, k: int, groups: tuple[str, ...], objective: str, interface: str = "cvxpy",
                feasibility: bool = False):
        """(variables, problem) of the constraint ``groups`` and ``objective`` in the coordinates of
        scaling ``k``, ``interface`` "direct" or "cvxpy"; built once, then re-used.  ``feasibility``
        (direct only): the objective's level fixed by its bound, no objective (:mod:`.gainbound`)."""
        return self.problems.get(self.goals, k, groups, objective, interface, feasibility)

    def run(self, groups: tuple[str, ...], objective: str | None = None, values: dict | None = None,
            k: int = 0, solver: str | None = None, interface: str | None = None, feasibility: bool = False):
        """Solve one subproblem; returns (status, variables).  ``interface`` 'direct' (Clarabel
        on conic data built once, the default for Clarabel) or 'cvxpy'."""
        objective = objective or self.goals.objective
        solver = solver or self.solvers[0]
        if interface is None:
            interface = "direct" if (self.direct_for(solver)) else "cvxpy"
        left = self.time_left()
        v, prob = self.problem(k, groups, objective, interface, feasibility)
        set_values(v, self.scalings[k], {**goal_values(self.goals), **(values or {})})
        if left is not None and interface == "direct":    # the solver's own limit: the time left
            prob.settings.time_limit = left
            prob.scs_settings["time_limit_secs"] = left
        t0 = time.perf_counter()
        if self.large and solver == "SCS" and interface == "cvxpy":
            out = solve_cvxpy_scs(prob, self.scs_settings, left)
        else:
            out = solve(prob, solver) if left is None else solve(prob, solver, left)
        dt = time.perf_counter() - t0
        self.attempts.append(Attempt(groups, solver, self.scalings[k].method, out.status, dt, out.error,
                                     interface=interface))
        what = "+".join(groups) if groups else "objective only"
        progress.report(f"lmi: solve {len(self.attempts)}: {solver}{' direct' if interface == 'direct' else ''} "
                        f"({self.scalings[k].method.split(' ')[0]}) {objective}"
                        f"{' feasibility' if feasibility else ''} [{what}]: {out.status} in {dt:.2f} s, "
                        f"{time.perf_counter() - self.t_solve:.1f} s so far")
        if self.deadline is not None and time.perf_counter() >= self.deadline and not self.candidate(out.status):
            raise BudgetExhausted()
        return out.status, v

    def time_left(self) -> float | None:
        """Seconds left of the user's budget (None: no budget); :class:`BudgetExhausted` when none is left."""
        if self.deadline is None:
            return None
        left = self.deadline - time.perf_counter()
        if left <= 0:
            raise BudgetExhausted()
        return left

    def direct_for(self, solver: str) -> bool:
        """Whether ``solver`` is called on the direct conic data."""
        return self.direct and (solver == "CLARABEL" or (self.large and solver == "SCS"))

    def candidate(self, status: str) -> bool:
        """Statuses whose solution is decoded and re-checked in float64."""
        return status in SOLVED or (self.large and status == SolverStatus.OPTIMAL_INACCURATE)

    # -- main entry ------------------------------------------------------------------
    def solve(self) -> LmiResult:
        """The certified design: for a pure H-inf or H2 objective the Riccati optimum first
        (:mod:`.riccati`, certified with the same float64 re-checks; the LMIs if it does not apply);
        for H-inf with a region of half-planes and disks the central Riccati family
        (:class:`~.strategies.central_family.CentralStrategy`); otherwise the LMIs minimising the objective,
        and for a multiobjective design whose infimum is approached by high gain (the solver's X numerically
        singular), the well-posed fixed-level search under ||K||_2 <= max_gain of :mod:`.gainbound` (spec or
        automatic bound).  A multiobjective result carries the single-objective optimum as the lower bound of
        its level.

        With a time budget (``time_limit_s``): when it runs out, the best certified point found by then
        is returned with ``outcome`` :attr:`SynthesisOutcome.TIME_LIMIT`, or, without one,
        :class:`~dpdesign.core.errors.TimeLimitError` (exit 5) is raised."""
        self.t_solve = time.perf_counter()
        self.deadline = None if self.time_limit_s is None else self.t_solve + self.time_limit_s
        self.best = None
        try:
            exact = RiccatiStrategy()
            res = exact.solve(self) if exact.accepts(self) else None
            if res is not None:
                return res
            res = self._central_and_lmi()
        except BudgetExhausted:
            return self._time_up()
        if not self.goals.single_objective and self.riccati:
            res.single_objective_optimum = self.single_objective_optimum()
        return res

    def _central_and_lmi(self) -> LmiResult:
        """The central Riccati family where it applies, then the LMI strategies
        (:data:`.strategies.LMI_CHAIN`): from :data:`.central.CENTRAL_STATES` states a certified central
        member is the design (the LMIs run only without one); below, both run and the lower certified H-inf
        level is the design (a central member also stands when the LMIs end in numerical trouble, or prove
        their common-X problem infeasible)."""
        family = CentralStrategy()
        cres = family.solve(self) if family.accepts(self) else None
        if cres is not None and family.final(self):
            return cres
        try:
            res = first_result(LMI_CHAIN, self)
        except (NumericalError, NotCertifiedError, InfeasibleError):
            if cres is None:
                raise
            cres.attempts = list(self.attempts)
            return cres
        if res is None:   # the last LMI strategy accepts every problem and returns a design or raises
            raise AssertionError("no LMI strategy returned a design")
        return family.keep_lower(self, cres, res)

    def _time_up(self) -> LmiResult:
        """The end of the user's time budget: the best certified point so far, marked TIME_LIMIT, or
        :class:`~dpdesign.core.errors.TimeLimitError`."""
        spent = time.perf_counter() - self.t_solve
        head = (f"time limit of {self.time_limit_s:g} s reached after {spent:.1f} s and {len(self.attempts)} solver "
                f"calls ({self.plant.n} states)")
        best = self.best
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
        return CentralStrategy().accepts(self)

    def gamma_bracket(self) -> tuple[float, float] | None:
        """The gamma-iteration's bracket of the H-inf optimum of the scaled plant (:func:`.riccati.gamma_bracket`),
        computed once per synthesiser: every regularisation of the Riccati design, the single-objective
        lower bound and the central family's search use it."""
        if not self._gamma_bracket_cache:
            self._gamma_bracket_cache.append(riccati.gamma_bracket(self.scaled[0]))
        return self._gamma_bracket_cache[0]

    # -- the parts' entry points (each replaceable on one synthesiser) ----------------------
    def single_objective_optimum(self) -> float | None:
        """:func:`.strategies.riccati_optimum.single_objective_optimum`: the optimum of the objective alone."""
        return single_objective_optimum(self)

    def second_stage(self, res: LmiResult, k: int, groups: tuple[str, ...]) -> LmiResult:
        """:func:`.second_stage.second_stage`: the unique gain of a certified first stage, or ``res``."""
        return second_stage_module.second_stage(self, res, k, groups)

    def tighten_hinf(self, res: LmiResult) -> None:
        """:func:`.decode.tighten_hinf`: the closed loop's own H-inf certificate where it is lower."""
        decode.tighten_hinf(self, res)

    def closed_loop_result(self, v, k: int, solver: str, status: str) -> LmiResult | None:
        """:func:`.decode.closed_loop_result`: a solution certified on its closed loop instead."""
        return decode.closed_loop_result(self, v, k, solver, status)

    def certify_closed_loop_gain(self, Ks: np.ndarray, k: int, solver: str, status: str,
                                 Xs: np.ndarray | None = None, Ys: np.ndarray | None = None) -> LmiResult | None:
        """:func:`.decode.certify_closed_loop_gain`: a fixed gain certified with a Lyapunov matrix per promise."""
        return decode.certify_closed_loop_gain(self, Ks, k, solver, status, Xs, Ys)

    def diagnose(self, k: int = 0, solver: str | None = None, proof: str | None = None) -> dict:
        """:func:`.diagnosis.diagnose`: the minimal conflicting constraint sets and what to relax."""
        return diagnosis.diagnose(self, k, solver, proof)

    def certified_at(self, groups, k: int, solver: str, values: dict) -> Verdict:
        """:func:`.diagnosis.certified_at`: whether ``groups`` certify at the parameter ``values``."""
        return diagnosis.certified_at(self, groups, k, solver, values)

    def rmax_advice(self, conflict: tuple[str, ...], k: int = 0, solver: str | None = None) -> str:
        """:func:`.diagnosis.rmax_advice`: the largest certified r_max of a conflict, or that none was."""
        return diagnosis.rmax_advice(self, conflict, k, solver)

    def best_achievable(self, conflicts: list[tuple[str, ...]], k: int = 0, solver: str | None = None) -> list[str]:
        """:func:`.diagnosis.best_achievable`: the best achievable value of each norm bound in a conflict."""
        return diagnosis.best_achievable(self, conflicts, k, solver)

    def numerical_advice(self) -> list[str]:
        """:func:`.advice.numerical_advice` of the goals: what to change after numerical trouble."""
        return advice.numerical_advice(self.goals, self.scaling_advice)


__all__ = ["BOUND_MARGIN", "CONSERVATISM_NOTE", "LARGE_PROBLEM_EPS", "LARGE_PROBLEM_SCS", "LARGE_PROBLEM_STATES",
           "LTI_SCALING_ADVICE", "Attempt", "BudgetExhausted", "LmiResult", "LmiSynthesiser", "SynthesisOutcome",
           "Verdict"]
