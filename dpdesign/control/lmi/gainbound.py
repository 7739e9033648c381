"""Well-posed multiobjective designs when the infimum is approached by high gain (issue 14, item 1).

With a pole region that does not bound the poles (a sector and a half-plane) and the objectives
over one common X (5.31), (5.37), the infimum of the LMI bound can be approached only as X turns
singular and K = -Y X^-1 (5.32) grows without bound: minimising the level asks the solver for a
minimiser that does not exist, and it ends "optimal_inaccurate".  :func:`high_gain` detects it
from the conditioning of the solver's X in the scaled coordinates of :mod:`.conditioning`
(where a well-posed X is about unit diagonal).

The well-posed version fixes the level instead of minimising it: at a level g above the infimum
the LMIs have an interior, and an interior-point solver with no objective returns a central
point of it, with a well-conditioned X and a moderate gain.  The synthesis bisects on g
(:class:`LevelSearch`) and accepts a level only when its central solution re-verifies in float64
and its gain satisfies ||K||_2 <= max_gain: the spec's ``design.max_gain``, or an automatic bound
from the plant's own scales (:func:`automatic_bound`: a multiple of the norm of the LQR gain of
the performance weights, :func:`.conditioning.initial_gain`).  The gain grows as g approaches
the infimum, so the bound decides how close the design gets; result and gain file state it.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np

#: cond(X~) of a solver's solution above which the infimum is taken as approached by high gain
HIGH_GAIN_COND = 1e8
#: the automatic bound, in multiples of ||K_LQR||_2
AUTO_FACTOR = 1e3
#: relative width at which the level bisection stops
LEVEL_RTOL = 1e-4
#: at most this many fixed-level solves
MAX_LEVEL_SOLVES = 40


class LevelEnd(StrEnum):
    """Why the level bisection stopped: the bracket is narrow, or the gain bound held it back."""

    BRACKET = "bracket"
    GAIN_LIMITED = "gain-limited"
    BUDGET = "budget"
    #: the user's time budget ran out (:class:`~dpdesign.control.lmi.results.SynthesisOutcome`)
    TIME_LIMIT = "time-limit"


class GainBoundOrigin(StrEnum):
    """Who set the gain bound: the spec (``design.max_gain``) or the synthesis (automatic)."""

    SPEC = "spec"
    AUTOMATIC = "automatic"


@dataclass(frozen=True)
class GainBound:
    """A bound ||K||_2 <= value (original units) imposed by the synthesis, and why; with the
    level bisection's bracket (``infimum``: the solver's inaccurate minimum, not certified)."""

    value: float
    origin: GainBoundOrigin
    lqr_gain: float | None = None      # ||K_LQR||_2 of the performance weights, the scale used
    end: LevelEnd = LevelEnd.BRACKET
    lower_level: float | None = None   # the largest level not accepted (infeasible, uncertified or over the bound)
    infimum_estimate: float | None = None
    solves: int = 0

    @property
    def message(self) -> str:
        if self.origin is GainBoundOrigin.SPEC:
            return f"gain bounded at ||K||_2 <= {self.value:.6g} (design.max_gain)"
        scale = f" ({self.value / self.lqr_gain:.3g} x the LQR gain {self.lqr_gain:.4g})" if self.lqr_gain else ""
        return (f"infimum approached by high gain; bounded at ||K||_2 <= {self.value:.6g}{scale}; "
                "set design.max_gain to choose the bound, or add a disk to design.region")

    def as_dict(self) -> dict:
        return {"max_gain": self.value, "origin": str(self.origin), "lqr_gain_norm": self.lqr_gain,
                "level_search_end": str(self.end), "rejected_level": self.lower_level,
                "unbounded_infimum_estimate": self.infimum_estimate, "level_solves": self.solves,
                "message": self.message}


def high_gain(X_scaled: np.ndarray | None) -> bool:
    """True when the solver's X~ is numerically singular: K = -Y X^-1 grows without bound."""
    if X_scaled is None or not np.all(np.isfinite(X_scaled)):
        return False
    ev = np.linalg.eigvalsh(0.5 * (X_scaled + X_scaled.T))
    return bool(ev[0] <= ev[-1] / HIGH_GAIN_COND)


def automatic_bound(lqr_gain_norm: float | None) -> float | None:
    """The bound used when the spec sets none: :data:`AUTO_FACTOR` x ||K_LQR||_2 (None without an LQR gain)."""
    if lqr_gain_norm is None or not np.isfinite(lqr_gain_norm) or lqr_gain_norm <= 0:
        return None
    return AUTO_FACTOR * lqr_gain_norm
