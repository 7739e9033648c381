# The cs2-imu observer (4.4, positions + g-compensated surge/sway accelerations) designed for the
# loop of specs/scenarios/cs2-head-seas.yaml by a method, not by hand (compare cs2-imu-dp, found by
# a hand sweep): `dpdesign synth` chooses the parameters under loop_design.box by a deterministic
# grid + compass search (dpdesign/control/observer_loop.py, docs/tuning-guide.md) that minimises
# the largest in-loop w1 -> x peak (H-inf of plant + observer + controller, 5.71-5.72) over the
# three controllers of Table 6.3 subject to
#   - no position or heading channel with gain above 1.05 from measurement to estimate below w0/5
#     (cs2-imu-dp peaks at 1.58 at 0.176 Hz: it amplifies sensor noise);
#   - the notch removing the wave peak (|y -> eta^(j w0)| <= 1e-3);
#   - the acceleration estimate passing at most 3 % of the measured acceleration over the wave
#     band [0.5, 3] w0 (cs2-imu-dp: 3.1 %);
#   - observer r_max (Theorem 4.2) certified above the vessel's 60 deg/s.
# Its gain file is specs/scenarios/gains/cs2-imu-loop.gains.yaml (chosen values, every explored
# point, the trade-off sweep).  The head-seas scenario keeps cs2-imu-dp: the 1.05 bound needs a
# slow low-frequency loop whose velocity estimate integrates the accelerometer's low-frequency
# errors (in-loop acceleration-error -> x gain 14 m/(m/s^2) against 1.3), and in the head-seas
# simulation acceleration feedback then no longer beats PID (README, "Observer for the loop").
schema: dpdesign.observer/1
name: cs2-imu-loop
description: cs2-imu with K_f, w_b, zeta_b, the roll-offs and the acceleration notch chosen for the loop (loop_design).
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
  lf_gain_max: 1.05
  lf_band_fraction: 0.2
  notch_depth_max: 1.0e-3
  acceleration_leak_max: 0.03
  wave_band: [0.5, 3.0]
  box:
    acceleration_weight: [0.3, 0.95]
    omega_b_rad_s: [0.03, 0.3]
    zeta_b: [0.7, 2.0]
    position_omega_c_rad_s: [2.0, 8.0]
    acceleration_omega_c_rad_s: [0.2, 2.0]
    acceleration_delta_zeta: [0.5, 2.0]
  search: {grid_points: 2, local_iterations: 40, tradeoff_points: 7}
analysis:
  rmax_rtol: 1.0e-2
