# Backstepping with its parameters given directly; C12 and C2 in the {diag} form; analysis.
schema: dpdesign.controller/1
name: coverage-backstepping
description: parameters instead of match.
vessel: vessel-diag.yaml
method: backstepping
parameters:
  Delta1: [0.5, 0.5, 0.25]
  Delta2: [2.0, 2.0, 1.0]
  C12: {diag: [1.0, 0.5, 2.0]}
  C2: {diag: [1.0, 2.0, 0.5]}
  Lambda: [0.1, 0.1, 0.2]
analysis:
  rmax_rtol: 1.0e-2
  channels: [{input: w_yaw, output: psi}]
