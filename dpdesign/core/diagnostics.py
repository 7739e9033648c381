"""Warnings as values: a parameter that validates but breaks a condition the thesis states, or
that is almost surely a unit mistake (:mod:`dpdesign.modelling.plausibility`), named by its code,
the file and key path of the value, the value, what is wrong and what was probably meant (no
prose to be parsed).  Vessels and specs carry them from parsing, design results from their specs
and their own gains; the CLI prints them on stderr (also with ``-q``), lists them in every
``--json`` output, and ``--strict`` makes them errors (exit 2).  Where the result would be
meaningless the condition is an error instead (e.g. the observer's structural assumptions,
:class:`dpdesign.observer.assumptions.AssumptionError`)."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum


class WarningCode(StrEnum):
    """What kind of condition a :class:`SpecWarning` is about."""

    #: the acceleration filter is not fast against the vessel's surge/sway time constants (5.54)
    FILTER_TIME_CONSTANT = "filter-time-constant"
    #: a yaw-rate limit too low for any vessel (rad/s given as deg/s?)
    YAW_RATE_LIMIT = "implausible-yaw-rate-limit"
    #: natural frequencies Omega too high for the vessel's size (deg/s given as rad/s?)
    NATURAL_FREQUENCY = "implausible-natural-frequency"
    #: a mass far from a floating hull's for the vessel's length (and beam x draught)
    MASS = "implausible-mass"
    #: a certified design whose gains are many orders above the vessel's thrust per metre of error
    IMPRACTICAL_GAIN = "impractical-gain"
    #: a scenario's control period beyond the T_max of its gain file's sampled-data certificate
    SAMPLED_PERIOD = "sampled-period"


#: the codes of unit-mistake checks on the values of a spec (an error after one of them is blamed on it)
PLAUSIBILITY_CODES = (WarningCode.YAW_RATE_LIMIT, WarningCode.NATURAL_FREQUENCY, WarningCode.MASS)


@dataclass(frozen=True)
class SpecWarning:
    """A value that validates but is suspect: ``code``, the ``file`` and ``key`` path of the value,
    the ``value`` (as written, with its unit), the ``message`` (which names the key and its value
    and says what is wrong), the ``suggestion`` (what was probably meant, what to do) and, for a
    thesis condition, its ``equation`` (e.g. "(5.54)")."""

    code: WarningCode
    file: str | None
    key: str
    value: str
    message: str
    suggestion: str = ""
    equation: str | None = None

    def __str__(self) -> str:
        text = self.message + (f"; {self.suggestion}" if self.suggestion else "")
        return f"{self.file}: {text}" if self.file else text

    def as_dict(self) -> dict:
        return {"code": str(self.code), "file": self.file, "key": self.key, "value": self.value,
                "message": self.message, "suggestion": self.suggestion, "equation": self.equation}


def unique(warnings) -> tuple[SpecWarning, ...]:
    """``warnings`` in order, each once (a vessel shared by several specs warns once)."""
    return tuple(dict.fromkeys(warnings))
