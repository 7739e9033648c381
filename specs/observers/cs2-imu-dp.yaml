# The cs2-imu observer (4.4, positions + g-compensated surge/sway accelerations) retuned for
# the closed loop with acceleration feedback (the estimator of specs/scenarios/cs2-head-seas.yaml).
#
# cs2-imu follows the open-loop recommendations of 4.4.3 (roll-off w_c >= w0, slow
# critically damped bias loop).  In the loop with the section 6.2 controllers that tuning
# fails Table 6.3 (README, "Simulator"): its velocity estimate follows a motion driven by an
# unmodelled force (the wave drift) only through the bias loop, so u^/u is 0.111 - 0.883j
# at 0.06 rad/s and 0.15 at 0.1 rad/s (this tuning: 1.004 - 0.02j and 1.01), and the loop's
# w1 -> x gain peaks at about 1 m/N instead of the state-feedback 0.027 m/N (report section
# "Output feedback"); its acceleration estimate, rolled off only at 1.1 w0, also carries the
# JONSWAP tail (6-20 rad/s) into Ka a_f.  This tuning:
#   - trusts the accelerometer at low frequency (K_f = 0.7) and speeds the bias /
#     velocity-from-position loop up to w_b = 0.5 rad/s, so nu^ follows drift-driven motion;
#   - uses the acceleration estimate for feedback only below w_c = 0.5 rad/s, with a wider
#     notch (delta zeta = 1.0);
#   - rolls the position estimate off at 4 rad/s with a wider notch (delta zeta = 0.75).
# Deliberately below the w_c >= w0 recommendation of 4.4.3; the price is the certified
# yaw-rate bound (Theorem 4.2): 90 deg/s instead of 485 deg/s, still above the vessel's
# 60 deg/s.  Chosen from a sweep of K_f, w_b, the notch widths and roll-offs (2 seeds per
# point, 30-min head-seas runs) as the tuning meeting s_x < 1, ||tau1|| within 10 % of PID
# and r_max >= 60 deg/s together; the sweep itself is not shipped.
schema: dpdesign.observer/1
name: cs2-imu-dp
description: cs2-imu retuned for the closed loop (fast bias loop, K_f 0.7, LF-only acceleration estimate).
vessel: ../vessels/cybership2.yaml
sea_state:
  spectrum: jonswap
  peak_period_s: 0.75
  significant_height_m: 0.02
  gamma: 3.3
sensors:
  velocity: []
  acceleration: [surge, sway]
bias:
  time_constant_s: null        # infinite: true integral action (Theorem 4.2)
wave_models:
  position:
    order: 4
    zeta: 5.0e-4
    delta: 1500.0              # delta * zeta = 0.75
    omega_c_rad_s: 4.0
  acceleration:
    order: 4
    zeta: 5.0e-4
    delta: 2000.0              # delta * zeta = 1.0
    omega_c_rad_s: 0.5         # T_f^-1 (4.109)
    weight: 0.7                # K_f (4.80)
free_gains:
  rule: critical-lf
  omega_b_rad_s: [0.5, 0.5, 0.5]
analysis:
  rmax_rtol: 1.0e-3
