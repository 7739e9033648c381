"""``dpdesign capability``: the quasi-static DP capability of a vessel, intact and after failures
(:mod:`dpdesign.pipeline.capability`)."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from dpdesign.cli.common import progress, report_warnings, reports_errors


@reports_errors
def capability(
    vessel: Path = typer.Argument(..., metavar="VESSEL", help="Vessel spec with thrust-level thrusters and an "
                                  "environment section (wind, current, wave-drift tables)."),
    out: Path = typer.Option(Path("capability"), "-o", "--out", metavar="DIR",
                             help="Output folder: capability.json/.csv/.md and the figures."),
    failures: list[str] | None = typer.Option(None, "--failures", metavar="all|GROUP|THRUSTER",
                                                 help="Failure cases besides intact: 'all' (default: every "
                                                      "redundancy group), or group / thruster names (repeat)."),
    directions: float = typer.Option(10.0, "--directions", metavar="STEP", help="Direction step, deg (0 to 360)."),
    table: Path | None = typer.Option(None, "--beaufort", metavar="TABLE", help="Beaufort table "
                                         "(schema dpdesign.beaufort/1); default specs/environments/beaufort-wmo.yaml."),
    margin: float = typer.Option(0.0, "--margin", metavar="F", help="Dynamic allowance: the thrusters must "
                                 "balance (1 + F) times the mean load."),
    wind_offset: float = typer.Option(0.0, "--wind-offset", metavar="DEG", help="Wind direction relative to the "
                                      "waves (0: collinear)."),
    current_offset: float = typer.Option(0.0, "--current-offset", metavar="DEG", help="Current direction relative "
                                         "to the waves (0: collinear)."),
    campaign: list[Path] | None = typer.Option(None, "--campaign", metavar="DIR", help="A dpdesign campaign "
                                                  "folder over the table's Beaufort environments: its time-domain "
                                                  "envelope is drawn beside the static one."),
    json_: bool = typer.Option(False, "--json", help="Print every number of the analysis as JSON."),
):
    """Per environment direction, the largest Beaufort environment (wind, waves and current, collinear
    by default) whose mean load the thrusters can balance, intact and after each failure case: the
    limiting wind speed, the Beaufort number held, what binds, each thruster's utilisation; a DP
    capability polar plot. Quasi-static (DNV-ST-0111 level 1/2 style), not a class approval.

    Exit 0; 2 for a bad vessel, table, failure name or option; 3 numerical trouble.
    """
    from dpdesign.allocation.static_capability import Alignment
    from dpdesign.pipeline.capability import run_capability
    from dpdesign.pipeline.inputs import load_vessel

    listed = report_warnings(load_vessel(vessel).warnings)   # before the analysis
    fl = tuple(failures) if failures else None
    res = run_capability(vessel, out, table, fl, directions, margin, Alignment(wind_offset, current_offset, 0.0),
                         tuple(campaign or ()))
    worst = ", ".join(f"{c.name} {min(p.wind_speed_m_s for p in c.points):.1f} m/s" for c in res.analysis.cases)
    progress(f"capability: {len(res.analysis.cases)} case(s) x {len(res.analysis.cases[0].points)} directions in "
             f"{res.wall_s:.1f} s; weakest direction: {worst}; wrote {len(res.files)} file(s) to {out}")
    if json_:
        typer.echo(json.dumps({**res.document, "warnings": listed}, indent=2, allow_nan=True))
