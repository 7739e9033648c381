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
    from dpdesign.core.diagnostics import SpecWarning
    from dpdesign.modelling.environment import VesselEnvironment
    from dpdesign.modelling.loading import LoadingSet


#: Thruster types.  ``propeller-rudder`` and a ``tunnel`` given by shaft-speed coefficients are the
#: devices of Appendix E (E.5)-(E.11), allocated by the sector algorithm of chapter 7; ``azimuth``,
#: ``propeller`` (a main propeller without rudder) and a ``tunnel`` given in thrust are devices of the
#: thrust-level model below, allocated by the constrained optimisation over extended thrust
#: (7.7)-(7.13) with each device's domain D_k.
THRUSTER_TYPES = ("propeller-rudder", "tunnel", "azimuth", "propeller")
#: Types whose thrust can point in a range of directions (two extended-thrust entries, (7.11)).
ROTATABLE_TYPES = ("propeller-rudder", "azimuth")


def _wrap_deg(a: np.ndarray | float) -> np.ndarray:
    return np.mod(np.asarray(a, dtype=float), 360.0)


@dataclass(frozen=True)
class AngleTable:
    """A thrust-efficiency factor over the azimuth angle, periodic in 360 deg.

    Angles in degrees, body frame, 0 = thrust ahead, positive towards starboard (the direction of
    the delivered force).  ``angles_deg`` are increasing, in [0, 360); between and beyond the
    points the factor is interpolated linearly, periodically (the last point joins the first across
    360 deg).  A factor of 0 forbids thrust in that direction (a jet into another thruster or the
    hull).  Values in [0, 1].
    """

    angles_deg: np.ndarray
    values: np.ndarray

    def __call__(self, angle_deg: np.ndarray | float) -> np.ndarray:
        a = np.asarray(self.angles_deg, dtype=float)
        v = np.asarray(self.values, dtype=float)
        return np.interp(_wrap_deg(angle_deg), np.r_[a[-1] - 360.0, a, a[0] + 360.0], np.r_[v[-1], v, v[0]])


@dataclass(frozen=True)
class SpeedTable:
    """A thrust-efficiency factor over a speed, m/s (a tunnel thruster's loss with forward speed:
    the vessel's speed through the water, |u - u_c|), interpolated linearly, held constant beyond
    the first and the last point.  Values in [0, 1]."""

    speeds_m_s: np.ndarray
    values: np.ndarray

    def __call__(self, speed_m_s: np.ndarray | float) -> np.ndarray:
        return np.interp(np.abs(np.asarray(speed_m_s, dtype=float)), self.speeds_m_s, self.values)


@dataclass(frozen=True)
class Thruster:
    """One actuator.

    Appendix E devices (shaft-speed model): ``propeller-rudder`` and ``tunnel`` with ``k_Tp``,
    ``k_Tn`` and ``max_shaft_speed_hz`` (E.5)-(E.8).

    Thrust-level devices (``azimuth``, ``propeller``, and a ``tunnel`` given by ``max_thrust_N``):
    the device produces a thrust T along its direction (an azimuth: T >= 0 along its angle; a
    fixed device: T signed along ``direction_deg``, positive up to ``max_thrust_N``, negative down
    to ``-max_thrust_reverse_N``).  The delivered force is ``efficiency * eta(angle) * eta(speed)
    * T`` (the constant factor, the ``angle_efficiency`` table, the ``speed_efficiency`` table).
    Power P = ``rated_power_kW * (|T| / rated_thrust_N) ** 1.5`` kW (propeller at bollard pull:
    T = K_T rho n^2 D^4 and P = 2 pi n Q with Q = K_Q rho n^2 D^5 give P proportional to T^1.5);
    ``max_power_kW`` caps it (a thrust cap ``rated_thrust_N * (max_power_kW / rated_power_kW) **
    (2/3)``).  Angles in degrees in the body frame, 0 = ahead, positive towards starboard.
    """

    name: str
    type: str
    position_m: np.ndarray  # [x, y] in the body frame, m
    k_Tp: float = float("nan")
    k_Tn: float = float("nan")
    max_shaft_speed_hz: float = float("inf")
    rudder: dict[str, float] | None = None  # k_Lw, k_Ld1, ... and max_rudder_angle_deg
    # --- thrust-level model ---
    max_thrust_N: float = float("nan")
    max_thrust_reverse_N: float = 0.0
    #: fixed devices: direction of positive thrust, deg (tunnel 90 = towards starboard, propeller 0)
    direction_deg: float = float("nan")
    #: azimuth: the angles the pod can reach, as (from, to) deg with from < to <= from + 360, swept
    #: clockwise (towards starboard) from ``from`` to ``to``; ``((0, 360),)`` = fully rotatable,
    #: ``((-135, 135),)`` = a pod that cannot point astern

    allowed_sectors_deg: tuple[tuple[float, float], ...] = ((0.0, 360.0),)
    azimuth_rate_deg_s: float = float("inf")
    thrust_time_constant_s: float = 0.0
    thrust_rate_N_s: float = float("inf")
    max_power_kW: float = float("inf")
    rated_thrust_N: float = float("nan")
    rated_power_kW: float = float("nan")
    efficiency: float = 1.0
    angle_efficiency: AngleTable | None = None
    speed_efficiency: SpeedTable | None = None
    retractable: bool = False

    @property
    def thrust_level(self) -> bool:
        """True for a device of the thrust-level model (not an Appendix E shaft-speed device)."""
        return self.type in ("azimuth", "propeller") or (self.type == "tunnel" and np.isfinite(self.max_thrust_N))

    @property
    def rotatable(self) -> bool:
        return self.type in ROTATABLE_TYPES

    @property
    def fully_rotatable(self) -> bool:
        return self.type == "azimuth" and any(b - a >= 360.0 for a, b in self.allowed_sectors_deg)

    def _power_capped(self, thrust_N: float) -> float:
        """``thrust_N`` lowered to the thrust of the power limit, T_rated (P_max / P_rated)^(2/3)."""
        if np.isfinite(self.max_power_kW) and np.isfinite(self.rated_power_kW):
            return float(min(thrust_N, self.rated_thrust_N * (self.max_power_kW / self.rated_power_kW) ** (2.0 / 3.0)))
        return float(thrust_N)

    @property
    def thrust_cap_N(self) -> float:
        """The largest thrust ahead, N: ``max_thrust_N`` lowered by the power limit."""
        return self._power_capped(self.max_thrust_N)

    @property
    def reverse_cap_N(self) -> float:
        """The largest thrust astern / towards port, N (>= 0), lowered by the power limit."""
        return self._power_capped(self.max_thrust_reverse_N)

    def power_kW(self, thrust_N: np.ndarray | float) -> np.ndarray:
        """Power of thrust ``thrust_N`` (before losses), kW: P = P_rated (|T| / T_rated)^1.5."""
        if not np.isfinite(self.rated_power_kW):
            return np.full(np.shape(thrust_N), np.nan)
        return self.rated_power_kW * (np.abs(np.asarray(thrust_N, dtype=float)) / self.rated_thrust_N) ** 1.5

    def angle_factor(self, angle_deg: np.ndarray | float) -> np.ndarray:
        """Constant efficiency times the angle table at ``angle_deg`` (1 where no table)."""
        f = np.full(np.shape(angle_deg), float(self.efficiency))
        if self.angle_efficiency is not None:
            f = f * self.angle_efficiency(angle_deg)
        return f

    def thrust(self, w: np.ndarray | float) -> np.ndarray:
        """Nominal thrust T(w) of eq. (E.5), N, for shaft speed ``w`` in rev/s."""
        w = np.asarray(w, dtype=float)
        return np.where(w >= 0, self.k_Tp * w * w, self.k_Tn * np.abs(w) * w)


@dataclass(frozen=True)
class RedundancyGroup:
    """Thrusters lost together (one switchboard or engine room): the worst-case single failure of
    a DP class 2/3 vessel is the loss of one group (IMO MSC.1/Circ.1580)."""

    name: str
    thrusters: tuple[str, ...]


@dataclass(frozen=True)
class Vessel:
    """The design model of a vessel (one spec file)."""

    name: str
    M: np.ndarray
    D: np.ndarray
    G: np.ndarray
    yaw_rate_limit_deg_s: float
    thrusters: tuple[Thruster, ...] = ()
    #: which thrusters fail together (switchboards / engine rooms)
    redundancy_groups: tuple[RedundancyGroup, ...] = ()
    length_m: float | None = None
    description: str = ""
    source: Path | None = None
    sha256: str = ""
    truth_model: TruthModel | None = field(default=None, compare=False)
    #: the loading conditions the vessel is operated in (:mod:`dpdesign.modelling.loading`), or None
    loading: LoadingSet | None = field(default=None, compare=False)
    #: tabulated wind, current and wave-drift loads (:mod:`dpdesign.modelling.environment`), or None
    environment: VesselEnvironment | None = field(default=None, compare=False)
    #: values of its spec that validate but are suspect (:mod:`dpdesign.modelling.plausibility`)
    warnings: tuple[SpecWarning, ...] = field(default=(), compare=False)

    def lost_with(self, name: str) -> tuple[str, ...] | None:
        """The thrusters a failure of ``name`` takes out: a redundancy group's, or the thruster of that
        name alone; None when ``name`` is neither."""
        for g in self.redundancy_groups:
            if g.name == name:
                return tuple(g.thrusters)
        return (name,) if any(t.name == name for t in self.thrusters) else None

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
