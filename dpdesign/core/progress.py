"""Progress of long computations: one sink for the whole process (the CLI sets it to its stderr
printer, which ``-q`` silences; a library user may set any callable), and :func:`report`, which the
computations call with one line of text.  Without a sink nothing is printed."""

from __future__ import annotations

from collections.abc import Callable

_sink: list[Callable[[str], None] | None] = [None]


def set_sink(sink: Callable[[str], None] | None) -> None:
    """Send progress lines to ``sink`` (None: drop them)."""
    _sink[0] = sink


def report(line: str) -> None:
    """One progress line (to the sink, if any)."""
    sink = _sink[0]
    if sink is not None:
        sink(line)
