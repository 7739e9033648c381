"""Acceleration feedback as virtual mass in one DOF, thesis section 3.1.1, eq. (3.2)-(3.8).

The surge subsystem of the 3-DOF closed loop (5.50) with zero PID gains is the
1-DOF mass-damper m v' = -d v - Ka a_f + w with a_f' = (-a_f + v')/T_f and
Ka = alpha m; its transfer function must equal (3.6) exactly and its poles must
approach the corner frequencies omega_a, omega_e of (3.8) as T_f / T_m -> 0.
"""

import numpy as np
import pytest

from dpdesign.certify.norms import freqresp
from dpdesign.control.closedloop import AccelerationFilter, closed_loop
from dpdesign.control.tuning import mass_damper_corners

M = np.diag([25.8, 33.8, 2.76])
D = np.diag([2.0, 7.0, 0.5])
Z = np.zeros((3, 3))


def surge_subsystem(alpha, T_f):
    filt = AccelerationFilter.lowpass(T_f, [0])
    Ka = np.array([[alpha * M[0, 0]], [0.0], [0.0]])
    cl = closed_loop(M, D, Z, Z, Z, Ka, filt)
    idx = [6, 9]  # u and a_f1
    return cl.A[np.ix_(idx, idx)], cl.E[idx, 0:1], np.array([[1.0, 0.0]])


@pytest.mark.parametrize("alpha,T_f", [(0.78, 0.5), (2.0, 0.5), (2.0, 0.05), (5.0, 0.01)])
def test_transfer_function_equals_eq_3_6(alpha, T_f):
    A, B, C = surge_subsystem(alpha, T_f)
    m, d = M[0, 0], D[0, 0]
    T_m = m / d
    for w in np.logspace(-4, 3, 60):
        s = 1j * w
        exact = (1 + T_f * s) / (d * ((1 + T_m * s) * (1 + T_f * s) + alpha * T_m * s))
        got = freqresp(A, B, C, np.zeros((1, 1)), w)[0, 0]
        assert abs(got - exact) <= 1e-12 * abs(exact)


@pytest.mark.parametrize("alpha", [0.78, 2.0])
def test_poles_approach_corner_frequencies_eq_3_8(alpha):
    m, d = M[0, 0], D[0, 0]
    T_m = m / d
    errs = []
    for T_f in (1e-1, 1e-2, 1e-3):
        A, _, _ = surge_subsystem(alpha, T_f)
        poles = np.sort(-np.linalg.eigvals(A).real)
        w_a, w_e = mass_damper_corners(m, d, alpha, T_f)
        # exact: product of the roots is 1 / (T_m T_f) = omega_a omega_e (3.7)
        assert np.prod(poles) == pytest.approx(w_a * w_e, rel=1e-10)
        err = max(abs(poles[0] - w_a) / w_a, abs(poles[1] - w_e) / w_e)
        assert err <= 3 * (1 + alpha) ** 2 * T_f / T_m
        errs.append(err)
    # the approximation error is O(T_f / T_m): a tenth of T_f, a tenth of the error
    assert errs[1] < 0.2 * errs[0] and errs[2] < 0.2 * errs[1]


def test_virtual_mass_reduces_mid_band_gain():
    """Between omega_a and omega_e the gain drops by the mass ratio 1 + alpha (Fig. 3.1)."""
    alpha, T_f = 2.0, 0.01
    A, B, C = surge_subsystem(alpha, T_f)
    A0, B0, C0 = surge_subsystem(0.0, T_f)
    w = 3.0  # well inside (omega_a, omega_e) = (0.026, 300) rad/s and above 1/T_m = 0.078
    g = abs(freqresp(A, B, C, np.zeros((1, 1)), w)[0, 0])
    g0 = abs(freqresp(A0, B0, C0, np.zeros((1, 1)), w)[0, 0])
    assert g0 / g == pytest.approx(1 + alpha, rel=2e-2)
