"""Limits strategy of dpdesign.allocation.limits: yaw kept first, bisection tight, never
NaN, never beyond max_shaft_speed_hz / max_rudder_angle_deg of the spec."""

from pathlib import Path

import numpy as np
import pytest

from dpdesign.allocation.allocator import ThrustAllocator
from dpdesign.allocation.force import AllocationSettings
from dpdesign.allocation.limits import GRID, scale_search
from dpdesign.core.backend import ARRAYS, FLOATS
from dpdesign.files.vessel_spec import load_vessel

CS2 = load_vessel(Path(__file__).resolve().parents[1] / "specs" / "vessels" / "cybership2.yaml")
WMAX = np.array([20.0, 20.0, 60.0])


def test_surge_sway_scaled_yaw_kept_and_tight():
    alloc = ThrustAllocator(CS2)
    tau = np.array([[5.0, 1.0, 0.1], [-4.0, 0.5, -0.2], [0.2, 0.05, 0.01]])
    r = alloc.allocate(tau)
    assert r.saturated.tolist() == [True, True, False]
    assert np.all(np.isfinite(r.omega_hz)) and np.all(np.abs(r.omega_hz) <= WMAX)
    np.testing.assert_array_equal(r.tau_allocated[:2, 2], tau[:2, 2])      # yaw kept
    assert np.all(r.scale_xy[:2] < 1) and np.all(r.scale_yaw == 1)
    np.testing.assert_allclose(r.tau_produced, r.tau_allocated, atol=1e-9)
    # tightness: a demand 1e-6 larger than the returned scale is beyond the shaft limits
    for i in range(2):
        s = r.scale_xy[i] * (1 + 1e-6)
        w = alloc.map_demands(np.array([[s * tau[i, 0], s * tau[i, 1], tau[i, 2]]]))[1].omega_hz
        assert np.any(np.abs(w) > WMAX * (1 + 1e-12))
    # the device at its limit is at max_shaft_speed_hz (to the bisection bracket)
    assert np.max(np.abs(r.omega_hz[0]) / WMAX) == pytest.approx(1.0, abs=1e-9)


def test_pure_yaw_beyond_capacity_scales_yaw():
    alloc = ThrustAllocator(CS2)
    r = alloc.allocate(np.array([[0.0, 0.0, 5.0], [1.0, 0.0, -5.0]]))
    assert r.saturated.all() and np.all(r.scale_yaw < 1)
    np.testing.assert_array_equal(r.tau_allocated[:, :2], 0.0)
    assert np.all(np.abs(r.omega_hz) <= WMAX)
    np.testing.assert_allclose(r.tau_produced, r.tau_allocated, atol=1e-9)


def test_wide_sector_holds_rudder_at_limit():
    """alpha_max = 32 deg (7.55) exceeds the 26.4 deg sector inscribed at delta_max = 35 deg:
    small forces at wide angles hold the rudder at 35 deg and are flagged."""
    alloc = ThrustAllocator(CS2, AllocationSettings(alpha_max_deg=32.0))
    r = alloc.allocate(np.array([[0.0, 0.05, 0.0]]))
    assert r.rudder_limited[0] and r.saturated[0]
    assert np.max(np.abs(r.delta_rad)) == pytest.approx(np.deg2rad(35.0), abs=1e-15)
    assert np.all(np.isfinite(r.tau_produced))


def test_random_demands_never_nan_or_beyond_limits():
    alloc = ThrustAllocator(CS2)
    tau = np.random.default_rng(0).uniform(-1, 1, (3000, 3)) * [6, 2, 1.5]
    r = alloc.allocate(tau)
    assert np.all(np.isfinite(r.omega_hz)) and np.all(np.isfinite(r.delta_rad))
    assert np.all(np.abs(r.omega_hz) <= WMAX)
    assert np.all(np.abs(r.delta_rad) <= np.deg2rad(35.0) + 1e-15)
    assert r.saturated.mean() > 0.5


def test_scale_search_closed_form_both_backends():
    # largest s = K 2^-50 with s^2 <= c: the bisection's point, by regula falsi on the margin s^2 - c
    c = np.array([0.5, 0.3, 0.9])
    feas = lambda s, c=c: (s * s <= c, s * s - c)
    s = scale_search(lambda a, b, d: feas(a), lambda s: (s, 0.0, 0.0), -c, 1.0 - c, ARRAYS)
    np.testing.assert_allclose(s, np.sqrt(c), atol=2e-15)
    assert np.all(s * s <= c) and np.all((s + GRID) ** 2 > c)
    for i in range(3):                                                   # the same point on floats
        one = scale_search(lambda a, b, d: (a * a <= c[i], a * a - c[i]), lambda s: (s, 0.0, 0.0),  # noqa: B023 - run at once
                           -c[i], 1.0 - c[i], FLOATS)
        assert one == s[i]
