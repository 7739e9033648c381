"""Observer gain files, ``schema: dpdesign.observer-gains/1``.

Self-contained like the controller gain files (:mod:`dpdesign.files.gainfile`): the
gains of (4.79)-(4.80) and (4.109), the linear observer at psi = 0, r = 0 as a
state-space system from [y1, y2, y3, tau] to [eta^, nu^, nu^', b^] with named
inputs and outputs (its A is A_z of (4.90), with S_z of (4.91)), the certified
observer r_max of Theorem 4.2 with its certificate P, the optional 4.3
structured-P certificate, and provenance.  Written atomically; the reader returns the stored
certificates as data (:class:`ObserverGainFile`, :func:`stored_gain_step`), which the pipeline
re-verifies in float64 (:mod:`dpdesign.pipeline.gains`).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dpdesign import __version__
from dpdesign.certify.rmax import DEFAULT_RTOL, RmaxResult
from dpdesign.control.observer_loop import LoopDesignResult
from dpdesign.core.errors import GainFileError
from dpdesign.core.solvers import Certification, solver_version
from dpdesign.core.validate import Loaded, Node, display_path, expect_schema, load_yaml
from dpdesign.files.gain_views import (
    OBSERVER_GAINS_SCHEMA,
    GainFileKind,
    comparable_document,
    stated_spec_sha256,
    stored_rmax_deg_s,
)
from dpdesign.files.serialise import plain
from dpdesign.observer.consistent import ConsistentObserver, StructuredPResult
from dpdesign.observer.linear import ObserverMatrices
from dpdesign.observer.synth import ObserverDesign

OBSERVER_LAW = ("x^' = T^T A T x^ + B tau + K(psi) y~ + K_f a_f, a_f' = T_f^-1 (-a_f + y~3) "
                "(thesis (4.76)-(4.80))")


def _notch(designs) -> list[dict]:
    return [{"omega0_rad_s": d.omega0_rad_s, "zeta": d.zeta, "delta": d.delta, "omega_c_rad_s": d.omega_c_rad_s,
             "order": 2 * d.p, "lf_pole_rad_s": d.lf_pole, "k_lf": d.k_lf, "dc_gain": d.dc_gain} for d in designs]


def observer_document(design: ObserverDesign, rmax: RmaxResult, cons: ConsistentObserver | None,
                      struct: StructuredPResult | None) -> dict:
    """The observer gain-file mapping (no I/O)."""
    spec, sysm, tun = design.spec, design.system, design.tuning
    v = spec.vessel
    doc = {
        "schema": OBSERVER_GAINS_SCHEMA,
        "name": spec.name,
        "kind": "simplified observer (thesis 4.4)",
        "description": spec.description,
        "observer_law": OBSERVER_LAW,
        "vessel": {"name": v.name, "M": v.M, "D": v.D, "G": v.G, "yaw_rate_limit_deg_s": v.yaw_rate_limit_deg_s,
                   "spec_sha256": v.sha256},
        "sensors": {"velocity": [["surge", "sway", "yaw"][i] for i in spec.sensors.velocity],
                    "acceleration": [["surge", "sway", "yaw"][i] for i in spec.sensors.acceleration]},
        "bias_time_constant_inverse_1_s": spec.Tb_inv,
        "sea_state": None if spec.sea_state is None else {
            "spectrum": "jonswap", "peak_period_s": spec.sea_state.peak_period_s,
            "significant_height_m": spec.sea_state.significant_height_m, "gamma": spec.sea_state.gamma,
            "omega0_rad_s": spec.sea_state.omega0_rad_s, "fitted_zeta": spec.sea_state.zeta,
            "hs_check_m": spec.sea_state.hs_check_m},
        "tuning": {"position": _notch(tun.position), "velocity": _notch(tun.velocity),
                   "acceleration": _notch(tun.acceleration), "acceleration_weight": tun.weights,
                   "free_gains": [{"rule": "critical-lf", "omega_b_rad_s": f.omega_b_rad_s, "k_v": f.k_v,
                                   "k_b": f.k_b} for f in tun.free]},
        "method": design.method,
        "free_gain_synthesis": None if design.lmi is None else design.lmi.as_dict(),
        "gains": tun.gains.as_dict(),
        "state_space": {"description": "linear observer at psi = 0, r = 0: z' = A z + B u, "
                                       "estimates = C z + D u; A = A_z (4.90)",
                        "states": sysm.states, "inputs": sysm.inputs, "outputs": sysm.outputs,
                        "A": sysm.A, "B": sysm.B, "C": sysm.C, "D": sysm.D, "S_z": sysm.S_z},
        "rmax": {"rad_s": rmax.rmax_rad_s, "deg_s": rmax.rmax_deg_s,
                 "bracket_rad_s": [rmax.rmax_rad_s, rmax.upper_rad_s],
                 "bracket_deg_s": [rmax.rmax_deg_s, rmax.upper_deg_s], "rtol": rmax.rtol,
                 "upper_reason": rmax.upper_reason, "upper_end": rmax.upper_end,
                 "frozen_rate_upper_bound_rad_s": (None if not np.isfinite(rmax.frozen_bound_rad_s)
                                                   else rmax.frozen_bound_rad_s),
                 "solver": rmax.solver, "solver_version": rmax.solver_version, "solves": rmax.solves,
                 "certificate": {"P": rmax.P, "check": rmax.check.as_dict()}},
        "consistent_observer": None if cons is None else {
            "kind": "observer with consistent wave model (thesis 4.3)",
            "gains": cons.gains.as_dict(), "bias_time_constant_inverse_1_s": cons.Tb_inv,
            "structured_P": None if struct is None else {**struct.as_dict(),
                                                         "P": struct.P if struct.P is not None else None}},
        "provenance": {"spec": display_path(spec.path), "spec_sha256": spec.sha256,
                       "vessel_spec": display_path(v.source), "dpdesign_version": __version__,
                       "cvxpy": solver_version("cvxpy"), "clarabel": solver_version("CLARABEL")},
    }
    return plain(doc)


def loop_observer_document(res: LoopDesignResult) -> dict:
    """The gain-file mapping of an observer chosen for the loop (:mod:`dpdesign.control.observer_loop`):
    the observer's document at the chosen point with the method's record under ``loop_design``
    (targets, box, every explored point, the trade-off sweep) and ``method`` naming it."""
    if res.design is None or res.rmax is None:
        raise ValueError("a loop design without a certified observer has no gain file")
    doc = observer_document(res.design, res.rmax, None, None)
    doc["method"] = ("pole placement 4.4.3 with the free tuning parameters chosen for the loop: "
                     "grid + compass search, cost max in-loop ||w1 -> x||_inf over "
                     + ", ".join(g.name for g in res.spec.laws) + " (dpdesign.control.observer_loop)")
    doc["description"] = res.spec.description
    doc["loop_design"] = plain(res.as_dict())
    return doc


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


def loop_tradeoff(doc: dict) -> LoopTradeoff | None:
    """The :class:`LoopTradeoff` of an observer gain document, None without ``loop_design``."""
    ld = doc.get("loop_design")
    if not ld:
        return None
    pos = (doc.get("tuning") or {}).get("position") or [{}]
    dz0 = float(pos[0].get("delta", np.nan)) * float(pos[0].get("zeta", np.nan))
    sweep = tuple((float(p["params"].get("position_delta_zeta", dz0)),
                   float("nan") if p.get("rmax_deg_s") is None else float(p["rmax_deg_s"]),
                   float("nan") if p.get("cost") is None else float(p["cost"]), p["status"]) for p in ld["tradeoff"])
    explored = tuple((float("nan") if p.get("lf_gain") is None else float(p["lf_gain"]),
                      float("nan") if p.get("cost") is None else float(p["cost"]), p["status"] == "feasible")
                     for p in ld["explored"])
    statuses: dict[str, int] = {}
    for p in ld["explored"]:
        statuses[p["status"]] = statuses.get(p["status"], 0) + 1
    return LoopTradeoff(ld["outcome"], tuple(ld.get("controller_names") or ()), dict(ld["targets"]),
                        dict(ld["chosen"] or {}), dict(ld.get("tau1_peaks") or {}), sweep, explored, statuses,
                        float(ld["chosen"]["params"].get("position_delta_zeta", dz0)) if ld.get("chosen") else dz0)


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
    #: the LMI synthesis record of the free gains (``free_gain_synthesis``, as written), or None
    free_gain_synthesis: dict | None = None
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
        return stored_rmax_deg_s(self._doc)

    @property
    def structured(self) -> str | None:
        """The structured-P classification when certified, else its status (None without one)."""
        return self.structured_classification if self.structured_status == Certification.CERTIFIED \
            else self.structured_status

    def comparable(self) -> dict:
        """The document as the regression compares it (:func:`~dpdesign.files.gain_views.comparable_document`)."""
        return comparable_document(self._doc, self.path)

    def document(self) -> dict:
        """The document as read, for the readers of its certificates and the writers of other
        formats in :mod:`dpdesign.files` (:func:`stored_gain_step`, :mod:`dpdesign.files.export`)."""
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
    root = Node(gf.document(), str(gf.path), error=GainFileError)
    if not (root.has("free_gain_synthesis") and root["free_gain_synthesis"].value):
        return None
    node = root["free_gain_synthesis"]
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
    data = loaded.data
    root = Node(data, str(path), error=GainFileError)
    expect_schema(root, OBSERVER_GAINS_SCHEMA, "")
    ss = root["state_space"]
    A = ss["A"].matrix()
    n = A.shape[0]
    if A.shape != (n, n):
        raise ss["A"].fail("a square matrix", f"shape {A.shape}")
    S_z = ss["S_z"].matrix(n, n)
    rm = root["rmax"]
    P = rm["certificate"]["P"].matrix(n, n)
    r = rm["rad_s"].number(nonnegative=True, units="rad/s")
    ins = [x.string() for x in ss["inputs"].list()]
    outs = [x.string() for x in ss["outputs"].list()]
    states = tuple(x.string() for x in ss["states"].list(n, n)) if ss.has("states") else ()
    name = root["name"].string()
    mats = ObserverMatrices(A, ss["B"].matrix(n, len(ins)), ss["C"].matrix(len(outs), n),
                            ss["D"].matrix(len(outs), len(ins)), S_z, tuple(ins), tuple(outs), name)
    v = root["vessel"]
    M, D = v["M"].matrix(3, 3), v["D"].matrix(3, 3)
    G = v["G"].matrix(3, 3) if v.has("G") else np.zeros((3, 3))
    limit = v["yaw_rate_limit_deg_s"].number(positive=True, units="deg/s")
    rtol = rm["rtol"].number(minimum=1e-6, maximum=0.1) if rm.has("rtol") else DEFAULT_RTOL
    rd = rm.value
    bracket = rd.get("bracket_deg_s")
    stored = StoredObserverRmax(
        r, P, deg_s=None if rd.get("deg_s") is None else float(rd["deg_s"]),
        upper_deg_s=float(bracket[1]) if isinstance(bracket, list) and len(bracket) > 1 else None,
        upper_end=str(rd.get("upper_end", "")), stated_rtol=float(rd.get("rtol", DEFAULT_RTOL)),
        stated_check=(rd.get("certificate") or {}).get("check"))
    sea = data.get("sea_state")
    sp = (data.get("consistent_observer") or {}).get("structured_P") or {}
    description = data.get("description", "")
    return ObserverGainFile(
        Path(path), data, name, mats, M, D, G, limit, rtol, stored, states, loaded.sha256,
        description="" if description is None else str(description), method=data.get("method"),
        omega0_rad_s=None if not sea or sea.get("omega0_rad_s") is None else float(sea["omega0_rad_s"]),
        structured_status=sp.get("status"), structured_classification=sp.get("classification"),
        has_acceleration_gain=any(len(row) for row in (data.get("gains") or {}).get("Ka") or []),
        free_gain_synthesis=data.get("free_gain_synthesis"), loop=loop_tradeoff(data),
        spec_sha256=stated_spec_sha256(data))
