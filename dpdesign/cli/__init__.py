"""Command-line interface (typer).  Exit codes: see :mod:`dpdesign.errors`."""

from __future__ import annotations

import json
import sys
import time
import traceback
from pathlib import Path
from typing import List, Optional

import typer

from dpdesign import __version__
from dpdesign.core.errors import DpdesignError, GainFileError, InputError

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="dpdesign: certified DP controller design (Lindegaard 2003).\n\n"
                       "Exit codes: 0 ok, 1 check failed (r_max below limit, regression drift), "
                       "2 bad input, 3 numerical trouble, 4 infeasible.")
rmax_app = typer.Typer(no_args_is_help=True, help="Certified yaw-rate bounds (Corollary 5.1, Theorem 4.2).")
app.add_typer(rmax_app, name="rmax")

_state = {"traceback": False, "quiet": False}


def _progress(msg: str) -> None:
    if not _state["quiet"]:
        typer.echo(msg, err=True)


def _fail(exc: BaseException) -> None:
    if _state["traceback"]:
        traceback.print_exc()
    if isinstance(exc, DpdesignError):
        typer.echo(f"error: {exc.message}", err=True)
        raise typer.Exit(exc.exit_code)
    typer.echo(f"internal error: {type(exc).__name__}: {exc} (re-run with --traceback)", err=True)
    raise typer.Exit(3)


def _version(value: bool):
    if value:
        typer.echo(f"dpdesign {__version__}")
        raise typer.Exit(0)


@app.callback()
def main_callback(
    traceback_: bool = typer.Option(False, "--traceback", help="Show Python tracebacks on errors."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress messages on stderr."),
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True, help="Print the version."),
):
    _state["traceback"] = traceback_
    _state["quiet"] = quiet


@app.command()
def synth(
    specs: List[Path] = typer.Argument(..., help="Controller design spec files (YAML)."),
    out: Path = typer.Option(..., "-o", "--out", help="Folder for the gain files (<name>.gains.yaml)."),
    json_: bool = typer.Option(False, "--json", help="Print the designs as JSON on stdout."),
):
    """Synthesise controllers (pole placement or LMI) and observers, certify r_max, write one gain file per spec.

    All specs are processed before anything is written; on any error no file is written.
    """
    from dpdesign.core.atomic import AtomicDirWriter
    from dpdesign.files.gainfile import dump_gain_document
    from dpdesign.pipeline.synth import synthesize_any

    try:
        results = []
        for spec in specs:
            t0 = time.perf_counter()
            _progress(f"synth: {spec} ...")
            res = synthesize_any(spec)
            _progress(f"synth: {res.name}: {res.progress_line()}, {time.perf_counter() - t0:.2f} s")
            results.append(res)
        names = [r.name for r in results]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise InputError(None, None, "distinct design names across the specs", f"duplicates {sorted(dup)}")
        with AtomicDirWriter() as w:
            for res in results:
                w.stage_text(out / f"{res.name}.gains.yaml", dump_gain_document(res.document))
        for res in results:
            _progress(f"wrote {out / (res.name + '.gains.yaml')}")
        if json_:
            payload = []
            for res in results:
                s = res.summary()
                s["file"] = str(out / f"{res.name}.gains.yaml")
                payload.append(s)
            typer.echo(json.dumps(payload, indent=2))
    except typer.Exit:
        raise
    except Exception as exc:  # noqa: BLE001 - mapped to exit codes
        _fail(exc)


@rmax_app.command("check")
def rmax_check(
    gainfiles: List[Path] = typer.Argument(..., help="Gain files (dpdesign.gains/1)."),
    limit: Optional[float] = typer.Option(None, "--limit", help="Yaw-rate limit in deg/s "
                                          "(default: the vessel's physical limit stored in each file)."),
    json_: bool = typer.Option(False, "--json", help="Print one JSON object per file (a list)."),
    rtol: Optional[float] = typer.Option(None, "--rtol", help="Relative bracket width (default: the file's)."),
):
    """Recompute and certify r_max of each gain file (controller: Corollary 5.1; observer:
    Theorem 4.2) and compare it with the limit.

    Exit 0 when every r_max >= limit, 1 when not, 2 for bad input.
    """
    from dpdesign.control.backstepping import RMAX_SCOPE
    from dpdesign.core.errors import InfeasibleError
    from dpdesign.files.gainfile import load_gain_file
    from dpdesign.certify.rmax import RmaxSolver

    try:
        if limit is not None and not limit > 0:
            raise InputError("--limit", None, "a positive yaw-rate limit in deg/s", f"{limit}")
        if rtol is not None and not (1e-6 <= rtol <= 0.1):
            raise InputError("--rtol", None, "a relative tolerance in [1e-6, 0.1]", f"{rtol}")
        from dpdesign.files.observer_gains import OBSERVER_GAINS_SCHEMA
        from dpdesign.core.validate import Node, load_yaml

        jobs = []  # (path, name, A, S_T, mirror, limit from file, rtol, stored deg/s)
        scope = {}  # path -> what the certified r_max covers (backstepping gain files)
        for p in gainfiles:
            data = load_yaml(p, error=GainFileError, kind="gain file").data
            if data.get("schema") == OBSERVER_GAINS_SCHEMA:
                root = Node(data, str(p), error=GainFileError)
                ss = root["state_space"]
                A = ss["A"].matrix()
                if A.shape[0] != A.shape[1]:
                    raise ss["A"].fail("a square matrix", f"shape {A.shape}")
                S_z = ss["S_z"].matrix(A.shape[0], A.shape[0])
                lim = root["vessel"]["yaw_rate_limit_deg_s"].number(positive=True, units="deg/s")
                rt = root["rmax"]["rtol"].number(minimum=1e-6, maximum=0.1) if root["rmax"].has("rtol") else 1e-3
                jobs.append((p, root["name"].string(), A, S_z, None, lim, rt, data["rmax"].get("deg_s")))
            else:
                gf = load_gain_file(p)
                cl = gf.closed_loop()
                jobs.append((gf.path, gf.name, cl.A, cl.S_T, cl.mirror, gf.yaw_rate_limit_deg_s, gf.rtol,
                             (gf.doc.get("rmax") or {}).get("deg_s")))
                if gf.backstepping is not None:
                    scope[str(gf.path)] = RMAX_SCOPE
        out, all_ok = [], True
        for path, name, A, S, mirror, lim_file, rt, stored in jobs:
            lim = limit if limit is not None else lim_file
            try:
                r = RmaxSolver(rtol=rtol or rt).solve(A, S, mirror)
                rec = {"file": str(path), "name": name, "rmax_rad_s": r.rmax_rad_s,
                       "rmax_deg_s": r.rmax_deg_s, "bracket_deg_s": [r.rmax_deg_s, r.upper_deg_s],
                       "limit_deg_s": lim, "ok": bool(r.rmax_deg_s >= lim), "certificate": r.check.as_dict(),
                       "converged": r.converged, "solver": r.solver, "solves": r.solves,
                       "elapsed_s": r.elapsed_s}
                if stored is not None:
                    rec["stored_rmax_deg_s"] = stored
                if not r.converged:
                    _progress(f"warning: {name}: the bracket was closed by numerical trouble "
                              f"({r.upper_reason}); the certified value is still a valid lower bound")
            except InfeasibleError as exc:
                rec = {"file": str(path), "name": name, "rmax_rad_s": 0.0, "rmax_deg_s": 0.0,
                       "limit_deg_s": lim, "ok": False, "reason": exc.message}
            if str(path) in scope:
                rec["scope"] = scope[str(path)]
            all_ok &= rec["ok"]
            out.append(rec)
        if json_:
            typer.echo(json.dumps(out, indent=2))
        else:
            for rec in out:
                verdict = "OK  " if rec["ok"] else "FAIL"
                extra = (f"(certified; first value not certified {rec['bracket_deg_s'][1]:.1f})"
                         if "bracket_deg_s" in rec else f"({rec.get('reason', '')})")
                typer.echo(f"{verdict} {rec['name']}: r_max = {rec['rmax_deg_s']:.1f} deg/s "
                           f"{'>=' if rec['ok'] else '<'} limit {rec['limit_deg_s']:g} deg/s {extra}")
                if "scope" in rec:
                    typer.echo(f"     {rec['scope']}")
        raise typer.Exit(0 if all_ok else 1)
    except typer.Exit:
        raise
    except Exception as exc:  # noqa: BLE001
        _fail(exc)


@app.command()
def regress(
    specdirs: List[Path] = typer.Argument(..., help="Folders of controller and observer specs (*.yaml, searched "
                                         "recursively)."),
    golden: Path = typer.Option(..., "--golden", help="Folder of golden gain files (<name>.gains.yaml)."),
    update: bool = typer.Option(False, "--update", help="Rewrite the golden files from the current synthesis."),
    json_: bool = typer.Option(False, "--json", help="Print the comparisons as JSON."),
):
    """Re-synthesise every spec and compare with the golden gain files; exit 1 on drift."""
    from dpdesign.core.atomic import AtomicDirWriter
    from dpdesign.files.gainfile import dump_gain_document
    from dpdesign.pipeline.regress import compare_any, load_golden
    from dpdesign.pipeline.synth import synthesize_any

    try:
        specs = []
        for specdir in specdirs:
            if not specdir.is_dir():
                raise InputError(str(specdir), None, "a folder of specs", "not a folder")
            found = sorted(specdir.rglob("*.yaml"))
            if not found:
                raise InputError(str(specdir), None, "at least one *.yaml spec", "none")
            specs.extend(found)
        results = []
        for s in specs:
            _progress(f"regress: synthesising {s}")
            results.append(synthesize_any(s))
        if update:
            with AtomicDirWriter() as w:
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
    except typer.Exit:
        raise
    except Exception as exc:  # noqa: BLE001
        _fail(exc)


@app.command()
def report(
    gainfiles: List[Path] = typer.Argument(..., help="Gain files to put in the report."),
    out: Path = typer.Option(..., "-o", "--out", help="Output folder (report.md, PNG, CSV)."),
    baseline: Optional[str] = typer.Option(None, "--baseline", help="Design name the ratios are normalised to "
                                           "(default: the design without acceleration feedback)."),
    no_sweep: bool = typer.Option(False, "--no-sweep", help="Skip the T_f sensitivity sweep."),
    simulation: List[Path] = typer.Option([], "--simulation", help="A 'dpdesign simulate -o DIR' output folder "
                                          "to include (Table 6.3, Fig. 7.14-7.16 beside the thesis); repeatable."),
):
    """Write the Markdown report reproducing thesis Tables 6.1 and 6.2 with Bode plots.

    Observer gain files add the Fig. 4.4 section and, with controller gain files of the same
    vessel, the output-feedback norms (observer in the loop); --simulation folders add the
    closed-loop simulation results.
    """
    from dpdesign.files.gainfile import load_gain_file
    from dpdesign.files.observer_gains import OBSERVER_GAINS_SCHEMA, load_observer_gain_file
    from dpdesign.report.document import write_report
    from dpdesign.report.controllers import compute_report
    from dpdesign.report.observers import observer_numbers
    from dpdesign.report.simulation import check_unique_scenarios, in_loop_norms, load_simulation, loop_observer
    from dpdesign.core.validate import load_yaml

    try:
        gfs, obs, obs_mats = [], [], []
        for p in gainfiles:
            schema = load_yaml(p, error=GainFileError, kind="gain file").data.get("schema")
            if schema == OBSERVER_GAINS_SCHEMA:
                _progress(f"report: {p}: observer (certificate re-verified)")
                odoc = load_observer_gain_file(p)
                obs.append(observer_numbers(odoc))
                obs_mats.append(loop_observer(odoc, p))
            else:
                gfs.append(load_gain_file(p))
        sims = [load_simulation(d) for d in simulation]
        check_unique_scenarios(sims)
        if baseline is not None and baseline not in [g.name for g in gfs]:
            raise InputError("--baseline", None, f"one of the design names {[g.name for g in gfs]}", f"'{baseline}'")
        data = compute_report(gfs, baseline=baseline, tf_sweep=not no_sweep, progress=_progress) if gfs else None
        in_loop = in_loop_norms(gfs, obs_mats, data.baseline if data is not None else None) if gfs and obs_mats else []
        files = write_report(data, out, obs, in_loop, sims)
        for f in files:
            _progress(f"wrote {f}")
    except typer.Exit:
        raise
    except Exception as exc:  # noqa: BLE001
        _fail(exc)


from dpdesign.cli.allocate import register as _register_allocate
_register_allocate(app)
from dpdesign.cli.simulate import register as _register_simulate
_register_simulate(app)


def main() -> None:  # console script entry point
    try:
        app()
    except KeyboardInterrupt:  # pragma: no cover
        typer.echo("interrupted", err=True)
        sys.exit(130)
