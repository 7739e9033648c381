"""Set-points of B members from their allocation QP solutions (:mod:`dpdesign.allocation.thrust_level`),
vectorised over the rotatable and the fixed devices: thrust before losses |f| / eta(direction)
and pod angle per device, the forces' generalised force (7.11) and the slack, pods that turn round
while the demand is not met and idle pods steered towards where they would help (the arithmetic
of :meth:`~dpdesign.allocation.thrust_member.MemberSolver.finish`, the scalar twin)."""

from __future__ import annotations

import math

import numpy as np

from dpdesign.allocation.thrust_problem import ThrustProblem
from dpdesign.allocation.thrust_types import STATUS, Diagnostics, ThrustLevelResult, WarmStart

_ANY = np.logical_or.reduce


class SetpointFinisher:
    """The batched set-points of a problem's devices (module docstring)."""

    def __init__(self, problem: ThrustProblem):
        self.pb = problem

    def finish(self, tau_c, T_prev, a_prev, dt, avail, stk, var, f_stuck, v_all, modes, codes, active, diag,
                flags, cost, v_free=None) -> ThrustLevelResult:
        """Set-points, forces and status of B members from the normalised solutions ``v_all``,
        vectorised over the rotatable and the fixed devices (the arithmetic of :meth:`MemberSolver.finish`).
        ``avail``, ``stk``, ``var`` (B, p) or None (every device works; ``f_stuck`` None: none stuck)."""
        st = self.pb.settings
        dv = self.pb.dev
        B = v_all.shape[0]
        f = np.zeros((B, self.pb.p, 2)) if f_stuck is None else f_stuck.copy()
        T = np.zeros((B, self.pb.p)) if stk is None else np.where(stk, T_prev, 0.0)
        alpha = a_prev.copy()
        R, F = dv["rot"], dv["fix"]
        if R.size:
            sc = dv["sc_rot"]
            fx, fy = sc * v_all[:, dv["vx_rot"]], sc * v_all[:, dv["vy_rot"]]
            mag = np.hypot(fx, fy)
            direc = np.degrees(np.arctan2(fy, fx))
            zero = mag <= st.zero_thrust_tol * sc
            if dv["tab_rot"]:
                eta = np.empty_like(direc)
                eta[:] = dv["eff_rot"]
                for q, xp, fp, eff in dv["tab_rot"]:        # _factor
                    eta[:, q] = eff * np.interp(direc[:, q] % 360.0, xp, fp)
                eta = np.maximum(eta, 1e-300)
            else:
                eta = np.maximum(dv["eff_rot"], 1e-300)
            astern = modes[:, R] < 0
            if _ANY(astern, axis=None):
                t = np.where(zero, 0.0, np.where(astern, -mag / eta, mag / eta))
                a_new = np.where(zero, a_prev[:, R], np.where(astern, direc - 180.0, direc))
            else:
                t = np.where(zero, 0.0, mag / eta)
                a_new = np.where(zero, a_prev[:, R], direc)
            a_new = (a_new + 180.0) % 360.0 - 180.0
            fx = np.where(zero, 0.0, fx)
            fy = np.where(zero, 0.0, fy)
            mag = np.where(zero, 0.0, mag)
            zero_r = zero
            if var is None:
                idle_r = zero
                T[:, R] = t
                alpha[:, R] = a_new
                f[:, R, 0] = fx
                f[:, R, 1] = fy
            else:
                on = var[:, R]
                idle_r = on & zero
                T[:, R] = np.where(on, t, T[:, R])
                alpha[:, R] = np.where(on, a_new, alpha[:, R])
                f[:, R, 0] = np.where(on, fx, f[:, R, 0])
                f[:, R, 1] = np.where(on, fy, f[:, R, 1])
        if F.size:
            sc = dv["sc_fix"]
            alpha[:, F] = dv["dir_fix"]
            fa = sc * v_all[:, 2 * F]
            zero = np.abs(fa) <= st.zero_thrust_tol * sc
            t = np.where(fa >= 0, fa / dv["etaf_fix"], fa / dv["etar_fix"])
            t = np.where(zero, 0.0, t)
            fa = np.where(zero, 0.0, fa)
            if var is None:
                T[:, F] = t
                f[:, F, 0] = fa * dv["c_fix"]
                f[:, F, 1] = fa * dv["s_fix"]
            else:
                on = var[:, F]
                T[:, F] = np.where(on, t, T[:, F])
                f[:, F, 0] = np.where(on, fa * dv["c_fix"], f[:, F, 0])
                f[:, F, 1] = np.where(on, fa * dv["s_fix"], f[:, F, 1])
        if avail is not None:
            f *= avail[:, :, None]
            T = np.where(avail, T, 0.0)
        tau_a = self.pb.tau_of(f)
        slack = tau_c - tau_a
        saturated = (np.abs(slack) / self.pb.S).max(axis=1) > st.met_tol
        stopped = None
        if R.size:
            # pods turning round (_turn_pods) and idle pods steered by the cost (_idle_targets), one
            # step towards each pod's target (the idle pods' target wins)
            turn = (self._turn_pods(T, f, T_prev, dt, v_free, var, saturated, fx, fy, mag, zero_r)
                    if v_free is not None else None)
            if turn is not None and turn[2] is not None:
                stopped = turn[2]
                tau_a = self.pb.tau_of(f)
                slack = tau_c - tau_a
                saturated = (np.abs(slack) / self.pb.S).max(axis=1) > st.met_tol
            im = idle_r & saturated[:, None]
            mask, target = (turn[0], turn[1]) if turn is not None else (None, None)
            if _ANY(im, axis=None):
                psi, nz = self._idle_targets(slack)
                im &= nz
                target = psi if target is None else np.where(im, psi, target)
                mask = im if mask is None else mask | im
            if mask is not None:
                alpha[:, R] = np.where(mask, self._towards_rot(a_prev[:, R], target, dt), alpha[:, R])
        fb = flags["fallback"]
        status = tuple(map(STATUS.__getitem__, (np.where(fb, 2, saturated.view(np.int8)) if _ANY(fb, axis=None)
                                                 else saturated.view(np.int8)).tolist()))
        if stopped is None:
            stopped = np.zeros(T.shape[0], dtype=bool)
        dg = Diagnostics(diag["iterations"], diag["combinations"], flags["nonconvex"], flags["truncated"],
                         flags["lower_relaxed"], flags["batched"], cost, stopped)
        return ThrustLevelResult(T, alpha, f, tau_a, slack, status, saturated, self.pb.names, dg,
                                 WarmStart(active, codes))

    def _towards_rot(self, a_prev: np.ndarray, target: np.ndarray, dt: float) -> np.ndarray:
        """:meth:`ThrustProblem.towards_one` of every rotatable device at once (columns of ``a_prev``, ``target``
        (B, rotatable devices)): the same arithmetic, the allowed sectors padded."""
        dv = self.pb.dev
        dd = dv["rate_rot"] * dt
        e = (target - a_prev + 180.0) % 360.0 - 180.0
        out = (a_prev + np.minimum(np.maximum(e, -dd), dd) + 180.0) % 360.0 - 180.0
        if dv["sec_lo"] is None:
            return out
        part = dv["part_rot"]
        ap, tg, ddp = a_prev[:, part], target[:, part], dd[part]
        sec = ap
        for lo, hi in zip(dv["sec_lo"], dv["sec_hi"]):
            rel = (ap - lo) % 360.0
            inside = rel <= hi - lo
            s = lo + rel
            t = lo + (tg - lo) % 360.0
            t = np.where(t > hi, np.where(t - hi < lo + 360.0 - t, hi, lo), t)
            sec = np.where(inside, (s + np.minimum(np.maximum(t - s, -ddp), ddp) + 180.0) % 360.0 - 180.0, sec)
        out[:, part] = sec
        return out

    def _idle_targets(self, slack):
        """The targets of idle pods while the demand is not met (pods planned at zero thrust): the descent
        direction of the cost for each rotatable device's force, deg (B, nrot), and where it is
        defined (non-zero)."""
        dv = self.pb.dev
        sq = slack * self.pb.slack_w
        gx = sq[:, 0:1] - dv["ly_rot"] * sq[:, 2:3]
        gy = sq[:, 1:2] + dv["lx_rot"] * sq[:, 2:3]
        return np.degrees(np.arctan2(gy, gx)), np.hypot(gx, gy) > 0

    def _turn_pods(self, T, f, T_prev, dt, v_free, on, saturated, fx, fy, mag, idle):
        """Pods that do not help where they point turn round (T, f (B, p) changed in place).

        The QP only moves a pod within its rate window, so a pod can stay where it is locally best
        but globally wrong (pushing astern for yaw while the surge demand is not met, or idle at the
        edge of a forbidden sector).  The direction where azimuth k helps is that of its force in
        the unconstrained optimum ``v* = -H^-1 g`` (no domains: one product with the cached H^-1).
        A working azimuth (``on``; None: all) turns at its full rate towards that direction, the
        allowed way round its pod range (:meth:`_towards_rot`), when it is planned at zero thrust, or
        when its planned force is at most ``turn_thrust_fraction`` of its cap and more than
        ``turn_angle_deg`` away from that direction while the demand is not met (``saturated``
        (B,)) and zero thrust is within its thrust-rate window; in the latter case it stops
        pushing (T = 0, no force) while it turns (settings ``turn_thrust_fraction = 0``: only idle
        pods turn; the QP's forces are then returned unchanged).  Idle pods while the demand is not
        met are then steered by the cost (:meth:`_idle_targets`).  Vectorised over the rotatable devices.
        ``fx, fy, mag, idle`` (B, nrot): the rotatable devices' planned forces, N, and which are
        planned at zero thrust (as in ``f``).  Returns None when no pod turns, else the pods that
        turn (B, nrot), their targets (deg) and the members where a pod stopped (B,) (the forces
        changed) or None."""
        st = self.pb.settings
        dv = self.pb.dev
        R = dv["rot"]
        cos_lim = math.cos(math.radians(st.turn_angle_deg))
        sc = dv["sc_rot"]
        px, py = sc * v_free[:, dv["vx_rot"]], sc * v_free[:, dv["vy_rot"]]
        pm = np.hypot(px, py)
        wrong = (~idle & (mag <= st.turn_thrust_fraction * dv["cap_rot"]) & (fx * px + fy * py < cos_lim * mag * pm)
                 & (np.abs(T_prev[:, R]) <= dv["trate_rot"] * dt) & saturated[:, None])
        cand = (idle | wrong) & (pm > st.zero_thrust_tol * sc)
        if on is not None:
            cand &= on[:, R]
        if not _ANY(cand, axis=None):
            return None
        stop = cand & wrong
        psi = np.degrees(np.arctan2(py, px))
        if not _ANY(stop, axis=None):
            return cand, psi, None
        T[:, R] = np.where(stop, 0.0, T[:, R])
        f[:, R, :] = np.where(stop[:, :, None], 0.0, f[:, R, :])
        return cand, psi, _ANY(stop, axis=1)
