"""``dpdesign build``: every output of a project up to date, or ``--check`` as the CI gate
(:mod:`dpdesign.pipeline.build`)."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from dpdesign.cli.common import progress, reports_errors


@reports_errors
def build(
    project: Path = typer.Argument(Path("."), metavar="PROJECT", help="Project file or its folder "
                                   "(default: ./dpdesign.yaml)."),
    check: bool = typer.Option(False, "--check", metavar="", help="Write nothing: re-synthesise every design, "
                               "compare with the golden files and check each certified r_max against the "
                               "vessel's yaw-rate limit (exit 1 on drift, a missing golden file or a bound below "
                               "the limit)."),
    update_golden: bool = typer.Option(False, "--update-golden", metavar="", help="Rewrite the golden files from "
                                       "the current synthesis (after an intended change)."),
    force: bool = typer.Option(False, "--force", metavar="", help="Rebuild every step, current or not."),
    workers: int | None = typer.Option(None, "--workers", metavar="N", help="Simulation worker processes "
                                          "(default: CPU count)."),
    json_: bool = typer.Option(False, "--json", metavar="", help="Print the steps (or the check) as JSON."),
):
    """Bring every gain file, simulation and report of the project up to date, skipping the
    steps whose inputs (by content hash), options and outputs are unchanged since the last build."""
    from dpdesign.core.errors import InputError
    from dpdesign.core.kernels import kernel_state
    from dpdesign.pipeline import build as b
    from dpdesign.pipeline.inputs import load_project
    from dpdesign.pipeline.regress import drift_table

    if workers is not None and workers < 1:
        raise InputError("--workers", None, "a positive number of worker processes", f"{workers}")
    if check and update_golden:
        raise InputError("--update-golden", None, "either --check or --update-golden", "both")
    proj = load_project(project)
    kernels = kernel_state()
    if check or update_golden:
        res = b.check(proj, progress, update_golden=update_golden)
        if update_golden:
            typer.echo(f"updated the golden files in {proj.golden}")
            raise typer.Exit(0)
        if json_:
            typer.echo(json.dumps({
                "ok": res.ok, "kernels": kernels.as_dict(), "missing_golden": [str(m) for m in res.missing],
                "skipped": [{"file": str(p), "kind": k.value} for p, k in res.skipped],
                "comparisons": [{"design": c.design, "quantity": c.quantity, "golden": c.golden, "current": c.current,
                                 "rel_diff": c.rel_diff, "tol": c.tol, "ok": c.ok} for c in res.comparisons],
                "limits": [{"design": c.design, "rmax_deg_s": c.rmax_deg_s, "limit_deg_s": c.limit_deg_s,
                            "ok": c.ok} for c in res.limits],
                "capabilities": [{"output": c.output, "case": c.case, "direction_deg": c.direction_deg,
                                  "committed_m_s": c.committed_m_s, "current_m_s": c.current_m_s, "ok": c.ok}
                                 for c in res.capabilities]}, indent=2))
        else:
            bad = [c for c in res.comparisons if not c.ok]
            typer.echo(drift_table(bad) if bad else f"{len(res.comparisons)} comparisons with the golden files "
                       "within tolerance")
            for m in res.missing:
                typer.echo(f"MISSING golden file {m}")
            for c in res.limits:
                typer.echo(f"{'OK  ' if c.ok else 'FAIL'} {c.design}: certified r_max {c.rmax_deg_s:.1f} deg/s "
                           f"{'>=' if c.ok else '<'} limit {c.limit_deg_s:g} deg/s")
            if res.capabilities:
                badc = [c for c in res.capabilities if not c.ok]
                typer.echo(f"{len(res.capabilities) - len(badc)} of {len(res.capabilities)} capability limits within "
                           f"{b.CAPABILITY_TOL_M_S:g} m/s of the committed capability.json")
                for c in badc[:20]:
                    typer.echo(f"FAIL capability {c.output} {c.case} {c.direction_deg:g} deg: "
                               f"{c.current_m_s:.3f} m/s, committed "
                               f"{'none' if c.committed_m_s is None else f'{c.committed_m_s:.3f}'} m/s")
            typer.echo(kernels.describe())
            if not res.ok:
                typer.echo(f"check failed; if the change is intended: dpdesign build {project} --update-golden"
                           + (" (and `dpdesign build` for the capability analyses)" if res.capabilities else ""))
        raise typer.Exit(0 if res.ok else 1)
    res = b.build(proj, progress, workers=workers, force=force)
    built = [s for s in res.steps if s.outcome is b.Outcome.BUILT]
    if json_:
        typer.echo(json.dumps({"kernels": kernels.as_dict(),
                               "steps": [{"step": s.step, "outcome": s.outcome.value, "seconds": s.seconds,
                                          "outputs": [str(o) for o in s.outputs]} for s in res.steps],
                               "skipped": [{"file": str(p), "kind": k.value} for p, k in res.skipped]}, indent=2))
    else:
        typer.echo(f"{len(built)} step(s) built, {len(res.steps) - len(built)} up to date"
                   + (f" ({sum(s.seconds for s in built):.1f} s)" if built else ""))
        if built:
            typer.echo(kernels.describe())
