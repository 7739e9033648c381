# Full-scale LMI design for the supply vessel (specs/vessels/supply-vessel.yaml), thesis
# 5.3.2 and 5.4: minimise H-inf w -> z with a pole region and a prescribed r_max, surge and
# sway acceleration feedback.  The weights are the Cybership II ones (cs2-lmi-hinf-rmax)
# carried to full scale: forces per unit mass and Froude time scaling (sqrt(76.2/1.255) = 7.8).
schema: dpdesign.controller/1
name: sv-lmi-hinf-rmax
description: >-
  Full-scale supply vessel: H-inf with decay rate, damping and bandwidth constraints and a
  prescribed r_max of 30 deg/s (ten times the physical limit of 3 deg/s).
vessel: ../vessels/supply-vessel.yaml
method: lmi
acceleration_feedback:
  measured: [surge, sway]
  filter:
    type: lowpass              # T_f << min(m11/d11, m22/d22) = 44.6 s (5.54); Froude-scaled 0.5 s
    T_f_s: 4.0
# a unit disturbance: 100 kN surge and sway, 10 MN m yaw
disturbances: {w_surge: 1.0e5, w_sway: 1.0e5, w_yaw: 1.0e7}
performance:
  hinf: {xi_x: 0.001, xi_y: 0.001, xi_psi: 0.1, x: 1.0, y: 1.0, psi: 100.0,
         tau_surge: 5.0e-7, tau_sway: 5.0e-7, tau_yaw: 5.0e-9}
design:
  objective: hinf
  region:
    - {type: half-plane, decay_rate_rad_s: 0.002}
    - {type: sector, min_damping: 0.5}
    - {type: disk, radius_rad_s: 1.0}
  rmax_deg_s: 30.0
