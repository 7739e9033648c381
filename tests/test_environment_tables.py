"""Tabulated environmental loads (dpdesign/modelling/environment.py): periodic interpolation,
the table at its nodes, q = 0.5 rho V^2 A C in closed form, and the analytic defaults unchanged."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dpdesign.modelling.environment import (
    Current,
    CurrentCoefficients,
    DriftCoefficient,
    DriftTable,
    Wind,
    WindCoefficients,
    current_force,
    mean_drift_force,
    mean_drift_force_sea,
    periodic_interp,
    relative_flow,
    wind_force,
)
from dpdesign.modelling.waves import SeaState, wave_components

ANG = np.array([0.0, 90.0, 180.0, 270.0])
WIND = WindCoefficients(angles_deg=ANG, C_X=np.array([-0.6, 0.0, 0.8, 0.0]), C_Y=np.array([0.0, -0.9, 0.0, 0.9]),
                        C_N=np.array([0.0, -0.05, 0.0, 0.05]), frontal_area_m2=240.0, lateral_area_m2=720.0,
                        length_m=76.2, density_kg_m3=1.226)


def test_interpolation_is_periodic_and_matches_the_nodes():
    for a, cx in zip(ANG, WIND.C_X):
        assert WIND.coefficients(a)[0] == cx
        assert WIND.coefficients(a + 360.0)[0] == cx and WIND.coefficients(a - 720.0)[0] == cx
    # between 270 and 360 (= 0) the last point joins the first: C_X(315) = (0 + -0.6) / 2
    assert WIND.coefficients(315.0)[0] == pytest.approx(-0.3)
    # 359.9 deg is 0.1 deg before the node at 0: C_X = -0.6 * (1 - 0.1 / 90)
    assert WIND.coefficients(359.9)[0] == pytest.approx(-0.6 * (89.9 / 90.0))
    assert abs(WIND.coefficients(359.9)[0] - WIND.coefficients(0.0)[0]) < 1e-3
    # a table not starting at 0: the wrap joins 300 and 60 across 360
    assert periodic_interp(0.0, np.array([60.0, 300.0]), np.array([1.0, 0.0])) == pytest.approx(0.5)


def test_wind_force_is_q_times_area_times_coefficient():
    V = 20.0                                          # head wind 20 m/s
    q = 0.5 * 1.226 * V * V                           # 245.2 Pa
    f = WIND.force(V, 0.0)
    assert f[0] == pytest.approx(q * 240.0 * -0.6) and f[0] == pytest.approx(-35308.8)
    f = WIND.force(V, 90.0)                           # from starboard: pushed to port, bow to port
    assert f[1] == pytest.approx(q * 720.0 * -0.9) and f[2] == pytest.approx(q * 720.0 * 76.2 * -0.05)


def test_relative_wind_angle_convention():
    # a wind running towards 180 deg (south) meets a vessel heading north (psi = 0) head on
    V, g = relative_flow(10.0, math.pi, 0.0, 0.0, 0.0)
    assert V == pytest.approx(10.0) and g == pytest.approx(0.0)
    # running towards west (-90 deg) it comes from the east: the starboard side of a north heading
    assert relative_flow(10.0, -math.pi / 2, 0.0, 0.0, 0.0)[1] == pytest.approx(90.0)
    # at rest in calm air the vessel moving ahead at 5 m/s feels a 5 m/s head wind
    assert relative_flow(0.0, 0.0, 0.3, 5.0, 0.0) == pytest.approx((5.0, 0.0))
    w = Wind(speed_m_s=20.0, direction_rad=math.pi)
    assert wind_force(w, 0.0, 0.0, 0.0, WIND)[0] == pytest.approx(-35308.8)


def test_analytic_default_is_unchanged():
    w = Wind(speed_m_s=15.0, direction_rad=0.7, rho_a=1.226, A_T_m2=200.0, A_L_m2=600.0, length_m=70.0,
             c_x=0.7, c_y=0.9, c_n=0.1)
    for psi, u, v in [(0.0, 0.0, 0.0), (1.0, 0.5, -0.2), (-2.0, 1.5, 0.3)]:
        assert wind_force(w, psi, u, v) == w.force(psi, u, v)
    # the analytic shape is the table C_X = -c_x cos(gamma), C_Y = -c_y sin(gamma), C_N = c_n sin(2 gamma)
    # over the angle gamma the wind comes from (gamma = g + 180 deg)
    a = np.arange(0.0, 360.0, 0.25)
    r = np.deg2rad(a)
    tab = WindCoefficients(angles_deg=a, C_X=-0.7 * np.cos(r), C_Y=-0.9 * np.sin(r), C_N=0.1 * np.sin(2 * r),
                           frontal_area_m2=200.0, lateral_area_m2=600.0, length_m=70.0, density_kg_m3=1.226)
    for psi, u, v in [(0.0, 0.0, 0.0), (1.0, 0.5, -0.2), (-2.0, 1.5, 0.3)]:
        assert np.allclose(wind_force(w, psi, u, v, tab), w.force(psi, u, v), rtol=1e-4, atol=1e-6 * 3e5)


def test_current_force():
    tab = CurrentCoefficients(angles_deg=ANG, C_X=np.array([-0.07, 0, 0.07, 0]), C_Y=np.array([0, -0.8, 0, 0.8]),
                              C_N=np.zeros(4), frontal_area_m2=102.0, lateral_area_m2=457.0, length_m=76.2,
                              density_kg_m3=1025.0)
    # a 1 m/s current running towards port (-90 deg) on a vessel heading 0 comes from starboard
    f = current_force(Current(1.0, -math.pi / 2), 0.0, 0.0, 0.0, tab)
    assert f[1] == pytest.approx(0.5 * 1025.0 * 457.0 * -0.8) and f[0] == pytest.approx(0.0, abs=1e-9)


DRIFT = DriftTable(directions_deg=np.array([0.0, 90.0, 180.0, 270.0]), periods_s=np.array([4.0, 8.0, 16.0]),
                   values=np.stack([np.array([[-80e3, -40e3, -10e3], [0, 0, 0], [80e3, 40e3, 10e3], [0, 0, 0]]),
                                    np.array([[0, 0, 0], [-300e3, -150e3, -20e3], [0, 0, 0], [300e3, 150e3, 20e3]]),
                                    np.zeros((4, 3))], axis=-1))


def test_drift_table_periodic_in_direction_linear_in_period():
    assert DRIFT(0.0, 8.0)[0] == -40e3 and DRIFT(360.0, 8.0)[0] == -40e3        # node, and periodic
    assert DRIFT(0.0, 6.0)[0] == pytest.approx(-60e3)                            # linear in the period
    assert DRIFT(0.0, 30.0)[0] == -10e3 and DRIFT(0.0, 2.0)[0] == -80e3          # held outside
    assert DRIFT(315.0, 8.0)[0] == pytest.approx(-20e3)                          # 270 joins 0 across 360
    assert DRIFT(315.0, 8.0)[1] == pytest.approx(75e3)
    assert abs(DRIFT(359.9, 4.0)[0] - DRIFT(0.0, 4.0)[0]) < 0.01 * 80e3
    H = DRIFT.coefficient(0.0)
    assert np.all(np.diff(H.omega) > 0)
    assert np.allclose(H(np.array([2 * np.pi / 8.0])), [[-40e3, 0.0, 0.0]])


def test_mean_drift_of_a_sea_state():
    """With a constant coefficient H the mean drift is H * 2 m0 = H Hs^2 / 8 (m0 = (Hs / 4)^2,
    over the band that holds ~all of m0), and the table's mean equals the components' sum."""
    flat = DriftTable(np.array([0.0, 180.0]), np.array([4.0, 20.0]),
                      np.stack([np.full((2, 2), -85e3), np.zeros((2, 2)), np.zeros((2, 2))], axis=-1))
    sea = SeaState(Hs_m=4.0, Tp_s=10.0)
    m = mean_drift_force_sea(flat, sea)
    assert m[0] == pytest.approx(-85e3 * 4.0 ** 2 / 8.0, rel=0.01)      # -170 kN (99 % of m0 in the band)
    comp = wave_components(sea, np.random.default_rng(1), n=2000)
    H = DRIFT.coefficient(0.0)
    assert mean_drift_force(comp, H)[0] == pytest.approx(mean_drift_force_sea(DRIFT, sea)[0], rel=0.02)
    assert isinstance(H, DriftCoefficient)
