"""Single-sample thrust allocation with plain Python floats: the same pipeline as
:class:`~dpdesign.allocation.allocator.ThrustAllocator` (force allocation 7.3.6 and
7.4.2, inverse mapping (D.45)-(D.49), limits strategy of :mod:`.limits`, forward model
(E.5)-(E.8)) for one demand per call, as a simulator needs it once per control step.

The vectorised code costs ~200 us (force) and ~1 ms (full pipeline) for one sample,
almost all of it numpy call overhead on 1-row arrays.  Here every constant matrix of
every configuration (A^+ of (7.18), N (Pi_k N)^+ of (7.32), the sector edges, the
step operators of (7.35), the equicost line e_l of (7.42)-(7.44)) is converted once to
tuples of floats, and each call runs the same arithmetic on scalars with :mod:`math`.
Branches, tolerances and the order of the operations follow
:meth:`SectorAllocator._steps <dpdesign.allocation.force.SectorAllocator._steps>`,
:func:`~dpdesign.allocation.mapping.inverse_device` and
:meth:`ThrustAllocator.allocate <dpdesign.allocation.allocator.ThrustAllocator.allocate>`
line by line, so results agree with the vectorised path to rounding (BLAS sums in a
different order, sometimes with fused multiply-add).  The fixed point of (D.47)-(D.49)
is reached with secant steps (about 5 evaluations instead of ~10 plain iterations) and
stops on the vectorised code's criterion, so omega agrees to ~1e-15.

Limit handling (:mod:`.limits`, step 3) is a bisection of 50 halvings on s in [0, 1].
Its result is ``K 2^-50`` with ``K`` an integer.  Here the first
:data:`COARSE_STEPS` halvings are done exactly as in the vectorised code; inside the
remaining bracket (width 2^-6), where the feasible set is an interval, ``K`` is the
unique integer with s = K 2^-50 feasible and
(K + 1) 2^-50 not, and it is found with a safeguarded regula falsi (Illinois) on the
shaft-speed margin instead of the remaining halvings.  Within the search only the sign
of ``omega - omega_max`` is needed for a rudder device with a lateral force; for a
contracting fixed-point map h of (D.47)-(D.49) the fixed point is below c iff
h(c) <= c, so one evaluation of h replaces the ~10 iterations (the full iteration is
used when h(c) is within 1e-9 of c).  If the feasible set is not an interval inside
that bracket, the search can stop at another boundary than the bisection.  ~1 % of
saturating demands have a non-interval feasible set on [0, 1] (the coarse halvings
resolve those); the one case seen inside the bracket is a rudder-selection switch of
7.4.2 bounding the scale: within a band of ~1e-9 around it the choice between the two
configurations (tie rule at 1e-12 relative) flips with the last bits of the costs, which
the scalar and the vectorised code round differently, so the two stop at different points
of the band (scales up to ~3e-10 apart, both within the limits): 13 samples in 360 random
batches of 433 demands, about half saturating, for the symmetric layouts of both test
vessels; none in 3000 batches for the inward layouts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dpdesign.allocation.actuators import ROTATABLE
from dpdesign.allocation.force import (
    MODE_AXIS,
    MODE_EDGE,
    MODE_FEASIBLE,
    MODE_NO_SOLUTION,
    SELECT_RTOL,
    Configuration,
    SectorAllocator,
)
from dpdesign.allocation.limits import BISECTION_STEPS
from dpdesign.allocation.mapping import MAX_ITER

#: Halvings of the limit bisection done literally before the bracketed search.
COARSE_STEPS = 6
_GRID = 2.0 ** -BISECTION_STEPS        # the bisection's final bracket on [0, 1]
_SLACK = 1.0 + 1e-12                   # relative slack of check_limits
_INF = math.inf


@dataclass(frozen=True)
class SingleForce:
    """Force allocation of one demand (7.3.6, 7.4.2): normalised extended thrust ``u``
    (n,), device forces ``F_N = F_u u`` (n,), ``tau = A u``, cost |u|^2, the kept
    configuration and its sector device (-1: none) and MODE_* code."""

    u: tuple[float, ...]
    F_N: tuple[float, ...]
    tau: tuple[float, float, float]
    cost: float
    config: int
    device: int
    mode: int

    @property
    def ok(self) -> bool:
        return self.mode != MODE_NO_SOLUTION


@dataclass(frozen=True)
class SinglePoint:
    """Set-points for one demand; the fields of
    :class:`~dpdesign.allocation.allocator.AllocationResult` for one row.

    omega_hz, delta_rad: per thruster (rev/s, rad), within the spec's limits.
    tau_produced: B F(omega, delta) of the forward model (E.5)-(E.8).
    tau_allocated: the demand after limit handling; scale_xy, scale_yaw its factors.
    saturated: a limit changed the demand or held a rudder; rudder_limited: a rudder was
    held at max_rudder_angle_deg; rudder: thruster index of the rudder used (7.4.2), -1 none.
    """

    omega_hz: tuple[float, ...]
    delta_rad: tuple[float, ...]
    tau_produced: tuple[float, float, float]
    tau_allocated: tuple[float, float, float]
    saturated: bool
    rudder: int
    rudder_limited: bool
    scale_xy: float
    scale_yaw: float


def _make(cls, **fields):
    """A frozen dataclass instance without the per-field ``object.__setattr__`` of its
    generated ``__init__`` (2-3 us for these classes); no validation is skipped (none exists)."""
    obj = object.__new__(cls)
    obj.__dict__.update(fields)
    return obj


def _t(a) -> tuple:
    """Nested tuples of Python floats from an array."""
    return tuple(_t(x) for x in a) if np.ndim(a) > 1 else tuple(float(x) for x in np.ravel(a))


class _Cfg:
    """Constants of one :class:`~dpdesign.allocation.force.Configuration` as floats.

    ``k`` packs the scalars of steps 2-5 for one tuple unpacking per call; ``devmap`` maps
    every thruster to the positions of its force components in this configuration's u
    and their F_kmax factors, F = F_u u (7.13)."""

    __slots__ = ("device", "cols", "Ap", "P", "kx", "ky", "rank", "k", "regions", "v", "cands", "devmap")

    def __init__(self, cfg: Configuration, model):
        self.device = -1 if cfg.device is None else int(cfg.device)
        self.cols = tuple(int(c) for c in cfg.cols)
        self.Ap = _t(cfg.A_pinv)                                 # (7.18), rows (a0, a1, a2)
        pos = {c: j for j, c in enumerate(self.cols)}
        fu = model.F_u_diag
        dm = []
        for i, c in enumerate(model.columns):
            ix = pos[c[0]]
            iy = pos.get(c[1], -1) if len(c) > 1 else -1
            dm.append((ix, float(fu[c[0]]), iy, float(fu[c[1]]) if iy >= 0 else 0.0))
        self.devmap = tuple(dm)
        self.rank = 0
        if cfg.device is None:
            return
        dom = cfg.domain
        self.kx, self.ky = cfg.k_cols
        self.rank = cfg.rank
        self.P = _t(cfg.P)                                       # N (Pi_k N)^+ (7.32), rows (p0, p1)
        elo, ehi, ss = _t(dom.e_lo), _t(dom.e_hi), _t(dom.e_lo + dom.e_hi)
        r0x, r0y = _t(dom.r_o)
        self.k = (self.kx, self.ky, r0x, r0y, elo[0], elo[1], ehi[0], ehi[1], ss[0], ss[1])
        self.regions = []
        for reg in cfg.regions:                                  # (upper, lower)
            a1p = (-float(reg.a1[1]), float(reg.a1[0]))          # a_perp (7.24)
            a2p = (-float(reg.a2[1]), float(reg.a2[0]))
            md1, md2 = _t(-reg.d1), _t(-reg.d2)
            el = None if reg.e_l is None else _t(reg.e_l)
            self.regions.append((a1p[0], a1p[1], a2p[0], a2p[1], float(reg.s1), float(reg.s2),
                                 md1[0], md1[1], md2[0], md2[1], el))
        self.v = None if cfg.v is None else _t(cfg.v)
        # rank 1 (step 5): crossings of the x-axis line and of the two edge rays (7.31)
        self.cands = []
        if self.v is not None:
            for a, need_ray, code in (((1.0, 0.0), False, MODE_AXIS), (ehi, True, MODE_EDGE), (elo, True, MODE_EDGE)):
                ap = (-a[1], a[0])
                den = float(np.array(ap) @ np.array(self.v))
                if abs(den) < 1e-14:
                    continue
                self.cands.append((ap[0], ap[1], den, a[0], a[1], need_ray, code))
        self.cands = tuple(self.cands)


class _Dev:
    """Per-thruster constants of (E.5)-(E.8) and the limits."""

    __slots__ = ("rot", "kTp", "kTn", "wmax", "Fmax", "r", "dmax", "c", "ix", "iy", "bx", "by")

    def __init__(self, model, i):
        t = model.thrusters[i]
        self.rot = model.kinds[i] == ROTATABLE
        c = model.columns[i]
        self.ix, self.iy = c[0], (c[1] if len(c) > 1 else -1)
        self.bx = _t(model.B[:, self.ix])                        # columns of B (7.10)-(7.12)
        self.by = _t(model.B[:, self.iy]) if self.iy >= 0 else None
        self.kTp, self.kTn = float(t.k_Tp), float(t.k_Tn)
        self.wmax = float(t.max_shaft_speed_hz)
        self.Fmax = float(model.F_max_N[i])
        self.c = self.wmax * _SLACK
        self.r = None
        self.dmax = 0.0
        if self.rot:
            r = t.rudder
            self.r = tuple(float(r[k]) for k in ("k_Lw", "k_Ld1", "k_Ld2", "k_Dw", "k_Dd1", "k_Dd2"))
            self.dmax = float(np.deg2rad(r["max_rudder_angle_deg"]))


def _sat(x: float) -> float:
    return min(max(x, 0.0), 1.0)


def _tanh(x: float) -> float:
    return math.tanh(2.0 * max(x, 0.0))


def _erf(x: float) -> float:
    return math.erf(2.0 * max(x, 0.0))


#: Scalar versions of :data:`dpdesign.allocation.force.WEIGHTINGS` (Fig. 7.9, (7.50)-(7.51)).
SCALAR_WEIGHTINGS = {"sat": _sat, "tanh": _tanh, "erf": _erf}


def demand3(tau_c) -> tuple[float, float, float]:
    """(surge N, sway N, yaw N m) as Python floats; ValueError unless 3 finite numbers."""
    if isinstance(tau_c, np.ndarray):
        if tau_c.shape != (3,):
            raise ValueError(f"tau_c must be 3 numbers [surge N, sway N, yaw N m]; got shape {tau_c.shape}")
        tau_c = tau_c.tolist()
    elif isinstance(tau_c, (str, bytes)):
        raise ValueError("tau_c must be 3 numbers [surge N, sway N, yaw N m]; got a string")
    try:
        X, Y, N = tau_c
        X, Y, N = float(X), float(Y), float(N)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"tau_c must be 3 numbers [surge N, sway N, yaw N m]; got {tau_c!r}") from exc
    if not (math.isfinite(X) and math.isfinite(Y) and math.isfinite(N)):
        raise ValueError("tau_c must be finite (no NaN or inf)")
    return X, Y, N


class SingleSampleAllocator:
    """The pipeline of :class:`~dpdesign.allocation.allocator.ThrustAllocator` for one
    demand per call, built from its :class:`~dpdesign.allocation.force.SectorAllocator`.

    :meth:`force` is the force allocation (7.3.6, 7.4.2), :meth:`allocate` the full
    pipeline (limits, (D.45)-(D.49), (E.5)-(E.8)).
    """

    def __init__(self, sector: SectorAllocator):
        model = sector.model
        self.model = model
        self.n = model.n
        self.configs = tuple(_Cfg(c, model) for c in sector.configs)
        self.devs = tuple(_Dev(model, i) for i in range(model.p))
        self.Fu = _t(model.F_u_diag)
        self.B = _t(model.B)
        self.A = _t(model.A)
        self.gamma_r = float(sector.settings.gamma_r)
        self.f = SCALAR_WEIGHTINGS[sector.settings.weighting]

    # -- force allocation (7.3.6) -------------------------------------------------------
    def _solve(self, c: _Cfg, X: float, Y: float, N: float):
        """Steps 1-6 of 7.3.6 for one configuration: (u over c.cols, mode, |u|^2 or inf)."""
        us = [a0 * X + a1 * Y + a2 * N for a0, a1, a2 in c.Ap]          # u* = A^+ tau (7.19)
        rank = c.rank
        if c.device >= 0:
            kx, ky, r0x, r0y, elo0, elo1, ehi0, ehi1, ss0, ss1 = c.k
            px = us[kx] - r0x                                             # B-frame (7.34)
            py = us[ky] - r0y
            if not (((elo0 * py - elo1 * px >= 0) and (px * ehi1 - py * ehi0 >= 0) and (px * ss0 + py * ss1 >= 0))
                    or (py == 0 and px <= 0)):                            # step 2: outside D_k
                if rank == 1:                                             # step 5
                    v0, v1 = c.v
                    best, mode = _INF, MODE_NO_SOLUTION
                    for ap0, ap1, den, a0, a1, need_ray, code in c.cands:
                        sv = -(px * ap0 + py * ap1) / den                 # (7.31)
                        if need_ray and (px + sv * v0) * a0 + (py + sv * v1) * a1 < -1e-12 * (1 + abs(sv)):
                            continue
                        if abs(sv) < abs(best):
                            best, mode = sv, code
                    if best == _INF:
                        return us, MODE_NO_SOLUTION, _INF
                    du0, du1 = best * v0, best * v1
                elif rank == 2:
                    a10, a11, a20, a21, s1, s2, m10, m11, m20, m21, el = c.regions[0] if py > 0 else c.regions[1]
                    g1 = px * a10 + py * a11                              # a1_perp^T p
                    g2 = px * a20 + py * a21
                    if g1 * g1 / s1 < g2 * g2 / s2:                       # (7.41)
                        mode, du0, du1 = MODE_EDGE, m10 * g1, m11 * g1   # (7.35)
                    else:
                        mode, du0, du1 = MODE_AXIS, m20 * g2, m21 * g2
                    if el is not None:                                    # (7.45)-(7.49)
                        el0, el1 = el
                        ndu = math.hypot(du0, du1)
                        small = ndu <= 1e-14 * (1.0 + math.hypot(px, py))
                        n_ = 1.0 if small else ndu
                        ed0, ed1 = du0 / n_, du1 / n_
                        det = el0 * ed1 - el1 * ed0
                        sing = small or abs(det) < 1e-12
                        dets = 1.0 if sing else det
                        c1 = (px * ed1 - py * ed0) / dets
                        c2 = (el0 * py - el1 * px) / dets
                        nb = math.hypot(px + du0 - c1 * el0, py + du1 - c1 * el1)
                        g = 1.0 if (sing or nb <= 0) else max(c2, 0.0) / nb   # gamma (7.49)
                        fv = self.f(g / self.gamma_r)                    # (7.50)-(7.51)
                        du0 = fv * (px + du0) - px
                        du1 = fv * (py + du1) - py
                else:
                    return us, MODE_NO_SOLUTION, _INF
                us = [uj + (du0 * p0 + du1 * p1) for uj, (p0, p1) in zip(us, c.P)]   # (7.36)-(7.37)
                cost = 0.0
                for x in us:
                    cost += x * x
                return us, mode, cost
        cost = 0.0
        for x in us:
            cost += x * x
        return us, MODE_FEASIBLE, cost

    def _force(self, X: float, Y: float, N: float):
        """7.4.2 (:func:`~dpdesign.allocation.force.select_configuration`): (config, u over its
        columns, mode); config -1 if no configuration has a solution."""
        configs = self.configs
        if len(configs) == 1:
            u, mode, cost = self._solve(configs[0], X, Y, N)
            return (0 if cost != _INF else -1), u, mode
        sols = [self._solve(c, X, Y, N) for c in configs]
        lim = min(s[2] for s in sols) * (1.0 + SELECT_RTOL)
        for j, s in enumerate(sols):
            if s[2] <= lim:
                return (j if lim != _INF else -1), s[0], s[1]
        raise ArithmeticError("no configuration selected")  # pragma: no cover - NaN-free input

    def force(self, tau_c) -> SingleForce:
        """Force allocation (7.3.6, 7.4.2) of one demand [surge N, sway N, yaw N m]."""
        X, Y, N = demand3(tau_c)
        cfg, u_c, mode = self._force(X, Y, N)
        u = [0.0] * self.n
        for j, x in zip(self.configs[max(cfg, 0)].cols, u_c):
            u[j] = x
        cost = 0.0
        for x in u:
            cost += x * x
        tau = tuple(sum(a * x for a, x in zip(row, u)) for row in self.A)
        return _make(SingleForce, u=tuple(u), F_N=tuple(x * f for x, f in zip(u, self.Fu)), tau=tau, cost=cost,
                           config=cfg, device=-1 if cfg < 0 else self.configs[cfg].device,
                           mode=MODE_NO_SOLUTION if cfg < 0 else mode)

    # -- inverse mapping (D.45)-(D.49) and limits -----------------------------------------
    @staticmethod
    def _h(d: _Dev, fx: float, tbv: float, w: float):
        """One step of the fixed point (D.47)-(D.49) at shaft speed w for tan beta = tbv
        (finite): (w_new, delta >= 0, limited).  Same operations as inverse_device."""
        kLw, kLd1, kLd2, kDw, kDd1, kDd2 = d.r
        kL = 1 + kLw * w
        kD = 1 + kDw * w
        a = kL * kLd2 + tbv * kD * kDd2
        b = kL * kLd1 + tbv * kD * kDd1
        disc = b * b + 4.0 * a * tbv
        if disc >= 0 and b > 0:
            de = 2.0 * tbv / (b + math.sqrt(disc))
            lim = de > d.dmax
        else:
            lim = True
        if lim:
            de = d.dmax
        cd = 1.0 - kD * (kDd1 * de + kDd2 * de * de)
        return math.sqrt(max(fx, 0.0) / (d.kTp * max(cd, 1e-9))), de, lim

    def _rudder(self, d: _Dev, Fx: float, Fy: float):
        """inverse_device for one propeller-rudder force (D.45)-(D.49): (omega, delta, limited).

        The fixed point omega = h(omega) is found by secant steps on h(w) - w (about 5
        evaluations of h instead of ~10 plain iterations); it stops, like the vectorised
        iteration, at the first plain step with |h(w) - w| / (1 + h(w)) <= 1e-15 and returns
        h(w) and the rudder angle computed at w."""
        if Fy == 0.0:
            return (math.sqrt(max(Fx, 0.0) / d.kTp) if Fx >= 0 else -math.sqrt(max(-Fx, 0.0) / d.kTn)), 0.0, False
        lateral = abs(Fy) > 1e-12 * d.Fmax + 1e-10 * math.hypot(Fx, Fy)
        if not lateral or Fx < 0:                                         # reverse: rudder held, flagged
            return (math.sqrt(max(Fx, 0.0) / d.kTp) if Fx >= 0 else -math.sqrt(max(-Fx, 0.0) / d.kTn)), 0.0, lateral
        ay = abs(Fy)
        tbv = ay / Fx if Fx > 0 else _INF                                 # tan beta (D.48)
        w = math.sqrt(math.hypot(Fx, ay) / d.kTp)
        if tbv == _INF:                                                   # Fx = 0: rudder held at its limit,
            return 0.0, (-d.dmax if Fy < 0 else d.dmax), True             # omega = sqrt(Fx / ...) = 0
        h = self._h
        wp = gp = None
        for _ in range(MAX_ITER):
            hw, de, lim = h(d, Fx, tbv, w)
            g = hw - w
            if abs(g) / (1.0 + hw) <= 1e-15:
                w = hw
                break
            wn = hw
            if gp is not None and g != gp:
                ws = w - g * (w - wp) / (g - gp)                          # secant on h(w) - w
                if ws > 0 and abs(ws - hw) < abs(g):
                    wn = ws
            wp, gp, w = w, g, wn
        else:
            w = hw
        return w, (-de if Fy < 0 else de), lim

    def _setpoints(self, cfg: int, u_c):
        """inverse_map and check_limits for configuration ``cfg``'s u: (omega, delta, limited, within)."""
        omega, delta, limited = [], [], []
        within = True
        for d, (ix, fx, iy, fy) in zip(self.devs, self.configs[cfg].devmap):
            F = u_c[ix] * fx
            if d.rot:
                w, de, lim = self._rudder(d, F, u_c[iy] * fy if iy >= 0 else 0.0)
            else:
                w = math.sqrt(max(F, 0.0) / d.kTp) if F >= 0 else -math.sqrt(max(-F, 0.0) / d.kTn)
                de, lim = 0.0, False
            omega.append(w)
            delta.append(de)
            limited.append(lim)
            if not abs(w) / d.wmax <= _SLACK:
                within = False
        return omega, delta, limited, within

    def _margin(self, cfg: int, u_c) -> float:
        """max over devices of |omega| / omega_max - (1 + 1e-12), sign-exact (<= 0 iff
        check_limits passes); for a rudder with a lateral force only the sign is exact
        (h(c) <= c iff the fixed point is <= c, one evaluation of h)."""
        m = -_INF
        for d, (ix, fx, iy, fy) in zip(self.devs, self.configs[cfg].devmap):
            F = u_c[ix] * fx
            if iy >= 0:
                Fy = u_c[iy] * fy
                if Fy != 0.0 and F > 0 and abs(Fy) > 1e-12 * d.Fmax + 1e-10 * math.hypot(F, Fy):
                    c = d.c
                    tbv = abs(Fy) / F
                    hc = self._h(d, F, tbv, c)[0] if tbv != _INF else c
                    if abs(hc - c) > 1e-9 * c:
                        r = (hc - c) / d.wmax
                    else:
                        r = abs(self._rudder(d, F, Fy)[0]) / d.wmax - _SLACK
                    if r > m:
                        m = r
                    continue
                if Fy != 0.0 and F == 0.0:
                    F = 0.0                                               # lateral at Fx = 0: omega = 0
            w = math.sqrt(max(F, 0.0) / d.kTp) if F >= 0 else -math.sqrt(max(-F, 0.0) / d.kTn)
            r = abs(w) / d.wmax - _SLACK
            if r > m:
                m = r
        return m

    def _feasible(self, X, Y, N):
        """(within limits, margin or None) for the demand, step 2 of :mod:`.limits`."""
        cfg, u_c, _ = self._force(X, Y, N)
        if cfg < 0:
            return False, None
        m = self._margin(cfg, u_c)
        return m <= 0, m

    def _scale(self, tau_of, m0, m1) -> float:
        """bisect_scale on [0, 1] for feasible(tau_of(s)): feasible at 0 (margin m0 or None),
        infeasible at 1 (margin m1 or None); see the module docstring."""
        feas = self._feasible
        lo, hi, mlo, mhi = 0.0, 1.0, m0, m1
        for _ in range(COARSE_STEPS):                                     # literal halvings
            mid = 0.5 * (lo + hi)
            ok, m = feas(*tau_of(mid))
            if ok:
                lo, mlo = mid, m
            else:
                hi, mhi = mid, m
        ka, kb = int(lo / _GRID), int(hi / _GRID)
        side = 0
        tries = 0
        width = kb - ka
        while kb - ka > 1:
            tries += 1
            k = (ka + kb) // 2
            if tries % 4 == 0:                                            # safeguard: halve the bracket
                if kb - ka > width // 2:                                  # if 3 steps did not
                    tries += 1
                width = kb - ka
            if (tries % 4 and tries <= 64 and mlo is not None and mhi is not None and mhi > 0 >= mlo):
                t = ka + (kb - ka) * (-mlo / (mhi - mlo))                 # regula falsi
                k = min(max(int(math.floor(t)), ka + 1), kb - 1)
            ok, m = feas(*tau_of(k * _GRID))
            if ok:
                ka, mlo = k, m
                if side == 1 and mhi is not None:
                    mhi *= 0.5                                            # Illinois
                side = 1
            else:
                kb, mhi = k, m
                if side == -1 and mlo is not None:
                    mlo *= 0.5
                side = -1
        return ka * _GRID

    # -- forward model (E.5)-(E.8) --------------------------------------------------------
    def _produce(self, omega, delta):
        """tau = B F(omega, delta), (7.9) with (E.5)-(E.8) (same operations as device_force)."""
        t0 = t1 = t2 = 0.0
        for d, w, de in zip(self.devs, omega, delta):
            T = d.kTp * w * w if w >= 0 else d.kTn * abs(w) * w
            if d.rot:
                if w >= 0:
                    kLw, kLd1, kLd2, kDw, kDd1, kDd2 = d.r
                    ad = abs(de)
                    fx = T - T * (1 + kDw * w) * (kDd1 * ad + kDd2 * de * de)
                    fy = T * (1 + kLw * w) * (kLd1 + kLd2 * ad) * de
                else:
                    fx, fy = T - 0.0, 0.0
                (b0, b1, b2), (c0, c1, c2) = d.bx, d.by
                t0 += fx * b0 + fy * c0
                t1 += fx * b1 + fy * c1
                t2 += fx * b2 + fy * c2
            else:
                b0, b1, b2 = d.bx
                t0 += T * b0
                t1 += T * b1
                t2 += T * b2
        return (t0, t1, t2)

    # -- the pipeline -------------------------------------------------------------------
    def allocate(self, tau_c) -> SinglePoint:
        """Set-points for one demand [surge N, sway N, yaw N m], limits strategy of
        :mod:`.limits`; same result as one row of ``ThrustAllocator.allocate``."""
        X, Y, N = demand3(tau_c)
        cfg, u_c, _ = self._force(X, Y, N)
        s_xy = s_n = 1.0
        if cfg >= 0:
            omega, delta, limited, within = self._setpoints(cfg, u_c)
        if cfg < 0 or not within:
            m1 = None if cfg < 0 else self._margin(cfg, u_c)
            yaw_ok, m0 = self._feasible(0 * X, 0 * Y, N)
            if yaw_ok:
                s_xy = self._scale(lambda s: (s * X, s * Y, N), m0, m1)
            else:
                s_xy = 0.0
                s_n = self._scale(lambda s: (0.0, 0.0, s * N), -_SLACK, m0)
            cfg, u_c, _ = self._force(X * s_xy, Y * s_xy, N * s_n)
            if cfg < 0:  # pragma: no cover - bisection invariant
                raise ArithmeticError("limit handling left the demand without a solution")
            omega, delta, limited, within = self._setpoints(cfg, u_c)
            if not within:  # pragma: no cover - bisection invariant
                raise ArithmeticError("limit handling left the demand outside the limits")
        lim = True in limited
        devs = self.devs
        omega = tuple(w if -d.wmax <= w <= d.wmax else min(max(w, -d.wmax), d.wmax) for w, d in zip(omega, devs))
        delta = tuple(delta)
        return _make(SinglePoint, omega_hz=omega, delta_rad=delta, tau_produced=self._produce(omega, delta),
                           tau_allocated=(X * s_xy, Y * s_xy, N * s_n),
                           saturated=s_xy < 1 or s_n < 1 or lim, rudder=self.configs[cfg].device,
                           rudder_limited=lim, scale_xy=s_xy, scale_yaw=s_n)
