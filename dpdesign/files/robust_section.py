"""The ``robust`` section of a gain file: the loading set a design was certified over (its vertices,
so that ``rmax check`` can recompute the robust r_max from the gain file alone), the robust r_max
with its common Lyapunov matrix P and the float64 check at every vertex, the parameter-dependent
certificate (one P_i per vertex, :mod:`dpdesign.certify.pdl`) with its check, the robust bracket
(the larger certified value, the frozen-loading upper bound and their ratio), the worst-case norms
with the point that attains each, and the frozen-parameter grid check
(:mod:`dpdesign.control.robust`).

One schema for the writer and the reader: :class:`RobustSection` (nested: :class:`LoadingSection`,
:class:`VertexSection`, :class:`RobustRmaxSection`, :class:`PdlSection`, :class:`RmaxBracketSection`,
:class:`WorstCaseSection`, :class:`GridCheckSection`) is made from a
:class:`~dpdesign.control.robust.RobustAnalysis` (:meth:`RobustSection.of_analysis`), written by its
``to_dict()`` and read back by its ``from_node()``; the reader's loading set
(:meth:`RobustSection.loading_set`) and stored parameter-dependent certificate
(:attr:`RobustSection.stored_pdl`, which ``rmax check`` re-verifies without solving) come from the
section read."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from dpdesign.certify.robust import GridCheck
from dpdesign.control.robust import RobustAnalysis, WorstCase
from dpdesign.core.validate import Node, check_symmetric_pd
from dpdesign.files.schema import optional_real, real, record, strings
from dpdesign.files.serialise import mat, plain
from dpdesign.modelling.loading import LoadingKind, LoadingRanges, LoadingSet, LoadingVertex

#: the factors of a ``ranges`` loading set, in the order they are written
RANGE_FACTORS = ("mass", "yaw_inertia", "damping")


@dataclass(frozen=True)
class LoadingSection:
    """``robust.loading``: the kind of the loading set and, for a ``ranges`` set, its non-zero
    relative factors (mass, yaw_inertia, damping)."""

    kind: str
    ranges: dict[str, float] | None = None

    @classmethod
    def of(cls, ls: LoadingSet) -> LoadingSection:
        """The section of a loading set."""
        return cls(ls.kind.value, {k: float(a) for k, a in ls.ranges.factors()} if ls.ranges else None)

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"kind": self.kind, **({"ranges": dict(self.ranges)} if self.ranges is not None else {})}

    @classmethod
    def from_node(cls, node: Node) -> LoadingSection:
        """The section read back (validated, errors name the key)."""
        kind = node["kind"].string([k.value for k in LoadingKind])
        ranges = None
        if node.has("ranges"):
            rn = node["ranges"]
            ranges = {k: rn[k].number(nonnegative=True, maximum=0.9) for k, _ in rn.items() if k in RANGE_FACTORS}
        return cls(kind, ranges)


@dataclass(frozen=True)
class VertexSection:
    """One item of ``robust.vertices``: a loading's name and its M (symmetric positive definite)
    and D."""

    name: str
    M: np.ndarray
    D: np.ndarray

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"name": self.name, "M": mat(self.M), "D": mat(self.D)}

    @classmethod
    def from_node(cls, node: Node) -> VertexSection:
        """The item read back (validated, errors name the key)."""
        M = node["M"].matrix(3, 3)
        check_symmetric_pd(node["M"], M, "the inertia matrix M")
        return cls(node["name"].string(), M, node["D"].matrix(3, 3))


@dataclass(frozen=True)
class VertexBracket:
    """What ``robust.rmax`` and ``robust.rmax_parameter_dependent`` state alike: the certified rate
    (rad/s, deg/s), its bracket in deg/s with the reason of the upper end, the bisection tolerance,
    the vertex whose inequality is tightest, the solver and its number of solves."""

    rad_s: float
    deg_s: float
    bracket_deg_s: tuple[float, float]
    upper_end: str
    rtol: float
    limiting_vertex: str
    solver: str
    solves: int

    @classmethod
    def of(cls, r: Any) -> VertexBracket:
        """The bracket of a robust r_max result (common P or parameter-dependent)."""
        return cls(r.rmax_rad_s, r.rmax_deg_s, (r.rmax_deg_s, r.upper_deg_s), r.upper_end.value, r.rtol,
                   r.limiting_vertex, r.solver, r.solves)

    def to_dict(self) -> dict:
        """The keys written to the gain file (before the certificate)."""
        return {"rad_s": self.rad_s, "deg_s": self.deg_s, "bracket_deg_s": list(self.bracket_deg_s),
                "upper_end": self.upper_end, "rtol": self.rtol, "limiting_vertex": self.limiting_vertex,
                "solver": self.solver, "solves": self.solves}

    @classmethod
    def from_node(cls, node: Node, positive: bool = False) -> VertexBracket:
        """The keys read back (validated, errors name the key); ``positive``: the rate must be > 0."""
        lo, hi = (real(x) for x in node["bracket_deg_s"].list(2, 2))
        rad_s = node["rad_s"].number(positive=True, units="rad/s") if positive else real(node["rad_s"])
        return cls(rad_s, real(node["deg_s"]), (lo, hi), node["upper_end"].string(), real(node["rtol"]),
                   node["limiting_vertex"].string(), node["solver"].string(), node["solves"].integer(minimum=0))


@dataclass(frozen=True)
class RobustRmaxSection:
    """``robust.rmax``: the robust r_max of one common Lyapunov matrix P over every vertex (quadratic
    stability, Corollary 5.1 at each vertex), its bracket, P and the float64 check at every vertex."""

    bracket: VertexBracket
    P: np.ndarray
    #: per vertex, ``{"vertex": name, **CertificateCheck.as_dict()}`` as written
    checks: tuple[dict[str, Any], ...]

    @classmethod
    def of(cls, ra: RobustAnalysis) -> RobustRmaxSection:
        r = ra.rmax
        return cls(VertexBracket.of(r), r.P,
                   tuple({"vertex": name, **c.as_dict()} for name, c in zip(r.vertices, r.checks)))

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {**self.bracket.to_dict(),
                "certificate": {"P": mat(self.P), "checks": [dict(c) for c in self.checks]}}

    @classmethod
    def from_node(cls, node: Node) -> RobustRmaxSection:
        """The section read back (validated, errors name the key)."""
        cert = node["certificate"]
        return cls(VertexBracket.from_node(node), cert["P"].matrix(),
                   tuple(record(c) for c in cert["checks"].list()))


@dataclass(frozen=True)
class InteriorCheckSection:
    """``robust.rmax_parameter_dependent.interior_check``: P(lambda) re-checked in float64 at
    loadings inside the set (:class:`~dpdesign.certify.pdl.InteriorCheck`, evidence)."""

    points: int
    not_proved: tuple[str, ...]
    max_lambda: float
    ok: bool

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"points": self.points, "not_proved": list(self.not_proved), "max_lambda": self.max_lambda,
                "ok": self.ok}

    @classmethod
    def from_node(cls, node: Node) -> InteriorCheckSection:
        """The section read back (validated, errors name the key)."""
        return cls(node["points"].integer(minimum=0), strings(node["not_proved"]), real(node["max_lambda"]),
                   node["ok"].boolean())


@dataclass(frozen=True)
class PdlSection:
    """``robust.rmax_parameter_dependent``: the parameter-dependent robust r_max (one P_i per vertex,
    P(lambda) affine over the hull, :mod:`dpdesign.certify.pdl`), its bracket, the P_i in the order
    of ``robust.vertices`` (symmetric, n x n), their check and the interior check."""

    bracket: VertexBracket
    P: tuple[tuple[str, np.ndarray], ...]
    #: :class:`~dpdesign.certify.pdl.PdlCheck` at the rate, as written
    check: dict[str, Any]
    interior_check: InteriorCheckSection

    @classmethod
    def of(cls, ra: RobustAnalysis) -> PdlSection | None:
        """The section of an analysis with a parameter-dependent certificate and its interior check
        (None without either)."""
        p, ic = ra.pdl, ra.interior
        if p is None or ic is None:
            return None
        return cls(VertexBracket.of(p), tuple(zip(p.vertices, p.certificate.P)), p.check.as_dict(),
                   InteriorCheckSection(ic.points, tuple(ic.not_proved), ic.worst_lambda, ic.ok))

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {**self.bracket.to_dict(),
                "certificate": {"P": [{"vertex": name, "P": mat(P)} for name, P in self.P],
                                "check": dict(self.check)},
                "interior_check": self.interior_check.to_dict()}

    @classmethod
    def from_node(cls, node: Node, vertices: list[str], n: int | None = None) -> PdlSection:
        """The section read back (validated, errors name the key): one symmetric n x n matrix per
        vertex, named as the ``vertices`` in their order (symmetrised as read)."""
        bracket = VertexBracket.from_node(node, positive=True)
        cert = node["certificate"]
        Ps = []
        for item, name in zip(cert["P"].list(len(vertices), len(vertices)), vertices):
            got = item["vertex"].string()
            if got != name:
                raise item["vertex"].fail(f"the vertex '{name}' (the order of robust.vertices)", got)
            P = item["P"].matrix(n, n)
            if P.shape[0] != P.shape[1]:
                raise item["P"].fail("a square matrix", f"shape {P.shape}")
            if not np.allclose(P, P.T, rtol=0, atol=1e-12 * max(1.0, float(np.max(np.abs(P))))):
                raise item["P"].fail("a symmetric matrix")
            Ps.append((name, 0.5 * (P + P.T)))
        return cls(bracket, tuple(Ps), record(cert["check"]),
                   InteriorCheckSection.from_node(node["interior_check"]))


@dataclass(frozen=True)
class FrozenLoadingSection:
    """One item of ``robust.rmax_bracket.frozen_loadings``: Corollary 5.1 at one frozen loading, its
    certified value and the upper end of its bracket."""

    name: str
    rmax_deg_s: float
    upper_deg_s: float
    upper_end: str

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"name": self.name, "rmax_deg_s": self.rmax_deg_s, "upper_deg_s": self.upper_deg_s,
                "upper_end": self.upper_end}

    @classmethod
    def from_node(cls, node: Node) -> FrozenLoadingSection:
        """The item read back (validated, errors name the key)."""
        return cls(node["name"].string(), real(node["rmax_deg_s"]), real(node["upper_deg_s"]),
                   node["upper_end"].string())


@dataclass(frozen=True)
class RmaxBracketSection:
    """``robust.rmax_bracket``: the robust r_max as reported (the larger certified value and which
    certificate gives it, :func:`~dpdesign.control.robust.robust_certified_by`), the frozen-loading
    upper bound with the loading that attains it and whether its end was decided, their ratio, and
    Corollary 5.1 at every frozen loading."""

    certified_deg_s: float
    certified_by: str
    upper_deg_s: float
    upper_at: str
    upper_end: str
    upper_decided: bool
    ratio: float | None
    frozen_loadings: tuple[FrozenLoadingSection, ...]

    @classmethod
    def of(cls, ra: RobustAnalysis) -> RmaxBracketSection | None:
        """The section of an analysis with a frozen-loading bound (None without one)."""
        f = ra.frozen
        if f is None:
            return None
        return cls(ra.certified_deg_s, ra.certified_by.value, f.upper_deg_s, f.limiting.name,
                   f.limiting.upper_end.value, f.decided, ra.ratio,
                   tuple(FrozenLoadingSection(q.name, float(np.rad2deg(q.rmax_rad_s)), float(np.rad2deg(q.upper_rad_s)),
                                              q.upper_end.value) for q in f.points))

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"certified_deg_s": self.certified_deg_s, "certified_by": self.certified_by,
                "upper_deg_s": self.upper_deg_s, "upper_at": self.upper_at, "upper_end": self.upper_end,
                "upper_decided": self.upper_decided, "ratio": self.ratio,
                "frozen_loadings": [q.to_dict() for q in self.frozen_loadings]}

    @classmethod
    def from_node(cls, node: Node) -> RmaxBracketSection:
        """The section read back (validated, errors name the key)."""
        return cls(real(node["certified_deg_s"]), node["certified_by"].string(), real(node["upper_deg_s"]),
                   node["upper_at"].string(), node["upper_end"].string(), node["upper_decided"].boolean(),
                   optional_real(node, "ratio"),
                   tuple(FrozenLoadingSection.from_node(q) for q in node["frozen_loadings"].list()))


@dataclass(frozen=True)
class HullCertificateSection:
    """``hinf_upper_certificate``: the certificate of a hull H-inf bound, one P_i per vertex (in the
    order of ``robust.vertices``) of the bounded-real inequalities of
    :func:`~dpdesign.certify.pdl_brl.check_hull_bound` for the channel scaled exactly by the powers of
    two ``io_scale`` = (beta, kappa) (B / beta, C / kappa, D / (beta kappa), level / (beta kappa)), so
    that ``rmax check`` re-verifies the bound in float64 without solving."""

    io_scale: tuple[float, float]
    P: tuple[tuple[str, np.ndarray], ...]

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"io_scale": list(self.io_scale), "P": [{"vertex": name, "P": mat(P)} for name, P in self.P]}

    @classmethod
    def from_node(cls, node: Node, vertices: list[str] | None = None) -> HullCertificateSection:
        """The section read back (validated, errors name the key): square symmetric P_i named as the
        ``vertices`` in their order (when given)."""
        beta, kappa = (x.number(positive=True) for x in node["io_scale"].list(2, 2))
        items = node["P"].list(len(vertices), len(vertices)) if vertices is not None else node["P"].list(1)
        Ps = []
        for k, item in enumerate(items):
            got = item["vertex"].string()
            if vertices is not None and got != vertices[k]:
                raise item["vertex"].fail(f"the vertex '{vertices[k]}' (the order of robust.vertices)", got)
            P = item["P"].matrix()
            if P.shape[0] != P.shape[1] or not np.allclose(P, P.T, rtol=0,
                                                           atol=1e-12 * max(1.0, float(np.max(np.abs(P))))):
                raise item["P"].fail("a square symmetric matrix", f"shape {P.shape}")
            Ps.append((got, 0.5 * (P + P.T)))
        return cls((beta, kappa), tuple(Ps))


@dataclass(frozen=True)
class HullBoundSection:
    """The certified H-inf upper bound of one channel over the hull of the loading set
    (:class:`~dpdesign.certify.pdl_brl.HinfHullBound`): the level (None when not certified), the
    outcome, the ratio to the grid maximum, and the bound's check (or, without one, the solver
    status), with its certificate (the P_i, :class:`HullCertificateSection`) when certified."""

    hinf_upper: float | None
    hinf_upper_outcome: str
    hinf_ratio: float | None
    hinf_upper_check: dict[str, Any] | None = None
    hinf_upper_status: str | None = None
    certificate: HullCertificateSection | None = None

    def to_dict(self) -> dict:
        """The keys written into the channel's ``worst_case_norms`` mapping."""
        return {"hinf_upper": self.hinf_upper, "hinf_upper_outcome": self.hinf_upper_outcome,
                "hinf_ratio": self.hinf_ratio,
                **({"hinf_upper_check": dict(self.hinf_upper_check)} if self.hinf_upper_check is not None
                   else {"hinf_upper_status": self.hinf_upper_status}),
                **({} if self.certificate is None else {"hinf_upper_certificate": self.certificate.to_dict()})}

    @classmethod
    def from_node(cls, node: Node, vertices: list[str] | None = None) -> HullBoundSection:
        """The keys read back (validated, errors name the key)."""
        if node.has("hinf_upper_check"):
            check, status = record(node["hinf_upper_check"]), None
        else:
            check, status = None, node["hinf_upper_status"].value
        cert = (HullCertificateSection.from_node(node["hinf_upper_certificate"], vertices)
                if node.has("hinf_upper_certificate") else None)
        return cls(optional_real(node, "hinf_upper"), node["hinf_upper_outcome"].string(),
                   optional_real(node, "hinf_ratio"), check, None if status is None else str(status), cert)


@dataclass(frozen=True)
class WorstCaseSection:
    """``robust.worst_case_norms.<channel>``: the largest H-inf and H2 norm of the channel over the
    vertices and grid points with the point attaining each, the nominal norms, and the certified
    H-inf bound over the hull when one was sought (:class:`~dpdesign.control.robust.WorstCase`)."""

    hinf: float
    hinf_at: str
    h2: float
    h2_at: str
    nominal_hinf: float
    nominal_h2: float
    hull: HullBoundSection | None = None

    @classmethod
    def of(cls, w: WorstCase, vertices: list[str] | None = None) -> WorstCaseSection:
        """The section of one channel's worst case (``vertices``: the names of the loading set's
        vertices, for the hull bound's certificate; without them none is stored)."""
        b = w.hinf_upper
        cert = (HullCertificateSection(b.io_scale, tuple(zip(vertices, b.P)))
                if b is not None and b.ok and b.P and vertices is not None else None)
        hull = None if b is None else HullBoundSection(
            b.level if b.ok else None, b.outcome.value, w.hinf_ratio,
            b.check.as_dict() if b.check is not None else None, None if b.check is not None else b.status, cert)
        return cls(w.hinf, w.hinf_at, w.h2, w.h2_at, w.nominal_hinf, w.nominal_h2, hull)

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"hinf": self.hinf, "hinf_at": self.hinf_at, "h2": self.h2, "h2_at": self.h2_at,
                "nominal_hinf": self.nominal_hinf, "nominal_h2": self.nominal_h2,
                **({} if self.hull is None else self.hull.to_dict())}

    @classmethod
    def from_node(cls, node: Node, vertices: list[str] | None = None) -> WorstCaseSection:
        """The section read back (validated, errors name the key)."""
        hull = HullBoundSection.from_node(node, vertices) \
            if isinstance(node.value, dict) and "hinf_upper_outcome" in node.value else None
        return cls(real(node["hinf"]), node["hinf_at"].string(), real(node["h2"]), node["h2_at"].string(),
                   real(node["nominal_hinf"]), real(node["nominal_h2"]), hull)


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
class StoredPdl:
    """The parameter-dependent certificate a gain file states: its rate and one P_i per vertex (in
    the order of ``robust.vertices``), to be re-verified (:func:`~dpdesign.certify.pdl.check_pdl`),
    never trusted."""

    rmax_rad_s: float
    P: tuple[np.ndarray, ...]

    @property
    def rmax_deg_s(self) -> float:
        return float(np.rad2deg(self.rmax_rad_s))


@dataclass(frozen=True)
class RobustSection:
    """The gain file's ``robust`` mapping (module docstring): the loading set (``loading``,
    ``vertices``), the common-P robust r_max (``rmax``), the parameter-dependent one
    (``rmax_parameter_dependent``) and the robust bracket (``rmax_bracket``), both present only with
    a frozen-loading bound (the first also only with its interior check), the worst-case norms per
    channel and the frozen-parameter grid check.  One schema for the writer (:meth:`of_analysis`,
    :meth:`to_dict`) and the reader (:meth:`from_node`)."""

    loading: LoadingSection
    vertices: tuple[VertexSection, ...]
    rmax: RobustRmaxSection
    rmax_parameter_dependent: PdlSection | None
    rmax_bracket: RmaxBracketSection | None
    worst_case_norms: dict[str, WorstCaseSection]
    grid: GridCheckSection | None

    @classmethod
    def of_analysis(cls, ra: RobustAnalysis) -> RobustSection:
        """The section of a computed robust analysis."""
        ls = ra.loading
        names = [v.name for v in ls.vertices]
        frozen = ra.frozen is not None       # no frozen-loading bound: no bracket, no P(lambda) written
        return cls(LoadingSection.of(ls), tuple(VertexSection(v.name, v.M, v.D) for v in ls.vertices),
                   RobustRmaxSection.of(ra), PdlSection.of(ra) if frozen else None,
                   RmaxBracketSection.of(ra), {label: WorstCaseSection.of(w, names) for label, w in ra.worst.items()},
                   GridCheckSection.of(ra.grid))

    def to_dict(self) -> dict:
        """The mapping written to the gain file (plain Python)."""
        return plain({
            "loading": self.loading.to_dict(),
            "vertices": [v.to_dict() for v in self.vertices],
            "rmax": self.rmax.to_dict(),
            **({} if self.rmax_parameter_dependent is None
               else {"rmax_parameter_dependent": self.rmax_parameter_dependent.to_dict()}),
            **({} if self.rmax_bracket is None else {"rmax_bracket": self.rmax_bracket.to_dict()}),
            "worst_case_norms": {label: w.to_dict() for label, w in self.worst_case_norms.items()},
            **({} if self.grid is None else {"grid_check": self.grid.to_dict()}),
        })

    @classmethod
    def from_node(cls, node: Node, n_states: int | None = None) -> RobustSection:
        """The section read back (validated, errors name the key); ``n_states``: the order of the
        closed loop, the size of every P_i of the parameter-dependent certificate (any when None)."""
        loading = LoadingSection.from_node(node["loading"])
        vertices = tuple(VertexSection.from_node(v) for v in node["vertices"].list(1, 64))
        pdl = (PdlSection.from_node(node["rmax_parameter_dependent"], [v.name for v in vertices], n_states)
               if node.has("rmax_parameter_dependent") else None)
        grid = GridCheckSection.from_node(node["grid_check"]) if node.has("grid_check") and node["grid_check"].value \
            else None
        return cls(loading, vertices, RobustRmaxSection.from_node(node["rmax"]),
                   pdl, RmaxBracketSection.from_node(node["rmax_bracket"]) if node.has("rmax_bracket") else None,
                   {label: WorstCaseSection.from_node(w, [v.name for v in vertices])
                    for label, w in node["worst_case_norms"].items()}, grid)

    def loading_set(self, M0: np.ndarray | None = None, D0: np.ndarray | None = None) -> LoadingSet:
        """The loading set of the section; ``M0``, ``D0``: the gain file's nominal model (the centre of
        a ``ranges`` set)."""
        ranges = None
        if self.loading.kind == LoadingKind.RANGES.value and self.loading.ranges is not None:
            ranges = LoadingRanges(**self.loading.ranges)
        verts = tuple(LoadingVertex(v.name, v.M, v.D) for v in self.vertices)
        return LoadingSet(LoadingKind(self.loading.kind), verts, ranges, M0 if ranges else None,
                          D0 if ranges else None)

    @property
    def stored_pdl(self) -> StoredPdl | None:
        """The parameter-dependent certificate the section states, None without one."""
        p = self.rmax_parameter_dependent
        return None if p is None else StoredPdl(p.bracket.rad_s, tuple(P for _, P in p.P))

    @property
    def grid_ok(self) -> bool | None:
        """The grid check's verdict, None when the file states none."""
        return None if self.grid is None else self.grid.ok

    @property
    def hinf_upper(self) -> dict[str, float]:
        """The certified H-inf upper bound over the hull of each channel that has one."""
        return {label: w.hull.hinf_upper for label, w in self.worst_case_norms.items()
                if w.hull is not None and w.hull.hinf_upper is not None}

    @property
    def frozen_upper(self) -> RmaxBracketSection | None:
        """The robust bracket when its frozen-loading upper end was decided (``upper_deg_s`` at the
        loading ``upper_at``), else None."""
        b = self.rmax_bracket
        return b if b is not None and b.upper_decided else None


__all__ = ["RANGE_FACTORS", "LoadingSection", "VertexSection", "VertexBracket", "RobustRmaxSection",
           "InteriorCheckSection", "PdlSection", "FrozenLoadingSection", "RmaxBracketSection", "HullBoundSection",
           "WorstCaseSection", "GridCheckSection", "StoredPdl", "RobustSection"]
