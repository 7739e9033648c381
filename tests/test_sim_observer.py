"""The wave-filtering observer in the simulator (dpdesign/sim/estimators.py, sensors.py, loop.py).

Reference values come from closed forms and from the observer's own linear model:

* steady state of the simplified observer (4.76)-(4.80) with exact measurements and a constant
  Earth-fixed disturbance: eta^ = eta, nu^ = nu, b^ = b (the model (4.68): nu' = M^-1(R^T b + tau - D nu));
* the discretised observer's frequency response H(e^{jwh}) = C (e^{jwh} I - Phi)^-1 Gamma + D applied to
  the wave motion (superposition over the JONSWAP components), and the notch of (4.101);
* rotation equivariance (Lemma 4.1 / (4.66): the observer commutes with T(psi));
* the separation principle of linear output feedback (5.4.3, Thm 5.4): with the force the plant gets,
  the estimation error does not depend on the controller;
* the complementary-filter VRU (3.3.2): with exact angle increments its only wave-frequency error is
  the correction k_c/(s + k_c) of the accelerometer attitude (3.23)-(3.24), i.e. -k_c/(s + k_c) a_x.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.scenario_spec import load_scenario
from dpdesign.files.vessel_spec import load_vessel
from dpdesign.modelling.constants import GRAVITY
from dpdesign.modelling.plant import PlantDynamics, plant_model
from dpdesign.modelling.waves import wave_components, wave_motion
from dpdesign.pipeline.inputs import observer_matrices_from_spec
from dpdesign.sim.estimators import LinearObserverEstimator, foh
from dpdesign.sim.loop import simulate
from dpdesign.sim.scenario import Sensors
from dpdesign.sim.sensors import Imu, ImuSpec, PositionSensorSpec

ROOT = Path(__file__).resolve().parents[1]
OBS_SPEC = ROOT / "specs" / "observers" / "cs2-imu.yaml"
HEAD = ROOT / "specs" / "scenarios" / "cs2-head-seas.yaml"
VESSEL = ROOT / "specs" / "vessels" / "cybership2.yaml"
H = 0.05


@pytest.fixture(scope="module")
def mats():
    return observer_matrices_from_spec(OBS_SPEC)


@pytest.fixture(scope="module")
def head():
    return load_scenario(HEAD)


def R(psi):
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def open_loop(mats, psi0, tau_body, b_earth, n, waves=None, s0=None):
    """Design-model plant driven by a known body force and an Earth-fixed disturbance, exact 20 Hz
    position, noise-free IMU with the dynamic compensator, the observer in two phases per step.
    Returns (truth (n x 9: eta, nu, nu'), estimates (n x 9), final bias b^ (Earth))."""
    v = load_vessel(VESSEL)
    plant = PlantDynamics(plant_model(v, "design"))
    est = LinearObserverEstimator(mats, H)
    imu = Imu(ImuSpec(compensator="dynamic"), H)
    imu.load(np.zeros((n, 3, 1)), np.zeros((n, 3, 1)))     # noise-free
    s = tuple(s0) if s0 is not None else (0.0, 0.0, psi0, 0.0, 0.0, 0.0)
    est.initialise(np.array(s[:3]))
    wp = np.zeros((n, 5)) if waves is None else waves.pos
    wa = np.zeros((n, 5)) if waves is None else waves.acc
    wv = np.zeros((n, 5)) if waves is None else waves.vel
    truth, hat = np.zeros((n, 9)), np.zeros((n, 9))
    tau = np.asarray(tau_body, float)
    for k in range(n):
        f = tuple(tau + R(s[2]).T @ b_earth)
        d = plant.derivative(s, f, (0.0, 0.0, 0.0))
        c, sn = math.cos(s[2]), math.sin(s[2])
        y = (s[0] + c * wp[k, 0] - sn * wp[k, 1], s[1] + sn * wp[k, 0] + c * wp[k, 1], s[2] + wp[k, 2])
        ax, ay, r_m = imu.measure(k, k, d[3] + wa[k, 0], d[4] + wa[k, 1], s[3] + wv[k, 0], s[4] + wv[k, 1],
                                  s[5] + wv[k, 2], wp[k, 3], wp[k, 4])
        eta_h, nu_h = est.estimate(k, y, (ax, ay), r_m, None)
        nud_h = est.propagate(tau[:, None])
        truth[k] = np.r_[s, d[3:]]
        hat[k] = np.r_[np.ravel(eta_h), nu_h[:, 0], nud_h[:, 0]]
        s = plant.step(s, f, (0.0, 0.0, 0.0), H)
    return truth, hat, est.bias()[:, 0]


def test_constant_disturbance_steady_state_is_exact_in_the_earth_frame(mats):
    """(a) Closed form: at psi0 = 30 deg with tau = D nu0 - R^T(psi0) b the vessel moves at constant
    nu0 (nu' = 0); the observer must converge to eta, nu0, nu' = 0 and b^ = b (Earth frame, (4.68))."""
    v = load_vessel(VESSEL)
    psi0 = math.radians(30.0)
    b = np.array([0.2, -0.1, 0.0])            # N, N, N m, Earth-fixed
    nu0 = np.array([0.02, 0.0, 0.0])          # m/s; D nu0 has no yaw component, so psi stays psi0
    tau = v.D @ nu0 - R(psi0).T @ b
    n = int(900 / H)
    truth, hat, b_hat = open_loop(mats, psi0, tau, b, n, s0=(1.0, -2.0, psi0, *nu0))
    assert abs(truth[-1, 2] - psi0) < 1e-12 and np.allclose(truth[-1, 3:6], nu0, atol=1e-12)
    assert np.max(np.abs(hat[-1, :3] - truth[-1, :3])) < 1e-6       # m, rad (18 m travelled)
    assert np.max(np.abs(hat[-1, 3:6] - nu0)) < 1e-8                 # m/s
    assert np.max(np.abs(hat[-1, 6:9])) < 1e-8                       # m/s^2
    assert np.max(np.abs(b_hat - b)) < 1e-6                          # N: b^ = b, Earth-fixed
    # the body-frame value R^T b is a different vector: the test tells the frames apart
    assert np.max(np.abs(R(psi0).T @ b - b)) > 0.05


def _waves(head, n, seed=3):
    comp = wave_components(head.waves.sea, np.random.default_rng([seed, 0x5EA]), head.waves.n_components)
    t = np.arange(n) * H
    return comp, wave_motion(comp, head.waves.response, 0.0, t)


def _predicted(mats, head, comp, n):
    """Steady-state response of the discretised observer to the wave motion of each component:
    inputs y_x = surge WF motion and y_udot = its acceleration as the VRU-compensated IMU gives it,
    a (1 - h k_c z / (z - 1 + h k_c)) (the complementary filter's attitude error e_k =
    (1 - h k_c) e_k-1 + h k_c a_k / g, (3.23)-(3.24), removed as g e).
    First-order hold of the samples: H(z) = C (zI - Phi)^-1 (Gamma1 + (z - 1) Gamma2) + D."""
    kc = ImuSpec().k_c
    Phi, G1, G2 = foh(mats.A, mats.B, H)
    out = [mats.outputs.index(o) for o in ("x_hat", "u_hat", "udot_hat")]
    C, D = mats.C[out], mats.D[out]
    ix, ia = mats.inputs.index("y_x"), mats.inputs.index("y_udot")
    g = head.waves.response.gains(0.0)["surge"]
    t = np.arange(n) * H
    y = np.zeros((n, 3))
    I = np.eye(Phi.shape[0])
    for w, a, ph in zip(comp.omega, comp.amplitude, comp.phase):
        U = np.zeros(len(mats.inputs), complex)
        X = g * a * np.exp(1j * (ph - 0.5 * np.pi))        # surge lags the elevation by pi/2 (waves.py)
        zq = np.exp(1j * w * H)
        U[ix], U[ia] = X, -w * w * X * (1.0 - H * kc * zq / (zq - 1.0 + H * kc))
        Y = C @ np.linalg.solve(zq * I - Phi, (G1 + (zq - 1) * G2) @ U) + D @ U
        y += np.real(Y[None, :] * np.exp(1j * w * t)[:, None])
    return y


def test_open_loop_wave_response_equals_the_observers_transfer_function(mats, head):
    """(b) Plant at rest (tau = 0), head seas with surge and pitch: the estimates are the observer's
    linear response to the wave motion, H(e^{jwh}) summed over the components, and the notch (4.101)
    removes the peak frequency."""
    n = int(400 / H)
    comp, wm = _waves(head, n)
    truth, hat, _ = open_loop(mats, 0.0, np.zeros(3), np.zeros(3), n, waves=wm)
    assert np.max(np.abs(truth[:, :6])) < 1e-12            # no low-frequency motion at all
    pred = _predicted(mats, head, comp, n)
    sel = slice(int(250 / H), n)                            # after the slow modes (|Re| >= 0.019 1/s)
    sim = hat[sel][:, [0, 3, 6]]
    rms = np.sqrt(np.mean(pred[sel] ** 2, axis=0))
    err = np.sqrt(np.mean((sim - pred[sel]) ** 2, axis=0))
    # x^ and u^ keep a few per cent from the start-up transient of the slow modes and the VRU's
    # second-order (difference-frequency) terms, which the observer integrates at low frequency
    assert np.all(err < np.array([0.08, 0.08, 0.005]) * rms), (err, rms)
    # wave-frequency leakage of the shipped tuning (these are what the closed loop sees):
    wf_acc = np.std(wm.acc[sel, 0])
    assert 0.25e-3 < rms[0] < 0.35e-3            # x^: 0.29 mm of 1.5 mm WF surge
    assert 0.10 < rms[2] / wf_acc < 0.16         # nu'^: 13 % of the measured WF acceleration
    # the notch itself: at w0 the continuous-time gains y_x -> x^ and y_udot -> udot^ vanish (4.101);
    # the first-order-hold discretisation keeps the notch at w0 within 0.5 % and 3e-4 deep, where a
    # zero-order hold of the samples moves it to 1.08 w0 and leaves 1.6e-2 at w0.
    w0 = 2 * np.pi / 0.75
    ox, oa = mats.outputs.index("x_hat"), mats.outputs.index("udot_hat")
    ix, ia = mats.inputs.index("y_x"), mats.inputs.index("y_udot")
    n_z = mats.A.shape[0]
    Hc = mats.C @ np.linalg.solve(1j * w0 * np.eye(n_z) - mats.A, mats.B) + mats.D
    assert abs(Hc[ox, ix]) < 1e-5 and abs(Hc[oa, ia]) < 1e-5
    Phi, G1, G2 = foh(mats.A, mats.B, H)

    def Hd(w):
        zq = np.exp(1j * w * H)
        return mats.C @ np.linalg.solve(zq * np.eye(n_z) - Phi, G1 + (zq - 1) * G2) + mats.D

    assert abs(Hd(w0)[ox, ix]) < 3e-4 and abs(Hd(w0)[oa, ia]) < 3e-4
    ws = np.linspace(0.9 * w0, 1.1 * w0, 401)
    w_min = ws[np.argmin([abs(Hd(w)[ox, ix]) for w in ws])]
    assert abs(w_min / w0 - 1) < 0.005


def test_estimates_rotate_with_the_heading(mats, head):
    """(c) The same run at psi0 = 0 and 90 deg (body-fixed force, head seas relative to the bow):
    eta^ rotates by R(90 deg), nu^ and nu'^ are equal."""
    n = int(120 / H)
    _, wm = _waves(head, n)
    tau = np.array([0.05, 0.03, 0.004])
    t0, h0, _ = open_loop(mats, 0.0, tau, np.zeros(3), n, waves=wm)
    t9, h9, _ = open_loop(mats, math.pi / 2, tau, np.zeros(3), n, waves=wm)
    Rq = R(math.pi / 2)
    assert np.max(np.abs(t0[-1, :2])) > 0.5                     # the vessel travels and turns
    assert abs(t0[-1, 2]) > 0.05
    assert np.max(np.abs(h9[:, :2] - h0[:, :2] @ Rq[:2, :2].T)) < 1e-9
    assert np.max(np.abs(h9[:, 2] - h0[:, 2] - math.pi / 2)) < 1e-9
    assert np.max(np.abs(h9[:, 3:] - h0[:, 3:])) < 1e-9


def test_dynamic_gravity_compensation_leaves_only_the_vru_correction(head):
    """(3.29) with the VRU of 3.3.2: with exact gyro angle increments the compensated surge
    acceleration differs from the body acceleration by -k_c/(s + k_c) a_x (the accelerometer
    attitude (3.23)-(3.24) is theta + a_x / g); forward-Euler integration of sampled rates instead
    leaves g * theta * w h / 2, about 25 times more here."""
    n = int(200 / H)
    comp, wm = _waves(head, n)
    spec = ImuSpec(compensator="dynamic", k_c=0.05)
    imu = Imu(spec, H)
    imu.load(np.zeros((n, 3, 1)), np.zeros((n, 3, 1)))     # noise-free (the spec has no noise)
    ax = np.array([imu.measure(k, k, wm.acc[k, 0], 0.0, wm.vel[k, 0], 0.0, 0.0, 0.0, wm.pos[k, 4])[0][0]
                   for k in range(n)])
    e = (ax - wm.acc[:, 0])[int(100 / H):]
    g = head.waves.response.gains(0.0)["surge"]
    kc = spec.k_c
    pred = math.sqrt(sum(0.5 * (abs(kc / (1j * w + kc)) * g * a * w * w) ** 2
                         for w, a in zip(comp.omega, comp.amplitude)))
    assert abs(np.sqrt(np.mean(e ** 2)) / pred - 1.0) < 0.15, (np.sqrt(np.mean(e ** 2)), pred)
    assert np.sqrt(np.mean(e ** 2)) < 0.02 * GRAVITY * np.std(wm.pos[:, 4])


def test_estimation_error_does_not_depend_on_the_controller(mats, head, cs2_gainfiles):
    """Separation (5.4.3): the observer fed the produced thrust has the same error with the PID and
    the high-gain AFB controller (noise-free sensors, truth plant, rate-limited thrusters), although
    the two demand very different thrust."""
    scn = replace(head, duration_s=300.0, sensors=Sensors(PositionSensorSpec(), ImuSpec()),
                  estimator=replace(head.estimator, thrust_input="produced"))
    out = {}
    for name in ("cs2-pid", "cs2-afb-high"):
        r = simulate(scn, load_gain_file(cs2_gainfiles[name]), seed=1, estimator=LinearObserverEstimator(mats, H))
        c, sel = r.columns, r.t >= 150.0
        out[name] = (np.sqrt(np.mean((c["x_hat"] - c["x_lf"])[sel] ** 2)),
                     np.sqrt(np.mean((c["u_hat"] - c["u"])[sel] ** 2)),
                     np.sqrt(np.mean(c["tau_surge"][sel] ** 2)))
    (xp, up, tp), (xa, ua, ta) = out["cs2-pid"], out["cs2-afb-high"]
    assert abs(xa / xp - 1) < 0.05 and abs(ua / up - 1) < 0.05, out
    assert ta > 1.5 * tp                                           # different thrust, same error
