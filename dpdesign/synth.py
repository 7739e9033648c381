"""Synthesis pipeline: spec -> design -> analysis -> gain document (no I/O besides reading)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .analysis import Analysis, analyze
from .controller import Design, design_from_spec
from .gainfile import gain_document


@dataclass
class SynthResult:
    spec: Path
    design: Design
    analysis: Analysis
    document: dict

    def summary(self) -> dict:
        from .gainfile import plain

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


def synthesize(spec: str | Path) -> SynthResult:
    """Load a controller spec, design the controller, certify r_max and compute norms."""
    design = design_from_spec(spec)
    analysis = analyze(design.closed_loop, design.channels, design.rmax_rtol)
    return SynthResult(Path(spec), design, analysis, gain_document(design, analysis))
