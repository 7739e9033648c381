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
  spec_sha256: 5568ad24b748d844b1ee3c55078ff6f848688b2047fc4cc0f0117a9baeaf0a0e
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
  upper_end: not-certifiable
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
  spec_sha256: 35c6bf82da4ffa4f1977fdf2b94584c9540e4cab8762e436de8f7eac44fbb14c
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
    rad_s: 6.674807723226334
    deg_s: 382.4383116021951
    bracket_deg_s: [382.4383116021951, 382.8011454914238]
    upper_end: not-certifiable
    rtol: 0.001
    limiting_vertex: mass+25% yaw_inertia+25% damping-50%
    solver: CLARABEL
    solves: 13
    certificate:
      P:
      - [7.410052784920944e-05, 0.0, 0.0, 0.0015860461983516227, 0.0, 0.0, 8.523835508804715e-05, 0.0, 0.0]
      - [0.0, 7.41066950321201e-05, -1.869642309715866e-10, 0.0, 0.0015866262471746152, 2.2543816956618897e-09, 0.0, 0.00010703500362001807,
        -8.869583962102216e-08]
      - [0.0, -1.869642309715866e-10, 0.0003967765566195695, 0.0, -2.8636780454658455e-07, 0.0012222951259972437, 0.0, 1.3054823815524285e-06,
        0.0007461605221192159]
      - [0.0015860461983516227, 0.0, 0.0, 1.876562623818215, 0.0, 0.0, 0.09966973022905413, 0.0, 0.0]
      - [0.0, 0.0015866262471746152, -2.8636780454658455e-07, 0.0, 1.8646449228251147, -1.386100714102316e-07, 0.0, 0.14313419980845607,
        -0.0001490064916268043]
      - [0.0, 2.2543816956618897e-09, 0.0012222951259972437, 0.0, -1.386100714102316e-07, 0.03715341616910429, 0.0, 0.0001523647876669846,
        0.013771431191757444]
      - [8.523835508804715e-05, 0.0, 0.0, 0.09966973022905413, 0.0, 0.0, 1.646575741336952, 0.0, 0.0]
      - [0.0, 0.00010703500362001807, 1.3054823815524285e-06, 0.0, 0.14313419980845607, 0.0001523647876669846, 0.0, 3.3315864453508754,
        0.0003106616486259721]
      - [0.0, -8.869583962102216e-08, 0.0007461605221192159, 0.0, -0.0001490064916268043, 0.013771431191757444, 0.0, 0.0003106616486259721,
        0.0663189546456044]
      checks:
      - vertex: mass-25% yaw_inertia-25% damping-50%
        r_rad_s: 6.674807723226334
        lambda_min_P: 0.46023924022345925
        lambda_max_plus: -0.00010455158793790402
        lambda_max_minus: -0.00010455158793790402
        tol_P: 1.570428328624026e-14
        tol_L: 3.3209030273325526e-11
        ok: true
      - vertex: mass-25% yaw_inertia-25% damping+50%
        r_rad_s: 6.674807723226334
        lambda_min_P: 0.46023924022345925
        lambda_max_plus: -0.007797895318065127
        lambda_max_minus: -0.007797895318065127
        tol_P: 1.570428328624026e-14
        tol_L: 3.3209151957266657e-11
        ok: true
      - vertex: mass-25% yaw_inertia+25% damping-50%
        r_rad_s: 6.674807723226334
        lambda_min_P: 0.46023924022345925
        lambda_max_plus: -0.0001043688950581313
        lambda_max_minus: -0.0001043688950581313
        tol_P: 1.570428328624026e-14
        tol_L: 3.3209029803367126e-11
        ok: true
      - vertex: mass-25% yaw_inertia+25% damping+50%
        r_rad_s: 6.674807723226334
        lambda_min_P: 0.46023924022345925
        lambda_max_plus: -0.0077966937646922274
        lambda_max_minus: -0.0077966937646922274
        tol_P: 1.570428328624026e-14
        tol_L: 3.3209151318150914e-11
        ok: true
      - vertex: mass+25% yaw_inertia-25% damping-50%
        r_rad_s: 6.674807723226334
        lambda_min_P: 0.46023924022345925
        lambda_max_plus: -1.8121656662227402e-06
        lambda_max_minus: -1.8121656662227402e-06
        tol_P: 1.570428328624026e-14
        tol_L: 1.3275396984062151e-10
        ok: true
      - vertex: mass+25% yaw_inertia-25% damping+50%
        r_rad_s: 6.674807723226334
        lambda_min_P: 0.46023924022345925
        lambda_max_plus: -0.03364041177119962
        lambda_max_minus: -0.03364041177119962
        tol_P: 1.570428328624026e-14
        tol_L: 1.327545240130483e-10
        ok: true
      - vertex: mass+25% yaw_inertia+25% damping-50%
        r_rad_s: 6.674807723226334
        lambda_min_P: 0.46023924022345925
        lambda_max_plus: -1.5206657828912594e-06
        lambda_max_minus: -1.5206657828912594e-06
        tol_P: 1.570428328624026e-14
        tol_L: 1.3275396977161348e-10
        ok: true
      - vertex: mass+25% yaw_inertia+25% damping+50%
        r_rad_s: 6.674807723226334
        lambda_min_P: 0.46023924022345925
        lambda_max_plus: -0.03364040488676816
        lambda_max_minus: -0.03364040488676816
        tol_P: 1.570428328624026e-14
        tol_L: 1.3275452402006632e-10
        ok: true
  worst_case_norms:
    w_surge->x:
      hinf: 0.026926070386012402
      hinf_at: mass+25% yaw_inertia-25% damping-50%
      h2: 0.014865374258607447
      h2_at: mass+25% yaw_inertia-25% damping-50%
      nominal_hinf: 0.026923526094821685
      nominal_h2: 0.014744401269268601
    w_surge->tau_surge:
      hinf: 1.1789748000517233
      hinf_at: mass+25% yaw_inertia+25% damping-50%
      h2: 1.3519916756429546
      h2_at: mass-25% yaw_inertia+25% damping-50%
      nominal_hinf: 1.1303767557303568
      nominal_h2: 1.1932309647443122
    w_sway->y:
      hinf: 0.06047169441340586
      hinf_at: mass+25% yaw_inertia-25% damping-50%
      h2: 0.026263147760709413
      h2_at: mass+25% yaw_inertia+25% damping-50%
      nominal_hinf: 0.06044024507999282
      nominal_h2: 0.02526932419868663
    w_sway->tau_sway:
      hinf: 1.1551115221341186
      hinf_at: mass+25% yaw_inertia-25% damping-50%
      h2: 0.9596077670213049
      h2_at: mass-25% yaw_inertia+25% damping-50%
      nominal_hinf: 1.0527817461266387
      nominal_h2: 0.826669100565428
    w_yaw->psi:
      hinf: 0.5730339840899091
      hinf_at: mass-25% yaw_inertia+25% damping-50%
      h2: 0.2618955395456676
      h2_at: mass x1, yaw_inertia x1.25, damping x0.5
      nominal_hinf: 0.5708469994094011
      nominal_h2: 0.25407858128857685
    w_yaw->tau_yaw:
      hinf: 1.167207429947661
      hinf_at: mass-25% yaw_inertia+25% damping-50%
      h2: 1.0499234856113997
      h2_at: mass+25% yaw_inertia-25% damping-50%
      nominal_hinf: 1.0776157473790684
      nominal_h2: 0.9113698056330662
  grid_check:
    points: 27
    unstable: []
    not_proved: []
    max_real_part_at_rmax: -0.0007113478261107087
    ok: true
