"""Benchmark: the robust r_max of one design over the 8 vertices of the shipped Cybership II
loading set (one Lyapunov matrix, the stacked margin SDP of dpdesign/certify/robust.py, and one
P_i per vertex, dpdesign/certify/pdl.py, started from the common P and the frozen-loading bound)
against 8 nominal r_max solves (RmaxSolver at each vertex), same run, same tolerance, and the
certified H-inf bound of the w_surge -> x channel over the hull (P(lambda), dpdesign/certify/pdl_brl.py).
Prints times, the ratio and the bounds (both robust values are at most the smallest nominal one),
and each robust certificate's time against the 2 s target (issue item 7); never asserts on time.

    python benchmarks/bench_robust.py [--repeats N]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from dpdesign.certify.norms import hinf_hamiltonian
from dpdesign.certify.pdl import pdl_rmax
from dpdesign.certify.rmax import RmaxSolver
from dpdesign.control.robust import frozen_loading_bound, hull_bound, loop_at, robust_rmax_of
from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.vessel_spec import load_vessel

RTOL = 1e-3
#: the target time of each robust certificate of a shipped design (issue item 7), seconds
TARGET_S = 2.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    loading = load_vessel(ROOT / "specs" / "vessels" / "cybership2.yaml").loading
    print(f"{'design':<18} {'8 nominal [s]':>14} {'one P [s]':>10} {'P_i [s]':>8} {'hull [s]':>9} "
          f"{'min nominal':>12} {'one P':>8} {'P_i':>8}  [deg/s] {'hull w_surge->x':>16}  vs {TARGET_S:g} s")
    for name in ("cs2-pid", "cs2-afb-low", "cs2-afb-high", "cs2-lmi-hinf-rmax", "cs2-lmi-robust"):
        g = load_gain_file(ROOT / "tests" / "golden" / f"{name}.gains.yaml")
        loops = [loop_at(v, g.Ki, g.Kp, g.Kd, g.Ka, g.filter, g.G) for v in loading.vertices]
        names = [v.name for v in loading.vertices]
        frozen = frozen_loading_bound(loops, names, RTOL)
        t_nom, t_rob, t_pdl, t_hull = [], [], [], []
        chans = [c.channel("w_surge", "x") for c in loops]
        scale = max(hinf_hamiltonian(c.A, c.B, c.C, c.D).value for c in chans)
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
            t0 = time.perf_counter()
            hb = hull_bound(loading, chans, scale, loops[0].mirror,
                            lambda v, law=g: loop_at(v, law.Ki, law.Kp, law.Kd, law.Ka, law.filter, law.G)
                            .channel("w_surge", "x"))
            t_hull.append(time.perf_counter() - t0)
        tn, tr, tp, th = min(t_nom), min(t_rob), min(t_pdl), min(t_hull)
        verdict = "all under" if max(tr, tp, th) < TARGET_S else "OVER"
        print(f"{name:<18} {tn:>14.3f} {tr:>10.3f} {tp:>8.3f} {th:>9.3f} {min(nominal):>12.1f} {rr.rmax_deg_s:>8.1f} "
              f"{pr.rmax_deg_s:>8.1f}          {hb.level:>16.6g}  {verdict}")


if __name__ == "__main__":
    main()
