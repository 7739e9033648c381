"""Structural assumptions of thesis chapter 4 and the error that names a violated one.

Property 4.1: a 3x3 matrix commutes with R(alpha) for all alpha iff it commutes
with S of (4.2), i.e. iff it has the form [[a, -b, 0], [b, a, 0], [0, 0, c]].

* A2a (4.3): d11 > 0 and d22 > 0.
* A3a (4.3) / A2b (4.4): T_b and every 3x3 sub-block of the (position) wave
  model matrix commute with R (North and East share w0, zeta and T_b).
* A4a (4.3): Pi_i = Upsilon_i^T Upsilon_i commutes with R (surge measured iff sway is).
* A5 (4.3) / A3b (4.4): every 3x3 sub-block of the Earth-fixed gains
  (K1i, K2i, K3i, resp. K11, K21, K31) commutes with R.
"""

from __future__ import annotations

import numpy as np

from dpdesign.core.errors import SpecError
from dpdesign.modelling.kinematics import S as S_SKEW

ASSUMPTIONS = {
    "A2a": "the surge and sway damping d11 and d22 are positive",
    "A3a": "T_b and every 3x3 block of the wave model A_w commute with R(psi) (equal North and East parameters)",
    "A4a": "Pi_i = Upsilon_i^T Upsilon_i commutes with R(psi): surge and sway velocity (acceleration) "
           "are measured together or not at all",
    "A5": "every 3x3 block of the Earth-fixed gains K1i, K2i, K3i commutes with R(psi)",
    "A2b": "T_b and every 3x3 block of the position wave model A_pw commute with R(psi) "
           "(equal North and East parameters)",
    "A3b": "every 3x3 block of K11, K21 and K31 commutes with R(psi) (equal North and East gains)",
}


#: the thesis equation that states each assumption
EQUATIONS = {"A2a": "(4.3)", "A3a": "(4.3)", "A4a": "(4.3)", "A5": "(4.3)", "A2b": "(4.4)", "A3b": "(4.4)"}


class AssumptionError(SpecError):
    """A structural assumption of thesis chapter 4 does not hold (exit code 2): an error, not a
    warning, because the observer's certificate (Theorems 4.1-4.2) rests on it, so a design
    without it would be meaningless.  ``assumption`` and ``equation`` name it."""

    def __init__(self, assumption: str, found: str, file: str | None = None, key: str | None = None):
        self.assumption = assumption
        self.equation = EQUATIONS[assumption]
        super().__init__(file, key, f"assumption {assumption} of {self.equation} to hold "
                                    f"({ASSUMPTIONS[assumption]})",
                         f"assumption {assumption} of {self.equation} violated: {found}; the observer's "
                         "certificate rests on it, so no design is made")


def commutator_residual(X: np.ndarray) -> float:
    """Largest entry of X S - S X over all 3x3 blocks of X (rows and columns multiples of 3)."""
    X = np.asarray(X, dtype=float)
    if X.size == 0:
        return 0.0
    r, c = X.shape
    if r % 3 or c % 3:
        raise ValueError(f"expected a matrix of 3x3 blocks; got shape {X.shape}")
    Sb_r = np.kron(np.eye(r // 3), S_SKEW)
    Sb_c = np.kron(np.eye(c // 3), S_SKEW)
    return float(np.max(np.abs(X @ Sb_c - Sb_r @ X)))


def require_commuting(assumption: str, blocks: dict[str, np.ndarray], rtol: float = 1e-12,
                      file: str | None = None, key: str | None = None) -> None:
    """Raise AssumptionError unless every named matrix's 3x3 blocks commute with R."""
    for name, X in blocks.items():
        X = np.asarray(X, dtype=float)
        scale = max(float(np.max(np.abs(X))) if X.size else 0.0, 1e-300)
        res = commutator_residual(X)
        if res > rtol * scale:
            raise AssumptionError(assumption, f"{name} has a 3x3 block that does not commute with R(psi) "
                                  f"(largest entry of X S - S X is {res:.3g}; North and East entries differ)",
                                  file, key)


def require_pi_commutes(assumption: str, measured: tuple[int, ...], what: str,
                        file: str | None = None, key: str | None = None) -> None:
    """A4a: surge (0) and sway (1) must be measured together or not at all."""
    if (0 in measured) != (1 in measured):
        has, lacks = ("surge", "sway") if 0 in measured else ("sway", "surge")
        raise AssumptionError(assumption, f"{has} {what} is measured but {lacks} {what} is not, so "
                              f"Pi = Upsilon^T Upsilon = diag{tuple(int(i in measured) for i in range(3))} "
                              "does not commute with R(psi)", file, key)
