"""Closed-loop matrices (5.21) / (5.50) against the rotation-free characteristic polynomial (5.58)."""

import numpy as np
import pytest

from dpdesign.files.gain_views import GainFileKind
from dpdesign.files.gainfile import load_gain_file


def test_pid_surge_poles_are_roots_of_eq_5_58(cs2_results):
    """Surge is decoupled: s^3 + 2 zeta omega s^2 + omega^2 s + ki / m = 0 (5.58)-(5.61)."""
    cl = cs2_results["cs2-pid"].design.closed_loop
    idx = [0, 3, 6]  # xi_x, x, u
    poles = np.sort_complex(np.linalg.eigvals(cl.A[np.ix_(idx, idx)]))
    w, z, m = 1.2, 1.0, 25.8
    expected = np.sort_complex(np.roots([1.0, 2 * z * w, w * w, 0.02 / m]))
    assert np.allclose(poles, expected, rtol=1e-9)
    # and these are poles of the full 9-state A_c
    full = np.linalg.eigvals(cl.A)
    for p in expected:
        assert np.min(np.abs(full - p)) < 1e-9 * max(1, abs(p))


def test_afb_poles_converge_to_pid_poles_as_filter_gets_fast(cs2_results):
    """Step 1 of 5.4.2: for T_f -> 0, Ka a_f -> Ka Pi nu_dot is a pure mass change, so the AFB
    design with M_a = M + Ka Pi has the PID's poles (5.58).  The critically damped double roots
    (Lambda = I) split like sqrt(T_f), so the shift is large at T_f = 0.5 s (reported, 27 %)."""
    from dpdesign.control.closedloop import AccelerationFilter, closed_loop
    from dpdesign.control.tuning import pole_placement, virtual_mass

    d = cs2_results["cs2-afb-high"].design
    pid = cs2_results["cs2-pid"].design.closed_loop.poles
    shifts = []
    for T_f in (1e-2, 1e-4, 1e-6):
        f = AccelerationFilter.lowpass(T_f, [0, 1])
        Ma = virtual_mass(d.vessel.M, d.Ka, f.dc_gain, f.Pi)
        # constant Ki_bar = M_a^-1 Ki (5.61), equal to the PID's M^-1 Ki; the thesis's experiment kept
        # Ki = 0.02 I instead, which moves only the slow integral poles ("K_bar_i was not constant")
        Ki_bar = np.linalg.solve(d.vessel.M, d.tuning.Ki)
        pp = pole_placement(d.vessel.D, d.tuning.Omega, d.tuning.Lambda, Ma, Ki_bar=Ki_bar)
        afb = closed_loop(d.vessel.M, d.vessel.D, pp.Ki, pp.Kp, pp.Kd, d.Ka, f).poles
        shifts.append(max(np.min(np.abs(afb - p)) / abs(p) for p in pid))
        # the two extra poles are fast filter poles near -(1 + gamma) / T_f and -1 / T_f
        assert np.sort(afb.real)[0] < -0.5 / T_f
    assert shifts[0] > 10 * shifts[2] and shifts[2] < 1e-2
    assert shifts[1] < shifts[0] / 3


def test_disturbance_enters_through_minv(cs2_results):
    cl = cs2_results["cs2-afb-low"].design.closed_loop
    M = cs2_results["cs2-afb-low"].design.vessel.M
    assert np.allclose(cl.E[6:9], np.linalg.inv(M))
    f = cs2_results["cs2-afb-low"].design.filter
    assert np.allclose(cl.E[9:], f.B_f @ f.Pi @ np.linalg.inv(M))


@pytest.mark.parametrize("name", ["cs2-pid", "cs2-afb-low", "cs2-afb-high"])
def test_gain_file_round_trip_rebuilds_the_closed_loop(cs2_gainfiles, cs2_results, name):
    gf = load_gain_file(cs2_gainfiles[name])
    cl = gf.closed_loop()
    ref = cs2_results[name].design.closed_loop
    assert np.array_equal(cl.A, ref.A) and np.array_equal(cl.E, ref.E)
    assert gf.kind is GainFileKind.CONTROLLER
    assert gf.stored_rmax_deg_s == pytest.approx(np.rad2deg(gf.stored_rmax_rad_s))
    assert len(gf.spec_sha256) == 64
    assert gf.Ki.shape == gf.Kp.shape == gf.Kd.shape == (3, 3) and gf.Ka.shape == (3, gf.filter.n_a)
