"""Paths of the shipped Cybership II files that the reliability and property tests start from."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SPECS = ROOT / "specs"
GOLDEN = ROOT / "tests" / "golden"
VESSEL = SPECS / "vessels" / "cybership2.yaml"
TRUTH = SPECS / "vessels" / "cybership2-truth.yaml"
PID = SPECS / "controllers" / "cs2-pid.yaml"
SWAY = SPECS / "scenarios" / "cs2-sway-step.yaml"
PD = SPECS / "scenarios" / "gains" / "cs2-sway-step-pd.gains.yaml"
