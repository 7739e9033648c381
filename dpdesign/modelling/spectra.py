"""Wave spectra (thesis 2.5.3, 4.2): the JONSWAP wave-elevation spectrum and the linear
second-order approximation of Fossen that the observers' wave models (4.98)-(4.104) are
fitted to.  The irregular sea realised from a spectrum is :mod:`dpdesign.modelling.waves`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.modelling.constants import GRAVITY


@dataclass(frozen=True)
class JonswapFit:
    """A JONSWAP sea state and the second-order wave model fitted to it.

    ``omega0_rad_s`` = 2 pi / T_p (the spectral peak); ``zeta`` the relative
    damping of the linear wave spectrum P(w) = (2 zeta w0 sigma w)^2 /
    ((w0^2 - w^2)^2 + (2 zeta w0 w)^2) fitted to the normalised JONSWAP
    spectrum by least squares; ``sigma`` its intensity (P(w0) = S(w0)).
    ``hs_check_m`` = 4 sqrt(m0) of the generated spectrum (equals H_s) and
    ``peak_check_rad_s`` its numerically located peak (equals w0).
    """

    peak_period_s: float
    significant_height_m: float
    gamma: float
    omega0_rad_s: float
    zeta: float
    sigma: float
    alpha: float
    hs_check_m: float
    peak_check_rad_s: float
    fit_rms: float


def jonswap(w: np.ndarray, peak_period_s: float, gamma: float = 3.3, alpha: float = 1.0) -> np.ndarray:
    """JONSWAP wave-elevation spectrum S(w), m^2 s / rad, unscaled by default (alpha = 1).

    S(w) = alpha g^2 w^-5 exp(-5/4 (w_p / w)^4) gamma^exp(-(w - w_p)^2 / (2 s^2 w_p^2)),
    s = 0.07 for w <= w_p, 0.09 above.
    """
    w = np.asarray(w, dtype=float)
    wp = 2.0 * np.pi / peak_period_s
    out = np.zeros_like(w)
    pos = w > 0
    ww = w[pos]
    sig = np.where(ww <= wp, 0.07, 0.09)
    peak = gamma ** np.exp(-((ww - wp) ** 2) / (2.0 * sig ** 2 * wp ** 2))
    out[pos] = alpha * GRAVITY ** 2 * ww ** -5 * np.exp(-1.25 * (wp / ww) ** 4) * peak
    return out


def linear_wave_spectrum(w: np.ndarray, omega0: float, zeta: float, sigma: float) -> np.ndarray:
    """Power spectrum of the second-order wave model (Fossen's linear approximation)."""
    w = np.asarray(w, dtype=float)
    num = (2.0 * zeta * omega0 * sigma * w) ** 2
    return num / ((omega0 ** 2 - w ** 2) ** 2 + (2.0 * zeta * omega0 * w) ** 2)


def fit_jonswap(peak_period_s: float, significant_height_m: float, gamma: float = 3.3) -> JonswapFit:
    """JONSWAP spectrum scaled to H_s (4 sqrt(m0) = H_s) and the wave model fitted to it."""
    if not (np.isfinite(peak_period_s) and peak_period_s > 0):
        raise ValueError(f"peak period must be positive; got {peak_period_s}")
    if not (np.isfinite(significant_height_m) and significant_height_m > 0):
        raise ValueError(f"significant wave height must be positive; got {significant_height_m}")
    if not (np.isfinite(gamma) and gamma >= 1):
        raise ValueError(f"JONSWAP peak enhancement gamma must be >= 1; got {gamma}")
    from scipy import integrate, optimize

    wp = 2.0 * np.pi / peak_period_s

    def m0_of(alpha: float) -> float:
        val, _ = integrate.quad(lambda x: float(jonswap(np.array([x]), peak_period_s, gamma, alpha)[0]),
                                0.2 * wp, 10.0 * wp, points=[wp], limit=400)
        return val

    alpha = (significant_height_m / 4.0) ** 2 / m0_of(1.0)
    hs = 4.0 * np.sqrt(m0_of(alpha))
    grid = np.linspace(0.3 * wp, 3.0 * wp, 4001)
    S = jonswap(grid, peak_period_s, gamma, alpha)
    peak = float(grid[np.argmax(S)])
    Smax = float(jonswap(np.array([wp]), peak_period_s, gamma, alpha)[0])
    sigma = np.sqrt(Smax)
    Sn = S / Smax

    def cost(z: float) -> float:
        return float(np.mean((linear_wave_spectrum(grid, wp, z, 1.0) - Sn) ** 2))

    res = optimize.minimize_scalar(cost, bounds=(1e-3, 1.0), method="bounded", options={"xatol": 1e-6})
    return JonswapFit(float(peak_period_s), float(significant_height_m), float(gamma), wp, float(res.x),
                      float(sigma), float(alpha), float(hs), peak, float(np.sqrt(res.fun)))
