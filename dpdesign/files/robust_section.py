"""The ``robust`` section of a gain file: the loading set a design was certified over (its vertices,
so that ``rmax check`` can recompute the robust r_max from the gain file alone), the robust r_max
with its common Lyapunov matrix P and the float64 check at every vertex, the worst-case norms
with the point that attains each, and the frozen-parameter grid check
(:mod:`dpdesign.control.robust`).  Written from a :class:`~dpdesign.control.robust.RobustAnalysis`,
read back into a :class:`~dpdesign.modelling.loading.LoadingSet`."""

from __future__ import annotations

from dpdesign.control.robust import RobustAnalysis
from dpdesign.core.validate import Node, check_symmetric_pd
from dpdesign.files.serialise import mat
from dpdesign.modelling.loading import LoadingKind, LoadingRanges, LoadingSet, LoadingVertex


def robust_document(ra: RobustAnalysis) -> dict:
    """The ``robust`` mapping of a gain file (no I/O)."""
    ls, r, g = ra.loading, ra.rmax, ra.grid
    return {
        "loading": {"kind": ls.kind.value,
                    **({"ranges": {k: float(a) for k, a in ls.ranges.factors()}} if ls.ranges else {})},
        "vertices": [{"name": v.name, "M": mat(v.M), "D": mat(v.D)} for v in ls.vertices],
        "rmax": {
            "rad_s": r.rmax_rad_s, "deg_s": r.rmax_deg_s,
            "bracket_deg_s": [r.rmax_deg_s, r.upper_deg_s], "upper_end": r.upper_end,
            "rtol": r.rtol, "limiting_vertex": r.limiting_vertex, "solver": r.solver, "solves": r.solves,
            "certificate": {"P": mat(r.P),
                            "checks": [{"vertex": name, **c.as_dict()} for name, c in zip(r.vertices, r.checks)]},
        },
        "worst_case_norms": {label: {"hinf": w.hinf, "hinf_at": w.hinf_at, "h2": w.h2, "h2_at": w.h2_at,
                                     "nominal_hinf": w.nominal_hinf, "nominal_h2": w.nominal_h2}
                             for label, w in ra.worst.items()},
        "grid_check": {"points": g.points, "unstable": list(g.unstable), "not_proved": list(g.not_proved),
                       "max_real_part_at_rmax": g.max_real_part, "ok": g.ok},
    }


def loading_from_section(node: Node, M0=None, D0=None) -> LoadingSet:
    """The loading set stored in a gain file's ``robust`` section (validated, errors name the key);
    ``M0``, ``D0``: the gain file's nominal model (the centre of a ``ranges`` set)."""
    kind = node["loading"]["kind"].string([k.value for k in LoadingKind])
    verts = []
    for v in node["vertices"].list(1, 64):
        M = v["M"].matrix(3, 3)
        check_symmetric_pd(v["M"], M, "the inertia matrix M")
        D = v["D"].matrix(3, 3)
        verts.append(LoadingVertex(v["name"].string(), M, D))
    ranges = None
    if kind == LoadingKind.RANGES.value and node["loading"].has("ranges"):
        rn = node["loading"]["ranges"]
        ranges = LoadingRanges(**{k: rn[k].number(nonnegative=True, maximum=0.9) for k, _ in rn.items()
                                  if k in ("mass", "yaw_inertia", "damping")})
    return LoadingSet(LoadingKind(kind), tuple(verts), ranges, M0 if ranges else None, D0 if ranges else None)


__all__ = ["robust_document", "loading_from_section"]
