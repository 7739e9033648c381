# M and D in the {diag: [...]} form, no thrusters, no G (usable by a backstepping spec).
schema: dpdesign.vessel/1
name: coverage diagonal vessel
M: {diag: [2.0, 3.0, 1.0]}
D: {diag: [1.0, 1.0, 0.5]}
yaw_rate_limit_deg_s: 10.0
