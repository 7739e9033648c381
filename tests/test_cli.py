"""The CLI through typer's test runner: synth, rmax check, regress, report."""

import json
import shutil
from pathlib import Path

import pytest
import yaml
from shipped import nominal_spec
from typer.testing import CliRunner

from dpdesign.cli import app

ROOT = Path(__file__).resolve().parents[1]
SPECDIR = ROOT / "specs" / "controllers"
GOLDEN = ROOT / "tests" / "golden"
runner = CliRunner()


def test_synth_json_and_files(tmp_path):
    spec = nominal_spec(SPECDIR / "cs2-afb-low.yaml", tmp_path / "specs")    # quick: no loading set
    out = tmp_path / "out"
    res = runner.invoke(app, ["-q", "synth", str(spec), "-o", str(out), "--json"])
    assert res.exit_code == 0, res.output
    payload = json.loads(res.stdout)
    assert payload[0]["name"] == "cs2-afb-low"
    assert len(payload[0]["K"]) == 3 and len(payload[0]["K"][0]) == 11  # [Ki Kp Kd Ka], 9 + n_a
    assert payload[0]["status"] == "certified"
    gf = out / "cs2-afb-low.gains.yaml"
    doc = yaml.safe_load(gf.read_text())
    assert doc["schema"] == "dpdesign.gains/1"
    assert doc["rmax"]["certificate"]["check"]["ok"] is True
    # no temporary files left behind
    assert sorted(p.name for p in out.iterdir()) == ["cs2-afb-low.gains.yaml"]


@pytest.mark.slow      # 8 s: CI's slow tier runs it
def test_rmax_check_ok_and_fail_and_json():
    # the committed gain files of the three thesis designs, with their robust section
    files = [str(GOLDEN / f"{n}.gains.yaml") for n in ("cs2-pid", "cs2-afb-low", "cs2-afb-high")]
    res = runner.invoke(app, ["rmax", "check", *files])
    assert res.exit_code == 0, res.output
    assert res.output.count("OK") == 3
    res = runner.invoke(app, ["rmax", "check", *files, "--limit", "800", "--json"])
    assert res.exit_code == 1  # the AFB designs certify less than 800 deg/s
    recs = json.loads(res.stdout)
    for rec in recs:
        assert {"rmax_rad_s", "rmax_deg_s", "limit_deg_s", "ok"} <= set(rec)
        assert rec["limit_deg_s"] == 800
        # ok: the nominal bound and the robust one over the vessel's loading set (Cybership II ships
        # with +-25 % mass / yaw inertia, +-50 % damping, where no design certifies 800 deg/s)
        assert rec["robust"]["ok"] == (rec["robust"]["rmax_deg_s"] >= 800) is False
        assert rec["ok"] == (rec["rmax_deg_s"] >= 800 and rec["robust"]["ok"])
        # the recomputed value agrees with the one stored at synthesis (bracket tolerance)
        assert rec["rmax_deg_s"] == pytest.approx(rec["stored_rmax_deg_s"], rel=3e-3)
    assert [r["ok"] for r in recs].count(True) == 0
    assert [r["rmax_deg_s"] >= 800 for r in recs].count(True) == 1  # nominally only the PID


@pytest.mark.parametrize("content,fragment", [
    ("schema: dpdesign.controller/1\nname: x\n", "dpdesign.gains/1"),
    ("", "empty file"),
    ("name: x\n", "schema"),
])
def test_rmax_check_bad_gain_file(tmp_path, content, fragment):
    p = tmp_path / "bad.gains.yaml"
    p.write_text(content)
    res = runner.invoke(app, ["rmax", "check", str(p)])
    assert res.exit_code == 2
    assert fragment in res.output and "bad.gains.yaml" in res.output and "Traceback" not in res.output


def test_rmax_check_gain_file_with_wrong_shape(tmp_path, cs2_gainfiles):
    doc = yaml.safe_load(Path(cs2_gainfiles["cs2-afb-low"]).read_text())
    doc["gains"]["Ka"] = [[1.0, 2.0, 3.0]]
    p = tmp_path / "wrong.gains.yaml"
    p.write_text(yaml.safe_dump(doc))
    res = runner.invoke(app, ["rmax", "check", str(p)])
    assert res.exit_code == 2
    assert "gains.Ka" in res.output and "3 x 2" in res.output


def test_rmax_check_bad_limit(cs2_gainfiles):
    res = runner.invoke(app, ["rmax", "check", str(cs2_gainfiles["cs2-pid"]), "--limit", "-5"])
    assert res.exit_code == 2 and "positive" in res.output


@pytest.mark.slow
def test_regress_passes_on_shipped_designs(shipped_synthesis):
    """The shipped controllers, synthesised once for the run (``--gains``), match the golden files;
    the backstepping spec, which reads the PID spec it matches (a file its gain file records no
    SHA-256 of), is re-synthesised rather than trusted.  (Slow tier: the synthesis of every shipped
    spec takes about 100 s; .ci/run's ``dpdesign build --check`` is the same gate.)"""
    res = runner.invoke(app, ["regress", str(SPECDIR), "--golden", str(GOLDEN), "--gains",
                              str(shipped_synthesis.gains)])
    assert res.exit_code == 0, res.output
    assert "0 drifted" in res.stdout
    assert "cs2-backstepping.yaml reads other specs" in res.stderr
    synthesised = [ln for ln in res.stderr.splitlines() if ln.startswith("regress: synthesising")]
    assert len(synthesised) == 1 and synthesised[0].endswith("cs2-backstepping.yaml")


def test_regress_refuses_a_golden_limit_that_is_not_a_number(tmp_path, shipped_gains, quick_controllers):
    gold = tmp_path / "golden"
    shutil.copytree(GOLDEN, gold)
    p = gold / "cs2-pid.gains.yaml"
    doc = yaml.safe_load(p.read_text())
    doc["vessel"]["yaw_rate_limit_deg_s"] = "abc"
    p.write_text(yaml.safe_dump(doc))
    res = runner.invoke(app, ["-q", "regress", str(quick_controllers), "--golden", str(gold),
                              "--gains", str(shipped_gains)])
    assert res.exit_code == 2, res.output
    assert "cs2-pid.gains.yaml" in res.output and "vessel.yaw_rate_limit_deg_s" in res.output


@pytest.mark.slow      # 6 s: CI's slow tier runs it
def test_regress_resynthesises_by_default(tmp_path):
    """Without ``--gains`` regress synthesises the specs itself (the pole-placement PID: quick)."""
    folder = tmp_path / "controllers"
    folder.mkdir()
    (folder / "cs2-pid.yaml").write_text((SPECDIR / "cs2-pid.yaml").read_text()
                                         .replace("../vessels/", f"{SPECDIR.parent}/vessels/"))
    res = runner.invoke(app, ["regress", str(folder), "--golden", str(GOLDEN), "--json"])
    assert res.exit_code == 0, res.output
    assert "regress: synthesising" in res.stderr
    comps = json.loads(res.stdout)["comparisons"]
    assert {c["design"] for c in comps} == {"cs2-pid"} and all(c["ok"] for c in comps)


def test_regress_refuses_a_stale_gain_file(tmp_path, shipped_gains, quick_controllers):
    """A gain file written from another version of its spec is refused by name (exit 2), not compared."""
    gains = tmp_path / "gains"
    shutil.copytree(shipped_gains, gains)
    p = gains / "cs2-pid.gains.yaml"
    doc = yaml.safe_load(p.read_text())
    doc["provenance"]["spec_sha256"] = "0" * 64
    p.write_text(yaml.safe_dump(doc))
    res = runner.invoke(app, ["-q", "regress", str(quick_controllers), "--golden", str(GOLDEN), "--gains", str(gains)])
    assert res.exit_code == 2, res.output
    assert "cs2-pid.gains.yaml" in res.output and "provenance.spec_sha256" in res.output and "stale" in res.output
    p.unlink()
    res = runner.invoke(app, ["-q", "regress", str(quick_controllers), "--golden", str(GOLDEN), "--gains", str(gains)])
    assert res.exit_code == 2 and "cs2-pid.gains.yaml" in res.output and "no such file" in res.output


def test_regress_fails_on_perturbed_golden(tmp_path, shipped_gains, quick_controllers):
    gold = tmp_path / "golden"
    shutil.copytree(GOLDEN, gold)
    p = gold / "cs2-afb-high.gains.yaml"
    doc = yaml.safe_load(p.read_text())
    doc["gains"]["Kp"][0][0] *= 1.0 + 1e-6
    doc["rmax"]["deg_s"] *= 1.01
    p.write_text(yaml.safe_dump(doc))
    res = runner.invoke(app, ["-q", "regress", str(quick_controllers), "--golden", str(gold), "--json", "--gains",
                              str(shipped_gains)])
    assert res.exit_code == 1
    out = json.loads(res.stdout)
    drifted = {(c["design"], c["quantity"]) for c in out["comparisons"] if not c["ok"]}
    assert ("cs2-afb-high", "gain Kp[0][0]") in drifted and ("cs2-afb-high", "rmax_deg_s") in drifted
    assert all(d == "cs2-afb-high" for d, _ in drifted)


def test_regress_missing_golden(tmp_path, shipped_gains, quick_controllers):
    res = runner.invoke(app, ["-q", "regress", str(quick_controllers), "--golden", str(tmp_path),
                              "--gains", str(shipped_gains)])
    assert res.exit_code == 1 and "MISSING" in res.output


@pytest.mark.slow      # 10 s: CI's slow tier runs it
def test_report_writes_everything(tmp_path):
    # the committed gain files of the three thesis designs, with their robust section (loading.csv)
    files = [str(GOLDEN / f"{n}.gains.yaml") for n in ("cs2-pid", "cs2-afb-low", "cs2-afb-high")]
    res = runner.invoke(app, ["-q", "report", *files, "-o", str(tmp_path), "--no-sweep"])
    assert res.exit_code == 0, res.output
    names = sorted(p.name for p in tmp_path.iterdir())
    written = ["report.md", "table61.csv", "table62.csv", "bode_w1_x.csv", "bode_w1_x.png",
               "bode_w1_tau1.csv", "bode_w1_tau1.png", "designs.csv",
               # the shipped Cybership II spec has a loading set: its section's table and figure
               "loading.csv", "loading_cybership_ii.png",
               # the committed gain files carry the sampled-data certificate (dpdesign.yaml sampled_data: true)
               "sampled_data.csv"]
    assert names == sorted(written + [".dpdesign-report.manifest.json"])
    manifest = json.loads((tmp_path / ".dpdesign-report.manifest.json").read_text())
    assert manifest == {"schema": "dpdesign.manifest/1", "owner": "report", "files": sorted(written)}
    md = (tmp_path / "report.md").read_text()
    assert "Table 6.1" in md and "Table 6.2" in md and "670" in md
    assert (tmp_path / "bode_w1_x.png").read_bytes()[:4] == b"\x89PNG"


def test_report_bad_baseline(tmp_path, cs2_gainfiles):
    res = runner.invoke(app, ["report", str(cs2_gainfiles["cs2-pid"]), "-o", str(tmp_path), "--baseline", "nope"])
    assert res.exit_code == 2 and "nope" in res.output
    assert not any(tmp_path.iterdir())


def test_help_and_version():
    res = runner.invoke(app, ["--help"])
    assert res.exit_code == 0 and "synth" in res.output and "Exit codes" in res.output
    res = runner.invoke(app, ["--version"])
    assert res.exit_code == 0 and "dpdesign" in res.output


def test_rmax_check_prints_the_scope_of_a_backstepping_certificate():
    """A backstepping file's r_max is that of its r = 0 linearisation; rmax check says so (text
    and --json ``scope``), and says nothing of the kind for a commutating design."""
    bs, pid = GOLDEN / "cs2-backstepping.gains.yaml", GOLDEN / "cs2-pid.gains.yaml"
    res = runner.invoke(app, ["rmax", "check", str(bs)])
    assert res.exit_code == 0, res.output
    assert "UGES for any yaw rate" in res.output and "r = 0 linearisation" in res.output
    res = runner.invoke(app, ["rmax", "check", str(bs), str(pid), "--json"])
    assert res.exit_code == 0, res.output
    recs = {r["name"]: r for r in json.loads(res.stdout)}
    assert set(recs) == {"cs2-backstepping", "cs2-pid"}
    assert "UGES for any yaw rate" in recs["cs2-backstepping"]["scope"]
    assert "scope" not in recs["cs2-pid"]
    res = runner.invoke(app, ["rmax", "check", str(pid)])
    assert res.exit_code == 0 and "UGES" not in res.output
