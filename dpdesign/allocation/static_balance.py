"""Quasi-static thrust balance (DNV-ST-0111 level 1/2 style): the largest scale factor s of a
mean environmental load tau_env that the thrusters can balance,

    max s   s.t.   B u = -s tau_env,   u_k in D_k (every available device),

with the extended thrust u of (7.7)-(7.11) and each device's static domain D_k (no rate windows:
the mean balance) as the union of the convex polygonal pieces of :mod:`dpdesign.allocation.domains`
(circular sectors of radius cap x efficiency factor, inscribed polygons: an inner approximation
losing at most a factor cos(pi / N) of the radius).

Non-convex domains (forbidden sectors, loss bands) are handled exactly for the polygons by branch
and bound: every device first takes the convex hull of its pieces (an upper bound on s); where a
device's optimal force lies outside every one of its pieces, the problem is branched on that
device's pieces; the best s over the leaves whose forces all lie in their pieces is the optimum.
Each node is one linear program (DAQP, verified by its KKT conditions; HiGHS through
:func:`scipy.optimize.linprog` where that fails); the optimum is re-checked in float64 whichever solver
gave it (the balance residual and every force inside its device's pieces).

The result says what binds at the optimum: the devices at their largest thrust in the direction
they push (utilisation |f_k| / (cap_k x factor_k(direction)) >= 0.995), or, when none is, the
devices at the edge of an allowed sector.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from dpdesign.allocation.domains import DeviceDomain, DomainSettings, device_domain, fixed_interval, rotatable_pieces
from dpdesign.core.errors import InputError, NumericalError
from dpdesign.modelling.vessel import Thruster

#: a device at this utilisation of its thrust in its force direction binds
BINDING_UTILISATION = 0.995
#: domains of the static balance: finer efficiency levels than the per-step allocation's
STATIC_DOMAIN = DomainSettings(edges=64, factor_step=0.05)
#: at most this many branch-and-bound nodes per balance
MAX_NODES = 400


class BalanceStatus(str, enum.Enum):
    """OPTIMAL: s found (the thrusters balance s tau_env and no more, on the polygons); ZERO_LOAD:
    tau_env = 0 (any s: reported as inf)."""

    OPTIMAL = "optimal"
    ZERO_LOAD = "zero load"


@dataclass(frozen=True)
class Balance:
    """The largest scale ``s`` and, at it, each device's delivered force (p, 2) N (fixed devices:
    along their direction), its utilisation (0-1, NaN for an unavailable device) and what binds
    (device names); ``nodes``: linear programs solved."""

    status: BalanceStatus
    s: float
    force_N: np.ndarray
    utilisation: np.ndarray
    binding: tuple[str, ...]
    binding_kind: str
    nodes: int
    #: per available device the piece index of the optimum (a hint for the next, similar balance)
    pieces: tuple[int | None, ...] = ()


@dataclass(frozen=True)
class _Device:
    dom: DeviceDomain
    pieces: tuple[tuple[np.ndarray, np.ndarray], ...]   # (G (k, 2), h (k,)) per convex piece; fixed: interval rows
    hull: tuple[np.ndarray, np.ndarray]


def _hull_rows(pieces) -> tuple[np.ndarray, np.ndarray]:
    """Rows of the convex hull of the pieces' vertices (2-D)."""
    from scipy.spatial import ConvexHull

    pts = []
    for G, h in pieces:
        pts.append(_vertices(G, h))
    P = np.vstack(pts)
    hull = ConvexHull(P)
    eq = hull.equations            # a x + b y + c <= 0 inside
    return eq[:, :2], -eq[:, 2]


def _vertices(G: np.ndarray, h: np.ndarray) -> np.ndarray:
    """The vertices of the bounded polygon G x <= h (pairwise intersections that satisfy all rows)."""
    out = []
    k = G.shape[0]
    for i in range(k):
        for j in range(i + 1, k):
            A = np.array([G[i], G[j]])
            if abs(np.linalg.det(A)) < 1e-12:
                continue
            x = np.linalg.solve(A, [h[i], h[j]])
            if np.all(G @ x <= h + 1e-6 * (1.0 + np.abs(h))):
                out.append(x)
    return np.array(out)


def _lp_daqp(c: np.ndarray, A_ub: np.ndarray, b_ub: np.ndarray, A_eq: np.ndarray, tol: float = 1e-9):
    """min c'x s.t. A_ub x <= b_ub, A_eq x = 0, x[-1] >= 0 by DAQP (proximal-point LP), verified here:
    primal feasibility, the sign of the inequality multipliers and stationarity c + A' lam = 0.
    None when DAQP is not installed, fails, or its answer does not verify (the caller uses HiGHS)."""
    try:
        import daqp
    except ImportError:
        return None
    n = c.size
    lb = np.zeros(n)
    lb[-1] = 1.0                       # the bound s >= 0 as a row
    A = np.vstack([A_eq, A_ub, -lb[None, :]])
    m_eq = A_eq.shape[0]
    bu = np.r_[np.zeros(m_eq), b_ub, 0.0]
    bl = np.r_[np.zeros(m_eq), np.full(b_ub.size + 1, -1e30)]
    sense = np.r_[np.full(m_eq, 5), np.zeros(b_ub.size + 1)].astype(np.intc)
    x, _, flag, info = daqp.solve(np.zeros((n, n)), c, A, bu, bl, sense, eps_prox=1e-3)
    if flag != 1:
        return None
    lam = np.asarray(info["lam"])
    scale_b = 1.0 + np.abs(bu[m_eq:])
    feas = (np.abs(A_eq @ x).max() <= tol * 10 and np.all(A[m_eq:] @ x - bu[m_eq:] <= tol * scale_b))
    dual = np.all(lam[m_eq:] >= -tol) and np.abs(c + A.T @ lam).max() <= 1e-7
    return x if feas and dual else None


def _appendix_e_device(t: Thruster, settings: DomainSettings) -> _Device:
    """The static domain of an Appendix E device (thesis Fig. 7.4, (E.5)-(E.8)) as pieces: a tunnel
    thruster's sway interval [-k_Tn n_max^2, k_Tp n_max^2]; a propeller-rudder pair's inscribed
    circular sector +-alpha (the largest sector inside its attainable region at every shaft speed,
    :func:`~dpdesign.allocation.mapping.inscribed_sector_deg`) of radius F_max = k_Tp n_max^2, and
    the astern segment [-k_Tn n_max^2, 0] along the x-axis (no rudder force when reversing, (E.6))."""
    from dpdesign.allocation.domains import DeviceDomain, sector_rows
    from dpdesign.allocation.mapping import inscribed_sector_deg

    if not np.isfinite(t.max_shaft_speed_hz):
        raise InputError(None, f"thrusters.{t.name}.max_shaft_speed_hz", "a finite shaft-speed limit for the "
                         "static balance (the largest thrust k_Tp n_max^2)", "none")
    ahead, astern = t.k_Tp * t.max_shaft_speed_hz ** 2, t.k_Tn * t.max_shaft_speed_hz ** 2
    rot = t.type == "propeller-rudder"
    dom = DeviceDomain(t.name, rot, (float(t.position_m[0]), float(t.position_m[1])), ahead, astern,
                       0.0 if rot else 90.0, (), (), 1.0, 1.0, float("inf"), float("inf"), max(ahead, astern), t)
    if not rot:
        G, h = np.array([[1.0], [-1.0]]), np.array([ahead, astern])
        return _Device(dom, ((G, h),), (G, h))
    a = inscribed_sector_deg(t)
    rows, _ = sector_rows(-a, 2.0 * a, ahead, 0.0, 0.0, settings.delta_deg)
    r = np.array(rows)
    sector = (r[:, :2], r[:, 2])
    seg = (np.array([[0.0, 1.0], [0.0, -1.0], [1.0, 0.0], [-1.0, 0.0]]), np.array([0.0, 0.0, 0.0, astern]))
    pieces = (sector, seg)
    return _Device(dom, pieces, _hull_rows(pieces))


class StaticBalance:
    """The static domains of a vessel's thrust-level devices and the max-scale problem."""

    def __init__(self, thrusters: tuple[Thruster, ...], settings: DomainSettings = STATIC_DOMAIN):
        if not thrusters:
            raise InputError(None, "thrusters", "at least one thruster", "none")
        self.thrusters = thrusters
        self.names = tuple(t.name for t in thrusters)
        devs = []
        for t in thrusters:
            if not t.thrust_level:
                devs.append(_appendix_e_device(t, settings))
                continue
            d = device_domain(t, settings)
            if d.rotatable:
                ps = tuple((p.rows, p.h) for p in rotatable_pieces(d, 0.0, 0.0, 1e12, settings, use_lower=False))
                devs.append(_Device(d, ps, _hull_rows(ps)))
            else:
                lo, hi = fixed_interval(d, 0.0, 1e12)
                G, h = np.array([[1.0], [-1.0]]), np.array([hi, -lo])
                devs.append(_Device(d, ((G, h),), (G, h)))
        self.devices = tuple(devs)

    def layout(self, avail: np.ndarray):
        """The working devices' columns ((device index, width) each) and the matrix B of (7.11)."""
        cols, B = [], []
        for i, d in enumerate(self.devices):
            if not avail[i]:
                continue
            lx, ly = d.dom.position_m
            if d.dom.rotatable:
                B.append(np.array([[1.0, 0.0], [0.0, 1.0], [-ly, lx]]))
                cols.append((i, 2))
            else:
                a = np.deg2rad(d.dom.direction_deg)
                B.append(np.array([[np.cos(a)], [np.sin(a)], [lx * np.sin(a) - ly * np.cos(a)]]))
                cols.append((i, 1))
        return cols, np.hstack(B)

    def _lp(self, cols, Bm, tau_env, choice):
        """max s s.t. B u + s tau_env = 0, each device in its hull or chosen piece (u in units of
        the largest device scale, the yaw row divided by the largest lever arm)."""
        n = Bm.shape[1]
        scale = max(float(max(d.dom.scale_N for d in self.devices)), 1.0)
        G_rows, h_rows = [], []
        off = 0
        for (i, w), c in zip(cols, choice):
            G, h = self.devices[i].hull if c is None else self.devices[i].pieces[c]
            blk = np.zeros((G.shape[0], n + 1))
            blk[:, off:off + w] = G
            G_rows.append(blk)
            h_rows.append(h / scale)
            off += w
        L = max(1.0, float(np.max(np.abs(Bm[2]))))
        row = np.array([[1.0], [1.0], [1.0 / L]])
        A_eq = np.hstack([Bm * row, (tau_env / scale)[:, None] * row])
        cost = np.zeros(n + 1)
        cost[-1] = -1.0
        A_ub, b_ub = np.vstack(G_rows), np.concatenate(h_rows)
        got = _lp_daqp(cost, A_ub, b_ub, A_eq)
        if got is not None:
            x = got
        else:                   # DAQP failed or its answer did not verify: HiGHS
            from scipy.optimize import linprog

            r = linprog(cost, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=np.zeros(3),
                        bounds=[(None, None)] * n + [(0.0, None)], method="highs")
            if r.status == 2:
                return None
            if r.status != 0:
                raise NumericalError(f"static balance: HiGHS did not solve the linear program ({r.message})")
            x = r.x
        return x[:-1] * scale, float(x[-1])

    def _verify(self, cols, Bm, tau, u, s, tol: float = 1e-7) -> None:
        """The optimum re-checked in float64, whichever solver gave it: the balance B u + s tau_env = 0
        (relative to the load) and every device's force inside one of its pieces (relative to its scale)."""
        r = Bm @ u + s * tau
        L = max(1.0, float(np.max(np.abs(Bm[2]))))
        if np.max(np.abs(r / np.array([1.0, 1.0, L]))) > tol * max(1.0, s) * max(np.abs(tau / np.array([1.0, 1.0, L]))):
            raise NumericalError(f"static balance: the optimum does not balance the load (residual {r.tolist()})")
        off = 0
        for i, w in cols:
            f = u[off:off + w]
            sc = self.devices[i].dom.scale_N
            if not any(np.all(G @ f <= h + tol * sc * (1.0 + np.abs(G).sum(axis=1)))
                       for G, h in self.devices[i].pieces):
                raise NumericalError(f"static balance: the force of {self.names[i]} lies outside its domain")
            off += w

    def balance(self, tau_env: np.ndarray, available: np.ndarray | None = None,
                hint: tuple[int | None, ...] = ()) -> Balance:
        """The largest s with B u = -s tau_env over the available devices (module docstring).
        ``hint``: the ``pieces`` of an earlier balance of a similar load, solved first so that its
        value prunes the search (the result does not depend on it)."""
        tau = np.asarray(tau_env, dtype=float).reshape(3)
        avail = np.ones(len(self.devices), dtype=bool) if available is None else np.asarray(available, dtype=bool)
        if not avail.any():
            raise InputError(None, "failure case", "at least one working thruster", "none left")
        p = len(self.devices)
        if not np.any(tau):
            return Balance(BalanceStatus.ZERO_LOAD, float("inf"), np.zeros((p, 2)), np.zeros(p), (), "none", 0)
        cols, Bm = self.layout(avail)
        best: tuple[float, np.ndarray, tuple] | None = None
        stack = [tuple([None] * len(cols))]
        nodes = 0
        if hint and len(hint) == len(cols):
            leaf = tuple(None if len(self.devices[i].pieces) == 1 else c for (i, _), c in zip(cols, hint))
            got = self._lp(cols, Bm, tau, leaf)
            nodes += 1
            if got is not None:
                best = (got[1], got[0], leaf)
        while stack:
            choice = stack.pop()
            nodes += 1
            if nodes > MAX_NODES:
                raise NumericalError(f"static balance: more than {MAX_NODES} branch-and-bound nodes")
            got = self._lp(cols, Bm, tau, choice)
            if got is None:
                continue
            u, s = got
            if best is not None and s <= best[0] * (1.0 + 1e-9):
                continue
            off, branch = 0, None
            for k, ((i, w), c) in enumerate(zip(cols, choice)):
                if c is None and len(self.devices[i].pieces) > 1:
                    f = u[off:off + w]
                    if not any(np.all(G @ f <= h + 1e-7 * (1.0 + np.abs(h))) for G, h in self.devices[i].pieces):
                        branch = k
                        break
                off += w
            if branch is None:
                best = (s, u, choice)
                continue
            i = cols[branch][0]
            for c in range(len(self.devices[i].pieces)):
                stack.append(choice[:branch] + (c,) + choice[branch + 1:])
        if best is None:
            raise NumericalError("static balance: no feasible piece combination (the zero force is feasible, "
                                 "so this is a solver failure)")
        s, u, choice = best
        self._verify(cols, Bm, tau, u, s)
        pieces = []
        off = 0
        for (i, w), c in zip(cols, choice):      # the piece each device's force lies in
            if c is None and len(self.devices[i].pieces) > 1:
                f = u[off:off + w]
                c = next((k for k, (G, h) in enumerate(self.devices[i].pieces)
                          if np.all(G @ f <= h + 1e-7 * (1.0 + np.abs(h)))), None)
            pieces.append(c)
            off += w
        force = np.zeros((p, 2))
        util = np.full(p, np.nan)
        off = 0
        for (i, w) in cols:
            d = self.devices[i].dom
            t = self.thrusters[i]
            if w == 2:
                f = u[off:off + 2]
                force[i] = f
                mag = float(np.hypot(*f))
                ang = float(np.rad2deg(np.arctan2(f[1], f[0])))
                if t.thrust_level:
                    cap = d.cap_N * float(t.angle_factor(ang))
                else:                     # a propeller-rudder pair: ahead (sector) or astern (segment)
                    cap = d.cap_N if f[0] >= 0.0 else d.reverse_cap_N
            else:
                f = float(u[off])
                a = np.deg2rad(d.direction_deg)
                force[i] = (f * np.cos(a), f * np.sin(a))
                mag = abs(f)
                cap = (d.cap_N * d.eta_forward) if f >= 0 else (d.reverse_cap_N * d.eta_reverse)
            util[i] = mag / cap if cap > 0 else 0.0
            off += w
        at_max = tuple(self.names[i] for i in range(p) if avail[i] and util[i] >= BINDING_UTILISATION)
        kind = "thrust" if at_max else "sector"
        if not at_max:
            at_max = tuple(self.names[i] for i in range(p) if avail[i] and self.thrusters[i].rotatable
                           and not self.thrusters[i].fully_rotatable)
        return Balance(BalanceStatus.OPTIMAL, s, force, util, at_max, kind, nodes, tuple(pieces))
