"""Observer gain files, ``schema: dpdesign.observer-gains/1``.

Self-contained like the controller gain files (:mod:`dpdesign.files.gainfile`): the
gains of (4.79)-(4.80) and (4.109), the linear observer at psi = 0, r = 0 as a
state-space system from [y1, y2, y3, tau] to [eta^, nu^, nu^', b^] with named
inputs and outputs (its A is A_z of (4.90), with S_z of (4.91)), the certified
observer r_max of Theorem 4.2 with its certificate P, the optional 4.3
structured-P certificate, and provenance.  Written atomically; loading
re-verifies the r_max certificate in float64.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dpdesign import __version__
from dpdesign.certify.rmax import DEFAULT_RTOL, CertificateCheck, RmaxResult, check_certificate
from dpdesign.control.observer_loop import LoopDesignResult
from dpdesign.core.errors import GainFileError
from dpdesign.core.solvers import solver_version
from dpdesign.core.validate import Loaded, Node, display_path, expect_schema, load_yaml
from dpdesign.files.serialise import plain
from dpdesign.observer.consistent import ConsistentObserver, StructuredPResult
from dpdesign.observer.linear import ObserverMatrices
from dpdesign.observer.synth import ObserverDesign

OBSERVER_GAINS_SCHEMA = "dpdesign.observer-gains/1"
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
class ObserverGainFile:
    """A validated observer gain file: its linear observer, the design model (M, D, G) it was
    made for, the vessel's yaw-rate limit, the r_max bracket tolerance, and the float64
    re-check of its stored r_max certificate."""

    path: Path
    doc: dict
    name: str
    state_space: ObserverMatrices
    M: np.ndarray
    D: np.ndarray
    G: np.ndarray
    yaw_rate_limit_deg_s: float
    rtol: float
    rmax_check: CertificateCheck
    states: tuple[str, ...] = ()  # the names of the observer's states z (``state_space.states``)
    sha256: str = ""              # of the file's bytes


def _verify_gain_step(node: Node, mats: ObserverMatrices, path: str) -> None:
    """Re-check the stored LMI gain-step certificate (P, the decoded gains in A) in float64:
    (4.92) at +/- the stored r (objective rmax) or for A + alpha I at the stored r (decay; noise,
    whose bounded-real P of each position channel are re-checked too, on the channel's states)."""
    if not node.has("gain_step_certificate") or node["gain_step_certificate"].value is None:
        return
    cert = node["gain_step_certificate"]
    A, S_z = mats.A, mats.S_z
    n = A.shape[0]
    P = cert["P"].matrix(n, n)
    chk = cert["check"]
    r = chk["r_rad_s"].number(nonnegative=True, units="rad/s")
    objective = node["objective"].string()
    if objective == "decay":
        chk2 = check_certificate(A + chk["value"].number() * np.eye(n), S_z, P, r)
    elif objective == "noise":
        chk2 = check_certificate(A + chk["decay_1_s"].number(positive=True) * np.eye(n), S_z, P, r)
    else:
        chk2 = check_certificate(A, S_z, P, r)
    if not chk2.ok:
        raise GainFileError(path, "free_gain_synthesis.gain_step_certificate", "a P that proves the stored "
                            "gain step at the stored gains (Theorem 4.2, (4.92))",
                            f"a failed float64 re-check {chk2.as_dict()}")
    if objective == "noise":
        _verify_bounded_real(node["details"], mats, path)


def _verify_bounded_real(det: Node, mats: ObserverMatrices, path: str) -> None:
    """The noise objective's bounded-real certificates: channel i (y_x -> x_hat, ...) at the stored
    level (its gain times the certificate factor) with its P on its stored states."""
    from dpdesign.observer.lmi_noise import brl_check

    A, B, C, ins, outs = mats.A, mats.B, mats.C, list(mats.inputs), list(mats.outputs)
    n = A.shape[0]
    factor = det["certificate_level_factor"].number(minimum=1.0)
    Ps, states, gains = det["bounded_real_P"].list(), det["channel_states"].list(), det["channel_gains"].list()
    for k, ch in enumerate(det["channels"].list(len(Ps), len(Ps))):
        inp, out = ch.string().split("->")
        idx = np.array([int(s.number()) for s in states[k].list()], dtype=int)
        if idx.size == 0 or idx.min() < 0 or idx.max() >= n or inp not in ins or out not in outs:
            raise ch.fail("a channel of the state space with its states", f"{ch.value} on {idx.tolist()}")
        m = idx.size
        c = brl_check(A[np.ix_(idx, idx)], B[idx, ins.index(inp)], C[outs.index(out), idx], Ps[k].matrix(m, m),
                      factor * gains[k].number(positive=True), ch.string())
        if not c.ok:
            raise GainFileError(path, f"free_gain_synthesis.details.bounded_real_P[{k}]", "a P that proves the "
                                f"stored gain of {ch.string()} (bounded-real lemma)", f"a failed float64 re-check "
                                f"{c.as_dict()}")


def load_observer_gain_file(path: str | Path, verify: bool = True) -> ObserverGainFile:
    """Load an observer gain file; with ``verify`` (default) refuse one whose stored r_max
    certificate fails the float64 re-check (``rmax check`` recomputes r_max instead)."""
    return observer_gain_file(load_yaml(path, error=GainFileError, kind="observer gain file"), verify)


def observer_gain_file(loaded: Loaded, verify: bool = True) -> ObserverGainFile:
    """:func:`load_observer_gain_file` of an already read document."""
    path = loaded.path
    root = Node(loaded.data, str(path), error=GainFileError)
    expect_schema(root, OBSERVER_GAINS_SCHEMA, "")
    ss = root["state_space"]
    A = ss["A"].matrix()
    n = A.shape[0]
    if A.shape != (n, n):
        raise ss["A"].fail("a square matrix", f"shape {A.shape}")
    S_z = ss["S_z"].matrix(n, n)
    P = root["rmax"]["certificate"]["P"].matrix(n, n)
    r = root["rmax"]["rad_s"].number(nonnegative=True, units="rad/s")
    chk = check_certificate(A, S_z, P, r)
    if verify and not chk.ok:
        raise GainFileError(str(path), "rmax.certificate", "a certificate P that proves the stored r_max "
                            "(Theorem 4.2, (4.92))", f"a failed float64 re-check {chk.as_dict()}")
    ins = [x.string() for x in ss["inputs"].list()]
    outs = [x.string() for x in ss["outputs"].list()]
    states = tuple(x.string() for x in ss["states"].list(n, n)) if ss.has("states") else ()
    name = root["name"].string()
    mats = ObserverMatrices(A, ss["B"].matrix(n, len(ins)), ss["C"].matrix(len(outs), n),
                            ss["D"].matrix(len(outs), len(ins)), S_z, tuple(ins), tuple(outs), name)
    if verify and root.has("free_gain_synthesis") and root["free_gain_synthesis"].value:
        _verify_gain_step(root["free_gain_synthesis"], mats, str(path))
    v = root["vessel"]
    M, D = v["M"].matrix(3, 3), v["D"].matrix(3, 3)
    G = v["G"].matrix(3, 3) if v.has("G") else np.zeros((3, 3))
    limit = v["yaw_rate_limit_deg_s"].number(positive=True, units="deg/s")
    rtol = root["rmax"]["rtol"].number(minimum=1e-6, maximum=0.1) if root["rmax"].has("rtol") else DEFAULT_RTOL
    return ObserverGainFile(Path(path), loaded.data, name, mats, M, D, G, limit, rtol, chk, states, loaded.sha256)
