# Cybership II, model scale (1:70), thesis Appendix E.
schema: dpdesign.vessel/1
name: Cybership II
description: >-
  Model-scale supply vessel of the NTNU Marine Cybernetics Laboratory.  Design model
  of Table E.1 (rigid body plus added mass, linear damping), thrusters and rudders of
  eq. (E.5)-(E.11) with Tables E.2-E.3.
length_m: 1.255
# M = M_RB + M_A (Table E.1): m - X_udot = 23.8 + 2, m - Y_vdot = 23.8 + 10,
# I_z - N_rdot = 1.76 + 1; x_g = Y_rdot = N_vdot = 0.  [kg, kg, kg m^2]
M:
  - [25.8, 0.0, 0.0]
  - [0.0, 33.8, 0.0]
  - [0.0, 0.0, 2.76]
# D_L (Table E.1): -X_u = 2, -Y_v = 7, -Y_r = -N_v = 0.1, -N_r = 0.5.  [kg/s, kg m/s, kg m^2/s]
D:
  - [2.0, 0.0, 0.0]
  - [0.0, 7.0, 0.1]
  - [0.0, 0.1, 0.5]
# Physical yaw-rate limit used by `dpdesign rmax check`.  Thesis 6.2: the certified bounds
# (590-780 deg/s) "exceed the physical limit by a factor of 10", i.e. about 60 deg/s.
yaw_rate_limit_deg_s: 60.0
# Loading conditions (thesis-independent; dpdesign/modelling/loading.py): the designs are also
# certified for every vessel with the surge and sway masses m11, m22 and the yaw inertia m33 within
# +-25 % and all of D within +-50 % of the model above (the 8 corners of that box are the vertices
# of one common Lyapunov matrix; the gain files' 'robust' section).
loading:
  ranges: {mass: 0.25, yaw_inertia: 0.25, damping: 0.5}
thrusters:
  # Main propellers with Becker rudders, eq. (E.5)-(E.8), Tables E.2-E.3, positions (E.9)-(E.10).
  - name: port
    type: propeller-rudder
    position_m: [-0.54, -0.075]
    k_Tp: 3.74e-3        # N s^2
    k_Tn: 5.05e-3        # N s^2
    k_Lw: 2.10e-2        # s
    k_Ld1: 0.927         # 1/rad
    k_Ld2: -0.557        # 1/rad^2
    k_Dw: 9.64e-3        # s
    k_Dd1: 0.079         # 1/rad
    k_Dd2: 0.615         # 1/rad^2
    max_shaft_speed_hz: 20.0     # range of the bollard-pull tests, Fig. D.4 (rev/s)
    max_rudder_angle_deg: 35.0   # assumed; the thesis's widest feasible sector is 32 deg (7.55)
  - name: starboard
    type: propeller-rudder
    position_m: [-0.54, 0.075]
    k_Tp: 3.74e-3
    k_Tn: 5.05e-3
    k_Lw: 2.10e-2
    k_Ld1: 0.927
    k_Ld2: -0.557
    k_Dw: 9.64e-3
    k_Dd1: 0.079
    k_Dd2: 0.615
    max_shaft_speed_hz: 20.0
    max_rudder_angle_deg: 35.0
  # Bow tunnel thruster, sway force only, position (E.11).
  - name: bow
    type: tunnel
    position_m: [1.14, 0.0]
    k_Tp: 1.84e-4
    k_Tn: 1.88e-4
    max_shaft_speed_hz: 60.0     # range of the bollard-pull tests, Fig. D.5 (rev/s)
