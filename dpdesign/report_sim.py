"""Closed-loop sections of the report: ``dpdesign simulate`` results beside thesis Table 6.3 and
Fig. 7.14-7.16, and the linear output-feedback norms of :mod:`dpdesign.outputfeedback`.

Compute only: the simulation numbers are read from the ``metrics.json`` that ``dpdesign
simulate -o DIR`` wrote (schema ``dpdesign.sim-metrics/1``), the figures are copied from the
same folder; the in-loop norms are recomputed from the gain files (Hamiltonian H-inf).
Writing is :func:`dpdesign.report.write_report`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import InputError
from .gainfile import GainFile
from .norms import hinf_hamiltonian
from .outputfeedback import output_feedback_loop
from .sim.output import METRICS_SCHEMA, THESIS_TABLE_63

#: thesis row of Table 6.3 for the shipped designs
THESIS_ROW = {"cs2-pid": "PID", "cs2-afb-low": "low AFB", "cs2-afb-high": "high AFB"}
#: Fig. 7.14-7.16 (7.4.2): peak power at alpha_max = 32 deg relative to 0 deg
THESIS_POWER_32 = {"main propellers": 0.15, "bow thruster": 0.5}
_T63 = (("s_x", "s_x"), ("rms_x", "rms_x"), ("s_tau_surge", "s_tau1"), ("rms_tau_surge", "rms_tau1"),
        ("mean_tau_surge", "mean_tau1"))


@dataclass
class SimulationNumbers:
    """One ``dpdesign simulate`` output folder."""

    folder: Path
    scenario: str
    baseline: str
    info: dict
    table: list[dict]
    power: dict
    runs: list[dict]
    figures: list[str] = field(default_factory=list)


def load_simulation(folder: str | Path) -> SimulationNumbers:
    """Read ``folder/metrics.json`` (InputError, exit 2, naming the file if it is not one)."""
    d = Path(folder)
    p = d / "metrics.json"
    if not p.is_file():
        raise InputError(str(d), None, "a 'dpdesign simulate -o DIR' output folder with metrics.json",
                         "no metrics.json")
    try:
        doc = json.loads(p.read_text())
    except (OSError, ValueError) as exc:
        raise InputError(str(p), None, "a JSON document", f"unreadable ({exc})") from None
    if not isinstance(doc, dict) or doc.get("schema") != METRICS_SCHEMA:
        found = doc.get("schema") if isinstance(doc, dict) else type(doc).__name__
        raise InputError(str(p), "schema", f"'{METRICS_SCHEMA}' (re-run dpdesign simulate)", f"{found!r}")
    info = doc.get("info") or {}
    figs = [f for f in info.get("figures", []) if (d / f).is_file()]
    return SimulationNumbers(d, doc["scenario"], doc["baseline"], info, doc["table_6_3"],
                             doc.get("power_relative_to_alpha0") or {}, doc["runs"], figs)


@dataclass(frozen=True)
class InLoopRow:
    observer: str
    design: str
    hinf_x: float
    hinf_tau1: float
    state_hinf_x: float
    state_hinf_tau1: float


def in_loop_norms(controllers: list[GainFile], observers: list[tuple[str, object, np.ndarray]],
                  baseline: str | None = None) -> list[InLoopRow]:
    """w1 -> x and w1 -> tau1 H-inf norms with each observer in the loop (same design model only;
    backstepping designs are left out: their law is not the linear one away from r = 0).

    ``observers``: (name, :class:`~dpdesign.sim.estimators.ObserverMatrices`, M of its vessel).
    Rows per observer, the ``baseline`` design first (the ratios of the section are to it)."""
    order = [baseline] + list(THESIS_ROW)
    ctrls = sorted(controllers, key=lambda g: order.index(g.name) if g.name in order else len(order))
    rows = []
    for name, mats, M in observers:
        for g in ctrls:
            if g.backstepping is not None or g.M.shape != M.shape or not np.allclose(g.M, M, rtol=1e-9):
                continue
            loop = output_feedback_loop(g, mats)
            if loop.max_real_pole >= 0.0:
                rows.append(InLoopRow(name, g.name, float("inf"), float("inf"), float("nan"), float("nan")))
                continue
            cl = g.closed_loop()
            vals = []
            for ch in (loop.channel(0, "x"), loop.channel(0, "tau1"), cl.channel("w1", "x"), cl.channel("w1", "tau1")):
                vals.append(hinf_hamiltonian(ch.A, ch.B, ch.C, ch.D).value)
            rows.append(InLoopRow(name, g.name, *vals))
    return rows


def _pm(r: dict, key: str) -> str:
    v = r["ratios"].get(key)
    if v is None:
        return "—"
    return f"{v['mean']:.3f} ± {v['std']:.3f}" if r["n_seeds"] > 1 else f"{v['mean']:.3f}"


def render_in_loop_section(rows: list[InLoopRow]) -> str:
    if not rows:
        return ""
    L = ["## Output feedback: the observer in the loop (5.4.3, (5.71)-(5.72))\n",
         "Linear loop of the design model, the observer and the controller by certainty equivalence "
         "(`dpdesign/outputfeedback.py`; its poles are the controller's and the observer's, checked in the "
         "tests). H-inf norms from the surge disturbance; the ratio is to the first design of each observer; the "
         "state-feedback values are Table 6.2's.\n",
         "| observer | design | w1->x in loop [m/N] | ratio | state feedback | in loop / state | "
         "w1->tau1 in loop | state feedback |",
         "|---|---|---:|---:|---:|---:|---:|---:|"]
    base: dict[str, float] = {}
    for r in rows:
        b = base.setdefault(r.observer, r.hinf_x)
        L.append(f"| {r.observer} | {r.design} | {r.hinf_x:.4g} | {r.hinf_x / b:.3f} | {r.state_hinf_x:.4g} | "
                 f"{r.hinf_x / r.state_hinf_x:.1f} | {r.hinf_tau1:.4g} | {r.state_hinf_tau1:.4g} |")
    L.append("")
    L.append("An observer whose velocity estimate follows a motion driven by an unmodelled force only through "
             "a slow bias loop (the open-loop tunings of 4.4.3, e.g. cs2-imu) lets the wave drift through at low "
             "frequency: the in-loop peak is then many times the state-feedback one and the same for every "
             "design, so acceleration feedback cannot help.  cs2-imu-dp (specs/observers/cs2-imu-dp.yaml: "
             "K_f = 0.7, w_b = 0.5 rad/s, acceleration estimate rolled off at 0.5 rad/s) restores most of the "
             "state-feedback behaviour and the ordering of Table 6.2; it pays with a lower certified observer "
             "r_max (observer table above) and breaks, on purpose, the w_c >= w0 recommendation of 4.4.3.\n")
    return "\n".join(L)


def render_simulation_section(sims: list[SimulationNumbers], figure_name) -> str:
    """``figure_name(sim, file) -> str``: the name the copied figure has in the report folder."""
    if not sims:
        return ""
    L = ["## Closed-loop simulation (`dpdesign simulate`, thesis 6.3 and 7.4.2)\n"]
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
                 f"{i.get('seeds', '?')} seed(s); normalised to {s.baseline} per seed, mean ± standard deviation "
                 "over the seeds.\n")
        variants = i.get("alpha_max_deg") or [None]
        if len(variants) == 1:
            L.append("| design | s_x | thesis | ‖x‖_RMS | thesis | s_τ1 | thesis | ‖τ1‖_RMS | thesis | mean τ1 | thesis |")
            L.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
            for r in s.table:
                th = THESIS_TABLE_63.get(THESIS_ROW.get(r["design"], ""), None)
                cells = []
                for k, (key, _) in enumerate(_T63):
                    cells += [_pm(r, key), f"{th[k]:.2f}" if th else "—"]
                L.append(f"| {r['design']} | " + " | ".join(cells) + " |")
            L.append("")
            absn = {}
            for run in s.runs:
                absn.setdefault(run["design"], []).append((run["indicators"]["x"]["std"],
                                                           run["indicators"]["tau_surge"]["rms"]))
            L.append("Absolute values (mean over seeds): " + "; ".join(
                f"{d}: s_x = {1e3 * np.mean([a for a, _ in v]):.2f} mm, ‖τ1‖_RMS = {np.mean([b for _, b in v]):.3f} N"
                for d, v in absn.items()) + ".\n")
        if s.power:
            L.append("Peak power |ω|³ and energy relative to the alpha_max = 0 deg run of the same design "
                     "(Fig. 7.14-7.15; thesis at 32 deg: main propellers about "
                     f"{100 * THESIS_POWER_32['main propellers']:.0f} %, bow thruster about "
                     f"{100 * THESIS_POWER_32['bow thruster']:.0f} %):\n")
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
