"""``dpdesign simulate``: closed-loop verification runs (issue 6, :mod:`dpdesign.sim`)."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import List, Optional

import typer


def register(app: typer.Typer) -> None:
    """Add the ``simulate`` command to the typer ``app``."""

    @app.command("simulate")
    def simulate_cmd(
        scenario: Path = typer.Argument(..., help="Scenario file (schema: dpdesign.scenario/1)."),
        design: List[Path] = typer.Option(..., "--design", help="Gain file(s) (dpdesign.gains/1); repeatable."),
        seeds: int = typer.Option(1, "--seeds", help="Number of seeds (0..N-1) per design and variant."),
        out: Path = typer.Option(..., "-o", "--out", help="Output folder (runs/*.csv, metrics.json, PNG)."),
        json_: bool = typer.Option(False, "--json", help="Print the normalised Table 6.3 and power ratios as JSON."),
        workers: Optional[int] = typer.Option(None, "--workers", help="Worker processes (default: CPU count)."),
        baseline: Optional[str] = typer.Option(None, "--baseline", help="Design the metrics are normalised to "
                                               "(default: the scenario's output.baseline, else the first design)."),
        no_plots: bool = typer.Option(False, "--no-plots", help="Skip the figures."),
        no_csv: bool = typer.Option(False, "--no-csv", help="Skip the per-run time series (runs/*.csv)."),
    ):
        """Simulate the closed loop of each design in the scenario and write time series, the
        Table 6.3 indicators (normalised to a baseline), power/energy (Fig. 7.15) and plots.

        Exit 0, 2 for a bad scenario, gain file or option (nothing written), 3 if a run diverges.
        """
        from dpdesign.cli import _fail, _progress
        from dpdesign.core.errors import InputError, NumericalError
        from dpdesign.files.gainfile import load_gain_file
        from dpdesign.sim.metrics import power_fractions, run_metrics, table_63
        from dpdesign.files.sim_results import metrics_document, write_outputs
        from dpdesign.sim.runner import run_all, run_matrix
        from dpdesign.sim.scenario import load_scenario

        try:
            if seeds < 1:
                raise InputError("--seeds", None, "a positive number of seeds", f"{seeds}")
            if workers is not None and workers < 1:
                raise InputError("--workers", None, "a positive number of worker processes", f"{workers}")
            scn = load_scenario(scenario)
            tasks = run_matrix(scenario, design, seeds)
            names = [load_gain_file(p).name for p in design]
            if len(set(names)) != len(names):
                raise InputError("--design", None, "gain files with distinct design names", f"{names}")
            base = baseline or scn.baseline or names[0]
            if base not in names:
                if baseline is not None:
                    raise InputError("--baseline", None, f"one of the design names {names}", f"'{baseline}'")
                base = names[0]
            nw = workers or os.cpu_count() or 1
            _progress(f"simulate: {scn.name}: {len(tasks)} run(s) of {scn.duration_s:g} s "
                      f"({len(names)} design(s) x {len(scn.alpha_max_deg)} variant(s) x {seeds} seed(s)) "
                      f"on {min(nw, len(tasks))} process(es)")
            t0 = time.perf_counter()

            def done(i, n, res):
                el = time.perf_counter() - t0
                _progress(f"simulate: [{i}/{n}] {res.label} done, {el:.1f} s elapsed, "
                          f"{sum(res.timings.values()):.1f} s in the run")

            try:
                results = run_all(tasks, nw, done)
            except FloatingPointError as exc:
                raise NumericalError(str(exc)) from None
            metrics = [run_metrics(r, scn.analysis_start_s) for r in results]
            table = table_63(metrics, base)
            pw = power_fractions(metrics, 0.0) if 0.0 in scn.alpha_max_deg else {}
            timings = {r.label: r.timings for r in results}
            extra = {}
            if not no_plots:
                from dpdesign.sim.plots import fig_performance, fig_thrust, fig_thrusters, fig_time_series

                first = {}
                for r in results:
                    first.setdefault((r.design, r.alpha_max_deg), r)
                for (d, a), r in first.items():
                    if r.seed == 0:
                        t_end = r.t[-1]
                        window = (max(scn.analysis_start_s, t_end - 120.0), t_end)
                        extra[f"timeseries-{r.label}.png"] = fig_time_series(r, window)
                        extra[f"thrust-{r.label}.png"] = fig_thrust(r, window)
                rows = []
                for d in names:
                    ms = [m for m in metrics if m.design == d]
                    rows.append((d, float(sum(m.indicators["x"].std for m in ms) / len(ms)),
                                 float(sum(m.indicators["y"].std for m in ms) / len(ms)),
                                 float(sum(m.indicators["tau_surge"].rms for m in ms) / len(ms)),
                                 float(sum(m.indicators["tau_sway"].rms for m in ms) / len(ms))))
                extra["performance.png"] = fig_performance(rows)
                if results[0].thrusters:
                    for d in names:
                        rs = [r for r in results if r.design == d and r.seed == 0]
                        extra[f"thrusters-{d}.png"] = fig_thrusters(rs)
            info = {"description": scn.description, "scenario_file": str(scenario), "estimator": scn.estimator,
                    "observer": (str(scn.observer_spec or scn.observer_gains) if scn.estimator != "perfect" else None),
                    "plant": scn.plant_kind, "duration_s": scn.duration_s, "analysis_start_s": scn.analysis_start_s,
                    "seeds": seeds, "designs": names, "alpha_max_deg": list(scn.alpha_max_deg),
                    "figures": sorted(extra)}
            doc = metrics_document(scn.name, metrics, table, base, pw, timings, info)
            files = write_outputs(out, scn.name, results, doc, table, scn.csv_every, extra, csv=not no_csv)
            _progress(f"simulate: wrote {len(files)} file(s) to {out} in {time.perf_counter() - t0:.1f} s")
            if json_:
                typer.echo(json.dumps({"scenario": scn.name, "baseline": base,
                                       "table_6_3": doc["table_6_3"], "power_relative_to_alpha0": pw,
                                       "runs": [{"label": m.label, "peak_power": m.peak_power, "energy": m.energy,
                                                 "s_x": m.indicators["x"].std, "rms_tau1": m.indicators["tau_surge"].rms}
                                                for m in metrics]}, indent=2))
        except typer.Exit:
            raise
        except Exception as exc:  # noqa: BLE001 - mapped to exit codes
            _fail(exc)
