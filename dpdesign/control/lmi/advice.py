"""Closed-form conflicts and advice of the LMI synthesis (no solver call): what the goals of thesis
5.3.2 ask that no state feedback can give, and what to change in the spec after numerical trouble.

* :func:`uncontrollable_modes`: the eigenvalues of A that the PBH test finds uncontrollable -- poles of
  A - B_u K for every K, so a region (5.37) not containing them, or their instability, is an infeasibility
  proven without any LMI (:func:`fixed_mode_conflict`, :func:`uncontrollable_hint`);
* :func:`numerical_advice`: after numerical trouble (no solver attempt re-verified in float64), what to
  change in the spec, from what the goals contain;
* :func:`infeasible`: the diagnosis dict of :mod:`.diagnosis` (or of a closed form) as the
  :class:`~dpdesign.core.errors.InfeasibleError` (exit 4) that carries it.
"""

from __future__ import annotations

import numpy as np

from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.regions import describe_piece, real_section
from dpdesign.core.errors import InfeasibleError

#: advice on the scaling of a plant given as matrices (``kind: lti-plant``)
LTI_SCALING_ADVICE = ("rescale the plant: choose the units of states, inputs and disturbances in A, B_w, B_u, C_z "
                      "and D_zu so that their entries lie within a few decades of each other and a unit "
                      "disturbance moves each weighted output by about one")


def infeasible(diag: dict) -> InfeasibleError:
    """The InfeasibleError of a diagnosis.

    Parameters
    ----------
    diag : dict
        "message", "conflicts", "verdicts", "advice" (:func:`.diagnosis.diagnose`).

    Returns
    -------
    InfeasibleError
        With the message and ``diagnosis`` set (to be raised).
    """
    err = InfeasibleError(diag["message"])
    err.diagnosis = diag
    return err


def uncontrollable_modes(p: LtiPlant) -> list[complex]:
    """Eigenvalues lambda of A with rank [A - lambda I, B_u] < n (PBH test, numerical rank at 1e-10):
    poles of A - B_u K for every K.

    Parameters
    ----------
    p : LtiPlant
        The plant (the synthesis passes it in its first scaling's coordinates).

    Returns
    -------
    list of complex
    """
    bad = []
    ref = max(np.linalg.norm(np.hstack([p.A, p.B_u]), 2), 1e-300)
    for lam in np.linalg.eigvals(p.A):
        s = np.linalg.svd(np.hstack([p.A - lam * np.eye(p.n), p.B_u]), compute_uv=False)
        if s[-1] <= 1e-10 * ref:
            bad.append(complex(lam))
    return bad


def uncontrollable_hint(p: LtiPlant, goals: DesignGoals) -> str:
    """The uncontrollable modes outside the pole region, as a clause of a message.

    Parameters
    ----------
    p : LtiPlant
        The plant in scaled coordinates (:func:`uncontrollable_modes`).
    goals : DesignGoals
        Its region.

    Returns
    -------
    str
        "" when there is none.
    """
    bad = uncontrollable_modes(p)
    if not bad:
        return ""
    inside = []
    for lam in bad:
        out = [pc.label for pc in goals.region if pc.margin(complex(lam)) >= 0]
        if out:
            inside.append(f"{complex(lam):.4g} (outside {', '.join(out)})")
    return ("; uncontrollable open-loop poles that no feedback moves: " + ", ".join(inside)) if inside else ""


def fixed_mode_conflict(p: LtiPlant, goals: DesignGoals) -> dict | None:
    """Closed-form infeasibility: an uncontrollable mode unstable or outside the region.

    Parameters
    ----------
    p : LtiPlant
        The plant in scaled coordinates.
    goals : DesignGoals

    Returns
    -------
    dict or None
        The diagnosis (as :func:`.diagnosis.diagnose`), None without such a conflict.
    """
    modes = uncontrollable_modes(p)
    unstable = [lam for lam in modes if lam.real >= 0]
    if unstable:
        msg = (f"infeasible: uncontrollable open-loop poles {', '.join(f'{z:.4g}' for z in unstable)} are not "
               "stable; no state feedback stabilises the plant")
        return {"message": msg, "conflicts": [[]], "verdicts": {}, "advice": []}
    hint = uncontrollable_hint(p, goals)
    if hint:
        msg = (f"infeasible: the pole region cannot be met by any state feedback{hint}. Relax: widen the pole "
               "region to contain them")
        return {"message": msg, "conflicts": [["region"]], "verdicts": {}, "advice": ["widen the pole region"]}
    return None


def numerical_advice(goals: DesignGoals, scaling_advice: str) -> list[str]:
    """What to change in the spec after numerical trouble, from what the goals contain: the
    scaling, each bound, the prescribed r_max, a second norm, the pole region (bounded or not,
    its spread, each piece).

    Parameters
    ----------
    goals : DesignGoals
    scaling_advice : str
        How to rescale this kind of plant's spec (the first advice).

    Returns
    -------
    list of str
    """
    g = goals
    out = [scaling_advice]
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
