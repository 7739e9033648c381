# The base scenario of the capability campaign specs/campaigns/cs2-capability.yaml: the thesis's
# head-seas station keeping (specs/scenarios/cs2-head-seas.yaml, 6.3.1-6.3.2) with a wave-frequency
# response in every direction, so that the campaign can turn the waves round the vessel (it sets
# H_s, the direction and the direction's drift coefficient of each run).
schema: dpdesign.scenario/1
name: cs2-capability
description: Station keeping in waves from any direction (base of the cs2-capability campaign).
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
  # pitch of cs2-head-seas; sway and roll taken equal to them (an assumption: the thesis has no
  # beam-sea response), scaled by sin(beta) as surge and pitch are by cos(beta) (waves.py).
  response: {surge_m_per_m: 0.3, sway_m_per_m: 0.3, pitch_rad_per_m: 2.0, roll_rad_per_m: 2.0}
drift:
  # Newman's approximation (2.82) with a constant surge drift coefficient: -0.5 rho g V^(1/3)
  # (Fig. 2.2 normalisation, V = 0.0232 m^3) = -1400 N/m^2.
  coefficient_N_per_m2: [-1400.0, 0.0, 0.0]
sensors:
  position: {rate_hz: 10.0, noise_std: [0.001, 0.001, 0.1], delay_s: 0.0}
  # Litton LN-200 (Appendix E.2): accelerometer noise 120 micro-g = 0.0012 m/s^2 (1 sigma, Fig. 3.2);
  # gyro angle random walk 0.1 deg/sqrt(h) (LN-200 class; not in the thesis) = 0.0075 deg/s per
  # 20 Hz sample.  The VRU's attitude random walk, sigma_gyro sqrt(h / (2 k_c)), enters the
  # compensated accelerations at frequencies about k_c, where the observer integrates them into
  # nu^ (dpdesign/sim/sensors.py): with 0.05 deg/s it alone gave a 38 mm/s surge-velocity error.
  imu: {acc_noise_std: 0.0012, acc_bias: [0.0, 0.0], gyro_noise_std_deg_s: 0.0075, compensator: dynamic, k_c: 0.05}
estimator:
  # Output feedback by certainty equivalence (5.71)-(5.72) with the simplified observer of 4.4,
  # designed for this loop by loop_design (specs/observers/cs2-imu-loop-afb.yaml, its gain file
  # from `dpdesign synth`), as in cs2-head-seas: it replaces the hand-tuned cs2-imu-dp (peak gain
  # 1.58 from position measurement to estimate, the report's observer section); with
  # the open-loop tuning cs2-imu the AFB designs do not beat PID.  'type: perfect' gives ideal
  # wave filtering.
  # The observer is propagated with the thrust the thrusters produce (from shaft speeds and
  # rudder angles): with the commanded thrust, the rate-limited thrusters' shortfall acts on
  # the observer as an unmodelled force.
  type: observer
  observer_gains: gains/cs2-imu-loop-afb.gains.yaml
  thrust_input: produced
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
