"""Every number the thesis publishes that dpdesign compares with (K.-P. W. Lindegaard,
*Acceleration Feedback in Dynamic Positioning*, NTNU 2003), keyed by the shipped design
that reproduces it.  Nothing else in dpdesign holds a published value."""

from __future__ import annotations

#: Table 6.1 (r_max, deg/s, model scale) and Table 6.2 (normalised to PID: L2-induced and
#: energy-to-peak gains from w1 to x and tau1), per shipped Cybership II design
THESIS = {
    "cs2-pid": {"label": "Standard PID", "rmax_deg_s": 670.0,
                "hinf_x": 1.0, "hinf_tau": 1.0, "e2p_x": 1.0, "e2p_tau": 1.0},
    "cs2-afb-low": {"label": "Low AFB", "rmax_deg_s": 780.0,
                    "hinf_x": 0.56, "hinf_tau": 0.95, "e2p_x": 0.56, "e2p_tau": 1.30},
    "cs2-afb-high": {"label": "High AFB", "rmax_deg_s": 590.0,
                     "hinf_x": 0.34, "hinf_tau": 0.92, "e2p_x": 0.33, "e2p_tau": 1.65},
}

#: Table 6.3 (normalised to PID): s_x, ||x||_RMS, s_tau1, ||tau1||_RMS, mean tau1, per thesis row
THESIS_TABLE_63 = {"PID": (1.0, 1.0, 1.0, 1.0, 1.0), "low AFB": (0.86, 0.86, 0.96, 0.96, 1.04),
                   "high AFB": (0.83, 0.82, 0.99, 0.99, 1.02)}
#: the order of the Table 6.3 columns
TABLE_63_COLUMNS = ("s_x", "rms_x", "s_tau1", "rms_tau1", "mean_tau1")

#: the thesis row of Table 6.3 for the shipped designs
THESIS_ROW = {"cs2-pid": "PID", "cs2-afb-low": "low AFB", "cs2-afb-high": "high AFB"}

#: Fig. 7.14-7.16 (7.4.2): peak power at alpha_max = 32 deg relative to 0 deg
THESIS_POWER_32 = {"main propellers": 0.15, "bow thruster": 0.5}
