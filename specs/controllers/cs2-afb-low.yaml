# Commutating PID with dynamic acceleration feedback, thesis 5.4, tuned as in 6.2
# (Table 6.1, row "Low AFB"): same Omega, Lambda and Ki as the PID; surge acceleration
# gain gamma_1 = 0.78 times m11, sway gamma_2 = 0 (6.4).
schema: dpdesign.controller/1
name: cs2-afb-low
description: Acceleration feedback, gamma = (0.78, 0), first-order filter T_f = 0.5 s.
vessel: ../vessels/cybership2.yaml
method: pole-placement
tuning:
  Omega_rad_s: [1.2, 0.7, 0.8]
  Lambda: [1.0, 1.0, 1.0]
  Ki: [0.02, 0.02, 0.02]
acceleration_feedback:
  measured: [surge, sway]          # Pi of (5.53)
  gain_fraction: [0.78, 0.0]        # Ka = [[g1 m11, 0], [0, g2 m22], [0, 0]] (Table 6.1)
  filter:
    type: lowpass                  # A_f = -B_f = -I/T_f (5.52)
    # Not stated in the thesis beyond T_f << min(m11/d11, m22/d22) = 4.83 s (5.54);
    # chosen one tenth of that.  The report shows how the results move with T_f.
    T_f_s: 0.5
