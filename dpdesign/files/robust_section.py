"""The ``robust`` section of a gain file: the loading set a design was certified over (its vertices,
so that ``rmax check`` can recompute the robust r_max from the gain file alone), the robust r_max
with its common Lyapunov matrix P and the float64 check at every vertex, the parameter-dependent
certificate (one P_i per vertex, :mod:`dpdesign.certify.pdl`) with its check, the robust bracket
(the larger certified value, the frozen-loading upper bound and their ratio), the worst-case norms
with the point that attains each, and the frozen-parameter grid check
(:mod:`dpdesign.control.robust`).  Written from a :class:`~dpdesign.control.robust.RobustAnalysis`,
read back into a :class:`~dpdesign.modelling.loading.LoadingSet` and a :class:`StoredPdl` (which
``rmax check`` re-verifies without solving)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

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
        **(_pdl_document(ra) if ra.frozen is not None else {}),
        "worst_case_norms": {label: {"hinf": w.hinf, "hinf_at": w.hinf_at, "h2": w.h2, "h2_at": w.h2_at,
                                     "nominal_hinf": w.nominal_hinf, "nominal_h2": w.nominal_h2,
                                     **_hull_document(w)}
                             for label, w in ra.worst.items()},
        "grid_check": {"points": g.points, "unstable": list(g.unstable), "not_proved": list(g.not_proved),
                       "max_real_part_at_rmax": g.max_real_part, "ok": g.ok},
    }


def _hull_document(w) -> dict:
    b = w.hinf_upper
    if b is None:
        return {}
    return {"hinf_upper": b.level if b.ok else None, "hinf_upper_outcome": b.outcome.value,
            "hinf_ratio": w.hinf_ratio,
            **({"hinf_upper_check": b.check.as_dict()} if b.check is not None else {"hinf_upper_status": b.status})}


def _pdl_document(ra: RobustAnalysis) -> dict:
    p, f, ic = ra.pdl, ra.frozen, ra.interior
    if f is None:                       # no frozen-loading bound: no bracket (the caller writes none)
        return {}
    return {
        **({} if p is None or ic is None else {"rmax_parameter_dependent": {
            "rad_s": p.rmax_rad_s, "deg_s": p.rmax_deg_s, "bracket_deg_s": [p.rmax_deg_s, p.upper_deg_s],
            "upper_end": p.upper_end, "rtol": p.rtol, "limiting_vertex": p.limiting_vertex, "solver": p.solver,
            "solves": p.solves,
            "certificate": {"P": [{"vertex": name, "P": mat(P)} for name, P in zip(p.vertices, p.certificate.P)],
                            "check": p.check.as_dict()},
            "interior_check": {"points": ic.points, "not_proved": list(ic.not_proved),
                               "max_lambda": ic.worst_lambda, "ok": ic.ok},
        }}),
        "rmax_bracket": {
            "certified_deg_s": ra.certified_deg_s, "certified_by": ra.certified_by.value,
            "upper_deg_s": f.upper_deg_s, "upper_at": f.limiting.name, "upper_end": f.limiting.upper_end,
            "upper_decided": f.decided, "ratio": ra.ratio,
            "frozen_loadings": [{"name": q.name, "rmax_deg_s": float(np.rad2deg(q.rmax_rad_s)),
                                 "upper_deg_s": float(np.rad2deg(q.upper_rad_s)), "upper_end": q.upper_end}
                                for q in f.points],
        },
    }


@dataclass(frozen=True)
class StoredPdl:
    """The parameter-dependent certificate a gain file states: its rate and one P_i per vertex (in
    the order of ``robust.vertices``), to be re-verified (:func:`~dpdesign.certify.pdl.check_pdl`),
    never trusted."""

    rmax_rad_s: float
    P: tuple[np.ndarray, ...]

    @property
    def rmax_deg_s(self) -> float:
        return float(np.rad2deg(self.rmax_rad_s))


def pdl_from_section(node: Node, vertices: list[str], n: int) -> StoredPdl | None:
    """The stored parameter-dependent certificate of a ``robust`` section (None when it has none);
    validated: one symmetric n x n matrix per vertex, named as the vertices in their order."""
    if not node.has("rmax_parameter_dependent"):
        return None
    sec = node["rmax_parameter_dependent"]
    rate = sec["rad_s"].number(positive=True, units="rad/s")
    items = sec["certificate"]["P"].list(len(vertices), len(vertices))
    Ps = []
    for item, name in zip(items, vertices):
        got = item["vertex"].string()
        if got != name:
            raise item["vertex"].fail(f"the vertex '{name}' (the order of robust.vertices)", got)
        P = item["P"].matrix(n, n)
        if not np.allclose(P, P.T, rtol=0, atol=1e-12 * max(1.0, float(np.max(np.abs(P))))):
            raise item["P"].fail("a symmetric matrix")
        Ps.append(0.5 * (P + P.T))
    return StoredPdl(rate, tuple(Ps))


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


__all__ = ["robust_document", "loading_from_section", "StoredPdl", "pdl_from_section"]
