"""The library interface: what ``import dpdesign`` offers (lazily, see ``dpdesign/__init__.py``).
Paths in the examples are relative to a clone of the repository (they are run as doctests there).

    import dpdesign
    gf = dpdesign.load_gains("tests/golden/cs2-pid.gains.yaml")   # GainFile or ObserverGainFile
    sys = dpdesign.closed_loop_ss(gf)                              # python-control StateSpace
    res = dpdesign.synthesise("specs/controllers/cs2-pid.yaml")    # what ``dpdesign synth`` computes
    dpdesign.export(["tests/golden/cs2-pid.gains.yaml"], "out", fmt="mat")

Every function is a thin layer over the pipelines and file readers the commands use
(:mod:`dpdesign.pipeline.synth`, :mod:`dpdesign.pipeline.inputs`, :mod:`dpdesign.files.specs`,
:mod:`dpdesign.files.gainfile`, :mod:`dpdesign.files.export`); errors are the :mod:`dpdesign.core.errors` exceptions the
commands map to exit codes.  The closed loop and the observer as python-control systems, and
the ``.mat`` / JSON export, are described in docs/handoff.md.
"""

from __future__ import annotations

from pathlib import Path

from dpdesign.control.design import Design
from dpdesign.control.law import ControlLaw
from dpdesign.core.errors import InputError
from dpdesign.files.export import NamedSystem, closed_loop_system, export_document, observer_system, write_exports
from dpdesign.files.gainfile import GainFile, LtiGainFile
from dpdesign.files.observer_gains import ObserverGainFile
from dpdesign.files.specs import DesignSpec, read_spec
from dpdesign.pipeline import synth as pipeline_synth
from dpdesign.pipeline.inputs import read_gains
from dpdesign.pipeline.synth import ObserverSynth

__all__ = ["closed_loop_ss", "closed_loop_system", "export", "load_gains", "load_spec", "observer_ss",
           "observer_system", "synthesise"]

PathLike = str | Path


def load_gains(path: PathLike) -> GainFile | ObserverGainFile | LtiGainFile:
    """Read a gain file, whichever kind it is (by its ``schema`` and ``kind`` keys).

    Parameters
    ----------
    path : str or Path
        A gain file written by ``dpdesign synth`` (``dpdesign.gains/1`` or
        ``dpdesign.observer-gains/1``).

    Returns
    -------
    GainFile or ObserverGainFile or LtiGainFile
        A controller's :class:`GainFile` (its control law with the design model: gains
        Ki, Kp, Kd, Ka of (5.13) / (5.49), M, D, the acceleration filter), an observer's
        :class:`ObserverGainFile` (its stored r_max certificate of Theorem 4.2 re-verified in
        float64 on reading) or a ``kind: lti-plant`` file's :class:`LtiGainFile`.

    Raises
    ------
    dpdesign.core.errors.GainFileError
        The file is missing, not YAML, or a key is missing or malformed (the error names the
        file and the key path); an observer's stored certificate fails its re-check.

    Examples
    --------
    >>> import dpdesign
    >>> g = dpdesign.load_gains("tests/golden/cs2-pid.gains.yaml")
    >>> type(g).__name__, g.name, g.Kp.shape, g.yaw_rate_limit_deg_s
    ('GainFile', 'cs2-pid', (3, 3), 60.0)
    >>> type(dpdesign.load_gains("tests/golden/cs2-imu.gains.yaml")).__name__
    'ObserverGainFile'
    """
    return read_gains(path, allow_lti=True)


def load_spec(path: PathLike) -> DesignSpec:
    """Read a design spec into its typed form, without designing anything.

    Parameters
    ----------
    path : str or Path
        A controller or observer spec (``dpdesign.controller/1``, ``dpdesign.observer/1``;
        docs/spec-reference.md), with the vessel spec it names.

    Returns
    -------
    DesignSpec
        The typed spec of its method: a pole-placement, backstepping, LMI or observer spec.

    Raises
    ------
    dpdesign.core.errors.SpecError
        A missing, misspelt or out-of-range key (named with its file and key path).

    Examples
    --------
    >>> import dpdesign
    >>> s = dpdesign.load_spec("specs/controllers/cs2-pid.yaml")
    >>> type(s).__name__, s.name
    ('PolePlacementSpec', 'cs2-pid')
    """
    return read_spec(path)


def synthesise(spec: PathLike | DesignSpec):
    """Design, certify and document a spec: what ``dpdesign synth`` computes, without writing.

    Parameters
    ----------
    spec : str, Path or DesignSpec
        A spec file, or a spec already read by :func:`load_spec`.

    Returns
    -------
    SynthResult or ObserverSynth
        For a controller: the ``design`` (gains and closed loop (5.21) / (5.50)), its
        ``analysis`` (poles, the certified r_max bracket of Corollary 5.1, the norms of every
        channel) and the gain ``document`` ``dpdesign synth`` writes; for an observer its
        design, certificate and document.

    Raises
    ------
    dpdesign.core.errors.SpecError
        A bad spec.
    dpdesign.core.errors.InputError
        ``spec`` is neither a path nor a spec read by :func:`load_spec` (the error names ``spec``).
    dpdesign.core.errors.InfeasibleError
        The LMIs are proved infeasible (with the conflicting constraints and what to relax).
    dpdesign.core.errors.NumericalError
        No solver attempt gives a decided, certified answer.

    Examples
    --------
    >>> import math, dpdesign
    >>> res = dpdesign.synthesise("specs/controllers/cs2-pid.yaml")
    >>> rmax = res.analysis.rmax                 # certified lower end of the bracket, rad/s
    >>> round(math.degrees(rmax.rmax_rad_s))     # Cybership II PID, deg/s
    909
    >>> rmax.rmax_rad_s < rmax.upper_rad_s <= rmax.rmax_rad_s * (1 + rmax.rtol)
    True
    """
    return pipeline_synth.synthesise_file(spec) if isinstance(spec, (str, Path)) else pipeline_synth.synthesise(spec)


def _controller(source) -> NamedSystem:
    if isinstance(source, (str, Path)):
        source = load_gains(source)
    if isinstance(source, ControlLaw):
        return closed_loop_system(source.closed_loop(), source.name)
    design = getattr(source, "design", None) or source   # a synthesis result carries its design
    if isinstance(design, Design):
        return closed_loop_system(design.closed_loop, design.name)
    raise InputError(str(getattr(source, "path", None) or type(source).__name__), None,
                     "a DP controller gain file, control law or design (dpdesign.gains/1)",
                     _what(source))


def _observer(source) -> NamedSystem:
    if isinstance(source, (str, Path)):
        source = load_gains(source)
    if isinstance(source, ObserverGainFile):
        return observer_system(source)
    if isinstance(source, ObserverSynth):
        s = source.inner.design.system
        return NamedSystem(source.name, s.A, s.B, s.C, s.D, tuple(s.states), tuple(s.inputs), tuple(s.outputs))
    raise InputError(str(getattr(source, "path", None) or type(source).__name__), None,
                     "an observer gain file or observer design (dpdesign.observer-gains/1)", _what(source))


def _what(source) -> str:
    if isinstance(source, ObserverGainFile):
        return "an observer gain file"
    if isinstance(source, LtiGainFile):
        return "a 'kind: lti-plant' gain file"
    if isinstance(source, ControlLaw):
        return "a controller gain file"
    return f"a {type(source).__name__}"


def closed_loop_ss(gainfile):
    """The closed loop (5.21) / (5.50) of a controller as a python-control ``StateSpace``.

    Parameters
    ----------
    gainfile : str, Path, GainFile, ControlLaw, Design or SynthResult
        A controller gain file (path or read), a control law, a design or a synthesis result.

    Returns
    -------
    control.StateSpace
        States [xi, eta_e, nu_e, a_f], inputs ``w_surge, w_sway, w_yaw``, outputs the states
        and ``tau_surge, tau_sway, tau_yaw``; ``sys[['x'], ['w_surge']]`` is the gain file's
        channel ``w_surge->x``.

    Raises
    ------
    dpdesign.core.errors.InputError
        An observer's or an lti-plant gain file, or another object.

    Examples
    --------
    >>> import control, dpdesign
    >>> cl = dpdesign.closed_loop_ss("tests/golden/cs2-pid.gains.yaml")
    >>> cl.nstates, cl.input_labels
    (9, ['w_surge', 'w_sway', 'w_yaw'])
    >>> bool(max(p.real for p in cl.poles()) < 0)
    True
    """
    return _controller(gainfile).statespace()


def observer_ss(observer_gainfile):
    """The linear observer (the 4.3 form, A_z of (4.90)) of an observer as a python-control
    ``StateSpace``.

    Parameters
    ----------
    observer_gainfile : str, Path, ObserverGainFile or ObserverSynth
        An observer gain file (path or read) or an observer synthesis result.

    Returns
    -------
    control.StateSpace
        Inputs the measurements ``y_*`` and the thrust ``tau_*``, outputs the estimates.

    Raises
    ------
    dpdesign.core.errors.InputError
        A controller's gain file or another object.

    Examples
    --------
    >>> import dpdesign
    >>> ob = dpdesign.observer_ss("tests/golden/cs2-imu.gains.yaml")
    >>> ob.input_labels[:3], ob.output_labels[:3]
    (['y_x', 'y_y', 'y_psi'], ['x_hat', 'y_hat', 'psi_hat'])
    """
    return _observer(observer_gainfile).statespace()


def export(gainfiles: list[PathLike], out: PathLike, fmt: str = "mat") -> list[Path]:
    """Write gain files for MATLAB or other tools (``dpdesign export``; docs/handoff.md).

    Parameters
    ----------
    gainfiles : list of str or Path
        Controller or observer gain files.
    out : str or Path
        The output directory (created if needed).
    fmt : {"mat", "json"}
        ``.mat`` (MATLAB, read by ``load``) or JSON.

    Returns
    -------
    list of Path
        One ``out/<name>.<fmt>`` per gain file; all are written or none (atomically).

    Raises
    ------
    dpdesign.core.errors.GainFileError
        A gain file that does not read (nothing is written then).
    dpdesign.core.errors.InputError
        An unknown ``fmt`` (named as the command's ``--format``; nothing is written).

    Examples
    --------
    >>> import tempfile, dpdesign
    >>> with tempfile.TemporaryDirectory() as d:
    ...     [p.name for p in dpdesign.export(["tests/golden/cs2-pid.gains.yaml"], d)]
    ['cs2-pid.mat']
    """
    docs = [export_document(read_gains(p)) for p in gainfiles]
    return write_exports(docs, Path(out), fmt)
