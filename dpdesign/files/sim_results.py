"""Writing results (separate from computing and plotting): one CSV per run with named
columns (``t`` first, then :func:`~.loop._columns`, including the wave elevation ``zeta``),
``metrics.json``, ``table_6_3.csv`` and ``power.csv``, all staged and committed together
through :class:`dpdesign.atomic.AtomicDirWriter` (no partial output)."""

from __future__ import annotations

import io
import json
from dataclasses import asdict
from pathlib import Path

import numpy as np

from dpdesign.core.atomic import AtomicDirWriter
from dpdesign.sim.loop import SimResult
from dpdesign.sim.metrics import TABLE_SIGNALS, NormalisedRow, RunMetrics

METRICS_SCHEMA = "dpdesign.sim-metrics/1"

#: Table 6.3 of the thesis (normalised to PID): s_x, ||x||_RMS, s_tau1, ||tau1||_RMS, mean tau1
THESIS_TABLE_63 = {"PID": (1.0, 1.0, 1.0, 1.0, 1.0), "low AFB": (0.86, 0.86, 0.96, 0.96, 1.04),
                   "high AFB": (0.83, 0.82, 0.99, 0.99, 1.02)}


def csv_text(res: SimResult, every: int = 1) -> str:
    names = ["t"] + list(res.columns)
    data = np.column_stack([res.t] + [res.columns[k] for k in res.columns])[::every]
    buf = io.StringIO()
    buf.write(",".join(names) + "\n")
    np.savetxt(buf, data, delimiter=",", fmt="%.9g")
    return buf.getvalue()


def metrics_document(scenario: str, metrics: list[RunMetrics], table: list[NormalisedRow], baseline: str,
                     power: dict, timings: dict, info: dict | None = None) -> dict:
    """``info``: scenario facts for readers of the file (description, estimator, durations, seeds)."""
    return {"schema": METRICS_SCHEMA, "scenario": scenario, "baseline": baseline, "info": info or {},
            "runs": [asdict(m) for m in metrics],
            "table_6_3": [{"design": r.design, "n_seeds": r.n_seeds,
                           "ratios": {k: {"mean": v[0], "std": v[1]} for k, v in r.ratios.items()}} for r in table],
            "thesis_table_6_3": {k: dict(zip(("s_x", "rms_x", "s_tau1", "rms_tau1", "mean_tau1"), v))
                                 for k, v in THESIS_TABLE_63.items()},
            "power_relative_to_alpha0": power, "timings_s": timings}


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


def write_outputs(out: Path, scenario: str, results: list[SimResult], metrics_doc: dict, table: list[NormalisedRow],
                  csv_every: int = 1, extra: dict[str, bytes] | None = None, csv: bool = True) -> list[Path]:
    with AtomicDirWriter() as w:
        # outputs of an earlier run into the same folder that this run does not rewrite
        # (time series of other designs/seeds, figures) would sit beside the new metrics.json
        w.remove_on_commit(list(out.glob("runs/*.csv")) + list(out.glob("*.png")) + list(out.glob("table_6_3.csv")))
        for r in results if csv else ():
            w.stage_text(out / "runs" / f"{r.label}.csv", csv_text(r, csv_every))
        w.stage_text(out / "metrics.json", json.dumps(metrics_doc, indent=2, allow_nan=True))
        w.stage_text(out / "table_6_3.csv", table_csv(table))
        for name, data in (extra or {}).items():
            w.stage_bytes(out / name, data)
        staged = [p for _, p in w._staged]
    return staged
