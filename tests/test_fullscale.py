"""Conditioning: a full-scale vessel (masses ~1e7 kg, yaw inertia ~4e9 kg m^2, Fossen, Sagatun and Sorensen 1996)
gets the same certified numbers as the model-scale one."""

import numpy as np
import pytest

from dpdesign.certify.norms import hinf_hamiltonian, hinf_lmi
from dpdesign.certify.rmax import RmaxSolver, check_certificate
from dpdesign.control.closedloop import AccelerationFilter, closed_loop
from dpdesign.control.tuning import pole_placement, virtual_mass

# Fossen, Sagatun and Sorensen (1996) supply vessel; D is not symmetric
M = np.array([[6.7644e6, 0, 0], [0, 1.13412e7, -3.40157e7], [0, -3.40157e7, 4.45238e9]])
D = np.array([[7.7032e4, 0, 0], [0, 2.54549e5, -2.03312e6], [0, -6.72242e5, 3.84811e8]])


@pytest.fixture(scope="module")
def fullscale():
    f = AccelerationFilter.lowpass(2.0, [0, 1])
    Ka = np.array([[M[0, 0], 0.0], [0.0, M[1, 1]], [0.0, 0.0]])
    Ma = virtual_mass(M, Ka, f.dc_gain, f.Pi)
    pp = pole_placement(D, np.diag([0.08, 0.08, 0.1]), 0.9 * np.eye(3), Ma, Ki_bar=1e-5 * np.eye(3))
    return closed_loop(M, D, pp.Ki, pp.Kp, pp.Kd, Ka, f)


@pytest.mark.parametrize("inp,out", [("w_surge", "x"), ("w_surge", "tau_surge"), ("w_sway", "y"),
                                     ("w_sway", "tau_sway"), ("w_yaw", "psi"), ("w_yaw", "tau_yaw")])
def test_full_scale_hinf_methods_agree(fullscale, inp, out):
    ch = fullscale.channel(inp, out)
    ham = hinf_hamiltonian(ch.A, ch.B, ch.C).value
    lmi = hinf_lmi(ch.A, ch.B, ch.C)
    assert abs(lmi.value - ham) <= 1e-4 * ham
    assert lmi.certified_bound >= ham * (1 - 1e-9)


def test_full_scale_rmax_is_certified_and_unit_consistent(fullscale):
    """Scaling time by c scales r_max by 1/c: r_max(A) for the full-scale loop equals
    r_max(c A) / c, an exact identity checked through two independent solves."""
    res = RmaxSolver().solve(fullscale.A, fullscale.S_T, fullscale.mirror)
    assert res.converged and check_certificate(fullscale.A, fullscale.S_T, res.P, res.rmax_rad_s).ok
    c = 50.0
    res_c = RmaxSolver().solve(c * fullscale.A, fullscale.S_T, fullscale.mirror)
    assert res_c.rmax_rad_s / c == pytest.approx(res.rmax_rad_s, rel=2.5e-3)
