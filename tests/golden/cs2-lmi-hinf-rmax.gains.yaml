# dpdesign gain file (dpdesign.gains/1); format: docs/gain-file-format.md
# tau = -Ki R^T(psi) xi - Kp R^T(psi) eta_e - Kd nu_e - Ka a_f
schema: dpdesign.gains/1
name: cs2-lmi-hinf-rmax
method: lmi
description: H-inf (w -> position, integral and thrust) with decay rate, damping and bandwidth constraints and a prescribed
  r_max of 600 deg/s, surge and sway acceleration feedback.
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
  - [4.478271484375, 0.0, 0.0]
  - [0.0, 3.064208984375, 0.0186767578125]
  - [0.0, -0.093017578125, 1.5455322265625]
  Kp:
  - [168.353515625, 0.0, 0.0]
  - [0.0, 122.603515625, 0.37109375]
  - [0.0, -2.166015625, 43.5078125]
  Kd:
  - [266.435546875, 0.0, 0.0]
  - [0.0, 338.703125, -0.06494140625]
  - [0.0, -0.83984375, 29.36279296875]
  Ka:
  - [-17.5625, 0.0]
  - [0.0, -33.1640625]
  - [0.0, -0.279296875]
acceleration_filter:
  type: lowpass
  T_f_s: 0.5
  n_a: 2
  A_f:
  - [-2.0, -0.0]
  - [-0.0, -2.0]
  B_f:
  - [2.0, 0.0]
  - [0.0, 2.0]
  Pi:
  - [1.0, 0.0, 0.0]
  - [0.0, 1.0, 0.0]
tuning: null
closed_loop:
  n_states: 11
  states: [xi_x, xi_y, xi_psi, x, y, psi, u, v, r, a_f1, a_f2]
  poles:
  - [-9.093070809783988, 0.0]
  - [-7.725791768031277, 0.0]
  - [-6.9532278361252695, 0.0]
  - [-2.959583658461089, 0.0]
  - [-2.6890958697005427, 0.0]
  - [-1.6903083427267458, 0.0]
  - [-0.600322078731593, 0.0]
  - [-0.3257009176071657, 0.0]
  - [-0.03642898966991508, 0.0]
  - [-0.027834736055990218, 0.0]
  - [-0.027064514913962633, 0.0]
rmax:
  rad_s: 40.15949858209593
  deg_s: 2300.9697761157104
  bracket_rad_s: [40.15949858209593, 40.17684900588852]
  bracket_deg_s: [2300.9697761157104, 2301.9638821717895]
  bracket_rel_width: 0.00043203785916609496
  rtol: 0.001
  upper_reason: not certifiable (solver optimal, margin <= 0)
  upper_end: not-certifiable
  frozen_rate_upper_bound_rad_s: 41.31304819050442
  solver: CLARABEL
  solver_version: 0.11.1
  solves: 37
  certificate:
    P:
    - [0.0132269390202934, 0.0, 0.0, 0.2565871439825948, 0.0, 0.0, 0.0013440460986096359, 0.0, 0.0, -4.7809933012522747e-05,
      0.0]
    - [0.0, 0.01322589618276882, -8.199499841293519e-07, 0.0, 0.25656750582174415, -2.194197258048437e-05, 0.0, 0.002295609330930278,
      -4.65735966729686e-06, 0.0, -0.00011201397258988822]
    - [0.0, -8.199499841293519e-07, 0.006342658219203375, 0.0, 9.01486014917792e-06, 0.008813253065058459, 0.0, 0.00039019540362933517,
      0.0013950988262142546, 0.0, -8.705546556709555e-05]
    - [0.2565871439825948, 0.0, 0.0, 10.81826506755474, 0.0, 0.0, 0.09207205387068937, 0.0, 0.0, -0.003083323568671538, 0.0]
    - [0.0, 0.25656750582174415, 9.01486014917792e-06, 0.0, 10.819127104402387, 0.00010949557746896405, 0.0, 0.14447712770864293,
      2.39248487325477e-05, 0.0, -0.0067739283734445715]
    - [0.0, -2.194197258048437e-05, 0.008813253065058459, 0.0, 0.00010949557746896405, 0.1015840159447058, 0.0, 0.00968512427980451,
      0.0225177585690038, 0.0, -0.0035052054805643916]
    - [0.0013440460986096359, 0.0, 0.0, 0.09207205387068937, 0.0, 0.0, 1.6219407812955493, 0.0, 0.0, -0.01972308549605227,
      0.0]
    - [0.0, 0.002295609330930278, 0.00039019540362933517, 0.0, 0.14447712770864293, 0.00968512427980451, 0.0, 2.9560761416394303,
      0.003535770612887693, 0.0, -0.063516842930478]
    - [0.0, -4.65735966729686e-06, 0.0013950988262142546, 0.0, 2.39248487325477e-05, 0.0225177585690038, 0.0, 0.003535770612887693,
      0.016105136915500168, 0.0, -0.00022047777917962413]
    - [-4.7809933012522747e-05, 0.0, 0.0, -0.003083323568671538, 0.0, 0.0, -0.01972308549605227, 0.0, 0.0, 0.013694074707730885,
      0.0]
    - [0.0, -0.00011201397258988822, -8.705546556709555e-05, 0.0, -0.0067739283734445715, -0.0035052054805643916, 0.0, -0.063516842930478,
      -0.00022047777917962413, 0.0, 0.046142512963605165]
    check:
      r_rad_s: 40.15949858209593
      lambda_min_P: 0.2410501675116228
      lambda_max_plus: -6.9630002739076844e-06
      lambda_max_minus: -6.9630002739076844e-06
      tol_P: 2.431714176034761e-14
      tol_L: 5.368973634748207e-11
      ok: true
norms:
  w_surge->x:
    input: w_surge
    output: x
    hinf: 0.005944829699012471
    hinf_lmi: 0.005944829649381265
    hinf_rel_diff: 8.34863367132575e-09
    hinf_peak_frequency_rad_s: 0.13049703531371543
    h2: 0.003379667162875569
    energy_to_peak: 0.003379667162875569
  w_surge->tau_surge:
    input: w_surge
    output: tau_surge
    hinf: 1.0517739837212223
    hinf_lmi: 1.0517739839993743
    hinf_rel_diff: 2.6445980811999085e-10
    hinf_peak_frequency_rad_s: 1.8310417137759727
    h2: 2.219952090302127
    energy_to_peak: 2.219952090302127
  w_sway->y:
    input: w_sway
    output: y
    hinf: 0.00815559001963932
    hinf_lmi: 0.008155589860197623
    hinf_rel_diff: 1.9549989308920403e-08
    hinf_peak_frequency_rad_s: 0.09422212415566214
    h2: 0.0034862616059260915
    energy_to_peak: 0.0034862616059260915
  w_sway->tau_sway:
    input: w_sway
    output: tau_sway
    hinf: 1.0210698772190274
    hinf_lmi: 1.021069878774217
    hinf_rel_diff: 1.5230980439311087e-09
    hinf_peak_frequency_rad_s: 1.6293183838119314
    h2: 2.082770389713562
    energy_to_peak: 2.082770389713562
  w_yaw->psi:
    input: w_yaw
    output: psi
    hinf: 0.02306395010647134
    hinf_lmi: 0.023063949856981448
    hinf_rel_diff: 1.0817309671620811e-08
    hinf_peak_frequency_rad_s: 0.24620264530591707
    h2: 0.01964902043157537
    energy_to_peak: 0.01964902043157537
  w_yaw->tau_yaw:
    input: w_yaw
    output: tau_yaw
    hinf: 1.0796284477861586
    hinf_lmi: 1.079628448921106
    hinf_rel_diff: 1.0512389439776529e-09
    hinf_peak_frequency_rad_s: 2.4044322082095393
    h2: 2.441552894741731
    energy_to_peak: 2.441552894741731
provenance:
  spec: specs/controllers/cs2-lmi-hinf-rmax.yaml
  spec_sha256: 77ea042d3e92619366e1c982e6cf5e8b82abeadbecfddf5bc13e9348f55999bc
  vessel_spec: specs/vessels/cybership2.yaml
  vessel_sha256: 5568ad24b748d844b1ee3c55078ff6f848688b2047fc4cc0f0117a9baeaf0a0e
  dpdesign_version: 0.1.0
  solver: CLARABEL
  solver_version: 0.11.1
  python: 3.11.7
  numpy: 2.4.6
  scipy: 1.17.1
  cvxpy: 1.9.4
  clarabel: 0.11.1
lmi:
  objective: hinf
  objective_value: 0.05599
  status: certified
  requested:
    hinf_bound: null
    h2_bound: null
    rmax_rad_s: 10.471975511965978
    rmax_deg_s: 600.0
    region:
    - type: half-plane
      label: Re(s) < -0.02
      alpha:
      - [0.04]
      beta:
      - [1.0]
    - type: sector
      label: damping >= 0.5
      alpha:
      - [0.0, 0.0]
      - [0.0, 0.0]
      beta:
      - [0.8660254037844387, 0.4999999999999999]
      - [-0.4999999999999999, 0.8660254037844387]
    - type: disk
      label: '|s + 0| < 10'
      alpha:
      - [-10.0, 0.0]
      - [0.0, -10.0]
      beta:
      - [0.0, 1.0]
      - [0.0, 0.0]
  bounds:
    hinf: 0.05599
    h2: null
  gain_norm: 361.749888495015
  gain_bound: null
  single_objective_optimum: 0.049999999813735485
  second_stage:
    uniqueness: unique
    level_cap: 0.05599
    status: optimal
    reason: ''
    level_rtol: 0.001
    margin: 0.0001
    gain_bits: 18
  rmax_design_rad_s: 10.498155450745893
  certificate:
    lmi_float64_checks:
      X_positive:
        lambda_max: -0.07059805276287721
        tol: 7.527681564714463e-13
        ok: true
      hinf_brl:
        lambda_max: -9.944138379819678e-05
        tol: 8.900212415574201e-12
        ok: true
      'region: Re(s) < -0.02':
        lambda_max: -0.00010031979673062944
        tol: 4.019303739647192e-12
        ok: true
      'region: damping >= 0.5':
        lambda_max: -0.002287658398436824
        tol: 7.330057306491456e-12
        ok: true
      'region: |s + 0| < 10':
        lambda_max: -4.863579222302195e-05
        tol: 1.803104147246797e-11
        ok: true
      rmax_plus:
        lambda_max: -9.773631160926324e-05
        tol: 4.037977131028442e-12
        ok: true
      rmax_minus:
        lambda_max: -9.773631160926324e-05
        tol: 4.037977131028442e-12
        ok: true
    lmi_check_coordinates: scaled (exact power-of-two congruence of the original LMIs)
    independent:
      poles:
      - [-9.093070809783988, 0.0]
      - [-7.725791768031277, 0.0]
      - [-6.9532278361252695, 0.0]
      - [-2.959583658461089, 0.0]
      - [-2.6890958697005427, 0.0]
      - [-1.6903083427267458, 0.0]
      - [-0.600322078731593, 0.0]
      - [-0.3257009176071657, 0.0]
      - [-0.03642898966991508, 0.0]
      - [-0.027834736055990218, 0.0]
      - [-0.027064514913962633, 0.0]
      region_margins:
        Re(s) < -0.02: -0.014129029827925264
        damping >= 0.5: -0.046877114913188904
        '|s + 0| < 10': -0.9069291902160108
      hinf_achieved: 0.05597195553010196
      h2_achieved: null
      failures: []
      ok: true
      rmax_certified_rad_s: 40.15949858209593
      rmax_certified_deg_s: 2300.9697761157104
      rmax_bracket_rad_s: [40.15949858209593, 40.17684900588852]
  solver:
    name: CLARABEL
    status: optimal
    version: 0.11.1
    attempts:
    - groups: [region, rmax]
      solver: CLARABEL
      interface: direct
      scaling: balanced initial LQR closed loop + Gramian (3 passes)
      status: optimal
      error: null
      note: ''
    - groups: [region, rmax]
      solver: CLARABEL
      interface: cvxpy
      scaling: balanced initial LQR closed loop + Gramian (3 passes)
      status: optimal
      error: null
      note: second stage (unique gain)
  scaling:
    method: balanced initial LQR closed loop + Gramian (3 passes)
    state_T_log2: [2, 2, 1, 5, 5, 4, 5, 6, 3, 5, 5]
    input_S_u_log2: [1, 1, 1]
    g_inf: 0.0625
    g_2: 0.125
  note: 'objectives combined over one common Lyapunov matrix X (5.31), (5.33), (5.37), (5.41): conservative (each bound could
    be lower with its own Lyapunov matrix) but certified'
  performance:
    disturbances:
      w_surge: 1.0
      w_sway: 1.0
      w_yaw: 1.0
    hinf_outputs:
      xi_x: 0.01
      xi_y: 0.01
      xi_psi: 0.01
      x: 1.0
      y: 1.0
      psi: 1.0
      tau_surge: 0.05
      tau_sway: 0.05
      tau_yaw: 0.05
    h2_outputs: {}
  norm_table_notes: []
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
    rad_s: 30.99289770474313
    deg_s: 1775.7622333624774
    bracket_deg_s: [1775.7622333624774, 1777.5196728603962]
    upper_end: not-certifiable
    rtol: 0.001
    limiting_vertex: mass+25% yaw_inertia-25% damping-50%
    solver: CLARABEL
    solves: 12
    certificate:
      P:
      - [0.005679073075639469, 0.0, 0.0, 0.1098754450555872, 0.0, 0.0, 0.0017676802087626732, 0.0, 0.0, -0.00019074971012216966,
        0.0]
      - [0.0, 0.005679479523050272, 3.9303681930800735e-09, 0.0, 0.10989330527280364, 7.546561790692009e-08, 0.0, 0.0019521620900911495,
        3.0338543547965954e-07, 0.0, 0.00012802627879344511]
      - [0.0, 3.9303681930800735e-09, 0.002209841017403297, 0.0, 2.340885528773414e-06, 0.0015081519523008067, 0.0, 0.0001688696527780805,
        0.0001402642048811733, 0.0, -7.23698587153424e-05]
      - [0.1098754450555872, 0.0, 0.0, 4.470352428717449, 0.0, 0.0, 0.050470100890682164, 0.0, 0.0, 0.0003542830475406503,
        0.0]
      - [0.0, 0.10989330527280364, 2.340885528773414e-06, 0.0, 4.471505376467414, 3.548150761412953e-05, 0.0, 0.07883237704402202,
        2.157470481549695e-06, 0.0, -0.00029110945772898054]
      - [0.0, 7.546561790692009e-08, 0.0015081519523008067, 0.0, 3.548150761412953e-05, 0.025280512091798574, 0.0, 0.0040788749570065,
        0.002211755399025098, 0.0, -0.00188309456988965]
      - [0.0017676802087626732, 0.0, 0.0, 0.050470100890682164, 0.0, 0.0, 1.2870258615881212, 0.0, 0.0, -0.25237667314051526,
        0.0]
      - [0.0, 0.0019521620900911495, 0.0001688696527780805, 0.0, 0.07883237704402202, 0.0040788749570065, 0.0, 2.145268276615403,
        3.6243490099370225e-05, 0.0, -0.38126407567433024]
      - [0.0, 3.0338543547965954e-07, 0.0001402642048811733, 0.0, 2.157470481549695e-06, 0.002211755399025098, 0.0, 3.6243490099370225e-05,
        0.0005834183350553495, 0.0, 6.064311032450786e-05]
      - [-0.00019074971012216966, 0.0, 0.0, 0.0003542830475406503, 0.0, 0.0, -0.25237667314051526, 0.0, 0.0, 0.12511829260070992,
        0.0]
      - [0.0, 0.00012802627879344511, -7.23698587153424e-05, 0.0, -0.00029110945772898054, -0.00188309456988965, 0.0, -0.38126407567433024,
        6.064311032450786e-05, 0.0, 0.207267141623571]
      checks:
      - vertex: mass-25% yaw_inertia-25% damping-50%
        r_rad_s: 30.99289770474313
        lambda_min_P: 0.2536513289902511
        lambda_max_plus: -0.00013686136812691857
        lambda_max_minus: -0.00013686136812691857
        tol_P: 2.1325212301971414e-14
        tol_L: 5.326783579441419e-12
        ok: true
      - vertex: mass-25% yaw_inertia-25% damping+50%
        r_rad_s: 30.99289770474313
        lambda_min_P: 0.2536513289902511
        lambda_max_plus: -0.0018046576154200802
        lambda_max_minus: -0.0018046576154200802
        tol_P: 2.1325212301971414e-14
        tol_L: 5.326850735001531e-12
        ok: true
      - vertex: mass-25% yaw_inertia+25% damping-50%
        r_rad_s: 30.99289770474313
        lambda_min_P: 0.2536513289902511
        lambda_max_plus: -0.00013745434786653456
        lambda_max_minus: -0.00013745434786653456
        tol_P: 2.1325212301971414e-14
        tol_L: 5.326782910446333e-12
        ok: true
      - vertex: mass-25% yaw_inertia+25% damping+50%
        r_rad_s: 30.99289770474313
        lambda_min_P: 0.2536513289902511
        lambda_max_plus: -0.0018048724446376536
        lambda_max_minus: -0.0018048724446376536
        tol_P: 2.1325212301971414e-14
        tol_L: 5.326850092779857e-12
        ok: true
      - vertex: mass+25% yaw_inertia-25% damping-50%
        r_rad_s: 30.99289770474313
        lambda_min_P: 0.2536513289902511
        lambda_max_plus: -6.718823891509851e-07
        lambda_max_minus: -6.718823891509851e-07
        tol_P: 2.1325212301971414e-14
        tol_L: 2.1215419438412734e-11
        ok: true
      - vertex: mass+25% yaw_inertia-25% damping+50%
        r_rad_s: 30.99289770474313
        lambda_min_P: 0.2536513289902511
        lambda_max_plus: -0.0025951413677086756
        lambda_max_minus: -0.0025951413677086756
        tol_P: 2.1325212301971414e-14
        tol_L: 2.1215524565519238e-11
        ok: true
      - vertex: mass+25% yaw_inertia+25% damping-50%
        r_rad_s: 30.99289770474313
        lambda_min_P: 0.2536513289902511
        lambda_max_plus: -2.5439651201176192e-06
        lambda_max_minus: -2.5439651201176192e-06
        tol_P: 2.1325212301971414e-14
        tol_L: 2.1215418925989776e-11
        ok: true
      - vertex: mass+25% yaw_inertia+25% damping+50%
        r_rad_s: 30.99289770474313
        lambda_min_P: 0.2536513289902511
        lambda_max_plus: -0.0025953451599263168
        lambda_max_minus: -0.0025953451599263168
        tol_P: 2.1325212301971414e-14
        tol_L: 2.1215524030646347e-11
        ok: true
  worst_case_norms:
    w_surge->x:
      hinf: 0.0059487796245007545
      hinf_at: mass x1.25, yaw_inertia x1, damping x0.5
      h2: 0.0033871549897834985
      h2_at: mass-25% yaw_inertia+25% damping-50%
      nominal_hinf: 0.005944829699012471
      nominal_h2: 0.003379667162875569
    w_surge->tau_surge:
      hinf: 1.0669563730441871
      hinf_at: mass+25% yaw_inertia+25% damping-50%
      h2: 2.5383556688924114
      h2_at: mass x0.75, yaw_inertia x1, damping x0.5
      nominal_hinf: 1.0517739837212223
      nominal_h2: 2.219952090302127
    w_sway->y:
      hinf: 0.008160662258148725
      hinf_at: mass+25% yaw_inertia-25% damping-50%
      h2: 0.0035063106435194945
      h2_at: mass-25% yaw_inertia+25% damping-50%
      nominal_hinf: 0.00815559001963932
      nominal_h2: 0.0034862616059260915
    w_sway->tau_sway:
      hinf: 1.0389260092817887
      hinf_at: mass+25% yaw_inertia-25% damping-50%
      h2: 2.393524920750921
      h2_at: mass-25% yaw_inertia+25% damping-50%
      nominal_hinf: 1.0210698772190274
      nominal_h2: 2.082770389713562
    w_yaw->psi:
      hinf: 0.023087874406893704
      hinf_at: mass-25% yaw_inertia+25% damping-50%
      h2: 0.01974036712447981
      h2_at: mass+25% yaw_inertia+25% damping-50%
      nominal_hinf: 0.02306395010647134
      nominal_h2: 0.01964902043157537
    w_yaw->tau_yaw:
      hinf: 1.1077593562365826
      hinf_at: mass+25% yaw_inertia+25% damping-50%
      h2: 2.7872987543117667
      h2_at: mass-25% yaw_inertia-25% damping-50%
      nominal_hinf: 1.0796284477861586
      nominal_h2: 2.441552894741731
  grid_check:
    points: 27
    unstable: []
    not_proved: []
    max_real_part_at_rmax: -0.0028325442902392695
    ok: true
