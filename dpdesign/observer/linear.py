"""A linear observer as the rest of the loop sees it: z' = A z + B u, estimates = C z + D u
with named inputs (measurements y, thrust tau) and outputs (eta^, nu^, nu'^, b^), and the
rotation structure S_z of (4.91).  The simplified observer of 4.4 is one
(:class:`~dpdesign.observer.model.ObserverSystem`); an observer gain file stores one; the
simulator's estimator and the output-feedback loop of 5.4.3 consume one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: the observer outputs a controller uses: eta^, nu^, nu'^ (in this order)
ESTIMATE_OUTPUTS = ("x_hat", "y_hat", "psi_hat", "u_hat", "v_hat", "r_hat", "udot_hat", "vdot_hat", "rdot_hat")


@dataclass(frozen=True)
class ObserverMatrices:
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    S_z: np.ndarray
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    name: str = "observer"


def observer_matrices_from_system(system, name: str = "observer") -> ObserverMatrices:
    """Wrap an :class:`~dpdesign.observer.model.ObserverSystem` (e.g. ``design_observer(spec).system``)."""
    return ObserverMatrices(system.A, system.B, system.C, system.D, system.S_z, tuple(system.inputs),
                            tuple(system.outputs), name)
