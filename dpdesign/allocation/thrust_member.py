"""The per-member path of the thrust-level allocation (:mod:`dpdesign.allocation.thrust_level`):
one member's QP (7.7) over the pieces of its devices' domains, every combination of pieces of a
non-convex step enumerated (the previous choice first) or, beyond ``max_combinations``, coordinate
descent; each QP solved by DAQP or the numpy active-set method of
:mod:`dpdesign.allocation.dense_qp`, warm-started from the previous step's active rows, with the
interior-point fallback (cvxpy/Clarabel) verified by the KKT conditions; then the member's
set-points in scalar Python arithmetic (the same arithmetic as the batched
:mod:`~dpdesign.allocation.thrust_setpoints`)."""

from __future__ import annotations

import itertools
import math
import warnings

import numpy as np

from dpdesign.allocation.dense_qp import QPSolution, kkt_point, kkt_verified, solve_qp, solve_qp_daqp, tolerances
from dpdesign.allocation.thrust_problem import ThrustProblem
from dpdesign.allocation.thrust_types import (
    AllocationStatus,
    Diagnostics,
    Layout,
    MemberSolution,
    ThrustLevelResult,
    WarmStart,
)
from dpdesign.core.errors import NumericalError


class MemberSolver:
    """The QP and the set-points of one member at a time (module docstring); ``use_daqp``: DAQP
    first (else the numpy active-set method)."""

    def __init__(self, problem: ThrustProblem, use_daqp: bool):
        self.pb = problem
        self.use_daqp = use_daqp
        self._var_py: dict[tuple[bool, ...], list[tuple]] = {}

    def _solve_combo(self, lay, g, combo, guess):
        G, h, x0 = self.pb.assemble(lay, combo, with_x0=not self.use_daqp)
        sol = None
        if self.use_daqp:
            sol = solve_qp_daqp(lay.H, g, G, h, guess, self.pb.settings.tol)
        if sol is None or not sol.converged:
            if x0 is None:
                G, h, x0 = self.pb.assemble(lay, combo)
            sol = solve_qp(lay.H, g, G, h, x0, guess, self.pb.settings.tol, self.pb.settings.max_iter)
        fallback = False
        if not sol.converged:
            sol = self._fallback(lay, g, G, h)
            fallback = True
        x = sol.x
        cost = float((0.5 * x).dot(lay.H).dot(x) + g.dot(x))     # ndarray.dot: the products of @, cheaper
        return sol, cost, fallback

    def _fallback(self, lay, g, G, h):
        """Interior-point solve (cvxpy/Clarabel) when the active-set method fails, verified by the
        KKT conditions recovered from its solution; raises NumericalError if not verified."""
        import cvxpy as cp

        x = cp.Variable(lay.n)
        prob = cp.Problem(cp.Minimize(0.5 * cp.quad_form(x, cp.psd_wrap(lay.H)) + g @ x), [G @ x <= h])
        try:
            with warnings.catch_warnings():          # an inaccurate status is handled below, not printed
                warnings.simplefilter("ignore", UserWarning)
                prob.solve(solver=cp.CLARABEL, tol_gap_abs=1e-12, tol_gap_rel=1e-12, tol_feas=1e-12)
        except cp.SolverError as exc:
            raise NumericalError(f"thrust allocation: active-set and Clarabel both failed ({exc})") from exc
        if prob.status != cp.OPTIMAL or x.value is None:
            raise NumericalError(f"thrust allocation: active-set failed and Clarabel returned {prob.status}")
        xv = np.asarray(x.value)
        tol_p, _ = tolerances(g, h, 1e-6)
        active = np.flatnonzero(G @ xv >= h - tol_p)
        # polish on the active set Clarabel identified and verify the KKT conditions
        try:
            xp, lam = kkt_point(lay.H, g, G[active], h[active])
        except np.linalg.LinAlgError as exc:       # no multipliers: optimality cannot be shown
            raise NumericalError("thrust allocation: the fallback solution's active set is singular") from exc
        lam_full = np.zeros(G.shape[0])
        lam_full[active] = lam
        # all KKT conditions (feasibility, complementarity, dual signs, stationarity), as for DAQP's answers
        if not kkt_verified(lay.H, g, G, h, xp, lam_full, 1e-7):
            raise NumericalError("thrust allocation: the fallback solution fails the KKT check")
        return QPSolution(xp, active, lam, 1, True)

    def solve(self, lay: Layout, tau_n, t_prev, a_prev, dt, warm_active, warm_codes) -> MemberSolution:
        g = (-2.0 * (tau_n * lay.Q)).dot(lay.Bn)     # _g of one member (ndarray.dot: the product of @)
        opts, relaxed = [], False
        ncomb = 1
        warm_ok = warm_codes is not None      # the first choice of every device is its previous piece
        for i in lay.var:
            pcs, rel = self.pb.pieces(i, float(a_prev[i]), float(t_prev[i]), dt)
            relaxed |= rel
            if len(pcs) > 1:
                ncomb *= len(pcs)
                if warm_codes is not None:
                    pcs.sort(key=lambda pc: pc.code != warm_codes[i])
            if warm_ok and pcs[0].code != warm_codes[i]:
                warm_ok = False
            opts.append(pcs)
        if ncomb == 1:      # convex step: one QP
            combo = tuple([o[0] for o in opts])
            sol, cost, fb = self._solve_combo(lay, g, combo, warm_active if warm_ok else None)
            return MemberSolution(sol.x, tuple([pc.code for pc in combo]), tuple([pc.mode for pc in combo]),
                                   sol.active, sol.iterations, 1, False, relaxed, fb,
                                   cost + float((tau_n * lay.Q).dot(tau_n)), -(lay.Hinv.dot(g)))
        sizes = [len(o) for o in opts]
        best, its, tried, fb_any = None, 0, 0, False
        truncated = ncomb > self.pb.settings.max_combinations

        def evaluate(choice):
            nonlocal its, tried, fb_any
            combo = tuple(o[c] for o, c in zip(opts, choice))
            guess = warm_active if (warm_ok and not any(choice)) else None
            sol, cost, fb = self._solve_combo(lay, g, combo, guess)
            its += sol.iterations
            tried += 1
            fb_any |= fb
            return sol, cost, fb, combo

        if not truncated:
            for choice in itertools.product(*[range(s) for s in sizes]):
                cand = evaluate(choice)
                if best is None or cand[1] < best[1] - 1e-12 * (1.0 + abs(best[1])):
                    best = cand
        else:  # coordinate descent from the previous choice
            choice = [0] * len(sizes)
            best = evaluate(tuple(choice))
            for _ in range(3):
                improved = False
                for j, s in enumerate(sizes):
                    for c in range(1, s) if s > 1 else ():
                        trial = list(choice)
                        trial[j] = (choice[j] + c) % s
                        cand = evaluate(tuple(trial))
                        if cand[1] < best[1] - 1e-12 * (1.0 + abs(best[1])):
                            best, choice, improved = cand, trial, True
                if not improved:
                    break
        sol, cost, fb, combo = best
        return MemberSolution(sol.x, tuple(pc.code for pc in combo), tuple(pc.mode for pc in combo), sol.active,
                               its, tried, truncated, relaxed, fb_any and fb,
                               cost + float((tau_n * lay.Q).dot(tau_n)), -(lay.Hinv.dot(g)))

    def finish(self, tau_c, T_prev, a_prev, dt, avail, stk, held, lay, ms) -> ThrustLevelResult:
        """Set-points of one member from its QP solution ``ms`` (None: no device with variables), in
        Python floats: thrust before losses |f| / eta(direction) and pod angle per device (module
        docstring), the forces' (7.11) sum and the slack, the turning pods and the idle pods of
        :class:`~dpdesign.allocation.thrust_setpoints.SetpointFinisher` (same arithmetic, scalar); the
        result's arrays are views of one float, one int and one bool array."""
        st = self.pb.settings
        p = self.pb.p
        T = [0.0] * p
        alpha = list(a_prev)
        f = list(held)              # (0, 0) but for the stuck devices (an unavailable one is never stuck)
        for i, direc_i in self.pb.fixed_dirs:
            alpha[i] = direc_i
        if stk is not self.pb.none_p:
            for i in range(p):
                if stk[i]:
                    T[i] = T_prev[i]
        devs = self._var_py.get(lay.var)
        if devs is None:            # the working devices' constants with their column offset, per layout
            devs = self._var_py[lay.var] = [(i, off) + self.pb.dev_py[i] for i, off in zip(lay.var, lay.offs)]
        idle = []
        if ms is not None:
            v = ms.v.tolist()
            for (i, off, rot, sc, ztol, c, s, eta_f, eta_r, _), md in zip(devs, ms.modes):
                if rot:
                    fx, fy = sc * v[off], sc * v[off + 1]
                    mag = math.hypot(fx, fy)
                    if mag <= ztol:
                        idle.append(i)
                        alpha[i] = (a_prev[i] + 180.0) % 360.0 - 180.0
                    else:
                        direc = math.degrees(math.atan2(fy, fx))
                        eta = max(self.pb.eta(i, direc), 1e-300)
                        if md < 0:
                            T[i], alpha[i] = -mag / eta, direc % 360.0 - 180.0
                        else:
                            T[i], alpha[i] = mag / eta, (direc + 180.0) % 360.0 - 180.0
                        f[i] = (fx, fy)
                else:
                    fa = sc * v[off]
                    if abs(fa) <= ztol:
                        fa = 0.0
                    T[i] = fa / eta_f if fa >= 0 else fa / eta_r
                    f[i] = (fa * c, fa * s)
        ta = self.pb.tau_list(f)
        tc = tau_c.tolist()
        sl = [tc[0] - ta[0], tc[1] - ta[1], tc[2] - ta[2]]
        S = self.pb.S_list
        saturated = max(abs(sl[0]) / S[0], abs(sl[1]) / S[1], abs(sl[2]) / S[2]) > st.met_tol
        stopped = False
        if ms is not None:          # turning pods (SetpointFinisher), in scalar arithmetic
            cos_lim = self.pb.cos_turn
            vf = None
            for i, off, rot, sc, ztol, _, _, _, _, low in devs:
                if not rot:
                    continue
                fx, fy = f[i]
                mag = math.hypot(fx, fy)
                if mag > low:
                    continue
                if vf is None:
                    vf = ms.v_free.tolist()
                px, py = sc * vf[off], sc * vf[off + 1]
                pm = math.hypot(px, py)
                if pm <= ztol:
                    continue
                idle_i = mag <= ztol
                wrong = (not idle_i and saturated and fx * px + fy * py < cos_lim * mag * pm
                         and abs(T_prev[i]) <= self.pb.domains[i].thrust_rate_N_s * dt)
                if not (idle_i or wrong):
                    continue
                if wrong:
                    T[i], f[i], stopped = 0.0, (0.0, 0.0), True
                alpha[i] = self.pb.towards_one(i, a_prev[i], math.degrees(math.atan2(py, px)), dt)
            if stopped:
                ta = self.pb.tau_list(f)
                sl = [tc[0] - ta[0], tc[1] - ta[1], tc[2] - ta[2]]
                saturated = max(abs(sl[0]) / S[0], abs(sl[1]) / S[1], abs(sl[2]) / S[2]) > st.met_tol
        if idle and saturated:        # idle pods turn towards the cost's descent direction, 2 B_k' Q s
            q = (st.q_xy, st.q_xy, st.q_yaw)
            sq = [sl[j] / S[j] * q[j] / S[j] for j in range(3)]
            for i in idle:
                lx, ly = self.pb.pos_py[i]
                gx = sq[0] - ly * sq[2]
                gy = sq[1] + lx * sq[2]
                if math.hypot(gx, gy) > 0:
                    alpha[i] = self.pb.towards_one(i, a_prev[i], math.degrees(math.atan2(gy, gx)), dt)
        # every float output in one array (views of it), likewise the ints and the flags
        # (dtype given: numpy then skips the type discovery over the list)
        vals1 = np.array(T + alpha + list(itertools.chain.from_iterable(f)) + ta + sl + [ms.cost if ms else 0.0],
                         dtype=float)
        vals = vals1[None]
        o = 2 * p
        T_out, alpha_out, f_out = vals[:, :p], vals[:, p:o], vals[:, o:o + 2 * p].reshape(1, p, 2)
        o += 2 * p
        ta_out, slack, cost = vals[:, o:o + 3], vals[:, o + 3:o + 6], vals1[o + 6:o + 7]
        w = self.pb.nact
        codes = [-1] * p
        if ms is not None:
            act = ms.active.tolist()[:w]
            for i, c in zip(lay.var, ms.codes):
                codes[i] = c
            ints1 = np.array(act + [-1] * (w - len(act)) + codes + [ms.iterations, ms.combinations], dtype=int)
        else:
            ints1 = np.array([-1] * w + codes + [0, 0], dtype=int)
        ints = ints1[None]
        o = w + p
        flg = np.array([bool(ms and ms.combinations > 1), bool(ms and ms.truncated), bool(ms and ms.relaxed),
                        False, stopped, saturated], dtype=bool)
        fb = ms is not None and ms.fallback
        status = (AllocationStatus.FALLBACK if fb else
                  (AllocationStatus.SATURATED if saturated else AllocationStatus.MET),)
        dg = Diagnostics(ints1[o:o + 1], ints1[o + 1:o + 2], flg[0:1], flg[1:2], flg[2:3], flg[3:4], cost,
                         flg[4:5])
        return ThrustLevelResult(T_out, alpha_out, f_out, ta_out, slack, status, flg[5:6], self.pb.names, dg,
                                 WarmStart(ints[:, :w], ints[:, w:o]))
