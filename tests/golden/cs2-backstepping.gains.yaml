# dpdesign gain file (dpdesign.gains/1); format: docs/gain-file-format.md
# tau = -Ki R^T(psi) xi - Kp R^T(psi) eta_e - Kd nu_e - Ka a_f
schema: dpdesign.gains/1
name: cs2-backstepping
method: backstepping
description: Backstepping (5.78), (5.89)-(5.91), equal to cs2-pid at r = 0; integrator leak Lambda = 0.01 1/s.
control_law: tau = -Ki R^T(psi) xi - Kp R^T(psi) eta_e - Kd nu_e - Ka a_f
units:
  Ki: N/(m s), N/(m s), N m/(rad s) (rows surge, sway, yaw; xi = integral of eta_e)
  Kp: N/m, N/m, N m/rad
  Kd: N s/m, N s/m, N m s/rad
  Ka: N per (m/s^2) of filtered acceleration a_f
  A_f: 1/s
  B_f: 1/s
  M: kg, kg, kg m^2
  D: kg/s, kg m/s, kg m^2/s
  rmax: rad/s and deg/s
  poles: rad/s (real, imaginary)
vessel:
  name: Cybership II
  M:
  - [25.8, 0.0, 0.0]
  - [0.0, 33.8, 0.0]
  - [0.0, 0.0, 2.76]
  D:
  - [2.0, 0.0, 0.0]
  - [0.0, 7.0, 0.1]
  - [0.0, 0.1, 0.5]
  G:
  - [0.0, 0.0, 0.0]
  - [0.0, 0.0, 0.0]
  - [0.0, 0.0, 0.0]
  yaw_rate_limit_deg_s: 60.0
  spec_sha256: b537dff0486ee0cfe32483a4a87a1de9d1d326bbd4fe8b46e85ec72e44ab826f
gains:
  Ki:
  - [0.019999999999999997, 0.0, 0.0]
  - [0.0, 0.02, 0.0]
  - [0.0, 0.0, 0.020000000000000007]
  Kp:
  - [37.152, 0.0, 0.0]
  - [0.0, 16.562, 0.0]
  - [0.0, 0.0, 1.7664]
  Kd:
  - [59.92, 0.0, 0.0]
  - [0.0, 40.31999999999999, -0.1]
  - [0.0, -0.1, 3.9159999999999995]
  Ka: []
acceleration_filter:
  type: none
  T_f_s: null
  n_a: 0
  A_f: []
  B_f: []
  Pi: []
tuning: null
closed_loop:
  n_states: 9
  states: [xi_x, xi_y, xi_psi, x, y, psi, u, v, r]
  poles:
  - [-1.2251541574950733, 0.0]
  - [-1.1743070297214961, 0.0]
  - [-0.8902217716887507, 0.0]
  - [-0.7284998075266064, 0.0]
  - [-0.6981183600824628, 0.0]
  - [-0.6702884170519616, 0.0]
  - [-0.011659868228785952, 0.0]
  - [-0.0012117754214316934, 0.0]
  - [-0.0005388127834300427, 0.0]
rmax:
  rad_s: 15.87110618014618
  deg_s: 909.3474003263738
  bracket_rad_s: [15.87110618014618, 15.88539017570831]
  bracket_deg_s: [909.3474003263738, 910.1658129866673]
  bracket_rel_width: 0.0008999999999998668
  rtol: 0.001
  upper_reason: not certifiable (solver optimal, margin <= 0)
  frozen_rate_upper_bound_rad_s: 54.0464684559514
  solver: CLARABEL
  solver_version: 0.11.1
  solves: 7
  certificate:
    P:
    - [3.5360508949123047e-06, 0.0, 0.0, 0.00016418478640577508, 0.0, 0.0, 1.919586233600812e-06, 0.0, 0.0]
    - [0.0, 3.5362027101971143e-06, 1.7516713626019643e-24, 0.0, 0.00016419880968443257, -1.6992527541254503e-23, 0.0, 2.4166042811715907e-06,
      -4.5728369206515556e-24]
    - [0.0, 1.7516713626019643e-24, 0.029035365818394325, 0.0, -9.9850275415403e-21, 0.07055333204710018, 0.0, 6.672422728369165e-20,
      0.043206586473503374]
    - [0.00016418478640577508, 0.0, 0.0, 0.20216329233447533, 0.0, 0.0, 0.002342994347352349, 0.0, 0.0]
    - [0.0, 0.00016419880968443257, -9.9850275415403e-21, 0.0, 0.20191993714558662, -8.212637342472207e-21, 0.0, 0.0036773641062148943,
      -6.6787672026961015e-21]
    - [0.0, -1.6992527541254503e-23, 0.07055333204710018, 0.0, -8.212637342472207e-21, 0.45547711285542136, 0.0, -6.44246517944711e-20,
      0.23461658228576354]
    - [1.919586233600812e-06, 0.0, 0.0, 0.002342994347352349, 0.0, 0.0, 0.16615618733122425, 0.0, 0.0]
    - [0.0, 2.4166042811715907e-06, 6.672422728369165e-20, 0.0, 0.0036773641062148943, -6.44246517944711e-20, 0.0, 0.33142328080695155,
      -2.8508263808837843e-19]
    - [0.0, -4.5728369206515556e-24, 0.043206586473503374, 0.0, -6.6787672026961015e-21, 0.23461658228576354, 0.0, -2.8508263808837843e-19,
      0.20256455232574802]
    check:
      r_rad_s: 15.87110618014618
      lambda_min_P: 0.24969677080098204
      lambda_max_plus: -5.032452775522071e-06
      lambda_max_minus: -5.032452775522071e-06
      tol_P: 2.773425386115565e-14
      tol_L: 2.4140673461893907e-10
      ok: true
norms:
  w_surge->x:
    input: w_surge
    output: x
    hinf: 0.026923526094821685
    hinf_lmi: 0.026923525912667525
    hinf_rel_diff: 6.765613061592988e-09
    hinf_peak_frequency_rad_s: 0.021373250437496383
    h2: 0.014744401269268601
    energy_to_peak: 0.014744401269268601
  w_surge->tau_surge:
    input: w_surge
    output: tau_surge
    hinf: 1.1303767557303568
    hinf_lmi: 1.1303767559686808
    hinf_rel_diff: 2.108359234844045e-10
    hinf_peak_frequency_rad_s: 0.8189666811963539
    h2: 1.1932309647443122
    energy_to_peak: 1.1932309647443122
  w_sway->y:
    input: w_sway
    output: y
    hinf: 0.06044024507999282
    hinf_lmi: 0.060440245021842365
    hinf_rel_diff: 9.621148391301412e-10
    hinf_peak_frequency_rad_s: 0.02445284118898266
    h2: 0.02526932419868663
    energy_to_peak: 0.02526932419868663
  w_sway->tau_sway:
    input: w_sway
    output: tau_sway
    hinf: 1.0527817461266387
    hinf_lmi: 1.0527817466239717
    hinf_rel_diff: 4.723990185527086e-10
    hinf_peak_frequency_rad_s: 0.38980812908911633
    h2: 0.826669100565428
    energy_to_peak: 0.826669100565428
  w_yaw->psi:
    input: w_yaw
    output: psi
    hinf: 0.5708469994094011
    hinf_lmi: 0.570846998909354
    hinf_rel_diff: 8.75973974364022e-10
    hinf_peak_frequency_rad_s: 0.07983800020443829
    h2: 0.25407858128857685
    energy_to_peak: 0.25407858128857685
  w_yaw->tau_yaw:
    input: w_yaw
    output: tau_yaw
    hinf: 1.0776157473790684
    hinf_lmi: 1.0776157465462362
    hinf_rel_diff: 7.728471392849503e-10
    hinf_peak_frequency_rad_s: 0.47628979353381884
    h2: 0.9113698056330662
    energy_to_peak: 0.9113698056330662
provenance:
  spec: specs/controllers/cs2-backstepping.yaml
  spec_sha256: e3ad43362004373e84231f573a3ce7ef78ae413783b4f3d559edbf81b6b9e8a8
  vessel_spec: specs/vessels/cybership2.yaml
  vessel_sha256: b537dff0486ee0cfe32483a4a87a1de9d1d326bbd4fe8b46e85ec72e44ab826f
  dpdesign_version: 0.1.0
  solver: CLARABEL
  solver_version: 0.11.1
  python: 3.11.7
  numpy: 2.4.6
  scipy: 1.17.1
  cvxpy: 1.9.3
  clarabel: 0.11.1
backstepping:
  control_law: tau = -Ki(r) R^T(psi) xi - Kp(r) R^T(psi) eta_e - Kd nu_e + tau_rff, xi' = -Lambda xi + eta_e, nu_e = nu -
    R^T(psi_e) nu_d (5.76)-(5.78)
  gain_law: Ki(r) = (D_L + C2) Delta2^-1 Delta1 - M Delta2^-1 Delta1 Lambda + r M Delta2^-1 Delta1 S^T (5.89); Kp(r) = Delta2
    + (D_L + C2) C12 + M Delta2^-1 Delta1 + r M C12 S^T (5.90); Kd = C2 + M C12 (5.91)
  certification: r_max certified for the r = 0 linearisation (commutating law (5.17) with the gains Ki(0), Kp(0), Kd frozen,
    Corollary 5.1); the backstepping law is UGES for any yaw rate by Theorem 5.5 (state feedback)
  units:
    Delta1: N/(m s^2), N/(m s^2), N m/(rad s^2)
    Delta2: N/m, N/m, N m/rad
    C12: 1/s
    C2: N s/m, N s/m, N m s/rad
    Lambda: 1/s
    D_L: kg/s, kg m/s, kg m^2/s
    dKi_dr: N/(m s) per rad/s
    dKp_dr: N/m per rad/s
  Delta1:
  - [0.00032042979582245774, 0.0, 0.0]
  - [0.0, 0.00032042979582245774, 0.0]
  - [0.0, 0.0, 0.000791350470876249]
  Delta2:
  - [0.4369463482418775, 0.0, 0.0]
  - [0.0, 0.4369463482418775, 0.0]
  - [0.0, 0.0, 0.10995761663836001]
  C12:
  - [1.3329257084444686, 0.0, 0.0]
  - [0.0, 0.5831208070374935, 0.0]
  - [0.0, 0.0, 0.5831208070374935]
  C2:
  - [25.53051672213271, 0.0, 0.0]
  - [0.0, 20.610516722132715, -0.1]
  - [0.0, -0.1, 2.3065865725765176]
  Lambda:
  - [0.01, 0.0, 0.0]
  - [0.0, 0.01, 0.0]
  - [0.0, 0.0, 0.01]
  D_L:
  - [2.0, 0.0, 0.0]
  - [0.0, 7.0, 0.1]
  - [0.0, 0.1, 0.5]
  dKi_dr:
  - [0.0, 0.018920146067093465, 0.0]
  - [-0.02478685802588213, 0.0, 0.0]
  - [0.0, 0.0, 0.0]
  dKp_dr:
  - [0.0, 34.38948327786729, 0.0]
  - [-19.709483277867278, 0.0, 0.0]
  - [0.0, 0.0, 0.0]
  conditions:
    lambda_min_5_83: 6.408595916449155e-06
    lambda_min_5_84: 0.12823714830815963
    lambda_min_5_85: 5.613173145153035
    lyapunov_rate_1_s: 0.02
  poles_r0_with_leak:
  - [-1.225256384994156, 0.0]
  - [-1.1741956959702555, 0.0]
  - [-0.8907077804604092, 0.0]
  - [-0.728693581809798, 0.0]
  - [-0.6973212504614039, 0.0]
  - [-0.6700590728070468, 0.0]
  - [-0.02197096907818663, 0.0]
  - [-0.011247345383155305, 0.0]
  - [-0.010547919035589048, 0.0]
  match:
    pid_spec: cs2-pid.yaml
    pid_name: cs2-pid
    rel_mismatch:
      Ki: 3.469446951953614e-16
      Kp: 9.56264448428214e-17
      Kd: 0.0
