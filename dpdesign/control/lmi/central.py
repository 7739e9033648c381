"""H-inf state feedback with the closed-loop poles in a region, from the central controllers of the
game Riccati equation: a one-parameter family searched for its lowest member in the region.

For a plant with D_zw = 0 and a regular D_zu, every level g above the H-inf optimum g* has the central
(full-information) controller K(g) = R^-1 (B_u^T P_g + N^T) of the game Riccati equation of
:mod:`.riccati` (the Riccati form of the bounded-real lemma (5.31)), with
||T_zw||_inf < g.  As g falls to g* the gain grows without bound and some closed-loop poles run off to
infinity; as g grows, K(g) tends to the LQR gain of the same weights.  A pole region made of
half-planes Re s < -a and disks |s + c| < q (5.34)-(5.40) therefore typically excludes the levels just
above g* (the disk) and admits the others, and the design of this module is the member at the lowest
level whose poles lie in the region (a geometric scan up from g*, then bisection in log(g / g* - 1)).

Why: the multiobjective LMIs impose one Lyapunov matrix X on the bounded-real inequality and on every
region piece (5.37), which is conservative, and their interior-point solve grows like n^6 (about 40 s
at 40 states, minutes at 80).  The central family costs one Riccati equation per step (0.5-2 s for a
whole search at 40-80 states) and, once K is fixed, each promise is certified with its own Lyapunov
matrix (:func:`~dpdesign.control.lmi.decode.certify_closed_loop_gain`): per region
piece the solution of a Lyapunov equation, for H-inf the closed loop's bounded-real Riccati solution
just above its achieved norm, re-checked in float64 (formed in double-double where float64 cannot tell,
:mod:`dpdesign.certify.brl`).  On random_plant(40) / (80) with a half-plane 0.05 and a disk 5 it
certifies 2.1624781 / 1.5848458 (achieved 2.1624716 / 1.5848410) where the common-X LMIs certify
2.1641202 (Clarabel) / 1.5899375 (SCS at eps 5e-6); benchmarks/bench_lmi.py --scale measures both.

With a prescribed r_max (5.41) (from :data:`CENTRAL_STATES` states): the lowest member in the region is
found first; if its closed loop has an r_max certificate (Corollary 5.1) at the prescribed rate (its own
Lyapunov matrix P: one margin SDP, :meth:`dpdesign.certify.rmax.RmaxSolver.certify_rate`) it is the design;
else the search goes on above it, a member being accepted only with such a certificate (the previous
member's P polished, else a margin SDP), to :data:`RMAX_EXCESS_RTOL`.

It is not an optimum: the family is one curve in the gain space.  The synthesis uses it where the LMIs
are expensive (:data:`CENTRAL_STATES` states and more) and falls back to them when no member is
certified; it does not apply to sectors or strips (no closed-form Lyapunov certificate per piece) or an
H2 goal.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import scipy.linalg as sla

from dpdesign.control.lmi import riccati
from dpdesign.control.lmi.objectives import DesignGoals, neg_check
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.regions import RegionPiece

#: from this many states on, a certified member of the central family is the design and the
#: multiobjective LMIs run only when there is none (below, the interior-point LMIs take seconds)
CENTRAL_STATES = 40
#: region pieces with a closed-form Lyapunov certificate for a fixed gain
KINDS = ("half-plane", "disk")
#: first relative excess over the optimum tried, and the growth of the scan
FIRST_EXCESS = 1e-5
GROWTH = 2.0
#: the scan stops at this relative excess at the latest
MAX_EXCESS = 1e3
#: the scan stops early once g >= 2 g* and K(g) changes by less than this (relative) when g doubles:
#: the members have settled on the large-level limit (the LQR gain of the same weights)
SETTLED_RTOL = 1e-2
#: bisection to this ratio of the excess bracket (about 1e-3 relative in g - g*, 1e-5 relative in g)
EXCESS_RTOL = 1e-3
#: the first step of a scan that starts above a known excess (``after`` of :func:`search`)
AFTER_FIRST_GROWTH = 1.25
#: the same with a prescribed r_max, where each member in the region costs a margin SDP (~1 s at 40 states,
#: ~5 s at 80): 1e-2 of the excess (random_plant(40), excess 0.036: 3.6e-4 relative in g), 6 steps instead of 10
RMAX_EXCESS_RTOL = 1e-2
#: the eigenvalue screen before a member's float64 region certificate: every eigenvalue this far
#: inside every piece (relative to the piece's scale)
REGION_MARGIN = 1e-6


class CentralOutcome(StrEnum):
    """How the central-family attempt of a synthesis ended (the ``status`` of its Attempt record)."""

    CERTIFIED = "certified"
    NO_MEMBER = "no member in the region"
    NOT_CERTIFIED = "member not certified"


@dataclass(frozen=True)
class CentralDesign:
    """The lowest member of the central family found in the region (scaled coordinates)."""

    K: np.ndarray
    level: float          # g of the member (the Riccati equation's level, above its achieved norm)
    optimum: float        # g* (upper end of the gamma-iteration's bracket)
    steps: int            # Riccati equations solved by the search
    region_active: bool   # False: the member at g* (1 + FIRST_EXCESS) already meets the region

    @property
    def excess(self) -> float:
        """g / g* - 1."""
        return self.level / self.optimum - 1.0


def applies(p: LtiPlant, goals: DesignGoals) -> bool:
    """Whether the central family is a candidate: an H-inf objective with a pole region of half-planes
    and disks only, D_zw = 0, no H2 goal, no H-inf bound; a prescribed r_max (5.41) only from
    :data:`CENTRAL_STATES` states (each member then needs its own r_max certificate, a margin SDP; below,
    the multiobjective LMIs are fast and handle it as they always did)."""
    return (goals.objective == "hinf" and bool(goals.region) and all(pc.kind in KINDS for pc in goals.region)
            and not goals.uses_h2 and goals.hinf_bound is None
            and (goals.rmax_rad_s is None or (p.S_T is not None and p.n >= CENTRAL_STATES))
            and not np.any(p.D_zw != 0))


def _scale(pc: RegionPiece) -> float:
    return max(float(np.max(np.abs(pc.alpha))), 1e-300)


def in_region(A: np.ndarray, region: tuple[RegionPiece, ...], margin: float = REGION_MARGIN) -> bool:
    """Every eigenvalue of A inside every piece, by at least ``margin`` times the piece's scale
    (lambda_max of the characteristic function (5.35) at the eigenvalue)."""
    ev = np.linalg.eigvals(A)
    if not np.all(np.isfinite(ev)):
        return False
    return all(pc.margin(z) < -margin * _scale(pc) for pc in region for z in ev)


def region_certificate(Acl: np.ndarray, region: tuple[RegionPiece, ...]) -> dict | None:
    """Each piece's own Lyapunov matrix for the fixed closed loop A_cl, with the float64 re-check of
    its LMI (5.37): half-plane Re s < -a: (A_cl + a I) X_p + X_p (A_cl + a I)^T = -I; disk |s + c| < q:
    M X_p M^T - X_p = -I, M = (A_cl + c I) / q.  The checks (name -> LmiCheck, eigenvalues of -X_p and
    of the region matrix), or None when a Lyapunov equation cannot be solved or a piece is not a
    half-plane or a disk."""
    checks = {}
    eye = np.eye(Acl.shape[0])
    try:
        for pc in region:
            if pc.kind == "half-plane":
                Xp = sla.solve_continuous_lyapunov(Acl + 0.5 * pc.alpha[0, 0] * eye, -eye)
            elif pc.kind == "disk":
                q, c = -pc.alpha[0, 0], pc.alpha[0, 1]
                Xp = sla.solve_discrete_lyapunov((Acl + c * eye) / q, eye)
            else:
                return None
            Xp = 0.5 * (Xp + Xp.T)
            if not np.all(np.isfinite(Xp)):
                return None
            checks[f"region: {pc.label} (own X) X_positive"] = neg_check("X_p positive", -Xp)
            checks[f"region: {pc.label} (own X)"] = neg_check(f"region {pc.label}", pc.lmi(Xp, Acl @ Xp))
    except (np.linalg.LinAlgError, ValueError):
        return None
    return checks


def certified_in_region(Acl: np.ndarray, region: tuple[RegionPiece, ...]) -> bool:
    """The eigenvalue screen of :func:`in_region`, then every piece's float64 certificate."""
    if not in_region(Acl, region):
        return False
    checks = region_certificate(Acl, region)
    return checks is not None and all(c.ok for c in checks.values())


def search(p: LtiPlant, region: tuple[RegionPiece, ...], bracket: tuple[float, float],
           accept=None, deadline=None, rtol: float = EXCESS_RTOL, after: float | None = None) -> CentralDesign | None:
    """The central member at the lowest level (to :data:`EXCESS_RTOL`) with its poles in ``region``
    (:func:`certified_in_region`: the float64 certificate of every piece passes) and ``accept(K)`` true
    (e.g. a gain bound, an r_max certificate), or None when no level up to g* (1 + MAX_EXCESS) gives one.
    ``bracket``: :func:`.riccati.gamma_bracket` of ``p``; ``deadline()``: called before each Riccati solve (it
    may raise to end the search); ``rtol``: the final ratio of the excess bracket; ``after``: an excess known
    not to be accepted (the scan starts above it, e.g. the region-only member when r_max is added)."""
    game = riccati.GameSolver(p)
    if not game.ok:
        return None
    g_opt = float(bracket[1])
    steps = 0

    def member(s: float):
        """(K(g), whether it is accepted) at g = g* (1 + s); K None when the Riccati equation fails."""
        nonlocal steps
        if deadline is not None:
            deadline()
        steps += 1
        sol = game.solve(g_opt * (1.0 + s))
        if sol is None:
            return None, False
        K = sol[1]
        ok = certified_in_region(p.A - p.B_u @ K, region) and (accept is None or accept(K))
        return K, ok

    lo, s = (0.0, FIRST_EXCESS) if after is None else (after, after * AFTER_FIRST_GROWTH)
    K, ok = member(s)
    first = ok
    while not ok:
        K_prev = K
        # from ``after``: 1.25, then 2, 4, ... times it (a first bracket of 1.25 saves two bisection steps
        # when the condition is met just above ``after``, and costs nothing otherwise)
        lo, s = s, (after * GROWTH if after is not None and s < after * GROWTH else s * GROWTH)
        if s > MAX_EXCESS:
            return None
        K, ok = member(s)
        if (not ok and s >= 1.0 and K is not None and K_prev is not None
                and np.linalg.norm(K - K_prev) <= SETTLED_RTOL * np.linalg.norm(K_prev)):
            return None   # the members have settled on their large-level limit, which is not in the region
    hi, K_hi = s, K
    if lo > 0.0:
        while hi / lo - 1.0 > rtol:
            mid = float(np.sqrt(lo * hi))
            Km, okm = member(mid)
            if okm:
                hi, K_hi = mid, Km
            else:
                lo = mid
    return CentralDesign(K_hi, g_opt * (1.0 + hi), g_opt, steps, not first or after is not None)

