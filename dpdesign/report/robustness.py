"""The report's loading-conditions section: per design with a loading set (the gain file's
``robust`` section), the nominal and the robust r_max (one P at every vertex, recomputed here from
the vertices and the gains), the robust bracket (the parameter-dependent certificate of the gain
file re-verified here at its vertices, the frozen-loading upper bound as the gain file states it,
their ratio), the worst-case H-inf w1 -> x with the point that attains it, and the
frozen r_max and H-inf w1 -> x along a path from the lightest to the heaviest loading
(:func:`dpdesign.modelling.loading.loading_path`).  Compute only; the figure is
:func:`dpdesign.report.figures.loading_png`."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from dpdesign.certify.grid import grid_exponent, grid_value, significant
from dpdesign.certify.norms import hinf_hamiltonian
from dpdesign.certify.rmax import DEFAULT_RTOL, RmaxSolver
from dpdesign.control.robust import (
    CertifiedBy,
    check_hull_of,
    check_pdl_of,
    loop_at,
    robust_certified_by,
    robust_rmax_of,
)
from dpdesign.files.gainfile import GainFile
from dpdesign.modelling.loading import LoadingKind, loading_path

#: bracket tolerance of the frozen r_max along the path (a plot, not a certificate table)
PATH_RTOL = 1e-2


@dataclass
class RobustRow:
    design: str
    vessel: str
    vertices: int
    kind: str
    nominal_rmax_deg_s: float
    robust_rmax_deg_s: float
    limiting_vertex: str
    limit_deg_s: float
    worst_hinf_x: float
    worst_hinf_x_at: str
    nominal_hinf_x: float
    grid_ok: bool | None
    pdl_rmax_deg_s: float | None = None      # the gain file's parameter-dependent value, re-verified here
    pdl_verified: bool | None = None
    upper_deg_s: float | None = None         # the frozen-loading upper bound the gain file states
    upper_at: str = ""
    hinf_x_upper: float | None = None        # the certified H-inf w1 -> x bound over the hull (gain file)
    #: its stored certificate (one P_i per vertex) re-verified here; None: the file stores none
    hinf_x_verified: bool | None = None

    @property
    def certified_deg_s(self) -> float:
        """The robust r_max: the larger of the one-P value and a re-verified parameter-dependent one
        (:func:`~dpdesign.control.robust.robust_certified_by`)."""
        by = robust_certified_by(self.robust_rmax_deg_s, self.pdl_rmax_deg_s, bool(self.pdl_verified))
        return self.pdl_rmax_deg_s if by is CertifiedBy.PARAMETER_DEPENDENT else self.robust_rmax_deg_s

    @property
    def ratio(self) -> float | None:
        return None if not self.upper_deg_s else self.certified_deg_s / self.upper_deg_s

    def csv_record(self) -> dict:
        """The row for ``loading.csv``: the Hamiltonian norms (relative tolerance 1e-9) to 8 significant
        digits; the SDP-derived numbers are already on their certified digits (:func:`certified_digits`)."""
        rec = dict(self.__dict__)
        for k in ("worst_hinf_x", "nominal_hinf_x"):
            rec[k] = float(f"{rec[k]:.8g}")
        return rec


#: below this certified / upper ratio the report says which part of the gap is the method's and which the
#: vessel's (the target of the parameter-dependent certificate for the thesis designs is 0.9)
GAP_RATIO = 0.9


def certified_digits(pdl_rmax_deg_s: float | None, upper_deg_s: float | None,
                     hinf_x_upper: float | None) -> tuple[float | None, float | None, float | None]:
    """The gain file's SDP-derived bracket numbers to the digits their certificates support, so that the
    report does not depend on the BLAS kernel that solved the SDPs (their optima agree to ~1e-6 between
    kernels): the parameter-dependent r_max (a certified lower end) rounded down and the frozen-loading
    upper end rounded up on the decimal r_max grid (:func:`~dpdesign.certify.grid.grid_exponent` at the
    default bracket tolerance: 0.1 deg/s from 100 to 1000 deg/s), the hull H-inf bound (an SDP upper
    bound) rounded up to 4 significant digits.

    Parameters
    ----------
    pdl_rmax_deg_s, upper_deg_s, hinf_x_upper
        The values as the gain file states them (None: absent).

    Returns
    -------
    tuple
        The three values rounded (None stays None).
    """
    return (None if pdl_rmax_deg_s is None else _on_grid(pdl_rmax_deg_s, math.floor),
            None if upper_deg_s is None else _on_grid(upper_deg_s, math.ceil),
            None if hinf_x_upper is None else significant(hinf_x_upper, 4, up=True))


def _on_grid(deg_s: float, direction) -> float:
    """``deg_s`` rounded with ``direction`` (floor or ceil) to a step of the decimal r_max grid."""
    e = grid_exponent(deg_s, DEFAULT_RTOL)
    steps = deg_s / 10.0 ** e
    steps *= (1 - 1e-12) if direction is math.ceil else (1 + 1e-12)   # a value on the grid stays on it
    return grid_value(direction(steps), e)


@dataclass
class RobustReport:
    rows: list[RobustRow] = field(default_factory=list)
    #: per vessel: {"label": x-axis label, design: [(t, frozen r_max deg/s, H-inf w1->x)]}
    paths: dict[str, dict] = field(default_factory=dict)


def _hinf_x(cl) -> float:
    ch = cl.channel("w_surge", "x")
    return hinf_hamiltonian(ch.A, ch.B, ch.C, ch.D).value


def compute_robustness(gainfiles: list[GainFile], progress=None,
                       nominal_rmax_deg_s: dict[str, float] | None = None) -> RobustReport:
    """The section's numbers for the gain files that carry a loading set (others are left out);
    ``nominal_rmax_deg_s``: the nominal bounds the controller section already certified, by design
    name (recomputed here only for a design missing from it)."""
    rep = RobustReport()
    for g in gainfiles:
        if g.loading is None:
            continue
        if progress:
            progress(f"report: {g.name}: robust r_max over {len(g.loading.vertices)} loading vertices")
        cl = g.closed_loop()
        known = (nominal_rmax_deg_s or {}).get(g.name)
        nominal_deg_s = (known if known is not None
                         else RmaxSolver(rtol=g.rtol).solve_on_grid(cl.A, cl.S_T, cl.mirror).rmax_deg_s)
        rr = robust_rmax_of(g, g.loading, g.rtol, on_grid=True)
        pts = [(v.name, loop_at(v, g.Ki, g.Kp, g.Kd, g.Ka, g.filter, g.G)) for v in g.loading.vertices]
        worst = max((_hinf_x(c), n) for n, c in pts)
        vessel = g.vessel_name or ""
        row = RobustRow(g.name, vessel, len(g.loading.vertices), g.loading.kind.value, nominal_deg_s,
                        rr.rmax_deg_s, rr.limiting_vertex, g.yaw_rate_limit_deg_s, worst[0], worst[1],
                        _hinf_x(cl), None if g.robust is None else g.robust.grid_ok)
        if g.pdl is not None:
            row.pdl_rmax_deg_s = g.pdl.rmax_deg_s
            row.pdl_verified = check_pdl_of(g, g.loading, g.pdl.rmax_rad_s, g.pdl.P).ok
        if g.robust is not None:
            row.hinf_x_upper = g.robust.hinf_upper.get("w_surge->x")
            w = g.robust.worst_case_norms.get("w_surge->x")
            hull = None if w is None else w.hull
            if hull is not None and hull.certificate is not None and hull.hinf_upper is not None:
                row.hinf_x_verified = check_hull_of(g, g.loading, ("w_surge", "x"), hull.hinf_upper,
                                                    [P for _, P in hull.certificate.P], hull.certificate.io_scale).ok
            if g.robust.frozen_upper is not None:
                row.upper_deg_s, row.upper_at = g.robust.frozen_upper.upper_deg_s, g.robust.frozen_upper.upper_at
        row.pdl_rmax_deg_s, row.upper_deg_s, row.hinf_x_upper = certified_digits(
            row.pdl_rmax_deg_s, row.upper_deg_s, row.hinf_x_upper)
        rep.rows.append(row)
        path = rep.paths.setdefault(vessel, {"label": ("loading t: every factor 1 + t a (light -1, heavy +1)"
                                                       if g.loading.kind is LoadingKind.RANGES else
                                                       "loading: " + " -> ".join(v.name for v in g.loading.vertices))})
        series = []
        for t, v in loading_path(g.loading):
            c = loop_at(v, g.Ki, g.Kp, g.Kd, g.Ka, g.filter, g.G)
            r = RmaxSolver(rtol=PATH_RTOL).solve_on_grid(c.A, c.S_T, c.mirror).rmax_deg_s
            series.append((t, r, _hinf_x(c)))
        path[g.name] = series
    return rep


def render_robust_section(rep: RobustReport, figure_name) -> str:
    """``figure_name(vessel) -> str``: the file name of the vessel's figure in the report folder."""
    if not rep.rows:
        return ""
    L = ["## Certified over the loading conditions\n",
         "One Lyapunov matrix P satisfies Corollary 5.1 at every vertex of the loading set (quadratic "
         "stability), which proves every vessel in the convex hull of the vertices in (M^-1, M^-1 D) "
         "(`dpdesign/modelling/loading.py`); recomputed here from the gain files' vertices and gains. "
         "The worst-case H-inf is the largest over the vertices (a lower bound of the worst case over the "
         "set; the gain files add a grid of interior points).\n",
         "| design | vessel | vertices | r_max nominal [deg/s] | r_max robust [deg/s] | robust / limit | "
         "limiting vertex | H-inf w1→x nominal | worst over vertices | at | grid check |",
         "|---|---|---:|---:|---:|---:|---|---:|---:|---|---|"]
    for r in rep.rows:
        grid = "—" if r.grid_ok is None else ("ok" if r.grid_ok else "FAILED")
        L.append(f"| {r.design} | {r.vessel} | {r.vertices} ({r.kind}) | {r.nominal_rmax_deg_s:.1f} | "
                 f"{r.certified_deg_s:.1f} | {r.certified_deg_s / r.limit_deg_s:.1f} | {r.limiting_vertex} | "
                 f"{r.nominal_hinf_x:.4g} | {r.worst_hinf_x:.4g} | {r.worst_hinf_x_at} | {grid} |")
    L.append("")
    if any(r.pdl_rmax_deg_s is not None for r in rep.rows):
        L += ["### Robust r_max as a bracket\n",
              "Below: the certified value, one P (above, recomputed) or one P_i per vertex with P(lambda) affine "
              "over the hull (`dpdesign/certify/pdl.py`: vertex and vertex-pair LMIs, Ramos & Peres 2002; the "
              "gain file's certificate re-verified here in float64, without solving); the robust r_max is the "
              "larger. Above: the smallest Corollary 5.1 r_max of one frozen loading over the vertices and an "
              "interior grid (the upper end of each loading's bracket, from the gain file): no certificate of "
              "this form for the whole set can exceed it. The parameter-dependent certificate holds for every "
              "loading that is constant in time; the one P also for a loading that changes while turning. "
              "Lower ends are rounded down and upper ends up to the digits their certificates support.\n",
              "| design | one P [deg/s] | P(lambda) [deg/s] | re-verified | frozen-loading upper [deg/s] | at | "
              "certified / upper |",
              "|---|---:|---:|---|---:|---|---:|"]
        for r in rep.rows:
            pdl = "—" if r.pdl_rmax_deg_s is None else f"{r.pdl_rmax_deg_s:.1f}"
            ver = "—" if r.pdl_verified is None else ("yes" if r.pdl_verified else "FAILED")
            up = "—" if r.upper_deg_s is None else f"{r.upper_deg_s:.1f}"
            ratio = "—" if r.ratio is None else f"{r.ratio:.3f}"
            L.append(f"| {r.design} | {r.robust_rmax_deg_s:.1f} | {pdl} | {ver} | {up} | {r.upper_at or '—'} | "
                     f"{ratio} |")
        L.append("")
        gap = [r for r in rep.rows if r.ratio is not None and r.ratio < GAP_RATIO]
        for r in gap:
            L.append(f"{r.design}: the certified value is {r.ratio:.2f} of the frozen-loading upper bound. That "
                     f"bound is the vessel's part: the smallest r_max of one constant loading of the grid, each "
                     f"with its own P ({r.upper_deg_s:.1f} deg/s at {r.upper_at}); no certificate of Corollary "
                     "5.1's form for the whole set can exceed it. The gap between it and the certified value is "
                     "the method's: a P(lambda) affine in the hull weights"
                     + (", here no better than one P" if r.pdl_rmax_deg_s is not None
                        and r.pdl_rmax_deg_s <= r.robust_rmax_deg_s * (1 + 1e-3) else "")
                     + " (a P(lambda) of higher degree in lambda, or the hull split into smaller pieces, may close "
                       "it), plus what the grid of frozen loadings does not see between its points.\n")
    if any(r.hinf_x_upper is not None for r in rep.rows):
        L += ["### Worst-case H-inf w1→x as a bracket\n",
              "Below: the largest norm over the vertices (recomputed here; the gain file's grid maximum adds "
              "interior points), a lower bound of the worst case. Above: the bounded-real lemma with one P_i per "
              "vertex, P(lambda) affine over the hull, proven by the vertex and pair LMIs "
              "(`dpdesign/certify/pdl_brl.py`, from the gain file, whose P_i are re-verified here in float64 without "
              "solving): the norm at every loading of the set is below it.\n",
              "| design | worst over vertices | certified upper over the hull | re-verified | upper / lower |",
              "|---|---:|---:|---|---:|"]
        for r in rep.rows:
            up = "—" if r.hinf_x_upper is None else f"{r.hinf_x_upper:.4g}"
            ver = "—" if r.hinf_x_verified is None else ("yes" if r.hinf_x_verified else "FAILED")
            ratio = "—" if r.hinf_x_upper is None else f"{r.hinf_x_upper / r.worst_hinf_x:.4f}"
            L.append(f"| {r.design} | {r.worst_hinf_x:.5g} | {up} | {ver} | {ratio} |")
        L.append("")
    low = [r.design for r in rep.rows if r.certified_deg_s < r.limit_deg_s]
    L.append(("Below the physical yaw-rate limit over the loading set: " + ", ".join(low) + ".") if low else
             "Every design stays certified over its loading set at "
             f"{min(r.certified_deg_s / r.limit_deg_s for r in rep.rows):.1f} "
             "times the physical yaw-rate limit or more.")
    L.append("")
    for vessel in rep.paths:
        L.append(f"![loading range {vessel}]({figure_name(vessel)})\n")
    return "\n".join(L)


__all__ = ["RobustRow", "RobustReport", "compute_robustness", "render_robust_section"]
