"""Linear output feedback (dpdesign/control/outputfeedback.py): plant + observer + controller, (5.71)-(5.72).

Known answers: the separation principle (Theorem 5.4, linear case: the loop's poles are the
state-feedback poles of (5.50) and the observer's eigenvalues), the Hamiltonian H-inf norm
against a frequency sweep, and zero DC gain from a constant disturbance to the position
(integral action on eta^, and the observer's bias absorbs the force).  The w1 -> x gains of
the two IMU tunings are the mechanism behind the head-seas results (specs/observers/cs2-imu-dp.yaml).
The assembly, including the algebraic loop through an observer's feed-through of tau and of
the measurements into eta^, nu^, is checked against an independent one-shot complex solve at
s = j w.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dpdesign.certify.norms import freqresp, hinf_hamiltonian, hinf_sweep
from dpdesign.control.outputfeedback import output_feedback_loop
from dpdesign.files.gainfile import load_gain_file
from dpdesign.pipeline.inputs import observer_matrices_from_spec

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


def _independent_response(g, ob, w: float) -> np.ndarray:
    """[eta; tau] at s = j w for w1 = 1, assembled from the parts and solved as one complex
    linear system: plant, observer (with its full D: feed-through of the measurements and of
    tau into every estimate), integrator, acceleration filter and law."""
    s = 1j * w
    nz, na = ob.A.shape[0], g.filter.n_a
    # unknowns: eta, tau (3 each), observer z (nz), xi (3), a_f (n_a)
    P = np.linalg.inv(g.M * s * s + g.D * s + g.G)          # eta = P (tau + w)
    oi = {n: i for i, n in enumerate(ob.outputs)}
    n = 3 + 3 + nz + 3 + na
    A = np.zeros((n, n), complex)
    b = np.zeros(n, complex)
    # eta - P tau = P w
    A[0:3, 0:3] = np.eye(3)
    A[0:3, 3:6] = -P
    b[0:3] = P @ np.array([1.0, 0, 0])
    # observer input u = Ue eta + Ut tau  (y_u = s eta_1, y_udot = s^2 eta_1, ...)
    Ue = np.zeros((len(ob.inputs), 3), complex)
    Ut = np.zeros((len(ob.inputs), 3))
    for k, name in enumerate(ob.inputs):
        if name in ("y_x", "y_y", "y_psi"):
            Ue[k, ("y_x", "y_y", "y_psi").index(name)] = 1.0
        elif name in ("y_u", "y_v", "y_r"):
            Ue[k, ("y_u", "y_v", "y_r").index(name)] = s
        elif name in ("y_udot", "y_vdot", "y_rdot"):
            Ue[k, ("y_udot", "y_vdot", "y_rdot").index(name)] = s * s
        else:
            Ut[k, ("tau_surge", "tau_sway", "tau_yaw").index(name)] = 1.0

    def estimate(names):
        """(coefficient of z, of eta, of tau) of an estimate C z + D u."""
        rows = [oi[m] for m in names]
        return ob.C[rows], ob.D[rows] @ Ue, ob.D[rows] @ Ut

    iz = slice(6, 6 + nz)
    A[iz, iz] = s * np.eye(nz) - ob.A
    A[iz, 0:3] = -ob.B @ Ue
    A[iz, 3:6] = -ob.B @ Ut
    eh = estimate(("x_hat", "y_hat", "psi_hat"))
    nh = estimate(("u_hat", "v_hat", "r_hat"))
    # s xi - eta^ = 0
    ixi = slice(6 + nz, 9 + nz)
    A[ixi, ixi] = s * np.eye(3)
    A[ixi, iz], A[ixi, 0:3], A[ixi, 3:6] = -eh[0], -eh[1], -eh[2]
    # tau + Ki xi + Kp eta^ + Kd nu^ + Ka a_f = 0
    A[3:6, 3:6] = np.eye(3) + g.Kp @ eh[2] + g.Kd @ nh[2]
    A[3:6, 0:3] = g.Kp @ eh[1] + g.Kd @ nh[1]
    A[3:6, ixi] = g.Ki
    A[3:6, iz] = g.Kp @ eh[0] + g.Kd @ nh[0]
    if na:
        # (s I - A_f) a_f - B_f Pi nu'^ = 0
        ah = estimate(("udot_hat", "vdot_hat", "rdot_hat"))
        f = g.filter
        iaf = slice(9 + nz, n)
        A[iaf, iaf] = s * np.eye(na) - f.A_f
        A[iaf, iz], A[iaf, 0:3], A[iaf, 3:6] = (-f.B_f @ f.Pi @ c for c in ah)
        A[3:6, iaf] = g.Ka
    return np.linalg.solve(A, b)[:6]


def _loop_response(loop, w: float) -> np.ndarray:
    """[x, y, psi, tau1, tau2, tau3] of the assembled loop at s = j w for w1 = 1."""
    out = []
    for o in ("x", "y", "psi", "tau1", "tau2", "tau3"):
        ch = loop.channel(0, o)
        out.append(freqresp(ch.A, ch.B, ch.C, ch.D, w)[0, 0])
    return np.array(out)


def test_loop_response_is_the_sum_of_its_parts_at_one_frequency(observers, gains):
    """Independent assembly at s = j w: plant, observer and controller solved as one linear system."""
    g, ob = gains["cs2-afb-low"], observers["cs2-imu-dp"]
    w = 0.37
    got, exp = _loop_response(output_feedback_loop(g, ob), w), _independent_response(g, ob, w)
    assert got[0] == pytest.approx(exp[0], rel=1e-8)
    assert got[3] == pytest.approx(exp[3], rel=1e-8)


def _with_feedthrough(ob, d: float):
    """ob with D = d in the rows of x_hat and u_hat, columns tau_surge and y_x."""
    D = ob.D.copy()
    oi, ii = {n: i for i, n in enumerate(ob.outputs)}, {n: i for i, n in enumerate(ob.inputs)}
    for row in ("x_hat", "u_hat"):
        for col in ("tau_surge", "y_x"):
            D[oi[row], ii[col]] = d
    return replace(ob, D=D, name=f"{ob.name}+D")


@pytest.mark.parametrize("design", ["cs2-pid", "cs2-afb-low"])
def test_algebraic_loop_through_observer_feedthrough_matches_independent_assembly(observers, gains, design):
    """A synthetic observer whose x_hat and u_hat feed tau_surge and y_x straight through: the
    law is then tau = L_x x + L_tau tau with L_tau != 0, solved once by the assembly.  Checked
    against the one-shot complex solve at s = j w, which has tau as an unknown."""
    g, ob = gains[design], _with_feedthrough(observers["cs2-position"], 0.05)
    oi, ii = {n: i for i, n in enumerate(ob.outputs)}, {n: i for i, n in enumerate(ob.inputs)}
    L_tau_11 = -(g.Kp[0, 0] * ob.D[oi["x_hat"], ii["tau_surge"]] + g.Kd[0, 0] * ob.D[oi["u_hat"], ii["tau_surge"]])
    assert abs(L_tau_11) > 1.0        # a strong algebraic loop: ignoring it would be far off
    loop = output_feedback_loop(g, ob)
    for w in (0.05, 0.37, 2.0):
        got, exp = _loop_response(loop, w), _independent_response(g, ob, w)
        for k in (0, 3):              # x and tau1
            assert got[k] == pytest.approx(exp[k], rel=1e-8)
        assert np.max(np.abs(got - exp)) <= 1e-8 * np.max(np.abs(exp))
        # the feed-through changes the response (the test is not passed by the unmodified observer)
        plain = _loop_response(output_feedback_loop(g, observers["cs2-position"]), w)
        assert abs(plain[0] - got[0]) > 1e-3 * abs(got[0])


def test_singular_algebraic_loop_is_refused(observers, gains):
    """d = -1 / (Kp_11 + Kd_11) makes L_tau_11 = 1, so I - L_tau is singular."""
    g = gains["cs2-pid"]
    ob = _with_feedthrough(observers["cs2-position"], 0.0)
    D = ob.D.copy()
    oi, ii = {n: i for i, n in enumerate(ob.outputs)}, {n: i for i, n in enumerate(ob.inputs)}
    d = -1.0 / (g.Kp[0, 0] + g.Kd[0, 0])
    D[oi["x_hat"], ii["tau_surge"]] = D[oi["u_hat"], ii["tau_surge"]] = d
    with pytest.raises(ValueError, match=r"observer 'cs2-position\+D'.*singular.*condition number"):
        output_feedback_loop(g, replace(ob, D=D))


def _without_acceleration_outputs(ob):
    keep = [i for i, n in enumerate(ob.outputs) if n not in ("udot_hat", "vdot_hat", "rdot_hat")]
    return replace(ob, C=ob.C[keep], D=ob.D[keep], outputs=tuple(ob.outputs[i] for i in keep),
                   name=f"{ob.name}-noacc")


def test_pid_accepts_an_observer_without_acceleration_outputs(observers, gains):
    """n_a = 0: nu'^ is not used, so the udot_hat, vdot_hat, rdot_hat outputs are optional
    and dropping them changes nothing (same poles, same response)."""
    full = observers["cs2-position"]
    short = _without_acceleration_outputs(full)
    assert len(short.outputs) == len(full.outputs) - 3
    a, b = output_feedback_loop(gains["cs2-pid"], full), output_feedback_loop(gains["cs2-pid"], short)
    assert a.A.shape == b.A.shape
    assert np.max(np.abs(a.poles - b.poles) / np.maximum(1.0, np.abs(a.poles))) < 1e-12
    assert np.allclose(_loop_response(a, 0.37), _loop_response(b, 0.37), rtol=1e-12, atol=0)


def test_acceleration_feedback_needs_the_acceleration_outputs(observers, gains):
    short = _without_acceleration_outputs(observers["cs2-position"])
    with pytest.raises(ValueError, match=r"observer 'cs2-position-noacc' has no outputs \['udot_hat'.*n_a = 2"):
        output_feedback_loop(gains["cs2-afb-low"], short)


def test_unknown_observer_inputs_are_refused(observers, gains):
    ob = replace(observers["cs2-position"], inputs=("y_x", "y_y", "gps_z", "tau_surge", "tau_sway", "tau_yaw"))
    with pytest.raises(ValueError, match=r"observer 'cs2-position': inputs \['gps_z'\]"):
        output_feedback_loop(gains["cs2-pid"], ob)
