"""Wave models (4.98)-(4.104) and the JONSWAP sea state."""

import numpy as np
import pytest

from dpdesign.modelling.spectra import fit_jonswap, jonswap
from dpdesign.observer.wave import make_wave_model, section_polynomial


@pytest.mark.parametrize("order", [2, 4])
def test_cascade_characteristic_polynomial(order):
    wm = make_wave_model([8.0, 8.0, 5.0], [0.1, 0.1, 0.2], order, 3)
    A, C = wm.matrices()
    ref = np.array([1.0])
    for w, z in zip(wm.omega0_rad_s, wm.zeta):
        ref = np.polymul(ref, section_polynomial(w, z, order // 2))
    np.testing.assert_allclose(np.poly(A), ref, rtol=1e-9)
    assert C.shape == (3, 3 * order)


def test_fourth_order_outputs_match_thesis_4_13_to_4_15():
    wm = make_wave_model(8.0, 0.1, 4, 3)
    A, Cp = wm.matrices()
    Om, La = 64.0 * np.eye(3), 1.6 * np.eye(3)
    Z, I = np.zeros((3, 3)), np.eye(3)
    np.testing.assert_allclose(A, np.block([[Z, I, Z, Z], [-Om, -La, Z, I], [Z, Z, Z, I], [Z, Z, -Om, -La]]))
    np.testing.assert_allclose(wm.acceleration_output(), np.hstack([-Om, -La, Z, I]))
    np.testing.assert_allclose(wm.velocity_output(), np.hstack([Z, I, Z, Z]))


def test_jonswap_scaled_to_significant_height_and_peak():
    fit = fit_jonswap(0.75, 0.02, 3.3)
    wp = 2 * np.pi / 0.75
    w = np.linspace(0.05 * wp, 20 * wp, 400001)
    S = jonswap(w, 0.75, 3.3, fit.alpha)
    m0 = np.trapezoid(S, w) if hasattr(np, "trapezoid") else np.trapz(S, w)  # noqa: NPY201 - numpy < 2 has no trapezoid
    assert 4 * np.sqrt(m0) == pytest.approx(0.02, rel=1e-3)      # 4 sqrt(m0) = H_s
    assert w[np.argmax(S)] == pytest.approx(wp, rel=1e-3)         # peak at 2 pi / T_p
    assert fit.omega0_rad_s == pytest.approx(8.37758, rel=1e-5)   # w0 = 8.38 rad/s (issue 4)
    assert 0.01 < fit.zeta < 0.5


@pytest.mark.parametrize("args", [(-0.75, 0.02, 3.3), (0.75, 0.0, 3.3), (0.75, 0.02, 0.5)])
def test_bad_sea_state_refused(args):
    with pytest.raises(ValueError):
        fit_jonswap(*args)


def test_bad_wave_parameters_refused():
    with pytest.raises(ValueError, match="positive"):
        make_wave_model([8.0, -1.0, 8.0], 0.1, 4, 3)
