# Absolute Ki in the {diag} form.
schema: dpdesign.controller/1
name: coverage-pid-ki-diag
vessel: ../../../specs/vessels/cybership2.yaml
method: pole-placement
tuning:
  Omega_rad_s: [1.2, 0.7, 0.8]
  Lambda: [1.0, 1.0, 1.0]
  Ki: {diag: [0.02, 0.02, 0.02]}
