"""Thrust-level allocation (dpdesign.allocation.thrust_level, .domains, .dense_qp) against the
independent cvxpy/Clarabel solve of the same QP (tests/thrust_level_reference.py), closed forms,
limits, failures and the batched path."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from thrust_level_reference import ReferenceQP, osv_vessel

from dpdesign.allocation.domains import DomainSettings, device_domain, sector_rows
from dpdesign.allocation.thrust_level import (
    AllocationStatus,
    QPSolver,
    ThrustLevelAllocator,
    ThrustLevelSettings,
    Weighting,
)
from dpdesign.modelling.vessel import Thruster

DT = 0.1
TIGHT = dict(tol_gap_abs=1e-12, tol_gap_rel=1e-12, tol_feas=1e-12)


def _wrap(a):
    return (np.asarray(a) + 180.0) % 360.0 - 180.0


def _states(alloc, n, seed, near_forbidden=False):
    rng = np.random.default_rng(seed)
    caps = np.array([d.cap_N for d in alloc.domains])
    for _ in range(n):
        T = rng.uniform(0.0, 0.8, alloc.p) * caps
        a = rng.uniform(-180, 180, alloc.p)
        for i, d in enumerate(alloc.domains):
            if not d.rotatable:
                T[i] = rng.uniform(-0.8, 0.8) * caps[i]
                a[i] = d.direction_deg
        if near_forbidden:
            a[0], a[1] = 250.0 + rng.uniform(-1.5, 1.0), 70.0 + rng.uniform(-1.5, 1.0)
        tau = rng.normal(0, 1, 3) * np.array([1.5e5, 1e5, 3e6])
        yield tau, T, a


@pytest.fixture(scope="module")
def plain():
    return ThrustLevelAllocator(osv_vessel(forbidden=False))


@pytest.fixture(scope="module")
def osv():
    return ThrustLevelAllocator(osv_vessel())


@pytest.mark.parametrize("solver", [QPSolver.AUTO, QPSolver.NUMPY])
def test_convex_forces_match_clarabel(plain, solver):
    # the QP's forces as they are: no pod stops to turn round (test_wrong_way_pod_turns_round)
    alloc = ThrustLevelAllocator(plain.thrusters, ThrustLevelSettings(solver=solver, turn_thrust_fraction=0.0))
    ref = ReferenceQP(alloc, **TIGHT)
    for tau, T, a in _states(alloc, 12, 3):
        r = alloc.step(tau, T, a, DT)
        assert r.diagnostics.combinations[0] == 1
        f_ref, c_ref, n = ref.solve(tau, T, a, DT)
        assert n == 1
        rel = np.abs(r.force_N[0] - f_ref).max() / max(np.abs(f_ref).max(), 1e3)
        assert rel <= 1e-6
        assert r.diagnostics.cost[0] == pytest.approx(c_ref, rel=1e-7, abs=1e-9)


def test_nonconvex_cost_equals_best_piece_combination(osv):
    ref = ReferenceQP(osv, **TIGHT)
    nonconvex = 0
    for tau, T, a in _states(osv, 10, 5, near_forbidden=True):
        r = osv.step(tau, T, a, DT)
        f_ref, c_ref, n = ref.solve(tau, T, a, DT)
        nonconvex += n > 1
        assert r.diagnostics.combinations[0] == n
        c = r.diagnostics.cost[0]
        # Clarabel's answers violate the polygon rows by up to ~1e-5 (normalised) on saturated cases
        # where the multipliers are ~1e7 (cond(H) ~ 2e7), so costs agree to ~1e-4 there
        assert c <= c_ref + 1e-4 * (1 + abs(c_ref))   # the best combination was found
        assert c >= c_ref - 1e-4 * (1 + abs(c_ref))   # and nothing below the true optimum
    assert nonconvex >= 5  # the test exercises the enumeration


def test_two_tunnels_one_azimuth_pure_sway_closed_form():
    tun = dict(type="tunnel", max_thrust_N=100e3, max_thrust_reverse_N=100e3, direction_deg=90.0)
    th = (Thruster("t_fwd", position_m=np.array([30.0, 0.0]), **tun),
          Thruster("t_aft", position_m=np.array([-30.0, 0.0]), **tun),
          Thruster("az", "azimuth", np.array([0.0, 0.0]), max_thrust_N=200e3))
    alloc = ThrustLevelAllocator(th)
    Y = 100e3
    r = alloc.step([0.0, Y, 0.0], [0.0, 0.0, 0.0], [90.0, 90.0, 90.0], DT)
    # min sum (f_i / c_i)^2 s.t. B f = tau: equal tunnels t, azimuth sway f_y, 2 t + f_y = Y
    t = Y * 100e3 ** 2 / (2 * 100e3 ** 2 + 200e3 ** 2)
    fy = Y * 200e3 ** 2 / (2 * 100e3 ** 2 + 200e3 ** 2)
    assert r.force_N[0, :, 1] == pytest.approx([t, t, fy], rel=1e-4)
    assert abs(r.force_N[0, 2, 0]) <= 1e-6 * Y
    assert r.T_N[0] == pytest.approx([t, t, fy], rel=1e-4)
    assert r.alpha_deg[0, 2] == pytest.approx(90.0, abs=1e-6)
    assert r.status[0] is AllocationStatus.MET
    # the exact optimum of the weighted-slack QP, from the geometry written out here
    S = alloc.S
    Bn = np.array([[0, 0, 1, 0], [1, 1, 0, 1], [30, -30, 0, 0]]) * np.array([100e3, 100e3, 200e3, 200e3]) / S[:, None]
    Q = np.diag([1e5, 1e5, 1e8])
    v = np.linalg.solve(np.eye(4) + Bn.T @ Q @ Bn, Bn.T @ Q @ (np.array([0.0, Y, 0.0]) / S))
    got = np.array([r.force_N[0, 0, 1], r.force_N[0, 1, 1], r.force_N[0, 2, 0], r.force_N[0, 2, 1]])
    assert got == pytest.approx(v * np.array([100e3, 100e3, 200e3, 200e3]), rel=1e-9, abs=1e-6)


def test_limits_over_a_sequence(osv):
    """Caps, rate windows, thrust rates, forbidden sectors and pod ranges hold at every step."""
    th = list(osv.thrusters)
    th[4] = dataclasses.replace(th[4], allowed_sectors_deg=((-100.0, 100.0),), max_thrust_reverse_N=60e3)
    alloc = ThrustLevelAllocator(tuple(th))
    rng = np.random.default_rng(11)
    T, a = np.zeros(5), np.array([0.0, 0.0, 90.0, 90.0, 0.0])
    warm = None
    t = np.arange(1500) * DT
    taus = np.stack([3e5 * np.sin(t / 20.0 + 1), 1.5e5 * np.sin(t / 13.0), 5e6 * np.sin(t / 31.0)], 1)
    taus += rng.normal(0, 1, taus.shape) * [2e3, 2e3, 5e4]
    for tau in taus:
        r = alloc.step(tau, T, a, DT, warm=warm)
        Tn, an = r.T_N[0], r.alpha_deg[0]
        for i, d in enumerate(alloc.domains):
            assert -d.reverse_cap_N * (1 + 1e-9) <= Tn[i] <= d.cap_N * (1 + 1e-9)
            assert abs(Tn[i] - T[i]) <= d.thrust_rate_N_s * DT * (1 + 1e-7) + 1e-6
            if d.rotatable:
                assert abs(_wrap(an[i] - a[i])) <= d.azimuth_rate_deg_s * DT + 1e-7
                if abs(Tn[i]) > 0:
                    direc = an[i] + (180.0 if Tn[i] < 0 else 0.0)
                    fac = d.thruster.angle_factor(direc)
                    assert fac >= 0.05  # never thrust in a forbidden sector
                    f = r.force_N[0, i]
                    assert np.hypot(*f) == pytest.approx(fac * abs(Tn[i]), rel=1e-9)
                    ang = np.degrees(np.arctan2(f[1], f[0]))
                    assert abs(_wrap(ang - direc)) <= 1e-6
                    pod_ok = any(((an[i] - lo) % 360.0) <= hi - lo + 1e-9 for lo, hi in d.thruster.allowed_sectors_deg)
                    assert pod_ok
        assert np.allclose(r.tau_achieved[0] + r.slack[0], tau)
        assert r.saturated[0] == (r.status[0] is AllocationStatus.SATURATED)
        T, a, warm = Tn, an, r


def test_zero_thrust_in_forbidden_sector(osv):
    # the port pod points into its forbidden sector (270 deg) at rest: it must not thrust there
    T = np.zeros(5)
    a = np.array([-90.0, 0.0, 90.0, 90.0, 0.0])
    r = osv.step([0.0, -3e5, 0.0], T, a, DT)
    assert r.T_N[0, 0] == 0.0
    assert np.all(r.force_N[0, 0] == 0.0)
    assert abs(_wrap(r.alpha_deg[0, 0] + 90.0)) <= 1.2 + 1e-9


def test_failed_device_gives_zero_and_others_compensate(plain):
    tau = np.array([1.0e5, 5e4, 1e6])
    T = np.array([5e4, 5e4, 0.0, 0.0, 2e4])
    a = np.array([10.0, 10.0, 90.0, 90.0, 30.0])
    settings = dataclasses.replace(plain.settings)
    alloc = ThrustLevelAllocator(tuple(dataclasses.replace(t, azimuth_rate_deg_s=float("inf"),
                                                           thrust_rate_N_s=float("inf")) for t in plain.thrusters),
                                 settings)
    full = alloc.step(tau, T, a, DT)
    avail = np.array([True, False, True, True, True])
    r = alloc.step(tau, T, a, DT, available=avail)
    assert r.T_N[0, 1] == 0.0 and np.all(r.force_N[0, 1] == 0.0)
    assert r.status[0] is AllocationStatus.MET and full.status[0] is AllocationStatus.MET
    assert np.abs(r.slack[0] / alloc.S).max() <= 1e-4
    assert np.abs(r.T_N[0, [0, 4]]).sum() > np.abs(full.T_N[0, [0, 4]]).sum()  # the others take over
    ref = ReferenceQP(alloc, available=avail, **TIGHT)
    f_ref, _, _ = ref.solve(tau, T, a, DT)
    assert np.abs(r.force_N[0] - f_ref).max() <= 1e-6 * np.abs(f_ref).max()


def test_stuck_device_holds_and_is_compensated(plain):
    alloc = ThrustLevelAllocator(tuple(dataclasses.replace(t, azimuth_rate_deg_s=float("inf"),
                                                           thrust_rate_N_s=float("inf")) for t in plain.thrusters))
    tau = np.array([1.0e5, 0.0, 0.0])
    T = np.array([1e5, 5e4, 0.0, 0.0, 0.0])
    a = np.array([30.0, 0.0, 90.0, 90.0, 0.0])
    stuck = np.array([True, False, False, False, False])
    r = alloc.step(tau, T, a, DT, stuck=stuck)
    assert r.T_N[0, 0] == 1e5 and r.alpha_deg[0, 0] == 30.0
    f0 = 1e5 * np.array([np.cos(np.radians(30)), np.sin(np.radians(30))])
    assert r.force_N[0, 0] == pytest.approx(f0)
    assert r.status[0] is AllocationStatus.MET  # the others cancel its sway force and moment
    assert r.force_N[0, 1:, 1].sum() == pytest.approx(-f0[1], rel=1e-4)
    ref = ReferenceQP(alloc, available=~stuck, **TIGHT)
    tau_st = np.array([f0[0], f0[1], -35.0 * f0[1] + 6.0 * f0[0]])
    f_ref, _, _ = ref.solve(tau - tau_st, T, a, DT)
    assert np.abs(r.force_N[0, 1:] - f_ref[1:]).max() <= 1e-6 * np.abs(f_ref).max()


def test_unreachable_demand_keeps_yaw_first(plain):
    alloc = ThrustLevelAllocator(tuple(dataclasses.replace(t, azimuth_rate_deg_s=float("inf"),
                                                           thrust_rate_N_s=float("inf")) for t in plain.thrusters))
    tau = np.array([1.5e6, 4e5, 4e6])  # far beyond surge/sway capacity, yaw feasible
    r = alloc.step(tau, np.zeros(5), np.zeros(5), DT)
    assert r.status[0] is AllocationStatus.SATURATED
    s = r.slack[0] / alloc.S
    assert abs(s[2]) <= 1e-4          # yaw met (to the slack weighting)
    assert abs(s[0]) > 0.1            # the surge error absorbs the shortfall
    assert abs(s[2]) < 1e-2 * abs(s[0])


def test_batched_equals_per_member(osv):
    rng = np.random.default_rng(7)
    B = 48
    states = list(_states(osv, B, 21))
    tau = np.array([s[0] for s in states])
    T = np.array([s[1] for s in states])
    a = np.array([s[2] for s in states])
    a[:12, 0], a[:12, 1] = 250.0 + rng.uniform(-1, 1, 12), 70.0 + rng.uniform(-1, 1, 12)  # non-convex members
    avail = np.ones((B, 5), dtype=bool)
    avail[40:44, 2] = False
    r0 = osv.step_batch(tau, T, a, DT, available=avail)
    tau2 = tau + rng.normal(0, 1, tau.shape) * [1e3, 1e3, 2e4]
    rb = osv.step_batch(tau2, r0.T_N, r0.alpha_deg, DT, available=avail, warm=r0)
    assert rb.diagnostics.batched.sum() >= B // 3 and rb.diagnostics.nonconvex.sum() >= 6
    # cold saturated vertices: the compiled method declines most non-convex members here (they take
    # the per-member path); test_batched_sequence_equals_per_member has them warm-started
    assert (rb.diagnostics.batched & rb.diagnostics.nonconvex).sum() >= 1
    # thrust before losses is |f| / eta: a force difference at rounding level grows by 1 / eta
    eta_min = np.array([min(a.factor_min for a in d.forward_arcs + d.astern_arcs) if d.rotatable
                        else min(e for e in (d.eta_forward, d.eta_reverse) if e > 0) for d in osv.domains])
    for b in range(B):
        w = type(r0.warm)(r0.warm.active[b:b + 1], r0.warm.pieces[b:b + 1])
        r1 = osv.step(tau2[b], r0.T_N[b], r0.alpha_deg[b], DT, available=avail[b], warm=w)
        scale = osv.F0
        assert np.abs(r1.force_N[0] - rb.force_N[b]).max() <= 1e-9 * scale
        assert (np.abs(r1.T_N[0] - rb.T_N[b]) * eta_min).max() <= 1e-9 * scale
        assert np.abs(_wrap(r1.alpha_deg[0] - rb.alpha_deg[b])).max() <= 1e-5
        assert r1.status[0] is rb.status[b]
    # the vectorised path is also the per-member path's answer without warm start
    rc = osv.step_batch(tau2, r0.T_N, r0.alpha_deg, DT, available=avail, batched=False)
    assert np.abs(rc.force_N - rb.force_N).max() <= 1e-9 * osv.F0


def test_polygon_is_an_inner_approximation():
    ds = DomainSettings()
    rng = np.random.default_rng(2)
    for _ in range(50):
        lo, w, R = rng.uniform(0, 360), rng.uniform(1, 150), rng.uniform(1, 10)
        prev = lo + rng.uniform(0, w)
        rows, _ = sector_rows(lo, w, R, prev, 0.0, ds.delta_deg)
        Gm = np.array(rows)
        # the circle shrunk by cos(pi/N) is inside; the circle itself is not (inner approximation)
        ang = np.radians(lo + np.linspace(0, w, 200))
        pts = R * np.stack((np.cos(ang), np.sin(ang)), 1)
        assert (pts @ Gm[:, :2].T - Gm[:, 2]).max() > 0 or w < 2 * ds.delta_deg
        inner = ds.radius_loss_bound * pts
        assert ((inner @ Gm[:, :2].T - Gm[:, 2]).max(axis=1) <= 1e-9 * R).all()
        # outside the sector's directions nothing is allowed
        out = R * 0.5 * np.array([np.cos(np.radians(lo - 5)), np.sin(np.radians(lo - 5))])
        assert (Gm[:, :2] @ out - Gm[:, 2]).max() > 0


def test_forbidden_sector_removed_from_domain(osv):
    d = device_domain(osv.thrusters[0])
    for arc in d.forward_arcs:
        ang = arc.start_deg + np.linspace(0, arc.width_deg, 50)
        assert osv.thrusters[0].angle_factor(ang).min() >= arc.factor_min - 1e-12
        assert arc.factor_min >= 0.05
    covered = np.zeros(3600, dtype=bool)
    grid = np.arange(3600) / 10.0
    for arc in d.forward_arcs:
        covered |= ((grid - arc.start_deg) % 360.0) <= arc.width_deg
    assert not covered[(grid > 259) & (grid < 281)].any()
    assert covered[(grid < 249) | (grid > 291)].all()


def test_power_weighting_prefers_the_cheaper_device():
    tun = dict(type="tunnel", max_thrust_N=100e3, max_thrust_reverse_N=100e3, direction_deg=90.0,
               rated_thrust_N=100e3)
    th = (Thruster("cheap", position_m=np.array([10.0, 0.0]), rated_power_kW=400.0, **tun),
          Thruster("dear", position_m=np.array([12.0, 0.0]), rated_power_kW=1600.0, **tun),
          Thruster("az", "azimuth", np.array([-20.0, 0.0]), max_thrust_N=100e3, rated_thrust_N=100e3,
                   rated_power_kW=800.0))
    normal = ThrustLevelAllocator(th).step([0.0, 6e4, 0.0], np.zeros(3), [90.0, 90.0, 90.0], DT)
    power = ThrustLevelAllocator(th, ThrustLevelSettings(weighting=Weighting.POWER)).step(
        [0.0, 6e4, 0.0], np.zeros(3), [90.0, 90.0, 90.0], DT)
    assert normal.status[0] is AllocationStatus.MET and power.status[0] is AllocationStatus.MET
    ratio_n = normal.T_N[0, 0] / normal.T_N[0, 1]
    ratio_p = power.T_N[0, 0] / power.T_N[0, 1]
    assert ratio_p > 1.5 * ratio_n > 0


def test_solver_failure_falls_back_and_is_flagged(monkeypatch, plain):
    import dpdesign.allocation.thrust_member as tm
    from dpdesign.allocation.dense_qp import QPSolution
    from dpdesign.core.errors import NumericalError

    tau, T, a = next(_states(plain, 1, 9))
    good = plain.step(tau, T, a, DT)

    def broken(H, g, G, h, *args, **kw):
        return QPSolution(np.zeros(H.shape[0]), np.zeros(0, dtype=int), np.zeros(0), 1, False)

    monkeypatch.setattr(tm, "solve_qp", broken)        # the per-member path's solvers (thrust_member)
    monkeypatch.setattr(tm, "solve_qp_daqp", broken)
    r = plain.step(tau, T, a, DT)
    assert r.status[0] is AllocationStatus.FALLBACK
    assert np.abs(r.force_N - good.force_N).max() <= 1e-5 * plain.F0

    def no_fallback(self, lay, g, G, h):
        raise NumericalError("fallback failed")

    monkeypatch.setattr(tm.MemberSolver, "_fallback", no_fallback)
    with pytest.raises(NumericalError):
        plain.step(tau, T, a, DT)


def test_sector_rows_of_a_sliver_next_to_the_previous_direction():
    """A previous direction 2e-9 deg inside the end of a sector (seen in a campaign at the edge of a
    stern pod's forbidden sector): at least one chord on each side, a valid inscribed polygon."""
    from dpdesign.allocation.domains import sector_rows

    rows, _ = sector_rows(10.0, 20.0, 1e5, 30.0 - 2e-9, 0.0, 5.625)
    G = np.array(rows)
    # the arc's end points and the origin lie in the polygon, a point beyond the radius does not
    for a in (10.0, 30.0 - 1e-6):
        x = 0.999e5 * np.array([np.cos(np.radians(a)), np.sin(np.radians(a))])
        assert np.all(G[:, :2] @ x <= G[:, 2] + 1e-6)
    assert np.all(G[:, 2] >= 0.0)
    assert not np.all(G[:, :2] @ (1.01e5 * np.array([np.cos(np.radians(20)), np.sin(np.radians(20))])) <= G[:, 2])


@pytest.mark.parametrize("start", [(180.0, 180.0), (180.0, 106.0), (-120.0, 110.0)])
def test_wrong_way_pod_turns_round(start):
    """The rate window only allows local moves: stern pods that start pointing the wrong way (astern,
    or at the edge of their forbidden sectors) must still turn round, the allowed way (never through
    the forbidden sectors), and after N steps deliver what the vessel delivers from a good start (the
    static optimum of the same demand)."""
    from shipped import ROOT

    from dpdesign.files.vessel_spec import load_vessel
    vessel = load_vessel(ROOT / "specs/vessels/supply-vessel-truth.yaml")
    alloc = ThrustLevelAllocator(vessel)
    tau = np.array([400e3, 0.0, -1e6])      # beyond the bow devices: the stern pods are needed ahead

    def run(T, a, n):
        T, a, warm = np.array(T, float), np.array(a, float), None
        for _ in range(n):
            r = alloc.step(tau, T, a, DT, warm=warm)
            for i, th in enumerate(alloc.thrusters):     # the pods never enter a forbidden sector
                if th.angle_efficiency is not None:
                    assert th.angle_factor(r.alpha_deg[0, i]) > 0.0 or r.T_N[0, i] == 0.0
            assert np.all(np.abs(_wrap(r.alpha_deg[0] - a)) <= 12.0 * DT + 1e-9)
            T, a, warm = r.T_N[0], r.alpha_deg[0], r
        return r

    static = run([0, 0, 0, 0, 0], [0, 0, 90, 90, 0], 200)
    assert not static.saturated[0]
    turned = run([150e3, 150e3, 0, 0, 0], [start[0], start[1], 90, 90, 0], 400)  # 40 s: 180 deg at 12 deg/s is 15 s
    np.testing.assert_allclose(turned.tau_achieved[0], static.tau_achieved[0], rtol=1e-6, atol=1e-3 * alloc.F0)
    np.testing.assert_allclose(_wrap(turned.alpha_deg[0, :2] - static.alpha_deg[0, :2]), 0.0, atol=0.5)


def test_window_template_equals_general_pieces(osv):
    """The cached rate-window polygon (rotated template) is the general construction's piece."""
    from dpdesign.allocation.domains import rotatable_pieces

    rng = np.random.default_rng(11)
    n = 0
    for i, d in enumerate(osv.domains):
        if not d.rotatable:
            continue
        for _ in range(1500):
            a, t = rng.uniform(-180, 180), rng.choice([0.0, rng.uniform(0.0, 1.0) * d.cap_N])
            pc = osv.window_piece(i, a, t, DT)
            if pc is None:
                continue
            ref = rotatable_pieces(d, a, t, DT, osv.settings.domain)
            assert len(ref) == 1 and ref[0].code == pc.code and ref[0].rows.shape == pc.rows.shape
            np.testing.assert_allclose(pc.rows, ref[0].rows, atol=1e-12)
            np.testing.assert_allclose(pc.h, ref[0].h, atol=1e-9 * d.cap_N)
            n += 1
    assert n > 2000


def test_batched_rows_equal_the_per_member_pieces(osv):
    """The vectorised rows of the batch path (batch_constraint_rows: rate-window templates rotated
    by each member's previous angle, fixed devices' intervals) are the per-member path's rows
    (member_constraint_rows) of every member it takes, and it takes every member whose rotatable
    devices all have a rate-window piece (window_piece)."""
    from shipped import ROOT

    from dpdesign.files.vessel_spec import load_vessel
    for alloc in (osv, ThrustLevelAllocator(load_vessel(ROOT / "specs/vessels/supply-vessel-truth.yaml"))):
        rng = np.random.default_rng(3)
        B = 1500
        caps = np.array([d.cap_N for d in alloc.domains])
        T = rng.uniform(-0.2, 1.0, (B, alloc.p)) * caps
        T[rng.random((B, alloc.p)) < 0.2] = 0.0
        a = rng.uniform(-180, 180, (B, alloc.p))
        rows = alloc.batch_constraint_rows(T, a, DT)
        assert rows is not None
        fast, G, h, codes = rows
        assert 0 < fast.sum() < B
        for q, b in enumerate(np.flatnonzero(fast)):
            one = alloc.member_constraint_rows(T[b], a[b], DT)
            assert one is not None
            G1, h1, codes1 = one
            np.testing.assert_allclose(G[q], G1, rtol=0, atol=1e-14)
            np.testing.assert_allclose(h[q], h1, rtol=1e-14, atol=1e-14)
            assert tuple(codes[q]) == codes1
        for b in np.flatnonzero(~fast):
            assert any(alloc.window_piece(i, float(a[b, i]), float(T[b, i]), DT) is None
                       for i in range(alloc.p) if alloc.domains[i].rotatable)


def test_compiled_combinations_are_the_per_member_pieces():
    """The compiled pieces of the batch's non-template members (piece_kernel.combination_rows) are
    the general construction's (domains.rotatable_pieces, domains.fixed_interval) and its
    combinations are the per-member path's, in its order (itertools.product over the devices,
    each device's previous piece first): same codes, modes and rows (the polygon's arithmetic
    repeated, so equal to rounding), zero rows padding."""
    import itertools

    from shipped import ROOT

    from dpdesign.allocation.domains import fixed_interval, rotatable_pieces
    from dpdesign.allocation.piece_kernel import combination_rows
    from dpdesign.allocation.thrust_problem import ThrustProblem
    from dpdesign.files.vessel_spec import load_vessel

    alloc = ThrustLevelAllocator(load_vessel(ROOT / "specs/vessels/supply-vessel-truth.yaml"))
    pb = ThrustProblem(alloc.thrusters, alloc.settings)
    ds = pb.settings.domain
    rng = np.random.default_rng(5)
    B = 800
    caps = np.array([d.cap_N for d in pb.domains])
    T = rng.uniform(-0.3, 1.0, (B, pb.p)) * caps
    T[rng.random((B, pb.p)) < 0.2] = 0.0
    a = rng.uniform(-180, 180, (B, pb.p))
    lay = pb.layout((True,) * pb.p)
    var, offs = np.array(lay.var), np.array(lay.offs)
    arrs, P, R = pb.piece_arrays
    # the previous pieces: each device's second general piece where it has two (else -1), so that
    # the previous-first order is exercised
    warm = np.full((B, pb.p), -1, dtype=np.int64)
    for b in range(B):
        for i, d in enumerate(pb.domains):
            if d.rotatable:
                pcs = rotatable_pieces(d, a[b, i], T[b, i], DT, ds)
                if len(pcs) > 1:
                    warm[b, i] = pcs[1].code
    ok, first, G, h, codes, modes, same = combination_rows(T, a, var, offs, lay.n, DT, *arrs, warm, True, 64, P, R)
    multi = 0
    for b in range(B):
        opts = []
        for i, d in zip(lay.var, (pb.domains[i] for i in lay.var)):
            if d.rotatable:
                pcs = rotatable_pieces(d, a[b, i], T[b, i], DT, ds)
                pcs.sort(key=lambda pc: pc.code != warm[b, i])
                opts.append([(pc.code, pc.mode, pc.rows, pc.h) for pc in pcs])
            else:
                lo, hi = fixed_interval(d, T[b, i], DT)
                opts.append([(0, 0, np.array([[1.0], [-1.0]]), np.array([hi, -lo]))])
        if any(not o for o in opts):
            assert not ok[b]
            continue
        combos = list(itertools.product(*opts))
        assert ok[b] and first[b + 1] - first[b] == len(combos)
        multi += len(combos) > 1
        for kk, combo in zip(range(first[b], first[b + 1]), combos):
            assert tuple(codes[kk]) == tuple(c[0] for c in combo)
            assert tuple(modes[kk]) == tuple(c[1] for c in combo)
            assert same[kk] == all(c[0] == warm[b, i] for c, i in zip(combo, lay.var))
            r = 0
            for (_, _, rows, hh), i, off in zip(combo, lay.var, lay.offs):
                k = hh.size
                nv = rows.shape[1]
                np.testing.assert_allclose(G[kk, r:r + k, off:off + nv], rows, rtol=0, atol=1e-15)
                np.testing.assert_array_equal(np.delete(G[kk, r:r + k], np.s_[off:off + nv], axis=1), 0.0)
                np.testing.assert_allclose(h[kk, r:r + k], hh / pb.domains[i].scale_N, rtol=1e-15, atol=1e-15)
                r += k
            assert not G[kk, r:].any() and not h[kk, r:].any()
    assert multi > 40


def test_batched_sequence_equals_per_member():
    """A warm-started sequence of saturating steps of the supply vessel (every pod near its cap,
    the demand turning slowly): the batched step (compiled, the non-convex members' combinations
    included, piece_kernel.solve_group) gives the per-member path's forces at every step, and
    solves most non-convex members itself."""
    from shipped import ROOT

    from dpdesign.files.vessel_spec import load_vessel

    alloc = ThrustLevelAllocator(load_vessel(ROOT / "specs/vessels/supply-vessel-truth.yaml"))
    rng = np.random.default_rng(9)
    B, steps = 32, 40
    caps = np.array([d.cap_N for d in alloc.domains])
    T = rng.uniform(0.3, 0.9, (B, alloc.p)) * caps
    a = rng.uniform(-180, 180, (B, alloc.p))
    big = 1.2 * alloc.F0
    phase = rng.uniform(0, 2 * np.pi, B)
    warm = None
    both = nonconvex = 0
    for k in range(steps):
        ang = phase + 0.02 * k
        tau = np.stack((big * np.cos(ang), 0.6 * big * np.sin(ang), 0.05 * big * alloc.L0 * np.sin(2 * ang)), 1)
        rb = alloc.step_batch(tau, T, a, DT, warm=warm)
        rp = alloc.step_batch(tau, T, a, DT, warm=warm, batched=False)
        # both answers pass the KKT test, whose stationarity tolerance 1e-9 + 3e-13 |g| grows with the
        # slack weights' gradient (|g| up to 1e5 here): forces equal to some 1e-8 of F0, costs to
        # some 1e-8 of themselves (two pieces that share the optimum on their common side may also
        # be swapped by a tie: the pieces are not compared)
        assert np.abs(rb.force_N - rp.force_N).max() <= 1e-7 * alloc.F0
        np.testing.assert_allclose(rb.diagnostics.cost, rp.diagnostics.cost, rtol=1e-7)
        dg = rb.diagnostics
        both += int((dg.batched & dg.nonconvex).sum())
        nonconvex += int(dg.nonconvex.sum())
        T, a, warm = rb.T_N, rb.alpha_deg, rb
    assert nonconvex >= 50 and both >= 0.5 * nonconvex       # measured: 113 of 169
