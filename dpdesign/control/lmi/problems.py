"""The synthesis problems of thesis 5.3.2, built once per set of constraints and re-used: the LMIs
(5.31) (H-inf), (5.33) (H2), (5.37) (pole region) and (5.41) (prescribed r_max) over one common X in
the coordinates of one scaling (:mod:`.conditioning`), either as conic data handed to Clarabel (or SCS
on the large-problem path) directly, with the mirror-symmetry reduction when the plant has one
(:mod:`.conic`), or as a cvxpy problem for the fall-backs (:func:`.objectives.build_constraints`).
Bounds and r_max are parameters in both, so re-solving with new values reuses the built problem
(:func:`set_values`).
"""

from __future__ import annotations

import warnings
from dataclasses import replace

from dpdesign.control.lmi.conditioning import Scaling
from dpdesign.control.lmi.conic import DirectLmiProblem
from dpdesign.control.lmi.objectives import RMAX_DESIGN_MARGIN, DesignGoals, build_constraints, hinf_form
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.core.solvers import SolveOutcome, SolverStatus, failure_text

#: relative margin by which requested norm bounds are tightened in the LMIs
BOUND_MARGIN = 1e-6


class ProblemCache:
    """The built problems of one synthesis, keyed by (scaling, constraint sets, objective, interface,
    feasibility).

    Parameters
    ----------
    scaled : list of LtiPlant
        The plant in the coordinates of each scaling (the synthesiser's own list: read at build time).
    eps : float
        The LMI margin (F <= -eps I in scaled coordinates).
    signature
        The mirror signature of the plant (:func:`.conic.mirror_signature`) or None.
    clarabel_settings, scs_settings : dict
        Solver settings of the direct conic problems.
    """

    def __init__(self, scaled: list[LtiPlant], eps: float, signature, clarabel_settings: dict,
                 scs_settings: dict):
        self.scaled = scaled
        self.eps = eps
        self.signature = signature
        self.clarabel_settings = clarabel_settings
        self.scs_settings = scs_settings
        self.built: dict = {}

    def get(self, goals: DesignGoals, k: int, groups: tuple[str, ...], objective: str, interface: str = "cvxpy",
            feasibility: bool = False):
        """(variables, problem) of the constraint ``groups`` and ``objective`` in the coordinates of
        scaling ``k``, built once, then re-used.

        Parameters
        ----------
        goals : DesignGoals
            The goals the problem is built from (its objective replaced by ``objective``).
        k : int
            Index of the scaling.
        groups : tuple of str
            The constraint sets (:meth:`.objectives.DesignGoals.groups`).
        objective : str
            "hinf" or "h2".
        interface : str
            "direct" (conic data, :class:`.conic.DirectLmiProblem`) or "cvxpy".
        feasibility : bool
            Direct only: the objective's level fixed by its bound, no objective (:mod:`.gainbound`).

        Returns
        -------
        tuple
            (variables, problem).
        """
        key = (k, groups, objective, interface, feasibility)
        if key not in self.built:
            goals = replace(goals, objective=objective)
            if interface == "direct":
                use_hinf = objective == "hinf" or "hinf_bound" in groups
                use_h2 = objective == "h2" or "h2_bound" in groups
                prob = DirectLmiProblem(self.scaled[k], goals, groups, self.eps, self.signature,
                                        hinf_form(use_hinf, use_h2), settings=self.clarabel_settings,
                                        scs_settings=self.scs_settings, feasibility=feasibility)
                self.built[key] = (prob.variables, prob)
            else:
                import cvxpy as cp

                v, cons, obj = build_constraints(self.scaled[k], goals, groups, self.eps)
                self.built[key] = (v, cp.Problem(obj, cons))
        return self.built[key]


def set_values(v, sc: Scaling, values: dict) -> None:
    """Parameter values in scaled units; norm bounds are imposed BOUND_MARGIN inside, so
    that an active bound still certifies below the requested value after the float64
    ladder of :func:`dpdesign.control.lmi.objectives.certify_hinf_level` / ``certify_h2_level``.

    Parameters
    ----------
    v
        The problem's variables (their ``params``).
    sc : Scaling
        The scaling of the problem's coordinates.
    values : dict
        "hinf_bound", "h2_bound" (original units) and "rmax" (rad/s).

    Returns
    -------
    None
    """
    shrink = 1.0 - BOUND_MARGIN
    if "hinf_bound" in v.params:
        v.params["hinf_bound"].value = shrink * values["hinf_bound"] / sc.g_inf
    if "hinf_bound_sq" in v.params:
        v.params["hinf_bound_sq"].value = (shrink * values["hinf_bound"] / sc.g_inf) ** 2
    if "h2_bound_sq" in v.params:
        v.params["h2_bound_sq"].value = (shrink * values["h2_bound"] / sc.g_2) ** 2
    if "rmax" in v.params:
        v.params["rmax"].value = values["rmax"] * (1 + RMAX_DESIGN_MARGIN)


def goal_values(goals: DesignGoals) -> dict:
    """The parameter values the goals request.

    Parameters
    ----------
    goals : DesignGoals

    Returns
    -------
    dict
        "hinf_bound", "h2_bound" and "rmax" (None where not requested).
    """
    return {"hinf_bound": goals.hinf_bound, "h2_bound": goals.h2_bound, "rmax": goals.rmax_rad_s}


def exact_bounds(goals: DesignGoals) -> dict:
    """Bound values that :func:`set_values` maps onto the requested bounds exactly (no BOUND_MARGIN):
    a relaxation must not be tightened.

    Parameters
    ----------
    goals : DesignGoals

    Returns
    -------
    dict
        "hinf_bound" and "h2_bound" (None where not requested).
    """
    return {key: (None if val is None else val / (1.0 - BOUND_MARGIN))
            for key, val in (("hinf_bound", goals.hinf_bound), ("h2_bound", goals.h2_bound))}


def solve_cvxpy_scs(prob, scs_settings: dict, time_limit: float | None = None) -> SolveOutcome:
    """The cvxpy formulation with SCS and the large-problem settings (as the direct path).

    Parameters
    ----------
    prob : cvxpy.Problem
    scs_settings : dict
        The large-problem SCS settings.
    time_limit : float or None
        Seconds (SCS's ``time_limit_secs``), None: the settings' own.

    Returns
    -------
    SolveOutcome
    """
    import cvxpy as cp

    opts = dict(scs_settings)
    if time_limit is not None:
        opts["time_limit_secs"] = float(time_limit)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            prob.solve(solver="SCS", **opts)
    except (cp.error.SolverError, ValueError, ArithmeticError) as exc:
        return SolveOutcome("SCS", SolverStatus.SOLVER_ERROR, None, failure_text(exc, "SCS"))
    return SolveOutcome("SCS", SolverStatus.of(str(prob.status)), prob.value)
