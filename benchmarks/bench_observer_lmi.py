"""Benchmark: LMI synthesis of the observer's free gains (dpdesign/observer/lmi_gains.py) for the
IMU configuration with fourth-order wave models (specs/observers/cs2-imu.yaml), against today's
pole-placement + check path (critical-lf gains, certified r_max of Theorem 4.2, structured-P
check of Theorem 4.1) in the same run.

Both paths run ``synthesise_observer`` on the same spec, the LMI path with
``free_gains: {rule: lmi}`` and each objective.  Prints the times, their ratios to the
pole-placement path, and the certified values; never asserts on time (the machine is shared:
compare the ratios, not the seconds).
"""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from dpdesign.files.observer_spec import load_observer_spec
from dpdesign.observer.lmi_gains import LmiGainSpec, LmiObjective
from dpdesign.observer.synth import synthesise_observer


def timed(spec, repeats: int):
    best, res = float("inf"), None
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = synthesise_observer(spec)
        best = min(best, time.perf_counter() - t0)
    return best, res


def main(repeats: int = 2) -> None:
    spec = load_observer_spec(ROOT / "specs" / "observers" / "cs2-imu.yaml")
    t_pp, pp = timed(spec, repeats)
    print(f"pole placement + check (critical-lf): {t_pp:.2f} s, r_max {pp.rmax.rmax_deg_s:.2f} deg/s, "
          f"structured P {pp.structured.classification[:5]}")
    for obj in LmiObjective:
        for it in (1, 4):
            s = dataclasses.replace(spec, lmi=LmiGainSpec(objective=obj, iterations=it))
            t, r = timed(s, repeats)
            lmi = r.design.lmi
            print(f"LMI {obj.value:5s} iterations {it}: {t:.2f} s (ratio {t / t_pp:.2f} x pole placement + check), "
                  f"outcome {lmi.outcome.value}, objective {lmi.start_value:.4g} -> {lmi.value:.4g} {lmi.units}, "
                  f"r_max {r.rmax.rmax_deg_s:.2f} deg/s (ratio {r.rmax.rmax_rad_s / pp.rmax.rmax_rad_s:.5f}), "
                  f"gain steps {len(lmi.steps)}, structured P {r.structured.classification[:5]}, "
                  f"max Re eig A_z {np.max(np.linalg.eigvals(r.design.system.A).real):.4g}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 2)
