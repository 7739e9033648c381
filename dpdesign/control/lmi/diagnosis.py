"""Infeasibility diagnosis and advice of the multiobjective LMI synthesis, thesis 5.3.2
(5.29)-(5.43): when a solver proves the LMIs infeasible, the minimal conflicting constraint sets
found by re-solving subsets (:func:`diagnose`) and what to relax, led by the best achievable value of
every norm bound in a conflict (:func:`best_achievable`: that bound dropped, its norm minimised subject
to the rest, the minimiser re-verified in float64) and, for a prescribed r_max (5.41), the largest
rate certified with the rest of the conflict (:func:`rmax_advice`); never an uncertified value.

When the combined problem is numerically undecided: a norm bound below the optimum of a relaxation
solved to optimality is a proof of infeasibility (:func:`relaxation_proof`); a prescribed r_max proven
infeasible at some rate below the request is one too (:func:`rmax_reach`: the LMIs (5.41) at +/-r
imply them at every smaller rate); otherwise the outcome is numerical trouble with what to change in
the spec (:func:`undecided_error`, :func:`.advice.numerical_advice`).  Closed-form conflicts
(uncontrollable modes) are :mod:`.advice`.

Each function takes the running synthesis as its context (:class:`.context.SynthesisContext`):
its solver calls (``run``), scalings, solvers and goals.
"""

from __future__ import annotations

import itertools
from enum import StrEnum
from typing import TYPE_CHECKING

import numpy as np

from dpdesign.control.lmi.advice import infeasible, uncontrollable_hint
from dpdesign.control.lmi.decode import decode_and_check
from dpdesign.control.lmi.objectives import GROUP_TEXT, hinf_level
from dpdesign.control.lmi.problems import exact_bounds
from dpdesign.core.errors import NotCertifiedError, NumericalError
from dpdesign.core.solvers import INACCURATE, INFEASIBLE, SOLVED

if TYPE_CHECKING:
    from dpdesign.control.lmi.context import SynthesisContext


class Verdict(StrEnum):
    """Whether a subproblem of the diagnosis is feasible (a solver decided) or not decided."""

    FEASIBLE = "feasible"
    INFEASIBLE = "infeasible"
    UNDECIDED = "undecided"

    def describe(self, status: str = "") -> str:
        """The prose of the diagnosis: an undecided verdict names the last solver status.

        Parameters
        ----------
        status : str
            The last solver status of the subproblem.

        Returns
        -------
        str
        """
        return f"undecided ({status})" if self is Verdict.UNDECIDED else self.value


def ladder(ctx: SynthesisContext, k: int, solver: str) -> list[tuple[int, str, str | None]]:
    """Attempts for a diagnosis subproblem: Clarabel directly (both scalings), then ``solver``.

    Parameters
    ----------
    ctx : SynthesisContext
    k : int
        The scaling tried first.
    solver : str
        The solver of the cvxpy attempt.

    Returns
    -------
    list of tuple
        (scaling index, solver, interface) in order.
    """
    out: list[tuple[int, str, str | None]] = []
    if ctx.large:
        prim = ctx.solvers[0]
        if ctx.direct:
            out += [(k, prim, "direct")] + [(j, prim, "direct") for j in range(len(ctx.scalings)) if j != k]
        return out + [(k, prim, "cvxpy")]
    if ctx.direct:
        out += [(k, "CLARABEL", "direct")] + [(j, "CLARABEL", "direct") for j in range(len(ctx.scalings)) if j != k]
    if not (solver == "CLARABEL" and ctx.direct):
        out.append((k, solver, "cvxpy"))
    return out


def decided(ctx: SynthesisContext, groups, k, solver, values=None) -> tuple[Verdict, str]:
    """Whether the subproblem of ``groups`` is feasible, by the ladder of attempts, with the
    last solver status (what left it undecided).

    Parameters
    ----------
    ctx : SynthesisContext
    groups : tuple of str
        The constraint sets of the subproblem.
    k : int
    solver : str
    values : dict or None
        Parameter values over the goals' own.

    Returns
    -------
    tuple
        (Verdict, the last solver status).
    """
    status = "not run"
    for kk, sv, iface in ladder(ctx, k, solver):
        status, _ = ctx.run(groups, None, values, kk, sv, iface)
        if status in SOLVED:
            return Verdict.FEASIBLE, status
        if status in INFEASIBLE:
            return Verdict.INFEASIBLE, status
    return Verdict.UNDECIDED, status


def certified_at(ctx: SynthesisContext, groups, k: int, solver: str, values: dict) -> Verdict:
    """FEASIBLE when some attempt of the ladder returns a solution whose every LMI re-verifies
    in float64, INFEASIBLE when a solver proves infeasibility, else UNDECIDED.

    Parameters
    ----------
    ctx : SynthesisContext
    groups : tuple of str
    k : int
    solver : str
    values : dict
        Parameter values (e.g. {"rmax": r}).

    Returns
    -------
    Verdict
    """
    for kk, sv, iface in ladder(ctx, k, solver):
        status, v = ctx.run(groups, None, values, kk, sv, iface)
        if status in INFEASIBLE:
            return Verdict.INFEASIBLE
        if status in SOLVED and not isinstance(decode_and_check(ctx, v, kk, groups, sv, status,
                                                                values.get("rmax")), str):
            return Verdict.FEASIBLE
    return Verdict.UNDECIDED


def diagnose(ctx: SynthesisContext, k: int = 0, solver: str | None = None, proof: str | None = None) -> dict:
    """Minimal conflicting constraint sets (re-solving subsets) and what to relax, led by the best
    achievable value of every norm bound in a conflict (:func:`best_achievable`).

    Parameters
    ----------
    ctx : SynthesisContext
    k : int
        The scaling tried first.
    solver : str or None
        None: the synthesis' first solver.
    proof : str or None
        How the infeasibility was proven when the combined problem was undecided.

    Returns
    -------
    dict
        "message", "conflicts" (lists of constraint sets), "verdicts" (per subset), "advice".
    """
    solver = solver or ctx.solvers[0]
    groups = ctx.goals.groups()
    verdict: dict[tuple[str, ...], str] = {}   # the prose of each subset's verdict
    base, status = decided(ctx, (), k, solver)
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
                    v, status = decided(ctx, sub, k, solver)
                verdict[sub] = v.describe(status)
                if v is Verdict.INFEASIBLE:
                    conflicts.append(sub)
                elif v is Verdict.UNDECIDED:
                    undecided.append(sub)
    advice = []
    for c in conflicts:
        advice.extend(conflict_advice(ctx, c, k, solver))
    obj = ctx.goals.objective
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
    lead = ctx.best_achievable([c for c in conflicts if c], k, solver)
    why = proof.removeprefix("infeasible: ") if proof else ""
    if lead:
        msg = ("infeasible: " + "; ".join(lead) + "." + (f" Proof: {why}." if why else "")
               + " Diagnosis: " + msg.removeprefix("infeasible: "))
    elif why:
        msg = f"infeasible: {why}" + (". " + msg if conflicts else "")
    return {"message": msg, "conflicts": [list(c) for c in conflicts],
            "verdicts": {"+".join(s) or "objective only": v for s, v in verdict.items()}, "advice": advice}


def conflict_advice(ctx: SynthesisContext, conflict: tuple[str, ...], k: int, solver: str) -> list[str]:
    """What to relax in one conflicting set of constraints.

    Parameters
    ----------
    ctx : SynthesisContext
    conflict : tuple of str
        A minimal conflicting set (:func:`diagnose`).
    k : int
    solver : str

    Returns
    -------
    list of str
        One advice per constraint set of the conflict that has one.
    """
    out = []
    g = ctx.goals
    for grp in conflict:
        others = tuple(x for x in conflict if x != grp)
        if grp in ("hinf_bound", "h2_bound"):
            best = best_level(ctx, grp, others, k, solver)
            if best is not None:
                val, certified = best
                req = g.hinf_bound if grp == "hinf_bound" else g.h2_bound
                with_ = (("with " + " and ".join(GROUP_TEXT[o] for o in others)) if others
                         else "without other constraints")
                out.append(f"{GROUP_TEXT[grp]} {req:.6g} is below the smallest achievable {val:.6g} {with_}"
                           + (" (certified)" if certified else " (a solver's optimum, not re-verified in float64)"))
        elif grp == "rmax":
            out.append(ctx.rmax_advice(conflict, k, solver))
        elif grp == "region":
            out.append("widen the pole region (smaller decay rate, larger disk, wider sector)"
                       + uncontrollable_hint(ctx.scaled[0], ctx.goals))
    return out


def best_level(ctx: SynthesisContext, grp: str, rest: tuple[str, ...], k: int,
               solver: str) -> tuple[float, bool] | None:
    """The bound ``grp`` dropped and its norm minimised subject to the constraint sets ``rest``.

    Parameters
    ----------
    ctx : SynthesisContext
    grp : str
        "hinf_bound" or "h2_bound".
    rest : tuple of str
        The other constraint sets.
    k : int
    solver : str

    Returns
    -------
    tuple or None
        (value, True) when the minimiser re-verifies in float64 (the value is the certified level),
        (the solver's optimum, False) when it does not, None when no solver solved it.
    """
    obj = "hinf" if grp == "hinf_bound" else "h2"
    found = None
    for kk, sv, iface in ladder(ctx, k, solver):
        status, v = ctx.run(rest, obj, None, kk, sv, iface)
        if status not in SOLVED:
            continue
        sc = ctx.scalings[kk]
        res = decode_and_check(ctx, v, kk, rest, sv, status, skip_bound=grp)
        if not isinstance(res, str):
            val = res.hinf_bound if obj == "hinf" else res.h2_bound
            if val is not None:
                return float(val), True
        if found is None:
            found = (hinf_level(v) * sc.g_inf if obj == "hinf" else
                     float(np.sqrt(max(np.trace(v.Z.value), 0.0))) * sc.g_2, False)
    return found


def rmax_advice(ctx: SynthesisContext, conflict: tuple[str, ...], k: int = 0, solver: str | None = None) -> str:
    """The prescribed r_max of an infeasible ``conflict``: the largest rate certified with the rest
    of the conflict (:func:`largest_certified_rmax`), or that none was; never an uncertified rate.

    Parameters
    ----------
    ctx : SynthesisContext
    conflict : tuple of str
        A conflicting set containing "rmax".
    k : int
    solver : str or None

    Returns
    -------
    str
    """
    solver = solver or ctx.solvers[0]
    others = tuple(x for x in conflict if x != "rmax")
    lo, tried = largest_certified_rmax(ctx, conflict, k, solver)
    want = ctx.goals.rmax_rad_s
    head = f"{GROUP_TEXT['rmax']} {want:.6g} rad/s ({np.rad2deg(want):.6g} deg/s)"
    with_ = ("with " + " and ".join(GROUP_TEXT[o] for o in others)) if others else "alone"
    if lo > 0:
        return (f"{head}: the largest certified {with_} is {lo:.4g} rad/s ({np.rad2deg(lo):.4g} deg/s; "
                "a design at that rate re-verified in float64)")
    return (f"{head}: no prescribed r_max was certified {with_} (tried down to {tried:.3g} rad/s, "
            f"{np.rad2deg(tried):.3g} deg/s), so no achievable r_max is known: relax "
            + (" and ".join(GROUP_TEXT[o] for o in others) if others else "the request") + " first")


def largest_certified_rmax(ctx: SynthesisContext, groups: tuple[str, ...], k: int, solver: str,
                           steps: int = 10) -> tuple[float, float]:
    """Decades down from the requested r_max, then bisection in log r to 10 %.

    Parameters
    ----------
    ctx : SynthesisContext
    groups : tuple of str
    k : int
    solver : str
    steps : int
        At most this many rates tried.

    Returns
    -------
    tuple
        (the largest prescribed r_max below the request at which the constraint sets ``groups`` give a
        design whose LMIs re-verify in float64, 0.0 if none; the smallest rate tried).
    """
    lo, hi = 0.0, ctx.goals.rmax_rad_s
    for _ in range(steps):
        r = hi / 10.0 if lo == 0.0 else float(np.sqrt(lo * hi))
        if ctx.certified_at(groups, k, solver, {"rmax": r}) is Verdict.FEASIBLE:
            lo = r
        else:
            hi = r
        if lo > 0.0 and hi / lo < 1.1:
            break
    return lo, hi


def best_achievable(ctx: SynthesisContext, conflicts: list[tuple[str, ...]], k: int = 0,
                    solver: str | None = None) -> list[str]:
    """For every norm bound in the ``conflicts``: that bound dropped, its norm minimised subject to
    every other constraint of the design, and the outcome in an engineer's words.

    Parameters
    ----------
    ctx : SynthesisContext
    conflicts : list of tuple of str
    k : int
    solver : str or None

    Returns
    -------
    list of str
    """
    solver = solver or ctx.solvers[0]
    g = ctx.goals
    out = []
    for grp, name, req in (("hinf_bound", "H-inf", g.hinf_bound), ("h2_bound", "H2", g.h2_bound)):
        if req is None or not any(grp in c for c in conflicts):
            continue
        rest = tuple(x for x in g.groups() if x != grp)
        others = (" (" + ", ".join(GROUP_TEXT[o] for o in rest) + ")") if rest else ""
        best = best_level(ctx, grp, rest, k, solver)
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


def relaxation_proof(ctx: SynthesisContext) -> str | None:
    """When the full problem is undecided: a norm bound below the optimum of a relaxation
    (the same problem without that norm bound -- first keeping the other norm bound, then
    without any -- that norm minimised, solved to optimality) is infeasible; the relative
    slack 1e-6 is far above the solver's duality gap.

    Parameters
    ----------
    ctx : SynthesisContext

    Returns
    -------
    str or None
        The proof ("infeasible: ..."), None when no relaxation gives one.
    """
    g = ctx.goals
    for grp, obj, bound in (("hinf_bound", "hinf", g.hinf_bound), ("h2_bound", "h2", g.h2_bound)):
        if bound is None:
            continue
        for rest in dict.fromkeys([tuple(x for x in g.groups() if x != grp),
                                   tuple(x for x in g.groups() if x not in ("hinf_bound", "h2_bound"))]):
            proof = _relaxation_value(ctx, grp, obj, bound, rest)
            if proof is not None:
                return proof
    return None


def _relaxation_value(ctx: SynthesisContext, grp: str, obj: str, bound: float, rest: tuple[str, ...]) -> str | None:
    for k in range(len(ctx.scalings)):
        status, v = ctx.run(rest, obj, exact_bounds(ctx.goals), k, ctx.solvers[0])
        if status not in SOLVED:
            continue
        sc = ctx.scalings[k]
        val = hinf_level(v) * sc.g_inf if obj == "hinf" else \
            float(np.sqrt(max(np.trace(v.Z.value), 0.0))) * sc.g_2
        if val > bound * (1 + 1e-6):
            with_ = (" with " + " and ".join(GROUP_TEXT[o] for o in rest)) if rest else ""
            return (f"infeasible: {GROUP_TEXT[grp]} {bound:.8g} is below the optimum {val:.8g} of that norm"
                    f"{with_} (the combined problem was numerically undecided; this relaxation "
                    f"was solved to optimality)")
        break
    return None


def rmax_reach(ctx: SynthesisContext, steps: int = 12) -> tuple[Verdict, float] | None:
    """For an undecided design with a prescribed r_max: a geometric search below the request (decades
    down from it, then bisection in log r to 10 %).

    Parameters
    ----------
    ctx : SynthesisContext
    steps : int
        At most this many rates tried.

    Returns
    -------
    tuple or None
        (INFEASIBLE, r) if a solver proves the design infeasible at some r <= the request (so at the
        request: feasibility only gets harder as r grows, the LMIs (5.41) at +/-r imply them at every
        smaller rate), else (FEASIBLE, the largest r found whose design re-verifies in float64, 0.0 if
        none); None when the design without the r_max constraint is not decided feasible either.
    """
    groups = ctx.goals.groups()
    k, solver = 0, ctx.solvers[0]
    if decided(ctx, tuple(g for g in groups if g != "rmax"), k, solver)[0] is not Verdict.FEASIBLE:
        return None
    lo, hi = 0.0, ctx.goals.rmax_rad_s
    for _ in range(steps):
        r = hi / 10.0 if lo == 0.0 else float(np.sqrt(lo * hi))
        verdict = ctx.certified_at(groups, k, solver, {"rmax": r})
        if verdict is Verdict.INFEASIBLE:
            return Verdict.INFEASIBLE, r
        if verdict is Verdict.FEASIBLE:
            lo = r
        else:
            hi = r
        if lo > 0.0 and hi / lo < 1.1:
            break
    return Verdict.FEASIBLE, lo


def undecided_error(ctx: SynthesisContext, problems: list[str], proof_tried: bool) -> Exception:
    """The end of the LMI attempts without a certified design: an infeasibility proven after all (a
    relaxation, :func:`relaxation_proof`, unless it was tried already; a prescribed r_max infeasible below
    the request, :func:`rmax_reach`), else numerical trouble with what to change in the spec.

    Parameters
    ----------
    ctx : SynthesisContext
    problems : list of str
        What each solver attempt ended in.
    proof_tried : bool
        Whether the relaxation proof was tried already.

    Returns
    -------
    Exception
        :class:`~dpdesign.core.errors.InfeasibleError`, :class:`~dpdesign.core.errors.NumericalError`
        (an inaccurate status, or no float64 re-check failed) or
        :class:`~dpdesign.core.errors.NotCertifiedError`, with its ``advice``; to be raised.
    """
    proof = None if proof_tried else relaxation_proof(ctx)
    if proof is not None:
        return infeasible(ctx.diagnose(proof=proof))
    reach = rmax_reach(ctx) if ctx.goals.rmax_rad_s is not None and not ctx.large else None
    lead = ""
    if reach is not None:
        verdict, r_found = reach
        want = ctx.goals.rmax_rad_s
        if verdict is Verdict.INFEASIBLE:
            diag = {"message": f"infeasible: {GROUP_TEXT['rmax']} {want:.6g} rad/s "
                               f"({np.rad2deg(want):.6g} deg/s) cannot be met with the other constraints: a solver "
                               f"proved the design infeasible already at {r_found:.6g} rad/s "
                               f"({np.rad2deg(r_found):.6g} deg/s), and a larger r_max is harder (5.41)",
                    "conflicts": [["rmax"]], "verdicts": {}, "advice": ["lower the prescribed r_max"]}
            return infeasible(diag)
        lead = (f" The largest prescribed r_max found with the other constraints (its LMIs re-verified in "
                f"float64) is "
                f"{r_found:.6g} rad/s ({np.rad2deg(r_found):.6g} deg/s), against the {want:.6g} rad/s "
                f"({np.rad2deg(want):.6g} deg/s) requested: lower the request, or widen the pole region."
                if r_found > 0 else
                " No smaller prescribed r_max was certified with the other constraints either (the search "
                "went down to a small fraction of the request).")
    advice = ctx.numerical_advice()
    inacc = any(a.status in INACCURATE for a in ctx.attempts)
    cls = NumericalError if inacc or not any("check" in p for p in problems) else NotCertifiedError
    err = cls("numerical trouble in the LMI synthesis (not a proof of infeasibility): no solver attempt "
              "returned a solution that re-verifies in float64." + lead + " What to change in the spec: "
              + "; ".join(f"({i + 1}) {a}" for i, a in enumerate(advice))
              + ". Solver attempts: " + "; ".join(problems) + ".")
    err.advice = advice
    return err
