"""Thrust allocation with rudders (thesis chapter 7, Appendices D and E.2.2).

Modules: :mod:`.actuators` (model (7.1)-(7.13), domains Fig. 7.4), :mod:`.force`
(7.3.6 and 7.4.2), :mod:`.mapping` ((E.5)-(E.8) and the inverse (D.45)-(D.49)),
:mod:`.limits` (shaft-speed and rudder limits), :mod:`.baseline` (global optimum,
tests and benchmarks only), :mod:`.allocator` (the pipeline; its CSV files are read and written by
:mod:`dpdesign.files.allocation_csv`),
:mod:`.sweep` (static power sweep).

Thrust-level devices (azimuths, tunnels and plain propellers given in thrust): :mod:`.domains`
(the domains D_k of (7.8)-(7.11) as unions of convex polygonal pieces), :mod:`.dense_qp` (the
small dense QP, numpy active set / DAQP, batched KKT test), :mod:`.thrust_level` (the per-step
constrained allocation (7.7) with a yaw-first force slack, one member or a batch; its parts in
:mod:`.thrust_problem`, :mod:`.thrust_member`, :mod:`.thrust_batch_rows`, :mod:`.thrust_batch`,
:mod:`.thrust_setpoints`, :mod:`.thrust_types`; the batched path's compiled kernels in
:mod:`.qp_kernel`).

The public functions below carry numpydoc sections with runnable examples (on the shipped Cybership
II vessel, from the repository root).
"""

from dpdesign.allocation.actuators import ActuatorModel, SectorDomain, actuator_model, sector_domain
from dpdesign.allocation.allocator import AllocationResult, ThrustAllocator, allocate
from dpdesign.allocation.domains import DomainSettings
from dpdesign.allocation.force import WEIGHTINGS, AllocationSettings, ForceAllocation, SectorAllocator
from dpdesign.allocation.mapping import SetPoints, forward_forces, forward_tau, inscribed_sector_deg, inverse_map
from dpdesign.allocation.thrust_level import (
    AllocationStatus,
    QPSolver,
    ThrustLevelAllocator,
    ThrustLevelResult,
    ThrustLevelSettings,
    Weighting,
)

__all__ = ["ActuatorModel", "SectorDomain", "actuator_model", "sector_domain", "AllocationResult",
           "ThrustAllocator", "allocate", "WEIGHTINGS", "AllocationSettings", "ForceAllocation",
           "SectorAllocator", "SetPoints", "forward_forces", "forward_tau", "inscribed_sector_deg", "inverse_map",
           "DomainSettings", "AllocationStatus", "QPSolver", "ThrustLevelAllocator", "ThrustLevelResult",
           "ThrustLevelSettings", "Weighting"]
