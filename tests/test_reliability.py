"""Hostile input, broken disks and killed processes (docs/reliability.md): each example is
refused with exit 2 (or 4 for a proven infeasibility) and a message naming the file and key,
nothing is written outside ``-o``, no file dpdesign did not write is removed, no temporary
file is left behind, and output permissions follow the umask."""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import yaml
from shipped import GOLDEN, PD, PID, ROOT, SPECS, SWAY, VESSEL, nominal_spec
from typer.testing import CliRunner

from dpdesign.cli import app
from dpdesign.core import atomic
from dpdesign.core.atomic import TMP_PREFIX, AtomicDirWriter, write_text_atomic

runner = CliRunner()


def run(*args) -> tuple[int, str]:
    res = runner.invoke(app, ["-q", *map(str, args)])
    assert "Traceback" not in res.output and "internal error" not in res.output, res.output
    return res.exit_code, res.output


def leftovers(folder: Path) -> list[Path]:
    return [p for p in folder.rglob("*") if p.name.startswith(TMP_PREFIX)]


def pid_spec(tmp_path: Path, text: str | None = None, **edit) -> Path:
    """A copy of cs2-pid.yaml (vessel path absolute), edited, or the given text."""
    d = yaml.safe_load(PID.read_text())
    d["vessel"] = str(VESSEL)
    d.update(edit)
    p = tmp_path / "spec.yaml"
    p.write_text(text if text is not None else yaml.safe_dump(d))
    return p


# -- silent acceptance ----------------------------------------------------------------------
def test_duplicate_keys_are_refused(tmp_path):
    text = PID.read_text().replace("vessel: ../vessels/cybership2.yaml", f"vessel: {VESSEL}")
    text = text.replace("  Omega_rad_s: [1.2, 0.7, 0.8]", "  Omega_rad_s: [1.2, 0.7, 0.8]\n  Omega_rad_s: [12, 7, 8]")
    code, out = run("synth", pid_spec(tmp_path, text), "-o", tmp_path / "o")
    assert code == 2 and "duplicate key 'Omega_rad_s' at line 9" in out and "every key once" in out
    v = tmp_path / "v.yaml"
    v.write_text(VESSEL.read_text() + "M: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n")
    code, out = run("allocate", "--vessel", v, "--input", tmp_path / "x.csv", "--output", tmp_path / "y.csv")
    assert code == 2 and "duplicate key 'M'" in out


@pytest.mark.parametrize("name", ["", "../../x", "a/b", "x\x01y", "nul\x00", "-dash", ".hidden", "é", "a" * 101])
def test_names_that_cannot_be_file_names_are_refused(tmp_path, name):
    code, out = run("synth", pid_spec(tmp_path, name=name), "-o", tmp_path / "o")
    assert code == 2 and "at 'name'" in out and "it becomes a file name" in out
    assert not (tmp_path / "o").exists() and sorted(p.name for p in tmp_path.iterdir()) == ["spec.yaml"]


def test_a_path_as_name_in_an_lti_plant_spec_or_a_gain_file_writes_nothing_outside(tmp_path):
    lti = {"kind": "lti-plant", "name": "../../escaped", "A": [[-1.0]], "B_w": [[1.0]], "B_u": [[1.0]],
           "C_z": [[1.0], [0.0]], "D_zu": [[0.0], [1.0]], "design": {"objective": "hinf"}}
    (tmp_path / "lti.yaml").write_text(yaml.safe_dump(lti))
    out = tmp_path / "a" / "b"
    code, msg = run("synth", tmp_path / "lti.yaml", "-o", out)
    assert code == 2 and "at 'name'" in msg
    doc = yaml.safe_load((GOLDEN / "cs2-pid.gains.yaml").read_text())
    doc["name"] = "../../escaped"
    (tmp_path / "g.yaml").write_text(yaml.safe_dump(doc))
    assert run("report", tmp_path / "g.yaml", "--no-sweep", "-o", out)[0] == 2
    assert run("simulate", SWAY, "--design", tmp_path / "g.yaml", "-o", out)[0] == 2
    assert not list(tmp_path.rglob("escaped*")) and not (tmp_path / "a").exists()


@pytest.mark.slow
def test_a_plant_beyond_the_state_limit_is_refused_before_it_is_built(tmp_path):
    """A 401-state kind: lti-plant spec (160,801 values, under the document's value limit) is
    refused by its state count (docs/reliability.md: at most 400), in well under the time one LMI
    iteration of that size would take."""
    n = 401
    row = "[" + ", ".join(["0.0"] * n) + "]"
    text = ("kind: lti-plant\nname: big\nA:\n" + "".join(f"  - {row}\n" for _ in range(n))
            + "B_w: [[1.0]]\nB_u: [[1.0]]\nC_z: [[1.0]]\nD_zu: [[1.0]]\ndesign: {objective: hinf}\n")
    (tmp_path / "big.yaml").write_text(text)
    code, msg = run("synth", tmp_path / "big.yaml", "-o", tmp_path / "o")
    assert code == 2 and "at 'A'" in msg and "at most 400 states" in msg and "401 rows" in msg, msg
    assert not (tmp_path / "o").exists()


def test_counts_must_be_whole_numbers(tmp_path):
    doc = yaml.safe_load((GOLDEN / "cs2-afb-low.gains.yaml").read_text())
    doc["acceleration_filter"]["n_a"] = 2.7
    (tmp_path / "g.yaml").write_text(yaml.safe_dump(doc))
    code, out = run("rmax", "check", tmp_path / "g.yaml")
    assert code == 2 and "acceleration_filter.n_a" in out and "whole number" in out


def _scenario(tmp_path: Path, **edit) -> Path:
    d = yaml.safe_load(SWAY.read_text())
    d["vessel"] = str(SPECS / "vessels" / "cybership2-truth.yaml")
    for key, value in edit.items():
        section, _, sub = key.partition("__")
        if sub:
            d.setdefault(section, {})[sub] = value
        else:
            d[section] = value
    p = tmp_path / "scn.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


@pytest.mark.parametrize("edit,key,fragment", [
    ({"duration_s": 0.01, "analysis_start_s": 0.0}, "duration_s", "at least two steps"),
    ({"duration_s": 1e12}, "duration_s", "at most 2000000 steps"),
    ({"analysis_start_s": 29.99, "duration_s": 30.0}, "analysis_start_s", "two steps"),
    ({"waves": {"Hs_m": 0.02, "Tp_s": 0.2}}, "timing.step_s", "Nyquist"),
    ({"wind": {"speed_m_s": 5.0, "rho_a": -1.2}}, "wind.rho_a", "positive"),
    ({"wind": {"speed_m_s": 5.0, "A_L_m2": -3.0}}, "wind.A_L_m2", "non-negative"),
    ({"sensors": {"position": {"delay_s": 1e9}}}, "sensors.position.delay_s", "<="),
])
def test_scenario_values_outside_their_range_are_refused(tmp_path, edit, key, fragment):
    code, out = run("simulate", _scenario(tmp_path, **edit), "--design", PD, "-o", tmp_path / "o")
    assert code == 2 and f"at '{key}'" in out and fragment in out, out
    assert not (tmp_path / "o").exists()


def test_a_gain_file_damping_that_is_not_passive_is_refused_as_in_a_vessel_spec(tmp_path):
    doc = yaml.safe_load((GOLDEN / "cs2-pid.gains.yaml").read_text())
    doc["vessel"]["D"] = [[-1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]]
    (tmp_path / "g.yaml").write_text(yaml.safe_dump(doc))
    code, out = run("rmax", "check", tmp_path / "g.yaml")
    assert code == 2 and "vessel.D" in out and "positive semidefinite" in out


def test_lti_plant_gain_files(tmp_path):
    """rmax check reads one (its plant's S_T, a limit given on the command line); report and
    simulate, which need a DP design, refuse it naming its kind."""
    lti = {"kind": "lti-plant", "name": "rot", "A": [[0.0, 1.0], [-1.0, -1.0]], "B_w": [[0.0], [1.0]],
           "B_u": [[0.0], [1.0]], "C_z": [[1.0, 0.0], [0.0, 0.0]], "D_zu": [[0.0], [1.0]],
           "S_T": [[0.0, 0.0], [0.0, 0.0]], "design": {"objective": "hinf"}}
    (tmp_path / "lti.yaml").write_text(yaml.safe_dump(lti))
    assert run("synth", tmp_path / "lti.yaml", "-o", tmp_path / "g")[0] == 0
    g = tmp_path / "g" / "rot.gains.yaml"
    code, out = run("rmax", "check", g)
    assert code == 2 and "--limit" in out
    code, out = run("rmax", "check", g, "--limit", "10")
    assert code == 0 and "OK" in out                    # S_T = 0: any rate (search cap)
    for cmd in (["report", g, "-o", tmp_path / "r"], ["simulate", SWAY, "--design", g, "-o", tmp_path / "s"]):
        code, out = run(*cmd)
        assert code == 2 and "kind: lti-plant" in out


# -- internal errors that are clear refusals ------------------------------------------------
def test_deeply_nested_yaml_and_json_are_refused(tmp_path):
    code, out = run("synth", pid_spec(tmp_path, "a: " + "[" * 100 + "]" * 100 + "\n"), "-o", tmp_path / "o")
    assert code == 2 and "nested at most 64 levels" in out
    code, out = run("synth", pid_spec(tmp_path, "a: " + "[" * 5000 + "]" * 5000 + "\n"), "-o", tmp_path / "o")
    assert code == 2 and "nest" in out            # libyaml's own limit, or this one with the Python parser
    sim = tmp_path / "sim"
    sim.mkdir()
    (sim / "metrics.json").write_text("[" * 100_000 + "]" * 100_000)
    code, out = run("report", GOLDEN / "cs2-pid.gains.yaml", "--no-sweep", "--simulation", sim, "-o", tmp_path / "r")
    assert code == 2 and "metrics.json" in out and "nested" in out


def test_an_alias_bomb_is_refused_before_it_expands(tmp_path):
    doc = (GOLDEN / "cs2-pid.gains.yaml").read_text()
    bomb = "x0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n" + "".join(
        f"x{k}: &a{k} [*a{k - 1}, *a{k - 1}, *a{k - 1}, *a{k - 1}, *a{k - 1}, *a{k - 1}, *a{k - 1}, *a{k - 1}, "
        f"*a{k - 1}, *a{k - 1}]\n" for k in range(1, 9))
    (tmp_path / "g.yaml").write_text(doc + bomb)
    code, out = run("rmax", "check", "--json", tmp_path / "g.yaml")
    assert code == 2 and "alias" in out and len(out) < 2000
    (tmp_path / "r.yaml").write_text("a: &x [1, *x]\n")
    code, out = run("rmax", "check", tmp_path / "r.yaml")
    assert code == 2 and "recursive alias" in out


def test_oversized_input_is_refused_by_size(tmp_path):
    big = tmp_path / "big.yaml"
    with big.open("w") as fh:
        fh.write("kind: lti-plant\nname: big\nA:\n")
        row = "  - [" + ", ".join(["0.5"] * 2000) + "]\n"
        for _ in range(2000):
            fh.write(row)
    code, out = run("synth", big, "-o", tmp_path / "o")
    assert code == 2 and "at most 16 MiB" in out


def test_an_overlong_csv_field_is_refused(tmp_path):
    (tmp_path / "d.csv").write_text("t,tau_surge,tau_sway,tau_yaw\n0," + "1" * 200_000 + ",0,0\n")
    code, out = run("allocate", "--vessel", VESSEL, "--input", tmp_path / "d.csv", "--output", tmp_path / "o.csv")
    assert code == 2 and "d.csv" in out and not (tmp_path / "o.csv").exists()


def test_a_malformed_golden_file_is_refused_by_name(tmp_path):
    nominal_spec(PID, tmp_path / "specs")      # on the nominal vessel: quick to synthesise
    gold = tmp_path / "gold"
    gold.mkdir()
    doc = yaml.safe_load((GOLDEN / "cs2-pid.gains.yaml").read_text())
    del doc["closed_loop"]
    (gold / "cs2-pid.gains.yaml").write_text(yaml.safe_dump(doc))
    code, out = run("regress", tmp_path / "specs", "--golden", gold)
    assert code == 2 and "cs2-pid.gains.yaml" in out and "closed_loop" in out


def _hand_tuned_observers(tmp_path: Path) -> Path:
    """The shipped observer specs without loop_design (those run a search of about a minute),
    in a folder beside a link to the vessels their paths name."""
    (tmp_path / "vessels").symlink_to(SPECS / "vessels")
    folder = tmp_path / "observers"
    folder.mkdir()
    for p in (SPECS / "observers").glob("*.yaml"):
        if "loop_design:" not in p.read_text():
            (folder / p.name).write_text(p.read_text())
    return folder


@pytest.mark.parametrize("where", ["a file", "under a file", "too long", "a dangling link", "unwritable"])
@pytest.mark.parametrize("command", ["synth", "report", "allocate", "simulate", "regress"])
def test_output_locations_that_cannot_be_written_exit_2(tmp_path, monkeypatch, where, command, shipped_gains):
    (tmp_path / "file").write_text("keep")
    (tmp_path / "adir").mkdir()
    out = {"a file": tmp_path / "file" if command != "allocate" else tmp_path / "adir",
           "under a file": tmp_path / "file" / "sub",
           "too long": tmp_path / ("x" * 300), "a dangling link": tmp_path / "link",
           "unwritable": tmp_path / "ro"}[where]
    if where == "a dangling link":
        os.symlink(tmp_path / "nowhere" / "deeper", out)
    if where == "unwritable":   # tests may run as root, who writes anywhere: refuse like the OS would
        def refuse(*a, **k):
            raise PermissionError(13, "Permission denied")
        monkeypatch.setattr(atomic.tempfile, "mkstemp", refuse)
    (tmp_path / "d.csv").write_text("t,tau_surge,tau_sway,tau_yaw\n0,0.1,0.05,0.01\n")
    args = {"synth": ["synth", PID, "-o", out],
            "report": ["report", GOLDEN / "cs2-pid.gains.yaml", "--no-sweep", "-o", out],
            "allocate": ["allocate", "--vessel", VESSEL, "--input", tmp_path / "d.csv",
                         "--output", out if where == "a file" else out / "sp.csv"],
            "simulate": ["simulate", _scenario(tmp_path, duration_s=0.5, analysis_start_s=0.0,
                                               allocation={"alpha_max_deg": [0.0]}), "--design", PD, "--no-plots",
                         "--workers", "1", "-o", out],
            "regress": ["regress", _hand_tuned_observers(tmp_path), "--golden", out, "--update",
                        "--gains", shipped_gains]}[command]
    code, msg = run(*args)
    assert code == 2, msg
    assert (tmp_path / "file").read_text() == "keep" and not leftovers(tmp_path)


@pytest.mark.parametrize("where", ["under a file", "a dangling link", "unwritable", "target is a folder"])
def test_synth_refuses_an_unusable_output_before_it_synthesises(tmp_path, monkeypatch, where):
    """The gain file's location is checked between parsing and synthesis (AtomicDirWriter.check_target):
    the synthesis never starts, and the error is the writer's (exit 2, the path named)."""
    from dpdesign.pipeline import synth as pipeline_synth

    def no_synthesis(*a, **k):
        raise AssertionError("synthesised although the output cannot be written")

    monkeypatch.setattr(pipeline_synth, "synthesise", no_synthesis)
    (tmp_path / "file").write_text("keep")
    out = {"under a file": tmp_path / "file" / "sub", "a dangling link": tmp_path / "link",
           "unwritable": tmp_path / "ro", "target is a folder": tmp_path / "gains"}[where]
    if where == "a dangling link":
        os.symlink(tmp_path / "nowhere" / "deeper", out)
    if where == "unwritable":
        def refuse(*a, **k):
            raise PermissionError(13, "Permission denied")
        monkeypatch.setattr(atomic.tempfile, "mkstemp", refuse)
    if where == "target is a folder":
        (out / "cs2-pid.gains.yaml").mkdir(parents=True)
    code, msg = run("synth", PID, "-o", out)
    assert code == 2 and str(out) in msg, msg
    assert {"target is a folder": "a folder", "under a file": "is a file", "a dangling link": "dangling",
            "unwritable": "Permission denied"}[where] in msg
    assert (tmp_path / "file").read_text() == "keep" and not leftovers(tmp_path)


def test_the_output_check_leaves_no_folder_behind(tmp_path):
    """check_target makes the missing folders to probe them and removes them again: a synthesis that
    then fails (here: proven infeasible, exit 4) leaves no empty output folder."""
    w = AtomicDirWriter(tmp_path / "a" / "b")
    w.check_target(tmp_path / "a" / "b" / "c" / "x.yaml")
    assert list(tmp_path.iterdir()) == []
    (tmp_path / "keep").mkdir()
    AtomicDirWriter(tmp_path / "keep").check_target(tmp_path / "keep" / "x.yaml")
    assert [p.name for p in tmp_path.iterdir()] == ["keep"] and list((tmp_path / "keep").iterdir()) == []
    with pytest.raises(atomic.OutputError, match="outside"):
        AtomicDirWriter(tmp_path / "keep").check_target(tmp_path / "elsewhere.yaml")


# -- atomicity, leftovers, permissions --------------------------------------------------------
def test_a_failed_commit_restores_the_folder(tmp_path, monkeypatch):
    """The second of three renames fails: the first file's old content is back, the other
    files are as before, no temporary file is left."""
    (tmp_path / "a.txt").write_text("old a")
    (tmp_path / "c.txt").write_text("old c")
    real, calls = os.replace, []

    def flaky(src, dst):
        calls.append(dst)
        if str(dst).endswith("b.txt"):
            raise OSError(28, "No space left on device")
        return real(src, dst)

    monkeypatch.setattr(atomic.os, "replace", flaky)
    w = AtomicDirWriter(tmp_path)
    for n in "abc":
        w.stage_text(tmp_path / f"{n}.txt", f"new {n}")
    with pytest.raises(atomic.OutputError, match="No space left"):
        w.commit()
    assert (tmp_path / "a.txt").read_text() == "old a" and (tmp_path / "c.txt").read_text() == "old c"
    assert not (tmp_path / "b.txt").exists() and not leftovers(tmp_path)
    assert any(str(d).endswith("a.txt") for d in calls)    # the first file had been replaced, then restored


def test_a_target_that_is_a_folder_writes_nothing(tmp_path):
    out = tmp_path / "gains"
    (out / "cs2-pid.gains.yaml").mkdir(parents=True)
    # the observer (quick) is synthesised, then the PID's target refused: neither file is written
    code, msg = run("synth", SPECS / "observers" / "cs2-imu-dp.yaml", PID, "-o", out)
    assert code == 2 and "a folder" in msg
    assert sorted(p.name for p in out.iterdir()) == ["cs2-pid.gains.yaml"] and not leftovers(tmp_path)


def test_files_of_a_killed_writer_are_removed_by_the_next_one(tmp_path):
    """A process killed with SIGKILL while staging leaves its temporary file; the next writer
    into that folder removes it (the pid in its name no longer runs) and leaves others alone."""
    script = textwrap.dedent(f"""
        import os, signal
        from dpdesign.core.atomic import AtomicDirWriter
        w = AtomicDirWriter({str(tmp_path)!r})
        w.stage_text({str(tmp_path / "runs" / "x.csv")!r}, "partial")
        os.kill(os.getpid(), signal.SIGKILL)
    """)
    proc = subprocess.run([sys.executable, "-c", script], cwd=ROOT)
    assert proc.returncode == -signal.SIGKILL
    left = leftovers(tmp_path)
    assert len(left) == 1 and left[0].parent == tmp_path / "runs"
    live = tmp_path / "runs" / f"{TMP_PREFIX}{os.getpid()}-mine.part"   # this (running) process's
    live.write_text("in use")
    with AtomicDirWriter(tmp_path) as w:
        w.stage_text(tmp_path / "runs" / "y.csv", "done")
    assert leftovers(tmp_path) == [live] and (tmp_path / "runs" / "y.csv").read_text() == "done"


@pytest.mark.parametrize("umask,mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_output_permissions_follow_the_umask(tmp_path, umask, mode):
    old = os.umask(umask)
    try:
        target = tmp_path / "g.yaml"
        target.write_text("old")
        os.chmod(target, 0o600 if mode != 0o600 else 0o644)
        write_text_atomic(target, "new")
        assert stat.S_IMODE(target.stat().st_mode) == mode
        write_text_atomic(tmp_path / "fresh.yaml", "x")
        assert stat.S_IMODE((tmp_path / "fresh.yaml").stat().st_mode) == mode
    finally:
        os.umask(old)


def test_a_report_rerun_removes_only_its_own_stale_files(tmp_path, cs2_gainfiles):
    out = tmp_path / "rep"
    out.mkdir()
    (out / "notes.md").write_text("mine")
    pid = cs2_gainfiles["cs2-pid"]      # without a loading set: no robust section to recompute
    assert run("report", pid, GOLDEN / "cs2-imu.gains.yaml", "--no-sweep", "-o", out)[0] == 0
    assert (out / "observer_cs2-imu_fig44.png").exists()
    assert run("report", pid, "--no-sweep", "-o", out)[0] == 0
    assert not (out / "observer_cs2-imu_fig44.png").exists() and (out / "notes.md").read_text() == "mine"
    assert (out / "report.md").exists() and not leftovers(out)
