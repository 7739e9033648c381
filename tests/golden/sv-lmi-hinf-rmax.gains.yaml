# dpdesign gain file (dpdesign.gains/1); format: docs/gain-file-format.md
# tau = -Ki R^T(psi) xi - Kp R^T(psi) eta_e - Kd nu_e - Ka a_f
schema: dpdesign.gains/1
name: sv-lmi-hinf-rmax
method: lmi
description: 'Full-scale supply vessel: H-inf with decay rate, damping and bandwidth constraints and a prescribed r_max of
  30 deg/s (ten times the physical limit of 3 deg/s).'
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
  name: Supply vessel (full scale)
  M:
  - [6764400.0, 0.0, 0.0]
  - [0.0, 11341200.0, -34015700.0]
  - [0.0, -34015700.0, 4452380000.0]
  D:
  - [77032.0, 0.0, 0.0]
  - [0.0, 254549.0, -2033120.0]
  - [0.0, -672242.0, 384811000.0]
  G:
  - [0.0, 0.0, 0.0]
  - [0.0, 0.0, 0.0]
  - [0.0, 0.0, 0.0]
  yaw_rate_limit_deg_s: 3.0
  spec_sha256: 11ca4ce508f5f70e299cf28284cd9000dd343012374af2a00d30956aee3f2928
gains:
  Ki:
  - [11505.0, 0.0, 0.0]
  - [0.0, 7050.5, -23712.0]
  - [0.0, 63712.0, 15912960.0]
  Kp:
  - [3710240.0, 0.0, 0.0]
  - [0.0, 2023904.0, -6479872.0]
  - [0.0, 405504.0, 4366663680.0]
  Kd:
  - [6993696.0, 0.0, 0.0]
  - [0.0, 9768000.0, -31004160.0]
  - [0.0, -34381824.0, 5930811392.0]
  Ka:
  - [-2707968.0, 0.0]
  - [0.0, 1170944.0]
  - [0.0, 14106624.0]
acceleration_filter:
  type: lowpass
  T_f_s: 4.0
  n_a: 2
  A_f:
  - [-0.25, -0.0]
  - [-0.0, -0.25]
  B_f:
  - [0.25, 0.0]
  - [0.0, 0.25]
  Pi:
  - [1.0, 0.0, 0.0]
  - [0.0, 1.0, 0.0]
tuning: null
closed_loop:
  n_states: 11
  states: [xi_x, xi_y, xi_psi, x, y, psi, u, v, r, a_f1, a_f2]
  poles:
  - [-0.712062592979074, -0.6999463499497934]
  - [-0.712062592979074, 0.6999463499497934]
  - [-0.6544627883823844, 0.0]
  - [-0.47886750135362716, -0.5935816580876184]
  - [-0.47886750135362716, 0.5935816580876184]
  - [-0.25113158248787903, -0.06349918476727921]
  - [-0.25113158248787903, 0.06349918476727921]
  - [-0.23434932228633976, 0.0]
  - [-0.0036274363916899196, -4.1573781021852996e-05]
  - [-0.0036274363916899196, 4.1573781021852996e-05]
  - [-0.003119388565628665, 0.0]
rmax:
  rad_s: 8.803843935389107
  deg_s: 504.4231009896413
  bracket_rad_s: [8.803843935389107, 9.574504014720798]
  bracket_deg_s: [504.4231009896413, 548.5786709745644]
  bracket_rel_width: 0.08753677200408366
  rtol: 0.001
  upper_reason: not certifiable (solver optimal, margin <= 0)
  upper_end: not-certifiable
  frozen_rate_upper_bound_rad_s: 10.242783172880186
  solver: CLARABEL
  solver_version: 0.11.1
  solves: 80
  certificate:
    P:
    - [1.2870535005059452e-05, 0.0, 0.0, 0.0015679640837197046, 0.0, 0.0, 2.894108974055473e-05, 0.0, 0.0, -5.3349043606475695e-06,
      0.0]
    - [0.0, 1.287288360293021e-05, 2.5464779446363885e-07, 0.0, 0.0015680284528609481, 6.997291759458003e-05, 0.0, 5.5064023767353076e-05,
      4.2095496106805006e-05, 0.0, 3.372092210683958e-06]
    - [0.0, 2.5464779446363885e-07, 0.00016921477213313523, 0.0, 6.921198799332837e-05, 0.022701264744021843, 0.0, -0.001398254833527062,
      0.01837988907716631, 0.0, 0.0012646656811888528]
    - [0.0015679640837197046, 0.0, 0.0, 0.4660283909328161, 0.0, 0.0, 0.007405903683397225, 0.0, 0.0, -0.0013849493927728068,
      0.0]
    - [0.0, 0.0015680284528609481, 6.921198799332837e-05, 0.0, 0.46589232920184825, 0.019018104130870593, 0.0, 0.015194864761366314,
      0.011489841028747748, 0.0, 0.0009198272085159666]
    - [0.0, 6.997291759458003e-05, 0.022701264744021843, 0.0, 0.019018104130870593, 6.219158801789782, 0.0, -0.38529613409001146,
      5.053667421201693, 0.0, 0.3537871819387587]
    - [2.894108974055473e-05, 0.0, 0.0, 0.007405903683397225, 0.0, 0.0, 0.9038812876817264, 0.0, 0.0, -0.10998385558613098,
      0.0]
    - [0.0, 5.5064023767353076e-05, -0.001398254833527062, 0.0, 0.015194864761366314, -0.38529613409001146, 0.0, 2.41834364448803,
      -0.23695544781497338, 0.0, -0.02411748439666997]
    - [0.0, 4.2095496106805006e-05, 0.01837988907716631, 0.0, 0.011489841028747748, 5.053667421201693, 0.0, -0.23695544781497338,
      4.658238467194632, 0.0, 0.3559886126784588]
    - [-5.3349043606475695e-06, 0.0, 0.0, -0.0013849493927728068, 0.0, 0.0, -0.10998385558613098, 0.0, 0.0, 0.4577776029737182,
      0.0]
    - [0.0, 3.372092210683958e-06, 0.0012646656811888528, 0.0, 0.0009198272085159666, 0.3537871819387587, 0.0, -0.02411748439666997,
      0.3559886126784588, 0.0, 0.03785757100869308]
    check:
      r_rad_s: 8.803843935389107
      lambda_min_P: 0.04392253158670672
      lambda_max_plus: -9.889473980020278e-06
      lambda_max_minus: -9.889473980020278e-06
      tol_P: 3.335450002052437e-14
      tol_L: 4.848021249054945e-11
      ok: true
norms:
  w_surge->x:
    input: w_surge
    output: x
    hinf: 2.701383435733595e-07
    hinf_lmi: 2.7013834406455856e-07
    hinf_rel_diff: 1.8183241160675413e-09
    hinf_peak_frequency_rad_s: 0.05223751428403872
    h2: 1.4275780772334645e-07
    energy_to_peak: 1.4275780772334645e-07
  w_surge->tau_surge:
    input: w_surge
    output: tau_surge
    hinf: 1.3166273981488539
    hinf_lmi: 1.316627397392707
    hinf_rel_diff: 5.743059303767657e-10
    hinf_peak_frequency_rad_s: 0.6123899140559891
    h2: 0.8731422713702602
    energy_to_peak: 0.8731422713702602
  w_sway->y:
    input: w_sway
    output: y
    hinf: 4.963868952866254e-07
    hinf_lmi: 4.963868963204199e-07
    hinf_rel_diff: 2.08263858384826e-09
    hinf_peak_frequency_rad_s: 0.031738789817135425
    h2: 1.5672826030195082e-07
    energy_to_peak: 1.5672826030195082e-07
  w_sway->tau_sway:
    input: w_sway
    output: tau_sway
    hinf: 1.1201883756093671
    hinf_lmi: 1.1201883679615952
    hinf_rel_diff: 6.827219544305593e-09
    hinf_peak_frequency_rad_s: 0.274441552760163
    h2: 0.7269337595081006
    energy_to_peak: 0.7269337595081006
  w_yaw->psi:
    input: w_yaw
    output: psi
    hinf: 2.2999331321228307e-10
    hinf_lmi: 2.2999331346665057e-10
    hinf_rel_diff: 1.1059778029439131e-09
    hinf_peak_frequency_rad_s: 0.12971025466150296
    h2: 1.3594754294751546e-10
    energy_to_peak: 1.3594754294751546e-10
  w_yaw->tau_yaw:
    input: w_yaw
    output: tau_yaw
    hinf: 1.228180567864021
    hinf_lmi: 1.2281805680560138
    hinf_rel_diff: 1.563229960426546e-10
    hinf_peak_frequency_rad_s: 0.7611695286552012
    h2: 0.9909179387209469
    energy_to_peak: 0.9909179387209469
provenance:
  spec: specs/controllers/sv-lmi-hinf-rmax.yaml
  spec_sha256: b8017d24c1909e7028f8b7ce27908fe5826b372b39ad2e1e6c4e2f7de9ee9ba3
  vessel_spec: specs/vessels/supply-vessel.yaml
  vessel_sha256: 11ca4ce508f5f70e299cf28284cd9000dd343012374af2a00d30956aee3f2928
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
  objective_value: 0.23629
  status: certified
  requested:
    hinf_bound: null
    h2_bound: null
    rmax_rad_s: 0.5235987755982988
    rmax_deg_s: 29.999999999999996
    region:
    - type: half-plane
      label: Re(s) < -0.002
      alpha:
      - [0.004]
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
      label: '|s + 0| < 1'
      alpha:
      - [-1.0, 0.0]
      - [0.0, -1.0]
      beta:
      - [0.0, 1.0]
      - [0.0, 0.0]
  bounds:
    hinf: 0.23629
    h2: null
  gain_norm: 7365103012.452474
  gain_bound: null
  single_objective_optimum: 0.049999999813735485
  second_stage:
    uniqueness: unique
    level_cap: 0.23629
    status: optimal
    reason: ''
    level_rtol: 0.001
    margin: 0.0001
    gain_bits: 18
  rmax_design_rad_s: 0.5249077725372945
  certificate:
    lmi_float64_checks:
      X_positive:
        lambda_max: -0.06628460944377326
        tol: 2.6008772107455464e-12
        ok: true
      hinf_brl:
        lambda_max: -9.375037314969923e-05
        tol: 9.678232140070218e-12
        ok: true
      'region: Re(s) < -0.002':
        lambda_max: -9.995951983598892e-05
        tol: 3.698676547103967e-12
        ok: true
      'region: damping >= 0.5':
        lambda_max: -9.996112363634891e-05
        tol: 6.673978253018334e-12
        ok: true
      'region: |s + 0| < 1':
        lambda_max: -9.70757548578119e-05
        tol: 9.076578592464527e-12
        ok: true
      rmax_plus:
        lambda_max: -9.997099005387484e-05
        tol: 3.712895223435685e-12
        ok: true
      rmax_minus:
        lambda_max: -9.997099005387484e-05
        tol: 3.712895223435685e-12
        ok: true
    lmi_check_coordinates: scaled (exact power-of-two congruence of the original LMIs)
    independent:
      poles:
      - [-0.7120625929790737, -0.6999463499497942]
      - [-0.7120625929790737, 0.6999463499497942]
      - [-0.6544627883823854, 0.0]
      - [-0.4788675013536265, -0.5935816580876179]
      - [-0.4788675013536265, 0.5935816580876179]
      - [-0.25113158248787926, -0.06349918476727917]
      - [-0.25113158248787926, 0.06349918476727917]
      - [-0.23434932228633976, 0.0]
      - [-0.0036274363916899755, -4.1573781021869896e-05]
      - [-0.0036274363916899755, 4.1573781021869896e-05]
      - [-0.0031193885656285985, 0.0]
      region_margins:
        Re(s) < -0.002: -0.002238777131257197
        damping >= 0.5: -0.005402939484218136
        '|s + 0| < 1': -0.0015221438969607592
      hinf_achieved: 0.23582261432995513
      h2_achieved: null
      failures: []
      ok: true
      rmax_certified_rad_s: 8.803843935389107
      rmax_certified_deg_s: 504.4231009896413
      rmax_bracket_rad_s: [8.803843935389107, 9.574504014720798]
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
    state_T_log2: [0, 0, 6, 6, 6, 11, 6, 7, 10, 8, 9]
    input_S_u_log2: [18, 18, 24]
    g_inf: 0.0625
    g_2: 0.125
  note: 'objectives combined over one common Lyapunov matrix X (5.31), (5.33), (5.37), (5.41): conservative (each bound could
    be lower with its own Lyapunov matrix) but certified'
  performance:
    disturbances:
      w_surge: 100000.0
      w_sway: 100000.0
      w_yaw: 10000000.0
    hinf_outputs:
      xi_x: 0.001
      xi_y: 0.001
      xi_psi: 0.1
      x: 1.0
      y: 1.0
      psi: 100.0
      tau_surge: 5.0e-07
      tau_sway: 5.0e-07
      tau_yaw: 5.0e-09
    h2_outputs: {}
  norm_table_notes: []
robust:
  loading:
    kind: conditions
  vertices:
  - name: ballast
    M:
    - [5749740.0, 0.0, 0.0]
    - [0.0, 9640020.0, -28913300.0]
    - [0.0, -28913300.0, 3784520000.0]
    D:
    - [61625.6, 0.0, 0.0]
    - [0.0, 203639.0, -1626500.0]
    - [0.0, -537794.0, 307849000.0]
  - name: loaded
    M:
    - [7779060.0, 0.0, 0.0]
    - [0.0, 13042400.0, -39118100.0]
    - [0.0, -39118100.0, 5120240000.0]
    D:
    - [92438.4, 0.0, 0.0]
    - [0.0, 305459.0, -2439740.0]
    - [0.0, -806690.0, 461773000.0]
  rmax:
    rad_s: 6.662421204007886
    deg_s: 381.7286163281203
    bracket_deg_s: [381.7286163281203, 381.91893276778666]
    upper_end: not-certifiable
    rtol: 0.001
    limiting_vertex: loaded
    solver: CLARABEL
    solves: 14
    certificate:
      P:
      - [1.0918014747560287e-06, 0.0, 0.0, 0.00015374016146325482, 0.0, 0.0, 3.321135045484853e-06, 0.0, 0.0, 4.2102140757944074e-08,
        0.0]
      - [0.0, 1.0920903723864062e-06, 5.09902066175349e-08, 0.0, 0.0001538429152229649, 1.9598484580568713e-05, 0.0, 5.543898602872929e-06,
        7.821411136632706e-06, 0.0, 1.1043206341523273e-06]
      - [0.0, 5.09902066175349e-08, 0.011696829313706435, 0.0, 5.9146127861638675e-06, 0.0378278701545458, 0.0, 0.00011031989874891427,
        0.022466729053184132, 0.0, -0.0016712585656318882]
      - [0.00015374016146325482, 0.0, 0.0, 0.04770774914506586, 0.0, 0.0, 0.0011787349322476372, 0.0, 0.0, 7.841986584316408e-05,
        0.0]
      - [0.0, 0.0001538429152229649, 5.9146127861638675e-06, 0.0, 0.04771810612726645, 0.001800412411468231, 0.0, 0.002481649410352281,
        0.0012758968518658653, 0.0, 0.00012747704766922794]
      - [0.0, 1.9598484580568713e-05, 0.0378278701545458, 0.0, 0.001800412411468231, 10.377128133296196, 0.0, -0.18497252899577338,
        6.339428984587391, 0.0, 0.4088607838630619]
      - [3.321135045484853e-06, 0.0, 0.0, 0.0011787349322476372, 0.0, 0.0, 0.12921953020989463, 0.0, 0.0, -0.16329869088984872,
        0.0]
      - [0.0, 5.543898602872929e-06, 0.00011031989874891427, 0.0, 0.002481649410352281, -0.18497252899577338, 0.0, 0.2752468024441161,
        -0.1932549698858923, 0.0, -0.04941243550519407]
      - [0.0, 7.821411136632706e-06, 0.022466729053184132, 0.0, 0.0012758968518658653, 6.339428984587391, 0.0, -0.1932549698858923,
        6.3224290624493085, 0.0, 0.5033666422052443]
      - [4.2102140757944074e-08, 0.0, 0.0, 7.841986584316408e-05, 0.0, 0.0, -0.16329869088984872, 0.0, 0.0, 0.6554551816378883,
        0.0]
      - [0.0, 1.1043206341523273e-06, -0.0016712585656318882, 0.0, 0.00012747704766922794, 0.4088607838630619, 0.0, -0.04941243550519407,
        0.5033666422052443, 0.0, 0.1771081533334431]
      checks:
      - vertex: ballast
        r_rad_s: 6.662421204007886
        lambda_min_P: 0.18082565730530353
        lambda_max_plus: -1.1103019918246193e-05
        lambda_max_minus: -1.1103019918246193e-05
        tol_P: 2.2394440312081113e-14
        tol_L: 1.34892205681349e-11
        ok: true
      - vertex: loaded
        r_rad_s: 6.662421204007886
        lambda_min_P: 0.18082565730530353
        lambda_max_plus: -5.448737667389218e-07
        lambda_max_minus: -5.448737667389218e-07
        tol_P: 2.2394440312081113e-14
        tol_L: 2.3168818572848497e-11
        ok: true
  worst_case_norms:
    w_surge->x:
      hinf: 2.7241457158044876e-07
      hinf_at: loaded
      h2: 1.42947189631335e-07
      h2_at: ballast
      nominal_hinf: 2.701383435733595e-07
      nominal_h2: 1.4275780772334645e-07
    w_surge->tau_surge:
      hinf: 1.3509133202432284
      hinf_at: loaded
      h2: 0.9198512846389171
      h2_at: ballast
      nominal_hinf: 1.3166273981488539
      nominal_h2: 0.8731422713702602
    w_sway->y:
      hinf: 4.967978868295449e-07
      hinf_at: loaded
      h2: 1.570887454669928e-07
      h2_at: ballast
      nominal_hinf: 4.963868952866254e-07
      nominal_h2: 1.5672826030195082e-07
    w_sway->tau_sway:
      hinf: 1.133175256707398
      hinf_at: loaded
      h2: 0.7794607861150326
      h2_at: ballast
      nominal_hinf: 1.1201883756093671
      nominal_h2: 0.7269337595081006
    w_yaw->psi:
      hinf: 2.3132517964698367e-10
      hinf_at: loaded
      h2: 1.3675893934945516e-10
      h2_at: ballast
      nominal_hinf: 2.2999331321228307e-10
      nominal_h2: 1.3594754294751546e-10
    w_yaw->tau_yaw:
      hinf: 1.247755398043002
      hinf_at: loaded
      h2: 1.0519049428448979
      h2_at: ballast
      nominal_hinf: 1.228180567864021
      nominal_h2: 0.9909179387209469
  grid_check:
    points: 5
    unstable: []
    not_proved: []
    max_real_part_at_rmax: -0.0024487860836501785
    ok: true
