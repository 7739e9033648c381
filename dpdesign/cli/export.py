"""``dpdesign export``: gain files for python-control and MATLAB (:mod:`dpdesign.files.export`)."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from dpdesign.cli.common import progress, reports_errors


@reports_errors
def export(
    gainfiles: list[Path] = typer.Argument(..., metavar="GAINFILE",
                                           help="Controller or observer gain files (*.gains.yaml)."),
    fmt: str = typer.Option("mat", "--format", "-f",
                            metavar="mat|json",
                            help="mat: MATLAB level-5 file (scipy.io.savemat); json: the same content as JSON."),
    out: Path = typer.Option(..., "-o", "--out", metavar="DIR",
                             help="Folder for the exported files (<name>.mat or <name>.json)."),
    json_: bool = typer.Option(False, "--json", metavar="", help="Print what was written as JSON on stdout."),
):
    """Export gain files for python-control and MATLAB: the closed loop (controller) or the
    observer as A, B, C, D with signal names, the gains, r_max and the norms (docs/handoff.md).

    Every file is read and checked before anything is written; on any error no file is written.
    """
    from dpdesign.core.errors import InputError
    from dpdesign.pipeline.inputs import export_document, export_formats, read_gains, write_exports

    formats = export_formats()
    if fmt not in formats:
        raise InputError("--format", None, f"one of {sorted(formats)}", f"'{fmt}'")
    docs = []
    for p in gainfiles:
        doc = export_document(read_gains(p))
        progress(f"export: {p}: {doc['kind']} {doc['name']}, {len(doc['states'])} states, "
                 f"{len(doc['inputs'])} inputs, {len(doc['outputs'])} outputs")
        docs.append((p, doc))
    written = write_exports([d for _, d in docs], out, fmt)
    for f in written:
        progress(f"wrote {f}")
    if json_:
        typer.echo(json.dumps([{"file": str(f), "gain_file": str(p), "name": d["name"], "kind": d["kind"],
                                "format": fmt, "source_sha256": d["source_sha256"], "states": d["states"],
                                "inputs": d["inputs"], "outputs": d["outputs"]}
                               for f, (p, d) in zip(written, docs)], indent=2))
