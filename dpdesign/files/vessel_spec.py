"""Vessel spec files, ``schema: dpdesign.vessel/1``, parsed and validated into a
:class:`dpdesign.modelling.vessel.Vessel`: the 3-DOF low-speed model of thesis eq.
(2.63)-(2.68) / (5.14)-(5.15), M nu_dot + D nu (+ G eta) = tau, and the thruster layout and
models of Appendix E, eq. (E.5)-(E.11).

Keys and units (SI, angles in radians unless the key name says deg):

=========================  ==========================================================
``schema``                 ``dpdesign.vessel/1``
``name``                   free text
``description``            free text (optional)
``length_m``               length over all, m (optional)
``M``                      3x3 inertia matrix incl. added mass, [kg, kg, kg m^2];
                           symmetric positive definite (Table E.1)
``D``                      3x3 linear damping, [kg/s, kg m/s, kg m^2/s]; D + D^T >= 0
``G``                      3x3 mooring stiffness (optional, default 0), [N/m, N/rad]
``yaw_rate_limit_deg_s``   physical yaw-rate limit used by ``rmax check``, deg/s
``thrusters``              list of thruster mappings (optional), see below
``truth_model``            optional nonlinear identified model (used by the simulator)
=========================  ==========================================================

Thruster mapping keys: ``name``; ``type`` (``propeller-rudder`` or ``tunnel``);
``position_m`` [x, y] in the body frame, m; ``k_Tp``, ``k_Tn`` thrust
coefficients N s^2 (T = k_Tp w^2 for w >= 0, k_Tn |w| w for w < 0, w in rev/s,
eq. (E.5)); ``max_shaft_speed_hz`` (rev/s); for ``propeller-rudder`` also
``k_Lw`` s, ``k_Ld1`` 1/rad, ``k_Ld2`` 1/rad^2, ``k_Dw`` s, ``k_Dd1`` 1/rad,
``k_Dd2`` 1/rad^2 (eq. (E.6)-(E.7)) and ``max_rudder_angle_deg``.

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

from pathlib import Path

import numpy as np

from dpdesign.core.validate import (Loaded, Node, check_symmetric_pd, description_of, expect_schema, load_yaml,
                                    safe_name)
from dpdesign.modelling.loading import LoadingKind, LoadingRanges, LoadingSet, LoadingVertex
from dpdesign.modelling.vessel import (
    ADDED_MASS_KEYS,
    DAMPING_KEYS,
    RIGID_BODY_KEYS,
    TRUTH_KEYS,
    Thruster,
    TruthModel,
    Vessel,
)

VESSEL_SCHEMA = "dpdesign.vessel/1"

_THRUSTER_TYPES = ("propeller-rudder", "tunnel")
_COMMON_KEYS = ["name", "type", "position_m", "k_Tp", "k_Tn", "max_shaft_speed_hz"]
_RUDDER_KEYS = ["k_Lw", "k_Ld1", "k_Ld2", "k_Dw", "k_Dd1", "k_Dd2", "max_rudder_angle_deg"]


def _parse_thruster(node: Node) -> Thruster:
    node.mapping(_COMMON_KEYS + _RUDDER_KEYS, ["name", "type", "position_m", "k_Tp", "k_Tn"])
    ttype = node["type"].string(_THRUSTER_TYPES)
    if ttype == "tunnel":
        extra = [k for k in _RUDDER_KEYS if k in node.value]
        if extra:
            raise node.fail("no rudder keys for a tunnel thruster", f"key '{extra[0]}'", key=f"{node.path}.{extra[0]}")
    rudder = None
    if ttype == "propeller-rudder":
        node.mapping(_COMMON_KEYS + _RUDDER_KEYS, ["name", "type", "position_m", "k_Tp", "k_Tn"] + _RUDDER_KEYS[:6])
        rudder = {k: node[k].number() for k in _RUDDER_KEYS[:6]}
        rudder["max_rudder_angle_deg"] = (node["max_rudder_angle_deg"].number(positive=True, maximum=90, units="deg")
                                          if node.has("max_rudder_angle_deg") else 35.0)
    return Thruster(
        name=node["name"].string(),
        type=ttype,
        position_m=node["position_m"].vector(2, "m"),
        k_Tp=node["k_Tp"].number(positive=True, units="N s^2"),
        k_Tn=node["k_Tn"].number(positive=True, units="N s^2"),
        max_shaft_speed_hz=(node["max_shaft_speed_hz"].number(positive=True, units="rev/s")
                            if node.has("max_shaft_speed_hz") else float("inf")),
        rudder=rudder,
    )


_TOP_KEYS = ["schema", "name", "description", "length_m", "M", "D", "G", "yaw_rate_limit_deg_s",
             "thrusters", "truth_model", "loading"]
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
    verts = []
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
    thrusters = tuple(_parse_thruster(n) for n in root["thrusters"].list()) if root.has("thrusters") else ()
    names = [t.name for t in thrusters]
    if len(set(names)) != len(names):
        raise root["thrusters"].fail("unique thruster names", f"names {names}")
    loading = parse_loading(root["loading"], M, D) if root.has("loading") else None
    truth = None
    if root.has("truth_model"):
        if not isinstance(root["truth_model"].value, dict):
            raise root["truth_model"].fail("a mapping")
        truth = parse_truth_model(root["truth_model"])
    return Vessel(
        name=root["name"].string(),
        M=M, D=D, G=G,
        yaw_rate_limit_deg_s=root["yaw_rate_limit_deg_s"].number(positive=True, units="deg/s"),
        thrusters=thrusters,
        length_m=root["length_m"].number(positive=True, units="m") if root.has("length_m") else None,
        description=description_of(root),
        source=loaded.path if loaded else None,
        sha256=loaded.sha256 if loaded else "",
        truth_model=truth,
        loading=loading,
    )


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
