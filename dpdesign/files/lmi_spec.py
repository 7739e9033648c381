"""Spec files for LMI synthesis, parsed and validated into the typed specs of
:mod:`dpdesign.control.lmi.design`: ``method: lmi`` controller specs (DP plant of
(5.20)-(5.23), (5.44)) and ``kind: lti-plant`` specs (any plant (5.29)).

``design:`` section (both kinds; rates in rad/s unless the key says deg):

=====================================  =========================================================
``objective``                          ``hinf`` (bounded-real LMI (5.31)) or ``h2`` ((5.33)),
                                       minimised
``hinf_bound``, ``h2_bound``           optional upper bounds (on the objective or as constraints)
``region``                             optional list of LMI-region pieces (5.34)-(5.37):
  ``{type: half-plane, decay_rate_rad_s: a}``           Re s < -a
  ``{type: disk, radius_rad_s: q, center_rad_s: c}``    |s + c| < q (c defaults to 0)
  ``{type: sector, min_damping: zeta}``                 damping >= zeta (or ``half_angle_deg``)
  ``{type: vertical-strip, min_decay_rate_rad_s: h1, max_decay_rate_rad_s: h2}``
  ``{type: horizontal-strip, max_frequency_rad_s: w}``  |Im s| < w
``rmax_rad_s`` or ``rmax_deg_s``       prescribed yaw-rate bound of Theorem 5.3, (5.41)
``max_gain``                           optional bound ||K||_2 <= max_gain (original units) for a
                                       design whose infimum is approached by high gain
                                       (:mod:`dpdesign.control.lmi.gainbound`)
``robust``                             ``method: lmi`` with a vessel that has a ``loading``
                                       section only: ``true`` designs ONE gain for the nominal
                                       model and every vertex of the loading set with a common
                                       X (:mod:`dpdesign.control.lmi.robust_synthesis`). With
                                       ``objective: hinf`` the certified level bounds the H-inf
                                       norm at every plant of the hull (quadratic H-inf
                                       performance); with ``objective: h2`` one (X, Z) at every
                                       vertex gives a guaranteed H2 cost: ||T_zw||_2 <= the
                                       bound for every plant of the hull (recorded in the gain
                                       file's ``lmi.robust_synthesis.h2_bound`` with the
                                       per-vertex norms). ``hinf_bound`` / ``h2_bound`` beside
                                       either objective hold over the hull too (mixed design);
                                       region and r_max hold at every vertex. No second stage
                                       (unique gain) for h2 or mixed designs.
                                       ``parameter_dependent`` (opt-in) designs the one gain with
                                       one X_i per vertex in a dilated bounded-real lemma and a
                                       common slack (:mod:`dpdesign.control.lmi.pdl_synthesis`):
                                       ``objective: hinf`` only (no ``h2_bound``, ``max_gain``)
=====================================  =========================================================

``method: lmi`` controller spec (``schema: dpdesign.controller/1``): ``name``, ``description``,
``vessel``, ``acceleration_feedback`` (``measured``, ``filter`` as for pole placement; Ka is a
decision variable, so no ``gain_fraction``/``Ka``), ``disturbances`` (mapping w_surge/w_sway/w_yaw
to the size of a unit disturbance, N or N m; default 1 each), ``performance.hinf`` and optional
``performance.h2`` (mapping output names xi_x.., x, y, psi, u, v, r, a_f1.., tau_surge.. to
weights in 1/unit), ``design``, optional ``analysis`` (``rmax_rtol``, ``channels``).

``kind: lti-plant`` spec: ``name``, ``description``, matrices ``A``, ``B_w``, ``B_u``, ``C_z``,
``D_zu``, optional ``D_zw``, ``C_2`` with ``D_2u`` (separate H2 output), ``S_T`` (rotation
structure, needed for ``rmax``), and ``design``.
"""

from __future__ import annotations

import numpy as np

from dpdesign.control.closedloop import INPUT_ALIASES, OUTPUT_ALIASES, AccelerationFilter
from dpdesign.control.lmi.design import (
    LTI_KIND,
    LYAPUNOV_COMMON,
    LYAPUNOV_PARAMETER_DEPENDENT,
    METHOD,
    DpLmiSpec,
    LtiPlantSpec,
)
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.pdl_synthesis import check_scope
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.regions import (
    disk,
    half_plane,
    horizontal_strip,
    min_damping,
    region_intersection,
    sector,
    vertical_strip,
)
from dpdesign.control.lmi.robust_synthesis import ROBUST_OBJECTIVES
from dpdesign.core.diagnostics import SpecWarning
from dpdesign.core.errors import InfeasibleError, SpecError
from dpdesign.core.limits import MAX_STATES
from dpdesign.core.validate import Loaded, Node, description_of, design_name, expect_schema, referenced_file
from dpdesign.files.controller_spec import CONTROLLER_SCHEMA, filter_warnings, parse_analysis, parse_measured_filter
from dpdesign.files.reader import SpecReader

REGION_TYPES = ("half-plane", "disk", "sector", "vertical-strip", "horizontal-strip")
_DESIGN_KEYS = ["objective", "hinf_bound", "h2_bound", "region", "rmax_rad_s", "rmax_deg_s", "max_gain", "robust",
                "suboptimality", "time_limit_s"]


def _region_piece(node: Node):
    node.mapping(["type", "decay_rate_rad_s", "radius_rad_s", "center_rad_s", "min_damping", "half_angle_deg",
                  "min_decay_rate_rad_s", "max_decay_rate_rad_s", "max_frequency_rad_s"], ["type"])
    kind = node["type"].string(REGION_TYPES)
    if kind == "half-plane":
        node.mapping(["type", "decay_rate_rad_s"], ["type", "decay_rate_rad_s"])
        return half_plane(node["decay_rate_rad_s"].number(nonnegative=True, units="rad/s"))
    if kind == "disk":
        node.mapping(["type", "radius_rad_s", "center_rad_s"], ["type", "radius_rad_s"])
        q = node["radius_rad_s"].number(positive=True, units="rad/s")
        c = node["center_rad_s"].number(units="rad/s") if node.has("center_rad_s") else 0.0
        if c + q <= 0:
            raise node.fail("a disk that reaches into the left half-plane (center_rad_s + radius_rad_s > 0)",
                            f"center {c:g}, radius {q:g}")
        return disk(q, c)
    if kind == "sector":
        node.mapping(["type", "min_damping", "half_angle_deg"], ["type"])
        if node.has("min_damping") == node.has("half_angle_deg"):
            raise node.fail("exactly one of the keys 'min_damping' and 'half_angle_deg'",
                            "both" if node.has("min_damping") else "neither")
        if node.has("min_damping"):
            z = node["min_damping"].number(units="-")
            if not 0 < z < 1:
                raise node["min_damping"].fail("a damping ratio strictly between 0 and 1", f"{z}")
            return min_damping(z)
        th = node["half_angle_deg"].number(units="deg")
        if not 0 < th < 90:
            raise node["half_angle_deg"].fail("an angle strictly between 0 and 90 deg", f"{th}")
        return sector(np.deg2rad(th))
    if kind == "vertical-strip":
        node.mapping(["type", "min_decay_rate_rad_s", "max_decay_rate_rad_s"],
                     ["type", "min_decay_rate_rad_s", "max_decay_rate_rad_s"])
        h1 = node["min_decay_rate_rad_s"].number(units="rad/s")
        h2 = node["max_decay_rate_rad_s"].number(units="rad/s")
        if not h2 > h1:
            raise node["max_decay_rate_rad_s"].fail(f"a number > min_decay_rate_rad_s = {h1:g}", f"{h2}")
        return vertical_strip(h1, h2)
    node.mapping(["type", "max_frequency_rad_s"], ["type", "max_frequency_rad_s"])
    return horizontal_strip(node["max_frequency_rad_s"].number(positive=True, units="rad/s"))


def refuse_empty_region(design: Node, region) -> None:
    """An empty pole region (pieces with no common point in Re s < 0, decided by the geometry of
    :func:`dpdesign.control.lmi.regions.region_intersection`) is refused before any solve: exit 4,
    naming the pieces."""
    geo = region_intersection(region)
    if geo.empty:
        err = InfeasibleError(f"{design.file}: at '{design.path}.region': infeasible before any solve: "
                              f"{geo.message(region)}, so no controller can place the poles there. "
                              "Relax: make the pieces overlap (a smaller decay rate, a larger or further-left "
                              "disk), or drop one of them")
        err.file, err.key = design.file, f"{design.path}.region"
        err.diagnosis = {"message": err.message, "conflicts": [["region"]], "verdicts": {}, "advice": []}
        raise err


def parse_design(node: Node, has_rotation: bool) -> DesignGoals:
    """The ``design:`` section as :class:`DesignGoals`."""
    node.mapping(_DESIGN_KEYS, ["objective"])
    objective = node["objective"].string(["hinf", "h2"])
    hb = node["hinf_bound"].number(positive=True) if node.has("hinf_bound") else None
    hb2 = node["h2_bound"].number(positive=True) if node.has("h2_bound") else None
    region = tuple(_region_piece(n) for n in node["region"].list(1)) if node.has("region") else ()
    refuse_empty_region(node, region)
    if node.has("rmax_rad_s") and node.has("rmax_deg_s"):
        raise node.fail("at most one of the keys 'rmax_rad_s' and 'rmax_deg_s'", "both")
    rmax = None
    if node.has("rmax_rad_s"):
        rmax = node["rmax_rad_s"].number(positive=True, units="rad/s")
    elif node.has("rmax_deg_s"):
        rmax = float(np.deg2rad(node["rmax_deg_s"].number(positive=True, units="deg/s")))
    if rmax is not None and not has_rotation:
        key = "rmax_rad_s" if node.has("rmax_rad_s") else "rmax_deg_s"
        raise node[key].fail("a plant with a rotation structure 'S_T' for a prescribed r_max (5.41)",
                             "no S_T in the plant")
    max_gain = node["max_gain"].number(positive=True, units="||K||_2, original units") if node.has("max_gain") else None
    subopt = node["suboptimality"].number(minimum=1e-9, maximum=0.5) if node.has("suboptimality") else None
    tlim = node["time_limit_s"].number(positive=True, units="s") if node.has("time_limit_s") else None
    return DesignGoals(objective, hb, hb2, region, rmax, max_gain, subopt, tlim)


def _weights(node: Node, names: list[str], what: str) -> dict[str, float]:
    if not isinstance(node.value, dict) or not node.value:
        raise node.fail(f"a non-empty mapping of {what} names to weights")
    node.mapping(names)
    out = {}
    for key, child in node.items():
        w = child.number(units="1/unit")
        if w < 0:
            raise child.fail("a non-negative weight", f"{w}")
        out[key] = w
    return out


def load_lti_plant(root: Node) -> LtiPlant:
    root.mapping(["kind", "name", "description", "A", "B_w", "B_u", "C_z", "D_zu", "D_zw", "C_2", "D_2u", "S_T",
                  "design"], ["kind", "name", "A", "B_w", "B_u", "C_z", "D_zu", "design"])
    rows = root["A"].value
    if isinstance(rows, list) and len(rows) > MAX_STATES:   # refused before the matrices are built
        raise root["A"].fail(f"a plant of at most {MAX_STATES} states (docs/reliability.md)", f"{len(rows)} rows")
    A = root["A"].matrix()
    n = A.shape[0]
    if A.shape[1] != n:
        raise root["A"].fail("a square matrix", f"shape {A.shape[0]} x {A.shape[1]}")
    B_w = root["B_w"].matrix(n)
    B_u = root["B_u"].matrix(n)
    C_z = root["C_z"].matrix(cols=n)
    nz, m, p = C_z.shape[0], B_u.shape[1], B_w.shape[1]
    D_zu = root["D_zu"].matrix(nz, m)
    D_zw = root["D_zw"].matrix(nz, p) if root.has("D_zw") else np.zeros((nz, p))
    if root.has("C_2") != root.has("D_2u"):
        raise root.fail("both or neither of the keys 'C_2' and 'D_2u'",
                        "only " + ("C_2" if root.has("C_2") else "D_2u"))
    C_2 = root["C_2"].matrix(cols=n) if root.has("C_2") else None
    D_2u = root["D_2u"].matrix(C_2.shape[0], m) if C_2 is not None else None
    S = root["S_T"].matrix(n, n) if root.has("S_T") else None
    return LtiPlant(A, B_w, B_u, C_z, D_zu, D_zw, C_2, D_2u, S,
                    state_names=tuple(f"x{i + 1}" for i in range(n)),
                    input_names=tuple(f"u{i + 1}" for i in range(m)),
                    disturbance_names=tuple(f"w{i + 1}" for i in range(p)))


def parse_lti_plant_spec(loaded: Loaded) -> LtiPlantSpec:
    """A ``kind: lti-plant`` spec (keys in the module docstring)."""
    root = Node(loaded.data, str(loaded.path))
    root["kind"].string([LTI_KIND])  # validates the value
    plant = load_lti_plant(root)
    design = root["design"]
    goals = parse_design(design, plant.S_T is not None)
    if design.has("robust") and design["robust"].boolean():
        raise design["robust"].fail("robust: false for a kind: lti-plant spec (a robust design is over a vessel's "
                                    "loading set: method: lmi with a vessel spec that has a loading section)")
    if goals.uses_h2 and plant.C_2 is None and np.any(plant.D_zw != 0):
        raise design.fail("a separate H2 output (C_2, D_2u): the H2 norm with the feed-through D_zw != 0 is "
                          "infinite", "an H2 objective or bound with D_zw != 0 and no C_2")
    return LtiPlantSpec(name=design_name(root),
                        description=description_of(root),
                        plant=plant, goals=goals, path=loaded.path, sha256=loaded.sha256)


def parse_dp_lmi_spec(loaded: Loaded, reader: SpecReader) -> DpLmiSpec:
    """A ``method: lmi`` controller spec (keys in the module docstring)."""
    path = loaded.path
    root = Node(loaded.data, str(path))
    root.mapping(["schema", "name", "description", "vessel", "method", "acceleration_feedback", "disturbances",
                  "performance", "design", "analysis"], ["schema", "name", "vessel", "method", "performance", "design"])
    expect_schema(root, CONTROLLER_SCHEMA)
    root["method"].string([METHOD])
    name = design_name(root)
    vessel = reader.vessel(referenced_file(root, "vessel", path, "vessel spec"))
    filt = AccelerationFilter.none()
    warns: tuple[SpecWarning, ...] = ()
    if root.has("acceleration_feedback"):
        af = root["acceleration_feedback"].mapping(["measured", "filter"], ["measured", "filter"])
        _, filt = parse_measured_filter(af)
        warns = filter_warnings(af, vessel.M, vessel.D, filt)
    af_names = [f"a_f{i + 1}" for i in range(filt.n_a)]
    out_names = sorted(OUTPUT_ALIASES) + af_names
    dist = (_weights(root["disturbances"], sorted(INPUT_ALIASES), "disturbance")
            if root.has("disturbances") else {"w_surge": 1.0, "w_sway": 1.0, "w_yaw": 1.0})
    perf = root["performance"].mapping(["hinf", "h2"], [])
    if not perf.has("hinf") and not perf.has("h2"):
        raise perf.fail("at least one of the keys 'hinf' and 'h2' (performance output weights)")
    hinf_w = _weights(perf["hinf"], out_names, "output") if perf.has("hinf") else None
    h2_w = _weights(perf["h2"], out_names, "output") if perf.has("h2") else None
    goals = parse_design(root["design"], True)
    if goals.uses_hinf and hinf_w is None:
        raise perf.fail("a 'hinf' output mapping for an H-inf objective or bound", "none", key="performance.hinf")
    robust, lyapunov = False, LYAPUNOV_COMMON
    if root["design"].has("robust"):
        node = root["design"]["robust"]
        if isinstance(node.value, str):
            lyapunov = node.string([LYAPUNOV_PARAMETER_DEPENDENT])
            robust = True
        else:
            robust = node.boolean()
    if robust and vessel.loading is None:
        raise root["design"]["robust"].fail("a vessel spec with a loading section (conditions or ranges) for "
                                            "robust: true", f"{vessel.source} without loading")
    if robust and goals.objective not in ROBUST_OBJECTIVES:
        raise root["design"]["objective"].fail("objective: hinf or h2 for a robust design over the loading set",
                                               f"objective: {goals.objective}")
    if lyapunov == LYAPUNOV_PARAMETER_DEPENDENT:
        try:
            check_scope(goals)
        except SpecError as exc:
            raise root["design"][str(exc.key).split(".")[-1]].fail(exc.expected, exc.found) from None
    return DpLmiSpec(name=name, description=description_of(root),
                     vessel=vessel, filter=filt, disturbances=dist, hinf_weights=hinf_w, h2_weights=h2_w,
                     goals=goals, analysis=parse_analysis(root), path=path, sha256=loaded.sha256, warnings=warns,
                     robust=robust, robust_lyapunov=lyapunov)
