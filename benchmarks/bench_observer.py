"""Benchmark: observer synthesis (gains + observer r_max + structured-P check) for the
IMU configuration with fourth-order wave models, against a naive rebuild baseline.

Fast path: closed-form notch gains, the shared certified RmaxSolver (direct Clarabel
problem built once, port-starboard symmetry reduction, balancing), and the structured P
parametrised on its constraint subspace.  Naive baseline (same run, same spec): gains by
generic pole placement (Ackermann with a numerically formed observability matrix), r_max
by dpdesign.certify.rmax.naive_rmax(verify=True): bisection rebuilding a full cvxpy problem at every
step (full symmetric P, no scaling, no symmetry, each step's P checked in float64) to the
same relative width, and the structured P imposed with explicit
equality constraints.  Prints times and ratios; never asserts on time.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import cvxpy as cp
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from dpdesign.certify.rmax import naive_rmax
from dpdesign.files.observer_spec import load_observer_spec
from dpdesign.modelling.kinematics import S as S_SKEW
from dpdesign.observer.consistent import structured_p_certificate
from dpdesign.observer.synth import consistent_from_spec, design_observer, observer_rmax

SPEC = ROOT / "specs" / "observers" / "cs2-imu.yaml"


def fast(spec):
    t0 = time.perf_counter()
    des = design_observer(spec)
    t1 = time.perf_counter()
    r = observer_rmax(des.system, spec.rmax_rtol)
    t2 = time.perf_counter()
    cons = consistent_from_spec(spec)
    st = structured_p_certificate(cons, *spec.consistent.yaw_rate_range_rad_s)
    t3 = time.perf_counter()
    return des, r, st, (t1 - t0, t2 - t1, t3 - t2)


def naive_gains(des):
    """Ackermann on each 5-state position subsystem (the generic route)."""
    out = []
    for d in des.tuning.position:
        m = 2 * d.p
        from dpdesign.observer.wave import cascade

        Aw, c = cascade(d.omega0_rad_s, d.zeta, m)
        A = np.zeros((m + 1, m + 1))
        A[:m, :m] = Aw
        C = np.hstack([c[0], [1.0]])[None, :]
        O = np.vstack([C @ np.linalg.matrix_power(A, k) for k in range(m + 1)])
        phi = np.zeros_like(A)
        for k, a in enumerate(d.den):
            phi += a * np.linalg.matrix_power(A, m + 1 - k)
        e = np.zeros(m + 1)
        e[-1] = 1.0
        out.append(phi @ np.linalg.solve(O, e))
    return out


def naive_structured(obs, rates):
    A0, A1 = obs.error_dynamics()
    n, ne = obs.n, obs.n_earth
    Sb = np.kron(np.eye(ne // 3), S_SKEW)
    P = cp.Variable((n, n), symmetric=True)
    s = cp.Variable()
    cons = [cp.trace(P) == n, P[:ne, :ne] @ Sb == Sb @ P[:ne, :ne], Sb @ P[:ne, ne:] == 0]
    for r in rates:
        Ao = A0 + r * A1
        cons.append(P @ Ao + Ao.T @ P << -s * np.eye(n))
    cp.Problem(cp.Maximize(s), cons).solve(solver="CLARABEL")
    return s.value


def main() -> None:
    spec = load_observer_spec(SPEC)
    fast(spec)  # warm-up (imports, JIT-free but first-call overheads)
    des, r, st, (tg, tr, ts) = fast(spec)
    total = tg + tr + ts
    print(f"IMU observer: {des.system.A.shape[0]} states (simplified 4.4), {st.P.shape[0]} states (4.3)")
    print(f"fast : gains {tg * 1e3:8.1f} ms  r_max {tr:6.3f} s  structured-P {ts:6.3f} s  total {total:6.3f} s "
          f"(target < 2 s)  r_max = {r.rmax_deg_s:.1f} deg/s, {r.solves} solves, structured-P {st.status}")
    t0 = time.perf_counter()
    naive_gains(des)
    ng = time.perf_counter() - t0
    t0 = time.perf_counter()
    rn, _ = naive_rmax(des.system.A, des.system.S_z, spec.rmax_rtol, verify=True)
    nr = time.perf_counter() - t0
    t0 = time.perf_counter()
    sn = naive_structured(consistent_from_spec(spec), st.yaw_rates_rad_s)
    ns = time.perf_counter() - t0
    ntot = ng + nr + ns
    print(f"naive: gains {ng * 1e3:8.1f} ms  r_max {nr:6.3f} s  structured-P {ns:6.3f} s  total {ntot:6.3f} s  "
          f"r_max = {np.rad2deg(rn):.1f} deg/s, structured margin {sn}")
    print(f"ratios naive/fast: gains {ng / tg:5.2f}  r_max {nr / tr:5.2f}  structured-P {ns / ts:5.2f}  "
          f"total {ntot / total:5.2f}")


if __name__ == "__main__":
    main()
