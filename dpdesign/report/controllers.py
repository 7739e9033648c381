"""Numbers of the design report for any vessel: certified r_max (Corollary 5.1), induced
gains normalised to a baseline, the T_f sensitivity on a grid scaled to the vessel's own time
constants, and the Bode data; for the designs that reproduce the thesis
(:mod:`dpdesign.report.reproduction`) the published Tables 6.1-6.2 beside them.  Compute only;
writing and plotting live in :mod:`dpdesign.report.document` and :mod:`dpdesign.report.figures`."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dpdesign.certify.norms import energy_to_peak, freqresp, hinf_hamiltonian
from dpdesign.certify.rmax import RmaxSolver
from dpdesign.control.closedloop import AccelerationFilter, closed_loop
from dpdesign.control.tuning import pole_placement, virtual_mass
from dpdesign.files.gainfile import GainFile
from dpdesign.report.reproduction import thesis_design
from dpdesign.report.thesis import THESIS

#: the T_f sweep as fractions of the vessel's shortest surge/sway time constant
#: min(m11/d11, m22/d22), the scale against which (5.54) asks T_f to be small
TF_SWEEP_FRACTIONS = (0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0)


def surge_sway_time_constant(M: np.ndarray, D: np.ndarray) -> float:
    """min(m11/d11, m22/d22) in s, the bound of (5.54) (inf for an undamped vessel)."""
    tc = [M[i, i] / D[i, i] for i in (0, 1) if D[i, i] > 0]
    return float(min(tc)) if tc else float("inf")


@dataclass
class DesignNumbers:
    name: str
    ka_text: str
    rmax_deg_s: float
    rmax_upper_deg_s: float
    rmax_rel_width: float
    rmax_check_ok: bool
    limit_deg_s: float
    hinf_x: float
    hinf_tau: float
    e2p_x: float
    e2p_tau: float
    T_f_s: float | None
    #: the thesis design this one is (a key of THESIS), None for any other design
    thesis: str | None = None


@dataclass
class DesignSummary:
    """Absolute numbers of one design for the method comparison (pole placement vs LMI)."""

    name: str
    method: str
    vessel: str
    rmax_deg_s: float
    limit_deg_s: float
    hinf: dict[str, float]
    h2: dict[str, float]
    slowest_pole_re: float
    min_damping: float
    max_abs_pole: float
    lmi_bound: float | None = None
    lmi_objective: str | None = None


#: channels of the comparison table: (input, output, label)
SUMMARY_CHANNELS = (("w_surge", "x", "w1->x"), ("w_surge", "tau_surge", "w1->tau1"),
                    ("w_sway", "y", "w2->y"), ("w_yaw", "psi", "w3->psi"))


@dataclass
class ReportData:
    baseline: str
    designs: list[DesignNumbers]
    tf_sweep: list[dict] = field(default_factory=list)
    bode: dict = field(default_factory=dict)  # name -> {"w": ..., "x": (mag_db, phase), "tau": ...}
    rtol: float = 1e-3
    summaries: list[DesignSummary] = field(default_factory=list)
    other_bode: dict = field(default_factory=dict)  # vessel name -> bode dict like ``bode``
    #: the baseline vessel's name and min(m11/d11, m22/d22), s (the scale of (5.54))
    vessel: str = ""
    time_constant_s: float = float("nan")

    @property
    def reproduces_thesis(self) -> bool:
        """True when at least one design is a thesis design (the report compares only those)."""
        return any(d.thesis is not None for d in self.designs)


def _ka_text(gf: GainFile) -> str:
    if gf.Ka.size == 0:
        return "0"
    gam = None if gf.tuning is None else gf.tuning.gain_fraction
    if gam is not None:
        dofs = [int(np.argmax(row)) for row in gf.filter.Pi]
        parts = [f"{g:g} m{d + 1}{d + 1}" for g, d in zip(gam, dofs)]
        return "diag(" + ", ".join(parts) + ")"
    return "custom"


def _surge_norms(gf_cl) -> tuple[float, float, float, float]:
    chx = gf_cl.channel("w_surge", "x")
    cht = gf_cl.channel("w_surge", "tau_surge")
    return (hinf_hamiltonian(chx.A, chx.B, chx.C).value, hinf_hamiltonian(cht.A, cht.B, cht.C).value,
            energy_to_peak(chx.A, chx.B, chx.C), energy_to_peak(cht.A, cht.B, cht.C))


def redesign_with_tf(gf: GainFile, T_f: float):
    """The same pole-placement design (5.4.2) with another low-pass constant T_f."""
    tun = gf.tuning
    if tun is None or tun.gain_fraction is None or gf.filter.kind != "lowpass":
        return None
    measured = [int(np.argmax(row)) for row in gf.filter.Pi]
    filt = AccelerationFilter.lowpass(T_f, measured)
    Ka = np.zeros((3, len(measured)))
    for k, i in enumerate(measured):
        Ka[i, k] = tun.gain_fraction[k] * gf.M[i, i]
    M_a = virtual_mass(gf.M, Ka, filt.dc_gain, filt.Pi)
    pp = pole_placement(gf.D, np.diag(tun.Omega_rad_s), np.diag(tun.Lambda), M_a, Ki=tun.Ki, Ki_bar=tun.Ki_bar)
    return closed_loop(gf.M, gf.D, pp.Ki, pp.Kp, pp.Kd, Ka, filt, gf.G)


def bode_grid(gainfiles: list[GainFile], n: int = 500) -> np.ndarray:
    """Frequencies for the Bode plots of these designs: from a decade below the slowest
    closed-loop pole to the fastest, in whole decades (Cybership II's thesis designs: 1e-4 to
    1e3 rad/s)."""
    mags = np.concatenate([np.abs(g.closed_loop().poles) for g in gainfiles])
    mags = mags[mags > 0]
    lo = np.floor(np.log10(mags.min())) - 1 if mags.size else -4.0
    hi = np.ceil(np.log10(mags.max())) if mags.size else 2.0
    return np.logspace(lo, hi, n)


def bode(cl, inp: str, out: str, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ch = cl.channel(inp, out)
    h = np.array([freqresp(ch.A, ch.B, ch.C, ch.D, wi)[0, 0] for wi in w])
    return 20 * np.log10(np.abs(h)), np.rad2deg(np.unwrap(np.angle(h)))


def summarise(g: GainFile, rmax_deg_s: float) -> DesignSummary:
    """Absolute norms (Hamiltonian H-inf, Gramian H2) and pole statistics of one design."""
    from dpdesign.certify.norms import h2

    cl = g.closed_loop()
    hinf, h2s = {}, {}
    for inp, out, label in SUMMARY_CHANNELS:
        ch = cl.channel(inp, out)
        hinf[label] = hinf_hamiltonian(ch.A, ch.B, ch.C).value
        h2s[label] = h2(ch.A, ch.B, ch.C)
    p = cl.poles
    damping = np.where(np.abs(p) > 0, -p.real / np.abs(p), 1.0)
    objective = None if g.lmi is None else g.lmi.objective
    bound = None if g.lmi is None else g.lmi.objective_bound
    return DesignSummary(g.name, g.method or "", g.vessel_name or "", rmax_deg_s,
                         g.yaw_rate_limit_deg_s, hinf, h2s, float(np.max(p.real)), float(np.min(damping)),
                         float(np.max(np.abs(p))), bound, objective)


def compute_report(gainfiles: list[GainFile], baseline: str | None = None, tf_sweep: bool = True,
                   progress=None) -> ReportData:
    """Recompute every number of the report from the gain files (nothing is copied).

    Tables 6.1-6.2 and the Bode plots of Fig. 6.1-6.2 use the designs for the baseline's
    vessel; every design (any vessel) enters the method comparison with absolute numbers.
    """
    if baseline is None:
        pid = [g for g in gainfiles if g.Ka.size == 0 and g.method == "pole-placement"]
        baseline = pid[0].name if pid else gainfiles[0].name
    if baseline not in [g.name for g in gainfiles]:
        raise ValueError(f"baseline '{baseline}' is not among the gain files {[g.name for g in gainfiles]}")
    base_vessel = next(g for g in gainfiles if g.name == baseline).vessel_name
    others = [g for g in gainfiles if g.vessel_name != base_vessel]
    gainfiles = [g for g in gainfiles if g.vessel_name == base_vessel]
    # rows: baseline first, then the thesis's order, then the rest as given
    order = list(THESIS)
    thesis_of = {g.name: thesis_design(g) for g in gainfiles}
    gainfiles = sorted(gainfiles, key=lambda g: (g.name != baseline, order.index(thesis_of[g.name])
                                                 if thesis_of[g.name] in order else len(order)))
    rows = []
    w = bode_grid(gainfiles)
    bode_data = {"w": w}
    rtol = min(g.rtol for g in gainfiles)
    for g in gainfiles:
        if progress:
            progress(f"report: {g.name}: r_max and norms")
        cl = g.closed_loop()
        r = RmaxSolver(rtol=g.rtol).solve_on_grid(cl.A, cl.S_T, cl.mirror)
        hx, ht, ex, et = _surge_norms(cl)
        rows.append(DesignNumbers(g.name, _ka_text(g), r.rmax_deg_s, r.upper_deg_s, r.bracket_rel_width,
                                  r.check.ok, g.yaw_rate_limit_deg_s, hx, ht, ex, et, g.filter.T_f_s,
                                  thesis_of[g.name]))
        bode_data[g.name] = {"x": bode(cl, "w_surge", "x", w), "tau": bode(cl, "w_surge", "tau_surge", w)}
    base_g = next(g for g in gainfiles if g.name == baseline)
    data = ReportData(baseline, rows, bode=bode_data, rtol=rtol, vessel=str(base_vessel or ""),
                      time_constant_s=surge_sway_time_constant(base_g.M, base_g.D))
    rmax_of = {d.name: d.rmax_deg_s for d in rows}
    for g in others:
        if progress:
            progress(f"report: {g.name}: r_max and norms ({g.vessel_name})")
        cl = g.closed_loop()
        rmax_of[g.name] = RmaxSolver(rtol=g.rtol).solve_on_grid(cl.A, cl.S_T, cl.mirror).rmax_deg_s
        vname = g.vessel_name
        vb = data.other_bode.setdefault(vname, {"w": bode_grid([h for h in others if h.vessel_name == vname])})
        vb[g.name] = {"x": bode(cl, "w_surge", "x", vb["w"]), "tau": bode(cl, "w_surge", "tau_surge", vb["w"])}
    data.summaries = [summarise(g, rmax_of[g.name]) for g in gainfiles + others]
    if tf_sweep:
        base = next(g for g in gainfiles if g.name == baseline)
        bx, bt, bex, bet = _surge_norms(base.closed_loop())
        for g in gainfiles:
            if g.Ka.size == 0:
                continue
            own = [g.filter.T_f_s] if g.filter.T_f_s is not None else []
            for T_f in sorted(set(tf_grid(data.time_constant_s)) | set(own)):   # the design's own T_f too
                cl = redesign_with_tf(g, T_f)
                if cl is None:
                    break
                if progress:
                    progress(f"report: {g.name}: T_f = {T_f:g} s")
                hx, ht, ex, et = _surge_norms(cl)
                r = RmaxSolver(rtol=g.rtol).solve_on_grid(cl.A, cl.S_T, cl.mirror)
                data.tf_sweep.append({"design": g.name, "T_f_s": T_f, "hinf_x": hx / bx, "hinf_tau": ht / bt,
                                      "e2p_x": ex / bex, "e2p_tau": et / bet, "rmax_deg_s": r.rmax_deg_s})
    return data


def tf_grid(time_constant_s: float) -> list[float]:
    """T_f values of the sensitivity sweep: :data:`TF_SWEEP_FRACTIONS` of the vessel's
    min(m11/d11, m22/d22), rounded to 3 significant digits (4.83 s gives 0.0483-4.83 s)."""
    if not np.isfinite(time_constant_s):
        return []
    return [float(f"{f * time_constant_s:.3g}") for f in TF_SWEEP_FRACTIONS]


def ratios(data: ReportData) -> dict[str, dict[str, float]]:
    base = next(d for d in data.designs if d.name == data.baseline)
    return {d.name: {"hinf_x": d.hinf_x / base.hinf_x, "hinf_tau": d.hinf_tau / base.hinf_tau,
                     "e2p_x": d.e2p_x / base.e2p_x, "e2p_tau": d.e2p_tau / base.e2p_tau}
            for d in data.designs}
