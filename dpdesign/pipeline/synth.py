"""Synthesis pipeline: typed spec -> design -> analysis -> gain document (no file I/O but the
reading of the spec).

:func:`synthesise` dispatches on the type of the parsed spec
(:func:`dpdesign.files.specs.read_spec`): pole placement (5.4.2), backstepping (5.5), LMI
designs of a DP plant or of any LTI plant (5.3.2) and wave-filtering observers (chapter 4).
Every result has a ``name``, a gain ``document``, a one-line ``progress_line()``, a
``summary()`` for ``--json`` and the ``warnings`` of its spec and vessel (thesis conditions broken,
likely unit mistakes) and of its gains (impractical), :class:`dpdesign.core.diagnostics.SpecWarning`;
not stored in the gain file, whose format has no place for them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np

from dpdesign.certify.rmax import RmaxResult
from dpdesign.control.analysis import Analysis, analyse, reported_rmax
from dpdesign.control.backstepping import RMAX_SCOPE, BacksteppingSpec, design_backstepping, matched
from dpdesign.control.design import Design, RobustLyapunov
from dpdesign.control.lmi.design import LTI_KIND, DpLmiSpec, LtiPlantSpec, design_dp_lmi, design_lti_lmi
from dpdesign.control.lmi.plant import DpPlant
from dpdesign.control.lmi.results import LmiResult
from dpdesign.control.observer_loop import LoopObserverSpec, LoopOutcome, design_loop_observer
from dpdesign.control.pole_placement import PolePlacementSpec, design_pole_placement
from dpdesign.control.robust import robust_analysis
from dpdesign.control.sampling import design_law, sampled_certificates
from dpdesign.core.diagnostics import PLAUSIBILITY_CODES, SpecWarning, unique
from dpdesign.core.errors import ImplausibleInputError, InfeasibleError, InputError, NumericalError
from dpdesign.core.solvers import Certification
from dpdesign.files.controller_sections import BacksteppingSection
from dpdesign.files.gainfile import (
    backstepping_document,
    backstepping_section,
    dp_lmi_document,
    gain_document,
    lti_document,
)
from dpdesign.files.observer_sections import ObserverDocument
from dpdesign.files.reader import SpecReader
from dpdesign.files.robust_section import RobustSection
from dpdesign.files.sampled_section import SampledEntry, SampledSection
from dpdesign.files.serialise import plain
from dpdesign.files.specs import DesignSpec, read_spec
from dpdesign.modelling.plausibility import gain_warnings
from dpdesign.observer.spec import ObserverSpec
from dpdesign.observer.synth import ObserverSynthResult, synthesise_observer


@dataclass
class SynthResult:
    """A commutating design (pole placement) with its analysis and gain document."""

    spec: Path | None
    design: Design
    analysis: Analysis
    document: dict
    #: the thesis conditions the spec's parameters break (printed by the CLI, listed by --json)
    warnings: tuple[SpecWarning, ...] = field(default=(), kw_only=True)
    #: the gain file's ``robust`` section (:func:`robust_section`), None for a vessel without loading conditions
    robust: RobustSection | None = field(default=None, kw_only=True)
    #: the gain file's ``sampled_data`` section (:func:`sampled_section`), None when not asked for
    sampled: SampledSection | None = field(default=None, kw_only=True)

    @property
    def name(self) -> str:
        return self.design.name

    @property
    def rmax(self) -> RmaxResult | None:
        """The certified r_max the design reports (:func:`~dpdesign.control.analysis.reported_rmax`)."""
        return reported_rmax(self.analysis)

    @property
    def yaw_rate_limit_deg_s(self) -> float | None:
        """The physical yaw-rate limit of the design's vessel."""
        return self.design.vessel.yaw_rate_limit_deg_s

    def summary(self) -> dict:
        r = self.analysis.rmax
        return plain({
            "name": self.design.name,
            "spec": str(self.spec),
            "method": self.design.method,
            "status": Certification.CERTIFIED,
            "K": [[float(x) for x in row] for row in self.design.closed_loop.K],
            "states": self.design.closed_loop.state_names,
            "rmax_rad_s": r.rmax_rad_s,
            "rmax_deg_s": r.rmax_deg_s,
            "rmax_bracket_deg_s": [r.rmax_deg_s, r.upper_deg_s],
            "poles": [[float(p.real), float(p.imag)] for p in self.analysis.poles],
            "norms": {k: cn.as_dict() for k, (_, _, cn) in self.analysis.norms.items()},
            **({"sampled_data": sampled_summary(self.sampled)} if self.sampled is not None else {}),
        })

    def progress_line(self) -> str:
        r = self.analysis.rmax
        return (f"r_max = {r.rmax_deg_s:.1f} deg/s certified (bracket to {r.upper_deg_s:.1f}), "
                f"{len(self.analysis.norms)} norm channels")


@dataclass
class BacksteppingSynth(SynthResult):
    """A backstepping design (thesis 5.5): analysis of its r = 0 linearisation, noted as such."""

    #: the gain file's ``backstepping`` section (the law's parameters, its conditions, the PID match)
    backstepping: BacksteppingSection | None = field(default=None, kw_only=True)

    def summary(self) -> dict:
        return {**super().summary(), "backstepping": None if self.backstepping is None else self.backstepping.to_dict(),
                "rmax_scope": RMAX_SCOPE}

    def progress_line(self) -> str:
        return super().progress_line() + " (r = 0 linearisation; the backstepping law is UGES for any r, Theorem 5.5)"


@dataclass
class LmiSynthResult:
    """An LMI design (5.3.2) with its gain document; ``kind`` is "dp" or "lti-plant"."""

    name: str
    spec: Path | None
    kind: str
    result: LmiResult
    document: dict
    design: Design | None = None
    analysis: Analysis | None = None
    dp: DpPlant | None = None
    warnings: tuple[SpecWarning, ...] = field(default=(), kw_only=True)
    #: the gain file's ``robust`` section (:func:`robust_section`), None without one
    robust: RobustSection | None = field(default=None, kw_only=True)
    #: the gain file's ``sampled_data`` section (:func:`sampled_section`), None when not asked for
    sampled: SampledSection | None = field(default=None, kw_only=True)

    @property
    def rmax(self) -> RmaxResult | None:
        """The certified r_max the design reports (:func:`~dpdesign.control.analysis.reported_rmax`): the
        analysis's, else the synthesis certificate's."""
        cert = self.result.certificate
        return reported_rmax(self.analysis, cert.rmax if cert is not None else None)

    @property
    def yaw_rate_limit_deg_s(self) -> float | None:
        """The physical yaw-rate limit of the design's vessel (None for a general plant)."""
        return None if self.design is None else self.design.vessel.yaw_rate_limit_deg_s

    def progress_line(self) -> str:
        r = self.result
        parts = [f"LMI {r.goals.objective} bound {r.objective_value:.6g}" if r.objective_value is not None
                 else "LMI design", f"status {r.status}"]
        rm = self.rmax
        if rm is not None:
            parts.append(f"r_max = {rm.rmax_deg_s:.1f} deg/s certified")
        parts.append(f"||K||_2 = {r.gain_norm:.4g}")
        opt, val = r.single_objective_optimum, r.objective_value
        if r.solver == "riccati":
            parts.append("Riccati optimum (certified)")
        else:
            if r.solver == "riccati-central":
                parts.append("central Riccati controller in the region (certified on its closed loop)")
            if opt is not None and val is not None and opt > 0:
                parts.append(f"within {100 * (val / opt - 1):.3g} % of the single-objective optimum {opt:.6g}")
        if r.gain_bound is not None:
            parts.append(r.gain_bound.message)
        return ", ".join(parts)

    def summary(self) -> dict:
        r = self.result
        out = {
            "name": self.name, "spec": str(self.spec), "method": "lmi", "kind": self.kind,
            "status": r.status, "objective": r.goals.objective, "bound": r.objective_value,
            "bounds": {"hinf": r.hinf_bound, "h2": r.h2_bound},
            "K": [[float(x) for x in row] for row in r.K],
            "states": list(r.plant.state_names) or None,
            "poles": [[float(p.real), float(p.imag)] for p in r.poles],
            "note": r.note,
        }
        if r.certificate is not None:
            out["achieved"] = {"hinf": r.certificate.hinf_achieved, "h2": r.certificate.h2_achieved}
        rm = self.rmax
        if rm is not None:
            out["rmax_rad_s"] = rm.rmax_rad_s
            out["rmax_deg_s"] = rm.rmax_deg_s
        if self.dp is not None:
            out["gains"] = {k: v.tolist() for k, v in self.dp.split_gain(r.K).items()}
        if self.sampled is not None:
            out["sampled_data"] = sampled_summary(self.sampled)
        return plain(out)


@dataclass
class ObserverSynth:
    """An observer design (chapter 4) with its gain document."""

    inner: ObserverSynthResult
    #: the gain file, section by section (its ``to_dict()`` is :attr:`document`)
    sections: ObserverDocument
    warnings: tuple[SpecWarning, ...] = field(default=(), kw_only=True)
    #: an observer has no ``robust`` section
    robust: None = field(default=None, kw_only=True)
    #: nor a ``sampled_data`` one
    sampled: None = field(default=None, kw_only=True)

    @cached_property
    def document(self) -> dict:
        """The gain-file mapping written (:meth:`ObserverDocument.to_dict`)."""
        return self.sections.to_dict()

    @property
    def name(self) -> str:
        return self.inner.name

    @property
    def rmax(self) -> RmaxResult:
        """The observer's certified r_max (Theorem 4.2)."""
        return self.inner.rmax

    @property
    def yaw_rate_limit_deg_s(self) -> float | None:
        """The physical yaw-rate limit of the observer's vessel."""
        return self.inner.design.spec.vessel.yaw_rate_limit_deg_s

    def progress_line(self) -> str:
        r = self.inner.rmax
        s = self.inner.structured
        extra = f", structured P: {s.stability or 'not certified'}" if s is not None else ""
        lmi = self.inner.design.lmi
        if lmi is not None:
            scale, unit = (math.degrees(1.0), "deg/s") if lmi.units == "rad/s" else (1.0, lmi.units)
            extra += (f", free gains by LMI ({lmi.objective.value}): {scale * lmi.start_value:.4g} -> "
                      f"{scale * lmi.value:.4g} {unit} in {sum(st.accepted for st in lmi.steps)} step(s), "
                      f"{lmi.outcome.value}")
        return f"observer r_max = {r.rmax_deg_s:.1f} deg/s certified (bracket to {r.upper_deg_s:.1f}){extra}"

    def summary(self) -> dict:
        d = self.sections
        r = self.inner.rmax
        cons = d.consistent_observer
        return plain({"name": self.name, "spec": str(self.inner.spec.path), "kind": "observer",
                      "status": Certification.CERTIFIED,
                      "gains": None if d.gains is None else d.gains.to_dict(), "rmax_rad_s": r.rmax_rad_s,
                      "rmax_deg_s": r.rmax_deg_s, "rmax_bracket_deg_s": [r.rmax_deg_s, r.upper_deg_s],
                      "structured_P": None if cons is None or cons.structured_P is None else cons.structured_P.status,
                      "free_gain_synthesis": None if self.inner.design.lmi is None else {
                          k: v for k, v in self.inner.design.lmi.as_dict().items()
                          if k in ("objective", "outcome", "units", "pole_placement_value", "value", "k_b", "k_v")}})


def _pole_placement(spec: PolePlacementSpec) -> SynthResult:
    design = design_pole_placement(spec)
    analysis = analyse(design.closed_loop, design.channels, design.rmax_rtol)
    return SynthResult(spec.path, design, analysis, gain_document(design, analysis), warnings=spec.warnings)


def resolve_backstepping(spec: BacksteppingSpec) -> BacksteppingSpec:
    """A backstepping spec with its ``match`` resolved: the PID spec it names designed by pole
    placement (5.4.2) and its gains matched at r = 0 (:func:`dpdesign.control.backstepping.matched`);
    a spec that gives its parameters is returned as it is.

    Parameters
    ----------
    spec : BacksteppingSpec
        The spec as :mod:`dpdesign.files.controller_spec` parsed it.

    Returns
    -------
    BacksteppingSpec
        The spec with its law.
    """
    if spec.pid_match is None:
        return spec
    return matched(spec, design_pole_placement(spec.pid_match.pid))


def _backstepping(spec: BacksteppingSpec) -> BacksteppingSynth:
    bs = design_backstepping(resolve_backstepping(spec))
    design = bs.linearisation
    analysis = analyse(design.closed_loop, design.channels, design.rmax_rtol)
    return BacksteppingSynth(spec.path, design, analysis, backstepping_document(bs, analysis),
                             warnings=spec.warnings, backstepping=backstepping_section(bs))


def _dp_lmi(spec: DpLmiSpec) -> LmiSynthResult:
    d = design_dp_lmi(spec)
    return LmiSynthResult(spec.name, spec.path, "dp", d.result, dp_lmi_document(d), d.design, d.analysis, d.dp,
                          warnings=spec.warnings)


def _lti_lmi(spec: LtiPlantSpec) -> LmiSynthResult:
    d = design_lti_lmi(spec)
    return LmiSynthResult(spec.name, spec.path, LTI_KIND, d.result, lti_document(d), warnings=spec.warnings)


def _loop_observer(spec: LoopObserverSpec) -> ObserverSynth:
    res = design_loop_observer(spec)
    if res.outcome is not LoopOutcome.CERTIFIED:
        feasible = sum(p.feasible for p in res.points)
        raise InfeasibleError(f"{spec.path}: loop_design found no observer meeting its targets ({res.outcome.value}: "
                              f"{len(res.points)} points explored, {feasible} feasible before the r_max "
                              f"certification); widen loop_design.box or relax the targets")
    inner = ObserverSynthResult(spec.name, res.design, res.rmax, None, None)
    return ObserverSynth(inner, ObserverDocument.of_loop(res), warnings=spec.warnings)


def _observer(spec: ObserverSpec) -> ObserverSynth:
    res = synthesise_observer(spec)
    return ObserverSynth(res, ObserverDocument.of(res.design, res.rmax, res.consistent, res.structured),
                         warnings=spec.warnings)


#: the designer of each kind of spec
DESIGNERS = {PolePlacementSpec: _pole_placement, BacksteppingSpec: _backstepping, DpLmiSpec: _dp_lmi,
             LtiPlantSpec: _lti_lmi, ObserverSpec: _observer,
             LoopObserverSpec: _loop_observer}


def synthesise(spec: DesignSpec, sampled: bool = False):
    """Design, certify and document one parsed spec (see the module docstring); a controller for
    a vessel with loading conditions is also certified over them (the gain file's ``robust``
    section, :func:`robust_section`); with ``sampled`` a commutating controller (pole placement or
    an LMI design of a DP plant, not backstepping) also gets its sampled-data certificate (the
    ``sampled_data`` section, :func:`sampled_section`; opt-in: the committed gain files have none).
    A certified controller whose gains are impractical gets a
    warning (:func:`dpdesign.modelling.plausibility.gain_warnings`); a design that fails on a spec
    warned about as implausible is an :class:`ImplausibleInputError` naming that value (exit 2)."""
    designer = DESIGNERS.get(type(spec))
    if designer is None:
        raise InputError(None, "spec", "a spec file or a spec read by dpdesign.load_spec (a DesignSpec: "
                         f"{', '.join(sorted(t.__name__ for t in DESIGNERS))})", f"a {type(spec).__name__}")
    try:
        res = designer(spec)
    except (NumericalError, InfeasibleError) as exc:
        bad = [w for w in spec.warnings if w.code in PLAUSIBILITY_CODES]
        if not bad:
            raise
        w = bad[0]
        raise ImplausibleInputError(w.file, w.key, w.value, w.suggestion, exc.message) from exc
    design = getattr(res, "design", None)
    vessel = getattr(spec, "vessel", None)
    if isinstance(design, Design) and not isinstance(spec, (ObserverSpec, LoopObserverSpec)):
        res.warnings = unique(res.warnings + _gain_warnings(spec, res, design))
    if isinstance(design, Design) and vessel is not None and vessel.loading is not None \
            and not isinstance(spec, (ObserverSpec, LoopObserverSpec)):
        res.robust = robust_section(design)
        res.document["robust"] = res.robust.to_dict()
    rm = getattr(res, "rmax", None)
    if sampled and isinstance(design, Design) and not isinstance(res, BacksteppingSynth) and rm is not None \
            and not isinstance(spec, (ObserverSpec, LoopObserverSpec)):
        res.sampled = sampled_section(design, rm.rmax_rad_s)
        res.document["sampled_data"] = plain(res.sampled.to_dict())
    return res


def sampled_section(design: Design, rmax_rad_s: float) -> SampledSection:
    """The sampled-data certificate of ``design`` at its reported r_max and at its vessel's yaw-rate
    limit (:func:`dpdesign.control.sampling.sampled_certificates`): the gain file's ``sampled_data``."""
    at_rmax, at_limit = sampled_certificates(design_law(design), rmax_rad_s, design.vessel.yaw_rate_limit_deg_s)
    return SampledSection(SampledEntry.of_result("reported-rmax", at_rmax),
                          None if at_limit is None else SampledEntry.of_result("yaw-rate-limit", at_limit))


def sampled_summary(sec: SampledSection | None) -> dict | None:
    """The ``sampled_data`` facts for ``--json`` and the progress line (None without the section)."""
    if sec is None:
        return None

    def entry(e: SampledEntry | None) -> dict | None:
        if e is None:
            return None
        return {"basis": e.basis, "r_deg_s": float(np.rad2deg(e.r_rad_s)), "outcome": str(e.outcome),
                "T_max_s": e.T_max_s, "T_upper_s": e.T_upper_s, "exact_zoh_unstable_s": e.exact_unstable_s}

    return plain({"T_max_s": sec.T_max_s, "r_max_deg_s": float(np.rad2deg(sec.at_rmax.r_rad_s)),
                  "at_rmax": entry(sec.at_rmax), "at_yaw_rate_limit": entry(sec.at_yaw_rate_limit)})


def _gain_warnings(spec: DesignSpec, res, design: Design) -> tuple[SpecWarning, ...]:
    lmi = getattr(res, "result", None)
    gain_norm = lmi.gain_norm if lmi is not None else float(np.linalg.norm(design.closed_loop.K, 2))
    bounded = lmi is not None and lmi.gain_bound is not None
    return gain_warnings(design.vessel, design.Ki, design.Kp, design.Kd, design.Ka,
                         str(spec.path) if spec.path else None, gain_norm, bounded)


def robust_section(design: Design) -> RobustSection:
    """The robust r_max, worst-case norms and grid check of ``design`` over its vessel's loading
    set (:mod:`dpdesign.control.robust`), as the gain file's ``robust`` section."""
    cl = design.closed_loop
    ra = robust_analysis(design.vessel.loading, cl, design.Ki, design.Kp, design.Kd, design.Ka, design.filter,
                         design.vessel.G, design.channels, design.rmax_rtol,
                         design.robust_lyapunov is RobustLyapunov.PARAMETER_DEPENDENT)
    return RobustSection.of_analysis(ra)


def synthesise_file(path: str | Path, reader: SpecReader | None = None, sampled: bool = False):
    """:func:`synthesise` of the spec in the file at ``path``."""
    return synthesise(read_spec(path, reader), sampled)
