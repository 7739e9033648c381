"""``dpdesign campaign``: read the campaign (parse), run its unfinished tasks on Dask (compute),
keep every finished task's rows on disk as it returns (write), then write results.parquet and
the capability summary (compute, write, plot).

Distribution is Dask's: a :class:`distributed.LocalCluster` of ``workers`` processes (one thread
each, BLAS limited to one thread) by default, or the cluster of an existing scheduler
(``tcp://host:port``).  Each task is submitted under a Dask key made from its inputs
(:func:`dpdesign.sim.campaign.make_tasks`); a worker that dies mid-task loses that task, which
the scheduler runs again on another worker (its allowed-failures rule); a task that raises
(not a simulation error: those are rows with status ``failed``) is reported and left unfinished.

Resumable: a run whose key is in a part file of ``DIR/parts`` is not run again, so a rerun of an
interrupted campaign runs only what is missing, and a rerun of a finished one runs nothing.
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from dpdesign.core.atomic import AtomicDirWriter
from dpdesign.core.errors import DpdesignError
from dpdesign.files.campaign_results import (
    RESULTS_FILE,
    RESULTS_SCHEMA,
    finished_rows,
    parquet_bytes,
    write_part,
)
from dpdesign.pipeline.inputs import read_campaign
from dpdesign.report.capability import Capability, capability, capability_csv, capability_png, render_capability_section
from dpdesign.sim.campaign import Campaign, make_tasks, run_points, run_task

#: BLAS/OpenMP thread variables set to 1 for the workers of a local cluster
THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


class CampaignIncomplete(DpdesignError):
    """Some tasks did not finish (their worker died too often, or they raised); rerun to finish."""

    exit_code = 3


@dataclass(frozen=True)
class CampaignOutcome:
    campaign: Campaign
    n_runs: int
    n_found: int               # runs already finished before this call
    n_tasks_run: int           # tasks run by this call
    rows: tuple[dict, ...]
    capability: Capability
    files: tuple[Path, ...]
    wall_s: float


def _local_cluster(workers: int):
    from dask.distributed import LocalCluster

    saved = {v: os.environ.get(v) for v in THREAD_VARS}
    for v in THREAD_VARS:
        os.environ[v] = "1"
    try:
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                            silence_logs=logging.ERROR)
    finally:
        for v, val in saved.items():
            if val is None:
                os.environ.pop(v, None)
            else:
                os.environ[v] = val


def _client(scheduler: str | None, workers: int):
    from dask.distributed import Client

    if scheduler:
        try:
            return Client(scheduler, timeout="10s"), None
        except (OSError, TimeoutError) as exc:
            from dpdesign.core.errors import InputError

            raise InputError("--scheduler", None, "the address of a running Dask scheduler (tcp://host:port)",
                             f"{scheduler} ({type(exc).__name__}: {exc})") from None
    cluster = _local_cluster(workers)
    return Client(cluster), cluster


def _fmt_s(s: float) -> str:
    s = max(0.0, s)
    return f"{s / 60:.1f} min" if s >= 120 else f"{s:.0f} s"


def execute(tasks, out: Path, scheduler: str | None, workers: int, progress: Callable[[str], None],
            on_done: Callable[[int], None] | None = None) -> tuple[int, list[str]]:
    """Run ``tasks`` on Dask, writing each finished task's part as it returns; the number run
    and the errors of the tasks that did not finish."""
    from dask.distributed import as_completed

    client, cluster = _client(scheduler, workers)
    errors: list[str] = []
    n_done = 0
    try:
        total_runs = sum(len(t.points) for t in tasks)
        futures = [client.submit(run_task, t, key=f"dpdesign-campaign-{t.key}", retries=0) for t in tasks]
        t0 = time.perf_counter()
        runs_done = 0
        for fut in as_completed(futures):
            try:
                res = fut.result()
            except Exception as exc:  # noqa: BLE001 - a task that raised, or a worker killed too often
                errors.append(f"{fut.key}: {type(exc).__name__}: {exc}")
                continue
            write_part(out, res.key, list(res.rows), res.series)
            n_done += 1
            runs_done += len(res.rows)
            el = time.perf_counter() - t0
            eta = el / runs_done * (total_runs - runs_done)
            progress(f"campaign: {runs_done}/{total_runs} runs ({n_done}/{len(tasks)} tasks), "
                     f"{_fmt_s(el)} elapsed, ETA {_fmt_s(eta)}")
            if on_done is not None:
                on_done(n_done)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return n_done, errors


def run_campaign(path: str | Path, out: str | Path, scheduler: str | None = None, workers: int = 2,
                 progress: Callable[[str], None] = lambda m: None,
                 on_done: Callable[[int], None] | None = None, reader=None) -> CampaignOutcome:
    """Parse the campaign, run what is not finished in ``out``, write results.parquet and the
    capability summary (capability.csv, capability.md, capability.png).  ``reader``: the
    :class:`~dpdesign.files.reader.SpecReader` that has read (or is to read) the campaign."""
    t0 = time.perf_counter()
    out = Path(out)
    c = read_campaign(path, reader)
    points = run_points(c)
    found, bad = finished_rows(out)
    for p in bad:
        progress(f"campaign: {p} is not a readable part; its runs are run again")
    todo = [p for p in points if p.key not in found]
    n_found = len(points) - len(todo)
    tasks = make_tasks(c, todo)
    progress(f"campaign {c.name}: {len(points)} runs ({len(c.designs)} designs), {n_found} already finished in "
             f"{out}, {len(todo)} to run in {len(tasks)} task(s) of <= {c.batch_size}")
    n_run, errors = (0, [])
    if tasks:
        n_run, errors = execute(tasks, out, scheduler, workers, progress, on_done)
        found, _ = finished_rows(out)
    if errors:
        missing = sum(1 for p in points if p.key not in found)
        raise CampaignIncomplete(f"{len(errors)} task(s) did not finish ({missing} runs missing; the finished "
                                 f"ones are kept in {out / 'parts'}; rerun to finish): " + "; ".join(errors[:3]))
    rows = tuple(found[p.key] for p in points)
    cap = capability(list(rows), c.criteria)
    files = write_summary(c, out, rows, cap)
    return CampaignOutcome(c, len(points), n_found, n_run, rows, cap, tuple(files), time.perf_counter() - t0)


def results_meta(c: Campaign) -> dict:
    cr = c.criteria
    return {"schema": RESULTS_SCHEMA, "campaign": c.name, "campaign_file": str(c.path), "campaign_sha256": c.sha256,
            "description": c.description, "scenario": c.scenario.name, "duration_s": c.scenario.duration_s,
            "analysis_start_s": c.scenario.analysis_start_s, "designs": [d.law.name for d in c.designs],
            "criteria": {"footprint_radius_m": cr.footprint_radius_m, "thrust_utilisation": cr.thrust_utilisation,
                         "heading_deg": cr.heading_deg, "saturated_fraction": cr.saturated_fraction,
                         "lost_offset_m": cr.lost_offset_m}}


def write_summary(c: Campaign, out: Path, rows, cap: Capability) -> list[Path]:
    """results.parquet and the capability table, section and figure, committed together."""
    data = parquet_bytes(list(rows), results_meta(c))
    png = capability_png(cap, c.name)
    md = render_capability_section(cap, c.name, "capability.png", level=1, description=c.description)
    with AtomicDirWriter(out, owner="campaign") as w:
        w.stage_bytes(out / RESULTS_FILE, data)
        w.stage_text(out / "capability.csv", capability_csv(cap))
        w.stage_text(out / "capability.md", md)
        w.stage_bytes(out / "capability.png", png)
    return [out / RESULTS_FILE, out / "capability.csv", out / "capability.md", out / "capability.png"]


__all__ = ["CampaignIncomplete", "CampaignOutcome", "run_campaign", "write_summary"]
