"""Benchmark: what the constrained thrust allocation costs the simulator.  The same batch of
sv-head-seas-like runs of the full-scale supply vessel (``specs/vessels/supply-vessel-truth.yaml``,
five thrusters) once with ``allocation: ideal`` (the demand is the force, no devices) and once with
the real thrusters (:class:`~dpdesign.sim.thrust_actuation.ThrustLevelActuation`: the per-step QP
of :mod:`dpdesign.allocation.thrust_level` and the plant-side devices of
:mod:`dpdesign.sim.devices`), at B = 64 and B = 256 members (:func:`dpdesign.sim.batch.simulate_batch`),
and the single run (B = 1, :func:`dpdesign.sim.loop.simulate`) on sv-head-seas shortened to 300 s;
with ``--campaign``, also the shipped capability campaign's intact case
(``specs/campaigns/sv-capability.yaml`` without its failure cases: 84 runs of 900 s in Beaufort
3-9 from 12 directions, one batch, :func:`dpdesign.sim.campaign.run_task`), the high sea states
where pods saturate and their rate windows cross interaction sectors.
Prints wall time, the real-time factor per core (simulated seconds of all members per wall
second) and the ratio real / ideal; the two variants of each size are run back to back
(interleaved), so that the ratio is measured under the same load.  Target: ratio <= 2 for the
batches.  BLAS limited to one thread.

Usage: .venv/bin/python benchmarks/bench_sim_allocation.py [--duration 120] [--sizes 64,256]
       [--single 300] [--repeat 1] [--campaign]
"""

from __future__ import annotations

import os

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_v] = "1"

import argparse
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

from dpdesign.files.campaign_spec import load_campaign
from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.scenario_spec import load_scenario
from dpdesign.sim.batch import BatchMember, simulate_batch
from dpdesign.sim.campaign import make_tasks, run_points, run_task
from dpdesign.sim.loop import simulate
from dpdesign.sim.scenario import AllocationConfig


def members(scn, B: int, seed: int) -> list[BatchMember]:
    """B members of a head-seas campaign: seed, H_s in [1.5, 3.5] m, wave direction within
    +-30 deg of the bow."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(B):
        sea = replace(scn.waves.sea, Hs_m=float(rng.uniform(1.5, 3.5)),
                      direction_rad=float(np.deg2rad(rng.uniform(-30.0, 30.0))))
        out.append(BatchMember(replace(scn, waves=replace(scn.waves, sea=sea)), i))
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=120.0)
    ap.add_argument("--sizes", default="64,256")
    ap.add_argument("--single", type=float, default=300.0, help="single-run duration, s (0: skip)")
    ap.add_argument("--repeat", type=int, default=1, help="measurements per variant (the best is kept)")
    ap.add_argument("--design", type=Path, default=ROOT / "tests/golden/sv-lmi-hinf-rmax.gains.yaml")
    ap.add_argument("--campaign", action="store_true",
                    help="also the shipped capability campaign's intact case (84 runs of 900 s; about a minute)")
    a = ap.parse_args(argv)
    base = load_scenario(ROOT / "specs/scenarios/sv-head-seas.yaml")
    law = load_gain_file(a.design)
    ideal_alloc = AllocationConfig(kind="ideal")
    print(f"scenario {base.name} (vessel {base.vessel.name}, {len(base.vessel.thrusters)} thrusters), design "
          f"{law.name}, step {base.step_s:g} s; one BLAS thread; load average at start "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; ideal and real runs interleaved, best of {a.repeat}")
    print(f"{'run':<26} {'members':>7} {'sim s':>6} {'ideal wall s':>12} {'RTF/core':>9} "
          f"{'real wall s':>11} {'RTF/core':>9} {'real/ideal':>10}")

    def row(label, B, dur, run_ideal, run_real):
        wi, wr = [], []
        for _ in range(a.repeat):
            t0 = time.perf_counter()
            run_ideal()
            wi.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            info = run_real()
            wr.append(time.perf_counter() - t0)
        ti, tr = min(wi), min(wr)
        print(f"{label:<26} {B:7d} {dur:6.0f} {ti:12.2f} {B * dur / ti:9.0f} {tr:11.2f} {B * dur / tr:9.0f} "
              f"{tr / ti:9.2f}x  {info}")
        return tr / ti

    if a.single > 0:
        scn = replace(base, duration_s=a.single, analysis_start_s=min(base.analysis_start_s, a.single / 3))
        scn_i = replace(scn, allocation=ideal_alloc)

        def real1():
            r = simulate(scn, law, seed=0)
            return f"(allocation {r.meta['allocation']})"

        row("single run (loop.py)", 1, a.single, lambda: simulate(scn_i, law, seed=0), real1)
    scn = replace(base, duration_s=a.duration, analysis_start_s=min(base.analysis_start_s, a.duration / 3))
    scn_i = replace(scn, allocation=ideal_alloc)
    t0 = time.perf_counter()      # the batched path's compiled kernels (qp_kernel): compiled or loaded first
    simulate_batch(members(replace(scn, duration_s=2.0, analysis_start_s=0.5), 2, 1), law)
    print(f"batched allocation's first run (compiling its kernels, or loading them from numba's cache): "
          f"{time.perf_counter() - t0:.2f} s, not in the times below")
    worst = 0.0
    for B in (int(x) for x in a.sizes.split(",")):
        mem_r, mem_i = members(scn, B, 7), members(scn_i, B, 7)

        def real():
            res = simulate_batch(mem_r, law)  # noqa: B023 - run at once
            ok = [r for r in res.runs if r.capability is not None]
            util = max((r.capability.util_peak for r in ok), default=float("nan"))
            return f"(runs OK {len(ok)}/{B}, peak thrust utilisation {util:.2f})"  # noqa: B023 - run at once

        worst = max(worst, row(f"batch B = {B}", B, a.duration, lambda: simulate_batch(mem_i, law), real))  # noqa: B023 - run at once
    if a.campaign:
        camp = load_campaign(ROOT / "specs/campaigns/sv-capability.yaml")
        camp = replace(camp, axes=replace(camp.axes, failures=None))
        camp_i = replace(camp, scenario=replace(camp.scenario, allocation=ideal_alloc))
        tasks_r, tasks_i = (make_tasks(c, run_points(c)) for c in (camp, camp_i))
        if len(tasks_r) != 1 or len(tasks_i) != 1:
            raise SystemExit(f"expected one task per variant, got {len(tasks_r)} and {len(tasks_i)}")
        nr = len(tasks_r[0].points)

        def real_c():
            res = run_task(tasks_r[0])
            st = [r["status"] for r in res.rows]
            return f"(runs {', '.join(f'{k} {st.count(k)}' for k in sorted(set(st)))})"

        worst = max(worst, row("capability campaign, intact", nr, camp.scenario.duration_s,
                               lambda: run_task(tasks_i[0]), real_c))
    print(f"largest batch ratio real/ideal: {worst:.2f}x (target <= 2)")


if __name__ == "__main__":
    main()
