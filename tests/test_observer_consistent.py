"""Observer with consistent wave model (thesis 4.3): assumptions and the structured P."""

import numpy as np
import pytest

from dpdesign.core.errors import InfeasibleError
from dpdesign.modelling.kinematics import S
from dpdesign.observer.assumptions import AssumptionError
from dpdesign.observer.consistent import consistent_observer, structured_basis, structured_p_certificate
from dpdesign.observer.model import SensorConfig
from dpdesign.observer.tuning import NotchSpec
from dpdesign.observer.wave import make_wave_model

M = np.diag([25.8, 33.8, 2.76])
D = np.array([[2.0, 0, 0], [0, 7.0, 0.1], [0, 0.1, 0.5]])
G = np.zeros((3, 3))
W0 = 2 * np.pi / 0.75
WAVE = make_wave_model(W0, 5e-4, 4, 3)
NOTCH = NotchSpec(np.full(3, 1000.0), np.full(3, 9.2))
TB = np.full(3, 1 / 100.0)


def test_a4a_surge_velocity_without_sway_is_refused():
    with pytest.raises(AssumptionError, match="A4a") as exc:
        consistent_observer(M, D, G, TB, SensorConfig((0,), ()), WAVE, NOTCH, velocity_omega_c=np.ones(1))
    assert exc.value.assumption == "A4a" and "surge velocity is measured but sway" in str(exc.value)


def test_a4a_sway_acceleration_alone_is_refused():
    with pytest.raises(AssumptionError, match="A4a"):
        consistent_observer(M, D, G, TB, SensorConfig((), (1,)), WAVE, NOTCH)


def test_a2a_needs_surge_and_sway_damping():
    D0 = D.copy()
    D0[1, 1] = 0.0
    with pytest.raises(AssumptionError, match="A2a"):
        consistent_observer(M, D0, G, TB, SensorConfig(), WAVE, NOTCH)


def test_a3a_needs_equal_north_east_wave_model_and_bias():
    wave = make_wave_model([W0, 1.1 * W0, W0], 5e-4, 4, 3)
    with pytest.raises(AssumptionError, match="A3a"):
        consistent_observer(M, D, G, TB, SensorConfig(), wave, NOTCH)
    with pytest.raises(AssumptionError, match="A3a"):
        consistent_observer(M, D, G, np.array([0.01, 0.02, 0.01]), SensorConfig(), WAVE, NOTCH)


def test_a5_needs_equal_north_east_gains():
    notch = NotchSpec(np.array([1000.0, 500.0, 1000.0]), np.full(3, 9.2))
    with pytest.raises(AssumptionError, match="A5"):
        consistent_observer(M, D, G, TB, SensorConfig(), WAVE, notch)


def test_structured_basis_spans_exactly_the_constraint_subspace():
    ne, nbody = 18, 3
    B = structured_basis(ne, nbody)
    n = ne + nbody
    Sb = np.kron(np.eye(ne // 3), S)
    for k in range(B.shape[-1]):
        E = B[..., k]
        assert np.array_equal(E, E.T)
        assert np.max(np.abs(E[:ne, :ne] @ Sb - Sb @ E[:ne, :ne])) == 0
        assert np.max(np.abs(Sb @ E[:ne, ne:])) == 0
    # dimension: per block pair a, c (+ b off the diagonal), psi rows of P12, symmetric P22
    nb = ne // 3
    assert B.shape[-1] == nb * (nb + 1) + nb * (nb - 1) // 2 + nb * nbody + nbody * (nbody + 1) // 2
    assert np.linalg.matrix_rank(B.reshape(n * n, -1)) == B.shape[-1]


def test_acceleration_makes_a1_nonzero_and_equal_to_4_43():
    obs = consistent_observer(M, D, G, TB, SensorConfig((), (0, 1)), WAVE, NOTCH, accel_weight=np.full(2, 0.01))
    _, A1 = obs.error_dynamics()
    nw3 = 3 * WAVE.order
    ref = obs.gains.K43 @ np.diag([1.0, 1.0, 0.0]) @ S @ WAVE.velocity_output()  # A1,21 = K43 Pi3 S C_v
    np.testing.assert_allclose(A1[nw3 + 6:, :nw3], ref, atol=1e-15)
    assert np.count_nonzero(A1[:nw3 + 6]) == 0


def test_integrating_bias_has_no_structured_certificate():
    obs = consistent_observer(M, D, G, np.zeros(3), SensorConfig(), WAVE, NOTCH)
    with pytest.raises(InfeasibleError, match="finite bias time constant"):
        structured_p_certificate(obs, -1.0, 1.0)


def test_unstable_error_dynamics_refused():
    # an unfiltered acceleration weight of 0.5 destabilises A_0 with this tuning
    obs = consistent_observer(M, D, G, TB, SensorConfig((), (0, 1)), WAVE, NOTCH, accel_weight=np.full(2, 0.5))
    with pytest.raises(InfeasibleError, match="not Hurwitz"):
        structured_p_certificate(obs, -1.0, 1.0)
