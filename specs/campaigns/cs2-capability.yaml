# Dynamic capability of Cybership II (a time-domain DP capability analysis, DNV-ST-0111 level 3
# style) for the three thesis designs: PID, low and high acceleration feedback (Table 6.2).
# 12 wave directions x 6 sea states x 3 seeds x 3 designs = 648 runs of 10 min (model scale).
schema: dpdesign.campaign/1
name: cs2-capability
description: >-
  Cybership II keeping station at the origin in JONSWAP seas from 12 directions, H_s 2-7 cm
  (model scale 1:70, 1.4-4.9 m full scale), T_p 0.75 s, drift by Newman's approximation with a
  direction-dependent coefficient; PID against low and high acceleration feedback.
scenario: ../scenarios/cs2-capability.yaml
designs:
  - ../../tests/golden/cs2-pid.gains.yaml
  - ../../tests/golden/cs2-afb-low.gains.yaml
  - ../../tests/golden/cs2-afb-high.gains.yaml
duration_s: 600.0          # 10 min runs (the thesis's are 30 min), the last 400 s analysed
analysis_start_s: 200.0
batch_size: 72             # runs per Dask task, one batch of the batched simulator
axes:
  direction_deg: [0, 30, 60, 90, 120, 150, 180, 210, 240, 270, 300, 330]   # coming from, 0 = head seas
  Hs_m: [0.02, 0.03, 0.04, 0.05, 0.06, 0.07]
  seeds: 3
# Newman's mean drift (2.82) per wave direction beta: [H_x cos(beta), H_y sin(beta), H_n sin(2 beta)].
# Surge as in cs2-head-seas (-0.5 rho g V^(1/3)); sway 1.8 times surge (an assumption: the thesis
# gives no beam-sea drift; the projected length ratio L / B = 4.3 bounds it for full reflection), a yaw
# moment of 0.05 L times the sway coefficient.
drift_by_direction: {surge_N_per_m2: -1400.0, sway_N_per_m2: -2500.0, yaw_N_per_m: 150.0}
criteria:
  footprint_radius_m: 0.08      # 6.4 % of the hull length (5.6 m full scale)
  heading_deg: 5.0
  thrust_utilisation: 0.5       # mean over time of the most loaded thruster's (omega / omega_max)^2
  saturated_fraction: 0.02      # thrusters at their limit at most 2 % of the analysed time
  lost_offset_m: 1.0            # a run that drifts 1 m (8 L) from the set-point is stopped: position lost
