"""``dpdesign report``: the Markdown report from gain files and simulation folders
(:mod:`dpdesign.report`)."""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from dpdesign.cli.common import progress, reports_errors


@reports_errors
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
    from dpdesign.core.errors import InputError
    from dpdesign.files.gainfile import GainFile, read_gain_file
    from dpdesign.files.sim_results import load_simulation
    from dpdesign.report.controllers import compute_report
    from dpdesign.report.document import write_report
    from dpdesign.report.observers import observer_numbers
    from dpdesign.report.simulation import check_unique_scenarios, in_loop_norms

    gfs, obs, obs_files = [], [], []
    for p in gainfiles:
        gf = read_gain_file(p)
        if isinstance(gf, GainFile):
            gfs.append(gf)
        else:
            progress(f"report: {p}: observer (certificate re-verified)")
            obs.append(observer_numbers(gf.doc))
            obs_files.append(gf)
    sims = [load_simulation(d) for d in simulation]
    check_unique_scenarios(sims)
    if baseline is not None and baseline not in [g.name for g in gfs]:
        raise InputError("--baseline", None, f"one of the design names {[g.name for g in gfs]}", f"'{baseline}'")
    data = compute_report(gfs, baseline=baseline, tf_sweep=not no_sweep, progress=progress) if gfs else None
    in_loop = in_loop_norms(gfs, obs_files, data.baseline if data is not None else None) if gfs and obs_files else []
    files = write_report(data, out, obs, in_loop, sims)
    for f in files:
        progress(f"wrote {f}")
