"""The optional ``sampled_data`` section of a gain file: the sampled-data certificate of the controller
as the simulator runs it (:mod:`dpdesign.certify.sampled`, the loop of :mod:`dpdesign.control.sampling`).

One entry per certified rate: ``at_rmax`` (the gain file's reported r_max, the continuous loop's
Corollary 5.1 value) and ``at_yaw_rate_limit`` (the vessel's yaw-rate limit, when below r_max).  Each
holds T_max (the largest control period for which (S1) is certified at that rate, float64 re-checked),
the bracket's upper end, the first period at which the exact ZOH loop at a constant rate of
[-r, r] goes unstable (the independent upper bound) and the certificate P, X with its check.  The
top-level ``T_max_s`` / ``r_max_deg_s`` repeat the ``at_rmax`` entry.  The writer (:meth:`SampledSection.to_dict`)
and reader (:meth:`SampledSection.from_node`) share this schema; ``dpdesign simulate`` compares a
scenario's control period with it (:func:`dpdesign.pipeline.simulate.sampled_warnings`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.certify.sampled import SampledOutcome, SampledResult
from dpdesign.core.validate import Node
from dpdesign.files.serialise import mat

#: what the section's certificate is (stored as its ``method``)
METHOD = ("LMI (S1) of dpdesign.certify.sampled at r = +/- r: Corollary 5.1 with the hold errors as a "
          "feedback through the sample-and-hold operator of L2 gain 2T/pi (Mirkin 2007; Wirtinger's "
          "inequality, Liu and Fridman 2012), D-scaled; bisection on T; float64 re-check")
#: what the certificate covers (stored as its ``scope``)
SCOPE = ("the design model with states measured, tau held (ZOH) in the body frame, the integral by forward Euler "
         "of the Earth-frame eta_e, the acceleration filter by its ZOH fed the acceleration of the new period "
         "(acceleration_input: estimate); any sampling with intervals <= T_max, any |r(t)| <= r")


@dataclass(frozen=True)
class SampledEntry:
    """The certificate at one rate (``basis``: ``reported-rmax`` or ``yaw-rate-limit``)."""

    basis: str
    r_rad_s: float
    outcome: SampledOutcome
    T_max_s: float
    T_upper_s: float
    exact_unstable_s: float | None
    P: np.ndarray | None = None
    X: np.ndarray | None = None
    check: dict | None = None
    solver: str = ""
    solver_version: str = ""
    solves: int = 0

    @classmethod
    def of_result(cls, basis: str, res: SampledResult) -> SampledEntry:
        ex = res.exact_unstable_s
        return cls(basis, res.r_rad_s, res.outcome, res.T_max_s, res.T_upper_s,
                   None if not np.isfinite(ex) else float(ex), res.P, res.X,
                   None if res.check is None else res.check.as_dict(), res.solver, res.solver_version, res.solves)

    @property
    def certified(self) -> bool:
        return self.outcome is SampledOutcome.CERTIFIED

    def to_dict(self) -> dict:
        return {"basis": self.basis, "r_rad_s": self.r_rad_s, "r_deg_s": float(np.rad2deg(self.r_rad_s)),
                "outcome": str(self.outcome), "T_max_s": self.T_max_s, "T_upper_s": self.T_upper_s,
                "exact_zoh_unstable_s": self.exact_unstable_s,
                "certificate": None if self.P is None or self.X is None else
                {"P": mat(self.P), "X": mat(self.X), "check": self.check},
                "solver": self.solver, "solver_version": self.solver_version, "solves": self.solves}

    @classmethod
    def from_node(cls, node: Node) -> SampledEntry:
        ex = node["exact_zoh_unstable_s"] if node.has("exact_zoh_unstable_s") else None
        cert = node["certificate"] if node.has("certificate") and node["certificate"].value else None
        return cls(node["basis"].string(), node["r_rad_s"].number(nonnegative=True, units="rad/s"),
                   SampledOutcome(node["outcome"].string([o.value for o in SampledOutcome])),
                   node["T_max_s"].number(nonnegative=True, units="s"),
                   node["T_upper_s"].number(nonnegative=True, units="s"),
                   None if ex is None or ex.value is None else ex.number(positive=True, units="s"),
                   None if cert is None else cert["P"].matrix(), None if cert is None else cert["X"].matrix(),
                   None if cert is None else dict(cert["check"].value or {}),
                   str(node.value.get("solver") or ""), str(node.value.get("solver_version") or ""),
                   int(node.value.get("solves") or 0))


@dataclass(frozen=True)
class SampledSection:
    """The ``sampled_data`` mapping: the entry at the reported r_max and (optional) at the yaw-rate limit."""

    at_rmax: SampledEntry
    at_yaw_rate_limit: SampledEntry | None = None

    @property
    def T_max_s(self) -> float:
        """T_max at the reported r_max (0 when not certified there)."""
        return self.at_rmax.T_max_s

    def to_dict(self) -> dict:
        return {"method": METHOD, "scope": SCOPE, "hold_gain": "2 T / pi",
                "T_max_s": self.at_rmax.T_max_s, "r_max_deg_s": float(np.rad2deg(self.at_rmax.r_rad_s)),
                "at_rmax": self.at_rmax.to_dict(),
                "at_yaw_rate_limit": None if self.at_yaw_rate_limit is None else self.at_yaw_rate_limit.to_dict()}

    @classmethod
    def from_node(cls, node: Node) -> SampledSection:
        lim = node["at_yaw_rate_limit"] if node.has("at_yaw_rate_limit") else None
        return cls(SampledEntry.from_node(node["at_rmax"]),
                   None if lim is None or lim.value is None else SampledEntry.from_node(lim))
