# cs2-imu-loop with the targets the head-seas loop needs (the observer of
# specs/scenarios/cs2-head-seas.yaml in place of the hand-tuned cs2-imu-dp): the same method
# (loop_design, dpdesign/control/observer_loop.py) and box (omega_b up to 0.5 rad/s), with
#   - the low-frequency gain bound relaxed to 1.6 (cs2-imu-dp: 1.58), because 1.05 and the two
#     targets below cannot be met together in this box (the search finds no feasible point;
#     cs2-imu-loop meets 1.05 without them and loses the benefit of acceleration feedback);
#   - the in-loop gain from an acceleration-measurement error to the position at most
#     1.5 m/(m/s^2) (cs2-imu-dp: 1.27): the velocity estimate must not integrate the VRU's
#     attitude random walk into a position error;
#   - the in-loop H2 norm from North/East position-measurement noise to the thrust at most 150
#     (cs2-imu-dp: 143 with cs2-afb-high): no fast position roll-off feeding sensor noise to tau.
# Gain file: specs/scenarios/gains/cs2-imu-loop-afb.gains.yaml (chosen values, every explored
# point, the trade-off sweep; `dpdesign synth` reproduces it from this file).
schema: dpdesign.observer/1
name: cs2-imu-loop-afb
description: cs2-imu chosen for the head-seas loop by loop_design, with acceleration-error and thrust-noise targets (LF gain bound 1.6).
vessel: ../vessels/cybership2.yaml
sea_state:
  spectrum: jonswap
  peak_period_s: 0.75
  significant_height_m: 0.02
  gamma: 3.3
sensors:
  velocity: []
  acceleration: [surge, sway]
bias:
  time_constant_s: null        # infinite: true integral action (Theorem 4.2)
wave_models:
  position:
    order: 4
    zeta: 5.0e-4
    delta: 1500.0              # delta * zeta = 0.75 (as cs2-imu-dp; swept in the trade-off curve)
  acceleration:
    order: 4
    zeta: 5.0e-4
free_gains:
  rule: critical-lf
loop_design:
  controllers: [../controllers/cs2-pid.yaml, ../controllers/cs2-afb-low.yaml, ../controllers/cs2-afb-high.yaml]
  lf_gain_max: 1.6
  lf_band_fraction: 0.2
  notch_depth_max: 1.0e-3
  acceleration_leak_max: 0.03
  wave_band: [0.5, 3.0]
  acceleration_error_gain_max: 1.5
  thrust_noise_max: 150.0
  box:
    acceleration_weight: [0.3, 0.95]
    omega_b_rad_s: [0.03, 0.5]
    zeta_b: [0.7, 2.0]
    position_omega_c_rad_s: [2.0, 8.0]
    acceleration_omega_c_rad_s: [0.2, 2.0]
    acceleration_delta_zeta: [0.5, 2.0]
  search: {grid_points: 2, local_iterations: 40, tradeoff_points: 7}
analysis:
  rmax_rtol: 1.0e-2
