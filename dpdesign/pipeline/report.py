"""The report from gain files and simulation folders: read, compute, write
(:mod:`dpdesign.report`), shared by ``dpdesign report`` and ``dpdesign build``."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from dpdesign.core.errors import InputError
from dpdesign.files.campaign_results import load_campaign_results
from dpdesign.files.gainfile import GainFile
from dpdesign.files.sim_results import load_simulation
from dpdesign.pipeline.inputs import read_gains
from dpdesign.report.capability import capability, criteria_from_meta
from dpdesign.report.controllers import compute_report
from dpdesign.report.document import write_report
from dpdesign.report.observers import observer_loading_rows, observer_numbers
from dpdesign.report.robustness import compute_robustness
from dpdesign.report.sampled import sampled_rows
from dpdesign.report.simulation import check_unique_scenarios, in_loop_norms


def report_to_folder(gainfiles: list[Path], out: Path, baseline: str | None, sweep: bool,
                     simulations: list[Path], progress: Callable[[str], None],
                     campaigns: list[Path] | None = None, observer_loading: str | None = None) -> list[Path]:
    """Read every gain file (observer certificates re-verified), simulation folder and campaign
    folder, compute the report's numbers and write it to ``out`` (all or nothing); the files written.
    ``observer_loading``: ``first`` or ``all``: add every observer with the first / every controller of its
    model over the controller's loading set (:func:`~dpdesign.report.observers.observer_loading_rows`, about
    10-60 s a pair); None: not."""
    gfs, obs, obs_files = [], [], []
    for p in gainfiles:
        gf = read_gains(p)
        if isinstance(gf, GainFile):
            gfs.append(gf)
        else:
            progress(f"report: {p}: observer (certificate re-verified)")
            obs.append(observer_numbers(gf))
            obs_files.append(gf)
    sims = [load_simulation(d) for d in simulations]
    camps = []
    for d in campaigns or []:
        res = load_campaign_results(d)
        camps.append((res.name, res.meta.get("description", ""),
                      capability(list(res.rows), criteria_from_meta(res.meta))))
    if len({c[0] for c in camps}) != len(camps):
        raise InputError("--campaign", None, "campaign folders of distinct campaign names", f"{[c[0] for c in camps]}")
    check_unique_scenarios(sims)
    if baseline is not None and baseline not in [g.name for g in gfs]:
        raise InputError("--baseline", None, f"one of the design names {[g.name for g in gfs]}", f"'{baseline}'")
    data = compute_report(gfs, baseline=baseline, tf_sweep=sweep, progress=progress) if gfs else None
    in_loop = in_loop_norms(gfs, obs_files, data.baseline if data is not None else None) if gfs and obs_files else []
    robust = compute_robustness(gfs, progress, {s.name: s.rmax_deg_s for s in data.summaries} if data else None)
    loading_rows = []
    if observer_loading and gfs and obs_files:
        progress(f"report: {len(obs_files)} observer(s) over the loading sets of {len(gfs)} controller(s)")
        loading_rows = observer_loading_rows(gfs, obs_files, progress, observer_loading)
    return write_report(data, out, obs, in_loop, sims, robust, camps, sampled_rows(gfs, sims), loading_rows)


__all__ = ["report_to_folder"]
