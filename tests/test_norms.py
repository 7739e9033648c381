"""Induced norms against closed forms and independent methods (App. A)."""

import numpy as np
import pytest
from scipy.integrate import quad

from dpdesign.certify.norms import (
    channel_norms,
    energy_to_peak,
    freqresp,
    h2,
    hinf_hamiltonian,
    hinf_lmi,
    hinf_sweep,
    prune_structural,
)
from dpdesign.core.errors import InputError


def first_order(a):
    return np.array([[-a]]), np.array([[1.0]]), np.array([[1.0]])


def second_order(w, z):
    A = np.array([[0.0, 1.0], [-w * w, -2 * z * w]])
    return A, np.array([[0.0], [w * w]]), np.array([[1.0, 0.0]])


@pytest.mark.parametrize("a", [1e-3, 0.5, 40.0])
def test_first_order_closed_form(a):
    A, B, C = first_order(a)
    assert hinf_hamiltonian(A, B, C).value == pytest.approx(1 / a, rel=1e-9)
    assert hinf_lmi(A, B, C).value == pytest.approx(1 / a, rel=1e-6)
    assert h2(A, B, C) == pytest.approx(1 / np.sqrt(2 * a), rel=1e-12)
    assert energy_to_peak(A, B, C) == pytest.approx(1 / np.sqrt(2 * a), rel=1e-12)


@pytest.mark.parametrize("w,z", [(1.0, 0.05), (8.38, 0.1), (0.7, 0.5)])
def test_second_order_resonance_peak(w, z):
    """|G|_max = 1 / (2 z sqrt(1 - z^2)) for z < 1/sqrt(2); H2^2 = w / (4 z)."""
    A, B, C = second_order(w, z)
    peak = 1 / (2 * z * np.sqrt(1 - z * z))
    res = hinf_hamiltonian(A, B, C)
    assert res.value == pytest.approx(peak, rel=1e-9)
    assert res.peak_frequency_rad_s == pytest.approx(w * np.sqrt(1 - 2 * z * z), rel=1e-4)
    assert hinf_lmi(A, B, C).value == pytest.approx(peak, rel=1e-5)
    assert h2(A, B, C) == pytest.approx(np.sqrt(w / (4 * z)), rel=1e-10)


def test_h2_against_frequency_integral(cs2_results):
    """||G||_2^2 = (1/pi) int_0^inf |G(jw)|^2 dw (Parseval), by adaptive quadrature."""
    cl = cs2_results["cs2-afb-low"].design.closed_loop
    ch = cl.channel("w_surge", "tau_surge")
    f = lambda w: abs(freqresp(ch.A, ch.B, ch.C, ch.D, w)[0, 0]) ** 2
    parts = np.concatenate([[0.0], np.logspace(-5, 4, 40)])
    total = sum(quad(f, a, b, limit=200, epsabs=0, epsrel=1e-11)[0] for a, b in zip(parts[:-1], parts[1:]))
    total += quad(f, parts[-1], np.inf, limit=200)[0]
    assert h2(ch.A, ch.B, ch.C) == pytest.approx(np.sqrt(total / np.pi), rel=1e-6)


@pytest.mark.parametrize("name", ["cs2-pid", "cs2-afb-low", "cs2-afb-high"])
@pytest.mark.parametrize("out", ["x", "tau_surge", "y", "tau_yaw"])
def test_two_hinf_methods_agree_on_shipped_designs(cs2_results, name, out):
    cl = cs2_results[name].design.closed_loop
    inp = {"x": "w_surge", "tau_surge": "w_surge", "y": "w_sway", "tau_yaw": "w_yaw"}[out]
    ch = cl.channel(inp, out)
    ham = hinf_hamiltonian(ch.A, ch.B, ch.C).value
    lmi = hinf_lmi(ch.A, ch.B, ch.C)
    assert abs(lmi.value - ham) <= 1e-4 * ham
    assert lmi.certified_bound >= ham * (1 - 1e-9)  # a certified bound is never below the norm
    sweep, _ = hinf_sweep(ch.A, ch.B, ch.C)
    assert sweep == pytest.approx(ham, rel=1e-7)  # dense sweep: a lower bound that reaches it


def test_mimo_random_systems_hamiltonian_vs_sweep_vs_lmi():
    rng = np.random.default_rng(7)
    for _ in range(4):
        n, m, p = 6, 2, 3
        A = rng.standard_normal((n, n))
        A -= (np.max(np.linalg.eigvals(A).real) + 0.3) * np.eye(n)
        B, C = rng.standard_normal((n, m)), rng.standard_normal((p, n))
        Dm = 0.3 * rng.standard_normal((p, m))
        ham = hinf_hamiltonian(A, B, C, Dm).value
        assert hinf_sweep(A, B, C, Dm, n=6000)[0] == pytest.approx(ham, rel=1e-6)
        assert hinf_lmi(A, B, C, Dm).value == pytest.approx(ham, rel=1e-4)
        # energy-to-peak <= H2 (lambda_max <= trace)
        assert energy_to_peak(A, B, C) <= h2(A, B, C) * (1 + 1e-12)


def test_structural_pruning_keeps_transfer_function(cs2_results):
    cl = cs2_results["cs2-afb-high"].design.closed_loop
    ch = cl.channel("w_surge", "x")
    A, B, C = prune_structural(ch.A, ch.B, ch.C)
    assert A.shape[0] < ch.A.shape[0]
    for w in (1e-3, 0.3, 5.0):
        g_full = freqresp(ch.A, ch.B, ch.C, ch.D, w)
        g_red = freqresp(A, B, C, ch.D, w)
        assert np.allclose(g_full, g_red, rtol=1e-12, atol=0)


def test_unstable_system_is_refused():
    with pytest.raises(InputError, match="stable"):
        h2(np.array([[0.1]]), np.array([[1.0]]), np.array([[1.0]]))
    with pytest.raises(InputError, match="stable"):
        hinf_hamiltonian(np.array([[0.0]]), np.array([[1.0]]), np.array([[1.0]]))


def test_channel_norms_record_matches_independent_methods(cs2_results):
    """The norms of one channel against methods that share no code with them: H-inf against a
    dense frequency sweep, H2 and energy-to-peak against the controllability Gramian solved by
    scipy in the raw coordinates (no balancing, no structural pruning); with two outputs the
    energy-to-peak gain sqrt(lambda_max(C W C^T)) is below the H2 norm sqrt(trace(C W C^T))."""
    from scipy.linalg import solve_continuous_lyapunov

    cl = cs2_results["cs2-pid"].design.closed_loop
    for outs in ("x", ["x", "y"]):
        ch = cl.channel("w_surge", outs)
        cn = channel_norms("x", ch.A, ch.B, ch.C)
        assert cn.hinf == pytest.approx(hinf_sweep(ch.A, ch.B, ch.C)[0], rel=1e-7)
        assert cn.hinf_lmi == pytest.approx(cn.hinf, rel=1e-4)
        Y = ch.C @ solve_continuous_lyapunov(ch.A, -ch.B @ ch.B.T) @ ch.C.T
        assert cn.h2 == pytest.approx(np.sqrt(np.trace(Y)), rel=1e-8)
        assert cn.energy_to_peak == pytest.approx(np.sqrt(np.linalg.eigvalsh(Y)[-1]), rel=1e-8)
    ch = cl.channel("w_surge", ["x", "tau_surge"])
    cn = channel_norms("x,tau", ch.A, ch.B, ch.C)
    assert cn.energy_to_peak < cn.h2 * (1 - 1e-6)
