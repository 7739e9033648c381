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
  - [1.451822701737812, 0.0, 0.0]
  - [0.0, 1.507702020334602, 0.019518282325387805]
  - [0.0, -0.02256054747543476, 1.5748122835178366]
  Kp:
  - [73.020285476821, 0.0, 0.0]
  - [0.0, 70.28017894487928, 0.5879593996293336]
  - [0.0, -0.7718820060230136, 42.85904378720792]
  Kd:
  - [260.79812613983296, 0.0, 0.0]
  - [0.0, 338.4521129522052, 0.0010194179113205948]
  - [0.0, -0.7403957787039974, 29.906697823138526]
  Ka:
  - [-4.1239405661412265, 0.0]
  - [0.0, -5.445346944255538]
  - [0.0, -0.04054050162618235]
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
  - [-9.595735334730819, 0.0]
  - [-9.483017521396222, 0.0]
  - [-9.366812601938285, 0.0]
  - [-2.09941188096473, 0.0]
  - [-2.094506147081283, 0.0]
  - [-1.6138308487709168, 0.0]
  - [-0.26230814031136984, 0.0]
  - [-0.18218466298196254, 0.0]
  - [-0.03775109447078484, 0.0]
  - [-0.02436564736707199, 0.0]
  - [-0.021551023511812664, 0.0]
rmax:
  rad_s: 33.97853057854706
  deg_s: 1946.8263962069577
  bracket_rad_s: [33.97853057854706, 33.998447366271584]
  bracket_deg_s: [1946.8263962069577, 1947.967544085031]
  bracket_rel_width: 0.000586158005817376
  rtol: 0.001
  upper_reason: not certifiable (solver optimal, margin <= 0)
  upper_end: not-certifiable
  frozen_rate_upper_bound_rad_s: 34.30567561484807
  solver: CLARABEL
  solver_version: 0.11.1
  solves: 16
  certificate:
    P:
    - [0.006252415844798166, 0.0, 0.0, 0.15139912185262205, 0.0, 0.0, 0.00043223994201974363, 0.0, 0.0, -4.81550088169903e-06,
      0.0]
    - [0.0, 0.006252200011951708, 5.8499679610787016e-08, 0.0, 0.15140728324595126, 5.677224151351138e-07, 0.0, 0.00048533507498035606,
      -2.0360662986598918e-07, 0.0, -9.36450993809515e-06]
    - [0.0, 5.8499679610787016e-08, 0.0007962427902531668, 0.0, 4.060199710848518e-06, 0.000664396725490393, 0.0, -2.765201769825574e-05,
      0.00010861311620855069, 0.0, 5.8144945800519284e-06]
    - [0.15139912185262205, 0.0, 0.0, 8.554130653540057, 0.0, 0.0, 0.11324543051238921, 0.0, 0.0, -0.0008519571420997647,
      0.0]
    - [0.0, 0.15140728324595126, 4.060199710848518e-06, 0.0, 8.554297189696516, 0.00011473933125897003, 0.0, 0.1419754691590144,
      1.842030622317442e-05, 0.0, -0.001072198173082433]
    - [0.0, 5.677224151351138e-07, 0.000664396725490393, 0.0, 0.00011473933125897003, 0.004810369278115143, 0.0, -0.00036940712370918123,
      0.0012603527998863522, 0.0, -0.0003147205710866735]
    - [0.00043223994201974363, 0.0, 0.0, 0.11324543051238921, 0.0, 0.0, 2.680382975614206, 0.0, 0.0, 0.002587704253064157,
      0.0]
    - [0.0, 0.00048533507498035606, -2.765201769825574e-05, 0.0, 0.1419754691590144, -0.00036940712370918123, 0.0, 3.5418455907635424,
      -4.87507374787085e-05, 0.0, 0.003964183465672665]
    - [0.0, -2.0360662986598918e-07, 0.00010861311620855069, 0.0, 1.842030622317442e-05, 0.0012603527998863522, 0.0, -4.87507374787085e-05,
      0.0010383766633412315, 0.0, -4.712415164892338e-05]
    - [-4.81550088169903e-06, 0.0, 0.0, -0.0008519571420997647, 0.0, 0.0, 0.002587704253064157, 0.0, 0.0, 0.0017693782983900389,
      0.0]
    - [0.0, -9.36450993809515e-06, 5.8144945800519284e-06, 0.0, -0.001072198173082433, -0.0003147205710866735, 0.0, 0.003964183465672665,
      -4.712415164892338e-05, 0.0, 0.0028939865699167747]
    check:
      r_rad_s: 33.97853057854706
      lambda_min_P: 0.2604933472739456
      lambda_max_plus: -1.275908575123552e-05
      lambda_max_minus: -1.275908575123552e-05
      tol_P: 1.8601488534438506e-14
      tol_L: 7.971324203850376e-11
      ok: true
norms:
  w_surge->x:
    input: w_surge
    output: x
    hinf: 0.013717591244343814
    hinf_lmi: 0.013717590953722247
    hinf_rel_diff: 2.1186049472232592e-08
    hinf_peak_frequency_rad_s: 0.07520458239700584
    h2: 0.005117417646557005
    energy_to_peak: 0.005117417646557005
  w_surge->tau_surge:
    input: w_surge
    output: tau_surge
    hinf: 1.0165897012249847
    hinf_lmi: 1.0165897017376926
    hinf_rel_diff: 5.043410094916759e-10
    hinf_peak_frequency_rad_s: 0.7441971156029362
    h2: 2.241979132782889
    energy_to_peak: 2.241979132782889
  w_sway->y:
    input: w_sway
    output: y
    hinf: 0.01425193781246589
    hinf_lmi: 0.01425193751615949
    hinf_rel_diff: 2.0790604420888455e-08
    hinf_peak_frequency_rad_s: 0.06663783500019077
    h2: 0.004547639137227453
    energy_to_peak: 0.004547639137227453
  w_sway->tau_sway:
    input: w_sway
    output: tau_sway
    hinf: 1.0021248135577863
    hinf_lmi: 1.002124791777617
    hinf_rel_diff: 2.17339885501812e-08
    hinf_peak_frequency_rad_s: 0.06524997368336599
    h2: 2.208265965488861
    energy_to_peak: 2.208265965488861
  w_yaw->psi:
    input: w_yaw
    output: psi
    hinf: 0.023414612716494282
    hinf_lmi: 0.02341461248539145
    hinf_rel_diff: 9.870025787504148e-09
    hinf_peak_frequency_rad_s: 0.2451504256122272
    h2: 0.01961985429741922
    energy_to_peak: 0.01961985429741922
  w_yaw->tau_yaw:
    input: w_yaw
    output: tau_yaw
    hinf: 1.0758727270352753
    hinf_lmi: 1.0758727278376783
    hinf_rel_diff: 7.458159434136178e-10
    hinf_peak_frequency_rad_s: 2.358429119550792
    h2: 2.456817973537867
    energy_to_peak: 2.456817973537867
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
  cvxpy: 1.9.3
  clarabel: 0.11.1
lmi:
  objective: hinf
  objective_value: 0.055933565307481864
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
      - [0.8660254037844386, 0.5000000000000001]
      - [-0.5000000000000001, 0.8660254037844386]
    - type: disk
      label: '|s + 0| < 10'
      alpha:
      - [-10.0, 0.0]
      - [0.0, -10.0]
      beta:
      - [0.0, 1.0]
      - [0.0, 0.0]
  bounds:
    hinf: 0.055933565307481864
    h2: null
  gain_norm: 345.7196490544989
  gain_bound: null
  rmax_design_rad_s: 10.498155450745893
  certificate:
    lmi_float64_checks:
      X_positive:
        lambda_max: -0.12979087575989534
        tol: 9.665164232485498e-13
        ok: true
      hinf_brl:
        lambda_max: -1.1222304308630435e-07
        tol: 1.24408236732025e-11
        ok: true
      'region: Re(s) < -0.02':
        lambda_max: -1.3879515688842382e-07
        tol: 5.818408709279793e-12
        ok: true
      'region: damping >= 0.5':
        lambda_max: -0.007844201997710534
        tol: 1.016474852801643e-11
        ok: true
      'region: |s + 0| < 10':
        lambda_max: -4.151543568707304e-07
        tol: 2.5056791454583498e-11
        ok: true
      rmax_plus:
        lambda_max: -0.00019406407022118233
        tol: 5.864409673482101e-12
        ok: true
      rmax_minus:
        lambda_max: -0.00019406407022118233
        tol: 5.864409673482101e-12
        ok: true
    lmi_check_coordinates: scaled (exact power-of-two congruence of the original LMIs)
    independent:
      poles:
      - [-9.595735334730819, 0.0]
      - [-9.483017521396222, 0.0]
      - [-9.366812601938285, 0.0]
      - [-2.09941188096473, 0.0]
      - [-2.094506147081283, 0.0]
      - [-1.6138308487709168, 0.0]
      - [-0.26230814031136984, 0.0]
      - [-0.18218466298196254, 0.0]
      - [-0.03775109447078484, 0.0]
      - [-0.02436564736707199, 0.0]
      - [-0.021551023511812664, 0.0]
      region_margins:
        Re(s) < -0.02: -0.0031020470236253275
        damping >= 0.5: -0.03732746767757098
        '|s + 0| < 10': -0.4042646652691815
      hinf_achieved: 0.05588048335975982
      h2_achieved: null
      failures: []
      ok: true
      rmax_certified_rad_s: 33.97853057854706
      rmax_certified_deg_s: 1946.8263962069577
      rmax_bracket_rad_s: [33.97853057854706, 33.998447366271584]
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
    rad_s: 27.070502583433072
    deg_s: 1551.0255473287068
    bracket_deg_s: [1551.0255473287068, 1551.9975891989318]
    upper_end: not-certifiable
    rtol: 0.001
    limiting_vertex: mass+25% yaw_inertia-25% damping-50%
    solver: CLARABEL
    solves: 11
    certificate:
      P:
      - [0.0040065803594277905, 0.0, 0.0, 0.09688351556663694, 0.0, 0.0, 0.0018749375454957353, 0.0, 0.0, -6.47304884025504e-05,
        0.0]
      - [0.0, 0.004008053664816539, 1.3163682017621707e-08, 0.0, 0.09689666993160179, 1.9390605298500315e-07, 0.0, 0.002382094781959725,
        1.476579804242343e-06, 0.0, 7.143972023631181e-06]
      - [0.0, 1.3163682017621707e-08, 0.004268114546493275, 0.0, 3.710756807970622e-06, 0.003041513066100345, 0.0, 0.00015407738805220338,
        0.00027917424640383037, 0.0, -6.74658228920743e-05]
      - [0.09688351556663694, 0.0, 0.0, 5.443185388860622, 0.0, 0.0, 0.0904204211695015, 0.0, 0.0, -0.00048336704044891663,
        0.0]
      - [0.0, 0.09689666993160179, 3.710756807970622e-06, 0.0, 5.443502730634307, 0.00010108130691770785, 0.0, 0.11460291898725822,
        5.616023857942058e-06, 0.0, -0.0006660351283153516]
      - [0.0, 1.9390605298500315e-07, 0.003041513066100345, 0.0, 0.00010108130691770785, 0.0720081154921238, 0.0, 0.004828239437816064,
        0.0062202202124086725, 0.0, -0.0023331241381068842]
      - [0.0018749375454957353, 0.0, 0.0, 0.0904204211695015, 0.0, 0.0, 2.4564034353169726, 0.0, 0.0, -0.04467978560623128,
        0.0]
      - [0.0, 0.002382094781959725, 0.00015407738805220338, 0.0, 0.11460291898725822, 0.004828239437816064, 0.0, 3.2878976280502465,
        0.0015120496339470974, 0.0, -0.027283988490019305]
      - [0.0, 1.476579804242343e-06, 0.00027917424640383037, 0.0, 5.616023857942058e-06, 0.0062202202124086725, 0.0, 0.0015120496339470974,
        0.004262777462423577, 0.0, -0.00026061402310671386]
      - [-6.47304884025504e-05, 0.0, 0.0, -0.00048336704044891663, 0.0, 0.0, -0.04467978560623128, 0.0, 0.0, 0.01964908311756712,
        0.0]
      - [0.0, 7.143972023631181e-06, -6.74658228920743e-05, 0.0, -0.0006660351283153516, -0.0023331241381068842, 0.0, -0.027283988490019305,
        -0.00026061402310671386, 0.0, 0.019290574029062695]
      checks:
      - vertex: mass-25% yaw_inertia-25% damping-50%
        r_rad_s: 27.070502583433072
        lambda_min_P: 0.40016185225948386
        lambda_max_plus: -0.00022188832349405373
        lambda_max_minus: -0.00022188832349405373
        tol_P: 1.9418326011869907e-14
        tol_L: 1.6898707603895557e-11
        ok: true
      - vertex: mass-25% yaw_inertia-25% damping+50%
        r_rad_s: 27.070502583433072
        lambda_min_P: 0.40016185225948386
        lambda_max_plus: -0.0035824249396420693
        lambda_max_minus: -0.0035824249396420693
        tol_P: 1.9418326011869907e-14
        tol_L: 1.689886166852475e-11
        ok: true
      - vertex: mass-25% yaw_inertia+25% damping-50%
        r_rad_s: 27.070502583433072
        lambda_min_P: 0.40016185225948386
        lambda_max_plus: -0.00022271184850959096
        lambda_max_minus: -0.00022271184850959096
        tol_P: 1.9418326011869907e-14
        tol_L: 1.6898684805989632e-11
        ok: true
      - vertex: mass-25% yaw_inertia+25% damping+50%
        r_rad_s: 27.070502583433072
        lambda_min_P: 0.40016185225948386
        lambda_max_plus: -0.0035933558758715132
        lambda_max_minus: -0.0035933558758715132
        tol_P: 1.9418326011869907e-14
        tol_L: 1.6898833450463778e-11
        ok: true
      - vertex: mass+25% yaw_inertia-25% damping-50%
        r_rad_s: 27.070502583433072
        lambda_min_P: 0.40016185225948386
        lambda_max_plus: -5.681804692595396e-07
        lambda_max_minus: -5.681804692595396e-07
        tol_P: 1.9418326011869907e-14
        tol_L: 1.6876769523691212e-11
        ok: true
      - vertex: mass+25% yaw_inertia-25% damping+50%
        r_rad_s: 27.070502583433072
        lambda_min_P: 0.40016185225948386
        lambda_max_plus: -0.00179497708036227
        lambda_max_minus: -0.00179497708036227
        tol_P: 1.9418326011869907e-14
        tol_L: 1.6877108937012945e-11
        ok: true
      - vertex: mass+25% yaw_inertia+25% damping-50%
        r_rad_s: 27.070502583433072
        lambda_min_P: 0.40016185225948386
        lambda_max_plus: -1.3707233694889896e-06
        lambda_max_minus: -1.3707233694889896e-06
        tol_P: 1.9418326011869907e-14
        tol_L: 1.6864345776395876e-11
        ok: true
      - vertex: mass+25% yaw_inertia+25% damping+50%
        r_rad_s: 27.070502583433072
        lambda_min_P: 0.40016185225948386
        lambda_max_plus: -0.0017941563543928285
        lambda_max_minus: -0.0017941563543928285
        tol_P: 1.9418326011869907e-14
        tol_L: 1.686442964329983e-11
        ok: true
  worst_case_norms:
    w_surge->x:
      hinf: 0.013724600681481857
      hinf_at: mass+25% yaw_inertia-25% damping-50%
      h2: 0.005128198575778198
      h2_at: mass+25% yaw_inertia-25% damping-50%
      nominal_hinf: 0.013717591244343814
      nominal_h2: 0.005117417646557005
    w_surge->tau_surge:
      hinf: 1.0255073917374116
      hinf_at: mass+25% yaw_inertia-25% damping-50%
      h2: 2.5831127127043034
      h2_at: mass-25% yaw_inertia-25% damping-50%
      nominal_hinf: 1.0165897012249847
      nominal_h2: 2.241979132782889
    w_sway->y:
      hinf: 0.01425992688757978
      hinf_at: mass+25% yaw_inertia-25% damping-50%
      h2: 0.004571995873645632
      h2_at: mass+25% yaw_inertia+25% damping-50%
      nominal_hinf: 0.01425193781246589
      nominal_h2: 0.004547639137227453
    w_sway->tau_sway:
      hinf: 1.0127490171843325
      hinf_at: mass+25% yaw_inertia+25% damping-50%
      h2: 2.5548503874322925
      h2_at: mass-25% yaw_inertia+25% damping-50%
      nominal_hinf: 1.0021248135577863
      nominal_h2: 2.208265965488861
    w_yaw->psi:
      hinf: 0.023438943546630574
      hinf_at: mass+25% yaw_inertia+25% damping-50%
      h2: 0.019709644044232456
      h2_at: mass+25% yaw_inertia+25% damping-50%
      nominal_hinf: 0.023414612716494282
      nominal_h2: 0.01961985429741922
    w_yaw->tau_yaw:
      hinf: 1.1030394899832707
      hinf_at: mass+25% yaw_inertia+25% damping-50%
      h2: 2.806490077825515
      h2_at: mass-25% yaw_inertia-25% damping-50%
      nominal_hinf: 1.0758727270352753
      nominal_h2: 2.456817973537867
  grid_check:
    points: 27
    unstable: []
    not_proved: []
    max_real_part_at_rmax: -0.0003104632898898174
    ok: true
