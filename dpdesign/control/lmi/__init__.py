"""LMI state-feedback synthesis (thesis 5.3.2, 5.4): H-inf, H2, LMI pole regions and a
prescribed r_max, for DP plants with acceleration feedback and for any LTI plant."""

from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import DpPlant, LtiPlant, dp_plant
from dpdesign.control.lmi.regions import disk, half_plane, horizontal_strip, min_damping, sector, vertical_strip
from dpdesign.control.lmi.synthesis import LmiResult, LmiSynthesizer, synthesize_plant

__all__ = ["DesignGoals", "DpPlant", "LtiPlant", "dp_plant", "disk", "half_plane", "horizontal_strip",
           "min_damping", "sector", "vertical_strip", "LmiResult", "LmiSynthesizer", "synthesize_plant",
           "synthesize_lmi"]


def synthesize_lmi(spec_path):
    """Load a ``method: lmi`` controller spec or a ``kind: lti-plant`` spec and synthesise it."""
    from dpdesign.files.lmi_spec import synthesize_lmi as _s

    return _s(spec_path)
