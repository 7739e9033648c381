"""Observer gain files, ``schema: dpdesign.observer-gains/1``.

Self-contained like the controller gain files (:mod:`dpdesign.files.gainfile`): the
gains of (4.79)-(4.80) and (4.109), the linear observer at psi = 0, r = 0 as a
state-space system from [y1, y2, y3, tau] to [eta^, nu^, nu^', b^] with named
inputs and outputs (its A is A_z of (4.90), with S_z of (4.91)), the certified
observer r_max of Theorem 4.2 with its certificate P, the optional 4.3
structured-P certificate, and provenance.  The writer (:func:`observer_document`) and the reader
(:func:`observer_gain_file`) share one schema per section (:mod:`dpdesign.files.observer_sections`,
:class:`~dpdesign.files.observer_sections.ObserverDocument`).  Written atomically; the reader returns the stored
certificates as data (:class:`ObserverGainFile`, :func:`stored_gain_step`), which the pipeline
re-verifies in float64 (:mod:`dpdesign.pipeline.gains`).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dpdesign.certify.rmax import DEFAULT_RTOL, RmaxResult
from dpdesign.control.observer_loop import LoopDesignResult
from dpdesign.core.errors import GainFileError
from dpdesign.core.solvers import Certification
from dpdesign.core.validate import Loaded, Node, expect_schema, load_yaml
from dpdesign.files.gain_views import (
    OBSERVER_GAINS_SCHEMA,
    GainFileKind,
    comparable_document,
)
from dpdesign.files.observer_sections import OBSERVER_LAW, FreeGainSynthesisSection, ObserverDocument
from dpdesign.files.schema import real, record, strings
from dpdesign.observer.consistent import ConsistentObserver, StructuredPResult
from dpdesign.observer.linear import ObserverMatrices
from dpdesign.observer.synth import ObserverDesign

__all__ = ["OBSERVER_GAINS_SCHEMA", "OBSERVER_LAW", "BoundedRealChannel", "GainStepObjective", "LoopTradeoff",
           "ObserverGainFile", "StoredGainStep", "StoredObserverRmax", "load_observer_gain_file",
           "loop_observer_document", "loop_tradeoff", "observer_document", "observer_gain_file", "stored_gain_step"]


def observer_document(design: ObserverDesign, rmax: RmaxResult, cons: ConsistentObserver | None,
                      struct: StructuredPResult | None) -> dict:
    """The observer gain-file mapping (no I/O): :meth:`ObserverDocument.of` written."""
    return ObserverDocument.of(design, rmax, cons, struct).to_dict()


def loop_observer_document(res: LoopDesignResult) -> dict:
    """The gain-file mapping of an observer chosen for the loop (:mod:`dpdesign.control.observer_loop`):
    :meth:`ObserverDocument.of_loop` written (the observer's document at the chosen point with the
    method's record under ``loop_design`` and ``method`` naming it)."""
    return ObserverDocument.of_loop(res).to_dict()


@dataclass(frozen=True)
class LoopTradeoff:
    """What a ``loop_design`` observer's method explored (the gain file's ``loop_design``, read,
    not re-run): the trade-off sweep of the position notch width and every explored point."""

    outcome: str
    controllers: tuple[str, ...]
    targets: dict
    chosen: dict
    tau1_peaks: dict
    #: the sweep: (delta zeta, certified r_max deg/s or nan, max in-loop w1 -> x peak m/N, status)
    sweep: tuple[tuple[float, float, float, str], ...]
    #: every explored point: (LF gain, max in-loop w1 -> x peak, feasible)
    explored: tuple[tuple[float, float, bool], ...]
    statuses: dict[str, int]
    chosen_delta_zeta: float


def loop_tradeoff(node: Node, position_delta_zeta: float) -> LoopTradeoff:
    """The :class:`LoopTradeoff` of a ``loop_design`` section (validated, errors name the key);
    ``position_delta_zeta`` is the file's first position notch width (``tuning.position``), the
    width of a point whose parameters do not state one."""
    def stated(p: Node, key: str) -> float:   # nan when null or absent (not finite: not written)
        return real(p[key]) if p.has(key) and p[key].value is not None else float("nan")

    def delta_zeta(p: Node) -> float:
        params = p["params"]
        return real(params["position_delta_zeta"]) if params.has("position_delta_zeta") else position_delta_zeta

    sweep = tuple((delta_zeta(p), stated(p, "rmax_deg_s"), stated(p, "cost"), p["status"].string())
                  for p in node["tradeoff"].list())
    explored_nodes = node["explored"].list()
    explored = tuple((stated(p, "lf_gain"), stated(p, "cost"), p["status"].string() == "feasible")
                     for p in explored_nodes)
    statuses: dict[str, int] = {}
    for p in explored_nodes:
        statuses[p["status"].string()] = statuses.get(p["status"].string(), 0) + 1
    chosen = node["chosen"] if node.has("chosen") and node["chosen"].value else None
    names = node["controller_names"] if node.has("controller_names") and node["controller_names"].value else None
    peaks = node["tau1_peaks"] if node.has("tau1_peaks") and node["tau1_peaks"].value else None
    return LoopTradeoff(node["outcome"].string(), () if names is None else strings(names), record(node["targets"]),
                        {} if chosen is None else record(chosen), {} if peaks is None else record(peaks), sweep,
                        explored, statuses, position_delta_zeta if chosen is None else delta_zeta(chosen))


@dataclass(frozen=True)
class StoredObserverRmax:
    """The ``rmax`` mapping of an observer gain file: the certified rate and its certificate P
    (data to re-verify, :func:`dpdesign.pipeline.inputs.verify_observer_gains`), the bracket as stated
    (``deg_s``, the upper end of ``bracket_deg_s``, ``upper_end``; None where the file states none) and
    the float64 check the file states (``certificate.check``)."""

    rad_s: float
    P: np.ndarray
    deg_s: float | None = None
    upper_deg_s: float | None = None
    upper_end: str = ""
    stated_rtol: float = DEFAULT_RTOL
    stated_check: dict | None = None


@dataclass(frozen=True)
class ObserverGainFile:
    """A validated observer gain file: its linear observer, the design model (M, D, G) it was
    made for, the vessel's yaw-rate limit, the r_max bracket tolerance, the stored r_max and its
    certificate (not verified here: :mod:`dpdesign.pipeline.gains`), and what the report, export,
    ``rmax check`` and the simulator read of the file, typed.  The document as read is private to
    :mod:`dpdesign.files` (:meth:`document`)."""

    path: Path
    _doc: dict
    name: str
    state_space: ObserverMatrices
    M: np.ndarray
    D: np.ndarray
    G: np.ndarray
    yaw_rate_limit_deg_s: float
    rtol: float
    rmax: StoredObserverRmax
    #: the file section by section (:class:`~dpdesign.files.observer_sections.ObserverDocument`)
    sections: ObserverDocument
    states: tuple[str, ...] = ()  # the names of the observer's states z (``state_space.states``)
    sha256: str = ""              # of the file's bytes
    description: str = ""
    #: how the gains were made (``method``), None in older files
    method: str | None = None
    #: the sea state's peak frequency (``sea_state.omega0_rad_s``), None without a sea state
    omega0_rad_s: float | None = None
    #: the 4.3 structured-P verdict (``consistent_observer.structured_P``): status and classification
    structured_status: str | None = None
    structured_classification: str | None = None
    #: the observer feeds back measured accelerations (a non-empty gain ``Ka``)
    has_acceleration_gain: bool = False
    #: the LMI synthesis of the free gains (``free_gain_synthesis``), None by the critical-lf rule
    free_gain_synthesis: FreeGainSynthesisSection | None = None
    #: the method's record of a ``loop_design`` observer, or None
    loop: LoopTradeoff | None = None
    #: ``provenance.spec_sha256``: the SHA-256 of the spec the file was written from, None when not stated
    spec_sha256: str | None = None

    @property
    def kind(self) -> GainFileKind:
        return GainFileKind.OBSERVER

    @property
    def stored_rmax_deg_s(self) -> float | None:
        """The r_max the file states (never trusted, only shown: ``rmax check``)."""
        return self.rmax.deg_s if self.rmax.deg_s is not None and math.isfinite(self.rmax.deg_s) else None

    @property
    def structured(self) -> str | None:
        """The structured-P classification when certified, else its status (None without one)."""
        return self.structured_classification if self.structured_status == Certification.CERTIFIED \
            else self.structured_status

    def comparable(self) -> ObserverGainFile:
        """The file as the regression compares it (:mod:`dpdesign.pipeline.regress`): every value the
        comparisons read validated (:func:`~dpdesign.files.gain_views.comparable_document`, exit 2 naming
        the key)."""
        comparable_document(self._doc, self.path)
        return self

    def document(self) -> dict:
        """The document as read, for the writers of other formats in :mod:`dpdesign.files`
        (:mod:`dpdesign.files.export`); every other reader reads the typed attributes
        (:attr:`sections`, section by section)."""
        return self._doc


class GainStepObjective(str, enum.Enum):
    """What the LMI gain step of an observer's free gains optimised (``free_gain_synthesis.objective``)."""

    RMAX = "rmax"
    DECAY = "decay"
    NOISE = "noise"


@dataclass(frozen=True)
class BoundedRealChannel:
    """A noise objective's bounded-real certificate of one channel: ``inp -> out`` on the observer's
    states ``states`` with its P, at the stored gain ``gain`` (times the certificate factor)."""

    label: str
    inp: str
    out: str
    states: np.ndarray
    P: np.ndarray
    gain: float


@dataclass(frozen=True)
class StoredGainStep:
    """The stored LMI gain-step certificate of an observer (``free_gain_synthesis``): P proving
    (4.92) at the stored rate ``r_rad_s`` for A + shift I (``shift`` 0 for objective rmax, the decay
    rate otherwise) and, for objective noise, the bounded-real certificates of its channels."""

    objective: str
    P: np.ndarray
    r_rad_s: float
    shift: float
    level_factor: float = 1.0
    channels: tuple[BoundedRealChannel, ...] = ()


def stored_gain_step(gf: ObserverGainFile) -> StoredGainStep | None:
    """The gain-step certificate of ``gf`` (validated, errors name the key), None when its
    ``free_gain_synthesis`` has none; read when it is to be verified."""
    if gf.free_gain_synthesis is None:
        return None
    node = Node(gf.free_gain_synthesis.to_dict(), str(gf.path), "free_gain_synthesis", error=GainFileError)
    if not node.has("gain_step_certificate") or node["gain_step_certificate"].value is None:
        return None
    cert = node["gain_step_certificate"]
    mats = gf.state_space
    n = mats.A.shape[0]
    P = cert["P"].matrix(n, n)
    chk = cert["check"]
    r = chk["r_rad_s"].number(nonnegative=True, units="rad/s")
    objective = node["objective"].string()
    if objective == GainStepObjective.DECAY:
        shift = chk["value"].number()
    elif objective == GainStepObjective.NOISE:
        shift = chk["decay_1_s"].number(positive=True)
    else:
        shift = 0.0
    if objective != GainStepObjective.NOISE:
        return StoredGainStep(objective, P, r, shift)
    det = node["details"]
    ins, outs = list(mats.inputs), list(mats.outputs)
    factor = det["certificate_level_factor"].number(minimum=1.0)
    Ps, states, gains = det["bounded_real_P"].list(), det["channel_states"].list(), det["channel_gains"].list()
    channels = []
    for k, ch in enumerate(det["channels"].list(len(Ps), len(Ps))):
        inp, out = ch.string().split("->")
        idx = np.array([int(s.number()) for s in states[k].list()], dtype=int)
        if idx.size == 0 or idx.min() < 0 or idx.max() >= n or inp not in ins or out not in outs:
            raise ch.fail("a channel of the state space with its states", f"{ch.value} on {idx.tolist()}")
        m = idx.size
        channels.append(BoundedRealChannel(ch.string(), inp, out, idx, Ps[k].matrix(m, m),
                                           gains[k].number(positive=True)))
    return StoredGainStep(objective, P, r, shift, factor, tuple(channels))


def load_observer_gain_file(path: str | Path) -> ObserverGainFile:
    """Load and validate an observer gain file (its certificates are data here:
    :func:`dpdesign.pipeline.inputs.load_observer_gains` re-verifies them)."""
    return observer_gain_file(load_yaml(path, error=GainFileError, kind="observer gain file"))


def observer_gain_file(loaded: Loaded) -> ObserverGainFile:
    """:func:`load_observer_gain_file` of an already read document."""
    path = loaded.path
    root = Node(loaded.data, str(path), error=GainFileError)
    expect_schema(root, OBSERVER_GAINS_SCHEMA, "")
    doc = ObserverDocument.from_node(root)
    rm = doc.rmax
    stored = StoredObserverRmax(rm.rad_s, rm.P, deg_s=rm.deg_s, upper_deg_s=rm.upper_deg_s,
                                upper_end=rm.upper_end or "", stated_rtol=DEFAULT_RTOL if rm.rtol is None else rm.rtol,
                                stated_check=rm.check)
    sp = doc.structured_P
    ld = None
    if doc.loop_design:
        dz0 = doc.tuning.position_delta_zeta if doc.tuning is not None else float("nan")
        ld = loop_tradeoff(root["loop_design"], dz0)
    v, ss = doc.vessel, doc.state_space
    return ObserverGainFile(
        Path(path), loaded.data, doc.name, ss.matrices(doc.name), v.M, v.D, v.G, v.yaw_rate_limit_deg_s,
        DEFAULT_RTOL if rm.rtol is None else rm.rtol, stored, doc, ss.states, loaded.sha256,
        description=doc.description or "", method=doc.method,
        omega0_rad_s=None if doc.sea_state is None else doc.sea_state.omega0_rad_s,
        structured_status=None if sp is None else sp.status,
        structured_classification=None if sp is None else sp.classification,
        has_acceleration_gain=doc.gains is not None and doc.gains.Ka.size > 0,
        free_gain_synthesis=doc.free_gain_synthesis, loop=ld,
        spec_sha256=None if doc.provenance is None else doc.provenance.spec_sha256)
