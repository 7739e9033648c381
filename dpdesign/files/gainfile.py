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
(5.3.2) adds an ``lmi`` mapping (:class:`LmiSection`); a ``kind: lti-plant`` design is a
document of its own (:func:`lti_document`).  The ``vessel``, ``gains``, ``acceleration_filter``,
``rmax``, ``backstepping``, ``tuning``, ``lmi``, ``robust`` and ``sampled_data`` sections each have one
schema (a frozen dataclass made from the computed result, written by its ``to_dict()`` and read back by
its ``from_node()``:
:mod:`dpdesign.files.controller_sections`, :class:`TuningSection`, :class:`LmiSection`,
:class:`~dpdesign.files.robust_section.RobustSection`), so the writer and the reader cannot drift.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, NoReturn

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
from dpdesign.control.design import Design
from dpdesign.control.law import ControlLaw
from dpdesign.control.lmi.design import LTI_KIND, DpLmiDesign, LtiLmiDesign
from dpdesign.control.lmi.results import LmiResult
from dpdesign.core.atomic import write_text_atomic
from dpdesign.core.errors import GainFileError
from dpdesign.core.limits import MAX_STATES
from dpdesign.core.validate import Loaded, Node, design_name, display_path, expect_schema, load_yaml
from dpdesign.files.controller_sections import (
    BacksteppingSection,
    ClosedLoopSection,
    FilterSection,
    GainsSection,
    NormEntry,
    ProvenanceSection,
    RmaxSection,
    VesselSection,
    norms_from_node,
    norms_to_dict,
)
from dpdesign.files.controller_spec import checked_law
from dpdesign.files.gain_views import (
    GAINS_SCHEMA,
    OBSERVER_GAINS_SCHEMA,
    GainFileKind,
    comparable_document,
    stored_rmax_deg_s,
)
from dpdesign.files.observer_gains import ObserverGainFile, observer_gain_file
from dpdesign.files.robust_section import RobustSection, StoredPdl
from dpdesign.files.sampled_section import SampledSection
from dpdesign.files.schema import optional_real, optional_record, record, strings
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
        "vessel": VesselSection.of(design.vessel).to_dict(),
        "gains": GainsSection(design.Ki, design.Kp, design.Kd, design.Ka).to_dict(),
        "acceleration_filter": FilterSection(f).to_dict(),
        "tuning": None if tun is None else TuningSection.of_design(design).to_dict(),
        "closed_loop": ClosedLoopSection.of(design.closed_loop, analysis.poles).to_dict(),
        "rmax": RmaxSection.of(r).to_dict(),
        "norms": norms_to_dict({label: NormEntry.of(inp, out, cn)
                                for label, (inp, out, cn) in analysis.norms.items()}),
        "provenance": ProvenanceSection(
            display_path(design.spec_path), design.spec_sha256, display_path(design.vessel.source),
            design.vessel.sha256, __version__, r.solver, r.solver_version, software_versions()).to_dict(),
    }
    return doc


def backstepping_section(design: BacksteppingDesign) -> BacksteppingSection:
    """The ``backstepping`` section of the gain file of a backstepping design (no I/O; written by
    its ``to_dict()``)."""
    return BacksteppingSection.of(design, BACKSTEPPING_LAW, GAIN_LAW, RMAX_SCOPE, BACKSTEPPING_UNITS)


def law_from_gain_section(node: Node, M: np.ndarray, D: np.ndarray, G: np.ndarray, Ki: np.ndarray,
                          Kp: np.ndarray, Kd: np.ndarray, n_a: int) -> BacksteppingLaw:
    """Read and validate a gain file's ``backstepping`` mapping against the rest of the file:
    D_L = vessel.D, G = 0, no acceleration feedback, and gains = (Ki(0), Kp(0), Kd)."""
    mats = BacksteppingSection.from_node(node).matrices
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
    doc["backstepping"] = backstepping_section(design).to_dict()
    return doc


#: the coordinates of ``lmi.certificate.lmi_float64_checks``
LMI_CHECK_COORDINATES = "scaled (exact power-of-two congruence of the original LMIs)"


@dataclass(frozen=True)
class RegionPieceSection:
    """One item of ``lmi.requested.region``: an LMI region {z : alpha + z beta + conj(z) beta^T < 0}
    (5.34) with its type and readable label (:class:`~dpdesign.control.lmi.regions.RegionPiece`)."""

    type: str
    label: str
    alpha: np.ndarray
    beta: np.ndarray

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"type": self.type, "label": self.label, "alpha": mat(self.alpha), "beta": mat(self.beta)}

    @classmethod
    def from_node(cls, node: Node) -> RegionPieceSection:
        """The item read back (validated, errors name the key)."""
        return cls(node["type"].string(), node["label"].string(), node["alpha"].matrix(), node["beta"].matrix())


@dataclass(frozen=True)
class LmiRequested:
    """``lmi.requested``: the goals of the synthesis as the spec gave them: the H-inf and H2 bounds,
    the r_max to certify by (5.41) (rad/s and deg/s) and the pole region (None where not asked)."""

    hinf_bound: float | None
    h2_bound: float | None
    rmax_rad_s: float | None
    rmax_deg_s: float | None
    region: tuple[RegionPieceSection, ...]

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"hinf_bound": self.hinf_bound, "h2_bound": self.h2_bound, "rmax_rad_s": self.rmax_rad_s,
                "rmax_deg_s": self.rmax_deg_s, "region": [p.to_dict() for p in self.region]}

    @classmethod
    def from_node(cls, node: Node) -> LmiRequested:
        """The section read back (validated, errors name the key)."""
        return cls(optional_real(node, "hinf_bound"), optional_real(node, "h2_bound"),
                   optional_real(node, "rmax_rad_s"), optional_real(node, "rmax_deg_s"),
                   tuple(RegionPieceSection.from_node(p) for p in node["region"].list()))


@dataclass(frozen=True)
class LmiBounds:
    """``lmi.bounds``: the certified H-inf bound on ||T_zw||_inf (5.31) and H2 bound on ||T_z2w||_2
    (5.33), in the spec's units (None for an objective not posed), and the level the common-X LMIs
    certify when the closed loop's own bounded-real certificate gave the lower ``hinf``."""

    hinf: float | None
    h2: float | None
    hinf_lmi: float | None = None

    def to_dict(self) -> dict:
        """The mapping written to the gain file (``hinf_lmi`` only when there is one)."""
        return {"hinf": self.hinf, "h2": self.h2, **({} if self.hinf_lmi is None else {"hinf_lmi": self.hinf_lmi})}

    @classmethod
    def from_node(cls, node: Node) -> LmiBounds:
        """The section read back (validated, errors name the key)."""
        return cls(optional_real(node, "hinf"), optional_real(node, "h2"),
                   optional_real(node, "hinf_lmi") if node.has("hinf_lmi") else None)

    def of_objective(self, objective: str | None) -> float | None:
        """The bound of the objective ``objective`` ("hinf" or "h2"; None for any other)."""
        return {"hinf": self.hinf, "h2": self.h2}.get(objective) if objective else None


@dataclass(frozen=True)
class LmiCertificateSection:
    """``lmi.certificate``: the float64 checks of every LMI at the solution (in the scaled
    coordinates named by ``lmi_check_coordinates``) and the independent certificate of the closed
    loop (poles, region margins, achieved norms, r_max), as written."""

    lmi_float64_checks: dict[str, Any]
    lmi_check_coordinates: str
    independent: dict[str, Any] | None

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"lmi_float64_checks": dict(self.lmi_float64_checks),
                "lmi_check_coordinates": self.lmi_check_coordinates,
                "independent": None if self.independent is None else dict(self.independent)}

    @classmethod
    def from_node(cls, node: Node) -> LmiCertificateSection:
        """The section read back (validated, errors name the key)."""
        return cls(record(node["lmi_float64_checks"]), node["lmi_check_coordinates"].string(),
                   optional_record(node, "independent"))

    @property
    def float64_checks_passed(self) -> bool:
        """Every LMI's float64 check is stated and passed (``lmi_float64_checks.<LMI>.ok``); False without any."""
        return bool(self.lmi_float64_checks) and all(c.get("ok") for c in self.lmi_float64_checks.values())

    @property
    def independent_ok(self) -> bool:
        """The independent certificate of the closed loop passed (``independent.ok``); False without one."""
        return bool((self.independent or {}).get("ok"))

    def achieved(self, norm: str) -> float | None:
        """The norm ``norm`` ("hinf" or "h2") the independent certificate computed for the closed loop
        (``independent.<norm>_achieved``), None where it states none."""
        v = (self.independent or {}).get(f"{norm}_achieved")
        return None if v is None else float(v)


@dataclass(frozen=True)
class LmiSolverSection:
    """``lmi.solver``: the solver of the accepted solution, its status and version, and every
    attempt of the synthesis (each as written)."""

    name: str
    status: str | None
    version: str | None
    attempts: tuple[dict[str, Any], ...]

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"name": self.name, "status": self.status, "version": self.version,
                "attempts": [dict(a) for a in self.attempts]}

    @classmethod
    def from_node(cls, node: Node) -> LmiSolverSection:
        """The section read back (validated, errors name the key)."""
        def text(key: str) -> str | None:
            return None if node[key].value is None else str(node[key].value)

        return cls(node["name"].string(), text("status"), text("version"),
                   tuple(record(a) for a in node["attempts"].list()))


@dataclass(frozen=True)
class LmiSection:
    """The gain file's ``lmi`` mapping of an LMI design (5.3.2): the objective minimised and its
    value, the certification status, the goals requested, the certified bounds, ||K||_2 and the
    gain bound imposed, the single-objective optimum, the second stage, the rate (5.41) was imposed
    at, the certificates, the solver and the scaling, the conservatism note and, for a DP plant,
    the performance weights, the notes on the norm table and the robust synthesis over the
    loading set.  One schema for the writer (:meth:`of_result`, :meth:`of_dp_design`,
    :meth:`to_dict`) and the reader (:meth:`from_node`); records other modules define
    (``gain_bound``, ``second_stage``, ``scaling``, ...) are kept as written."""

    objective: str | None
    objective_value: float | None
    status: str
    requested: LmiRequested
    bounds: LmiBounds
    gain_norm: float | None
    gain_bound: dict[str, Any] | None
    single_objective_optimum: float | None
    second_stage: dict[str, Any] | None
    rmax_design_rad_s: float | None
    certificate: LmiCertificateSection
    solver: LmiSolverSection
    scaling: dict[str, Any]
    note: str | None
    #: the DP plant's disturbance sizes and output weights, None for a general plant
    performance: dict[str, Any] | None = None
    #: why a norm of the DP design's table is not cross-checked, None for a general plant
    norm_table_notes: tuple[str, ...] | None = None
    #: the robust synthesis over the loading set (``design.robust: true``), None otherwise
    robust_synthesis: dict[str, Any] | None = None

    @classmethod
    def of_result(cls, r: LmiResult) -> LmiSection:
        """The section of a synthesis result (a general plant's: no performance weights)."""
        g, cert = r.goals, r.certificate
        requested = LmiRequested(g.hinf_bound, g.h2_bound, g.rmax_rad_s,
                                 None if g.rmax_rad_s is None else float(np.rad2deg(g.rmax_rad_s)),
                                 tuple(RegionPieceSection(p.kind, p.label, p.alpha, p.beta) for p in g.region))
        return cls(g.objective, r.objective_value, plain(r.status), requested,
                   LmiBounds(r.hinf_bound, r.h2_bound, r.hinf_bound_lmi), r.gain_norm,
                   None if r.gain_bound is None else r.gain_bound.as_dict(), r.single_objective_optimum,
                   None if r.second_stage is None else r.second_stage.as_dict(), r.rmax_design_rad_s,
                   LmiCertificateSection(r.lmi_margins(), LMI_CHECK_COORDINATES,
                                         None if cert is None else cert.as_dict()),
                   LmiSolverSection(r.solver, r.solver_status, r.solver_version,
                                    tuple(a.as_dict() for a in r.attempts)),
                   r.scaling.as_dict(), r.note)

    @classmethod
    def of_dp_design(cls, d: DpLmiDesign) -> LmiSection:
        """The section of a DP plant's design: the result's, with the performance weights, the
        norm-table notes and the robust synthesis (when there is one)."""
        return replace(cls.of_result(d.result), performance=plain(d.dp.weights),
                       norm_table_notes=tuple(d.norm_notes),
                       robust_synthesis=None if d.robust is None else plain(d.robust.as_dict()))

    def to_dict(self) -> dict:
        """The mapping written to the gain file (plain Python)."""
        return plain({
            "objective": self.objective, "objective_value": self.objective_value, "status": self.status,
            "requested": self.requested.to_dict(), "bounds": self.bounds.to_dict(), "gain_norm": self.gain_norm,
            "gain_bound": self.gain_bound, "single_objective_optimum": self.single_objective_optimum,
            "second_stage": self.second_stage, "rmax_design_rad_s": self.rmax_design_rad_s,
            "certificate": self.certificate.to_dict(), "solver": self.solver.to_dict(), "scaling": self.scaling,
            "note": self.note,
            **({} if self.performance is None else {"performance": self.performance}),
            **({} if self.norm_table_notes is None else {"norm_table_notes": list(self.norm_table_notes)}),
            **({} if self.robust_synthesis is None else {"robust_synthesis": self.robust_synthesis}),
        })

    @classmethod
    def from_node(cls, node: Node) -> LmiSection:
        """The section read back (validated, errors name the key)."""
        def text(key: str) -> str | None:
            return None if node[key].value is None else str(node[key].value)

        notes = node["norm_table_notes"] if isinstance(node.value, dict) and "norm_table_notes" in node.value \
            else None
        return cls(text("objective"), optional_real(node, "objective_value"), node["status"].string(),
                   LmiRequested.from_node(node["requested"]), LmiBounds.from_node(node["bounds"]),
                   optional_real(node, "gain_norm"), optional_record(node, "gain_bound"),
                   optional_real(node, "single_objective_optimum"), optional_record(node, "second_stage"),
                   optional_real(node, "rmax_design_rad_s"), LmiCertificateSection.from_node(node["certificate"]),
                   LmiSolverSection.from_node(node["solver"]), record(node["scaling"]), text("note"),
                   record(node["performance"]) if node.has("performance") else None,
                   None if notes is None else strings(notes),
                   record(node["robust_synthesis"]) if node.has("robust_synthesis") else None)

    @property
    def objective_bound(self) -> float | None:
        """The certified bound of the minimised objective (None without an objective)."""
        return self.bounds.of_objective(self.objective)

    @property
    def unique_gain(self) -> bool:
        """The second stage made the gain unique (``second_stage.uniqueness: unique``: the strictly
        convex second stage has one minimiser); False when it did not finish or did not run."""
        return (self.second_stage or {}).get("uniqueness") == "unique"


def dp_lmi_document(d: DpLmiDesign) -> dict:
    """A DP plant's LMI design: the commutating design's document with the ``lmi`` block."""
    doc = gain_document(d.design, d.analysis)
    doc["lmi"] = LmiSection.of_dp_design(d).to_dict()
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
        "lmi": LmiSection.of_result(r).to_dict(),
        "provenance": {"spec": str(spec.path), "spec_sha256": spec.sha256, "dpdesign_version": __version__,
                       "solver": r.solver, "solver_version": r.solver_version, **software_versions()},
    }
    return plain(doc)


def write_gain_file(path: str | Path, doc: dict) -> Path:
    return write_text_atomic(path, dump_gain_document(doc))


@dataclass(kw_only=True)
class GainFile(ControlLaw):
    """A validated gain file: the control law with its design model (enough to rebuild the
    closed loop), the vessel's yaw-rate limit, the r_max bracket tolerance, and what the report,
    regression, export, ``rmax check`` and the simulator read of the file, typed.  The document
    as read is private to :mod:`dpdesign.files` (:meth:`document`)."""

    path: Path
    _doc: dict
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
    #: the LMI section (``lmi``: objective, certified bounds, certificates), None for other methods
    lmi: LmiSection | None = None
    #: the ``robust`` section (loading set, robust r_max, bracket, worst-case norms, grid check), or None
    robust: RobustSection | None = None
    #: the r_max the file states (``rmax.deg_s`` when finite; never trusted, only shown)
    stored_rmax_deg_s: float | None = None
    #: the same in rad/s (``rmax.rad_s``; never trusted)
    stored_rmax_rad_s: float | None = None
    #: the ``rmax`` section as stated (:class:`RmaxSection`; every field None where not stated)
    rmax: RmaxSection = RmaxSection()
    #: ``provenance.spec_sha256``: the SHA-256 of the spec the file was written from, None when not stated
    spec_sha256: str | None = None
    #: the ``provenance`` section as stated (:class:`ProvenanceSection`), None without one
    provenance: ProvenanceSection | None = None
    #: the ``norms`` section: each disturbance channel's label to its norms (:class:`NormEntry`), as stated
    norms: dict[str, NormEntry] = field(default_factory=dict)
    #: ``backstepping.certification``: what the certified r_max of a backstepping design's file
    #: certifies (its r = 0 linearisation), None for other designs
    backstepping_certification: str | None = None
    #: the sampled-data certificate (``sampled_data``, written by ``synth --sampled``), or None
    sampled: SampledSection | None = None
    #: the ``closed_loop`` section (its states and poles), read for the regression (:meth:`comparable`);
    #: None in a file as :func:`load_gain_file` reads it (:meth:`closed_loop` builds the closed loop)
    closed_loop_section: ClosedLoopSection | None = None

    @property
    def kind(self) -> GainFileKind:
        return GainFileKind.CONTROLLER

    def comparable(self) -> GainFile:
        """The file as the regression compares it (:mod:`dpdesign.pipeline.regress`): every value the
        comparisons read validated (:func:`comparable_document`, exit 2 naming the key) and its
        ``closed_loop`` section read (:attr:`closed_loop_section`)."""
        data = comparable_document(self._doc, self.path)
        root = Node(data, str(self.path), error=GainFileError)
        return replace(self, closed_loop_section=ClosedLoopSection.from_node(root["closed_loop"]))

    def document(self) -> dict:
        """The document as read, for the writers of other formats in :mod:`dpdesign.files`
        (:mod:`dpdesign.files.export`); every other reader reads the typed attributes."""
        return self._doc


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
    _doc: dict
    name: str
    A: np.ndarray
    S_T: np.ndarray | None
    rtol: float
    #: the r_max the file states (:func:`stored_rmax_deg_s`; never trusted, only shown)
    stored_rmax_deg_s: float | None = None

    @property
    def kind(self) -> GainFileKind:
        return GainFileKind.LTI

    def comparable(self) -> NoReturn:
        """Refused (exit 2, naming the key): the regression compares the gain files of DP controllers
        and observers; a ``kind: lti-plant`` file states no ``rmax`` (:func:`comparable_document` names
        it), or if it did, its ``kind`` is named."""
        comparable_document(self._doc, self.path)
        raise Node(self._doc, str(self.path), error=GainFileError)["kind"].fail(
            "the gain file of a DP controller or an observer for the regression", f"kind: {LTI_KIND}")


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
    return any_gain_file(load_yaml(path, error=GainFileError, kind="gain file"), allow_lti)


def any_gain_file(loaded: Loaded, allow_lti: bool = False) -> GainFile | ObserverGainFile | LtiGainFile:
    """:func:`read_gain_file` of an already read document."""
    if loaded.data.get("schema") == OBSERVER_GAINS_SCHEMA:
        return observer_gain_file(loaded)
    if allow_lti and loaded.data.get("kind") == LTI_KIND:
        return lti_gain_file(loaded)
    return gain_file(loaded)


def compared_gain_file(loaded: Loaded) -> GainFile | ObserverGainFile:
    """The gain file of an already read document as the regression compares it: the values the
    comparisons read validated first (:func:`comparable_document`, exit 2 naming the key, as for every
    golden file), then the file read by the reader of its schema (:meth:`GainFile.comparable`)."""
    comparable_document(loaded.data, loaded.path)
    return any_gain_file(loaded, allow_lti=True).comparable()


def dump_gain_file(gf: GainFile | ObserverGainFile) -> str:
    """The text of the gain file ``gf`` as ``synth`` writes it (its document as read,
    :func:`~dpdesign.files.serialise.dump_gain_document`): ``regress --update`` from recorded gain files."""
    return dump_gain_document(gf.document())


def load_golden(path: str | Path) -> GainFile | ObserverGainFile:
    """A golden gain file as the regression compares it (:func:`compared_gain_file`)."""
    return compared_gain_file(load_yaml(path, error=GainFileError, kind="golden gain file"))


def synthesised_gain_file(doc: dict) -> GainFile | ObserverGainFile:
    """The gain file a synthesis' document ``doc`` (the mapping ``synth`` writes) would be, read back
    as the regression compares it (:func:`compared_gain_file`) without writing it; errors name
    ``<name>.gains.yaml (as synthesised)``."""
    path = Path(f"{doc.get('name', '?')}.gains.yaml (as synthesised)")
    return compared_gain_file(Loaded(path, doc, "", ""))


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
    vessel = VesselSection.from_node(root["vessel"])
    M, D, G = vessel.M, vessel.D, vessel.G
    filt = FilterSection.from_node(root["acceleration_filter"]).filter
    n_a = filt.n_a
    gains = GainsSection.from_node(root["gains"], n_a)
    Ki, Kp, Kd, Ka = gains.Ki, gains.Kp, gains.Kd, gains.Ka
    rmax = RmaxSection.from_node(root["rmax"]) if root.has("rmax") and root["rmax"].value is not None else RmaxSection()
    rtol = DEFAULT_RTOL if rmax.rtol is None else rmax.rtol
    bs = _read_backstepping(root, M, D, G, Ki, Kp, Kd, n_a)
    robust = RobustSection.from_node(root["robust"], 9 + n_a) if root.has("robust") else None
    tuning = TuningSection.from_node(root["tuning"]) if root.has("tuning") and root["tuning"].value else None
    prov = (ProvenanceSection.from_node(root["provenance"])
            if root.has("provenance") and isinstance(root["provenance"].value, dict) else None)
    return GainFile(path=Path(path), _doc=loaded.data, name=name, M=M, D=D, G=G, Ki=Ki, Kp=Kp, Kd=Kd,
                    Ka=Ka, filter=filt, yaw_rate_limit_deg_s=vessel.yaw_rate_limit_deg_s, rtol=rtol, backstepping=bs,
                    sha256=loaded.sha256, loading=None if robust is None else robust.loading_set(M, D),
                    pdl=None if robust is None else robust.stored_pdl,
                    method=str(loaded.data["method"]) if loaded.data.get("method") is not None else None,
                    vessel_name=vessel.name, tuning=tuning,
                    lmi=LmiSection.from_node(root["lmi"]) if root.has("lmi") else None, robust=robust,
                    stored_rmax_deg_s=rmax.stated_deg_s, stored_rmax_rad_s=rmax.stated_rad_s, rmax=rmax,
                    spec_sha256=None if prov is None else prov.spec_sha256, provenance=prov,
                    norms=norms_from_node(root["norms"]) if root.has("norms") else {},
                    backstepping_certification=(None if bs is None else
                                                BacksteppingSection.from_node(root["backstepping"]).certification),
                    sampled=(SampledSection.from_node(root["sampled_data"])
                             if root.has("sampled_data") and root["sampled_data"].value else None))
