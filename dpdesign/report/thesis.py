"""Every number the thesis publishes that dpdesign compares with (K.-P. W. Lindegaard,
*Acceleration Feedback in Dynamic Positioning*, NTNU 2003), keyed by the thesis design
(row of Tables 6.1-6.3) it belongs to, and the published design parameters by which
:mod:`dpdesign.report.reproduction` recognises a gain file as one of those designs.  Nothing
else in dpdesign holds a published value."""

from __future__ import annotations

from dpdesign.modelling.froude import REF_D, REF_KI, REF_LAMBDA, REF_M, REF_OMEGA_RAD_S

#: Cybership II design model, Table E.1, and the tuning of 6.2 shared by the three designs
#: (Omega rad/s, Lambda, Ki = 0.02 I (6.3)): held by :mod:`dpdesign.modelling.froude`, whose
#: scaling reference they are
THESIS_MODEL_M, THESIS_MODEL_D = REF_M, REF_D
THESIS_OMEGA, THESIS_LAMBDA = REF_OMEGA_RAD_S, REF_LAMBDA
THESIS_KI = REF_KI
#: surge and sway acceleration gains gamma_j (Ka = diag(gamma_j m_jj), Table 6.1) per design
THESIS_GAIN_FRACTION = {"pid": (0.0, 0.0), "low-afb": (0.78, 0.0), "high-afb": (2.0, 0.0)}

#: Table 6.1 (r_max, deg/s, model scale) and Table 6.2 (normalised to PID: L2-induced and
#: energy-to-peak gains from w1 to x and tau1), per thesis design
THESIS = {
    "pid": {"label": "Standard PID", "rmax_deg_s": 670.0,
                "hinf_x": 1.0, "hinf_tau": 1.0, "e2p_x": 1.0, "e2p_tau": 1.0},
    "low-afb": {"label": "Low AFB", "rmax_deg_s": 780.0,
                    "hinf_x": 0.56, "hinf_tau": 0.95, "e2p_x": 0.56, "e2p_tau": 1.30},
    "high-afb": {"label": "High AFB", "rmax_deg_s": 590.0,
                     "hinf_x": 0.34, "hinf_tau": 0.92, "e2p_x": 0.33, "e2p_tau": 1.65},
}

#: Table 6.3 (normalised to PID): s_x, ||x||_RMS, s_tau1, ||tau1||_RMS, mean tau1, per thesis row
THESIS_TABLE_63 = {"PID": (1.0, 1.0, 1.0, 1.0, 1.0), "low AFB": (0.86, 0.86, 0.96, 0.96, 1.04),
                   "high AFB": (0.83, 0.82, 0.99, 0.99, 1.02)}
#: the order of the Table 6.3 columns
TABLE_63_COLUMNS = ("s_x", "rms_x", "s_tau1", "rms_tau1", "mean_tau1")

#: the row of Table 6.3 of each thesis design
THESIS_ROW = {"pid": "PID", "low-afb": "low AFB", "high-afb": "high AFB"}

#: Fig. 7.14-7.16 (7.4.2): peak power at alpha_max = 32 deg relative to 0 deg
THESIS_POWER_32 = {"main propellers": 0.15, "bow thruster": 0.5}
