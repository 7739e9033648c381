"""``dpdesign synth``: gain files from design specs (:mod:`dpdesign.pipeline.synth`)."""

from __future__ import annotations

import json
import time
from dataclasses import replace
from pathlib import Path

import typer

from dpdesign.cli.common import progress, report_warnings, reports_errors


@reports_errors
def synth(
    specs: list[Path] = typer.Argument(..., metavar="SPEC", help="Controller design spec files (YAML)."),
    out: Path = typer.Option(..., "-o", "--out", metavar="DIR", help="Folder for the gain files (<name>.gains.yaml)."),
    json_: bool = typer.Option(False, "--json", help="Print the designs as JSON on stdout."),
    time_limit: float | None = typer.Option(
        None, "--time-limit", metavar="SECONDS", min=0.0,
        help="Time budget of each LMI synthesis (overrides the spec's design.time_limit_s); when it runs out the "
             "command ends with exit 5 and the best certified bound found (no file written). Each solver call and "
             "bisection step prints a progress line on stderr (not with -q)."),
    sampled: bool = typer.Option(
        False, "--sampled",
        help="Also certify the sampled-data loop (the controller run every T with zero-order hold): T_max, the "
             "largest control period for which r_max (and the vessel's yaw-rate limit) stays certified, in the "
             "gain file's sampled_data section; dpdesign simulate warns when a scenario's period exceeds it."),
):
    """Synthesise controllers (pole placement or LMI) and observers, certify r_max, write one gain file per spec.

    Every spec is parsed (and its gain file's location checked) before the first synthesis, and all are
    synthesised before anything is written; on any error no file is written.
    Exit codes: 0, 2 bad spec (or a warning with --strict), 3 numerical trouble, 4 infeasible, 5 time limit
    reached.  Warnings (likely unit mistakes, impractical gains) are printed on stderr also with -q and listed
    per design in --json.
    """
    from dpdesign.core import progress as progress_sink

    parsed = _parse_all(specs, out, time_limit)
    results = []
    progress_sink.set_sink(progress)   # the LMI synthesis' solver calls and bisection steps (not with -q)
    try:
        for spec, p in zip(specs, parsed, strict=True):
            results.append(_one(spec, p, sampled))
    finally:
        progress_sink.set_sink(None)
    _write(results, out, json_)


def _parse_all(specs: list[Path], out: Path, time_limit: float | None) -> list:
    """Every spec parsed (its warnings printed, the CLI's time limit replacing the spec's own) and
    its gain file's location checked before any synthesis: a bad spec, two specs of one name or an
    output folder that cannot be written is refused before minutes of synthesis, not after them."""
    from dpdesign.core.atomic import AtomicDirWriter
    from dpdesign.core.errors import InputError
    from dpdesign.pipeline.inputs import SpecReader, read_spec

    reader = SpecReader()
    probe = AtomicDirWriter(out)
    parsed = []
    for spec in specs:
        p = read_spec(spec, reader)
        report_warnings(p.warnings)   # before the design (it may explain its failure), and with -q too
        probe.check_target(out / f"{p.name}.gains.yaml")
        goals = getattr(p, "goals", None)
        if time_limit is not None and goals is not None:
            p = replace(p, goals=replace(goals, time_limit_s=float(time_limit)))
        parsed.append(p)
    names = [p.name for p in parsed]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise InputError(None, None, "distinct design names across the specs", f"duplicates {sorted(dup)}")
    return parsed


def _one(spec: Path, parsed, sampled: bool = False):
    """Synthesise one parsed spec and print what it gave."""
    from dpdesign.pipeline.synth import sampled_summary, synthesise

    t0 = time.perf_counter()
    progress(f"synth: {spec} ...")
    shown: set = set(parsed.warnings)       # printed when it was parsed
    res = synthesise(parsed, sampled)
    progress(f"synth: {res.name}: {res.progress_line()}, {time.perf_counter() - t0:.2f} s")
    sd = sampled_summary(res.sampled)
    if sd is not None:
        for e in (sd["at_rmax"], sd["at_yaw_rate_limit"]):
            if e is not None:
                ex = e["exact_zoh_unstable_s"]
                progress(f"synth: {res.name}: sampled-data certificate at {e['r_deg_s']:.1f} deg/s ({e['basis']}): "
                         + (f"T_max = {e['T_max_s']:.4g} s" if e["outcome"] == "certified" else e["outcome"])
                         + (f", exact ZOH loop unstable from T = {ex:.4g} s" if ex is not None else ""))
    elif sampled:
        progress(f"synth: {res.name}: no sampled-data certificate (not a commutating PID / acceleration-feedback law)")
    report_warnings(res.warnings, shown)      # the design's own (impractical gains)
    rb = res.robust
    if rb is not None:
        w = rb.worst_case_norms.get("w_surge->x")
        progress(f"synth: {res.name}: robust r_max = {rb.rmax.bracket.deg_s:.1f} deg/s over "
                 f"{len(rb.vertices)} loading vertices (limiting: {rb.rmax.bracket.limiting_vertex})"
                 + (f", worst-case H-inf w_surge->x {w.hinf:.4g} at {w.hinf_at}" if w else ""))
        bk = rb.rmax_bracket
        if bk:
            progress(f"synth: {res.name}: robust r_max bracket [{bk.certified_deg_s:.1f}, {bk.upper_deg_s:.1f}] "
                     f"deg/s (certified {bk.certified_by}, one P {rb.rmax.bracket.deg_s:.1f}; upper: Corollary 5.1 "
                     f"at the frozen loading {bk.upper_at}), ratio {bk.ratio:.3f}")
    return res


def _write(results: list, out: Path, json_: bool) -> None:
    """Write every gain file (all or nothing) and the JSON summary."""
    from dpdesign.core.atomic import AtomicDirWriter
    from dpdesign.pipeline.inputs import dump_gain_document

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
