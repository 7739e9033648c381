"""Irregular long-crested waves from a JONSWAP spectrum and the first-order wave-frequency
(WF) motion they cause (thesis 2.5.3, eq. (2.80); 6.3.1).

Wave elevation at the vessel (2.80), with N components:

    zeta(t) = sum_k a_k cos(w_k t + phi_k),   a_k = sqrt(2 S(w_k) dw_k)

S is the JONSWAP spectrum of :func:`dpdesign.modelling.spectra.jonswap`, scaled so that
4 sqrt(m0) = H_s.  Each w_k is drawn uniformly inside its frequency bin and each phase
uniformly in [0, 2 pi) from the scenario seed, so the record does not repeat within the
simulated time and is reproducible.  The variance of zeta is sum a_k^2 / 2 = m0 up to the
truncation of the spectrum's tails.

WF motion is superposed on the low-frequency (LF) plant motion (the usual separation of
DP simulation, 2.5 and 4.2): in body axes surge, sway, yaw, roll and pitch

    xi_i(t) = sum_k a_k g_i c_i(beta) cos(w_k t + phi_k + eps_i)

with constant response amplitudes g_i per metre of wave amplitude (the thesis gives no
RAOs for Cybership II; the scenario sets g_i), direction factors c_i(beta) for waves
coming from beta relative to the bow (0 = head seas): surge and pitch cos(beta), sway
and roll sin(beta), yaw sin(2 beta) / 2.  Horizontal displacement and slope lag the
elevation by a quarter period (eps = -pi/2 for surge, sway, yaw; +pi/2 for pitch and
roll), as for water particles in deep water.  Velocities and accelerations are the
exact time derivatives of the sums.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.modelling.spectra import jonswap

WF_DOF = ("surge", "sway", "yaw", "roll", "pitch")


@dataclass(frozen=True)
class SeaState:
    """JONSWAP sea state: significant height H_s (m), peak period T_p (s), peak enhancement
    gamma, direction the waves come from relative to the bow (rad, 0 = head seas)."""

    Hs_m: float
    Tp_s: float
    gamma: float = 3.3
    direction_rad: float = 0.0

    @property
    def omega_p(self) -> float:
        return 2.0 * np.pi / self.Tp_s


@dataclass(frozen=True)
class WaveComponents:
    """N harmonic components of (2.80): frequencies w (rad/s), amplitudes a (m), phases phi
    (rad), bin widths dw; ``m0_target`` = (H_s / 4)^2."""

    omega: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    d_omega: np.ndarray
    m0_target: float

    @property
    def complex_amplitude(self) -> np.ndarray:
        """A_k = a_k exp(j phi_k) of (2.80)-(2.82)."""
        return self.amplitude * np.exp(1j * self.phase)


def jonswap_scaled(w: np.ndarray, sea: SeaState) -> np.ndarray:
    """JONSWAP S(w) scaled so that 4 sqrt(m0) = H_s, m^2 s / rad (integral by a fine grid)."""
    grid = np.linspace(0.05 * sea.omega_p, 12.0 * sea.omega_p, 40001)
    s1 = jonswap(grid, sea.Tp_s, sea.gamma, 1.0)
    m0 = float(np.sum(0.5 * (s1[1:] + s1[:-1]) * np.diff(grid)))
    alpha = (sea.Hs_m / 4.0) ** 2 / m0
    return jonswap(np.asarray(w, dtype=float), sea.Tp_s, sea.gamma, alpha)


#: the band of the wave components, in multiples of the peak frequency w_p
WAVE_BAND = (0.5, 3.5)


def wave_components(sea: SeaState, rng: np.random.Generator, n: int = 200,
                    band: tuple[float, float] = WAVE_BAND) -> WaveComponents:
    """Discretise the spectrum into ``n`` equal bins over ``band`` x w_p (random frequency in
    each bin, random phase).  The band keeps 99.5 % or more of m0 for gamma in [1, 7]."""
    if n < 2:
        raise ValueError(f"need at least 2 wave components; got {n}")
    lo, hi = band[0] * sea.omega_p, band[1] * sea.omega_p
    edges = np.linspace(lo, hi, n + 1)
    dw = np.diff(edges)
    w = edges[:-1] + rng.uniform(0.0, 1.0, n) * dw
    phase = rng.uniform(0.0, 2.0 * np.pi, n)
    a = np.sqrt(2.0 * jonswap_scaled(w, sea) * dw)
    return WaveComponents(w, a, phase, dw, (sea.Hs_m / 4.0) ** 2)


def no_waves() -> WaveComponents:
    """An empty sea (calm water)."""
    z = np.zeros(0)
    return WaveComponents(z, z, z, z, 0.0)


def phasor_chunks(omega: np.ndarray, phase: np.ndarray, t: np.ndarray, chunk: int = 4096):
    """Yield (start, Z) with Z[i, k] = exp(j (w_k t_i + phi_k)) for consecutive chunks of ``t``.

    On a uniform grid the chunk is E(tau) exp(j (w t_0 + phi)) with E(tau) = exp(j w tau)
    computed once, so each value costs one complex product instead of a cos and a sin of a
    large argument (exact up to rounding; nothing accumulates from chunk to chunk)."""
    t = np.asarray(t, dtype=float)
    uniform = t.size > 2 and np.allclose(np.diff(t), t[1] - t[0], rtol=0, atol=1e-12 * max(1.0, abs(t[-1])))
    if uniform:
        h = t[1] - t[0]
        E = np.exp(1j * (np.arange(min(chunk, t.size)) * h)[:, None] * omega[None, :])
    for k in range(0, t.size, chunk):
        if uniform:
            m = min(chunk, t.size - k)
            yield k, E[:m] * np.exp(1j * (omega * t[k] + phase))[None, :]
        else:
            yield k, np.exp(1j * (t[k:k + chunk, None] * omega[None, :] + phase[None, :]))


def _sum_harmonics(comp: WaveComponents, t: np.ndarray, gain: np.ndarray, eps: float, deriv: int,
                   chunk: int = 4096) -> np.ndarray:
    """sum_k gain_k a_k d^deriv/dt^deriv cos(w_k t + phi_k + eps) on the time grid ``t``."""
    out = np.zeros(t.shape)
    if comp.omega.size == 0:
        return out
    amp = comp.amplitude * gain * comp.omega ** deriv
    shift = comp.phase + eps + 0.5 * np.pi * deriv  # d/dt cos(x) = cos(x + pi/2) w
    for k in range(0, t.size, chunk):
        tt = t[k:k + chunk, None]
        out[k:k + chunk] = np.cos(tt * comp.omega[None, :] + shift[None, :]) @ amp
    return out


def elevation(comp: WaveComponents, t: np.ndarray) -> np.ndarray:
    """Wave elevation zeta(t) at the vessel (2.80), m."""
    return _sum_harmonics(comp, np.asarray(t, dtype=float), np.ones(comp.omega.size), 0.0, 0)


@dataclass(frozen=True)
class WaveResponse:
    """Constant WF response amplitudes per metre of wave amplitude: surge, sway (m/m),
    yaw, roll, pitch (rad/m); see the module docstring."""

    surge: float = 0.0
    sway: float = 0.0
    yaw: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0

    def gains(self, beta: float) -> dict[str, float]:
        c, s = np.cos(beta), np.sin(beta)
        return {"surge": self.surge * c, "sway": self.sway * s, "yaw": self.yaw * np.sin(2 * beta) / 2,
                "roll": self.roll * s, "pitch": self.pitch * c}


WF_PHASE = {"surge": -0.5 * np.pi, "sway": -0.5 * np.pi, "yaw": -0.5 * np.pi, "roll": 0.5 * np.pi,
        "pitch": 0.5 * np.pi}


@dataclass(frozen=True)
class WaveMotion:
    """WF motion on a time grid, body axes: ``pos`` (n x 5) [surge m, sway m, yaw rad,
    roll rad, pitch rad], ``vel`` and ``acc`` their first and second time derivatives."""

    t: np.ndarray
    zeta: np.ndarray
    pos: np.ndarray
    vel: np.ndarray
    acc: np.ndarray


def wave_motion(comp: WaveComponents, response: WaveResponse, beta: float, t: np.ndarray,
                chunk: int = 4096) -> WaveMotion:
    """Elevation and WF motion (position, velocity, acceleration) on the grid ``t``.

    One cos and one sin of theta_k(t) = w_k t + phi_k per chunk serve every series:
    d^n/dt^n cos(theta + eps) = w^n cos(theta + eps + n pi / 2), expanded with constant
    cos/sin of the shifts into two matrix products."""
    t = np.asarray(t, dtype=float)
    g = response.gains(beta)
    nt = t.size
    pos, vel, acc = np.zeros((nt, 5)), np.zeros((nt, 5)), np.zeros((nt, 5))
    zeta = np.zeros(nt)
    if comp.omega.size == 0:
        return WaveMotion(t, zeta, pos, vel, acc)
    w, a = comp.omega, comp.amplitude
    # coefficient matrices (N x 16): zeta, then pos/vel/acc of the 5 DOFs
    Kc = np.zeros((w.size, 16))
    Ks = np.zeros((w.size, 16))
    Kc[:, 0] = a
    for i, name in enumerate(WF_DOF):
        for d in range(3):
            shift = WF_PHASE[name] + 0.5 * np.pi * d
            amp = g[name] * a * w ** d
            # cos(theta + shift) = cos(theta) cos(shift) - sin(theta) sin(shift)
            Kc[:, 1 + 5 * d + i] = amp * np.cos(shift)
            Ks[:, 1 + 5 * d + i] = -amp * np.sin(shift)
    for k, Z in phasor_chunks(w, comp.phase, t, chunk):
        out = Z.real @ Kc + Z.imag @ Ks
        zeta[k:k + chunk] = out[:, 0]
        pos[k:k + chunk], vel[k:k + chunk], acc[k:k + chunk] = out[:, 1:6], out[:, 6:11], out[:, 11:16]
    return WaveMotion(t, zeta, pos, vel, acc)
