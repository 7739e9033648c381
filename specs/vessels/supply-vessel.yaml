# Full-scale DP supply vessel (Fossen, Sagatun and Sorensen 1996, "Identification of dynamically
# positioned ships", Modeling, Identification and Control 17(2)).
schema: dpdesign.vessel/1
name: Supply vessel (full scale)
description: >-
  Full-scale offshore supply vessel, L = 76.2 m, linear low-speed design model of
  Fossen, Sagatun and Sorensen (1996).  Masses near 1e7 kg and a yaw inertia near
  4.5e9 kg m^2: a test of scaling and conditioning.  Thrusters are not modelled.
length_m: 76.2
# M = M_RB + M_A, [kg, kg, kg m^2]; symmetric positive definite.
M:
  - [6.7644e6, 0.0, 0.0]
  - [0.0, 1.13412e7, -3.40157e7]
  - [0.0, -3.40157e7, 4.45238e9]
# Linear damping, [kg/s, kg m/s, kg m^2/s].  Not symmetric (d23 = -2.03312e6,
# d32 = -6.72242e5); its symmetric part is positive definite.
D:
  - [7.7032e4, 0.0, 0.0]
  - [0.0, 2.54549e5, -2.03312e6]
  - [0.0, -6.72242e5, 3.84811e8]
# Physical yaw-rate limit used by `dpdesign rmax check`, deg/s.  Chosen, not from the
# source: Froude scaling of the Cybership II limit (60 deg/s at L = 1.255 m, time scales
# with sqrt(L)) gives 60 * sqrt(1.255 / 76.2) = 7.7 deg/s; a 76 m vessel turning in
# transit (about 7 m/s on a turning radius of two ship lengths) reaches about 2.7 deg/s,
# and DP operations stay far below that.  3 deg/s covers every physical manoeuvre.
yaw_rate_limit_deg_s: 3.0
