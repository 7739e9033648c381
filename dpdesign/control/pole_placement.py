"""Controller design spec (``schema: dpdesign.controller/1``) and the
pole-placement design of thesis 5.3.1 / 5.4 (tuning of 5.4.2).

Keys and units:

==================================  ===============================================================
``schema``                          ``dpdesign.controller/1``
``name``                            design name (gain file name stem)
``description``                     free text (optional)
``vessel``                          path of the vessel spec, relative to this file
``method``                          ``pole-placement`` (5.4.2); ``lmi`` specs are read by dpdesign/lmi/spec.py
``tuning.Omega_rad_s``              diagonal of Omega (5.62), natural frequencies, rad/s
``tuning.Lambda``                   diagonal of Lambda (5.63), relative damping, -
``tuning.Ki``                       absolute integral gain (6.3): list of 3 (diagonal) or 3x3,
                                    [N/(m s), N/(m s), N m/(rad s)]
``tuning.Ki_bar``                   alternative: normalised integral gain M_a^-1 Ki (5.61), 1/s^3
``acceleration_feedback``           optional; absent means plain commutating PID (5.21)
``  .measured``                     accelerations measured, subset of [surge, sway, yaw] (Pi)
``  .gain_fraction``                gamma per measured DOF: Ka column j = gamma_j m_jj e_j
                                    (Table 6.1), -
``  .Ka``                           alternative: 3 x n_a matrix, [kg, kg, kg m] per (m/s^2)
``  .filter.type``                  ``lowpass`` (5.52) or ``state-space``
``  .filter.T_f_s``                 low-pass time constant T_f, s (5.54: T_f << min m_ii/d_ii)
``  .filter.A_f``, ``.B_f``          state-space filter matrices (n_a x n_a, n_a x n_ya), 1/s
``analysis.rmax_rtol``              relative width of the final r_max bracket (default 1e-3)
``analysis.channels``               list of {input, output} for the norm table (default: per
                                    DOF w -> position and w -> tau)
==================================  ===============================================================
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from dpdesign.control.closedloop import DOF, INPUT_ALIASES, OUTPUT_ALIASES, AccelerationFilter, ClosedLoop, closed_loop
from dpdesign.certify.rmax import DEFAULT_RTOL
from dpdesign.control.tuning import pole_placement, virtual_mass
from dpdesign.core.validate import Node, design_name, expect_schema, load_yaml, referenced_file
from dpdesign.modelling.vessel import Vessel, load_vessel

CONTROLLER_SCHEMA = "dpdesign.controller/1"
METHODS = ("pole-placement",)

#: default norm channels: per degree of freedom, disturbance to position and to thrust
DEFAULT_CHANNELS = (
    ("w_surge", "x"), ("w_surge", "tau_surge"),
    ("w_sway", "y"), ("w_sway", "tau_sway"),
    ("w_yaw", "psi"), ("w_yaw", "tau_yaw"),
)


@dataclass(frozen=True)
class Tuning:
    """The pole-placement parameters of 5.4.2 as written in the spec."""

    Omega: np.ndarray
    Lambda: np.ndarray
    Ki: np.ndarray | None
    Ki_bar: np.ndarray | None
    gain_fraction: np.ndarray | None


@dataclass
class Design:
    """A synthesised commutating controller with everything needed to analyse it."""

    name: str
    method: str
    vessel: Vessel
    Ki: np.ndarray
    Kp: np.ndarray
    Kd: np.ndarray
    Ka: np.ndarray
    filter: AccelerationFilter
    tuning: Tuning | None
    closed_loop: ClosedLoop
    channels: tuple[tuple[str, str], ...] = DEFAULT_CHANNELS
    rmax_rtol: float = DEFAULT_RTOL
    description: str = ""
    spec_path: Path | None = None
    spec_sha256: str = ""
    M_a: np.ndarray | None = None
    extra: dict = field(default_factory=dict)


def _diag_or_matrix(node: Node, units: str) -> np.ndarray:
    if isinstance(node.value, list) and node.value and not isinstance(node.value[0], list):
        return np.diag(node.vector(3, units))
    return node.matrix(3, 3, units, allow_diag=True)


def _parse_filter(node: Node, n_ya: int) -> AccelerationFilter:
    node.mapping(["type", "T_f_s", "A_f", "B_f"], ["type"])
    kind = node["type"].string(["lowpass", "state-space"])
    if kind == "lowpass":
        node.mapping(["type", "T_f_s"], ["type", "T_f_s"])
        T_f = node["T_f_s"].number(positive=True, units="s")
        return AccelerationFilter(-np.eye(n_ya) / T_f, np.eye(n_ya) / T_f, np.zeros((n_ya, 3)), "lowpass", T_f)
    node.mapping(["type", "A_f", "B_f"], ["type", "A_f", "B_f"])
    A_f = node["A_f"].matrix(units="1/s")
    n_a = A_f.shape[0]
    if A_f.shape[1] != n_a:
        raise node["A_f"].fail("a square matrix", f"shape {A_f.shape}")
    B_f = node["B_f"].matrix(n_a, n_ya, "1/s")
    if np.max(np.linalg.eigvals(A_f).real) >= 0:
        raise node["A_f"].fail("a stable (Hurwitz) filter matrix",
                               f"eigenvalue with real part {np.max(np.linalg.eigvals(A_f).real):.4g}")
    return AccelerationFilter(A_f, B_f, np.zeros((n_ya, 3)), "state-space", None)


def parse_analysis(root: Node) -> tuple[float, tuple[tuple[str, str], ...]]:
    """The optional ``analysis`` mapping: r_max bracket tolerance and the norm channels."""
    rtol, channels = DEFAULT_RTOL, DEFAULT_CHANNELS
    if root.has("analysis"):
        an = root["analysis"].mapping(["rmax_rtol", "channels"])
        if an.has("rmax_rtol"):
            rtol = an["rmax_rtol"].number(minimum=1e-6, maximum=0.1)
        if an.has("channels"):
            chs = []
            for c in an["channels"].list(1):
                c.mapping(["input", "output"], ["input", "output"])
                chs.append((c["input"].string(sorted(INPUT_ALIASES)), c["output"].string(sorted(OUTPUT_ALIASES))))
            channels = tuple(chs)
    return rtol, channels


def design_from_spec(path: str | Path) -> Design:
    """Load, validate and synthesise one controller spec."""
    loaded = load_yaml(path, kind="controller spec")
    root = Node(loaded.data, str(path))
    root.mapping(["schema", "name", "description", "vessel", "method", "tuning", "acceleration_feedback",
                  "analysis"], ["schema", "name", "vessel", "method", "tuning"])
    expect_schema(root, CONTROLLER_SCHEMA)
    name = design_name(root)
    method = root["method"].string(METHODS)
    vessel = load_vessel(referenced_file(root, "vessel", path, "vessel spec"))
    M, D = vessel.M, vessel.D

    t = root["tuning"].mapping(["Omega_rad_s", "Lambda", "Ki", "Ki_bar"], ["Omega_rad_s", "Lambda"])
    Omega = np.diag(t["Omega_rad_s"].vector(3, "rad/s"))
    if np.any(np.diag(Omega) <= 0):
        raise t["Omega_rad_s"].fail("positive natural frequencies", f"{np.diag(Omega).tolist()}")
    Lambda = np.diag(t["Lambda"].vector(3))
    if np.any(np.diag(Lambda) <= 0):
        raise t["Lambda"].fail("positive relative damping", f"{np.diag(Lambda).tolist()}")
    if t.has("Ki") == t.has("Ki_bar"):
        raise t.fail("exactly one of the keys 'Ki' and 'Ki_bar'",
                     "both" if t.has("Ki") else "neither")
    Ki = _diag_or_matrix(t["Ki"], "N/(m s)") if t.has("Ki") else None
    Ki_bar = _diag_or_matrix(t["Ki_bar"], "1/s^3") if t.has("Ki_bar") else None

    gamma = None
    if root.has("acceleration_feedback"):
        af = root["acceleration_feedback"].mapping(["measured", "gain_fraction", "Ka", "filter"],
                                                   ["measured", "filter"])
        meas_nodes = af["measured"].list(1, 3)
        measured = [DOF.index(n.string(DOF)) for n in meas_nodes]
        if len(set(measured)) != len(measured):
            raise af["measured"].fail("distinct degrees of freedom")
        n_ya = len(measured)
        filt = _parse_filter(af["filter"], n_ya)
        Pi = np.zeros((n_ya, 3))
        for k, i in enumerate(measured):
            Pi[k, i] = 1.0
        filt = AccelerationFilter(filt.A_f, filt.B_f, Pi, filt.kind, filt.T_f_s)
        if af.has("gain_fraction") == af.has("Ka"):
            raise af.fail("exactly one of the keys 'gain_fraction' and 'Ka'", "both" if af.has("Ka") else "neither")
        if af.has("gain_fraction"):
            if filt.n_a != n_ya:
                raise af["gain_fraction"].fail("'Ka' instead of 'gain_fraction' for a filter with n_a != n_ya")
            gamma = af["gain_fraction"].vector(n_ya)
            Ka = np.zeros((3, n_ya))
            for k, i in enumerate(measured):
                Ka[i, k] = gamma[k] * M[i, i]
        else:
            Ka = af["Ka"].matrix(3, filt.n_a, "kg per m/s^2")
    else:
        filt = AccelerationFilter.none()
        Ka = np.zeros((3, 0))

    M_a = virtual_mass(M, Ka, filt.dc_gain if filt.n_a else np.zeros((0, 0)), filt.Pi)
    if np.min(np.linalg.eigvals(M_a).real) <= 0:
        raise root["acceleration_feedback"].fail("acceleration gains that keep the virtual mass "
                                                 "M_a = M + Ka H_f(0) Pi positive",
                                                 f"eigenvalues {np.linalg.eigvals(M_a).real.tolist()}")
    tun = pole_placement(M, D, Omega, Lambda, M_a, Ki=Ki, Ki_bar=Ki_bar)
    cl = closed_loop(M, D, tun.Ki, tun.Kp, tun.Kd, Ka, filt, vessel.G)

    rtol, channels = parse_analysis(root)
    return Design(
        name=name, method=method, vessel=vessel, Ki=tun.Ki, Kp=tun.Kp, Kd=tun.Kd, Ka=Ka, filter=filt,
        tuning=Tuning(Omega, Lambda, Ki, Ki_bar, gamma), closed_loop=cl, channels=channels,
        rmax_rtol=rtol, description=root["description"].string() if root.has("description") else "",
        spec_path=Path(path), spec_sha256=loaded.sha256, M_a=M_a,
    )
