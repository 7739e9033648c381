"""The batched solve of the thrust-level allocation (:mod:`dpdesign.allocation.thrust_level`):
all members of one layout in one compiled call
(:func:`~dpdesign.allocation.piece_kernel.solve_group`).  The members whose pods each have one
rate-window piece inside one arc take the template rows of
:mod:`~dpdesign.allocation.thrust_batch_rows` and are warm-started from their previous active
rows; the others (a rate window across an arc boundary or clipped by a forbidden sector, a pod
astern or switching mode) have every combination of their pieces solved, the cheapest kept by the
per-member path's rule.  Each QP is solved by the dual active-set method of
:mod:`~dpdesign.allocation.qp_kernel` and accepted only when every KKT condition holds in
float64; the few template members it does not accept are solved by DAQP on the same rows and
verified together (:func:`~dpdesign.allocation.dense_qp.kkt_verified_batch`); what is still
unproved (a combination not accepted, a relaxed thrust-rate lower bound, more than
``max_combinations`` combinations) is left to the per-member path
(:mod:`~dpdesign.allocation.thrust_member`)."""

from __future__ import annotations

import numpy as np

from dpdesign.allocation.dense_qp import (
    DUAL_GROWTH,
    STATIONARITY_REL,
    daqp_raw_batch,
    kkt_verified_batch,
    solve_qp_daqp,
)
from dpdesign.allocation.piece_kernel import solve_group
from dpdesign.allocation.qp_kernel import qp_costs, window_rows
from dpdesign.allocation.thrust_batch_rows import BatchRows
from dpdesign.allocation.thrust_problem import ThrustProblem
from dpdesign.allocation.thrust_types import MemberSolution

_ALL = np.logical_and.reduce
_NO_INT = np.zeros(0, dtype=np.int64)
_NO_BOOL = np.zeros((0, 0), dtype=bool)


class BatchSolver:
    """The batched QP of the single-piece members of a layout (module docstring)."""

    def __init__(self, problem: ThrustProblem, rows: BatchRows, use_daqp: bool):
        self.pb = problem
        self.rows = rows
        self.use_daqp = use_daqp
        self._vars: dict = {}

    def group(self, lay, members, whole, g_all, tau_n, T_prev, a_prev, dt, warm, v_all, modes, codes, active,
              diag, flags, cost) -> np.ndarray:
        """One step of the members of one layout (module docstring): the template rows of the
        members with one rate-window piece per pod (:func:`~dpdesign.allocation.qp_kernel.window_rows`,
        from the layout's :class:`~dpdesign.allocation.thrust_batch_rows.BatchPlan`; none without
        a plan), then every member's QPs in one compiled call
        (:func:`~dpdesign.allocation.piece_kernel.solve_group`: the template members warm-started,
        the others over all combinations of their pieces); DAQP for the few template members it
        does not accept.  Returns which members of ``members`` are done (the rest is left to the
        per-member path).  ``whole``: ``members`` is every member in order; ``g_all``: the linear
        terms of ``members``."""
        nb = members.size
        nvar = len(lay.var)
        Tm = T_prev if whole else np.ascontiguousarray(T_prev[members])
        am = a_prev if whole else np.ascontiguousarray(a_prev[members])
        plan = self.rows.plan(lay, dt)
        if plan is not None:
            fast, G, h, cc, nolo = window_rows(Tm, am, lay.n, *plan.arrays, nvar)
            lim = plan.rate_limited
            has_nolo, lower_rows, lower_dev = bool(plan.rot.size), plan.lower_rows[lim], lim
            rot_pos = plan.rot_pos
        else:
            fast, G, h = np.zeros(nb, dtype=bool), np.zeros((nb, 1, lay.n)), np.zeros((nb, 1))
            cc, nolo = np.zeros((nb, nvar), dtype=np.int64), _NO_BOOL
            has_nolo, lower_rows, lower_dev = False, _NO_INT, _NO_INT
            rot_pos = _NO_INT
        arrs, P, R = self.pb.piece_arrays
        st = self.pb.settings
        if warm is not None:
            w_active = warm.active if whole else np.ascontiguousarray(warm.active[members])
            w_codes = warm.pieces if whole else np.ascontiguousarray(warm.pieces[members])
        else:
            w_active = np.full((nb, self.pb.nact), -1, dtype=np.int64)
            w_codes = np.full((nb, self.pb.p), -1, dtype=np.int64)
        g = np.ascontiguousarray(g_all)
        tq = np.ascontiguousarray(tau_n if whole else tau_n[members])
        status, x, wk, cq, mq, its, ncomb, cst = solve_group(
            fast, G, h, cc, nolo, has_nolo, lower_rows, lower_dev, Tm, am, g, tq, lay.H, lay.Hinv, lay.Q,
            *self._var_arrays(lay), rot_pos, float(dt), arrs, P, R, warm is not None,
            w_active, w_codes, st.max_combinations, st.tol, DUAL_GROWTH, STATIONARITY_REL, st.kernel_rounds)
        # template members not accepted: DAQP member by member on the rows built (the raw call, warm
        # started from the kernel's working rows), its answers verified together (kkt_verified_batch);
        # the few that fail that are polished and verified one by one (solve_qp_daqp), else left
        bad = np.flatnonzero(status == 1)
        if bad.size and self.use_daqp:
            xs, lams, flags_d, iters = daqp_raw_batch(lay.H, g[bad], G[bad], h[bad], wk[bad])
            good = flags_d & kkt_verified_batch(lay.H, g[bad], G[bad], h[bad], xs, lams, st.tol)
            for jj in np.flatnonzero(~good):
                j = bad[jj]
                sol = solve_qp_daqp(lay.H, g[j], G[j], h[j], wk[j], st.tol)
                if sol.converged:
                    xs[jj], lams[jj] = sol.x, 0.0
                    lams[jj, sol.active] = sol.lam
                    good[jj] = True
            gb = bad[good]
            x[gb] = xs[good]
            status[gb] = 0
            its[gb] += iters[good]
            act = lams[good] > 0.0
            order = np.argsort(~act, axis=1, kind="stable")[:, :wk.shape[1]]
            wk[gb] = np.where(np.take_along_axis(act, order, axis=1), order, -1)
            cst[gb] = qp_costs(np.ascontiguousarray(x[gb]), g[gb], lay.H, tq[gb], lay.Q)
        done = status == 0
        vc = self.pb.var_cols(lay)
        var = list(lay.var)
        k = min(wk.shape[1], active.shape[1])
        if whole and bool(_ALL(done, axis=None)):
            v_all[:, vc] = x
            codes[:, var] = cq
            modes[:, var] = mq
            active[:, :k] = wk[:, :k]
            bo = slice(None)
            sel = slice(None)
        else:
            sel = np.flatnonzero(done)
            bo = members[sel]
            v_all[bo[:, None], vc] = x[sel]
            codes[bo[:, None], var] = cq[sel]
            modes[bo[:, None], var] = mq[sel]
            active[bo, :k] = wk[sel, :k]
        diag["iterations"][bo] = its[sel]
        diag["combinations"][bo] = ncomb[sel]
        flags["nonconvex"][bo] = ncomb[sel] > 1
        flags["batched"][bo] = True
        cost[bo] = cst[sel]
        return done

    def _var_arrays(self, lay):
        """The layout's devices and their first columns as int64 arrays (cached)."""
        got = self._vars.get(lay.var)
        if got is None:
            got = self._vars[lay.var] = (np.array(lay.var, dtype=np.int64), np.array(lay.offs, dtype=np.int64))
        return got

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
