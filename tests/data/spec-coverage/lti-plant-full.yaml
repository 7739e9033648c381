# kind: lti-plant with every optional matrix: D_zw, a separate H2 output (C_2, D_2u) and the
# rotation structure S_T (so rmax_rad_s may be prescribed); region pieces as for method: lmi.
kind: lti-plant
name: coverage-lti
description: every optional matrix.
A: [[0.0, 1.0], [-1.0, -0.2]]
B_w: [[0.0], [1.0]]
B_u: [[0.0], [1.0]]
C_z: [[1.0, 0.0], [0.0, 0.0]]
D_zu: [[0.0], [0.5]]
D_zw: [[0.0], [0.1]]
C_2: [[1.0, 0.0]]
D_2u: [[0.2]]
S_T: [[0.0, 1.0], [-1.0, 0.0]]
design:
  objective: h2
  hinf_bound: 10.0
  h2_bound: 10.0
  region:
    - {type: half-plane, decay_rate_rad_s: 0.01}
    - {type: disk, radius_rad_s: 10.0}
    - {type: sector, min_damping: 0.3}
    - {type: vertical-strip, min_decay_rate_rad_s: 0.0, max_decay_rate_rad_s: 20.0}
    - {type: horizontal-strip, max_frequency_rad_s: 15.0}
  rmax_rad_s: 0.5
  max_gain: 1.0e6
