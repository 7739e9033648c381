"""Notch + roll-off tuning of thesis 4.4.3 checked against the closed form h_d (4.101)."""

import numpy as np
import pytest

from dpdesign.observer.model import SensorConfig, SimplifiedModel, observer_system
from dpdesign.observer.tuning import NotchSpec, acceleration_channel, h_d, notch_channel, tune_simplified
from dpdesign.observer.wave import make_wave_model, section_polynomial

M = np.diag([25.8, 33.8, 2.76])            # Cybership II, Table E.1
D = np.array([[2.0, 0, 0], [0, 7.0, 0.1], [0, 0.1, 0.5]])
W0 = 2 * np.pi / 0.75
ZETA, DELTA, WC = 0.1, 5.0, 1.1 * W0
W = np.logspace(np.log10(W0 / 100), np.log10(W0 * 100), 161)


def _system(order, sensors, Dm, free=False):
    wp = make_wave_model(W0, ZETA, order, 3)
    wv = make_wave_model(W0, ZETA, order, sensors.n_y2) if sensors.n_y2 else None
    wa = make_wave_model(W0, ZETA, 4, sensors.n_y3) if sensors.n_y3 else None
    m = SimplifiedModel(M, Dm, np.zeros((3, 3)), np.zeros(3), sensors, wp, wv, wa)
    ns = lambda n: NotchSpec(np.full(n, DELTA), np.full(n, WC))
    t = tune_simplified(m, ns(3), ns(sensors.n_y2) if sensors.n_y2 else None,
                        ns(sensors.n_y3) if sensors.n_y3 else None, accel_weight=np.full(sensors.n_y3, 0.5),
                        free=free)
    return observer_system(m, t.gains), t


@pytest.mark.parametrize("order", [2, 4])
def test_position_channels_equal_h_d(order):
    sysm, _ = _system(order, SensorConfig((), (0, 1)), D)
    ref = h_d(W, W0, ZETA, DELTA, WC, order // 2)
    for inp, out in (("y_x", "x_hat"), ("y_y", "y_hat"), ("y_psi", "psi_hat")):
        rel = np.abs(sysm.response(inp, out, W) - ref) / np.abs(ref)
        assert rel.max() < 1e-6, (inp, rel.max())


@pytest.mark.parametrize("order", [2, 4])
def test_velocity_channels_equal_h_d_without_damping(order):
    # with D = 0 the nu^ model is a pure integrator, exactly like eta^ (tuning docstring)
    sysm, _ = _system(order, SensorConfig((0, 1, 2), ()), np.zeros((3, 3)))
    ref = h_d(W, W0, ZETA, DELTA, WC, order // 2)
    for c in "uvr":
        rel = np.abs(sysm.response(f"y_{c}", f"{c}_hat", W) - ref) / np.abs(ref)
        assert rel.max() < 1e-6, (c, rel.max())


def test_velocity_channel_with_damping_has_exact_poles_and_closed_form_gain():
    # surge alone is decoupled (D12 = D13 = 0): h = (k / w_c) h_d with k = D_d(-a)(w_c - a)/D_w(-a), a = d11/m11
    sysm, t = _system(4, SensorConfig((0,), ()), D)
    a = D[0, 0] / M[0, 0]
    k = (np.polyval(section_polynomial(W0, DELTA * ZETA, 2), -a) * (WC - a)
         / np.polyval(section_polynomial(W0, ZETA, 2), -a))
    assert t.velocity[0].k_lf == pytest.approx(k, rel=1e-12)
    ref = (k / WC) * h_d(W, W0, ZETA, DELTA, WC, 2)
    rel = np.abs(sysm.response("y_u", "u_hat", W) - ref) / np.abs(ref)
    assert rel.max() < 1e-6


def test_eta_gain_is_omega_c_and_second_order_closed_form():
    # p = 1: N_w = (s + w_c)(D_d - D_w)/s = beta (delta - 1)(s + w_c) with beta = 2 zeta w0;
    # for A = [[0, 1], [-w0^2, -beta]], c = [1, 0]: k1 = beta (delta - 1), k1 beta + k2 = beta (delta - 1) w_c
    wave = make_wave_model(W0, ZETA, 2, 3)
    dsg = notch_channel(wave, 0, DELTA, WC)
    beta = 2 * ZETA * W0
    assert dsg.k_lf == pytest.approx(WC, rel=1e-14)
    assert dsg.k_w[0] == pytest.approx(beta * (DELTA - 1), rel=1e-12)
    assert dsg.k_w[1] == pytest.approx(beta * (DELTA - 1) * (WC - beta), rel=1e-12)


def test_acceleration_notch_second_order_closed_form():
    # 1 + c (sI - A)^-1 k = D_d / D_w: k1 = beta (delta - 1), k2 = -beta^2 (delta - 1)  (4.110 with C = [1 0])
    wave = make_wave_model(W0, ZETA, 2, 2)
    dsg = acceleration_channel(wave, 1, DELTA, WC)
    beta = 2 * ZETA * W0
    np.testing.assert_allclose(dsg.k_w, [beta * (DELTA - 1), -beta ** 2 * (DELTA - 1)], rtol=1e-12)


def test_acceleration_weight_one_gives_h_d_from_acceleration_to_filtered_innovation():
    # with K_f = 1 nu^' = m + a_f and a_f = h_d (y3 - m): the y3 -> a_f part alone is h_d (4.109)-(4.110)
    sysm, t = _system(4, SensorConfig((), (0, 1)), D)
    i = sysm.states.index("a_f_udot")
    j = sysm.inputs.index("y_udot")
    from dpdesign.certify.norms import freqresp
    # freeze the rest of the observer: the filter + acceleration wave model subsystem only
    idx = [k for k, s in enumerate(sysm.states) if s.startswith("a_w") and s.endswith("_udot")] + [i]
    A = sysm.A[np.ix_(idx, idx)]
    B = sysm.B[idx, j:j + 1]
    C = np.zeros((1, len(idx)))
    C[0, -1] = 1.0
    h = np.array([freqresp(A, B, C, np.zeros((1, 1)), w)[0, 0] for w in W])
    ref = h_d(W, W0, ZETA, DELTA, WC, 2)
    assert np.max(np.abs(h - ref) / np.abs(ref)) < 1e-6


@pytest.mark.parametrize("kw,msg", [({"delta": 0.5}, "delta"), ({"omega_c": -1.0}, "w_c"),
                                    ({"zeta": -0.1}, "zeta")])
def test_bad_channel_parameters_are_refused(kw, msg):
    zeta = kw.get("zeta", ZETA)
    with pytest.raises(ValueError, match=msg):
        wave = make_wave_model(W0, zeta, 4, 3)
        notch_channel(wave, 0, kw.get("delta", DELTA), kw.get("omega_c", WC))


def test_bad_wave_order_is_refused():
    with pytest.raises(ValueError, match="order must be 2 or 4"):
        make_wave_model(W0, ZETA, 3, 3)
