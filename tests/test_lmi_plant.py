"""The DP plant of (5.20)-(5.23), (5.44) closed by u = -K x equals the closed loop of
dpdesign.control.closedloop (5.21)/(5.50) with K = [Ki, Kp, Kd, Ka]."""

from pathlib import Path

import numpy as np

from dpdesign.control.closedloop import AccelerationFilter, closed_loop
from dpdesign.control.lmi.plant import dp_plant
from dpdesign.files.vessel_spec import load_vessel

ROOT = Path(__file__).resolve().parents[1]


def test_dp_plant_matches_closed_loop_assembly():
    v = load_vessel(str(ROOT / "specs/vessels/supply-vessel.yaml"))
    filt = AccelerationFilter.lowpass(4.0, [0, 1])
    dp = dp_plant(v.M, v.D, filt, v.G, {"w_surge": 1.0, "w_sway": 1.0, "w_yaw": 1.0},
                  {"x": 1.0, "tau_yaw": 2.0})
    rng = np.random.default_rng(3)
    K = rng.standard_normal((3, 11)) * 1e6
    g = dp.split_gain(K)
    cl = closed_loop(v.M, v.D, g["Ki"], g["Kp"], g["Kd"], g["Ka"], filt, v.G)
    A = dp.plant.A - dp.plant.B_u @ K
    assert np.allclose(A, cl.A, rtol=1e-12, atol=1e-12 * np.abs(cl.A).max())
    assert np.allclose(dp.plant.B_w, cl.E)
    # outputs: x is state 3, tau_yaw = -K[2] x weighted by 2
    Ccl = dp.plant.C_z - dp.plant.D_zu @ K
    assert np.allclose(Ccl[0], np.eye(11)[3])
    assert np.allclose(Ccl[1], -2.0 * K[2])


def test_supply_vessel_spec_values():
    v = load_vessel(str(ROOT / "specs/vessels/supply-vessel.yaml"))
    assert v.M[2, 2] == 4.45238e9 and v.D[1, 2] == -2.03312e6 and v.D[2, 1] == -6.72242e5
    assert 0 < v.yaw_rate_limit_deg_s < 10
