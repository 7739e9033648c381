"""Paths of the shipped Cybership II files that the reliability and property tests start from, and
copies of them on the nominal vessel (without its loading set: quick to synthesise)."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SPECS = ROOT / "specs"
GOLDEN = ROOT / "tests" / "golden"
VESSEL = SPECS / "vessels" / "cybership2.yaml"
TRUTH = SPECS / "vessels" / "cybership2-truth.yaml"
PID = SPECS / "controllers" / "cs2-pid.yaml"
SWAY = SPECS / "scenarios" / "cs2-sway-step.yaml"
PD = SPECS / "scenarios" / "gains" / "cs2-sway-step-pd.gains.yaml"


def nominal_vessel_text(vessel: Path = VESSEL) -> str:
    """The text of a shipped vessel spec (by default Cybership II's) without its ``loading:`` set.

    A design on it is synthesised and analysed exactly as the shipped one (same gains, nominal r_max,
    norms) but without the robust analysis over the loading set, which is most of a thesis design's
    synthesis time (8 of 10 s for cs2-pid); tests/test_robust.py, the committed gain files and the
    shared synthesis of the shipped specs cover that analysis."""
    lines, out, skipping = vessel.read_text().splitlines(), [], False
    for ln in lines:
        if ln.startswith("loading:"):
            skipping = True
            continue
        if skipping and ln.startswith((" ", "#")):
            continue
        skipping = False
        out.append(ln)
    assert not any(ln.startswith("loading:") for ln in out) and len(out) < len(lines)
    return "\n".join(out) + "\n"


def nominal_vessel(folder: Path, vessel: Path = VESSEL) -> Path:
    """:func:`nominal_vessel_text` of ``vessel`` written to ``folder`` under its name."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / vessel.name
    path.write_text(nominal_vessel_text(vessel))
    return path


def nominal_spec(spec: Path, folder: Path) -> Path:
    """A copy of the shipped controller spec ``spec`` in ``folder`` that reads its vessel without the
    loading set (:func:`nominal_vessel`) instead of ``../vessels/<vessel>.yaml``."""
    text = spec.read_text()
    line = next(ln for ln in text.splitlines() if ln.startswith("vessel: ../vessels/"))
    vessel = nominal_vessel(folder / "vessels", SPECS / "vessels" / line.split("/")[-1].strip())
    path = folder / spec.name
    path.write_text(text.replace(line, f"vessel: {vessel}"))
    return path
