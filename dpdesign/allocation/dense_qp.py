"""Small dense strictly convex QP ``min 1/2 x'Hx + g'x s.t. G x <= h`` for the per-step thrust
allocation (7.7) over the polygonal domains of :mod:`dpdesign.allocation.domains`.

* :func:`solve_qp`: primal active-set method (Nocedal & Wright, Alg. 16.3) from a feasible point,
  optionally first trying a guessed active set (the previous step's, warm start): the
  equality-constrained KKT system of the guess is solved once and accepted when the point is
  primal feasible and the multipliers are non-negative (then it is the unique optimum, H > 0).
* :func:`daqp_raw_batch` and :func:`kkt_verified_batch`: DAQP on B problems member by member and the
  KKT test of B answers at once (the batched path's fall-back for the members its compiled solve,
  :mod:`dpdesign.allocation.qp_kernel`, does not accept).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class QPSolution:
    """x: optimum; active: indices of the rows in the final working set; lam: their multipliers;
    iterations: KKT solves; converged: the KKT conditions hold to the tolerances."""

    x: np.ndarray
    active: np.ndarray
    lam: np.ndarray
    iterations: int
    converged: bool


def _kkt(H: np.ndarray, g: np.ndarray, A: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n, k = H.shape[0], A.shape[0]
    if k == 0:
        return np.linalg.solve(H, -g), np.zeros(0)
    K = np.zeros((n + k, n + k))
    K[:n, :n] = H
    K[:n, n:] = A.T
    K[n:, :n] = A
    sol = np.linalg.solve(K, np.concatenate((-g, b)))
    return sol[:n], sol[n:]


def kkt_point(H: np.ndarray, g: np.ndarray, A: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """x and multipliers of ``min 1/2 x'Hx + g'x s.t. A x = b`` (raises LinAlgError if singular)."""
    return _kkt(H, g, A, b)


#: The dual tolerance grows with |g| only by this factor: the Hessian of the allocation QP is
#: ill-conditioned (slack weights ~1e8 against power weights ~1), so a multiplier error e moves the
#: optimum by up to e / lambda_min(H) ~ e / 2 in the weakly curved (power) directions although the
#: multipliers themselves are ~|g| ~ 1e7: the tolerance must stay near absolute.
DUAL_GROWTH = 1e-5


#: Stationarity residuals |H x + g + G' lam| of a correct answer are rounding errors of about
#: 6e-14 |g| (measured); the test allows STATIONARITY_REL |g| (plus tol).
STATIONARITY_REL = 3e-13


def tolerances(g: np.ndarray, h: np.ndarray, tol: float) -> tuple[float, float]:
    """Primal and dual tolerances of the KKT tests: ``tol (1 + |h|)`` and
    ``tol (1 + DUAL_GROWTH |g|)`` (max norms)."""
    hm = float(max(h.max(initial=0.0), -h.min(initial=0.0)))
    gm = float(max(g.max(initial=0.0), -g.min(initial=0.0)))
    return tol * (1.0 + hm), tol * (1.0 + DUAL_GROWTH * gm)


def stationarity_tolerance(g: np.ndarray, tol: float) -> float:
    """Tolerance of the stationarity residual: ``tol + STATIONARITY_REL |g|``."""
    return tol + STATIONARITY_REL * float(np.abs(g).max(initial=0.0))


def solve_qp(H: np.ndarray, g: np.ndarray, G: np.ndarray, h: np.ndarray, x0: np.ndarray,
             guess: np.ndarray | None = None, tol: float = 1e-9, max_iter: int = 200) -> QPSolution:
    """Solve the QP (module docstring).  ``x0`` must be feasible; ``guess``: row indices of a
    guessed active set (tried first).  Inputs are not modified."""
    tol_p, tol_d = tolerances(g, h, tol)
    its = 0
    if guess is not None:
        guess = np.asarray(guess, dtype=int)
        guess = guess[(guess >= 0) & (guess < G.shape[0])]
        try:
            its += 1
            x, lam = _kkt(H, g, G[guess], h[guess])
            if np.all(lam >= -tol_d) and np.all(G @ x <= h + tol_p):
                return QPSolution(x, guess, lam, its, True)
        except np.linalg.LinAlgError:
            pass
    x = np.array(x0, dtype=float)
    W: list[int] = []
    lam = np.zeros(0)
    for _ in range(max_iter):
        its += 1
        try:
            xe, lam = _kkt(H, g, G[W], h[W])
        except np.linalg.LinAlgError:
            break
        p = xe - x
        if np.abs(p).max() <= 1e-12 * (1.0 + np.abs(x).max()):
            x = xe
            if not W or lam.min() >= -tol_d:
                ok = bool(np.all(G @ x <= h + tol_p))
                return QPSolution(x, np.asarray(W, dtype=int), lam, its, ok)
            W.pop(int(np.argmin(lam)))
            continue
        Gp = G @ p
        slack = np.maximum(h - G @ x, 0.0)
        cand = Gp > 1e-14
        if W:
            cand[W] = False
        alpha, block = 1.0, -1
        if cand.any():
            idx = np.flatnonzero(cand)
            ratios = slack[idx] / Gp[idx]
            j = int(np.argmin(ratios))
            if ratios[j] < 1.0:
                alpha, block = float(ratios[j]), int(idx[j])
        x = x + alpha * p
        if block >= 0:
            W.append(block)
    return QPSolution(x, np.asarray(W, dtype=int), lam, its, False)


def daqp_available() -> bool:
    """Whether the compiled dual active-set solver DAQP (``pip install daqp``) is importable."""
    try:
        import daqp  # noqa: F401
    except ImportError:
        return False
    return True


_LOWER: dict[int, np.ndarray] = {}
_MAX = np.maximum.reduce
_MIN = np.minimum.reduce


def solve_qp_daqp(H: np.ndarray, g: np.ndarray, G: np.ndarray, h: np.ndarray,
                  guess: np.ndarray | None = None, tol: float = 1e-9) -> QPSolution:
    """Solve the QP with DAQP (dual active-set, C), warm-started from ``guess`` (rows marked
    active), and verify its answer here (:func:`kkt_verified`: primal feasibility, complementarity,
    non-negative multipliers and stationarity ``H x + g + G' lam = 0``); an answer that fails is
    re-solved on DAQP's active set with one refinement step and tested again.  The warm-start marks
    are set in a Python list (one array for DAQP); the active set is found once and shared with the
    KKT test (:func:`_kkt_check`)."""
    solve = _daqp_solve or _load_daqp()
    m = G.shape[0]
    sense_l = [0] * m
    if guess is not None:
        for j in guess.tolist():
            if 0 <= j < m:
                sense_l[j] = 1
    sense = np.array(sense_l, dtype=np.intc)
    lower = _LOWER.get(m)
    if lower is None:
        lower = _LOWER[m] = np.full(m, -1e30)
    x, _, flag, info = solve(H, g, G, h, lower, sense)
    lam = info["lam"]
    act = (lam > 0.0).nonzero()[0]       # (np.flatnonzero: the same, a Python wrapper costing more)
    if flag != 1:
        ok = False
    elif m and g.size:
        ok = _kkt_check(H, g, G, h, x, lam, act.tolist(), tol)    # kkt_verified, the active set found once
    else:
        ok = kkt_verified(H, g, G, h, x, lam, tol)
    if not ok and flag == 1:
        # DAQP's answer is at the rounding floor of its own factorisation: re-solve the KKT system on
        # its active set here (with one refinement step) and test again
        try:
            x, la = _kkt(H, g, G[act], h[act])
            r = -g - H @ x - G[act].T @ la
            dx, dl = _kkt(H, -r, G[act], np.zeros(act.size))
            x, la = x + dx, la + dl
            lam = np.zeros(m)
            lam[act] = la
            ok = kkt_verified(H, g, G, h, x, lam, tol)
            return QPSolution(x, act, la, int(info["iterations"]) + 2, bool(ok))
        except np.linalg.LinAlgError:
            pass
    return QPSolution(x, act, lam[act], int(info["iterations"]), bool(ok))


_daqp_solve = None


def _load_daqp():
    """daqp.solve, imported on first use (daqp is optional) and kept."""
    global _daqp_solve
    import daqp

    _daqp_solve = daqp.solve
    return _daqp_solve


def kkt_verified(H: np.ndarray, g: np.ndarray, G: np.ndarray, h: np.ndarray, x: np.ndarray, lam: np.ndarray,
                 tol: float = 1e-9) -> bool:
    """Whether (x, lam) (lam: one multiplier per row of G) satisfies the KKT conditions of the QP to
    the tolerances of :func:`tolerances` and :func:`stationarity_tolerance`: ``G x <= h``,
    ``G_i x = h_i`` where ``lam_i > 0``, ``lam >= 0``, ``H x + g + G' lam = 0`` (then x is the unique
    optimum, H > 0), all in float64.  Three matrix-vector products (``ndarray.dot``: the same BLAS
    call as ``@`` without its dispatch cost); the tests on the residuals run over Python floats
    (cheaper than numpy reductions on arrays of 10-30 entries); a non-finite x or lam fails (the
    stationarity residual is then not finite)."""
    if G.shape[0] == 0 or g.size == 0:
        return bool(np.abs(H @ x + g).max(initial=0.0) <= tol + STATIONARITY_REL * np.abs(g).max(initial=0.0))
    return _kkt_check(H, g, G, h, x, lam, (lam > 0.0).nonzero()[0].tolist(), tol)


def _kkt_check(H, g, G, h, x, lam, act: list[int], tol: float) -> bool:
    """:func:`kkt_verified` of a QP with rows and variables; ``act``: the rows with ``lam > 0``
    (complementarity is tested on these only)."""
    gl = g.tolist()
    hl = h.tolist()
    ag = max(max(gl), -min(gl))
    tol_p = tol * (1.0 + max(max(hl), -min(hl)))
    r = G.dot(x)
    r -= h
    rl = r.tolist()
    ll = lam.tolist()
    if max(rl) > tol_p or min(ll) < -tol * (1.0 + DUAL_GROWTH * ag):
        return False
    for j in act:                       # complementarity on the rows with lam > 0
        if rl[j] < -tol_p:
            return False
    st = H.dot(x)
    st += g
    st += lam.dot(G)
    sl = st.tolist()
    if not math.isfinite(sum(sl) + sum(rl) + sum(ll)):     # NaN / inf (Python's max skips a NaN)
        return False
    return max(max(sl), -min(sl)) <= tol + STATIONARITY_REL * ag


def daqp_raw_batch(H: np.ndarray, g: np.ndarray, G: np.ndarray, h: np.ndarray, guess: np.ndarray):
    """DAQP on B QPs sharing H, member by member, unverified (verify with :func:`kkt_verified_batch`):
    g (B, n), G (B, M, n), h (B, M), guess (B, k) rows marked active (-1: none).  Returns x (B, n),
    lam (B, M), whether DAQP reported optimal (B,), iterations (B,)."""
    import daqp

    B, M, n = G.shape
    x = np.zeros((B, n))
    lam = np.zeros((B, M))
    flag = np.zeros(B, dtype=bool)
    its = np.zeros(B, dtype=int)
    lower = _LOWER.get(M)
    if lower is None:
        lower = _LOWER[M] = np.full(M, -1e30)
    sense = np.zeros((B, M), dtype=np.intc)
    rows, cols = np.nonzero((guess >= 0) & (guess < M))
    sense[rows, guess[rows, cols]] = 1
    solve = daqp.solve
    xs, lams, fls, ns = [], [], [], []
    for gj, Gj, hj, sj in zip(g, G, h, sense):
        xj, _, fl, info = solve(H, gj, Gj, hj, lower, sj)
        xs.append(xj)
        lams.append(info["lam"])
        fls.append(fl == 1)
        ns.append(info["iterations"])
    if B:
        flag = np.array(fls, dtype=bool)
        x, lam, its = np.array(xs), np.array(lams), np.array(ns, dtype=int)
        if not flag.all():              # no answer where DAQP reported no optimum
            x[~flag], lam[~flag], its[~flag] = 0.0, 0.0, 0
    return x, lam, flag, its


def kkt_verified_batch(H: np.ndarray, g: np.ndarray, G: np.ndarray, h: np.ndarray, x: np.ndarray, lam: np.ndarray,
                       tol: float = 1e-9) -> np.ndarray:
    """:func:`kkt_verified` for B members at once (shapes of :func:`daqp_raw_batch`), (B,) bool."""
    if x.shape[0] == 0:
        return np.zeros(0, dtype=bool)
    ag = _MAX(np.abs(g), axis=1)
    r = (G @ x[:, :, None])[:, :, 0] - h
    tol_p = tol * (1.0 + _MAX(np.abs(h), axis=1))
    st = x @ H + g + (lam[:, None, :] @ G)[:, 0]
    return ((_MAX(r, axis=1) <= tol_p) & (_MIN(np.where(lam > 0.0, r, 0.0), axis=1) >= -tol_p)
            & (_MIN(lam, axis=1) >= -tol * (1.0 + DUAL_GROWTH * ag))
            & (_MAX(np.abs(st), axis=1) <= tol + STATIONARITY_REL * ag) & np.logical_and.reduce(np.isfinite(x), axis=1))
