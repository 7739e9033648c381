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
# Loading conditions, illustrative (the source identifies one condition only): ballast with
# M and D at 85 % and 80 % of the identified model, fully loaded at 115 % and 120 %.  The designs
# are certified over every vessel whose (M^-1, M^-1 D) lies between the two (the gain files'
# 'robust' section; dpdesign/modelling/loading.py).  M has the cross term m23, so the loading is
# given as conditions, not as ranges.
loading:
  conditions:
    - name: ballast
      M:
        - [5.74974e+06, 0, 0]
        - [0, 9.64002e+06, -2.89133e+07]
        - [0, -2.89133e+07, 3.78452e+09]
      D:
        - [61625.6, 0, 0]
        - [0, 203639, -1.6265e+06]
        - [0, -537794, 3.07849e+08]
    - name: loaded
      M:
        - [7.77906e+06, 0, 0]
        - [0, 1.30424e+07, -3.91181e+07]
        - [0, -3.91181e+07, 5.12024e+09]
      D:
        - [92438.4, 0, 0]
        - [0, 305459, -2.43974e+06]
        - [0, -806690, 4.61773e+08]
