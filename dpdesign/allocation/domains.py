"""Domains D_k of the thrust-level devices as unions of convex pieces (thesis 7.1: the extended
thrust u_k of device k lies in its domain D_k, (7.8)-(7.11); here every D_k is an inner polygonal
approximation, so the constrained optimisation of (7.7) over D = D_1 x ... x D_p is a QP per
choice of pieces).

Extended thrust (7.11): a rotatable device (``azimuth``) contributes the delivered force
``(F_x, F_y)`` in N, a fixed device (``tunnel``, ``propeller``) one signed delivered force along its
``direction_deg``.  The generalised force is ``tau = B u`` with the columns ``(1, 0, -l_y)``,
``(0, 1, l_x)`` of a force at ``(l_x, l_y)`` (moment ``l_x F_y - l_y F_x``, (7.11)).

Static description (:func:`device_domain`): the *force directions* a device can deliver, as arcs of
(nearly) constant efficiency.  The angle table (``Thruster.angle_efficiency`` times
``efficiency``) is piecewise linear; it is binned into levels ``[k step, (k+1) step)`` and every
run of one level becomes one arc whose factor is the table's exact *minimum* over the arc
(conservative: the delivered force never exceeds ``factor(direction) * cap``) and its maximum (used
by the thrust-rate lower bound).  Runs below ``min_factor`` (the zeros of the table) are forbidden.
The arcs are intersected with the pod's mechanical range ``allowed_sectors_deg`` (forward mode:
force direction = pod angle; astern mode, when ``max_thrust_reverse_N > 0``: force direction = pod
angle + 180 deg).

Per control step (:func:`rotatable_pieces`, :func:`fixed_interval`): each arc is intersected with
the azimuth-rate window ``|alpha - alpha_prev| <= rate dt`` (a convex cone when ``2 rate dt <= 180``
deg); every resulting arc wider than ``max_piece_deg`` (150 deg) is split, so each piece is a convex
circular sector ``{r (cos a, sin a): a in [lo, lo + w], 0 <= r <= R}``.  Its polygon (:func:`sector_rows`):
the two side half-planes through the origin and the chords between vertices on the arc, vertices
at both ends, at the previous force direction when it lies inside, and uniformly in between with
at most ``delta_deg`` between neighbours.  Every vertex is on the circle, so the polygon is an
INNER approximation and loses at most a factor ``cos(delta/2)`` of the radius (with
``delta = 360/N``: ``cos(pi/N)``; the default ``N = 32`` edges on a full circle loses <= 0.48 %).
A full circle of constant factor (a fully rotatable azimuth without table and without a rate window)
is one convex piece: the regular N-gon inscribed in the circle, a vertex at the previous direction.

Thrust rate ``|T - T_prev| <= rate dt`` (T signed: astern negative): upper bound as the radius
``R = factor_min * min(cap, T_prev + rate dt)``; lower bound, when ``T_prev - rate dt > 0``, as the
half-plane ``e(alpha_prev) . f >= factor_max * (T_prev - rate dt)`` (the projection on the previous
direction; a convex INNER approximation of the annulus ``|f| >= ...``).  Mode switches (forward to
astern) pass through zero thrust, so the other mode's radius is ``rate dt - |T_prev|`` (none if
negative).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dpdesign.modelling.vessel import Thruster

_EPS_DEG = 1e-9


@dataclass(frozen=True)
class Arc:
    """Force directions ``[start_deg, start_deg + width_deg]`` (deg, clockwise = towards starboard)
    with an efficiency factor between ``factor_min`` (used for the radius) and ``factor_max``."""

    start_deg: float
    width_deg: float
    factor_min: float
    factor_max: float


@dataclass(frozen=True)
class DomainSettings:
    """Polygon and piece parameters of the thrust-level domains (the module docstring describes them).

    Parameters
    ----------
    edges : int
        N, the edges of the polygon of a full circle; chords span at most 360/N deg (radius loss
        ``cos(pi/N)``).
    factor_step : float
        The width of the efficiency levels of the angle table.
    min_factor : float
        Directions whose efficiency factor is below it are forbidden.
    max_piece_deg : float
        Pieces wider than this are split (convexity needs <= 180; 150 keeps the sides well apart).
    grid_deg : float
        The resolution at which the table's level boundaries are located, deg.

    Examples
    --------
    >>> DomainSettings(edges=64).edges, DomainSettings().max_piece_deg
    (64, 150.0)
    """

    edges: int = 32
    factor_step: float = 0.1
    min_factor: float = 0.05
    max_piece_deg: float = 150.0
    grid_deg: float = 0.05

    @property
    def delta_deg(self) -> float:
        return 360.0 / self.edges

    @property
    def radius_loss_bound(self) -> float:
        """Worst-case ratio polygon radius / circle radius, cos(pi/N)."""
        return math.cos(math.pi / self.edges)


@dataclass(frozen=True)
class DeviceDomain:
    """Static domain of one thrust-level device (see the module docstring).

    rotatable: two extended-thrust entries (F_x, F_y), else one along ``direction_deg``.
    forward_arcs / astern_arcs: force-direction arcs of the forward / astern mode (rotatable).
    eta_forward / eta_reverse: efficiency of a fixed device in its two directions.
    scale_N: the normalisation of its extended thrust (its largest thrust).
    """

    name: str
    rotatable: bool
    position_m: tuple[float, float]
    cap_N: float
    reverse_cap_N: float
    direction_deg: float
    forward_arcs: tuple[Arc, ...]
    astern_arcs: tuple[Arc, ...]
    eta_forward: float
    eta_reverse: float
    azimuth_rate_deg_s: float
    thrust_rate_N_s: float
    scale_N: float
    thruster: Thruster


@dataclass(frozen=True)
class Piece:
    """One convex piece of a device's domain for one control step: rows ``G f <= h`` in N (f the
    delivered force of the device), a feasible point ``x0`` (N), and the identification
    ``code`` (arc, sub-arc, split part, mode), ``mode`` (+1 forward, -1 astern, 0 fixed)."""

    code: int
    mode: int
    rows: np.ndarray  # (k, 2) or (k, 1)
    h: np.ndarray     # (k,)
    x0: np.ndarray    # (2,) or (1,)


def piece_code(arc: int, sub: int, part: int, astern: bool) -> int:
    return ((arc * 4 + sub) * 8 + part) * 2 + int(astern)


def _wrap(a: float) -> float:
    return a % 360.0


def arc_intersect(s1: float, w1: float, s2: float, w2: float) -> list[tuple[float, float]]:
    """Intersection of the arcs ``[s1, s1 + w1]`` and ``[s2, s2 + w2]`` (deg) as (start, width)
    pairs (at most two; none below 1e-9 deg wide)."""
    if w1 >= 360.0 - _EPS_DEG:
        return [(_wrap(s2), min(w2, 360.0))]
    if w2 >= 360.0 - _EPS_DEG:
        return [(_wrap(s1), w1)]
    r = (s2 - s1) % 360.0
    out = []
    for a in (r, r - 360.0):
        lo, hi = max(a, 0.0), min(a + w2, w1)
        if hi - lo > _EPS_DEG:
            out.append((_wrap(s1 + lo), hi - lo))
    return out


def level_arcs(th: Thruster, settings: DomainSettings) -> list[Arc]:
    """Arcs of force directions with one efficiency level of ``th.angle_factor`` (module docstring)."""
    eff = float(th.efficiency)
    if th.angle_efficiency is None:
        return [Arc(0.0, 360.0, eff, eff)] if eff >= settings.min_factor else []
    ang = np.arange(0.0, 360.0, settings.grid_deg)
    f = th.angle_factor(ang)
    lev = np.floor(f / settings.factor_step + 1e-9).astype(int)
    lev[f < settings.min_factor] = -1
    change = np.flatnonzero(lev != np.roll(lev, 1))
    tab_a = np.asarray(th.angle_efficiency.angles_deg, dtype=float) % 360.0

    def extrema(a0: float, w: float) -> tuple[float, float]:
        inside = tab_a[((tab_a - a0) % 360.0) <= w]
        vals = th.angle_factor(np.r_[a0, a0 + w, inside])
        return float(vals.min()), float(vals.max())

    if change.size == 0:
        if lev[0] < 0:
            return []
        lo, hi = extrema(0.0, 360.0)
        return [Arc(0.0, 360.0, lo, hi)]
    arcs = []
    n = ang.size
    for i, c in enumerate(change):
        nxt = change[(i + 1) % change.size]
        if lev[c] < 0:
            continue
        # the run ends where the next begins (its first grid point; the extrema include it), or at
        # its own last grid point when the next run is forbidden
        end = nxt if lev[nxt] >= 0 else (nxt - 1) % n
        a0 = float(ang[c])
        w = float((ang[end] - a0) % 360.0)
        if w <= _EPS_DEG:
            continue
        fmin, fmax = extrema(a0, w)
        if fmin >= settings.min_factor:
            arcs.append(Arc(a0, w, fmin, fmax))
    return arcs


def device_domain(th: Thruster, settings: DomainSettings = DomainSettings()) -> DeviceDomain:
    """The static domain of a thrust-level device (``th.thrust_level`` must hold)."""
    pos = (float(th.position_m[0]), float(th.position_m[1]))
    cap, rev = th.thrust_cap_N, th.reverse_cap_N
    if th.rotatable:
        lv = level_arcs(th, settings)
        fwd, ast = [], []
        for a, b in th.allowed_sectors_deg:
            for arc in lv:
                for s, w in arc_intersect(arc.start_deg, arc.width_deg, a, b - a):
                    fmin, fmax = _sub_extrema(th, arc, s, w)
                    fwd.append(Arc(s, w, fmin, fmax))
                if rev > 0:
                    for s, w in arc_intersect(arc.start_deg, arc.width_deg, a + 180.0, b - a):
                        fmin, fmax = _sub_extrema(th, arc, s, w)
                        ast.append(Arc(s, w, fmin, fmax))
        return DeviceDomain(th.name, True, pos, cap, rev, float("nan"), tuple(fwd), tuple(ast),
                            float("nan"), float("nan"), float(th.azimuth_rate_deg_s),
                            float(th.thrust_rate_N_s), max(cap, rev), th)
    d = th.direction_deg
    if not np.isfinite(d):
        d = 90.0 if th.type == "tunnel" else 0.0
    ef, er = float(th.angle_factor(d)), float(th.angle_factor(d + 180.0))
    ef = ef if ef >= settings.min_factor else 0.0
    er = er if er >= settings.min_factor else 0.0
    return DeviceDomain(th.name, False, pos, cap, rev, float(d), (), (), ef, er, float("inf"),
                        float(th.thrust_rate_N_s), max(cap, rev, 1e-9), th)


def _sub_extrema(th: Thruster, arc: Arc, s: float, w: float) -> tuple[float, float]:
    if th.angle_efficiency is None or w >= arc.width_deg - _EPS_DEG:
        return arc.factor_min, arc.factor_max
    tab_a = np.asarray(th.angle_efficiency.angles_deg, dtype=float) % 360.0
    inside = tab_a[((tab_a - s) % 360.0) <= w]
    vals = th.angle_factor(np.r_[s, s + w, inside])
    return float(vals.min()), float(vals.max())


def sector_rows(lo: float, w: float, radius: float, prev: float, lower: float,
                delta: float) -> tuple[list[tuple[float, float, float]], tuple[float, float]] | None:
    """Rows ``(n_x, n_y, h)`` of ``n . f <= h`` of the polygon of the sector ``[lo, lo + w]`` deg of
    radius ``radius`` N (module docstring) and, when ``lower > 0``, of ``e(prev) . f >= lower``;
    row order: start side, end side, lower bound ((0, 0, 1) when absent), chords (a full circle:
    lower bound, chords).  Also a feasible point.  None when the lower bound leaves it empty."""
    full = w >= 360.0 - _EPS_DEG
    if full:
        k = math.ceil(360.0 / delta - 1e-9)
        angles = [prev + 360.0 * i / k for i in range(k + 1)]
    else:
        rel = (prev - lo) % 360.0
        if _EPS_DEG < rel < w - _EPS_DEG:
            k1 = max(1, math.ceil(rel / delta - 1e-9))       # at least one chord each side (a sliver
            k2 = max(1, math.ceil((w - rel) / delta - 1e-9))  # of 1e-9 deg rounds to 0 chords)
            angles = [lo + rel * i / k1 for i in range(k1)] + [lo + rel + (w - rel) * i / k2 for i in range(k2 + 1)]
        else:
            k = max(1, math.ceil(w / delta - 1e-9))
            angles = [lo + w * i / k for i in range(k + 1)]
    rows = []
    if not full:
        s, e = math.radians(lo - 90.0), math.radians(lo + w + 90.0)
        rows.append((math.cos(s), math.sin(s), 0.0))
        rows.append((math.cos(e), math.sin(e), 0.0))
    pr = math.radians(prev)
    ex, ey = math.cos(pr), math.sin(pr)
    rows.append((-ex, -ey, -lower) if lower > 0 else (0.0, 0.0, 1.0))
    for a, b in zip(angles[:-1], angles[1:]):
        m, half = math.radians(0.5 * (a + b)), math.radians(0.5 * (b - a))
        rows.append((math.cos(m), math.sin(m), radius * math.cos(half)))
    if lower <= 0:
        return rows, (0.0, 0.0)
    best, bx = -1.0, (0.0, 0.0)
    for a in angles:
        ar = math.radians(a)
        vx, vy = radius * math.cos(ar), radius * math.sin(ar)
        p = vx * ex + vy * ey
        if p > best:
            best, bx = p, (vx, vy)
    if best < lower * (1.0 + 1e-12):
        return None
    return rows, bx


def rotatable_pieces(dom: DeviceDomain, alpha_prev: float, t_prev: float, dt: float,
                     settings: DomainSettings, use_lower: bool = True) -> list[Piece]:
    """The convex pieces of a rotatable device's domain for one step (module docstring).
    ``t_prev``: previous signed thrust (N, astern negative); ``alpha_prev``: pod angle (deg)."""
    d = dom.azimuth_rate_deg_s * dt
    rdt = dom.thrust_rate_N_s * dt
    window = None if 2.0 * d >= 360.0 else ((alpha_prev - d) % 360.0, 2.0 * d)
    out = []
    for astern, arcs, cap in ((False, dom.forward_arcs, dom.cap_N), (True, dom.astern_arcs, dom.reverse_cap_N)):
        if cap <= 0 or not arcs:
            continue
        s = -t_prev if astern else t_prev
        t_hi = min(cap, s + rdt)
        if t_hi <= 0.0:
            continue
        t_lo = s - rdt if use_lower else 0.0
        shift = 180.0 if astern else 0.0
        prev = (alpha_prev + shift) % 360.0
        ws = (window[0] + shift) % 360.0 if window is not None else 0.0
        for j, arc in enumerate(arcs):
            if window is None:
                subs = [(arc.start_deg, arc.width_deg)]
            else:
                if ((ws - arc.start_deg) % 360.0 > arc.width_deg and (arc.start_deg - ws) % 360.0 > window[1]):
                    continue  # disjoint (neither start lies in the other arc)
                subs = arc_intersect(arc.start_deg, arc.width_deg, ws, window[1])
            for k, (lo, w) in enumerate(subs):
                if w >= 360.0 - _EPS_DEG:
                    parts = [(lo, 360.0)]
                else:
                    npart = math.ceil(w / settings.max_piece_deg - 1e-9)
                    parts = [(lo + w * q / npart, w / npart) for q in range(npart)]
                for q, (lo2, w2) in enumerate(parts):
                    lower = arc.factor_max * t_lo if t_lo > 0 else 0.0
                    got = sector_rows(lo2, w2, arc.factor_min * t_hi, prev, lower, settings.delta_deg)
                    if got is None:
                        continue
                    rows, x0 = got
                    r = np.array(rows)
                    out.append(Piece(piece_code(j, k, q, astern), -1 if astern else 1, r[:, :2], r[:, 2],
                                     np.array(x0)))
    return out


def fixed_interval(dom: DeviceDomain, t_prev: float, dt: float) -> tuple[float, float]:
    """Delivered-force interval (N) of a fixed device for one step: signed thrust in
    ``[max(-reverse_cap, T_prev - rate dt), min(cap, T_prev + rate dt)]`` times its efficiency."""
    rdt = dom.thrust_rate_N_s * dt
    t_lo = max(-dom.reverse_cap_N, t_prev - rdt)
    t_hi = min(dom.cap_N, t_prev + rdt)
    if t_lo > t_hi:  # the previous thrust was outside the (reduced) range: move towards it
        t_lo = t_hi = min(max(t_prev, -dom.reverse_cap_N), dom.cap_N)
    f_lo = dom.eta_forward * t_lo if t_lo >= 0 else dom.eta_reverse * t_lo
    f_hi = dom.eta_forward * t_hi if t_hi >= 0 else dom.eta_reverse * t_hi
    return f_lo, f_hi
