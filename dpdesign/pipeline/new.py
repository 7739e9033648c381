"""``dpdesign new``: a commented template spec, with numbers of the right size for the vessel
(:mod:`dpdesign.files.templates`), parsed as the spec it will be (it must validate as written)."""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from pathlib import Path

from dpdesign.core.diagnostics import SpecWarning, WarningCode, unique
from dpdesign.core.documents import safe_yaml
from dpdesign.core.errors import InputError
from dpdesign.core.validate import Loaded, Node, safe_name
from dpdesign.files import templates as tpl
from dpdesign.files.reader import SpecReader


@dataclass(frozen=True)
class Template:
    """A template to write: its file, its text, and the warnings of its parse."""

    target: Path
    text: str
    warnings: tuple[SpecWarning, ...]


def new_template(kind: str, name: str, out_dir: Path, vessel: Path | None, length_m: float,
                 mass_kg: float | None, method: str, afb: float | None, force: bool) -> Template:
    """The template of ``dpdesign new KIND NAME`` (its options as the command's), validated; nothing is written.

    Parameters
    ----------
    kind : str
        vessel, controller, observer, scenario or project.
    name : str
        The name of the vessel, design or scenario (the file is NAME.yaml; a project is dpdesign.yaml).
    out_dir : Path
        The folder the file is to be written into.
    vessel : Path or None
        The vessel spec of a controller, observer or scenario.
    length_m, mass_kg : float
        A vessel template's length and mass (None: a supply-vessel form of that length).
    method : str
        A controller's method (pole-placement or lmi).
    afb : float or None
        A pole-placement controller's surge acceleration-feedback fraction.
    force : bool
        Overwrite an existing file.

    Returns
    -------
    Template
        The file, its text and the warnings of its parse (an option is named where it is to blame).
    """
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
    parsed = validate_template(tk, loaded, reader)
    warnings = unique(reader.warnings + tuple(getattr(parsed, "warnings", ())))
    if tk is tpl.TemplateKind.VESSEL and mass_kg is not None:   # the option is what to fix, not the file
        warnings = tuple(replace(w, key="--mass-kg", value=f"{mass_kg:g} kg",
                                 message=f"--mass-kg {mass_kg:g} with --length-m {length_m:g}: {w.message}",
                                 suggestion=f"--mass-kg is in kg ({mass_kg:g} t is --mass-kg {mass_kg * 1e3:g}); "
                                            f"without it the template takes a supply-vessel form; {w.suggestion}")
                         if w.code is WarningCode.MASS else w for w in warnings)
    return Template(target, text, warnings)


def validate_template(tk: tpl.TemplateKind, loaded: Loaded, reader: SpecReader):
    """The template parsed as the spec it will be (its parser refuses it if it does not validate)."""
    from dpdesign.files.controller_spec import parse_pole_placement
    from dpdesign.files.observer_spec import parse_observer_spec
    from dpdesign.files.scenario_spec import parse_scenario
    from dpdesign.files.vessel_spec import vessel_from_node

    TemplateKind = tpl.TemplateKind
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


__all__ = ["Template", "new_template", "validate_template"]
