"""A control law over a vessel's loading set (:mod:`dpdesign.modelling.loading`): the closed
loop (5.21) / (5.50) at every vertex with the gains held, the robust r_max as a bracket (below:
the certified value, one P for all vertices, :mod:`dpdesign.certify.robust`, and one P_i per
vertex, :mod:`dpdesign.certify.pdl`; above: the frozen-loading bound, the smallest Corollary 5.1
r_max of one loading over the vertices and an interior grid, each resolved by its own bisection),
the worst-case induced norms over the vertices with the vertex that attains each, and the
frozen-parameter check on a grid inside the set.

The worst case over the vertices is a lower bound of the worst case over the set (the norm is
not convex in the parameters); the grid adds interior points to it, and the report says so.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from dpdesign.certify.bracket import BracketEnd
from dpdesign.certify.norms import h2, hinf_hamiltonian
from dpdesign.certify.pdl import InteriorCheck, PdlCheck, PdlRmaxResult, check_pdl, interior_check, pdl_rmax
from dpdesign.certify.pdl_brl import BoundOutcome, HinfHullBound, hull_hinf_bound, recheck_hull_bound
from dpdesign.certify.rmax import RmaxSolver
from dpdesign.certify.robust import GridCheck, RobustRmaxResult, frozen_grid_check, robust_on_grid, robust_rmax
from dpdesign.control.closedloop import AccelerationFilter, ClosedLoop, closed_loop
from dpdesign.core.errors import NotCertifiedError
from dpdesign.modelling.loading import LoadingKind, LoadingSet, LoadingVertex, box_weights, interior_points

#: random interior loadings at which the parameter-dependent certificate is re-checked (evidence)
INTERIOR_POINTS = 20


@dataclass(frozen=True)
class WorstCase:
    """The largest H-inf and H2 norm of one channel over the vertices and grid points (lower bounds
    of the worst case over the set), and the certified H-inf upper bound over the hull
    (:mod:`dpdesign.certify.pdl_brl`; None when it was not certified)."""

    hinf: float
    hinf_at: str
    h2: float
    h2_at: str
    nominal_hinf: float
    nominal_h2: float
    hinf_upper: HinfHullBound | None = None

    @property
    def hinf_ratio(self) -> float | None:
        """certified upper bound / grid maximum (>= 1)."""
        return self.hinf_upper.level / self.hinf if self.hinf_upper is not None and self.hinf_upper.ok else None


@dataclass(frozen=True)
class FrozenPoint:
    """Corollary 5.1 at one frozen loading: its certified value and the upper end of its bracket."""

    name: str
    rmax_rad_s: float
    upper_rad_s: float
    upper_end: BracketEnd


@dataclass(frozen=True)
class FrozenLoadingBound:
    """The upper end of the robust bracket: no certificate of Corollary 5.1's form for the whole set
    (common or parameter-dependent: either restricts to one at each loading) exceeds the smallest
    upper end over the points, when that end is decided (:attr:`BracketEnd.undecided`)."""

    points: tuple[FrozenPoint, ...]

    @property
    def limiting(self) -> FrozenPoint:
        return min(self.points, key=lambda p: p.upper_rad_s)

    @property
    def upper_rad_s(self) -> float:
        return self.limiting.upper_rad_s

    @property
    def upper_deg_s(self) -> float:
        return float(np.rad2deg(self.upper_rad_s))

    @property
    def decided(self) -> bool:
        return not self.limiting.upper_end.undecided


def frozen_loading_bound(loops: list[ClosedLoop], names: list[str], rtol: float) -> FrozenLoadingBound:
    """:class:`FrozenLoadingBound` of the closed loops ``loops`` (one per loading), each by
    :class:`~dpdesign.certify.rmax.RmaxSolver` (an independent bisection per loading)."""
    pts = []
    for cl, name in zip(loops, names):
        r = RmaxSolver(rtol=rtol).solve(cl.A, cl.S_T, cl.mirror)
        pts.append(FrozenPoint(name, r.rmax_rad_s, r.upper_rad_s, r.upper_end))
    return FrozenLoadingBound(tuple(pts))


class CertifiedBy(str, enum.Enum):
    """Which certificate gives the robust r_max (the larger of the two)."""

    PARAMETER_DEPENDENT = "parameter-dependent"
    COMMON_P = "common-P"


def robust_certified_by(common_p: float, parameter_dependent: float | None, verified: bool) -> CertifiedBy:
    """Which certificate gives the robust r_max a design reports: the parameter-dependent one when it
    is there, verified, and larger than the common-P value, else the common P.  The one place that
    choice is made (the gain file's ``rmax_bracket``, the report's loading section, ``rmax check``).

    Parameters
    ----------
    common_p : float
        The common-P (quadratic stability) robust r_max.
    parameter_dependent : float or None
        The parameter-dependent r_max, in the same unit (None when there is none).
    verified : bool
        Whether the parameter-dependent certificate passed its check.

    Returns
    -------
    CertifiedBy
        The certificate of the reported value.
    """
    if parameter_dependent is not None and verified and parameter_dependent > common_p:
        return CertifiedBy.PARAMETER_DEPENDENT
    return CertifiedBy.COMMON_P


@dataclass(frozen=True)
class RobustAnalysis:
    loading: LoadingSet
    rmax: RobustRmaxResult               # one P for every vertex (quadratic stability)
    worst: dict[str, WorstCase]          # channel label "w_surge->x" -> worst case
    grid: GridCheck
    pdl: PdlRmaxResult | None = None     # one P_i per vertex, P(lambda) affine over the hull
    frozen: FrozenLoadingBound | None = None
    interior: InteriorCheck | None = None

    @property
    def certified_by(self) -> CertifiedBy:
        return robust_certified_by(self.rmax.rmax_rad_s, None if self.pdl is None else self.pdl.rmax_rad_s,
                                   self.pdl is not None and self.pdl.ok)

    @property
    def certified_rad_s(self) -> float:
        """The robust r_max: the larger of the two certified values."""
        return (self.pdl.rmax_rad_s if self.certified_by is CertifiedBy.PARAMETER_DEPENDENT
                else self.rmax.rmax_rad_s)

    @property
    def certified_deg_s(self) -> float:
        return float(np.rad2deg(self.certified_rad_s))

    @property
    def ratio(self) -> float | None:
        """certified / frozen-loading upper bound (None without the bound)."""
        return None if self.frozen is None else self.certified_rad_s / self.frozen.upper_rad_s


def hull_weighted_points(loading: LoadingSet, count: int = INTERIOR_POINTS) -> list[tuple[LoadingVertex, np.ndarray]]:
    """The grid points of a ``ranges`` set with their box weights, and ``count`` random interior
    loadings (:func:`~dpdesign.modelling.loading.interior_points`), for the interior check."""
    pts = interior_points(loading, count)
    if loading.kind is LoadingKind.RANGES:
        for v in loading.grid():
            f_m, f_i = v.M[0, 0] / loading.M0[0, 0], v.M[2, 2] / loading.M0[2, 2]
            k = np.flatnonzero(loading.D0)[0]
            f_d = v.D.flat[k] / loading.D0.flat[k]
            pts.append((v, box_weights(loading, f_m, f_i, f_d)))
    return pts


def loop_at(v: LoadingVertex, Ki, Kp, Kd, Ka, filt: AccelerationFilter, G) -> ClosedLoop:
    """The closed loop of the fixed gains with the model (M, D) of ``v``."""
    return closed_loop(v.M, v.D, Ki, Kp, Kd, Ka, filt, G)


def robust_bracket(loading: LoadingSet, loops: list[ClosedLoop], grid: list[LoadingVertex],
                   grid_loops: list[ClosedLoop], S_T, mirror, rtol: float, rr: RobustRmaxResult,
                   law_loop, parameter_dependent: bool = True
                   ) -> tuple[PdlRmaxResult | None, FrozenLoadingBound, InteriorCheck | None]:
    """The parameter-dependent certificate (started from the common P ``rr``, its first rate just
    below the frozen-loading bound; None when none could be verified in float64, or not sought:
    ``parameter_dependent`` False, the spec's ``analysis.robust_lyapunov: common``), that bound over the
    vertices and ``grid`` (vertices first, the grid's own copies of them skipped), and the interior
    check of the certificate."""
    verts = list(loading.vertices)
    seen = {(v.M.tobytes(), v.D.tobytes()) for v in verts}
    extra = [(v, c) for v, c in zip(grid, grid_loops) if (v.M.tobytes(), v.D.tobytes()) not in seen]
    frozen = frozen_loading_bound(loops + [c for _, c in extra], [v.name for v in verts] + [v.name for v, _ in extra],
                                  rtol)
    if not parameter_dependent:
        return None, frozen, None      # the common P is the certificate (the bracket says so)
    try:
        pdl = pdl_rmax([c.A for c in loops], [v.name for v in verts], S_T, rtol, mirror,
                       start=(rr.rmax_rad_s, rr.P), upper=frozen.upper_rad_s if frozen.decided else None)
    except NotCertifiedError:
        return None, frozen, None      # the common P stands alone (the bracket says so: certified by it)
    pts = hull_weighted_points(loading)
    ic = interior_check([law_loop(v).A for v, _ in pts], [w for _, w in pts], [v.name for v, _ in pts], S_T,
                        pdl.certificate, pdl.rmax_rad_s)
    return pdl, frozen, ic


def hull_bound(loading: LoadingSet, vertex_channels, scale: float, mirror, channel_at) -> HinfHullBound:
    """The certified H-inf bound of one channel over the hull (:func:`hull_hinf_bound`), after checking
    that the channel's (A, B, C, D) at interior loadings is the weighted sum of the vertex ones (the
    premise of the bound; a channel that fails it gets no bound)."""
    for v, w in interior_points(loading, 5, seed=1):
        ch = channel_at(v)
        for key in ("A", "B", "C", "D"):
            X = getattr(ch, key)
            Y = sum(wi * getattr(c, key) for wi, c in zip(w, vertex_channels))
            if not np.allclose(X, Y, rtol=1e-10, atol=1e-10 * max(1.0, float(np.max(np.abs(X))))):
                return HinfHullBound(BoundOutcome.NOT_CERTIFIED, float("nan"), None,
                                     f"the channel's {key} is not affine over the hull", 0, 0.0)
    return hull_hinf_bound([c.A for c in vertex_channels], [c.B for c in vertex_channels],
                           [c.C for c in vertex_channels], [c.D for c in vertex_channels], scale, mirror)


def robust_analysis(loading: LoadingSet, nominal: ClosedLoop, Ki, Kp, Kd, Ka, filt: AccelerationFilter, G,
                    channels, rtol: float, parameter_dependent: bool = True) -> RobustAnalysis:
    """Robust r_max bracket, worst-case norms of ``channels`` ((input, output) pairs) and the grid check;
    ``parameter_dependent`` False: the r_max certificate is the common P alone (no P(lambda) sought; the
    hull H-inf bounds keep their P_i)."""
    verts = list(loading.vertices)
    loops = [loop_at(v, Ki, Kp, Kd, Ka, filt, G) for v in verts]
    rr = robust_rmax([c.A for c in loops], [v.name for v in verts], nominal.S_T, rtol, nominal.mirror)
    grid = loading.grid()
    grid_loops = [loop_at(v, Ki, Kp, Kd, Ka, filt, G) for v in grid]
    gc = frozen_grid_check([c.A for c in grid_loops], [v.name for v in grid], nominal.S_T, rr.P, rr.rmax_rad_s)
    pdl, frozen, ic = robust_bracket(loading, loops, grid, grid_loops, nominal.S_T, nominal.mirror, rtol, rr,
                                     lambda v: loop_at(v, Ki, Kp, Kd, Ka, filt, G), parameter_dependent)
    worst = {}
    points = list(zip([v.name for v in verts], loops)) + [(v.name, c) for v, c in zip(grid, grid_loops)]
    for inp, out in channels:
        hs, h2s = [], []
        for name, cl in points:
            ch = cl.channel(inp, out)
            hs.append((hinf_hamiltonian(ch.A, ch.B, ch.C, ch.D).value, name))
            h2s.append((h2(ch.A, ch.B, ch.C) if not np.any(ch.D) else float("inf"), name))
        ch0 = nominal.channel(inp, out)
        hi, h2i = max(hs), max(h2s)
        worst[f"{inp}->{out}"] = WorstCase(hi[0], hi[1], h2i[0], h2i[1],
                                           hinf_hamiltonian(ch0.A, ch0.B, ch0.C, ch0.D).value,
                                           h2(ch0.A, ch0.B, ch0.C) if not np.any(ch0.D) else float("inf"),
                                           hull_bound(loading, [c.channel(inp, out) for c in loops], hi[0],
                                                      nominal.mirror,
                                                      lambda v, i=inp, o=out:
                                                      loop_at(v, Ki, Kp, Kd, Ka, filt, G).channel(i, o)))
    return RobustAnalysis(loading, rr, worst, gc, pdl, frozen, ic)


def robust_rmax_of(law, loading: LoadingSet, rtol: float, on_grid: bool = False) -> RobustRmaxResult:
    """The robust r_max of a control law (its Ki, Kp, Kd, Ka, filter, G) over ``loading``; ``on_grid``:
    put on the decimal grid of :mod:`dpdesign.certify.grid` (:func:`~dpdesign.certify.robust.robust_on_grid`,
    the digits a report writes)."""
    loops = [loop_at(v, law.Ki, law.Kp, law.Kd, law.Ka, law.filter, law.G) for v in loading.vertices]
    nominal = law.closed_loop()
    As = [c.A for c in loops]
    res = robust_rmax(As, [v.name for v in loading.vertices], nominal.S_T, rtol, nominal.mirror)
    return robust_on_grid(res, As, nominal.S_T, nominal.mirror) if on_grid else res


def check_pdl_of(law, loading: LoadingSet, rate_rad_s: float, Ps) -> PdlCheck:
    """Re-verify a stated parameter-dependent certificate (one P_i per vertex of ``loading``, e.g. a
    gain file's) for the gains of ``law`` at ``rate_rad_s``, in float64, without solving."""
    loops = [loop_at(v, law.Ki, law.Kp, law.Kd, law.Ka, law.filter, law.G) for v in loading.vertices]
    return check_pdl([c.A for c in loops], loops[0].S_T, list(Ps), rate_rad_s)


def check_hull_of(law, loading: LoadingSet, channel: tuple[str, str], level: float, Ps,
                  io_scale: tuple[float, float]) -> PdlCheck:
    """Re-verify a stated hull H-inf bound (``level`` on the ``channel`` (input, output) over
    ``loading``, with one P_i per vertex and the scaling it was certified with, e.g. a gain file's) for
    the gains of ``law``, in float64, without solving (:func:`~dpdesign.certify.pdl_brl.recheck_hull_bound`)."""
    inp, out = channel
    chs = [loop_at(v, law.Ki, law.Kp, law.Kd, law.Ka, law.filter, law.G).channel(inp, out) for v in loading.vertices]
    return recheck_hull_bound([c.A for c in chs], [c.B for c in chs], [c.C for c in chs], [c.D for c in chs],
                              list(Ps), level, io_scale)


__all__ = ["check_hull_of", "check_pdl_of", "hull_bound", "RobustAnalysis", "WorstCase", "robust_analysis",
           "robust_rmax_of", "loop_at", "FrozenPoint", "FrozenLoadingBound", "frozen_loading_bound", "CertifiedBy",
           "robust_certified_by", "robust_bracket", "hull_weighted_points"]
