"""``dpdesign allocate``: thrust allocation with rudders (thesis chapter 7) from a demand CSV."""

from __future__ import annotations

from pathlib import Path

import typer

from dpdesign.cli.common import progress, report_warnings, reports_errors


@reports_errors
def allocate(
    vessel: Path = typer.Option(..., "--vessel", metavar="VESSEL",
                                help="Vessel spec (dpdesign.vessel/1) with thrusters."),
    input_: Path = typer.Option(..., "--input", metavar="DEMANDS.csv",
                                help="Demand CSV: t, tau_surge, tau_sway, tau_yaw (s, N, N, N m)."),
    output: Path = typer.Option(..., "--output", metavar="SETPOINTS.csv", help="Set-point CSV to write (atomically)."),
    alpha_max_deg: float | None = typer.Option(
        None, "--alpha-max-deg", metavar="DEG",
        help="Feasible sector half-width (Fig. 7.4); default: the sector inscribed "
             "in each rudder's attainable region."),
    layout: str = typer.Option("inward", "--layout", metavar="inward|symmetric",
                               help="Sector layout: inward (7.4.2) or symmetric."),
    r_o_mN: float = typer.Option(1.5, "--r-o-mN", metavar="MN", help="Anti-chattering offset r_o along x, mN (7.56)."),
    gamma_r: float = typer.Option(0.25, "--gamma-r", metavar="G",
                                  help="Continuity sector width gamma_r in (0, 1) (7.50)."),
    weighting: str = typer.Option("sat", "--weighting", metavar="sat|tanh|erf",
                                  help="Weighting function f: sat, tanh or erf (Fig. 7.9)."),
    rudder: list[str] | None = typer.Option(None, "--rudder", metavar="NAME",
                                            help="Rudder that may be used (repeatable); "
                                                 "default: all."),
):
    """Allocate commanded forces to shaft speeds and rudder angles (7.3.6, 7.4.2, (D.45)-(D.49)).

    Demands the thrusters cannot produce are scaled (surge and sway first, the yaw
    moment kept as long as possible) and flagged ``saturated``.
    """
    from dpdesign.allocation.allocator import ThrustAllocator
    from dpdesign.allocation.force import WEIGHTINGS, AllocationSettings
    from dpdesign.core.errors import InputError
    from dpdesign.pipeline.inputs import load_vessel, read_demands, write_setpoints

    if layout not in ("inward", "symmetric"):
        raise InputError("--layout", None, "inward or symmetric", f"'{layout}'")
    if weighting not in WEIGHTINGS:
        raise InputError("--weighting", None, f"one of {sorted(WEIGHTINGS)}", f"'{weighting}'")
    if not (0 < gamma_r < 1):
        raise InputError("--gamma-r", None, "a number in (0, 1)", f"{gamma_r}")
    if not (r_o_mN >= 0):
        raise InputError("--r-o-mN", None, "a non-negative offset in mN", f"{r_o_mN}")
    if alpha_max_deg is not None and not (0 <= alpha_max_deg < 90):
        raise InputError("--alpha-max-deg", None, "a half-width in [0, 90) deg", f"{alpha_max_deg}")
    v = load_vessel(vessel)
    report_warnings(v.warnings)
    rnames = {t.name for t in v.thrusters if t.type == "propeller-rudder"}
    for r in rudder or []:
        if r not in rnames:
            raise InputError("--rudder", None, f"one of the propeller-rudder pairs {sorted(rnames)}", f"'{r}'")
    demands = read_demands(input_)
    settings = AllocationSettings(alpha_max_deg=alpha_max_deg, layout=layout, r_o_N=(r_o_mN * 1e-3, 0.0),
                                  gamma_r=gamma_r, weighting=weighting,
                                  rudders=tuple(rudder) if rudder else None)
    alloc = ThrustAllocator(v, settings)
    res = alloc.allocate(demands.tau_c)
    write_setpoints(output, demands.t, res, rnames)
    widths = ", ".join(f"{alloc.model.thrusters[k].name} {a:.2f} deg" for k, a in alloc.alpha_max_deg.items())
    progress(f"allocate: {len(demands.t)} samples, {int(res.saturated.sum())} saturated; "
             f"sector half-width {widths}; wrote {output}")
