"""What every command shares: global options (quiet, traceback, strict), progress on stderr, the
warnings (:class:`dpdesign.core.diagnostics.SpecWarning`: on stderr, also with ``-q``, since a warning
is about the result and not progress; with ``--strict`` an error, exit 2) and the mapping of errors
to messages and exit codes (:mod:`dpdesign.core.errors`)."""

from __future__ import annotations

import functools
import traceback

import typer

from dpdesign.core.errors import DpdesignError

_state = {"traceback": False, "quiet": False, "strict": False}


def set_options(show_traceback: bool, quiet: bool, strict: bool = False) -> None:
    _state["traceback"] = show_traceback
    _state["quiet"] = quiet
    _state["strict"] = strict


def report_warnings(warnings, shown: set | None = None) -> list[dict]:
    """Print each warning on stderr (also with ``-q``; each once when ``shown`` is the set of those
    printed before) and return them as the ``--json`` list; with ``--strict`` the first one is an
    error instead (exit 2, nothing written)."""
    from dpdesign.core.errors import StrictWarningError

    for w in warnings:
        if shown is not None and w in shown:
            continue
        if _state["strict"]:
            raise StrictWarningError(f"{w} [warning {w.code} made an error by --strict; without --strict it is "
                                     "a warning and the command goes on]")
        typer.echo(f"warning: {w}", err=True)
        if shown is not None:
            shown.add(w)
    return [w.as_dict() for w in warnings]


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
