"""``dpdesign new KIND NAME``: write a commented template that validates as written
(:mod:`dpdesign.pipeline.new`)."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from dpdesign.cli.common import report_warnings, reports_errors


@reports_errors
def new(
    kind: str = typer.Argument(..., metavar="KIND", help="vessel, controller, observer, scenario or project."),
    name: str = typer.Argument(..., metavar="NAME",
                               help="Name of the vessel, design or scenario (the file is NAME.yaml; "
                                    "a project file is always dpdesign.yaml)."),
    out_dir: Path = typer.Option(Path("."), "--output-dir", "-o", metavar="DIR",
                                 help="Folder to write into (created if needed)."),
    vessel: Path | None = typer.Option(None, "--vessel", metavar="VESSEL",
                                       help="Vessel spec the controller, observer or scenario "
                                            "is for (its numbers scale the template; the template refers to it by "
                                            "a path relative to the new file)."),
    length_m: float = typer.Option(80.0, "--length-m", metavar="M", help="vessel: length between perpendiculars "
                                   "L_pp, m (the spec's length_m; Froude scaling of the template)."),
    mass_kg: float | None = typer.Option(None, "--mass-kg", metavar="KG",
                                         help="vessel: rigid-body mass, kg (default: a "
                                              "supply-vessel form of that length)."),
    method: str = typer.Option("pole-placement", "--method", metavar="METHOD", help="controller: pole-placement "
                               "(a PID, 5.4.2) or lmi (H-inf state feedback with a pole region and r_max, 5.3.2)."),
    afb: float | None = typer.Option(None, "--afb", metavar="GAMMA", help="controller: add surge acceleration "
                                        "feedback Ka = GAMMA m11 (the thesis: 0.78 low, 2.0 high)."),
    force: bool = typer.Option(False, "--force", help="Overwrite an existing file."),
    json_: bool = typer.Option(False, "--json", help="Print the written file as JSON."),
):
    """Write a commented template spec that validates as written, with numbers of the right size
    for the vessel (Froude scaling of the thesis's choices). Replace them with your own."""
    from dpdesign.core.atomic import write_text_atomic
    from dpdesign.pipeline.new import new_template

    t = new_template(kind, name, out_dir, vessel, length_m, mass_kg, method, afb, force)
    target, text, warnings = t.target, t.text, t.warnings
    listed = report_warnings(warnings)      # before writing: with --strict nothing is written
    write_text_atomic(target, text)
    if json_:
        typer.echo(json.dumps({"kind": kind, "name": name, "file": str(target), "warnings": listed}))
    else:
        typer.echo(f"wrote {target} ({kind} template; edit it, then see docs/guide.md)")
