"""``dpdesign synth``: gain files from design specs (:mod:`dpdesign.pipeline.synth`)."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import List

import typer

from dpdesign.cli.common import progress, reports_errors


@reports_errors
def synth(
    specs: List[Path] = typer.Argument(..., metavar="SPEC", help="Controller design spec files (YAML)."),
    out: Path = typer.Option(..., "-o", "--out", metavar="DIR", help="Folder for the gain files (<name>.gains.yaml)."),
    json_: bool = typer.Option(False, "--json", help="Print the designs as JSON on stdout."),
):
    """Synthesise controllers (pole placement or LMI) and observers, certify r_max, write one gain file per spec.

    All specs are processed before anything is written; on any error no file is written.
    """
    from dpdesign.core.atomic import AtomicDirWriter
    from dpdesign.core.errors import InputError
    from dpdesign.files.reader import SpecReader
    from dpdesign.files.serialise import dump_gain_document
    from dpdesign.files.specs import read_spec
    from dpdesign.pipeline.synth import synthesize

    results = []
    reader = SpecReader()
    for spec in specs:
        t0 = time.perf_counter()
        progress(f"synth: {spec} ...")
        parsed = read_spec(spec, reader)
        for w in parsed.warnings:   # before the design (it may explain its failure), and with -q too
            typer.echo(f"warning: {w}", err=True)
        res = synthesize(parsed)
        progress(f"synth: {res.name}: {res.progress_line()}, {time.perf_counter() - t0:.2f} s")
        rb = res.document.get("robust")
        if rb:
            w = rb["worst_case_norms"].get("w_surge->x")
            progress(f"synth: {res.name}: robust r_max = {rb['rmax']['deg_s']:.1f} deg/s over "
                     f"{len(rb['vertices'])} loading vertices (limiting: {rb['rmax']['limiting_vertex']})"
                     + (f", worst-case H-inf w_surge->x {w['hinf']:.4g} at {w['hinf_at']}" if w else ""))
        results.append(res)
    names = [r.name for r in results]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise InputError(None, None, "distinct design names across the specs", f"duplicates {sorted(dup)}")
    with AtomicDirWriter(out) as w:
        for res in results:
            w.stage_text(out / f"{res.name}.gains.yaml", dump_gain_document(res.document))
    for res in results:
        progress(f"wrote {out / (res.name + '.gains.yaml')}")
    if json_:
        payload = []
        for res in results:
            s = res.summary()
            s["file"] = str(out / f"{res.name}.gains.yaml")
            s["warnings"] = [w.as_dict() for w in res.warnings]
            payload.append(s)
        typer.echo(json.dumps(payload, indent=2))
