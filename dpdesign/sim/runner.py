"""The run matrix of ``dpdesign simulate``: designs x allocation variants x seeds, run in
parallel worker processes (multiprocessing, one run per task; each run is seeded, so the
result does not depend on the number of workers).  A task carries the parsed scenario and
control law, so nothing is read from disk in a worker."""

from __future__ import annotations

import multiprocessing as mp
import os
from dataclasses import dataclass
from typing import Callable

from dpdesign.control.law import ControlLaw
from dpdesign.sim.loop import SimResult, check_gains_match, simulate
from dpdesign.sim.scenario import Scenario


@dataclass(frozen=True)
class RunTask:
    scenario: Scenario
    law: ControlLaw
    seed: int
    alpha_max_deg: float | None


def run_matrix(scn: Scenario, laws: list[ControlLaw], seeds: int) -> list[RunTask]:
    """Check that every law was designed for the scenario's vessel, then list the runs."""
    for law in laws:
        check_gains_match(scn, law)
    return [RunTask(scn, law, s, a) for law in laws for a in scn.allocation.alpha_max_deg for s in range(seeds)]


def run_one(task: RunTask) -> SimResult:
    return simulate(task.scenario, task.law, task.seed, task.alpha_max_deg)


#: BLAS/OpenMP thread variables set to 1 for the worker processes
_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def run_all(tasks: list[RunTask], workers: int, done: Callable[[int, int, SimResult], None] | None = None) -> list[SimResult]:
    """Run ``tasks`` on ``workers`` processes (1: in this process); results in task order."""
    out: list[SimResult | None] = [None] * len(tasks)
    if workers <= 1 or len(tasks) == 1:
        for i, t in enumerate(tasks):
            out[i] = run_one(t)
            if done:
                done(i + 1, len(tasks), out[i])
        return out  # type: ignore[return-value]
    # one BLAS thread per worker: the runs are independent, oversubscription only slows them.
    # The variables are set while the workers are spawned (they inherit them) and restored
    # afterwards, so this process's environment is left as it was.
    saved = {var: os.environ.get(var) for var in _THREAD_VARS}
    for var in _THREAD_VARS:
        os.environ.setdefault(var, "1")
    try:
        ctx = mp.get_context("spawn")
        with ctx.Pool(min(workers, len(tasks))) as pool:
            for n, (i, res) in enumerate(pool.imap_unordered(_indexed, list(enumerate(tasks))), start=1):
                out[i] = res
                if done:
                    done(n, len(tasks), res)
    finally:
        for var, val in saved.items():
            if val is None:
                os.environ.pop(var, None)
            else:
                os.environ[var] = val
    return out  # type: ignore[return-value]



def _indexed(item: tuple[int, RunTask]) -> tuple[int, SimResult]:
    i, t = item
    return i, run_one(t)
