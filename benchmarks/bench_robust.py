"""Benchmark: the robust r_max of one design over the 8 vertices of the shipped Cybership II
loading set (one Lyapunov matrix, the stacked margin SDP of dpdesign/certify/robust.py, and one
P_i per vertex, dpdesign/certify/pdl.py, started from the common P and the frozen-loading bound)
against 8 nominal r_max solves (RmaxSolver at each vertex), same run, same tolerance.  Prints
times, the ratio and the bounds (both robust values are at most the smallest nominal one);
never asserts on time.

    python benchmarks/bench_robust.py [--repeats N]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from dpdesign.certify.pdl import pdl_rmax
from dpdesign.certify.rmax import RmaxSolver
from dpdesign.control.robust import frozen_loading_bound, loop_at, robust_rmax_of
from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.vessel_spec import load_vessel

RTOL = 1e-3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    loading = load_vessel(ROOT / "specs" / "vessels" / "cybership2.yaml").loading
    print(f"{'design':<18} {'8 nominal [s]':>14} {'one P [s]':>10} {'P_i [s]':>8} "
          f"{'min nominal':>12} {'one P':>8} {'P_i':>8}  [deg/s]")
    for name in ("cs2-pid", "cs2-afb-low", "cs2-afb-high", "cs2-lmi-hinf-rmax"):
        g = load_gain_file(ROOT / "tests" / "golden" / f"{name}.gains.yaml")
        loops = [loop_at(v, g.Ki, g.Kp, g.Kd, g.Ka, g.filter, g.G) for v in loading.vertices]
        names = [v.name for v in loading.vertices]
        frozen = frozen_loading_bound(loops, names, RTOL)
        t_nom, t_rob, t_pdl = [], [], []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            nominal = [RmaxSolver(rtol=RTOL).solve(c.A, c.S_T, c.mirror).rmax_deg_s for c in loops]
            t_nom.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            rr = robust_rmax_of(g, loading, RTOL)
            t_rob.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            pr = pdl_rmax([c.A for c in loops], names, loops[0].S_T, RTOL, loops[0].mirror,
                          start=(rr.rmax_rad_s, rr.P), upper=frozen.upper_rad_s if frozen.decided else None)
            t_pdl.append(time.perf_counter() - t0)
        tn, tr, tp = min(t_nom), min(t_rob), min(t_pdl)
        print(f"{name:<18} {tn:>14.3f} {tr:>10.3f} {tp:>8.3f} {min(nominal):>12.1f} {rr.rmax_deg_s:>8.1f} "
              f"{pr.rmax_deg_s:>8.1f}")


if __name__ == "__main__":
    main()
