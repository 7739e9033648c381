# Thesis 7.4.2, Fig. 7.10-7.16: a 0.30 m sway step at t = 2 s at fixed heading in calm water,
# Kp = diag(0.5, 0.8, 0.5), Kd = diag(8, 6, 1), Ki = 0 (gain file gains/cs2-sway-step-pd.gains.yaml),
# inward rudder deflection, one solution per rudder (minimum 2-norm), r_o = (1.5 mN, 0),
# feasible sector widths 0, 10, 20, 32 deg (7.55), one run each.
schema: dpdesign.scenario/1
name: cs2-sway-step
description: 0.30 m sway step with rudder sector widths 0/10/20/32 deg (Fig. 7.10-7.16).
reproduces: thesis-fig-7.14    # the report shows the thesis's power fractions of Fig. 7.14-7.15
vessel: ../vessels/cybership2-truth.yaml
plant: {model: truth, nonlinear: true, coriolis: true}
duration_s: 70.0
analysis_start_s: 0.0
timing: {step_s: 0.05, control_rate_hz: 10.0}
sensors:
  position: {rate_hz: 10.0, noise_std: [0.0, 0.0, 0.0]}
estimator: {type: perfect}
reference:
  centre_of_rotation_m: [0.0, 0.0]
  setpoints:
    - {time_s: 0.0, eta: [0.0, 0.0, 0.0]}
    - {time_s: 2.0, eta: [0.0, 0.30, 0.0], ramp_s: 0.0}
allocation:
  type: thrusters
  alpha_max_deg: [0.0, 10.0, 20.0, 32.0]
  r_o_mN: 1.5
  layout: inward
  rate_limits: {shaft_hz_per_s: 40.0, rudder_deg_s: 60.0}
output:
  baseline: cs2-sway-step-pd
