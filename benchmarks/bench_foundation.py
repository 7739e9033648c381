"""Benchmark of the foundation: the whole Table 6.1/6.2 reproduction and r_max alone,
against a naive baseline measured in the same run.

Naive baseline: plain cvxpy bisection on r for Corollary 5.1 that rebuilds the
problem at every step (same margin formulation, raw coordinates, no
balancing, no polishing, no secant step, no direct Clarabel interface), with a
doubling search for the upper end and the same relative tolerance.

Targets (2-core machine): r_max of one controller under 0.2 s and at least 3x
faster than the naive baseline; whole reproduction (three syntheses with
r_max and all norms) under 3 s wall time excluding interpreter start-up.

Run:  python benchmarks/bench_foundation.py [--repeat N]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from dpdesign.certify.rmax import RmaxSolver, naive_rmax
from dpdesign.pipeline.synth import synthesise_file

ROOT = Path(__file__).resolve().parents[1]
SPECS = [ROOT / "specs" / "controllers" / f"cs2-{n}.yaml" for n in ("pid", "afb-low", "afb-high")]


def timed(fn, repeat: int):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    synthesise_file(SPECS[0])  # warm-up: imports, cvxpy and Clarabel first-call costs
    t_all, results = timed(lambda: [synthesise_file(s) for s in SPECS], args.repeat)
    print(f"whole reproduction (3 syntheses: design, certified r_max, 6 channels x 3 norms + LMI H-inf): "
          f"{t_all:.3f} s   target < 3 s   {'OK' if t_all < 3 else 'MISSED'}")
    print()
    print(f"{'design':<14} {'r_max [deg/s]':>14} {'ours [s]':>9} {'solves':>6}  {'naive r_max':>11} "
          f"{'naive [s]':>9} {'solves':>6}  {'speed-up':>8}  target")
    worst_ratio, worst_time = float("inf"), 0.0
    for res in results:
        cl = res.design.closed_loop
        t_ours, r = timed(lambda: RmaxSolver().solve(cl.A, cl.S_T, cl.mirror), args.repeat)  # noqa: B023 - run at once
        t_naive, (rn, nsolves) = timed(lambda: naive_rmax(cl.A, cl.S_T), 1)  # noqa: B023 - run at once
        ratio = t_naive / t_ours
        worst_ratio, worst_time = min(worst_ratio, ratio), max(worst_time, t_ours)
        ok = t_ours < 0.2 and ratio >= 3
        print(f"{res.design.name:<14} {r.rmax_deg_s:>14.1f} {t_ours:>9.3f} {r.solves:>6}  "
              f"{np.rad2deg(rn):>11.1f} {t_naive:>9.3f} {nsolves:>6}  {ratio:>7.1f}x  "
              f"{'OK' if ok else 'MISSED'} (< 0.2 s, >= 3x)")
    print()
    print(f"summary: slowest r_max {worst_time:.3f} s, smallest speed-up {worst_ratio:.1f}x, "
          f"reproduction {t_all:.3f} s")


if __name__ == "__main__":
    main()
