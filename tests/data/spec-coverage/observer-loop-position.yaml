# Observer with loop_design searching the position notch width and every loop_design setting
# given (the shipped loop specs fix the position notch width).
schema: dpdesign.observer/1
name: coverage-observer-loop
description: loop_design with the position notch width searched, every setting.
vessel: ../../../specs/vessels/cybership2.yaml
sea_state: {spectrum: jonswap, peak_period_s: 0.75, significant_height_m: 0.02, gamma: 3.3}
sensors: {velocity: [], acceleration: [surge, sway]}
bias: {time_constant_s: null}
wave_models:
  position: {order: 4, zeta: 5.0e-4, omega_c_rad_s: 4.0}
  acceleration: {order: 4, zeta: 5.0e-4, delta: 2000.0, omega_c_rad_s: 0.5, weight: 0.7}
free_gains: {rule: critical-lf, omega_b_rad_s: 0.2, zeta_b: 1.2}
loop_design:
  controllers: [../../../specs/controllers/cs2-pid.yaml]
  lf_gain_max: 1.1
  lf_band_fraction: 0.2
  notch_depth_max: 1.0e-3
  acceleration_leak_max: 0.05
  wave_band: [0.5, 3.0]
  acceleration_error_gain_max: 2.0
  thrust_noise_max: 200.0
  yaw_rate_deg_s: 60.0
  box:
    position_delta_zeta: [0.3, 1.0]
  search: {grid_points: 2, local_iterations: 4, step_min: 0.125, tradeoff_points: 2, tradeoff_rtol: 0.05,
           screen_rtol: 0.2}
analysis: {rmax_rtol: 1.0e-2}
