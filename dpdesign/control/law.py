"""The commutating control law (thesis (5.17), (5.44)) with the design model it was made
for, as the simulator and the output-feedback analysis use it:

    tau = -Ki R^T(psi) xi - Kp R^T(psi) eta_e - Kd nu_e - Ka a_f,   a_f' = A_f a_f + B_f Pi nu'

with M, D, G of the design model; ``backstepping`` holds the law of thesis 5.5 when the
gains are its r = 0 values (:mod:`.backstepping`).  A gain file
(:class:`dpdesign.files.gainfile.GainFile`) is one, read from disk.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dpdesign.control.backstepping import BacksteppingLaw
from dpdesign.control.closedloop import AccelerationFilter, ClosedLoop, closed_loop


@dataclass(kw_only=True)
class ControlLaw:
    """Gains, filter and design model of one controller; ``path`` names the file it came from."""

    name: str
    M: np.ndarray
    D: np.ndarray
    G: np.ndarray
    Ki: np.ndarray
    Kp: np.ndarray
    Kd: np.ndarray
    Ka: np.ndarray
    filter: AccelerationFilter
    backstepping: BacksteppingLaw | None = None  # the law of thesis 5.5 when the gains are its r = 0 values
    path: Path | None = None
    method: str | None = None   # the design method that produced the gains (a gain file's ``method``)

    def closed_loop(self) -> ClosedLoop:
        """The closed loop (5.21) / (5.50) of these gains on the design model."""
        return closed_loop(self.M, self.D, self.Ki, self.Kp, self.Kd, self.Ka, self.filter, self.G)
