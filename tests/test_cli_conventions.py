"""CLI conventions: boolean flags show no value placeholder, help wraps to the terminal, global
options work before or after the subcommand."""

from __future__ import annotations

import subprocess
import sys

import click
import pytest
import typer
from shipped import ROOT, nominal_spec
from typer.testing import CliRunner

from dpdesign.cli import app, hoist_global_options


def _commands():
    root = typer.main.get_command(app)
    out = [()]
    for name, cmd in root.commands.items():
        out.append((name,))
        if isinstance(cmd, click.Group):
            out += [(name, sub) for sub in cmd.commands]
    return out


@pytest.mark.parametrize("path", _commands(), ids=lambda p: " ".join(p) or "dpdesign")
def test_help_has_no_value_placeholder_on_flags_and_wraps_at_80(path):
    res = CliRunner().invoke(app, [*path, "--help"], env={"COLUMNS": "80"}, terminal_width=80)
    assert res.exit_code == 0, res.output
    assert "<bool>" not in res.output and "BOOLEAN" not in res.output
    assert max(len(line) for line in res.output.splitlines()) <= 80
    # every boolean option of the command is shown as a bare flag
    cmd = typer.main.get_command(app)
    for p in path:
        cmd = cmd.commands[p]
    for opt in cmd.params:
        if isinstance(opt, click.Option) and opt.is_flag:
            line = next(ln for ln in res.output.splitlines() if opt.opts[-1] in ln)
            assert line.split(opt.opts[-1])[1][:1] in ("", " ", ","), line


def test_global_options_are_moved_before_the_subcommand():
    assert hoist_global_options(["synth", "a.yaml", "-o", "d", "-q", "--traceback"]) == \
        ["-q", "--traceback", "synth", "a.yaml", "-o", "d"]
    assert hoist_global_options(["-q", "report", "x"]) == ["-q", "report", "x"]
    assert hoist_global_options(["new", "vessel", "v", "--", "-q"]) == ["new", "vessel", "v", "--", "-q"]


def test_quiet_after_the_subcommand_silences_progress(tmp_path):
    spec = nominal_spec(ROOT / "specs" / "controllers" / "cs2-pid.yaml", tmp_path / "specs")   # quick: no loading set
    cmd = [sys.executable, "-m", "dpdesign", "synth", str(spec), "-o"]
    loud = subprocess.run(cmd + [str(tmp_path / "a")], capture_output=True, text=True, cwd=ROOT)
    quiet = subprocess.run(cmd + [str(tmp_path / "b"), "-q"], capture_output=True, text=True, cwd=ROOT)
    assert loud.returncode == quiet.returncode == 0, loud.stderr + quiet.stderr
    assert "synth: cs2-pid: r_max" in loud.stderr and quiet.stderr == ""
    assert (tmp_path / "a" / "cs2-pid.gains.yaml").read_bytes() == (tmp_path / "b" / "cs2-pid.gains.yaml").read_bytes()
