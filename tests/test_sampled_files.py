"""The sampled-data certificate in the files and commands: the gain file's ``sampled_data`` section
(dpdesign.files.sampled_section) written by ``synth --sampled``, read back and re-verified, ignored by the
regression's comparisons, and ``simulate``'s warning when a scenario's control period exceeds its T_max."""

import json
from pathlib import Path

import numpy as np
import yaml
from shipped import GOLDEN, PID, SWAY, nominal_spec
from typer.testing import CliRunner

from dpdesign.certify.sampled import SampledOutcome, SampledSolver, check_sampled_certificate, derivative_loop
from dpdesign.cli import app
from dpdesign.core.diagnostics import WarningCode
from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.sampled_section import SampledEntry, SampledSection
from dpdesign.files.serialise import plain
from dpdesign.pipeline.inputs import read_scenario
from dpdesign.pipeline.regress import compare_documents, load_golden
from dpdesign.pipeline.simulate import control_period_s, sampled_warnings

runner = CliRunner()


def _with_section(tmp_path: Path, section: SampledSection) -> Path:
    doc = yaml.safe_load((GOLDEN / "cs2-pid.gains.yaml").read_text())
    doc["sampled_data"] = plain(section.to_dict())
    path = tmp_path / "cs2-pid.gains.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def _entry(basis: str, r: float, T_max: float) -> SampledEntry:
    """An entry without a certificate matrix: certified up to T_max (not certifiable when T_max = 0)."""
    if T_max == 0:
        return SampledEntry(basis, r, SampledOutcome.NOT_CERTIFIABLE, 0.0, 1e-9, None)
    return SampledEntry(basis, r, SampledOutcome.CERTIFIED, T_max, 1.01 * T_max, 1.5 * T_max)


def test_section_round_trip_reverifies_and_regress_ignores_it(tmp_path):
    """The section of cs2-pid's golden gain file at its vessel's yaw-rate limit, written and read back: the
    stored P, X pass the float64 check of (S1) at the stored rate and T_max, and the regression's comparisons of
    the golden document with the one carrying the section all pass (the section is not compared)."""
    g = load_gain_file(GOLDEN / "cs2-pid.gains.yaml")
    from dpdesign.control.sampling import sampled_loop

    loop = sampled_loop(g)
    r = float(np.deg2rad(g.yaw_rate_limit_deg_s))
    res = SampledSolver(rtol=5e-2).solve(loop, r)
    sec = SampledSection(_entry("reported-rmax", g.stored_rmax_rad_s, 0.0),
                         SampledEntry.of_result("yaw-rate-limit", res))
    back = load_gain_file(_with_section(tmp_path, sec)).sampled
    assert back is not None and back.at_yaw_rate_limit is not None
    lim = back.at_yaw_rate_limit
    assert lim.certified and lim.T_max_s == res.T_max_s and lim.exact_unstable_s == res.exact_unstable_s
    assert np.array_equal(lim.P, res.P) and np.array_equal(lim.X, res.X)
    assert check_sampled_certificate(loop, lim.P, lim.X, lim.r_rad_s, lim.T_max_s).ok
    comps = compare_documents(load_golden(GOLDEN / "cs2-pid.gains.yaml"),
                              load_gain_file(tmp_path / "cs2-pid.gains.yaml").comparable())
    assert comps and all(c.ok for c in comps)


def test_simulate_warns_when_the_control_period_exceeds_T_max(tmp_path):
    """cs2-sway-step runs the controller at 10 Hz (timing.control_rate_hz): T_c = 0.1 s.  Sections with T_max
    at the yaw-rate limit on either side of it warn exactly when T_c exceeds it; T_max at the reported r_max
    (the edge of the continuous certificate, 0 for the shipped designs) never warns."""
    scn = read_scenario(SWAY)
    T_c = control_period_s(scn)
    assert T_c == scn.timing.step_s * scn.timing.control_every
    lim, rm = np.deg2rad(60.0), 15.0
    cases = [((2 * T_c, 2 * T_c), set()),
             ((2 * T_c, 0.0), set()),
             ((0.5 * T_c, 0.5 * T_c), {"sampled_data.at_yaw_rate_limit.T_max_s"})]
    for i, ((t_lim, t_rm), keys) in enumerate(cases):
        folder = tmp_path / str(i)
        folder.mkdir()
        law = load_gain_file(_with_section(folder, SampledSection(_entry("reported-rmax", rm, t_rm),
                                                                  _entry("yaw-rate-limit", lim, t_lim))))
        ws = sampled_warnings(scn, [law])
        assert {w.key for w in ws} == keys
        assert all(w.code is WarningCode.SAMPLED_PERIOD and w.file == str(law.path) for w in ws)
    # a gain file without the section: no warning
    assert sampled_warnings(scn, [load_gain_file(GOLDEN / "cs2-pid.gains.yaml")]) == ()


def test_synth_sampled_writes_the_section_and_json(tmp_path, monkeypatch):
    """``synth --sampled`` stores what the certificate computation returns in ``sampled_data`` and lists it in
    ``--json`` (the computation replaced by the scalar loop x' = -k x(t_k), k = 2, whose T_max is pi/4, to keep
    the command quick); without the flag the gain file has no such section."""
    import dpdesign.pipeline.synth as synth_mod

    res = SampledSolver(rtol=1e-2).solve(derivative_loop(np.array([[-2.0]]), np.zeros((1, 1)), np.eye(1),
                                                         np.array([[-2.0]])), 0.0)
    monkeypatch.setattr(synth_mod, "sampled_certificates", lambda law, r, limit: (res, res))
    spec = nominal_spec(PID, tmp_path / "specs")
    out = tmp_path / "out"
    cli = runner.invoke(app, ["-q", "synth", str(spec), "-o", str(out), "--json", "--sampled"])
    assert cli.exit_code == 0, cli.output
    payload = json.loads(cli.stdout)[0]["sampled_data"]
    assert payload["T_max_s"] == res.T_max_s <= np.pi / 4
    assert payload["at_yaw_rate_limit"]["exact_zoh_unstable_s"] == res.exact_unstable_s
    gf = load_gain_file(out / "cs2-pid.gains.yaml")
    assert gf.sampled is not None and gf.sampled.T_max_s == res.T_max_s
    plain_out = tmp_path / "plain"
    assert runner.invoke(app, ["-q", "synth", str(spec), "-o", str(plain_out)]).exit_code == 0
    assert "sampled_data" not in yaml.safe_load((plain_out / "cs2-pid.gains.yaml").read_text())


def test_the_report_section_rounds_bounds_outward_and_flags_periods_above_T_max(tmp_path):
    """report/sampled.py: T_max (a certified lower end) is written rounded down to 3 significant digits and
    the exact-ZOH instability period (an upper bound) rounded up, so both stay bounds; a simulation whose
    control period exceeds T_max is flagged; at an r_max with no certified period the section says it is
    the continuous-time figure.  Read from a gain file with the section, through the report's writer."""
    from types import SimpleNamespace

    from dpdesign.report.document import write_report
    from dpdesign.report.sampled import sampled_rows

    lim, T = np.deg2rad(60.0), 0.58381
    sec = SampledSection(_entry("reported-rmax", 15.0, 0.0),
                         SampledEntry("yaw-rate-limit", lim, SampledOutcome.CERTIFIED, T, 1.001 * T, 0.85894))
    law = load_gain_file(_with_section(tmp_path, sec))
    sims = [SimpleNamespace(scenario="fast", info={"designs": ["cs2-pid"], "control_period_s": 0.1}),
            SimpleNamespace(scenario="slow", info={"designs": ["cs2-pid"], "control_period_s": 0.6}),
            SimpleNamespace(scenario="other", info={"designs": ["x"], "control_period_s": 0.1})]
    (row,) = sampled_rows([law], sims)
    # the committed cs2-afb-low gain file carries its section (the project's sampled_data: true): T_max written
    # rounded down from the stored value
    afb = load_gain_file(GOLDEN / "cs2-afb-low.gains.yaml")
    (stored,) = sampled_rows([afb])
    assert stored.T_max_s <= afb.sampled.at_yaw_rate_limit.T_max_s and stored.simulated == ()
    assert row.T_max_s == 0.583 <= T and row.exact_unstable_s == 0.859 >= 0.85894
    assert row.simulated == (("fast", 0.1), ("slow", 0.6)) and row.covered is False
    assert row.rmax_T_max_s == 0.0
    out = tmp_path / "report"
    write_report(None, out, sampled=[row])
    text = (out / "report.md").read_text()
    assert "| cs2-pid | 60 | 0.583 | 0.859 |" in text and "slow 0.6 (above T_max)" in text
    assert "fast 0.1 |" not in text and "fast 0.1," in text
    assert "continuous-time figure" in text
    assert (out / "sampled_data.csv").read_text().splitlines()[1].startswith("cs2-pid,60,0.583,0.859,")
