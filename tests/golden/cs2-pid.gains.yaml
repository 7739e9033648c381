# dpdesign gain file (dpdesign.gains/1); format: docs/gain-file-format.md
# tau = -Ki R^T(psi) xi - Kp R^T(psi) eta_e - Kd nu_e - Ka a_f
schema: dpdesign.gains/1
name: cs2-pid
method: pole-placement
description: Commutating PID, Omega = diag(1.2, 0.7, 0.8), Lambda = I, Ki = 0.02 I (6.1)-(6.3).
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
  spec_sha256: 5568ad24b748d844b1ee3c55078ff6f848688b2047fc4cc0f0117a9baeaf0a0e
gains:
  Ki:
  - [0.02, 0.0, 0.0]
  - [0.0, 0.02, 0.0]
  - [0.0, 0.0, 0.02]
  Kp:
  - [37.152, 0.0, 0.0]
  - [0.0, 16.561999999999998, 0.0]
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
tuning:
  Omega_rad_s: [1.2, 0.7, 0.8]
  Lambda: [1.0, 1.0, 1.0]
  Ki:
  - [0.02, 0.0, 0.0]
  - [0.0, 0.02, 0.0]
  - [0.0, 0.0, 0.02]
  Ki_bar: null
  gain_fraction: null
  M_a:
  - [25.8, 0.0, 0.0]
  - [0.0, 33.8, 0.0]
  - [0.0, 0.0, 2.76]
closed_loop:
  n_states: 9
  states: [xi_x, xi_y, xi_psi, x, y, psi, u, v, r]
  poles:
  - [-1.2251541574950677, 0.0]
  - [-1.1743070297215015, 0.0]
  - [-0.8902217716887522, 0.0]
  - [-0.7284998075266159, 0.0]
  - [-0.698118360082462, 0.0]
  - [-0.6702884170519534, 0.0]
  - [-0.01165986822878573, 0.0]
  - [-0.0012117754214315403, 0.0]
  - [-0.0005388127834300427, 0.0]
rmax:
  rad_s: 15.871106069437282
  deg_s: 909.3473939832211
  bracket_rad_s: [15.871106069437282, 15.885390064899774]
  bracket_deg_s: [909.3473939832211, 910.1658066378059]
  bracket_rel_width: 0.0008999999999998906
  rtol: 0.001
  upper_reason: not certifiable (solver optimal, margin <= 0)
  upper_end: not-certifiable
  frozen_rate_upper_bound_rad_s: 54.04646845595124
  solver: CLARABEL
  solver_version: 0.11.1
  solves: 7
  certificate:
    P:
    - [3.5360094482762103e-06, 0.0, 0.0, 0.0001641828711140177, 0.0, 0.0, 1.91956365372169e-06, 0.0, 0.0]
    - [0.0, 3.5361612617591907e-06, -2.728197926258658e-23, 0.0, 0.00016419689425062917, 5.582999756406378e-23, 0.0, 2.4165754931710755e-06,
      9.087255007074983e-24]
    - [0.0, -2.728197926258658e-23, 0.029035406309542624, 0.0, 9.64370080107608e-21, 0.07055346117325298, 0.0, -6.086134434644995e-19,
      0.04320666788356423]
    - [0.0001641828711140177, 0.0, 0.0, 0.2021609406212154, 0.0, 0.0, 0.002342966798313647, 0.0, 0.0]
    - [0.0, 0.00016419689425062917, 9.64370080107608e-21, 0.0, 0.20191758827624937, -3.5087382278277524e-20, 0.0, 0.003677321038337799,
      -2.538885532126063e-22]
    - [0.0, 5.582999756406378e-23, 0.07055346117325298, 0.0, -3.5087382278277524e-20, 0.45547695487783363, 0.0, 1.3015389301540846e-18,
      0.2346166096428981]
    - [1.91956365372169e-06, 0.0, 0.0, 0.002342966798313647, 0.0, 0.0, 0.16615424988820165, 0.0, 0.0]
    - [0.0, 2.4165754931710755e-06, -6.086134434644995e-19, 0.0, 0.003677321038337799, 1.3015389301540846e-18, 0.0, 0.3314194173255615,
      2.142777444181015e-19]
    - [0.0, 9.087255007074983e-24, 0.04320666788356423, 0.0, -2.538885532126063e-22, 0.2346166096428981, 0.0, 2.142777444181015e-19,
      0.20256493096100045]
    check:
      r_rad_s: 15.871106069437282
      lambda_min_P: 0.24969764559168448
      lambda_max_plus: -5.032602040395349e-06
      lambda_max_minus: -5.032602040395349e-06
      tol_P: 2.7734281527700435e-14
      tol_L: 2.414039034264776e-10
      ok: true
norms:
  w_surge->x:
    input: w_surge
    output: x
    hinf: 0.026923526094821685
    hinf_lmi: 0.026923525912056257
    hinf_rel_diff: 6.788316922094918e-09
    hinf_peak_frequency_rad_s: 0.021373250437496546
    h2: 0.014744401269268593
    energy_to_peak: 0.014744401269268593
  w_surge->tau_surge:
    input: w_surge
    output: tau_surge
    hinf: 1.1303767557303568
    hinf_lmi: 1.130376755960376
    hinf_rel_diff: 2.0348889315022175e-10
    hinf_peak_frequency_rad_s: 0.8189666811963539
    h2: 1.1932309647443122
    energy_to_peak: 1.1932309647443122
  w_sway->y:
    input: w_sway
    output: y
    hinf: 0.06044024507999284
    hinf_lmi: 0.06044024502108517
    hinf_rel_diff: 9.746431426662302e-10
    hinf_peak_frequency_rad_s: 0.024452841188981368
    h2: 0.025269324198686625
    energy_to_peak: 0.025269324198686625
  w_sway->tau_sway:
    input: w_sway
    output: tau_sway
    hinf: 1.0527817461266384
    hinf_lmi: 1.052781746622896
    hinf_rel_diff: 4.713773594384487e-10
    hinf_peak_frequency_rad_s: 0.38980812908911633
    h2: 0.8266691005654278
    energy_to_peak: 0.8266691005654278
  w_yaw->psi:
    input: w_yaw
    output: psi
    hinf: 0.5708469994094011
    hinf_lmi: 0.5708469988988136
    hinf_rel_diff: 8.944383726780954e-10
    hinf_peak_frequency_rad_s: 0.07983800020443843
    h2: 0.254078581288577
    energy_to_peak: 0.254078581288577
  w_yaw->tau_yaw:
    input: w_yaw
    output: tau_yaw
    hinf: 1.0776157473790684
    hinf_lmi: 1.0776157465474367
    hinf_rel_diff: 7.717330175010494e-10
    hinf_peak_frequency_rad_s: 0.47628979353381884
    h2: 0.9113698056330664
    energy_to_peak: 0.9113698056330664
provenance:
  spec: specs/controllers/cs2-pid.yaml
  spec_sha256: e9346d1ab4dff97f282362bf43276a2cf85cb9f89e1d4dee0ce9be34471d0ca9
  vessel_spec: specs/vessels/cybership2.yaml
  vessel_sha256: 5568ad24b748d844b1ee3c55078ff6f848688b2047fc4cc0f0117a9baeaf0a0e
  dpdesign_version: 0.1.0
  solver: CLARABEL
  solver_version: 0.11.1
  python: 3.11.7
  numpy: 2.4.6
  scipy: 1.17.1
  cvxpy: 1.9.3
  clarabel: 0.11.1
robust:
  loading:
    kind: ranges
    ranges:
      mass: 0.25
      yaw_inertia: 0.25
      damping: 0.5
  vertices:
  - name: mass-25% yaw_inertia-25% damping-50%
    M:
    - [19.35, 0.0, 0.0]
    - [0.0, 25.349999999999998, 0.0]
    - [0.0, 0.0, 2.07]
    D:
    - [1.0, 0.0, 0.0]
    - [0.0, 3.5, 0.05]
    - [0.0, 0.05, 0.25]
  - name: mass-25% yaw_inertia-25% damping+50%
    M:
    - [19.35, 0.0, 0.0]
    - [0.0, 25.349999999999998, 0.0]
    - [0.0, 0.0, 2.07]
    D:
    - [3.0, 0.0, 0.0]
    - [0.0, 10.5, 0.15000000000000002]
    - [0.0, 0.15000000000000002, 0.75]
  - name: mass-25% yaw_inertia+25% damping-50%
    M:
    - [19.35, 0.0, 0.0]
    - [0.0, 25.349999999999998, 0.0]
    - [0.0, 0.0, 3.4499999999999997]
    D:
    - [1.0, 0.0, 0.0]
    - [0.0, 3.5, 0.05]
    - [0.0, 0.05, 0.25]
  - name: mass-25% yaw_inertia+25% damping+50%
    M:
    - [19.35, 0.0, 0.0]
    - [0.0, 25.349999999999998, 0.0]
    - [0.0, 0.0, 3.4499999999999997]
    D:
    - [3.0, 0.0, 0.0]
    - [0.0, 10.5, 0.15000000000000002]
    - [0.0, 0.15000000000000002, 0.75]
  - name: mass+25% yaw_inertia-25% damping-50%
    M:
    - [32.25, 0.0, 0.0]
    - [0.0, 42.25, 0.0]
    - [0.0, 0.0, 2.07]
    D:
    - [1.0, 0.0, 0.0]
    - [0.0, 3.5, 0.05]
    - [0.0, 0.05, 0.25]
  - name: mass+25% yaw_inertia-25% damping+50%
    M:
    - [32.25, 0.0, 0.0]
    - [0.0, 42.25, 0.0]
    - [0.0, 0.0, 2.07]
    D:
    - [3.0, 0.0, 0.0]
    - [0.0, 10.5, 0.15000000000000002]
    - [0.0, 0.15000000000000002, 0.75]
  - name: mass+25% yaw_inertia+25% damping-50%
    M:
    - [32.25, 0.0, 0.0]
    - [0.0, 42.25, 0.0]
    - [0.0, 0.0, 3.4499999999999997]
    D:
    - [1.0, 0.0, 0.0]
    - [0.0, 3.5, 0.05]
    - [0.0, 0.05, 0.25]
  - name: mass+25% yaw_inertia+25% damping+50%
    M:
    - [32.25, 0.0, 0.0]
    - [0.0, 42.25, 0.0]
    - [0.0, 0.0, 3.4499999999999997]
    D:
    - [3.0, 0.0, 0.0]
    - [0.0, 10.5, 0.15000000000000002]
    - [0.0, 0.15000000000000002, 0.75]
  rmax:
    rad_s: 6.67476749795033
    deg_s: 382.4360068636503
    bracket_deg_s: [382.4360068636503, 382.79754015743345]
    upper_end: not-certifiable
    rtol: 0.001
    limiting_vertex: mass+25% yaw_inertia+25% damping-50%
    solver: CLARABEL
    solves: 13
    certificate:
      P:
      - [4.599195498053053e-05, 0.0, 0.0, 0.0009843176478148748, 0.0, 0.0, 5.29021043024719e-05, 0.0, 0.0]
      - [0.0, 4.599578460813359e-05, -6.700546345293139e-09, 0.0, 0.0009846769143737732, -3.503717514042812e-07, 0.0, 6.643666808423892e-05,
        -4.972605934219928e-07]
      - [0.0, -6.700546345293139e-09, 0.007891107758936571, 0.0, -7.897664713707677e-06, 0.031058912347427407, 0.0, -9.453911831070042e-06,
        0.017161795087522993]
      - [0.0009843176478148748, 0.0, 0.0, 1.1646063527530879, 0.0, 0.0, 0.061847270401554175, 0.0, 0.0]
      - [0.0, 0.0009846769143737732, -7.897664713707677e-06, 0.0, 1.1572120594316877, -0.0004161827827382671, 0.0, 0.08881289715887346,
        -0.0005935685107677398]
      - [0.0, -3.503717514042812e-07, 0.031058912347427407, 0.0, -0.0004161827827382671, 1.7509745287300083, 0.0, -0.0005487600643911707,
        0.8670150097487798]
      - [5.29021043024719e-05, 0.0, 0.0, 0.061847270401554175, 0.0, 0.0, 1.0218905210305753, 0.0, 0.0]
      - [0.0, 6.643666808423892e-05, -9.453911831070042e-06, 0.0, 0.08881289715887346, -0.0005487600643911707, 0.0, 2.067723644848466,
        -0.0011085996566555715]
      - [0.0, -4.972605934219928e-07, 0.017161795087522993, 0.0, -0.0005935685107677398, 0.8670150097487798, 0.0, -0.0011085996566555715,
        1.2383665512954416]
      checks:
      - vertex: mass-25% yaw_inertia-25% damping-50%
        r_rad_s: 6.67476749795033
        lambda_min_P: 0.4534342281515134
        lambda_max_plus: -0.00012655387350931597
        lambda_max_minus: -0.00012655387350931597
        tol_P: 1.9501786439179262e-14
        tol_L: 8.241703136648194e-11
        ok: true
      - vertex: mass-25% yaw_inertia-25% damping+50%
        r_rad_s: 6.67476749795033
        lambda_min_P: 0.4534342281515134
        lambda_max_plus: -0.009606619666435192
        lambda_max_minus: -0.009606619666435192
        tol_P: 1.9501786439179262e-14
        tol_L: 8.241189589960907e-11
        ok: true
      - vertex: mass-25% yaw_inertia+25% damping-50%
        r_rad_s: 6.67476749795033
        lambda_min_P: 0.4534342281515134
        lambda_max_plus: -0.0001231660606028968
        lambda_max_minus: -0.0001231660606028968
        tol_P: 1.9501786439179262e-14
        tol_L: 8.241703023162523e-11
        ok: true
      - vertex: mass-25% yaw_inertia+25% damping+50%
        r_rad_s: 6.67476749795033
        lambda_min_P: 0.4534342281515134
        lambda_max_plus: -0.009598828827501852
        lambda_max_minus: -0.009598828827501852
        tol_P: 1.9501786439179262e-14
        tol_L: 8.24118959125855e-11
        ok: true
      - vertex: mass+25% yaw_inertia-25% damping-50%
        r_rad_s: 6.67476749795033
        lambda_min_P: 0.4534342281515134
        lambda_max_plus: -2.1065899894794938e-05
        lambda_max_minus: -2.1065899894794938e-05
        tol_P: 1.9501786439179262e-14
        tol_L: 8.239629191540141e-11
        ok: true
      - vertex: mass+25% yaw_inertia-25% damping+50%
        r_rad_s: 6.67476749795033
        lambda_min_P: 0.4534342281515134
        lambda_max_plus: -0.02087568566791673
        lambda_max_minus: -0.02087568566791673
        tol_P: 1.9501786439179262e-14
        tol_L: 8.239740047309063e-11
        ok: true
      - vertex: mass+25% yaw_inertia+25% damping-50%
        r_rad_s: 6.67476749795033
        lambda_min_P: 0.4534342281515134
        lambda_max_plus: -9.39673149672393e-07
        lambda_max_minus: -9.39673149672393e-07
        tol_P: 1.9501786439179262e-14
        tol_L: 8.239587390927454e-11
        ok: true
      - vertex: mass+25% yaw_inertia+25% damping+50%
        r_rad_s: 6.67476749795033
        lambda_min_P: 0.4534342281515134
        lambda_max_plus: -0.020828232009054027
        lambda_max_minus: -0.020828232009054027
        tol_P: 1.9501786439179262e-14
        tol_L: 8.239621651596144e-11
        ok: true
  worst_case_norms:
    w_surge->x:
      hinf: 0.026926070386012402
      hinf_at: mass+25% yaw_inertia-25% damping-50%
      h2: 0.014865374258607442
      h2_at: mass+25% yaw_inertia-25% damping-50%
      nominal_hinf: 0.026923526094821685
      nominal_h2: 0.014744401269268593
    w_surge->tau_surge:
      hinf: 1.178974800051723
      hinf_at: mass+25% yaw_inertia+25% damping-50%
      h2: 1.3519916756429553
      h2_at: mass-25% yaw_inertia-25% damping-50%
      nominal_hinf: 1.1303767557303568
      nominal_h2: 1.1932309647443122
    w_sway->y:
      hinf: 0.060471694413405865
      hinf_at: mass+25% yaw_inertia-25% damping-50%
      h2: 0.026263147760709413
      h2_at: mass+25% yaw_inertia+25% damping-50%
      nominal_hinf: 0.06044024507999284
      nominal_h2: 0.025269324198686625
    w_sway->tau_sway:
      hinf: 1.1551115221341184
      hinf_at: mass+25% yaw_inertia-25% damping-50%
      h2: 0.9596077670213051
      h2_at: mass-25% yaw_inertia+25% damping-50%
      nominal_hinf: 1.0527817461266384
      nominal_h2: 0.8266691005654278
    w_yaw->psi:
      hinf: 0.573033984089909
      hinf_at: mass-25% yaw_inertia+25% damping-50%
      h2: 0.26189553954566747
      h2_at: mass x1, yaw_inertia x1.25, damping x0.5
      nominal_hinf: 0.5708469994094011
      nominal_h2: 0.254078581288577
    w_yaw->tau_yaw:
      hinf: 1.167207429947661
      hinf_at: mass-25% yaw_inertia+25% damping-50%
      h2: 1.0499234856113997
      h2_at: mass+25% yaw_inertia-25% damping-50%
      nominal_hinf: 1.0776157473790684
      nominal_h2: 0.9113698056330664
  grid_check:
    points: 27
    unstable: []
    not_proved: []
    max_real_part_at_rmax: -0.0007113478483096181
    ok: true
