"""Froude ("Bis") scaling between a reference vessel and another of similar form.

With the length L, the mass m and the time sqrt(L/g) as units (the "Bis" system of
T. I. Fossen, *Guidance and Control of Ocean Vehicles*, 1994; the thesis itself works in SI
units on the 1:70 model), two geometrically similar hulls have the same normalised model: a quantity
with units kg^a m^b s^c scales by mu^a lambda^(b + c/2), where lambda = L / L_ref and mu = m /
m_ref.  dpdesign uses it to write templates (`dpdesign new`) whose numbers are of the right size for
the engineer's vessel: the thesis's Cybership II (1:70 model of a supply vessel, L = 1.255 m, m =
23.8 kg, Table E.1) and its tuning of 6.2 (Omega = diag(1.2, 0.7, 0.8) rad/s, Lambda = I, Ki = 0.02
I) scaled to the target length and mass.  A template is a starting point of the right order of
magnitude, not a model: its numbers
are to be replaced by the vessel's own hydrodynamic data.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: the reference vessel: Cybership II, thesis Table E.1 (length m, taken as L_pp like every vessel's
#: ``length_m``; rigid-body mass kg)
REF_LENGTH_M = 1.255
REF_MASS_KG = 23.8
#: Table E.1: M = M_RB + M_A and D_L of the reference (kg, kg m^2; kg/s, kg m/s, kg m^2/s)
REF_M = np.array([[25.8, 0.0, 0.0], [0.0, 33.8, 0.0], [0.0, 0.0, 2.76]])
REF_D = np.array([[2.0, 0.0, 0.0], [0.0, 7.0, 0.1], [0.0, 0.1, 0.5]])
#: the reference's physical yaw-rate limit (deg/s; thesis 6.2: bounds "exceed the physical
#: limit by a factor of 10")
REF_YAW_RATE_LIMIT_DEG_S = 60.0
#: the thesis's tuning (6.2): natural frequencies (rad/s), relative damping, integral gain
#: Ki = 0.02 I (N/(m s), N m/(rad s)) as the normalised Ki_bar = M^-1 Ki (1/s^3, (5.61))
REF_OMEGA_RAD_S = np.array([1.2, 0.7, 0.8])
REF_LAMBDA = np.array([1.0, 1.0, 1.0])
REF_KI = np.array([0.02, 0.02, 0.02])
REF_KI_BAR = REF_KI / np.diag(REF_M)
#: the reference wave climate of the thesis's experiments (6.3): JONSWAP T_p and H_s
REF_TP_S = 0.75
REF_HS_M = 0.02


@dataclass(frozen=True)
class Froude:
    """Length ratio ``lam`` = L / L_ref and mass ratio ``mu`` = m / m_ref."""

    lam: float
    mu: float

    @classmethod
    def of(cls, length_m: float, mass_kg: float | None = None) -> Froude:
        """The scaling to a vessel of ``length_m`` (and ``mass_kg``; default: the reference's
        displacement scaled by lambda^3, a hull of the same form)."""
        lam = length_m / REF_LENGTH_M
        return cls(lam, (mass_kg / REF_MASS_KG) if mass_kg is not None else lam ** 3)

    @classmethod
    def from_inertia(cls, M: np.ndarray, length_m: float | None = None) -> Froude:
        """The scaling of a vessel given by its inertia M (and length, when known): without the
        length, lambda from the surge mass as if the hull had the reference's form."""
        mu = M[0, 0] / REF_M[0, 0]
        lam = length_m / REF_LENGTH_M if length_m is not None else mu ** (1.0 / 3.0)
        return cls(lam, mu)

    def time(self, t: float) -> float:
        """Seconds scale by sqrt(lambda)."""
        return t * np.sqrt(self.lam)

    def rate(self, w):
        """Frequencies and angular rates (1/s) scale by 1/sqrt(lambda)."""
        return np.asarray(w) / np.sqrt(self.lam)

    def length(self, x: float) -> float:
        return x * self.lam

    def inertia(self) -> np.ndarray:
        """M: kg entries by mu, kg m (cross) by mu lambda, kg m^2 (yaw) by mu lambda^2."""
        k = np.array([[0, 0, 1], [0, 0, 1], [1, 1, 2]])
        return REF_M * self.mu * self.lam ** k

    def damping(self) -> np.ndarray:
        """D: kg/s by mu / sqrt(lambda), kg m/s by mu sqrt(lambda), kg m^2/s by mu lambda^1.5."""
        k = np.array([[0, 0, 1], [0, 0, 1], [1, 1, 2]])
        return REF_D * self.mu * self.lam ** k / np.sqrt(self.lam)

    def ki_bar(self) -> np.ndarray:
        """Ki_bar (1/s^3) by lambda^-1.5."""
        return REF_KI_BAR * self.lam ** -1.5


def round_sig(x: float, digits: int = 3) -> float:
    """``x`` to ``digits`` significant digits (template values a person would write)."""
    return float(f"{x:.{digits}g}")


__all__ = ["Froude", "round_sig", "REF_LENGTH_M", "REF_MASS_KG", "REF_M", "REF_D", "REF_OMEGA_RAD_S",
           "REF_LAMBDA", "REF_KI_BAR", "REF_YAW_RATE_LIMIT_DEG_S", "REF_TP_S", "REF_HS_M"]
