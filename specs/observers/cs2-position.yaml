# Simplified wave-filtering observer of thesis 4.4 for the Cybership II experiments
# (4.4.4): JONSWAP head seas, T_p = 0.75 s, H_s = 0.02 m, so w0 = 2 pi / 0.75 = 8.38 rad/s
# (model scale).  Positions and compass heading only.
schema: dpdesign.observer/1
name: cs2-position
description: Positions and heading, fourth-order wave models, notch at 1.33 Hz.
vessel: ../vessels/cybership2.yaml
sea_state:
  spectrum: jonswap
  peak_period_s: 0.75
  significant_height_m: 0.02
  gamma: 3.3
sensors:
  velocity: []
  acceleration: []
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
free_gains:
  rule: critical-lf            # default w_b = (d + 1/T_b)/2 per DOF (tuning module)
analysis:
  rmax_rtol: 1.0e-3
consistent_observer:           # the 4.3 observer from the same tuning, structured-P check
  bias_time_constant_s: 100.0  # Theorem 4.1 needs a finite T_b
  yaw_rate_range_deg_s: [-60.0, 60.0]
