"""Decode-and-certify: a solver's point of the synthesis LMIs of thesis 5.3.2 turned into a certified
:class:`~.results.LmiResult`, or the reason it is not one.

* :func:`decode_and_check`: K = -Y X^-1 (5.32) after the float64 re-check of every inequality at the
  solver's (X, Y, g, Z) (:func:`.objectives.check_lmis`: (5.31) H-inf, (5.33) H2, (5.37) pole region,
  (5.41) r_max), the gain bound and the requested norm bounds after round-off.
* :func:`certify_closed_loop_gain`: a fixed gain certified on its closed loop, each promise with its
  own Lyapunov matrix: per region piece (5.37) that of :func:`.central.region_certificate`, for H-inf
  the bounded-real inequality (5.31) of the closed loop alone just above its achieved norm
  (:func:`closed_loop_certificate`), for r_max (Corollary 5.1) that of :func:`rate_certificate` --
  the certificate of a central Riccati member, and of a first-order solution whose common X fails its
  re-check (:func:`closed_loop_result`, large-problem path).
* :func:`tighten_hinf`: the closed loop's own bounded-real certificate replacing the common-X level
  where it is lower (large-problem path).

Each function takes the running synthesis as its context (:class:`.context.SynthesisContext`):
the plant, its scalings and scaled copies, the goals, the mirror signature, the time budget.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from dpdesign.control.lmi import central, riccati
from dpdesign.control.lmi.conic import DirectVariables
from dpdesign.control.lmi.objectives import RMAX_DESIGN_MARGIN, LmiCheck, check_lmis
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.results import CONSERVATISM_NOTE, LmiResult
from dpdesign.core.errors import NotCertifiedError
from dpdesign.core.solvers import solver_version

if TYPE_CHECKING:
    from dpdesign.control.lmi.context import SynthesisContext

#: levels relative to the achieved norm at which the closed loop's own bounded-real certificate is tried
#: (:func:`tighten_hinf`)
TIGHTEN_DELTAS = (1e-6, 1e-5, 1e-4)


def decode_and_check(ctx: SynthesisContext, v, k: int, groups, solver: str, status: str,
                     rmax_rad_s: float | None = None, skip_bound: str | None = None) -> LmiResult | str:
    """The LmiResult of a solved problem after the float64 re-check of every LMI (at the
    prescribed r_max, or at ``rmax_rad_s`` when the problem was solved for that rate), or
    the reason it fails as a string.

    Parameters
    ----------
    ctx : SynthesisContext
        The running synthesis (its current goals, scalings and scaled plants).
    v
        The solved problem's variables.
    k : int
        Index of the scaling the problem was posed in.
    groups : tuple of str
        The constraint sets of the problem.
    solver, status : str
        The solver and its status (recorded in the result).
    rmax_rad_s : float or None
        The rate the problem was solved for, None: the prescribed one.
    skip_bound : str or None
        "hinf_bound" or "h2_bound": a bound that was dropped from the problem (not compared).

    Returns
    -------
    LmiResult or str
        The result (no independent certificate yet), or why the point does not certify.
    """
    if v.X.value is None or v.Y.value is None:
        return "solver returned no solution"
    ps = ctx.scaled[k]
    sc = ctx.scalings[k]
    Xs = 0.5 * (v.X.value + v.X.value.T)
    Ys = np.array(v.Y.value)
    g = None if v.g is None else float(v.g.value)
    Z = None if v.Z is None else np.array(v.Z.value)
    r = rmax_rad_s if rmax_rad_s is not None else ctx.goals.rmax_rad_s
    r_design = None if r is None else r * (1 + RMAX_DESIGN_MARGIN)
    chk = check_lmis(ps, ctx.goals, groups, Xs, Ys, g, Z, r_design, getattr(v, "hinf_form", "linear"))
    bad = [name for name, c in chk["checks"].items() if not c.ok]
    if bad:
        return ("float64 re-check failed for " + ", ".join(
            f"{n} (lambda_max {chk['checks'][n].lambda_max:.3g}, tol {chk['checks'][n].tol:.3g})" for n in bad))
    Ks = -np.linalg.solve(Xs, Ys.T).T
    if ctx.signature is not None and isinstance(v, DirectVariables):
        # X = J X J, Y = J_u Y J (exact zeros): K = J_u K J, so the closed loop keeps the mirror
        # symmetry exactly (the solve above already gives exact zeros; this only makes it explicit)
        Ks = ctx.signature.symmetric_gain(Ks)
    K = sc.unscale_gain(Ks)
    if ctx.goals.max_gain is not None:
        kn = float(np.linalg.norm(K, 2))
        if not kn <= ctx.goals.max_gain:
            return f"||K||_2 = {kn:.6g} exceeds the gain bound design.max_gain = {ctx.goals.max_gain:.6g}"
    hinf_b = None if chk["hinf_level"] is None else chk["hinf_level"] * sc.g_inf
    h2_b = None if chk["h2_level_sq"] is None else float(np.sqrt(chk["h2_level_sq"])) * sc.g_2
    for name, grp, bound, b in (("H-inf", "hinf_bound", ctx.goals.hinf_bound, hinf_b),
                                ("H2", "h2_bound", ctx.goals.h2_bound, h2_b)):
        if grp != skip_bound and bound is not None and b is not None and b > bound:
            return f"certified {name} level {b:.8g} exceeds the requested bound {bound:.8g} after round-off"
    X = sc.unscale_X(Xs)
    Y = (sc.S_u[:, None] * Ys) / sc.T[None, :]
    return LmiResult(ctx.plant, ctx.goals, K, X, Y, hinf_b, h2_b, r_design, chk["checks"], None, solver,
                     status, solver_version(solver), sc)


def closed_loop_norm(ps: LtiPlant, Ks: np.ndarray) -> float | None:
    """The H-inf norm of the closed loop of ``Ks`` (scaled plant ``ps``): the upper end of the Hamiltonian
    level-set bracket, or None when it cannot be computed (not Hurwitz, numerical failure).

    Parameters
    ----------
    ps : LtiPlant
        The plant in scaled coordinates.
    Ks : numpy.ndarray
        The gain in the same coordinates.

    Returns
    -------
    float or None
    """
    from dpdesign.certify.norms import hinf_hamiltonian

    try:
        return float(hinf_hamiltonian(ps.A - ps.B_u @ Ks, ps.B_w, ps.C_z - ps.D_zu @ Ks).upper)
    except (np.linalg.LinAlgError, ValueError, NotCertifiedError):
        return None


def closed_loop_result(ctx: SynthesisContext, v, k: int, solver: str, status: str) -> LmiResult | None:
    """A first-order solution whose common X fails its float64 re-check, certified on its closed loop
    instead (large-problem path): K = -Y X^-1 is fixed and :func:`certify_closed_loop_gain` certifies
    each promise with its own Lyapunov matrix.

    Parameters
    ----------
    ctx : SynthesisContext
    v
        The solved problem's variables.
    k : int
        Index of the scaling.
    solver, status : str

    Returns
    -------
    LmiResult or None
        None when it does not apply or does not pass.
    """
    if v.X.value is None or v.Y.value is None:
        return None
    Xs = 0.5 * (v.X.value + v.X.value.T)
    try:
        Ks = -np.linalg.solve(Xs, np.asarray(v.Y.value).T).T
    except np.linalg.LinAlgError:
        return None
    res = ctx.certify_closed_loop_gain(Ks, k, solver, status, Xs, np.asarray(v.Y.value))
    if res is not None:
        res.note = (CONSERVATISM_NOTE + "; the solver's common X failed its float64 re-check, so every promise "
                    "is certified on the closed loop of K with its own Lyapunov matrix (region pieces, "
                    "bounded-real)")
    return res


def certify_closed_loop_gain(ctx: SynthesisContext, Ks: np.ndarray, k: int, solver: str, status: str,
                             Xs: np.ndarray | None = None, Ys: np.ndarray | None = None) -> LmiResult | None:
    """The goals certified for the fixed gain ``Ks`` (scaled coordinates ``k``; H-inf objective, D_zw = 0,
    no H2 goal, an r_max goal only with S_T, region pieces half-planes and disks), each promise with its own
    Lyapunov matrix: per region piece (5.37) that of :func:`.central.region_certificate`, for H-inf the
    closed loop's bounded-real certificate (:func:`closed_loop_certificate`) just above its achieved norm,
    for r_max (Corollary 5.1) that of :func:`rate_certificate` at the prescribed rate, each re-checked in
    float64 (the bounded-real one in double-double where float64 cannot tell).  The caller's independent
    closed-loop certificate (poles, Hamiltonian norm) follows as for every result.

    Parameters
    ----------
    ctx : SynthesisContext
    Ks : numpy.ndarray
        The gain in the coordinates of scaling ``k``.
    k : int
        Index of the scaling.
    solver, status : str
        Recorded in the result.
    Xs, Ys : numpy.ndarray or None
        The solver's variables kept in the result (else X = g P^-1 of the bounded-real P).

    Returns
    -------
    LmiResult or None
        None when any of it does not apply or does not pass.
    """
    g = ctx.goals
    if (g.objective != "hinf" or g.uses_h2 or np.any(ctx.plant.D_zw != 0)
            or (g.rmax_rad_s is not None and ctx.plant.S_T is None)
            or any(pc.kind not in central.KINDS for pc in g.region)):
        return None
    ps, sc = ctx.scaled[k], ctx.scalings[k]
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
    g_ach = closed_loop_norm(ps, Ks)
    found = None if g_ach is None else closed_loop_certificate(ps, Ks, g_ach)
    if found is None:
        return None
    level, hchk, P = found
    hinf_b = float(level * sc.g_inf)
    if g.hinf_bound is not None and hinf_b > g.hinf_bound:
        return None
    checks["hinf_closed_loop_P_positive"] = hchk["P_positive"]
    checks["hinf_closed_loop_brl"] = hchk["hinf_brl_riccati"]
    if g.rmax_rad_s is not None:
        rm = rate_certificate(ctx, K)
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
    return LmiResult(ctx.plant, g, K, sc.unscale_X(Xs), (sc.S_u[:, None] * np.asarray(Ys)) / sc.T[None, :],
                     hinf_b, None, g.rmax_rad_s, checks, None, solver, status, solver_version(solver), sc)


def rate_certificate(ctx: SynthesisContext, K: np.ndarray):
    """The r_max certificate (Corollary 5.1) of the closed loop of ``K`` (original units) at a rate of at
    least the prescribed one, its own P (:meth:`dpdesign.certify.rmax.RmaxSolver.certify_rate`: the last
    certificate found polished, else one SCS margin SDP); the P found is kept for the next call
    (``ctx.rate_hint``).

    Parameters
    ----------
    ctx : SynthesisContext
    K : numpy.ndarray
        The gain in original units.

    Returns
    -------
    dpdesign.certify.rmax.RmaxResult or None
    """
    from dpdesign.certify.rmax import RmaxSolver

    hint = ctx.rate_hint
    A = ctx.plant.closed_loop(K)["A"]      # not Hurwitz: certify_rate returns None
    rm = RmaxSolver(rtol=ctx.rmax_rtol).certify_rate(A, ctx.plant.S_T, float(ctx.goals.rmax_rad_s),
                                                      hint.P, ctx.time_left, quick=hint.quick)
    if rm is not None and rm.check.ok:
        hint.P = rm.P
        # SCS's first solve certified here: the margin SDP is well scaled for this plant, so the next members
        # need no interior-point or finer solve (a margin it cannot resolve then counts as not certified)
        hint.quick = hint.quick or (rm.solver == "SCS" and len(rm.steps[-1].attempts) == 1)
        return rm
    return None


def tighten_hinf(ctx: SynthesisContext, res: LmiResult) -> None:
    """The closed loop's own H-inf certificate (an H-inf objective, D_zw = 0): the common Lyapunov
    matrix of the multiobjective LMIs certifies a level above the closed loop's norm (the LMI margin,
    the first-order solver's residual, the conservatism of one X for every objective); once K is
    fixed, the bounded-real inequality (5.31) in the Lyapunov matrix P of the closed loop alone (its
    Riccati solution with a margin, re-checked in float64:
    :func:`.riccati.closed_loop_hinf_certificate`, in the result's scaled coordinates) certifies a level just
    above the achieved norm of the independent certificate.  The lower level replaces ``hinf_bound``
    (the LMI level is kept in ``hinf_bound_lmi``); region and r_max keep their LMI certificates.
    Only on the large-problem path, whose LMI margin (:data:`.synthesis.LARGE_PROBLEM_EPS`) costs ~1 % in the
    LMI level (an interior-point level is within ~1e-4 of its closed loop's norm already, and the shipped
    designs' certified values stay as their golden files record them).

    Parameters
    ----------
    ctx : SynthesisContext
    res : LmiResult
        A result with its independent certificate; changed in place.

    Returns
    -------
    None
    """
    cert = res.certificate
    if "hinf_closed_loop_brl" in res.lmi_checks:   # certified on the closed loop already
        return
    if (not ctx.large or ctx.goals.objective != "hinf" or res.hinf_bound is None or cert is None or not cert.ok
            or cert.hinf_achieved is None or np.any(ctx.plant.D_zw != 0)):
        return
    sc = res.scaling
    k = next((i for i, s in enumerate(ctx.scalings) if s is sc), None)
    if k is None:
        return
    ps = ctx.scaled[k]
    Ks = (res.K / sc.S_u[:, None]) / sc.T[None, :]      # exact: powers of two
    found = closed_loop_certificate(ps, Ks, cert.hinf_achieved / sc.g_inf, res.hinf_bound / sc.g_inf)
    if found is None:
        return
    level, checks, _ = found
    if level * sc.g_inf < res.hinf_bound:
        res.hinf_bound_lmi = res.hinf_bound
        res.hinf_bound = float(level * sc.g_inf)
        res.lmi_checks = {**res.lmi_checks, "hinf_closed_loop_P_positive": checks["P_positive"],
                          "hinf_closed_loop_brl": checks["hinf_brl_riccati"]}


def closed_loop_certificate(ps: LtiPlant, Ks: np.ndarray, norm: float, below: float = np.inf):
    """The closed loop of ``Ks`` (scaled plant ``ps``, H-inf norm ``norm`` there) certified just above its norm:
    the float64 certificate (:func:`.riccati.closed_loop_hinf_certificate`) at norm (1 + 1e-6), and the
    double-double one (:func:`.riccati.accurate_hinf_certificate`, 3e-6 to 1e-4 above: a near-optimal high-gain
    closed loop whose float64 rounding exceeds its margin) at the levels below the float64 one; the lower
    certified level is returned; else the float64 one further up (:data:`TIGHTEN_DELTAS`).

    Parameters
    ----------
    ps : LtiPlant
        The plant in scaled coordinates.
    Ks : numpy.ndarray
        The gain in the same coordinates.
    norm : float
        The closed loop's H-inf norm (scaled).
    below : float
        Levels at or above it are not tried.

    Returns
    -------
    tuple or None
        (level, checks, P), or None.
    """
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
