"""The sections of a controller gain file that every design writes: ``vessel`` (the design model M,
D, G and the yaw-rate limit), ``gains`` (Ki, Kp, Kd, Ka of (5.17)/(5.44)), ``acceleration_filter``
(A_f, B_f, Pi of the filter a_f' = A_f a_f + B_f Pi nu', (5.39)) and ``rmax`` (the Corollary 5.1
certificate: the bracket, its ends, P and its float64 check); and the ``backstepping`` section of a
backstepping design (the parameters of (5.76)-(5.78) and (5.89)-(5.91), thesis 5.5); ``closed_loop``
(the states and poles of the closed loop at r = 0), ``norms`` (the H-inf, H2 and energy-to-peak norms
of each disturbance channel) and ``provenance`` (the specs, the solver and the software versions).

One schema per section for the writer and the reader, like the ``tuning``, ``lmi`` and ``robust``
sections: a frozen dataclass made from the computed result (``of``), written by ``to_dict()`` and
read back by ``from_node()`` (validated, errors naming the key), so the two cannot drift.  The
``rmax`` section is stated, never trusted: ``rmax check`` recomputes the certificate from the gains,
so its reader accepts a file that states only part of it (a hand-written gain file) and reads every
key the writer writes where it is present.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from dpdesign.certify.bracket import BracketEnd, bracket_end_stated
from dpdesign.certify.rmax import RmaxResult
from dpdesign.control.closedloop import AccelerationFilter
from dpdesign.core.limits import MAX_STATES
from dpdesign.core.validate import Node, check_symmetric_pd
from dpdesign.files.schema import real, record
from dpdesign.files.serialise import mat


@dataclass(frozen=True)
class VesselSection:
    """``vessel``: the design model's inertia M (symmetric positive definite), damping D (symmetric
    part positive semidefinite) and restoring G (zero when not stated), the physical yaw-rate limit
    (deg/s), the vessel's name and the SHA-256 of its spec (None when not stated)."""

    name: str | None
    M: np.ndarray
    D: np.ndarray
    G: np.ndarray
    yaw_rate_limit_deg_s: float
    spec_sha256: str | None = None

    @classmethod
    def of(cls, vessel: Any) -> VesselSection:
        """The section of a design's vessel (:class:`~dpdesign.modelling.vessel.Vessel`)."""
        return cls(vessel.name, vessel.M, vessel.D, vessel.G, vessel.yaw_rate_limit_deg_s, vessel.sha256)

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"name": self.name, "M": mat(self.M), "D": mat(self.D), "G": mat(self.G),
                "yaw_rate_limit_deg_s": self.yaw_rate_limit_deg_s, "spec_sha256": self.spec_sha256}

    @classmethod
    def from_node(cls, node: Node) -> VesselSection:
        """The section read back (validated, errors name the key)."""
        M = node["M"].matrix(3, 3)
        check_symmetric_pd(node["M"], M, "the inertia matrix M")
        D = node["D"].matrix(3, 3)
        check_symmetric_pd(node["D"], 0.5 * (D + D.T), "the symmetric part of the damping D", definite=False)
        G = node["G"].matrix(3, 3) if node.has("G") else np.zeros((3, 3))
        limit = node["yaw_rate_limit_deg_s"].number(positive=True, units="deg/s")
        name, sha = node.value.get("name"), node.value.get("spec_sha256")
        return cls(None if name is None else str(name), M, D, G, limit, None if sha is None else str(sha))


@dataclass(frozen=True)
class FilterSection:
    """``acceleration_filter``: its type, time constant T_f (s, None when the filter is given as
    matrices), the number of filter states n_a and A_f (n_a x n_a), B_f, Pi (the DOFs filtered)."""

    filter: AccelerationFilter

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        f = self.filter
        return {"type": f.kind, "T_f_s": f.T_f_s, "n_a": f.n_a, "A_f": mat(f.A_f), "B_f": mat(f.B_f),
                "Pi": mat(f.Pi)}

    @classmethod
    def from_node(cls, node: Node) -> FilterSection:
        """The section read back (validated, errors name the key); n_a = 0 is no filter."""
        n_a = node["n_a"].integer(minimum=0, maximum=MAX_STATES)
        if not n_a:
            return cls(AccelerationFilter.none())
        A_f = node["A_f"].matrix(n_a, n_a)
        Pi = node["Pi"].matrix(cols=3)
        B_f = node["B_f"].matrix(n_a, Pi.shape[0])
        T_f = node["T_f_s"].number(positive=True) if node.has("T_f_s") and node["T_f_s"].value is not None else None
        return cls(AccelerationFilter(A_f, B_f, Pi, node["type"].string(), T_f))


@dataclass(frozen=True)
class GainsSection:
    """``gains``: Ki, Kp, Kd (3 x 3) and Ka (3 x n_a, empty without acceleration feedback)."""

    Ki: np.ndarray
    Kp: np.ndarray
    Kd: np.ndarray
    Ka: np.ndarray

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"Ki": mat(self.Ki), "Kp": mat(self.Kp), "Kd": mat(self.Kd),
                "Ka": mat(self.Ka) if self.Ka.size else []}

    @classmethod
    def from_node(cls, node: Node, n_a: int) -> GainsSection:
        """The section read back for a filter of ``n_a`` states (validated, errors name the key)."""
        Ki, Kp, Kd = node["Ki"].matrix(3, 3), node["Kp"].matrix(3, 3), node["Kd"].matrix(3, 3)
        if n_a:
            return cls(Ki, Kp, Kd, node["Ka"].matrix(3, n_a))
        if node.has("Ka") and node["Ka"].value not in ([], None):
            raise node["Ka"].fail("an empty Ka for a design without acceleration feedback (n_a = 0)")
        return cls(Ki, Kp, Kd, np.zeros((3, 0)))


#: the keys of ``rmax`` in the order they are written
RMAX_KEYS = ("rad_s", "deg_s", "bracket_rad_s", "bracket_deg_s", "bracket_rel_width", "rtol", "upper_reason",
             "upper_end", "frozen_rate_upper_bound_rad_s", "solver", "solver_version", "solves", "certificate")


@dataclass(frozen=True)
class RmaxSection:
    """``rmax``: the certified yaw-rate bound of Corollary 5.1 as the synthesis found it: r_max
    (rad/s, deg/s), the bisection bracket, its relative width and tolerance, why and how its upper
    end ended, the frozen-rate upper bound (None when infinite), the solver, the number of solves and
    the certificate (P and its float64 check at r_max).  Every field is None where a file does not
    state it (the section is never trusted; :attr:`stated_deg_s` is what ``rmax check`` shows)."""

    rad_s: float | None = None
    deg_s: float | None = None
    bracket_rad_s: tuple[float, float] | None = None
    bracket_deg_s: tuple[float, float] | None = None
    bracket_rel_width: float | None = None
    rtol: float | None = None
    upper_reason: str | None = None
    upper_end: str | None = None
    frozen_rate_upper_bound_rad_s: float | None = None
    solver: str | None = None
    solver_version: str | None = None
    solves: int | None = None
    P: np.ndarray | None = None
    #: :class:`~dpdesign.certify.rmax.CertificateCheck` at r_max, as written
    check: dict[str, Any] | None = None

    @classmethod
    def of(cls, r: RmaxResult) -> RmaxSection:
        """The section of a Corollary 5.1 result."""
        return cls(r.rmax_rad_s, r.rmax_deg_s, (r.rmax_rad_s, r.upper_rad_s), (r.rmax_deg_s, r.upper_deg_s),
                   r.bracket_rel_width, r.rtol, r.upper_reason, r.upper_end.value,
                   None if not np.isfinite(r.frozen_bound_rad_s) else r.frozen_bound_rad_s,
                   r.solver, r.solver_version, r.solves, r.P, r.check.as_dict())

    @property
    def stated_deg_s(self) -> float | None:
        """The r_max the file states when it is a finite number (never trusted, only shown)."""
        return self.deg_s if self.deg_s is not None and math.isfinite(self.deg_s) else None

    @property
    def stated_rad_s(self) -> float | None:
        """:attr:`stated_deg_s` in rad/s (``rmax.rad_s``)."""
        return self.rad_s if self.rad_s is not None and math.isfinite(self.rad_s) else None

    @property
    def bracket_end(self) -> BracketEnd | None:
        """How the bracket's upper end ended, from ``upper_end`` or else the ``upper_reason`` prose
        (:func:`~dpdesign.certify.bracket.bracket_end_stated`), None where the section states neither;
        ValueError for a value no version of dpdesign wrote."""
        return bracket_end_stated(self.upper_end, self.upper_reason)

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"rad_s": self.rad_s, "deg_s": self.deg_s,
                "bracket_rad_s": None if self.bracket_rad_s is None else list(self.bracket_rad_s),
                "bracket_deg_s": None if self.bracket_deg_s is None else list(self.bracket_deg_s),
                "bracket_rel_width": self.bracket_rel_width, "rtol": self.rtol, "upper_reason": self.upper_reason,
                "upper_end": self.upper_end, "frozen_rate_upper_bound_rad_s": self.frozen_rate_upper_bound_rad_s,
                "solver": self.solver, "solver_version": self.solver_version, "solves": self.solves,
                "certificate": {"P": None if self.P is None else mat(self.P), "check": self.check}}

    @classmethod
    def from_node(cls, node: Node) -> RmaxSection:
        """The section read back: each key where the file states it (not null), validated, errors
        naming the key; ``rtol`` in [1e-6, 0.1]."""
        def given(key: str, parent: Node = node) -> Node | None:
            return parent[key] if parent.has(key) and parent[key].value is not None else None

        def number(key: str) -> float | None:
            v = given(key)
            if v is None:
                return None
            x = v.value
            return float(x) if isinstance(x, (int, float)) and not isinstance(x, bool) else None

        def pair(key: str) -> tuple[float, float] | None:
            v = given(key)
            if v is None:
                return None
            lo, hi = (real(x) for x in v.list(2, 2))
            return lo, hi

        def text(key: str) -> str | None:
            v = given(key)
            return None if v is None else str(v.value)

        rtol = given("rtol")
        solves = given("solves")
        cert = given("certificate")
        P = None if cert is None or given("P", cert) is None else cert["P"].matrix()
        check = None if cert is None or given("check", cert) is None else record(cert["check"])
        return cls(number("rad_s"), number("deg_s"), pair("bracket_rad_s"), pair("bracket_deg_s"),
                   number("bracket_rel_width"), None if rtol is None else rtol.number(minimum=1e-6, maximum=0.1),
                   text("upper_reason"), text("upper_end"), number("frozen_rate_upper_bound_rad_s"), text("solver"),
                   text("solver_version"), None if solves is None else solves.integer(minimum=0), P, check)


#: the law's parameters stored in ``backstepping`` (3 x 3 each), in the order they are written
BACKSTEPPING_MATRICES = ("Delta1", "Delta2", "C12", "C2", "Lambda", "D_L", "dKi_dr", "dKp_dr")


@dataclass(frozen=True)
class BacksteppingSection:
    """``backstepping``: the control law and gain law it states, what its certified r_max certifies
    (its r = 0 linearisation), the units, the parameters Delta1, Delta2, C12, C2, Lambda, D_L of the law
    and the yaw-rate derivatives of its gains (3 x 3 each), the conditions (5.83)-(5.85) with the
    Lyapunov rate, the r = 0 poles with the leak Lambda, and the PID design it was matched to (None when
    not matched).  :func:`~dpdesign.files.gainfile.law_from_gain_section` builds the law from it and
    checks it against the rest of the file."""

    control_law: str
    gain_law: str
    certification: str | None
    units: dict[str, Any]
    matrices: dict[str, np.ndarray]
    conditions: dict[str, Any] | None = None
    poles_r0_with_leak: Any = None
    match: dict[str, Any] | None = None

    @classmethod
    def of(cls, design: Any, control_law: str, gain_law: str, certification: str,
           units: dict[str, Any]) -> BacksteppingSection:
        """The section of a :class:`~dpdesign.control.backstepping.BacksteppingDesign`."""
        law, d = design.law, design.diagnostics
        return cls(control_law, gain_law, certification, dict(units),
                   {k: getattr(law, k) for k in BACKSTEPPING_MATRICES},
                   {k: d[k] for k in ("lambda_min_5_83", "lambda_min_5_84", "lambda_min_5_85", "lyapunov_rate_1_s")},
                   d["poles_r0"], d["match"])

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"control_law": self.control_law, "gain_law": self.gain_law, "certification": self.certification,
                "units": dict(self.units), **{k: mat(v) for k, v in self.matrices.items()},
                "conditions": self.conditions, "poles_r0_with_leak": self.poles_r0_with_leak, "match": self.match}

    @classmethod
    def from_node(cls, node: Node) -> BacksteppingSection:
        """The section read back: the law's parameters required (3 x 3), the derivatives where stated,
        the rest as written (validated, errors name the key)."""
        v = node.value if isinstance(node.value, dict) else {}
        required = ("Delta1", "Delta2", "C12", "C2", "Lambda", "D_L")
        mats = {k: node[k].matrix(3, 3) for k in BACKSTEPPING_MATRICES if k in required or node.has(k)}
        cert = v.get("certification")
        return cls(str(v.get("control_law", "")), str(v.get("gain_law", "")), None if cert is None else str(cert),
                   record(node["units"]) if node.has("units") else {}, mats,
                   record(node["conditions"]) if node.has("conditions") and v.get("conditions") is not None else None,
                   v.get("poles_r0_with_leak"),
                   record(node["match"]) if node.has("match") and v.get("match") is not None else None)


@dataclass(frozen=True)
class ClosedLoopSection:
    """``closed_loop``: the number of states of the closed loop at r = 0 (9 + n_a), their names and
    its poles (each written [real part, imaginary part])."""

    n_states: int
    states: tuple[str, ...]
    poles: tuple[complex, ...]

    @classmethod
    def of(cls, closed_loop: Any, poles: Any) -> ClosedLoopSection:
        """The section of a design's closed loop (:class:`~dpdesign.control.closedloop.ClosedLoop`)
        and its analysed poles."""
        return cls(closed_loop.n, tuple(closed_loop.state_names), tuple(complex(p) for p in poles))

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"n_states": self.n_states, "states": list(self.states),
                "poles": [[float(p.real), float(p.imag)] for p in self.poles]}

    @classmethod
    def from_node(cls, node: Node) -> ClosedLoopSection:
        """The section read back: ``n_states`` states, as many names and poles (validated, errors
        name the key)."""
        n = node["n_states"].integer(minimum=1, maximum=MAX_STATES)
        states = tuple(x.string() for x in node["states"].list(n, n))
        poles = tuple(complex(*p.vector(2)) for p in node["poles"].list(n, n))
        return cls(n, states, poles)


#: the numbers of a ``norms`` entry, in the order they are written after its input and output
NORM_NUMBERS = ("hinf", "hinf_lmi", "hinf_rel_diff", "hinf_peak_frequency_rad_s", "h2", "energy_to_peak")


@dataclass(frozen=True)
class NormEntry:
    """One channel of ``norms``: its input (disturbance) and output, the H-inf norm by the
    Hamiltonian and by the bounded-real LMI with their relative difference, the frequency of the
    H-inf peak (rad/s), the H2 norm and the energy-to-peak gain
    (:class:`~dpdesign.certify.norms.ChannelNorms`; None where a file does not state one)."""

    input: str
    output: str
    hinf: float | None = None
    hinf_lmi: float | None = None
    hinf_rel_diff: float | None = None
    hinf_peak_frequency_rad_s: float | None = None
    h2: float | None = None
    energy_to_peak: float | None = None

    @classmethod
    def of(cls, inp: str, out: str, cn: Any) -> NormEntry:
        """The entry of a channel from ``inp`` to ``out`` with its
        :class:`~dpdesign.certify.norms.ChannelNorms`."""
        return cls(inp, out, cn.hinf, cn.hinf_lmi, cn.hinf_rel_diff, cn.hinf_peak_rad_s, cn.h2, cn.energy_to_peak)

    def numbers(self) -> dict[str, float]:
        """The norms stated, by key (``hinf``, ``h2``, ...)."""
        return {k: v for k in NORM_NUMBERS if (v := getattr(self, k)) is not None}

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"input": self.input, "output": self.output, **{k: getattr(self, k) for k in NORM_NUMBERS}}

    @classmethod
    def from_node(cls, node: Node) -> NormEntry:
        """The entry read back: input and output names, each number where stated (not null; infinite
        allowed), validated, errors naming the key."""
        def number(key: str) -> float | None:
            return real(node[key]) if node.has(key) and node[key].value is not None else None

        return cls(node["input"].string(), node["output"].string(), *(number(k) for k in NORM_NUMBERS))


def norms_to_dict(norms: dict[str, NormEntry]) -> dict:
    """The ``norms`` mapping written to the gain file: each channel's label to its entry."""
    return {label: entry.to_dict() for label, entry in norms.items()}


def norms_from_node(node: Node) -> dict[str, NormEntry]:
    """The ``norms`` mapping read back (an empty or null one is no channels)."""
    if node.value in (None, {}):
        return {}
    return {label: NormEntry.from_node(entry) for label, entry in node.items()}


@dataclass(frozen=True)
class ProvenanceSection:
    """``provenance``: the spec the file was written from (path, SHA-256), the vessel spec (path,
    SHA-256), the dpdesign version, the solver of r_max with its version, and the versions of Python
    and the numerical packages (:func:`~dpdesign.files.serialise.software_versions`, by name).  A key
    a file does not state is None (``software`` then holds only the versions stated)."""

    spec: str | None = None
    spec_sha256: str | None = None
    vessel_spec: str | None = None
    vessel_sha256: str | None = None
    dpdesign_version: str | None = None
    solver: str | None = None
    solver_version: str | None = None
    software: dict[str, str] | None = None

    #: the keys before the software versions, in the order they are written
    KEYS = ("spec", "spec_sha256", "vessel_spec", "vessel_sha256", "dpdesign_version", "solver", "solver_version")

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {**{k: getattr(self, k) for k in self.KEYS}, **(self.software or {})}

    @classmethod
    def from_node(cls, node: Node) -> ProvenanceSection:
        """The section read back: each key where stated, as a string (a hand-written number is
        read as its text); every other key a software version (errors name the key)."""
        fields: dict[str, str | None] = {}
        for key, child in node.items():
            if isinstance(child.value, (dict, list)):
                raise child.fail("a string")
            fields[key] = None if child.value is None else str(child.value)
        software = {k: v for k, v in fields.items() if k not in cls.KEYS and v is not None}
        return cls(**{k: fields.get(k) for k in cls.KEYS}, software=software)


__all__ = ["BACKSTEPPING_MATRICES", "NORM_NUMBERS", "RMAX_KEYS", "BacksteppingSection", "ClosedLoopSection",
           "FilterSection", "GainsSection", "NormEntry", "ProvenanceSection", "RmaxSection", "VesselSection",
           "norms_from_node", "norms_to_dict"]
