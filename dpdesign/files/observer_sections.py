"""The sections of an observer gain file (``schema: dpdesign.observer-gains/1``): ``sensors`` (the
velocities and accelerations measured), ``sea_state`` (the JONSWAP sea the notches are tuned to),
``tuning`` (every channel's notch of (4.79)-(4.80) and the free gains of the critical-lf rule),
``free_gain_synthesis`` (the LMI synthesis of the free gains, Theorem 4.2),
``gains`` (the gain blocks of (4.79)-(4.80) and (4.109), or of (4.34) for the 4.3 observer),
``state_space`` (the linear observer at psi = 0, r = 0 with A = A_z of (4.90) and S_z of (4.91)),
``rmax`` (the Theorem 4.2 certificate: the bracket, its ends, P and its float64 check),
``consistent_observer`` (the 4.3 observer with its optional structured-P certificate) and
``provenance``; :class:`ObserverDocument` is the whole file.  ``vessel`` is the controller gain
file's :class:`~dpdesign.files.controller_sections.VesselSection`.

One schema per section for the writer and the reader, like the controller gain file's sections
(:mod:`dpdesign.files.controller_sections`): a frozen dataclass made from the computed result
(``of``), written by ``to_dict()`` and read back by ``from_node()`` (validated, errors naming the
key), so the two cannot drift.  The records another module defines (the structured-P verdict, the
loop design's search, a certificate's check, an LMI objective's own numbers) are stored as their
``as_dict()`` wrote them.  The reader accepts what earlier readers accepted: only ``name``,
``vessel``, ``state_space`` and ``rmax`` (its ``rad_s`` and ``certificate.P``) are required; a
section that is absent reads as None, one that is present is validated.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from dpdesign import __version__
from dpdesign.certify.bracket import BracketEnd, bracket_end_stated
from dpdesign.certify.rmax import RmaxResult
from dpdesign.control.observer_loop import LoopDesignResult
from dpdesign.core.solvers import solver_version
from dpdesign.core.validate import Node, display_path
from dpdesign.files.controller_sections import VesselSection
from dpdesign.files.gain_views import OBSERVER_GAINS_SCHEMA
from dpdesign.files.schema import real, record, strings
from dpdesign.files.serialise import plain
from dpdesign.observer.consistent import ConsistentObserver, StructuredPResult
from dpdesign.observer.linear import ObserverMatrices
from dpdesign.observer.synth import ObserverDesign

OBSERVER_LAW = ("x^' = T^T A T x^ + B tau + K(psi) y~ + K_f a_f, a_f' = T_f^-1 (-a_f + y~3) "
                "(thesis (4.76)-(4.80))")
#: the observer's ``kind`` (4.4) and the ``kind`` of its 4.3 companion
SIMPLIFIED_KIND = "simplified observer (thesis 4.4)"
CONSISTENT_KIND = "observer with consistent wave model (thesis 4.3)"
#: the degrees of freedom as ``sensors`` names them
DOFS = ("surge", "sway", "yaw")
#: what ``state_space.description`` says
STATE_SPACE_DESCRIPTION = ("linear observer at psi = 0, r = 0: z' = A z + B u, estimates = C z + D u; "
                           "A = A_z (4.90)")
#: the keys of ``rmax`` in the order they are written
OBSERVER_RMAX_KEYS = ("rad_s", "deg_s", "bracket_rad_s", "bracket_deg_s", "rtol", "upper_reason", "upper_end",
                      "frozen_rate_upper_bound_rad_s", "solver", "solver_version", "solves", "certificate")


def _given(node: Node, key: str) -> Node | None:
    """The child at ``key`` when the file states it (present and not null), else None."""
    return node[key] if node.has(key) and node[key].value is not None else None


def _text(node: Node, key: str) -> str | None:
    """The string at ``key`` when stated, else None."""
    child = _given(node, key)
    return None if child is None else child.string()


def stored_matrix(node: Node) -> np.ndarray:
    """A gain matrix as stored: a list of rows of numbers, ``[[], ...]`` (rows without columns)
    or ``[]`` (no rows)."""
    v = node.value
    if v == []:
        return np.zeros((0, 0))
    if isinstance(v, list) and v and all(r == [] for r in v):
        return np.zeros((len(v), 0))
    return node.matrix()


def _rows(a: Any) -> Any:
    """A matrix (or vector) as nested lists, as ``tolist()`` writes it (``[[], ...]`` kept)."""
    return np.asarray(a).tolist()


def _floats(node: Node) -> tuple[float, ...]:
    """A flat list of finite numbers (possibly empty)."""
    return tuple(float(x) for x in node.vector())


@dataclass(frozen=True)
class SensorsSection:
    """``sensors``: the body-fixed velocities and accelerations measured (``surge``, ``sway``,
    ``yaw``, in DOF order); the positions and heading are always measured."""

    velocity: tuple[str, ...]
    acceleration: tuple[str, ...]

    @classmethod
    def of(cls, sensors: Any) -> SensorsSection:
        """The section of a :class:`~dpdesign.observer.model.SensorConfig` (DOF indices)."""
        return cls(tuple(DOFS[i] for i in sensors.velocity), tuple(DOFS[i] for i in sensors.acceleration))

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"velocity": list(self.velocity), "acceleration": list(self.acceleration)}

    @classmethod
    def from_node(cls, node: Node) -> SensorsSection:
        """The section read back (validated, errors name the key)."""
        def dofs(key: str) -> tuple[str, ...]:
            return tuple(x.string(DOFS) for x in node[key].list())

        return cls(dofs("velocity"), dofs("acceleration"))


@dataclass(frozen=True)
class SeaStateSection:
    """``sea_state``: the sea the wave models are tuned to: a JONSWAP spectrum of peak period T_p (s),
    significant height H_s (m) and peak enhancement gamma, its peak frequency omega_0 (rad/s), the
    damping of the second-order wave model fitted to it and the H_s that model gives back (m)."""

    spectrum: str
    peak_period_s: float
    significant_height_m: float
    gamma: float
    omega0_rad_s: float
    fitted_zeta: float
    hs_check_m: float

    @classmethod
    def of(cls, sea: Any) -> SeaStateSection:
        """The section of an observer spec's sea state."""
        return cls("jonswap", sea.peak_period_s, sea.significant_height_m, sea.gamma, sea.omega0_rad_s, sea.zeta,
                   sea.hs_check_m)

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"spectrum": self.spectrum, "peak_period_s": self.peak_period_s,
                "significant_height_m": self.significant_height_m, "gamma": self.gamma,
                "omega0_rad_s": self.omega0_rad_s, "fitted_zeta": self.fitted_zeta, "hs_check_m": self.hs_check_m}

    @classmethod
    def from_node(cls, node: Node) -> SeaStateSection:
        """The section read back (validated, errors name the key)."""
        return cls(node["spectrum"].string(), node["peak_period_s"].number(positive=True, units="s"),
                   node["significant_height_m"].number(nonnegative=True, units="m"), node["gamma"].number(),
                   node["omega0_rad_s"].number(positive=True, units="rad/s"), node["fitted_zeta"].number(),
                   node["hs_check_m"].number(nonnegative=True, units="m"))


@dataclass(frozen=True)
class NotchEntry:
    """One channel of ``tuning.position`` / ``velocity`` / ``acceleration``: the notch of (4.79) at
    omega_0 (rad/s) with damping zeta and depth delta, its roll-off omega_c (rad/s), the order of the
    channel's wave model, the low-frequency pole (rad/s) and gain k_lf, and the DC gain realised."""

    omega0_rad_s: float
    zeta: float
    delta: float
    omega_c_rad_s: float
    order: int
    lf_pole_rad_s: float
    k_lf: float
    dc_gain: float

    @classmethod
    def of(cls, d: Any) -> NotchEntry:
        """The entry of a :class:`~dpdesign.observer.tuning.ChannelDesign`."""
        return cls(d.omega0_rad_s, d.zeta, d.delta, d.omega_c_rad_s, 2 * d.p, d.lf_pole, d.k_lf, d.dc_gain)

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"omega0_rad_s": self.omega0_rad_s, "zeta": self.zeta, "delta": self.delta,
                "omega_c_rad_s": self.omega_c_rad_s, "order": self.order, "lf_pole_rad_s": self.lf_pole_rad_s,
                "k_lf": self.k_lf, "dc_gain": self.dc_gain}

    @classmethod
    def from_node(cls, node: Node) -> NotchEntry:
        """The entry read back (validated, errors name the key)."""
        return cls(node["omega0_rad_s"].number(nonnegative=True, units="rad/s"), node["zeta"].number(),
                   node["delta"].number(), node["omega_c_rad_s"].number(units="rad/s"),
                   node["order"].integer(minimum=0), node["lf_pole_rad_s"].number(units="rad/s"),
                   node["k_lf"].number(), node["dc_gain"].number())


@dataclass(frozen=True)
class FreeGainEntry:
    """One DOF of ``tuning.free_gains``: the rule that set it, the bias pole omega_b (rad/s), the
    velocity-from-position gain k_v (K61_ii) and the bias gain k_b (K31_ii)."""

    rule: str
    omega_b_rad_s: float
    k_v: float
    k_b: float

    @classmethod
    def of(cls, f: Any) -> FreeGainEntry:
        """The entry of a :class:`~dpdesign.observer.tuning.FreeGainDesign` (critical-lf rule)."""
        return cls("critical-lf", f.omega_b_rad_s, f.k_v, f.k_b)

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"rule": self.rule, "omega_b_rad_s": self.omega_b_rad_s, "k_v": self.k_v, "k_b": self.k_b}

    @classmethod
    def from_node(cls, node: Node) -> FreeGainEntry:
        """The entry read back (validated, errors name the key)."""
        return cls(node["rule"].string(), node["omega_b_rad_s"].number(units="rad/s"), node["k_v"].number(),
                   node["k_b"].number())


@dataclass(frozen=True)
class TuningSection:
    """``tuning``: the notch of every position, velocity and acceleration channel
    (:class:`NotchEntry`), the acceleration weights K_f of (4.80) (one per measured acceleration)
    and the free gains of each DOF (:class:`FreeGainEntry`)."""

    position: tuple[NotchEntry, ...]
    velocity: tuple[NotchEntry, ...]
    acceleration: tuple[NotchEntry, ...]
    acceleration_weight: tuple[float, ...]
    free_gains: tuple[FreeGainEntry, ...]

    @classmethod
    def of(cls, tuning: Any) -> TuningSection:
        """The section of a :class:`~dpdesign.observer.tuning.SimplifiedTuning`."""
        return cls(tuple(map(NotchEntry.of, tuning.position)), tuple(map(NotchEntry.of, tuning.velocity)),
                   tuple(map(NotchEntry.of, tuning.acceleration)),
                   tuple(float(w) for w in np.asarray(tuning.weights).ravel()),
                   tuple(map(FreeGainEntry.of, tuning.free)))

    @property
    def position_delta_zeta(self) -> float:
        """delta zeta of the first position notch (its width), nan without one."""
        return self.position[0].delta * self.position[0].zeta if self.position else float("nan")

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"position": [e.to_dict() for e in self.position], "velocity": [e.to_dict() for e in self.velocity],
                "acceleration": [e.to_dict() for e in self.acceleration],
                "acceleration_weight": list(self.acceleration_weight),
                "free_gains": [f.to_dict() for f in self.free_gains]}

    @classmethod
    def from_node(cls, node: Node) -> TuningSection:
        """The section read back (validated, errors name the key)."""
        def notches(key: str) -> tuple[NotchEntry, ...]:
            return tuple(NotchEntry.from_node(e) for e in node[key].list())

        return cls(notches("position"), notches("velocity"), notches("acceleration"),
                   _floats(node["acceleration_weight"]),
                   tuple(FreeGainEntry.from_node(f) for f in node["free_gains"].list()))


@dataclass(frozen=True)
class GainMatricesSection:
    """``gains`` (and ``consistent_observer.gains``): the observer's gain blocks by name, in the order
    written: K11, K21, K31, K42, K53, K61, K62, Ka and Tf_inv of (4.79)-(4.80) and (4.109) for the
    simplified observer (:class:`~dpdesign.observer.model.SimplifiedGains`), K11 ... K43 of (4.34)
    for the 4.3 observer.  A block without rows is stored ``[]``, one without columns ``[[], ...]``."""

    matrices: dict[str, np.ndarray]

    @classmethod
    def of(cls, gains: Any) -> GainMatricesSection:
        """The section of a gains dataclass (every field a matrix)."""
        return cls({k: np.asarray(getattr(gains, k)) for k in gains.__dataclass_fields__})

    @property
    def Ka(self) -> np.ndarray:
        """K_f of (4.80) (3 x n_y3; empty without measured accelerations or in a file without it)."""
        return self.matrices.get("Ka", np.zeros((0, 0)))

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {k: _rows(v) for k, v in self.matrices.items()}

    @classmethod
    def from_node(cls, node: Node) -> GainMatricesSection:
        """The section read back: every value a stored matrix (validated, errors name the key)."""
        return cls({k: stored_matrix(v) for k, v in node.items()})


@dataclass(frozen=True)
class StateSpaceSection:
    """``state_space``: the linear observer at psi = 0, r = 0, z' = A z + B u, estimates = C z + D u,
    from u = [y1, y2, y3, tau] (``inputs``) to [eta^, nu^, nu^', b^] (``outputs``), with the names of
    its states z (empty when the file names none), A = A_z of (4.90) (n x n) and S_z of (4.91)."""

    description: str | None
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    S_z: np.ndarray

    @classmethod
    def of(cls, system: Any) -> StateSpaceSection:
        """The section of an :class:`~dpdesign.observer.model.ObserverSystem`."""
        return cls(STATE_SPACE_DESCRIPTION, tuple(system.states), tuple(system.inputs), tuple(system.outputs),
                   system.A, system.B, system.C, system.D, system.S_z)

    def matrices(self, name: str) -> ObserverMatrices:
        """The observer as :class:`~dpdesign.observer.linear.ObserverMatrices` named ``name``."""
        return ObserverMatrices(self.A, self.B, self.C, self.D, self.S_z, self.inputs, self.outputs, name)

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"description": self.description, "states": list(self.states), "inputs": list(self.inputs),
                "outputs": list(self.outputs), "A": _rows(self.A), "B": _rows(self.B), "C": _rows(self.C),
                "D": _rows(self.D), "S_z": _rows(self.S_z)}

    @classmethod
    def from_node(cls, node: Node) -> StateSpaceSection:
        """The section read back: A square (n x n), S_z n x n, B n x inputs, C outputs x n, D outputs x
        inputs, ``states`` (when stated) n names (validated, errors name the key)."""
        A = node["A"].matrix()
        n = A.shape[0]
        if A.shape != (n, n):
            raise node["A"].fail("a square matrix", f"shape {A.shape}")
        S_z = node["S_z"].matrix(n, n)
        ins, outs = strings(node["inputs"]), strings(node["outputs"])
        states = tuple(x.string() for x in node["states"].list(n, n)) if node.has("states") else ()
        return cls(_text(node, "description"), states, ins, outs, A, node["B"].matrix(n, len(ins)),
                   node["C"].matrix(len(outs), n), node["D"].matrix(len(outs), len(ins)), S_z)


@dataclass(frozen=True)
class ObserverRmaxSection:
    """``rmax``: the certified yaw-rate bound of Theorem 4.2: r_max (rad/s; deg/s), the bisection
    bracket and its tolerance, why and how its upper end ended, the frozen-rate upper bound (None when
    infinite), the solver, the number of solves and the certificate (P, n x n, and its float64 check
    at r_max, as :class:`~dpdesign.certify.rmax.CertificateCheck` writes it).  r_max and P are
    required (the pipeline re-verifies them); the rest is None where a file does not state it."""

    rad_s: float
    P: np.ndarray
    deg_s: float | None = None
    bracket_rad_s: tuple[float, float] | None = None
    bracket_deg_s: tuple[float, float] | None = None
    rtol: float | None = None
    upper_reason: str | None = None
    upper_end: str | None = None
    frozen_rate_upper_bound_rad_s: float | None = None
    solver: str | None = None
    solver_version: str | None = None
    solves: int | None = None
    check: dict[str, Any] | None = None

    @classmethod
    def of(cls, r: RmaxResult) -> ObserverRmaxSection:
        """The section of a Theorem 4.2 result."""
        return cls(r.rmax_rad_s, r.P, r.rmax_deg_s, (r.rmax_rad_s, r.upper_rad_s), (r.rmax_deg_s, r.upper_deg_s),
                   r.rtol, r.upper_reason, r.upper_end.value,
                   None if not np.isfinite(r.frozen_bound_rad_s) else r.frozen_bound_rad_s,
                   r.solver, r.solver_version, r.solves, plain(r.check.as_dict()))

    @property
    def upper_deg_s(self) -> float | None:
        """The upper end of the bracket the file states (deg/s), None when it states none."""
        return None if self.bracket_deg_s is None else self.bracket_deg_s[1]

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
                "rtol": self.rtol, "upper_reason": self.upper_reason, "upper_end": self.upper_end,
                "frozen_rate_upper_bound_rad_s": self.frozen_rate_upper_bound_rad_s, "solver": self.solver,
                "solver_version": self.solver_version, "solves": self.solves,
                "certificate": {"P": _rows(self.P), "check": self.check}}

    @classmethod
    def from_node(cls, node: Node, n: int) -> ObserverRmaxSection:
        """The section read back for an observer of ``n`` states: ``rad_s`` (non-negative) and
        ``certificate.P`` (n x n) required, every other key where the file states it (not null),
        ``rtol`` in [1e-6, 0.1] (validated, errors name the key)."""
        def number(key: str) -> float | None:
            child = _given(node, key)
            return None if child is None else real(child)

        def pair(key: str) -> tuple[float, float] | None:
            child = _given(node, key)
            if child is None:
                return None
            lo, hi = (real(x) for x in child.list(2, 2))
            return lo, hi

        cert = node["certificate"]
        P = cert["P"].matrix(n, n)
        rtol, solves, check = _given(node, "rtol"), _given(node, "solves"), _given(cert, "check")
        return cls(node["rad_s"].number(nonnegative=True, units="rad/s"), P, number("deg_s"), pair("bracket_rad_s"),
                   pair("bracket_deg_s"), None if rtol is None else rtol.number(minimum=1e-6, maximum=0.1),
                   _text(node, "upper_reason"), _text(node, "upper_end"), number("frozen_rate_upper_bound_rad_s"),
                   _text(node, "solver"), _text(node, "solver_version"),
                   None if solves is None else solves.integer(minimum=0), None if check is None else record(check))


@dataclass(frozen=True)
class StructuredPSection:
    """``consistent_observer.structured_P``: the 4.3 structured-P certificate as
    :class:`~dpdesign.observer.consistent.StructuredPResult` writes its verdict (status,
    classification, the rates, the float64 check, the solver) followed by its P (None when no P
    was found)."""

    verdict: dict[str, Any]
    P: np.ndarray | None = None

    @classmethod
    def of(cls, struct: StructuredPResult) -> StructuredPSection:
        """The section of a structured-P result."""
        return cls(plain(struct.as_dict()), struct.P)

    @property
    def status(self) -> str | None:
        """The certification status (:class:`~dpdesign.core.solvers.Certification` value) as written."""
        s = self.verdict.get("status")
        return None if s is None else str(s)

    @property
    def classification(self) -> str | None:
        """What the certificate proves (its classification) as written, None when none."""
        c = self.verdict.get("classification")
        return None if c is None else str(c)

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {**self.verdict, "P": None if self.P is None else _rows(self.P)}

    @classmethod
    def from_node(cls, node: Node) -> StructuredPSection:
        """The section read back: the verdict as written, P (square) where stated."""
        verdict = record(node)
        verdict.pop("P", None)
        for key in ("status", "classification"):
            if key in verdict and verdict[key] is not None:
                node[key].string()
        P = _given(node, "P")
        return cls(verdict, None if P is None else P.matrix())


@dataclass(frozen=True)
class ConsistentObserverSection:
    """``consistent_observer``: the observer with a consistent wave model (thesis 4.3) designed with
    the simplified one: its kind, its gain blocks of (4.34) (:class:`GainMatricesSection`), 1/T_b per
    DOF and its structured-P certificate (None when not sought)."""

    kind: str | None
    gains: GainMatricesSection
    bias_time_constant_inverse_1_s: tuple[float, ...]
    structured_P: StructuredPSection | None = None

    @classmethod
    def of(cls, cons: ConsistentObserver, struct: StructuredPResult | None) -> ConsistentObserverSection:
        """The section of a 4.3 observer and its structured-P result."""
        return cls(CONSISTENT_KIND, GainMatricesSection.of(cons.gains),
                   tuple(float(x) for x in np.asarray(cons.Tb_inv).ravel()),
                   None if struct is None else StructuredPSection.of(struct))

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"kind": self.kind, "gains": self.gains.to_dict(),
                "bias_time_constant_inverse_1_s": list(self.bias_time_constant_inverse_1_s),
                "structured_P": None if self.structured_P is None else self.structured_P.to_dict()}

    @classmethod
    def from_node(cls, node: Node) -> ConsistentObserverSection:
        """The section read back (validated, errors name the key); gains and 1/T_b where stated."""
        sp = _given(node, "structured_P")
        gains = _given(node, "gains")
        tb = _given(node, "bias_time_constant_inverse_1_s")
        return cls(_text(node, "kind"),
                   GainMatricesSection({}) if gains is None else GainMatricesSection.from_node(gains),
                   () if tb is None else _floats(tb), None if sp is None else StructuredPSection.from_node(sp))


@dataclass(frozen=True)
class GainStepEntry:
    """One gain step of ``free_gain_synthesis.steps``: the objective before and after it, the free
    gains it reached (k_b of North/East and yaw, k_v of surge, sway, yaw), the solver and its
    status, the float64 re-check (as written), whether its gains were kept, the value its point
    proves at its gains (None when it proves none) and the solver attempts (as written)."""

    value_before: float
    value_after: float
    k_b: tuple[float, ...]
    k_v: tuple[float, ...]
    solver: str | None
    status: str
    check: dict[str, Any] | None
    accepted: bool = True
    proposed: float | None = None
    attempts: tuple[Any, ...] = ()

    @classmethod
    def of(cls, s: Any) -> GainStepEntry:
        """The entry of a :class:`~dpdesign.observer.lmi_gains.LmiStep`."""
        return cls(s.value_before, s.value_after, tuple(s.k_b), tuple(s.k_v), s.solver, s.status, s.check,
                   s.accepted, None if not np.isfinite(s.proposed) else s.proposed, tuple(s.attempts))

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"value_before": self.value_before, "value_after": self.value_after, "k_b": list(self.k_b),
                "k_v": list(self.k_v), "solver": self.solver, "status": self.status, "check": self.check,
                "accepted": self.accepted, "proposed": self.proposed, "attempts": list(self.attempts)}

    @classmethod
    def from_node(cls, node: Node) -> GainStepEntry:
        """The entry read back (validated, errors name the key); ``accepted`` true and no attempts
        where not stated."""
        check, proposed, attempts = _given(node, "check"), _given(node, "proposed"), _given(node, "attempts")
        accepted = _given(node, "accepted")
        return cls(real(node["value_before"]), real(node["value_after"]), tuple(real(x) for x in node["k_b"].list()),
                   tuple(real(x) for x in node["k_v"].list()), _text(node, "solver"), node["status"].string(),
                   None if check is None else record(check), True if accepted is None else accepted.boolean(),
                   None if proposed is None else real(proposed),
                   () if attempts is None else tuple(x.value for x in attempts.list()))


@dataclass(frozen=True)
class FreeGainSynthesisSection:
    """``free_gain_synthesis``: the LMI synthesis of the observer's free gains (Theorem 4.2,
    :mod:`dpdesign.observer.lmi_gains`): the rule (``lmi``), the objective optimised (rmax, decay or
    noise) with its units, how the alternation ended, the objective by pole placement and at the
    gains kept, those gains (k_b, k_v), a note, the certificate of the last accepted gain step (P and
    its float64 check, as written; None without one), every gain step (:class:`GainStepEntry`), the
    time taken and, for some objectives, their own numbers (``details``: for noise the decay rate
    kept, the channels with their gains and bounded-real certificates; as written)."""

    objective: str
    outcome: str
    units: str
    pole_placement_value: float
    value: float
    k_b: tuple[float, ...]
    k_v: tuple[float, ...]
    steps: tuple[GainStepEntry, ...]
    rule: str = "lmi"
    note: str | None = ""
    certificate_P: np.ndarray | None = None
    certificate_check: dict[str, Any] | None = None
    elapsed_s: float | None = None
    details: dict[str, Any] | None = None

    @classmethod
    def of(cls, lmi: Any) -> FreeGainSynthesisSection:
        """The section of a :class:`~dpdesign.observer.lmi_gains.LmiGainResult`."""
        g = lmi.gains
        return cls(lmi.objective.value, lmi.outcome.value, lmi.units, lmi.start_value, lmi.value,
                   (float(g.K31[0, 0]), float(g.K31[2, 2])), tuple(np.diag(g.K61).tolist()),
                   tuple(GainStepEntry.of(s) for s in lmi.steps), "lmi", lmi.note, lmi.P_gain_step,
                   None if lmi.P_gain_step is None else plain(lmi.gain_step_check), lmi.elapsed_s,
                   plain(lmi.extra) if lmi.extra else None)

    @property
    def has_certificate(self) -> bool:
        """The file stores a gain-step certificate (``gain_step_certificate`` not null)."""
        return self.certificate_P is not None

    def to_dict(self) -> dict:
        """The mapping written to the gain file (``details`` only when there are some)."""
        cert = None if self.certificate_P is None else {"P": _rows(self.certificate_P), "check": self.certificate_check}
        return {"rule": self.rule, "objective": self.objective, "outcome": self.outcome, "units": self.units,
                "pole_placement_value": self.pole_placement_value, "value": self.value, "k_b": list(self.k_b),
                "k_v": list(self.k_v), "note": self.note, "gain_step_certificate": cert,
                "steps": [s.to_dict() for s in self.steps], "elapsed_s": self.elapsed_s,
                **({"details": self.details} if self.details else {})}

    @classmethod
    def from_node(cls, node: Node) -> FreeGainSynthesisSection:
        """The section read back (validated, errors name the key); the certificate's P is checked
        against the observer's states by :func:`~dpdesign.files.observer_gains.stored_gain_step`."""
        cert, details = _given(node, "gain_step_certificate"), _given(node, "details")
        elapsed = _given(node, "elapsed_s")
        check = None if cert is None else _given(cert, "check")
        note = node["note"].value if node.has("note") else ""
        return cls(node["objective"].string(), node["outcome"].string(), node["units"].string(),
                   real(node["pole_placement_value"]), real(node["value"]),
                   tuple(real(x) for x in node["k_b"].list()), tuple(real(x) for x in node["k_v"].list()),
                   tuple(GainStepEntry.from_node(s) for s in node["steps"].list()),
                   node["rule"].string() if node.has("rule") else "lmi", None if note is None else str(note),
                   None if cert is None else cert["P"].matrix(),
                   None if check is None else record(check),
                   None if elapsed is None else real(elapsed), None if details is None else record(details))


@dataclass(frozen=True)
class ObserverProvenanceSection:
    """``provenance``: the spec the file was written from (path and SHA-256), its vessel spec, the
    dpdesign version and the cvxpy and Clarabel versions (None where a file does not state one)."""

    spec: str | None = None
    spec_sha256: str | None = None
    vessel_spec: str | None = None
    dpdesign_version: str | None = None
    cvxpy: str | None = None
    clarabel: str | None = None

    @classmethod
    def of(cls, spec: Any) -> ObserverProvenanceSection:
        """The section of an observer spec, with the versions of this installation."""
        return cls(display_path(spec.path), spec.sha256, display_path(spec.vessel.source), __version__,
                   solver_version("cvxpy"), solver_version("CLARABEL"))

    def to_dict(self) -> dict:
        """The mapping written to the gain file."""
        return {"spec": self.spec, "spec_sha256": self.spec_sha256, "vessel_spec": self.vessel_spec,
                "dpdesign_version": self.dpdesign_version, "cvxpy": self.cvxpy, "clarabel": self.clarabel}

    @classmethod
    def from_node(cls, node: Node) -> ObserverProvenanceSection:
        """The section read back: each key where stated, as a string (errors name the key)."""
        if not isinstance(node.value, dict):
            raise node.fail("a mapping")

        def text(key: str) -> str | None:
            v = node.value.get(key)
            return None if v is None else str(v)

        return cls(text("spec"), text("spec_sha256"), text("vessel_spec"), text("dpdesign_version"), text("cvxpy"),
                   text("clarabel"))


@dataclass(frozen=True)
class ObserverDocument:
    """A whole observer gain file, section by section, in the order written: its name, kind,
    description and law, ``vessel`` (the design model M, D, G and the yaw-rate limit), ``sensors``,
    1/T_b per DOF (``bias_time_constant_inverse_1_s``), ``sea_state``, ``tuning``, ``method`` (how the
    gains were made), ``free_gain_synthesis`` (the LMI synthesis record of
    :class:`FreeGainSynthesisSection`, None by the critical-lf rule), ``gains``,
    ``state_space``, ``rmax``, ``consistent_observer``, ``provenance`` and, for an observer chosen for
    the loop, ``loop_design`` (the record of
    :class:`~dpdesign.control.observer_loop.LoopDesignResult`: targets, box, every explored point,
    the trade-off sweep).  A section a file does not state is None."""

    name: str
    vessel: VesselSection
    state_space: StateSpaceSection
    rmax: ObserverRmaxSection
    kind: str | None = SIMPLIFIED_KIND
    description: str | None = None
    observer_law: str | None = OBSERVER_LAW
    sensors: SensorsSection | None = None
    bias_time_constant_inverse_1_s: tuple[float, ...] | None = None
    sea_state: SeaStateSection | None = None
    tuning: TuningSection | None = None
    method: str | None = None
    free_gain_synthesis: FreeGainSynthesisSection | None = None
    gains: GainMatricesSection | None = None
    consistent_observer: ConsistentObserverSection | None = None
    provenance: ObserverProvenanceSection | None = None
    loop_design: dict[str, Any] | None = None

    @classmethod
    def of(cls, design: ObserverDesign, rmax: RmaxResult, cons: ConsistentObserver | None,
           struct: StructuredPResult | None) -> ObserverDocument:
        """The document of an observer design with its Theorem 4.2 certificate and, optionally, its
        4.3 companion and that companion's structured-P result."""
        spec, tun = design.spec, design.tuning
        return cls(
            name=spec.name, vessel=VesselSection.of(spec.vessel), state_space=StateSpaceSection.of(design.system),
            rmax=ObserverRmaxSection.of(rmax), description=spec.description,
            sensors=SensorsSection.of(spec.sensors),
            bias_time_constant_inverse_1_s=tuple(float(x) for x in np.asarray(spec.Tb_inv).ravel()),
            sea_state=None if spec.sea_state is None else SeaStateSection.of(spec.sea_state),
            tuning=TuningSection.of(tun), method=design.method,
            free_gain_synthesis=None if design.lmi is None else FreeGainSynthesisSection.of(design.lmi),
            gains=GainMatricesSection.of(tun.gains),
            consistent_observer=None if cons is None else ConsistentObserverSection.of(cons, struct),
            provenance=ObserverProvenanceSection.of(spec))

    @classmethod
    def of_loop(cls, res: LoopDesignResult) -> ObserverDocument:
        """The document of an observer chosen for the loop (:mod:`dpdesign.control.observer_loop`):
        the observer's document at the chosen point, its ``method`` naming the method, its description
        the loop spec's, with the method's record under ``loop_design``."""
        if res.design is None or res.rmax is None:
            raise ValueError("a loop design without a certified observer has no gain file")
        method = ("pole placement 4.4.3 with the free tuning parameters chosen for the loop: "
                  "grid + compass search, cost max in-loop ||w1 -> x||_inf over "
                  + ", ".join(g.name for g in res.spec.laws) + " (dpdesign.control.observer_loop)")
        return replace(cls.of(res.design, res.rmax, None, None), method=method, description=res.spec.description,
                       loop_design=plain(res.as_dict()))

    def to_dict(self) -> dict:
        """The mapping written to the gain file (``loop_design`` only when there is one)."""
        doc = {
            "schema": OBSERVER_GAINS_SCHEMA, "name": self.name, "kind": self.kind, "description": self.description,
            "observer_law": self.observer_law, "vessel": self.vessel.to_dict(),
            "sensors": None if self.sensors is None else self.sensors.to_dict(),
            "bias_time_constant_inverse_1_s": (None if self.bias_time_constant_inverse_1_s is None
                                               else list(self.bias_time_constant_inverse_1_s)),
            "sea_state": None if self.sea_state is None else self.sea_state.to_dict(),
            "tuning": None if self.tuning is None else self.tuning.to_dict(),
            "method": self.method,
            "free_gain_synthesis": None if self.free_gain_synthesis is None else self.free_gain_synthesis.to_dict(),
            "gains": None if self.gains is None else self.gains.to_dict(),
            "state_space": self.state_space.to_dict(), "rmax": self.rmax.to_dict(),
            "consistent_observer": None if self.consistent_observer is None else self.consistent_observer.to_dict(),
            "provenance": None if self.provenance is None else self.provenance.to_dict()}
        if self.loop_design is not None:
            doc["loop_design"] = self.loop_design
        return plain(doc)

    @classmethod
    def from_node(cls, root: Node) -> ObserverDocument:
        """The document read back from its root (the schema checked by the caller): ``name``,
        ``vessel``, ``state_space`` and ``rmax`` required, every other section where stated
        (validated, errors name the key path)."""
        ss = StateSpaceSection.from_node(root["state_space"])

        def section(key: str, read):
            child = _given(root, key)
            return None if child is None else read(child)

        return cls(
            name=root["name"].string(), vessel=VesselSection.from_node(root["vessel"]), state_space=ss,
            rmax=ObserverRmaxSection.from_node(root["rmax"], ss.A.shape[0]),
            kind=_text(root, "kind"), description=_text(root, "description"),
            observer_law=_text(root, "observer_law"), sensors=section("sensors", SensorsSection.from_node),
            bias_time_constant_inverse_1_s=section("bias_time_constant_inverse_1_s", _floats),
            sea_state=section("sea_state", SeaStateSection.from_node),
            tuning=section("tuning", TuningSection.from_node),
            method=_text(root, "method"),
            free_gain_synthesis=section("free_gain_synthesis", FreeGainSynthesisSection.from_node),
            gains=section("gains", GainMatricesSection.from_node),
            consistent_observer=section("consistent_observer", ConsistentObserverSection.from_node),
            provenance=section("provenance", ObserverProvenanceSection.from_node),
            loop_design=section("loop_design", record))

    @property
    def structured_P(self) -> StructuredPSection | None:
        """The 4.3 structured-P certificate (``consistent_observer.structured_P``), None without one."""
        return None if self.consistent_observer is None else self.consistent_observer.structured_P


__all__ = ["CONSISTENT_KIND", "DOFS", "OBSERVER_LAW", "OBSERVER_RMAX_KEYS", "SIMPLIFIED_KIND",
           "STATE_SPACE_DESCRIPTION", "ConsistentObserverSection", "FreeGainEntry", "FreeGainSynthesisSection",
           "GainMatricesSection", "GainStepEntry", "NotchEntry", "ObserverDocument", "ObserverProvenanceSection",
           "ObserverRmaxSection", "SeaStateSection", "SensorsSection", "StateSpaceSection", "StructuredPSection",
           "TuningSection", "stored_matrix"]
