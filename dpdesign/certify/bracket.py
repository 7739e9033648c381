"""How a step of the r_max bisection ended, and so how the final bracket [certified, upper]
of Corollary 5.1 / Theorem 4.2 ends: outcomes as values, each with the prose that the gain
files and messages carry.

Decided ends bound the r_max that the LMI can certify: the solver proved no certificate
exists at the rate (:attr:`BracketEnd.NOT_CERTIFIABLE`), the solver's certificate held in
float64 only up to a lower rate (:attr:`BracketEnd.VERIFIED_BELOW`), the frozen-rate
eigenvalue bound (A +/- r S_T not Hurwitz, rigorous), the frozen-loading bound of a
parameter-dependent certificate over a loading set (:mod:`dpdesign.certify.pdl`: Corollary 5.1 at
one loading of the set decided not certifiable there) or the search cap.  Undecided ends do
not: a solver failure after rescaling and fall-back (:attr:`BracketEnd.NUMERICAL`) or a
positive margin below what float64 can confirm (:attr:`BracketEnd.BELOW_RESOLUTION`); the
certified value is then still a valid lower bound, but where the bracket closed depends on
the solver's accuracy.
"""

from __future__ import annotations

from enum import StrEnum

import numpy as np


class BracketEnd(StrEnum):
    """Outcome of one bisection step; every one but CERTIFIED can end the bracket from above."""

    CERTIFIED = "certified"
    VERIFIED_BELOW = "verified-below"
    NOT_CERTIFIABLE = "not-certifiable"
    BELOW_RESOLUTION = "below-resolution"
    NUMERICAL = "numerical"
    FROZEN_RATE_BOUND = "frozen-rate-bound"
    #: a fixed-rate grid test (:mod:`dpdesign.certify.grid`) whose solver margin was positive but below the
    #: grid's threshold: decided (not certified on the grid), so that the answer does not depend on the solver's
    #: last bits near the boundary
    GRID_MARGIN = "grid-margin"
    SEARCH_CAP = "search-cap"
    FROZEN_LOADING_BOUND = "frozen-loading-bound"

    @property
    def undecided(self) -> bool:
        """True when the end does not bound the certifiable r_max (module docstring)."""
        return self in (BracketEnd.BELOW_RESOLUTION, BracketEnd.NUMERICAL)

    def describe(self, r_verified_rad_s: float | None = None) -> str:
        """The prose of this outcome (as stored in gain files as ``upper_reason``)."""
        if self is BracketEnd.VERIFIED_BELOW:
            return (f"certificate verified only up to {r_verified_rad_s:.6g} rad/s "
                    "(float64 re-check at r failed)")
        return _PROSE[self]

    @classmethod
    def from_reason(cls, reason: str) -> "BracketEnd":
        """The outcome of a stored ``upper_reason`` (gain files written before ``upper_end``
        was stored next to it); ValueError for prose no version of dpdesign wrote."""
        for end, text in _PROSE.items():
            if reason == text:
                return end
        if reason.startswith(_VERIFIED_BELOW_PREFIX):
            return cls.VERIFIED_BELOW
        raise ValueError(f"unknown r_max bracket end {reason!r}")


_VERIFIED_BELOW_PREFIX = "certificate verified only up to "
_PROSE = {
    BracketEnd.GRID_MARGIN: "not certified on the grid (solver margin below the grid test's threshold)",
    BracketEnd.CERTIFIED: "certified",
    BracketEnd.NOT_CERTIFIABLE: "not certifiable (solver optimal, margin <= 0)",
    BracketEnd.BELOW_RESOLUTION: "not certified (solver margin below the float64 verification resolution)",
    BracketEnd.NUMERICAL: ("not certified (numerical: solver failure or inaccurate result after rescaling and "
                           "fall-back)"),
    BracketEnd.FROZEN_RATE_BOUND: "frozen-rate eigenvalue bound (A_c +/- r S_T not Hurwitz)",
    BracketEnd.SEARCH_CAP: "search cap (no frozen-rate instability found)",
    BracketEnd.FROZEN_LOADING_BOUND: ("frozen-loading bound (Corollary 5.1 at one loading of the set is not "
                                      "certifiable there, so no parameter-dependent certificate is)"),
}


def bracket_end_of(rmax_section: dict) -> BracketEnd | None:
    """The bracket end of a gain file's ``rmax`` mapping: its ``upper_end`` key, or for files
    without one the outcome of its ``upper_reason`` prose; None when it states neither.
    ValueError for a value no version of dpdesign wrote."""
    return bracket_end_stated(rmax_section.get("upper_end"), rmax_section.get("upper_reason"))


def bracket_end_stated(upper_end: object, upper_reason: object) -> BracketEnd | None:
    """:func:`bracket_end_of` of an ``rmax`` section read into its ``upper_end`` and ``upper_reason``
    (each None where not stated)."""
    if upper_end is not None:
        return BracketEnd(str(upper_end))
    if upper_reason is not None:
        return BracketEnd.from_reason(str(upper_reason))
    return None


class DegreeBracket:
    """The deg/s view of a certified bracket [rmax_rad_s, upper_rad_s] (rad/s inside): mixed into
    every r_max result (nominal, common-P robust, parameter-dependent)."""

    rmax_rad_s: float
    upper_rad_s: float

    @property
    def rmax_deg_s(self) -> float:
        return float(np.rad2deg(self.rmax_rad_s))

    @property
    def upper_deg_s(self) -> float:
        return float(np.rad2deg(self.upper_rad_s))
