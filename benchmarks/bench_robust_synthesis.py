"""Benchmark: robust state-feedback synthesis over a loading set, common X
(dpdesign/control/lmi/robust_synthesis.py) against the parameter-dependent dilated formulation
(dpdesign/control/lmi/pdl_synthesis.py), same goals, same run, one after the other, repeated.

Problems: the shipped cs2-lmi-robust (specs/controllers/cs2-lmi-robust.yaml: the nominal model and
the 8 loading vertices; H-inf objective, half-plane + sector + disk region, r_max 600 deg/s), and
seeded random polytopes (3 vertices, 4 states, H-inf with a half-plane and a disk).  Prints the
wall time of each full call (solves, float64 re-checks and independent certificates) and of its SDP
solves, the ratio PDL / common X against the 3x target, and both certified H-inf bounds (the PDL
bound should be at most the common-X one up to the O(a) of the dilation grid: common X is the
a -> 0 limit of the dilated inequalities); never asserts on time.

    python benchmarks/bench_robust_synthesis.py [--repeats N] [--random K] [--no-shipped]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.pdl_synthesis import pdl_lmi_synthesis
from dpdesign.control.lmi.plant import LtiPlant, dp_plant
from dpdesign.control.lmi.regions import disk, half_plane
from dpdesign.control.lmi.robust_synthesis import robust_lmi_synthesis
from dpdesign.core.errors import DpdesignError
from dpdesign.files.specs import read_spec

TARGET = 3.0


def shipped_problem():
    """(nominal, vertex plants, names, goals) of specs/controllers/cs2-lmi-robust.yaml."""
    spec = read_spec(ROOT / "specs" / "controllers" / "cs2-lmi-robust.yaml")
    v, f = spec.vessel, spec.filter

    def plant(M, D):
        return dp_plant(M, D, f, v.G, spec.disturbances, spec.hinf_weights, None).plant

    verts = v.loading.vertices
    return plant(v.M, v.D), [plant(x.M, x.D) for x in verts], [x.name for x in verts], spec.goals


def random_problem(seed: int, vertices: int = 3, n: int = 4, m: int = 2):
    """A seeded random polytope of ``vertices`` plants around one (H-inf, half-plane, disk)."""
    rng = np.random.default_rng(seed)
    A0, B0 = rng.standard_normal((n, n)), rng.standard_normal((n, m))

    def plant(A, B):
        return LtiPlant(A=A, B_w=np.eye(n)[:, :2], B_u=B, C_z=np.vstack([np.eye(n), np.zeros((m, n))]),
                        D_zu=np.vstack([np.zeros((n, m)), 0.5 * np.eye(m)]), D_zw=np.zeros((n + m, 2)))

    plants = [plant(A0 + 0.2 * rng.standard_normal((n, n)), B0 + 0.1 * rng.standard_normal((n, m)))
              for _ in range(vertices)]
    goals = DesignGoals("hinf", region=(half_plane(0.05), disk(30.0)))
    return plants[0], plants[1:], [f"v{k}" for k in range(1, vertices)], goals


def solve_s(attempts) -> float:
    return float(sum(a.elapsed_s for a in attempts))


def run(label: str, problem, repeats: int) -> None:
    nominal, plants, names, goals = problem
    tc, tp, sc_, sp_ = [], [], [], []
    com = pdl = None
    for _ in range(repeats):
        try:
            t0 = time.perf_counter()
            com = robust_lmi_synthesis(nominal, plants, names, goals)
            tc.append(time.perf_counter() - t0)
            sc_.append(solve_s(com.attempts))
            t0 = time.perf_counter()
            pdl = pdl_lmi_synthesis(nominal, plants, names, goals)
            tp.append(time.perf_counter() - t0)
            sp_.append(pdl.solve_s)
        except DpdesignError as exc:
            print(f"{label:<22} {len(plants) + 1:>6}  failed: {type(exc).__name__}: {str(exc)[:100]}")
            return
    assert com is not None and pdl is not None
    c, p = min(tc), min(tp)
    print(f"{label:<22} {len(plants) + 1:>6} {c:>10.2f} {p:>9.2f} {p / c:>7.2f} {min(sc_):>10.2f} {min(sp_):>9.2f} "
          f"{min(sp_) / min(sc_):>7.2f}  {com.hinf_bound:>12.8g} {pdl.hinf_bound:>12.8g} "
          f"{'ok' if com.ok and pdl.ok else 'NOT OK'}"
          f"  (a grid: {', '.join(f'{a:g}: {lv:.6g}' for a, lv in pdl.alpha_levels)})")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--random", type=int, default=3, help="how many seeded random polytopes")
    ap.add_argument("--no-shipped", action="store_true", help="skip the shipped cs2-lmi-robust problem")
    args = ap.parse_args()
    print(f"target: PDL synthesis within {TARGET:g}x the common-X synthesis (same run, min of {args.repeats})")
    print(f"{'problem':<22} {'plants':>6} {'common [s]':>10} {'PDL [s]':>9} {'ratio':>7} {'c.solve':>10} "
          f"{'p.solve':>9} {'ratio':>7}  {'common bound':>12} {'PDL bound':>12}")
    for seed in range(args.random):
        run(f"random seed {seed}", random_problem(seed), args.repeats)
    if not args.no_shipped:
        run("cs2-lmi-robust", shipped_problem(), args.repeats)


if __name__ == "__main__":
    main()
