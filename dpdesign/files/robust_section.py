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

from dpdesign.certify.robust import GridCheck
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
        "grid_check": GridCheckSection.of(g).to_dict(),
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
class GridCheckSection:
    """The ``robust.grid_check`` mapping (:class:`~dpdesign.certify.robust.GridCheck` at the robust
    r_max): one schema for the writer (:meth:`of`, :meth:`to_dict`) and the reader (:meth:`from_node`);
    ``ok`` is the verdict the file states."""

    points: int
    unstable: tuple[str, ...]
    not_proved: tuple[str, ...]
    max_real_part_at_rmax: float
    ok: bool

    @classmethod
    def of(cls, g: GridCheck) -> GridCheckSection:
        """The section of a computed grid check."""
        return cls(g.points, tuple(g.unstable), tuple(g.not_proved), g.max_real_part, g.ok)

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"points": self.points, "unstable": list(self.unstable), "not_proved": list(self.not_proved),
                "max_real_part_at_rmax": self.max_real_part_at_rmax, "ok": self.ok}

    @classmethod
    def from_node(cls, node: Node) -> GridCheckSection:
        """The section read back (validated, errors name the key)."""
        return cls(node["points"].integer(minimum=0), tuple(x.string() for x in node["unstable"].list()),
                   tuple(x.string() for x in node["not_proved"].list()),
                   node["max_real_part_at_rmax"].number(allow_nan=True), node["ok"].boolean())


@dataclass(frozen=True)
class FrozenUpper:
    """The frozen-loading upper bound of the robust r_max as ``robust.rmax_bracket`` states it
    (present only when its bracket end was decided): its value and the loading that attains it."""

    upper_deg_s: float
    upper_at: str


@dataclass(frozen=True)
class RobustSection:
    """What the report reads of a gain file's ``robust`` section besides the loading set and the
    parameter-dependent certificate (:attr:`GainFile.loading`, :attr:`GainFile.pdl`, re-verified
    there): the grid check the file states, the certified H-inf upper bound over the hull of each
    channel that has one (``worst_case_norms.<label>.hinf_upper``), and the decided frozen-loading
    upper bound of the robust r_max (``rmax_bracket``)."""

    grid: GridCheckSection | None
    hinf_upper: dict[str, float]
    frozen_upper: FrozenUpper | None

    @property
    def grid_ok(self) -> bool | None:
        """The grid check's verdict, None when the file states none."""
        return None if self.grid is None else self.grid.ok


def robust_from_section(node: Node) -> RobustSection:
    """The :class:`RobustSection` of a gain file's ``robust`` mapping."""
    grid = GridCheckSection.from_node(node["grid_check"]) if node.has("grid_check") and node["grid_check"].value \
        else None
    upper: dict[str, float] = {}
    if node.has("worst_case_norms") and isinstance(node["worst_case_norms"].value, dict):
        for label, w in node["worst_case_norms"].items():
            value = w.value.get("hinf_upper") if isinstance(w.value, dict) else None
            if isinstance(value, (int, float)):
                upper[label] = float(value)
    frozen = None
    if node.has("rmax_bracket") and isinstance(node["rmax_bracket"].value, dict):
        b = node["rmax_bracket"].value
        if b.get("upper_decided"):
            frozen = FrozenUpper(float(b["upper_deg_s"]), str(b.get("upper_at", "")))
    return RobustSection(grid, upper, frozen)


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


__all__ = ["robust_document", "loading_from_section", "StoredPdl", "pdl_from_section", "GridCheckSection",
           "FrozenUpper", "RobustSection", "robust_from_section"]
