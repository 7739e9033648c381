# A positions + surge/sway accelerations observer (4.4) for the full-scale supply vessel
# (specs/vessels/supply-vessel.yaml), designed for the loop with its LMI controller
# (specs/controllers/sv-lmi-hinf-rmax.yaml, surge and sway acceleration feedback) by the same
# method as cs2-imu-loop (loop_design, dpdesign/control/observer_loop.py).  Design sea state
# T_p = 8 s, H_s = 2.5 m (w0 = 0.785 rad/s).  The box is the Cybership II box carried to full
# scale by Froude's time scale sqrt(76.2 / 1.255) = 7.8 (rates divided by 7.8; K_f, zeta_b and
# the notch widths unchanged); the targets are the same dimensionless ones, the yaw-rate target
# the vessel's 3 deg/s.  Used by specs/scenarios/sv-head-seas.yaml through its gain file.
schema: dpdesign.observer/1
name: sv-imu-loop
description: Supply vessel, positions + surge/sway accelerations, K_f, w_b, zeta_b, roll-offs and acceleration notch chosen for the loop with sv-lmi-hinf-rmax.
vessel: ../vessels/supply-vessel.yaml
sea_state:
  spectrum: jonswap
  peak_period_s: 8.0
  significant_height_m: 2.5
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
    delta: 1500.0              # delta * zeta = 0.75 (swept in the trade-off curve)
  acceleration:
    order: 4
    zeta: 5.0e-4
free_gains:
  rule: critical-lf
loop_design:
  controllers: [../controllers/sv-lmi-hinf-rmax.yaml]
  lf_gain_max: 1.05
  lf_band_fraction: 0.2
  notch_depth_max: 1.0e-3
  acceleration_leak_max: 0.03
  wave_band: [0.5, 3.0]
  box:
    acceleration_weight: [0.3, 0.95]
    omega_b_rad_s: [0.004, 0.064]
    zeta_b: [0.7, 2.0]
    position_omega_c_rad_s: [0.26, 1.03]
    acceleration_omega_c_rad_s: [0.026, 0.26]
    acceleration_delta_zeta: [0.5, 2.0]
  search: {grid_points: 2, local_iterations: 40, tradeoff_points: 7}
analysis:
  rmax_rtol: 1.0e-2
