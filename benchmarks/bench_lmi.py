"""Benchmark of the LMI synthesis (dpdesign.lmi): time against state dimension, cached
(compiled once, bounds as cvxpy Parameters) against a baseline that rebuilds the cvxpy
problem from scratch for every call; and the Cybership II H-inf + region + r_max design.

Prints numbers and ratios only (no timed assertions).  Usage:
    /work/venv/bin/python benchmarks/bench_lmi.py [n ...]      (default 9 11 20 40 80)
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from dpdesign.errors import DpdesignError
from dpdesign.lmi import DesignGoals, LmiSynthesizer, LtiPlant, synthesize_lmi

ROOT = Path(__file__).resolve().parents[1]
CALLS = 3  # calls per plant: H-inf bound relaxed to 1.5, 1.2, 1.05 x the free optimum


def random_plant(n: int, seed: int = 0) -> LtiPlant:
    """A random stabilisable plant (3 inputs, controllable with probability one), 3 disturbances,
    performance output z = [C_1 x + D_1 u; u] with C_1 of full column rank (a regular
    H-inf problem, C_z^T D_zu != 0)."""
    rng = np.random.default_rng(seed + n)
    A = rng.standard_normal((n, n)) / np.sqrt(n)
    B = rng.standard_normal((n, 3))
    E = rng.standard_normal((n, 3))
    C = np.vstack([np.eye(n) + 0.3 * rng.standard_normal((n, n)) / np.sqrt(n), np.zeros((3, n))])
    D = np.vstack([0.1 * rng.standard_normal((n, 3)), np.eye(3)])
    return LtiPlant(A, E, B, C, D, np.zeros((n + 3, 3)))


def bench(n: int) -> tuple[float, float, float]:
    p = random_plant(n)
    t0 = time.perf_counter()
    free = LmiSynthesizer(p, DesignGoals("hinf"), independent=False).solve()
    t_first = time.perf_counter() - t0
    bounds = [f * free.hinf_bound for f in (1.5, 1.2, 1.05)][:CALLS]
    # cached: one synthesizer, the bound Parameter changed between calls
    syn = LmiSynthesizer(p, DesignGoals("hinf", hinf_bound=bounds[0]), independent=False)
    t0 = time.perf_counter()
    for b in bounds:
        syn.goals = DesignGoals("hinf", hinf_bound=b)
        syn.solve()
    t_cached = (time.perf_counter() - t0) / len(bounds)
    t0 = time.perf_counter()
    for b in bounds:
        LmiSynthesizer(p, DesignGoals("hinf", hinf_bound=b), independent=False).solve()
    t_rebuild = (time.perf_counter() - t0) / len(bounds)
    return t_first, t_cached, t_rebuild


def main(argv: list[str]) -> None:
    sizes = [int(a) for a in argv] or [9, 11, 20, 40, 80]
    print("LMI synthesis time vs state dimension (s per call; H-inf minimised under a bound)")
    print(f"{'n':>4} {'H-inf first':>12} {'cached':>10} {'rebuild':>10} {'rebuild/cached':>15}")
    for n in sizes:
        try:
            t1, tc, tr = bench(n)
        except DpdesignError as exc:  # reported, not hidden: numerical trouble at this size
            print(f"{n:>4} {type(exc).__name__}: {exc.message[:160]}", flush=True)
            continue
        print(f"{n:>4} {t1:>12.3f} {tc:>10.3f} {tr:>10.3f} {tr / tc:>15.2f}", flush=True)
    spec = ROOT / "specs" / "controllers" / "lmi" / "cs2-lmi-hinf-rmax.yaml"
    t0 = time.perf_counter()
    res = synthesize_lmi(spec)
    total = time.perf_counter() - t0
    r = res.result
    print(f"Cybership II H-inf + region + r_max ({spec.name}): synthesis (scale, solve, decode, float64 LMI "
          f"re-check) {r.synthesis_s:.3f} s (target 0.5 s, ratio {r.synthesis_s / 0.5:.2f}); independent "
          f"certificate {r.certificate_s:.3f} s; whole spec incl. norm table {total:.3f} s")


if __name__ == "__main__":
    main(sys.argv[1:])
