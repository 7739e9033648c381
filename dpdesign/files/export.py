"""Hand-off of gain files to python-control and MATLAB (docs/handoff.md): the closed loop of a
controller gain file or the linear observer of an observer gain file as a named state-space
system, and the export document (``schema: dpdesign.export/1``) written as a MATLAB ``.mat``
file (:func:`scipy.io.savemat`) or as JSON, with the same content.

A controller's system is the closed loop (5.21) / (5.50) x_e' = A_c x_e + E w from the
disturbance w = [w_surge, w_sway, w_yaw] (N, N, N m) to z = [x_e; tau] = [I; -K] x_e
(:meth:`~dpdesign.control.closedloop.ClosedLoop.full_channel`): every ``norms`` channel of the
gain file (``w_surge->x``, ``w_sway->tau_sway``, ...) is the sub-system of its input and output.
An observer's system is the stored ``state_space`` (inputs y_*, tau_*; outputs the estimates).

The document holds the matrices as the gain file holds them (the gains bit for bit, the closed
loop as :func:`~dpdesign.control.closedloop.closed_loop` assembles it from the file), the
signal names, r_max and the norms as scalars, and the source file's schema and SHA-256.
"""

from __future__ import annotations

import io
import json
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dpdesign import __version__
from dpdesign.control.closedloop import INPUT_ALIASES, INPUTS, OUTPUT_ALIASES, TAU, ClosedLoop
from dpdesign.core.atomic import AtomicDirWriter
from dpdesign.core.errors import GainFileError, InputError
from dpdesign.core.validate import Node, design_name, display_path
from dpdesign.files.controller_sections import NORM_NUMBERS
from dpdesign.files.gainfile import GAINS_SCHEMA, GainFile
from dpdesign.files.observer_gains import OBSERVER_GAINS_SCHEMA, ObserverGainFile

EXPORT_SCHEMA = "dpdesign.export/1"
#: the export formats and their file suffixes
FORMATS = {"mat": ".mat", "json": ".json"}
#: the numbers of a ``norms`` channel that are exported (those present in the gain file)
NORM_KEYS = NORM_NUMBERS
#: the observer gains of (4.79)-(4.80), (4.109) as the observer gain file names them
OBSERVER_GAIN_KEYS = ("K11", "K21", "K31", "K42", "K53", "K61", "K62", "Ka", "Tf_inv")
#: MATLAB's limit on variable and field names
MATLAB_NAME_MAX = 63
#: bytes of the descriptive text at the start of a MAT-file (level 5)
MAT_HEADER_TEXT = 116


@dataclass(frozen=True)
class NamedSystem:
    """x' = A x + B u, y = C x + D u with the names of its states, inputs and outputs."""

    name: str
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]

    def statespace(self):
        """The python-control ``StateSpace`` with these names (python-control imported here)."""
        import control

        return control.ss(self.A, self.B, self.C, self.D, inputs=list(self.inputs), outputs=list(self.outputs),
                          states=list(self.states), name=self.name)


def closed_loop_system(cl: ClosedLoop, name: str) -> NamedSystem:
    """The closed loop w -> [x_e; tau] of :meth:`ClosedLoop.full_channel` (module docstring).

    Parameters
    ----------
    cl : ClosedLoop
        The closed loop (5.21) / (5.50) of a control law (``law.closed_loop()``).
    name : str
        The design's name, kept with the system.

    Returns
    -------
    NamedSystem
        A, B, C, D with the state, input and output names (``.statespace()``: python-control).

    Examples
    --------
    >>> import dpdesign
    >>> g = dpdesign.load_gains("tests/golden/cs2-pid.gains.yaml")
    >>> s = dpdesign.closed_loop_system(g.closed_loop(), g.name)
    >>> s.name, s.A.shape, s.inputs
    ('cs2-pid', (9, 9), ('w_surge', 'w_sway', 'w_yaw'))
    """
    ch = cl.full_channel()
    return NamedSystem(name, ch.A, ch.B, ch.C, ch.D, tuple(cl.state_names), ch.inputs, ch.outputs)


def observer_system(og: ObserverGainFile) -> NamedSystem:
    """The stored linear observer at psi = 0, r = 0 (states z1... when the file names none).

    Parameters
    ----------
    og : ObserverGainFile
        An observer gain file as read by :func:`dpdesign.load_gains`.

    Returns
    -------
    NamedSystem
        A, B, C, D with the state, input (measurements, thrust) and output (estimates) names.

    Examples
    --------
    >>> import dpdesign
    >>> s = dpdesign.observer_system(dpdesign.load_gains("tests/golden/cs2-imu.gains.yaml"))
    >>> s.name, s.outputs[:2]
    ('cs2-imu', ('x_hat', 'y_hat'))
    """
    ss = og.state_space
    states = og.states or tuple(f"z{i + 1}" for i in range(ss.A.shape[0]))
    return NamedSystem(og.name, ss.A, ss.B, ss.C, ss.D, states, tuple(ss.inputs), tuple(ss.outputs))


def matlab_field(label: str) -> str:
    """A MATLAB identifier for a channel label: ``w_surge->x`` -> ``w_surge_to_x``."""
    s = re.sub(r"[^A-Za-z0-9_]", "_", label.replace("->", "_to_"))
    if not s[:1].isalpha():
        s = "c_" + s
    return s[:MATLAB_NAME_MAX]


def _signal(node: Node, canonical: dict[str, str]) -> str:
    """The system's name of the signal a channel names (``w1`` -> ``w_surge``, ``tau3`` -> ``tau_yaw``)."""
    return canonical[node.string(list(canonical))]


def _norms(root: Node, system: NamedSystem) -> dict:
    """The gain file's ``norms`` as {MATLAB field: {channel, input, output, numbers}}, every
    channel's input and output a signal of the closed loop (by any name the channels accept)."""
    if not root.has("norms") or root["norms"].value in (None, {}):
        return {}
    ins = {a: INPUTS[i] for a, i in INPUT_ALIASES.items()}
    outs = {a: system.states[i] if kind == "state" else TAU[i] for a, (kind, i) in OUTPUT_ALIASES.items()}
    out: dict[str, dict] = {}
    for label, node in root["norms"].items():
        inp = _signal(node["input"], ins)
        outp = _signal(node["output"], outs)
        entry: dict[str, str | float] = {"channel": label, "input": inp, "output": outp}
        for k in NORM_KEYS:
            if node.has(k):
                entry[k] = node[k].number(nonnegative=True)
        field = matlab_field(label)
        if field in out:
            raise node.fail("channel labels that stay distinct as MATLAB names",
                            f"'{label}' and '{out[field]['channel']}' both give {field}")
        out[field] = entry
    return out


def _rmax(root: Node) -> dict:
    if not root.has("rmax") or root["rmax"].value is None:
        return {}
    r = root["rmax"]
    return {"rmax_rad_s": r["rad_s"].number(nonnegative=True, units="rad/s"),
            "rmax_deg_s": r["deg_s"].number(nonnegative=True, units="deg/s")}


def _gain_matrix(node: Node) -> np.ndarray:
    """An observer gain as stored: a matrix, [[], ...] (no columns) or [] (no rows)."""
    return np.zeros((0, 0)) if node.value == [] else node.matrix()


def export_document(gf: GainFile | ObserverGainFile) -> dict:
    """The export document of a controller or observer gain file (no I/O; module docstring)."""
    if not isinstance(gf, (GainFile, ObserverGainFile)):
        raise InputError(str(getattr(gf, "path", None)), None, "a DP controller or an observer gain file "
                         f"({GAINS_SCHEMA} or {OBSERVER_GAINS_SCHEMA})", type(gf).__name__)
    root = Node(gf.document(), str(gf.path), error=GainFileError)
    name = design_name(root)
    common = {"schema": EXPORT_SCHEMA, "name": name}
    source = {"source_file": display_path(gf.path), "source_schema": root["schema"].string(),
              "source_sha256": gf.sha256, "dpdesign_version": __version__}
    if isinstance(gf, GainFile):
        cl = gf.closed_loop()
        system = closed_loop_system(cl, name)
        f = gf.filter
        specific = {"kind": "controller", "method": root["method"].string() if root.has("method") else "",
                    "K": cl.K, "Ki": gf.Ki, "Kp": gf.Kp, "Kd": gf.Kd, "Ka": gf.Ka, "n_a": f.n_a,
                    "A_f": f.A_f, "B_f": f.B_f, "Pi": f.Pi}
    else:
        system = observer_system(gf)
        g = root["gains"]
        specific = {"kind": "observer", **{k: _gain_matrix(g[k]) for k in OBSERVER_GAIN_KEYS if g.has(k)},
                    "S_z": gf.state_space.S_z}
    doc = {**common, "kind": specific.pop("kind"), **source,
           "A": system.A, "B": system.B, "C": system.C, "D": system.D,
           "states": list(system.states), "inputs": list(system.inputs), "outputs": list(system.outputs),
           **specific,
           "vessel_M": gf.M, "vessel_D": gf.D, "vessel_G": gf.G, "yaw_rate_limit_deg_s": gf.yaw_rate_limit_deg_s,
           **_rmax(root)}
    norms = _norms(root, system)
    if norms:
        doc["norms"] = norms
    return doc


def _for_mat(value):
    """savemat's value: lists of strings as cell arrays, mappings as structs, arrays as they are."""
    if isinstance(value, dict):
        return {k: _for_mat(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)) and all(isinstance(x, str) for x in value):
        cells = np.empty(len(value), dtype=object)
        cells[:] = list(value)
        return cells
    return value


def mat_bytes(doc: dict) -> bytes:
    """The document as a MATLAB level-5 MAT-file; the header says dpdesign wrote it, without the
    time stamp savemat puts there, so that the same gain file gives the same bytes."""
    from scipy.io import savemat

    buf = io.BytesIO()
    savemat(buf, _for_mat(doc), long_field_names=True, oned_as="row")
    data = bytearray(buf.getvalue())
    text = f"MATLAB 5.0 MAT-file, written by dpdesign {__version__} ({EXPORT_SCHEMA})"
    data[:MAT_HEADER_TEXT] = text.ljust(MAT_HEADER_TEXT).encode("ascii")
    return bytes(data)


def _for_json(value):
    if isinstance(value, dict):
        return {k: _for_json(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (list, tuple)):
        return [_for_json(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def json_text(doc: dict) -> str:
    """The document as JSON (floats written with their shortest round-trip representation)."""
    return json.dumps(_for_json(doc), indent=1, allow_nan=False) + "\n"


def encode(doc: dict, fmt: str) -> bytes:
    """The bytes of ``doc`` in the format ``fmt`` (a key of :data:`FORMATS`)."""
    if fmt not in FORMATS:
        raise InputError("--format", None, f"one of {sorted(FORMATS)}", f"'{fmt}'")
    return mat_bytes(doc) if fmt == "mat" else json_text(doc).encode("utf-8")


def export_path(out: Path, name: str, fmt: str) -> Path:
    return Path(out) / f"{name}{FORMATS[fmt]}"


def write_exports(docs: list[dict], out: str | Path, fmt: str) -> list[Path]:
    """Write one file ``out/<name>.<fmt>`` per document, all or nothing (:mod:`dpdesign.core.atomic`);
    two documents of the same name, or an unknown format, are refused before anything is written."""
    if fmt not in FORMATS:
        raise InputError("--format", None, f"one of {sorted(FORMATS)}", f"'{fmt}'")
    names = [d["name"] for d in docs]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise InputError(None, None, "distinct design names across the gain files", f"duplicates {dup}")
    blobs = [(export_path(Path(out), d["name"], fmt), encode(d, fmt)) for d in docs]
    with AtomicDirWriter(out) as w:
        for path, data in blobs:
            w.stage_bytes(path, data)
    return [p for p, _ in blobs]
