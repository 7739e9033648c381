"""Analysis of a commutating design: closed-loop poles, certified r_max
(Corollary 5.1) and the induced norms of the requested channels (App. A)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.certify.norms import ChannelNorms, channel_norms
from dpdesign.certify.rmax import RmaxResult, RmaxSolver
from dpdesign.control.closedloop import ClosedLoop


@dataclass
class Analysis:
    poles: np.ndarray
    rmax: RmaxResult
    norms: dict[str, tuple[str, str, ChannelNorms]]


def reported_rmax(analysis: Analysis | None, certificate: RmaxResult | None = None) -> RmaxResult | None:
    """The certified r_max a design reports: its analysis's (the value its gain file's ``rmax``
    states, Corollary 5.1 on the closed loop) when it has one, else the synthesis certificate's
    (an LMI design of a general plant, ``kind: lti-plant``), else None.  The one place that choice is
    made (the synthesis results' summaries, progress lines and ``build --check``'s limit check).

    Parameters
    ----------
    analysis : Analysis or None
        The design's analysis.
    certificate : RmaxResult or None
        The r_max of the synthesis's own closed-loop certificate.

    Returns
    -------
    RmaxResult or None
        The reported r_max.
    """
    if analysis is not None:
        return analysis.rmax
    return certificate


def analyse(cl: ClosedLoop, channels, rtol: float, lmi_norms: bool = True) -> Analysis:
    """Poles, r_max and norms of ``cl`` for the (input, output) ``channels``."""
    rmax = RmaxSolver(rtol=rtol).solve(cl.A, cl.S_T, cl.mirror)
    norms = {}
    for inp, out in channels:
        ch = cl.channel(inp, out)
        norms[f"{inp}->{out}"] = (inp, out, channel_norms(ch.label, ch.A, ch.B, ch.C, ch.D, lmi=lmi_norms))
    return Analysis(cl.poles, rmax, norms)
