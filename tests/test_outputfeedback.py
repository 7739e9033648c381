"""Linear output feedback (dpdesign/outputfeedback.py): plant + observer + controller, (5.71)-(5.72).

Known answers: the separation principle (Theorem 5.4, linear case: the loop's poles are the
state-feedback poles of (5.50) and the observer's eigenvalues), the Hamiltonian H-inf norm
against a frequency sweep, and zero DC gain from a constant disturbance to the position
(integral action on eta^, and the observer's bias absorbs the force).  The w1 -> x gains of
the two IMU tunings are the mechanism behind the head-seas results (specs/observers/cs2-imu-dp.yaml).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dpdesign.gainfile import load_gain_file
from dpdesign.norms import freqresp, hinf_hamiltonian, hinf_sweep
from dpdesign.outputfeedback import output_feedback_loop
from dpdesign.sim.estimators import observer_matrices_from_spec

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = ROOT / "tests" / "golden"
OBS = ROOT / "specs" / "observers"
DESIGNS = ("cs2-pid", "cs2-afb-low", "cs2-afb-high")


@pytest.fixture(scope="module")
def observers():
    return {n: observer_matrices_from_spec(OBS / f"{n}.yaml") for n in ("cs2-position", "cs2-imu", "cs2-imu-dp")}


@pytest.fixture(scope="module")
def gains():
    return {d: load_gain_file(GOLDEN / f"{d}.gains.yaml") for d in DESIGNS}


def _hinf(ch):
    return hinf_hamiltonian(ch.A, ch.B, ch.C, ch.D).value


@pytest.mark.parametrize("obs", ["cs2-position", "cs2-imu", "cs2-imu-dp"])
@pytest.mark.parametrize("design", DESIGNS)
def test_poles_separate_into_controller_and_observer(observers, gains, obs, design):
    loop = output_feedback_loop(gains[design], observers[obs])
    expected = np.concatenate([gains[design].closed_loop().poles, np.linalg.eigvals(observers[obs].A)])
    got = np.sort_complex(loop.poles)
    exp = np.sort_complex(expected)
    assert got.shape == exp.shape
    assert np.max(np.abs(got - exp) / np.maximum(1.0, np.abs(exp))) < 1e-8


def test_constant_disturbance_leaves_no_position_offset(observers, gains):
    loop = output_feedback_loop(gains["cs2-afb-high"], observers["cs2-imu-dp"])
    ch = loop.channel(0, "x")
    dc = -ch.C @ np.linalg.solve(ch.A, ch.B)
    assert abs(dc[0, 0]) < 1e-9
    # ... and the thrust cancels the disturbance exactly: tau1 / w1 -> -1
    ct = loop.channel(0, "tau1")
    assert (-ct.C @ np.linalg.solve(ct.A, ct.B) + ct.D)[0, 0] == pytest.approx(-1.0, abs=1e-9)


def test_hamiltonian_norm_agrees_with_a_frequency_sweep(observers, gains):
    ch = output_feedback_loop(gains["cs2-pid"], observers["cs2-imu-dp"]).channel(0, "x")
    h = hinf_hamiltonian(ch.A, ch.B, ch.C).value
    s, _ = hinf_sweep(ch.A, ch.B, ch.C, n=4000, w_min=1e-4, w_max=1e2)
    assert s <= h * (1 + 1e-9)
    assert s == pytest.approx(h, rel=1e-3)


def test_open_loop_tuning_loses_position_control_and_the_loop_tuning_restores_it(observers, gains):
    """cs2-imu's slow bias loop: the in-loop w1 -> x peak is ~1 m/N, 37x the state-feedback
    0.027 m/N, and the same for all three designs (AFB cannot help); cs2-imu-dp brings it to
    within 4x and AFB lowers it again (ratios 0.91 / 0.87, the simulated s_x are 0.93 / 0.91)."""
    state = {d: _hinf(gains[d].closed_loop().channel("w1", "x")) for d in DESIGNS}
    slow = {d: _hinf(output_feedback_loop(gains[d], observers["cs2-imu"]).channel(0, "x")) for d in DESIGNS}
    fast = {d: _hinf(output_feedback_loop(gains[d], observers["cs2-imu-dp"]).channel(0, "x")) for d in DESIGNS}
    assert state["cs2-pid"] == pytest.approx(0.0269, rel=5e-3)
    for d in DESIGNS:
        assert slow[d] > 20 * state["cs2-pid"]
        assert fast[d] < 4 * state["cs2-pid"]
    assert slow["cs2-afb-high"] / slow["cs2-pid"] > 0.99
    assert fast["cs2-afb-low"] / fast["cs2-pid"] < 0.95
    assert fast["cs2-afb-high"] / fast["cs2-pid"] < 0.9


def test_loop_response_is_the_sum_of_its_parts_at_one_frequency(observers, gains):
    """Independent assembly at s = j w: plant, observer and controller solved as one linear system."""
    g, ob = gains["cs2-afb-low"], observers["cs2-imu-dp"]
    loop = output_feedback_loop(g, ob)
    w = 0.37
    s = 1j * w
    ch = loop.channel(0, "x")
    x_loop = freqresp(ch.A, ch.B, ch.C, ch.D, w)[0, 0]
    # unknowns: eta, tau (3 each), observer z (nz), xi (3), a_f (n_a); w1 = 1
    nz, na = ob.A.shape[0], g.filter.n_a
    Minv = np.linalg.inv(g.M)
    P = np.linalg.inv(g.M * s * s + g.D * s)          # eta = P (tau + w)
    idx = {n: i for i, n in enumerate(ob.inputs)}
    oi = {n: i for i, n in enumerate(ob.outputs)}
    n = 3 + 3 + nz + 3 + na
    A = np.zeros((n, n), complex)
    b = np.zeros(n, complex)
    e1 = np.array([1.0, 0, 0])
    # eta - P tau = P w
    A[0:3, 0:3] = np.eye(3)
    A[0:3, 3:6] = -P
    b[0:3] = P @ e1
    # observer input u = U_eta eta + U_tau tau + U_w w  (y_udot = s^2 eta)
    Ue = np.zeros((len(ob.inputs), 3), complex)
    Ut = np.zeros((len(ob.inputs), 3))
    for k, name in enumerate(ob.inputs):
        if name.startswith("y_") and name.endswith("dot"):
            Ue[k, "uvr".index(name[2])] = s * s
        elif name in ("y_x", "y_y", "y_psi"):
            Ue[k, ("y_x", "y_y", "y_psi").index(name)] = 1.0
        else:
            Ut[k, ("tau_surge", "tau_sway", "tau_yaw").index(name)] = 1.0
    iz = slice(6, 6 + nz)
    A[iz, iz] = s * np.eye(nz) - ob.A
    A[iz, 0:3] = -ob.B @ Ue
    A[iz, 3:6] = -ob.B @ Ut
    eh = ob.C[[oi["x_hat"], oi["y_hat"], oi["psi_hat"]]]
    nh = ob.C[[oi["u_hat"], oi["v_hat"], oi["r_hat"]]]
    ah = ob.C[[oi["udot_hat"], oi["vdot_hat"], oi["rdot_hat"]]]
    Dah = ob.D[[oi["udot_hat"], oi["vdot_hat"], oi["rdot_hat"]]]
    ixi = slice(6 + nz, 9 + nz)
    A[ixi, ixi] = s * np.eye(3)
    A[ixi, iz] = -eh
    iaf = slice(9 + nz, n)
    f = g.filter
    A[iaf, iaf] = s * np.eye(na) - f.A_f
    A[iaf, iz] = -f.B_f @ f.Pi @ ah
    A[iaf, 0:3] = -f.B_f @ f.Pi @ Dah @ Ue
    A[iaf, 3:6] = -f.B_f @ f.Pi @ Dah @ Ut
    # tau + Ki xi + Kp eta^ + Kd nu^ + Ka a_f = 0
    A[3:6, 3:6] = np.eye(3)
    A[3:6, ixi] = g.Ki
    A[3:6, iz] = g.Kp @ eh + g.Kd @ nh
    A[3:6, iaf] = g.Ka
    assert Minv.shape == (3, 3)
    x = np.linalg.solve(A, b)
    assert x[0] == pytest.approx(x_loop, rel=1e-8)


def test_unknown_observer_inputs_are_refused(observers, gains):
    from dataclasses import replace

    ob = replace(observers["cs2-position"], inputs=("y_x", "y_y", "gps_z", "tau_surge", "tau_sway", "tau_yaw"))
    with pytest.raises(ValueError, match="gps_z"):
        output_feedback_loop(gains["cs2-pid"], ob)
