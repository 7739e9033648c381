"""Command-line interface (typer): one module per command, :mod:`.common` for what they share.
Exit codes: see :mod:`dpdesign.core.errors`.  A command imports what it computes with only
when it runs, so ``dpdesign --version`` and the help load no numerics."""

from __future__ import annotations

import sys

import typer

from dpdesign import __version__
from dpdesign.cli import allocate, build, campaign, capability, export, new, regress, report, rmax, simulate, synth
from dpdesign.cli.common import set_options

app = typer.Typer(add_completion=False, no_args_is_help=True, rich_markup_mode=None,
                  help="dpdesign: certified DP controller design (Lindegaard 2003).\n\n"
                       "Exit codes: 0 ok, 1 check failed (r_max below limit, regression drift), "
                       "2 bad input, 3 numerical trouble, 4 infeasible, 5 time limit of a synthesis reached.")


def _version(value: bool):
    if value:
        typer.echo(f"dpdesign {__version__}")
        raise typer.Exit(0)


@app.callback()
def main_callback(
    traceback_: bool = typer.Option(False, "--traceback", help="Show Python tracebacks on errors."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress messages on stderr (warnings still show)."),
    strict: bool = typer.Option(False, "--strict", help="Warnings (likely unit mistakes, broken thesis conditions, "
                                "impractical gains) are errors: exit 2, nothing written."),
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True, help="Print the version."),
):
    set_options(traceback_, quiet, strict)


app.add_typer(rmax.rmax_app, name="rmax")
app.command("synth")(synth.synth)
app.command("regress")(regress.regress)
app.command("report")(report.report)
app.command("allocate")(allocate.allocate)
app.command("simulate")(simulate.simulate)
app.command("campaign")(campaign.campaign)
app.command("capability")(capability.capability)
app.command("export")(export.export)
app.command("new")(new.new)
app.command("build")(build.build)


#: the global options (of the callback above), accepted anywhere on the command line
GLOBAL_FLAGS = ("--traceback", "--quiet", "-q", "--strict")


def hoist_global_options(args: list[str]) -> list[str]:
    """``args`` with the global flags moved in front of the subcommand, so that
    ``dpdesign synth SPEC -o DIR -q`` works like ``dpdesign -q synth SPEC -o DIR``; nothing after
    a ``--`` is touched."""
    end = args.index("--") if "--" in args else len(args)
    flags = [a for a in args[:end] if a in GLOBAL_FLAGS]
    rest = [a for a in args[:end] if a not in GLOBAL_FLAGS]
    return flags + rest + args[end:]


def main() -> None:  # console script entry point
    try:
        app(args=hoist_global_options(sys.argv[1:]))
    except KeyboardInterrupt:  # pragma: no cover
        typer.echo("interrupted", err=True)
        sys.exit(130)
