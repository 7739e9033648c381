"""Simulation pipeline of ``dpdesign simulate``: the runs of a scenario for several designs and
seeds (:mod:`dpdesign.sim.runner`), their metrics (Table 6.3, Fig. 7.15), the figures, and the
``metrics.json`` document (schema ``dpdesign.sim-metrics/1``).  Parsing and writing are the
caller's (:mod:`dpdesign.files.scenario_spec`, :mod:`dpdesign.files.sim_results`)."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from dpdesign.control.law import ControlLaw
from dpdesign.core.diagnostics import SpecWarning, WarningCode
from dpdesign.core.errors import InputError, NumericalError
from dpdesign.files.sim_results import METRICS_SCHEMA
from dpdesign.report.reproduction import thesis_design
from dpdesign.report.thesis import TABLE_63_COLUMNS, THESIS_TABLE_63
from dpdesign.sim.devices import limit_violations
from dpdesign.sim.loop import SimResult
from dpdesign.sim.metrics import NormalisedRow, RunMetrics, power_fractions, run_metrics, table_63
from dpdesign.sim.runner import run_all, run_matrix
from dpdesign.sim.scenario import Scenario


@dataclass
class Simulation:
    """The runs of one ``dpdesign simulate`` call and what is computed from them."""

    scenario: Scenario
    names: list[str]
    baseline: str
    results: list[SimResult]
    metrics: list[RunMetrics]
    table: list[NormalisedRow]
    power: dict
    figures: dict[str, bytes] = field(default_factory=dict)
    document: dict = field(default_factory=dict)
    #: the gain files' sampled-data certificates against the scenario's control period (:func:`sampled_warnings`)
    warnings: tuple[SpecWarning, ...] = ()


def choose_baseline(names: list[str], requested: str | None, scenario_default: str | None) -> str:
    """The design the metrics are normalised to: ``requested`` (must be one of ``names``), else
    the scenario's ``output.baseline`` when it is one of them, else the first design."""
    base = requested or scenario_default or names[0]
    if base not in names:
        if requested is not None:
            raise InputError("--baseline", None, f"one of the design names {names}", f"'{requested}'")
        base = names[0]
    return base


def metrics_document(scenario: str, metrics: list[RunMetrics], table: list[NormalisedRow], baseline: str,
                     power: dict, timings: dict, info: dict) -> dict:
    """``metrics.json``; ``info``: scenario facts for its readers (description, estimator,
    durations, seeds, designs, figures)."""
    return {"schema": METRICS_SCHEMA, "scenario": scenario, "baseline": baseline, "info": info,
            "runs": [asdict(m) for m in metrics],
            "table_6_3": [{"design": r.design, "n_seeds": r.n_seeds,
                           "ratios": {k: {"mean": v[0], "std": v[1]} for k, v in r.ratios.items()}} for r in table],
            **({"thesis_table_6_3": {k: dict(zip(TABLE_63_COLUMNS, v)) for k, v in THESIS_TABLE_63.items()}}
               if info.get("reproduces") == "thesis-table-6.3" else {}),
            "power_relative_to_alpha0": power, "timings_s": timings}


def actuation_facts(scn: Scenario) -> dict:
    """How the thrust was produced, for the report and ``metrics.json``: ideal force, or the
    vessel's named thrusters with their limits and losses, the allocation, the failure events."""
    v = scn.vessel
    if scn.allocation.kind == "ideal":
        return {"kind": "ideal", "text": "ideal force: the plant receives the commanded tau_c exactly (no thrusters)"}
    if all(t.thrust_level for t in v.thrusters):
        alloc = ("constrained per-step allocation over extended thrust (thrust and azimuth-rate windows, "
                 "sectors, power caps, losses; yaw first when the demand cannot be met)")
    else:
        alloc = "the sector algorithm of thesis chapter 7 with the rudder selection of 7.4.2"
    devs = []
    for t in v.thrusters:
        if t.thrust_level:
            d = f"{t.name} ({t.type}, {t.thrust_cap_N / 1e3:.0f} kN"
            if t.reverse_cap_N > 0:
                d += f" / {t.reverse_cap_N / 1e3:.0f} kN reverse"
            if np.isfinite(t.max_power_kW):
                d += f", {t.max_power_kW:.0f} kW"
            if t.efficiency != 1.0 or t.angle_efficiency is not None or t.speed_efficiency is not None:
                d += ", losses"
            if t.type == "azimuth" and not t.fully_rotatable:
                d += ", restricted sectors"
            devs.append(d + ")")
        else:
            devs.append(f"{t.name} ({t.type}, shaft speed <= {t.max_shaft_speed_hz:g} rev/s)")
    events = [f"{e.target} ({', '.join(e.thrusters)}) fails ({e.mode.value}) at {e.time_s:g} s, "
              f"known to the allocation after {e.detection_delay_s:g} s" for e in scn.events]
    text = f"thrusters of {Path(str(v.source)).name}: " + "; ".join(devs) + f"; allocation: {alloc}"
    if events:
        text += "; failures: " + "; ".join(events)
    return {"kind": "thrusters", "text": text, "thrusters": [t.name for t in v.thrusters], "events": events}


def device_limit_check(scn: Scenario, results: list[SimResult]) -> dict:
    """Every run's thrust-level devices against their limits, from the recorded series
    (:func:`~dpdesign.sim.devices.limit_violations`): thrust, utilisation, thrust and azimuth
    rates, pod sectors, no thrust in a forbidden direction."""
    thr = scn.vessel.thrusters
    if scn.allocation.kind == "ideal" or not thr or not all(t.thrust_level for t in thr):
        return {"checked": False}
    out = [f"{r.label}: {v}" for r in results for v in limit_violations(r.t, r.columns, thr, scn.events)]
    return {"checked": True, "runs": len(results), "violations": out}


def set_point_events(scn: Scenario) -> list[float]:
    """Times at which the set-point moves away from the first one (a step or ramp of the scenario)."""
    out, prev = [], (0.0, 0.0, 0.0)      # the trajectory starts at eta = 0 (control.reference)
    for sp in sorted(scn.reference.setpoints, key=lambda s: s.time_s):
        if tuple(sp.eta) != prev:
            out.append(sp.time_s)
        prev = tuple(sp.eta)
    return out


def time_window(scn: Scenario, t_end: float) -> tuple[float, float]:
    """The time-series window: from just before the first set-point change to the end when the
    scenario has one (the event must be on screen), else the last 120 s of the analysed window
    (station keeping, as thesis Fig. 6.4-6.6)."""
    events = set_point_events(scn)
    if events:
        t0 = min(events)
        return (max(0.0, t0 - 0.1 * (t_end - t0)), t_end)
    return (max(scn.analysis_start_s, t_end - 120.0), t_end)


def simulation_figures(scn: Scenario, names: list[str], results: list[SimResult],
                       metrics: list[RunMetrics]) -> dict[str, bytes]:
    """Fig. 6.4-6.8-style time series, thrust and performance figures, and per design the
    thrusters of Fig. 7.11-7.16 (file name -> PNG)."""
    from dpdesign.sim.plots import fig_devices, fig_failure, fig_performance, fig_thrust, fig_thrusters, fig_time_series

    extra = {}
    first = {}
    # the thesis figures each figure reproduces, for a scenario that reproduces a thesis result
    cites = {"thesis-table-6.3": {"ts": "Fig. 6.4-6.6", "thrust": "Fig. 6.7", "perf": "Fig. 6.8", "thr": None},
             "thesis-fig-7.14": {"ts": "Fig. 7.10", "thrust": None, "perf": None, "thr": "Fig. 7.11-7.16"}}
    cite = cites.get(scn.reproduces or "", {"ts": None, "thrust": None, "perf": None, "thr": None})
    for r in results:
        first.setdefault((r.design, r.alpha_max_deg), r)
    events = set_point_events(scn)
    for r in first.values():
        if r.seed == 0:
            window = time_window(scn, float(r.t[-1]))
            extra[f"timeseries-{r.label}.png"] = fig_time_series(r, window, cite["ts"])
            extra[f"thrust-{r.label}.png"] = fig_thrust(r, window, cite["thrust"])
    rows = []
    for d in names:
        ms = [m for m in metrics if m.design == d]
        rows.append((d, float(sum(m.indicators["x"].std for m in ms) / len(ms)),
                     float(sum(m.indicators["y"].std for m in ms) / len(ms)),
                     float(sum(m.indicators["tau_surge"].rms for m in ms) / len(ms)),
                     float(sum(m.indicators["tau_sway"].rms for m in ms) / len(ms))))
    extra["performance.png"] = fig_performance(rows, ellipses=not events, cite=cite["perf"])
    thrust_level = results[0].thrusters and all(t.thrust_level for t in scn.vessel.thrusters)
    if thrust_level:
        for r in first.values():
            if r.seed == 0:
                extra[f"thrusters-{r.label}.png"] = fig_devices(r, scn.vessel.thrusters, scn.events)
                if scn.events:
                    extra[f"failure-{r.label}.png"] = fig_failure(r, scn.events)
    elif results[0].thrusters:
        for d in names:
            rs = [r for r in results if r.design == d and r.seed == 0]
            extra[f"thrusters-{d}.png"] = fig_thrusters(rs, cite=cite["thr"])
    return extra


def control_period_s(scn: Scenario) -> float:
    """The scenario's control period T_c (its base step times the steps per control update)."""
    return scn.timing.step_s * scn.timing.control_every


def sampled_warnings(scn: Scenario, laws: Sequence[ControlLaw]) -> tuple[SpecWarning, ...]:
    """A warning per gain file whose ``sampled_data`` certificate (:mod:`dpdesign.files.sampled_section`)
    does not cover the scenario's control period T_c: T_c above T_max at the vessel's yaw-rate limit (the
    sampled loop is not certified up to that limit), or an ``imu`` acceleration input that the certificate
    does not model.  Gain files without the section give none.  T_max at the reported r_max gives no
    warning: that r_max is the edge of the continuous loop's certificate, where no positive period is
    certified (0 for every shipped design), so it would warn for every scenario; the report and ``synth``
    say so instead."""
    T_c = control_period_s(scn)
    out = []
    for law in laws:
        sec = getattr(law, "sampled", None)
        if sec is None:
            continue
        f = str(law.path) if law.path is not None else None
        lim = sec.at_yaw_rate_limit
        if lim is not None and not (lim.certified and T_c <= lim.T_max_s):
            out.append(SpecWarning(
                WarningCode.SAMPLED_PERIOD, f, "sampled_data.at_yaw_rate_limit.T_max_s", f"{lim.T_max_s:.4g} s",
                f"the scenario's control period T_c = {T_c:.4g} s exceeds T_max = {lim.T_max_s:.4g} s of the "
                f"sampled-data certificate at the vessel's yaw-rate limit {np.rad2deg(lim.r_rad_s):.4g} deg/s: the "
                f"loop the simulator runs is not certified up to that yaw rate",
                "run the controller faster (timing.control_rate_hz) or retune it"))
        if scn.controller.acceleration_input == "imu" and law.filter.n_a:
            out.append(SpecWarning(
                WarningCode.SAMPLED_PERIOD, f, "sampled_data.scope", "acceleration_input: imu",
                "the sampled-data certificate models the acceleration estimate of the new period "
                "(acceleration_input: estimate); the scenario feeds the filter the IMU's, sampled before tau_k acts",
                "use acceleration_input: estimate for the certified loop"))
    return tuple(out)


def simulate_designs(scn: Scenario, laws: list[ControlLaw], seeds: int, workers: int, baseline: str | None,
                     plots: bool, scenario_file: str, progress: Callable[[str], None],
                     run_timeout_s: float | None = None) -> Simulation:
    """Run every design x allocation variant x seed of ``scn`` on ``workers`` processes,
    compute the metrics normalised to the baseline, the figures (``plots``) and the document."""
    tasks = run_matrix(scn, laws, seeds, run_timeout_s)
    names = [law.name for law in laws]
    if len(set(names)) != len(names):
        raise InputError("--design", None, "gain files with distinct design names", f"{names}")
    base = choose_baseline(names, baseline, scn.output.baseline)
    alphas = scn.allocation.alpha_max_deg
    progress(f"simulate: {scn.name}: {len(tasks)} run(s) of {scn.duration_s:g} s "
             f"({len(names)} design(s) x {len(alphas)} variant(s) x {seeds} seed(s)) "
             f"on {min(workers, len(tasks))} process(es)")
    t0 = time.perf_counter()

    def done(i, n, res):
        progress(f"simulate: [{i}/{n}] {res.label} done, {time.perf_counter() - t0:.1f} s elapsed, "
                 f"{sum(res.timings.values()):.1f} s in the run")

    try:
        results = run_all(tasks, workers, done)
    except FloatingPointError as exc:
        raise NumericalError(str(exc)) from None
    metrics = [run_metrics(r, scn.analysis_start_s, scn.events) for r in results]
    limits = device_limit_check(scn, results)
    for v in limits.get("violations", ()):
        progress(f"simulate: WARNING: {v}")
    table = table_63(metrics, base)
    pw = power_fractions(metrics, 0.0) if 0.0 in alphas else {}
    figures = simulation_figures(scn, names, results, metrics) if plots else {}
    est = scn.estimator
    info = {"description": scn.description, "scenario_file": scenario_file, "estimator": est.kind,
            "observer": str(est.source) if est.kind != "perfect" else None,
            "plant": scn.plant.kind, "duration_s": scn.duration_s, "analysis_start_s": scn.analysis_start_s,
            "control_period_s": control_period_s(scn),
            "seeds": seeds, "designs": names, "alpha_max_deg": list(alphas), "figures": sorted(figures),
            "reproduces": scn.reproduces, "actuation": actuation_facts(scn), "device_limits": limits,
            "thesis_designs": {law.name: thesis_design(law) for law in laws if thesis_design(law)}}
    doc = metrics_document(scn.name, metrics, table, base, pw, {r.label: r.timings for r in results}, info)
    return Simulation(scn, names, base, results, metrics, table, pw, figures, doc)


def simulate_to_folder(scenario: Path, designs: list[Path], seeds: int, out: Path, workers: int,
                       baseline: str | None, plots: bool, csv: bool, progress: Callable[[str], None],
                       run_timeout_s: float | None = None, reader=None,
                       on_warnings: Callable[[tuple[SpecWarning, ...]], None] | None = None,
                       ) -> tuple[Simulation, list[Path]]:
    """Read the scenario and the gain files, run :func:`simulate_designs` and write its outputs
    to ``out`` (all or nothing); shared by ``dpdesign simulate`` and ``dpdesign build``.  The gain files'
    :func:`sampled_warnings` go to ``on_warnings`` before the runs (which may raise, e.g. ``--strict``)
    and into the result's ``warnings``."""
    from dpdesign.files.gainfile import load_gain_file
    from dpdesign.files.sim_results import write_outputs
    from dpdesign.pipeline.inputs import read_scenario

    scn = read_scenario(scenario, reader)
    laws = [load_gain_file(p) for p in designs]
    warned = sampled_warnings(scn, laws)
    if on_warnings is not None:
        on_warnings(warned)
    sim = simulate_designs(scn, laws, seeds, workers, baseline, plots, str(scenario), progress, run_timeout_s)
    sim.warnings = warned
    files = write_outputs(out, sim.results, sim.document, sim.table, scn.output.csv_every, sim.figures, csv=csv)
    return sim, files
