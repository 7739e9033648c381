"""What the commands read, through the pipeline: the readers of :mod:`dpdesign.files` (which
parse and validate, and return stored certificates as data) and the steps that turn a parsed file
into what a command uses: the float64 re-verification of an observer gain file's stored
certificates (Theorem 4.2, (4.92), the bounded-real lemma) and of the observer gain file a scenario
reads.  The command line reads files only through this module and the other pipelines."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from dpdesign.certify.rmax import CertificateCheck, check_certificate
from dpdesign.core.errors import GainFileError
from dpdesign.files.gain_views import GainFileKind
from dpdesign.files.reader import SpecReader
from dpdesign.files.serialise import dump_gain_document

if TYPE_CHECKING:
    from dpdesign.allocation.allocator import AllocationResult
    from dpdesign.certify.pdl import PdlCheck
    from dpdesign.files.allocation_csv import Demands
    from dpdesign.files.campaign_spec import Campaign
    from dpdesign.files.gainfile import GainFile, LtiGainFile
    from dpdesign.files.observer_gains import ObserverGainFile, StoredGainStep
    from dpdesign.files.project import Project
    from dpdesign.files.specs import DesignSpec
    from dpdesign.modelling.vessel import Vessel
    from dpdesign.observer.linear import ObserverMatrices
    from dpdesign.observer.spec import ObserverSpec
    from dpdesign.sim.scenario import Scenario

# the readers are imported where they are called: a command loads only those it uses


def verify_observer_gains(gf: ObserverGainFile) -> CertificateCheck:
    """Re-check the stored certificates of an observer gain file in float64 and refuse the file
    (:class:`~dpdesign.core.errors.GainFileError`, exit 2, naming the key) when one fails: the
    r_max certificate P at the stored rate (Theorem 4.2, (4.92)), then the LMI gain step's (objective
    rmax: (4.92) at the stored rate; decay and noise: for A + alpha I; noise also the bounded-real P of
    each position channel on its states).

    Parameters
    ----------
    gf : ObserverGainFile
        The file as :mod:`dpdesign.files.observer_gains` read it.

    Returns
    -------
    CertificateCheck
        The float64 re-check of the r_max certificate (passed).
    """
    from dpdesign.files.observer_gains import stored_gain_step

    mats = gf.state_space
    chk = check_certificate(mats.A, mats.S_z, gf.rmax.P, gf.rmax.rad_s)
    if not chk.ok:
        raise GainFileError(str(gf.path), "rmax.certificate", "a certificate P that proves the stored r_max "
                            "(Theorem 4.2, (4.92))", f"a failed float64 re-check {chk.as_dict()}")
    step = stored_gain_step(gf)
    if step is not None:
        _verify_gain_step(gf, step)
    return chk


def stored_hull_checks(gf: GainFile) -> dict[str, tuple[float, PdlCheck]]:
    """The hull H-inf bounds a controller gain file's ``robust`` section states with their
    certificates (``hinf_upper_certificate``: one P_i per vertex), each re-verified in float64 for the
    file's gains over its loading vertices without solving
    (:func:`~dpdesign.control.robust.check_hull_of`): {channel label: (bound, check)}; empty without a
    loading set or stored certificates."""
    from dpdesign.control.robust import check_hull_of

    out: dict[str, tuple[float, PdlCheck]] = {}
    if gf.robust is None or gf.loading is None:
        return out
    for label, w in gf.robust.worst_case_norms.items():
        h = w.hull
        if h is None or h.certificate is None or h.hinf_upper is None:
            continue
        inp, _, outp = label.partition("->")
        out[label] = (h.hinf_upper, check_hull_of(gf, gf.loading, (inp, outp), h.hinf_upper,
                                                  [P for _, P in h.certificate.P], h.certificate.io_scale))
    return out


def _verify_gain_step(gf: ObserverGainFile, step: StoredGainStep) -> None:
    from dpdesign.files.observer_gains import GainStepObjective
    from dpdesign.observer.lmi_noise import brl_check

    mats = gf.state_space
    A, B, C, S_z = mats.A, mats.B, mats.C, mats.S_z
    n = A.shape[0]
    shifted = step.objective in (GainStepObjective.DECAY, GainStepObjective.NOISE)
    chk = check_certificate(A + step.shift * np.eye(n) if shifted else A, S_z, step.P, step.r_rad_s)
    if not chk.ok:
        raise GainFileError(str(gf.path), "free_gain_synthesis.gain_step_certificate", "a P that proves the stored "
                            "gain step at the stored gains (Theorem 4.2, (4.92))",
                            f"a failed float64 re-check {chk.as_dict()}")
    ins, outs = list(mats.inputs), list(mats.outputs)
    for k, ch in enumerate(step.channels):
        idx = ch.states
        c = brl_check(A[np.ix_(idx, idx)], B[idx, ins.index(ch.inp)], C[outs.index(ch.out), idx], ch.P,
                      step.level_factor * ch.gain, ch.label)
        if not c.ok:
            raise GainFileError(str(gf.path), f"free_gain_synthesis.details.bounded_real_P[{k}]", "a P that proves "
                                f"the stored gain of {ch.label} (bounded-real lemma)", f"a failed float64 re-check "
                                f"{c.as_dict()}")


def read_gains(path: str | Path, verify_observer: bool = True,
               allow_lti: bool = False) -> GainFile | ObserverGainFile | LtiGainFile:
    """A controller or an observer gain file, by its schema, read once
    (:func:`~dpdesign.files.gainfile.read_gain_file`).

    Parameters
    ----------
    path : str or Path
        The gain file.
    verify_observer : bool
        Refuse an observer gain file whose stored certificates fail their float64 re-check
        (:func:`verify_observer_gains`); ``rmax check`` recomputes r_max instead.
    allow_lti : bool
        Read a ``kind: lti-plant`` file (else refused naming its ``kind``).

    Returns
    -------
    GainFile or ObserverGainFile or LtiGainFile
        The typed gain file.
    """
    from dpdesign.files.gainfile import read_gain_file
    from dpdesign.files.observer_gains import ObserverGainFile

    gf = read_gain_file(path, allow_lti=allow_lti)
    if verify_observer and isinstance(gf, ObserverGainFile):
        verify_observer_gains(gf)
    return gf


def load_observer_gains(path: str | Path, verify: bool = True) -> ObserverGainFile:
    """An observer gain file, its stored certificates re-verified (``verify``, :func:`verify_observer_gains`).

    Parameters
    ----------
    path : str or Path
        The observer gain file.
    verify : bool
        Refuse the file when a stored certificate fails its float64 re-check.

    Returns
    -------
    ObserverGainFile
        The typed observer gain file.
    """
    from dpdesign.files.observer_gains import load_observer_gain_file

    gf = load_observer_gain_file(path)
    if verify:
        verify_observer_gains(gf)
    return gf


def read_scenario(path: str | Path, reader: SpecReader | None = None) -> Scenario:
    """A scenario file (:func:`~dpdesign.files.scenario_spec.load_scenario`, through ``reader``),
    the observer gain file its estimator reads re-verified (:func:`verify_observer_gains`).

    Parameters
    ----------
    path : str or Path
        The scenario file.
    reader : SpecReader, optional
        The reader of the command (each file read once).

    Returns
    -------
    Scenario
        The typed scenario.
    """
    from dpdesign.files.scenario_spec import load_scenario

    reader = reader or SpecReader()
    return _ready(load_scenario(path, reader), reader)


def _ready(scn: Scenario, reader: SpecReader) -> Scenario:
    """A parsed scenario ready to simulate: its observer gain file (as the parse read it) re-verified,
    the observer of its observer spec designed."""
    from dpdesign.files.scenario_spec import scenario_observer_gains

    gf = scenario_observer_gains(scn, reader)
    if gf is not None:
        verify_observer_gains(gf)
    return with_designed_observer(scn)


def observer_matrices_from_spec(path: str | Path, reader: SpecReader | None = None) -> ObserverMatrices:
    """The simplified observer (4.4) of the observer spec at ``path``, designed, as a state space.

    Parameters
    ----------
    path : str or Path
        An observer spec without ``loop_design``.
    reader : SpecReader, optional
        The reader of the command (each file read once).

    Returns
    -------
    ObserverMatrices
        The observer's state space (A_z of (4.90)) with its input and output names.

    Raises
    ------
    SpecError
        The spec is invalid, or has a ``loop_design`` section (exit 2).
    """
    from dpdesign.files.observer_spec import simulated_observer_spec

    return _designed(simulated_observer_spec(path, reader))


def _designed(spec: ObserverSpec) -> ObserverMatrices:
    from dpdesign.observer.linear import observer_matrices_from_system
    from dpdesign.observer.synth import design_observer

    return observer_matrices_from_system(design_observer(spec).system, spec.name)


def with_designed_observer(scn: Scenario) -> Scenario:
    """``scn`` with the observer of its ``estimator.observer_spec`` designed (parsing only parses it);
    a scenario without one is returned as it is.

    Parameters
    ----------
    scn : Scenario
        A parsed scenario.

    Returns
    -------
    Scenario
        The scenario ready to simulate.
    """
    from dataclasses import replace

    est = scn.estimator
    if est.observer is not None or est.observer_design is None:
        return scn
    return replace(scn, estimator=replace(est, observer=_designed(est.observer_design), observer_design=None))


def read_campaign(path: str | Path, reader: SpecReader | None = None) -> Campaign:
    """A campaign file (:func:`~dpdesign.files.campaign_spec.load_campaign`, through ``reader``), the
    observer gain file of its scenario re-verified (:func:`verify_observer_gains`).

    Parameters
    ----------
    path : str or Path
        The campaign file.
    reader : SpecReader, optional
        The reader of the command (each file read once).

    Returns
    -------
    Campaign
        The typed campaign.
    """
    from dataclasses import replace

    from dpdesign.files.campaign_spec import load_campaign

    reader = reader or SpecReader()
    c = load_campaign(path, reader)
    return replace(c, scenario=_ready(c.scenario, reader))


def read_spec(path: str | Path, reader: SpecReader) -> DesignSpec:
    """A design spec, parsed into its typed spec without designing anything
    (:func:`dpdesign.files.specs.read_spec`)."""
    from dpdesign.files.specs import read_spec as parse

    return parse(path, reader)


def load_vessel(path: str | Path) -> Vessel:
    """A vessel spec (:func:`dpdesign.files.vessel_spec.load_vessel`)."""
    from dpdesign.files.vessel_spec import load_vessel as parse

    return parse(path)


def load_project(path: str | Path) -> Project:
    """A project file of ``dpdesign build`` (:func:`dpdesign.files.project.load_project`)."""
    from dpdesign.files.project import load_project as parse

    return parse(path)


def read_demands(path: str | Path) -> Demands:
    """The force demands of ``dpdesign allocate`` (:func:`dpdesign.files.allocation_csv.read_demands`)."""
    from dpdesign.files.allocation_csv import read_demands as parse

    return parse(path)


def write_setpoints(path: str | Path, t: np.ndarray, res: AllocationResult, rudder_names: set[str]) -> Path:
    """The set-points of ``dpdesign allocate`` (:func:`dpdesign.files.allocation_csv.write_setpoints`)."""
    from dpdesign.files.allocation_csv import write_setpoints as write

    return write(path, t, res, rudder_names)


def export_formats() -> tuple[str, ...]:
    """The formats of ``dpdesign export`` (:data:`dpdesign.files.export.FORMATS`)."""
    from dpdesign.files.export import FORMATS

    return tuple(FORMATS)


def export_document(gf: GainFile | ObserverGainFile) -> dict:
    """The hand-off document of a gain file (:func:`dpdesign.files.export.export_document`)."""
    from dpdesign.files.export import export_document as doc

    return doc(gf)


def write_exports(docs: list[dict], out: str | Path, fmt: str) -> list[Path]:
    """Write the hand-off documents (:func:`dpdesign.files.export.write_exports`, all or nothing)."""
    from dpdesign.files.export import write_exports as write

    return write(docs, out, fmt)


__all__ = ["verify_observer_gains", "read_gains", "load_observer_gains", "read_scenario", "read_campaign",
           "SpecReader", "read_spec", "load_vessel", "load_project", "read_demands", "write_setpoints",
           "export_formats", "export_document", "write_exports", "dump_gain_document", "GainFileKind"]
