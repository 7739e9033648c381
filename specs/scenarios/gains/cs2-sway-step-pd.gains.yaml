# dpdesign gain file (dpdesign.gains/1); format: docs/gain-file-format.md
# Thesis 7.4.2 gains (7.53)-(7.54), hand-written for the sway-step scenario.
schema: dpdesign.gains/1
name: cs2-sway-step-pd
method: fixed-gains
description: 'Thesis (7.53)-(7.54): Kp = diag(0.5, 0.8, 0.5), Kd = diag(8, 6, 1),
  Ki = 0 (sway-step experiment 7.4.2). Hand-written, not synthesised: no r_max certificate.'
control_law: tau = -Ki R^T(psi) xi - Kp R^T(psi) eta_e - Kd nu_e - Ka a_f
vessel:
  name: Cybership II
  M:
  - [25.8, 0, 0]
  - [0, 33.8, 0]
  - [0, 0, 2.76]
  D:
  - [2.0, 0, 0]
  - [0, 7.0, 0.1]
  - [0, 0.1, 0.5]
  G:
  - [0.0, 0.0, 0.0]
  - [0.0, 0.0, 0.0]
  - [0.0, 0.0, 0.0]
  yaw_rate_limit_deg_s: 60.0
gains:
  Ki:
  - [0.0, 0.0, 0.0]
  - [0.0, 0.0, 0.0]
  - [0.0, 0.0, 0.0]
  Kp:
  - [0.5, 0, 0]
  - [0, 0.8, 0]
  - [0, 0, 0.5]
  Kd:
  - [8.0, 0, 0]
  - [0, 6.0, 0]
  - [0, 0, 1.0]
  Ka: []
acceleration_filter:
  type: none
  T_f_s: null
  n_a: 0
  A_f: []
  B_f: []
  Pi: []
