"""Static sway power sweep (stand-in for Fig. 7.10-7.16)."""

from pathlib import Path

import numpy as np
import pytest

from dpdesign.allocation.sweep import sway_power_sweep
from dpdesign.files.vessel_spec import load_vessel

CS2 = load_vessel(Path(__file__).resolve().parents[1] / "specs" / "vessels" / "cybership2.yaml")


def test_alpha_zero_closed_form_and_savings():
    res = sway_power_sweep(CS2, alphas_deg=(0.0, 10.0, 20.0), sway_N=(0.1,))
    r0 = res.rows[0]
    # alpha = 0: bow gives Y, the yaw moment 1.14 Y is cancelled by differential thrust
    # 0.075 (F1 - F2) = -1.14 Y with F1 + F2 = 0 (B of (7.11)-(7.12)), thrust (E.5)
    Y = 0.1
    F1 = -1.14 * Y / 0.15
    assert r0.omega_hz[0] == pytest.approx(-np.sqrt(-F1 / 5.05e-3), rel=1e-9)
    assert r0.omega_hz[1] == pytest.approx(np.sqrt(-F1 / 3.74e-3), rel=1e-9)
    assert r0.omega_hz[2] == pytest.approx(np.sqrt(Y / 1.84e-4), rel=1e-9)
    # the power |omega|^3 of (E.5) at these closed-form shaft speeds, and the ratios to it
    P0 = (-F1 / 5.05e-3) ** 1.5 + (-F1 / 3.74e-3) ** 1.5
    assert r0.power_main == pytest.approx(P0, rel=1e-9)
    assert r0.power_tunnel == pytest.approx((Y / 1.84e-4) ** 1.5, rel=1e-9)
    rel = [r.power_main / P0 for r in res.rows]
    assert [r.power_main_rel for r in res.rows] == pytest.approx(rel, rel=1e-9)
    assert rel[1] < 0.25 and rel[2] < rel[1]   # wider sector: less power
    assert all(not r.saturated for r in res.rows)
    assert res.rows[2].delta_deg[1] > 0 and res.rows[2].delta_deg[0] == 0   # starboard rudder, inward
    assert "P_main/P0" in res.table()
