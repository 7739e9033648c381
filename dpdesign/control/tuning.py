"""Pole-placement tuning of the commutating PID with acceleration feedback,
thesis section 5.4.2, eq. (5.55)-(5.64).

With the virtual mass M_a = M + Ka H_f(0) Pi (eq. (5.46); H_f(0) = I for the
first-order low-pass (5.52)), the rotation-free closed loop reads
eta'' + 2 Lambda Omega eta' + Omega^2 eta + Ki_bar int(eta) = w (5.58) when

    2 Lambda Omega = M_a^-1 (D + Kd)      (5.59)
    Omega^2        = M_a^-1 Kp            (5.60)
    Ki_bar         = M_a^-1 Ki            (5.61)

so Kp = M_a Omega^2, Kd = 2 M_a Lambda Omega - D and Ki = M_a Ki_bar.  The
thesis's experiment (6.3) instead fixes Ki = 0.02 I for all three controllers
("K_bar_i was not constant"); both modes are supported.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PoleTuning:
    """Gains of eq. (5.59)-(5.61) with the virtual mass they were computed for."""

    Ki: np.ndarray
    Kp: np.ndarray
    Kd: np.ndarray
    M_a: np.ndarray


def virtual_mass(M: np.ndarray, Ka: np.ndarray, dc_gain: np.ndarray, Pi: np.ndarray) -> np.ndarray:
    """M_a = M + Ka H_f(0) Pi, eq. (5.46) with the filter's low-frequency gain."""
    if Ka.size == 0:
        return M.copy()
    return M + Ka @ dc_gain @ Pi


def pole_placement(D: np.ndarray, Omega: np.ndarray, Lambda: np.ndarray, M_a: np.ndarray,
                   Ki: np.ndarray | None = None, Ki_bar: np.ndarray | None = None) -> PoleTuning:
    """Kp, Kd (and Ki) from eq. (5.59)-(5.61) for the damping D and the virtual mass M_a.

    Exactly one of ``Ki`` (absolute, N/(m s)) and ``Ki_bar`` (normalised by M_a,
    1/s^3) must be given.  ``Omega`` and ``Lambda`` are 3x3 (diagonal in the
    thesis, (5.62)-(5.63)).
    """
    if (Ki is None) == (Ki_bar is None):
        raise ValueError("give exactly one of Ki and Ki_bar")
    Kp = M_a @ Omega @ Omega
    Kd = 2.0 * M_a @ Lambda @ Omega - D
    Ki_abs = Ki if Ki is not None else M_a @ Ki_bar
    return PoleTuning(np.array(Ki_abs, dtype=float), Kp, Kd, M_a)


def mass_damper_corners(m: float, d: float, alpha: float, T_f: float) -> tuple[float, float]:
    """Corner frequencies omega_a, omega_e of eq. (3.8) for the 1-DOF mass-damper.

    omega_a = 1 / (T_m (1 + alpha)), omega_e = (1 + alpha) / T_f with T_m = m / d;
    the approximation (3.7) of the exact transfer function (3.6) holds for T_f << T_m.
    """
    T_m = m / d
    return 1.0 / (T_m * (1.0 + alpha)), (1.0 + alpha) / T_f
