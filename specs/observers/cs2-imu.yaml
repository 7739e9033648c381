# Simplified wave-filtering observer of thesis 4.4 for the Cybership II experiments
# (4.4.4): JONSWAP head seas, T_p = 0.75 s, H_s = 0.02 m, so w0 = 2 pi / 0.75 = 8.38 rad/s
# (model scale).  Positions, heading and g-compensated surge and sway accelerations (3.4).
schema: dpdesign.observer/1
name: cs2-imu
description: Positions, heading, surge and sway accelerations (IMU), fourth-order wave models.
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
  time_constant_s: null        # infinite: true integral action (allowed by Theorem 4.2)
wave_models:
  position:
    order: 4                   # two second-order sections (4.103)
    # omega0_rad_s from the sea state (8.378 rad/s).  The notch zeros sit at the
    # observer's wave-model poles, so a nearly undamped wave model (zeta = 5e-4)
    # gives a deep notch; delta * zeta = 0.5 sets its width (4.101).
    zeta: 5.0e-4
    delta: 1000.0
    omega_c_rad_s: 9.2         # roll-off 1.1 w0 (w_c >= w0, 4.4.3)
  acceleration:
    order: 4                   # fourth order: second order was not good enough (4.4.3)
    zeta: 5.0e-4
    delta: 1000.0
    omega_c_rad_s: 9.2         # T_f^-1 = w_c (4.109)
    # K_f weight: 1 would disregard the model at low frequency and leave the
    # integrating surge/sway bias unobservable (A_z not Hurwitz); 0.5 blends.
    weight: 0.5
free_gains:
  rule: critical-lf            # default w_b = (d + 1/T_b)/2 per DOF (tuning module)
analysis:
  rmax_rtol: 1.0e-3
consistent_observer:           # the 4.3 observer from the same tuning, structured-P check
  bias_time_constant_s: 100.0  # Theorem 4.1 needs a finite T_b
  # unfiltered acceleration innovation K43 (4.34); larger weights make A_0 unstable
  # or the structured LMI infeasible with this tuning (the 4.3 tuning problem, 4.4)
  acceleration_weight: 0.01
  yaw_rate_range_deg_s: [-60.0, 60.0]
