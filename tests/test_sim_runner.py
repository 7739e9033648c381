"""Worker processes of ``dpdesign simulate`` (dpdesign/sim/runner.py): errors cross the process
boundary intact, a dead worker or a run over its time ends the call with a clear error, and
nothing hangs."""

import os
import pickle
import time
from dataclasses import replace
from pathlib import Path

import pytest

from dpdesign.core.errors import GainFileError, InfeasibleError, SpecError
from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.scenario_spec import load_scenario
from dpdesign.sim.runner import RunTimeoutError, WorkerError, run_all, run_matrix

ROOT = Path(__file__).resolve().parents[1]
SWAY = ROOT / "specs/scenarios/cs2-sway-step.yaml"
PD = ROOT / "specs/scenarios/gains/cs2-sway-step-pd.gains.yaml"


class _ExitWhenUnpickled:
    """Unpickled in a worker, ends that process at once (a stand-in for a worker killed by the
    operating system, e.g. out of memory)."""

    def __reduce__(self):
        return os._exit, (9,)


@pytest.fixture(scope="module")
def short_tasks():
    scn = load_scenario(SWAY)
    scn = replace(scn, duration_s=1.0, allocation=replace(scn.allocation, alpha_max_deg=(0.0,)))
    return run_matrix(scn, [load_gain_file(PD)], seeds=2)


def test_errors_are_picklable_with_their_attributes():
    e = pickle.loads(pickle.dumps(SpecError("f.yaml", "a.b", "x", "y")))
    assert (type(e), e.file, e.key, e.expected, e.found, e.exit_code) == (SpecError, "f.yaml", "a.b", "x", "y", 2)
    assert e.message == "f.yaml: at 'a.b': expected x; found y"
    g = pickle.loads(pickle.dumps(GainFileError("g.yaml", None, "x")))
    assert isinstance(g, GainFileError) and g.found is None
    i = InfeasibleError("no design")
    i.diagnosis = {"conflicts": [["rmax"]]}
    assert pickle.loads(pickle.dumps(i)).diagnosis == {"conflicts": [["rmax"]]}


def test_a_dead_worker_ends_the_call_with_a_clear_error(short_tasks):
    tasks = [short_tasks[0], replace(short_tasks[1], timeout_s=_ExitWhenUnpickled())]
    t0 = time.perf_counter()
    with pytest.raises(WorkerError, match="worker process died") as e:
        run_all(tasks, workers=2)
    assert e.value.exit_code == 3 and time.perf_counter() - t0 < 60


def test_a_run_over_its_time_is_stopped_in_the_worker(short_tasks):
    tasks = [replace(t, timeout_s=1e-9) for t in short_tasks]
    with pytest.raises(RunTimeoutError, match="stopped after") as e:
        run_all(tasks, workers=2)
    assert e.value.exit_code == 3
    # the same runs without a time limit complete, in task order, on either path
    res = run_all(short_tasks, workers=2)
    assert [r.seed for r in res] == [0, 1] and res[0].t[-1] == pytest.approx(1.0)
