"""The allocation pipeline on floats (one demand) against the same pipeline on arrays:
force allocation (7.3.6, 7.4.2), inverse mapping (D.45)-(D.49), limits strategy of
dpdesign.allocation.limits and forward model (E.5)-(E.8), for attainable and saturating
demands, both rudders, several settings; and its argument errors."""

import zlib
from dataclasses import FrozenInstanceError
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from dpdesign.allocation.allocator import SingleForce, SinglePoint, ThrustAllocator
from dpdesign.allocation.force import AllocationSettings
from dpdesign.files.vessel_spec import load_vessel

ROOT = Path(__file__).resolve().parents[1]
CS2 = load_vessel(ROOT / "specs" / "vessels" / "cybership2.yaml")
STERN = load_vessel(ROOT / "tests" / "data" / "vessel_stern_tunnel.yaml")
RTOL = 1e-12

CASES = [
    ("cs2-inward-inscribed", CS2, {}),
    ("cs2-symmetric", CS2, dict(layout="symmetric")),
    ("cs2-inward-32", CS2, dict(alpha_max_deg=32.0)),
    ("cs2-inward-0", CS2, dict(alpha_max_deg=0.0)),
    ("cs2-symmetric-10-tanh", CS2, dict(layout="symmetric", alpha_max_deg=10.0, weighting="tanh")),
    ("stern-symmetric-30-sat", STERN, dict(layout="symmetric", alpha_max_deg=30.0)),
    ("stern-inward-20-tanh", STERN, dict(alpha_max_deg=20.0, weighting="tanh")),
    ("stern-port-25-erf", STERN, dict(layout="symmetric", alpha_max_deg=25.0, weighting="erf", rudders=("port",))),
]


def _demands(seed, m=420):
    rng = np.random.default_rng(seed)
    tau = rng.uniform(-1, 1, (m, 3)) * [6.0, 2.0, 1.5]
    tau[: m // 2] *= 0.15                                   # mostly attainable
    special = [[0, 0, 0], [1, 0, 0], [-1, 0, 0], [0, 0.3, 0], [0, -0.3, 0], [0, 0, 0.2], [0, 0, -0.2],
               [8, 0, 0], [0, 3, 0], [0, 0, 4], [-8, 2, -3], [0.5, 0.1, 0.0], [0.5, -0.1, 0.0]]
    return np.vstack([tau, special])


def _rows(res, idx):
    """The rows ``idx`` of an AllocationResult's per-sample arrays."""
    keys = ("tau_produced", "tau_allocated", "scale_xy", "scale_yaw", "saturated", "rudder_limited", "rudder")
    return SimpleNamespace(**{k: np.asarray(getattr(res, k))[idx] for k in keys})


def _rel(a, b, floor=1e-300):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.max(np.abs(a - b), axis=1) / np.maximum(np.max(np.abs(b), axis=1), floor)


def _at_selection_boundary(alloc, tau, one, ref, i) -> bool:
    """True if sample ``i``'s two scales (single ``one``, vectorised ``ref``) are within 1e-8
    of each other and, at both, the two cheapest configurations cost the same to 1e-8
    relative: the limit bisection ended on the rudder-selection switch of 7.4.2, where the
    choice changes with the last bits of the cost (tie rule at 1e-12 relative) and the two
    paths, rounding differently, stop at different points of a ~1e-9-wide band."""
    s = np.array([[one.scale_xy, one.scale_yaw], [ref.scale_xy[i], ref.scale_yaw[i]]])
    if np.max(np.abs(s[0] - s[1])) > 1e-8:
        return False
    cost = np.sort(alloc.force.allocate(tau[i] * s[:, [0, 0, 1]]).cost_per_config, axis=1)
    return cost.shape[1] > 1 and bool(np.all((cost[:, 1] - cost[:, 0]) <= 1e-8 * cost[:, 0]))


@pytest.mark.parametrize("name,vessel,kw", CASES, ids=[c[0] for c in CASES])
def test_single_equals_vectorised(name, vessel, kw):
    alloc = ThrustAllocator(vessel, AllocationSettings(**kw))
    tau = _demands(zlib.crc32(name.encode()) % 1000)        # fixed per case (hash() is salted per run)
    ref = alloc.allocate(tau)
    one = [alloc.allocate_one(t) for t in tau]
    assert all(isinstance(r, SinglePoint) for r in one)
    assert ref.saturated.sum() > 100 and (~ref.saturated).sum() > 100
    W = np.array([x.omega_hz for x in one])
    D = np.array([x.delta_rad for x in one])
    # Where the saturated scale ends on a rudder-selection switch the two paths may differ by
    # ~1e-10 (seen on 1-2 of 433 samples for ~4 % of random batches, symmetric layouts only);
    # every other sample agrees to rounding.
    differ = np.flatnonzero((_rel(W, ref.omega_hz) > RTOL) | (_rel(D, ref.delta_rad, 1.0) > RTOL))
    assert len(differ) <= 3
    assert all(_at_selection_boundary(alloc, tau, one[i], ref, i) for i in differ)
    same = np.setdiff1d(np.arange(len(tau)), differ)
    o, r = [one[i] for i in same], _rows(ref, same)
    assert np.all(_rel([x.tau_produced for x in o], r.tau_produced, 1e-12) <= RTOL)
    assert np.all(_rel([x.tau_allocated for x in o], r.tau_allocated, 1e-12) <= RTOL)
    np.testing.assert_allclose([x.scale_xy for x in o], r.scale_xy, rtol=RTOL, atol=1e-15)
    np.testing.assert_allclose([x.scale_yaw for x in o], r.scale_yaw, rtol=RTOL, atol=1e-15)
    assert [x.saturated for x in o] == r.saturated.tolist()
    assert [x.rudder_limited for x in o] == r.rudder_limited.tolist()
    assert [x.rudder for x in o] == r.rudder.tolist()
    # limits of the spec, never NaN
    wmax = np.array([t.max_shaft_speed_hz for t in vessel.thrusters])
    dmax = np.deg2rad([(t.rudder or {}).get("max_rudder_angle_deg", 0.0) for t in vessel.thrusters])
    assert np.all(np.isfinite(W)) and np.all(np.isfinite(D))
    assert np.all(np.abs(W) <= wmax) and np.all(np.abs(D) <= dmax)
    if len(alloc.rudders) == 2 and kw.get("alpha_max_deg") != 0.0:   # both rudders are used (7.4.2)
        assert {0, 1} <= {x.rudder for x in one}
        assert np.any(D[:, 0] != 0) and np.any(D[:, 1] != 0)


@pytest.mark.parametrize("name,vessel,kw", CASES[:2] + CASES[5:6], ids=[c[0] for c in CASES[:2] + CASES[5:6]])
def test_single_force_equals_vectorised(name, vessel, kw):
    alloc = ThrustAllocator(vessel, AllocationSettings(**kw))
    tau = _demands(7, 600)
    ref = alloc.force.allocate(tau)
    one = [alloc.allocate_force_one(t) for t in tau]
    assert all(isinstance(r, SingleForce) for r in one)
    assert np.all(_rel([x.u for x in one], ref.u, 1e-300) <= RTOL)
    assert np.all(_rel([x.F_N for x in one], ref.F_N, 1e-300) <= RTOL)
    assert np.all(_rel([x.tau for x in one], ref.tau, 1e-12) <= RTOL)
    np.testing.assert_allclose([x.cost for x in one], ref.cost, rtol=RTOL)
    assert [x.device for x in one] == ref.device.tolist()
    assert [x.mode for x in one] == ref.mode.tolist()
    assert [x.config for x in one] == ref.config.tolist()


def test_vectorised_rudder_choice_does_not_depend_on_batch():
    """Ties between the two configurations (same u*, 7.4.2) go to the first, whatever the
    rounding of the batch: one-row calls and the batch agree."""
    alloc = ThrustAllocator(CS2, AllocationSettings(layout="symmetric"))
    tau = np.random.default_rng(3).uniform(-1, 1, (300, 3)) * [1, 0.3, 0.2]
    batch = alloc.force.allocate(tau)
    rows = np.array([alloc.force.allocate(tau[i:i + 1]).device[0] for i in range(len(tau))])
    np.testing.assert_array_equal(rows, batch.device)
    tie = np.abs(batch.cost_per_config[:, 0] - batch.cost_per_config[:, 1]) <= 1e-12 * batch.cost
    assert tie.sum() > 30 and np.all(batch.device[tie] == 0)


def test_rudder_switch_boundary_sample():
    """A saturating demand whose limit bisection ends on the 7.4.2 rudder switch (found when
    a salted test seed hit it): single and vectorised paths stop within 1e-8 of each other,
    both inside the limits, at a cost tie of the two configurations."""
    alloc = ThrustAllocator(CS2, AllocationSettings(layout="symmetric"))
    tau = _demands(18)[410:411]
    ref, one = alloc.allocate(tau), alloc.allocate_one(tau[0])
    assert _at_selection_boundary(alloc, tau, one, ref, 0)
    assert 0.79 < one.scale_xy < 0.80 and one.scale_yaw == ref.scale_yaw[0] == 1.0
    wmax = np.array([t.max_shaft_speed_hz for t in CS2.thrusters])
    assert np.all(np.abs(one.omega_hz) <= wmax) and np.all(np.abs(ref.omega_hz) <= wmax)


def test_batch_does_not_change_a_sample():
    """Each sample's set-points are those of the sample alone (fixed point (D.47)-(D.49)
    stopped per sample): this batch once ended with a sample 1e-12 beyond a shaft-speed limit
    after the bisection had found it feasible in another batch (ArithmeticError)."""
    alloc = ThrustAllocator(STERN, AllocationSettings(layout="symmetric", alpha_max_deg=30.0))
    tau = _demands(71)
    res = alloc.allocate(tau)
    for i in (297, 410):
        alone = alloc.allocate(tau[i:i + 1])
        np.testing.assert_allclose(alone.omega_hz[0], res.omega_hz[i], rtol=1e-13)
        assert alone.scale_xy[0] == pytest.approx(res.scale_xy[i], rel=1e-13)


def test_floats_and_arrays_give_the_same_bits():
    """The one pipeline on floats (allocate_one), on arrays (allocate) and on arrays of a few
    demands (setpoints, one by one below PER_DEMAND_MAX): the same numbers to the last bit."""
    for name, vessel, kw in CASES:
        alloc = ThrustAllocator(vessel, AllocationSettings(**kw))
        tau = _demands(zlib.crc32(name.encode()) % 1000, 200)
        ref = alloc.allocate(tau)
        one = [alloc.allocate_one(t) for t in tau]
        np.testing.assert_array_equal([x.omega_hz for x in one], ref.omega_hz)
        np.testing.assert_array_equal([x.delta_rad for x in one], ref.delta_rad)
        np.testing.assert_array_equal([x.scale_xy for x in one], ref.scale_xy)
        np.testing.assert_array_equal([x.tau_produced for x in one], ref.tau_produced)
        w, d = alloc.setpoints(tau[:3].T)
        np.testing.assert_array_equal(w.T, ref.omega_hz[:3])
        np.testing.assert_array_equal(d.T, ref.delta_rad[:3])


def test_input_types_and_result_is_frozen():
    alloc = ThrustAllocator(CS2)
    ref = alloc.allocate(np.array([[0.4, 0.1, -0.03]]))
    for t in ([0.4, 0.1, -0.03], (0.4, 0.1, -0.03), np.array([0.4, 0.1, -0.03]),
              (np.float64(0.4), np.float64(0.1), -0.03)):
        r = alloc.allocate_one(t)
        np.testing.assert_allclose(r.omega_hz, ref.omega_hz[0], rtol=RTOL)
        assert all(type(w) is float for w in r.omega_hz + r.delta_rad + r.tau_produced)
    with pytest.raises(FrozenInstanceError):
        r.saturated = True


@pytest.mark.parametrize("bad", [[1.0, 2.0], [1.0, 2.0, 3.0, 4.0], np.zeros((1, 3)), np.zeros(4), "abc", None, 3.0,
                                 ["a", 0, 0]])
def test_argument_errors_shape(bad):
    alloc = ThrustAllocator(CS2)
    with pytest.raises(ValueError, match="3 numbers"):
        alloc.allocate_one(bad)
    with pytest.raises(ValueError, match="3 numbers"):
        alloc.allocate_force_one(bad)


@pytest.mark.parametrize("bad", [[np.nan, 0, 0], [0, np.inf, 0], (0, 0, -np.inf), np.array([0.0, np.nan, 1.0])])
def test_argument_errors_not_finite(bad):
    alloc = ThrustAllocator(CS2)
    with pytest.raises(ValueError, match="finite"):
        alloc.allocate_one(bad)
    with pytest.raises(ValueError, match="finite"):
        alloc.allocate_force_one(bad)
