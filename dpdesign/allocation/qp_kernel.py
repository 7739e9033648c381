"""Compiled kernels of the batched thrust allocation (:mod:`dpdesign.allocation.thrust_batch`):
the constraint rows of B members, their QPs and their set-points, member by member in loops
compiled by numba (``cache=True``: compiled once per installation, then loaded), so that a
control step of B members costs three calls instead of some hundred numpy operations.

The QPs share one Hessian::

    min_x 1/2 x'Hx + g_b'x   s.t.  G_b x <= h_b,      b = 1 .. B,   H > 0,

and each is solved by the dual active-set method of Goldfarb & Idnani (1983, "A numerically
stable dual method for solving strictly convex quadratic programs", Math. Programming 27): from
a dual-feasible start (the previous step's active rows, each row whose multiplier is negative
dropped in turn; else the unconstrained optimum ``-H^-1 g``), the most violated row p is taken in:
its multiplier t grows, the point moving along ``dz = -H^-1 (n_p + A' du)`` with ``A dz = 0``
(A: the working rows, ``du = -(A H^-1 A')^-1 A H^-1 n_p``) until row p holds (full step: p joins)
or a working multiplier reaches zero (partial step: its row leaves, and row p is tried again).
Each step solves its small system afresh through the Schur matrix ``A H^-1 A'`` (Cholesky); the
dual objective grows at every full step, so no working set repeats and the method ends in
finitely many steps (at most ``max_rounds`` are taken).  At the end the KKT point of the working
set is recomputed (``lam = (A H^-1 A')^-1 (-b - A H^-1 g)``, ``x = -H^-1 (g + A' lam)``, one step
of iterative refinement: H is ill-conditioned, the slack weights) and accepted only when every
KKT condition holds in float64 to the tolerances of :mod:`dpdesign.allocation.dense_qp` (those of
:func:`~dpdesign.allocation.dense_qp.kkt_verified`): ``G x - h <= tol_p``, the working rows
with equality to ``tol_p``, ``lam >= -tol_d``, ``|H x + g + A' lam| <= tol + STATIONARITY_REL |g|``,
x finite.  Then x is the unique optimum (H > 0).  A member that is not accepted (infeasible rows,
dependent rows the method cannot resolve, the step limit) is reported so and the caller solves
it another way (DAQP, the per-member path).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _factor(S: np.ndarray, k: int, L: np.ndarray) -> int:
    """Cholesky factor L (lower) of S[:k, :k]; the index of the first pivot that is not
    numerically positive (below 1e-12 of its diagonal entry: a row dependent on the earlier
    ones), else -1."""
    for j in range(k):
        s = S[j, j]
        for p in range(j):
            s -= L[j, p] * L[j, p]
        if not s > 1e-12 * abs(S[j, j]) or not s > 0.0:
            return j
        d = np.sqrt(s)
        L[j, j] = d
        for i in range(j + 1, k):
            t = S[i, j]
            for p in range(j):
                t -= L[i, p] * L[j, p]
            L[i, j] = t / d
    return -1


@njit(cache=True, nogil=True)
def _solve(L: np.ndarray, k: int, v: np.ndarray) -> None:
    """v[:k] <- (L L')^-1 v[:k] in place."""
    for i in range(k):
        t = v[i]
        for p in range(i):
            t -= L[i, p] * v[p]
        v[i] = t / L[i, i]
    for i in range(k - 1, -1, -1):
        t = v[i]
        for p in range(i + 1, k):
            t -= L[p, i] * v[p]
        v[i] = t / L[i, i]


@njit(cache=True, nogil=True)
def _hia(Gb: np.ndarray, Hinv: np.ndarray, q: int, HiA: np.ndarray, i: int) -> None:
    """HiA[i] = (row q of Gb) H^-1: the row of A H^-1 of a row that joins the working set at i
    (kept with the working rows, :func:`_drop`)."""
    n = Hinv.shape[0]
    row = Gb[q]
    for j in range(n):
        t = 0.0
        for c in range(n):
            t += row[c] * Hinv[c, j]
        HiA[i, j] = t


@njit(cache=True, nogil=True)
def _schur(Gb: np.ndarray, W: np.ndarray, k: int, HiA: np.ndarray, S: np.ndarray, L: np.ndarray) -> int:
    """The Cholesky factor of S = A H^-1 A' of the working rows W[:k] of Gb (HiA = A H^-1 kept
    with them, :func:`_hia`); :func:`_factor`'s answer."""
    n = HiA.shape[1]
    for i in range(k):
        for c in range(i + 1):
            rowc = Gb[W[c]]
            t = 0.0
            for j in range(n):
                t += HiA[i, j] * rowc[j]
            S[i, c] = t
            S[c, i] = t
    return _factor(S, k, L)


@njit(cache=True, nogil=True)
def _kkt(H, Hinv, gb, Gb, hb, W, k, HiA, L, hg, x, lam, r1, dlam) -> None:
    """The KKT point of the working rows W[:k] as equalities (their Schur factor in L, HiA from
    :func:`_schur`), with one step of iterative refinement: x (n,), lam[:k]."""
    n = H.shape[0]
    for i in range(k):
        t = -hb[W[i]]
        for j in range(n):
            t -= HiA[i, j] * gb[j]
        lam[i] = t
    _solve(L, k, lam)
    for j in range(n):
        t = -hg[j]
        for i in range(k):
            t -= HiA[i, j] * lam[i]
        x[j] = t
    for j in range(n):                  # r1 = -g - Hx - A'lam, r2 = b - Ax
        t = -gb[j]
        for q in range(n):
            t -= H[j, q] * x[q]
        for i in range(k):
            t -= Gb[W[i], j] * lam[i]
        r1[j] = t
    for i in range(k):
        row = Gb[W[i]]
        t = 0.0
        ax = 0.0
        for j in range(n):
            t += HiA[i, j] * r1[j]
            ax += row[j] * x[j]
        dlam[i] = t - (hb[W[i]] - ax)
    _solve(L, k, dlam)
    for j in range(n):
        t = 0.0
        for q in range(n):
            t += Hinv[j, q] * r1[q]
        for i in range(k):
            t -= HiA[i, j] * dlam[i]
        x[j] += t
    for i in range(k):
        lam[i] += dlam[i]


@njit(cache=True, nogil=True)
def _drop(W: np.ndarray, lam: np.ndarray, HiA: np.ndarray, k: int, i: int) -> int:
    """Working row i leaves (the later ones, their multipliers and HiA rows move up)."""
    n = HiA.shape[1]
    for c in range(i, k - 1):
        W[c] = W[c + 1]
        lam[c] = lam[c + 1]
        for j in range(n):
            HiA[c, j] = HiA[c + 1, j]
    return k - 1


@njit(cache=True, nogil=True)
def scratch(n: int, m: int):
    """The work arrays of :func:`qp_one` for n variables and up to m rows."""
    return (np.empty(n + 1, dtype=np.int64), np.empty((n + 1, n)), np.empty((n + 1, n + 1)), np.empty((n + 1, n + 1)),
            np.empty(n + 1), np.empty(n + 1), np.empty(n + 1), np.empty(n), np.empty(n), np.empty(n), np.empty(n),
            np.empty(n), np.empty(m))


@njit(cache=True, nogil=True)
def qp_one(H: np.ndarray, Hinv: np.ndarray, gb: np.ndarray, Gb: np.ndarray, hb: np.ndarray, guess_b: np.ndarray,
           tol: float, dual_growth: float, stationarity_rel: float, max_rounds: int, work, x_out: np.ndarray,
           w_out: np.ndarray):
    """One member's QP of :func:`solve_batch` (module docstring): g (n,), G (m, n), h (m,), the guessed
    working rows (k,); ``work`` from :func:`scratch` (n, >= m).  Writes x (zero unless accepted)
    and the working rows (-1 padded) into x_out (n,) and w_out (n,); returns (accepted, steps)."""
    W, HiA, S, L, lam, du, dlam, hg, hn, dz, x, r1, res = work
    m, n = Gb.shape
    accepted = False
    ag = 0.0
    for j in range(n):
        ag = max(ag, abs(gb[j]))
    ah = 0.0
    for i in range(m):
        ah = max(ah, abs(hb[i]))
    tol_p = tol * (1.0 + ah)
    tol_d = tol * (1.0 + dual_growth * ag)
    tol_s = tol + stationarity_rel * ag
    for j in range(n):                      # H^-1 g
        t = 0.0
        for q in range(n):
            t += Hinv[j, q] * gb[q]
        hg[j] = t
    k = 0
    for c in range(guess_b.shape[0]):
        q = guess_b[c]
        if q < 0 or q >= m or k >= n:
            continue
        seen = False
        for c2 in range(k):
            if W[c2] == q:
                seen = True
        if not seen:
            W[k] = q
            _hia(Gb, Hinv, q, HiA, k)
            k += 1
    steps = 0
    failed = False
    # a dual-feasible start: the guessed rows, dependent ones and negative multipliers dropped
    while True:
        steps += 1
        bad = _schur(Gb, W, k, HiA, S, L)
        if bad >= 0:
            k = _drop(W, lam, HiA, k, bad)
            continue
        _kkt(H, Hinv, gb, Gb, hb, W, k, HiA, L, hg, x, lam, r1, dlam)
        lmin, imin = 0.0, -1
        for i in range(k):
            if lam[i] < lmin:
                lmin, imin = lam[i], i
        if lmin < 0.0:
            k = _drop(W, lam, HiA, k, imin)
            continue
        break
    while not failed:
        # the most violated row
        rmax, pv = -np.inf, -1
        for i in range(m):
            row = Gb[i]
            t = -hb[i]
            for j in range(n):
                t += row[j] * x[j]
            res[i] = t
            if t > rmax:
                rmax, pv = t, i
        if rmax <= tol_p:
            break
        if steps >= max_rounds:
            failed = True
            break
        npv = Gb[pv]
        for j in range(n):
            t = 0.0
            for q in range(n):
                t += Hinv[j, q] * npv[q]
            hn[j] = t
        nhn = 0.0
        for j in range(n):
            nhn += npv[j] * hn[j]
        tp = 0.0
        while True:                         # steps taking row pv in
            steps += 1
            if steps > max_rounds:
                failed = True
                break
            if k:
                if _schur(Gb, W, k, HiA, S, L) >= 0:
                    failed = True
                    break
                for i in range(k):
                    t = 0.0
                    for j in range(n):
                        t -= HiA[i, j] * npv[j]
                    du[i] = t
                _solve(L, k, du)
            for j in range(n):
                t = -hn[j]
                for i in range(k):
                    t -= HiA[i, j] * du[i]
                dz[j] = t
            ndz = 0.0
            viol = -hb[pv]
            for j in range(n):
                ndz += npv[j] * dz[j]
                viol += npv[j] * x[j]
            tf = np.inf
            if -ndz > 1e-12 * nhn:
                tf = max(viol, 0.0) / -ndz
            td, jd = np.inf, -1
            for i in range(k):
                if du[i] < 0.0:
                    ti = -lam[i] / du[i]
                    if ti < td:
                        td, jd = ti, i
            if tf == np.inf and td == np.inf:
                failed = True               # the rows are infeasible
                break
            t = min(tf, td)
            for j in range(n):
                x[j] += t * dz[j]
            for i in range(k):
                lam[i] += t * du[i]
            tp += t
            if td < tf:                     # partial step: a working row leaves
                k = _drop(W, lam, HiA, k, jd)
                continue
            W[k] = pv                       # full step: row pv joins
            _hia(Gb, Hinv, pv, HiA, k)
            lam[k] = tp
            k += 1
            break
        if failed:
            break
        if k > n or _schur(Gb, W, k, HiA, S, L) >= 0:
            failed = True
            break
        _kkt(H, Hinv, gb, Gb, hb, W, k, HiA, L, hg, x, lam, r1, dlam)
    if not failed:
        good = True
        for i in range(k):
            if lam[i] < -tol_d:
                good = False
        for i in range(m):                  # feasibility (the residuals of the last scan, at this x)
            if not res[i] <= tol_p:
                good = False
        for c in range(k):                  # the working rows with equality
            if abs(res[W[c]]) > tol_p:
                good = False
        for j in range(n):                  # stationarity H x + g + A' lam = 0, x finite
            t = gb[j]
            for q in range(n):
                t += H[j, q] * x[q]
            for i in range(k):
                t += Gb[W[i], j] * lam[i]
            if not abs(t) <= tol_s or not np.isfinite(x[j]):
                good = False
        if good:
            accepted = True
            for j in range(n):
                x_out[j] = x[j]
    for i in range(min(k, n)):              # the working rows (a warm start also where not accepted)
        w_out[i] = W[i]
    return accepted, steps


@njit(cache=True, nogil=True)
def solve_batch(H: np.ndarray, Hinv: np.ndarray, g: np.ndarray, G: np.ndarray, h: np.ndarray, guess: np.ndarray,
                tol: float, dual_growth: float, stationarity_rel: float, max_rounds: int):
    """The QPs of B members (module docstring): H, Hinv (n, n); g (B, n); G (B, m, n); h (B, m);
    guess (B, k) guessed working rows (-1: none; repeated or out-of-range entries ignored).

    Returns x (B, n) (zero where not accepted), the working rows (B, n) (-1 padded), accepted (B,)
    and the steps taken (B,) (KKT solves and dual steps)."""
    B, m, n = G.shape
    x_out = np.zeros((B, n))
    w_out = np.full((B, n), -1, dtype=np.int64)
    ok = np.zeros(B, dtype=np.bool_)
    its = np.zeros(B, dtype=np.int64)
    work = scratch(n, m)
    for b in range(B):
        ok[b], its[b] = qp_one(H, Hinv, g[b], G[b], h[b], guess[b], tol, dual_growth, stationarity_rel, max_rounds,
                               work, x_out[b], w_out[b])
    return x_out, w_out, ok, its


@njit(cache=True, nogil=True)
def window_rows(T: np.ndarray, a: np.ndarray, n: int, G0: np.ndarray, inv_sc: np.ndarray, rot: np.ndarray,
                rot_pos: np.ndarray, fix: np.ndarray, cap: np.ndarray, rdt: np.ndarray, astern: np.ndarray,
                half_w: np.ndarray, arc_key: np.ndarray, arc_first: np.ndarray, arc_last: np.ndarray,
                arc_off: np.ndarray, arc_start: np.ndarray, arc_width: np.ndarray, arc_full: np.ndarray,
                arc_fmin: np.ndarray, arc_fmax: np.ndarray, arc_code: np.ndarray, rot_rows: np.ndarray,
                row_dev: np.ndarray, phix: np.ndarray, phiy: np.ndarray, hfac: np.ndarray, lower: np.ndarray,
                flat: np.ndarray, f_cap: np.ndarray, f_rev: np.ndarray, f_rdt: np.ndarray, f_etaf: np.ndarray,
                f_etar: np.ndarray, f_hi: np.ndarray, f_lo: np.ndarray, nvar: int):
    """The rows of :meth:`dpdesign.allocation.thrust_batch_rows.BatchRows.rows` (the arrays of its
    plan, :class:`~dpdesign.allocation.thrust_batch_rows.BatchPlan`) for the members' previous
    thrusts T (B, p) and angles a (B, p), member by member: each rotatable device's rate window
    inside one forward arc (its cached template rotated by the previous angle, the radius and the
    lower bound of the thrust-rate window), each fixed device's interval.  Returns which members
    take these rows (B,), G (B, m, n), h (B, m) normalised, the piece codes (B, nvar) and where a
    rotatable device has no lower bound (B, nrot)."""
    B = T.shape[0]
    m = inv_sc.shape[0]
    nrot = rot.shape[0]
    R = rot_rows.shape[0]
    G = np.empty((B, m * n))
    h = np.empty((B, m))
    codes = np.zeros((B, nvar), dtype=np.int64)
    nolo = np.zeros((B, nrot), dtype=np.bool_)
    fast = np.ones(B, dtype=np.bool_)
    radius = np.empty(nrot)
    low = np.empty(nrot)
    has_lo = np.empty(nrot, dtype=np.bool_)
    cq = np.empty(nrot)
    sq = np.empty(nrot)
    deg = np.pi / 180.0
    for b in range(B):
        Gb = G[b]
        hb = h[b]
        for e in range(m * n):
            Gb[e] = G0[e]
        for q in range(nrot):
            tp = T[b, rot[q]]
            ap = a[b, rot[q]]
            t_hi = min(cap[q], tp + rdt[q])
            lo = (ap - half_w[q]) % 360.0
            j = np.searchsorted(arc_key, lo + arc_off[q], side="right") - 1
            j = arc_last[q] if j < arc_first[q] else min(j, arc_last[q])
            inside = arc_full[j] or ((lo - arc_start[j]) % 360.0) <= arc_width[j] - 2.0 * half_w[q]
            t_lo = tp - rdt[q]
            radius[q] = arc_fmin[j] * t_hi
            low[q] = arc_fmax[j] * t_lo if t_lo > 0.0 else 0.0
            has_lo[q] = low[q] > 0.0
            okq = tp >= 0.0 and t_hi > 0.0 and inside and not (has_lo[q] and radius[q] < low[q] * (1.0 + 1e-12))
            if astern[q] and rdt[q] - tp > 0.0:
                okq = False
            if not okq:
                fast[b] = False
            pr = ap * deg
            cq[q] = np.cos(pr)
            sq[q] = np.sin(pr)
            codes[b, rot_pos[q]] = arc_code[j]
            nolo[b, q] = not has_lo[q]
        for r in range(R):
            q = row_dev[r]
            gx = phix[r] * cq[q] - phiy[r] * sq[q]
            gy = phix[r] * sq[q] + phiy[r] * cq[q]
            hr = radius[q] * hfac[r]
            if r == lower[q]:
                if has_lo[q]:
                    hr = -low[q]
                else:
                    gx = 0.0
                    gy = 0.0
                    hr = 1.0
            Gb[flat[r]] = gx
            Gb[flat[R + r]] = gy
            hb[rot_rows[r]] = hr
        for q in range(fix.shape[0]):
            tp = T[b, fix[q]]
            t_lo = max(-f_rev[q], tp - f_rdt[q])
            t_hi = min(f_cap[q], tp + f_rdt[q])
            if t_lo > t_hi:               # the previous thrust outside the (reduced) range: towards it
                tc = min(max(tp, -f_rev[q]), f_cap[q])
                t_lo = tc
                t_hi = tc
            hb[f_hi[q]] = f_etaf[q] * t_hi if t_hi >= 0 else f_etar[q] * t_hi
            hb[f_lo[q]] = -(f_etaf[q] * t_lo if t_lo >= 0 else f_etar[q] * t_lo)
        for i in range(m):
            hb[i] *= inv_sc[i]
    return fast, G.reshape(B, m, n), h, codes, nolo


@njit(cache=True, nogil=True)
def _wrap180(x: float) -> float:
    return (x + 180.0) % 360.0 - 180.0


@njit(cache=True, nogil=True)
def set_points(v_all: np.ndarray, v_free: np.ndarray, has_free: bool, modes: np.ndarray, T_prev: np.ndarray,
               a_prev: np.ndarray, tau_c: np.ndarray, var: np.ndarray, avail: np.ndarray, stk: np.ndarray,
               f_stuck: np.ndarray, dt: float, rot: np.ndarray, fix: np.ndarray, sc_rot: np.ndarray,
               cap_rot: np.ndarray, trate_rot: np.ndarray, rate_rot: np.ndarray, lx_rot: np.ndarray,
               ly_rot: np.ndarray, eff_rot: np.ndarray, tab_x: np.ndarray, tab_f: np.ndarray, tab_off: np.ndarray,
               part_of: np.ndarray, sec_lo: np.ndarray, sec_hi: np.ndarray, sc_fix: np.ndarray,
               dir_fix: np.ndarray, etaf_fix: np.ndarray, etar_fix: np.ndarray, c_fix: np.ndarray,
               s_fix: np.ndarray, tau_mat: np.ndarray, S: np.ndarray, slack_w: np.ndarray, zero_tol: float,
               met_tol: float, turn_fraction: float, cos_turn: float):
    """The batched set-points of :class:`dpdesign.allocation.thrust_setpoints.SetpointFinisher`
    member by member (the arithmetic of the scalar
    :meth:`~dpdesign.allocation.thrust_member.MemberSolver.finish`): thrust before losses
    |f| / eta(direction) and pod angle per device from the normalised QP solution ``v_all`` (B, 2p),
    the forces' (7.11) sum and the slack, then the pods that turn round while the demand is not
    met (stopping where they push the wrong way at low thrust) and the idle pods steered towards
    the descent direction of the cost for their force, one step at their azimuth rate, the
    allowed way round their pod range.  ``var``, ``avail``, ``stk`` (B, p): working with
    variables, available, stuck; ``f_stuck`` (B, p, 2) the stuck devices' held forces; rotatable
    device q's efficiency table is ``tab_x/tab_f[tab_off[q]:tab_off[q + 1]]`` (empty: its constant
    efficiency), its allowed sectors ``sec_lo/sec_hi[:, part_of[q]]`` (part_of -1: fully
    rotatable).  Returns T (B, p), alpha (B, p) deg, f (B, p, 2) N, tau (B, 3), slack (B, 3),
    saturated (B,), stopped (B,)."""
    B, p = T_prev.shape
    nrot = rot.shape[0]
    T = np.zeros((B, p))
    alpha = a_prev.copy()
    f = f_stuck.copy()
    tau = np.zeros((B, 3))
    slack = np.zeros((B, 3))
    saturated = np.zeros(B, dtype=np.bool_)
    stopped = np.zeros(B, dtype=np.bool_)
    fxq = np.empty(nrot)
    fyq = np.empty(nrot)
    magq = np.empty(nrot)
    zeroq = np.empty(nrot, dtype=np.bool_)
    idleq = np.empty(nrot, dtype=np.bool_)
    deg = 180.0 / np.pi
    for b in range(B):
        for i in range(p):
            if stk[b, i]:
                T[b, i] = T_prev[b, i]
        for q in range(nrot):
            i = rot[q]
            sc = sc_rot[q]
            fx = sc * v_all[b, 2 * i]
            fy = sc * v_all[b, 2 * i + 1]
            mag = np.hypot(fx, fy)
            direc = np.arctan2(fy, fx) * deg
            zero = mag <= zero_tol * sc
            o0, o1 = tab_off[q], tab_off[q + 1]
            eta = eff_rot[q] * np.interp(direc % 360.0, tab_x[o0:o1], tab_f[o0:o1]) if o1 > o0 else eff_rot[q]
            eta = max(eta, 1e-300)
            if zero:
                t = 0.0
                a_new = a_prev[b, i]
                fx = 0.0
                fy = 0.0
                mag = 0.0
            elif modes[b, i] < 0:
                t = -mag / eta
                a_new = direc - 180.0
            else:
                t = mag / eta
                a_new = direc
            a_new = _wrap180(a_new)
            fxq[q] = fx
            fyq[q] = fy
            magq[q] = mag
            zeroq[q] = zero
            idleq[q] = var[b, i] and zero
            if var[b, i]:
                T[b, i] = t
                alpha[b, i] = a_new
                f[b, i, 0] = fx
                f[b, i, 1] = fy
        for q in range(fix.shape[0]):
            i = fix[q]
            sc = sc_fix[q]
            alpha[b, i] = dir_fix[q]
            fa = sc * v_all[b, 2 * i]
            zero = abs(fa) <= zero_tol * sc
            t = fa / etaf_fix[q] if fa >= 0 else fa / etar_fix[q]
            if zero:
                t = 0.0
                fa = 0.0
            if var[b, i]:
                T[b, i] = t
                f[b, i, 0] = fa * c_fix[q]
                f[b, i, 1] = fa * s_fix[q]
        for i in range(p):
            if not avail[b, i]:
                f[b, i, 0] = 0.0
                f[b, i, 1] = 0.0
                T[b, i] = 0.0
        sat = _tau_slack(f, b, tau_c, tau_mat, S, met_tol, tau, slack)
        if nrot:
            stop_any = False
            cand = np.zeros(nrot, dtype=np.bool_)
            target = np.zeros(nrot)
            if has_free:              # pods that do not help where they point turn round
                for q in range(nrot):
                    i = rot[q]
                    sc = sc_rot[q]
                    px = sc * v_free[b, 2 * i]
                    py = sc * v_free[b, 2 * i + 1]
                    pm = np.hypot(px, py)
                    wrong = (not zeroq[q] and magq[q] <= turn_fraction * cap_rot[q]
                             and fxq[q] * px + fyq[q] * py < cos_turn * magq[q] * pm
                             and abs(T_prev[b, i]) <= trate_rot[q] * dt and sat)
                    c = (zeroq[q] or wrong) and pm > zero_tol * sc and var[b, i]
                    cand[q] = c
                    target[q] = np.arctan2(py, px) * deg
                    if c and wrong:
                        T[b, i] = 0.0
                        f[b, i, 0] = 0.0
                        f[b, i, 1] = 0.0
                        stop_any = True
            if stop_any:
                stopped[b] = True
                sat = _tau_slack(f, b, tau_c, tau_mat, S, met_tol, tau, slack)
            if sat:                   # idle pods towards the descent direction of the cost
                sq0 = slack[b, 0] * slack_w[0]
                sq1 = slack[b, 1] * slack_w[1]
                sq2 = slack[b, 2] * slack_w[2]
                for q in range(nrot):
                    if idleq[q]:
                        gx = sq0 - ly_rot[q] * sq2
                        gy = sq1 + lx_rot[q] * sq2
                        if np.hypot(gx, gy) > 0:
                            target[q] = np.arctan2(gy, gx) * deg
                            cand[q] = True
            for q in range(nrot):
                if cand[q]:
                    alpha[b, rot[q]] = _towards(a_prev[b, rot[q]], target[q], rate_rot[q] * dt, part_of[q],
                                                sec_lo, sec_hi)
        saturated[b] = sat
    return T, alpha, f, tau, slack, saturated, stopped


@njit(cache=True, nogil=True)
def _tau_slack(f, b, tau_c, tau_mat, S, met_tol, tau, slack) -> bool:
    """tau[b] = the (7.11) sum of member b's forces, slack[b] = tau_c[b] - tau[b]; whether the
    slack exceeds ``met_tol`` of S in any direction."""
    p = f.shape[1]
    sat = False
    for c in range(3):
        t = 0.0
        for i in range(p):
            t += f[b, i, 0] * tau_mat[2 * i, c] + f[b, i, 1] * tau_mat[2 * i + 1, c]
        tau[b, c] = t
        slack[b, c] = tau_c[b, c] - t
        if abs(slack[b, c]) / S[c] > met_tol:
            sat = True
    return sat


@njit(cache=True, nogil=True)
def _towards(ap: float, tg: float, dd: float, part: int, sec_lo: np.ndarray, sec_hi: np.ndarray) -> float:
    """The pod angle one step from ``ap`` towards ``tg`` (deg) at most ``dd``: the shorter way when
    fully rotatable (``part`` -1), else inside the allowed sector it is in (never through a
    forbidden one; a target outside the sector: its nearer end)."""
    if part < 0:
        e = _wrap180(tg - ap)
        return _wrap180(ap + min(max(e, -dd), dd))
    out = ap
    for j in range(sec_lo.shape[0]):
        lo, hi = sec_lo[j, part], sec_hi[j, part]
        rel = (ap - lo) % 360.0
        if rel <= hi - lo:
            s = lo + rel
            t = lo + (tg - lo) % 360.0
            if t > hi:
                t = hi if t - hi < lo + 360.0 - t else lo
            out = _wrap180(s + min(max(t - s, -dd), dd))
    return out


@njit(cache=True, nogil=True)
def warm_guess(guess: np.ndarray, pieces: np.ndarray, codes: np.ndarray, m: int, has_nolo: bool,
               lower_rows: np.ndarray, lower_dev: np.ndarray, nolo: np.ndarray) -> np.ndarray:
    """The previous step's active rows (B, k) as this step's guess: kept where every device's piece
    is the previous one (``pieces`` = ``codes``, (B, nvar)) and the row exists (< m), else none;
    a rate-limited rotatable device's lower-bound row ``lower_rows[l]`` that is now the zero row
    (``nolo[:, lower_dev[l]]``: its thrust fell to within the rate window of zero) replaced by the
    device's other side (the rows two and one before it: both sides active, the device at zero
    force, the usual next step of a thrust lowered at its rate limit while the pod turns), or
    dropped when no side or both are guessed.  Only a guess: the QP's test decides."""
    B, k = guess.shape
    out = np.full((B, k), -1, dtype=np.int64)
    for b in range(B):
        same = True
        for c in range(pieces.shape[1]):
            if pieces[b, c] != codes[b, c]:
                same = False
        if not same:
            continue
        for c in range(k):
            q = guess[b, c]
            out[b, c] = q if q < m else -1
        if not has_nolo:
            continue
        for li in range(lower_rows.shape[0]):
            Lr = lower_rows[li]
            if not nolo[b, lower_dev[li]]:
                continue
            inL = inS = inE = False
            for c in range(k):
                inL |= out[b, c] == Lr
                inS |= out[b, c] == Lr - 2
                inE |= out[b, c] == Lr - 1
            if not inL:
                continue
            rep = Lr - 1 if (inS and not inE) else (Lr - 2 if (inE and not inS) else -1)
            for c in range(k):
                if out[b, c] == Lr:
                    out[b, c] = rep
    return out


@njit(cache=True, nogil=True)
def objective(H: np.ndarray, x: np.ndarray, g: np.ndarray) -> float:
    """The QP's objective ``1/2 x'Hx + g'x`` of one point x (n,)."""
    n = x.shape[0]
    t = 0.0
    for i in range(n):
        hx = 0.0
        for j in range(n):
            hx += H[i, j] * x[j]
        t += (0.5 * hx + g[i]) * x[i]
    return t


@njit(cache=True, nogil=True)
def qp_costs(x: np.ndarray, g: np.ndarray, H: np.ndarray, tau_n: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """The allocation cost of B members, ``1/2 x'Hx + g'x + tau_n' Q tau_n`` (the QP's objective plus
    the constant of the slack term), (B,)."""
    B = x.shape[0]
    out = np.empty(B)
    for b in range(B):
        t = objective(H, x[b], g[b])
        for c in range(3):
            t += tau_n[b, c] * tau_n[b, c] * Q[c]
        out[b] = t
    return out
