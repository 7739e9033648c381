# Robust LMI design (5.3.2 over the loading set of specs/vessels/cybership2.yaml: m11, m22, m33
# +-25 %, D +-50 %): the goals of cs2-lmi-hinf-rmax, but ONE state feedback (PID and acceleration
# gains) designed with a common X at the 8 vertices and the nominal model, so that the H-inf bound,
# the pole region and the prescribed r_max of 600 deg/s (ten times the physical limit) hold for
# every loading in the set (dpdesign/control/lmi/robust_synthesis.py).
schema: dpdesign.controller/1
name: cs2-lmi-robust
description: >-
  Robust over the loading set: H-inf (w -> position, integral and thrust) with decay rate, damping
  and bandwidth constraints and a prescribed r_max of 600 deg/s at every vertex, surge and sway
  acceleration feedback.
vessel: ../vessels/cybership2.yaml
method: lmi
acceleration_feedback:
  measured: [surge, sway]          # Pi of (5.53)
  filter:
    type: lowpass                  # A_f = -B_f = -I/T_f (5.52); same T_f as cs2-afb-low
    T_f_s: 0.5
# size of a unit disturbance per DOF, N, N, N m (column scaling of B_w)
disturbances: {w_surge: 1.0, w_sway: 1.0, w_yaw: 1.0}
performance:
  # H-inf output z = weights * [xi, eta_e, tau]; 1/(m s), 1/m, 1/rad, 1/N, 1/(N m).
  # The integral weight is small: at DC the integral action forces tau = -w, so the
  # tau weight (0.05) is also a floor on the achievable norm.
  hinf: {xi_x: 0.01, xi_y: 0.01, xi_psi: 0.01, x: 1.0, y: 1.0, psi: 1.0,
         tau_surge: 0.05, tau_sway: 0.05, tau_yaw: 0.05}
design:
  objective: hinf
  robust: true                     # one K for every vertex of the vessel's loading set
  region:
    - {type: half-plane, decay_rate_rad_s: 0.02}   # every mode decays faster than exp(-0.02 t)
    - {type: sector, min_damping: 0.5}              # relative damping >= 0.5
    - {type: disk, radius_rad_s: 10.0}              # bandwidth <= 10 rad/s (filter corner 2 rad/s)
  # Ten times the physical limit of 60 deg/s (specs/vessels/cybership2.yaml), the margin
  # the thesis reports for its pole-placement designs (Table 6.1: 590-780 deg/s).
  rmax_deg_s: 600.0
