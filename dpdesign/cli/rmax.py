"""``dpdesign rmax check``: recompute and certify the yaw-rate bound of gain files
(controller: Corollary 5.1; observer: Theorem 4.2)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import typer

from dpdesign.cli.common import progress, reports_errors

rmax_app = typer.Typer(no_args_is_help=True, help="Certified yaw-rate bounds (Corollary 5.1, Theorem 4.2).")


@rmax_app.command("check")
@reports_errors
def rmax_check(
    gainfiles: list[Path] = typer.Argument(..., metavar="GAINFILE", help="Gain files (dpdesign.gains/1)."),
    limit: float | None = typer.Option(None, "--limit", metavar="DEG_PER_S", help="Yaw-rate limit in deg/s "
                                          "(default: the vessel's physical limit stored in each file)."),
    json_: bool = typer.Option(False, "--json", help="Print one JSON object per file (a list)."),
    rtol: float | None = typer.Option(None, "--rtol", metavar="RTOL",
                                      help="Relative bracket width (default: the file's)."),
    bisect: bool = typer.Option(False, "--bisect", help="Always resolve the bracket by bisection (from 40 states "
                                "the check first tries one margin SDP at the limit, which proves r_max >= limit "
                                "without resolving it; the bisection there takes ~20 SDPs of 1-70 s each)."),
):
    """Recompute and certify r_max of each gain file (controller: Corollary 5.1; observer:
    Theorem 4.2) and compare it with the limit.

    Exit 0 when every r_max >= limit, 1 when not, 2 for bad input.
    """
    from dpdesign.certify.rmax import RATE_ONLY_STATES, RmaxSolver
    from dpdesign.control.backstepping import RMAX_SCOPE
    from dpdesign.control.robust import CertifiedBy, check_pdl_of, robust_certified_by, robust_rmax_of
    from dpdesign.core.errors import InfeasibleError, InputError
    from dpdesign.observer.model import mirror_from_state_names
    from dpdesign.pipeline.inputs import GainFileKind, read_gains, stored_hull_checks

    if limit is not None and not limit > 0:
        raise InputError("--limit", None, "a positive yaw-rate limit in deg/s", f"{limit}")
    if rtol is not None and not (1e-6 <= rtol <= 0.1):
        raise InputError("--rtol", None, "a relative tolerance in [1e-6, 0.1]", f"{rtol}")
    jobs = []  # (path, name, A, S_T, mirror, limit from file, rtol, stored deg/s)
    scope = {}  # path -> what the certified r_max covers (backstepping gain files)
    laws = {}   # path -> controller gain file (for the robust r_max over its loading set)
    for p in gainfiles:
        gf = read_gains(p, verify_observer=False, allow_lti=True)   # r_max is recomputed, not trusted
        stored = gf.stored_rmax_deg_s
        if gf.kind is GainFileKind.LTI:
            if gf.S_T is None:
                raise InputError(str(p), "plant.S_T", "a plant with a rotation structure S_T for an r_max "
                                 "(Corollary 5.1)", "no S_T")
            if limit is None:
                raise InputError("--limit", None, "a yaw-rate limit in deg/s for a 'kind: lti-plant' gain file "
                                 "(it carries no vessel limit)", "none")
            jobs.append((gf.path, gf.name, gf.A, gf.S_T, None, limit, gf.rtol, stored))
        elif gf.kind is GainFileKind.CONTROLLER:
            laws[str(gf.path)] = gf
            cl = gf.closed_loop()
            jobs.append((gf.path, gf.name, cl.A, cl.S_T, cl.mirror, gf.yaw_rate_limit_deg_s, gf.rtol, stored))
            if gf.backstepping is not None:
                scope[str(gf.path)] = RMAX_SCOPE
        else:
            ss = gf.state_space
            # the port-starboard symmetry synth used (from the state names; checked exactly before use)
            mirror = mirror_from_state_names(gf.states) if len(gf.states) == ss.A.shape[0] else None
            jobs.append((p, gf.name, ss.A, ss.S_z, mirror, gf.yaw_rate_limit_deg_s, gf.rtol, stored))
    out, all_ok = [], True
    for path, name, A, S, mirror, lim_file, rt, stored in jobs:
        lim = limit if limit is not None else lim_file
        try:
            solver = RmaxSolver(rtol=rtol or rt)
            r = (solver.certify_rate(A, S, math.radians(lim))
                 if not bisect and A.shape[0] >= RATE_ONLY_STATES else None)
            at_limit = r is not None
            if r is None:
                r = solver.solve(A, S, mirror)
            elif not json_:
                progress(f"{name}: r_max >= {lim:g} deg/s proved by one margin SDP at the limit (bracket not "
                         "resolved; --bisect resolves it)")
            rec = {"file": str(path), "name": name, "rmax_rad_s": r.rmax_rad_s,
                   "rmax_deg_s": r.rmax_deg_s, "bracket_deg_s": [r.rmax_deg_s, r.upper_deg_s],
                   "limit_deg_s": lim,
                   "ok": bool(r.rmax_rad_s >= math.radians(lim) if at_limit else r.rmax_deg_s >= lim),
                   "certificate": r.check.as_dict(),
                   "converged": r.converged, "solver": r.solver, "solves": r.solves,
                   "elapsed_s": r.elapsed_s}
            if stored is not None:
                rec["stored_rmax_deg_s"] = stored
            if at_limit:
                rec["proved_at_limit"] = True
            elif not r.converged:
                progress(f"warning: {name}: the bracket was closed by numerical trouble "
                         f"({r.upper_reason}); the certified value is still a valid lower bound")
        except InfeasibleError as exc:
            rec = {"file": str(path), "name": name, "rmax_rad_s": 0.0, "rmax_deg_s": 0.0,
                   "limit_deg_s": lim, "ok": False, "reason": exc.message}
        if str(path) in scope:
            rec["scope"] = scope[str(path)]
        law = laws.get(str(path))
        if law is not None and law.loading is not None:
            try:
                rr = robust_rmax_of(law, law.loading, rtol or rt)
                rec["robust"] = {"rmax_rad_s": rr.rmax_rad_s, "rmax_deg_s": rr.rmax_deg_s,
                                 "bracket_deg_s": [rr.rmax_deg_s, rr.upper_deg_s], "upper_end": rr.upper_end,
                                 "vertices": len(rr.vertices), "limiting_vertex": rr.limiting_vertex,
                                 "certificate_ok": rr.ok, "ok": bool(rr.ok and rr.rmax_deg_s >= lim)}
                if law.pdl is not None:
                    # the stored parameter-dependent certificate, re-verified at the vertices (no solve)
                    chk = check_pdl_of(law, law.loading, law.pdl.rmax_rad_s, law.pdl.P)
                    pd = {"rmax_deg_s": law.pdl.rmax_deg_s, "certificate_ok": chk.ok, "check": chk.as_dict()}
                    rec["robust"]["parameter_dependent"] = pd
                    if not chk.ok:
                        rec["robust"]["ok"] = False
                        rec["robust"]["reason"] = ("the stored parameter-dependent certificate does not satisfy its "
                                                   "vertex and pair inequalities in float64")
                    elif (robust_certified_by(rr.rmax_deg_s, law.pdl.rmax_deg_s, chk.ok)
                          is CertifiedBy.PARAMETER_DEPENDENT):
                        rec["robust"]["ok"] = bool(rr.ok and law.pdl.rmax_deg_s >= lim)
                hulls = stored_hull_checks(law)
                if hulls:
                    rec["robust"]["hull_hinf"] = {label: {"hinf_upper": level, "certificate_ok": hc.ok,
                                                          "check": hc.as_dict()}
                                                  for label, (level, hc) in hulls.items()}
                    bad = [label for label, (_, hc) in hulls.items() if not hc.ok]
                    if bad:
                        rec["robust"]["ok"] = False
                        rec["robust"]["reason"] = ("the stored hull H-inf certificate of " + ", ".join(bad)
                                                   + " does not satisfy its vertex and pair inequalities in float64")
            except InfeasibleError as exc:
                rec["robust"] = {"rmax_deg_s": 0.0, "ok": False, "reason": exc.message}
            rec["ok"] = bool(rec["ok"] and rec["robust"]["ok"])
        all_ok &= rec["ok"]
        out.append(rec)
    if json_:
        typer.echo(json.dumps(out, indent=2))
    else:
        for rec in out:
            verdict = "OK  " if rec["ok"] else "FAIL"
            extra = (f"(certified at the limit, bracket not resolved; upper bound {rec['bracket_deg_s'][1]:.1f})"
                     if rec.get("proved_at_limit") else
                     f"(certified; first value not certified {rec['bracket_deg_s'][1]:.1f})"
                     if "bracket_deg_s" in rec else f"({rec.get('reason', '')})")
            typer.echo(f"{verdict} {rec['name']}: r_max = {rec['rmax_deg_s']:.1f} deg/s "
                       f"{'>=' if rec['ok'] else '<'} limit {rec['limit_deg_s']:g} deg/s {extra}")
            if "scope" in rec:
                typer.echo(f"     {rec['scope']}")
            rb = rec.get("robust")
            if rb is not None:
                if "reason" in rb:
                    typer.echo(f"     robust over the loading set: FAIL ({rb['reason']})")
                else:
                    typer.echo(f"     robust over {rb['vertices']} loading vertices (one P, Corollary 5.1 at each): "
                               f"r_max = {rb['rmax_deg_s']:.1f} deg/s {'>=' if rb['ok'] else '<'} limit "
                               f"{rec['limit_deg_s']:g} deg/s (limiting vertex: {rb['limiting_vertex']})")
                pd = rb.get("parameter_dependent")
                if pd is not None and pd["certificate_ok"]:
                    typer.echo(f"     stored parameter-dependent certificate (one P_i per vertex) re-verified at "
                               f"r_max = {pd['rmax_deg_s']:.1f} deg/s")
                for label, h in (rb.get("hull_hinf") or {}).items():
                    typer.echo(f"     stored H-inf bound {h['hinf_upper']:.4g} of {label} over the loading hull: "
                               f"certificate (one P_i per vertex) {'re-verified' if h['certificate_ok'] else 'FAILS'}")
    raise typer.Exit(0 if all_ok else 1)

