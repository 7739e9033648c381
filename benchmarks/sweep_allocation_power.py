"""Static sway power sweep (power ~ |omega|^3) for alpha_max in {0, 10, 20, 32} deg on
Cybership II, with the spec's rudder limit and with a 45 deg rudder limit (the thesis's
32 deg sector is wider than the one inscribed at 35 deg).

Usage: .venv/bin/python benchmarks/sweep_allocation_power.py
"""

from dataclasses import replace
from pathlib import Path

from dpdesign.allocation.force import AllocationSettings
from dpdesign.allocation.sweep import sway_power_sweep
from dpdesign.files.vessel_spec import load_vessel

v = load_vessel(Path(__file__).resolve().parents[1] / "specs" / "vessels" / "cybership2.yaml")
for layout in ("inward", "symmetric"):
    print(f"== {v.name}, spec rudder limit, layout {layout}")
    print(sway_power_sweep(v, settings=AllocationSettings(layout=layout)).table())
v45 = replace(v, thrusters=tuple(replace(t, rudder={**t.rudder, "max_rudder_angle_deg": 45.0}) if t.rudder else t
                                 for t in v.thrusters))
print(f"== {v.name}, rudder limit 45 deg, layout inward")
print(sway_power_sweep(v45).table())
