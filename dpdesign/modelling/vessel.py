"""The vessel of thesis eq. (2.63)-(2.68) / (5.14)-(5.15): the 3-DOF low-speed design model
M nu_dot + D nu (+ G eta) = tau, the thrusters of Appendix E (E.5)-(E.11) and, optionally,
an identified nonlinear model (the simulator's truth plant, :mod:`dpdesign.modelling.plant`).

The vessel spec that describes one (``schema: dpdesign.vessel/1``, keys and units) is read
by :mod:`dpdesign.files.vessel_spec`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from dpdesign.modelling.loading import LoadingSet


@dataclass(frozen=True)
class Thruster:
    """One actuator of Appendix E: a main propeller with rudder or a tunnel thruster."""

    name: str
    type: str
    position_m: np.ndarray  # [x, y] in the body frame
    k_Tp: float
    k_Tn: float
    max_shaft_speed_hz: float
    rudder: dict[str, float] | None = None  # k_Lw, k_Ld1, ... and max_rudder_angle_deg

    def thrust(self, w: np.ndarray | float) -> np.ndarray:
        """Nominal thrust T(w) of eq. (E.5), N, for shaft speed ``w`` in rev/s."""
        w = np.asarray(w, dtype=float)
        return np.where(w >= 0, self.k_Tp * w * w, self.k_Tn * np.abs(w) * w)


@dataclass(frozen=True)
class Vessel:
    """The design model of a vessel (one spec file)."""

    name: str
    M: np.ndarray
    D: np.ndarray
    G: np.ndarray
    yaw_rate_limit_deg_s: float
    thrusters: tuple[Thruster, ...] = ()
    length_m: float | None = None
    description: str = ""
    source: Path | None = None
    sha256: str = ""
    truth_model: "TruthModel | None" = field(default=None, compare=False)
    #: the loading conditions the vessel is operated in (:mod:`dpdesign.modelling.loading`), or None
    loading: "LoadingSet | None" = field(default=None, compare=False)

    @property
    def yaw_rate_limit_rad_s(self) -> float:
        return float(np.deg2rad(self.yaw_rate_limit_deg_s))


RIGID_BODY_KEYS = ("mass_kg", "I_z_kg_m2", "x_g_m")
ADDED_MASS_KEYS = ("X_udot", "Y_vdot", "Y_rdot", "N_vdot", "N_rdot")
DAMPING_KEYS = ("X_u", "X_absu_u", "X_uuu", "Y_v", "Y_absv_v", "Y_absr_v", "Y_r", "Y_absv_r", "Y_absr_r",
                "N_v", "N_absv_v", "N_absr_v", "N_r", "N_absv_r", "N_absr_r")
TRUTH_KEYS = ("source", "rigid_body", "added_mass", "damping", "coriolis")


@dataclass(frozen=True)
class TruthModel:
    """The identified nonlinear model of a vessel spec's ``truth_model`` mapping."""

    mass_kg: float
    I_z_kg_m2: float
    x_g_m: float
    added_mass: dict[str, float]
    damping: dict[str, float]
    coriolis: bool = True
    source: str = ""

    @property
    def M(self) -> np.ndarray:
        """M = M_RB + M_A (2.64)-(2.66), kg, kg, kg m^2."""
        m, xg, a = self.mass_kg, self.x_g_m, self.added_mass
        return np.array([[m - a["X_udot"], 0.0, 0.0],
                         [0.0, m - a["Y_vdot"], m * xg - a["Y_rdot"]],
                         [0.0, m * xg - a["N_vdot"], self.I_z_kg_m2 - a["N_rdot"]]])

    @property
    def D_L(self) -> np.ndarray:
        """D(0): the linear damping of the identified model (not symmetric)."""
        d = self.damping
        return np.array([[-d["X_u"], 0.0, 0.0], [0.0, -d["Y_v"], -d["Y_r"]], [0.0, -d["N_v"], -d["N_r"]]])
