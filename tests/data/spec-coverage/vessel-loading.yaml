# A vessel with loading conditions given in the {diag} form (spec-reference coverage).
schema: dpdesign.vessel/1
name: coverage-loading
M: {diag: [25.8, 33.8, 2.76]}
D: {diag: [2.0, 7.0, 0.5]}
yaw_rate_limit_deg_s: 60.0
loading:
  conditions:
    - {name: light, M: {diag: [20.0, 27.0, 2.2]}, D: {diag: [1.5, 5.0, 0.4]}}
    - {name: heavy, M: {diag: [31.0, 40.0, 3.3]}, D: {diag: [2.5, 9.0, 0.6]}}
