# Every scenario section with every key: design-model plant, waves with all five responses,
# a drift table over frequency, current, wind, both sensors with all keys, a perfect
# estimator, feed-forward, ideal allocation with a single sector width.
schema: dpdesign.scenario/1
name: coverage-scenario
description: every section.
vessel: ../../../specs/vessels/cybership2.yaml
plant: {model: design, nonlinear: false, coriolis: false}
duration_s: 10.0
analysis_start_s: 2.0
timing: {step_s: 0.05, control_rate_hz: 10.0}
waves:
  Hs_m: 0.02
  Tp_s: 0.75
  gamma: 2.0
  direction_deg: 30.0
  components: 50
  response: {surge_m_per_m: 0.3, sway_m_per_m: 0.2, yaw_rad_per_m: 0.1, roll_rad_per_m: 1.0,
             pitch_rad_per_m: 2.0}
drift:
  omega_rad_s: [4.0, 8.0, 12.0]
  coefficient_N_per_m2: [[-1000.0, 0.0, 0.0], [-1400.0, 0.0, 0.0], [-1200.0, 0.0, 0.0]]
current: {speed_m_s: 0.05, direction_deg: 90.0}
wind: {speed_m_s: 2.0, direction_deg: 180.0, rho_a: 1.226, A_T_m2: 0.05, A_L_m2: 0.2, length_m: 1.255,
       c_x: 0.7, c_y: 0.8, c_n: 0.1}
sensors:
  position: {rate_hz: 10.0, noise_std: [0.001, 0.001, 0.1], delay_s: 0.1}
  imu: {acc_noise_std: 0.001, acc_bias: [0.01, 0.0], gyro_noise_std_deg_s: 0.01, compensator: static,
        T_lp_s: 10.0, k_c: 0.1, delay_s: 0.05}
estimator: {type: perfect}
controller: {acceleration_input: imu, feedforward: true}
reference:
  centre_of_rotation_m: [0.2, 0.0]
  setpoints:
    - {time_s: 0.0, eta: [0.0, 0.0, 0.0]}
    - {time_s: 1.0, eta: [0.1, 0.0, 5.0], ramp_s: 2.0}
allocation:
  type: ideal
  alpha_max_deg: 10.0
  r_o_mN: 0.0
  layout: symmetric
  rate_limits: {shaft_hz_per_s: 40.0, rudder_deg_s: 60.0}
output: {baseline: cs2-pid, csv_every: 5}
