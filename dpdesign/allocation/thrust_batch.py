"""The batched solve of the thrust-level allocation (:mod:`dpdesign.allocation.thrust_level`):
the members of one layout whose domains give one convex piece each (rows of
:mod:`~dpdesign.allocation.thrust_batch_rows`) are solved together by the compiled dual
active-set method of :func:`~dpdesign.allocation.qp_kernel.solve_batch`, warm-started from their
previous active rows, each answer accepted only when every KKT condition holds in float64; the
few it does not accept are solved by DAQP member by member on the same rows and verified
together (:func:`~dpdesign.allocation.dense_qp.kkt_verified_batch`); what is still unproved is
left to the per-member path (:mod:`~dpdesign.allocation.thrust_member`)."""

from __future__ import annotations

import numpy as np

from dpdesign.allocation.dense_qp import (
    DUAL_GROWTH,
    STATIONARITY_REL,
    daqp_raw_batch,
    kkt_verified_batch,
    solve_qp_daqp,
)
from dpdesign.allocation.qp_kernel import qp_costs, solve_batch, warm_guess
from dpdesign.allocation.thrust_batch_rows import BatchRows
from dpdesign.allocation.thrust_problem import ThrustProblem
from dpdesign.allocation.thrust_types import MemberSolution

_ANY = np.logical_or.reduce
_ALL = np.logical_and.reduce
_NO_INT = np.zeros(0, dtype=np.int64)
_NO_BOOL = np.zeros((0, 0), dtype=bool)


class BatchSolver:
    """The batched QP of the single-piece members of a layout (module docstring)."""

    def __init__(self, problem: ThrustProblem, rows: BatchRows, use_daqp: bool):
        self.pb = problem
        self.rows = rows
        self.use_daqp = use_daqp

    def group(self, lay, members, whole, g_all, tau_n, T_prev, a_prev, dt, warm, v_all, modes, codes, active,
              diag, flags, cost) -> np.ndarray:
        """Vectorised rows of the single-piece members (:meth:`BatchRows.rows`) and their batched
        solve (:func:`~dpdesign.allocation.qp_kernel.solve_batch`, warm-started from the previous
        step's active rows, :func:`~dpdesign.allocation.qp_kernel.warm_guess`; then DAQP member by
        member on the built rows for the few it does not accept); returns
        which members of ``members`` are done.  ``whole``: ``members`` is every member in order;
        ``g_all``: the linear terms of ``members``."""
        nb = members.size
        plan = self.rows.plan(lay, dt)
        if plan is not None:
            fast, G, h, cc, nolo = self.rows.rows(plan, lay, members, T_prev, a_prev)
        else:
            fast, G, h, cc, nolo = self.rows.rows_general(lay, members, T_prev, a_prev, dt)
        if not _ANY(fast, axis=None):
            return fast
        allfast = bool(_ALL(fast, axis=None))
        sel = np.flatnonzero(fast)
        m = G.shape[1]
        var = list(lay.var)
        g = g_all if allfast else g_all[sel]
        if warm is not None:
            if whole and allfast:
                guess, wp = warm.active, warm.pieces
            else:
                bsel = members[sel]
                guess, wp = warm.active[bsel], warm.pieces[bsel]
            if nolo is not None:
                lim = plan.rate_limited
                guess = warm_guess(guess, np.ascontiguousarray(wp[:, var]), cc, m, True, plan.lower_rows[lim], lim,
                                   nolo)
            else:
                guess = warm_guess(guess, np.ascontiguousarray(wp[:, var]), cc, m, False, _NO_INT, _NO_INT,
                                   _NO_BOOL)
        else:
            guess = np.full((sel.size, 1), -1, dtype=int)
        st = self.pb.settings
        x, guess, ok, its = solve_batch(lay.H, lay.Hinv, np.ascontiguousarray(g), G, h, guess, st.tol, DUAL_GROWTH,
                                        STATIONARITY_REL, st.kernel_rounds)
        # members still unproved: DAQP member by member on the rows built here (the raw call, warm
        # started from the guess), its answers verified together (kkt_verified_batch); the few that
        # fail that are polished and verified one by one (solve_qp_daqp), else left to the full path
        bad = np.flatnonzero(~ok)
        if bad.size and self.use_daqp:
            xs, lams, flags_d, iters = daqp_raw_batch(lay.H, g[bad], G[bad], h[bad], guess[bad])
            good = flags_d & kkt_verified_batch(lay.H, g[bad], G[bad], h[bad], xs, lams, self.pb.settings.tol)
            for jj in np.flatnonzero(~good):
                j = bad[jj]
                sol = solve_qp_daqp(lay.H, g[j], G[j], h[j], guess[j], self.pb.settings.tol)
                if sol.converged:
                    xs[jj], lams[jj] = sol.x, 0.0
                    lams[jj, sol.active] = sol.lam
                    good[jj] = True
            gb = bad[good]
            x[gb] = xs[good]
            ok[gb] = True
            its[gb] += iters[good]
            act = lams[good] > 0.0
            order = np.argsort(~act, axis=1, kind="stable")[:, :guess.shape[1]]
            guess[gb] = np.where(np.take_along_axis(act, order, axis=1), order, -1)
        allok = bool(_ALL(ok, axis=None))
        if allok and allfast:
            done = np.ones(nb, dtype=bool)
            so = None if whole else members
            xo, go, gk, ito = x, g, guess, its
        else:
            done = np.zeros(nb, dtype=bool)
            done[sel[ok]] = True
            so = members[sel[ok]]
            xo, go, gk, ito, cc = x[ok], g[ok], guess[ok], its[ok], cc[ok]
        bo = slice(None) if so is None else so
        vc = self.pb.var_cols(lay)
        k = min(gk.shape[1], active.shape[1])
        if so is None:
            v_all[:, vc] = xo
            codes[:, var] = cc
            active[:, :k] = gk[:, :k]
        else:
            v_all[so[:, None], vc] = xo
            codes[so[:, None], var] = cc
            active[so, :k] = gk[:, :k]
        rot = self.pb.rot_of(lay)
        if rot.size:
            if so is None:
                modes[:, rot] = 1
            else:
                modes[so[:, None], rot] = 1
        diag["iterations"][bo] = ito
        diag["combinations"][bo] = 1
        flags["batched"][bo] = True
        tq = tau_n[bo]
        cost[bo] = qp_costs(xo, go, lay.H, tq, lay.Q)
        return done

    def store(self, lay, b, ms: MemberSolution, v_all, modes, codes, active, diag, flags, cost):
        for i, off, c, md in zip(lay.var, lay.offs, ms.codes, ms.modes):
            nv = 2 if self.pb.domains[i].rotatable else 1
            v_all[b, 2 * i:2 * i + nv] = ms.v[off:off + nv]
            modes[b, i] = md
            codes[b, i] = c
        k = min(ms.active.size, active.shape[1])
        active[b, :k] = ms.active[:k]
        diag["iterations"][b] = ms.iterations
        diag["combinations"][b] = ms.combinations
        flags["nonconvex"][b] = ms.combinations > 1
        flags["truncated"][b] = ms.truncated
        flags["lower_relaxed"][b] = ms.relaxed
        flags["fallback"][b] = ms.fallback
        cost[b] = ms.cost
