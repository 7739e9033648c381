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
    made (the synthesis results' summaries, progress lines and ``build --check``'s limit check); the
    r_max an LMI design's analysis holds is decided by :func:`analysis_rmax`.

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


def analysis_rmax(cl: ClosedLoop, rtol: float, certificate: RmaxResult | None = None) -> RmaxResult:
    """The certified r_max the analysis of an LMI design of a DP plant holds (so the value its gain
    file's ``rmax`` states and :func:`reported_rmax` reports): the synthesis's own closed-loop
    certificate (Corollary 5.1, verified with the synthesis) when it has one, else Corollary 5.1 solved
    on ``cl`` (:class:`~dpdesign.certify.rmax.RmaxSolver`).  With :func:`reported_rmax`, the one place
    deciding which r_max a design reports.

    Parameters
    ----------
    cl : ClosedLoop
        The design's closed loop (5.50).
    rtol : float
        The relative width of the r_max bracket when it is solved.
    certificate : RmaxResult or None
        The r_max of the synthesis's closed-loop certificate.

    Returns
    -------
    RmaxResult
        The r_max of the analysis.
    """
    if certificate is not None:
        return certificate
    return RmaxSolver(rtol=rtol).solve(cl.A, cl.S_T)


def analyse(cl: ClosedLoop, channels, rtol: float, lmi_norms: bool = True) -> Analysis:
    """Poles, r_max and norms of ``cl`` for the (input, output) ``channels``."""
    rmax = RmaxSolver(rtol=rtol).solve(cl.A, cl.S_T, cl.mirror)
    norms = {}
    for inp, out in channels:
        ch = cl.channel(inp, out)
        norms[f"{inp}->{out}"] = (inp, out, channel_norms(ch.label, ch.A, ch.B, ch.C, ch.D, lmi=lmi_norms))
    return Analysis(cl.poles, rmax, norms)
