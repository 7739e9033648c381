"""Closed-loop sections of the report: ``dpdesign simulate`` results beside thesis Table 6.3 and
Fig. 7.14-7.16, and the linear output-feedback norms of :mod:`dpdesign.outputfeedback`.

Compute only: the simulation numbers are read from the ``metrics.json`` that ``dpdesign
simulate -o DIR`` wrote (schema ``dpdesign.sim-metrics/1``), the figures are copied from the
same folder; the in-loop norms are recomputed from the gain files (Hamiltonian H-inf).
Writing is :func:`dpdesign.report.write_report`.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from dpdesign.core.errors import GainFileError, InputError
from dpdesign.core.validate import Node
from dpdesign.files.gainfile import GainFile
from dpdesign.certify.norms import hinf_hamiltonian
from dpdesign.control.outputfeedback import output_feedback_loop
from dpdesign.sim.estimators import ObserverMatrices, observer_matrices_from_document
from dpdesign.files.sim_results import METRICS_SCHEMA, THESIS_TABLE_63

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


_SAFE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._+-]*$")


def _name(node: Node, what: str) -> str:
    v = node.string()
    if not _SAFE_NAME.match(v):
        raise node.fail(f"a {what} (letters, digits, '.', '_', '+', '-'; no path)", repr(v))
    return v


def load_simulation(folder: str | Path) -> SimulationNumbers:
    """Read and validate ``folder/metrics.json`` (InputError, exit 2, naming the file and key path).

    Every key the report uses is checked here, so rendering cannot fail on a bad document;
    figure names must be plain ``*.png`` names (the report copies them by name)."""
    d = Path(folder)
    p = d / "metrics.json"
    if not p.is_file():
        raise InputError(str(d), None, "a 'dpdesign simulate -o DIR' output folder with metrics.json",
                         "no metrics.json")
    try:
        doc = json.loads(p.read_text())
    except (OSError, ValueError) as exc:
        raise InputError(str(p), None, "a JSON document", f"unreadable ({exc})") from None
    root = Node(doc, str(p), error=InputError)
    if not isinstance(doc, dict):
        raise root.fail("a JSON object")
    if doc.get("schema") != METRICS_SCHEMA:
        raise root.fail(f"'{METRICS_SCHEMA}' (re-run dpdesign simulate)", repr(doc.get("schema")), key="schema")
    scenario = _name(root["scenario"], "scenario name")
    baseline = root["baseline"].string()
    info_n = root["info"]
    if not isinstance(info_n.value, dict):
        raise info_n.fail("a mapping")
    info = dict(info_n.value)
    for key in ("description", "scenario_file", "estimator", "plant"):
        if info_n.has(key):
            info_n[key].string()
    for key in ("duration_s", "analysis_start_s"):
        if info_n.has(key):
            info_n[key].number(nonnegative=True, units="s")
    if info_n.has("seeds"):
        info_n["seeds"].number(positive=True)
    if info_n.has("observer"):
        info_n["observer"].string()
    alphas = [None if a.value is None else a.number(units="deg") for a in info_n["alpha_max_deg"].list(min_len=1)] \
        if info_n.has("alpha_max_deg") else [None]
    info["alpha_max_deg"] = alphas
    figs = []
    for f in (info_n["figures"].list() if info_n.has("figures") else []):
        name = _name(f, "figure file name")
        if not name.endswith(".png"):
            raise f.fail("a .png file name", repr(name))
        if not (d / name).is_file():
            raise f.fail(f"a figure present in {d}", "no such file")
        figs.append(name)
    table = []
    for r in root["table_6_3"].list():
        design = r["design"].string()
        n_seeds = int(r["n_seeds"].number(nonnegative=True))
        ratios = {}
        for k, v in r["ratios"].items():
            ratios[k] = {"mean": v["mean"].number(allow_nan=True), "std": v["std"].number(allow_nan=True)}
        table.append({"design": design, "n_seeds": n_seeds, "ratios": ratios})
    runs = []
    for r in root["runs"].list():
        ind = r["indicators"]
        runs.append({"design": r["design"].string(),
                     "indicators": {"x": {"std": ind["x"]["std"].number(nonnegative=True)},
                                    "tau_surge": {"rms": ind["tau_surge"]["rms"].number(nonnegative=True)}}})
    power = {}
    pn = root.get("power_relative_to_alpha0")
    if pn is not None:
        thrusters = None
        for label, v in pn.items():
            entry = {t: {"peak_power": q["peak_power"].number(allow_nan=True),
                         "energy": q["energy"].number(allow_nan=True)} for t, q in v.items()}
            if thrusters is None:
                thrusters = list(entry)
            elif list(entry) != thrusters:
                raise v.fail(f"the thrusters {thrusters}", f"{list(entry)}")
            power[label] = entry
    return SimulationNumbers(d, scenario, baseline, info, table, power, runs, figs)


@dataclass(frozen=True)
class LoopObserver:
    """An observer gain file prepared for the output-feedback loop: its linear model and the
    design model (M, D, G) it was made for."""

    name: str
    path: str
    mats: ObserverMatrices
    M: np.ndarray
    D: np.ndarray
    G: np.ndarray


def loop_observer(doc: dict, path: str | Path) -> LoopObserver:
    """From a loaded (certificate-verified) observer gain-file document; GainFileError (exit 2)
    naming the key when its vessel model is missing or malformed."""
    v = Node(doc, str(path), error=GainFileError)["vessel"]
    M, D = v["M"].matrix(3, 3), v["D"].matrix(3, 3)
    G = v["G"].matrix(3, 3) if v.has("G") else np.zeros((3, 3))
    return LoopObserver(str(doc.get("name", path)), str(path), observer_matrices_from_document(doc, path), M, D, G)


def _same_model(g: GainFile, o: LoopObserver) -> bool:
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


def in_loop_norms(controllers: list[GainFile], observers: list[LoopObserver],
                  baseline: str | None = None) -> list[InLoopRow]:
    """w1 -> x and w1 -> tau1 H-inf norms with each observer in the loop, for the controllers
    designed on the observer's model (M, D, G equal: the separation of
    :mod:`dpdesign.outputfeedback` needs it); backstepping designs are left out (their law is
    not the linear one away from r = 0).  Rows per observer, the ``baseline`` design first."""
    order = [baseline] + list(THESIS_ROW)
    ctrls = sorted(controllers, key=lambda g: order.index(g.name) if g.name in order else len(order))
    def hinf(ch) -> float:
        return hinf_hamiltonian(ch.A, ch.B, ch.C, ch.D).value

    state: dict[str, tuple[float, float]] = {}   # per design, shared by every observer
    rows = []
    for o in observers:
        for g in ctrls:
            if g.backstepping is not None or not _same_model(g, o):
                continue
            try:
                loop = output_feedback_loop(g, o.mats)
            except ValueError as exc:
                raise InputError(o.path, "state_space", "an observer whose inputs are plant signals and whose "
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
         "(`dpdesign/outputfeedback.py`; its poles are the controller's and the observer's, checked in the "
         "tests). H-inf norms from the surge disturbance w1; the ratio is to the first design of each observer; "
         "the state-feedback columns are the absolute norms of the closed loop (5.50), whose ratios are Table 6.2.\n",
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
             "acceleration gain.  Compare the open-loop tunings of 4.4.3 (cs2-position, cs2-imu) with cs2-imu-dp, "
             "tuned for the loop (`specs/observers/cs2-imu-dp.yaml`); the simulated Table 6.3 is below.\n")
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
                 f"{i.get('seeds', '?')} seed(s)" + (f"; normalised to {s.baseline} per seed, mean ± standard "
                                                     "deviation over the seeds.\n" if len(i.get("alpha_max_deg") or [None]) == 1
                                                     else "; one run per rudder sector width.\n"))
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
