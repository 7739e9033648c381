"""Warnings as values: a parameter that breaks a condition the thesis states, named by its
equation and the key path in the spec (no prose to be parsed).  Specs carry them from parsing,
design results from their specs; the CLI prints them on stderr and ``synth --json`` lists them.
Where the result would be meaningless the condition is an error instead (e.g. the observer's
structural assumptions, :class:`dpdesign.observer.assumptions.AssumptionError`)."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum


class WarningCode(StrEnum):
    """What kind of condition a :class:`ThesisWarning` is about."""

    #: the acceleration filter is not fast against the vessel's surge/sway time constants (5.54)
    FILTER_TIME_CONSTANT = "filter-time-constant"


@dataclass(frozen=True)
class ThesisWarning:
    """A stated thesis condition that a spec's parameter breaks: ``code``, the ``equation``
    (e.g. "(5.54)"), the ``file`` and ``key`` path of the parameter, and the ``message`` (which names the key and its value)."""

    code: WarningCode
    equation: str
    file: str | None
    key: str
    message: str

    def __str__(self) -> str:
        return f"{self.file}: {self.message}" if self.file else self.message

    def as_dict(self) -> dict:
        return {"code": str(self.code), "equation": self.equation, "file": self.file, "key": self.key,
                "message": self.message}
