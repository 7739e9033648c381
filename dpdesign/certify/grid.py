"""A certified r_max written only to the digits its certificate supports (Corollary 5.1, Theorem 4.2).

The bisection of :mod:`dpdesign.certify.rmax` ends with a bracket [certified, first not certified] of
relative width at most rtol, but where inside the bracket its lower end falls depends on the path:
every feasible Lyapunov matrix is polished to the largest rate *it* proves, and which of the many
feasible matrices the solver returns depends on the last bits of its BLAS (OpenBLAS's Haswell and
Sandybridge kernels put the lower end of the same closed loop at 685.12 and 685.47 deg/s).  The raw
float is therefore not a reproducible number; only its digits down to the bracket's width are.

:func:`grid_bound` puts the result on the decimal grid of step h = 10^floor(log10(rtol r)) deg/s (at
most the bisection tolerance): the certified lower end rounded *down* to the grid, then the grid
points around the bracket searched by bisection on their index, each tested by its own margin SDP at
that fixed rate (certified only with a margin of at least :data:`GRID_MIN_MARGIN`) and a float64 re-
check of its P *at that rate* (no polishing, no back-off). The result is [largest certified grid
point, first grid point not certified]: a test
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
from collections.abc import Callable
from dataclasses import dataclass
from decimal import Decimal

from dpdesign.certify.bracket import BracketEnd

#: a fixed-rate grid test certifies only when the margin SDP's margin s (trace P = n, balanced coordinates)
#: is at least this.  Near the boundary s(r) is flat for the stiff DP loops (cs2-pid: s ~ 1e-7 over several
#: deg/s below its bisection's bracket [909.35, 910.17]), so where s crosses a smaller threshold depends on
#: the solver's last bits (at s -> 0 the float64 re-check itself flips: certified at 909.8 and not at 909.7
#: deg/s in one run; with 1e-7, 905.8 or 905.5 deg/s between OpenBLAS kernels); at 1e-6 the shipped designs'
#: grid values agree between kernels, at the price of reporting a lower bound below the bisection's (cs2-pid
#: 895.5 instead of 909.3 deg/s: what the certificate supports reproducibly)
GRID_MIN_MARGIN = 1e-6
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
    #: grid point above it when an undecided upper end coarsened the grid); NaN: none passed the test, and
    #: the bisection's own certificate proves ``lower``
    proof_point: float = float("nan")


def grid_bound(lower: float, upper: float, rtol: float, test: Callable[[float], BracketEnd]) -> GridBound:
    """The bound of the module docstring for a bisection bracket [``lower``, ``upper``] (certified,
    first not certified; in the grid's unit, deg/s).

    ``test(x)``: a fixed-rate test at the grid point x, :attr:`BracketEnd.CERTIFIED` when its own
    certificate re-verifies at x, else how it failed.  Every grid point of the answer is decided by this
    test alone (not by the bisection's certificates, whose polished rates the test need not reach): the
    grid point below ``lower`` first, then up to and beyond ``upper`` while it certifies (or down while
    it does not, by doubling steps), then bisection on the index; for a test that certifies at every
    rate below its own boundary the result is its last certified grid point whatever the bracket it
    started from."""
    e = grid_exponent(lower, rtol)
    k0 = math.floor(Decimal(repr(lower)).scaleb(-e))
    tests = 1
    out = test(grid_value(k0, e))
    end = BracketEnd.SEARCH_CAP
    if out is BracketEnd.CERTIFIED:
        k_lo = k0
        k_hi = max(k0 + 1, math.ceil(Decimal(repr(upper)).scaleb(-e))) if math.isfinite(upper) else k0 + 1
        for _ in range(MAX_GRID_TESTS):
            tests += 1
            out = test(grid_value(k_hi, e))
            if out is not BracketEnd.CERTIFIED:
                end = out
                break
            k_lo, k_hi = k_hi, k_hi + 2 * (k_hi - k_lo)
        else:
            return GridBound(grid_value(k_lo, e), grid_value(k_hi, e), float(Decimal(1).scaleb(e)), end, tests,
                             grid_value(k_lo, e))
    else:
        k_hi, end, step = k0, out, 1
        while True:
            k_lo = k0 - step
            if k_lo <= 0 or tests >= MAX_GRID_TESTS:
                # no grid point passes the test: the bisection's own certificate (at ``lower``) proves the
                # lower bound cut at its first significant digit (no proof point of the grid)
                cut = resolution_limited_floor(lower)
                return GridBound(cut, lower, cut, BracketEnd.GRID_MARGIN, tests)
            tests += 1
            out = test(grid_value(k_lo, e))
            if out is BracketEnd.CERTIFIED:
                break
            k_hi, end, step = k_lo, out, 2 * step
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


def significant(x: float, digits: int, up: bool) -> float:
    """``x`` > 0 rounded up (an upper bound) or down (a lower bound) to ``digits`` significant digits, so
    that a written bound stays a bound; a value already on those digits stays (1e-12 relative slack).
    Non-positive or non-finite values are returned unchanged.

    >>> significant(2.3420218, 4, up=True), significant(0.58381, 3, up=False), significant(0.25, 2, up=True)
    (2.343, 0.583, 0.25)
    """
    if not (x > 0 and math.isfinite(x)):
        return x
    e = math.floor(math.log10(x)) - digits + 1
    k = x / 10.0 ** e
    return grid_value(math.ceil(k * (1 - 1e-12)) if up else math.floor(k * (1 + 1e-12)), e)


def resolution_limited_floor(lower: float) -> float:
    """A lower bound cut at its first significant digit (rounded down), for a bound whose bracket ended
    below the solver's resolution: 26681.2 -> 20000."""
    if not (lower > 0 and math.isfinite(lower)):
        return lower
    e = math.floor(math.log10(lower))
    return grid_value(math.floor(Decimal(repr(lower)).scaleb(-e)), e)


__all__ = ["GRID_MIN_MARGIN", "GridBound", "MAX_GRID_TESTS", "grid_bound", "grid_exponent", "grid_value",
           "resolution_limited_floor", "significant"]
