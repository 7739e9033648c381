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

Tabulated loads of a vessel spec's ``environment`` section (:class:`VesselEnvironment`; the
keys are read by :mod:`dpdesign.files.vessel_spec`):

* wind (:class:`WindCoefficients`): X = q A_F C_X(gamma), Y = q A_L C_Y(gamma),
  N = q A_L L C_N(gamma), q = rho_a V_r^2 / 2, with V_r the speed of the wind relative to the
  vessel and gamma the angle the relative wind comes FROM, relative to the bow, deg (0 = head
  wind, 90 = from starboard, 180 = from astern; clockwise seen from above).  Body axes: X ahead,
  Y to starboard, N turning the bow to starboard.  So a head wind has C_X < 0 and a wind from
  starboard C_Y < 0.
* current (:class:`CurrentCoefficients`): the same form with the water density and the
  underwater reference areas, gamma the angle the relative current comes from.
* wave drift (:class:`DriftTable`): the mean drift coefficient H(beta, T) per unit wave
  amplitude squared (N/m^2, yaw N m/m^2) over the direction the waves come from relative to the
  bow (deg, 0 = head seas, as a scenario's ``waves.direction_deg``) and the wave period T (s),
  periodic linear in the direction, linear in the period (held constant outside); at a direction
  it is a :class:`DriftCoefficient` over frequency for Newman's approximation above, and
  :func:`mean_drift_force_sea` is its mean for a JONSWAP sea, 2 int S(w) H(w) dw.

The angle tables interpolate linearly and periodically: the last point joins the first across
360 deg.  Without tables the analytic shape of :class:`Wind` (c_x cos, c_y sin, c_n sin 2 of
the direction the relative wind blows towards) and the scenario's drift coefficient remain the
defaults (:func:`wind_force` with no table is :meth:`Wind.force`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dpdesign.modelling.waves import (
    WAVE_BAND,
    WF_DOF,
    WF_PHASE,
    SeaState,
    WaveComponents,
    WaveResponse,
    jonswap_scaled,
    phasor_chunks,
)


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
                 drifts: list[DriftCoefficient | None], h: float):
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


# -- tabulated loads (a vessel spec's ``environment`` section) ---------------------------------

#: default air density, kg/m^3 (as :class:`Wind`'s ``rho_a``)
AIR_DENSITY_KG_M3 = 1.226
#: default sea-water density, kg/m^3
WATER_DENSITY_KG_M3 = 1025.0


def periodic_interp(angle_deg: np.ndarray | float, angles_deg: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Linear interpolation of ``values`` (n,) or (n, k) over increasing ``angles_deg`` in
    [0, 360), periodic in 360 deg (the last point joins the first across 360)."""
    a = np.asarray(angles_deg, dtype=float)
    v = np.asarray(values, dtype=float)
    x = np.mod(np.asarray(angle_deg, dtype=float), 360.0)
    ax = np.r_[a[-1] - 360.0, a, a[0] + 360.0]
    if v.ndim == 1:
        return np.interp(x, ax, np.r_[v[-1], v, v[0]])
    vx = np.vstack([v[-1:], v, v[:1]])
    return np.stack([np.interp(x, ax, vx[:, i]) for i in range(v.shape[1])], axis=-1)


@dataclass(frozen=True)
class LoadCoefficients:
    """Force coefficients C_X, C_Y, C_N (dimensionless) over the angle the relative flow comes
    from, relative to the bow (deg, increasing in [0, 360)), and the reference quantities of
    X = q A_F C_X, Y = q A_L C_Y, N = q A_L L C_N with q = rho V^2 / 2."""

    angles_deg: np.ndarray
    C_X: np.ndarray
    C_Y: np.ndarray
    C_N: np.ndarray
    frontal_area_m2: float
    lateral_area_m2: float
    length_m: float
    density_kg_m3: float

    def coefficients(self, angle_deg: np.ndarray | float) -> np.ndarray:
        """[C_X, C_Y, C_N] at ``angle_deg`` (shape (..., 3))."""
        return periodic_interp(angle_deg, self.angles_deg, np.column_stack([self.C_X, self.C_Y, self.C_N]))

    def force(self, speed_m_s: float, angle_deg: float) -> np.ndarray:
        """[X N, Y N, N N m] in body axes for a relative flow of ``speed_m_s`` coming from ``angle_deg``."""
        q = 0.5 * self.density_kg_m3 * speed_m_s * speed_m_s
        c = self.coefficients(angle_deg)
        return q * np.array([self.frontal_area_m2 * c[0], self.lateral_area_m2 * c[1],
                             self.lateral_area_m2 * self.length_m * c[2]])


@dataclass(frozen=True)
class WindCoefficients(LoadCoefficients):
    """Wind-load coefficients (above-water areas, air density)."""


@dataclass(frozen=True)
class CurrentCoefficients(LoadCoefficients):
    """Current-load coefficients (underwater areas, water density)."""


def relative_flow(speed_m_s: float, direction_rad: float, psi: float, u: float, v: float) -> tuple[float, float]:
    """Speed (m/s) and the angle it comes from relative to the bow (deg, in [0, 360)) of a flow
    of Earth-fixed ``speed_m_s`` running TOWARDS ``direction_rad`` (as :class:`Wind` and
    :class:`Current`), seen from a vessel at heading ``psi`` moving at body velocities u, v."""
    ur = speed_m_s * math.cos(direction_rad - psi) - u
    vr = speed_m_s * math.sin(direction_rad - psi) - v
    towards = math.degrees(math.atan2(vr, ur))
    return math.hypot(ur, vr), float(np.mod(towards + 180.0, 360.0))


def wind_force(wind: Wind, psi: float, u: float, v: float,
               table: WindCoefficients | None = None) -> tuple[float, float, float]:
    """The wind load in body axes: from ``table`` when given (the vessel's ``environment.wind``;
    ``wind``'s speed and direction, its areas and coefficients unused), else the analytic
    :meth:`Wind.force` (2.78), unchanged."""
    if table is None:
        return wind.force(psi, u, v)
    if wind.speed_m_s == 0.0:
        return (0.0, 0.0, 0.0)
    speed, gamma = relative_flow(wind.speed_m_s, wind.direction_rad, psi, u, v)
    f = table.force(speed, gamma)
    return (float(f[0]), float(f[1]), float(f[2]))


def current_force(current: Current, psi: float, u: float, v: float, table: CurrentCoefficients) -> np.ndarray:
    """The quasi-static current load of ``table`` in body axes, for the relative current.  Not
    applied by the truth plant, whose damping already acts on the relative velocity (2.69)-(2.71):
    this is for capability and static-load analysis."""
    speed, gamma = relative_flow(current.speed_m_s, current.direction_rad, psi, u, v)
    return table.force(speed, gamma)


@dataclass(frozen=True)
class DriftTable:
    """Mean wave-drift coefficients per unit amplitude squared over the direction the waves come
    from relative to the bow (deg, increasing in [0, 360)) and the wave period (s, increasing);
    ``values`` is (directions, periods, 3): surge N/m^2, sway N/m^2, yaw N m/m^2."""

    directions_deg: np.ndarray
    periods_s: np.ndarray
    values: np.ndarray

    def at_direction(self, direction_deg: float) -> np.ndarray:
        """(periods, 3): the table interpolated (periodically, linearly) to ``direction_deg``."""
        d = np.asarray(self.directions_deg, dtype=float)
        P = self.periods_s.size
        flat = self.values.reshape(d.size, P * 3)
        return periodic_interp(direction_deg, d, flat).reshape(P, 3)

    def __call__(self, direction_deg: float, period_s: np.ndarray | float) -> np.ndarray:
        """H at ``direction_deg`` and ``period_s`` (shape (..., 3)), linear in the period, held
        constant outside the tabulated periods."""
        h = self.at_direction(direction_deg)
        T = np.asarray(period_s, dtype=float)
        return np.stack([np.interp(T, self.periods_s, h[:, i]) for i in range(3)], axis=-1)

    def coefficient(self, direction_deg: float) -> DriftCoefficient:
        """The :class:`DriftCoefficient` over frequency (w = 2 pi / T, increasing) at
        ``direction_deg``, for Newman's approximation (:func:`drift_force`)."""
        h = self.at_direction(direction_deg)
        omega = 2.0 * np.pi / self.periods_s
        order = np.argsort(omega)
        return DriftCoefficient(omega[order], h[order])


def mean_drift_force_sea(table: DriftTable, sea: SeaState, band: tuple[float, float] = WAVE_BAND,
                         n: int = 2001) -> np.ndarray:
    """The mean drift force (3,) of a JONSWAP sea from ``table`` at the sea's direction:
    2 int S(w) H(w) dw over ``band`` x w_p (the limit of sum a_k^2 H(w_k) with a_k^2 = 2 S dw)."""
    H = table.coefficient(float(np.rad2deg(sea.direction_rad)))
    w = np.linspace(band[0] * sea.omega_p, band[1] * sea.omega_p, n)
    f = 2.0 * jonswap_scaled(w, sea)[:, None] * H(w)
    return np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(w)[:, None], axis=0)


@dataclass(frozen=True)
class VesselEnvironment:
    """A vessel spec's ``environment`` section: the tabulated loads (each optional)."""

    wind: WindCoefficients | None = None
    current: CurrentCoefficients | None = None
    wave_drift: DriftTable | None = None
