"""A synthesised commutating controller (thesis (5.17), (5.44)): the gains Ki, Kp, Kd, Ka,
the acceleration filter, the closed loop (5.21) / (5.50) they give on the design model, and
what its analysis (poles, certified r_max, norms) needs.  Every synthesis method returns one:
pole placement (5.4.2, :mod:`.pole_placement`), the r = 0 linearisation of the backstepping
law (5.5, :mod:`.backstepping`) and the DP plant's LMI design (5.3.2, :mod:`.lmi.design`).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dpdesign.certify.rmax import DEFAULT_RTOL
from dpdesign.control.closedloop import AccelerationFilter, ClosedLoop
from dpdesign.modelling.vessel import Vessel

#: default norm channels: per degree of freedom, disturbance to position and to thrust
DEFAULT_CHANNELS = (
    ("w_surge", "x"), ("w_surge", "tau_surge"),
    ("w_sway", "y"), ("w_sway", "tau_sway"),
    ("w_yaw", "psi"), ("w_yaw", "tau_yaw"),
)


class RobustLyapunov(str, enum.Enum):
    """The Lyapunov function of the robust certificates over a vessel's loading set
    (:mod:`dpdesign.control.robust`): one P_i per vertex, P(lambda) affine over the hull (the default:
    never below the common-P value, which it starts from), or one P for every loading (quadratic
    stability: faster, more conservative)."""

    PARAMETER_DEPENDENT = "parameter-dependent"
    COMMON = "common"


@dataclass(frozen=True)
class AnalysisSettings:
    """What to analyse: the relative width of the final r_max bracket, the norm channels
    (input, output) and the Lyapunov function of the robust certificates (the ``analysis`` section of a
    controller spec)."""

    rmax_rtol: float = DEFAULT_RTOL
    channels: tuple[tuple[str, str], ...] = DEFAULT_CHANNELS
    robust_lyapunov: RobustLyapunov = RobustLyapunov.PARAMETER_DEPENDENT


@dataclass(frozen=True)
class Tuning:
    """The pole-placement parameters of 5.4.2 as written in the spec."""

    Omega: np.ndarray
    Lambda: np.ndarray
    Ki: np.ndarray | None
    Ki_bar: np.ndarray | None
    gain_fraction: np.ndarray | None


@dataclass
class Design:
    """A synthesised commutating controller with everything needed to analyse it."""

    name: str
    method: str
    vessel: Vessel
    Ki: np.ndarray
    Kp: np.ndarray
    Kd: np.ndarray
    Ka: np.ndarray
    filter: AccelerationFilter
    tuning: Tuning | None
    closed_loop: ClosedLoop
    channels: tuple[tuple[str, str], ...] = DEFAULT_CHANNELS
    rmax_rtol: float = DEFAULT_RTOL
    #: the Lyapunov function of the robust certificates over the vessel's loading set
    robust_lyapunov: RobustLyapunov = RobustLyapunov.PARAMETER_DEPENDENT
    description: str = ""
    spec_path: Path | None = None
    spec_sha256: str = ""
    M_a: np.ndarray | None = None
