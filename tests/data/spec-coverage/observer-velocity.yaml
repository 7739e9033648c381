# Observer measuring body velocities (a velocity wave model), wave parameters given per
# channel instead of from a sea state, a finite bias time constant per DOF, free_gains without
# omega_b_rad_s, analysis without rmax_rtol, a consistent observer with the defaults.
schema: dpdesign.observer/1
name: coverage-observer-velocity
description: velocity measurements, no sea state.
vessel: ../../../specs/vessels/cybership2.yaml
sensors:
  velocity: [surge, sway, yaw]
bias:
  time_constant_s: [100.0, 100.0, 50.0]
wave_models:
  position:
    order: 2
    omega0_rad_s: [8.0, 8.0, 8.0]
    zeta: 0.05
    delta: 10.0
    omega_c_rad_s: 9.0
  velocity:
    order: 2
    omega0_rad_s: 8.0
    zeta: [0.05, 0.05, 0.05]
    delta: [10.0, 10.0, 10.0]
    omega_c_rad_s: [9.0, 9.0, 9.0]
free_gains:
  rule: critical-lf
analysis: {}
consistent_observer: {}
