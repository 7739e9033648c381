"""Synthesis pipeline: spec -> design -> analysis -> gain document (no I/O besides reading)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from dpdesign.control.analysis import Analysis, analyze
from dpdesign.control.pole_placement import Design, design_from_spec
from dpdesign.files.gainfile import gain_document


@dataclass
class SynthResult:
    spec: Path
    design: Design
    analysis: Analysis
    document: dict

    def summary(self) -> dict:
        from dpdesign.files.gainfile import plain

        r = self.analysis.rmax
        return plain({
            "name": self.design.name,
            "spec": str(self.spec),
            "method": self.design.method,
            "status": "certified",
            "K": [[float(x) for x in row] for row in self.design.closed_loop.K],
            "states": self.design.closed_loop.state_names,
            "rmax_rad_s": r.rmax_rad_s,
            "rmax_deg_s": r.rmax_deg_s,
            "rmax_bracket_deg_s": [r.rmax_deg_s, r.upper_deg_s],
            "poles": [[float(p.real), float(p.imag)] for p in self.analysis.poles],
            "norms": {k: cn.as_dict() for k, (_, _, cn) in self.analysis.norms.items()},
        })


    @property
    def name(self) -> str:
        return self.design.name

    def progress_line(self) -> str:
        r = self.analysis.rmax
        return (f"r_max = {r.rmax_deg_s:.1f} deg/s certified (bracket to {r.upper_deg_s:.1f}), "
                f"{len(self.analysis.norms)} norm channels")


def synthesize(spec: str | Path) -> SynthResult:
    """Load a controller spec, design the controller, certify r_max and compute norms."""
    design = design_from_spec(spec)
    analysis = analyze(design.closed_loop, design.channels, design.rmax_rtol)
    return SynthResult(Path(spec), design, analysis, gain_document(design, analysis))


class BacksteppingSynth(SynthResult):
    """A backstepping design (thesis 5.5): analysis of its r = 0 linearisation, noted as such."""

    def summary(self) -> dict:
        from dpdesign.control.backstepping import RMAX_SCOPE

        return {**super().summary(), "backstepping": self.document["backstepping"], "rmax_scope": RMAX_SCOPE}

    def progress_line(self) -> str:
        return super().progress_line() + " (r = 0 linearisation; the backstepping law is UGES for any r, Theorem 5.5)"


def synthesize_backstepping(spec: str | Path) -> BacksteppingSynth:
    """Load a ``method: backstepping`` spec, build the law and analyse its r = 0 linearisation."""
    from dpdesign.control.backstepping import backstepping_from_spec

    design = backstepping_from_spec(spec).linearisation
    analysis = analyze(design.closed_loop, design.channels, design.rmax_rtol)
    return BacksteppingSynth(Path(spec), design, analysis, gain_document(design, analysis))


@dataclass
class ObserverSynth:
    """Adapter giving observer results the interface of :class:`SynthResult` for the CLI."""

    inner: object

    @property
    def name(self) -> str:
        return self.inner.name

    @property
    def document(self) -> dict:
        return self.inner.document

    def progress_line(self) -> str:
        r = self.inner.rmax
        s = self.inner.structured
        extra = f", structured P: {s.classification.split(':')[0]}" if s is not None else ""
        return f"observer r_max = {r.rmax_deg_s:.1f} deg/s certified (bracket to {r.upper_deg_s:.1f}){extra}"

    def summary(self) -> dict:
        from dpdesign.files.gainfile import plain

        d = self.inner.document
        r = self.inner.rmax
        return plain({"name": self.name, "spec": str(self.inner.spec), "kind": "observer", "status": "certified",
                      "gains": d.get("gains"), "rmax_rad_s": r.rmax_rad_s, "rmax_deg_s": r.rmax_deg_s,
                      "rmax_bracket_deg_s": [r.rmax_deg_s, r.upper_deg_s],
                      "structured_P": (d.get("consistent_observer") or {}).get("structured_P", {}).get("status")})


def spec_kind(spec: str | Path) -> str:
    """'controller', 'backstepping', 'lmi' or 'observer', from the spec's schema / kind / method keys."""
    from dpdesign.core.validate import load_yaml

    data = load_yaml(spec, kind="spec").data
    schema = data.get("schema")
    if schema == "dpdesign.observer/1":
        return "observer"
    if data.get("kind") == "lti-plant" or data.get("method") == "lmi":
        return "lmi"
    if data.get("method") == "backstepping":
        return "backstepping"
    return "controller"


def synthesize_any(spec: str | Path):
    """Dispatch a spec to the pole-placement, backstepping, LMI or observer design."""
    kind = spec_kind(spec)
    if kind == "observer":
        from dpdesign.observer import synthesize_observer

        return ObserverSynth(synthesize_observer(spec))
    if kind == "lmi":
        from dpdesign.control.lmi import synthesize_lmi

        return synthesize_lmi(spec)
    if kind == "backstepping":
        return synthesize_backstepping(spec)
    return synthesize(spec)
