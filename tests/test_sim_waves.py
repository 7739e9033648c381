"""Waves, drift and the reference trajectory (dpdesign.modelling.waves / drift / reference)."""

import numpy as np
from scipy import integrate, signal

from dpdesign.control.reference import SetPoint, reference_trajectory
from dpdesign.modelling.environment import DriftCoefficient, drift_force, drift_force_direct, mean_drift_force
from dpdesign.modelling.kinematics import R
from dpdesign.modelling.waves import SeaState, elevation, jonswap_scaled, wave_components

SEA = SeaState(Hs_m=0.02, Tp_s=0.75, gamma=3.3)   # thesis 6.3.1


def test_scaled_jonswap_has_significant_height_hs():
    m0, _ = integrate.quad(lambda w: float(jonswap_scaled(np.array([w]), SEA)[0]), 0.05 * SEA.omega_p,
                           12 * SEA.omega_p, points=[SEA.omega_p], limit=400)
    assert abs(4 * np.sqrt(m0) - SEA.Hs_m) < 1e-6 * SEA.Hs_m


def test_elevation_variance_is_hs_over_4_squared_within_statistical_tolerance():
    # sample variance of a Gaussian process over a record T: std(var^) ~ sqrt(2 pi / T int S^2 dw)
    T, h = 1800.0, 0.05
    t = np.arange(0, T, h)
    w = np.linspace(0.05 * SEA.omega_p, 12 * SEA.omega_p, 20001)
    S = jonswap_scaled(w, SEA)
    tol = 4.0 * np.sqrt(2 * np.pi / T * np.trapezoid(S ** 2, w))
    target = (SEA.Hs_m / 4) ** 2
    for seed in range(3):
        comp = wave_components(SEA, np.random.default_rng(seed), 200)
        z = elevation(comp, t)
        assert abs(np.var(z) - target) < tol + 0.01 * target   # 1 %: spectrum tails outside the band
    assert tol < 0.15 * target   # meaningful: 30 min resolve the variance to 2.5 % (1 sigma)


def test_elevation_spectral_peak_is_at_the_jonswap_peak():
    T, h = 1800.0, 0.05
    t = np.arange(0, T, h)
    comp = wave_components(SEA, np.random.default_rng(7), 200)
    f, P = signal.welch(elevation(comp, t), fs=1 / h, nperseg=2048)
    w_peak = 2 * np.pi * f[np.argmax(P)]
    dw = 2 * np.pi / (2048 * h)
    assert abs(w_peak - SEA.omega_p) <= 0.04 * SEA.omega_p + dw   # 8.38 rad/s (thesis 6.3.1)


def test_same_seed_same_waves_different_seed_different_waves():
    t = np.linspace(0, 100, 2001)
    z1 = elevation(wave_components(SEA, np.random.default_rng(5)), t)
    z2 = elevation(wave_components(SEA, np.random.default_rng(5)), t)
    z3 = elevation(wave_components(SEA, np.random.default_rng(6)), t)
    assert np.array_equal(z1, z2) and np.max(np.abs(z1 - z3)) > 1e-3


def test_newman_drift_equals_the_direct_double_sum():
    comp = wave_components(SEA, np.random.default_rng(2), 60)
    H = DriftCoefficient(np.array([5.0, 8.0, 15.0]), np.array([[-900.0, 10, 1], [-1400, 20, 2], [-500, 0, 0]]))
    ts = np.array([0.0, 13.7, 250.3])
    fast = drift_force(comp, H, ts)
    for i, ti in enumerate(ts):
        assert np.allclose(fast[i], drift_force_direct(comp, H, ti), rtol=1e-10, atol=1e-15)


def test_newman_drift_time_average_is_the_mean_drift():
    comp = wave_components(SEA, np.random.default_rng(4), 200)
    H = DriftCoefficient(np.zeros(0), np.array([-1400.0, 0.0, 0.0]))
    t = np.arange(0, 3600.0, 0.05)
    f = drift_force(comp, H, t)
    mean = mean_drift_force(comp, H)
    assert abs(np.mean(f[:, 0]) - mean[0]) < 0.1 * abs(mean[0])
    assert mean[0] < 0 and np.allclose(mean[0], -1400 * np.sum(comp.amplitude ** 2))


def test_reference_about_a_centre_of_rotation_satisfies_eta_d_dot_equals_R_nu_d():
    # thesis 5.2: the trajectory (5.8)-(5.10) satisfies eta_d' = R(psi_d) nu_d; nu_d' is d/dt nu_d
    sps = (SetPoint(1.0, (0.5, -0.3, np.deg2rad(40.0)), 20.0),)
    t = np.linspace(0, 25, 25001)
    ref = reference_trajectory(sps, (0.8, 0.1), t)
    deta = np.gradient(ref.eta_d, t, axis=0)
    Rnu = np.array([R(p) @ n for p, n in zip(ref.eta_d[:, 2], ref.nu_d)])
    assert np.max(np.abs(deta - Rnu)[5:-5]) < 1e-6
    dnu = np.gradient(ref.nu_d, t, axis=0)
    assert np.max(np.abs(dnu - ref.nud_d)[5:-5]) < 1e-5
    # the COR itself ends at the set-point: eta_d + R(psi_d) r_br
    end = ref.eta_d[-1] + R(ref.eta_d[-1, 2]) @ np.array([0.8, 0.1, 0.0])
    assert np.allclose(end, [0.5, -0.3, np.deg2rad(40.0)])
