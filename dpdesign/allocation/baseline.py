"""Globally optimal force allocation on the same non-convex domain, for tests and
benchmarks only (never used at run time).

The domain of a propeller-rudder pair, the sector plus the negative x-axis (Fig. 7.4),
is the union of two convex pieces: the sector S (two half-planes through the B-frame
origin) and the ray R (``z_y = 0, z_x <= 0``), with ``z = u_k - r_o`` (7.34).  On
each piece (or, with ``joint=True``, each combination of pieces of all rudders) the
problem ``min |u|^2 s.t. A u = tau_c`` (7.14), (7.17) is a small convex QP.  It is
solved exactly by active-set enumeration: for every subset of the piece's inequality
rows taken as equalities, the minimum-norm solution of the equality system is a
candidate; the best primal-feasible candidate is the QP optimum (the KKT point of
the optimal active set is among them, and every feasible candidate costs at least
as much).  The global optimum is the cheapest piece.  Nothing here uses the null
space, W_k, or the equicost construction of 7.3, so it checks them independently.

``joint=False`` solves the problem the analytic method solves (7.4.2: one rudder
sector-constrained, the other rudders fixed at zero, best of the configurations);
``joint=True`` lets all rudders work at once (the true optimum over the physical
domains without magnitude limits), to measure what the 7.4.2 restriction costs.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from dpdesign.allocation.actuators import ROTATABLE, ActuatorModel, SectorDomain, sector_domain
from dpdesign.allocation.force import AllocationSettings, active_rudders


@dataclass(frozen=True)
class _Candidate:
    cols: np.ndarray       # full extended-thrust columns
    M_pinv_tau: np.ndarray  # u = M_pinv_tau @ tau + u0
    u0: np.ndarray
    R_tau: np.ndarray       # consistency residual (I - M M^+) rhs = R_tau @ tau + r0
    r0: np.ndarray
    G: np.ndarray           # inequality rows (all of the piece) G u <= h
    h: np.ndarray
    label: str


@dataclass(frozen=True)
class BaselineResult:
    """Global optimum for m demands: u (m x n, normalised extended thrust), cost |u|^2,
    and the label of the winning piece / active set."""

    u: np.ndarray
    cost: np.ndarray
    piece: tuple[str, ...]
    candidates: int


def _pieces(dom: SectorDomain, kx: int, ky: int, n: int):
    """(name, E, e, G, h) for the sector and the ray of one device on u (n columns)."""
    def rows(vecs):
        R = np.zeros((len(vecs), n))
        for i, v in enumerate(vecs):
            R[i, kx], R[i, ky] = v
        return R
    lo, hi = dom.e_lo, dom.e_hi
    # sector: cross(e_lo, z) >= 0, cross(z, e_hi) >= 0  <=>  g^T z <= 0
    G_s = rows([(lo[1], -lo[0]), (-hi[1], hi[0])])
    h_s = G_s[:, [kx, ky]] @ dom.r_o
    E_r = rows([(0.0, 1.0)])
    G_r = rows([(1.0, 0.0)])
    yield "sector", np.zeros((0, n)), np.zeros(0), G_s, h_s
    yield "ray", E_r, E_r[:, [kx, ky]] @ dom.r_o, G_r, G_r[:, [kx, ky]] @ dom.r_o


class GlobalAllocator:
    """Exact global minimiser of |u|^2 over the union of convex pieces (see module doc)."""

    def __init__(self, model: ActuatorModel, settings: AllocationSettings, alpha_max_rad: dict[int, float],
                 joint: bool = False):
        self.model = model
        self.joint = joint
        doms = {k: sector_domain(model, k, alpha_max_rad[k], settings.layout, settings.r_o_N)
                for k in active_rudders(model, settings)}
        groups = [(None,)] if not doms else ([tuple(doms)] if joint else [(k,) for k in doms])
        self._cands: list[_Candidate] = []
        for active in groups:
            cols = []
            where = {}
            for i, c in enumerate(model.columns):
                if model.kinds[i] == ROTATABLE and i not in active:
                    cols.append(c[0])
                else:
                    if i in active:
                        where[i] = (len(cols), len(cols) + 1)
                    cols.extend(c)
            cols = np.array(cols)
            A = model.A[:, cols]
            n = len(cols)
            per_dev = [list(_pieces(doms[k], *where[k], n)) for k in active if k is not None]
            for combo in itertools.product(*per_dev) if per_dev else [()]:
                E = np.vstack([A] + [c[1] for c in combo]) if combo else A
                e = np.concatenate([np.zeros(3)] + [c[2] for c in combo]) if combo else np.zeros(3)
                G = np.vstack([c[3] for c in combo]) if combo else np.zeros((0, n))
                h = np.concatenate([c[4] for c in combo]) if combo else np.zeros(0)
                name = "+".join(f"{model.thrusters[k].name}:{c[0]}" for k, c in zip(active, combo)) or "free"
                for r in range(G.shape[0] + 1):
                    for S in itertools.combinations(range(G.shape[0]), r):
                        M = np.vstack([E, G[list(S)]])
                        rhs0 = np.concatenate([e, h[list(S)]])
                        Mp = np.linalg.pinv(M)
                        sel_tau = np.zeros((M.shape[0], 3))
                        sel_tau[:3] = np.eye(3)
                        proj = np.eye(M.shape[0]) - M @ Mp
                        self._cands.append(_Candidate(cols=cols, M_pinv_tau=Mp @ sel_tau, u0=Mp @ rhs0,
                                                      R_tau=proj @ sel_tau, r0=proj @ rhs0, G=G, h=h,
                                                      label=f"{name} active{list(S)}"))

    @property
    def n_candidates(self) -> int:
        return len(self._cands)

    def solve_one(self, tau_c: np.ndarray) -> tuple[np.ndarray, float, str]:
        """Global optimum (u, |u|^2, piece label) for one demand (3,)."""
        tau = np.asarray(tau_c, dtype=float).reshape(3)
        best_u, best_c, best_l = None, np.inf, ""
        scale = 1.0 + float(np.abs(tau).max())
        for c in self._cands:
            res = c.R_tau @ tau + c.r0
            if res.size and np.abs(res).max() > 1e-10 * scale:
                continue
            uc = c.M_pinv_tau @ tau + c.u0
            if c.G.shape[0] and np.max(c.G @ uc - c.h) > 1e-12 * scale:
                continue
            cost = float(uc @ uc)
            if cost < best_c:
                best_u, best_c, best_l = (c.cols, uc), cost, c.label
        u = np.zeros(self.model.n)
        if best_u is not None:
            u[best_u[0]] = best_u[1]
        return u, best_c, best_l

    def solve(self, tau_c: np.ndarray) -> BaselineResult:
        """Global optimum for every row of ``tau_c`` (m x 3), one small QP set per sample."""
        tau = np.atleast_2d(np.asarray(tau_c, dtype=float))
        if tau.ndim != 2 or tau.shape[1] != 3:
            raise ValueError(f"tau_c must have shape (m, 3); got {tau.shape}")
        u = np.zeros((tau.shape[0], self.model.n))
        cost = np.zeros(tau.shape[0])
        labels = []
        for i, t in enumerate(tau):
            u[i], cost[i], lab = self.solve_one(t)
            labels.append(lab)
        return BaselineResult(u=u, cost=cost, piece=tuple(labels), candidates=len(self._cands))
