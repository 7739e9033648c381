"""Forward model (E.5)-(E.8) and inverse mapping (D.45)-(D.49)."""

from pathlib import Path

import numpy as np
import pytest

from dpdesign.allocation.actuators import actuator_model
from dpdesign.allocation.mapping import device_force, forward_forces, inverse_device, inverse_map
from dpdesign.files.vessel_spec import load_vessel

CS2 = load_vessel(Path(__file__).resolve().parents[1] / "specs" / "vessels" / "cybership2.yaml")
PORT = CS2.thrusters[0]


def test_forward_model_closed_form_E5_E8():
    w, d = 12.0, 0.3
    T = 3.74e-3 * w * w
    L = T * (1 + 2.10e-2 * w) * (0.927 - 0.557 * d) * d
    D = T * (1 + 9.64e-3 * w) * (0.079 * d + 0.615 * d * d)
    fx, fy = device_force(PORT, np.array([w]), np.array([d]))
    assert fx[0] == pytest.approx(T - D, rel=1e-15) and fy[0] == pytest.approx(L, rel=1e-15)
    # reverse: no lift or drag (E.6)-(E.7), T = k_Tn |w| w
    fx, fy = device_force(PORT, np.array([-10.0]), np.array([0.4]))
    assert fx[0] == pytest.approx(-5.05e-3 * 100) and fy[0] == 0.0


def test_inverse_recovers_setpoints():
    rng = np.random.default_rng(3)
    w = rng.uniform(0.5, 20, 500)
    d = rng.uniform(-np.deg2rad(30), np.deg2rad(30), 500)
    fx, fy = device_force(PORT, w, d)
    w2, d2, lim, its = inverse_device(PORT, fx, fy)
    assert not lim.any() and its < 40
    np.testing.assert_allclose(w2, w, rtol=1e-12)
    np.testing.assert_allclose(d2, d, atol=1e-12)


def test_inverse_sign_cases():
    # Fx < 0: reverse, rudder inactive; w = -sqrt(|Fx| / k_Tn)
    w, d, lim, _ = inverse_device(PORT, np.array([-0.5, -0.5, 0.3]), np.array([0.0, 0.1, 0.0]))
    assert w[0] == pytest.approx(-np.sqrt(0.5 / 5.05e-3)) and d[0] == 0.0 and not lim[0]
    assert lim[1] and d[1] == 0.0                       # lateral force in reverse cannot be produced
    assert w[2] == pytest.approx(np.sqrt(0.3 / 3.74e-3)) and d[2] == 0.0
    # force angle beyond the rudder limit: rudder held at max_rudder_angle_deg, flagged
    w, d, lim, _ = inverse_device(PORT, np.array([0.1, 0.0]), np.array([-0.2, 0.05]))
    assert lim.all()
    np.testing.assert_allclose(np.abs(d), np.deg2rad(35.0))
    assert np.sign(d).tolist() == [-1.0, 1.0] and np.all(np.isfinite(w))
    fx, _ = device_force(PORT, w[:1], d[:1])
    assert fx[0] == pytest.approx(0.1, rel=1e-12)      # surge matched with the rudder at its limit


def test_inverse_map_round_trip_and_shape_errors():
    m = actuator_model(CS2)
    rng = np.random.default_rng(4)
    F = np.column_stack([rng.uniform(0.01, 1.4, 300), rng.uniform(-0.1, 0.1, 300) * 0,
                         rng.uniform(-1.0, 1.0, 300), np.zeros(300), rng.uniform(-0.6, 0.6, 300)])
    F[:, 1] = F[:, 0] * np.tan(np.deg2rad(rng.uniform(-25, 25, 300)))
    sp = inverse_map(m, F)
    assert not sp.rudder_limited.any()
    np.testing.assert_allclose(forward_forces(m, sp.omega_hz, sp.delta_rad), F, atol=1e-13)
    with pytest.raises(ValueError, match="device forces"):
        inverse_map(m, np.zeros((3, 4)))
