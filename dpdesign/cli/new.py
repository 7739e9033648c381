"""``dpdesign new KIND NAME``: write a commented template that validates as written
(:mod:`dpdesign.files.templates`)."""

from __future__ import annotations

import json
import os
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
    from dataclasses import replace

    from dpdesign.core.atomic import write_text_atomic
    from dpdesign.core.diagnostics import WarningCode, unique
    from dpdesign.core.documents import safe_yaml
    from dpdesign.core.errors import InputError
    from dpdesign.core.validate import Loaded, Node, safe_name
    from dpdesign.files import templates as tpl
    from dpdesign.files.reader import SpecReader

    kinds = [k.value for k in tpl.TemplateKind]
    if kind not in kinds:
        raise InputError("KIND", None, f"one of {kinds}", repr(kind))
    tk = tpl.TemplateKind(kind)
    safe_name(Node(name, "NAME"), f"{kind} name")
    target = out_dir / ("dpdesign.yaml" if tk is tpl.TemplateKind.PROJECT else f"{name}.yaml")
    if target.exists() and not force:
        raise InputError(str(target), None, "a file that does not exist yet (or --force to overwrite it)",
                         "an existing file")
    reader = SpecReader()
    needs_vessel = tk in (tpl.TemplateKind.CONTROLLER, tpl.TemplateKind.OBSERVER, tpl.TemplateKind.SCENARIO)
    if needs_vessel and vessel is None:
        raise InputError("--vessel", None, f"the vessel spec the {kind} is for (a {kind} needs its vessel)",
                         "no --vessel option")
    if tk is tpl.TemplateKind.VESSEL:
        if not (length_m > 0 and length_m < 1e4):
            raise InputError("--length-m", None, "a length between 0 and 10000 m", f"{length_m:g}")
        if mass_kg is not None and not (mass_kg > 0 and mass_kg < 1e10):
            raise InputError("--mass-kg", None, "a mass between 0 and 1e10 kg", f"{mass_kg:g}")
        text = tpl.vessel_template(name, length_m, mass_kg)
    elif tk is tpl.TemplateKind.PROJECT:
        text = tpl.project_template(name)
    else:
        v = reader.vessel(vessel)
        ref = Path(os.path.relpath(vessel.resolve(), out_dir.resolve())).as_posix()
        if tk is tpl.TemplateKind.CONTROLLER:
            if method not in ("pole-placement", "lmi"):
                raise InputError("--method", None, "pole-placement or lmi", repr(method))
            if afb is not None and not (0.0 <= afb <= 10.0):
                raise InputError("--afb", None, "a gain fraction between 0 and 10", f"{afb:g}")
            if method == "lmi" and afb is not None:
                raise InputError("--afb", None, "no --afb with --method lmi (its Ka is a decision variable)",
                                 f"--afb {afb:g}")
            text = (tpl.lmi_controller_template(name, ref, v) if method == "lmi"
                    else tpl.controller_template(name, ref, v, afb))
        elif tk is tpl.TemplateKind.OBSERVER:
            text = tpl.observer_template(name, ref, v)
        else:
            text = tpl.scenario_template(name, ref, v)
    # the template must validate as written: parse it as the spec it will be, at its final path
    loaded = Loaded(target.resolve(), safe_yaml(text), "", text)
    parsed = _validate(tk, loaded, reader)
    warnings = unique(reader.warnings + tuple(getattr(parsed, "warnings", ())))
    if tk is tpl.TemplateKind.VESSEL and mass_kg is not None:   # the option is what to fix, not the file
        warnings = tuple(replace(w, key="--mass-kg", value=f"{mass_kg:g} kg",
                                 message=f"--mass-kg {mass_kg:g} with --length-m {length_m:g}: {w.message}",
                                 suggestion=f"--mass-kg is in kg ({mass_kg:g} t is --mass-kg {mass_kg * 1e3:g}); "
                                            f"without it the template takes a supply-vessel form; {w.suggestion}")
                         if w.code is WarningCode.MASS else w for w in warnings)
    listed = report_warnings(warnings)      # before writing: with --strict nothing is written
    write_text_atomic(target, text)
    if json_:
        typer.echo(json.dumps({"kind": kind, "name": name, "file": str(target), "warnings": listed}))
    else:
        typer.echo(f"wrote {target} ({kind} template; edit it, then see docs/guide.md)")


def _validate(tk, loaded, reader):
    """The template parsed as the spec it will be (its parser refuses it if it does not validate)."""
    from dpdesign.core.validate import Node
    from dpdesign.files.controller_spec import parse_pole_placement
    from dpdesign.files.observer_spec import parse_observer_spec
    from dpdesign.files.scenario_spec import parse_scenario
    from dpdesign.files.templates import TemplateKind
    from dpdesign.files.vessel_spec import vessel_from_node

    if tk is TemplateKind.VESSEL:
        return vessel_from_node(Node(loaded.data, str(loaded.path)), loaded)
    if tk is TemplateKind.CONTROLLER:
        if loaded.data.get("method") == "lmi":
            from dpdesign.files.lmi_spec import parse_dp_lmi_spec

            return parse_dp_lmi_spec(loaded, reader)
        return parse_pole_placement(loaded, reader)
    if tk is TemplateKind.OBSERVER:
        return parse_observer_spec(loaded, reader)
    if tk is TemplateKind.SCENARIO:
        return parse_scenario(loaded, reader)
    from dpdesign.files.project import parse_project

    return parse_project(loaded)
