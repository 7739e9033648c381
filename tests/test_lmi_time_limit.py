"""The user's time budget of the LMI synthesis and its progress lines (issue 14): a budget that runs
out is its own outcome -- :class:`SynthesisOutcome.TIME_LIMIT` with the best certified point, or
TimeLimitError (exit 5) without one -- never a success nor an infeasibility nor numerical trouble.
No timed assertions: the budget is either far below one solve, or its end is simulated by counting
solver calls (the check that runs before each call)."""

import pytest
import yaml
from typer.testing import CliRunner

from dpdesign.cli import app
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import random_unstable_plant
from dpdesign.control.lmi.regions import half_plane, min_damping
from dpdesign.control.lmi.synthesis import BudgetExhausted, LmiSynthesiser, SynthesisOutcome
from dpdesign.core import progress
from dpdesign.core.errors import InfeasibleError, NumericalError, TimeLimitError

REGION = (min_damping(0.5), half_plane(0.5))


def test_tiny_budget_ends_with_the_time_limit_error_not_numerical_nor_infeasible():
    p = random_unstable_plant(16, 0)
    syn = LmiSynthesiser(p, DesignGoals("hinf", region=REGION, time_limit_s=1e-3))
    with pytest.raises(TimeLimitError) as exc:
        syn.solve()
    err = exc.value
    assert err.exit_code == 5 and not isinstance(err, (NumericalError, InfeasibleError))
    assert "time limit of 0.001 s reached" in err.message and "before any design was certified" in err.message
    assert err.best is None


def test_budget_end_keeps_the_best_certified_point(monkeypatch):
    """The budget ends after the first certified level of the fixed-level search (the 3rd solver call);
    the result is that point, marked TIME_LIMIT, its bound re-checked like any result; without a
    budget the same synthesis finishes at a level no higher."""
    p = random_unstable_plant(8, 0)
    goals = DesignGoals("hinf", region=REGION)
    full = LmiSynthesiser(p, goals).solve()
    assert full.outcome is SynthesisOutcome.COMPLETE and full.gain_bound is not None   # the level search ran

    calls = {"n": 0}

    def time_left(self):
        calls["n"] += 1
        if calls["n"] > 2:
            raise BudgetExhausted()
        return 1e6

    lines = []
    monkeypatch.setattr(LmiSynthesiser, "time_left", time_left)
    progress.set_sink(lines.append)
    try:
        syn = LmiSynthesiser(p, goals, time_limit_s=1e6)
        res = syn.solve()
    finally:
        progress.set_sink(None)
    assert res.outcome is SynthesisOutcome.TIME_LIMIT
    assert res.gain_bound.end == "time-limit"
    assert res.certificate.ok and all(c.ok for c in res.lmi_checks.values())
    assert res.certificate.hinf_achieved <= res.hinf_bound
    assert res.hinf_bound >= full.hinf_bound * (1 - 1e-6)
    assert len(res.attempts) == 2
    # one progress line per solver call and per bisection step, then the end of the budget
    assert lines[0].startswith("lmi: solve 1: CLARABEL direct")
    assert any(ln.startswith("lmi: level search step 1: hinf level") and "certified" in ln for ln in lines)
    assert "time limit" in lines[-1] and "best certified hinf level" in lines[-1]


def _lti_spec(tmp_path, extra_design=None):
    p = random_unstable_plant(16, 0)
    doc = {"kind": "lti-plant", "name": "big16", "A": p.A.tolist(), "B_w": p.B_w.tolist(), "B_u": p.B_u.tolist(),
           "C_z": p.C_z.tolist(), "D_zu": p.D_zu.tolist(),
           "design": {"objective": "hinf", "region": [{"type": "sector", "min_damping": 0.5},
                                                       {"type": "half-plane", "decay_rate_rad_s": 0.5}],
                      **(extra_design or {})}}
    path = tmp_path / "big16.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def test_cli_time_limit_exit_5_message_and_progress(tmp_path):
    spec = _lti_spec(tmp_path)
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["synth", str(spec), "-o", str(out), "--time-limit", "0.001"])
    assert res.exit_code == 5, res.output
    assert "error:" in res.output and "time limit of 0.001 s reached" in res.output
    assert not out.exists() or not any(out.iterdir())
    # a budget that lets the first solver call start (it gets the time left as its own limit): its
    # progress line is printed, and not with -q; the outcome is the time limit or, on a very fast
    # machine, the finished design -- never anything else
    loud = CliRunner().invoke(app, ["synth", str(spec), "-o", str(out), "--time-limit", "0.5"])
    assert loud.exit_code in (0, 5), loud.output
    assert "lmi: solve 1: CLARABEL direct" in loud.output and " s so far" in loud.output
    quiet = CliRunner().invoke(app, ["-q", "synth", str(spec), "-o", str(tmp_path / "q"), "--time-limit", "0.5"])
    assert quiet.exit_code in (0, 5) and "lmi: solve" not in quiet.output


def test_spec_time_limit_key_is_read_and_the_cli_overrides_it(tmp_path):
    from dpdesign.files.specs import read_spec

    spec = _lti_spec(tmp_path, {"time_limit_s": 0.001})
    assert read_spec(spec).goals.time_limit_s == pytest.approx(1e-3)
    res = CliRunner().invoke(app, ["-q", "synth", str(spec), "-o", str(tmp_path / "o")])
    assert res.exit_code == 5 and "time limit of 0.001 s" in res.output
    bad = _lti_spec(tmp_path, {"time_limit_s": -1})
    res = CliRunner().invoke(app, ["-q", "synth", str(bad), "-o", str(tmp_path / "o")])
    assert res.exit_code == 2 and "design.time_limit_s" in res.output


def test_help_documents_the_option():
    res = CliRunner().invoke(app, ["synth", "--help"])
    assert "--time-limit" in res.output and "exit 5" in res.output
