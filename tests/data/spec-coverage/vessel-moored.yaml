# Mooring stiffness G in the {diag} form; one tunnel thruster, a propeller-rudder without the
# optional max_rudder_angle_deg and max_shaft_speed_hz.
schema: dpdesign.vessel/1
name: coverage moored vessel
description: G present.
length_m: 2.0
M: [[25.8, 0.0, 0.0], [0.0, 33.8, 0.0], [0.0, 0.0, 2.76]]
D: [[2.0, 0.0, 0.0], [0.0, 7.0, 0.1], [0.0, 0.1, 0.5]]
G: {diag: [1.0, 1.0, 0.5]}
yaw_rate_limit_deg_s: 60.0
thrusters:
  - {name: main, type: propeller-rudder, position_m: [-0.5, 0.0], k_Tp: 3.7e-3, k_Tn: 5.0e-3,
     k_Lw: 2.1e-2, k_Ld1: 0.9, k_Ld2: -0.5, k_Dw: 9.6e-3, k_Dd1: 0.08, k_Dd2: 0.6}
  - {name: bow, type: tunnel, position_m: [1.0, 0.0], k_Tp: 1.8e-4, k_Tn: 1.9e-4}
