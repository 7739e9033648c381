"""Controller spec files, ``schema: dpdesign.controller/1``, parsed and validated into the
typed specs of the designers: :class:`~dpdesign.control.pole_placement.PolePlacementSpec`
(``method: pole-placement``, thesis 5.4.2) and
:class:`~dpdesign.control.backstepping.BacksteppingSpec` (``method: backstepping``, 5.5).
``method: lmi`` specs are read by :mod:`dpdesign.files.lmi_spec`.

Keys and units of a ``pole-placement`` spec:

==================================  ===============================================================
``schema``                          ``dpdesign.controller/1``
``name``                            design name (gain file name stem)
``description``                     free text (optional)
``vessel``                          path of the vessel spec, relative to this file
``method``                          ``pole-placement`` (5.4.2); ``backstepping`` (5.5, keys
                                    below); ``lmi`` (5.3.2, keys in :mod:`dpdesign.files.lmi_spec`)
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
``analysis.robust_lyapunov``        ``parameter-dependent`` (default) or ``common``: the Lyapunov function
                                    of the r_max certificate over the vessel's loading set
``analysis.channels``               list of {input, output} for the norm table (default: per
                                    DOF w -> position and w -> tau)
==================================  ===============================================================

Keys of a ``backstepping`` spec (``schema: dpdesign.controller/1``, ``method: backstepping``; thesis
5.5, the law and the matching rule in :mod:`dpdesign.control.backstepping`; units SI, rows
surge, sway, yaw):

==============================  ===================================================================
``schema``, ``name``            ``dpdesign.controller/1``; design name (gain file stem)
``description``                 free text (optional)
``vessel``                      vessel spec path relative to this file (M, D_L; G must be zero)
``method``                      ``backstepping``
``parameters``                  the design parameters directly (exactly one of ``parameters``
                                and ``match``):
``  .Delta1``                   diagonal of Delta1 (3 numbers, first two equal), N/(m s^2)
``  .Delta2``                   diagonal of Delta2 (3 numbers, first two equal), N/m
``  .C12``                      diagonal (3 numbers) or 3x3 matrix, 1/s
``  .C2``                       diagonal (3 numbers) or 3x3 matrix, N s/m
``  .Lambda``                   diagonal of Lambda (3 numbers, first two equal), integrator leak 1/s
``match``                       derive the parameters from a commutating PID (the matching rule
                                of :mod:`dpdesign.control.backstepping`):
``  .pid_spec``                 path of a ``pole-placement`` spec without acceleration feedback
                                on the same vessel, relative to this file
``  .Lambda``                   diagonal of Lambda as above (the leak is not in the PID; not the
                                PID spec's ``tuning.Lambda``, the relative damping of (5.63))
``analysis``                    as for pole placement (``rmax_rtol``, ``channels``), applied to
                                the r = 0 linearisation
==============================  ===================================================================
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np

from dpdesign.certify.rmax import DEFAULT_RTOL
from dpdesign.control.backstepping import (
    COMMUTE_RTOL,
    PARAMETERS,
    BacksteppingLaw,
    BacksteppingSpec,
    LawError,
    PidMatch,
    validate_law,
)
from dpdesign.control.backstepping import METHOD as BACKSTEPPING_METHOD
from dpdesign.control.closedloop import DOF, INPUT_ALIASES, OUTPUT_ALIASES, AccelerationFilter, filter_condition
from dpdesign.control.design import DEFAULT_CHANNELS, AnalysisSettings, RobustLyapunov, Tuning
from dpdesign.control.pole_placement import METHOD as POLE_PLACEMENT_METHOD
from dpdesign.control.pole_placement import PolePlacementSpec
from dpdesign.core.diagnostics import SpecWarning, WarningCode
from dpdesign.core.validate import Loaded, Node, description_of, design_name, expect_schema, referenced_file
from dpdesign.files.reader import SpecReader
from dpdesign.modelling.plausibility import omega_warnings

CONTROLLER_SCHEMA = "dpdesign.controller/1"
METHODS = (POLE_PLACEMENT_METHOD,)


def diag_or_matrix(node: Node, units: str) -> np.ndarray:
    """A 3 x 3 matrix given as its diagonal (3 numbers), as rows, or as ``{diag: [...]}``."""
    if isinstance(node.value, list) and node.value and not isinstance(node.value[0], list):
        return np.diag(node.vector(3, units))
    return node.matrix(3, 3, units, allow_diag=True)


def parse_filter(node: Node, n_ya: int) -> AccelerationFilter:
    """``acceleration_feedback.filter``: the low-pass (5.52) or a state-space filter (5.44)."""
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


def parse_measured_filter(af: Node) -> tuple[list[int], AccelerationFilter]:
    """``acceleration_feedback.measured`` and ``.filter``: the measured DOFs and the filter with
    its projection Pi of the measured accelerations."""
    measured = [DOF.index(n.string(DOF)) for n in af["measured"].list(1, 3)]
    if len(set(measured)) != len(measured):
        raise af["measured"].fail("distinct degrees of freedom")
    f0 = parse_filter(af["filter"], len(measured))
    Pi = np.zeros((len(measured), 3))
    for k, i in enumerate(measured):
        Pi[k, i] = 1.0
    return measured, AccelerationFilter(f0.A_f, f0.B_f, Pi, f0.kind, f0.T_f_s)


def filter_warnings(af: Node, M: np.ndarray, D: np.ndarray, filt: AccelerationFilter) -> tuple[SpecWarning, ...]:
    """(5.54) on ``acceleration_feedback.filter`` (:func:`dpdesign.control.closedloop.filter_condition`):
    a warning naming the key when T_f is not small against min(m11/d11, m22/d22)."""
    cond = filter_condition(M, D, filt)
    if cond is None or cond.ok:
        return ()
    fnode = af["filter"]
    key = f"{fnode.path}.T_f_s" if filt.T_f_s is not None else f"{fnode.path}.A_f"
    value = f"{cond.T_f_s:g} s"
    what = f"{key} = {value}" if filt.T_f_s is not None else \
        f"{key} (slowest filter time constant {cond.T_f_s:.4g} s)"
    msg = (f"{what} breaks (5.54): the acceleration filter's time constant must be small against the vessel's "
           f"surge and sway time constants (vessel's min(m11/d11, m22/d22) = {cond.vessel_s:.4g} s; taken as "
           f"T_f <= {cond.limit_s:.4g} s); the filtered acceleration then lags the motion it should feed back "
           "and the r_max bracket may be wide")
    return (SpecWarning(WarningCode.FILTER_TIME_CONSTANT, fnode.file, key, value, msg,
                        f"a filter time constant of at most {cond.limit_s:.4g} s", equation="(5.54)"),)


def parse_analysis(root: Node) -> AnalysisSettings:
    """The optional ``analysis`` mapping: r_max bracket tolerance and the norm channels."""
    rtol = DEFAULT_RTOL
    channels: tuple[tuple[str, str], ...] = DEFAULT_CHANNELS
    if root.has("analysis"):
        an = root["analysis"].mapping(["rmax_rtol", "channels", "robust_lyapunov"])
        if an.has("rmax_rtol"):
            rtol = an["rmax_rtol"].number(minimum=1e-6, maximum=0.1)
        if an.has("channels"):
            chs = []
            for c in an["channels"].list(1):
                c.mapping(["input", "output"], ["input", "output"])
                chs.append((c["input"].string(sorted(INPUT_ALIASES)), c["output"].string(sorted(OUTPUT_ALIASES))))
            channels = tuple(chs)
        if an.has("robust_lyapunov"):
            lyap = RobustLyapunov(an["robust_lyapunov"].string([k.value for k in RobustLyapunov]))
            return AnalysisSettings(rtol, channels, lyap)
    return AnalysisSettings(rtol, channels)


def parse_pole_placement(loaded: Loaded, reader: SpecReader) -> PolePlacementSpec:
    """A ``method: pole-placement`` spec (keys in the module docstring)."""
    path = loaded.path
    root = Node(loaded.data, str(path))
    root.mapping(["schema", "name", "description", "vessel", "method", "tuning", "acceleration_feedback",
                  "analysis"], ["schema", "name", "vessel", "method", "tuning"])
    expect_schema(root, CONTROLLER_SCHEMA)
    name = design_name(root)
    root["method"].string(METHODS)
    vessel = reader.vessel(referenced_file(root, "vessel", path, "vessel spec"))
    M = vessel.M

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
    Ki = diag_or_matrix(t["Ki"], "N/(m s)") if t.has("Ki") else None
    Ki_bar = diag_or_matrix(t["Ki_bar"], "1/s^3") if t.has("Ki_bar") else None

    gamma = None
    if root.has("acceleration_feedback"):
        af = root["acceleration_feedback"].mapping(["measured", "gain_fraction", "Ka", "filter"],
                                                   ["measured", "filter"])
        measured, filt = parse_measured_filter(af)
        n_ya = len(measured)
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
    warns = filter_warnings(root["acceleration_feedback"], M, vessel.D, filt) if filt.n_a else ()
    warns = omega_warnings(np.diag(Omega), vessel, t.file, f"{t.path}.Omega_rad_s") + warns

    spec = PolePlacementSpec(name=name, description=description_of(root), vessel=vessel,
                             tuning=Tuning(Omega, Lambda, Ki, Ki_bar, gamma), Ka=Ka, filter=filt,
                             analysis=parse_analysis(root), path=Path(path), sha256=loaded.sha256,
                             warnings=warns)
    ev = np.linalg.eigvals(spec.M_a).real
    if np.min(ev) <= 0:
        raise root["acceleration_feedback"].fail("acceleration gains that keep the virtual mass "
                                                 "M_a = M + Ka H_f(0) Pi positive", f"eigenvalues {ev.tolist()}")
    return spec


def checked_law(build: Callable[[], BacksteppingLaw], blame: Mapping[str | None, Node]) -> BacksteppingLaw:
    """The law ``build()`` gives, validated against Theorem 5.5; a
    :class:`~dpdesign.control.backstepping.LawError` is reported at the key ``blame`` gives for
    its parameter."""
    try:
        law = build()
        validate_law(law)
        return law
    except LawError as exc:
        raise blame[exc.parameter].fail(exc.expected, exc.found) from None


def _diag3(node: Node, units: str, equal12: str | None) -> np.ndarray:
    v = node.vector(3, units)
    if equal12 is not None and not np.isclose(v[0], v[1], rtol=COMMUTE_RTOL, atol=0.0):
        raise node.fail(f"equal surge and sway entries ({equal12})", f"{v.tolist()}")
    return np.diag(v)


def parse_backstepping(loaded: Loaded, reader: SpecReader) -> BacksteppingSpec:
    """A ``method: backstepping`` spec (keys in :mod:`dpdesign.control.backstepping`); the
    ``match`` rule reads the PID spec it names (parsed, not designed: the spec's ``pid_match``, which
    the synthesis resolves, :func:`dpdesign.control.backstepping.matched`)."""
    path = loaded.path
    root = Node(loaded.data, str(path))
    root.mapping(["schema", "name", "description", "vessel", "method", "parameters", "match", "analysis"],
                 ["schema", "name", "vessel", "method"])
    expect_schema(root, CONTROLLER_SCHEMA)
    name = design_name(root)
    root["method"].string([BACKSTEPPING_METHOD])
    vessel = reader.vessel(referenced_file(root, "vessel", path, "vessel spec"))
    if np.any(vessel.G != 0):
        raise root["vessel"].fail("a vessel without mooring stiffness G (Theorem 5.5 is for (5.14)-(5.15))",
                                  f"G = {vessel.G.tolist()}")
    M, D_L = vessel.M, vessel.D
    if root.has("parameters") == root.has("match"):
        raise root.fail("exactly one of the keys 'parameters' and 'match'",
                        "both" if root.has("parameters") else "neither")
    match = None
    if root.has("parameters"):
        pn = root["parameters"].mapping(PARAMETERS, PARAMETERS)
        given = BacksteppingLaw(
            Delta1=_diag3(pn["Delta1"], "N/(m s^2)", "(5.77): Delta1 commutes with R(psi)"),
            Delta2=_diag3(pn["Delta2"], "N/m", "Theorem 5.5: Delta2 commutes with R(psi)"),
            C12=diag_or_matrix(pn["C12"], "1/s"),
            C2=diag_or_matrix(pn["C2"], "N s/m"),
            Lambda=_diag3(pn["Lambda"], "1/s", "(B.53): Delta1 Lambda commutes with R(psi)"),
            M=M.copy(), D_L=D_L.copy())
        law = checked_law(lambda: given, {k: pn[k] for k in PARAMETERS})
    else:
        mn = root["match"].mapping(["pid_spec", "Lambda"], ["pid_spec", "Lambda"])
        Lambda = _diag3(mn["Lambda"], "1/s", "(B.53): Delta1 Lambda commutes with R(psi)")
        pid_path = referenced_file(mn, "pid_spec", path, "pole-placement controller spec")
        pid_kind = reader.load(pid_path, kind="controller spec").data.get("method")
        if pid_kind != POLE_PLACEMENT_METHOD:
            raise mn["pid_spec"].fail("a 'method: pole-placement' spec", f"method {pid_kind!r}")
        pid = reader.parsed(pid_path, lambda ld: parse_pole_placement(ld, reader), role="design",
                            kind="controller spec")   # parsed; the synthesis designs it (control.backstepping.matched)
        if pid.Ka.size:
            raise mn["pid_spec"].fail("a commutating PID without acceleration_feedback (the backstepping law "
                                      "has no Ka)", f"Ka of shape {pid.Ka.shape}")
        for key, mine, theirs in (("M", M, pid.vessel.M), ("D", D_L, pid.vessel.D)):
            if not np.allclose(mine, theirs, rtol=1e-12, atol=0.0):
                raise mn["pid_spec"].fail(f"a PID designed for the same vessel model ({key} of {vessel.source})",
                                          f"{key} = {theirs.tolist()}")
        pid_match = PidMatch(pid, Lambda, pid_path, mn["pid_spec"].string(), mn.file, mn.path, mn["Lambda"].path)
        return BacksteppingSpec(name=name, description=description_of(root), vessel=vessel, law=None, match=None,
                                analysis=parse_analysis(root), path=Path(path), sha256=loaded.sha256,
                                pid_match=pid_match)
    return BacksteppingSpec(name=name, description=description_of(root), vessel=vessel, law=law, match=match,
                            analysis=parse_analysis(root), path=Path(path), sha256=loaded.sha256)
