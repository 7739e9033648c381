# Standard commutating PID of thesis 5.3.1, tuned as in 6.2 (Table 6.1, row "Standard PID").
schema: dpdesign.controller/1
name: cs2-pid
description: Commutating PID, Omega = diag(1.2, 0.7, 0.8), Lambda = I, Ki = 0.02 I (6.1)-(6.3).
vessel: ../vessels/cybership2.yaml
method: pole-placement
tuning:
  Omega_rad_s: [1.2, 0.7, 0.8]     # (6.1)
  Lambda: [1.0, 1.0, 1.0]          # (6.2)
  Ki: [0.02, 0.02, 0.02]           # (6.3), absolute: N/(m s), N/(m s), N m/(rad s)
