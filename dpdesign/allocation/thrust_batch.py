"""The batched solve of the thrust-level allocation (:mod:`dpdesign.allocation.thrust_level`):
the members of one layout whose domains give one convex piece each (rows of
:mod:`~dpdesign.allocation.thrust_batch_rows`) are first tested with their previous active set in
one vectorised KKT solve (:func:`~dpdesign.allocation.dense_qp.guess_test_batch`); the members it
does not prove are solved by DAQP member by member on the same rows and verified together
(:func:`~dpdesign.allocation.dense_qp.kkt_verified_batch`); what is still unproved is left to the
per-member path (:mod:`~dpdesign.allocation.thrust_member`)."""

from __future__ import annotations

import numpy as np

from dpdesign.allocation.dense_qp import daqp_raw_batch, guess_test_batch, kkt_verified_batch, solve_qp_daqp
from dpdesign.allocation.thrust_batch_rows import BatchRows
from dpdesign.allocation.thrust_problem import ThrustProblem
from dpdesign.allocation.thrust_types import MemberSolution

_ANY = np.logical_or.reduce
_ALL = np.logical_and.reduce


class BatchSolver:
    """The batched QP of the single-piece members of a layout (module docstring)."""

    def __init__(self, problem: ThrustProblem, rows: BatchRows, use_daqp: bool):
        self.pb = problem
        self.rows = rows
        self.use_daqp = use_daqp

    def group(self, lay, members, whole, g_all, tau_n, T_prev, a_prev, dt, warm, v_all, modes, codes, active,
                     diag, flags, cost) -> np.ndarray:
        """Vectorised rows of the single-piece members (:meth:`BatchRows.rows`) and their batched
        solve (:meth:`_active_set`, then DAQP member by member on the built rows); returns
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
            same = (wp[:, var] == cc).all(axis=1)
            guess = np.where(same[:, None] & (guess < m), guess, -1)
            if nolo is not None:
                guess = self.rows.guess_without_lower(plan, guess, nolo)
        else:
            guess = np.full((sel.size, 1), -1, dtype=int)
        x, _, ok, guess, its = self._active_set(lay, g, G, h, guess)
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
        cost[bo] = ((0.5 * (xo @ lay.H) + go) * xo).sum(axis=1) + (tq * tq) @ lay.Q
        return done

    def _active_set(self, lay, g, G, h, guess):
        """The guess test of :func:`~dpdesign.allocation.dense_qp.guess_test_batch`, then up to
        ``batch_rounds`` vectorised repairs of the members that fail it, one change of the active
        set per round (the most negative multiplier's row leaves it, else the most violated row
        joins it); every accepted member passed the primal and dual feasibility test (x solves the
        KKT system of its rows, so it is stationary).  Returns x, lam, ok, the active rows (-1
        padded, width n) and the KKT solves per member."""
        nsel = h.shape[0]
        width = lay.n
        used = guess[:, :width] >= 0
        k = int(_ANY(used, axis=0).nonzero()[0].max(initial=-1)) + 1
        gs = np.full((nsel, width), -1, dtype=int)
        k0 = min(width, guess.shape[1])
        gs[:, :k0] = guess[:, :k0]
        kk = max(k, 1)
        tol = self.pb.settings.tol
        x, lam, ok, r, tol_p, tol_d = guess_test_batch(lay.Hinv, g, G, h, gs[:, :kk], tol, lay.H)
        its = np.ones(nsel, dtype=int)
        for _ in range(self.pb.settings.batch_rounds):
            bad = np.flatnonzero(~ok)
            if bad.size == 0:
                break
            gb = gs[bad]
            lb = lam[bad]
            neg = lb.min(axis=1) < -tol_d[bad]
            jdrop = lb.argmin(axis=1)
            rb = r[bad]
            jadd = rb.argmax(axis=1)
            free = (gb < 0)
            has_free = _ANY(free, axis=1)
            slot = free.argmax(axis=1)
            add = ~neg & has_free & (rb[np.arange(bad.size), jadd] > tol_p[bad])
            ch = neg | add
            if not _ANY(ch, axis=None):
                break
            rows = np.arange(bad.size)
            gb[rows[neg], jdrop[neg]] = -1
            gb[rows[add], slot[add]] = jadd[add]
            sub = bad[ch]
            gs[sub] = gb[ch]
            kk = max(kk, int(slot[add].max(initial=-1)) + 1)
            xs, ls, oks, rs, _, _ = guess_test_batch(lay.Hinv, g[sub], G[sub], h[sub], gs[sub, :kk], tol, lay.H)
            if ls.shape[1] > lam.shape[1]:
                lam = np.concatenate((lam, np.zeros((nsel, ls.shape[1] - lam.shape[1]))), axis=1)
            x[sub], lam[sub], ok[sub], r[sub] = xs, ls, oks, rs
            its[sub] += 1
        return x, lam, ok, gs, its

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
