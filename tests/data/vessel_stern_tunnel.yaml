# Test vessel for the allocation tests: Cybership II's thrusters (Appendix E.2.2) plus a
# hypothetical stern tunnel thruster, so that with one rudder fixed at zero (7.4.2)
# dim N(A) = 2 and rank Pi_k N = 2: the full 7.3.6 algorithm (equicost line,
# continuity restoration) is exercised.  Not a real ship.
schema: dpdesign.vessel/1
name: cs2 with stern tunnel (test)
M: [[25.8, 0, 0], [0, 33.8, 0], [0, 0, 2.76]]
D: [[2.0, 0, 0], [0, 7.0, 0.1], [0, 0.1, 0.5]]
yaw_rate_limit_deg_s: 60.0
thrusters:
  - {name: port, type: propeller-rudder, position_m: [-0.54, -0.075], k_Tp: 3.74e-3, k_Tn: 5.05e-3,
     k_Lw: 2.10e-2, k_Ld1: 0.927, k_Ld2: -0.557, k_Dw: 9.64e-3, k_Dd1: 0.079, k_Dd2: 0.615,
     max_shaft_speed_hz: 20.0, max_rudder_angle_deg: 45.0}
  - {name: starboard, type: propeller-rudder, position_m: [-0.54, 0.075], k_Tp: 3.74e-3, k_Tn: 5.05e-3,
     k_Lw: 2.10e-2, k_Ld1: 0.927, k_Ld2: -0.557, k_Dw: 9.64e-3, k_Dd1: 0.079, k_Dd2: 0.615,
     max_shaft_speed_hz: 20.0, max_rudder_angle_deg: 45.0}
  - {name: bow, type: tunnel, position_m: [1.14, 0.0], k_Tp: 1.84e-4, k_Tn: 1.88e-4, max_shaft_speed_hz: 60.0}
  - {name: stern, type: tunnel, position_m: [-0.40, 0.0], k_Tp: 1.84e-4, k_Tn: 1.88e-4, max_shaft_speed_hz: 60.0}
