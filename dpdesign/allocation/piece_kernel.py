"""Compiled pieces and piece combinations of the batched thrust allocation
(:mod:`dpdesign.allocation.thrust_batch`), for the members whose domains are not one rate window
inside one arc: a pod whose rate window crosses the boundary of two arcs of different efficiency
(an interaction sector), is clipped by a forbidden sector, runs astern or may switch mode.

Each rotatable device's convex pieces for one step are those of
:func:`~dpdesign.allocation.domains.rotatable_pieces` (the rate window intersected with every
arc of both modes, split beyond ``max_piece_deg``; each piece's polygon by
:func:`~dpdesign.allocation.domains.sector_rows`), computed here with the same arithmetic in
compiled loops; a fixed device's interval is :func:`~dpdesign.allocation.domains.fixed_interval`.
Every combination of one piece per device is one QP of (7.7); they are listed in the order of
the per-member path (:mod:`~dpdesign.allocation.thrust_member`: ``itertools.product`` over the
devices, each device's previous piece first), so that the cheapest one, the first that is cheaper
by more than ``1e-12`` relative (:func:`pick_combinations`), is the per-member path's choice.

A member is left to the per-member path (``ok`` False) when a device has no piece with its
thrust-rate lower bound (the per-member path relaxes it), when its combinations exceed
``max_combinations`` (the per-member path's coordinate descent), or when a piece would exceed the
row buffers (never for the bounds :func:`piece_bounds` gives).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from dpdesign.allocation.qp_kernel import objective, qp_costs, qp_one, scratch, warm_guess

_EPS_DEG = 1e-9


def piece_bounds(n_forward: int, n_astern: int, edges: int, max_piece_deg: float) -> tuple[int, int]:
    """Buffer sizes (pieces per device, rows per piece) for a device with the given arc counts: a
    rate window meets each arc in at most two sub-arcs, each split into ``ceil(360 / max_piece_deg)``
    parts at most; a piece's polygon has two sides, the lower bound and at most ``edges + 1``
    chords (a full circle: ``edges`` chords and the lower bound)."""
    parts = math.ceil(360.0 / max_piece_deg - 1e-9)
    return max(1, 2 * parts * (n_forward + n_astern)), edges + 4


@njit(cache=True, nogil=True)
def _sector(lo: float, w: float, radius: float, prev: float, lower: float, delta: float, out: np.ndarray) -> int:
    """The rows ``(n_x, n_y, h)`` of :func:`~dpdesign.allocation.domains.sector_rows` into ``out``
    (k, 3), in its order; returns their number, 0 when the lower bound leaves the sector empty,
    -1 when ``out`` is too small."""
    deg = math.pi / 180.0
    full = w >= 360.0 - _EPS_DEG
    R = out.shape[0]
    if full:
        k = math.ceil(360.0 / delta - 1e-9)
        na = k + 1
    else:
        rel = (prev - lo) % 360.0
        split = _EPS_DEG < rel < w - _EPS_DEG
        if split:
            k1 = max(1, math.ceil(rel / delta - 1e-9))
            k2 = max(1, math.ceil((w - rel) / delta - 1e-9))
            na = k1 + k2 + 1
        else:
            k = max(1, math.ceil(w / delta - 1e-9))
            na = k + 1
    nrows = (0 if full else 2) + 1 + na - 1
    if nrows > R:
        return -1
    r = 0
    if not full:
        s, e = (lo - 90.0) * deg, (lo + w + 90.0) * deg
        out[0, 0], out[0, 1], out[0, 2] = math.cos(s), math.sin(s), 0.0
        out[1, 0], out[1, 1], out[1, 2] = math.cos(e), math.sin(e), 0.0
        r = 2
    pr = prev * deg
    ex, ey = math.cos(pr), math.sin(pr)
    if lower > 0:
        out[r, 0], out[r, 1], out[r, 2] = -ex, -ey, -lower
    else:
        out[r, 0], out[r, 1], out[r, 2] = 0.0, 0.0, 1.0
    r += 1
    best = -1.0
    a_prev_v = 0.0
    for i in range(na):
        if full:
            a = prev + 360.0 * i / k
        elif split:
            a = lo + rel * i / k1 if i < k1 else lo + rel + (w - rel) * (i - k1) / k2
        else:
            a = lo + w * i / k
        if i > 0:
            m, half = (0.5 * (a_prev_v + a)) * deg, (0.5 * (a - a_prev_v)) * deg
            out[r, 0], out[r, 1], out[r, 2] = math.cos(m), math.sin(m), radius * math.cos(half)
            r += 1
        if lower > 0:
            ar = a * deg
            p = radius * math.cos(ar) * ex + radius * math.sin(ar) * ey
            if p > best:
                best = p
        a_prev_v = a
    if lower > 0 and best < lower * (1.0 + 1e-12):
        return 0
    return r


@njit(cache=True, nogil=True)
def _intersect(s1: float, w1: float, s2: float, w2: float, out: np.ndarray) -> int:
    """:func:`~dpdesign.allocation.domains.arc_intersect` into ``out`` (2, 2); returns the count."""
    if w1 >= 360.0 - _EPS_DEG:
        out[0, 0], out[0, 1] = s2 % 360.0, min(w2, 360.0)
        return 1
    if w2 >= 360.0 - _EPS_DEG:
        out[0, 0], out[0, 1] = s1 % 360.0, w1
        return 1
    r = (s2 - s1) % 360.0
    c = 0
    for q in range(2):
        a = r if q == 0 else r - 360.0
        lo, hi = max(a, 0.0), min(a + w2, w1)
        if hi - lo > _EPS_DEG:
            out[c, 0], out[c, 1] = (s1 + lo) % 360.0, hi - lo
            c += 1
    return c


@njit(cache=True, nogil=True)
def _rotatable(i: int, a_prev: float, t_prev: float, dt: float, cap: np.ndarray, rev: np.ndarray,
               azr: np.ndarray, trate: np.ndarray, arcs: np.ndarray, narcs: np.ndarray, delta: float,
               max_piece: float, rows: np.ndarray, nrow: np.ndarray, code: np.ndarray, mode: np.ndarray,
               sub: np.ndarray) -> int:
    """The pieces of :func:`~dpdesign.allocation.domains.rotatable_pieces` (with the lower bound) of
    device i: rows (P, R, 3) in N, their counts, piece codes and modes; returns the number of
    pieces, -1 when a buffer is too small.  ``arcs`` (p, 2, A, 4): start, width, factor min and
    max of the forward (0) and astern (1) arcs, ``narcs`` (p, 2) their numbers."""
    d = azr[i] * dt
    rdt = trate[i] * dt
    window = not (2.0 * d >= 360.0)
    w0 = (a_prev - d) % 360.0 if window else 0.0
    ww = 2.0 * d
    P = rows.shape[0]
    c = 0
    for md in range(2):
        astern = md == 1
        cp = rev[i] if astern else cap[i]
        na = narcs[i, md]
        if cp <= 0 or na == 0:
            continue
        s = -t_prev if astern else t_prev
        t_hi = min(cp, s + rdt)
        if t_hi <= 0.0:
            continue
        t_lo = s - rdt
        shift = 180.0 if astern else 0.0
        prev = (a_prev + shift) % 360.0
        ws = (w0 + shift) % 360.0 if window else 0.0
        for j in range(na):
            st, wd, fmin, fmax = arcs[i, md, j, 0], arcs[i, md, j, 1], arcs[i, md, j, 2], arcs[i, md, j, 3]
            if not window:
                sub[0, 0], sub[0, 1] = st, wd
                nsub = 1
            else:
                if (ws - st) % 360.0 > wd and (st - ws) % 360.0 > ww:
                    continue
                nsub = _intersect(st, wd, ws, ww, sub)
            for k in range(nsub):
                lo, w = sub[k, 0], sub[k, 1]
                if w >= 360.0 - _EPS_DEG:
                    npart = 1
                    wp = 360.0
                else:
                    npart = math.ceil(w / max_piece - 1e-9)
                    if npart <= 0:                  # a sliver: no parts (as rotatable_pieces)
                        continue
                    wp = w / npart
                for q in range(npart):
                    lo2 = lo if w >= 360.0 - _EPS_DEG else lo + w * q / npart
                    lower = fmax * t_lo if t_lo > 0 else 0.0
                    if c >= P:
                        return -1
                    r = _sector(lo2, wp, fmin * t_hi, prev, lower, delta, rows[c])
                    if r < 0:
                        return -1
                    if r == 0:
                        continue
                    nrow[c] = r
                    code[c] = ((j * 4 + k) * 8 + q) * 2 + md
                    mode[c] = -1 if astern else 1
                    c += 1
    return c


@njit(cache=True, nogil=True)
def _device(i: int, a_prev: float, t_prev: float, dt: float, rot: np.ndarray, cap: np.ndarray, rev: np.ndarray,
            azr: np.ndarray, trate: np.ndarray, etaf: np.ndarray, etar: np.ndarray, arcs: np.ndarray,
            narcs: np.ndarray, delta: float, max_piece: float, rows: np.ndarray, nrow: np.ndarray,
            code: np.ndarray, mode: np.ndarray, sub: np.ndarray) -> int:
    """The pieces of device i (a fixed device: its one interval, rows ``f <= hi``, ``-f <= -lo``
    as :func:`~dpdesign.allocation.domains.fixed_interval`)."""
    if rot[i]:
        return _rotatable(i, a_prev, t_prev, dt, cap, rev, azr, trate, arcs, narcs, delta, max_piece, rows, nrow,
                          code, mode, sub)
    rdt = trate[i] * dt
    t_lo = max(-rev[i], t_prev - rdt)
    t_hi = min(cap[i], t_prev + rdt)
    if t_lo > t_hi:
        t_lo = t_hi = min(max(t_prev, -rev[i]), cap[i])
    f_lo = etaf[i] * t_lo if t_lo >= 0 else etar[i] * t_lo
    f_hi = etaf[i] * t_hi if t_hi >= 0 else etar[i] * t_hi
    rows[0, 0, 0], rows[0, 0, 1], rows[0, 0, 2] = 1.0, 0.0, f_hi
    rows[0, 1, 0], rows[0, 1, 1], rows[0, 1, 2] = -1.0, 0.0, -f_lo
    nrow[0] = 2
    code[0] = 0
    mode[0] = 0
    return 1


@njit(cache=True, nogil=True)
def combination_rows(T: np.ndarray, a: np.ndarray, var: np.ndarray, offs: np.ndarray, n: int, dt: float,
                     rot: np.ndarray, cap: np.ndarray, rev: np.ndarray, azr: np.ndarray, trate: np.ndarray,
                     scale: np.ndarray, etaf: np.ndarray, etar: np.ndarray, arcs: np.ndarray, narcs: np.ndarray,
                     delta: float, max_piece: float, warm_codes: np.ndarray, has_warm: bool, max_comb: int,
                     P: int, R: int):
    """Every combination of pieces of B members (module docstring) for their previous thrusts T
    (B, p) and angles a (B, p); ``var`` the layout's devices, ``offs`` their first columns of x
    (n columns); ``warm_codes`` (B, p) the previous pieces (used when ``has_warm``).

    Returns ``ok`` (B,), ``first`` (B + 1,) (member b's combinations are ``first[b]:first[b+1]``),
    G (K, m, n) and h (K, m) normalised by each device's scale (zero rows ``0 <= 0`` pad), the
    piece codes and modes (K, nvar) and which combinations are the previous pieces (K,)."""
    B = T.shape[0]
    nv = var.shape[0]
    rows = np.empty((P, R, 3))                  # one device's pieces (only the rows counted are read)
    nrow = np.zeros(P, dtype=np.int64)
    code = np.zeros(P, dtype=np.int64)
    mode = np.zeros(P, dtype=np.int64)
    sub = np.empty((2, 2))
    # every member's pieces, built once: rows in one store, each piece's place, count, code, mode
    store = np.empty((max(1, B * nv * 4 * R), 3))
    used = 0
    p_off = np.zeros((B, nv, P), dtype=np.int64)
    p_n = np.zeros((B, nv, P), dtype=np.int64)
    p_code = np.zeros((B, nv, P), dtype=np.int64)
    p_mode = np.zeros((B, nv, P), dtype=np.int64)
    npc = np.zeros((B, nv), dtype=np.int64)
    ok = np.zeros(B, dtype=np.bool_)
    first = np.zeros(B + 1, dtype=np.int64)
    m = 1
    for b in range(B):
        good = True
        nc = 1
        mb = 0
        for c in range(nv):
            i = var[c]
            k = _device(i, a[b, i], T[b, i], dt, rot, cap, rev, azr, trate, etaf, etar, arcs, narcs, delta, max_piece,
                        rows, nrow, code, mode, sub)
            if k <= 0:
                good = False
                break
            nc *= k
            if nc > max_comb:
                good = False
                break
            rmax = 0
            for j in range(k):
                rmax = max(rmax, nrow[j])
                need = used + nrow[j]
                if need > store.shape[0]:       # grow the store
                    bigger = np.empty((2 * need, 3))
                    bigger[:used] = store[:used]
                    store = bigger
                store[used:need] = rows[j, :nrow[j]]
                p_off[b, c, j] = used
                p_n[b, c, j] = nrow[j]
                p_code[b, c, j] = code[j]
                p_mode[b, c, j] = mode[j]
                used = need
            npc[b, c] = k
            mb += rmax
        ok[b] = good
        first[b + 1] = first[b] + (nc if good else 0)
        if good:
            m = max(m, mb)
    K = first[B]
    G = np.zeros((K, m, n))
    h = np.zeros((K, m))
    codes = np.zeros((K, nv), dtype=np.int64)
    modes = np.zeros((K, nv), dtype=np.int64)
    warm = np.zeros(K, dtype=np.bool_)
    order = np.zeros((nv, P), dtype=np.int64)
    choice = np.zeros(nv, dtype=np.int64)
    for b in range(B):
        if not ok[b]:
            continue
        for c in range(nv):
            i = var[c]
            k = npc[b, c]
            o = 0                               # the previous piece first, the others in their order
            if has_warm:
                for j in range(k):
                    if p_code[b, c, j] == warm_codes[b, i]:
                        order[c, o] = j
                        o += 1
            for j in range(k):
                if not (has_warm and p_code[b, c, j] == warm_codes[b, i]):
                    order[c, o] = j
                    o += 1
        for c in range(nv):
            choice[c] = 0
        for kk in range(first[b], first[b + 1]):
            r = 0
            same = has_warm
            for c in range(nv):
                i = var[c]
                j = order[c, choice[c]]
                inv = 1.0 / scale[i]
                two = rot[i]
                o0 = p_off[b, c, j]
                for q in range(p_n[b, c, j]):
                    G[kk, r, offs[c]] = store[o0 + q, 0]
                    if two:
                        G[kk, r, offs[c] + 1] = store[o0 + q, 1]
                    h[kk, r] = store[o0 + q, 2] * inv
                    r += 1
                codes[kk, c] = p_code[b, c, j]
                modes[kk, c] = p_mode[b, c, j]
                if has_warm and p_code[b, c, j] != warm_codes[b, i]:
                    same = False
            warm[kk] = same
            for c in range(nv - 1, -1, -1):     # the next combination (itertools.product's order)
                choice[c] += 1
                if choice[c] < npc[b, c]:
                    break
                choice[c] = 0
    return ok, first, G, h, codes, modes, warm


@njit(cache=True, nogil=True)
def pick_combinations(first: np.ndarray, ok: np.ndarray, x: np.ndarray, g: np.ndarray, H: np.ndarray) -> np.ndarray:
    """The chosen combination of each member (-1 when one of its QPs was not accepted): the least
    cost ``1/2 x'Hx + g'x``, a later one only when cheaper by more than ``1e-12 (1 + |cost|)`` (the
    per-member path's rule); ``g`` (K, n) per combination."""
    B = first.shape[0] - 1
    out = np.full(B, -1, dtype=np.int64)
    for b in range(B):
        best = -1
        bc = 0.0
        for kk in range(first[b], first[b + 1]):
            if not ok[kk]:
                best = -1
                break
            t = objective(H, x[kk], g[kk])
            if best < 0 or t < bc - 1e-12 * (1.0 + abs(bc)):
                best, bc = kk, t
        out[b] = best
    return out


@njit(cache=True, nogil=True)
def solve_group(fast: np.ndarray, G: np.ndarray, h: np.ndarray, cc: np.ndarray, nolo: np.ndarray, has_nolo: bool,
                lower_rows: np.ndarray, lower_dev: np.ndarray, T: np.ndarray, a: np.ndarray, g: np.ndarray,
                tau_n: np.ndarray, H: np.ndarray, Hinv: np.ndarray, Q: np.ndarray, var: np.ndarray, offs: np.ndarray,
                rot_pos: np.ndarray, dt: float, parr, P: int, R: int, has_warm: bool, w_active: np.ndarray,
                w_codes: np.ndarray, max_comb: int, tol: float, dual_growth: float, stationarity_rel: float,
                max_rounds: int):
    """One step of B members of one layout in one call (the batched path of
    :class:`~dpdesign.allocation.thrust_batch.BatchSolver`): the members with template rows
    (``fast``; G (B, m, n), h, their piece codes ``cc`` (B, nvar) and lower-bound flags ``nolo``
    from :func:`~dpdesign.allocation.qp_kernel.window_rows`) solved warm-started from the previous
    active rows (:func:`~dpdesign.allocation.qp_kernel.warm_guess`), the others over every
    combination of their pieces (:func:`combination_rows`, :func:`pick_combinations`), each QP
    by :func:`~dpdesign.allocation.qp_kernel.qp_one` and KKT-verified.  ``parr``: the problem's
    :attr:`~dpdesign.allocation.thrust_problem.ThrustProblem.piece_arrays`; ``w_active`` (B, k)
    and ``w_codes`` (B, p): the previous step's active rows and pieces.

    Returns per member: status (0 solved; 1 a template member not accepted: its rows G[b], h[b] and
    guess are returned for another solver; 2 left to the per-member path), x (B, n), working rows
    (B, n) (a template member's also when not accepted: the next solver's guess), piece codes and
    modes (B, nvar), steps, combinations and cost (:func:`~dpdesign.allocation.qp_kernel.qp_costs`'s)."""
    B, m, n = G.shape
    nv = var.shape[0]
    k = w_active.shape[1]
    status = np.full(B, 2, dtype=np.int64)
    x = np.zeros((B, n))
    wk = np.full((B, n), -1, dtype=np.int64)
    codes = cc.copy()
    modes = np.zeros((B, nv), dtype=np.int64)
    its = np.zeros(B, dtype=np.int64)
    ncomb = np.ones(B, dtype=np.int64)
    if has_warm:
        wp = np.empty((B, nv), dtype=np.int64)
        for b in range(B):
            for c in range(nv):
                wp[b, c] = w_codes[b, var[c]]
        guess = warm_guess(w_active, wp, cc, m, has_nolo, lower_rows, lower_dev, nolo)
    else:
        guess = np.full((B, k), -1, dtype=np.int64)
    work = scratch(n, m)
    nrest = 0
    for b in range(B):
        if not fast[b]:
            nrest += 1
            continue
        acc, steps = qp_one(H, Hinv, g[b], G[b], h[b], guess[b], tol, dual_growth, stationarity_rel, max_rounds,
                            work, x[b], wk[b])
        its[b] = steps
        status[b] = 0 if acc else 1
        for c in range(rot_pos.shape[0]):
            modes[b, rot_pos[c]] = 1
    if nrest:
        rest = np.flatnonzero(~fast)
        ok, first, Gc, hc, ccc, mmc, same = combination_rows(T[rest], a[rest], var, offs, n, dt, *parr, w_codes[rest],
                                                             has_warm, max_comb, P, R)
        K = first[nrest]
        work2 = scratch(n, Gc.shape[1])
        xc = np.zeros((K, n))
        wc = np.full((K, n), -1, dtype=np.int64)
        accc = np.zeros(K, dtype=np.bool_)
        itc = np.zeros(K, dtype=np.int64)
        gk = np.empty((K, n))
        none = np.full(k, -1, dtype=np.int64)
        for j in range(nrest):
            b = rest[j]
            for kk in range(first[j], first[j + 1]):
                gk[kk] = g[b]
                gs = w_active[b] if (has_warm and same[kk]) else none
                accc[kk], itc[kk] = qp_one(H, Hinv, g[b], Gc[kk], hc[kk], gs, tol, dual_growth, stationarity_rel,
                                           max_rounds, work2, xc[kk], wc[kk])
        best = pick_combinations(first, accc, xc, gk, H)
        for j in range(nrest):
            b = rest[j]
            kb = best[j]
            if not ok[j] or kb < 0:
                continue
            status[b] = 0
            x[b] = xc[kb]
            wk[b] = wc[kb]
            codes[b] = ccc[kb]
            modes[b] = mmc[kb]
            s = 0
            for kk in range(first[j], first[j + 1]):
                s += itc[kk]
            its[b] = s
            ncomb[b] = first[j + 1] - first[j]
    cost = qp_costs(x, g, H, tau_n, Q)
    return status, x, wk, codes, modes, its, ncomb, cost
