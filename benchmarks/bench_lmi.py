"""Benchmark of the LMI synthesis (dpdesign.control.lmi): time against state dimension and the
Cybership II H-inf + region + r_max design against its 0.5 s target.

Columns (seconds per synthesis, certificate excluded, scaling included where a new
synthesiser is built):

* ``first``    a new LmiSynthesiser: scaling, conic data built once, one direct Clarabel solve;
* ``cached``   the same synthesiser re-solved with a new H-inf bound (the bound is a parameter
               of the conic data; only Clarabel runs);
* ``rebuild``  the baseline: a new synthesiser with the cvxpy formulation (``direct=False``),
               i.e. the cvxpy problem built and canonicalised from scratch for every call;
* ratios ``rebuild/cached`` and ``rebuild/first``.

The random plants (dpdesign.control.lmi.plant.random_plant) are well posed: A = Q Lambda Q^T normal
(Q random orthogonal) with its spectrum in a bounded region (real 2x2 blocks sigma +/- j omega,
sigma in [-1, -0.1], two unstable modes at sigma = 0.1, omega in [0, 1]); B_u, B_w with unit
columns; z = [C_1 x + D_1 u; u] with 3 unit rows C_1 and D_1 = 0.1 N(0, 1) (C_z^T D_zu != 0, D_zu of
full column rank, a regular problem); the H-inf optimum stays between 1 and 3 for every n.  They have
no mirror symmetry, so these columns show the interface gain alone.

The interior-point cost of an SDP grows like n^6 (about n^2 / 2 variables, cones of order n
whose Newton blocks are dense (n^2 / 2)^2 matrices).  From
``dpdesign.control.lmi.synthesis.LARGE_PROBLEM_STATES`` (60) states the synthesiser takes its
large-problem path automatically: SCS (first order) on the same direct conic data, LMI
margin ``LARGE_PROBLEM_EPS``, the float64 re-check deciding what is certified (the certified
gamma is then a little above the optimum).  The baseline of those rows uses the same solver
and settings through cvxpy, so the comparison stays fair; the ``cached`` column of those rows
re-uses the SCS workspace and warm-starts from the previous bound's solution.  ``solver``
names the solver of each row.

Every solve gets ``--time-limit`` seconds (Clarabel ``time_limit``, SCS ``time_limit_secs``)
and every row ``--row-limit`` seconds (a child process, stopped at the limit; the row then
prints "time limit"); a size that does not finish is reported as such, not hidden.  Prints
numbers only (no timed assertions).  Usage:
    .venv/bin/python benchmarks/bench_lmi.py [--time-limit S] [--row-limit S] [n ...]
    (default 9 11 20 40 80, time limit 300 s, row limit 900 s)
    .venv/bin/python benchmarks/bench_lmi.py --regions   (issue 14 item 1: today vs well-posed)
    .venv/bin/python benchmarks/bench_lmi.py --riccati [n ...]   (issue 14 item 2: pure H-inf, Riccati
        route vs the LMI path, certified level against the gamma-iteration optimum; default 10 40 80)
    .venv/bin/python benchmarks/bench_lmi.py --scale [--budget S] [n ...]   (issue 14 item 3: H-inf +
        half-plane 0.05 + disk 5 at 40 and 80 states under a time budget (default 600 s), each path in
        a child process: the automatic path (from 40 states the central Riccati family) and the common-X
        LMIs alone (Clarabel below 60 states, SCS), the relative gap of each certified level to the best
        certified level of the run, with the Riccati lower bound)
    .venv/bin/python benchmarks/bench_lmi.py --scale --rmax R [--budget S] [n ...]   (the same with a prescribed
        r_max of R rad/s on the plant with a rotation structure S_T, scale_plant)
Run with OMP_NUM_THREADS=1 for the one-core numbers.
"""

from __future__ import annotations

import multiprocessing as mp
import queue
import sys
import time
from pathlib import Path

from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import random_plant, random_unstable_plant
from dpdesign.control.lmi.synthesis import LARGE_PROBLEM_STATES, LmiSynthesiser
from dpdesign.core.errors import DpdesignError
from dpdesign.pipeline.synth import synthesise_file

ROOT = Path(__file__).resolve().parents[1]
TARGET_S = 0.5


def _calls(n: int) -> int:
    return 3 if n <= 20 else 1


def bench(n: int, time_limit: float) -> dict:
    p = random_plant(n)
    st = {"time_limit": float(time_limit)}
    sst = {"time_limit_secs": float(time_limit)}
    t0 = time.perf_counter()
    syn0 = LmiSynthesiser(p, DesignGoals("hinf"), independent=False, solvers=("CLARABEL",), clarabel_settings=st,
                          cvxpy_fallback=False, scs_settings=sst)
    try:
        free = syn0.solve()
    except DpdesignError as exc:
        a = syn0.attempts[0] if syn0.attempts else None
        prob = syn0.problem(0, (), "hinf", "direct")[1]
        return {"n": n, "error": f"{type(exc).__name__}: first attempt {a.status if a else '?'} after "
                                  f"{a.elapsed_s if a else float('nan'):.1f} s, {prob.iterations} {syn0.solvers[0]} "
                                  "iterations "
                                  f"({(a.elapsed_s / max(prob.iterations, 1)) if a else float('nan'):.2f} s each)"}
    t_first = time.perf_counter() - t0
    prob = syn0.problem(0, (), "hinf", "direct")[1]
    iters = prob.iterations
    cones = [d for _, d in prob.cone_dims]
    bounds = [f * free.hinf_bound for f in (1.5, 1.2, 1.05)][:_calls(n)]
    syn = LmiSynthesiser(p, DesignGoals("hinf", hinf_bound=bounds[0]), independent=False, clarabel_settings=st,
                         scs_settings=sst)
    syn.solve()  # builds the conic data (counted in 'first' above for the free problem)
    t0 = time.perf_counter()
    for b in bounds:
        syn.goals = DesignGoals("hinf", hinf_bound=b)
        syn.solve()
    t_cached = (time.perf_counter() - t0) / len(bounds)
    t0 = time.perf_counter()
    for b in bounds:
        LmiSynthesiser(p, DesignGoals("hinf", hinf_bound=b), independent=False, direct=False, clarabel_settings=st,
                       scs_settings=sst).solve()
    t_rebuild = (time.perf_counter() - t0) / len(bounds)
    return {"n": n, "first": t_first, "cached": t_cached, "rebuild": t_rebuild, "gamma": free.hinf_bound,
            "iters": iters, "cones": cones, "calls": len(bounds), "solver": free.solver}


def _bench_child(n: int, time_limit: float, q) -> None:
    try:
        q.put(bench(n, time_limit))
    except Exception as exc:  # noqa: BLE001 - reported in the table
        q.put({"n": n, "error": f"{type(exc).__name__}: {exc}"})


def bench_row(n: int, time_limit: float, row_limit: float) -> dict:
    """:func:`bench` in a child process, stopped after ``row_limit`` seconds."""
    ctx = mp.get_context("spawn")  # not fork: a forked child of a process with BLAS threads can deadlock
    q = ctx.Queue()
    proc = ctx.Process(target=_bench_child, args=(n, time_limit, q))
    t0 = time.perf_counter()
    proc.start()
    out = None
    try:
        out = q.get(timeout=row_limit)
    except queue.Empty:  # the row did not finish
        out = None
    finally:
        proc.join(timeout=5.0 if out is not None else 0.1)
        if proc.is_alive():
            proc.terminate()
            proc.join()
    if out is None:
        return {"n": n, "time_limit": time.perf_counter() - t0}
    return out


def cybership(reps: int = 3) -> None:
    spec = ROOT / "specs" / "controllers" / "cs2-lmi-hinf-rmax.yaml"
    rows = []
    for _ in range(reps):
        t0 = time.perf_counter()
        res = synthesise_file(spec)
        total = time.perf_counter() - t0
        r = res.result
        rows.append((r.synthesis_s, r.certificate_s, total, r))
    syn = sorted(x[0] for x in rows)
    cert = sorted(x[1] for x in rows)
    tot = sorted(x[2] for x in rows)
    r = rows[-1][3]
    a = r.attempts[-1]
    print(f"\nCybership II H-inf + half-plane + sector + disk + r_max 600 deg/s ({spec.name}), {reps} runs, "
          f"median [min, max]:")
    print(f"  synthesis (scaling, conic data, Clarabel, decode, float64 LMI re-check): {syn[len(syn) // 2]:.3f} s "
          f"[{syn[0]:.3f}, {syn[-1]:.3f}]  target {TARGET_S} s, ratio {syn[len(syn) // 2] / TARGET_S:.2f}")
    print(f"  independent certificate (poles, H-inf Hamiltonian, r_max bisection with the mirror reduction): "
          f"{cert[len(cert) // 2]:.3f} s [{cert[0]:.3f}, {cert[-1]:.3f}]")
    print(f"  synthesis + certificate {syn[len(syn) // 2] + cert[len(cert) // 2]:.3f} s; whole spec incl. norm table "
          f"{tot[len(tot) // 2]:.3f} s")
    print(f"  solver {r.solver} ({a.interface}), status {r.solver_status}, H-inf bound {r.hinf_bound:.8g}, "
          f"certified r_max {r.certificate.rmax.rmax_deg_s:.1f} deg/s")


def region_rows(cases) -> None:
    """H-inf with sector 0.5 + half-plane 0.5 (issue 14, item 1): today's path (``well_posed=False``,
    the level minimised) against the well-posed one, same run; outcome, time, bound, ||K||_2."""
    import numpy as np

    from dpdesign.control.lmi.regions import half_plane, min_damping

    goals = DesignGoals("hinf", region=(min_damping(0.5), half_plane(0.5)))
    print("\nH-inf + sector 0.5 + half-plane 0.5 on random unstable plants: today (level minimised) vs well-posed "
          "(fixed-level bisection under ||K||_2 <= max_gain), same run")
    print(f"{'n':>4} {'seed':>4} {'today':>22} {'t today':>8} {'new':>10} {'t new':>7} {'ratio':>6} "
          f"{'bound':>10} {'achieved':>10} {'||K||_2':>10} {'max_gain':>10}  end")
    for n, seed in cases:
        p = random_unstable_plant(n, seed)
        t0 = time.perf_counter()
        try:
            old = LmiSynthesiser(p, goals, well_posed=False).solve()
            today = f"certified {old.hinf_bound:.4g}"
        except DpdesignError as exc:
            today = f"exit {exc.exit_code} ({type(exc).__name__})"
        t_old = time.perf_counter() - t0
        t0 = time.perf_counter()
        r = LmiSynthesiser(p, goals).solve()
        t_new = time.perf_counter() - t0
        gb = r.gain_bound
        print(f"{n:>4} {seed:>4} {today:>22} {t_old:>8.2f} {'certified':>10} {t_new:>7.2f} {t_old / t_new:>6.2f} "
              f"{r.hinf_bound:>10.5g} {r.certificate.hinf_achieved:>10.5g} {np.linalg.norm(r.K, 2):>10.4g} "
              f"{(gb.value if gb else float('nan')):>10.4g}  {gb.end if gb else 'unbounded'}", flush=True)


def riccati_rows(sizes) -> None:
    """Pure H-inf (issue 14 item 2): the Riccati route (gamma-iteration, regularised design, float64
    re-check) against the reference bisection of tests/lmi_reference.py (scipy's Riccati solver), same
    run; the LMI path's figures from the issue (n=80: 111 s, 0.43 % above) are not re-run here."""
    sys.path.insert(0, str(ROOT / "tests"))
    from lmi_reference import hinf_riccati_optimum

    print("\nPure H-inf on random_plant(n): Riccati route vs the reference optimum, same run")
    print(f"{'n':>4} {'t ref':>7} {'t riccati':>9} {'certified':>12} {'achieved':>12} {'optimum':>12} "
          f"{'cert/opt-1':>10} {'ach/opt-1':>10} {'||K||_2':>10} solver")
    for n in sizes:
        p = random_plant(n)
        t0 = time.perf_counter()
        ref = hinf_riccati_optimum(p.A, p.B_u, p.B_w, p.C_z, p.D_zu)
        t_ref = time.perf_counter() - t0
        t0 = time.perf_counter()
        r = LmiSynthesiser(p, DesignGoals("hinf")).solve()
        t_r = time.perf_counter() - t0
        ach = r.certificate.hinf_achieved
        print(f"{n:>4} {t_ref:>7.2f} {t_r:>9.2f} {r.hinf_bound:>12.8g} {ach:>12.8g} {ref:>12.8g} "
              f"{r.hinf_bound / ref - 1:>10.2e} {ach / ref - 1:>10.2e} {r.gain_norm:>10.4g} {r.solver}", flush=True)


#: the paths of --scale: (label, LmiSynthesiser keyword arguments)
#: "automatic" is the synthesis as shipped (from 40 states the central Riccati family, dpdesign/control/lmi/
#: central.py, the LMIs only without a certified member); the others are the common-X LMIs alone
#: (central=False): interior point (Clarabel, below 60 states only: at 80 its dense KKT blocks alone need
#: ~1.3 GB and the solve runs far beyond the budget), and the first-order large-problem path (SCS)
SCALE_PATHS = (("automatic", {}), ("LMI Clarabel", {"central": False, "large_problem": False}),
               ("LMI SCS", {"central": False, "large_problem": True}),
               ("LMI SCS eps 5e-6", {"central": False, "large_problem": True,
                                     "scs_settings": {"eps_abs": 5e-6, "eps_rel": 5e-6}}))


def scale_plant(n: int, rmax: float | None):
    """random_plant(n); with ``rmax`` it also has the rotation structure S_T of (5.25) on its first two
    3-blocks (dpdesign.modelling.kinematics.S_T), so a prescribed r_max (5.41) applies."""
    import dataclasses

    from dpdesign.modelling.kinematics import S_T

    p = random_plant(n)
    return p if rmax is None else dataclasses.replace(p, S_T=S_T(n, 2))


def _scale_child(n: int, budget: float, kw: dict, q, rmax: float | None = None) -> None:
    from dpdesign.control.lmi.regions import disk, half_plane

    goals = DesignGoals("hinf", region=(half_plane(0.05), disk(5.0)), time_limit_s=budget, rmax_rad_s=rmax)
    t0 = time.perf_counter()
    try:
        r = LmiSynthesiser(scale_plant(n, rmax), goals, **kw).solve()
        q.put({"t": time.perf_counter() - t0, "outcome": str(r.outcome), "bound": r.hinf_bound,
               "lmi": r.hinf_bound if r.hinf_bound_lmi is None else r.hinf_bound_lmi,
               "achieved": r.certificate.hinf_achieved if r.certificate else float("nan"), "gain": r.gain_norm,
               "solver": r.solver, "calls": len(r.attempts), "lower": r.single_objective_optimum})
    except DpdesignError as exc:
        q.put({"t": time.perf_counter() - t0, "outcome": f"exit {exc.exit_code} ({type(exc).__name__})",
               "bound": float("nan"), "lmi": float("nan"), "achieved": float("nan"), "gain": float("nan"),
               "solver": "-", "calls": 0, "lower": float("nan")})


def scale_rows(sizes, budget: float, rmax: float | None = None) -> None:
    """H-inf + half-plane + disk (+ a prescribed r_max ``rmax`` rad/s on the plant with an S_T, :func:`scale_plant`)
    at 40-80 states (issue 14 item 3): each path in a child process under the synthesis' own time budget (the
    row is stopped at budget + 120 s), same run; the time includes the independent certificate (with r_max:
    its certified r_max bisection)."""
    what = "" if rmax is None else f" + r_max {rmax:g} rad/s (S_T on the first two 3-blocks)"
    print(f"\nH-inf + half-plane 0.05 + disk 5{what} on random_plant(n), time budget {budget:g} s per synthesis; "
          "certified: the reported bound (SCS: the closed loop's own certificate), LMI level: the common-X "
          "LMIs' certified level (today's bound, same solve); gap: level / best certified level of the row - 1; "
          "lower: the Riccati optimum of H-inf alone")
    print(f"{'n':>4} {'path':<20} {'outcome':<10} {'time s':>8} {'certified':>11} {'gap':>9} {'LMI level':>11} "
          f"{'gap':>9} {'achieved':>11} {'lower':>9} {'||K||_2':>8} {'calls':>5} solver")
    ctx = mp.get_context("spawn")
    for n in sizes:
        rows = []
        for label, kw in SCALE_PATHS:
            if kw.get("large_problem") is False and n >= LARGE_PROBLEM_STATES:
                continue   # interior point at 80 states: see SCALE_PATHS
            q = ctx.Queue()
            proc = ctx.Process(target=_scale_child, args=(n, budget, kw, q, rmax))
            proc.start()
            try:
                out = q.get(timeout=budget + 120.0)
            except queue.Empty:  # the child overran its own budget
                out = {"t": budget + 120.0, "outcome": "row stopped", "bound": float("nan"), "lmi": float("nan"),
                       "achieved": float("nan"), "gain": float("nan"), "solver": "-", "calls": 0,
                       "lower": float("nan")}
            finally:
                proc.join(timeout=5.0)
                if proc.is_alive():
                    proc.terminate()
                    proc.join()
            rows.append((label, out))
        best = min((o["bound"] for _, o in rows if o["bound"] == o["bound"]), default=float("nan"))
        for label, o in rows:
            print(f"{n:>4} {label:<20} {o['outcome']:<10} {o['t']:>8.1f} {o['bound']:>11.8g} "
                  f"{o['bound'] / best - 1:>9.2e} {o['lmi']:>11.8g} {o['lmi'] / best - 1:>9.2e} {o['achieved']:>11.8g} "
                  f"{o['lower']:>9.6g} {o['gain']:>8.4g} {o['calls']:>5} {o['solver']}", flush=True)


def main(argv: list[str]) -> None:
    time_limit, row_limit = 300.0, 900.0
    if "--time-limit" in argv:
        i = argv.index("--time-limit")
        time_limit = float(argv[i + 1])
        argv = argv[:i] + argv[i + 2:]
    if "--row-limit" in argv:
        i = argv.index("--row-limit")
        row_limit = float(argv[i + 1])
        argv = argv[:i] + argv[i + 2:]
    if "--riccati" in argv:
        argv.remove("--riccati")
        riccati_rows([int(a) for a in argv] or [10, 40, 80])
        return
    if "--scale" in argv:
        argv.remove("--scale")
        budget = 600.0
        if "--budget" in argv:
            i = argv.index("--budget")
            budget = float(argv[i + 1])
            argv = argv[:i] + argv[i + 2:]
        rmax = None
        if "--rmax" in argv:
            i = argv.index("--rmax")
            rmax = float(argv[i + 1])
            argv = argv[:i] + argv[i + 2:]
        scale_rows([int(a) for a in argv] or [40, 80], budget, rmax)
        return
    if "--regions" in argv:
        argv.remove("--regions")
        region_rows([(6, 0), (6, 1), (8, 0), (8, 1), (10, 0), (10, 1), (16, 0), (16, 1)])
        return
    sizes = [int(a) for a in argv] or [9, 11, 20, 40, 80]
    cybership()
    print(f"\nLMI synthesis time vs state dimension (s per call; H-inf minimised under a bound; solver time "
          f"limit {time_limit:g} s per solve, {row_limit:g} s per row)")
    print(f"{'n':>4} {'first':>9} {'cached':>9} {'rebuild':>9} {'rebuild/cached':>15} {'rebuild/first':>14} "
          f"{'gamma*':>8} {'iters':>6} {'solver':>8}  cones")
    for n in sizes:
        out = bench_row(n, time_limit, row_limit)
        if "time_limit" in out:
            print(f"{n:>4} time limit (row stopped after {out['time_limit']:.0f} s)", flush=True)
            continue
        if "error" in out:
            print(f"{n:>4} did not finish: {out['error']}", flush=True)
            continue
        print(f"{n:>4} {out['first']:>9.3f} {out['cached']:>9.3f} {out['rebuild']:>9.3f} "
              f"{out['rebuild'] / out['cached']:>15.2f} {out['rebuild'] / out['first']:>14.2f} {out['gamma']:>8.4f} "
              f"{out['iters']:>6} {out['solver']:>8}  {out['cones']}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
