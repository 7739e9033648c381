"""The library interface: what ``import dpdesign`` offers (lazily, see ``dpdesign/__init__.py``).

    import dpdesign
    gf = dpdesign.load_gains("tests/golden/cs2-pid.gains.yaml")   # GainFile or ObserverGainFile
    sys = dpdesign.closed_loop_ss(gf)                              # python-control StateSpace
    res = dpdesign.synthesise("specs/controllers/cs2-pid.yaml")    # what ``dpdesign synth`` computes
    dpdesign.export(["tests/golden/cs2-pid.gains.yaml"], "out", fmt="mat")

Every function is a thin layer over the pipelines and file readers the commands use
(:mod:`dpdesign.pipeline.synth`, :mod:`dpdesign.files.specs`, :mod:`dpdesign.files.gainfile`,
:mod:`dpdesign.files.export`); errors are the :mod:`dpdesign.core.errors` exceptions the
commands map to exit codes.  The closed loop and the observer as python-control systems, and
the ``.mat`` / JSON export, are described in docs/handoff.md.
"""

from __future__ import annotations

from pathlib import Path

from dpdesign.control.design import Design
from dpdesign.control.law import ControlLaw
from dpdesign.core.errors import InputError
from dpdesign.files.export import NamedSystem, closed_loop_system, export_document, observer_system, write_exports
from dpdesign.files.gainfile import GainFile, LtiGainFile, read_gain_file
from dpdesign.files.observer_gains import ObserverGainFile
from dpdesign.files.specs import DesignSpec, read_spec
from dpdesign.pipeline.synth import ObserverSynth, synthesize, synthesize_file

__all__ = ["closed_loop_ss", "closed_loop_system", "export", "load_gains", "load_spec", "observer_ss",
           "observer_system", "synthesise"]

PathLike = str | Path


def load_gains(path: PathLike) -> GainFile | ObserverGainFile | LtiGainFile:
    """A gain file by its schema: a controller's :class:`GainFile` (a control law with its
    design model), an observer's :class:`ObserverGainFile` (its stored certificate re-verified)
    or a ``kind: lti-plant`` file's :class:`LtiGainFile`."""
    return read_gain_file(path, allow_lti=True)


def load_spec(path: PathLike) -> DesignSpec:
    """The typed design spec of a spec file (pole placement, backstepping, LMI, observer)."""
    return read_spec(path)


def synthesise(spec: PathLike | DesignSpec):
    """Design, certify and document a spec (a path or a :func:`load_spec` result): the result
    ``dpdesign synth`` writes, with its gain ``document``."""
    return synthesize_file(spec) if isinstance(spec, (str, Path)) else synthesize(spec)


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
    """The closed loop (5.21) / (5.50) of a controller gain file (a path, a :class:`GainFile`,
    a control law, a design or a synthesis result) as a python-control ``StateSpace``: states
    [xi, eta_e, nu_e, a_f], inputs w_surge, w_sway, w_yaw, outputs the states and
    tau_surge, tau_sway, tau_yaw; ``sys[['x'], ['w_surge']]`` is the gain file's channel
    ``w_surge->x``."""
    return _controller(gainfile).statespace()


def observer_ss(observer_gainfile):
    """The linear observer of an observer gain file (a path, an :class:`ObserverGainFile` or an
    observer synthesis result) as a python-control ``StateSpace``: inputs the measurements
    y_* and the thrust tau_*, outputs the estimates."""
    return _observer(observer_gainfile).statespace()


def export(gainfiles: list[PathLike], out: PathLike, fmt: str = "mat") -> list[Path]:
    """``dpdesign export``: one ``out/<name>.mat`` (or ``.json``) per gain file, all or nothing."""
    docs = [export_document(read_gain_file(p)) for p in gainfiles]
    return write_exports(docs, Path(out), fmt)
