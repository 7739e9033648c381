"""Static power sweep: power saved by the rudders for sway demands (a static stand-in
for the energy experiment of Fig. 7.10-7.16 until the simulator exists).

Absorbed power is taken proportional to |omega|^3 (7.4.2: "absorbed hydrodynamic power
is proportional to the cube of the shaft speed"), summed over the main propellers and
over the tunnel thrusters separately, and normalised by the alpha_max = 0 case of the
same demand.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from dpdesign.allocation.allocator import ThrustAllocator
from dpdesign.allocation.force import AllocationSettings
from dpdesign.modelling.vessel import Vessel


@dataclass(frozen=True)
class SweepRow:
    alpha_max_deg: float
    tau_sway_N: float
    omega_hz: tuple[float, ...]
    delta_deg: tuple[float, ...]
    power_main: float          # sum |omega|^3 of the propeller-rudder pairs, (rev/s)^3
    power_tunnel: float        # sum |omega|^3 of the tunnel thrusters
    power_main_rel: float      # relative to the sweep's first sector width (0 by default), same demand
    power_tunnel_rel: float
    saturated: bool
    rudder_limited: bool


@dataclass(frozen=True)
class SweepResult:
    vessel: str
    names: tuple[str, ...]
    rows: tuple[SweepRow, ...]

    def table(self) -> str:
        """Plain-text table of the sweep."""
        head = (f"{'alpha_max':>9} {'tau_sway':>8} " + " ".join(f"{'w_' + n:>12}" for n in self.names)
                + f" {'P_main/P0':>9} {'P_tun/P0':>9} sat lim")
        lines = [head]
        for r in self.rows:
            lines.append(f"{r.alpha_max_deg:9.1f} {r.tau_sway_N:8.3f} "
                         + " ".join(f"{w:12.3f}" for w in r.omega_hz)
                         + f" {r.power_main_rel:9.3f} {r.power_tunnel_rel:9.3f} {int(r.saturated):3d} "
                           f"{int(r.rudder_limited):3d}")
        return "\n".join(lines)


def sway_power_sweep(vessel: Vessel, alphas_deg=(0.0, 10.0, 20.0, 32.0), sway_N=(0.05, 0.1, 0.15),
                     settings: AllocationSettings | None = None) -> SweepResult:
    """Allocate pure sway demands [0, Y, 0] for each sector half-width and report the
    |omega|^3 power of the main propellers and tunnel thrusters (see module doc); the relative
    powers are to the first half-width of ``alphas_deg`` (alpha_max = 0 by default)."""
    base = settings or AllocationSettings()
    tau = np.column_stack([np.zeros(len(sway_N)), np.asarray(sway_N, dtype=float), np.zeros(len(sway_N))])
    rows = []
    p0 = None
    for a in alphas_deg:
        alloc = ThrustAllocator(vessel, replace(base, alpha_max_deg=float(a)))
        res = alloc.allocate(tau)
        main = np.array([t.type == "propeller-rudder" for t in alloc.model.thrusters])
        cube = np.abs(res.omega_hz) ** 3
        pm, pt = cube[:, main].sum(axis=1), cube[:, ~main].sum(axis=1)
        if p0 is None:
            p0 = (pm, pt)
        for j, y in enumerate(sway_N):
            rows.append(SweepRow(alpha_max_deg=float(a), tau_sway_N=float(y),
                                 omega_hz=tuple(float(w) for w in res.omega_hz[j]),
                                 delta_deg=tuple(float(d) for d in np.rad2deg(res.delta_rad[j])),
                                 power_main=float(pm[j]), power_tunnel=float(pt[j]),
                                 power_main_rel=float(pm[j] / p0[0][j]) if p0[0][j] > 0 else float("nan"),
                                 power_tunnel_rel=float(pt[j] / p0[1][j]) if p0[1][j] > 0 else float("nan"),
                                 saturated=bool(res.saturated[j]), rudder_limited=bool(res.rudder_limited[j])))
    return SweepResult(vessel=vessel.name, names=tuple(t.name for t in vessel.thrusters), rows=tuple(rows))
