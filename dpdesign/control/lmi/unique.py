"""The second stage of the LMI synthesis: a unique, hence reproducible, gain.

The optimum of the multiobjective problem of 5.3.2 ((5.31), (5.37), (5.41) over one common X) is
flat: many (X, Y) reach the optimal H-inf level gamma* to solver tolerance, and which one an
interior-point solver returns depends on the last bits of its BLAS (OpenBLAS's Haswell and
Sandybridge kernels gave gains K = -Y X^-1 (5.32) that differ at 1e-3 and certified r_max values
1954 and 1947 deg/s for the same spec).  A report written from such a K is not reproducible.

After the level search (the first stage), the second stage therefore re-solves the same LMIs with

* the level fixed at a cap just above the optimum, :func:`level_cap`: (1 + :data:`LEVEL_RTOL`)
  gamma*, rounded *up* to :data:`CAP_DIGITS` significant decimal digits, so that the cap itself
  does not carry the first stage's last bits;
* every strict inequality imposed with the margin :data:`MARGIN` (F <= -MARGIN I in the scaled
  coordinates of :mod:`.conditioning`, instead of :data:`.objectives.EPS_LMI`), which leaves room
  for the rounding of K below;
* the strictly convex objective ||X||_F^2 + ||Y||_F^2 (scaled coordinates): a strictly convex
  function has at most one minimiser on the convex feasible set, so every solver that meets its
  tolerance returns the same point up to that tolerance (measured: K within 1e-8 relative between
  the two kernels, against 1e-3 for the first stage).

The gain is then rounded to the power-of-two grid of :func:`quantise_gain` (2^-:data:`GAIN_BITS`
of its largest entry, about 4e-6 relative), coarse against the 1e-8 agreement, so both kernels
write the same bits with high probability (a straddled grid point has a probability of about the
agreement over the grid step per entry), and Y = -K X is formed from the rounded K.  Nothing of
the second stage is trusted: every inequality is re-checked in float64 at (X, -K_q X) with the
level at the cap (:func:`.objectives.check_lmis`), and the caller's independent closed-loop
certificate (poles, Hamiltonian H-inf norm, certified r_max) runs on the rounded K as on every
design.  Where the second stage does not apply (an H2 objective, a mixed design, the
large-problem path, the gain-bounded level search) or does not pass, the first stage's certified
point stands and the result says so (:class:`Uniqueness`).

Cost: the certified level rises by at most LEVEL_RTOL (0.1 %) plus the decimal rounding of the cap.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

#: relative level above the first stage's certified optimum at which the second stage is posed
LEVEL_RTOL = 1e-3
#: significant decimal digits of the level cap (rounded up)
CAP_DIGITS = 5
#: margin of every strict inequality in the second stage (scaled coordinates)
MARGIN = 1e-4
#: the gain is rounded to multiples of 2^(ceil(log2 max|K~_ij|) - GAIN_BITS) (scaled coordinates)
GAIN_BITS = 18


class Uniqueness(StrEnum):
    """How the returned gain was chosen among the near-optimal ones."""

    #: the second stage's unique minimiser, rounded (:func:`quantise_gain`) and re-certified
    UNIQUE = "unique"
    #: the first stage's point: the second stage does not apply to these goals or did not pass
    FIRST_STAGE = "first-stage"


@dataclass(frozen=True)
class SecondStage:
    """What the second stage did: ``uniqueness``, the level cap (original units; None when not
    posed), the solver status and why the first stage stands (empty when UNIQUE)."""

    uniqueness: Uniqueness
    level_cap: float | None = None
    status: str = ""
    reason: str = ""

    def as_dict(self) -> dict:
        return {"uniqueness": self.uniqueness.value, "level_cap": self.level_cap, "status": self.status,
                "reason": self.reason, "level_rtol": LEVEL_RTOL, "margin": MARGIN, "gain_bits": GAIN_BITS}


def level_cap(level: float) -> float:
    """(1 + LEVEL_RTOL) ``level`` rounded up to CAP_DIGITS significant decimal digits (a decimal
    number: two levels that differ in their last bits give the same cap unless they straddle a
    grid point 1e-5 apart)."""
    x = (1.0 + LEVEL_RTOL) * float(level)
    if not (np.isfinite(x) and x > 0):
        raise ValueError(f"level cap of a non-positive level {level!r}")
    e = math.floor(math.log10(x)) - (CAP_DIGITS - 1)
    step = 10.0 ** e
    cap = float(f"{math.ceil(x / step) * step:.{CAP_DIGITS}g}")
    if cap < x:     # the decimal rounding of the print went below x
        cap = float(f"{cap + step:.{CAP_DIGITS}g}")
    return cap


def quantise_gain(Ks: np.ndarray) -> np.ndarray:
    """``Ks`` rounded to the nearest multiple of 2^(ceil(log2 max|Ks_ij|) - GAIN_BITS) (exact in
    floating point: a power of two times an integer below 2^53)."""
    Ks = np.asarray(Ks, dtype=float)
    top = float(np.max(np.abs(Ks))) if Ks.size else 0.0
    if top == 0.0 or not np.isfinite(top):
        return Ks.copy()
    u = 2.0 ** (math.ceil(math.log2(top)) - GAIN_BITS)
    return np.round(Ks / u) * u


def second_stage_problem(ps, goals, groups: tuple[str, ...], cap_scaled: float, rmax_param: float | None,
                         bounds: dict):
    """The cvxpy problem of the second stage in scaled coordinates: the LMIs of ``groups``
    (:func:`.objectives.build_constraints` with margin MARGIN), the level g <= ``cap_scaled``,
    minimise ||X||_F^2 + ||Y||_F^2.  ``rmax_param``: the (margined) rate of (5.41); ``bounds``:
    the scaled values of the other bound parameters (``hinf_bound``, ``h2_bound_sq`` keys of the
    variables' params).  Returns (variables, problem)."""
    import cvxpy as cp

    from dpdesign.control.lmi.objectives import build_constraints

    v, cons, _ = build_constraints(ps, goals, groups, MARGIN)
    for key, par in v.params.items():
        par.value = rmax_param if key == "rmax" else bounds[key]
    cons = cons + [v.g <= cap_scaled]
    return v, cp.Problem(cp.Minimize(cp.sum_squares(v.X) + cp.sum_squares(v.Y)), cons)


__all__ = ["CAP_DIGITS", "GAIN_BITS", "LEVEL_RTOL", "MARGIN", "SecondStage", "Uniqueness", "level_cap",
           "quantise_gain", "second_stage_problem"]
