"""``dpdesign campaign``: thousands of closed-loop runs on Dask, resumable, with the capability
summary (:mod:`dpdesign.pipeline.campaign`)."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from dpdesign.cli.common import progress, report_warnings, reports_errors


@reports_errors
def campaign(
    spec: Path = typer.Argument(..., metavar="CAMPAIGN", help="Campaign file (schema: dpdesign.campaign/1)."),
    out: Path = typer.Option(..., "-o", "--out", metavar="DIR", help="Output folder (parts/, results.parquet, "
                             "capability.csv/.md/.png); a rerun into it runs only the unfinished runs."),
    scheduler: str | None = typer.Option(None, "--scheduler", metavar="ADDRESS", help="An existing Dask "
                                            "scheduler (tcp://host:port); default: a local cluster."),
    workers: int = typer.Option(2, "--workers", metavar="N", help="Worker processes of the local cluster."),
    json_: bool = typer.Option(False, "--json", help="Print the capability table and the run counts as JSON."),
):
    """Run every design of the campaign over its grid of wave directions, sea states, currents,
    winds and seeds (batched simulator, tasks on Dask), and write one Parquet row per run and the
    capability summary: the largest H_s meeting the criteria per direction, seed spread, designs overlaid.

    Exit 0; 2 for a bad campaign file, scenario, gain file or option; 3 if some tasks did not
    finish (the finished ones are kept: rerun to finish).
    """
    from dpdesign.core.errors import InputError
    from dpdesign.pipeline.campaign import run_campaign
    from dpdesign.pipeline.inputs import SpecReader, read_campaign

    if workers < 1:
        raise InputError("--workers", None, "a positive number of worker processes", f"{workers}")
    if scheduler is not None and not scheduler.strip():
        raise InputError("--scheduler", None, "a scheduler address such as tcp://host:8786", "an empty string")
    reader = SpecReader()
    read_campaign(spec, reader)               # its warnings (its scenario's, vessel's) before the runs
    listed = report_warnings(reader.warnings)
    res = run_campaign(spec, out, scheduler, workers, progress, reader=reader)
    progress(f"campaign: {res.n_runs} runs ({res.n_found} found, {res.n_tasks_run} task(s) run) in "
             f"{res.wall_s:.1f} s; wrote {len(res.files)} file(s) to {out}")
    if json_:
        typer.echo(json.dumps({"campaign": res.campaign.name, "runs": res.n_runs, "found": res.n_found,
                               "tasks_run": res.n_tasks_run, "wall_s": res.wall_s,
                               "capability": [{"design": r.design, "direction_deg": r.direction_deg,
                                               "hs_limit_median_m": r.median_m, "hs_limit_min_m": r.min_m,
                                               "hs_limit_max_m": r.max_m, "held_at_highest_swept": r.at_top,
                                               "diverged": r.n_diverged, "failed": r.n_failed}
                                              for r in res.capability.rows], "warnings": listed}, indent=2))
