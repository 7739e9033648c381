"""``dpdesign report``: the Markdown report from gain files and simulation folders
(:mod:`dpdesign.report`)."""

from __future__ import annotations

from pathlib import Path

import typer

from dpdesign.cli.common import progress, reports_errors


@reports_errors
def report(
    gainfiles: list[Path] = typer.Argument(None, metavar="GAINFILE", help="Gain files to put in the report."),
    out: Path = typer.Option(..., "-o", "--out", metavar="DIR", help="Output folder (report.md, PNG, CSV)."),
    baseline: str | None = typer.Option(None, "--baseline", metavar="NAME",
                                        help="Design name the ratios are normalised to "
                                             "(default: the design without acceleration feedback)."),
    no_sweep: bool = typer.Option(False, "--no-sweep", help="Skip the T_f sensitivity sweep."),
    simulation: list[Path] = typer.Option([], "--simulation", metavar="SIMDIR",
                                          help="A 'dpdesign simulate -o DIR' output folder "
                                               "to include (indicators, power; the thesis's Table 6.3 or Fig. "
                                               "7.14-7.16 where the scenario reproduces it); repeatable."),
    campaign: list[Path] = typer.Option([], "--campaign", metavar="DIR",
                                        help="A 'dpdesign campaign -o DIR' output folder "
                                             "to include (capability table and polar plot); repeatable."),
    observer_loading: str | None = typer.Option(None, "--observer-loading", metavar="first|all",
                                                help="Add each observer over the loading set with the first "
                                                     "(first) or every (all) controller of its model: loop "
                                                     "stability certified over the hull, the estimation-error "
                                                     "gain's grid maximum and certified bound (10-60 s a pair)."),
):
    """Write the Markdown design report: certified r_max, induced gains, T_f sensitivity, Bode plots;
    thesis Tables 6.1-6.3 beside the designs that reproduce the thesis.

    Observer gain files add the Fig. 4.4 section and, with controller gain files of the same
    vessel, the output-feedback norms (observer in the loop); --simulation folders add the
    closed-loop simulation results; --campaign folders the capability summary of a campaign.
    """
    from dpdesign.core.atomic import AtomicDirWriter
    from dpdesign.core.errors import InputError
    from dpdesign.pipeline.report import report_to_folder

    gainfiles = list(gainfiles or [])
    if not gainfiles and not campaign:
        raise InputError("GAINFILE", None, "at least one gain file (or a --campaign folder)", "none")
    if observer_loading not in (None, "first", "all"):
        raise InputError("--observer-loading", None, "first or all", f"'{observer_loading}'")
    AtomicDirWriter(out).check_target(out / "report.md")   # an unusable folder refused before the work
    files = report_to_folder(gainfiles, out, baseline, not no_sweep, simulation, progress, campaign,
                             observer_loading=observer_loading)
    for f in files:
        progress(f"wrote {f}")
