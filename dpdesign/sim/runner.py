"""The run matrix of ``dpdesign simulate``: designs x allocation variants x seeds, run in
parallel worker processes (multiprocessing, one run per task; each run is seeded, so the
result does not depend on the number of workers).  A task carries the parsed scenario and
control law, so nothing is read from disk in a worker."""

from __future__ import annotations

import multiprocessing as mp
import os
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass

from dpdesign.control.law import ControlLaw
from dpdesign.core.errors import DpdesignError
from dpdesign.sim.loop import SimResult, check_gains_match, simulate
from dpdesign.sim.scenario import Scenario


@dataclass(frozen=True)
class RunTask:
    scenario: Scenario
    law: ControlLaw
    seed: int
    alpha_max_deg: float | None
    timeout_s: float | None = None


class WorkerError(DpdesignError):
    """A worker process died (killed, out of memory) before its run ended."""

    exit_code = 3


class RunTimeoutError(DpdesignError):
    """A run took longer than the time it was given."""

    exit_code = 3


def run_matrix(scn: Scenario, laws: list[ControlLaw], seeds: int, timeout_s: float | None = None) -> list[RunTask]:
    """Check that every law was designed for the scenario's vessel, then list the runs."""
    for law in laws:
        check_gains_match(scn, law)
    return [RunTask(scn, law, s, a, timeout_s) for law in laws for a in scn.allocation.alpha_max_deg
            for s in range(seeds)]


def run_one(task: RunTask) -> SimResult:
    """One run; with ``task.timeout_s`` a run still going after that many seconds of wall time
    is stopped with :class:`RunTimeoutError`."""
    progress = None
    if task.timeout_s is not None:
        deadline = time.monotonic() + task.timeout_s

        def progress(fraction: float) -> None:
            if time.monotonic() > deadline:
                raise RunTimeoutError(f"run {_label(task)} stopped after {task.timeout_s:g} s of wall time "
                                      f"({100 * fraction:.0f} % simulated); nothing was written")
    return simulate(task.scenario, task.law, task.seed, task.alpha_max_deg, progress=progress)


def _label(task: RunTask) -> str:
    a = "" if task.alpha_max_deg is None else f"-a{task.alpha_max_deg:g}"
    return f"{task.law.name}{a}-s{task.seed}"


#: BLAS/OpenMP thread variables set to 1 for the worker processes
THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def run_all(tasks: list[RunTask], workers: int,
            done: Callable[[int, int, SimResult], None] | None = None) -> list[SimResult]:
    """Run ``tasks`` on ``workers`` processes (1: in this process); results in task order.

    An error in a run (a dpdesign error or a diverged run) ends the whole call with that error;
    a worker process that dies (killed, out of memory) with :class:`WorkerError`; runs not yet
    started are cancelled."""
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
    saved = {var: os.environ.get(var) for var in THREAD_VARS}
    for var in THREAD_VARS:
        os.environ.setdefault(var, "1")
    pool = ProcessPoolExecutor(max_workers=min(workers, len(tasks)), mp_context=mp.get_context("spawn"))
    try:
        futures = {pool.submit(run_one, t): i for i, t in enumerate(tasks)}
    finally:
        for var, val in saved.items():
            if val is None:
                os.environ.pop(var, None)
            else:
                os.environ[var] = val
    try:
        for n, fut in enumerate(as_completed(futures), start=1):
            i = futures[fut]
            try:
                out[i] = fut.result()
            except BrokenProcessPool:
                raise WorkerError(f"a worker process died while running {_label(tasks[i])} (killed, or out of "
                                  "memory); nothing was written") from None
            if done:
                done(n, len(tasks), out[i])
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
    return out  # type: ignore[return-value]
