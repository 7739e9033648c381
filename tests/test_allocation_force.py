"""Force allocation of 7.3.6 / 7.4.2 against the independent global baseline (active-set
enumeration over the convex pieces of the domain), the continuity construction
(7.45)-(7.51) and its bound, and the full round trip through (E.5)-(E.8)."""

from pathlib import Path

import numpy as np
import pytest

from dpdesign.allocation.actuators import actuator_model
from dpdesign.allocation.allocator import ThrustAllocator
from dpdesign.allocation.baseline import GlobalAllocator
from dpdesign.allocation.force import MODE_AXIS, MODE_EDGE, AllocationSettings, SectorAllocator

ROOT = Path(__file__).resolve().parents[1]
from dpdesign.files.vessel_spec import load_vessel  # noqa: E402

CS2 = load_vessel(ROOT / "specs" / "vessels" / "cybership2.yaml")
STERN = load_vessel(ROOT / "tests" / "data" / "vessel_stern_tunnel.yaml")
SCALE = np.array([1.0, 0.3, 0.2])  # N, N, N m


def _pair(vessel, alpha_deg=26.0, **kw):
    m = actuator_model(vessel)
    st = AllocationSettings(**kw)
    al = {k: np.deg2rad(alpha_deg) for k in m.sector_devices}
    return m, st, SectorAllocator(m, st, al), GlobalAllocator(m, st, al)


def _feasible(m, alloc, res):
    for cfg in alloc.configs:
        k = cfg.device
        x, y = m.columns[k]
        sel = res.device == k
        assert np.all(cfg.domain.contains(res.u[sel][:, [x, y]], 1e-12))
        # the other rudders stay at zero (7.4.2)
        for j in m.sector_devices:
            if j != k:
                assert np.all(res.u[sel][:, m.columns[j][1]] == 0)


@pytest.mark.parametrize("layout", ["inward", "symmetric"])
def test_cs2_equals_global_optimum(layout):
    """CS2, one rudder at a time: dim N(A) = 1, no continuity sector, so 7.3.6 must be
    globally optimal on the same domain (cost within 1e-9)."""
    m, st, alloc, glob = _pair(CS2, layout=layout)
    tau = np.random.default_rng(1).uniform(-1, 1, (1500, 3)) * SCALE
    r, b = alloc.allocate(tau), glob.solve(tau)
    np.testing.assert_allclose(r.tau, tau, atol=1e-14)
    assert np.max(np.abs(r.cost - b.cost)) < 1e-9
    _feasible(m, alloc, r)
    # 7.4.2 selection: the kept cost is the smaller of the two configurations
    np.testing.assert_allclose(r.cost, np.min(r.cost_per_config, axis=1), rtol=1e-13)


def test_rank2_optimal_outside_and_bounded_inside_continuity_sector():
    m, st, alloc, glob = _pair(STERN, alpha_deg=30.0, layout="symmetric", rudders=("port",))
    tau = np.random.default_rng(2).uniform(-1, 1, (2500, 3)) * SCALE
    r, b = alloc.allocate(tau), glob.solve(tau)
    _feasible(m, alloc, r)
    outside = r.f == 1.0
    inside = ~outside
    assert inside.sum() > 50 and {MODE_EDGE, MODE_AXIS} <= set(r.mode.tolist())
    assert np.max(np.abs(r.cost[outside] - b.cost[outside])) < 1e-9
    # inside: never better than the optimum, never worse than the convex combination
    # f J_opt + (1 - f) J_apex (the thesis's u_k^b = f (u*_k^b + du_k^b) is on the chord)
    assert np.all(r.cost >= b.cost - 1e-12)
    bound = r.cost_star + r.f * r.J_opt + (1 - r.f) * r.J_apex
    assert np.all(r.cost <= bound + 1e-12)
    assert np.max(r.cost[inside] - b.cost[inside]) > 1e-4  # the restoration does cost something
    # J_opt is the global extra cost |sigma|^2 (7.21): cost* + J_opt = global
    np.testing.assert_allclose(r.cost_star + r.J_opt, b.cost, atol=1e-9)


@pytest.mark.parametrize("weighting", ["tanh", "erf"])
def test_other_weightings_respect_the_bound(weighting):
    m, st, alloc, glob = _pair(STERN, alpha_deg=30.0, layout="symmetric", rudders=("port",), weighting=weighting)
    tau = np.random.default_rng(5).uniform(-1, 1, (800, 3)) * SCALE
    r, b = alloc.allocate(tau), glob.solve(tau)
    assert np.all(r.cost >= b.cost - 1e-12)
    assert np.all(r.cost <= r.cost_star + r.f * r.J_opt + (1 - r.f) * r.J_apex + 1e-12)
    g = r.gamma[np.isfinite(r.gamma)]
    fun = {"tanh": np.tanh, "erf": np.vectorize(__import__("math").erf)}[weighting]
    np.testing.assert_allclose(r.f[np.isfinite(r.gamma)], fun(2 * g / st.gamma_r), atol=1e-15)  # Fig. 7.9


def _path_ratio(fun, t0, t1, n=1501):
    path = t0 + np.linspace(0, 1, n)[:, None] * (t1 - t0)
    u = fun(path)
    return np.max(np.linalg.norm(np.diff(u, axis=0), axis=1) / np.linalg.norm(np.diff(path, axis=0), axis=1)), path


def test_continuity_across_equicost_line():
    """Random straight demand paths crossing the equicost line: |du|/|dtau| of 7.3.6 stays
    below the Lipschitz bound of the construction, the global optimum jumps."""
    m, st, alloc, glob = _pair(STERN, alpha_deg=30.0, layout="symmetric", rudders=("port",))
    L = alloc.lipschitz_bound()
    rng = np.random.default_rng(7)
    worst_ours, worst_glob, crossings = 0.0, 0.0, 0
    for _ in range(12):
        t0, t1 = rng.uniform(-1, 1, 3) * SCALE, rng.uniform(-1, 1, 3) * SCALE
        ours, path = _path_ratio(lambda p: alloc.allocate(p).u, t0, t1)
        modes = alloc.allocate(path).mode
        crossed = np.any((modes[:-1] == MODE_EDGE) & (modes[1:] == MODE_AXIS)) or \
            np.any((modes[:-1] == MODE_AXIS) & (modes[1:] == MODE_EDGE))
        if not crossed:
            continue
        crossings += 1
        theirs, _ = _path_ratio(lambda p: glob.solve(p).u, t0, t1)
        worst_ours, worst_glob = max(worst_ours, ours), max(worst_glob, theirs)
    assert crossings >= 3
    assert worst_ours <= L
    assert worst_glob > 20 * L     # a jump: the ratio grows like 1 / step length


def test_cs2_inward_is_continuous_symmetric_is_not():
    """CS2 (dim N = 1 per configuration): with inward sectors (7.4.2) the feasible set along
    the null-space line is one interval, the mapping is continuous (and optimal); with
    symmetric sectors it is two pieces and both our method and the optimum jump."""
    m, st, alloc, glob = _pair(CS2, layout="inward")
    L = alloc.lipschitz_bound()
    _, _, alloc_s, _ = _pair(CS2, layout="symmetric")
    rng = np.random.default_rng(11)
    worst, worst_s = 0.0, 0.0
    for _ in range(15):
        t0, t1 = rng.uniform(-1, 1, 3) * SCALE, rng.uniform(-1, 1, 3) * SCALE
        worst = max(worst, _path_ratio(lambda p: alloc.allocate(p).u, t0, t1)[0])
        worst_s = max(worst_s, _path_ratio(lambda p: alloc_s.allocate(p).u, t0, t1)[0])
    assert worst <= L
    assert worst_s > 20 * L


def test_joint_optimum_is_a_lower_bound():
    m, st, alloc, _ = _pair(CS2, layout="symmetric")
    joint = GlobalAllocator(m, st, {k: np.deg2rad(26.0) for k in m.sector_devices}, joint=True)
    tau = np.random.default_rng(9).uniform(-1, 1, (300, 3)) * SCALE
    r, j = alloc.allocate(tau), joint.solve(tau)
    assert np.all(r.cost >= j.cost - 1e-12)
    assert np.any(r.cost > 1.05 * j.cost)   # one rudder at a time (7.4.2) is sub-optimal here


def test_round_trip_dense_grid():
    """Attainable demands on a dense grid: forward model of the set-points = demand (1e-6 rel)."""
    alloc = ThrustAllocator(CS2)
    g = np.meshgrid(np.linspace(-2.5, 2.5, 21), np.linspace(-0.6, 0.6, 17), np.linspace(-0.4, 0.4, 13))
    tau = np.column_stack([x.ravel() for x in g])
    res = alloc.allocate(tau)
    ok = ~res.saturated
    assert ok.sum() > 1500
    scale = np.maximum(np.abs(tau).max(axis=1), 1e-12)
    err = np.abs(res.tau_produced - tau).max(axis=1) / scale
    assert np.max(err[ok]) < 1e-6
    # and for every sample the produced force is what was allocated after limiting
    np.testing.assert_allclose(res.tau_produced, res.tau_allocated, atol=1e-9)


def test_argument_errors():
    _, _, alloc, glob = _pair(CS2)
    with pytest.raises(ValueError, match="shape"):
        alloc.allocate(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="finite"):
        alloc.allocate(np.array([[np.nan, 0, 0]]))
    with pytest.raises(ValueError, match="shape"):
        glob.solve(np.zeros((2, 4)))
    with pytest.raises(ValueError, match="shape"):
        ThrustAllocator(CS2).allocate(np.zeros(3))
