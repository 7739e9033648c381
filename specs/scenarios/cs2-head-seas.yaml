# Thesis 6.3.1-6.3.2: Cybership II keeping station at eta_d = 0 in irregular head seas,
# JONSWAP H_s = 2 cm, T_s = 0.75 s (w = 8.38 rad/s, taken as the peak period), gamma = 3.3,
# no wind or current; 30 min runs of which the last 20 min are analysed (Table 6.3).
schema: dpdesign.scenario/1
name: cs2-head-seas
description: Station keeping in head seas, slowly-varying drift by Newman's approximation (Table 6.3).
vessel: ../vessels/cybership2-truth.yaml
plant: {model: truth, nonlinear: true, coriolis: true}
duration_s: 1800.0
analysis_start_s: 600.0
timing:
  step_s: 0.05            # plant RK4, IMU and estimator at 20 Hz (dpdesign/sim/loop.py)
  control_rate_hz: 10.0   # controller and allocation; the camera system's 10 Hz (E.2)
waves:
  Hs_m: 0.02
  Tp_s: 0.75
  gamma: 3.3
  direction_deg: 0.0      # coming from ahead (head seas)
  components: 200
  # First-order response per metre of wave amplitude (the thesis gives no RAOs): surge and
  # pitch of a 1.255 m hull in 0.88 m waves (wave slope k = 7.2 rad/m at the peak, reduced
  # by averaging over the hull length).
  response: {surge_m_per_m: 0.3, pitch_rad_per_m: 2.0}
drift:
  # Newman's approximation (2.82) with a constant surge drift coefficient: -0.5 rho g V^(1/3)
  # (Fig. 2.2 normalisation, V = 0.0232 m^3) = -1400 N/m^2.
  coefficient_N_per_m2: [-1400.0, 0.0, 0.0]
sensors:
  position: {rate_hz: 10.0, noise_std: [0.001, 0.001, 0.1], delay_s: 0.0}
  imu: {acc_noise_std: 0.005, acc_bias: [0.0, 0.0], gyro_noise_std_deg_s: 0.05, compensator: dynamic, k_c: 0.05}
estimator:
  type: perfect           # ideal wave filtering; 'observer' with observer_spec: ../observers/cs2-imu.yaml
controller:
  acceleration_input: estimate   # the LF acceleration estimate (6.3.2)
reference:
  centre_of_rotation_m: [0.0, 0.0]
  setpoints: [{time_s: 0.0, eta: [0.0, 0.0, 0.0]}]
allocation:
  type: thrusters
  alpha_max_deg: null     # the sector inscribed in each rudder's attainable region
  r_o_mN: 1.5
  layout: inward
  rate_limits: {shaft_hz_per_s: 40.0, rudder_deg_s: 60.0}
output:
  baseline: cs2-pid
  csv_every: 2
