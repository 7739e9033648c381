"""Benchmark: per-step constrained thrust allocation of thrust-level devices
(:class:`dpdesign.allocation.thrust_level.ThrustLevelAllocator`) against the same QP posed in cvxpy
and solved by Clarabel (a parametrised problem re-solved per step,
``tests/thrust_level_reference.py``), on one sequence of demands of the shipped full-scale supply
vessel (``specs/vessels/supply-vessel-truth.yaml``: two stern azimuths with forbidden sectors and
loss bands, two bow tunnels, a bow azimuth), the rate limits taken from the previous step.  Prints
the time per step of both and the ratio, the largest relative force difference on the convex steps
(against Clarabel at tight tolerances), the cost check on the non-convex steps (Clarabel enumerating
every piece combination), the QP solvers measured on the same QPs, and the batched throughput (B
members at once) against B sequential calls.  Ratios are against the baseline measured in the same
run.

Usage: .venv/bin/python benchmarks/bench_allocation_qp.py [--steps 10000] [--batch 256] [--batch-steps 40]
       [--vessel specs/vessels/supply-vessel-truth.yaml]
"""

from __future__ import annotations

import os

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np

from dpdesign.allocation.thrust_level import ThrustLevelAllocator
from dpdesign.files.vessel_spec import load_vessel
from dpdesign.sim.devices import initial_angle_deg

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from thrust_level_reference import ReferenceQP

DT_S = 0.1  # the step of the full-scale scenario (specs/scenarios/sv-head-seas.yaml)


def demands(n: int, seed: int) -> np.ndarray:
    """A slowly varying random demand: per DOF a random mean plus three sinusoids of random
    periods (40-200 s) and phases (amplitudes about 150 kN surge, 90 kN sway, 3 MN m yaw in
    total), so that the demand moves within the thrust rates and now and then exceeds what the
    vessel can deliver."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * DT_S
    amp = np.array([150e3, 90e3, 3e6])
    out = rng.uniform(-0.5, 0.5, 3) * amp
    per = rng.uniform(40.0, 200.0, (3, 3))
    ph = rng.uniform(0, 2 * np.pi, (3, 3))
    w = rng.dirichlet(np.ones(3), 3) * 1.6
    return out + np.einsum("dj,tdj->td", w, np.sin(2 * np.pi * t[:, None, None] / per + ph)) * amp

def initial_state(alloc):
    """At rest, every device at its starting angle (dpdesign.sim.devices.initial_angle_deg)."""
    return np.zeros(alloc.p), np.array([initial_angle_deg(t) for t in alloc.thrusters])


def run_sequential(alloc, taus):
    T, a = initial_state(alloc)
    warm = None
    res = []
    t0, c0 = time.perf_counter(), time.process_time()
    for tau in taus:
        r = alloc.step(tau, T, a, DT_S, warm=warm)
        res.append((T, a, r))
        T, a, warm = r.T_N[0], r.alpha_deg[0], r
    return res, ((time.perf_counter() - t0) / len(taus), (time.process_time() - c0) / len(taus))


def main(argv=None) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=10000)
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--batch-steps", type=int, default=40)
    ap.add_argument("--vessel", type=Path, default=ROOT / "specs/vessels/supply-vessel-truth.yaml")
    args = ap.parse_args(argv)
    vessel = load_vessel(args.vessel)
    alloc = ThrustLevelAllocator(vessel)
    taus = demands(args.steps, 1)
    F0 = alloc.F0
    print(f"vessel {vessel.name}: {alloc.p} thrust-level devices, F0 = {F0 / 1e3:.0f} kN, dt = {DT_S} s, "
          f"{args.steps} steps; polygon loss bound cos(pi/{alloc.settings.domain.edges}) = "
          f"{alloc.settings.domain.radius_loss_bound:.5f}; solver {alloc.solver_name}")
    print(f"timing: wall (perf_counter) and CPU (process_time) of this process; load average "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores at start; the allocator is timed before and after "
          f"the reference and the faster pass kept")
    res, t_alloc = run_sequential(alloc, taus)
    sat = sum(r.saturated[0] for _, _, r in res)
    ncv = sum(bool(r.diagnostics.nonconvex[0]) for _, _, r in res)
    trunc = sum(bool(r.diagnostics.truncated[0]) for _, _, r in res)
    n_comb = sum(int(r.diagnostics.combinations[0]) for _, _, r in res)
    print(f"allocator: saturated {sat}, non-convex {ncv} (truncated {trunc}), {n_comb / len(res):.2f} QPs per step, "
          f"fallback {sum(r.status[0].value == 'fallback' for _, _, r in res)}")

    # reference: default Clarabel settings timed, tight tolerances for the accuracy check
    ref = ReferenceQP(alloc)
    tight = ReferenceQP(alloc, tol_gap_abs=1e-12, tol_gap_rel=1e-12, tol_feas=1e-12)
    warnings.filterwarnings("ignore", message="Solution may be inaccurate")  # counted by ReferenceQP
    t_ref, c_ref_t, n_qp, ref_bad = 0.0, 0.0, 0, 0
    worst, worst_cost, worse = 0.0, 0.0, 0
    for k, (T, a, r) in enumerate(res):
        t0, c0 = time.perf_counter(), time.process_time()
        f_def, c_def, n = ref.solve(taus[k], T, a, DT_S)
        t_ref += time.perf_counter() - t0
        c_ref_t += time.process_time() - c0
        n_qp += n
        inacc = tight.still_inaccurate
        f_ref, c_ref, _ = tight.solve(taus[k], T, a, DT_S)
        if tight.still_inaccurate > inacc:
            ref_bad += 1
            continue                # Clarabel did not converge: no reference for this step
        if n == 1 and not r.diagnostics.stopped[0]:
            den = max(np.abs(f_ref).max(), 1e-3 * F0)
            worst = max(worst, float(np.abs(f_ref - r.force_N[0]).max() / den))
        c_ours = float(r.diagnostics.cost[0])
        if r.diagnostics.stopped[0]:
            continue
        d = (c_ours - c_ref) / (1.0 + abs(c_ref))
        worst_cost = max(worst_cost, d)
        worse += d > 1e-6
    t_ref /= len(res)
    c_ref_t /= len(res)
    _, t2 = run_sequential(alloc, taus)
    wall, cpu = min(t_alloc[0], t2[0]), min(t_alloc[1], t2[1])
    print(f"allocator:                {wall * 1e6:8.1f} us/step wall, {cpu * 1e6:8.1f} us/step CPU")
    print(f"cvxpy/Clarabel reference: {t_ref * 1e6:8.1f} us/step wall, {c_ref_t * 1e6:8.1f} us/step CPU "
          f"({n_qp / len(res):.2f} QPs per step, {c_ref_t * len(res) / n_qp * 1e6:.1f} us CPU per QP); "
          f"tight-tolerance solves reported inaccurate and re-solved from scratch: {tight.inaccurate} "
          f"(still inaccurate: {tight.still_inaccurate})")
    print(f"speed-up {t_ref / wall:6.1f}x wall, {c_ref_t / cpu:6.1f}x CPU (target >= 20x)")
    nst = sum(bool(r.diagnostics.stopped[0]) for _, _, r in res)
    nconv = sum(not r.diagnostics.nonconvex[0] and not r.diagnostics.stopped[0] for _, _, r in res)
    print(f"largest relative force difference on the {nconv} convex steps: {worst:.2e} (target <= 1e-6); "
          f"{nst} steps where a pod stopped to turn round (its forces are not the QP's by design) and {ref_bad} "
          f"where the tight reference stayed inaccurate are left out")
    print(f"cost above the reference's best (all combinations): largest {worst_cost:.2e} relative, "
          f"{worse} steps above 1e-6")

    qp_solvers(alloc, res, taus)
    batched(alloc, args.batch, args.batch_steps)


def qp_solvers(alloc, res, taus, n: int = 400) -> None:
    """The QP solvers on the same QPs (the first ``n`` convex steps), us per solve."""
    from dpdesign.allocation import dense_qp

    qps = []
    for k, (T, a, r) in enumerate(res):
        if r.diagnostics.nonconvex[0]:
            continue
        q = alloc.qp_data(taus[k], T, a, DT_S)
        qps.append((q.H, q.g, q.G, q.h, q.x0, res[k - 1][2].warm.active[0] if k else None))
        if len(qps) >= n:
            break
    sols = [dense_qp.solve_qp(H, g, G, h, x0) for H, g, G, h, x0, _ in qps]
    rows = []

    def bench(name, fn):
        try:
            out = [fn(*q) for q in qps[:5]]  # noqa: F841 - warm up
            t0 = time.perf_counter()
            xs = [fn(*q) for q in qps]
            dt = (time.perf_counter() - t0) / len(qps)
            err = max(float(np.abs(np.asarray(x) - s.x).max()) for x, s in zip(xs, sols))
            rows.append((name, dt * 1e6, err))
        except ImportError as exc:
            rows.append((name, float("nan"), f"not installed ({exc.name})"))
        except ValueError as exc:
            rows.append((name, float("nan"), f"failed: {exc}"))

    bench("numpy active set (cold, feasible start)", lambda H, g, G, h, x0, w: dense_qp.solve_qp(H, g, G, h, x0).x)
    bench("numpy active set (previous active set)", lambda H, g, G, h, x0, w: dense_qp.solve_qp(H, g, G, h, x0, w).x)
    bench("daqp (cold) + KKT verification", lambda H, g, G, h, x0, w: dense_qp.solve_qp_daqp(H, g, G, h).x)
    bench("daqp (previous active set) + verification",
          lambda H, g, G, h, x0, w: dense_qp.solve_qp_daqp(H, g, G, h, w).x)

    def daqp_raw(H, g, G, h, x0, w):
        import daqp
        return daqp.solve(H, g, G, h, np.full(h.size, -1e30), np.zeros(h.size, dtype=np.intc))[0]

    bench("daqp raw call (cold, no verification)", daqp_raw)

    def quadprog_solve(H, g, G, h, x0, w):
        import quadprog
        return quadprog.solve_qp(H, -g, -G.T, -h, 0)[0]

    def proxsuite_solve(H, g, G, h, x0, w):
        import proxsuite
        return proxsuite.proxqp.dense.solve(H, g, None, None, G, np.full(h.size, -1e30), h, eps_abs=1e-10).x

    def osqp_solve(H, g, G, h, x0, w):
        import osqp
        import scipy.sparse as sp
        m = osqp.OSQP()
        m.setup(sp.csc_matrix(np.triu(H)), g, sp.csc_matrix(G), np.full(h.size, -np.inf), h, verbose=False,
                eps_abs=1e-10, eps_rel=1e-10, polishing=False)
        return m.solve().x

    bench("quadprog (Goldfarb-Idnani, cold)", quadprog_solve)
    bench("proxsuite dense (cold)", proxsuite_solve)
    bench("osqp (setup + solve)", osqp_solve)
    print(f"QP solvers on {len(qps)} QPs of the run (n = {qps[0][2].shape[1]}, m = {qps[0][2].shape[0]}):")
    for name, us, err in rows:
        e = f"{err:.1e}" if isinstance(err, float) else err
        print(f"  {name:42s} {us:8.1f} us   max |x - x_numpy| {e}")


def batched(alloc, B: int, steps: int) -> None:
    """B members (different demands) for ``steps`` steps: batched vs B sequential calls."""
    taus = np.stack([demands(steps, 100 + b) for b in range(B)], axis=1)  # (steps, B, 3)
    T0, a0 = initial_state(alloc)
    T, a = np.tile(T0, (B, 1)), np.tile(a0, (B, 1))
    t0 = time.perf_counter()      # the compiled kernels (qp_kernel) compiled, or loaded from numba's cache, first
    alloc.step_batch(taus[0], T, a, DT_S)
    alloc.step_batch(taus[1], T, a, DT_S, warm=alloc.step_batch(taus[0], T, a, DT_S))
    print(f"batched path's first calls (compiling the kernels, or loading them from numba's cache): "
          f"{time.perf_counter() - t0:.2f} s, not in the times below")
    warm = None
    t0 = time.perf_counter()
    states = []
    n_fast = 0
    for k in range(steps):
        states.append((T, a, warm))
        r = alloc.step_batch(taus[k], T, a, DT_S, warm=warm)
        n_fast += int(r.diagnostics.batched.sum())
        T, a, warm = r.T_N, r.alpha_deg, r
    t_batch = (time.perf_counter() - t0) / (steps * B)
    # the same problems member by member (same previous states)
    t0 = time.perf_counter()
    diff = 0.0
    for k in range(steps):
        Tk, ak, wk = states[k]
        rb = alloc.step_batch(taus[k], Tk, ak, DT_S, warm=wk) if k + 1 == steps else None
        for b in range(B):
            wb = None if wk is None else type(wk.warm)(wk.warm.active[b:b + 1], wk.warm.pieces[b:b + 1])
            r1 = alloc.step(taus[k, b], Tk[b], ak[b], DT_S, warm=wb)
            if rb is not None:
                diff = max(diff, float(np.abs(r1.force_N[0] - rb.force_N[b]).max()) / alloc.F0)
    t_seq = (time.perf_counter() - t0) / (steps * B)
    print(f"batched B = {B}, {steps} steps: {t_batch * 1e6:.1f} us per member-step "
          f"({n_fast / (steps * B) * 100:.0f} % solved by the compiled batched QP), B sequential calls "
          f"{t_seq * 1e6:.1f} us per member-step: {t_seq / t_batch:.1f}x; largest batch/per-member force "
          f"difference {diff:.1e} of F0")


if __name__ == "__main__":
    main()
