"""``dpdesign regress``: re-synthesise every spec and compare with golden gain files
(:mod:`dpdesign.pipeline.regress`)."""

from __future__ import annotations

import json
import shlex
from pathlib import Path
from typing import TYPE_CHECKING

import typer

from dpdesign.cli.common import progress, report_warnings, reports_errors

if TYPE_CHECKING:
    from dpdesign.pipeline.regress import ComparedFile


@reports_errors
def regress(
    specdirs: list[Path] = typer.Argument(..., metavar="SPECDIR",
                                          help="Folders of controller and observer specs (*.yaml, searched "
                                               "recursively; vessel and scenario specs, gain files and other "
                                               "documents in them are skipped and listed)."),
    golden: Path = typer.Option(..., "--golden", metavar="DIR",
                                help="Folder of golden gain files (<name>.gains.yaml)."),
    gains: Path | None = typer.Option(None, "--gains", metavar="DIR",
                                      help="Compare the gain files that `dpdesign synth "
                                           "SPEC... -o DIR` wrote (<name>.gains.yaml) instead of re-synthesising: "
                                           "synthesise once, then gate (each file's spec and vessel SHA-256 must "
                                           "match the specs as they are now, else exit 2; a spec that reads other "
                                           "specs, as backstepping's match.pid_spec or a loop_design, is "
                                           "re-synthesised). The design checks of synth (impractical gains) are not "
                                           "repeated."),
    update: bool = typer.Option(False, "--update", help="Rewrite the golden files from the current synthesis."),
    json_: bool = typer.Option(False, "--json", help="Print the comparisons as JSON."),
):
    """Re-synthesise every spec (or read its gain file from --gains) and compare with the golden
    gain files; exit 1 on drift."""
    from dpdesign.core.atomic import AtomicDirWriter
    from dpdesign.pipeline.inputs import SpecReader, dump_gain_document
    from dpdesign.pipeline.regress import (
        collect_design_specs,
        compare_any,
        drift_table,
        dump_gain_file,
        load_golden,
        recorded_gain_file,
        synthesised_gain_file,
    )
    from dpdesign.pipeline.synth import synthesise_file

    reader = SpecReader()
    specs, skipped = collect_design_specs(specdirs, reader)
    for path, kind in skipped:
        progress(f"regress: skipping {path} ({kind.value}, not a design spec)")
    # (design name, its recorded gain file (--gains) or the document synthesised)
    current: list[tuple[str, ComparedFile | dict]] = []
    design_warnings: list = []
    shown: set = set()
    for s in specs:
        if gains is not None:
            progress(f"regress: reading the gain file of {s} from {gains}")
            recorded = recorded_gain_file(s, gains, reader)
            if recorded is not None:
                report_warnings(reader.warnings, shown)
                current.append((recorded.name, recorded))
                continue
            progress(f"regress: {s} reads other specs, whose SHA-256 its gain file does not record: "
                     "re-synthesising it")
        progress(f"regress: synthesising {s}")
        res = synthesise_file(s, reader)
        report_warnings(reader.warnings + tuple(res.warnings), shown)
        design_warnings.extend(res.warnings)
        current.append((res.name, res.document))
    listed = [w.as_dict() for w in shown_in_order(reader.warnings, design_warnings)]
    if update:
        with AtomicDirWriter(golden) as w:
            for name, design in current:
                w.stage_text(golden / f"{name}.gains.yaml", dump_gain_document(design) if isinstance(design, dict)
                             else dump_gain_file(design))
        typer.echo(f"updated {len(current)} golden file(s) in {golden}")
        raise typer.Exit(0)
    comps, missing = [], []
    for name, design in current:
        gpath = golden / f"{name}.gains.yaml"
        if not gpath.is_file():
            missing.append(str(gpath))
            continue
        comps.extend(compare_any(load_golden(gpath),
                                 synthesised_gain_file(design) if isinstance(design, dict) else design))
    bad = [c for c in comps if not c.ok]
    update_cmd = shlex.join(["dpdesign", "regress", *map(str, specdirs), "--golden", str(golden), "--update"])
    if json_:
        typer.echo(json.dumps({"ok": not bad and not missing, "missing_golden": missing,
                               "skipped": [{"file": str(p), "kind": k.value} for p, k in skipped],
                               "update_command": update_cmd,
                               "comparisons": [{"design": c.design, "quantity": c.quantity, "golden": c.golden,
                                                "current": c.current, "rel_diff": c.rel_diff, "tol": c.tol,
                                                "ok": c.ok} for c in comps], "warnings": listed}, indent=2))
    else:
        typer.echo(drift_table(comps))
        for m in missing:
            typer.echo(f"MISSING golden file {m}")
        if skipped:
            typer.echo(f"skipped {len(skipped)} file(s) that are not design specs: "
                       + ", ".join(f"{p} ({k.value})" for p, k in skipped))
        typer.echo(f"{len(comps) - len(bad)} of {len(comps)} comparisons within tolerance; "
                   f"{len(bad)} drifted; {len(missing)} golden file(s) missing")
        if bad or missing:
            typer.echo(f"if the change is intended, update the golden files with:\n  {update_cmd}")
    raise typer.Exit(1 if (bad or missing) else 0)


def shown_in_order(read, designed) -> tuple:
    """The warnings of what was read and of the designs synthesised, each once (with ``--gains``
    nothing is synthesised: the design checks ran when ``synth`` wrote the gain files)."""
    from dpdesign.core.diagnostics import unique

    return unique(tuple(read) + tuple(designed))
