"""Slowly-varying environmental forces: wave drift by Newman's approximation (thesis
(2.79)-(2.82)), current (2.69)-(2.71) (applied in :mod:`dpdesign.modelling.plant`) and wind (2.73)-(2.78).

Newman (2.82): with complex amplitudes A_k = a_k exp(j phi_k) sorted by frequency,

    f_SV(t) = Re sum_k sum_{l <= k} A_k conj(A_l) H_W(w_k) exp(j (w_k - w_l) t)

whose mean is sum_k a_k^2 H_W(w_k) (the diagonal) and which contains only difference
frequencies.  Writing c_k(t) = A_k exp(j w_k t) and C_k = sum_{l <= k} c_l gives
f_SV = Re sum_k H_W(w_k) c_k conj(C_k), O(N) per instant instead of O(N^2).

The drift coefficient H_W (N/m^2 per DOF, body axes, for the scenario's wave direction;
N m/m^2 in yaw) is constant or a table over frequency (linear interpolation); Fig. 2.2 shows
its shape for a supply vessel in surge (negative: the force pushes the vessel down-wave).
Forces are computed for the nominal relative wave direction (station keeping at fixed
heading).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dpdesign.modelling.waves import WF_DOF, WF_PHASE, WaveComponents, WaveResponse, phasor_chunks


@dataclass(frozen=True)
class DriftCoefficient:
    """H_W(w) per DOF (surge N/m^2, sway N/m^2, yaw N m/m^2).

    ``omega`` empty: constant ``values`` (3,); else ``values`` is (len(omega), 3), linearly
    interpolated (held constant outside the table)."""

    omega: np.ndarray
    values: np.ndarray

    def __call__(self, w: np.ndarray) -> np.ndarray:
        w = np.asarray(w, dtype=float)
        if self.omega.size == 0:
            return np.broadcast_to(self.values, (w.size, 3)).copy()
        return np.column_stack([np.interp(w, self.omega, self.values[:, i]) for i in range(3)])


def drift_force(comp: WaveComponents, H: DriftCoefficient, t: np.ndarray, chunk: int = 2048) -> np.ndarray:
    """Slowly-varying drift force (n x 3) on the grid ``t`` by Newman's approximation (2.82)."""
    t = np.asarray(t, dtype=float)
    out = np.zeros((t.size, 3))
    if comp.omega.size == 0:
        return out
    order = np.argsort(comp.omega)
    w = comp.omega[order]
    Hk = H(w)  # (N, 3)
    for k, Z in phasor_chunks(w, comp.phase[order], t, chunk):
        c = comp.amplitude[order][None, :] * Z          # c_k = A_k exp(j w_k t)
        C = np.cumsum(c, axis=1)
        out[k:k + chunk] = (c.real * C.real + c.imag * C.imag) @ Hk   # Re(c conj(C))
    return out


def drift_force_direct(comp: WaveComponents, H: DriftCoefficient, t: float) -> np.ndarray:
    """The double sum (2.82) evaluated term by term at one instant (reference for tests)."""
    order = np.argsort(comp.omega)
    w, A = comp.omega[order], comp.complex_amplitude[order]
    Hk = H(w)
    f = np.zeros(3)
    for k in range(w.size):
        for l in range(k + 1):
            f += np.real(A[k] * np.conj(A[l]) * np.exp(1j * (w[k] - w[l]) * t)) * Hk[k]
    return f


def mean_drift_force(comp: WaveComponents, H: DriftCoefficient) -> np.ndarray:
    """Mean of (2.82): sum_k a_k^2 H_W(w_k) (3,)."""
    return (comp.amplitude ** 2) @ H(comp.omega)


class SeaBatch:
    """Elevation, WF motion (:func:`dpdesign.modelling.waves.wave_motion`) and Newman's drift
    force ((2.82), :func:`drift_force`) of B wave-component sets at once, window by window (the
    simulator's environment; a single run is the case B = 1, so that a run and the same run in a
    batch see the same numbers).

    The components must have increasing frequencies (as :func:`~dpdesign.modelling.waves.wave_components`
    draws them, one per bin), the order the drift sum needs.  Sets with fewer components (or
    calm water) are padded with components of zero amplitude, which add exactly zero.  As in
    :func:`~dpdesign.modelling.waves.phasor_chunks`, the phasors of a chunk of :attr:`SUB` steps
    (for :attr:`GROUP` sets at a time)
    are E(tau) exp(j (w t_0 + phi)) with E(tau) = exp(j w tau) computed once; the motion is the
    two matrix products of :func:`~dpdesign.modelling.waves.wave_motion` (its 16 columns:
    zeta, then position, velocity, acceleration of the 5 WF DOFs).  With a constant drift
    coefficient H, (2.82) is H (|S|^2 + sum_k a_k^2) / 2 with S = sum_k A_k exp(j w_k t) (the
    double sum over l <= k is half the full one plus half its diagonal), one more column of
    the same product; a table H_W(w) takes the partial sums of :func:`drift_force`.
    """

    SUB = 32
    GROUP = 8

    def __init__(self, comps: list[WaveComponents], responses: list[WaveResponse], betas: list[float],
                 drifts: list["DriftCoefficient | None"], h: float):
        B = len(comps)
        N = max(1, max(c.omega.size for c in comps))
        self.W, self.PH, self.A = np.zeros((B, N)), np.zeros((B, N)), np.zeros((B, N))
        # the cos and sin coefficients interleaved as the real and imaginary parts of a complex
        # array viewed as floats: [Re Z_0, Im Z_0, Re Z_1, ...] @ K = Re Z @ Kc + Im Z @ Ks
        K = np.zeros((B, 2 * N, 17))            # column 16: Im sum_k A_k exp(j w_k t), for the drift
        H = np.zeros((B, 2 * N, 3))
        self.H0 = np.zeros((B, 3))              # constant drift coefficients
        self.m0 = np.zeros(B)                   # sum_k a_k^2
        for b, (comp, resp, beta, drift) in enumerate(zip(comps, responses, betas, drifts)):
            nb = comp.omega.size
            if nb == 0:
                continue
            if np.any(np.diff(comp.omega) < 0):
                raise ValueError("wave components must have increasing frequencies")
            w, a = comp.omega, comp.amplitude
            self.W[b, :nb], self.PH[b, :nb], self.A[b, :nb] = w, comp.phase, a
            K[b, 0:2 * nb:2, 0] = a
            K[b, 1:2 * nb:2, 16] = a
            self.m0[b] = float(np.sum(a * a))
            g = resp.gains(beta)
            for i, name in enumerate(WF_DOF):
                for d in range(3):
                    shift = WF_PHASE[name] + 0.5 * np.pi * d
                    amp = g[name] * a * w ** d
                    K[b, 0:2 * nb:2, 1 + 5 * d + i] = amp * np.cos(shift)
                    K[b, 1:2 * nb:2, 1 + 5 * d + i] = -amp * np.sin(shift)
            if drift is not None:
                Hk = drift(w)
                H[b, 0:2 * nb:2], H[b, 1:2 * nb:2] = Hk, Hk
                if drift.omega.size == 0:
                    self.H0[b] = drift.values
        # a drift table over frequency needs the partial sums C_k; constant coefficients only S
        self.table = any(d is not None and d.omega.size > 0 for d in drifts)
        self.has_drift = bool(np.any(H != 0))
        if not self.has_drift or self.table:
            K[:, :, 16] = 0.0
        # only the columns some member needs (a response of zero gives a column of zeros)
        self.cols = np.flatnonzero(np.any(K != 0, axis=(0, 1)))
        self.K = np.ascontiguousarray(K[:, :, self.cols])
        self.H = H
        self.E = np.exp(1j * (np.arange(self.SUB) * h)[None, :, None] * self.W[:, None, :])

    def window(self, t: np.ndarray):
        """zeta (m, B), pos, vel, acc (m, 5, B) and the drift force (m, 3, B) on the uniform grid
        ``t`` (step h)."""
        m = t.size
        B = self.W.shape[0]
        part = np.empty((B, m, self.cols.size))
        fd = np.zeros((B, m, 3))
        for g0 in range(0, B, self.GROUP):                 # a few members at a time: arrays in cache
            g = slice(g0, g0 + self.GROUP)
            E, W, PH, A, K, H = self.E[g], self.W[g], self.PH[g], self.A[g], self.K[g], self.H[g]
            for k in range(0, m, self.SUB):
                L = min(self.SUB, m - k)
                Z = E[:, :L] * np.exp(1j * (W * t[k] + PH))[:, None, :]
                part[g, k:k + L] = np.matmul(Z.view(np.float64), K)          # (G, L, 2N) @ (G, 2N, c)
                if self.table:
                    c = A[:, None, :] * Z                                     # c_k = A_k exp(j w_k t)
                    C = np.cumsum(c, axis=2)
                    fd[g, k:k + L] = np.matmul(c.view(np.float64) * C.view(np.float64), H)   # Re(c conj(C))
        mot = np.zeros((m, 17, B))
        mot[:, self.cols] = part.transpose(1, 2, 0)
        fd = np.ascontiguousarray(fd.transpose(1, 2, 0))
        if self.has_drift and not self.table:
            # H constant: Re sum_k sum_{l<=k} c_k conj(c_l) = (|S|^2 + sum_k a_k^2) / 2 with
            # S = sum_k c_k = zeta + j (column 16), so (2.82) costs no partial sums
            re, im = mot[:, 0], mot[:, 16]
            q = 0.5 * (re * re + im * im + self.m0[None, :])
            fd = q[:, None, :] * self.H0.T[None, :, :]
        return (mot[:, 0], mot[:, 1:6], mot[:, 6:11], mot[:, 11:16], fd)


@dataclass(frozen=True)
class Current:
    """Constant current (2.69)-(2.70): speed V_c (m/s), Earth-fixed direction beta_c (rad) it runs to."""

    speed_m_s: float = 0.0
    direction_rad: float = 0.0


@dataclass(frozen=True)
class Wind:
    """Constant wind (2.73)-(2.78): speed V_w (m/s) and Earth-fixed propagation direction psi_w
    (rad); air density rho_a, projected areas A_T, A_L (m^2), length L (m); wind coefficients
    C_u = c_x cos(gamma_r), C_v = c_y sin(gamma_r), C_r = c_n sin(2 gamma_r), with gamma_r the
    direction the relative wind blows towards in body axes (so c_x, c_y > 0 push down-wind)."""

    speed_m_s: float = 0.0
    direction_rad: float = 0.0
    rho_a: float = 1.226
    A_T_m2: float = 0.0
    A_L_m2: float = 0.0
    length_m: float = 0.0
    c_x: float = 0.0
    c_y: float = 0.0
    c_n: float = 0.0

    def force(self, psi: float, u: float, v: float) -> tuple[float, float, float]:
        """tau_wind (2.78) from the relative wind (2.74)-(2.77), body axes."""
        if self.speed_m_s == 0.0:
            return (0.0, 0.0, 0.0)
        ur = self.speed_m_s * math.cos(self.direction_rad - psi) - u
        vr = self.speed_m_s * math.sin(self.direction_rad - psi) - v
        g = math.atan2(vr, ur)
        q = 0.5 * self.rho_a * (ur * ur + vr * vr)
        return (q * self.c_x * math.cos(g) * self.A_T_m2,
                q * self.c_y * math.sin(g) * self.A_L_m2,
                q * self.c_n * math.sin(2.0 * g) * self.A_L_m2 * self.length_m)
