"""A certified r_max written only to the digits its certificate supports (Corollary 5.1, Theorem 4.2).

The bisection of :mod:`dpdesign.certify.rmax` ends with a bracket [certified, first not certified] of
relative width at most rtol, but where inside the bracket its lower end falls depends on the path:
every feasible Lyapunov matrix is polished to the largest rate *it* proves, and which of the many
feasible matrices the solver returns depends on the last bits of its BLAS (OpenBLAS's Haswell and
Sandybridge kernels put the lower end of the same closed loop at 685.12 and 685.47 deg/s).  The raw
float is therefore not a reproducible number; only its digits down to the bracket's width are.

:func:`grid_bound` puts the result on the decimal grid of step h = 10^floor(log10(rtol r)) deg/s (at
most the bisection tolerance): the certified lower end rounded *down* to the grid (still certified:
the inequalities (5.28) are affine in r, so a P that holds at +/-r holds at every smaller rate), then
the grid points up to the bracket's upper end searched by bisection on their index, each tested by its
own margin SDP at that fixed rate and a float64 re-check of its P *at that rate* (no polishing, no
back-off).  The result is [largest certified grid point, first grid point not certified]: a test
at a fixed rate gives the same answer on every kernel unless the certifiable boundary lies within
the solver's accuracy (about 1e-8 relative) of that grid point, so both ends are reproducible with
high probability, and the bracket's width is one grid step (at most rtol relative).

When the first grid point above is not *decided* (a positive margin float64 cannot confirm, or
numerical trouble: :attr:`.bracket.BracketEnd.undecided`), the answer near it depends on the solver's
last bits (measured: a robust r_max whose grid search ended at 344.1 on one kernel and 344.3 on the
other), so the bound is rounded down to the grid ten times coarser: one digit less.

An r_max whose bisection ended on the solver's resolution (:attr:`.bracket.BracketEnd.BELOW_RESOLUTION`:
a positive margin float64 cannot confirm) has no reproducible digits beyond its order of magnitude;
:func:`resolution_limited_floor` gives the lower bound the report writes for it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from decimal import Decimal
from typing import Callable

from dpdesign.certify.bracket import BracketEnd

#: at most this many doublings above the bracket's upper end while its grid points still certify
MAX_GRID_TESTS = 40


def grid_exponent(rate: float, rtol: float) -> int:
    """e of the grid step 10^e: floor(log10(rtol * rate)) (``rate`` > 0 in the unit of the grid)."""
    if not (rate > 0 and math.isfinite(rate) and 0 < rtol < 1):
        raise ValueError(f"grid of a non-positive rate {rate!r} or tolerance {rtol!r}")
    return math.floor(math.log10(rtol * rate))


def grid_value(k: int, e: int) -> float:
    """The float nearest to the decimal k 10^e."""
    return float(Decimal(k).scaleb(e))


@dataclass(frozen=True)
class GridBound:
    """The bound on the grid: ``lower`` (certified) and ``upper`` (the first grid point above it not
    certified, or the bisection's upper end when the scan stopped), the step, how the upper end
    ended and how many fixed-rate tests ran."""

    lower: float
    upper: float
    step: float
    upper_end: BracketEnd
    tests: int
    #: the grid point whose fixed-rate certificate proves ``lower`` (``lower`` itself, or the finer
    #: grid point above it when an undecided upper end coarsened the grid)
    proof_point: float = float("nan")


def grid_bound(lower: float, upper: float, rtol: float, test: Callable[[float], BracketEnd],
               trusted: Callable[[float], bool]) -> GridBound:
    """The bound of the module docstring for a bisection bracket [``lower``, ``upper``] (certified,
    first not certified; in the grid's unit, deg/s).

    ``trusted(x)``: whether the bisection's own certificate re-verifies at the grid point x <= lower
    (convexity in r); ``test(x)``: a fixed-rate test at x, :attr:`BracketEnd.CERTIFIED` when its own
    certificate re-verifies at x, else how it failed.  The grid points between are searched by
    bisection on their index (the first grid point at or above ``upper`` is tested too, and the search
    goes on above it while it certifies): for a certification that holds at every rate below its
    boundary the result is the last certified grid point whatever the bracket it started from."""
    e = grid_exponent(lower, rtol)
    k_lo = math.floor(Decimal(repr(lower)).scaleb(-e))
    tests = 0
    while k_lo > 0 and not trusted(grid_value(k_lo, e)):
        tests += 1
        if test(grid_value(k_lo, e)) is BracketEnd.CERTIFIED:
            break
        k_lo -= 1
    if k_lo <= 0:
        raise ValueError(f"no grid point at or below the certified {lower!r} certifies")
    k_hi = max(k_lo + 1, math.ceil(Decimal(repr(upper)).scaleb(-e))) if math.isfinite(upper) else k_lo + 1
    end = BracketEnd.SEARCH_CAP
    for _ in range(MAX_GRID_TESTS):
        tests += 1
        out = test(grid_value(k_hi, e))
        if out is not BracketEnd.CERTIFIED:
            end = out
            break
        k_lo, k_hi = k_hi, k_hi + 2 * (k_hi - k_lo)
    else:
        return GridBound(grid_value(k_lo, e), grid_value(k_hi, e), float(Decimal(1).scaleb(e)), end, tests)
    while k_hi - k_lo > 1 and tests < 2 * MAX_GRID_TESTS:
        mid = (k_lo + k_hi) // 2
        tests += 1
        out = test(grid_value(mid, e))
        if out is BracketEnd.CERTIFIED:
            k_lo = mid
        else:
            k_hi, end = mid, out
    proof = grid_value(k_lo, e)
    if end.undecided:
        # the first grid point above was not decided (solver resolution or numerical trouble): near it the
        # answer depends on the solver's last bits, so the bound keeps one digit less (coarser grid, no test)
        k_lo, k_hi, e = k_lo // 10, k_lo // 10 + 1, e + 1
    return GridBound(grid_value(k_lo, e), grid_value(k_hi, e), float(Decimal(1).scaleb(e)), end, tests, proof)


def resolution_limited_floor(lower: float) -> float:
    """A lower bound cut at its first significant digit (rounded down), for a bound whose bracket ended
    below the solver's resolution: 26681.2 -> 20000."""
    if not (lower > 0 and math.isfinite(lower)):
        return lower
    e = math.floor(math.log10(lower))
    return grid_value(math.floor(Decimal(repr(lower)).scaleb(-e)), e)


__all__ = ["GridBound", "MAX_GRID_TESTS", "grid_bound", "grid_exponent", "grid_value", "resolution_limited_floor"]
