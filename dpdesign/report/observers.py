"""Observer section of the report (thesis 4.4, Fig. 4.4): compute from observer gain files.

Everything is recomputed from the linear observer stored in the gain file (state space
at psi = 0, r = 0 with named inputs and outputs, read by :mod:`dpdesign.files.observer_gains`);
the r_max certificate is re-verified when the pipeline reads the file
(:mod:`dpdesign.pipeline.inputs`).  Writing and plotting are in :mod:`dpdesign.report`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from decimal import Decimal

import numpy as np

from dpdesign.certify.bracket import BracketEnd
from dpdesign.certify.grid import grid_exponent, grid_value, resolution_limited_floor, significant
from dpdesign.control.observer_loading import ObserverLoadingAnalysis, observer_loading_analysis
from dpdesign.files.gainfile import GainFile
from dpdesign.files.observer_gains import LoopTradeoff, ObserverGainFile
from dpdesign.files.observer_sections import FreeGainSynthesisSection
from dpdesign.observer.linear import ObserverMatrices
from dpdesign.observer.plotdata import Fig44Data, NotchSensitivity, fig44_data, notch_depth, notch_sensitivity


class StateSpaceView:
    """Frequency responses of the stored linear observer (the interface plotdata needs)."""

    def __init__(self, mats: ObserverMatrices):
        self.A = mats.A
        self.B = mats.B
        self.C = mats.C
        self.D = mats.D
        self.inputs = list(mats.inputs)
        self.outputs = list(mats.outputs)

    def response(self, inp: str, out: str, w: np.ndarray) -> np.ndarray:
        i, o = self.inputs.index(inp), self.outputs.index(out)
        n = self.A.shape[0]
        b, c = self.B[:, i], self.C[o, :]
        return np.array([c @ np.linalg.solve(1j * wk * np.eye(n) - self.A, b) + self.D[o, i] for wk in w])


@dataclass
class ObserverNumbers:
    name: str
    description: str
    n_states: int
    omega0_rad_s: float
    rmax_deg_s: float
    rmax_upper_deg_s: float
    structured: str | None
    notch_depths: dict[str, float]
    #: gain y_x -> x_hat at w0 / 10, a decade below the wave peak (the pass band of any vessel)
    passband_gain: float
    fig44: Fig44Data
    sensitivity: NotchSensitivity
    #: largest gain y_x -> x_hat below w0/2 and its frequency (Hz): above 1, the observer
    #: amplifies measured motion and sensor noise there
    lf_peak_gain: float = 1.0
    lf_peak_hz: float = 0.0
    #: relative damping of the observer pole nearest the peak frequency
    lf_peak_damping: float = 1.0
    #: the observer feeds back measured accelerations (it has a gain K_f, ``acceleration_weight``)
    has_acceleration_gain: bool = False
    #: how the gains were made (the gain file's ``method``; older files: pole placement)
    method: str = "pole placement 4.4.3, free gains by the critical-lf rule"
    #: the LMI synthesis of the free gains (``free_gain_synthesis`` of the gain file) or None
    free_gain_synthesis: FreeGainSynthesisSection | None = None
    #: the method's record of a ``loop_design`` observer (:func:`dpdesign.files.observer_gains.loop_tradeoff`) or None
    loop: LoopTradeoff | None = None
    #: the float64 re-check of the stored r_max certificate (``rmax.certificate.check``)
    certificate_check: dict | None = None
    #: how the r_max bracket ended (``rmax.upper_end`` of the gain file) and its relative width
    rmax_upper_end: str = ""
    rmax_rtol: float = 1e-3


#: gain above which the report says that an observer amplifies measurements (5 %)
AMPLIFIES = 1.05


def observer_numbers(gf: ObserverGainFile) -> ObserverNumbers:
    """Notch depth at the wave peak, pass-band gain a decade below it, Fig. 4.4 curves, sensitivity."""
    view = StateSpaceView(gf.state_space)
    w0 = float(gf.omega0_rad_s)
    depths = {}
    for inp, out in (("y_x", "x_hat"), ("y_y", "y_hat"), ("y_psi", "psi_hat"), ("y_udot", "udot_hat"),
                     ("y_vdot", "vdot_hat")):
        if inp in view.inputs and out in view.outputs:
            depths[f"{inp}->{out}"] = notch_depth(view, inp, out, w0)
    pass_gain = float(abs(view.response("y_x", "x_hat", np.array([w0 / 10]))[0]))
    w_lf = np.logspace(-4, np.log10(w0 / 2), 400)
    g_lf = np.abs(view.response("y_x", "x_hat", w_lf))
    k = int(np.argmax(g_lf))
    poles = np.linalg.eigvals(view.A)
    near = poles[np.argmin(np.abs(np.abs(poles) - w_lf[k]))]
    zeta = float(-near.real / abs(near)) if abs(near) > 0 else 1.0
    rm = gf.rmax
    return ObserverNumbers(
        name=gf.name, description=gf.description, n_states=len(view.A),
        omega0_rad_s=w0, rmax_deg_s=float(rm.deg_s),
        rmax_upper_deg_s=float(rm.upper_deg_s), rmax_upper_end=rm.upper_end,
        rmax_rtol=rm.stated_rtol, structured=gf.structured,
        notch_depths=depths, passband_gain=pass_gain,
        fig44=fig44_data(view), sensitivity=notch_sensitivity(view, "y_x", "x_hat", 2 * np.pi / w0),
        lf_peak_gain=float(g_lf[k]), lf_peak_hz=float(w_lf[k] / (2 * np.pi)), lf_peak_damping=zeta,
        has_acceleration_gain=gf.has_acceleration_gain,
        method=gf.method or ObserverNumbers.method, free_gain_synthesis=gf.free_gain_synthesis,
        loop=gf.loop, certificate_check=rm.stated_check)


def _loop_lines(o: ObserverNumbers) -> list[str]:
    """Targets, outcome, chosen parameters and what the search explored (from the gain file)."""
    lp = o.loop
    if lp is None:
        return []
    t, c = lp.targets, lp.chosen
    counts = ", ".join(f"{n} {k}" for k, n in sorted(lp.statuses.items()))
    params = ", ".join(f"{k} = {v:.4g}" for k, v in c.get("params", {}).items())
    cons = [(f"gain from each position/heading measurement to its estimate <= {t['lf_gain_max']:g} below "
             f"{t['lf_band_fraction']:g} w0 (chosen: {c.get('lf_gain', float('nan')):.4f})"),
            f"notch depth at w0 <= {t['notch_depth_max']:g} (chosen: {c.get('notch_depth', float('nan')):.2e})",
            f"certified r_max >= {t['yaw_rate_deg_s']:.4g} deg/s"]
    if t.get("acceleration_leak_max") is not None:
        cons.append(f"acceleration estimate <= {t['acceleration_leak_max']:g} of the measured acceleration over "
                    f"[{t['wave_band'][0]:g}, {t['wave_band'][1]:g}] w0 (chosen: {c.get('acceleration_leak'):.4f})")
    if t.get("acceleration_error_gain_max") is not None:
        cons.append(f"in-loop acceleration-error -> position gain <= {t['acceleration_error_gain_max']:g} m/(m/s^2) "
                    f"(chosen: {c.get('acceleration_error_gain'):.4g})")
    L = [f"Loop design (outcome {lp.outcome}): minimise the largest in-loop H-inf w1 -> x over "
         f"{', '.join(lp.controllers)} subject to " + "; ".join(cons) + f". {len(lp.explored)} points explored "
         f"({counts}). Chosen: {params}; in-loop w1 -> x "
         + ", ".join(f"{k} {v:.4g}" for k, v in c.get("peaks", {}).items()) + " m/N; w1 -> tau1 "
         + ", ".join(f"{k} {v:.4g}" for k, v in lp.tau1_peaks.items()) + ".\n"]
    if lp.sweep:
        L.append("Trade-off explored (position notch width, the other parameters as chosen): "
                 + "; ".join(f"delta zeta {dz:.3g}: r_max {r:.1f} deg/s, w1 -> x {h:.4g} m/N"
                             + ("" if st == "feasible" else f" ({st})") for dz, r, h, st in lp.sweep) + ".\n")
    return L


def rmax_text(o: ObserverNumbers) -> tuple[str, str]:
    """(certified, upper) r_max of an observer as the report writes them, to the digits the certificate
    supports (:mod:`dpdesign.certify.grid`): the certified end rounded down, the upper end up, to the grid
    step 10^floor(log10(rtol r_max)) deg/s; a bracket that ended below the solver's resolution gives
    "≥" its lower end cut at its first significant digit and no upper end (both depend on the solver's
    last bits: cs2-position 26681 or 27237 deg/s between two OpenBLAS kernels)."""
    v, u = o.rmax_deg_s, o.rmax_upper_deg_s
    if not (np.isfinite(v) and v > 0):
        return f"{v:.1f}", f"{u:.1f}"
    if o.rmax_upper_end == BracketEnd.BELOW_RESOLUTION:
        return f"≥ {resolution_limited_floor(v):g}", "not resolved"
    e = grid_exponent(v, o.rmax_rtol)
    nd = max(0, -e)
    lo = grid_value(math.floor(Decimal(repr(v)).scaleb(-e)), e)
    hi = grid_value(math.ceil(Decimal(repr(u)).scaleb(-e)), e) if np.isfinite(u) else u
    return f"{lo:.{nd}f}", f"{hi:.{nd}f}"


def _certificate_line(o: ObserverNumbers) -> list[str]:
    c = o.certificate_check
    if not c:
        return []
    lo, hi = rmax_text(o)
    ok = "both hold" if c.get("ok", True) else "NOT ALL HOLD"
    head = (f"r_max {lo} deg/s (its bracket ended below the solver's resolution)" if lo.startswith("≥")
            else f"r_max = {lo} deg/s (bracket to {hi})")
    return [(f"Certificate (Theorem 4.2, (4.92)): {head}; P re-checked in float64 "
             f"at the certified rate: P > 0 and both inequalities at +r / -r negative definite, {ok} (the "
             f"eigenvalues of this Lyapunov matrix, one of many, are in the gain file's rmax.certificate).\n")]


def _in_loop_lines(o: ObserverNumbers, in_loop: list) -> list[str]:
    rows = [r for r in in_loop if r.observer == o.name]
    if not rows:
        return []
    return ["In the loop (plant + this observer + controller, 5.71-5.72): H-inf w1 -> x / w1 -> tau1 "
            + ", ".join(f"{r.design} {r.hinf_x:.4g} m/N / {r.hinf_tau1:.4g}" for r in rows) + ".\n"]


def _lmi_lines(o: ObserverNumbers) -> list[str]:
    """The LMI synthesis of an observer's free gains: objective explored per gain step and the
    float64 re-check of the stored gain-step certificate."""
    fs = o.free_gain_synthesis
    if fs is None:
        return []
    obj, unit = fs.objective, fs.units
    scale = (180 / np.pi, "deg/s") if unit == "rad/s" else (1.0, unit)
    kept = [s for s in fs.steps if s.accepted]
    path = " -> ".join(f"{scale[0] * v:.4g}" for v in [fs.pole_placement_value] + [s.value_after for s in kept])
    tried = [s.proposed for s in fs.steps if not s.accepted and s.proposed is not None]
    L = [f"Free gains by LMI synthesis (Theorem 4.2, objective {obj}): {path} {scale[1]} over "
         f"{len(kept)} accepted gain step(s), outcome {fs.outcome}"
         + "".join(f" (a last gain step proved {scale[0] * p:.4g} {scale[1]} at its gains: not kept)" for p in tried)
         + (f" ({fs.note})" if fs.note else "") + f"; K31 = diag({fs.k_b[0]:.4g}, "
         f"{fs.k_b[0]:.4g}, {fs.k_b[1]:.4g}), K61 = diag({', '.join(f'{k:.4g}' for k in fs.k_v)})."]
    det = fs.details or {}
    if obj == "noise" and det.get("channel_gains"):
        L.append("Largest gain from measurement to low-frequency estimate (" + ", ".join(det["channels"]) + "): "
                 + ", ".join(f"{g:.4g}" for g in det["pole_placement_channel_gains"]) + " with the critical-lf gains, "
                 + ", ".join(f"{g:.4g}" for g in det["channel_gains"]) + " with these (bounded-real lemma per "
                 f"channel, certified at {det['certificate_level_factor']:g} times each), keeping the decay rate "
                 f"{det['min_decay_rate_1_s']:.4g} 1/s "
                 f"certified at {np.rad2deg(det['yaw_rate_rad_s']):.4g} deg/s (Theorem 4.2).")
    c = fs.certificate_check
    if fs.has_certificate and c:
        what = ("Decay certificate of the kept gains (4.92) for A_z + alpha I" if obj == "noise" else
                "Gain-step certificate (P fixed, decoded gains)")
        L.append(f"{what} re-checked in float64 at r = "
                 f"{np.rad2deg(c['r_rad_s']):.4g} deg/s: lambda_min(P) = {c['lambda_min_P']:.3g}, lambda_max of the "
                 f"inequalities at +r / -r = {c['lambda_max_plus']:.3g} / {c['lambda_max_minus']:.3g} "
                 f"(tolerance {c['tol_L']:.2g}).")
    return [" ".join(L) + "\n"]


def lf_amplification_note(o: ObserverNumbers) -> str:
    """The paragraph on an observer that amplifies measurements below the wave band; its advice
    names only gains the observer has (K_f only with acceleration measurements)."""
    return (f"**{o.name} amplifies measurements below the wave band**: its gain from measured to "
            f"estimated North position peaks at {o.lf_peak_gain:.2f} at {o.lf_peak_hz:.3g} Hz, so sensor "
            f"noise there is amplified, not filtered. The peak is the resonance of its low-frequency "
            f"loop (observer pole of relative damping {o.lf_peak_damping:.2f} near that frequency), "
            "the price of the high low-frequency gains that keep its estimate close to the motion in "
            f"the loop; a lower {'K_f or w_b' if o.has_acceleration_gain else 'w_b'} trades it against "
            "in-loop performance.\n")


def render_observer_section(obs: list[ObserverNumbers], in_loop: list | None = None) -> str:
    L = ["## Wave-filtering observers (thesis 4.4, Fig. 4.4)\n",
         "| observer | states | wave peak w0 [rad/s] | notch depth at w0 (x, y, psi) | gain at w0/10 | "
         "observer r_max certified [deg/s] | structured P (Thm 4.1) |",
         "|---|---:|---:|---|---:|---:|---|"]
    for o in obs:
        d = ", ".join(f"{o.notch_depths[k]:.2e}" for k in ("y_x->x_hat", "y_y->y_hat", "y_psi->psi_hat")
                      if k in o.notch_depths)
        L.append(f"| {o.name} | {o.n_states} | {o.omega0_rad_s:.3f} | {d} | {o.passband_gain:.4f} | "
                 f"{rmax_text(o)[0]} | {o.structured or '—'} |")
    L.append("")
    peaks = ", ".join(f"{o.omega0_rad_s / (2 * np.pi):.3g} Hz" for o in obs)
    L.append("The observer passes measured low-frequency motion (gain a decade below the wave peak above) and removes "
             f"it at the wave peak w0 ({peaks}; notch depth, linear gain). Observer r_max is Theorem 4.2 "
             "certified like the controller's; the structured-P verdict is Theorem 4.1 for the observer with "
             "consistent wave model (4.3).\n")
    for o in obs:
        if o.lf_peak_gain > AMPLIFIES:
            L.append(lf_amplification_note(o))
    for o in obs:
        L.append(f"### {o.name}\n")
        if o.description:
            L.append(o.description + "\n")
        L.append(f"Method: {o.method}.\n")
        L.extend(_certificate_line(o))
        L.extend(_in_loop_lines(o, in_loop or []))
        L.extend(_lmi_lines(o))
        L.extend(_loop_lines(o))
        e = o.sensitivity.period_error
        m = o.sensitivity.magnitude_db
        pick = [k for k in range(len(e)) if round(100 * e[k]) in (-10, -5, -2, 0, 2, 5, 10)]
        L.append("Sensitivity of the notch to a wrong wave period (gain x -> x_hat at the true peak): "
                 + ", ".join(f"{100 * e[k]:+.0f} %: {m[k]:.1f} dB" for k in pick) + ".\n")
        L.append(f"![Fig. 4.4 {o.name}](observer_{o.name}_fig44.png)\n")
        L.append(f"![notch sensitivity {o.name}](observer_{o.name}_notch.png)\n")
        if o.loop is not None and o.loop.sweep:
            L.append(f"![loop design trade-off {o.name}](observer_{o.name}_tradeoff.png)\n")
    return "\n".join(L)


def same_model(g: GainFile, o: ObserverGainFile) -> bool:
    """The controller and the observer were designed on the same vessel model (M, D, G)."""
    return all(np.allclose(a, b, rtol=1e-9, atol=1e-12 * max(1.0, float(np.max(np.abs(a)))))
               for a, b in ((g.M, o.M), (g.D, o.D), (g.G, o.G)))


def observer_loading_rows(controllers: list[GainFile], observers: list[ObserverGainFile],
                          progress=None, pairs: str = "all") -> list[ObserverLoadingAnalysis]:
    """:func:`~dpdesign.control.observer_loading.observer_loading_analysis` of every observer with every
    controller of its model that has a loading set (the pairs of the in-loop norms: backstepping left
    out, an observer without the estimates a controller needs, e.g. accelerations, skipped).  About
    5-50 s per pair on the 2-core machine (the SDPs of the 25-state sway-yaw block): not part of
    ``dpdesign build``; :meth:`ObserverLoadingAnalysis.as_dict` is the JSON form.  ``pairs``: ``all``, or
    ``first``: each observer with the first such controller only (the estimation-error gain is nearly the
    same for every controller, separation making it equal at the nominal loading; the other pairs' loop
    stability is then not shown)."""
    rows = []
    for o in observers:
        for g in controllers:
            if g.backstepping is not None or g.loading is None or not same_model(g, o):
                continue
            try:
                rows.append(observer_loading_analysis(g, o.state_space, g.loading))
            except ValueError:
                continue          # the observer lacks estimates this controller feeds back
            if progress:
                progress(f"report: {o.name} with {g.name} over {len(g.loading.vertices)} loading vertices: "
                         f"{rows[-1].stability}")
            if pairs == "first":
                break
    return rows


def render_observer_loading_section(rows: list[ObserverLoadingAnalysis]) -> str:
    """The table of :func:`observer_loading_rows` (markdown)."""
    if not rows:
        return ""
    L = ["## Observers over the loading set\n",
         "The vessel at every loading of its set, the observer and the controller with the nominal model "
         "(`dpdesign/control/observer_loading.py`). Stability over the hull: one Lyapunov matrix per decoupled "
         "block at every vertex, checked in float64 (certified for every loading in the hull); the estimation "
         "error e = (eta - eta^, nu - nu^) from the disturbance w: the largest H-inf norm over the vertices, the "
         "grid and random interior loadings (a lower bound of the worst case) and the certified upper bound over "
         "the hull with one P (bounded-real lemma at the vertices). The pairs are those listed (the project's "
         "`observer_loading: first`: each observer with the first controller of its model; `all`, or `dpdesign "
         "report --observer-loading all`, for every pair): the error gain is nearly the same for every "
         "controller, separation making it equal at the nominal loading.\n",
         "| observer | design | stability over the hull | w->e nominal | w->e grid max | hull bound | bound / grid |",
         "|---|---|---|---:|---:|---:|---:|"]
    for r in rows:
        bound = f"{significant(r.error_bound, 4, up=True):.4g}" if np.isfinite(r.error_bound) else str(r.bound_outcome)
        ratio = f"{r.ratio:.3g}" if np.isfinite(r.ratio) else "—"
        L.append(f"| {r.observer} | {r.design} | {r.stability} | {r.nominal_error_hinf:.4g} | "
                 f"{r.error_grid_max:.4g} | {bound} | {ratio} |")
    loose = sorted({f"`{r.observer}` with `{r.design}`" for r in rows
                    if np.isfinite(r.ratio) and r.ratio > LOOSE_RATIO})
    if loose:
        L += ["", f"For {', '.join(loose)} the certified bound is more than {LOOSE_RATIO:g} times the grid maximum: "
              "certified, but one Lyapunov matrix for the whole set is too conservative there to bound the worst "
              "case usefully (read the grid maximum as the estimate, the bound only as a proof of finiteness)."]
    return "\n".join(L) + "\n"


#: above this bound / grid ratio the section says the certified bound is too loose to be informative
LOOSE_RATIO = 10.0


def observer_loading_csv(rows: list[ObserverLoadingAnalysis]) -> list[dict]:
    """The rows of ``observer_loading.csv`` (norms to 8 significant digits, the bound rounded up)."""
    return [{"observer": r.observer, "design": r.design, "stability": str(r.stability),
             "nominal_error_hinf": float(f"{r.nominal_error_hinf:.8g}"),
             "error_grid_max": float(f"{r.error_grid_max:.8g}"), "error_grid_max_at": r.worst.name,
             "error_bound": significant(r.error_bound, 8, up=True) if np.isfinite(r.error_bound) else None,
             "bound_outcome": str(r.bound_outcome)} for r in rows]
