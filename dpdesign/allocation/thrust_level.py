"""Per-step constrained thrust allocation of thrust-level devices (azimuths, tunnels, plain
propellers): the optimisation (7.7) over extended thrust u in D = D_1 x ... x D_p (7.8)-(7.11),
with the force demand met through a weighted slack instead of the equality (7.12)-(7.13).

Problem of one control step (f: delivered forces, N; v = f / scale: normalised extended thrust)::

    min_v  sum_k w_k |v_k|^2 + s' Q s,   s = tau_c / S - B_n v   (force error, normalised),
    s.t.   v_k in the polygonal piece of D_k chosen for this step (domains module).

``S = (F0, F0, F0 L0)`` with F0 the sum of the device thrust scales and L0 the largest lever arm;
``B_n`` the normalised (7.11) matrix.  Weights: ``w_k = 1`` (``normalised``: 1 / cap_k^2 on the
force) or ``P_k(cap_k) / max_j P_j(cap_j)`` (``power``: the quadratic proxy of P ~ T^1.5 matched at
full thrust).  ``Q = diag(q_xy, q_xy, q_yaw)`` with the defaults ``q_xy = 1e5``, ``q_yaw = 1e8``: the
slack costs 1e5 times the full power of all devices at 100 % of F0, and a yaw error costs 1000 times
a surge/sway error of the same normalised size, so when the demand cannot be met, yaw is met first
and the surge/sway error absorbs the shortfall (the thesis's limit strategy keeps yaw first).  When
it can be met, the residual slack is of order w / q (about 1e-5 of the demand): status MET below
``met_tol`` (1e-4 of F0, resp. F0 L0).

Non-convex domains (forbidden sectors, astern mode, pod ranges over 180 deg, efficiency levels) are
unions of convex pieces; the pieces that intersect each device's rate window are enumerated over the
devices (the previous step's choice first), up to ``max_combinations`` (beyond: coordinate descent
from the previous choice, flagged ``truncated``), and the cheapest is kept.

Set-points: thrust T before losses = |f| / factor(direction) (signed: astern or towards port
negative), pod angle = direction of f (astern: minus 180 deg).  A device planned at zero thrust
turns within its rate window towards the descent direction of the cost (the direction in which it
would help) while the demand is not met, else towards the direction of its force in the
unconstrained optimum ``-H^-1 g``; while the demand is not met, a pod at low thrust
(<= ``turn_thrust_fraction`` of its cap) pushing more than ``turn_angle_deg`` away from that
direction stops and turns round too, the
allowed way round its pod range (the QP alone only makes local moves inside the rate window, so
such a pod could stay pointing the wrong way: ``SetpointFinisher``).

The allocator is a thin front over its parts: the problem data (:mod:`~dpdesign.allocation.thrust_problem`),
the per-member path (:mod:`~dpdesign.allocation.thrust_member`), the batched rows and solve
(:mod:`~dpdesign.allocation.thrust_batch_rows`, :mod:`~dpdesign.allocation.thrust_batch`, compiled
in :mod:`~dpdesign.allocation.qp_kernel` and :mod:`~dpdesign.allocation.piece_kernel`) and the
batched set-points (:mod:`~dpdesign.allocation.thrust_setpoints`); its types are in
:mod:`~dpdesign.allocation.thrust_types`.
"""

from __future__ import annotations

import numpy as np

from dpdesign.allocation.dense_qp import daqp_available
from dpdesign.allocation.thrust_batch import BatchSolver
from dpdesign.allocation.thrust_batch_rows import BatchRows
from dpdesign.allocation.thrust_member import MemberSolver
from dpdesign.allocation.thrust_problem import ThrustProblem
from dpdesign.allocation.thrust_setpoints import SetpointFinisher
from dpdesign.allocation.thrust_types import (
    AllocationStatus,
    Diagnostics,
    QPData,
    QPSolver,
    ThrustLevelResult,
    ThrustLevelSettings,
    WarmStart,
    Weighting,
)
from dpdesign.core.errors import InputError
from dpdesign.modelling.vessel import Thruster, Vessel

__all__ = ["AllocationStatus", "Diagnostics", "QPData", "QPSolver", "ThrustLevelAllocator", "ThrustLevelResult",
           "ThrustLevelSettings", "WarmStart", "Weighting"]

_F64 = np.dtype(np.float64)
_ANY = np.logical_or.reduce
_ALL = np.logical_and.reduce


def _float_list(x, n: int) -> list[float]:
    """x (n values) as a list of Python floats (an (n,) float64 array directly)."""
    if type(x) is np.ndarray and x.dtype is _F64 and x.shape == (n,):
        return x.tolist()
    return np.asarray(x, dtype=float).reshape(n).tolist()


class ThrustLevelAllocator:
    """Constrained per-step allocation for the thrust-level devices of a vessel (module docstring).

    One step of the shipped supply vessel's five thrusters from 60 kN ahead on each stern azimuth
    (``step``: one member; ``step_batch``: B members, the same optimum to the QP's tolerance; pass the
    previous result as ``warm`` in a loop).

    Parameters
    ----------
    vessel : Vessel or tuple of Thruster
        A vessel with thrust-level devices (azimuths, tunnels in thrust, plain propellers), or
        its thrusters.
    settings : ThrustLevelSettings, optional
        Weights, tolerances and the QP solver (default: :class:`ThrustLevelSettings`'s).

    Examples
    --------
    >>> import numpy as np
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> alloc = ThrustLevelAllocator(load_vessel("specs/vessels/supply-vessel-truth.yaml"))
    >>> T_prev, alpha_prev = np.array([60e3, 60e3, 0.0, 0.0, 0.0]), np.zeros(5)
    >>> r = alloc.step([100e3, 0.0, 0.0], T_prev, alpha_prev, 0.1)    # 100 kN surge, 0.1 s step
    >>> r.status[0].value, round(float(r.tau_achieved[0, 0]) / 1e3, 1)
    ('met', 100.0)
    >>> rb = alloc.step_batch(np.tile([100e3, 0.0, 0.0], (4, 1)), np.tile(T_prev, (4, 1)),
    ...                       np.zeros((4, 5)), 0.1)
    >>> rb.T_N.shape, bool(np.abs(rb.T_N - r.T_N).max() < 1e-6 * alloc.F0)   # the same optimum
    ((4, 5), True)
    """

    def __init__(self, vessel: Vessel | tuple[Thruster, ...], settings: ThrustLevelSettings = ThrustLevelSettings()):
        thrusters = tuple(vessel.thrusters if isinstance(vessel, Vessel) else vessel)
        use_daqp = settings.solver is QPSolver.DAQP or (settings.solver is QPSolver.AUTO and daqp_available())
        if settings.solver is QPSolver.DAQP and not daqp_available():
            raise InputError(None, "solver", "the daqp package (pip install daqp)", "not installed")
        pb = self._pb = ThrustProblem(thrusters, settings)
        self.settings = settings
        self.thrusters, self.domains, self.names, self.p = pb.thrusters, pb.domains, pb.names, pb.p
        self.F0, self.L0, self.S, self.w = pb.F0, pb.L0, pb.S, pb.w
        self._member = MemberSolver(pb, use_daqp)
        self._rows = BatchRows(pb)
        self._batch = BatchSolver(pb, self._rows, use_daqp)
        self._setpoints = SetpointFinisher(pb)

    def window_piece(self, i: int, a_prev: float, t_prev: float, dt: float):
        """The one piece of a rotatable device inside its rate window, or None
        (:meth:`~dpdesign.allocation.thrust_problem.ThrustProblem.window_piece`)."""
        return self._pb.window_piece(i, a_prev, t_prev, dt)

    @property
    def solver_name(self) -> str:
        """The per-member QP solver in use: ``daqp`` or ``numpy``."""
        return "daqp" if self._member.use_daqp else "numpy"

    def qp_data(self, tau_c, T_prev, alpha_prev_deg, dt: float, available=None) -> QPData:
        """The QP of one step (normalised units) for the first combination of pieces (the only one on
        convex steps), for inspection and solver benchmarks."""
        var = tuple(bool(b) for b in (np.ones(self._pb.p, dtype=bool) if available is None else available))
        lay = self._pb.layout(var)
        combo = tuple(self._pb.pieces(i, float(alpha_prev_deg[i]), float(T_prev[i]), dt)[0][0] for i in lay.var)
        G, h, x0 = self._pb.assemble(lay, combo)
        return QPData(lay.H, self._pb.linear_term(lay, np.asarray(tau_c, dtype=float) / self._pb.S), G.copy(), h, x0)

    def step(self, tau_c, T_prev, alpha_prev_deg, dt: float, available=None, stuck=None,
             warm: ThrustLevelResult | WarmStart | None = None) -> ThrustLevelResult:
        """One control step of one member (the per-member path, scalar arithmetic).

        tau_c (3,) [N, N, N m]; T_prev (p,) N and alpha_prev_deg (p,) deg: the previous set-points
        (a stuck device holds these); dt: step, s; available (p,) bool (False: failed, no force);
        stuck (p,) bool; warm: the previous result (warm start).  Returns a result with B = 1."""
        p = self._pb.p
        if not (type(tau_c) is np.ndarray and tau_c.dtype is _F64 and tau_c.shape == (3,)):
            tau_c = np.asarray(tau_c, dtype=float).reshape(3)
        T_prev = _float_list(T_prev, p)
        a_prev = _float_list(alpha_prev_deg, p)
        if available is None and stuck is None:       # every device working (the common case)
            avail, stk = self._pb.all_p, self._pb.none_p
            var = avail
        else:
            avail = self._pb.all_p if available is None else tuple(bool(x) for x in np.asarray(available).reshape(p))
            stk = (self._pb.none_p if stuck is None
                   else tuple(bool(x) and y for x, y in zip(np.asarray(stuck).reshape(p), avail)))
            var = tuple(x and not y for x, y in zip(avail, stk))
        if isinstance(warm, ThrustLevelResult):
            warm = warm.warm
        if warm is not None and warm.pieces.shape != (1, p):
            warm = None
        if any(stk):
            held = [self._pb.held_one(i, T_prev[i], a_prev[i]) if stk[i] else (0.0, 0.0) for i in range(p)]
            tau_n = (tau_c - self._pb.tau_one(held)) / self._pb.S
        else:
            held = [(0.0, 0.0)] * p
            tau_n = tau_c / self._pb.S
        lay = self._pb.layout(var)
        ms = None
        if lay.n:
            ms = self._member.solve(lay, tau_n, T_prev, a_prev, dt, None if warm is None else warm.active[0],
                                    None if warm is None else warm.pieces[0].tolist())
        return self._member.finish(tau_c, T_prev, a_prev, dt, avail, stk, held, lay, ms)

    def step_batch(self, tau_c, T_prev, alpha_prev_deg, dt: float, available=None, stuck=None,
                   warm: ThrustLevelResult | WarmStart | None = None, batched: bool = True) -> ThrustLevelResult:
        """One control step of B members: tau_c (B, 3), T_prev (B, p), alpha_prev_deg (B, p),
        available / stuck (B, p) bool or None, warm: the previous step's result of the same B.

        ``batched``: every member of a layout is solved in one compiled call
        (:func:`~dpdesign.allocation.piece_kernel.solve_group`): those whose pods each have one
        rate-window piece warm-started from their previous active rows, the others over every
        combination of their pieces, each QP by the dual active-set method of
        :mod:`~dpdesign.allocation.qp_kernel` and KKT-verified in float64; the few template members
        it does not accept by DAQP on the same rows, and what is still unproved member by member;
        their set-points by :func:`~dpdesign.allocation.qp_kernel.set_points`.  ``batched=False``
        solves every member alone (the reference path)."""
        tau_c = np.ascontiguousarray(tau_c, dtype=float)
        T_prev = np.ascontiguousarray(T_prev, dtype=float)      # C order: the compiled kernels' one layout
        a_prev = np.ascontiguousarray(alpha_prev_deg, dtype=float)
        Bm, p = T_prev.shape
        if tau_c.shape != (Bm, 3) or a_prev.shape != (Bm, p) or p != self._pb.p:
            raise InputError(None, "tau_c/T_prev/alpha_prev_deg", f"shapes ({Bm}, 3), ({Bm}, {self._pb.p})",
                             f"{tau_c.shape}, {T_prev.shape}, {a_prev.shape}")
        avail = None if available is None else np.asarray(available, dtype=bool)
        if avail is not None and _ALL(avail, axis=None):
            avail = None
        stk = None if stuck is None else np.asarray(stuck, dtype=bool)
        if stk is not None:
            stk = stk if avail is None else stk & avail
            if not _ANY(stk, axis=None):
                stk = None
        if avail is None and stk is None:
            var = None                  # every device of every member works (the common case)
        else:
            var = np.ones((Bm, p), dtype=bool) if avail is None else avail.copy()
            if stk is not None:
                var &= ~stk
        if isinstance(warm, ThrustLevelResult):
            warm = warm.warm
        if warm is not None and warm.pieces.shape != (Bm, p):
            warm = None
        # fixed contributions: stuck devices hold T_prev, alpha_prev
        if stk is not None:
            f_stuck = self._pb.held_forces(T_prev, a_prev) * stk[:, :, None]
            tau_n = (tau_c - self._pb.tau_of(f_stuck)) / self._pb.S
        else:
            f_stuck = None
            tau_n = tau_c / self._pb.S
        v_all = np.zeros((Bm, 2 * p))  # per device (normalised) force components, packed later
        v_free = np.zeros((Bm, 2 * p))  # the same of the unconstrained optimum (turning pods)
        modes = np.zeros((Bm, p), dtype=int)
        codes = np.full((Bm, p), -1, dtype=int)
        nact = max(8, 2 * p)
        active = np.full((Bm, nact), -1, dtype=int)
        diag = {k: np.zeros(Bm, dtype=int) for k in ("iterations", "combinations")}
        flags = {k: np.zeros(Bm, dtype=bool)
                 for k in ("nonconvex", "truncated", "lower_relaxed", "batched", "fallback")}
        cost = np.zeros(Bm)
        if var is None:
            groups = [((True,) * p, None)]
        else:
            keys, inverse = np.unique(var, axis=0, return_inverse=True)
            inverse = inverse.reshape(-1)
            groups = [(tuple(bool(b) for b in key), np.flatnonzero(inverse == gi)) for gi, key in enumerate(keys)]
        for key, members in groups:
            lay = self._pb.layout(key)
            if lay.n == 0:
                continue
            vc = self._pb.var_cols(lay)
            if members is None:
                g = self._pb.linear_term(lay, tau_n)
                v_free[:, vc] = -(g @ lay.Hinv)
                mem = np.arange(Bm)
            else:
                g = self._pb.linear_term(lay, tau_n[members])
                v_free[members[:, None], vc] = -(g @ lay.Hinv)
                mem = members
            done = (self._batch.group(lay, mem, members is None, g, tau_n, T_prev, a_prev, dt, warm, v_all, modes,
                                      codes, active, diag, flags, cost)
                    if batched else np.zeros(mem.size, dtype=bool))
            for j in np.flatnonzero(~done):
                b = mem[j]
                wa = None if warm is None else warm.active[b]
                wc = None if warm is None else warm.pieces[b]
                ms = self._member.solve(lay, tau_n[b], T_prev[b], a_prev[b], dt, wa, wc)
                self._batch.store(lay, b, ms, v_all, modes, codes, active, diag, flags, cost)
        return self._setpoints.finish(tau_c, T_prev, a_prev, dt, avail, stk, var, f_stuck, v_all, modes, codes, active,
                            diag, flags, cost, v_free)

    def batch_constraint_rows(self, T_prev, alpha_prev_deg, dt: float):
        """The batch path's constraint rows with every device working (for inspection and tests):
        ``(taken, G, h, codes)``, ``taken`` (B,) the members whose rotatable devices each have one
        rate-window piece (those the vectorised rows serve), G (k, m, n), h (k, m) and the piece
        codes (k, devices) of the k taken members; None where the layout has no batch plan."""
        lay = self._pb.layout((True,) * self._pb.p)
        plan = self._rows.plan(lay, dt)
        if plan is None:
            return None
        T_prev = np.asarray(T_prev, dtype=float)
        taken, G, h, codes, _ = self._rows.rows(plan, lay, np.arange(T_prev.shape[0]), T_prev,
                                                 np.asarray(alpha_prev_deg, dtype=float))
        return taken, G, h, codes

    def member_constraint_rows(self, T_prev, alpha_prev_deg, dt: float):
        """The per-member path's constraint rows of one member with every device working, when each
        device's domain gives one piece (``(G, h, codes)``), else None (for inspection and tests)."""
        lay = self._pb.layout((True,) * self._pb.p)
        combo = []
        for i in lay.var:
            pcs, relaxed = self._pb.pieces(i, float(alpha_prev_deg[i]), float(T_prev[i]), dt)
            if len(pcs) != 1 or relaxed:
                return None
            combo.append(pcs[0])
        G, h, _ = self._pb.assemble(lay, tuple(combo))
        return G, h, tuple(pc.code for pc in combo)
