# Observer whose free gains are synthesised by the LMI of dpdesign/observer/lmi_gains.py,
# with every LMI setting given (the shipped specs use the critical-lf rule).
schema: dpdesign.observer/1
name: coverage-observer-lmi
description: LMI free gains, every setting.
vessel: ../../../specs/vessels/cybership2.yaml
sea_state:
  spectrum: jonswap
  peak_period_s: 0.75
  significant_height_m: 0.02
wave_models:
  position:
    order: 2
    zeta: 5.0e-4
    delta: 1000.0
    omega_c_rad_s: 9.2
free_gains:
  rule: lmi
  omega_b_rad_s: 0.2
  objective: decay
  iterations: 2
  gain_bound: 5.0
  yaw_rate_deg_s: 30.0
