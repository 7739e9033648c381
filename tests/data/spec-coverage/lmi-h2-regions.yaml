# LMI spec: H2 objective with an H-inf bound, both weight mappings, a state-space filter
# (filter states a_f1, a_f2), every region piece type, rmax_rad_s, the w1..w3 aliases, analysis.
schema: dpdesign.controller/1
name: coverage-lmi-h2
description: every design key.
vessel: ../../../specs/vessels/cybership2.yaml
method: lmi
acceleration_feedback:
  measured: [surge]
  filter:
    type: state-space
    A_f: [[-2.0, 0.0], [1.0, -2.0]]
    B_f: [[2.0], [0.0]]
disturbances: {w1: 1.0, w2: 1.0, w3: 0.5}
performance:
  hinf: {x: 1.0, y: 1.0, psi: 1.0, tau1: 0.05, tau2: 0.05, tau3: 0.05, a_f1: 0.1}
  h2: {xi_x: 0.01, xi_y: 0.01, xi_psi: 0.01, u: 0.1, v: 0.1, r: 0.1,
       tau_surge: 0.05, tau_sway: 0.05, tau_yaw: 0.05, a_f2: 0.1}
design:
  objective: h2
  hinf_bound: 100.0
  h2_bound: 50.0
  region:
    - {type: half-plane, decay_rate_rad_s: 0.01}
    - {type: disk, radius_rad_s: 10.0, center_rad_s: 1.0}
    - {type: sector, half_angle_deg: 60.0}
    - {type: vertical-strip, min_decay_rate_rad_s: 0.01, max_decay_rate_rad_s: 20.0}
    - {type: horizontal-strip, max_frequency_rad_s: 15.0}
  rmax_rad_s: 5.0
analysis:
  rmax_rtol: 1.0e-2
  channels: [{input: w_sway, output: y}, {input: w2, output: v}]
