"""Plant-side physics of thrust-level devices (azimuths, tunnels given in thrust, plain main
propellers): each follows its set-points within its limits and delivers a force after its
losses, for B runs at once (arrays (p, B): device-major, one row per thruster).

Per device and step h (the thrust T is the propeller's, before losses; N):

* thrust: the set-point is held inside [-reverse_cap, cap] (:attr:`Thruster.thrust_cap_N`,
  :attr:`Thruster.reverse_cap_N`: the power limit included); T follows it as a first-order lag
  of time constant ``thrust_time_constant_s`` (exact discretisation 1 - exp(-h / T_c); 0 = no
  lag) and moves at most ``thrust_rate_N_s * h`` per step;
* azimuth (pod angle alpha, deg, 0 = ahead, positive towards starboard): moves towards its
  set-point at most ``azimuth_rate_deg_s * h`` per step, along the shorter way round when the
  pod is fully rotatable, otherwise inside the allowed sector it starts in (it never crosses an
  angle outside ``allowed_sectors_deg``, so it never sits in a forbidden sector);
* delivered force: ``efficiency * eta(direction) * eta(speed) * |T|`` along the force direction
  (an azimuth: alpha for T >= 0, alpha + 180 for an astern thrust; a fixed device: its
  ``direction_deg``, the sign of T), ``eta(direction)`` the vessel file's angle table
  (thruster-hull and thruster-thruster interaction), ``eta(speed)`` the speed table over the
  speed through the water |u - u_c| (a tunnel's loss with forward speed);
* generalised force (7.9)-(7.11): X = sum F_x, Y = sum F_y, N = sum (l_x F_y - l_y F_x);
* power P = P_rated (|T| / T_rated)^1.5 kW (:meth:`Thruster.power_kW`);
* failures (:mod:`dpdesign.sim.failures`): a device that failed to ``zero`` has T = 0 from the
  event on; a ``stuck`` one keeps the T and alpha it had.
"""

from __future__ import annotations

import numpy as np

from dpdesign.modelling.vessel import Thruster
from dpdesign.sim import device_kernel
from dpdesign.sim.failures import FailureMode

_NO_SPEED = np.zeros(0)


def _padded(tabs: list) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Tables ``(device, x, f)`` as the kernel's arrays: devices (k,), x and f padded (k, L), lengths (k,)."""
    L = max((x.size for _, x, _ in tabs), default=1)
    dev = np.array([i for i, _, _ in tabs], dtype=np.int64)
    X, Fv = np.zeros((len(tabs), L)), np.zeros((len(tabs), L))
    n = np.array([x.size for _, x, _ in tabs], dtype=np.int64)
    for q, (_, x, f) in enumerate(tabs):
        X[q, :x.size], Fv[q, :f.size] = x, f
    return dev, X, Fv, n


def _pod_sector(t: Thruster) -> tuple[float, float] | None:
    """The pod's range (from, to) deg with from < to <= from + 360, or None when fully rotatable."""
    if t.type != "azimuth" or t.fully_rotatable:
        return None
    for a, b in t.allowed_sectors_deg:
        if (0.0 - a) % 360.0 <= b - a:
            return float(a), float(b)
    return float(t.allowed_sectors_deg[0][0]), float(t.allowed_sectors_deg[0][1])


def initial_angle_deg(t: Thruster) -> float:
    """Where a device starts: its direction (fixed devices), 0 (ahead) when the pod may point
    there, else the middle of its first allowed sector."""
    if t.type != "azimuth":
        return float(t.direction_deg) if np.isfinite(t.direction_deg) else (90.0 if t.type == "tunnel" else 0.0)
    sec = _pod_sector(t)
    if sec is None or (0.0 - sec[0]) % 360.0 <= sec[1] - sec[0]:
        return 0.0
    return float(((sec[0] + sec[1]) / 2.0 + 180.0) % 360.0 - 180.0)


class DeviceBank:
    """The devices ``thrusters`` (all thrust-level) of B runs: state T (p, B) N and alpha (p, B)
    deg, set-points, failures per (device, member); see the module docstring."""

    def __init__(self, thrusters: tuple[Thruster, ...], B: int):
        bad = [t.name for t in thrusters if not t.thrust_level]
        if bad:
            raise ValueError(f"not thrust-level devices: {bad}")
        self.thrusters = thrusters
        self.names = tuple(t.name for t in thrusters)
        self.p, self.B = len(thrusters), B
        col = lambda vals: np.array(vals, dtype=float)[:, None]
        self.cap = col([t.thrust_cap_N for t in thrusters])
        self.rev = col([t.reverse_cap_N for t in thrusters])
        self.rate_T = col([t.thrust_rate_N_s for t in thrusters])
        self.tc = col([t.thrust_time_constant_s for t in thrusters])
        self.rate_a = col([t.azimuth_rate_deg_s for t in thrusters])
        self.eff = col([t.efficiency for t in thrusters])
        self.lx = col([float(t.position_m[0]) for t in thrusters])
        self.ly = col([float(t.position_m[1]) for t in thrusters])
        self.rot = np.array([t.type == "azimuth" for t in thrusters])
        self.sectors = [_pod_sector(t) for t in thrusters]
        a0 = col([initial_angle_deg(t) for t in thrusters])
        self.alpha = np.repeat(a0, B, axis=1)
        self.alpha0 = self.alpha.copy()
        self.T = np.zeros((self.p, B))
        self.T_sp = np.zeros((self.p, B))
        self.alpha_sp = self.alpha.copy()
        #: FailureMode per (device, member) or None; ``failed`` is the mask of any failure
        self.failed = np.zeros((self.p, B), dtype=bool)
        self.stuck = np.zeros((self.p, B), dtype=bool)
        self._cache: tuple | None = None      # (state version, speed, delivered, forces)
        self._version = 0
        self._any_failed = False
        # the pods apart: fully rotatable ones and those inside a range (from, to), as column arrays
        rot = np.flatnonzero(self.rot)
        self._rot_full = np.array([i for i in rot if self.sectors[i] is None], dtype=int)
        self._rot_sec = np.array([i for i in rot if self.sectors[i] is not None], dtype=int)
        self._sec_lo = np.array([self.sectors[i][0] for i in self._rot_sec], dtype=float)[:, None]
        self._sec_hi = np.array([self.sectors[i][1] for i in self._rot_sec], dtype=float)[:, None]
        self._track_h: tuple | None = None    # (h, lag, thrust step limit, azimuth step limits)
        # the efficiency tables as np.interp's arrays (those of AngleTable / SpeedTable.__call__)
        self._angle_tabs = []
        for i, t in enumerate(thrusters):
            if t.angle_efficiency is not None:
                a = np.asarray(t.angle_efficiency.angles_deg, dtype=float)
                v = np.asarray(t.angle_efficiency.values, dtype=float)
                self._angle_tabs.append((i, np.r_[a[-1] - 360.0, a, a[0] + 360.0], np.r_[v[-1], v, v[0]]))
        self._speed_tabs = [(i, np.asarray(t.speed_efficiency.speeds_m_s, dtype=float),
                             np.asarray(t.speed_efficiency.values, dtype=float))
                            for i, t in enumerate(thrusters) if t.speed_efficiency is not None]
        self._tables = (_padded(self._angle_tabs), _padded(self._speed_tabs))
        rp = np.array([t.rated_power_kW for t in thrusters], dtype=float)
        self._rated_P = np.where(np.isfinite(rp), rp, np.nan)[:, None]
        self._rated_T = np.array([t.rated_thrust_N if np.isfinite(t.rated_power_kW) else 1.0 for t in thrusters],
                                 dtype=float)[:, None]
        self._fixed = ~self.rot[:, None]
        self._fixed_p = ~self.rot                          # the same as (p,) arrays, for the kernels
        self._eff_p, self._lx_p, self._ly_p = self.eff[:, 0].copy(), self.lx[:, 0].copy(), self.ly[:, 0].copy()

    # ------------------------------------------------------------------ set-points and motion
    def set_points(self, T_sp: np.ndarray, alpha_sp_deg: np.ndarray) -> None:
        """New set-points (p, B): thrust N (signed), pod angle deg (ignored for fixed devices)."""
        self.T_sp = np.ascontiguousarray(np.clip(np.asarray(T_sp, dtype=float), -self.rev, self.cap))
        self.alpha_sp = np.ascontiguousarray(np.where(self.rot[:, None], np.asarray(alpha_sp_deg, dtype=float),
                                                      self.alpha))

    def track(self, h: float) -> None:
        """Move every working device towards its set-points for h seconds (module docstring;
        :func:`~dpdesign.sim.device_kernel.track`)."""
        c = self._track_h
        if c is None or c[0] != h:
            lag = np.where(self.tc > 0.0, -np.expm1(-h / np.where(self.tc > 0.0, self.tc, 1.0)), 1.0)[:, 0]
            da = (self.rate_a * h)[:, 0]
            c = self._track_h = (h, lag, (-self.rate_T * h)[:, 0], (self.rate_T * h)[:, 0], da[self._rot_full],
                                 da[self._rot_sec], self._sec_lo[:, 0].copy(), self._sec_hi[:, 0].copy())
        _, lag, lo_T, hi_T, da_f, da_s, sec_lo, sec_hi = c
        self.T, self.alpha = device_kernel.track(self.T, self.T_sp, self.alpha, self.alpha_sp, lag, lo_T, hi_T,
                                                 self._rot_full, da_f, self._rot_sec, sec_lo, sec_hi, da_s,
                                                 self._any_failed, self.failed, self.stuck)
        self._version += 1

    # ------------------------------------------------------------------ force
    def direction_deg(self) -> np.ndarray:
        """Direction of each device's force (p, B), deg in (-180, 180]."""
        d = np.where(~self._fixed & (self.T < 0.0), self.alpha + 180.0, self.alpha)
        return (d + 180.0) % 360.0 - 180.0

    def delivered(self, speed_m_s: np.ndarray | None = None) -> np.ndarray:
        """Delivered thrust after losses (p, B), N: signed along a fixed device's direction,
        >= 0 along a rotatable device's force direction."""
        return self._evaluate(speed_m_s)[0]

    def forces(self, speed_m_s: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(F_x, F_y) per device (p, B), N, and the generalised force (3, B) of (7.9)-(7.11)."""
        return self._evaluate(speed_m_s)[1]

    def _evaluate(self, speed_m_s):
        """(delivered thrust, (F_x, F_y, tau)) of the present state
        (:func:`~dpdesign.sim.device_kernel.forces`), computed once per state and speed."""
        c = self._cache
        if c is not None and c[0] == self._version and (c[1] is speed_m_s or (
                c[1] is not None and speed_m_s is not None and np.array_equal(c[1], speed_m_s))):
            return c[2], c[3]
        (ad, ax, af, an), (sd, sx, sf, sn) = self._tables
        has_speed = speed_m_s is not None
        spd = np.asarray(speed_m_s, dtype=float).reshape(-1) if has_speed else _NO_SPEED
        F, fx, fy, tau = device_kernel.forces(self.T, self.alpha, self._fixed_p, self._eff_p, self._lx_p, self._ly_p,
                                              ad, ax, af, an, sd, sx, sf, sn, spd, has_speed)
        self._cache = (self._version, speed_m_s, F, (fx, fy, tau))
        return F, (fx, fy, tau)

    def delivered_cached(self, speed_m_s: np.ndarray | None = None) -> np.ndarray:
        """:meth:`delivered`, reusing the evaluation of :meth:`forces` at the same state and speed."""
        return self._evaluate(speed_m_s)[0]

    def power_kW(self) -> np.ndarray:
        """P = P_rated (|T| / T_rated)^1.5 per device (p, B), kW (NaN where no rating is given)."""
        return self._rated_P * (np.abs(self.T) / self._rated_T) ** 1.5

    # ------------------------------------------------------------------ failures
    def fail(self, devices: tuple[int, ...], mode: FailureMode, members: np.ndarray | None = None) -> None:
        """Devices ``devices`` fail in ``mode`` in ``members`` (a (B,) mask; None = all)."""
        m = np.ones(self.B, dtype=bool) if members is None else np.asarray(members, dtype=bool)
        self._any_failed = True
        for i in devices:
            self.failed[i] |= m
            if mode is FailureMode.STUCK:
                self.stuck[i] |= m
            else:
                self.T[i] = np.where(m, 0.0, self.T[i])
        self._version += 1

    def reset(self, idx: np.ndarray) -> None:
        """Members ``idx`` back to rest (after a divergence)."""
        self.T[:, idx] = 0.0
        self.T_sp[:, idx] = 0.0
        self.alpha[:, idx] = self.alpha0[:, idx]
        self.alpha_sp[:, idx] = self.alpha0[:, idx]
        self._version += 1



def limit_violations(t: np.ndarray, columns: dict[str, np.ndarray], thrusters: tuple[Thruster, ...],
                     events: tuple = (), tol: float = 1e-6) -> list[str]:
    """Every place where a run's recorded devices leave their limits (an empty list: none), from the
    columns a run writes (``thrust_<name>`` delivered thrust N, ``azimuth_<name>`` deg, ``load_<name>``
    |T| / T_cap): delivered thrust within [-reverse cap, cap] x efficiency (rotatable: >= 0), thrust
    utilisation <= 1, the thrust rate |d|T|| / dt <= ``thrust_rate_N_s``, the pod inside its allowed
    sectors and turning at most ``azimuth_rate_deg_s``, no thrust delivered in a direction whose
    efficiency factor is 0 (a forbidden sector).  A device that fails (``events``,
    :class:`~dpdesign.sim.failures.FailureEvent`) loses its thrust at once: its thrust rate is not
    checked from the event on.  ``tol`` is relative (1e-6 of the limit)."""
    out: list[str] = []
    dt = np.diff(t)

    def worst(name: str, what: str, excess: np.ndarray, limit: float) -> None:
        if excess.size and np.nanmax(excess) > tol * max(limit, 1.0):
            i = int(np.nanargmax(excess))
            out.append(f"{name}: {what} exceeded by {float(excess[i]):.6g} at t = {float(t[min(i, t.size - 1)]):.2f} s")

    for th in thrusters:
        n = th.name
        F = columns[f"thrust_{n}"]
        hi = th.thrust_cap_N * th.efficiency
        lo = 0.0 if th.rotatable else -th.reverse_cap_N * th.efficiency
        worst(n, f"delivered thrust <= {hi:g} N", F - hi, hi)
        worst(n, f"delivered thrust >= {lo:g} N", lo - F, hi)
        load = columns.get(f"load_{n}")
        if load is not None:
            worst(n, "thrust utilisation <= 1", load - 1.0, 1.0)
            if np.isfinite(th.thrust_rate_N_s):
                T = load * th.thrust_cap_N
                ex = np.abs(np.diff(T)) - th.thrust_rate_N_s * dt
                t_fail = min((e.time_s for e in events if n in e.thrusters), default=np.inf)
                ex = np.where(t[1:] >= t_fail - 1e-9, -np.inf, ex)
                worst(n, f"thrust rate <= {th.thrust_rate_N_s:g} N/s", ex, th.thrust_rate_N_s)
        a = columns.get(f"azimuth_{n}")
        if a is None:
            continue
        if not th.fully_rotatable:
            inside = np.zeros(a.size, dtype=bool)
            for lo_s, hi_s in th.allowed_sectors_deg:
                inside |= (a - lo_s) % 360.0 <= (hi_s - lo_s) + 1e-6
            if not inside.all():
                i = int(np.flatnonzero(~inside)[0])
                out.append(f"{n}: azimuth {float(a[i]):.4g} deg outside the allowed sectors at t = {float(t[i]):.2f} s")
        if np.isfinite(th.azimuth_rate_deg_s):
            da = np.abs((np.diff(a) + 180.0) % 360.0 - 180.0)
            worst(n, f"azimuth rate <= {th.azimuth_rate_deg_s:g} deg/s", da - th.azimuth_rate_deg_s * dt,
                  th.azimuth_rate_deg_s)
        if th.angle_efficiency is not None:
            zero = th.angle_factor(a) <= 0.0
            worst(n, "no thrust in a forbidden direction", np.where(zero, np.abs(F), 0.0), hi)
    return out
