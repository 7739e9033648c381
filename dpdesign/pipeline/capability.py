"""``dpdesign capability``: the quasi-static DP capability of a vessel, intact and after failures
(:mod:`dpdesign.allocation.static_capability`), written with its table, document, figures and
section (:mod:`dpdesign.report.static_capability`) into one folder, all or nothing.

With a campaign folder (``dpdesign campaign -o DIR`` of a campaign over Beaufort environments of
the same vessel) the static-vs-dynamic figure puts the time-domain envelope of each design beside
the static one.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dpdesign.allocation.static_capability import Alignment, StaticCapability, quasi_static_capability
from dpdesign.core.atomic import AtomicDirWriter
from dpdesign.core.errors import InputError
from dpdesign.files.beaufort_spec import SHIPPED_TABLE, load_beaufort
from dpdesign.files.campaign_results import RESULTS_FILE, parquet_bytes, read_table
from dpdesign.files.vessel_spec import load_vessel
from dpdesign.modelling.beaufort import BeaufortTable
from dpdesign.report.capability import capability, criteria_from_meta
from dpdesign.report.static_capability import (
    capability_csv,
    capability_document,
    capability_rows,
    fig_polar,
    fig_static_vs_dynamic,
    fig_utilisation,
    render_static_capability,
)


@dataclass(frozen=True)
class CapabilityOutcome:
    analysis: StaticCapability
    table: BeaufortTable
    document: dict
    files: tuple[Path, ...]
    wall_s: float


def dynamic_envelope(folder: Path, table: BeaufortTable) -> dict[str, list[tuple[float, float]]]:
    """Per design (and failure case) of a campaign folder, the time-domain limit per direction as a
    wind speed: the campaign's largest H_s held mapped to the Beaufort row of that H_s (the campaign
    must sweep the table's environments: ``axes.beaufort``)."""
    path = Path(folder) / RESULTS_FILE
    rows, meta = read_table(path)
    if not rows:
        raise InputError(str(path), None, "a campaign's results with runs", "no rows")
    cap = capability(rows, criteria_from_meta(meta))
    hs_to_v = {round(r.Hs_m, 9): r.wind_speed_m_s for r in table.rows}
    out: dict[str, list[tuple[float, float]]] = {}
    for r in cap.rows:
        v = hs_to_v.get(round(r.median_m, 9))
        if v is None and r.median_m == 0.0:
            v = 0.0
        if v is None:
            raise InputError(str(path), None, f"a campaign over the environments of the Beaufort table {table.name} "
                             "(axes.beaufort)", f"H_s {r.median_m:g} m, not a row of the table")
        out.setdefault(r.design, []).append((r.direction_deg, v))
    return out


def run_capability(vessel_path: Path, out: Path, table_path: Path | None = None,
                   failures: tuple[str, ...] | None = None, step_deg: float = 10.0, margin: float = 0.0,
                   align: Alignment = Alignment(), campaigns: tuple[Path, ...] = ()) -> CapabilityOutcome:
    """Analyse, render and write (module docstring)."""
    if not 0.0 < step_deg <= 90.0 or abs(360.0 / step_deg - round(360.0 / step_deg)) > 1e-9:
        raise InputError("--directions", None, "a step in (0, 90] deg that divides 360", f"{step_deg:g}")
    if not 0.0 <= margin < 1.0:
        raise InputError("--margin", None, "a dynamic allowance in [0, 1)", f"{margin:g}")
    t0 = time.perf_counter()
    vessel = load_vessel(vessel_path)
    table = load_beaufort(table_path or SHIPPED_TABLE)
    if not vessel.thrusters:
        raise InputError(str(vessel_path), "thrusters", "thrusters for the static balance", "none")
    dyn = {}
    for c in campaigns:
        for k, v in dynamic_envelope(c, table).items():
            dyn[k if len(campaigns) == 1 else f"{Path(c).name}: {k}"] = v
    dirs = np.arange(0.0, 360.0, step_deg)
    cap = quasi_static_capability(vessel, table, dirs, failures, margin, align)
    doc = capability_document(cap, table)
    # no wall time in the document: it is a committed output of `dpdesign build`, which writes the same bytes
    # on every machine (the time is the outcome's wall_s and the CLI's progress line)
    figs = {"polar": "capability-polar.png", "utilisation": "capability-utilisation.png"}
    data = {"capability-polar.png": fig_polar(cap, table), "capability-utilisation.png": fig_utilisation(cap)}
    if dyn:
        figs["static_vs_dynamic"] = "capability-static-vs-dynamic.png"
        data["capability-static-vs-dynamic.png"] = fig_static_vs_dynamic(cap, table, dyn)
        doc["dynamic"] = {k: [{"direction_deg": d, "wind_speed_m_s": v} for d, v in pts] for k, pts in dyn.items()}
    md = render_static_capability(cap, table, figs, level=1)
    out = Path(out)
    with AtomicDirWriter(out, owner="capability") as w:
        w.stage_text(out / "capability.json", json.dumps(doc, indent=1, allow_nan=True))
        w.stage_text(out / "capability.csv", capability_csv(cap))
        w.stage_text(out / "capability.md", md)
        for name, b in data.items():
            w.stage_bytes(out / name, b)
        if dyn:     # beside a campaign's results.parquet: the static points as Parquet too
            w.stage_bytes(out / "capability.parquet", parquet_bytes(capability_rows(cap), {"schema": doc["schema"]}))
        staged = tuple(w.staged)
    return CapabilityOutcome(cap, table, doc, staged, time.perf_counter() - t0)
