"""``dpdesign simulate``: closed-loop verification runs (:mod:`dpdesign.pipeline.simulate`)."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import typer

from dpdesign.cli.common import progress, report_warnings, reports_errors


@reports_errors
def simulate(
    scenario: Path = typer.Argument(..., metavar="SCENARIO", help="Scenario file (schema: dpdesign.scenario/1)."),
    design: list[Path] = typer.Option(..., "--design", metavar="GAINFILE",
                                      help="Gain file(s) (dpdesign.gains/1); repeatable."),
    seeds: int = typer.Option(1, "--seeds", metavar="N", help="Number of seeds (0..N-1) per design and variant."),
    out: Path = typer.Option(..., "-o", "--out", metavar="DIR", help="Output folder (runs/*.csv, metrics.json, PNG)."),
    json_: bool = typer.Option(False, "--json", help="Print the normalised Table 6.3 and power ratios as JSON."),
    workers: int | None = typer.Option(None, "--workers", metavar="N", help="Worker processes (default: CPU count)."),
    baseline: str | None = typer.Option(None, "--baseline", metavar="NAME", help="Design the metrics are normalised to "
                                           "(default: the scenario's output.baseline, else the first design)."),
    no_plots: bool = typer.Option(False, "--no-plots", help="Skip the figures."),
    no_csv: bool = typer.Option(False, "--no-csv", help="Skip the per-run time series (runs/*.csv)."),
    run_timeout: float | None = typer.Option(None, "--run-timeout", metavar="S",
                                             help="Stop (exit 3, nothing written) when "
                                                  "one run takes longer than this many seconds of wall time."),
):
    """Simulate the closed loop of each design in the scenario and write time series, the
    Table 6.3 indicators (normalised to a baseline), power/energy (Fig. 7.15) and plots.

    Exit 0, 2 for a bad scenario, gain file or option (nothing written), 3 if a run diverges.
    """
    from dpdesign.core.atomic import AtomicDirWriter
    from dpdesign.core.errors import InputError
    from dpdesign.pipeline.inputs import SpecReader, read_scenario
    from dpdesign.pipeline.simulate import simulate_to_folder

    if seeds < 1:
        raise InputError("--seeds", None, "a positive number of seeds", f"{seeds}")
    if workers is not None and workers < 1:
        raise InputError("--workers", None, "a positive number of worker processes", f"{workers}")
    if run_timeout is not None and not run_timeout > 0:
        raise InputError("--run-timeout", None, "a positive number of seconds", f"{run_timeout}")
    AtomicDirWriter(out).check_target(out / "metrics.json")   # an unusable folder refused before the runs
    t0 = time.perf_counter()
    reader = SpecReader()
    read_scenario(scenario, reader)           # its warnings (and its vessel's) before the runs
    listed = report_warnings(reader.warnings)
    sim, files = simulate_to_folder(scenario, design, seeds, out, workers or os.cpu_count() or 1, baseline,
                                    not no_plots, not no_csv, progress, run_timeout, reader=reader,
                                    on_warnings=lambda ws: listed.extend(report_warnings(ws)))
    scn = sim.scenario
    progress(f"simulate: wrote {len(files)} file(s) to {out} in {time.perf_counter() - t0:.1f} s")
    if json_:
        typer.echo(json.dumps({"scenario": scn.name, "baseline": sim.baseline,
                               "table_6_3": sim.document["table_6_3"], "power_relative_to_alpha0": sim.power,
                               "runs": [{"label": m.label, "peak_power": m.peak_power, "energy": m.energy,
                                         "s_x": m.indicators["x"].std, "rms_tau1": m.indicators["tau_surge"].rms}
                                        for m in sim.metrics], "warnings": listed}, indent=2))
