"""Spec loading for LMI synthesis: ``method: lmi`` controller specs (DP plant of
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

import platform
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dpdesign import __version__
from dpdesign.control.analysis import Analysis
from dpdesign.control.closedloop import DOF, INPUT_ALIASES, OUTPUT_ALIASES, AccelerationFilter, closed_loop
from dpdesign.control.pole_placement import CONTROLLER_SCHEMA, Design, _parse_filter, parse_analysis
from dpdesign.core.errors import NotCertifiedError, SpecError
from dpdesign.files.gainfile import GAINS_SCHEMA, _mat, _pkg, gain_document, plain
from dpdesign.certify.norms import channel_norms
from dpdesign.certify.rmax import DEFAULT_RTOL, RmaxSolver
from dpdesign.core.validate import Node, design_name, expect_schema, load_yaml, referenced_file
from dpdesign.modelling.vessel import load_vessel
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import DpPlant, LtiPlant, dp_plant
from dpdesign.control.lmi.regions import disk, half_plane, horizontal_strip, min_damping, sector, vertical_strip
from dpdesign.control.lmi.synthesis import LmiResult, LmiSynthesizer

LTI_KIND = "lti-plant"
REGION_TYPES = ("half-plane", "disk", "sector", "vertical-strip", "horizontal-strip")
_DESIGN_KEYS = ["objective", "hinf_bound", "h2_bound", "region", "rmax_rad_s", "rmax_deg_s"]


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
        node.mapping(["type", "min_damping", "half_angle_deg"])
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


def parse_design(node: Node, has_rotation: bool) -> DesignGoals:
    """The ``design:`` section as :class:`DesignGoals`."""
    node.mapping(_DESIGN_KEYS, ["objective"])
    objective = node["objective"].string(["hinf", "h2"])
    hb = node["hinf_bound"].number(positive=True) if node.has("hinf_bound") else None
    hb2 = node["h2_bound"].number(positive=True) if node.has("h2_bound") else None
    region = tuple(_region_piece(n) for n in node["region"].list(1)) if node.has("region") else ()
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
    return DesignGoals(objective, hb, hb2, region, rmax)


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


@dataclass
class LmiSynthResult:
    """What :func:`synthesize_lmi` returns: the design, its gain document and a summary."""

    name: str
    spec: Path
    kind: str                 # "dp" or "lti-plant"
    result: LmiResult
    document: dict
    design: Design | None = None
    analysis: Analysis | None = None
    dp: DpPlant | None = None

    def progress_line(self) -> str:
        r = self.result
        parts = [f"LMI {r.goals.objective} bound {r.objective_value:.6g}" if r.objective_value is not None
                 else "LMI design", f"status {r.status}"]
        rm = self.analysis.rmax if self.analysis is not None else (
            r.certificate.rmax if r.certificate is not None else None)
        if rm is not None:
            parts.append(f"r_max = {rm.rmax_deg_s:.1f} deg/s certified")
        return ", ".join(parts)

    def summary(self) -> dict:
        r = self.result
        out = {
            "name": self.name, "spec": str(self.spec), "method": "lmi", "kind": self.kind,
            "status": r.status, "objective": r.goals.objective, "bound": r.objective_value,
            "bounds": {"hinf": r.hinf_bound, "h2": r.h2_bound},
            "K": [[float(x) for x in row] for row in r.K],
            "states": list(r.plant.state_names) or None,
            "poles": [[float(p.real), float(p.imag)] for p in r.poles],
            "note": r.note,
        }
        if r.certificate is not None:
            out["achieved"] = {"hinf": r.certificate.hinf_achieved, "h2": r.certificate.h2_achieved}
            if r.certificate.rmax is not None:
                out["rmax_rad_s"] = r.certificate.rmax.rmax_rad_s
                out["rmax_deg_s"] = r.certificate.rmax.rmax_deg_s
        if self.analysis is not None:
            out["rmax_rad_s"] = self.analysis.rmax.rmax_rad_s
            out["rmax_deg_s"] = self.analysis.rmax.rmax_deg_s
        if self.dp is not None:
            out["gains"] = {k: v.tolist() for k, v in self.dp.split_gain(r.K).items()}
        return plain(out)


def lmi_section(r: LmiResult) -> dict:
    """The ``lmi`` block of the gain document: goals, certified bounds, margins, solver."""
    g = r.goals
    cert = r.certificate
    return plain({
        "objective": g.objective, "objective_value": r.objective_value, "status": r.status,
        "requested": {"hinf_bound": g.hinf_bound, "h2_bound": g.h2_bound, "rmax_rad_s": g.rmax_rad_s,
                      "rmax_deg_s": None if g.rmax_rad_s is None else float(np.rad2deg(g.rmax_rad_s)),
                      "region": [{"type": p.kind, "label": p.label, "alpha": _mat(p.alpha), "beta": _mat(p.beta)}
                                 for p in g.region]},
        "bounds": {"hinf": r.hinf_bound, "h2": r.h2_bound},
        "rmax_design_rad_s": r.rmax_design_rad_s,
        "certificate": {
            "lmi_float64_checks": r.lmi_margins(),
            "lmi_check_coordinates": "scaled (exact power-of-two congruence of the original LMIs)",
            "independent": None if cert is None else cert.as_dict(),
        },
        "solver": {"name": r.solver, "status": r.solver_status, "version": r.solver_version,
                   "attempts": [a.as_dict() for a in r.attempts]},
        "scaling": r.scaling.as_dict(),
        "note": r.note,
    })


def _provenance(spec: Path, sha: str, r: LmiResult) -> dict:
    return {"spec": str(spec), "spec_sha256": sha, "dpdesign_version": __version__,
            "solver": r.solver, "solver_version": r.solver_version, "python": platform.python_version(),
            "numpy": _pkg("numpy"), "scipy": _pkg("scipy"), "cvxpy": _pkg("cvxpy"), "clarabel": _pkg("clarabel")}


def _synth(plant: LtiPlant, goals: DesignGoals, rtol: float, path: Path) -> LmiResult:
    try:
        syn = LmiSynthesizer(plant, goals, rmax_rtol=rtol)
    except ValueError as exc:
        raise SpecError(str(path), "design", "a well-posed design", str(exc)) from None
    return syn.solve()


def load_lti_plant(root: Node) -> LtiPlant:
    root.mapping(["kind", "name", "description", "A", "B_w", "B_u", "C_z", "D_zu", "D_zw", "C_2", "D_2u", "S_T",
                  "design"], ["kind", "name", "A", "B_w", "B_u", "C_z", "D_zu", "design"])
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
        raise root.fail("both or neither of the keys 'C_2' and 'D_2u'", "only " + ("C_2" if root.has("C_2") else "D_2u"))
    C_2 = root["C_2"].matrix(cols=n) if root.has("C_2") else None
    D_2u = root["D_2u"].matrix(C_2.shape[0], m) if C_2 is not None else None
    S = root["S_T"].matrix(n, n) if root.has("S_T") else None
    return LtiPlant(A, B_w, B_u, C_z, D_zu, D_zw, C_2, D_2u, S,
                    state_names=tuple(f"x{i + 1}" for i in range(n)),
                    input_names=tuple(f"u{i + 1}" for i in range(m)),
                    disturbance_names=tuple(f"w{i + 1}" for i in range(p)))


def _synth_lti(path: Path, loaded, root: Node) -> LmiSynthResult:
    plant = load_lti_plant(root)
    design = root["design"]
    goals = parse_design(design, plant.S_T is not None)
    if goals.uses_h2 and plant.C_2 is None and np.any(plant.D_zw != 0):
        raise design.fail("a separate H2 output (C_2, D_2u): the H2 norm with the feed-through D_zw != 0 is "
                          "infinite", "an H2 objective or bound with D_zw != 0 and no C_2")
    name = root["name"].string()
    r = _synth(plant, goals, DEFAULT_RTOL, path)
    cl = plant.closed_loop(r.K)
    doc = {
        "schema": GAINS_SCHEMA, "kind": LTI_KIND, "name": name,
        "description": root["description"].string() if root.has("description") else "",
        "control_law": "u = -K x",
        "K": _mat(r.K),
        "plant": {k: (None if v is None else _mat(v)) for k, v in
                  (("A", plant.A), ("B_w", plant.B_w), ("B_u", plant.B_u), ("C_z", plant.C_z), ("D_zu", plant.D_zu),
                   ("D_zw", plant.D_zw), ("C_2", plant.C_2), ("D_2u", plant.D_2u), ("S_T", plant.S_T))},
        "closed_loop": {"A": _mat(cl["A"]), "B": _mat(cl["B"]), "C": _mat(cl["C"]), "D": _mat(cl["D"]),
                        "C_2": _mat(cl["C2"]),
                        "poles": [[float(p.real), float(p.imag)] for p in r.poles]},
        "lmi": lmi_section(r),
        "provenance": _provenance(path, loaded.sha256, r),
    }
    return LmiSynthResult(name, path, LTI_KIND, r, plain(doc))


def _synth_dp(path: Path, loaded, root: Node) -> LmiSynthResult:
    root.mapping(["schema", "name", "description", "vessel", "method", "acceleration_feedback", "disturbances",
                  "performance", "design", "analysis"], ["schema", "name", "vessel", "method", "performance", "design"])
    expect_schema(root, CONTROLLER_SCHEMA)
    root["method"].string(["lmi"])
    name = design_name(root)
    vessel = load_vessel(referenced_file(root, "vessel", path, "vessel spec"))
    filt = AccelerationFilter.none()
    if root.has("acceleration_feedback"):
        af = root["acceleration_feedback"].mapping(["measured", "filter"], ["measured", "filter"])
        measured = [DOF.index(n.string(DOF)) for n in af["measured"].list(1, 3)]
        if len(set(measured)) != len(measured):
            raise af["measured"].fail("distinct degrees of freedom")
        f0 = _parse_filter(af["filter"], len(measured))
        Pi = np.zeros((len(measured), 3))
        for k, i in enumerate(measured):
            Pi[k, i] = 1.0
        filt = AccelerationFilter(f0.A_f, f0.B_f, Pi, f0.kind, f0.T_f_s)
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
    if goals.uses_h2 and hinf_w is None and h2_w is None:  # pragma: no cover - guarded above
        raise perf.fail("an 'h2' output mapping")
    dp = dp_plant(vessel.M, vessel.D, filt, vessel.G, dist, hinf_w or h2_w, h2_w if hinf_w else None)
    rtol, channels = parse_analysis(root)
    r = _synth(dp.plant, goals, rtol, path)
    gains = dp.split_gain(r.K)
    cl = closed_loop(vessel.M, vessel.D, gains["Ki"], gains["Kp"], gains["Kd"], gains["Ka"], filt, vessel.G)
    rm = r.certificate.rmax if (r.certificate is not None and r.certificate.rmax is not None) else \
        RmaxSolver(rtol=rtol).solve(cl.A, cl.S_T)
    norms, norm_notes = {}, []
    for inp, out in channels:
        ch = cl.channel(inp, out)
        try:
            cn = channel_norms(ch.label, ch.A, ch.B, ch.C, ch.D)
        except NotCertifiedError as exc:  # the KYP cross-check failed; the Hamiltonian value stands
            cn = channel_norms(ch.label, ch.A, ch.B, ch.C, ch.D, lmi=False)
            norm_notes.append(f"{ch.label}: bounded-real LMI cross-check not certified ({exc.message}); "
                              "H-inf from the Hamiltonian iteration only")
        norms[f"{inp}->{out}"] = (inp, out, cn)
    analysis = Analysis(cl.poles, rm, norms)
    design = Design(name=name, method="lmi", vessel=vessel, Ki=gains["Ki"], Kp=gains["Kp"], Kd=gains["Kd"],
                    Ka=gains["Ka"], filter=filt, tuning=None, closed_loop=cl, channels=channels, rmax_rtol=rtol,
                    description=root["description"].string() if root.has("description") else "",
                    spec_path=path, spec_sha256=loaded.sha256, M_a=None,
                    extra={"lmi": r})
    doc = gain_document(design, analysis)
    doc["lmi"] = lmi_section(r)
    doc["lmi"]["performance"] = plain(dp.weights)
    doc["lmi"]["norm_table_notes"] = norm_notes
    return LmiSynthResult(name, path, "dp", r, plain(doc), design, analysis, dp)


def synthesize_lmi(spec_path: str | Path) -> LmiSynthResult:
    """Load a ``method: lmi`` controller spec or a ``kind: lti-plant`` spec, synthesise and
    certify it.  Raises SpecError (exit 2), NumericalError (exit 3) or InfeasibleError (exit 4)."""
    path = Path(spec_path)
    loaded = load_yaml(path, kind="LMI design spec")
    root = Node(loaded.data, str(path))
    if "kind" in loaded.data:
        root["kind"].string([LTI_KIND])  # validates the value
        return _synth_lti(path, loaded, root)
    if "method" not in loaded.data:
        raise root.fail("either 'kind: lti-plant' or a controller spec with 'method: lmi'", "neither key",
                        key="method")
    return _synth_dp(path, loaded, root)
