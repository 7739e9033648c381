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
  spec_sha256: 5f162915c562af082c24e46d4a84bdb86a70175a001ae25bd33c44821f10b1c3
gains:
  Ki:
  - [15013.447642404302, 0.0, 0.0]
  - [0.0, 14982.95294215636, -45911.33473242828]
  - [0.0, -41334.910921493756, 16086393.673253749]
  Kp:
  - [3422535.4834609875, 0.0, 0.0]
  - [0.0, 4331617.647960529, -13860303.9106155]
  - [0.0, -12113983.136313267, 4401994992.60552]
  Kd:
  - [8104507.826814347, 0.0, 0.0]
  - [0.0, 12245370.99822308, -32281965.64936223]
  - [0.0, -36279290.82330213, 6005231872.226807]
  Ka:
  - [-165958.1764497706, 0.0]
  - [0.0, -4669019.247238003]
  - [0.0, 14710743.541296126]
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
  - [-0.7210022841349588, -0.6911884233756813]
  - [-0.7210022841349588, 0.6911884233756813]
  - [-0.6002000150687744, -0.3785965186455102]
  - [-0.6002000150687744, 0.3785965186455102]
  - [-0.5119004759255834, -0.4047754936927289]
  - [-0.5119004759255834, 0.4047754936927289]
  - [-0.248532700417697, 0.0]
  - [-0.22196119210886558, 0.0]
  - [-0.004433463445981565, 0.0]
  - [-0.0036775704450948393, 0.0]
  - [-0.0034938018658404488, 0.0]
rmax:
  rad_s: 11.034914411262525
  deg_s: 632.2540230534323
  bracket_rad_s: [11.034914411262525, 11.042705576033367]
  bracket_deg_s: [632.2540230534323, 632.7004239122925]
  bracket_rel_width: 0.0007060466878555623
  rtol: 0.001
  upper_reason: not certifiable (solver optimal, margin <= 0)
  frozen_rate_upper_bound_rad_s: 11.112462739592567
  solver: CLARABEL
  solver_version: 0.11.1
  solves: 13
  certificate:
    P:
    - [2.513452084821897e-05, 0.0, 0.0, 0.0031888145771414725, 0.0, 0.0, 3.870437256336697e-05, 0.0, 0.0, -4.004917994343791e-07,
      0.0]
    - [0.0, 2.5123872640437124e-05, 1.0788370153533827e-07, 0.0, 0.0031875169211565413, 2.7793291018898317e-05, 0.0, 5.064736749725066e-05,
      1.960104450943804e-05, 0.0, -6.256701395733732e-06]
    - [0.0, 1.0788370153533827e-07, 0.0017581775157173396, 0.0, 4.995552967898722e-05, 0.01194224893835339, 0.0, 0.0005763327893157804,
      0.01119128109539183, 0.0, -0.0035039687991052677]
    - [0.0031888145771414725, 0.0, 0.0, 0.8249951027564361, 0.0, 0.0, 0.013356397371690887, 0.0, 0.0, -0.00013614066504050748,
      0.0]
    - [0.0, 0.0031875169211565413, 4.995552967898722e-05, 0.0, 0.8250140128304786, 0.012861339083033822, 0.0, 0.016450117483994088,
      0.00956035669835179, 0.0, -0.0029204298087711664]
    - [0.0, 2.7793291018898317e-05, 0.01194224893835339, 0.0, 0.012861339083033822, 2.3960674347083692, 0.0, 0.0981734500990783,
      2.3163911175852676, 0.0, -0.7046190264234509]
    - [3.870437256336697e-05, 0.0, 0.0, 0.013356397371690887, 0.0, 0.0, 1.6205134794546312, 0.0, 0.0, -0.007634233146366452,
      0.0]
    - [0.0, 5.064736749725066e-05, 0.0005763327893157804, 0.0, 0.016450117483994088, 0.0981734500990783, 0.0, 2.1766039385933316,
      0.1770931565756078, 0.0, -0.10947635597300731]
    - [0.0, 1.960104450943804e-05, 0.01119128109539183, 0.0, 0.00956035669835179, 2.3163911175852676, 0.0, 0.1770931565756078,
      2.5032095475408505, 0.0, -0.8778766835765508]
    - [-4.004917994343791e-07, 0.0, 0.0, -0.00013614066504050748, 0.0, 0.0, -0.007634233146366452, 0.0, 0.0, 0.03258227409186832,
      0.0]
    - [0.0, -6.256701395733732e-06, -0.0035039687991052677, 0.0, -0.0029204298087711664, -0.7046190264234509, 0.0, -0.10947635597300731,
      -0.8778766835765508, 0.0, 0.4956247002841945]
    check:
      r_rad_s: 11.034914411262525
      lambda_min_P: 0.01959450101139067
      lambda_max_plus: -1.1710017513998479e-05
      lambda_max_minus: -1.1710017513998479e-05
      tol_P: 2.820669242368608e-14
      tol_L: 5.950299495764572e-11
      ok: true
norms:
  w_surge->x:
    input: w_surge
    output: x
    hinf: 2.9350370452368137e-07
    hinf_lmi: 2.935037047900959e-07
    hinf_rel_diff: 9.077041139060677e-10
    hinf_peak_frequency_rad_s: 0.05664315045560745
    h2: 1.3406744422477428e-07
    energy_to_peak: 1.3406744422477428e-07
  w_surge->tau_surge:
    input: w_surge
    output: tau_surge
    hinf: 1.1990319359218171
    hinf_lmi: 1.1990319363552653
    hinf_rel_diff: 3.6149843324648805e-10
    hinf_peak_frequency_rad_s: 0.5266285541919162
    h2: 0.8954664943440471
    energy_to_peak: 0.8954664943440471
  w_sway->y:
    input: w_sway
    output: y
    hinf: 2.333934784953139e-07
    hinf_lmi: 2.333934787206826e-07
    hinf_rel_diff: 9.656169819745713e-10
    hinf_peak_frequency_rad_s: 0.039152864312420106
    h2: 9.984698405162634e-08
    energy_to_peak: 9.984698405162634e-08
  w_sway->tau_sway:
    input: w_sway
    output: tau_sway
    hinf: 1.2068034060445672
    hinf_lmi: 1.2068034062401387
    hinf_rel_diff: 1.6205751323528078e-10
    hinf_peak_frequency_rad_s: 0.4806878538598991
    h2: 0.8243764075640175
    energy_to_peak: 0.8243764075640175
  w_yaw->psi:
    input: w_yaw
    output: psi
    hinf: 2.3014817210778572e-10
    hinf_lmi: 2.3014817237544589e-10
    hinf_rel_diff: 1.1629906072411243e-09
    hinf_peak_frequency_rad_s: 0.10669390270029057
    h2: 1.3515867856271856e-10
    energy_to_peak: 1.3515867856271856e-10
  w_yaw->tau_yaw:
    input: w_yaw
    output: tau_yaw
    hinf: 1.223109658981968
    hinf_lmi: 1.2231096613093644
    hinf_rel_diff: 1.9028516851385774e-09
    hinf_peak_frequency_rad_s: 0.7575968655261056
    h2: 0.9926741887907063
    energy_to_peak: 0.9926741887907063
provenance:
  spec: specs/controllers/sv-lmi-hinf-rmax.yaml
  spec_sha256: b8017d24c1909e7028f8b7ce27908fe5826b372b39ad2e1e6c4e2f7de9ee9ba3
  vessel_spec: specs/vessels/supply-vessel.yaml
  vessel_sha256: 5f162915c562af082c24e46d4a84bdb86a70175a001ae25bd33c44821f10b1c3
  dpdesign_version: 0.1.0
  solver: CLARABEL
  solver_version: 0.11.1
  python: 3.11.7
  numpy: 2.4.6
  scipy: 1.17.1
  cvxpy: 1.9.3
  clarabel: 0.11.1
lmi:
  objective: hinf
  objective_value: 0.23605272382581416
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
      - [0.8660254037844386, 0.5000000000000001]
      - [-0.5000000000000001, 0.8660254037844386]
    - type: disk
      label: '|s + 0| < 1'
      alpha:
      - [-1.0, 0.0]
      - [0.0, -1.0]
      beta:
      - [0.0, 1.0]
      - [0.0, 0.0]
  bounds:
    hinf: 0.23605272382581416
    h2: null
  rmax_design_rad_s: 0.5249077725372945
  certificate:
    lmi_float64_checks:
      X_positive:
        lambda_max: -0.8975039935449269
        tol: 6.776214070055101e-11
        ok: true
      hinf_brl:
        lambda_max: -1.5672962519461166e-07
        tol: 6.85258211552235e-11
        ok: true
      'region: Re(s) < -0.002':
        lambda_max: -1.2883597562629944e-07
        tol: 3.216164325861872e-11
        ok: true
      'region: damping >= 0.5':
        lambda_max: -0.0013063870510025201
        tol: 5.6253170926167475e-11
        ok: true
      'region: |s + 0| < 1':
        lambda_max: -9.665152640943397e-08
        tol: 1.678727886337005e-10
        ok: true
      rmax_plus:
        lambda_max: -0.006499547221480427
        tol: 3.38366618951796e-11
        ok: true
      rmax_minus:
        lambda_max: -0.006499547221480427
        tol: 3.38366618951796e-11
        ok: true
    lmi_check_coordinates: scaled (exact power-of-two congruence of the original LMIs)
    independent:
      poles:
      - [-0.721002284134959, -0.6911884233756806]
      - [-0.721002284134959, 0.6911884233756806]
      - [-0.6002000150687744, -0.3785965186455102]
      - [-0.6002000150687744, 0.3785965186455102]
      - [-0.5119004759255839, -0.4047754936927297]
      - [-0.5119004759255839, 0.4047754936927297]
      - [-0.248532700417697, 0.0]
      - [-0.2219611921088656, 0.0]
      - [-0.004433463445981565, 0.0]
      - [-0.003677570445094843, 0.0]
      - [-0.0034938018658405108, 0.0]
      region_margins:
        Re(s) < -0.002: -0.0029876037316810215
        damping >= 0.5: -0.006051442343214706
        '|s + 0| < 1': -0.0012078642998895606
      hinf_achieved: 0.2358789061062349
      h2_achieved: null
      failures: []
      ok: true
      rmax_certified_rad_s: 11.034914411262525
      rmax_certified_deg_s: 632.2540230534323
      rmax_bracket_rad_s: [11.034914411262525, 11.042705576033367]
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
