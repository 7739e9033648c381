"""Benchmark of the bundled simulator (issue 6): the 30-minute model-scale head-seas run
(specs/scenarios/cs2-head-seas.yaml) with controller and thrust allocation in the loop, on one
core; prints the real-time factor and the time per step of each block.

    python benchmarks/bench_sim.py [GAINFILE] [--perfect]

By default the run is the shipped scenario as it is: the linear observer
specs/observers/cs2-imu-dp.yaml (designed on the fly, fed the produced thrust), the gain
file's controller (default tests/golden/cs2-afb-high.gains.yaml) and the thrust allocation
with rate-limited thrusters; ``--perfect`` replaces the observer by the perfect estimator.
"""

from __future__ import annotations

import sys
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.scenario_spec import load_scenario
from dpdesign.sim.loop import simulate
from dpdesign.sim.scenario import EstimatorSettings


def main(argv: list[str]) -> None:
    args = [a for a in argv if not a.startswith("--")]
    gain = Path(args[0]) if args else ROOT / "tests/golden/cs2-afb-high.gains.yaml"
    scn = load_scenario(ROOT / "specs/scenarios/cs2-head-seas.yaml")
    if "--perfect" in argv:
        scn = replace(scn, estimator=EstimatorSettings())
    gf = load_gain_file(gain)
    t0 = time.perf_counter()
    res = simulate(scn, gf, seed=0)
    wall = time.perf_counter() - t0
    n = res.n_steps
    nc = n // scn.timing.control_every
    print(f"scenario {scn.name}: {scn.duration_s:g} s simulated, step {scn.step_s:g} s ({n} steps), "
          f"control every {scn.timing.control_every} steps ({nc} control steps); design {gf.name}; "
          f"estimator {res.meta['estimator']}; allocation fast path: {res.meta['fast_allocation']}")
    print(f"wall time {wall:.2f} s, real-time factor {scn.duration_s / wall:.0f}x (target >= 300x)")
    print(f"{'block':<12} {'total s':>8} {'us/step':>9} {'us/call':>9}")
    for k, v in res.timings.items():
        calls = nc if k in ("controller", "allocation") else (1 if k == "environment" else n)
        print(f"{k:<12} {v:8.3f} {1e6 * v / n:9.2f} {1e6 * v / calls:9.2f}")
    print(f"{'(sum)':<12} {sum(res.timings.values()):8.3f}")


if __name__ == "__main__":
    main(sys.argv[1:])
