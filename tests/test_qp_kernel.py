"""The compiled batched QP of the thrust allocation (dpdesign.allocation.qp_kernel.solve_batch)
against independent solvers: DAQP's optimum on random strictly convex QPs shaped like the
allocation's (8 variables, 19 rows), every accepted answer re-verified by the numpy KKT test of
dense_qp (kkt_verified_batch, a different implementation), vertex optima with as many active
rows as variables, dependent rows, and infeasible rows (never accepted)."""

from __future__ import annotations

import daqp
import numpy as np
import pytest

from dpdesign.allocation.dense_qp import DUAL_GROWTH, STATIONARITY_REL, kkt_verified_batch
from dpdesign.allocation.qp_kernel import solve_batch

TOL = 1e-9


def _problems(rng, B: int, n: int = 8, m: int = 19, shift: float = 1.0):
    A = rng.normal(size=(n, n))
    H = A @ A.T + 0.5 * np.eye(n)
    G = rng.normal(size=(B, m, n))
    x_in = rng.normal(size=(B, n)) * 0.3                     # a strictly feasible point
    h = np.einsum("bmn,bn->bm", G, x_in) + rng.uniform(0.05, shift, size=(B, m))
    g = rng.normal(size=(B, n)) * 5.0                        # the unconstrained optimum far outside
    return H, np.linalg.inv(H), g, G, h


def _solve(H, Hinv, g, G, h, guess, rounds=60):
    return solve_batch(H, Hinv, np.ascontiguousarray(g), np.ascontiguousarray(G), np.ascontiguousarray(h),
                       np.ascontiguousarray(guess, dtype=np.int64), TOL, DUAL_GROWTH, STATIONARITY_REL, rounds)


def _daqp(H, g, G, h):
    m = G.shape[0]
    x, _, flag, info = daqp.solve(H, g, G, h, np.full(m, -1e30), np.zeros(m, dtype=np.intc))
    assert flag == 1
    return x, info["lam"]


def _lam_of(H, g, G, x, W):
    """Multipliers of the working rows W at x (least squares on stationarity), full length."""
    lam = np.zeros(G.shape[0])
    rows = W[W >= 0]
    if rows.size:
        lam[rows] = np.linalg.lstsq(G[rows].T, -(H @ x + g), rcond=None)[0]
    return lam


def test_cold_start_matches_daqp_and_passes_the_numpy_kkt_test():
    rng = np.random.default_rng(11)
    H, Hinv, g, G, h = _problems(rng, 300)
    x, W, ok, steps = _solve(H, Hinv, g, G, h, np.full((300, 1), -1))
    assert ok.all()
    lam = np.array([_lam_of(H, g[b], G[b], x[b], W[b]) for b in range(300)])
    assert kkt_verified_batch(H, g, G, h, x, lam, 1e-7).all()
    active = []
    for b in range(300):
        xd, ld = _daqp(H, g[b], G[b], h[b])
        assert np.abs(x[b] - xd).max() <= 1e-8 * (1.0 + np.abs(xd).max())
        active.append(int((ld > 0).sum()))
    assert max(active) >= 4 and steps.max() >= 4        # real active sets, several dual steps


def test_warm_start_from_the_optimal_rows_is_one_solve():
    rng = np.random.default_rng(12)
    H, Hinv, g, G, h = _problems(rng, 100)
    x0, W, ok, _ = _solve(H, Hinv, g, G, h, np.full((100, 1), -1))
    x1, W1, ok1, steps = _solve(H, Hinv, g, G, h, W)
    assert ok.all() and ok1.all() and (steps == 1).all()
    assert np.abs(x1 - x0).max() <= 1e-10 * (1.0 + np.abs(x0).max())
    # a wrong guess (rows that are not active) is repaired, same optimum
    x2, _, ok2, steps2 = _solve(H, Hinv, g, G, h, np.tile(np.arange(6), (100, 1)))
    assert ok2.all() and steps2.max() > 1
    assert np.abs(x2 - x0).max() <= 1e-8 * (1.0 + np.abs(x0).max())


def test_vertex_optimum_with_n_active_rows():
    # a box |x_i| <= 1 with the unconstrained optimum outside every face: the optimum is a vertex
    n = 4
    H = np.diag([1.0, 2.0, 3.0, 4.0])
    G = np.vstack((np.eye(n), -np.eye(n)))[None]
    h = np.ones((1, 2 * n))
    g = np.array([[-10.0, 10.0, -10.0, 10.0]])
    x, W, ok, _ = _solve(H, np.linalg.inv(H), g, G, h, np.full((1, 1), -1))
    assert ok[0] and np.allclose(x[0], [1.0, -1.0, 1.0, -1.0], atol=1e-12)
    assert sorted(W[0].tolist()) == [0, 2, 5, 7]


def test_dependent_rows_are_resolved_or_declined_never_wrong():
    # x1 <= 1 twice and -x1 <= -1 (x1 = 1 from both sides), the optimum pushing x1 beyond 1
    H = np.eye(2)
    G = np.array([[[1.0, 0.0], [1.0, 0.0], [-1.0, 0.0], [0.0, 1.0]]])
    h = np.array([[1.0, 1.0, -1.0, 5.0]])
    g = np.array([[-3.0, 0.0]])
    for guess in ([-1], [0, 1, 2], [2], [1, 0]):
        x, W, ok, _ = _solve(H, np.eye(2), g, G, h, np.array([guess]))
        assert ok[0] and np.allclose(x[0], [1.0, 0.0], atol=1e-12)


@pytest.mark.parametrize("guess", [[-1], [0], [0, 1]])
def test_infeasible_rows_are_never_accepted(guess):
    H = np.eye(2)
    G = np.array([[[1.0, 0.0], [-1.0, 0.0]]])
    h = np.array([[-1.0, -1.0]])                 # x1 <= -1 and x1 >= 1
    x, _, ok, _ = _solve(H, np.eye(2), np.array([[0.5, 0.0]]), G, h, np.array([guess]))
    assert not ok[0] and not x.any()


def test_step_limit_declines():
    rng = np.random.default_rng(13)
    H, Hinv, g, G, h = _problems(rng, 50)
    _, _, ok_full, steps = _solve(H, Hinv, g, G, h, np.full((50, 1), -1))
    _, _, ok_cut, _ = _solve(H, Hinv, g, G, h, np.full((50, 1), -1), rounds=2)
    assert ok_full.all() and not ok_cut[steps > 2].any()
