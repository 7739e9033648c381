"""Set-points of B members from their allocation QP solutions (:mod:`dpdesign.allocation.thrust_level`),
vectorised over the rotatable and the fixed devices: thrust before losses |f| / eta(direction)
and pod angle per device, the forces' generalised force (7.11) and the slack, pods that turn round
while the demand is not met and idle pods steered towards where they would help (the arithmetic
of :meth:`~dpdesign.allocation.thrust_member.MemberSolver.finish`, the scalar twin)."""

from __future__ import annotations

import numpy as np

from dpdesign.allocation.qp_kernel import set_points
from dpdesign.allocation.thrust_problem import ThrustProblem
from dpdesign.allocation.thrust_types import STATUS, Diagnostics, ThrustLevelResult, WarmStart

_ANY = np.logical_or.reduce


class SetpointFinisher:
    """The batched set-points of a problem's devices (module docstring)."""

    def __init__(self, problem: ThrustProblem):
        self.pb = problem
        dv = problem.dev
        st = problem.settings
        R = dv["rot"]
        tabs = {q: (xp, fp) for q, xp, fp, _ in dv["tab_rot"]}
        off = [0]
        for q in range(R.size):
            off.append(off[-1] + (tabs[q][0].size if q in tabs else 0))
        part_of = np.full(R.size, -1, dtype=np.int64)
        part_of[dv["part_rot"]] = np.arange(dv["part_rot"].size)
        nsec = 0 if dv["sec_lo"] is None else dv["sec_lo"].shape[0]
        sec_lo = np.zeros((nsec, dv["part_rot"].size)) if dv["sec_lo"] is None else dv["sec_lo"]
        sec_hi = np.zeros((nsec, dv["part_rot"].size)) if dv["sec_hi"] is None else dv["sec_hi"]
        f64 = np.float64
        self._consts = (
            R.astype(np.int64), dv["fix"].astype(np.int64), dv["sc_rot"].astype(f64), dv["cap_rot"].astype(f64),
            dv["trate_rot"].astype(f64), dv["rate_rot"].astype(f64), dv["lx_rot"].astype(f64),
            dv["ly_rot"].astype(f64), dv["eff_rot"].astype(f64),
            np.concatenate([tabs[q][0] for q in sorted(tabs)]) if tabs else np.zeros(0),
            np.concatenate([tabs[q][1] for q in sorted(tabs)]) if tabs else np.zeros(0),
            np.array(off, dtype=np.int64), part_of, np.ascontiguousarray(sec_lo, dtype=f64),
            np.ascontiguousarray(sec_hi, dtype=f64), dv["sc_fix"].astype(f64), dv["dir_fix"].astype(f64),
            dv["etaf_fix"].astype(f64), dv["etar_fix"].astype(f64), dv["c_fix"].astype(f64),
            dv["s_fix"].astype(f64), problem.tau_mat, problem.S, problem.slack_w, float(st.zero_thrust_tol),
            float(st.met_tol), float(st.turn_thrust_fraction), float(problem.cos_turn))
        self._ones: dict[int, tuple] = {}

    def finish(self, tau_c, T_prev, a_prev, dt, avail, stk, var, f_stuck, v_all, modes, codes, active, diag,
               flags, cost, v_free=None) -> ThrustLevelResult:
        """Set-points, forces and status of B members from the normalised solutions ``v_all``
        (:func:`~dpdesign.allocation.qp_kernel.set_points`, compiled; the arithmetic of the scalar
        :meth:`MemberSolver.finish`).  ``avail``, ``stk``, ``var`` (B, p) or None (every device
        works; ``f_stuck`` None: none stuck)."""
        B, p = T_prev.shape
        base = self._ones.get(B)
        if base is None:
            base = self._ones[B] = (np.ones((B, p), dtype=bool), np.zeros((B, p), dtype=bool),
                                    np.zeros((B, p, 2)), np.zeros((B, 2 * p)))
        ones, zeros, f0, vf0 = base
        T, alpha, f, tau_a, slack, saturated, stopped = set_points(
            v_all, vf0 if v_free is None else v_free, v_free is not None, modes, T_prev, a_prev, tau_c,
            ones if var is None else var, ones if avail is None else avail, zeros if stk is None else stk,
            f0 if f_stuck is None else f_stuck, float(dt), *self._consts)
        fb = flags["fallback"]
        status = tuple(map(STATUS.__getitem__, (np.where(fb, 2, saturated.view(np.int8)) if _ANY(fb, axis=None)
                                                 else saturated.view(np.int8)).tolist()))
        dg = Diagnostics(diag["iterations"], diag["combinations"], flags["nonconvex"], flags["truncated"],
                         flags["lower_relaxed"], flags["batched"], cost, stopped)
        return ThrustLevelResult(T, alpha, f, tau_a, slack, status, saturated, self.pb.names, dg,
                                 WarmStart(active, codes))
