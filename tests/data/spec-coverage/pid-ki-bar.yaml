# Normalised integral gain Ki_bar in the {diag} form; explicit Ka with a state-space filter
# (n_a = 2 states for n_ya = 1 measured acceleration); analysis with both keys.
schema: dpdesign.controller/1
name: coverage-pid-ki-bar
description: Ki_bar, Ka, state-space filter, analysis.
vessel: ../../../specs/vessels/cybership2.yaml
method: pole-placement
tuning:
  Omega_rad_s: [1.2, 0.7, 0.8]
  Lambda: [1.0, 1.0, 1.0]
  Ki_bar: {diag: [1.0e-3, 1.0e-3, 1.0e-3]}
acceleration_feedback:
  measured: [surge]
  Ka: [[10.0, 0.0], [0.0, 0.0], [0.0, 0.0]]
  filter:
    type: state-space
    A_f: [[-2.0, 0.0], [1.0, -2.0]]
    B_f: [[2.0], [0.0]]
analysis:
  rmax_rtol: 1.0e-2
  channels:
    - {input: w_surge, output: x}
    - {input: w3, output: tau3}
