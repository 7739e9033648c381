# A campaign with every key: seeds as a list, every axis, the optional criteria, a drift
# coefficient by direction and the time series output (base: the coverage scenario, which has wind).
schema: dpdesign.campaign/1
name: coverage-campaign
description: every key.
scenario: scenario-all-sections.yaml
designs: [../../golden/cs2-pid.gains.yaml]
duration_s: 4.0
analysis_start_s: 1.0
batch_size: 8
axes:
  direction_deg: [0.0, 90.0]
  Hs_m: [0.01]
  Tp_s: [0.75]
  current_speed_m_s: [0.0, 0.02]
  current_direction_deg: [45.0]
  wind_speed_m_s: [0.0, 1.0]
  wind_direction_deg: [180.0]
  seeds: [3, 7]
drift_by_direction: {surge_N_per_m2: -1400.0, sway_N_per_m2: -2500.0, yaw_N_per_m: 150.0}
criteria: {footprint_radius_m: 0.1, thrust_utilisation: 0.5, heading_deg: 5.0, saturated_fraction: 0.02, lost_offset_m: 1.0}
output: {timeseries: true}
