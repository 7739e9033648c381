"""Gain files, ``schema: dpdesign.gains/1`` (documented in docs/gain-file-format.md): the
documents written for the designs, and the reader.

A gain file is self-contained: it holds the design model (M, D, G), the gains
Ki, Kp, Kd, Ka of the control law

    tau = -Ki R^T(psi) xi - Kp R^T(psi) eta_e - Kd nu_e - Ka a_f      (5.17), (5.44)

the acceleration filter (A_f, B_f, Pi), the closed-loop poles, the certified
r_max with its bracket and certificate P, the norms, and provenance.  It is
written atomically; loading validates every field that is used again.

A backstepping design (thesis 5.5, :mod:`dpdesign.control.backstepping`) adds a
``backstepping`` mapping (Delta1, Delta2, C12, C2, Lambda, D_L of (5.89)-(5.91)), required
with ``method: backstepping`` and refused with any other method; its ``gains`` are the
r = 0 gains Ki(0), Kp(0), Kd (Ka empty), so every other reader works on the r = 0
linearisation.  :attr:`GainFile.backstepping` is None for other designs.  An LMI design
(5.3.2) adds an ``lmi`` mapping (:func:`lmi_section`); a ``kind: lti-plant`` design is a
document of its own (:func:`lti_document`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dpdesign import __version__
from dpdesign.certify.rmax import DEFAULT_RTOL
from dpdesign.control.analysis import Analysis
from dpdesign.control.backstepping import CONTROL_LAW as BACKSTEPPING_LAW
from dpdesign.control.backstepping import (
    GAIN_CONSISTENCY_RTOL,
    GAIN_LAW,
    PARAMETERS,
    RMAX_SCOPE,
    BacksteppingDesign,
    BacksteppingLaw,
    relative_mismatch,
)
from dpdesign.control.backstepping import METHOD as BACKSTEPPING_METHOD
from dpdesign.control.backstepping import UNITS as BACKSTEPPING_UNITS
from dpdesign.control.closedloop import AccelerationFilter
from dpdesign.control.design import Design
from dpdesign.control.law import ControlLaw
from dpdesign.control.lmi.design import LTI_KIND, DpLmiDesign, LtiLmiDesign
from dpdesign.control.lmi.results import LmiResult
from dpdesign.core.atomic import write_text_atomic
from dpdesign.core.errors import GainFileError
from dpdesign.core.limits import MAX_STATES
from dpdesign.core.validate import Loaded, Node, check_symmetric_pd, design_name, display_path, expect_schema, load_yaml
from dpdesign.files.controller_spec import checked_law
from dpdesign.files.gain_views import (
    GAINS_SCHEMA,
    OBSERVER_GAINS_SCHEMA,
    GainFileKind,
    comparable_document,
    stored_rmax_deg_s,
)
from dpdesign.files.observer_gains import ObserverGainFile, observer_gain_file
from dpdesign.files.robust_section import (
    RobustSection,
    StoredPdl,
    loading_from_section,
    pdl_from_section,
    robust_from_section,
)
from dpdesign.files.sampled_section import SampledSection
from dpdesign.files.serialise import dump_gain_document, mat, plain, software_versions
from dpdesign.modelling.loading import LoadingSet

CONTROL_LAW = "tau = -Ki R^T(psi) xi - Kp R^T(psi) eta_e - Kd nu_e - Ka a_f"
UNITS = {
    "Ki": "N/(m s), N/(m s), N m/(rad s) (rows surge, sway, yaw; xi = integral of eta_e)",
    "Kp": "N/m, N/m, N m/rad",
    "Kd": "N s/m, N s/m, N m s/rad",
    "Ka": "N per (m/s^2) of filtered acceleration a_f",
    "A_f": "1/s", "B_f": "1/s", "M": "kg, kg, kg m^2", "D": "kg/s, kg m/s, kg m^2/s",
    "rmax": "rad/s and deg/s", "poles": "rad/s (real, imaginary)",
}


@dataclass(frozen=True)
class TuningSection:
    """The gain file's ``tuning`` mapping, the pole-placement parameters of a design (5.61)-(5.63),
    Table 6.1: one schema for the writer (:meth:`of_design`, :meth:`to_dict`) and the reader
    (:meth:`from_node`), so the two cannot drift."""

    Omega_rad_s: tuple[float, ...]
    Lambda: tuple[float, ...]
    Ki: np.ndarray | None = None
    Ki_bar: np.ndarray | None = None
    #: gamma per measured DOF (Ka column j = gamma_j m_jj e_j), None for a Ka given as a matrix
    gain_fraction: tuple[float, ...] | None = None
    M_a: np.ndarray | None = None

    @classmethod
    def of_design(cls, design: Design) -> TuningSection:
        """The section of a design that has a tuning (``design.tuning`` not None)."""
        tun = design.tuning
        if tun is None:
            raise ValueError(f"design {design.name} has no pole-placement tuning")
        return cls(tuple(float(x) for x in np.diag(tun.Omega)), tuple(float(x) for x in np.diag(tun.Lambda)),
                   tun.Ki, tun.Ki_bar,
                   None if tun.gain_fraction is None else tuple(float(x) for x in tun.gain_fraction), design.M_a)

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {
            "Omega_rad_s": list(self.Omega_rad_s),
            "Lambda": list(self.Lambda),
            "Ki": None if self.Ki is None else mat(self.Ki),
            "Ki_bar": None if self.Ki_bar is None else mat(self.Ki_bar),
            "gain_fraction": None if self.gain_fraction is None else list(self.gain_fraction),
            "M_a": None if self.M_a is None else mat(self.M_a),
        }

    @classmethod
    def from_node(cls, node: Node) -> TuningSection:
        """The section read back (validated, errors name the key)."""
        def given(key: str) -> Node | None:
            return node[key] if node.has(key) and node[key].value is not None else None

        ki, ki_bar, gam, m_a = given("Ki"), given("Ki_bar"), given("gain_fraction"), given("M_a")
        return cls(tuple(float(x) for x in node["Omega_rad_s"].vector(3, "rad/s")),
                   tuple(float(x) for x in node["Lambda"].vector(3)),
                   None if ki is None else ki.matrix(3, 3), None if ki_bar is None else ki_bar.matrix(3, 3),
                   None if gam is None else tuple(float(x) for x in gam.vector()),
                   None if m_a is None else m_a.matrix(3, 3))


def gain_document(design: Design, analysis: Analysis) -> dict:
    """The gain-file mapping for a commutating design and its analysis (no I/O)."""
    r = analysis.rmax
    f = design.filter
    tun = design.tuning
    doc = {
        "schema": GAINS_SCHEMA,
        "name": design.name,
        "method": design.method,
        "description": design.description,
        "control_law": CONTROL_LAW,
        "units": UNITS,
        "vessel": {
            "name": design.vessel.name,
            "M": mat(design.vessel.M), "D": mat(design.vessel.D), "G": mat(design.vessel.G),
            "yaw_rate_limit_deg_s": design.vessel.yaw_rate_limit_deg_s,
            "spec_sha256": design.vessel.sha256,
        },
        "gains": {"Ki": mat(design.Ki), "Kp": mat(design.Kp), "Kd": mat(design.Kd),
                  "Ka": mat(design.Ka) if design.Ka.size else []},
        "acceleration_filter": {
            "type": f.kind, "T_f_s": f.T_f_s, "n_a": f.n_a,
            "A_f": mat(f.A_f), "B_f": mat(f.B_f), "Pi": mat(f.Pi),
        },
        "tuning": None if tun is None else TuningSection.of_design(design).to_dict(),
        "closed_loop": {
            "n_states": design.closed_loop.n,
            "states": design.closed_loop.state_names,
            "poles": [[float(p.real), float(p.imag)] for p in analysis.poles],
        },
        "rmax": {
            "rad_s": r.rmax_rad_s,
            "deg_s": r.rmax_deg_s,
            "bracket_rad_s": [r.rmax_rad_s, r.upper_rad_s],
            "bracket_deg_s": [r.rmax_deg_s, r.upper_deg_s],
            "bracket_rel_width": r.bracket_rel_width,
            "rtol": r.rtol,
            "upper_reason": r.upper_reason,
            "upper_end": r.upper_end,
            "frozen_rate_upper_bound_rad_s": (None if not np.isfinite(r.frozen_bound_rad_s)
                                              else r.frozen_bound_rad_s),
            "solver": r.solver, "solver_version": r.solver_version,
            "solves": r.solves,
            "certificate": {"P": mat(r.P), "check": r.check.as_dict()},
        },
        "norms": {
            label: {"input": inp, "output": out, **cn.as_dict()}
            for label, (inp, out, cn) in analysis.norms.items()
        },
        "provenance": {
            "spec": display_path(design.spec_path),
            "spec_sha256": design.spec_sha256,
            "vessel_spec": display_path(design.vessel.source),
            "vessel_sha256": design.vessel.sha256,
            "dpdesign_version": __version__,
            "solver": r.solver, "solver_version": r.solver_version,
            **software_versions(),
        },
    }
    return doc


def backstepping_section(design: BacksteppingDesign) -> dict:
    """The ``backstepping`` mapping of the gain file (plain Python, no I/O)."""
    law, d = design.law, design.diagnostics
    return {
        "control_law": BACKSTEPPING_LAW,
        "gain_law": GAIN_LAW,
        "certification": RMAX_SCOPE,
        "units": dict(BACKSTEPPING_UNITS),
        "Delta1": mat(law.Delta1), "Delta2": mat(law.Delta2), "C12": mat(law.C12), "C2": mat(law.C2),
        "Lambda": mat(law.Lambda), "D_L": mat(law.D_L),
        "dKi_dr": mat(law.dKi_dr), "dKp_dr": mat(law.dKp_dr),
        "conditions": {k: d[k] for k in ("lambda_min_5_83", "lambda_min_5_84", "lambda_min_5_85",
                                         "lyapunov_rate_1_s")},
        "poles_r0_with_leak": d["poles_r0"],
        "match": d["match"],
    }


def law_from_gain_section(node: Node, M: np.ndarray, D: np.ndarray, G: np.ndarray, Ki: np.ndarray,
                          Kp: np.ndarray, Kd: np.ndarray, n_a: int) -> BacksteppingLaw:
    """Read and validate a gain file's ``backstepping`` mapping against the rest of the file:
    D_L = vessel.D, G = 0, no acceleration feedback, and gains = (Ki(0), Kp(0), Kd)."""
    mats = {k: node[k].matrix(3, 3) for k in PARAMETERS + ("D_L",)}
    if not np.allclose(mats["D_L"], D, rtol=GAIN_CONSISTENCY_RTOL, atol=0.0):
        raise node["D_L"].fail("the vessel's damping vessel.D", f"{mats['D_L'].tolist()}")
    if np.any(G != 0):
        raise node.fail("a design model without mooring stiffness (vessel.G = 0) for a backstepping law",
                        f"vessel.G = {[[float(f'{x:.6g}') for x in row] for row in G]}")
    if n_a:
        raise node.fail("no acceleration feedback (acceleration_filter.n_a = 0) for a backstepping law",
                        f"n_a = {n_a}")
    law = checked_law(lambda: BacksteppingLaw(mats["Delta1"], mats["Delta2"], mats["C12"], mats["C2"], mats["Lambda"],
                                              M, mats["D_L"]), {k: node[k] for k in PARAMETERS})
    for key, mine, stored in (("Ki", law.Ki(0.0), Ki), ("Kp", law.Kp(0.0), Kp), ("Kd", law.Kd, Kd)):
        if relative_mismatch(mine, stored) > GAIN_CONSISTENCY_RTOL:
            raise node.fail(f"parameters whose r = 0 gain (5.89)-(5.91) equals gains.{key}",
                            f"relative difference {relative_mismatch(mine, stored):.3g}")
    return law


def backstepping_document(design: BacksteppingDesign, analysis: Analysis) -> dict:
    """A backstepping design: the r = 0 linearisation's document with the law's section."""
    doc = gain_document(design.linearisation, analysis)
    doc["backstepping"] = backstepping_section(design)
    return doc


def lmi_section(r: LmiResult) -> dict:
    """The ``lmi`` block of the gain document: goals, certified bounds, margins, solver."""
    g = r.goals
    cert = r.certificate
    return plain({
        "objective": g.objective, "objective_value": r.objective_value, "status": r.status,
        "requested": {"hinf_bound": g.hinf_bound, "h2_bound": g.h2_bound, "rmax_rad_s": g.rmax_rad_s,
                      "rmax_deg_s": None if g.rmax_rad_s is None else float(np.rad2deg(g.rmax_rad_s)),
                      "region": [{"type": p.kind, "label": p.label, "alpha": mat(p.alpha), "beta": mat(p.beta)}
                                 for p in g.region]},
        "bounds": {"hinf": r.hinf_bound, "h2": r.h2_bound,
                   **({} if r.hinf_bound_lmi is None else {"hinf_lmi": r.hinf_bound_lmi})},
        "gain_norm": r.gain_norm,
        "gain_bound": None if r.gain_bound is None else r.gain_bound.as_dict(),
        "single_objective_optimum": r.single_objective_optimum,
        "second_stage": None if r.second_stage is None else r.second_stage.as_dict(),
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


def dp_lmi_document(d: DpLmiDesign) -> dict:
    """A DP plant's LMI design: the commutating design's document with the ``lmi`` block."""
    doc = gain_document(d.design, d.analysis)
    doc["lmi"] = lmi_section(d.result)
    doc["lmi"]["performance"] = plain(d.dp.weights)
    doc["lmi"]["norm_table_notes"] = d.norm_notes
    return plain(doc)


def lti_document(d: LtiLmiDesign) -> dict:
    """A ``kind: lti-plant`` design u = -K x: the plant, K, the closed loop and the ``lmi`` block."""
    spec, r, cl = d.spec, d.result, d.closed_loop
    plant = spec.plant
    doc = {
        "schema": GAINS_SCHEMA, "kind": LTI_KIND, "name": spec.name,
        "description": spec.description,
        "control_law": "u = -K x",
        "K": mat(r.K),
        "plant": {k: (None if v is None else mat(v)) for k, v in
                  (("A", plant.A), ("B_w", plant.B_w), ("B_u", plant.B_u), ("C_z", plant.C_z), ("D_zu", plant.D_zu),
                   ("D_zw", plant.D_zw), ("C_2", plant.C_2), ("D_2u", plant.D_2u), ("S_T", plant.S_T))},
        "closed_loop": {"A": mat(cl["A"]), "B": mat(cl["B"]), "C": mat(cl["C"]), "D": mat(cl["D"]),
                        "C_2": mat(cl["C2"]),
                        "poles": [[float(p.real), float(p.imag)] for p in r.poles]},
        "lmi": lmi_section(r),
        "provenance": {"spec": str(spec.path), "spec_sha256": spec.sha256, "dpdesign_version": __version__,
                       "solver": r.solver, "solver_version": r.solver_version, **software_versions()},
    }
    return plain(doc)


def write_gain_file(path: str | Path, doc: dict) -> Path:
    return write_text_atomic(path, dump_gain_document(doc))


@dataclass(frozen=True)
class LmiSummary:
    """What the report reads of an LMI design's ``lmi`` mapping: the objective it minimised and the
    certified bounds (``bounds.hinf``, ``bounds.h2``)."""

    objective: str | None
    bounds: dict[str, float | None]

    @property
    def objective_bound(self) -> float | None:
        """The certified bound of the minimised objective (None without an objective)."""
        return self.bounds.get(self.objective) if self.objective else None


def lmi_summary_of(node: Node) -> LmiSummary | None:
    """The :class:`LmiSummary` of an ``lmi`` mapping (None when the value is not a mapping); an
    objective stated only under the older ``goals`` key is read there."""
    sec = node.value
    if not isinstance(sec, dict):
        return None
    objective = sec.get("objective") or (sec.get("goals") or {}).get("objective")
    bounds = sec.get("bounds") or {}
    return LmiSummary(None if objective is None else str(objective), dict(bounds))


@dataclass(kw_only=True)
class GainFile(ControlLaw):
    """A validated gain file: the control law with its design model (enough to rebuild the
    closed loop), the vessel's yaw-rate limit, the r_max bracket tolerance, what the report reads
    of the file (typed), and the document (``doc``, read only by :mod:`dpdesign.files`)."""

    path: Path
    doc: dict
    yaw_rate_limit_deg_s: float
    rtol: float
    #: the loading set of the gain file's ``robust`` section (its vertices), or None
    loading: LoadingSet | None = None
    #: the parameter-dependent certificate of the ``robust`` section (re-verified by ``rmax check``), or None
    pdl: StoredPdl | None = None
    sha256: str = ""   # of the file's bytes
    #: ``vessel.name`` (None when the file names no vessel)
    vessel_name: str | None = None
    #: the pole-placement parameters (``tuning``), None for a design without them (LMI, hand-written)
    tuning: TuningSection | None = None
    #: the LMI objective and certified bounds (``lmi``), None for other methods
    lmi: LmiSummary | None = None
    #: the grid check, hull bounds and frozen-loading bound of the ``robust`` section, or None
    robust: RobustSection | None = None
    #: the r_max the file states (:func:`stored_rmax_deg_s`; never trusted, only shown)
    stored_rmax_deg_s: float | None = None
    #: the sampled-data certificate (``sampled_data``, written by ``synth --sampled``), or None
    sampled: SampledSection | None = None

    @property
    def kind(self) -> GainFileKind:
        return GainFileKind.CONTROLLER

    def comparable(self) -> dict:
        """The document as the regression compares it (:func:`comparable_document`)."""
        return comparable_document(self.doc, self.path)


def _read_backstepping(root: Node, M, D, G, Ki, Kp, Kd, n_a: int) -> BacksteppingLaw | None:
    """The law of the ``backstepping`` section, present exactly when ``method: backstepping``
    (the simulator runs that law whenever the section is there, so a stray one is refused)."""
    method = root["method"].value if root.has("method") else None
    has_section = root.has("backstepping")
    if has_section and method != BACKSTEPPING_METHOD:
        raise root["backstepping"].fail(f"a backstepping section only in a gain file with method: "
                                        f"{BACKSTEPPING_METHOD}",
                                        f"method: {method}" if method is not None else "no method key")
    if method == BACKSTEPPING_METHOD and not has_section:
        raise root.fail(f"a backstepping section (Delta1, Delta2, C12, C2, Lambda, D_L) in a gain file "
                        f"with method: {BACKSTEPPING_METHOD}", "no backstepping key", key="backstepping")
    if not has_section:
        return None
    return law_from_gain_section(root["backstepping"], M, D, G, Ki, Kp, Kd, n_a)


def load_gain_file(path: str | Path) -> GainFile:
    """Load and validate a controller gain file (exit code 2 class errors on any mismatch)."""
    return gain_file(load_yaml(path, error=GainFileError, kind="gain file"))


@dataclass(frozen=True)
class LtiGainFile:
    """A ``kind: lti-plant`` gain file: u = -K x of a general plant (5.29), read for its closed
    loop A - B_u K and the plant's rotation structure S_T (None when the plant has none)."""

    path: Path
    doc: dict
    name: str
    A: np.ndarray
    S_T: np.ndarray | None
    rtol: float
    #: the r_max the file states (:func:`stored_rmax_deg_s`; never trusted, only shown)
    stored_rmax_deg_s: float | None = None

    @property
    def kind(self) -> GainFileKind:
        return GainFileKind.LTI

    def comparable(self) -> dict:
        """The document as the regression compares it (:func:`comparable_document`)."""
        return comparable_document(self.doc, self.path)


def lti_gain_file(loaded: Loaded) -> LtiGainFile:
    root = Node(loaded.data, str(loaded.path), error=GainFileError)
    expect_schema(root, GAINS_SCHEMA, " (is this a gain file?)")
    root["kind"].string([LTI_KIND])
    name = design_name(root)
    A = root["closed_loop"]["A"].matrix()
    n = A.shape[0]
    if A.shape != (n, n) or n > MAX_STATES:
        raise root["closed_loop"]["A"].fail(f"a square matrix of at most {MAX_STATES} states", f"shape {A.shape}")
    plant = root["plant"]
    S = plant["S_T"].matrix(n, n) if plant.has("S_T") else None
    return LtiGainFile(Path(loaded.path), loaded.data, name, A, S, DEFAULT_RTOL, stored_rmax_deg_s(loaded.data))


def read_gain_file(path: str | Path, allow_lti: bool = False) -> GainFile | ObserverGainFile | LtiGainFile:
    """A controller or an observer gain file, by its schema, read once; ``allow_lti``: read a
    ``kind: lti-plant`` file (else refused naming its ``kind``).  An observer's stored certificates
    are returned as data (:func:`dpdesign.pipeline.inputs.read_gains` re-verifies them)."""
    loaded = load_yaml(path, error=GainFileError, kind="gain file")
    if loaded.data.get("schema") == OBSERVER_GAINS_SCHEMA:
        return observer_gain_file(loaded)
    if allow_lti and loaded.data.get("kind") == LTI_KIND:
        return lti_gain_file(loaded)
    return gain_file(loaded)


def gain_file(loaded: Loaded) -> GainFile:
    """:func:`load_gain_file` of an already read document."""
    path = loaded.path
    root = Node(loaded.data, str(path), error=GainFileError)
    expect_schema(root, GAINS_SCHEMA, " (is this a gain file?)")
    if loaded.data.get("kind") == LTI_KIND:
        raise root["kind"].fail("the gain file of a DP design (vessel model, Ki, Kp, Kd, Ka); a 'kind: lti-plant' "
                                "file holds u = -K x of a general plant, which only 'rmax check' reads",
                                f"kind: {LTI_KIND}")
    for key in ("name", "vessel", "gains", "acceleration_filter"):
        root[key]
    name = design_name(root)
    v = root["vessel"]
    M = v["M"].matrix(3, 3)
    check_symmetric_pd(v["M"], M, "the inertia matrix M")
    D = v["D"].matrix(3, 3)
    check_symmetric_pd(v["D"], 0.5 * (D + D.T), "the symmetric part of the damping D", definite=False)
    G = v["G"].matrix(3, 3) if v.has("G") else np.zeros((3, 3))
    limit = v["yaw_rate_limit_deg_s"].number(positive=True, units="deg/s")
    g = root["gains"]
    Ki, Kp, Kd = g["Ki"].matrix(3, 3), g["Kp"].matrix(3, 3), g["Kd"].matrix(3, 3)
    af = root["acceleration_filter"]
    n_a = af["n_a"].integer(minimum=0, maximum=MAX_STATES)
    if n_a:
        A_f = af["A_f"].matrix(n_a, n_a)
        Pi = af["Pi"].matrix(cols=3)
        B_f = af["B_f"].matrix(n_a, Pi.shape[0])
        Ka = g["Ka"].matrix(3, n_a)
        filt = AccelerationFilter(A_f, B_f, Pi, af["type"].string(), af["T_f_s"].number(positive=True)
                                  if af.has("T_f_s") else None)
    else:
        if g.has("Ka") and g["Ka"].value not in ([], None):
            raise g["Ka"].fail("an empty Ka for a design without acceleration feedback (n_a = 0)")
        filt, Ka = AccelerationFilter.none(), np.zeros((3, 0))
    rtol = DEFAULT_RTOL
    if root.has("rmax") and root["rmax"].has("rtol"):
        rtol = root["rmax"]["rtol"].number(minimum=1e-6, maximum=0.1)
    bs = _read_backstepping(root, M, D, G, Ki, Kp, Kd, n_a)
    loading = loading_from_section(root["robust"], M, D) if root.has("robust") else None
    pdl = (pdl_from_section(root["robust"], [v.name for v in loading.vertices], 9 + n_a)
           if loading is not None else None)
    tuning = TuningSection.from_node(root["tuning"]) if root.has("tuning") and root["tuning"].value else None
    vname = v.value.get("name")
    return GainFile(path=Path(path), doc=loaded.data, name=name, M=M, D=D, G=G, Ki=Ki, Kp=Kp, Kd=Kd,
                    Ka=Ka, filter=filt, yaw_rate_limit_deg_s=limit, rtol=rtol, backstepping=bs,
                    sha256=loaded.sha256, loading=loading, pdl=pdl,
                    method=str(loaded.data["method"]) if loaded.data.get("method") is not None else None,
                    vessel_name=None if vname is None else str(vname), tuning=tuning,
                    lmi=lmi_summary_of(root["lmi"]) if root.has("lmi") else None,
                    robust=robust_from_section(root["robust"]) if root.has("robust") else None,
                    stored_rmax_deg_s=stored_rmax_deg_s(loaded.data),
                    sampled=(SampledSection.from_node(root["sampled_data"])
                             if root.has("sampled_data") and root["sampled_data"].value else None))
