# State-feedback backstepping tracking controller of thesis 5.5.2 (Theorem 5.5), low-speed
# gains (5.89)-(5.91) with C11 = I, matched at r = 0 to the commutating PID cs2-pid
# (Table 6.1, row "Standard PID"): Ki(0), Kp(0), Kd equal that design's gains (rule in
# dpdesign/control/backstepping.py).  The yaw-rate terms of (5.89)-(5.90) make it UGES for any yaw
# rate; the r_max in its gain file is that of the r = 0 linearisation.
schema: dpdesign.controller/1
name: cs2-backstepping
description: Backstepping (5.78), (5.89)-(5.91), equal to cs2-pid at r = 0; integrator leak Lambda = 0.01 1/s.
vessel: ../vessels/cybership2.yaml
method: backstepping
match:
  pid_spec: cs2-pid.yaml
  # (5.76): "the inverse of some large time constants"; not in the PID.  100 s, so V decays
  # at least at 2 Lambda = 0.02 1/s, at the price of a DC stiffness Kp + Ki / Lambda instead
  # of true integral action (the PID's own integral poles are slower still, 1/(5e-4 s)).
  Lambda: [0.01, 0.01, 0.01]     # 1/s
