"""Gain files, ``schema: dpdesign.gains/1`` (documented in docs/gain-file-format.md).

A gain file is self-contained: it holds the design model (M, D, G), the gains
Ki, Kp, Kd, Ka of the control law

    tau = -Ki R^T(psi) xi - Kp R^T(psi) eta_e - Kd nu_e - Ka a_f      (5.17), (5.44)

the acceleration filter (A_f, B_f, Pi), the closed-loop poles, the certified
r_max with its bracket and certificate P, the norms, and provenance.  It is
written atomically; loading validates every field that is used again.

A backstepping design (thesis 5.5, :mod:`dpdesign.backstepping`) adds a
``backstepping`` mapping (Delta1, Delta2, C12, C2, Lambda, D_L of (5.89)-(5.91)), required
with ``method: backstepping`` and refused with any other method; its ``gains`` are the
r = 0 gains Ki(0), Kp(0), Kd (Ka empty), so every other reader works on the r = 0
linearisation.  :attr:`GainFile.backstepping` is None for other designs.
"""

from __future__ import annotations

import platform
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import numpy as np
import yaml

from dpdesign import __version__
from dpdesign.control.analysis import Analysis
from dpdesign.core.atomic import write_text_atomic
from dpdesign.control.backstepping import METHOD as BACKSTEPPING_METHOD, BacksteppingLaw, law_from_gain_section
from dpdesign.control.closedloop import AccelerationFilter, ClosedLoop, closed_loop
from dpdesign.control.pole_placement import Design
from dpdesign.core.errors import GainFileError
from dpdesign.core.validate import Node, check_symmetric_pd, display_path, expect_schema, load_yaml

GAINS_SCHEMA = "dpdesign.gains/1"

CONTROL_LAW = "tau = -Ki R^T(psi) xi - Kp R^T(psi) eta_e - Kd nu_e - Ka a_f"
UNITS = {
    "Ki": "N/(m s), N/(m s), N m/(rad s) (rows surge, sway, yaw; xi = integral of eta_e)",
    "Kp": "N/m, N/m, N m/rad",
    "Kd": "N s/m, N s/m, N m s/rad",
    "Ka": "N per (m/s^2) of filtered acceleration a_f",
    "A_f": "1/s", "B_f": "1/s", "M": "kg, kg, kg m^2", "D": "kg/s, kg m/s, kg m^2/s",
    "rmax": "rad/s and deg/s", "poles": "rad/s (real, imaginary)",
}


def _mat(a: np.ndarray) -> list:
    return [[float(x) for x in row] for row in np.atleast_2d(a)] if np.size(a) else []


def _pkg(name: str) -> str:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:  # pragma: no cover
        return "unknown"


def gain_document(design: Design, analysis: Analysis) -> dict:
    """The gain-file mapping for a design and its analysis (no I/O)."""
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
            "M": _mat(design.vessel.M), "D": _mat(design.vessel.D), "G": _mat(design.vessel.G),
            "yaw_rate_limit_deg_s": design.vessel.yaw_rate_limit_deg_s,
            "spec_sha256": design.vessel.sha256,
        },
        "gains": {"Ki": _mat(design.Ki), "Kp": _mat(design.Kp), "Kd": _mat(design.Kd),
                  "Ka": _mat(design.Ka) if design.Ka.size else []},
        "acceleration_filter": {
            "type": f.kind, "T_f_s": f.T_f_s, "n_a": f.n_a,
            "A_f": _mat(f.A_f), "B_f": _mat(f.B_f), "Pi": _mat(f.Pi),
        },
        "tuning": None if tun is None else {
            "Omega_rad_s": [float(x) for x in np.diag(tun.Omega)],
            "Lambda": [float(x) for x in np.diag(tun.Lambda)],
            "Ki": None if tun.Ki is None else _mat(tun.Ki),
            "Ki_bar": None if tun.Ki_bar is None else _mat(tun.Ki_bar),
            "gain_fraction": None if tun.gain_fraction is None else [float(x) for x in tun.gain_fraction],
            "M_a": None if design.M_a is None else _mat(design.M_a),
        },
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
            "frozen_rate_upper_bound_rad_s": (None if not np.isfinite(r.frozen_bound_rad_s)
                                              else r.frozen_bound_rad_s),
            "solver": r.solver, "solver_version": r.solver_version,
            "solves": r.solves,
            "certificate": {"P": _mat(r.P), "check": r.check.as_dict()},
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
            "python": platform.python_version(),
            "numpy": _pkg("numpy"), "scipy": _pkg("scipy"), "cvxpy": _pkg("cvxpy"),
            "clarabel": _pkg("clarabel"),
        },
    }
    if design.extra.get("backstepping") is not None:
        doc["backstepping"] = design.extra["backstepping"]
    return doc


class _Dumper(yaml.SafeDumper):
    pass


def _repr_list(dumper, data):
    # matrices' rows on one line each: flow style for lists of scalars
    flow = all(not isinstance(x, (list, dict)) for x in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_Dumper.add_representer(list, _repr_list)


def plain(obj):
    """Recursively convert numpy scalars and arrays to plain Python for YAML/JSON."""
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    return obj


def dump_gain_document(doc: dict) -> str:
    """YAML text of a gain document, with a two-line comment header naming its schema and law."""
    schema = doc.get("schema", GAINS_SCHEMA)
    law = doc.get("control_law") or doc.get("observer_law") or ""
    header = f"# dpdesign gain file ({schema}); format: docs/gain-file-format.md\n# {law}\n"
    return header + yaml.dump(plain(doc), Dumper=_Dumper, sort_keys=False, width=120)


def write_gain_file(path: str | Path, doc: dict) -> Path:
    return write_text_atomic(path, dump_gain_document(doc))


@dataclass
class GainFile:
    """A validated gain file, enough to rebuild the closed loop."""

    path: Path
    doc: dict
    name: str
    M: np.ndarray
    D: np.ndarray
    G: np.ndarray
    Ki: np.ndarray
    Kp: np.ndarray
    Kd: np.ndarray
    Ka: np.ndarray
    filter: AccelerationFilter
    yaw_rate_limit_deg_s: float
    rtol: float
    backstepping: BacksteppingLaw | None = None  # the law of thesis 5.5 when the file holds one

    def closed_loop(self) -> ClosedLoop:
        return closed_loop(self.M, self.D, self.Ki, self.Kp, self.Kd, self.Ka, self.filter, self.G)


def _backstepping_section(root: Node, M, D, G, Ki, Kp, Kd, n_a: int) -> BacksteppingLaw | None:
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
    """Load and validate a gain file (exit code 2 class errors on any mismatch)."""
    loaded = load_yaml(path, error=GainFileError, kind="gain file")
    root = Node(loaded.data, str(path), error=GainFileError)
    expect_schema(root, GAINS_SCHEMA, " (is this a gain file?)")
    for key in ("name", "vessel", "gains", "acceleration_filter"):
        root[key]
    v = root["vessel"]
    M = v["M"].matrix(3, 3)
    check_symmetric_pd(v["M"], M, "the inertia matrix M")
    D = v["D"].matrix(3, 3)
    G = v["G"].matrix(3, 3) if v.has("G") else np.zeros((3, 3))
    limit = v["yaw_rate_limit_deg_s"].number(positive=True, units="deg/s")
    g = root["gains"]
    Ki, Kp, Kd = g["Ki"].matrix(3, 3), g["Kp"].matrix(3, 3), g["Kd"].matrix(3, 3)
    af = root["acceleration_filter"]
    n_a = int(af["n_a"].number(nonnegative=True))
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
    rtol = 1e-3
    if root.has("rmax") and root["rmax"].has("rtol"):
        rtol = root["rmax"]["rtol"].number(minimum=1e-6, maximum=0.1)
    bs = _backstepping_section(root, M, D, G, Ki, Kp, Kd, n_a)
    return GainFile(Path(path), loaded.data, root["name"].string(), M, D, G, Ki, Kp, Kd, Ka, filt, limit, rtol, bs)
