"""The files of ``dpdesign simulate -o DIR``: written (one CSV per run with named columns,
``t`` first and the wave elevation ``zeta`` among them; ``metrics.json``; ``table_6_3.csv``;
figures), all staged and committed together through
:class:`dpdesign.core.atomic.AtomicDirWriter` (no partial output), and read back
(:func:`load_simulation`, every key the report uses validated).
"""

from __future__ import annotations

import io
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from dpdesign.core.atomic import AtomicDirWriter
from dpdesign.core.documents import DocumentLimitError, safe_json
from dpdesign.core.errors import InputError
from dpdesign.core.validate import Node, read_input_bytes, safe_name
from dpdesign.sim.loop import SimResult
from dpdesign.sim.metrics import TABLE_SIGNALS, NormalisedRow

METRICS_SCHEMA = "dpdesign.sim-metrics/1"

def csv_text(res: SimResult, every: int = 1) -> str:
    names = ["t"] + list(res.columns)
    data = np.column_stack([res.t] + [res.columns[k] for k in res.columns])[::every]
    buf = io.StringIO()
    buf.write(",".join(names) + "\n")
    np.savetxt(buf, data, delimiter=",", fmt="%.9g")
    return buf.getvalue()


def table_csv(table: list[NormalisedRow]) -> str:
    keys = [f"{q}_{s}" for s in TABLE_SIGNALS for q in ("s", "rms", "mean")]
    lines = ["design,n_seeds," + ",".join(f"{k},{k}_std" for k in keys)]
    for r in table:
        vals = []
        for k in keys:
            m, sd = r.ratios.get(k, (float("nan"), float("nan")))
            vals += [f"{m:.6g}", f"{sd:.6g}"]
        lines.append(f"{r.design},{r.n_seeds}," + ",".join(vals))
    return "\n".join(lines) + "\n"


def write_outputs(out: Path, results: list[SimResult], metrics_doc: dict, table: list[NormalisedRow],
                  csv_every: int = 1, extra: dict[str, bytes] | None = None, csv: bool = True) -> list[Path]:
    # owner "simulate": the outputs of an earlier run into the same folder that this run does not
    # rewrite (time series of other designs or seeds, figures) are removed, and nothing else
    with AtomicDirWriter(out, owner="simulate") as w:
        for r in results if csv else ():
            w.stage_text(out / "runs" / f"{r.label}.csv", csv_text(r, csv_every))
        w.stage_text(out / "metrics.json", json.dumps(metrics_doc, indent=2, allow_nan=True))
        w.stage_text(out / "table_6_3.csv", table_csv(table))
        for name, data in (extra or {}).items():
            w.stage_bytes(out / name, data)
        staged = w.staged
    return staged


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
    """Read and validate ``folder/metrics.json`` (InputError, exit 2, naming the file and key path).

    Every key the report uses is checked here, so rendering cannot fail on a bad document;
    figure names must be plain ``*.png`` names (the report copies them by name)."""
    d = Path(folder)
    p = d / "metrics.json"
    if not p.is_file():
        raise InputError(str(d), None, "a 'dpdesign simulate -o DIR' output folder with metrics.json",
                         "no metrics.json")
    raw = read_input_bytes(p, InputError, "metrics.json")
    try:
        doc = safe_json(raw.decode("utf-8"))
    except DocumentLimitError as exc:
        raise InputError(str(p), None, exc.expected, exc.found) from None
    except ValueError as exc:
        raise InputError(str(p), None, "a JSON document", f"unreadable ({exc})") from None
    root = Node(doc, str(p), error=InputError)
    if not isinstance(doc, dict):
        raise root.fail("a JSON object")
    if doc.get("schema") != METRICS_SCHEMA:
        raise root.fail(f"'{METRICS_SCHEMA}' (re-run dpdesign simulate)", repr(doc.get("schema")), key="schema")
    scenario = safe_name(root["scenario"], "scenario name")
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
    if info_n.has("control_period_s"):
        info_n["control_period_s"].number(positive=True, units="s")
    if info_n.has("designs"):
        [x.string() for x in info_n["designs"].list()]
    if info_n.has("seeds"):
        info_n["seeds"].number(positive=True)
    if info_n.has("observer"):
        info_n["observer"].string()
    alphas = [None if a.value is None else a.number(units="deg") for a in info_n["alpha_max_deg"].list(min_len=1)] \
        if info_n.has("alpha_max_deg") else [None]
    info["alpha_max_deg"] = alphas
    figs = []
    for f in (info_n["figures"].list() if info_n.has("figures") else []):
        name = safe_name(f, "figure file name")
        if not name.endswith(".png"):
            raise f.fail("a .png file name", repr(name))
        if not (d / name).is_file():
            raise f.fail(f"a figure present in {d}", "no such file")
        figs.append(name)
    table = []
    for r in root["table_6_3"].list():
        design = r["design"].string()
        n_seeds = r["n_seeds"].integer(minimum=0)
        ratios = {}
        for k, v in r["ratios"].items():
            ratios[k] = {"mean": v["mean"].number(allow_nan=True), "std": v["std"].number(allow_nan=True)}
        table.append({"design": design, "n_seeds": n_seeds, "ratios": ratios})
    runs = []
    for r in root["runs"].list():
        ind = r["indicators"]
        run: dict[str, Any]
        run = {"design": r["design"].string(),
               "label": r["label"].string() if r.has("label") else r["design"].string(),
               "indicators": {"x": {"std": ind["x"]["std"].number(nonnegative=True)},
                              "tau_surge": {"rms": ind["tau_surge"]["rms"].number(nonnegative=True)}},
               "power_unit": r["power_unit"].string() if r.has("power_unit") else "(rev/s)^3",
               "peak_power": ({t: q.number(nonnegative=True, allow_nan=True) for t, q in r["peak_power"].items()}
                              if r.has("peak_power") else {}),
               "failures": []}
        for f in (r["failures"].list() if r.has("failures") else []):
            run["failures"].append({
                "time_s": f["time_s"].number(nonnegative=True), "fail": f["fail"].string(),
                "mode": f["mode"].string(), "detection_delay_s": f["detection_delay_s"].number(nonnegative=True),
                "return_radius_m": f["return_radius_m"].number(positive=True),
                "max_offset_m": f["max_offset_m"].number(nonnegative=True),
                "max_heading_err_deg": f["max_heading_err_deg"].number(nonnegative=True),
                "return_s": None if f["return_s"].value is None else f["return_s"].number(nonnegative=True),
                "peak_power_after": {t: q.number(allow_nan=True) for t, q in f["peak_power_after"].items()}})
        runs.append(run)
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
