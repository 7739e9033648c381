"""``dpdesign regress``: re-synthesise every spec and compare with golden gain files
(:mod:`dpdesign.pipeline.regress`)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import List

import typer

from dpdesign.cli.common import progress, reports_errors


@reports_errors
def regress(
    specdirs: List[Path] = typer.Argument(..., help="Folders of controller and observer specs (*.yaml, searched "
                                         "recursively)."),
    golden: Path = typer.Option(..., "--golden", help="Folder of golden gain files (<name>.gains.yaml)."),
    update: bool = typer.Option(False, "--update", help="Rewrite the golden files from the current synthesis."),
    json_: bool = typer.Option(False, "--json", help="Print the comparisons as JSON."),
):
    """Re-synthesise every spec and compare with the golden gain files; exit 1 on drift."""
    from dpdesign.core.atomic import AtomicDirWriter
    from dpdesign.core.errors import InputError
    from dpdesign.files.reader import SpecReader
    from dpdesign.files.serialise import dump_gain_document
    from dpdesign.pipeline.regress import compare_any, load_golden
    from dpdesign.pipeline.synth import synthesize_file

    specs = []
    for specdir in specdirs:
        if not specdir.is_dir():
            raise InputError(str(specdir), None, "a folder of specs", "not a folder")
        found = sorted(specdir.rglob("*.yaml"))
        if not found:
            raise InputError(str(specdir), None, "at least one *.yaml spec", "none")
        specs.extend(found)
    results = []
    reader = SpecReader()
    for s in specs:
        progress(f"regress: synthesising {s}")
        results.append(synthesize_file(s, reader))
    if update:
        with AtomicDirWriter(golden) as w:
            for res in results:
                w.stage_text(golden / f"{res.name}.gains.yaml", dump_gain_document(res.document))
        typer.echo(f"updated {len(results)} golden file(s) in {golden}")
        raise typer.Exit(0)
    comps, missing = [], []
    for res in results:
        gpath = golden / f"{res.name}.gains.yaml"
        if not gpath.is_file():
            missing.append(str(gpath))
            continue
        comps.extend(compare_any(load_golden(gpath), res.document))
    bad = [c for c in comps if not c.ok]
    if json_:
        typer.echo(json.dumps({"ok": not bad and not missing, "missing_golden": missing,
                               "comparisons": [{"design": c.design, "quantity": c.quantity, "golden": c.golden,
                                                "current": c.current, "rel_diff": c.rel_diff, "tol": c.tol,
                                                "ok": c.ok} for c in comps]}, indent=2))
    else:
        w1 = max([len(c.design) for c in comps] + [6])
        w2 = max([len(c.quantity) for c in comps] + [8])
        typer.echo(f"{'design':<{w1}}  {'quantity':<{w2}}  {'golden':>14}  {'current':>14}  "
                   f"{'rel diff':>9}  {'tol':>7}  status")
        for c in comps:
            typer.echo(f"{c.design:<{w1}}  {c.quantity:<{w2}}  {c.golden:>14.8g}  {c.current:>14.8g}  "
                       f"{c.rel_diff:>9.2e}  {c.tol:>7.0e}  {'ok' if c.ok else 'DRIFT'}")
        for m in missing:
            typer.echo(f"MISSING golden file {m}")
        typer.echo(f"{len(comps) - len(bad)} of {len(comps)} comparisons within tolerance; "
                   f"{len(bad)} drifted; {len(missing)} golden file(s) missing")
    raise typer.Exit(1 if (bad or missing) else 0)
