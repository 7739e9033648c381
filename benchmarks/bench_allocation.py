"""Benchmark: analytic force allocation (7.3.6, 7.4.2) against the global baseline
(active-set enumeration per sample), one call and a 10^5-sample batch, same run; the one
pipeline on floats (``allocate_force_one``, ``allocate_one``: one demand) with its largest
deviation from the same pipeline on arrays; and, measured in the same run, the one-demand cost
against the scalar twin this pipeline replaced (``dpdesign/allocation/fast.py`` of commit
459ac80, read from git into a temporary module; skipped without git) and the batch cost of
``ThrustAllocator.setpoints`` (a simulator's control step of B runs) at B = 64 and 256.

Usage: .venv/bin/python benchmarks/bench_allocation.py [--samples 100000] [--baseline-samples 2000]
The baseline is timed on a subset and reported per sample (it is linear in the samples).
"""

from __future__ import annotations

import os

# Tiny matrices: multi-threaded BLAS only adds overhead (measured 4-5x slower batches on
# 2 cores), so the benchmark pins one thread unless the caller says otherwise.
for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse
import importlib.util
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from dpdesign.allocation.actuators import actuator_model
from dpdesign.allocation.allocator import ThrustAllocator
from dpdesign.allocation.baseline import GlobalAllocator
from dpdesign.allocation.force import AllocationSettings, SectorAllocator
from dpdesign.allocation.mapping import inscribed_sector_deg
from dpdesign.files.vessel_spec import load_vessel

ROOT = Path(__file__).resolve().parents[1]


def best_of(fn, repeat=5):
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return min(ts)


OLD_FAST = "459ac80:dpdesign/allocation/fast.py"


def old_fast_allocator(sector):
    """The scalar twin of commit 459ac80 (deleted since) built on ``sector``, or None without git."""
    try:
        src = subprocess.run(["git", "-C", str(ROOT), "show", OLD_FAST], capture_output=True, text=True,
                             check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    with tempfile.NamedTemporaryFile("w", suffix=".py", delete=False) as f:
        f.write(src)
    spec = importlib.util.spec_from_file_location("old_fast", f.name)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["old_fast"] = mod
    spec.loader.exec_module(mod)
    return mod.SingleSampleAllocator(sector)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=100_000)
    ap.add_argument("--baseline-samples", type=int, default=2000)
    ap.add_argument("--vessel", default=str(ROOT / "specs" / "vessels" / "cybership2.yaml"))
    a = ap.parse_args()
    v = load_vessel(a.vessel)
    m = actuator_model(v)
    st = AllocationSettings()
    alpha = {k: np.deg2rad(inscribed_sector_deg(m.thrusters[k])) for k in m.sector_devices}
    ours, glob = SectorAllocator(m, st, alpha), GlobalAllocator(m, st, alpha)
    full = ThrustAllocator(v, st)
    tau = np.random.default_rng(0).uniform(-1, 1, (a.samples, 3)) * [1.0, 0.3, 0.2]
    one = tau[:1]
    n1 = 2000
    t_one = best_of(lambda: [ours.allocate(one) for _ in range(n1)], 3) / n1
    t_one_b = best_of(lambda: [glob.solve_one(one[0]) for _ in range(n1)], 3) / n1
    t_one_full = best_of(lambda: [full.allocate(one) for _ in range(200)], 3) / 200
    t_batch = best_of(lambda: ours.allocate(tau), 3)
    nb = min(a.baseline_samples, a.samples)
    t_b = best_of(lambda: glob.solve(tau[:nb]), 1) / nb
    t_full = best_of(lambda: full.allocate(tau), 1)
    # single-sample fast path: one attainable demand (the row above) and one saturating one
    sat_one = np.array([3.0, 0.5, 0.2])
    n2 = 5000
    t_f1 = best_of(lambda: [full.allocate_force_one(one[0]) for _ in range(n2)], 5) / n2
    t_a1 = best_of(lambda: [full.allocate_one(one[0]) for _ in range(n2)], 5) / n2
    t_s1 = best_of(lambda: [full.allocate_one(sat_one) for _ in range(n2 // 10)], 5) / (n2 // 10)
    mix = tau[:nb] * np.where(np.arange(nb) % 2 == 0, 1.0, 6.0)[:, None]     # half saturating
    t_mix = best_of(lambda: [full.allocate_one(t) for t in mix], 1) / nb
    ref, fast = full.allocate(mix), [full.allocate_one(t) for t in mix]
    w1, d1 = np.array([x.omega_hz for x in fast]), np.array([x.delta_rad for x in fast])
    p1 = np.array([x.tau_produced for x in fast])
    dev_w = np.max(np.abs(w1 - ref.omega_hz).max(axis=1) / np.abs(ref.omega_hz).max(axis=1))
    dev_d = np.max(np.abs(d1 - ref.delta_rad))
    dev_t = np.max(np.abs(p1 - ref.tau_produced).max(axis=1) / np.abs(ref.tau_produced).max(axis=1))
    r, b = ours.allocate(tau[:nb]), glob.solve(tau[:nb])
    print(f"vessel {v.name}: {len(ours.configs)} configurations, baseline {glob.n_candidates} candidate QPs/sample")
    print(f"check: max |cost - global| on {nb} samples = {np.max(np.abs(r.cost - b.cost)):.2e}")
    print(f"single call  : analytic {t_one * 1e6:9.1f} us   baseline {t_one_b * 1e6:9.1f} us   "
          f"ratio {t_one_b / t_one:7.2f}x   (full pipeline incl. inverse mapping/limits {t_one_full * 1e6:.0f} us)")
    print(f"batch {a.samples:>6d}: analytic {t_batch:9.4f} s  = {t_batch / a.samples * 1e6:7.3f} us/sample; "
          f"baseline {t_b * 1e6:7.1f} us/sample (on {nb}) -> {t_b * a.samples:7.1f} s est.; "
          f"ratio per sample {t_b / (t_batch / a.samples):9.1f}x")
    print(f"full pipeline batch (force + inverse mapping + limits): {t_full:.3f} s = "
          f"{t_full / a.samples * 1e6:.2f} us/sample")
    print(f"fast single  : force allocate_force_one {t_f1 * 1e6:7.1f} us   baseline {t_one_b * 1e6:7.1f} us   "
          f"ratio {t_one_b / t_f1:6.2f}x   (vectorised single call {t_one / t_f1:5.1f}x slower)")
    print(f"fast single  : full allocate_one {t_a1 * 1e6:7.1f} us (attainable), {t_s1 * 1e6:7.1f} us (saturating "
          f"{sat_one.tolist()}); ratio to baseline single call {t_one_b / t_a1:5.2f}x / {t_one_b / t_s1:5.2f}x; "
          f"vectorised single call {t_one_full / t_a1:5.0f}x slower")
    print(f"fast single  : {nb} demands ({ref.saturated.mean():.0%} saturated) {t_mix * 1e6:.1f} us/call; "
          f"max deviation "
          f"from the vectorised batch: omega {dev_w:.1e} rel, delta {dev_d:.1e} rad, tau_produced {dev_t:.1e} rel; "
          f"rudder choice differs on {int(np.sum(np.array([x.rudder for x in fast]) != ref.rudder))}")
    old = old_fast_allocator(full.force)
    if old is not None:
        # interleaved, best of 7: the old scalar twin against the one pipeline on floats
        t_old, t_new, t_olds, t_news = [], [], [], []
        for _ in range(7):
            t_old.append(best_of(lambda: [old.allocate(one[0]) for _ in range(n2)], 1) / n2)
            t_new.append(best_of(lambda: [full.allocate_one(one[0]) for _ in range(n2)], 1) / n2)
            t_olds.append(best_of(lambda: [old.allocate(sat_one) for _ in range(n2 // 10)], 1) / (n2 // 10))
            t_news.append(best_of(lambda: [full.allocate_one(sat_one) for _ in range(n2 // 10)], 1) / (n2 // 10))
        same = all(old.allocate(t).omega_hz == full.allocate_one(t).omega_hz for t in mix)
        print(f"one demand   : old fast.py {min(t_old) * 1e6:7.1f} us, one pipeline on floats {min(t_new) * 1e6:7.1f} "
              f"us ({min(t_new) / min(t_old):.2f}x) attainable; saturating {min(t_olds) * 1e6:7.1f} us vs "
              f"{min(t_news) * 1e6:7.1f} us ({min(t_news) / min(t_olds):.2f}x); same omega on the {nb} demands: {same}")
    for B in (64, 256):
        T = mix[:B].T.copy()
        t_b = best_of(lambda: full.setpoints(T), 5)  # noqa: B023 - run at once
        print(f"setpoints B={B:4d}: {t_b * 1e3:7.2f} ms ({np.mean(full.allocate(mix[:B]).saturated):.0%} saturated)")


if __name__ == "__main__":
    main()
