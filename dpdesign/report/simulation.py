"""Closed-loop sections of the report: ``dpdesign simulate`` results beside thesis Table 6.3 and
Fig. 7.14-7.16, and the linear output-feedback norms of :mod:`dpdesign.control.outputfeedback`.

Compute only: the simulation numbers are those of the ``metrics.json`` that ``dpdesign
simulate -o DIR`` wrote (read by :func:`dpdesign.files.sim_results.load_simulation`), the
figures are copied from the same folder; the in-loop norms are recomputed from the gain
files (Hamiltonian H-inf).  Writing is :func:`dpdesign.report.document.write_report`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dpdesign.certify.norms import hinf_hamiltonian
from dpdesign.control.outputfeedback import output_feedback_loop
from dpdesign.core.errors import InputError
from dpdesign.files.gainfile import GainFile
from dpdesign.files.observer_gains import ObserverGainFile
from dpdesign.files.sim_results import SimulationNumbers
from dpdesign.report.reproduction import thesis_design
from dpdesign.report.thesis import THESIS, THESIS_POWER_32, THESIS_ROW, THESIS_TABLE_63

_T63 = (("s_x", "s_x"), ("rms_x", "rms_x"), ("s_tau_surge", "s_tau1"), ("rms_tau_surge", "rms_tau1"),
        ("mean_tau_surge", "mean_tau1"))


def _same_model(g: GainFile, o: ObserverGainFile) -> bool:
    return all(np.allclose(a, b, rtol=1e-9, atol=1e-12 * max(1.0, float(np.max(np.abs(a)))))
               for a, b in ((g.M, o.M), (g.D, o.D), (g.G, o.G)))


@dataclass(frozen=True)
class InLoopRow:
    observer: str
    design: str
    hinf_x: float
    hinf_tau1: float
    state_hinf_x: float
    state_hinf_tau1: float


def in_loop_norms(controllers: list[GainFile], observers: list[ObserverGainFile],
                  baseline: str | None = None) -> list[InLoopRow]:
    """w1 -> x and w1 -> tau1 H-inf norms with each observer in the loop, for the controllers
    designed on the observer's model (M, D, G equal: the separation of
    :mod:`dpdesign.control.outputfeedback` needs it); backstepping designs are left out (their law is
    not the linear one away from r = 0).  Rows per observer, the ``baseline`` design first."""
    order = list(THESIS_ROW)

    def rank(g: GainFile) -> tuple:
        key = thesis_design(g)
        return (g.name != baseline, order.index(key) if key in order else len(order))

    ctrls = sorted(controllers, key=rank)
    def hinf(ch) -> float:
        return hinf_hamiltonian(ch.A, ch.B, ch.C, ch.D).value

    state: dict[str, tuple[float, float]] = {}   # per design, shared by every observer
    rows = []
    for o in observers:
        for g in ctrls:
            if g.backstepping is not None or not _same_model(g, o):
                continue
            try:
                loop = output_feedback_loop(g, o.state_space)
            except ValueError as exc:
                raise InputError(str(o.path), "state_space", "an observer whose inputs are plant signals and whose "
                                 "outputs hold the estimates the controller uses", str(exc)) from None
            if loop.max_real_pole >= 0.0:
                rows.append(InLoopRow(o.name, g.name, float("inf"), float("inf"), float("nan"), float("nan")))
                continue
            if g.name not in state:
                cl = g.closed_loop()
                state[g.name] = (hinf(cl.channel("w1", "x")), hinf(cl.channel("w1", "tau1")))
            rows.append(InLoopRow(o.name, g.name, hinf(loop.channel(0, "x")), hinf(loop.channel(0, "tau1")),
                                  *state[g.name]))
    return rows


def check_unique_scenarios(sims: list[SimulationNumbers]) -> None:
    """Two folders of the same scenario would write the same report files: refuse (exit 2)."""
    seen: dict[str, Path] = {}
    for s in sims:
        if s.scenario in seen:
            raise InputError("--simulation", None, "folders of distinct scenarios (the report names its files "
                             "after the scenario)", f"'{s.scenario}' in both {seen[s.scenario]} and {s.folder}")
        seen[s.scenario] = s.folder


def _pm(r: dict, key: str) -> str:
    v = r["ratios"].get(key)
    if v is None:
        return "—"
    return f"{v['mean']:.3f} ± {v['std']:.3f}" if r["n_seeds"] > 1 else f"{v['mean']:.3f}"


def _observer_facts(rs: list[InLoopRow]) -> str:
    ok = [r for r in rs if np.isfinite(r.hinf_x)]
    if not ok:
        return f"- {rs[0].observer}: no design gives a stable loop."
    fac = [r.hinf_x / r.state_hinf_x for r in ok]
    hx = [r.hinf_x for r in ok]
    same = max(hx) / min(hx) < 1.05
    order_loop = [r.design for r in sorted(ok, key=lambda r: r.hinf_x)]
    order_state = [r.design for r in sorted(ok, key=lambda r: r.state_hinf_x)]
    txt = (f"- {ok[0].observer}: in-loop w1->x peak {min(hx):.3g}-{max(hx):.3g} m/N, {min(fac):.1f}-{max(fac):.1f} "
           f"times the state-feedback value; ")
    if same:
        txt += "the same for every design within 5 %, so acceleration feedback does not lower it"
    elif order_loop == order_state:
        txt += "the designs keep their state-feedback order"
    else:
        txt += "the order of the designs differs from state feedback (" + " < ".join(order_loop) + ")"
    unstable = [r.design for r in rs if not np.isfinite(r.hinf_x)]
    if unstable:
        txt += f"; unstable in the loop: {', '.join(unstable)}"
    return txt + "."


def render_in_loop_section(rows: list[InLoopRow]) -> str:
    if not rows:
        return ""
    L = ["## Output feedback: the observer in the loop (5.4.3, (5.71)-(5.72))\n",
         "Linear loop of the design model, the observer and the controller by certainty equivalence "
         "(`dpdesign/control/outputfeedback.py`; its poles are the controller's and the observer's, checked in the "
         "tests). H-inf norms from the surge disturbance w1; the ratio is to the first design of each observer; "
         "the state-feedback columns are the absolute norms of the closed loop (5.50), whose ratios are in the "
         "induced-gain table above.\n",
         "| observer | design | w1->x in loop [m/N] | ratio | state feedback | in loop / state | "
         "w1->tau1 in loop | state feedback |",
         "|---|---|---:|---:|---:|---:|---:|---:|"]
    groups: dict[str, list[InLoopRow]] = {}
    for r in rows:
        groups.setdefault(r.observer, []).append(r)
    for rs in groups.values():
        b = next((r.hinf_x for r in rs if np.isfinite(r.hinf_x)), float("nan"))
        for r in rs:
            L.append(f"| {r.observer} | {r.design} | {r.hinf_x:.4g} | {r.hinf_x / b:.3f} | {r.state_hinf_x:.4g} | "
                     f"{r.hinf_x / r.state_hinf_x:.1f} | {r.hinf_tau1:.4g} | {r.state_hinf_tau1:.4g} |")
    L.append("")
    L += [_observer_facts(rs) for rs in groups.values()]
    L.append("")
    L.append("An observer whose velocity estimate follows motion driven by an unmodelled force (the wave drift) "
             "only through a slow bias loop turns that force into a velocity error which the derivative gain "
             "feeds back; the controller cannot see the difference, so the in-loop peak does not depend on the "
             "acceleration gain.")
    best = {}
    for obs, rs in groups.items():
        ok = [r.hinf_x for r in rs if np.isfinite(r.hinf_x)]
        if ok:
            best[obs] = min(ok)
    if len(best) > 1:
        lo = min(best, key=best.get)
        L.append(f" Lowest in-loop w1->x peak: with {lo} ({best[lo]:.4g} m/N, against "
                 f"{max(best.values()):.4g} m/N for the highest).")
    L.append("\n")
    return "\n".join(L)


def render_simulation_section(sims: list[SimulationNumbers], figure_name) -> str:
    """``figure_name(sim, file) -> str``: the name the copied figure has in the report folder."""
    if not sims:
        return ""
    L = ["## Closed-loop simulation (`dpdesign simulate`)\n"]
    for s in sims:
        i = s.info
        L.append(f"### {s.scenario}\n")
        if i.get("description"):
            L.append(i["description"] + "\n")
        est = i.get("estimator", "?")
        if i.get("observer"):
            est += f" ({Path(i['observer']).name})"
        L.append(f"Scenario `{i.get('scenario_file', '?')}`; plant: {i.get('plant', '?')} model; estimator: {est}; "
                 f"{i.get('duration_s', float('nan')):g} s per run, analysed from {i.get('analysis_start_s', 0):g} s; "
                 f"{i.get('seeds', '?')} seed(s)" + (f"; normalised to {s.baseline} per seed, mean ± standard "
                                                     "deviation over the seeds.\n"
                                                     if len(i.get("alpha_max_deg") or [None]) == 1
                                                     else "; one run per rudder sector width.\n"))
        act = i.get("actuation") or {}
        if act.get("text"):
            L.append(f"Thrust: {act['text']}.\n")
        lim = i.get("device_limits") or {}
        if lim.get("checked"):
            v = lim.get("violations") or []
            L.append("Device limits checked in every run from the recorded series (thrust, utilisation, thrust and "
                     "azimuth rates, pod sectors, no thrust in a forbidden direction): "
                     + ("none exceeded.\n" if not v else f"**{len(v)} exceeded**: " + "; ".join(v[:5]) + "\n"))
        variants = i.get("alpha_max_deg") or [None]
        # thesis columns only for a scenario that reproduces Table 6.3, and only in the rows of the
        # designs recognised as the thesis's (metrics.json records both)
        rows_63 = ({d: THESIS_ROW[k] for d, k in (i.get("thesis_designs") or {}).items() if k in THESIS_ROW}
                   if i.get("reproduces") == "thesis-table-6.3" else {})
        if len(variants) == 1:
            if rows_63:
                L.append("Thesis Table 6.3 beside ours for " + ", ".join(
                    f"`{d}` ({THESIS[k]['label']})" for d, k in i["thesis_designs"].items() if d in rows_63) + ".\n")
                L.append("| design | s_x | thesis | ‖x‖_RMS | thesis | s_τ1 | thesis | ‖τ1‖_RMS | thesis | mean τ1 | "
                         "thesis |")
                L.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
            else:
                # a neutral title: the thesis's table is named only beside the thesis's designs
                L.append(f"Performance indicators normalised to `{s.baseline}`: the standard deviation and RMS of the "
                         "North position x and of the surge thrust τ1, and the mean τ1.\n")
                L.append("| design | s_x | ‖x‖_RMS | s_τ1 | ‖τ1‖_RMS | mean τ1 |")
                L.append("|---|---:|---:|---:|---:|---:|")
            for r in s.table:
                th = THESIS_TABLE_63.get(rows_63.get(r["design"], ""))
                cells = []
                for k, (key, _) in enumerate(_T63):
                    cells.append(_pm(r, key))
                    if rows_63:
                        cells.append(f"{th[k]:.2f}" if th else "—")
                L.append(f"| {r['design']} | " + " | ".join(cells) + " |")
            L.append("")
            absn = {}
            for run in s.runs:
                absn.setdefault(run["design"], []).append((run["indicators"]["x"]["std"],
                                                           run["indicators"]["tau_surge"]["rms"]))
            L.append("Absolute values (mean over seeds): " + "; ".join(
                f"{d}: s_x = {1e3 * np.mean([a for a, _ in v]):.2f} mm, ‖τ1‖_RMS = {np.mean([b for _, b in v]):.3f} N"
                for d, v in absn.items()) + ".\n")
        fails = [(run["label"], f) for run in s.runs for f in run.get("failures", ())]
        if fails:
            L.append("Failure transients (after the event; return: time until the position is back inside the "
                     "recovery radius for the rest of the run):\n")
            L.append("| run | failure | max offset [m] | max heading error [deg] | return [s] "
                     "| peak power after [kW] |")
            L.append("|---|---|---:|---:|---:|---|")
            for label, f in fails:
                ret = ("not within the run" if f["return_s"] is None
                       else f"{f['return_s']:.1f} (radius {f['return_radius_m']:g} m)")
                pk = ", ".join(f"{n} {v:.0f}" for n, v in f["peak_power_after"].items())
                L.append(f"| {label} | {f['fail']} ({f['mode']}) at {f['time_s']:g} s, detected after "
                         f"{f['detection_delay_s']:g} s | {f['max_offset_m']:.2f} | {f['max_heading_err_deg']:.2f} | "
                         f"{ret} | {pk} |")
            L.append("")
        if s.runs and s.runs[0].get("power_unit") == "kW":
            thr = list(s.runs[0]["peak_power"])
            L.append("Peak power per thruster over the analysed window, kW (P = P_rated (|T| / T_rated)^1.5):\n")
            L.append("| run | " + " | ".join(thr) + " |")
            L.append("|---|" + "---:|" * len(thr))
            for run in s.runs:
                L.append(f"| {run['label']} | " + " | ".join(f"{run['peak_power'][t]:.0f}" for t in thr) + " |")
            L.append("")
        if s.power:
            thesis_note = (" (Fig. 7.14-7.15; thesis at 32 deg: main propellers about "
                           f"{100 * THESIS_POWER_32['main propellers']:.0f} %, bow thruster about "
                           f"{100 * THESIS_POWER_32['bow thruster']:.0f} %)"
                           if i.get("reproduces") == "thesis-fig-7.14" else "")
            L.append("Peak power |ω|³ and energy relative to the alpha_max = 0 deg run of the same design"
                     f"{thesis_note}:\n")
            thr = list(next(iter(s.power.values())))
            L.append("| run | " + " | ".join(f"{t} peak | {t} energy" for t in thr) + " |")
            L.append("|---|" + "---:|" * (2 * len(thr)))
            for label, v in s.power.items():
                L.append(f"| {label} | " + " | ".join(f"{100 * v[t]['peak_power']:.0f} % | {100 * v[t]['energy']:.0f} %"
                                                       for t in thr) + " |")
            L.append("")
        for f in s.figures:
            L.append(f"![{s.scenario} {f}]({figure_name(s, f)})\n")
    return "\n".join(L)
