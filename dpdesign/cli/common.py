"""What every command shares: global options (quiet, traceback), progress on stderr, and the
mapping of errors to messages and exit codes (:mod:`dpdesign.core.errors`)."""

from __future__ import annotations

import functools
import traceback

import typer

from dpdesign.core.errors import DpdesignError

_state = {"traceback": False, "quiet": False}


def set_options(show_traceback: bool, quiet: bool) -> None:
    _state["traceback"] = show_traceback
    _state["quiet"] = quiet


def progress(msg: str) -> None:
    """A progress line on stderr (not with ``-q``)."""
    if not _state["quiet"]:
        typer.echo(msg, err=True)


def fail(exc: BaseException) -> None:
    """Report ``exc`` and exit: a dpdesign error with its message and exit code, anything else
    as an internal error (exit 3); the traceback only with ``--traceback``."""
    if _state["traceback"]:
        traceback.print_exc()
    if isinstance(exc, DpdesignError):
        typer.echo(f"error: {exc.message}", err=True)
        raise typer.Exit(exc.exit_code)
    typer.echo(f"internal error: {type(exc).__name__}: {exc} (re-run with --traceback)", err=True)
    raise typer.Exit(3)


def reports_errors(command):
    """Decorate a command so that every exception but its own exit is reported by :func:`fail`."""
    @functools.wraps(command)
    def run(*args, **kwargs):
        try:
            return command(*args, **kwargs)
        except typer.Exit:
            raise
        except Exception as exc:  # noqa: BLE001 - mapped to exit codes
            fail(exc)
    return run
