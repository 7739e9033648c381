"""Batched closed loop: B runs of one vessel and one design advanced together, every block on
arrays of shape (n, B) (component-major, so that each row is a contiguous (B,) array), so that
Python's per-step overhead is paid once per batch instead of once per run.

The members of a batch differ only in what a capability campaign sweeps: the seed, the sea
state (H_s, T_p, direction), the drift coefficients, the current and the wind.  Everything
else (vessel, plant, timing, duration, sensors, estimator, controller, reference, allocation)
must be the same; :func:`simulate_batch` refuses a batch that mixes them.

Each block is the array form of the single-run block of :mod:`dpdesign.sim.loop`, written in
the same order of floating-point operations (the same equations: plant (2.63)-(2.72) by RK4,
IMU (3.15)-(3.29), the observer's FOH/ZOH discretisation of 4.4, the control law
(5.16)-(5.17), (5.44), the allocation of chapter 7 and the thrusters (E.5)-(E.8)), and the
random streams are the single run's, drawn per member from the same seeds in windows of
:data:`WINDOW` steps.  So a member's trajectory is the single run's up to rounding (BLAS
sums in another order, numpy's and math's elementary functions): tests/test_sim_batch.py
checks 1e-12 relative on the trajectories and 1e-9 on the metrics.

Allocation: the vectorised force allocation and inverse map of the whole batch
(:meth:`ThrustAllocator.map_demands`); the demands outside the thrusters' limits (rare in the
sea states a design can hold) go one by one through the scalar fast path
(:meth:`ThrustAllocator.allocate_one`), which the single run uses for every demand (and the
batch for every demand when it has at most :data:`SCALAR_ALLOCATION_MAX` members).

Metrics are accumulated per window over the analysed part (mean and M2 combined by Chan's
pairwise update, so that nothing of length n is kept unless the series are asked for): the
Table 6.3 indicators and the power/energy of 7.4.2 (:mod:`dpdesign.sim.metrics`), and the
capability quantities of a campaign: the largest horizontal distance of the total position from
the set-point (the position footprint), the largest heading error, and the thrust utilisation
(omega_i / omega_max,i)^2 (the thrust relative to the thruster's largest, T ~ omega^2 of (E.5)).

A member whose state stops being finite is a result, not an error: its status is
:attr:`RunStatus.DIVERGED` with the time of divergence; it is restarted at rest so that it does
not disturb the other members, and its metrics are not reported.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from enum import Enum
from typing import Callable

import numpy as np

from dpdesign.control.law import ControlLaw
from dpdesign.control.reference import reference_trajectory
from dpdesign.core.errors import SpecError
from dpdesign.modelling.constants import GRAVITY
from dpdesign.modelling.environment import SeaBatch
from dpdesign.modelling.plant import plant_model
from dpdesign.sim.actuation import AllocatedActuation
from dpdesign.sim.controller import DiscreteController
from dpdesign.sim.estimators import LinearObserverEstimator
from dpdesign.sim.loop import check_gains_match, make_actuation, sea_inputs
from dpdesign.sim.metrics import TABLE_SIGNALS, Indicators, RunMetrics
from dpdesign.sim.scenario import Scenario
from dpdesign.sim.thrusters import thruster_parameters

#: steps per window of the environment, the noise streams and the metric accumulators
WINDOW = 4096
#: batches up to this size allocate every demand by the scalar fast path
SCALAR_ALLOCATION_MAX = 12
#: a thruster counts as saturated when |omega| >= SATURATED * omega_max
SATURATED = 0.999


class RunStatus(str, Enum):
    """How a run ended."""

    OK = "ok"
    DIVERGED = "diverged"
    #: the low-frequency position left ``lost_offset_m`` of the set-point (the run was stopped)
    LOST = "lost"
    #: the simulation raised (a campaign records it and goes on)
    FAILED = "failed"


@dataclass(frozen=True)
class BatchMember:
    """One run of a batch: its scenario (only the swept sections may differ) and seed."""

    scenario: Scenario
    seed: int


@dataclass(frozen=True)
class CapabilityMetrics:
    """What a capability criterion looks at, over the analysed window."""

    max_offset_m: float          # max over t of |(x, y)_total - (x_d, y_d)|
    max_heading_err_deg: float   # max over t of |psi_total - psi_d| (wrapped)
    util_peak: float             # max over t and i of the thrust utilisation (omega_i / omega_max,i)^2
    util_mean: float             # mean over t of max_i (omega_i / omega_max,i)^2
    saturated_fraction: float    # fraction of t with max_i |omega_i| >= SATURATED omega_max,i


@dataclass(frozen=True)
class BatchRun:
    """One member's outcome: status, time of divergence or loss (s, or None), metrics (None unless OK),
    and the recorded series when asked for."""

    seed: int
    status: RunStatus
    diverged_at_s: float | None
    metrics: RunMetrics | None
    capability: CapabilityMetrics | None
    columns: dict[str, np.ndarray] | None = None


@dataclass(frozen=True)
class BatchResult:
    runs: tuple[BatchRun, ...]
    t: np.ndarray | None
    thrusters: tuple[str, ...]
    wall_s: float
    n_steps: int
    step_s: float
    meta: dict = field(default_factory=dict)


# --------------------------------------------------------------------------------------------
# the blocks, array form (each mirrors its single-run class operation by operation)

class BatchPlant:
    """RK4 of (2.63)-(2.72) on 6 arrays (B,) (:class:`dpdesign.modelling.plant.PlantDynamics`)."""

    def __init__(self, scn: Scenario):
        m = plant_model(scn.vessel, scn.plant.kind, scn.plant.nonlinear, scn.plant.coriolis)
        self._Mi = tuple(float(v) for v in m.M_inv.ravel())
        self._DL = tuple(float(v) for v in m.D_L.ravel())
        self._G = tuple(float(v) for v in m.G.ravel())
        self._hasG = bool(np.any(m.G != 0))
        self._nl = m.nl
        self._has_nl = any(c != 0.0 for c in m.nl)
        self._crb = (m.mass_kg, m.x_g_m, *m.added) if m.coriolis else None

    def derivative(self, s, tau, nu_c):
        x, y, psi, u, v, r = s
        d = self._DL
        fx = tau[0] - (d[0] * u + d[1] * v + d[2] * r)
        fy = tau[1] - (d[3] * u + d[4] * v + d[5] * r)
        fn = tau[2] - (d[6] * u + d[7] * v + d[8] * r)
        ur, vr = u - nu_c[0], v - nu_c[1]
        if self._has_nl:
            c = self._nl
            aur, avr, ar = np.abs(ur), np.abs(vr), np.abs(r)
            fx = fx + (c[1] * aur + c[2] * ur * ur) * ur
            fy = fy + ((c[4] * avr + c[5] * ar) * vr + (c[7] * avr + c[8] * ar) * r)
            fn = fn + ((c[10] * avr + c[11] * ar) * vr + (c[13] * avr + c[14] * ar) * r)
        if self._crb is not None:
            mass, xg, Xu, Yv, Yr = self._crb
            fx = fx - (-mass * (v + xg * r) * r + (Yv * vr + Yr * r) * r)
            fy = fy - (mass * u * r - Xu * ur * r)
            fn = fn - (mass * xg * u * r + (Xu - Yv) * ur * vr - Yr * ur * r)
        if self._hasG:
            g = self._G
            fx = fx - (g[0] * x + g[1] * y + g[2] * psi)
            fy = fy - (g[3] * x + g[4] * y + g[5] * psi)
            fn = fn - (g[6] * x + g[7] * y + g[8] * psi)
        Mi = self._Mi
        c, sn = np.cos(psi), np.sin(psi)
        return (c * u - sn * v, sn * u + c * v, r,
                Mi[0] * fx + Mi[1] * fy + Mi[2] * fn,
                Mi[3] * fx + Mi[4] * fy + Mi[5] * fn,
                Mi[6] * fx + Mi[7] * fy + Mi[8] * fn)

    def step(self, s, tau, nu_c, h: float):
        f = self.derivative
        h2 = 0.5 * h
        k1 = f(s, tau, nu_c)
        k2 = f(tuple(a + h2 * b for a, b in zip(s, k1)), tau, nu_c)
        k3 = f(tuple(a + h2 * b for a, b in zip(s, k2)), tau, nu_c)
        k4 = f(tuple(a + h * b for a, b in zip(s, k3)), tau, nu_c)
        h6 = h / 6.0
        return [a + h6 * (b1 + 2.0 * b2 + 2.0 * b3 + b4) for a, b1, b2, b3, b4 in zip(s, k1, k2, k3, k4)]


class _Streams:
    """The noise of the single run's sensors for every member, drawn window by window: the
    position noise (n + 1 rows of 3), then the accelerometer and the gyro noise (likewise), all
    from ``default_rng([seed, 0x5E45])`` as :class:`~dpdesign.sim.sensors.PositionSensor` and
    :class:`~dpdesign.sim.sensors.Imu` draw them (three generators started at the states after
    the earlier draws, so that a window of each is the same numbers as the single run's rows)."""

    def __init__(self, seeds: list[int], n_rows: int):
        self.gens: list[list[np.random.Generator]] = []
        for seed in seeds:
            rng = np.random.default_rng([seed, 0x5E45])
            gens = []
            for _ in range(3):
                g = np.random.Generator(type(rng.bit_generator)())
                g.bit_generator.state = rng.bit_generator.state
                gens.append(g)
                for k in range(0, n_rows, WINDOW):          # advance past this stream
                    rng.standard_normal((min(WINDOW, n_rows - k), 3))
            self.gens.append(gens)

    def window(self, which: int, m: int) -> np.ndarray:
        """The next ``m`` rows of stream ``which`` (0 position, 1 accelerometer, 2 gyro): (m, 3, B)."""
        return np.stack([g[which].standard_normal((m, 3)) for g in self.gens], axis=2)


class BatchSensors:
    """Position reference and IMU of every member (:class:`PositionSensor`, :class:`Imu`)."""

    def __init__(self, scn: Scenario, h: float, B: int):
        ps, im = scn.sensors.position, scn.sensors.imu
        self.n_rate = max(1, int(round(1.0 / (ps.rate_hz * h))))
        self.p_delay = int(round(ps.delay_s / h))
        self.p_std = np.asarray(ps.noise_std, dtype=float)
        self.imu, self.h = im, h
        self.i_delay = int(round(im.delay_s / h))
        self._pbuf: list = [None] * (self.p_delay + 1)
        self._ibuf: list = [(np.zeros(B), np.zeros(B), np.zeros(B))] * (self.i_delay + 1)
        self._lp_a = math.exp(-h / im.T_lp_s)
        self._f_lp = None
        self._att = None
        self._prev = None
        self.pn = self.an = self.gn = None     # noise windows (m, 3, B)

    def load(self, pos: np.ndarray, acc: np.ndarray, gyro: np.ndarray) -> None:
        self.pn = pos * self.p_std[None, :, None]
        self.an = acc * self.imu.acc_noise_std
        self.gn = gyro * self.imu.gyro_noise_std

    def position(self, k: int, j: int, eta_t):
        nb = self.p_delay + 1
        n = self.pn[j]
        self._pbuf[k % nb] = (eta_t[0] + n[0], eta_t[1] + n[1], eta_t[2] + n[2])
        i = k - self.p_delay
        if i < 0 or i % self.n_rate != 0:
            return None
        return self._pbuf[i % nb]

    def imu_sample(self, k: int, j: int, acc_x, acc_y, u, v, r, phi, theta):
        sp = self.imu
        g = GRAVITY
        fx = acc_x - r * v + g * np.sin(theta)
        fy = acc_y + r * u - g * np.sin(phi) * np.cos(theta)
        fz = -g * np.cos(phi) * np.cos(theta)
        n = self.an[j]
        fx = fx + (sp.acc_bias[0] + n[0])
        fy = fy + (sp.acc_bias[1] + n[1])
        fz = fz + n[2]
        gn = self.gn[j]
        r_m = r + gn[0]
        if sp.compensator == "none":
            ax, ay = fx, fy
        else:
            if sp.compensator == "static":
                if self._f_lp is None:
                    self._f_lp = [fx, fy, fz]
                a = self._lp_a
                lp = self._f_lp
                lp[0] = a * lp[0] + (1 - a) * fx
                lp[1] = a * lp[1] + (1 - a) * fy
                lp[2] = a * lp[2] + (1 - a) * fz
                ph, th = np.arctan2(-lp[1], -lp[2]), np.arctan2(lp[0], np.sqrt(lp[1] * lp[1] + lp[2] * lp[2]))
            else:
                ph_a, th_a = np.arctan2(-fy, -fz), np.arctan2(fx, np.sqrt(fy * fy + fz * fz))
                kc, h = sp.k_c, self.h
                if self._att is None:
                    self._att, self._prev = [phi, theta], (phi, theta)
                att, prev = self._att, self._prev
                att[0] = att[0] + ((phi - prev[0]) + h * (gn[1] + kc * (ph_a - att[0])))
                att[1] = att[1] + ((theta - prev[1]) + h * (gn[2] + kc * (th_a - att[1])))
                ph, th = att
                self._prev = (phi, theta)
            ax = fx - g * np.sin(th)                       # (3.29)
            ay = fy + g * np.sin(ph) * np.cos(th)
        if self.i_delay == 0:
            return ax, ay, r_m
        nb = self.i_delay + 1
        slot = k % nb
        self._ibuf[slot] = (ax, ay, r_m)
        return self._ibuf[(k - self.i_delay) % nb] if k >= self.i_delay else self._ibuf[slot]

    def reset(self, idx: np.ndarray, phi, theta) -> None:
        """Restart the compensator state of members ``idx`` (after a divergence)."""
        if self._att is not None:
            self._att = [self._att[0].copy(), self._att[1].copy()]
            self._att[0][idx], self._att[1][idx] = phi[idx], theta[idx]


class BatchObserver:
    """:class:`LinearObserverEstimator` with z of shape (n_z, B) (its Phi, Gamma, G2, C, D)."""

    def __init__(self, scn: Scenario, h: float):
        mats = scn.estimator.observer
        one = LinearObserverEstimator(mats, h)          # validates and discretises
        self.name = one.name
        self.Phi, self.Gamma, self.G2 = one.Phi, one.Gamma, one.G2
        self.C6, self.C69, self.D69 = one.C[:6].copy(), one.C[6:9].copy(), one.D[6:9].copy()
        self.C3 = one.C[:3]
        n = mats.A.shape[0]
        self.ix = np.array([k for k in range(0, n - 1) if mats.S_z[k, k + 1] == 1.0 and mats.S_z[k + 1, k] == -1.0],
                           dtype=int)
        self.iy = self.ix + 1
        taus = ("tau_surge", "tau_sway", "tau_yaw")
        meas = ("y_x", "y_y", "y_psi", "y_r", "y_udot", "y_vdot")
        self.tau_idx = [(taus.index(nm), i) for i, nm in enumerate(mats.inputs) if nm in taus]
        self.meas = [(meas.index(nm), i) for i, nm in enumerate(mats.inputs) if nm not in taus]
        self.n_in = len(mats.inputs)
        self.n = n

    def initialise(self, eta0: np.ndarray, B: int) -> None:
        sol, *_ = np.linalg.lstsq(self.C3, np.asarray(eta0, dtype=float), rcond=None)
        self.z0 = sol
        self.z = np.repeat(sol[:, None], B, axis=1)
        self.u = np.zeros((self.n_in, B))
        self.y = [np.full(B, float(eta0[i])) for i in range(3)]
        self.fresh = np.ones(B, dtype=bool)

    def _rotate(self, z, c, s):
        out = z.copy()
        zx, zy = z[self.ix], z[self.iy]
        out[self.ix] = c * zx - s * zy
        out[self.iy] = s * zx + c * zy
        return out

    def estimate(self, y_eta, ax, ay, r_m):
        if y_eta is not None:
            self.y = y_eta
        y0, y1, psi = self.y
        c, s = np.cos(psi), np.sin(psi)
        self.cs = (c, s)
        u = self.u
        vals = (c * y0 + s * y1, -s * y0 + c * y1, psi, r_m, ax, ay)
        for j, i in self.meas:
            u[i] = vals[j]
        zb = self._rotate(self.z, c, -s)
        if self.fresh.any():
            f = self.fresh
            zb[:, f] = zb[:, f] - self.G2 @ u[:, f]
            self.fresh = np.zeros_like(f)
        self.zb = zb
        self.xb = xb = zb + self.G2 @ u
        e6 = self.C6 @ xb
        return (c * e6[0] - s * e6[1], s * e6[0] + c * e6[1], e6[2]), e6[3:6]

    def propagate(self, tau):
        u = self.u
        for j, i in self.tau_idx:
            u[i] = tau[j]
        nud = self.C69 @ self.xb + self.D69 @ u
        c, s = self.cs
        self.z = self._rotate(self.Phi @ self.zb + self.Gamma @ u, c, s)
        return nud

    def reset(self, idx: np.ndarray) -> None:
        self.z[:, idx] = self.z0[:, None]
        self.fresh[idx] = True


class BatchPerfect:
    name = "perfect"

    def estimate_truth(self, s, nud):
        self._nud = nud
        return (s[0], s[1], s[2]), np.array(s[3:6])

    def propagate(self, tau):
        return np.array(self._nud)

    def reset(self, idx):
        pass


class BatchController:
    """:class:`DiscreteController` with xi (3, B) and a_f (n_a, B)."""

    def __init__(self, law: ControlLaw, T_c: float, feedforward: bool, B: int):
        one = DiscreteController(law, T_c, feedforward)
        self.Ki, self.Kp, self.Kd, self.Ka = one.Ki, one.Kp, one.Kd, one.Ka
        self.n_a, self.Phi_f, self.Gamma_f = one.n_a, one.Phi_f, one.Gamma_f
        self.T_c, self.feedforward, self.M, self.D = T_c, feedforward, one.M, one.D
        self.xi = np.zeros((3, B))
        self.a_f = np.zeros((self.n_a, B))

    def output(self, eta_h, nu_h, eta_d, nu_d, nud_d):
        e = np.array([eta_h[0] - eta_d[0], eta_h[1] - eta_d[1], eta_h[2] - eta_d[2]])
        e[2] = (e[2] + math.pi) % (2.0 * math.pi) - math.pi
        nu_e = nu_h - nu_d[:, None]
        c, s = np.cos(eta_h[2]), np.sin(eta_h[2])
        xi = self.xi
        RTxi = np.array([c * xi[0] + s * xi[1], -s * xi[0] + c * xi[1], xi[2]])
        RTe = np.array([c * e[0] + s * e[1], -s * e[0] + c * e[1], e[2]])
        tau = -(self.Ki @ RTxi) - self.Kp @ RTe - self.Kd @ nu_e
        if self.n_a:
            tau -= self.Ka @ self.a_f
        if self.feedforward:
            tau += (self.M @ nud_d + self.D @ nu_d)[:, None]
        self._e = e
        return tau

    def advance(self, y_a) -> None:
        if self.n_a:
            self.a_f = self.Phi_f @ self.a_f + self.Gamma_f @ y_a
        self.xi = self.xi + self.T_c * self._e

    def reset(self, idx: np.ndarray) -> None:
        self.xi[:, idx] = 0.0
        self.a_f[:, idx] = 0.0


class BatchThrusters:
    """Allocation of the batch and the rate-limited thrusters (:class:`AllocatedActuation`,
    :class:`~dpdesign.sim.thrusters.ThrusterBank`) with omega, delta of shape (p, B)."""

    def __init__(self, act: AllocatedActuation, scn: Scenario, B: int):
        self.allocator = act.allocator
        self.names, self.p = act.names, act.p
        self.par = thruster_parameters(scn.vessel)
        self.limits = scn.allocation.rate_limits
        self.wmax = np.array([t.max_shaft_speed_hz for t in self.allocator.model.thrusters])
        self.omega = np.zeros((self.p, B))
        self.delta = np.zeros((self.p, B))
        self.omega_sp = np.zeros((self.p, B))
        self.delta_sp = np.zeros((self.p, B))
        self.n_scalar = 0

    def command(self, tau_c) -> None:
        T = np.ascontiguousarray(tau_c.T)
        if T.shape[0] <= SCALAR_ALLOCATION_MAX:         # cheaper than the vectorised call's overhead
            omega, delta = np.empty((T.shape[0], self.p)), np.empty((T.shape[0], self.p))
            for b in range(T.shape[0]):
                r = self.allocator.allocate_one(T[b])
                omega[b], delta[b] = r.omega_hz, r.delta_rad
            self.omega_sp, self.delta_sp = omega.T, delta.T
            self.n_scalar += T.shape[0]
            return
        _, sp, ok = self.allocator.map_demands(T)
        omega = np.clip(sp.omega_hz, -self.wmax[None, :], self.wmax[None, :])
        delta = sp.delta_rad
        bad = np.flatnonzero(~ok)
        if bad.size:
            omega, delta = omega.copy(), delta.copy()
            for b in bad:
                r = self.allocator.allocate_one(T[b])
                omega[b], delta[b] = r.omega_hz, r.delta_rad
            self.n_scalar += bad.size
        self.omega_sp, self.delta_sp = omega.T, delta.T

    def track(self, h: float) -> None:
        dw, dd = self.limits.shaft_hz_per_s * h, self.limits.rudder_rad_s * h
        for i, par in enumerate(self.par):
            w = np.minimum(np.maximum(self.omega_sp[i], -par[11]), par[11])
            e = w - self.omega[i]
            self.omega[i] = self.omega[i] + np.minimum(np.maximum(e, -dw), dw)
            if par[0]:
                d = np.minimum(np.maximum(self.delta_sp[i], -par[12]), par[12])
                e = d - self.delta[i]
                self.delta[i] = self.delta[i] + np.minimum(np.maximum(e, -dd), dd)

    def tau(self):
        X = Y = N = 0.0
        for i, par in enumerate(self.par):
            rud, lx, ly, kTp, kTn, kLw, kL1, kL2, kDw, kD1, kD2 = par[:11]
            w = self.omega[i]
            pos = w >= 0
            T = np.where(pos, kTp * w * w, -kTn * w * w)
            if rud:
                d = self.delta[i]
                ad = np.abs(d)
                fy = np.where(pos, T * (1 + kLw * w) * (kL1 + kL2 * ad) * d, 0.0)
                fx = np.where(pos, T - T * (1 + kDw * w) * (kD1 * ad + kD2 * d * d), T)
            else:
                fx, fy = 0.0 * T, T
            X = X + fx
            Y = Y + fy
            N = N + (lx * fy - ly * fx)
        return np.array([X, Y, N])

    def reset(self, idx: np.ndarray) -> None:
        self.omega[:, idx] = 0.0
        self.delta[:, idx] = 0.0


class BatchIdeal:
    names: tuple[str, ...] = ()
    p = 0

    def __init__(self, B: int):
        self._tau = np.zeros((3, B))
        self.omega = np.zeros((0, B))
        self.n_scalar = 0

    def command(self, tau_c) -> None:
        self._tau = np.array(tau_c, dtype=float)

    def track(self, h):
        pass

    def tau(self):
        return self._tau

    def reset(self, idx):
        self._tau[:, idx] = 0.0


# --------------------------------------------------------------------------------------------
# the environment of every member

class _Environment:
    """The wave components of every member, drawn as :func:`dpdesign.sim.loop.environment`
    draws them (same seeds), in one :class:`~dpdesign.modelling.environment.SeaBatch`."""

    def __init__(self, members: list[BatchMember], h: float):
        items = [sea_inputs(m.scenario, m.seed) for m in members]
        self.sea = SeaBatch([i[0] for i in items], [i[1] for i in items], [i[2] for i in items],
                            [i[3] for i in items], h)

    def window(self, t: np.ndarray):
        _, pos, vel, acc, fd = self.sea.window(t)
        return pos, vel, acc, fd


class _Accumulator:
    """Mean, M2, sum of squares, max and min per (signal, member) over consecutive windows
    (Chan et al.'s pairwise update of the mean and M2)."""

    def __init__(self, nsig: int, B: int):
        self.n = 0
        self.mean = np.zeros((nsig, B))
        self.m2 = np.zeros((nsig, B))
        self.sq = np.zeros((nsig, B))

    def add(self, y: np.ndarray) -> None:       # y: (m, nsig, B)
        m = y.shape[0]
        if m == 0:
            return
        mb = np.mean(y, axis=0)
        m2b = np.sum((y - mb[None]) ** 2, axis=0)
        n = self.n + m
        delta = mb - self.mean
        self.mean = self.mean + delta * (m / n)
        self.m2 = self.m2 + m2b + delta * delta * (self.n * m / n)
        self.sq = self.sq + np.sum(y * y, axis=0)
        self.n = n


def _check_batch(members: list[BatchMember]) -> Scenario:
    if not members:
        raise ValueError("a batch needs at least one member")
    base = members[0].scenario
    same = ("duration_s", "analysis_start_s", "timing", "plant", "sensors", "controller", "reference",
            "allocation")
    for m in members[1:]:
        s = m.scenario
        for key in same:
            if getattr(s, key) != getattr(base, key):
                raise SpecError(str(s.path), key, f"the same {key} as the other runs of the batch "
                                f"({getattr(base, key)!r})", f"{getattr(s, key)!r}")
        if s.vessel is not base.vessel and s.vessel.sha256 != base.vessel.sha256:
            raise SpecError(str(s.path), "vessel", f"the vessel of the batch ({base.vessel.name})", s.vessel.name)
        if (s.estimator.kind, s.estimator.thrust_input) != (base.estimator.kind, base.estimator.thrust_input) or \
                s.estimator.observer is not base.estimator.observer:
            raise SpecError(str(s.path), "estimator", "the estimator of the other runs of the batch",
                            f"{s.estimator.kind} ({s.estimator.source})")
    return base


def batch_supported(scn: Scenario, law: ControlLaw) -> bool:
    """Whether :func:`simulate_batch` runs this scenario and law (the backstepping law of 5.5
    is run one member at a time by the single-run simulator)."""
    return law.backstepping is None


def simulate_batch(members: list[BatchMember], law: ControlLaw, alpha_max_deg: float | None = None,
                   keep_series: bool = False, progress: Callable[[float], None] | None = None,
                   lost_offset_m: float | None = None) -> BatchResult:
    """Run the members together with the controller of ``law`` (module docstring).

    ``keep_series``: also return, per member, the series x, y, psi, x_lf, y_lf, psi_lf,
    tau_surge, tau_sway, tau_yaw and omega_<thruster> on the whole grid.
    ``lost_offset_m``: a member whose low-frequency position is farther than this from the
    set-point (checked every second) is stopped: its status is :attr:`RunStatus.LOST` with the
    time, its thrust demand is zero from then on (the allocation costs nothing), no metrics.
    """
    with np.errstate(over="ignore", invalid="ignore"):     # a diverging member is detected and recorded
        return _simulate_batch(members, law, alpha_max_deg, keep_series, progress, lost_offset_m)


def _simulate_batch(members, law, alpha_max_deg, keep_series, progress, lost_offset_m) -> BatchResult:
    scn = _check_batch(members)
    check_gains_match(scn, law)
    if not batch_supported(scn, law):
        raise ValueError(f"{law.name}: the backstepping law is not batched; run it with dpdesign.sim.loop.simulate")
    wall0 = time.perf_counter()
    B = len(members)
    h, n = scn.step_s, scn.n_steps
    t = np.arange(n + 1) * h
    ref = reference_trajectory(scn.reference.setpoints, scn.reference.cor_m, t)
    eta_d, nu_d, nud_d = ref.eta_d, ref.nu_d, ref.nud_d
    env = _Environment(members, h)
    streams = _Streams([m.seed for m in members], n + 1)
    sens = BatchSensors(scn, h, B)
    plant = BatchPlant(scn)
    if scn.estimator.kind == "perfect":
        est = BatchPerfect()
        observer = None
    else:
        est = observer = BatchObserver(scn, h)
        observer.initialise(eta_d[0], B)
    act0 = make_actuation(scn, alpha_max_deg)
    act = BatchThrusters(act0, scn, B) if isinstance(act0, AllocatedActuation) else BatchIdeal(B)
    thr = tuple(act.names)
    p = len(thr)
    ctrl = BatchController(law, h * scn.timing.control_every, scn.controller.feedforward, B)
    cur_v = np.array([m.scenario.current.speed_m_s for m in members])
    cur_b = np.array([m.scenario.current.direction_rad for m in members])
    has_cur = bool(np.any(cur_v != 0))
    winds = [m.scenario.wind for m in members]
    has_wind = any(w.speed_m_s != 0.0 for w in winds)
    if has_wind:
        wk = {k: np.array([getattr(w, k) for w in winds]) for k in
              ("speed_m_s", "direction_rad", "rho_a", "A_T_m2", "A_L_m2", "length_m", "c_x", "c_y", "c_n")}
        wk["on"] = (wk["speed_m_s"] != 0.0).astype(float)
    zero = np.zeros(B)

    S = [np.full(B, float(eta_d[0, 0])), np.full(B, float(eta_d[0, 1])), np.full(B, float(eta_d[0, 2])),
         zero.copy(), zero.copy(), zero.copy()]
    S0 = [a.copy() for a in S]
    tau_applied = np.zeros((3, B))
    tau_c = np.zeros((3, B))
    every = scn.timing.control_every
    acc_est = scn.controller.acceleration_input == "estimate"
    produced = scn.estimator.thrust_input == "produced"
    alive = np.ones(B, dtype=bool)
    div_at = np.full(B, np.nan)
    lost = np.zeros(B, dtype=bool)
    lost_check = max(1, int(round(1.0 / h)))
    # recorded: 0-2 eta_total, 3-5 eta_lf, 6-8 tau, 9.. omega
    nsig = 9 + p
    i0 = int(np.searchsorted(t, scn.analysis_start_s - 1e-9))
    acc = _Accumulator(nsig, B)
    peak = np.zeros((p, B))
    energy = np.zeros((p, B))
    last_pw = None
    off_max = np.zeros(B)
    head_max = np.zeros(B)
    util_peak = np.zeros(B)
    util_sum = np.zeros(B)
    sat_n = np.zeros(B)
    wmax = act.wmax if p else np.zeros(0)
    series = [] if keep_series else None
    report_every = max(1, n // 50)
    ya = np.zeros((3, B))
    nu_c = (zero, zero, zero)
    tw = (0.0, 0.0, 0.0)
    def diverge(bad: np.ndarray, k: int, wp) -> None:
        """Record the members ``bad`` as diverged at t_k and restart them at rest (all blocks)."""
        new = alive & bad
        div_at[new] = k * h
        alive[new] = False
        dead = np.flatnonzero(bad)
        for a, a0 in zip(S, S0):
            a[dead] = a0[dead]
        tau_applied[:, dead] = 0.0
        est.reset(dead)
        ctrl.reset(dead)
        act.reset(dead)
        sens.reset(dead, wp[3], wp[4])

    for k0 in range(0, n + 1, WINDOW):
        k1 = min(n + 1, k0 + WINDOW)
        m = k1 - k0
        wpos, wvel, wacc, fdw = env.window(t[k0:k1])
        sens.load(streams.window(0, m), streams.window(1, m), streams.window(2, m))
        rec = np.empty((m, nsig, B))
        for j in range(m):
            k = k0 + j
            psi = S[2]
            if has_cur:
                nu_c = (cur_v * np.cos(cur_b - psi), cur_v * np.sin(cur_b - psi), zero)
            if has_wind:
                ur = wk["speed_m_s"] * np.cos(wk["direction_rad"] - psi) - S[3]
                vr = wk["speed_m_s"] * np.sin(wk["direction_rad"] - psi) - S[4]
                g = np.arctan2(vr, ur)
                q = 0.5 * wk["rho_a"] * (ur * ur + vr * vr) * wk["on"]
                tw = (q * wk["c_x"] * np.cos(g) * wk["A_T_m2"], q * wk["c_y"] * np.sin(g) * wk["A_L_m2"],
                      q * wk["c_n"] * np.sin(2.0 * g) * wk["A_L_m2"] * wk["length_m"])
            fk = fdw[j]
            tau_env = (tau_applied[0] + fk[0] + tw[0], tau_applied[1] + fk[1] + tw[1], tau_applied[2] + fk[2] + tw[2])
            d = plant.derivative(S, tau_env, nu_c)
            nud = d[3:]
            cp, sp = np.cos(psi), np.sin(psi)
            wp, wv, wa = wpos[j], wvel[j], wacc[j]
            eta_t = (S[0] + cp * wp[0] - sp * wp[1], S[1] + sp * wp[0] + cp * wp[1], S[2] + wp[2])
            y_eta = sens.position(k, j, eta_t)
            ax, ay, r_m = sens.imu_sample(k, j, nud[0] + wa[0], nud[1] + wa[1], S[3] + wv[0], S[4] + wv[1],
                                          S[5] + wv[2], wp[3], wp[4])
            if observer is not None:
                eta_h, nu_h = observer.estimate(y_eta, ax, ay, r_m)
            else:
                eta_h, nu_h = est.estimate_truth(S, nud)
            control = k % every == 0
            if control:
                tau_c = ctrl.output(eta_h, nu_h, eta_d[k], nu_d[k], nud_d[k])
                if not alive.all():
                    tau_c[:, ~alive] = 0.0
                fin = np.isfinite(tau_c[0] + tau_c[1] + tau_c[2])
                if not fin.all():                  # non-finite before the state is: diverged now
                    diverge(~fin, k, wp)
                    tau_c[:, ~fin] = 0.0
                act.command(tau_c)
            r = rec[j]
            if p:
                r[9:] = act.omega
            if k < n:
                act.track(h)
            tau_applied = act.tau()
            nud_h = est.propagate(tau_applied if produced else tau_c)
            if control:
                if acc_est:
                    ya = nud_h
                else:
                    ya = np.array([ax, ay, zero])
                ctrl.advance(ya)
            r[0], r[1], r[2] = eta_t
            r[3], r[4], r[5] = S[0], S[1], S[2]
            r[6:9] = tau_applied
            if k == n:
                break
            tau_env = (tau_applied[0] + fk[0] + tw[0], tau_applied[1] + fk[1] + tw[1], tau_applied[2] + fk[2] + tw[2])
            S = plant.step(S, tau_env, nu_c, h)
            if progress is not None and k % report_every == 0:
                progress(k / n)
            fin = np.isfinite(S[0] + S[1] + S[2] + S[3] + S[4] + S[5])
            if not fin.all():
                diverge(~fin, k, wp)
            if lost_offset_m is not None and k % lost_check == 0:
                far = np.hypot(S[0] - eta_d[k + 1, 0], S[1] - eta_d[k + 1, 1]) > lost_offset_m
                far &= alive
                if far.any():
                    div_at[far] = (k + 1) * h
                    alive[far] = False
                    lost[far] = True
        if keep_series:
            series.append(rec.copy())
        # the analysed part of this window
        a = max(0, i0 - k0)
        if a < m:
            y = rec[a:]
            acc.add(y)
            tk = t[k0 + a:k1]
            dx, dy = y[:, 0] - eta_d[k0 + a:k1, 0, None], y[:, 1] - eta_d[k0 + a:k1, 1, None]
            off_max = np.maximum(off_max, np.max(np.sqrt(dx * dx + dy * dy), axis=0))
            de = (y[:, 2] - eta_d[k0 + a:k1, 2, None] + math.pi) % (2.0 * math.pi) - math.pi
            head_max = np.maximum(head_max, np.max(np.abs(de), axis=0))
            if p:
                om = y[:, 9:]
                pw = np.abs(om) ** 3
                peak = np.maximum(peak, np.max(pw, axis=0))
                if last_pw is not None:
                    energy += 0.5 * (pw[0] + last_pw[1]) * (tk[0] - last_pw[0])
                energy += np.sum(0.5 * (pw[1:] + pw[:-1]) * np.diff(tk)[:, None, None], axis=0)
                last_pw = (tk[-1], pw[-1])
                ws = np.max(np.abs(om) / wmax[None, :, None], axis=1)   # most loaded thruster
                ut = ws * ws                                             # thrust ratio (E.5): T ~ omega^2
                util_peak = np.maximum(util_peak, np.max(ut, axis=0))
                util_sum += np.sum(ut, axis=0)
                sat_n += np.sum(ws >= SATURATED, axis=0)
    cnt = acc.n
    std = np.sqrt(acc.m2 / (cnt - 1)) if cnt > 1 else np.zeros_like(acc.m2)
    rms = np.sqrt(acc.sq / cnt)
    names = list(TABLE_SIGNALS)
    runs = []
    full = np.concatenate(series, axis=0) if keep_series else None
    col_names = names + [f"omega_{x}" for x in thr]
    for b, mem in enumerate(members):
        cols = {nm: full[:, i, b].copy() for i, nm in enumerate(col_names)} if keep_series else None
        a_lbl = "" if alpha_max_deg is None else f"-a{alpha_max_deg:g}"
        if not alive[b]:
            status = RunStatus.LOST if lost[b] else RunStatus.DIVERGED
            runs.append(BatchRun(mem.seed, status, float(div_at[b]), None, None, cols))
            continue
        ind = {nm: Indicators(float(acc.mean[i, b]), float(std[i, b]), float(rms[i, b])) for i, nm in enumerate(names)}
        rm = RunMetrics(f"{law.name}{a_lbl}-s{mem.seed}", law.name, mem.seed, alpha_max_deg,
                        (float(t[i0]), float(t[-1])), ind,
                        {x: float(peak[i, b]) for i, x in enumerate(thr)},
                        {x: float(energy[i, b]) for i, x in enumerate(thr)})
        cap = CapabilityMetrics(float(off_max[b]), float(np.rad2deg(head_max[b])), float(util_peak[b]),
                                float(util_sum[b] / cnt) if p else 0.0, float(sat_n[b] / cnt) if p else 0.0)
        runs.append(BatchRun(mem.seed, RunStatus.OK, None, rm, cap, cols))
    meta = {"estimator": est.name, "scalar_allocations": int(act.n_scalar), "batch": B}
    return BatchResult(tuple(runs), t if keep_series else None, thr, time.perf_counter() - wall0, n, h, meta)
