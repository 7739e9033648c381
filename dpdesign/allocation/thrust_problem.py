"""The vessel's thrust-level devices as the data of the per-step allocation QP
(:mod:`dpdesign.allocation.thrust_level`): scaling ``S``, weights, the QP layout of each set of
working devices (normalised (7.11) matrix B_n, Hessian H), the polygonal pieces of each device's
domain D_k inside its rate window ((7.8)-(7.10), :mod:`dpdesign.allocation.domains`), the rows of one
combination of pieces, efficiency tables, the forces' generalised force (7.11) and a pod's step
towards a target angle.  Shared by the per-member path (:mod:`~dpdesign.allocation.thrust_member`),
the batched path (:mod:`~dpdesign.allocation.thrust_batch`) and the set-points
(:mod:`~dpdesign.allocation.thrust_setpoints`); holds the caches they share (layouts, templates,
the previous step's arc per device)."""

from __future__ import annotations

import bisect
import math
from functools import cached_property

import numpy as np

from dpdesign.allocation.domains import (
    DeviceDomain,
    Piece,
    device_domain,
    fixed_interval,
    piece_code,
    rotatable_pieces,
)
from dpdesign.allocation.piece_kernel import piece_bounds
from dpdesign.allocation.thrust_types import Layout, ThrustLevelSettings, Weighting
from dpdesign.core.errors import InputError
from dpdesign.modelling.vessel import Thruster

_ZERO2 = np.zeros(2)
_ZERO2.flags.writeable = False
_FIXED_ROWS = np.array([[1.0], [-1.0]])
_FIXED_ROWS.flags.writeable = False


class ThrustProblem:
    """The allocation problem's data for a vessel's thrust-level devices (module docstring); one
    per allocator (it keeps the previous step's arc and interval per device between calls)."""

    def __init__(self, thrusters: tuple[Thruster, ...], settings: ThrustLevelSettings):
        bad = [t.name for t in thrusters if not t.thrust_level]
        if bad or not thrusters:
            raise InputError(None, "thrusters", "thrust-level devices only (azimuth, propeller, tunnel in thrust)",
                             ", ".join(bad) or "none")
        self.settings = settings
        self.thrusters = thrusters
        self.domains: tuple[DeviceDomain, ...] = tuple(device_domain(t, settings.domain) for t in thrusters)
        self.names = tuple(t.name for t in thrusters)
        self.p = len(thrusters)
        pos = self.pos = np.array([d.position_m for d in self.domains])
        self.F0 = float(sum(d.scale_N for d in self.domains))
        self.L0 = float(max(np.abs(pos).max(), 1.0))
        self.S = np.array([self.F0, self.F0, self.F0 * self.L0])
        self.S_list = self.S.tolist()
        if settings.weighting is Weighting.POWER:
            pw = np.array([float(t.power_kW(d.cap_N)) for t, d in zip(thrusters, self.domains)])
            pw = np.where(np.isfinite(pw) & (pw > 0), pw, np.nan)
            w = pw / np.nanmax(pw) if np.isfinite(pw).any() else np.ones(self.p)
            self.w = np.where(np.isfinite(w), w, 1.0)
        else:
            self.w = np.ones(self.p)
        self._layouts: dict[tuple[bool, ...], Layout] = {}
        self._templates: dict = {}
        self._vcols: dict = {}
        self._lay_rot: dict = {}
        self._buffers: dict = {}
        self._last_arc = [0] * self.p
        self._last_fixed: list = [None] * self.p
        self.rot_idx = [i for i, d in enumerate(self.domains) if d.rotatable]
        self.tables = []
        for t in thrusters:
            if t.angle_efficiency is None:
                self.tables.append((None, None, float(t.efficiency)))
            else:
                a = np.asarray(t.angle_efficiency.angles_deg, dtype=float)
                v = np.asarray(t.angle_efficiency.values, dtype=float)
                self.tables.append((np.r_[a[-1] - 360.0, a, a[0] + 360.0], np.r_[v[-1], v, v[0]], float(t.efficiency)))
        self.tables_py = [(None, None, e) if x is None else (x.tolist(), f.tolist(), e) for x, f, e in self.tables]
        # the scalar path's per-device constants as Python floats (MemberSolver.finish, tau_list):
        # rotatable, scale, zero-thrust force, cos / sin of a fixed device's direction, efficiency
        # forward / reverse (floored), low-thrust force of a turning pod, lever arms
        self.dev_py = []
        for d in self.domains:
            r = math.radians(d.direction_deg)
            self.dev_py.append((d.rotatable, d.scale_N, settings.zero_thrust_tol * d.scale_N, math.cos(r),
                                 math.sin(r), max(d.eta_forward, 1e-300), max(d.eta_reverse, 1e-300),
                                 settings.turn_thrust_fraction * d.cap_N))
        self.pos_py = [(float(d.position_m[0]), float(d.position_m[1])) for d in self.domains]
        self.nact = max(8, 2 * self.p)         # width of the warm start's active rows
        self.all_p, self.none_p = (True,) * self.p, (False,) * self.p
        self.fixed_dirs = [(i, d.direction_deg) for i, d in enumerate(self.domains) if not d.rotatable]
        self.cos_turn = math.cos(math.radians(settings.turn_angle_deg))
        self._rot_bufs = [np.empty((2, 2)) for _ in range(self.p)]     # window_piece's rotation matrices
        self.dev = self._device_arrays()
        tm = np.zeros((2 * self.p, 3))
        tm[0::2, 0], tm[1::2, 1] = 1.0, 1.0
        tm[0::2, 2], tm[1::2, 2] = -pos[:, 1], pos[:, 0]
        self.tau_mat = tm
        self.slack_w = np.array([settings.q_xy, settings.q_xy, settings.q_yaw]) / self.S / self.S

    def _device_arrays(self) -> dict:
        """Per-device constants of the batched set-points (:class:`SetpointFinisher`), rotatable and fixed
        devices apart; the allowed sectors of the rotatable ones that do not turn fully round
        (``part_rot``), padded (lo 0, hi -1: never inside)."""
        rot = np.array(self.rot_idx, dtype=int)
        fix = np.array([i for i, d in enumerate(self.domains) if not d.rotatable], dtype=int)
        dr = [self.domains[i] for i in rot]
        df = [self.domains[i] for i in fix]
        full = np.array([any(hi - lo >= 360.0 - 1e-9 for lo, hi in d.thruster.allowed_sectors_deg) for d in dr],
                        dtype=bool)
        nsec = max((len(d.thruster.allowed_sectors_deg) for d, fu in zip(dr, full) if not fu), default=0)
        sec_lo = sec_hi = None
        part = np.flatnonzero(~full)
        if nsec:
            sec_lo, sec_hi = np.zeros((nsec, part.size)), np.full((nsec, part.size), -1.0)
            for c, q in enumerate(part):
                for j, (lo, hi) in enumerate(dr[q].thruster.allowed_sectors_deg):
                    sec_lo[j, c], sec_hi[j, c] = lo, hi
        rad = np.radians([d.direction_deg for d in df])
        return {
            "rot": rot, "fix": fix, "vx_rot": 2 * rot, "vy_rot": 2 * rot + 1,
            "sc_rot": np.array([d.scale_N for d in dr]), "cap_rot": np.array([d.cap_N for d in dr]),
            "trate_rot": np.array([d.thrust_rate_N_s for d in dr]),
            "rate_rot": np.array([d.azimuth_rate_deg_s for d in dr]),
            "lx_rot": np.array([d.position_m[0] for d in dr]), "ly_rot": np.array([d.position_m[1] for d in dr]),
            "eff_rot": np.array([self.tables[i][2] for i in rot]),
            "tab_rot": [(q, *self.tables[i]) for q, i in enumerate(rot) if self.tables[i][0] is not None],
            "full_rot": full, "part_rot": part, "sec_lo": sec_lo, "sec_hi": sec_hi,
            "sc_fix": np.array([d.scale_N for d in df]), "dir_fix": np.array([d.direction_deg for d in df]),
            "etaf_fix": np.array([max(d.eta_forward, 1e-300) for d in df]),
            "etar_fix": np.array([max(d.eta_reverse, 1e-300) for d in df]),
            "c_fix": np.array([math.cos(r) for r in rad]), "s_fix": np.array([math.sin(r) for r in rad]),
        }

    @cached_property
    def piece_arrays(self) -> tuple:
        """The devices' constants of the compiled pieces
        (:func:`~dpdesign.allocation.piece_kernel.combination_rows`, after ``T, a, var, offs, n,
        dt``): rotatable, caps, azimuth and thrust rates, scales, a fixed device's efficiencies,
        the arcs of both modes padded (p, 2, A, 4) and their numbers (p, 2), the polygon's chord
        spacing and the largest piece (deg); then the buffer sizes (pieces, rows per piece)."""
        p = self.p
        ds = self.settings.domain
        A = max([max(len(d.forward_arcs), len(d.astern_arcs)) for d in self.domains] + [1])
        arcs = np.zeros((p, 2, A, 4))
        narcs = np.zeros((p, 2), dtype=np.int64)
        P = 1
        for i, d in enumerate(self.domains):
            for md, group in enumerate((d.forward_arcs, d.astern_arcs)):
                narcs[i, md] = len(group)
                for j, a in enumerate(group):
                    arcs[i, md, j] = (a.start_deg, a.width_deg, a.factor_min, a.factor_max)
            P = max(P, piece_bounds(len(d.forward_arcs), len(d.astern_arcs), ds.edges, ds.max_piece_deg)[0])
        R = piece_bounds(0, 0, ds.edges, ds.max_piece_deg)[1]
        dm = self.domains
        return (np.array([d.rotatable for d in dm], dtype=np.bool_), np.array([d.cap_N for d in dm]),
                np.array([d.reverse_cap_N for d in dm]), np.array([d.azimuth_rate_deg_s for d in dm]),
                np.array([d.thrust_rate_N_s for d in dm]), np.array([d.scale_N for d in dm]),
                np.array([d.eta_forward for d in dm]), np.array([d.eta_reverse for d in dm]), arcs, narcs,
                float(ds.delta_deg), float(ds.max_piece_deg)), P, R

    def layout(self, var: tuple[bool, ...]) -> Layout:
        lay = self._layouts.get(var)
        if lay is not None:
            return lay
        devs = tuple(i for i in range(self.p) if var[i])
        offs, cols, wdiag = [], [], []
        n = 0
        for i in devs:
            d = self.domains[i]
            lx, ly = d.position_m
            offs.append(n)
            if d.rotatable:
                cols += [np.array([1.0, 0.0, -ly]) * d.scale_N, np.array([0.0, 1.0, lx]) * d.scale_N]
                wdiag += [self.w[i]] * 2
                n += 2
            else:
                c, s = math.cos(math.radians(d.direction_deg)), math.sin(math.radians(d.direction_deg))
                cols.append(np.array([c, s, lx * s - ly * c]) * d.scale_N)
                wdiag.append(self.w[i])
                n += 1
        Bn = (np.array(cols).T / self.S[:, None]) if n else np.zeros((3, 0))
        Q = np.array([self.settings.q_xy, self.settings.q_xy, self.settings.q_yaw])
        H = 2.0 * (np.diag(wdiag) + Bn.T @ (Q[:, None] * Bn)) if n else np.zeros((0, 0))
        lay = Layout(devs, tuple(offs), n, Bn, H, np.linalg.inv(H) if n else H, Q)
        self._layouts[var] = lay
        return lay

    def linear_term(self, lay: Layout, tau_n: np.ndarray) -> np.ndarray:
        """Linear term -2 B_n' Q tau_n, (..., n)."""
        return -2.0 * (tau_n * lay.Q) @ lay.Bn

    def window_template(self, i: int, dt: float):
        """The polygon of a rate window that lies inside one arc, in the frame of the previous
        direction (which is the window's middle): normal angles (rad) of the rows (start side, end
        side, lower bound, chords) as unit normals (k, 2) and the factors of the radius in h; None when
        the window is not
        such a sector (wider than a piece, or no rate window).  Cached per (device, dt)."""
        key = (i, dt)
        tpl = self._templates.get(key, False)
        if tpl is not False:
            return tpl
        d = self.domains[i]
        ds = self.settings.domain
        half_w = d.azimuth_rate_deg_s * dt
        tpl = None
        if 1e-9 < half_w and 2.0 * half_w < 360.0 and 2.0 * half_w <= ds.max_piece_deg:
            k = math.ceil(half_w / ds.delta_deg - 1e-9)
            ang = [-half_w + half_w * j / k for j in range(k)] + [half_w * j / k for j in range(k + 1)]
            mids = [0.5 * (a + b) for a, b in zip(ang[:-1], ang[1:])]
            halves = [0.5 * (b - a) for a, b in zip(ang[:-1], ang[1:])]
            ph = np.radians(np.array([-half_w - 90.0, half_w + 90.0, 180.0] + mids))
            phi = np.stack((np.cos(ph), np.sin(ph)), axis=1)
            hfac = np.array([0.0, 0.0, 0.0] + [math.cos(math.radians(x)) for x in halves])
            tpl = (half_w, phi, hfac)
        self._templates[key] = tpl
        return tpl

    def window_piece(self, i: int, a_prev: float, t_prev: float, dt: float) -> Piece | None:
        """The one piece of a rotatable device whose rate window lies inside one forward arc (the
        common case), from the cached template rotated to the previous direction and scaled by the
        radius; None when the general construction (:func:`~dpdesign.allocation.domains.rotatable_pieces`)
        is needed (several arcs or modes, a window across an arc boundary, an empty lower bound).
        Same rows, up to rounding, as the general construction."""
        tpl = self.window_template(i, dt)
        if tpl is None or t_prev < 0.0:
            return None
        d = self.domains[i]
        half_w, phi, hfac = tpl
        rdt = d.thrust_rate_N_s * dt
        if d.reverse_cap_N > 0 and d.astern_arcs and rdt - t_prev > 0.0:
            return None
        t_hi = min(d.cap_N, t_prev + rdt)
        if t_hi <= 0.0:
            return None
        lo = (a_prev - half_w) % 360.0
        w = 2.0 * half_w
        arcs = d.forward_arcs
        j = self._last_arc[i]      # the arc of the previous step first
        arc = arcs[j] if j < len(arcs) else None
        if arc is None or not (arc.width_deg >= 360.0 - 1e-9 or (lo - arc.start_deg) % 360.0 <= arc.width_deg - w):
            for j, arc in enumerate(arcs):
                if arc.width_deg >= 360.0 - 1e-9 or (lo - arc.start_deg) % 360.0 <= arc.width_deg - w:
                    self._last_arc[i] = j
                    break
            else:
                return None
        t_lo = t_prev - rdt
        radius = arc.factor_min * t_hi
        lower = arc.factor_max * t_lo if t_lo > 0.0 else 0.0
        if lower > 0.0 and radius < lower * (1.0 + 1e-12):
            return None
        pr = math.radians(a_prev)
        c, s = math.cos(pr), math.sin(pr)
        rot = self._rot_bufs[i]                       # the template's normals rotated by a_prev
        rot[0, 0] = rot[1, 1] = c
        rot[0, 1] = s
        rot[1, 0] = -s
        rows = phi.dot(rot)                           # (a new array: the buffer is not kept)
        h = radius * hfac
        if lower > 0.0:
            h[2] = -lower
            x0 = np.array([radius * c, radius * s])
        else:
            rows[2] = 0.0
            h[2] = 1.0
            x0 = _ZERO2
        return Piece(piece_code(j, 0, 0, False), 1, rows, h, x0)

    def pieces(self, i: int, a_prev: float, t_prev: float, dt: float) -> tuple[list[Piece], bool]:
        d = self.domains[i]
        if d.rotatable:
            pc = self.window_piece(i, a_prev, t_prev, dt)
            if pc is not None:
                return [pc], False
            pcs = rotatable_pieces(d, a_prev, t_prev, dt, self.settings.domain)
            if pcs:
                return pcs, False
            pcs = rotatable_pieces(d, a_prev, t_prev, dt, self.settings.domain, use_lower=False)
            if pcs:
                return pcs, True
            z = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
            return [Piece(-2, 1, z, np.zeros(4), np.zeros(2))], True
        lo, hi = fixed_interval(d, t_prev, dt)
        last = self._last_fixed[i]
        if last is not None and last[0] == lo and last[1] == hi:
            return [last[2]], False         # the same interval as before (no thrust-rate limit, or at rest)
        x0 = min(max(0.0, lo), hi)
        pc = Piece(0, 0, _FIXED_ROWS, np.array([hi, -lo]), np.array([x0]))
        self._last_fixed[i] = (lo, hi, pc)
        return [pc], False

    def assemble(self, lay: Layout, combo: tuple[Piece, ...], with_x0: bool = True):
        """G, h (normalised) and, with ``with_x0``, the feasible point of one combination of pieces.
        G is written into a buffer cached per layout and row counts (only the device blocks change
        between steps; the caller must not keep it); h in one concatenation."""
        key = (lay.var, tuple([pc.h.size for pc in combo]))
        buf = self._buffers.get(key)
        if buf is None:
            m = sum(key[1])
            sc = np.concatenate([np.full(k, self.domains[i].scale_N) for i, k in zip(lay.var, key[1])])
            blocks, r = [], 0
            for i, off, k in zip(lay.var, lay.offs, key[1]):
                nv = 2 if self.domains[i].rotatable else 1
                blocks.append((slice(r, r + k), slice(off, off + nv)))
                r += k
            buf = self._buffers[key] = (np.zeros((m, lay.n)), 1.0 / sc, blocks, [None] * len(blocks))
        G, inv_sc, blocks, held = buf
        for j, ((rs, cs), pc) in enumerate(zip(blocks, combo)):
            if pc.rows is not held[j]:      # a block already holding these rows (a fixed device's) is kept
                G[rs, cs] = pc.rows
                held[j] = pc.rows
        h = np.concatenate([pc.h for pc in combo]) * inv_sc
        if not with_x0:
            return G, h, None
        x0 = np.concatenate([pc.x0 / self.domains[i].scale_N for i, pc in zip(lay.var, combo)])
        return G, h, x0

    def var_cols(self, lay: Layout) -> np.ndarray:
        """The columns of v_all (2 per device) of a layout's variables, in layout order (cached)."""
        vc = self._vcols.get(lay.var)
        if vc is None:
            vc = self._vcols[lay.var] = np.array(
                [c for i in lay.var for c in ((2 * i, 2 * i + 1) if self.domains[i].rotatable else (2 * i,))],
                dtype=int)
        return vc

    def rot_of(self, lay: Layout) -> np.ndarray:
        """The rotatable devices of a layout (cached)."""
        r = self._lay_rot.get(lay.var)
        if r is None:
            r = self._lay_rot[lay.var] = np.array([i for i in lay.var if self.domains[i].rotatable], dtype=int)
        return r

    def factor(self, i: int, angle_deg: np.ndarray) -> np.ndarray:
        xp, fp, eff = self.tables[i]
        if xp is None:
            return np.full(np.shape(angle_deg), eff)
        return eff * np.interp(np.asarray(angle_deg) % 360.0, xp, fp)

    def held_forces(self, T, a) -> np.ndarray:
        """Delivered forces (B, p, 2) of set-points (T, alpha) (a stuck device's)."""
        f = np.zeros(T.shape + (2,))
        for i, d in enumerate(self.domains):
            t = T[:, i]
            if d.rotatable:
                direc = a[:, i] + np.where(t < 0, 180.0, 0.0)
            else:
                direc = np.full(t.shape, d.direction_deg) + np.where(t < 0, 180.0, 0.0)
            mag = self.factor(i, direc) * np.abs(t)
            f[:, i, 0] = mag * np.cos(np.radians(direc))
            f[:, i, 1] = mag * np.sin(np.radians(direc))
        return f

    def tau_of(self, f: np.ndarray) -> np.ndarray:
        """The generalised force (..., 3) of the device forces f (..., p, 2): one product with the
        (2p, 3) matrix of (7.11)."""
        return f.reshape(f.shape[:-2] + (2 * self.p,)) @ self.tau_mat

    def eta(self, i: int, angle_deg: float) -> float:
        """Efficiency factor of device i in the force direction ``angle_deg`` (scalar; np.interp's
        linear interpolation of the periodic table, in plain Python)."""
        xp, fp, eff = self.tables_py[i]
        if xp is None:
            return eff
        a = angle_deg % 360.0
        j = bisect.bisect_right(xp, a) - 1
        j = min(max(j, 0), len(xp) - 2)
        x0, x1 = xp[j], xp[j + 1]
        return eff * (fp[j] + (fp[j + 1] - fp[j]) * (a - x0) / (x1 - x0) if x1 > x0 else fp[j + 1])

    def held_one(self, i, t, a) -> tuple[float, float]:
        d = self.domains[i]
        direc = (a if d.rotatable else d.direction_deg) + (180.0 if t < 0 else 0.0)
        mag = self.eta(i, direc) * abs(t)
        r = math.radians(direc)
        return mag * math.cos(r), mag * math.sin(r)

    def tau_one(self, f) -> np.ndarray:
        return np.array(self.tau_list(f))

    def tau_list(self, f) -> list[float]:
        """(7.11) of one member's device forces f ((fx, fy) per device): [X, Y, N]."""
        X = Y = N = 0.0
        for (fx, fy), (lx, ly) in zip(f, self.pos_py):
            X += fx
            Y += fy
            N += lx * fy - ly * fx
        return [X, Y, N]

    def towards_one(self, i: int, a_prev: float, target: float, dt: float) -> float:
        """Pod angle of device i after one step from ``a_prev`` towards ``target`` (deg) at its azimuth
        rate: the shorter way when fully rotatable, else inside the allowed sector it is in (never
        through a forbidden one; a target outside the sector: its nearer end)."""
        dd = self.domains[i].azimuth_rate_deg_s * dt
        secs = self.domains[i].thruster.allowed_sectors_deg
        if any(hi - lo >= 360.0 - 1e-9 for lo, hi in secs):
            e = (target - a_prev + 180.0) % 360.0 - 180.0
            return (a_prev + min(max(e, -dd), dd) + 180.0) % 360.0 - 180.0
        out = a_prev
        for lo, hi in secs:
            if (a_prev - lo) % 360.0 <= hi - lo:
                s = lo + (a_prev - lo) % 360.0
                t = lo + (target - lo) % 360.0
                if t > hi:
                    t = hi if t - hi < lo + 360.0 - t else lo
                out = (s + min(max(t - s, -dd), dd) + 180.0) % 360.0 - 180.0
        return out
