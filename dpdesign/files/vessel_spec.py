"""Vessel spec files, ``schema: dpdesign.vessel/1``, parsed and validated into a
:class:`dpdesign.modelling.vessel.Vessel`: the 3-DOF low-speed model of thesis eq.
(2.63)-(2.68) / (5.14)-(5.15), M nu_dot + D nu (+ G eta) = tau, and the thruster layout and
models of Appendix E, eq. (E.5)-(E.11).

Keys and units (SI, angles in radians unless the key name says deg):

=========================  ==========================================================
``schema``                 ``dpdesign.vessel/1``
``name``                   free text
``description``            free text (optional)
``length_m``               length between perpendiculars L_pp, m (optional)
``M``                      3x3 inertia matrix incl. added mass, [kg, kg, kg m^2];
                           symmetric positive definite (Table E.1)
``D``                      3x3 linear damping, [kg/s, kg m/s, kg m^2/s]; D + D^T >= 0
``G``                      3x3 mooring stiffness (optional, default 0), [N/m, N/rad]
``yaw_rate_limit_deg_s``   physical yaw-rate limit used by ``rmax check``, deg/s
``thrusters``              list of thruster mappings (optional), see below
``redundancy_groups``      list of {``name``, ``thrusters``: [names]} (optional): thrusters
                           lost together (a switchboard, an engine room); every thruster in
                           at most one group, one in no group fails on its own
``truth_model``            optional nonlinear identified model (used by the simulator)
``loading``                optional loading conditions or ranges (:func:`parse_loading`)
``environment``            optional tabulated loads: ``wind``, ``current``, ``wave_drift``
=========================  ==========================================================

Thruster mapping keys: ``name``; ``type`` (``propeller-rudder``, ``tunnel``, ``azimuth`` or
``propeller``); ``position_m`` [x, y] in the body frame, m (with ``length_m`` L given, inside
the box |x| <= L, |y| <= 0.3 L).  Angles in deg, body frame, 0 = ahead, positive towards
starboard.

Appendix E shaft-speed devices (``propeller-rudder``; ``tunnel`` with ``k_Tp``): ``k_Tp``,
``k_Tn`` thrust coefficients N s^2 (T = k_Tp w^2 for w >= 0, k_Tn |w| w for w < 0, w in
rev/s, eq. (E.5)); ``max_shaft_speed_hz`` (rev/s); for ``propeller-rudder`` also ``k_Lw`` s,
``k_Ld1`` 1/rad, ``k_Ld2`` 1/rad^2, ``k_Dw`` s, ``k_Dd1`` 1/rad, ``k_Dd2`` 1/rad^2 (eq.
(E.6)-(E.7)) and ``max_rudder_angle_deg``.

Thrust-level devices (``azimuth``; ``propeller``; ``tunnel`` with ``max_thrust_N``), no
shaft-speed or rudder key:

============================  ==================================================================
``max_thrust_N``              N, required: an azimuth's along its angle, a tunnel's towards
                              starboard, a propeller's along ``direction_deg``
``max_thrust_reverse_N``      N >= 0: a tunnel's towards port, a propeller's astern (both
                              required); an azimuth's opposite to its angle, only when it is
                              not fully rotatable
``direction_deg``             propeller only, default 0 (ahead)
``allowed_sectors_deg``       azimuth only: [[from, to], ...] deg, from < to <= from + 360,
                              swept towards starboard; default [[0, 360]]
``forbidden_sectors_deg``     azimuth only, instead of the above: their complement
``azimuth_rate_deg_s``        azimuth only: turning-rate limit, deg/s
``thrust_time_constant_s``    first-order thrust lag, s (or ``thrust_rate_N_s``, N/s)
``rated_thrust_N``,           the bollard-pull point of P = P_rated (|T| / T_rated)^1.5 (N, kW;
``rated_power_kW``            both or neither)
``max_power_kW``              power limit, kW (needs the rated pair)
``efficiency``                constant loss factor in [0, 1] (default 1)
``angle_loss``                azimuth only: {``angles_deg``: increasing in [0, 360),
                              ``efficiency``: [0, 1] each}, periodic linear interpolation
``speed_loss``                tunnel only: {``speeds_m_s``: increasing, >= 0, ``efficiency``}
``retractable``               azimuth only, boolean (default false)
============================  ==================================================================

``environment`` mapping (:mod:`dpdesign.modelling.environment`; angles the relative flow comes
FROM relative to the bow, deg, 0 = head on, 90 = from starboard): ``wind`` and ``current``
with ``frontal_area_m2``, ``lateral_area_m2`` (m^2), ``length_m`` (m, default the vessel's),
``air_density_kg_m3`` (default 1.226) or ``water_density_kg_m3`` (default 1025),
``angles_deg`` and ``C_X``, ``C_Y``, ``C_N`` (X = q A_F C_X, Y = q A_L C_Y, N = q A_L L C_N,
q = rho V^2 / 2); ``wave_drift`` with ``directions_deg`` (waves coming from, 0 = head seas),
``periods_s`` and the matrices (directions x periods) ``surge_N_per_m2``, ``sway_N_per_m2``,
``yaw_N_m_per_m2``, per unit wave amplitude squared.

``truth_model`` mapping (the identified nonlinear model, :class:`~dpdesign.modelling.vessel.TruthModel`;
the equations are in :mod:`dpdesign.modelling.plant`):

=====================  ==================================================================
``truth_model`` key    meaning
=====================  ==================================================================
``source``             free text (optional)
``rigid_body``         ``mass_kg`` m, ``I_z_kg_m2`` I_z, ``x_g_m`` x_g (centre of gravity
                       ahead of the body origin)
``added_mass``         ``X_udot``, ``Y_vdot``, ``Y_rdot``, ``N_vdot``, ``N_rdot`` (kg, kg m,
                       kg m^2; hydrodynamic derivatives, normally negative); Y_rdot must
                       equal N_vdot so that M is symmetric
``damping``            ``X_u``, ``X_absu_u``, ``X_uuu``, ``Y_v``, ``Y_absv_v``,
                       ``Y_absr_v``, ``Y_r``, ``Y_absv_r``, ``Y_absr_r``, ``N_v``,
                       ``N_absv_v``, ``N_absr_v``, ``N_r``, ``N_absv_r``, ``N_absr_r``
                       (SI; ``absu_u`` is X_{|u|u} etc.)
``coriolis``           include C_RB and C_A (optional, default true)
=====================  ==================================================================
"""

from __future__ import annotations

import difflib
from dataclasses import replace
from pathlib import Path

import numpy as np

from dpdesign.core.validate import Loaded, Node, check_symmetric_pd, description_of, expect_schema, load_yaml, safe_name
from dpdesign.modelling.environment import (
    AIR_DENSITY_KG_M3,
    WATER_DENSITY_KG_M3,
    CurrentCoefficients,
    DriftTable,
    VesselEnvironment,
    WindCoefficients,
)
from dpdesign.modelling.loading import LoadingKind, LoadingRanges, LoadingSet, LoadingVertex
from dpdesign.modelling.plausibility import vessel_warnings
from dpdesign.modelling.vessel import (
    ADDED_MASS_KEYS,
    DAMPING_KEYS,
    RIGID_BODY_KEYS,
    THRUSTER_TYPES,
    TRUTH_KEYS,
    AngleTable,
    RedundancyGroup,
    SpeedTable,
    Thruster,
    TruthModel,
    Vessel,
)

VESSEL_SCHEMA = "dpdesign.vessel/1"

_THRUSTER_TYPES = THRUSTER_TYPES
_COMMON_KEYS = ["name", "type", "position_m"]
#: the shaft-speed model of Appendix E (E.5)
_SHAFT_KEYS = ["k_Tp", "k_Tn", "max_shaft_speed_hz"]
_RUDDER_KEYS = ["k_Lw", "k_Ld1", "k_Ld2", "k_Dw", "k_Dd1", "k_Dd2", "max_rudder_angle_deg"]
#: the thrust-level model (:class:`~dpdesign.modelling.vessel.Thruster`)
_THRUST_KEYS = ["max_thrust_N", "max_thrust_reverse_N", "direction_deg", "allowed_sectors_deg",
                "forbidden_sectors_deg", "azimuth_rate_deg_s", "thrust_time_constant_s", "thrust_rate_N_s",
                "max_power_kW", "rated_thrust_N", "rated_power_kW", "efficiency", "angle_loss", "speed_loss",
                "retractable"]
_DYNAMICS_POWER_KEYS = ["thrust_time_constant_s", "thrust_rate_N_s", "max_power_kW", "rated_thrust_N",
                        "rated_power_kW", "efficiency"]
#: the thrust-level keys of each thrust-level device
_AZIMUTH_KEYS = ["max_thrust_N", "max_thrust_reverse_N", "allowed_sectors_deg", "forbidden_sectors_deg",
                 "azimuth_rate_deg_s", "angle_loss", "retractable"] + _DYNAMICS_POWER_KEYS
_TUNNEL_THRUST_KEYS = ["max_thrust_N", "max_thrust_reverse_N", "speed_loss"] + _DYNAMICS_POWER_KEYS
_PROPELLER_KEYS = ["max_thrust_N", "max_thrust_reverse_N", "direction_deg"] + _DYNAMICS_POWER_KEYS
_ANGLE_TABLE_KEYS = ["angles_deg", "efficiency"]
_SPEED_TABLE_KEYS = ["speeds_m_s", "efficiency"]
#: the plausible box of thruster positions, in vessel lengths: |x| <= BOX_X L, |y| <= BOX_Y L
#: (the body origin may lie anywhere from the stern to amidships: Cybership II's bow tunnel of
#: (E.11) is 0.91 L ahead of its origin)
BOX_X, BOX_Y = 1.0, 0.3


def _device(ttype: str, node: Node) -> str:
    """'shaft' (Appendix E) or 'thrust' (thrust-level model), refusing a mix of the two."""
    if ttype == "propeller-rudder":
        return "shaft"
    if ttype in ("azimuth", "propeller"):
        return "thrust"
    shaft = [k for k in _SHAFT_KEYS if k in node.value]
    thrust = [k for k in _THRUST_KEYS if k in node.value]
    if shaft and thrust:
        raise node.fail("a tunnel given either by its shaft-speed coefficients (k_Tp, k_Tn, max_shaft_speed_hz; "
                        "Appendix E) or in thrust (max_thrust_N, max_thrust_reverse_N, ...), not both",
                        f"the keys '{shaft[0]}' and '{thrust[0]}'")
    if not shaft and not thrust:
        raise node.fail("a tunnel with k_Tp and k_Tn (Appendix E shaft-speed model) or with max_thrust_N and "
                        "max_thrust_reverse_N (in thrust, N)", "neither", key=f"{node.path}.max_thrust_N")
    return "shaft" if shaft else "thrust"


def _refuse_foreign(node: Node, allowed: list[str], what: str) -> None:
    for k in node.value:
        if k not in allowed:
            family = ("a key of the Appendix E shaft-speed model (propeller-rudder, tunnel with k_Tp)"
                      if k in _SHAFT_KEYS + _RUDDER_KEYS else "a key of the thrust-level model")
            raise node.fail(f"the keys of {what}: {sorted(allowed)}", f"key '{k}' ({family})",
                            key=f"{node.path}.{k}")


def _sectors(node: Node) -> list[tuple[float, float]]:
    """A list of sectors [from, to] (deg, swept clockwise from 'from' to 'to', 0 < to - from <= 360)
    that do not overlap on the circle."""
    out = []
    for item in node.list(1, 16):
        a, b = item.vector(2, "deg")
        if not b > a:
            raise item.fail("a sector [from, to] in deg with from < to (swept clockwise, towards starboard, from "
                            "'from' to 'to'; write [330, 390] for one across 0 deg)",
                            f"an empty sector [{a:g}, {b:g}] deg")
        if b - a > 360.0:
            raise item.fail("a sector of at most 360 deg", f"[{a:g}, {b:g}] deg ({b - a:g} deg wide)")
        out.append((float(a), float(b)))
    starts = sorted((np.mod(a, 360.0), np.mod(a, 360.0) + (b - a)) for a, b in out)
    for (a0, b0), (a1, b1) in zip(starts, starts[1:] + [(starts[0][0] + 360.0, starts[0][1] + 360.0)]):
        if len(starts) > 1 and b0 > a1 + 1e-9:
            raise node.fail("sectors that do not overlap (each angle in at most one)",
                            f"[{a0:g}, {b0:g}] deg overlapping [{a1 % 360.0:g}, {a1 % 360.0 + b1 - a1:g}] deg")
    return out


def allowed_from_forbidden(forbidden: list[tuple[float, float]]) -> tuple[tuple[float, float], ...]:
    """The sectors an azimuth can reach when ``forbidden`` (non-overlapping) are not: the gaps
    between them on the circle, each (from, to) with from in [0, 360) and to > from."""
    fs = sorted((float(np.mod(a, 360.0)), float(np.mod(a, 360.0) + (b - a))) for a, b in forbidden)
    gaps = []
    for (_, b0), (a1, _) in zip(fs, fs[1:] + [(fs[0][0] + 360.0, 0.0)]):
        if a1 - b0 > 1e-9:
            lo = b0 % 360.0
            gaps.append((lo, lo + (a1 - b0)))
    return tuple(sorted(gaps))


def _efficiency_values(node: Node, n: int) -> np.ndarray:
    v = node.vector(n)
    bad = [x for x in v if not 0.0 <= x <= 1.0]
    if bad:
        i = int(np.flatnonzero((v < 0) | (v > 1))[0])
        raise node[i].fail("an efficiency factor in [0, 1] (1: no loss, 0: no thrust)", f"{bad[0]:g}")
    return v


def _angle_grid(node: Node, what: str = "angles") -> np.ndarray:
    a = node.vector(None, "deg")
    expected = (f"{what} in deg in [0, 360), at least 2, strictly increasing (the table is periodic: the "
                "last point joins the first across 360 deg)")
    if a.size < 2:
        raise node.fail(expected, f"{a.size} value(s)")
    out = np.flatnonzero((a < 0) | (a >= 360.0))
    if out.size:
        raise node[int(out[0])].fail(expected, f"{a[out[0]]:g} deg")
    if np.any(np.diff(a) <= 0):
        i = int(np.flatnonzero(np.diff(a) <= 0)[0])
        raise node.fail(expected, f"{a[i]:g} deg followed by {a[i + 1]:g} deg")
    return a


def _angle_table(node: Node) -> AngleTable:
    node.mapping(_ANGLE_TABLE_KEYS, _ANGLE_TABLE_KEYS)
    a = _angle_grid(node["angles_deg"], "azimuth angles")
    return AngleTable(a, _efficiency_values(node["efficiency"], a.size))


def _speed_table(node: Node) -> SpeedTable:
    node.mapping(_SPEED_TABLE_KEYS, _SPEED_TABLE_KEYS)
    sp = node["speeds_m_s"].vector(None, "m/s")
    expected = "speeds in m/s, at least 2, non-negative and strictly increasing"
    if sp.size < 2 or np.any(sp < 0) or np.any(np.diff(sp) <= 0):
        raise node["speeds_m_s"].fail(expected, f"{sp.tolist()} m/s")
    return SpeedTable(sp, _efficiency_values(node["efficiency"], sp.size))


def _parse_thrust_level(node: Node, ttype: str, name: str, position: np.ndarray) -> Thruster:
    n = node
    kw: dict = {}
    kw["max_thrust_N"] = n["max_thrust_N"].number(positive=True, units="N")
    if n.has("max_thrust_reverse_N"):
        kw["max_thrust_reverse_N"] = n["max_thrust_reverse_N"].number(nonnegative=True, units="N")
    if ttype == "tunnel":
        kw["direction_deg"] = 90.0
    elif ttype == "propeller":
        kw["direction_deg"] = n["direction_deg"].number(units="deg") if n.has("direction_deg") else 0.0
    else:
        if n.has("allowed_sectors_deg") and n.has("forbidden_sectors_deg"):
            raise n.fail("at most one of allowed_sectors_deg and forbidden_sectors_deg (one is the complement "
                         "of the other)", "both", key=f"{n.path}.forbidden_sectors_deg")
        if n.has("allowed_sectors_deg"):
            kw["allowed_sectors_deg"] = tuple(_sectors(n["allowed_sectors_deg"]))
        elif n.has("forbidden_sectors_deg"):
            allowed = allowed_from_forbidden(_sectors(n["forbidden_sectors_deg"]))
            if not allowed:
                raise n["forbidden_sectors_deg"].fail("forbidden sectors that leave some angle allowed",
                                                      "sectors covering all 360 deg")
            kw["allowed_sectors_deg"] = allowed
        sectors = kw.get("allowed_sectors_deg", ((0.0, 360.0),))
        if n.has("max_thrust_reverse_N") and any(b - a >= 360.0 for a, b in sectors):
            raise n["max_thrust_reverse_N"].fail(
                "no reverse thrust for a fully rotatable azimuth (it turns instead; give allowed_sectors_deg or "
                "forbidden_sectors_deg for a pod that cannot reach every angle)", f"{kw['max_thrust_reverse_N']:g} N")
        if n.has("azimuth_rate_deg_s"):
            kw["azimuth_rate_deg_s"] = n["azimuth_rate_deg_s"].number(positive=True, units="deg/s")
        if n.has("angle_loss"):
            kw["angle_efficiency"] = _angle_table(n["angle_loss"])
        if n.has("retractable"):
            kw["retractable"] = n["retractable"].boolean()
    if n.has("thrust_time_constant_s") and n.has("thrust_rate_N_s"):
        raise n.fail("at most one of thrust_time_constant_s (first-order lag) and thrust_rate_N_s (rate limit)",
                     "both", key=f"{n.path}.thrust_rate_N_s")
    if n.has("thrust_time_constant_s"):
        kw["thrust_time_constant_s"] = n["thrust_time_constant_s"].number(nonnegative=True, units="s")
    if n.has("thrust_rate_N_s"):
        kw["thrust_rate_N_s"] = n["thrust_rate_N_s"].number(positive=True, units="N/s")
    if n.has("rated_thrust_N") != n.has("rated_power_kW"):
        missing = "rated_power_kW" if n.has("rated_thrust_N") else "rated_thrust_N"
        raise n.fail("rated_thrust_N (N) and rated_power_kW (kW) together (the bollard-pull point of "
                     "P = P_rated (T / T_rated)^1.5)", "only one of them", key=f"{n.path}.{missing}")
    if n.has("rated_thrust_N"):
        kw["rated_thrust_N"] = n["rated_thrust_N"].number(positive=True, units="N")
        kw["rated_power_kW"] = n["rated_power_kW"].number(positive=True, units="kW")
    if n.has("max_power_kW"):
        if not n.has("rated_thrust_N"):
            raise n["max_power_kW"].fail("rated_thrust_N and rated_power_kW with max_power_kW (the thrust cap "
                                         "T_rated (P_max / P_rated)^(2/3) needs them)", "max_power_kW alone")
        kw["max_power_kW"] = n["max_power_kW"].number(positive=True, units="kW")
    if n.has("efficiency"):
        kw["efficiency"] = n["efficiency"].number(minimum=0.0, maximum=1.0, units="(a factor, 1: no loss)")
    if n.has("speed_loss"):
        kw["speed_efficiency"] = _speed_table(n["speed_loss"])
    return Thruster(name=name, type=ttype, position_m=position, **kw)


def _parse_thruster(node: Node, length_m: float | None = None) -> Thruster:
    node.mapping(_COMMON_KEYS + _SHAFT_KEYS + _RUDDER_KEYS + _THRUST_KEYS, _COMMON_KEYS)
    ttype = node["type"].string(_THRUSTER_TYPES)
    name = node["name"].string()
    position = node["position_m"].vector(2, "m")
    if length_m is not None and (abs(position[0]) > BOX_X * length_m or abs(position[1]) > BOX_Y * length_m):
        raise node["position_m"].fail(
            f"a position in the hull's plausible box |x| <= {BOX_X:g} L = {BOX_X * length_m:g} m, "
            f"|y| <= {BOX_Y:g} L = {BOX_Y * length_m:g} m (L = length_m = {length_m:g} m; body frame, m)",
            f"[{position[0]:g}, {position[1]:g}] m")
    device = _device(ttype, node)
    if ttype == "tunnel" and device == "shaft":
        _refuse_foreign(node, _COMMON_KEYS + _SHAFT_KEYS, "a tunnel in the shaft-speed model (Appendix E)")
        node.mapping(_COMMON_KEYS + _SHAFT_KEYS, _COMMON_KEYS + ["k_Tp", "k_Tn"])
    elif ttype == "propeller-rudder":
        _refuse_foreign(node, _COMMON_KEYS + _SHAFT_KEYS + _RUDDER_KEYS, "a propeller-rudder (Appendix E)")
        node.mapping(_COMMON_KEYS + _SHAFT_KEYS + _RUDDER_KEYS, _COMMON_KEYS + ["k_Tp", "k_Tn"] + _RUDDER_KEYS[:6])
    else:
        keys = {"azimuth": _AZIMUTH_KEYS, "tunnel": _TUNNEL_THRUST_KEYS, "propeller": _PROPELLER_KEYS}[ttype]
        required = ["max_thrust_N"] if ttype == "azimuth" else ["max_thrust_N", "max_thrust_reverse_N"]
        what = "a tunnel in thrust" if ttype == "tunnel" else f"an {ttype}" if ttype == "azimuth" else f"a {ttype}"
        _refuse_foreign(node, _COMMON_KEYS + keys, what)
        node.mapping(_COMMON_KEYS + keys, _COMMON_KEYS + required)
        return _parse_thrust_level(node, ttype, name, position)
    rudder = None
    if ttype == "propeller-rudder":
        rudder = {k: node[k].number() for k in _RUDDER_KEYS[:6]}
        rudder["max_rudder_angle_deg"] = (node["max_rudder_angle_deg"].number(positive=True, maximum=90, units="deg")
                                          if node.has("max_rudder_angle_deg") else 35.0)
    return Thruster(
        name=name,
        type=ttype,
        position_m=position,
        k_Tp=node["k_Tp"].number(positive=True, units="N s^2"),
        k_Tn=node["k_Tn"].number(positive=True, units="N s^2"),
        max_shaft_speed_hz=(node["max_shaft_speed_hz"].number(positive=True, units="rev/s")
                            if node.has("max_shaft_speed_hz") else float("inf")),
        rudder=rudder,
    )


_GROUP_KEYS = ["name", "thrusters"]


def parse_redundancy_groups(node: Node, thrusters: tuple[Thruster, ...]) -> tuple[RedundancyGroup, ...]:
    """``redundancy_groups``: named groups of thrusters lost together; every thruster in at most
    one group (one not in any group fails only on its own)."""
    names = [t.name for t in thrusters]
    groups: list[RedundancyGroup] = []
    owner: dict[str, str] = {}
    for g in node.list(1, 16):
        g.mapping(_GROUP_KEYS, _GROUP_KEYS)
        gname = g["name"].string()
        if gname in [x.name for x in groups]:
            raise g["name"].fail("a group name not used by another group", f"'{gname}'")
        members = []
        for m in g["thrusters"].list(1):
            t = m.string()
            if t not in names:
                close = difflib.get_close_matches(t, names, n=1, cutoff=0.6)
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                raise m.fail(f"the name of a thruster of this vessel, one of {names}", f"'{t}'{hint}")
            if t in owner:
                raise m.fail("each thruster in at most one redundancy group",
                             f"'{t}', already in group '{owner[t]}'")
            owner[t] = gname
            members.append(t)
        groups.append(RedundancyGroup(gname, tuple(members)))
    return tuple(groups)


_ENV_KEYS = ["wind", "current", "wave_drift"]
_WIND_KEYS = ["frontal_area_m2", "lateral_area_m2", "length_m", "air_density_kg_m3", "angles_deg", "C_X", "C_Y",
              "C_N"]
_CURRENT_KEYS = ["frontal_area_m2", "lateral_area_m2", "length_m", "water_density_kg_m3", "angles_deg", "C_X",
                 "C_Y", "C_N"]
_LOAD_REQUIRED = ["frontal_area_m2", "lateral_area_m2", "angles_deg", "C_X", "C_Y", "C_N"]
_DRIFT_KEYS = ["directions_deg", "periods_s", "surge_N_per_m2", "sway_N_per_m2", "yaw_N_m_per_m2"]


def _load_table(node: Node, keys: list[str], density_key: str, default_density: float, length_m: float | None,
                cls: type):
    node.mapping(keys, _LOAD_REQUIRED)
    a = _angle_grid(node["angles_deg"], "relative angles the flow comes from")
    coef = {k: node[k].vector(a.size, "(dimensionless)") for k in ("C_X", "C_Y", "C_N")}
    if node.has("length_m"):
        L = node["length_m"].number(positive=True, units="m")
    elif length_m is not None:
        L = length_m
    else:
        raise node.fail("a reference length for the yaw moment N = q A_L L C_N: this key or the vessel's length_m",
                        "neither", key=f"{node.path}.length_m")
    return cls(angles_deg=a, **coef,
               frontal_area_m2=node["frontal_area_m2"].number(positive=True, units="m^2"),
               lateral_area_m2=node["lateral_area_m2"].number(positive=True, units="m^2"),
               length_m=L,
               density_kg_m3=(node[density_key].number(positive=True, units="kg/m^3") if node.has(density_key)
                              else default_density))


def _drift_table(node: Node) -> DriftTable:
    node.mapping(_DRIFT_KEYS, _DRIFT_KEYS)
    d = _angle_grid(node["directions_deg"], "wave directions (coming from, relative to the bow)")
    T = node["periods_s"].vector(None, "s")
    if T.size < 2 or np.any(T <= 0) or np.any(np.diff(T) <= 0):
        raise node["periods_s"].fail("wave periods in s, at least 2, positive and strictly increasing",
                                     f"{T.tolist()} s")
    units = {"surge_N_per_m2": "N/m^2", "sway_N_per_m2": "N/m^2", "yaw_N_m_per_m2": "N m/m^2"}
    vals = [node[k].matrix(d.size, T.size, f"{u} (rows: directions_deg, columns: periods_s)")
            for k, u in units.items()]
    return DriftTable(d, T, np.stack(vals, axis=-1))


def parse_environment(node: Node, length_m: float | None) -> VesselEnvironment:
    """The ``environment`` section: tabulated wind, current and wave-drift loads."""
    node.mapping(_ENV_KEYS)
    return VesselEnvironment(
        wind=(_load_table(node["wind"], _WIND_KEYS, "air_density_kg_m3", AIR_DENSITY_KG_M3, length_m,
                          WindCoefficients) if node.has("wind") else None),
        current=(_load_table(node["current"], _CURRENT_KEYS, "water_density_kg_m3", WATER_DENSITY_KG_M3, length_m,
                             CurrentCoefficients) if node.has("current") else None),
        wave_drift=_drift_table(node["wave_drift"]) if node.has("wave_drift") else None,
    )


_TOP_KEYS = ["schema", "name", "description", "length_m", "M", "D", "G", "yaw_rate_limit_deg_s",
             "thrusters", "redundancy_groups", "truth_model", "loading", "environment"]
#: at most this many loading conditions (each is a vertex of every robust certificate)
MAX_CONDITIONS = 16


def parse_loading(node: Node, M0: np.ndarray, D0: np.ndarray) -> LoadingSet:
    """The ``loading`` section: named ``conditions`` (M, D) or relative ``ranges`` about the
    nominal model (:mod:`dpdesign.modelling.loading` says what is certified for each)."""
    node.mapping(["conditions", "ranges"])
    if node.has("conditions") == node.has("ranges"):
        raise node.fail("exactly one of the keys 'conditions' and 'ranges'",
                        "both" if node.has("conditions") else "neither")
    if node.has("ranges"):
        rn = node["ranges"].mapping(["mass", "yaw_inertia", "damping"])
        vals = {k: rn[k].number(nonnegative=True, maximum=0.9) if rn.has(k) else 0.0
                for k in ("mass", "yaw_inertia", "damping")}
        ranges = LoadingRanges(**vals)
        if not ranges.factors():
            raise rn.fail("at least one positive relative range (mass, yaw_inertia, damping)")
        if np.any(M0 - np.diag(np.diag(M0))):
            raise node["ranges"].fail("a vessel with a diagonal M (with cross terms such as m23 the vertices of the "
                                      "ranges do not enclose the set: give the loading as 'conditions')",
                                      f"M with off-diagonal entries {M0[1, 2]:g} (m23)")
        return LoadingSet.from_ranges(M0, D0, ranges)
    verts: list[LoadingVertex] = []
    for c in node["conditions"].list(1, MAX_CONDITIONS):
        c.mapping(["name", "M", "D"], ["name", "M", "D"])
        name = safe_name(c["name"], "loading condition name")
        M = c["M"].matrix(3, 3, "kg, kg, kg m^2", allow_diag=True)
        check_symmetric_pd(c["M"], M, "the inertia matrix M")
        D = c["D"].matrix(3, 3, "kg/s, kg m/s, kg m^2/s", allow_diag=True)
        check_symmetric_pd(c["D"], 0.5 * (D + D.T), "the symmetric part of the damping D", definite=False)
        if name in [v.name for v in verts]:
            raise c["name"].fail("a name not used by another condition", f"'{name}'")
        verts.append(LoadingVertex(name, M, D))
    return LoadingSet(LoadingKind.CONDITIONS, tuple(verts))


def vessel_from_node(root: Node, loaded: Loaded | None = None) -> Vessel:
    root.mapping(_TOP_KEYS, ["schema", "name", "M", "D", "yaw_rate_limit_deg_s"])
    expect_schema(root, VESSEL_SCHEMA)
    M = root["M"].matrix(3, 3, "kg, kg, kg m^2", allow_diag=True)
    check_symmetric_pd(root["M"], M, "the inertia matrix M")
    D = root["D"].matrix(3, 3, "kg/s, kg m/s, kg m^2/s", allow_diag=True)
    check_symmetric_pd(root["D"], 0.5 * (D + D.T), "the symmetric part of the damping D", definite=False)
    G = root["G"].matrix(3, 3, "N/m, N/m, N m/rad", allow_diag=True) if root.has("G") else np.zeros((3, 3))
    if root.has("G"):
        check_symmetric_pd(root["G"], G, "the mooring stiffness G", definite=False)
    length_m = root["length_m"].number(positive=True, units="m") if root.has("length_m") else None
    thrusters = (tuple(_parse_thruster(n, length_m) for n in root["thrusters"].list())
                 if root.has("thrusters") else ())
    names = [t.name for t in thrusters]
    if len(set(names)) != len(names):
        raise root["thrusters"].fail("unique thruster names", f"names {names}")
    groups = parse_redundancy_groups(root["redundancy_groups"], thrusters) if root.has("redundancy_groups") else ()
    environment = parse_environment(root["environment"], length_m) if root.has("environment") else None
    loading = parse_loading(root["loading"], M, D) if root.has("loading") else None
    truth = None
    if root.has("truth_model"):
        if not isinstance(root["truth_model"].value, dict):
            raise root["truth_model"].fail("a mapping")
        truth = parse_truth_model(root["truth_model"])
    vessel = Vessel(
        name=root["name"].string(),
        M=M, D=D, G=G,
        yaw_rate_limit_deg_s=root["yaw_rate_limit_deg_s"].number(positive=True, units="deg/s"),
        thrusters=thrusters,
        redundancy_groups=groups,
        length_m=length_m,
        description=description_of(root),
        source=loaded.path if loaded else None,
        sha256=loaded.sha256 if loaded else "",
        truth_model=truth,
        loading=loading,
        environment=environment,
    )
    area = environment.current.frontal_area_m2 if environment is not None and environment.current else None
    return replace(vessel, warnings=vessel_warnings(vessel, root.file, area))


def load_vessel(path: str | Path) -> Vessel:
    """Load and validate a vessel spec file."""
    loaded = load_yaml(path, kind="vessel spec")
    return vessel_from_node(Node(loaded.data, str(path)), loaded)


def parse_truth_model(root: Node) -> TruthModel:
    """The ``truth_model`` mapping (keys in the module docstring); SpecError on any mismatch."""
    root.mapping(TRUTH_KEYS, ["rigid_body", "added_mass", "damping"])
    rb = root["rigid_body"].mapping(RIGID_BODY_KEYS, RIGID_BODY_KEYS)
    am = root["added_mass"].mapping(ADDED_MASS_KEYS, ADDED_MASS_KEYS)
    dm = root["damping"].mapping(DAMPING_KEYS, DAMPING_KEYS)
    added = {k: am[k].number(units="kg, kg m or kg m^2") for k in ADDED_MASS_KEYS}
    if added["Y_rdot"] != added["N_vdot"]:
        raise am["N_vdot"].fail(f"N_vdot equal to Y_rdot = {added['Y_rdot']:g} (symmetric M)",
                                f"{added['N_vdot']:g}")
    tm = TruthModel(
        mass_kg=rb["mass_kg"].number(positive=True, units="kg"),
        I_z_kg_m2=rb["I_z_kg_m2"].number(positive=True, units="kg m^2"),
        x_g_m=rb["x_g_m"].number(units="m"),
        added_mass=added,
        damping={k: dm[k].number() for k in DAMPING_KEYS},
        coriolis=root["coriolis"].boolean() if root.has("coriolis") else True,
        source=root["source"].string() if root.has("source") else "",
    )
    check_symmetric_pd(root["added_mass"], tm.M, "the truth-model inertia M = M_RB + M_A")
    # No passivity check of D(0): the identified model's D(0) is not symmetric and its symmetric
    # part is indefinite (eigenvalue -2.25 for Cybership II); the quadratic terms dominate.
    return tm
