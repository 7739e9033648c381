"""Benchmark of the batched simulator (issue 13): campaign throughput in simulated seconds per
wall second on one core, at batch sizes B = 1, 16, 64, 256, against the single-run simulator
(:func:`dpdesign.sim.loop.simulate`) measured in the same run (the machine may be shared:
compare the ratios, not the absolute numbers).

    python benchmarks/bench_campaign.py [--duration S] [--sizes 1,16,64,256] [--design GAINFILE]

The scenario is specs/scenarios/cs2-head-seas.yaml (observer in the loop, thrust allocation,
rate-limited thrusters) shortened to ``--duration`` seconds (default 600); the members of a
batch differ in seed, wave direction and H_s as in a capability campaign.  BLAS is limited to
one thread before numpy is imported.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.scenario_spec import load_scenario
from dpdesign.sim.batch import BatchMember, simulate_batch
from dpdesign.sim.loop import simulate


def members(scn, B: int, rng: np.random.Generator) -> list[BatchMember]:
    out = []
    for i in range(B):
        sea = replace(scn.waves.sea, Hs_m=float(rng.uniform(0.01, 0.04)),
                      direction_rad=float(np.deg2rad(rng.choice(np.arange(0, 360, 30)))))
        out.append(BatchMember(replace(scn, waves=replace(scn.waves, sea=sea)), i))
    return out


def main(argv: list[str]) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=600.0)
    ap.add_argument("--sizes", default="1,16,64,256")
    ap.add_argument("--design", type=Path, default=ROOT / "tests/golden/cs2-afb-high.gains.yaml")
    a = ap.parse_args(argv)
    scn = load_scenario(ROOT / "specs/scenarios/cs2-head-seas.yaml")
    scn = replace(scn, duration_s=a.duration, analysis_start_s=min(scn.analysis_start_s, a.duration / 3))
    law = load_gain_file(a.design)
    rng = np.random.default_rng(13)
    print(f"scenario {scn.name} shortened to {a.duration:g} s ({scn.n_steps} steps of {scn.step_s:g} s), "
          f"design {law.name}, one BLAS thread")
    t0 = time.perf_counter()
    simulate(scn, law, seed=0)
    single = a.duration / (time.perf_counter() - t0)
    print(f"{'simulator':<22} {'runs':>5} {'wall s':>8} {'sim s / wall s':>15} {'vs single':>10}")
    print(f"{'single run (loop.py)':<22} {1:5d} {a.duration / single:8.2f} {single:15.0f} {1.0:9.2f}x")
    best = 0.0
    for B in (int(x) for x in a.sizes.split(",")):
        mem = members(scn, B, rng)
        t0 = time.perf_counter()
        res = simulate_batch(mem, law)
        wall = time.perf_counter() - t0
        thr = B * a.duration / wall
        best = max(best, thr)
        print(f"{'batch B = ' + str(B):<22} {B:5d} {wall:8.2f} {thr:15.0f} {thr / single:9.2f}x"
              f"   (single-demand allocations: {res.meta['single_allocations']})")
    print(f"best: {best:.0f}x real time per core (target >= 5000x)")


if __name__ == "__main__":
    main(sys.argv[1:])
